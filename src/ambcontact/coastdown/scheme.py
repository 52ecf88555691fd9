"""The coast-down's scheme: full transient windows, and averaged steps where it is steady.

From the failure on, the coast-down integrates the machine in full
windows (:mod:`.window`) of ``coastdown.window_revolutions`` revolutions.
After each window every TDB's network (:mod:`.heat`) advances over the
window under the heat the window made, and the next window's contact sees
the clearances its temperatures give: the radial clearance ``c`` and the
ball set's internal clearance ``P_d`` (negative: a thermal preload, which
the ball set's Hertz law carries). The coupling lags by one window, a few
tenths of a second against thermal time constants of seconds to hours.

Where the motion is steady, two windows running at every plane in one
class of :data:`STEADY_WHIRL` (resting, or contact-free) and no impact in
the later one's second half, the scheme takes an **averaged step**: the
spin speed, the race speeds (and the key mark's and cages' angles) advance
on the rates the last window's second half measured, the temperatures
under its heat powers, the fatigue damage at its rate per second, the
rotor's lateral state left as it lies. A step changes the speed by at
most ``coastdown.speed_step`` of it, crosses no critical speed of the
rotor on its TDBs (:mod:`.critical`), is at most
``coastdown.max_averaged_step`` long, stops short of the speed the
coast-down ends at, and is shortened until no clearance is lost and no
seizure is reached within it: those moments are crossed in full windows.
A full window follows every step, so that the rates are measured again and
any change of the motion (a whirl class left, an impact) sends the scheme
back to full windows.

The coast-down stops at rest (``CoastDown.stop_speed``), at the speed or
time asked, when a ball TDB seizes (:meth:`.heat.TDBHeat.seized`), when
a journal grips its race (the radial clearance below
:data:`MIN_CLEARANCE`), or when the integration fails.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass, replace

import numpy as np

from ..engine import core, integration
from ..engine.runs import RunState, in_segments, start_state
from ..errors import Interrupted, ParameterError
from ..machine.coastdown import CoastDown
from ..machine.impact import ball_damping
from ..machine.machine import Machine
from ..machine.modes import check_levitation
from ..machine.packing import PackedMachine, effective_mass, pack_machine
from ..machine.run import MachineRun
from ..machine.transient import advance, result_of
from ..physics import machine_layout as ML
from .critical import critical_speeds, step_crossing
from .heat import TDBHeat, tdb_heats
from .result import CoastDownResult, CoastDownStatus, CoastRecord, TDBRecord
from .window import WindowMeasures, measure

#: Whirl classes in which the motion is steady enough to average over.
STEADY_WHIRL = ("resting", "contact-free")
#: Below this radial clearance the journal grips its race (m): the machine's smallest.
MIN_CLEARANCE = 1e-6
#: Below this fraction of the start speed an averaged step's speed change is bounded by
#: ``speed_step`` of it, not of the speed.
LOW_SPEED_FRACTION = 0.1
#: ``progress(t, speed, mode)`` after every window and step.
Progress = Callable[[float, float, str], None]


def check_coast_down(machine: Machine, run: MachineRun) -> None:
    """Refuse what a coast-down cannot run: a held spin, a failure that holds a value or
    restarts, a base shock or whirl, a synchronous AMB force."""
    if not run.spin.free:
        raise ParameterError("spin.free", run.spin.free, "true for a coast-down (the spin "
                                                         "speed is what coasts down)")
    failure = run.failure
    if failure.holds or failure.restarts:
        raise ParameterError("failure.mode" if failure.holds else "failure.restart_at",
                             failure.mode if failure.holds else failure.restart_at,
                             'a failure that neither holds a value ("power", "controller" '
                             'or "sensor") nor restarts, for a coast-down')
    for name, active in (("shock.peak_acceleration", run.shock.active),
                         ("tdb_whirl.radius", run.tdb_whirl.radius > 0.0),
                         ("amb_force.amplitude", run.amb_force.amplitude > 0.0)):
        if active:
            raise ParameterError(name, "given", "off for a coast-down")
    if not machine.tdbs:
        raise ParameterError("machine", machine.name, "a machine with TDBs, to coast down on")
    if run.coastdown.until_speed >= machine.speed:
        raise ParameterError("coastdown.until_speed", run.coastdown.until_speed,
                             f"below the running speed the coast-down starts at, "
                             f"{machine.speed:g} rad/s")


def _explicit_damping(machine: Machine) -> Machine:
    """``machine`` with each ball TDB's restitution turned into its ``ball_damping``, so that
    the clearances may change from window to window and the damping stays as it was."""
    tdbs = []
    for tdb in machine.tdbs:
        if tdb.kind == "ball" and tdb.restitution != 0.0:
            alpha = ball_damping(tdb, effective_mass(machine.rotor, tdb.position))
            tdb = tdb.replace(restitution=0.0, ball_damping=alpha, impact_speed=0.0)
        tdbs.append(tdb)
    return machine.replace(tdbs=tuple(tdbs))


def _window_machine(machine: Machine, heats: list[TDBHeat], speed: float) -> Machine:
    """The machine as the window starts: its speed, the clearances grown (an internal
    clearance closed is written into the packed inputs by :func:`_write_preloads`)."""
    tdbs = []
    for tdb, heat in zip(machine.tdbs, heats, strict=True):
        changed = {"clearance": heat.clearance()}
        if heat.ball:
            changed["bearing_clearance"] = max(heat.internal_clearance(), 0.0)
        tdbs.append(tdb.replace(**changed))
    top = max(machine.max_speed, abs(speed))
    return machine.replace(tdbs=tuple(tdbs), speed=max(abs(speed), 1e-3), max_speed=top)


def _ball_gaps(heats: list[TDBHeat]) -> dict[str, float]:
    """Each ball set's gap ``P_d / 2`` (m) as the window runs it."""
    return {h.name: 0.5 * h.internal_clearance() for h in heats if h.ball}


def _write_preloads(packed: PackedMachine, p: np.ndarray, heats: list[TDBHeat]) -> None:
    """A closed internal clearance into the ball set's gap: ``P_d / 2 < 0`` preloads every
    ball (the compiled ball set's ``K_n (d - P_d / 2)^1.5``)."""
    start = int(packed.ip[ML.IP_TDB_START])
    for k, heat in enumerate(heats):
        internal = heat.internal_clearance()
        if heat.ball and internal < 0.0:
            po = int(packed.ip[start + k * ML.IT_SIZE + ML.IT_P])
            p[po + ML.T_BALL_GAP] = 0.5 * internal


@dataclass
class _Stand:
    """Where the coast-down stands: the integrator's state, the temperatures, the damage."""

    state: RunState
    heats: list[TDBHeat]
    damage: np.ndarray
    run_spin: object = None
    steps: int = 0
    rhs: int = 0


def _speeds(machine: Machine, packed: PackedMachine) -> tuple[int, list[int]]:
    layout = packed.layout
    return layout.offset("spin"), [layout.offset(f"{t.name}:race") for t in machine.tdbs]


def _full_window(machine: Machine, run: MachineRun, stand: _Stand, length: float,
                 first: bool) -> tuple[WindowMeasures, object]:
    """Integrate one window of ``length`` from where ``stand`` is; advance the temperatures."""
    y = stand.state.y_final
    window_machine = _window_machine(machine, stand.heats, speed=_spin_speed(machine, run, y))
    window_run = run.replace(solver=run.solver.replace(t_end=max(length, 1e-6)))
    # packed at the start speed: the absolute tolerances of the speeds and energies scale
    # with it, and would tighten, and the steps shorten, as the rotor slows
    packed = pack_machine(window_machine.replace(speed=machine.speed,
                                                 max_speed=machine.max_speed),
                          window_run, check_cost=first)
    p = packed.p.copy()
    _write_preloads(packed, p, stand.heats)
    t0 = stand.state.t_final
    # the samples evenly over the window, at least samples_per_revolution a revolution
    dt = 2.0 * math.pi / window_machine.speed / run.solver.samples_per_revolution
    n = max(math.ceil(length / dt), 2)
    t_out = t0 + (length / n) * np.arange(1, n + 1)
    heat_start = {t.name: float(y[packed.layout.offset(f"{t.name}:heat")])
                  for t in machine.tdbs}
    # the contacts as the window's inputs find them: a window may end between a contact's
    # loss and its location, and its clearances differ from the last window's
    gap = integration.evaluate_fixed(t0, y, packed.model(p), packed.frame[0],
                                     packed.n_contacts)[1][:packed.n_contacts]
    touching = gap > 0.0
    start = replace(stand.state, y_out=np.empty((0, y.size)), ev_time=np.empty(0),
                    ev_kind=np.empty(0, np.int64), ev_peak=np.empty(0),
                    ev_plane=np.empty(0, np.int64), totals=np.zeros(3, dtype=np.int64),
                    in_contact=touching, started_in_contact=touching.copy(),
                    peak=np.where(touching, stand.state.peak, 0.0))

    def step(now, t_stop, out, tick):
        return advance(packed, p, now, t_stop, window_run, out, tick)

    state = in_segments(start, t_out, float(t_out[-1]), None, step)
    # the window's start as its first sample: its energy and heat are counted from there
    state = replace(state, y_out=np.vstack([y[None, :], state.y_out]))
    t_out = np.concatenate(([t0], t_out))
    d0 = int(packed.ip[ML.IP_DIAG])
    diag = integration.scratch_samples(t_out, np.nan_to_num(state.y_out),
                                      packed.model(p.copy()), window_machine.speed,
                                      packed.n_contacts, d0, packed.scratch.size - d0)
    result = result_of(window_machine, window_run, packed, state, diag, 0.0, t=t_out)
    stand.state = state
    stand.steps += int(state.totals[0] + state.totals[1])
    stand.rhs += int(state.totals[2])
    if not result.status.ok:
        return None, result
    m = measure(result, t0, heat_start, _ball_gaps(stand.heats))
    span = m.length
    for heat, plane in zip(stand.heats, m.planes, strict=True):
        heat.advance(span, (plane.heat - plane.bearing_heat) / span, plane.bearing_heat / span)
    stand.damage = stand.damage + np.array([pl.damage for pl in m.planes])
    return m, result


def _spin_speed(machine: Machine, run: MachineRun, y: np.ndarray) -> float:
    from ..machine.layout import state_layout

    k = state_layout(machine, free_spin=True).offset("spin")
    return float(y[k + 1])


def _record(stand: _Stand, m: WindowMeasures, mode: str, t: float, duration: float,
            speed: float, race_speeds: list[float],
            energy: tuple[float, float, float] | None = None) -> CoastRecord:
    tdbs = []
    for k, (heat, plane) in enumerate(zip(stand.heats, m.planes, strict=True)):
        full = mode == "full"
        tdbs.append(TDBRecord(
            race_speed=race_speeds[k], temperature=heat.temperature.copy(),
            clearance=heat.clearance(), internal_clearance=heat.internal_clearance(),
            friction_power=((plane.heat - plane.bearing_heat) / m.length if full
                            else plane.friction_power),
            bearing_power=plane.bearing_heat / m.length if full else plane.bearing_power,
            whirl=plane.whirl, impacts=plane.impacts if full else 0,
            peak_normal_force=plane.peak_normal_force,
            peak_inner_pressure=plane.peak_inner_pressure,
            peak_outer_pressure=plane.peak_outer_pressure, damage=float(stand.damage[k]),
            heat_in=heat.heat_in, heat_stored=heat.stored, heat_lost=heat.heat_lost))
    change, dissipated, work = energy if energy is not None else (
        m.mechanical_change, m.dissipated, m.work)
    return CoastRecord(t=t, duration=duration, mode=mode, speed=speed, tdbs=tuple(tdbs),
                       mechanical_change=change, dissipated=dissipated, work=work,
                       energy_residual=change + dissipated - work)


def _agree(a: float, b: float, within: float) -> bool:
    return abs(a - b) <= within * max(abs(a), abs(b))


def _steady(before: WindowMeasures | None, now: WindowMeasures, within: float) -> bool:
    """Two windows in one steady class at every plane, no impact in the later one's second
    half, and the rates of the spin and of every race agreeing ``within`` a fraction."""
    if before is None or not _agree(before.speed_rate, now.speed_rate, within):
        return False
    return all(b.whirl == a.whirl and b.whirl in STEADY_WHIRL and b.late_impacts == 0
               and (b.whirl == "resting" or _agree(a.race_rate, b.race_rate, within))
               for a, b in zip(before.planes, now.planes, strict=True))


def _too_far(heats: list[TDBHeat], m: WindowMeasures, length: float, most: float) -> bool:
    """Whether averaging ``length`` under ``m``'s heat would close a clearance, seize, or
    change a temperature by more than ``most`` (K)."""
    for heat, plane in zip(heats, m.planes, strict=True):
        trial = heat.copy()
        before = trial.internal_clearance()
        trial.advance(length, plane.friction_power, plane.bearing_power)
        after = trial.internal_clearance()
        if (trial.clearance() < MIN_CLEARANCE or trial.seized()
                or np.max(np.abs(trial.temperature - heat.temperature)) > most):
            return True
        if heat.ball and before >= 0.0 > after:
            return True
    return False


def _step_length(settings: CoastDown, m: WindowMeasures, heats: list[TDBHeat], speed: float,
                 start_speed: float, stop_speed: float, time_left: float, window: float,
                 criticals: list[float]) -> float:
    """The averaged step's length (s), 0 where none is taken.

    The speed changes by at most ``speed_step`` of the speed, or of a tenth of the start
    speed where the speed is lower (a constant drag slows a slow rotor at the rate it
    slowed a fast one: the rate, not the speed, must hold over the step)."""
    length = min(settings.max_averaged_step, time_left - window)
    rate = m.speed_rate
    if rate < 0.0:
        scale = max(abs(speed), LOW_SPEED_FRACTION * abs(start_speed))
        length = min(length, settings.speed_step * scale / -rate,
                     (abs(speed) - stop_speed) / -rate - window)
    # a critical speed on the TDBs is crossed in full windows, never averaged over
    length = step_crossing(criticals, speed, rate, length, window)
    while length >= window and _too_far(heats, m, length, settings.temperature_step):
        length *= 0.5
    return length if length >= window else 0.0


def _averaged_step(machine: Machine, stand: _Stand, m: WindowMeasures, length: float,
                   spin: int, races: list[int]) -> tuple[float, list[float]]:
    """Advance the slow states by ``length`` on ``m``'s rates; the speeds reached."""
    y = stand.state.y_final.copy()
    speed = y[spin + 1]
    y[spin] += speed * length + 0.5 * m.speed_rate * length**2
    y[spin + 1] = speed + m.speed_rate * length
    race_speeds = []
    for tdb, k, plane in zip(machine.tdbs, races, m.planes, strict=True):
        if k < 0:
            race_speeds.append(0.0)
            continue
        w = y[k]
        # a race the journal rolls on turns with it; a free one on its own rate
        after = (plane.race_ratio * y[spin + 1] if plane.whirl == "resting"
                 else w + plane.race_rate * length)
        y[k + 1] += tdb.ball_set().cage_ratio * 0.5 * (w + after) * length
        y[k] = after
        race_speeds.append(float(after))
    heat_before = sum(h.heat_in for h in stand.heats)
    for heat, plane in zip(stand.heats, m.planes, strict=True):
        heat.advance(length, plane.friction_power, plane.bearing_power)
    stand.damage = stand.damage + np.array([pl.damage for pl in m.planes]) * length / m.length
    before = stand.state.y_final
    stand.state = replace(stand.state, y_final=y, t_final=stand.state.t_final + length)
    spun = _spin_energy(machine, before, y, spin, races)
    drag = _drag_loss(stand.run_spin, float(before[spin + 1]), float(y[spin + 1]),
                             length)
    return float(y[spin + 1]), race_speeds, (spun, sum(h.heat_in for h in stand.heats)
                                              - heat_before + drag, 0.0)


def _spin_energy(machine: Machine, before: np.ndarray, after: np.ndarray, spin: int,
                 races: list[int]) -> float:
    """The change of the spin's and the races' kinetic energy between two states (J)."""
    change = 0.5 * machine.rotor.polar_inertia * (after[spin + 1] ** 2 - before[spin + 1] ** 2)
    for tdb, k in zip(machine.tdbs, races, strict=True):
        if k >= 0:
            change += 0.5 * tdb.race_inertia * (after[k] ** 2 - before[k] ** 2)
    return float(change)


def _drag_loss(spin_settings, speed_0: float, speed_1: float, length: float) -> float:
    """The spin's drag loss over an averaged step, the drag law at the mean speed (J)."""
    return spin_settings.drag_torque(0.5 * (speed_0 + speed_1)) * 0.5 * (speed_0 + speed_1) \
        * length


def _events(records: list[CoastRecord], heats: list[TDBHeat]
            ) -> dict[str, dict[str, float | None]]:
    """First times of each TDB's clearance events over the records (at a record's end)."""
    out = {}
    for k, heat in enumerate(heats):
        first = dict.fromkeys(("internal_clearance_lost", "clearance_lost", "seizure"))
        limit = -heat.growth.seizure_interference if heat.ball else -math.inf
        for r in records:
            rec = r.tdbs[k]
            for event, happened in (("internal_clearance_lost", rec.internal_clearance < 0.0),
                                    ("clearance_lost", rec.clearance < MIN_CLEARANCE),
                                    ("seizure", rec.internal_clearance <= limit)):
                if first[event] is None and happened:
                    first[event] = r.t
        out[heat.name] = first
    return out


def coast_down(machine: Machine, run: MachineRun, *, progress: Progress | None = None
               ) -> CoastDownResult:
    """Coast ``machine`` down from its failure as ``run`` says (module docstring).

    ``run`` is a drop (a failure, gravity, a free spin) with its
    ``[thermal]`` and ``[coastdown]`` tables. ``progress(t, speed, mode)``
    is called after every window and averaged step.

    Raises
    ------
    ambcontact.errors.ParameterError
        For a run a coast-down cannot take (:func:`check_coast_down`).
    ambcontact.errors.Interrupted
        On Ctrl-C, carrying the coast-down so far (a :class:`CoastDownResult`).
    """
    check_coast_down(machine, run)
    check_levitation(machine)
    machine = _explicit_damping(machine)
    settings = run.coastdown
    packed = pack_machine(machine, run.replace(solver=run.solver.replace(
        t_end=settings.window(machine.speed))))
    core.prepare("machine")
    wall = time.perf_counter()
    state = start_state(packed.y0, packed.model(), packed.frame, packed.n_contacts,
                        run.solver.rtol, packed.atol, packed.max_step)
    heats = tdb_heats(machine, run.thermal)
    stand = _Stand(state=state, heats=heats, damage=np.zeros(len(heats)), run_spin=run.spin)
    spin, races = _speeds(machine, packed)
    stop_speed = settings.stop_speed(machine.speed)
    criticals = critical_speeds(machine)
    records: list[CoastRecord] = []
    status, detail, first_window, before = CoastDownStatus.END_TIME, "", None, None

    def finish(status: CoastDownStatus, detail: str) -> CoastDownResult:
        return CoastDownResult(
            machine=machine, run=run, status=status, detail=detail, records=tuple(records),
            nodes={h.name: h.nodes for h in heats}, start_speed=machine.speed,
            events=_events(records, heats),
            first_window=first_window, steps=stand.steps, rhs_evaluations=stand.rhs,
            wall_time_s=time.perf_counter() - wall)

    try:
        while True:
            t = stand.state.t_final
            speed = float(stand.state.y_final[spin + 1])
            verdict = _verdict(stand, speed, stop_speed, settings, t)
            if verdict is not None:
                status, detail = verdict
                break
            window = min(settings.window(speed), settings.t_end - t)
            m, result = _full_window(machine, run, stand, window, first_window is None)
            if first_window is None:
                first_window = result
            if m is None:
                status, detail = CoastDownStatus.NUMERICAL, result.status.value
                break
            speed = float(stand.state.y_final[spin + 1])
            records.append(_record(stand, m, "full", stand.state.t_final, m.length, speed,
                                   [p.race_speed for p in m.planes]))
            if progress is not None:
                progress(stand.state.t_final, speed, "full")
            if settings.averaging and _steady(before, m, settings.rate_agreement):
                length = _step_length(settings, m, stand.heats, speed, machine.speed,
                                      stop_speed,
                                      settings.t_end - stand.state.t_final,
                                      settings.window(speed), criticals)
                if length > 0.0:
                    speed, race_speeds, energy = _averaged_step(machine, stand, m, length,
                                                                spin, races)
                    records.append(_record(stand, m, "averaged", stand.state.t_final, length,
                                           speed, race_speeds, energy))
                    if progress is not None:
                        progress(stand.state.t_final, speed, "averaged")
            before = m
    except Interrupted as stop:
        raise stop.carrying(finish(CoastDownStatus.INTERRUPTED, "")) from None
    except KeyboardInterrupt as stop:       # between windows, in Python: keep the records too
        raise Interrupted(finish(CoastDownStatus.INTERRUPTED, ""), stop) from None
    return finish(status, detail)


def _verdict(stand: _Stand, speed: float, stop_speed: float, settings: CoastDown,
             t: float) -> tuple[CoastDownStatus, str] | None:
    """Why the coast-down stops here, or None to go on."""
    for heat in stand.heats:
        if heat.seized():
            return CoastDownStatus.SEIZED, heat.name
        if heat.clearance() < MIN_CLEARANCE:
            return CoastDownStatus.CLEARANCE_LOST, heat.name
    if abs(speed) <= stop_speed:
        rest = settings.until_speed == 0.0
        return (CoastDownStatus.AT_REST if rest else CoastDownStatus.AT_SPEED), ""
    if t >= settings.t_end * (1.0 - 1e-12):
        return CoastDownStatus.END_TIME, ""
    return None
