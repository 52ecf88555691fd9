"""A :class:`~ambcontact.engine.model.Scenario` as the flat arrays the compiled core reads."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..physics import layout as L
from ..physics.models import Model, disk_model
from .inputs import set_input
from .integrator import DENSE_LIMIT, SCHEME_DOP853, SCHEMES, Frame, Tolerances
from .model import NonlinearAMB, Scenario
from .state_layout import Block, StateLayout

_LAWS = {"linear": L.LAW_LINEAR, "hertz": L.LAW_HERTZ, "hunt-crossley": L.LAW_HUNT_CROSSLEY}


@dataclass(frozen=True)
class Packed:
    """Arrays for :func:`ambcontact.engine.integration.integrate` and the state layout they
    imply."""

    p: np.ndarray
    ip: np.ndarray
    y0: np.ndarray
    atol: np.ndarray
    breakpoints: np.ndarray
    max_step: float
    layout: StateLayout
    scheme: int = SCHEME_DOP853

    @property
    def n_states(self) -> int:
        return int(self.ip[L.IP_N_STATES])

    def model(self, p: np.ndarray | None = None) -> Model:
        """The model the integrator evaluates, ``p`` a working copy if given."""
        return disk_model(self.p if p is None else p, self.ip)

    def set_input(self, p: np.ndarray, name: str, value: float) -> None:
        """Input ``name`` (:data:`ambcontact.engine.inputs.INPUTS`) into ``p``, a copy of
        :attr:`p`."""
        set_input(p, L, name, value)

    @property
    def frame(self) -> Frame:
        """The integrator's :class:`~.integrator.Frame`: every state of the disk is planar."""
        return Frame(float(self.p[L.P_SPEED]), bool(self.ip[L.IP_FRAME] == L.FRAME_ROTATING),
                self.n_states)

    def tolerances(self, rtol: float) -> Tolerances:
        """The run's :class:`~ambcontact.engine.integrator.Tolerances`: events located to
        a penetration of ``1e-2 rtol c_r``; the disk's samples by the dense output up to
        ``DENSE_LIMIT``; with DOP853 its events handled as the paper's golden results were
        made (its episodes' peaks the largest force at a step end, plain Illinois location),
        with DOPRI5 (no golden results) the machine's careful handling
        (:func:`ambcontact.engine.integration.integrate`): located plainly, one of Fig 4's
        events ended 4.3e-14 m from its boundary, past its tolerance of 4e-14 m. No event is
        located on the dense output first (unmeasured on the disk)."""
        return Tolerances(rtol, self.atol, 1e-2 * rtol * float(self.p[L.P_CLEARANCE]),
                          DENSE_LIMIT, careful=self.scheme != SCHEME_DOP853, scheme=self.scheme,
                          dense_events=False)


def disk_layout(scenario: Scenario) -> StateLayout:
    """The disk's state vector (:mod:`ambcontact.physics.layout`) as named blocks.

    ``q`` (the disk's ``x, y``), ``dq``, then a resilient TDB's ring, then
    the nonlinear AMB's PID integral and derivative filter where it has
    them; every block planar.

    >>> from ambcontact import presets
    >>> disk_layout(presets.paper("fig4")).names      # doctest: +NORMALIZE_WHITESPACE
    ('q:x', 'q:y', 'dq:x', 'dq:y', 'tdb:x', 'tdb:y', 'tdb:vx', 'tdb:vy', 'amb:int_x',
     'amb:int_y')
    """
    blocks: list[Block] = []

    def add(name: str, names: tuple[str, ...], kind: str) -> None:
        blocks.append(Block(name, blocks[-1].stop if blocks else 0, names, kind))

    add("q", ("q:x", "q:y"), "position")
    add("dq", ("dq:x", "dq:y"), "velocity")
    if not scenario.system.tdb.rigid:
        add("tdb:ring", ("tdb:x", "tdb:y", "tdb:vx", "tdb:vy"), "ring")
    amb = scenario.system.amb
    if isinstance(amb, NonlinearAMB):
        if amb.integral_pole_ratio > 0.0:
            add("amb:integral", ("amb:int_x", "amb:int_y"), "integral")
        if amb.derivative_filter_time > 0.0:
            add("amb:filter", ("amb:filter_x", "amb:filter_y"), "filter")
    return StateLayout(blocks=tuple(blocks), n_coordinates=2)


def _offsets(scenario: Scenario) -> tuple[int, int, int, int]:
    """State offsets of the TDB, PID-integral and filter blocks, and the state count."""
    layout = disk_layout(scenario)
    return (layout.offset("tdb:ring"), layout.offset("amb:integral"),
            layout.offset("amb:filter"), layout.size)


def _amb_params(scenario: Scenario, p: np.ndarray) -> None:
    sysm = scenario.system
    amb = sysm.amb
    p[L.P_WN] = amb.natural_frequency
    p[L.P_XI] = amb.damping_ratio
    if isinstance(amb, NonlinearAMB):
        kp, ki, kd = amb.gains(sysm.rotor.mass)
        p[L.P_GAP] = amb.nominal_gap
        p[L.P_BIAS] = amb.bias_current
        p[L.P_IMAX] = amb.max_current
        p[L.P_KMAG] = amb.magnet_constant
        p[L.P_COS_POLE] = math.cos(math.radians(amb.pole_angle_deg))
        p[L.P_KP], p[L.P_KI], p[L.P_KD] = kp, ki, kd
        p[L.P_TAU_D] = amb.derivative_filter_time


def pack_params(scenario: Scenario) -> tuple[np.ndarray, np.ndarray]:
    """Float and integer parameter arrays of ``scenario`` (layout in :mod:`physics.layout`)."""
    sysm = scenario.system
    rotor, tdb, contact = sysm.rotor, sysm.tdb, sysm.contact
    p = np.zeros(L.N_PARAMS)
    p[L.P_MASS] = rotor.mass
    p[L.P_INV_MASS] = 1.0 / rotor.mass
    p[L.P_SPEED] = rotor.speed
    p[L.P_UNB_FORCE] = rotor.unbalance_force
    phi_u = math.radians(rotor.unbalance_phase_deg)
    p[L.P_UNB_COS], p[L.P_UNB_SIN] = math.cos(phi_u), math.sin(phi_u)
    p[L.P_UNB_ON] = rotor.unbalance_on_time
    _amb_params(scenario, p)
    p[L.P_TDB_MASS] = tdb.mass
    p[L.P_INV_TDB_MASS] = 1.0 / tdb.mass
    p[L.P_TDB_K] = tdb.mount_stiffness
    p[L.P_TDB_C] = tdb.mount_damping
    p[L.P_CLEARANCE] = tdb.clearance
    p[L.P_ROTOR_RADIUS] = tdb.rotor_radius
    p[L.P_CONTACT_K] = contact.stiffness
    p[L.P_CONTACT_C] = contact.damping
    p[L.P_MU] = contact.friction_coefficient
    p[L.P_SLIP_REG] = contact.slip_regularisation
    force, whirl = scenario.amb_force, scenario.tdb_whirl
    p[L.P_AMBF_AMP] = force.amplitude
    phase = math.radians(force.phase_deg)  # from the key mark, as the unbalance's
    p[L.P_AMBF_COS], p[L.P_AMBF_SIN] = math.cos(phase), math.sin(phase)
    p[L.P_AMBF_START] = force.ramp_start
    p[L.P_AMBF_TIME] = force.ramp_time
    p[L.P_WHIRL_RADIUS] = whirl.radius
    phase = math.radians(whirl.phase_deg)
    p[L.P_WHIRL_COS], p[L.P_WHIRL_SIN] = math.cos(phase), math.sin(phase)
    p[L.P_WHIRL_START] = whirl.ramp_start
    p[L.P_WHIRL_TIME] = whirl.ramp_time
    ip = np.zeros(L.N_IPARAMS, dtype=np.int64)
    ip[L.IP_AMB_MODEL] = L.AMB_NONLINEAR if isinstance(sysm.amb, NonlinearAMB) else L.AMB_LINEAR
    ip[L.IP_CONTACT_LAW] = _LAWS[contact.law]
    ip[L.IP_TDB], ip[L.IP_PID], ip[L.IP_FILTER], ip[L.IP_N_STATES] = _offsets(scenario)
    ip[L.IP_FRAME] = L.FRAME_ROTATING if scenario.solver.frame == "rotating" else L.FRAME_FIXED
    return p, ip


def _initial_state(scenario: Scenario, ip: np.ndarray) -> np.ndarray:
    """Rotor as given; TDB on its base plus the given offset; controller states zero."""
    y0 = np.zeros(int(ip[L.IP_N_STATES]))
    y0[L.X], y0[L.Y] = scenario.initial.rotor_position
    y0[L.VX], y0[L.VY] = scenario.initial.rotor_velocity
    k = int(ip[L.IP_TDB])
    whirl = scenario.tdb_whirl
    if k >= 0 and (whirl.ramp_time == 0.0 and whirl.ramp_start <= 0.0):
        # a whirl stepped in at t = 0: start the ring on its moving base
        phase = math.radians(whirl.phase_deg)
        speed = scenario.system.rotor.speed
        y0[k], y0[k + 1] = whirl.radius * math.cos(phase), whirl.radius * math.sin(phase)
        y0[k + 2], y0[k + 3] = -speed * y0[k + 1], speed * y0[k]
    k = int(ip[L.IP_TDB])
    if k >= 0:
        y0[k:k + 2] += scenario.initial.tdb_offset
        y0[k + 2:k + 4] += scenario.initial.tdb_velocity
    k = int(ip[L.IP_FILTER])
    if k >= 0:
        y0[k], y0[k + 1] = y0[L.X], y0[L.Y]
    return y0


def _absolute_tolerances(scenario: Scenario, rtol: float) -> np.ndarray:
    """``atol = rtol x`` a characteristic size of each state.

    Positions scale with the clearance, velocities with clearance times the
    fastest frequency, PID integrals with clearance over ``wn``: the error
    test is then relative where a state is large and relative to its
    natural size where it passes through zero.
    """
    sysm = scenario.system
    c = sysm.tdb.clearance
    w = max(sysm.rotor.speed, sysm.amb.natural_frequency)
    layout = disk_layout(scenario)
    scale = np.full(layout.size, c)                   # positions, ring positions, filters
    for block in layout.blocks:
        sl = slice(block.start, block.stop)
        if block.kind == "velocity":
            scale[sl] = c * w
        elif block.kind == "ring":
            scale[block.start + 2:block.stop] = c * w
        elif block.kind == "integral":
            scale[sl] = c / sysm.amb.natural_frequency
    return rtol * scale


def _breakpoints(scenario: Scenario) -> np.ndarray:
    """Times where an input jumps or kinks: the integrator stops on each."""
    force, whirl = scenario.amb_force, scenario.tdb_whirl
    times = [scenario.system.rotor.unbalance_on_time]
    if force.amplitude > 0.0:
        times += [force.ramp_start, force.ramp_start + force.ramp_time]
    if whirl.radius > 0.0:
        times += [whirl.ramp_start, whirl.ramp_start + whirl.ramp_time]
    t_end = scenario.solver.t_end
    return np.array(sorted({t for t in times if 0.0 < t < t_end}), dtype=float)


def pack(scenario: Scenario) -> Packed:
    """Everything the compiled core needs to run ``scenario``.

    Examples
    --------
    >>> from ambcontact.engine.model import Scenario
    >>> packed = pack(Scenario())
    >>> packed.n_states  # rotor 4 + TDB 4 + PID integrals 2
    10
    """
    p, ip = pack_params(scenario)
    sysm = scenario.system
    fastest = max(sysm.rotor.speed, sysm.amb.natural_frequency)
    return Packed(p=p, ip=ip, y0=_initial_state(scenario, ip),
                  atol=_absolute_tolerances(scenario, scenario.solver.rtol),
                  breakpoints=_breakpoints(scenario),
                  max_step=2.0 * math.pi / fastest / 8.0, layout=disk_layout(scenario),
                  scheme=disk_scheme(scenario))


def disk_scheme(scenario: Scenario) -> int:
    """The integrator's scheme for the disk: ``solver.scheme``, DOP853 for ``auto`` (the
    scheme its golden results were made with).

    >>> from ambcontact.engine.integrator import SCHEME_DOP853
    >>> disk_scheme(Scenario()) == SCHEME_DOP853
    True
    """
    name = scenario.solver.scheme
    return SCHEME_DOP853 if name == "auto" else SCHEMES[name]
