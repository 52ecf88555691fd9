"""Averaged steps of a coast-down: when the motion is steady, and how far to step.

Two windows in a row in one class of :data:`STEADY_WHIRL` at every plane,
no impact in the later one's second half and their rates agreeing make the
motion steady (:func:`steady`). A step (:func:`averaged_step`) advances the
spin, the races, the key mark's and the cages' angles, the temperatures and
the damage on the last window's second-half rates, and carries a whirl's
orbit across it (:func:`carry_orbit`); :func:`step_length` bounds it
(``docs/design.md#coast-downs``).
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from ..machine.coastdown import CoastDown
from ..machine.drop import Spin
from ..machine.machine import Machine
from .critical import step_crossing
from .full_window import Stand
from .heat import TDBHeat
from .window import WindowMeasures

#: Whirl classes in which the motion is steady enough to average over: steady rolling
#: contact, none, and the persistent whirls whose speed the spin's sets. A backward whip
#: locks on a natural frequency and grows; bouncing and non-periodic motion are no one
#: state to carry across a step.
STEADY_WHIRL = ("resting", "contact-free", "forward rub", "backward whirl")
#: The classes in which the journal keeps its race turning at a ratio to the spin.
ROLLING = ("resting", "forward rub", "backward whirl")
#: The classes whose orbit an averaged step carries (:func:`carry_orbit`).
WHIRLING = ("forward rub", "backward whirl")
#: A whirl whose ratio to the spin is within this of 1 is synchronous: locked to the
#: key mark (the unbalance), so its orbit turns with it across a step.
SYNCHRONOUS = 0.02
#: Below this radial clearance the journal grips its race (m): the machine's smallest.
MIN_CLEARANCE = 1e-6
#: Below this fraction of the start speed an averaged step's speed change is bounded by
#: ``speed_step`` of it, not of the speed.
LOW_SPEED_FRACTION = 0.1


def _agree(a: float, b: float, within: float) -> bool:
    return abs(a - b) <= within * max(abs(a), abs(b))


def steady(before: WindowMeasures | None, now: WindowMeasures, within: float) -> bool:
    """Two windows in one steady class at every plane, no impact in the later one's second
    half, and the rates of the spin and of every race agreeing ``within`` a fraction."""
    if before is None or not _agree(before.speed_rate, now.speed_rate, within):
        return False
    if len({p.whirl in WHIRLING for p in now.planes}) > 1:
        return False        # a whirl at one plane and not at another: no one orbit to carry
    return all(b.whirl == a.whirl and b.whirl in STEADY_WHIRL and b.late_impacts == 0
               and (b.whirl in ROLLING or _agree(a.race_rate, b.race_rate, within))
               and (b.whirl not in WHIRLING or _agree(a.whirl_ratio, b.whirl_ratio, within))
               for a, b in zip(before.planes, now.planes, strict=True))


def recent_rates(before: WindowMeasures, now: WindowMeasures) -> WindowMeasures:
    """``now`` with the rates an averaged step advances on averaged over the two last
    windows (each over its second half): the spin's and races' rates and ratios, the heat
    powers and the damage per second. One window's second half is a few tens of
    milliseconds, its slope of the spin speed noisy by about 1 %; two halve that."""
    def mean(a: float, b: float) -> float:
        return 0.5 * (a + b)

    planes = tuple(replace(b, heat_power=mean(a.heat_power, b.heat_power),
                           bearing_power=mean(a.bearing_power, b.bearing_power),
                           race_rate=mean(a.race_rate, b.race_rate),
                           race_ratio=mean(a.race_ratio, b.race_ratio),
                           damage=mean(a.damage / before.length, b.damage / now.length)
                           * now.length)
                   for a, b in zip(before.planes, now.planes, strict=True))
    return replace(now, speed_rate=mean(before.speed_rate, now.speed_rate), planes=planes)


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


def step_length(settings: CoastDown, m: WindowMeasures, heats: list[TDBHeat], speed: float,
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


def synchronous(m: WindowMeasures) -> bool:
    """Whether every plane whirls in one of :data:`WHIRLING`, locked to the key mark."""
    return all(p.whirl in WHIRLING and abs(p.whirl_ratio - 1.0) <= SYNCHRONOUS
               for p in m.planes)


def carry_orbit(y: np.ndarray, centre: np.ndarray, velocities: np.ndarray, turn: float,
                scale: float) -> None:
    """Carry a whirl's orbit across an averaged step, in place.

    Every planar pair of ``y`` (the leading ``centre.size`` states, which
    the rotating frame turns) is turned about ``centre``, its mean over the
    last window's second half, by ``turn`` (rad), and the pairs marked in
    ``velocities`` have their part about the centre scaled by ``scale``,
    the spin's speed after the step over before: a whirl turning with the
    spin keeps its radius and turns ``scale`` times as fast.

    >>> y = np.array([1.0, 0.0, 0.0, 2.0, 7.0])
    >>> carry_orbit(y, np.zeros(4), np.array([False, False, True, True]), np.pi / 2, 0.5)
    >>> y.round(12).tolist()
    [0.0, 1.0, -1.0, 0.0, 7.0]
    """
    n = centre.size
    d = y[:n] - centre
    x, v = d[0::2].copy(), d[1::2].copy()
    c, s = np.cos(turn), np.sin(turn)
    d[0::2], d[1::2] = c * x - s * v, s * x + c * v
    d[velocities] *= scale
    y[:n] = centre + d


def averaged_step(machine: Machine, stand: Stand, m: WindowMeasures, length: float,
                  spin: int, races: list[int]) -> tuple[float, list[float], tuple]:
    """Advance the slow states by ``length`` on ``m``'s rates; the speeds reached and the
    step's energy books (the spin's and races' kinetic energy change, the heat and drag
    loss, no work; a whirl's orbit carried is left out: its kinetic energy is a few joules
    against the spin's thousands)."""
    y = stand.state.y_final.copy()
    speed = y[spin + 1]
    y[spin] += speed * length + 0.5 * m.speed_rate * length**2
    y[spin + 1] = speed + m.speed_rate * length
    if all(p.whirl in WHIRLING for p in m.planes):
        # a synchronous whirl keeps its phase to the key mark; another's phase drifts
        turn = float(y[spin] - stand.state.y_final[spin]) if synchronous(m) else 0.0
        carry_orbit(y, m.orbit_centre, stand.velocities, turn,
                    float(y[spin + 1] / speed) if speed != 0.0 else 1.0)
    race_speeds = []
    for tdb, k, plane in zip(machine.tdbs, races, m.planes, strict=True):
        if k < 0:
            race_speeds.append(0.0)
            continue
        w = y[k]
        # a race the journal rolls on turns with it; a free one on its own rate
        after = (plane.race_ratio * y[spin + 1] if plane.whirl in ROLLING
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
    drag = _drag_loss(stand.drag_law, float(before[spin + 1]), float(y[spin + 1]),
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


def _drag_loss(drag_law: Spin, speed_0: float, speed_1: float, length: float) -> float:
    """The spin's drag loss over an averaged step, the drag law at the mean speed (J)."""
    mean = 0.5 * (speed_0 + speed_1)
    return drag_law.drag_torque(mean) * mean * length
