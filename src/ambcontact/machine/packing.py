"""A machine and its run as the arrays the compiled core reads.

Indices: :mod:`ambcontact.physics.layout`.

:func:`pack_machine` lays the rotor's matrices and every station into the
model arrays ``(p, ip, matrices, scratch)`` that the machine's evaluation
reads (:mod:`ambcontact.physics.models`), with the
initial state, the absolute tolerances, the breakpoints and the largest
step, all derived from the machine's :class:`~.layout.StateLayout`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from functools import cached_property

import numpy as np

from ..engine import integration, integrator
from ..engine.inputs import set_input
from ..errors import ParameterError
from ..physics import layout as ML
from ..physics.models import Model, machine_model
from ..physics.one_plane import is_one_plane
from .impact import ball_damping
from .layout import StateLayout, state_layout
from .linear import closed_loop_eigenvalues, linear_system
from .machine import Machine
from .run import MachineRun
from .run_checks import check_run_cost, check_start

#: A machine's samples come from the dense output on steps with ``|h lambda|`` up to
#: this, lower than the disk's ``engine.integrator.DENSE_LIMIT``: on the long
#: rotating-frame steps of a levitated machine the interpolant amplified the remnant
#: of its stiff derivative filters (a segmented run of the shipped machine sampled
#: the rotor's rates 2.2e-6 of their natural size off at a limit of 2; at 1.0, once
#: the energy audit's states changed the steps, 1.2e-6; at 0.5 and below 5.3e-8, as
#: the unsegmented run, no slower). Hairer's stiffness estimate misjudges these
#: steps; a criterion that does not is still to find. At 0.5 the energy audit of a
#: kicked machine in the rotating frame still caught bad samples (relative residual
#: 2.0e-7 at rtol 1e-9, 1.7e-8 at 1e-10); at 0.2 and below it falls with the tolerance
#: as with no dense output at all (4.6e-9, 6.3e-10, 3.4e-11, 5.6e-13 at rtol 1e-9 to
#: 1e-12), for 1.3 % more evaluations on the shipped machine's 0.5 s run.
DENSE_LIMIT = 0.1
#: The blocks of states whose stiffness Hairer's estimate misjudges (above): a machine with
#: none samples by the dense output up to ``engine.integrator.DENSE_LIMIT``. The paper's
#: disk read as a machine (no derivative filter) then took the disk's own engine's
#: evaluations: Fig 3 4,096 against 27,721 at DENSE_LIMIT, Fig 4 224,896 against
#: 266,437, its samples within 8e-8 of the clearance of that engine's.
MISJUDGED_STATES = ("filter", "controller")
#: DOPRI5 in the fixed frame (a drop) samples every step by its free dense output: over
#: 0.1 s of the rigid-body-ball drop at rtol 1e-6 its samples were within 0.17 rtol of
#: stepped ones in the rotor's states and 89 in the races' velocities (of their natural
#: sizes), closer than DOP853's at DENSE_LIMIT, for 14 % fewer evaluations
#: (tests/unit/test_drop.py). The rotating frame keeps DENSE_LIMIT: unmeasured with DOPRI5.
DENSE_LIMIT_45_FIXED = math.inf
#: DOPRI5 in the fixed frame locates each contact event on its trial step's interpolant
#: first, then by Runge-Kutta steps to the same tolerance: on the 1 s rigid-body-ball drop
#: at rtol 1e-4 to 1e-6, 1.7 steps and 5.2 evaluations on the interpolant per event against
#: 5.4 steps (tests/unit/test_drop.py).
DENSE_EVENTS_45_FIXED = True

_LAWS = {"linear": ML.LAW_LINEAR, "hertz": ML.LAW_HERTZ, "hunt-crossley": ML.LAW_HUNT_CROSSLEY}
#: The stations' fields that a run writes as it goes, by kind: each one's offset in its
#: station's record of ``p`` (an AMB's values held at a failure; a ball TDB's gap, which a
#: coast-down's thermal growth can close into a preload).
STATION_FIELDS = {"amb": {"held_x": ML.A_HELD_X, "held_y": ML.A_HELD_Y},
                  "tdb": {"ball_gap": ML.T_BALL_GAP}}
#: Where each kind's count and first record are in ``ip``, a record's size, and the place
#: of its ``p`` offset in it.
_RECORDS = {"amb": (ML.IP_N_AMB, ML.IP_AMB_START, ML.IA_SIZE, ML.IA_P),
            "tdb": (ML.IP_N_TDB, ML.IP_TDB_START, ML.IT_SIZE, ML.IT_P)}


@dataclass(frozen=True, eq=False)
class PackedMachine:
    """The model arrays of a machine's run, its initial state and its tolerances."""

    p: np.ndarray
    ip: np.ndarray
    matrices: np.ndarray
    scratch: np.ndarray
    y0: np.ndarray
    atol: np.ndarray
    breakpoints: np.ndarray
    max_step: float
    layout: StateLayout
    rotating: bool
    event_tolerance_scale: float
    scheme: int = integrator.SCHEME_DOP853

    @property
    def n_contacts(self) -> int:
        return int(self.ip[ML.IP_N_TDB])

    def set_input(self, p: np.ndarray, name: str, value: float) -> None:
        """Input ``name`` (:data:`ambcontact.engine.inputs.INPUTS`) into ``p``, a copy of
        :attr:`p`."""
        set_input(p, ML, name, value)

    def set_station(self, p: np.ndarray, kind: str, k: int, field: str, value: float) -> None:
        """Field ``field`` (:data:`STATION_FIELDS`) of the ``k``-th station of ``kind``
        (``"amb"`` or ``"tdb"``, in the machine's order) into ``p``, a copy of :attr:`p`.

        >>> from ambcontact import presets
        >>> packed = pack_machine(presets.machine("rigid-body-ball"), MachineRun())
        >>> p = packed.p.copy()
        >>> packed.set_station(p, "tdb", 1, "ball_gap", -1e-6)
        >>> changed = p != packed.p
        >>> int(changed.sum()), float(p[changed][0])
        (1, -1e-06)
        """
        fields = STATION_FIELDS.get(kind)
        if fields is None or field not in fields:
            raise ParameterError("station field", f"{kind}.{field}", "one of " + ", ".join(
                f"{kind_}.{name}" for kind_, names in STATION_FIELDS.items() for name in names))
        p[int(self.ip[self._record(kind, k) + _RECORDS[kind][3]]) + fields[field]] = value

    def acting_at(self, actuator: str, k: int) -> PackedMachine:
        """This run with its synchronous AMB force (``actuator`` ``"amb"``) or its TDB whirl
        (``"tdb"``) acting at the ``k``-th station of that kind, in the machine's order.

        >>> from ambcontact import presets
        >>> packed = pack_machine(presets.machine("rigid-body"), MachineRun())
        >>> int(packed.acting_at("tdb", 1).ip[ML.IP_WHIRL_TDB]), int(packed.ip[ML.IP_WHIRL_TDB])
        (1, -1)
        """
        if actuator not in _RECORDS:
            raise ParameterError("actuator", actuator, "amb or tdb")
        record = self._record(actuator, k)  # refuses an index outside the stations
        ip = self.ip.copy()
        if actuator == "amb":
            ip[ML.IP_AMBF_ROW] = ip[record + ML.IA_ACTUATOR_ROW]
        else:
            ip[ML.IP_WHIRL_TDB] = k
        return replace(self, ip=ip)

    def _record(self, kind: str, k: int) -> int:
        """Where in :attr:`ip` the record of the ``k``-th station of ``kind`` starts."""
        count, start, size, _ = _RECORDS[kind]
        if not 0 <= k < int(self.ip[count]):
            raise ParameterError(f"{kind} index", k, f"the index of one of the machine's "
                                 f"{kind.upper()} stations")
        return int(self.ip[start]) + k * size

    def model(self, p: np.ndarray | None = None) -> Model:
        """The model the integrator evaluates, ``p`` a working copy if given."""
        return machine_model(self.p if p is None else p, self.ip, self.matrices, self.scratch,
                             self.evaluation_kind)

    def diagnostics(self, p: np.ndarray, t: np.ndarray, y: np.ndarray) -> np.ndarray:
        """Every station's diagnostics (``ML.DA_*`` of each AMB, then ``ML.DT_*`` of each
        TDB) at the samples ``(t, y)`` with the inputs ``p``, fixed frame; a failed run's
        NaN states evaluated as zeros."""
        if not np.isfinite(y).all():  # nan_to_num copies: only where a run failed
            y = np.nan_to_num(y)
        d0 = int(self.ip[ML.IP_DIAG])
        return integration.scratch_samples(t, y, self.model(p.copy()), float(p[ML.P_SPEED]),
                                          self.n_contacts, d0, self.scratch.size - d0)

    @cached_property
    def evaluation_kind(self) -> str:
        """Which compiled evaluation :meth:`model` calls: ``"one-plane"`` for a machine of one
        plane (:mod:`ambcontact.physics.one_plane`), else ``"machine"``; the kind
        :func:`ambcontact.engine.core.prepare` compiles for it.

        >>> from ambcontact import presets
        >>> pack_machine(*presets.paper_machine("fig4")).evaluation_kind
        'one-plane'
        """
        return "one-plane" if is_one_plane(self.ip, self.matrices, self.p) else "machine"

    def integration_model(self, p: np.ndarray) -> Model:
        """The model for an integration with the inputs ``p``: on a copy of them that writes
        none of the output's diagnostics (``ML.P_DIAGNOSTICS``), which the samples get by
        evaluating again (``integration.scratch_samples``).

        >>> from ambcontact import presets
        >>> packed = pack_machine(presets.machine("rigid-body"), MachineRun())
        >>> quiet = packed.integration_model(packed.p).p
        >>> float(quiet[ML.P_DIAGNOSTICS]), float(packed.p[ML.P_DIAGNOSTICS])
        (0.0, 1.0)
        """
        quiet = p.copy()
        quiet[ML.P_DIAGNOSTICS] = 0.0
        return self.model(quiet)

    @property
    def frame(self) -> integrator.Frame:
        """The integrator's :class:`~ambcontact.engine.integrator.Frame` (the scalars are not
        turned)."""
        return integrator.Frame(float(self.p[ML.P_SPEED]), self.rotating, self.layout.turned)

    def tolerances(self, rtol: float) -> integrator.Tolerances:
        """The run's :class:`~ambcontact.engine.integrator.Tolerances`: events to
        ``1e-2 rtol`` of the smallest clearance; samples by the dense output up to
        :attr:`dense_limit` (each episode's peak force searched for between the step ends,
        crossing trials error-tested before location, the location safeguarded:
        ``docs/design.md#event-location``); the run's Runge-Kutta scheme
        (:func:`run_scheme`); events located on the interpolant first
        (:attr:`dense_events`)."""
        return integrator.Tolerances(rtol, self.atol, 1e-2 * rtol * self.event_tolerance_scale,
                                     self.dense_limit, scheme=self.scheme,
                                     dense_events=self.dense_events)

    @property
    def dense_events(self) -> bool:
        """Whether each event is located on the trial step's interpolant first: DOPRI5 in the
        fixed frame (:data:`DENSE_EVENTS_45_FIXED`)."""
        return (DENSE_EVENTS_45_FIXED and self.scheme == integrator.SCHEME_DOPRI5
                and not self.rotating)

    @property
    def dense_limit(self) -> float:
        """The largest ``|h lambda|`` of a step sampled by its dense output: none for DOPRI5
        in the fixed frame (:data:`DENSE_LIMIT_45_FIXED`); else :data:`DENSE_LIMIT` for a
        machine with derivative filters or general controllers (:data:`MISJUDGED_STATES`),
        the disk's ``engine.integrator.DENSE_LIMIT`` for one without.

        >>> from ambcontact import presets
        >>> pack_machine(presets.machine("rigid-body"), MachineRun()).dense_limit  # filters
        0.1
        >>> disk, run = presets.paper_machine("fig3")
        >>> pack_machine(disk, run).dense_limit
        2.0
        """
        if self.scheme == integrator.SCHEME_DOPRI5 and not self.rotating:
            return DENSE_LIMIT_45_FIXED
        if any(block.kind in MISJUDGED_STATES for block in self.layout.blocks):
            return DENSE_LIMIT
        return integrator.DENSE_LIMIT


def _station_rows(machine: Machine) -> tuple[np.ndarray, dict[tuple[str, int], int]]:
    """The maps ``B`` of every station stacked, and the first row of each ``(kind, index)``."""
    rotor = machine.rotor
    maps: list[np.ndarray] = []
    rows: dict[tuple[str, int], int] = {}
    n = len(rotor.dofs)

    def add(key: tuple[str, int], position: float) -> None:
        rows[key] = 4 * n + 2 * len(maps)
        maps.append(rotor.displacement_map(position))

    for k, amb in enumerate(machine.ambs):
        add(("actuator", k), amb.position)
        add(("sensor", k), amb.sensor_position)
    for k, tdb in enumerate(machine.tdbs):
        add(("tdb", k), tdb.position)
    for k, unb in enumerate(machine.unbalances):
        add(("unbalance", k), unb.position)
    return (np.vstack(maps) if maps else np.zeros((0, n))), rows


def _matrices(machine: Machine, station_maps: np.ndarray) -> np.ndarray:
    """``M^-1, C, G, K`` of the rotor (a rigid one's ``C`` and ``K`` are zero), each
    transposed, then the maps.

    Transposed, a matrix's column ``i`` is a contiguous row: the evaluation adds each
    column times one coordinate into every product at once, as vector arithmetic, in the
    same order as the product's row sums (the same bits; ``physics/rhs.py``).
    """
    rotor = machine.rotor
    return np.ascontiguousarray(np.vstack([np.linalg.inv(rotor.mass_matrix()).T,
                                           rotor.damping_matrix().T, rotor.gyroscopic_matrix().T,
                                           rotor.stiffness_matrix().T, station_maps]))


def effective_mass(rotor, position: float) -> float:
    """The rotor's mass seen at ``position`` along ``x``, ``1 / (b M^-1 b^T)`` (kg).

    ``b`` the first row of the map ``B(position)``: what an impact there
    moves (a rigid body's mass and tilt; a disk's mass).

    >>> from ambcontact.presets import machine
    >>> round(effective_mass(machine("rigid-body").rotor, 0.04), 2)
    11.53
    """
    b = rotor.displacement_map(position)[0]
    return float(1.0 / (b @ np.linalg.solve(rotor.mass_matrix(), b)))


def matrix_kind(matrix: np.ndarray) -> int:
    """``ML.KIND_ZERO``, ``KIND_DIAGONAL`` or ``KIND_DENSE``: which exact zeros ``matrix`` has.

    >>> matrix_kind(np.zeros((2, 2))), matrix_kind(np.eye(2)), matrix_kind(np.ones((2, 2)))
    (0, 1, 2)
    """
    if not np.any(matrix):
        return ML.KIND_ZERO
    return ML.KIND_DIAGONAL if not np.any(matrix - np.diag(np.diag(matrix))) else ML.KIND_DENSE


def _pack_params(machine: Machine, run: MachineRun, layout: StateLayout,
                 rows: dict[tuple[str, int], int]) -> tuple[np.ndarray, np.ndarray]:
    n_amb, n_tdb, n_unb = len(machine.ambs), len(machine.tdbs), len(machine.unbalances)
    n = layout.n_coordinates
    ctrls = machine.controllers
    records = (ML.N_HEADER + n_amb * ML.AMB_SIZE + n_tdb * ML.TDB_SIZE + n_unb * ML.UNB_SIZE
               + sum((c.n_states + c.n_inputs) ** 2 for c in ctrls))
    extra = (n if run.gravity.active else 0) + (2 * n if run.shock.active else 0)
    directions = sum(2 * t.balls for t in machine.tdbs if t.kind == "ball")
    p = np.zeros(records + extra + directions)
    ip = np.full(ML.N_IHEADER + n_amb * ML.IA_SIZE + n_tdb * ML.IT_SIZE + n_unb * ML.IU_SIZE
                 + sum(ML.IC_SIZE + c.n_inputs for c in ctrls), -1, dtype=np.int64)
    speed = machine.speed
    p[ML.P_SPEED] = speed
    p[ML.P_DIAGNOSTICS] = 1.0
    ip[ML.IP_N_Q], ip[ML.IP_N_STATES] = n, layout.size
    ip[ML.IP_N_AMB], ip[ML.IP_N_TDB], ip[ML.IP_N_UNB] = n_amb, n_tdb, n_unb
    ip[ML.IP_AMB_START] = ML.N_IHEADER
    ip[ML.IP_TDB_START] = ML.N_IHEADER + n_amb * ML.IA_SIZE
    ip[ML.IP_UNB_START] = ip[ML.IP_TDB_START] + n_tdb * ML.IT_SIZE
    ip[ML.IP_DIAG] = 2 * n
    po = ML.N_HEADER
    for k, amb in enumerate(machine.ambs):
        tau = amb.derivative_filter_time
        nonlinear = amb.model == "nonlinear"
        p[po:po + ML.A_FAIL_X] = (amb.force_displacement, amb.force_current,
                                  amb.proportional_gain, amb.integral_gain, amb.derivative_gain,
                                  1.0 / tau if tau > 0.0 else 0.0, amb.current_limit,
                                  amb.magnet_constant if nonlinear else 0.0,
                                  amb.bias_current if nonlinear else 0.0, amb.air_gap,
                                  math.cos(math.radians(amb.pole_angle_deg)))
        p[po + ML.A_FAIL_X] = float(run.failure.fails(amb.name, "x"))
        p[po + ML.A_FAIL_Y] = float(run.failure.fails(amb.name, "y"))
        rec = ip[ML.IP_AMB_START] + k * ML.IA_SIZE
        ip[rec:rec + ML.IA_SIZE] = (po, rows[("actuator", k)], rows[("sensor", k)],
                                    layout.offset(f"{amb.name}:integral"),
                                    layout.offset(f"{amb.name}:filter"),
                                    ML.AMB_NONLINEAR if nonlinear else ML.AMB_LINEAR,
                                    1 if machine.controller_of(amb.name)[0] >= 0 else -1)
        po += ML.AMB_SIZE
    at = records + extra  # the ball sets' directions, after gravity and the shock
    for k, tdb in enumerate(machine.tdbs):
        p[po:po + ML.T_RACE_RADIUS] = (tdb.clearance,
                                       0.0 if tdb.rigid else 1.0 / tdb.ring_mass,
                                       tdb.mount_stiffness, tdb.mount_damping,
                                       tdb.contact_stiffness, tdb.contact_damping,
                                       tdb.friction_coefficient, tdb.slip_regularisation,
                                       tdb.journal_radius)
        balls_at = -1
        if tdb.kind == "ball":
            balls = tdb.ball_set()
            p[po + ML.T_RACE_RADIUS:po + ML.T_RACE_DRAG_MODEL] = (
                tdb.race_radius, 1.0 / tdb.race_inertia, tdb.race_viscous_drag,
                tdb.race_coulomb_drag, balls.stiffness_constant, tdb.balls,
                tdb.bearing_clearance / 2.0, balls.cage_ratio,
                ball_damping(tdb, effective_mass(machine.rotor, tdb.position)))
            if tdb.race_drag_model == "palmgren":
                p[po + ML.T_RACE_DRAG_MODEL:po + ML.TDB_SIZE] = (
                    ML.RACE_DRAG_PALMGREN, tdb.pitch_diameter, tdb.palmgren_viscous_factor,
                    tdb.palmgren_viscosity, tdb.palmgren_z, tdb.palmgren_y,
                    balls.static_load_rating)
            angles = 2.0 * math.pi * np.arange(tdb.balls) / tdb.balls
            p[at:at + 2 * tdb.balls] = np.column_stack((np.cos(angles), np.sin(angles))).ravel()
            balls_at, at = at, at + 2 * tdb.balls
        rec = ip[ML.IP_TDB_START] + k * ML.IT_SIZE
        ip[rec:rec + ML.IT_SIZE] = (po, rows[("tdb", k)], layout.offset(f"{tdb.name}:ring"),
                                    _LAWS[tdb.contact_law], layout.offset(f"{tdb.name}:heat"),
                                    layout.offset(f"{tdb.name}:race"), balls_at)
        po += ML.TDB_SIZE
    for k, unb in enumerate(machine.unbalances):
        phase = math.radians(unb.phase_deg)
        p[po:po + ML.UNB_SIZE] = (unb.magnitude * speed**2, math.cos(phase), math.sin(phase),
                                  unb.magnitude, unb.on_time)
        rec = ip[ML.IP_UNB_START] + k * ML.IU_SIZE
        ip[rec:rec + ML.IU_SIZE] = (po, rows[("unbalance", k)])
        po += ML.UNB_SIZE
    _pack_controllers(machine, layout, p, ip, po)
    force = run.amb_force
    if force.amplitude > 0.0:
        k = [a.name for a in machine.ambs].index(force.station)
        ip[ML.IP_AMBF_ROW] = rows[("actuator", k)]
        phase = math.radians(force.phase_deg)
        p[ML.P_AMBF_AMP], p[ML.P_AMBF_COS], p[ML.P_AMBF_SIN] = (force.amplitude,
                                                                math.cos(phase), math.sin(phase))
        p[ML.P_AMBF_START], p[ML.P_AMBF_TIME] = force.ramp_start, force.ramp_time
    whirl = run.tdb_whirl
    if whirl.radius > 0.0:
        ip[ML.IP_WHIRL_TDB] = [t.name for t in machine.tdbs].index(whirl.station)
        phase = math.radians(whirl.phase_deg)
        p[ML.P_WHIRL_RADIUS], p[ML.P_WHIRL_COS], p[ML.P_WHIRL_SIN] = (whirl.radius,
                                                                      math.cos(phase),
                                                                      math.sin(phase))
        p[ML.P_WHIRL_START], p[ML.P_WHIRL_TIME] = whirl.ramp_start, whirl.ramp_time
    _pack_drop(machine, run, layout, p, ip, records)
    return p, ip


def _pack_controllers(machine: Machine, layout: StateLayout, p: np.ndarray, ip: np.ndarray,
                      po: int) -> None:
    """Each general controller's ``A, B, C, D`` into ``p`` from ``po``, its record and the
    indices of its AMBs at the end of ``ip``."""
    ctrls = machine.controllers
    ip[ML.IP_N_CTRL] = len(ctrls)
    ip[ML.IP_CTRL_START] = ip[ML.IP_UNB_START] + len(machine.unbalances) * ML.IU_SIZE
    amb_index = {a.name: k for k, a in enumerate(machine.ambs)}
    ka = ip[ML.IP_CTRL_START] + len(ctrls) * ML.IC_SIZE
    for c, ctrl in enumerate(ctrls):
        flat = np.concatenate([m.ravel() for m in ctrl.matrices()])
        p[po:po + flat.size] = flat
        rec = ip[ML.IP_CTRL_START] + c * ML.IC_SIZE
        ip[rec:rec + ML.IC_SIZE] = (po, layout.offset(f"{ctrl.name}:states"), ctrl.n_states,
                                    ctrl.n_inputs, ka)
        ip[ka:ka + ctrl.n_inputs] = [amb_index[name] for name in ctrl.ambs]
        po += flat.size
        ka += ctrl.n_inputs


def _pack_drop(machine: Machine, run: MachineRun, layout: StateLayout, p: np.ndarray,
               ip: np.ndarray, records: int) -> None:
    """The failure, the free spin, gravity and a base shock (``docs/design.md#rotor-drop``)."""
    n = layout.n_coordinates
    failure, spin = run.failure, run.spin
    t_f = failure.time if failure.active else math.inf
    p[ML.P_FAIL_TIME] = t_f
    p[ML.P_FAIL_RATE] = 2.0 / failure.decay_time if failure.decay_time > 0.0 else -1.0
    p[ML.P_RESTART_TIME] = failure.restart_at if failure.active and failure.restarts else math.inf
    p[ML.P_FAIL_MODE] = {"power": ML.FAIL_POWER, "controller": ML.FAIL_CONTROLLER,
                         "sensor": ML.FAIL_SENSOR, "controller-frozen": ML.FAIL_FROZEN,
                         "sensor-stuck": ML.FAIL_STUCK}[failure.mode]
    p[ML.P_SOFT_START] = failure.soft_start
    ip[ML.IP_SPIN] = layout.offset("spin")
    ip[ML.IP_AUDIT] = layout.offset("audit")
    if spin.free:
        p[ML.P_DRIVE_TORQUE] = spin.drive_torque
        p[ML.P_DRIVE_OFF] = t_f if spin.drive_until_failure else math.inf
        p[ML.P_DRAG] = spin.drag
        p[ML.P_DRAG_CONSTANT] = spin.drag_constant
        p[ML.P_DRAG_SMOOTHING] = spin.drag_smoothing
        p[ML.P_DRAG_QUADRATIC] = spin.drag_quadratic
        p[ML.P_INV_POLAR] = 1.0 / machine.rotor.polar_inertia
    k = records
    if run.gravity.active:
        ip[ML.IP_GRAVITY] = k
        p[k:k + n] = gravity_force(machine, run.gravity.acceleration)
        k += n
    shock = run.shock
    if shock.active:
        # in the base's frame the rotor feels -M T a: the forces of unit accelerations
        ip[ML.IP_SHOCK] = k
        p[k:k + n] = -gravity_force(machine, (1.0, 0.0))
        p[k + n:k + 2 * n] = -gravity_force(machine, (0.0, 1.0))
        p[ML.P_SHOCK_START], p[ML.P_SHOCK_DURATION] = shock.start, shock.duration
        p[ML.P_SHOCK_AX], p[ML.P_SHOCK_AY] = shock.peak_acceleration


def gravity_force(machine: Machine, acceleration: tuple[float, float]) -> np.ndarray:
    """The generalised force of a uniform acceleration of the rotor, ``M T g``.

    ``T`` maps a translation ``(x, y)`` of the whole rotor to its coordinates.

    >>> from ambcontact.presets import machine
    >>> gravity_force(machine("rigid-body"), (0.0, -9.81)).round(1).tolist()
    [0.0, -362.9, 0.0, 0.0]
    """
    rotor = machine.rotor
    return rotor.mass_matrix() @ rotor.translation_map() @ np.asarray(acceleration, float)


#: The largest step resolves the closed-loop modes up to this multiple of the top speed
#: (:func:`step_frequency`).
STEP_MODES_FACTOR = 3.0


def fastest_frequency(machine: Machine, frequencies: np.ndarray | None = None) -> float:
    """The larger of the speed and the fastest oscillating closed-loop mode (rad/s).

    ``frequencies``: the closed loop's ``|Im lambda|`` if already at hand.
    """
    freq = _closed_loop_frequencies(machine) if frequencies is None else frequencies
    return max(machine.speed, float(np.max(freq)))


def _closed_loop_frequencies(machine: Machine) -> np.ndarray:
    return np.abs(closed_loop_eigenvalues(machine).imag)


def step_frequency(machine: Machine, frequencies: np.ndarray | None = None) -> float:
    """The frequency the largest step resolves, an eighth of its period (rad/s).

    The larger of the speed and the fastest oscillating closed-loop mode up to
    ``STEP_MODES_FACTOR`` times the top speed. A shaft's modes above that (its
    high bending modes, a reduction's static corrections at thousands of
    rad/s) are driven only by impacts, where the error control sets the step;
    bounding the step by their periods made a flexible machine's drop take
    steps of 9 us throughout. A rigid machine's modes all lie below it.
    """
    freq = _closed_loop_frequencies(machine) if frequencies is None else frequencies
    low = freq[freq <= STEP_MODES_FACTOR * machine.max_speed]
    return max(machine.speed, float(np.max(low)) if low.size else 0.0)


def _scales(machine: Machine, layout: StateLayout, station_maps: np.ndarray,
            fastest: float) -> np.ndarray:
    """A characteristic size of each state: the absolute tolerance is ``rtol`` times it.

    A coordinate's size is the value that moves the station it moves most
    by the smallest clearance; rates scale with ``fastest``, PID integrals
    with ``1 / fastest``; filters and rings like positions at a station;
    dissipated energies with the rotor's kinetic energy whirling at the
    clearance.
    """
    c = min((t.clearance for t in machine.tdbs), default=machine.ambs[0].air_gap
            if machine.ambs else 1e-3)
    reach = np.max(np.abs(station_maps), axis=0) if station_maps.size else np.zeros(0)
    q_scale = np.array([c / r if r > 0.0 else c for r in reach]) if reach.size else np.full(
        layout.n_coordinates, c)
    scale = np.empty(layout.size)
    for block in layout.blocks:
        sl = slice(block.start, block.stop)
        if block.kind == "position":
            scale[sl] = q_scale
        elif block.kind == "velocity":
            scale[sl] = q_scale * fastest
        elif block.kind == "integral":
            scale[sl] = c / fastest
        elif block.kind == "filter":
            scale[sl] = c
        elif block.kind == "controller":
            scale[sl] = c * _controller_reach(machine, block.name, fastest)
        elif block.kind in ("energy", "audit"):
            # the rotor's kinetic energy whirling at the clearance
            scale[sl] = machine.rotor.mass * (machine.speed * c) ** 2
        elif block.kind == "race":
            # the race speed to the journal's speed carried over to the bore; the cage to a
            # radian
            tdb = next(t for t in machine.tdbs if block.name == f"{t.name}:race")
            scale[sl] = (machine.speed * tdb.journal_radius / tdb.race_radius, 1.0)
        elif block.kind == "spin":
            # the key mark's angle to a radian, the speed to the running speed
            scale[sl] = (1.0, machine.speed)
        else:  # ring: x, y, vx, vy
            scale[sl] = (c, c, c * fastest, c * fastest)
    return scale


def _controller_reach(machine: Machine, block: str, fastest: float) -> np.ndarray:
    """The largest response of each of a controller's states to a unit input, over the
    machine's frequencies (``fastest / 100`` to ``fastest``): its size per metre sensed."""
    ctrl = next(c for c in machine.controllers if block == f"{c.name}:states")
    a, b, _, _ = ctrl.matrices()
    reach = np.zeros(ctrl.n_states)
    for omega in fastest * np.logspace(-2.0, 0.0, 9):
        try:
            x = np.linalg.solve(1j * omega * np.eye(ctrl.n_states) - a, b)
        except np.linalg.LinAlgError:
            continue
        reach = np.maximum(reach, np.max(np.abs(x), axis=1))
    reach[reach == 0.0] = 1.0
    return np.repeat(reach, 2)             # (z_j on x, z_j on y)


def _check_carries_weight(machine: Machine, q: np.ndarray) -> None:
    """Refuse AMBs whose levitated rest under gravity lies beyond an air gap."""
    for k, amb in enumerate(machine.ambs):
        sag = float(np.linalg.norm(machine.rotor.displacement_map(amb.position) @ q))
        if not sag < amb.air_gap:
            raise ParameterError(
                f"amb[{k}]", amb.name,
                f"gains that carry the rotor's weight: at rest under gravity it would sit "
                f"{sag:.3g} m off-centre there, beyond the {amb.air_gap:g} m air gap (net "
                f"stiffness k_i k_p - k_s = "
                f"{amb.force_current * amb.proportional_gain - amb.force_displacement:.3g} N/m "
                "without integral action)")


def levitated_under_gravity(machine: Machine, layout: StateLayout,
                            acceleration: tuple[float, float]) -> np.ndarray:
    """The rest state of the levitated machine under gravity: rotor and controller states.

    The fixed point of the closed loop linearised at the centre
    (:func:`~.linear.linear_system`); with integral action the sensors read
    zero there, where the nonlinear AMB's force is linear in its current, so
    it is the nonlinear machine's rest too. Zeros if the loop cannot hold a
    rest (no AMB). Refuses (:class:`ParameterError`) gains whose rest lies
    beyond an AMB's air gap: they cannot carry the weight.
    """
    y = np.zeros(layout.size)
    if not machine.ambs:
        return y
    system = linear_system(machine)
    n = system.n_coordinates
    rotor = machine.rotor
    rate = np.zeros(system.matrix.shape[0])
    rate[n:2 * n] = np.linalg.solve(rotor.mass_matrix(), gravity_force(machine, acceleration))
    try:
        rest = np.linalg.solve(system.matrix, -rate)
    except np.linalg.LinAlgError:
        rest = np.full(rate.size, np.inf)
    _check_carries_weight(machine, rest[:n])
    names = layout.names
    for name, value in zip(system.states, rest, strict=True):
        y[names.index(name)] = value
    return y


def _initial_state(machine: Machine, run: MachineRun, layout: StateLayout) -> np.ndarray:
    """The rotor as given, controller integrals zero, filters settled, rings on their bases.

    Under gravity the rotor and its controllers start from their levitated rest
    (:func:`levitated_under_gravity`), ``run.initial`` added to it. A free
    spin starts at the running speed, the key mark at ``x``. A whirl stepped
    in at ``t = 0`` starts its ring on the moving base, as the disk's does;
    ``run.initial`` may move one ring from there.
    """
    y0 = np.zeros(layout.size)
    if run.gravity.active:
        y0 = levitated_under_gravity(machine, layout, run.gravity.acceleration)
    whirl = run.tdb_whirl
    if whirl.radius > 0.0 and whirl.ramp_time == 0.0 and whirl.ramp_start <= 0.0:
        k = layout.offset(f"{whirl.station}:ring")
        if k >= 0:
            base = whirl.radius * np.exp(1j * np.radians(whirl.phase_deg))
            velocity = 1j * machine.speed * base
            y0[k:k + 4] = base.real, base.imag, velocity.real, velocity.imag
    initial = run.initial
    if initial.ring_moved:
        k = layout.offset(f"{initial.ring_station}:ring")
        y0[k:k + 2] += initial.ring_offset
        y0[k + 2:k + 4] += initial.ring_velocity
    q, dq = initial.coordinates(machine.rotor)
    n = layout.n_coordinates
    y0[:n] += q
    y0[n:2 * n] += dq
    for amb in machine.ambs:
        k = layout.offset(f"{amb.name}:filter")
        if k >= 0:
            y0[k:k + 2] = machine.rotor.displacement_map(amb.sensor_position) @ y0[:n]
    k = layout.offset("spin")
    if k >= 0:
        y0[k + 1] = machine.speed
    return y0


def _breakpoints(machine: Machine, run: MachineRun) -> np.ndarray:
    """Times where an input jumps or kinks: the integrator stops on each."""
    times = [unb.on_time for unb in machine.unbalances]
    for inp, size in ((run.amb_force, run.amb_force.amplitude),
                      (run.tdb_whirl, run.tdb_whirl.radius)):
        if size > 0.0:
            times += [inp.ramp_start, inp.ramp_start + inp.ramp_time]
    if run.shock.active:
        times += [run.shock.start, run.shock.start + run.shock.duration]
    failure = run.failure
    if failure.active:
        times.append(failure.time)
        if failure.restarts:
            times += [failure.restart_at, failure.restart_at + failure.soft_start]
    return np.array(sorted({t for t in times if 0.0 < t < run.solver.t_end}), dtype=float)


def pack_machine(machine: Machine, run: MachineRun, *, check_cost: bool = True) -> PackedMachine:
    """Everything the compiled core needs to run ``machine`` as ``run`` says.

    Refuses a start outside a clearance or an air gap and, with ``check_cost``, a run of
    disproportionate cost (:mod:`.run_checks`).

    Examples
    --------
    >>> from ambcontact.presets import machine
    >>> packed = pack_machine(machine("rigid-body"), MachineRun())
    >>> packed.n_contacts, packed.y0.size
    (2, 33)
    """
    run.check_against(machine)
    layout = state_layout(machine, free_spin=run.spin.free)
    station_maps, rows = _station_rows(machine)
    p, ip = _pack_params(machine, run, layout, rows)
    matrices = _matrices(machine, station_maps)
    n = layout.n_coordinates
    for k, slot in enumerate((ML.IP_KIND_MINV, ML.IP_KIND_C, ML.IP_KIND_G, ML.IP_KIND_K)):
        ip[slot] = matrix_kind(matrices[k * n:(k + 1) * n])
    eigenvalues = closed_loop_eigenvalues(machine)         # one eigenvalue problem for all
    frequencies = np.abs(eigenvalues.imag)
    fastest = fastest_frequency(machine, frequencies)
    n_diag = len(machine.ambs) * ML.N_DA + len(machine.tdbs) * ML.N_DT
    y0 = _initial_state(machine, run, layout)
    check_start(machine, run, layout, y0)
    max_step = 2.0 * math.pi / step_frequency(machine, frequencies) / 8.0
    if check_cost:
        check_run_cost(machine, run, max_step, eigenvalues)
    return PackedMachine(
        p=p, ip=ip, matrices=matrices,
        # the generalised forces, the rotor's rows, the diagnostics, the products' work
        scratch=np.zeros(5 * layout.n_coordinates + n_diag), y0=y0,
        atol=run.solver.rtol * _scales(machine, layout, station_maps, fastest),
        breakpoints=_breakpoints(machine, run),
        max_step=max_step,
        layout=layout,
        # a free spin has no synchronous fixed point to turn with (docs/design.md#rotor-drop)
        rotating=run.solver.frame == "rotating" and not run.spin.free,
        event_tolerance_scale=min((t.clearance for t in machine.tdbs), default=1.0),
        scheme=run_scheme(machine, run))


def run_scheme(machine: Machine, run: MachineRun) -> int:
    """The integrator's scheme for ``run``: ``solver.scheme``, or for ``auto`` DOPRI5 when
    the spin is free (a drop) and every TDB is damped (its contact, or a ball TDB's ball
    set: ``TDBStation.damped``), else DOP853.

    DOPRI5 takes fewer evaluations on a drop at every tolerance measured
    (``docs/design.md#rolling-element-tdb``), but its stability region
    leaves the imaginary axis at ``|h lambda|`` 0.9: an undamped contact's
    mode at the largest step rings there (a rotor resting on undamped TDBs:
    its force off by 1.4e-5 at rtol 1e-9, against 1.2e-10 with DOP853,
    whose region holds the axis past 3).

    Examples
    --------
    >>> from ambcontact.machine import MachineRun, Spin
    >>> from ambcontact.presets import machine
    >>> drop = MachineRun(spin=Spin(free=True))
    >>> run_scheme(machine("rigid-body-ball"), drop) == integrator.SCHEME_DOPRI5
    True
    >>> run_scheme(machine("rigid-body"), drop) == integrator.SCHEME_DOP853  # undamped TDBs
    True
    >>> run_scheme(machine("rigid-body-ball"), MachineRun()) == integrator.SCHEME_DOP853
    True
    """
    name = run.solver.scheme
    if name == "auto":
        damped = bool(machine.tdbs) and all(t.damped for t in machine.tdbs)
        name = "DOPRI5" if run.spin.free and damped else "DOP853"
    return integrator.SCHEMES[name]
