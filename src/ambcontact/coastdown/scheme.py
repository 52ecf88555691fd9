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
class of :data:`STEADY_WHIRL` (resting, contact-free, a persistent forward
rub or rolling backward whirl) and no impact in the later one's second
half, the scheme takes an **averaged step**: the spin speed, the race
speeds (and the key mark's and cages' angles) advance on the rates the
last windows' second halves measured, the temperatures under their heat
powers, the fatigue damage at its rate per second; a resting rotor's
lateral state is left as it lies, a whirl's orbit carried across
(:func:`.averaged.carry_orbit`). A step changes the speed by at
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
:data:`MIN_CLEARANCE`), when a TDB node passes
``coastdown.temperature_limit`` if ``stop_at_temperature_limit`` says so
(an averaged step changes no temperature by more than
``coastdown.temperature_step``: the stop comes that close to the limit,
or a window's rise past it), or when the integration fails.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable

import numpy as np

from ..errors import Interrupted, ParameterError
from ..machine.coastdown import CoastDown
from ..machine.machine import Machine
from ..machine.modes import check_levitation
from ..machine.run import MachineRun
from .averaged import (
    MIN_CLEARANCE,
    STEADY_WHIRL,
    averaged_step,
    recent_rates,
    steady,
    step_length,
)
from .critical import critical_speeds
from .full_window import Stand, open_stand, run_full_window
from .heat import TDBHeat
from .result import CoastDownResult, CoastDownStatus, CoastRecord, TDBRecord
from .window import WindowMeasures

__all__ = ["EVENTS", "MIN_CLEARANCE", "STEADY_WHIRL", "check_coast_down", "coast_down"]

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


def _record(stand: Stand, m: WindowMeasures, mode: str, t: float, duration: float,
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


#: The events a coast-down reports per TDB, by the first time (s) each happened.
EVENTS = ("internal_clearance_lost", "clearance_lost", "seizure", "over_temperature")


def _events(records: list[CoastRecord], heats: list[TDBHeat], hottest: float
            ) -> dict[str, dict[str, float | None]]:
    """First times of each TDB's :data:`EVENTS` over the records (at a record's end);
    ``hottest`` is the temperature limit (K)."""
    out = {}
    for k, heat in enumerate(heats):
        first = dict.fromkeys(EVENTS)
        limit = -heat.growth.seizure_interference if heat.ball else -math.inf
        for r in records:
            rec = r.tdbs[k]
            for event, happened in (("internal_clearance_lost", rec.internal_clearance < 0.0),
                                    ("clearance_lost", rec.clearance < MIN_CLEARANCE),
                                    ("seizure", rec.internal_clearance <= limit),
                                    ("over_temperature", rec.temperature.max() > hottest)):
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
    settings = run.coastdown
    machine, stand, races = open_stand(machine, run)
    wall = time.perf_counter()
    spin, heats = stand.spin, stand.heats
    stop_speed = settings.stop_speed(machine.speed)
    criticals = critical_speeds(machine)
    records: list[CoastRecord] = []
    status, detail, first_window, before = CoastDownStatus.END_TIME, "", None, None

    def finish(status: CoastDownStatus, detail: str) -> CoastDownResult:
        return CoastDownResult(
            machine=machine, run=run, status=status, detail=detail, records=tuple(records),
            nodes={h.name: h.nodes for h in heats}, start_speed=machine.speed,
            events=_events(records, heats, settings.temperature_limit),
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
            m, result = run_full_window(machine, run, stand, window, first_window is None)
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
            # a stop the window reached ends the run here: no averaged step past it
            verdict = _verdict(stand, speed, stop_speed, settings, stand.state.t_final)
            if verdict is not None:
                status, detail = verdict
                break
            if settings.averaging and steady(before, m, settings.rate_agreement):
                _average(machine, stand, recent_rates(before, m), settings, records,
                         (spin, races, stop_speed, criticals), progress)
            before = m
    except Interrupted as stop:
        raise stop.carrying(finish(CoastDownStatus.INTERRUPTED, "")) from None
    except KeyboardInterrupt as stop:       # between windows, in Python: keep the records too
        raise Interrupted(finish(CoastDownStatus.INTERRUPTED, ""), stop) from None
    return finish(status, detail)


def _average(machine: Machine, stand: Stand, rates: WindowMeasures, settings: CoastDown,
             records: list[CoastRecord], where: tuple, progress: Progress | None) -> None:
    """One averaged step on ``rates``, if one is to be taken here, and its record."""
    spin, races, stop_speed, criticals = where
    speed = float(stand.state.y_final[spin + 1])
    length = step_length(settings, rates, stand.heats, speed, machine.speed, stop_speed,
                         settings.t_end - stand.state.t_final, settings.window(speed),
                         criticals)
    if length <= 0.0:
        return
    speed, race_speeds, energy = averaged_step(machine, stand, rates, length, spin, races)
    records.append(_record(stand, rates, "averaged", stand.state.t_final, length, speed,
                           race_speeds, energy))
    if progress is not None:
        progress(stand.state.t_final, speed, "averaged")


def _verdict(stand: Stand, speed: float, stop_speed: float, settings: CoastDown,
             t: float) -> tuple[CoastDownStatus, str] | None:
    """Why the coast-down stops here, or None to go on."""
    for heat in stand.heats:
        if heat.seized():
            return CoastDownStatus.SEIZED, heat.name
        if heat.clearance() < MIN_CLEARANCE:
            return CoastDownStatus.CLEARANCE_LOST, heat.name
        hottest = int(np.argmax(heat.temperature))
        if (settings.stop_at_temperature_limit
                and heat.temperature[hottest] > settings.temperature_limit):
            return (CoastDownStatus.OVER_TEMPERATURE,
                    f"{heat.name}: {heat.nodes[hottest]} at "
                    f"{heat.temperature[hottest]:.1f} K")
    if abs(speed) <= stop_speed:
        rest = settings.until_speed == 0.0
        return (CoastDownStatus.AT_REST if rest else CoastDownStatus.AT_SPEED), ""
    if t >= settings.t_end * (1.0 - 1e-12):
        return CoastDownStatus.END_TIME, ""
    return None
