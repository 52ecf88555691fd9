"""Transient runs of a whole machine: any number of AMB and TDB planes, events per plane.

:func:`simulate_machine` packs the machine (:mod:`ambcontact.machine.packing`), checks that
its AMBs levitate it, and integrates it with the engine's compiled
integrator (the same one as the disk's: each TDB plane is a contact
whose onset and loss are located as events). The
:class:`MachineResult` holds each TDB plane's trace and episodes and each
AMB's force and currents.

Frames (``docs/design.md#whole-machines``): results are in the fixed
frame; ``rotating_position`` and the JSON summary use the key-mark frame
``w = z e^{-i Omega t}``.

>>> from ambcontact.presets import machine
>>> from ambcontact.machine.run import MachineRun
>>> from ambcontact.engine.model import Solver
>>> r = simulate_machine(machine("rigid-body"), MachineRun(solver=Solver(t_end=0.05)))
>>> r.status.ok, [t.name for t in r.tdbs], r.in_contact_at_end
(True, ['nde-tdb', 'de-tdb'], False)
"""

from __future__ import annotations

import logging
import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field, replace

import numpy as np

from ..engine import core, integration, integrator
from ..engine.checkpoint import input_starts
from ..engine.result import ContactEpisode, SolverStats, Status
from ..engine.runs import RunState, episodes, in_segments, start_state, steps_left, uniform_grid
from ..errors import Interrupted, ParameterError
from ..physics import layout as ML
from .checkpoint import MachineCheckpoint, continued_run
from .layout import StateLayout
from .machine import Machine
from .modes import check_levitation
from .packing import PackedMachine, pack_machine, run_scheme
from .run import MachineRun

log = logging.getLogger(__name__)


@dataclass(frozen=True, eq=False)
class TDBTrace:
    """One TDB plane over the run (fixed frame, SI; one value per sample).

    Attributes
    ----------
    name : str
    position : ndarray of complex
        Rotor centre at the TDB's plane, ``x + i y`` (m).
    ring_position : ndarray of complex
        Centre of the TDB ring (a rigid ring: its base) (m).
    base_position : ndarray of complex
        The TDB's base (housing): 0, or a TDB whirl (m).
    penetration, normal_force, friction_force, slip : ndarray
        ``|z - z_B| - c_r`` (m), normal and friction force (N), slip speed (m/s).
    contact_force : ndarray of complex
        Contact force on the rotor (N).
    episodes : tuple of ContactEpisode
        Uninterrupted contacts at this plane, from the located events.
    friction_power : ndarray
        Power the contact's friction dissipates, ``-f_t v_slip >= 0`` (W), and
        for a ball TDB its race's drag too.
    dissipated_energy : ndarray
        Energy the friction (and a race's drag) has dissipated since ``t = 0``
        (J): the heat into the TDB and the journal, integrated as a state of
        the run.
    race_speed : ndarray
        Spin speed of a ball TDB's inner race (rad/s); 0 for a bushing.
    """

    name: str
    position: np.ndarray
    ring_position: np.ndarray
    base_position: np.ndarray
    penetration: np.ndarray
    normal_force: np.ndarray
    friction_force: np.ndarray
    slip: np.ndarray
    contact_force: np.ndarray
    episodes: tuple[ContactEpisode, ...]
    friction_power: np.ndarray
    dissipated_energy: np.ndarray
    race_speed: np.ndarray

    @property
    def in_contact_at_end(self) -> bool:
        return bool(self.episodes) and self.episodes[-1].end is None


@dataclass(frozen=True, eq=False)
class MachineResult:
    """A machine's run: its states, each TDB plane and each AMB over the samples.

    ``amb_force`` (complex, N) and ``amb_current`` (control currents ``(i_x,
    i_y)`` after the amplifier limit, A) are by AMB name; ``coil_currents``
    holds ``(i_x+, i_x-, i_y+, i_y-)`` of each nonlinear AMB.
    """

    machine: Machine
    run: MachineRun
    status: Status
    t_final: float
    t: np.ndarray
    states: np.ndarray
    layout: StateLayout
    tdbs: tuple[TDBTrace, ...]
    amb_force: dict[str, np.ndarray]
    amb_current: dict[str, np.ndarray]
    coil_currents: dict[str, np.ndarray]
    stats: SolverStats
    final_state: np.ndarray = field(repr=False)

    @property
    def revolution(self) -> float:
        """Period of one revolution at the running speed (s)."""
        return 2.0 * math.pi / self.machine.speed

    @property
    def free_spin(self) -> bool:
        """Whether the spin speed is a state (:class:`~.drop.Spin`)."""
        return self.layout.offset("spin") >= 0

    @property
    def integration_frame(self) -> str:
        """The frame the integrator worked in: a free spin's is always ``"fixed"``."""
        return "fixed" if self.free_spin else self.run.solver.frame

    @property
    def integration_scheme(self) -> str:
        """The Runge-Kutta scheme the integrator used: ``solver.scheme``, ``auto`` resolved
        (:func:`~.packing.run_scheme`)."""
        return integrator.scheme_name(run_scheme(self.machine, self.run))

    @property
    def speed(self) -> np.ndarray:
        """The spin speed at each sample (rad/s): the state of a free spin, else constant."""
        k = self.layout.offset("spin")
        return self.states[:, k + 1].copy() if k >= 0 else np.full(self.t.size,
                                                                   self.machine.speed)

    @property
    def key_mark_angle(self) -> np.ndarray:
        """The key mark's angle from ``x`` at each sample (rad): ``phi``, or ``Omega t``."""
        k = self.layout.offset("spin")
        return self.states[:, k].copy() if k >= 0 else self.machine.speed * self.t

    @property
    def coordinates(self) -> np.ndarray:
        """The rotor's coordinates ``q`` at each sample, shape ``(samples, n)``."""
        return self.states[:, : self.layout.n_coordinates]

    def tdb(self, name: str) -> TDBTrace:
        """The trace of the TDB called ``name``."""
        for trace in self.tdbs:
            if trace.name == name:
                return trace
        raise KeyError(f"no TDB named {name!r}: " + ", ".join(t.name for t in self.tdbs))

    def rotating(self, values: np.ndarray) -> np.ndarray:
        """``values`` (complex, fixed frame) in the key-mark frame, ``w = z e^{-i phi}``
        (``phi = Omega t`` at a held speed)."""
        return values * np.exp(-1j * self.key_mark_angle)

    @property
    def in_contact_at_end(self) -> bool:
        """Whether any TDB plane is in contact at the end."""
        return any(t.in_contact_at_end for t in self.tdbs)

    def last_revolutions(self, n: int = 10) -> np.ndarray:
        """Boolean mask of the samples in the last ``n`` revolutions before ``t_final``."""
        return (self.t >= self.t_final - n * self.revolution) & (self.t <= self.t_final)


def advance(packed: PackedMachine, p: np.ndarray, now: RunState, t_end: float,
            run: MachineRun, t_out: np.ndarray,
            progress: Callable[[float], None] | None = None) -> integration.Segment:
    """Integrate the machine with inputs ``p`` from where ``now`` stopped to ``t_end`` (on a
    copy of ``p``: the integrator's segment starts are not written back); ``progress`` is
    called with the time reached."""
    solver = run.solver
    return integration.integrate(now.t_final, t_end, now.y_final, now.step, now.in_contact,
                                now.peak, packed.integration_model(p), packed.frame,
                                packed.tolerances(solver.rtol), packed.max_step,
                                steps_left(solver.max_steps, now), t_out, packed.breakpoints,
                                progress)


def output_times(machine: Machine, run: MachineRun) -> np.ndarray:
    """Uniform output grid from 0 to ``t_end``, ``samples_per_revolution`` a revolution."""
    return uniform_grid(machine.speed, run.solver.samples_per_revolution, run.solver.t_end)


def _integrate(packed: PackedMachine, p: np.ndarray, run: MachineRun, t_out: np.ndarray,
               progress: Callable[[float], None] | None, machine: Machine,
               begun: RunState | None = None) -> RunState:
    """Integrate in parts split where the run acts on the state: at a failure that holds a
    value (a frozen controller, a stuck sensor), at a restart. ``p`` is the working copy of
    the inputs (the held values are written into it); ``begun``, the run so far (a
    checkpoint's, :mod:`ambcontact.machine.checkpoint`), to continue instead of starting
    at ``t = 0``."""
    solver = run.solver
    state = begun if begun is not None else start_state(
        packed.y0, packed.model(), packed.frame, packed.n_contacts, solver.rtol, packed.atol,
        packed.max_step)

    def step(now: RunState, t: float, out: np.ndarray, tick) -> integration.Segment:
        return advance(packed, p, now, t, run, out, tick)

    failure, t_end = run.failure, solver.t_end
    stops = []
    if failure.holds and failure.time < t_end:
        stops.append((failure.time, lambda y: _hold_at_failure(packed, p, run, y)))
    if failure.active and failure.restarts and failure.restart_at < t_end:
        # the controller re-engages from zero
        stops.append((failure.restart_at, lambda y: _reset_integrals(packed, run, y, machine)))
    for t_stop, act in stops:
        if t_stop > state.t_final:
            done = state.t_final / t_end
            part = None if progress is None else (
                lambda f, a=done, b=t_stop / t_end: progress(a + f * (b - a)))
            state = in_segments(state, t_out[t_out <= t_stop], t_stop, part, step)
        if state.status != integrator.ST_SUCCESS:
            return state
        state = replace(state, y_final=act(state.y_final))
    return in_segments(state, t_out, t_end, progress, step)


def _hold_at_failure(packed: PackedMachine, p: np.ndarray, run: MachineRun,
                     y: np.ndarray) -> np.ndarray:
    """Write into ``p`` what the failed axes hold from ``t_f`` on: the controller's current
    (frozen) or the sensor's reading (stuck) in the state ``y`` at ``t_f``, just before."""
    before = p.copy()
    before[ML.P_SEGMENT_START] = -math.inf          # the failure not yet acting
    integration.evaluate_fixed(run.failure.time, y, packed.model(before), float(p[ML.P_SPEED]),
                              packed.n_contacts)
    frozen = run.failure.mode == "controller-frozen"
    d0 = int(packed.ip[ML.IP_DIAG])
    for a in range(int(packed.ip[ML.IP_N_AMB])):
        d = d0 + a * ML.N_DA
        held = (ML.DA_IX, ML.DA_IY) if frozen else (ML.DA_SX, ML.DA_SY)
        packed.set_station(p, "amb", a, "held_x", packed.scratch[d + held[0]])
        packed.set_station(p, "amb", a, "held_y", packed.scratch[d + held[1]])
    return y


def _reset_integrals(packed: PackedMachine, run: MachineRun, y: np.ndarray,
                     machine: Machine) -> np.ndarray:
    """``y`` with the PID integral of every failed AMB axis at zero, and the states of a
    general controller on an axis where one of its AMBs failed (a restarted controller)."""
    y = y.copy()
    controllers = {f"{c.name}:states": c for c in machine.controllers}
    for block in packed.layout.blocks:
        if block.kind == "integral":              # named "AMB:integral", (int_x, int_y)
            amb = block.name.removesuffix(":integral")
            for axis, name in enumerate("xy"):
                if run.failure.fails(amb, name):
                    y[block.start + axis] = 0.0
        elif block.kind == "controller":          # pairs (z_j on x, z_j on y)
            ctrl = controllers[block.name]
            for axis, name in enumerate("xy"):
                if any(run.failure.fails(amb, name) for amb in ctrl.ambs):
                    y[block.start + axis:block.stop:2] = 0.0
    return y


def traces(machine: Machine, layout: StateLayout, state: RunState, diag: np.ndarray
           ) -> tuple[tuple[TDBTrace, ...], dict, dict, dict]:
    """Split the diagnostics into each TDB's trace and each AMB's force and currents."""
    n_amb = len(machine.ambs)
    heat = {t.name: layout.offset(f"{t.name}:heat") for t in machine.tdbs}
    forces, currents, coils = {}, {}, {}
    for a, amb in enumerate(machine.ambs):
        d = diag[:, a * ML.N_DA:(a + 1) * ML.N_DA]
        forces[amb.name] = d[:, ML.DA_FX] + 1j * d[:, ML.DA_FY]
        currents[amb.name] = d[:, [ML.DA_IX, ML.DA_IY]].copy()
        if amb.model == "nonlinear":
            coils[amb.name] = d[:, ML.DA_I_XP:ML.DA_I_YM + 1].copy()
    traces = []
    for k, tdb in enumerate(machine.tdbs):
        start = n_amb * ML.N_DA + k * ML.N_DT
        d = diag[:, start:start + ML.N_DT]
        traces.append(TDBTrace(
            name=tdb.name, position=d[:, ML.DT_X] + 1j * d[:, ML.DT_Y],
            ring_position=d[:, ML.DT_RING_X] + 1j * d[:, ML.DT_RING_Y],
            base_position=d[:, ML.DT_BASE_X] + 1j * d[:, ML.DT_BASE_Y],
            penetration=d[:, ML.DT_PENETRATION].copy(), normal_force=d[:, ML.DT_NORMAL].copy(),
            friction_force=d[:, ML.DT_FRICTION].copy(), slip=d[:, ML.DT_SLIP].copy(),
            contact_force=d[:, ML.DT_FX] + 1j * d[:, ML.DT_FY],
            episodes=episodes(state, k), friction_power=d[:, ML.DT_POWER].copy(),
            dissipated_energy=state.y_out[:, heat[tdb.name]].copy(),
            race_speed=_race_speed(layout, state.y_out, tdb.name)))
    return tuple(traces), forces, currents, coils


def _race_speed(layout: StateLayout, y: np.ndarray, name: str) -> np.ndarray:
    k = layout.offset(f"{name}:race")
    return y[:, k].copy() if k >= 0 else np.zeros(y.shape[0])


def _checked_start(start, packed: PackedMachine) -> np.ndarray:
    y = np.asarray(start, dtype=float)
    if y.shape != (packed.layout.size,) or not np.all(np.isfinite(y)):
        raise ParameterError("start", f"an array of shape {y.shape}",
                             f"{packed.layout.size} finite states in the order "
                             f"{', '.join(packed.layout.names)}")
    return y.copy()


def simulate_machine(machine: Machine, run: MachineRun | None = None, *,
                     progress: Callable[[float], None] | None = None,
                     start: np.ndarray | MachineCheckpoint | None = None) -> MachineResult:
    """Simulate ``machine`` as ``run`` says (default: 0.5 s from the centre, at rest).

    Refuses, with a :class:`~ambcontact.errors.ParameterError`, a run that
    does not fit the machine and AMB gains that do not levitate it
    (:func:`~ambcontact.machine.check_levitation`). ``progress``, if
    given, is called with the fraction done, at most 200 times. ``start``,
    if given, is the whole state at ``t = 0`` (fixed frame, the order of
    :func:`~ambcontact.machine.layout.state_layout`) in place of
    ``run.initial``: e.g. a steady rub of the theory, to run from it; or a
    :class:`~ambcontact.machine.checkpoint.MachineCheckpoint` of the run's own history, to
    continue from (the same result as the whole run, to the bit).
    """
    run = MachineRun() if run is None else run
    if not isinstance(machine, Machine):
        raise TypeError(f"simulate_machine() takes a Machine, not {type(machine).__name__}")
    check_levitation(machine)
    packed = pack_machine(machine, run)
    begun = None
    if isinstance(start, MachineCheckpoint):
        begun = continued_run(machine, run, start)
    elif start is not None:
        packed = replace(packed, y0=_checked_start(start, packed))
    t_out = output_times(machine, run)
    core.prepare(packed.evaluation_kind)  # before the clock: a compile is not the run's time
    wall = time.perf_counter()
    p = packed.p.copy()
    try:
        state = _integrate(packed, p, run, t_out, progress, machine, begun)
    except Interrupted as stop:
        # the run so far, as a result whose status says it was interrupted
        raise stop.carrying(_collected(machine, run, packed, p, t_out, stop.partial,
                                       time.perf_counter() - wall)) from None
    result = _collected(machine, run, packed, p, t_out, state, time.perf_counter() - wall)
    log.info("%s at t = %.6g s: %d steps (%d rejected), %d contact episodes, %.3f s",
             result.status.value, result.t_final, result.stats.steps,
             result.stats.rejected_steps, sum(len(t.episodes) for t in result.tdbs),
             result.stats.wall_time_s)
    return result


def evaluation_kind(machine: Machine, run: MachineRun) -> str:
    """The compiled evaluation a run of ``machine`` calls (``"machine"`` or ``"one-plane"``),
    for :func:`ambcontact.engine.core.prepare`; the machine and the run checked as
    :func:`simulate_machine` checks them.

    >>> from ambcontact import presets
    >>> evaluation_kind(presets.machine("rigid-body"), MachineRun())
    'machine'
    """
    check_levitation(machine)
    return pack_machine(machine, run).evaluation_kind


def checkpoint(machine: Machine, history: MachineRun) -> MachineCheckpoint:
    """Run ``history`` (from :func:`ambcontact.machine.checkpoint.history_of`) of
    ``machine`` and keep where it ended, for ``simulate_machine(..., start=...)`` to
    continue from."""
    if input_starts(history):
        raise ParameterError("history", "a run with an AMB force or TDB whirl",
                             "a history without them (see history_of)")
    check_levitation(machine)
    packed = pack_machine(machine, history)
    core.prepare(packed.evaluation_kind)
    state = _integrate(packed, packed.p.copy(), history, output_times(machine, history), None,
                       machine)
    return MachineCheckpoint(machine=machine, history=history, run=state)


def _collected(machine: Machine, run: MachineRun, packed: PackedMachine, p: np.ndarray,
               t_out: np.ndarray, state: RunState, wall: float) -> MachineResult:
    """The result of ``state``, its diagnostics evaluated at every sample."""
    diag = packed.diagnostics(p, t_out, state.y_out)
    return result_of(machine, run, packed, state, diag, wall)


def result_of(machine: Machine, run: MachineRun, packed: PackedMachine, state: RunState,
              diag: np.ndarray, wall: float, t: np.ndarray | None = None) -> MachineResult:
    """The :class:`MachineResult` of a finished run with its diagnostics per sample (at the
    times ``t``, the run's output grid if None)."""
    y = state.y_out
    diag[np.isnan(y[:, 0])] = np.nan
    tdbs, forces, currents, coils = traces(machine, packed.layout, state, diag)
    n_steps, n_rej, n_rhs = (int(v) for v in state.totals)
    return MachineResult(
        machine=machine, run=run, status=Status.from_code(int(state.status)),
        t_final=float(state.t_final), t=output_times(machine, run) if t is None else t,
        states=y,
        layout=packed.layout, tdbs=tdbs, amb_force=forces, amb_current=currents,
        coil_currents=coils,
        stats=SolverStats(steps=n_steps, rejected_steps=n_rej, rhs_evaluations=n_rhs,
                          events=int(state.ev_time.size), wall_time_s=wall),
        final_state=np.asarray(state.y_final).copy())
