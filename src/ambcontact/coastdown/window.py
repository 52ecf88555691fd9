"""One full transient window of a coast-down: integrated, then measured.

A window integrates the machine from where the coast-down stands for a
few tens of revolutions, the TDBs' clearances those the temperatures at
its start give (:mod:`.heat`). What it measures (:class:`WindowMeasures`):

- each TDB's heat over the window, exactly, from the run's own dissipated
  energy state (``NAME:heat``, the journal's friction and the race's drag),
  split into the bearing's loss (the race's drag power ``T_drag omega_r``
  integrated over the samples by the trapezoidal rule) and the journal's
  friction (the rest);
- the rates of the slow states over its second half (least-squares slopes
  of the spin speed and the race speeds; the heat powers), which an
  averaged step advances on;
- each plane's whirl class at its end, the orbit's turning rate against
  the spin's (``whirl_ratio``, 1 for a synchronous whirl), its impacts,
  its peak normal force, a ball TDB's peak raceway pressures and fatigue
  damage (:mod:`ambcontact.machine.life`);
- the mean over the second half of every planar state (the orbit's
  centre), about which an averaged step turns a whirl
  (:func:`ambcontact.coastdown.averaged.carry_orbit`).

Examples
--------
>>> race_drag_power(_drag_demo(), np.array([0.0, 100.0]), np.zeros(2)).round(4).tolist()
[0.0, 2.0]
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..machine.energy import energy_audit
from ..machine.life import drop_life, race_loads
from ..machine.stations import TDBStation
from ..machine.transient import MachineResult
from ..machine.whirl import PlaneSignals, classify_signals
from ..physics.drag import palmgren_moment


def _drag_demo() -> TDBStation:
    return TDBStation(kind="ball", race_coulomb_drag=0.02, race_viscous_drag=0.0)


def race_drag_power(tdb: TDBStation, race_speed: np.ndarray, load: np.ndarray) -> np.ndarray:
    """The bearing's drag power on its race, ``T_drag(omega_r, load) omega_r`` (W), as the
    compiled race evaluates it (the Coulomb drag smoothed over the slip regularisation)."""
    w = np.asarray(race_speed, dtype=float)
    eps = tdb.slip_regularisation / tdb.race_radius
    sign = w / np.sqrt(w * w + eps * eps)
    if tdb.race_drag_model == "palmgren":
        rating = tdb.ball_set().static_load_rating
        moment = np.array([palmgren_moment(s, f, tdb.pitch_diameter, tdb.palmgren_viscosity,
                                           tdb.palmgren_viscous_factor, tdb.palmgren_z,
                                           tdb.palmgren_y, rating)
                           for s, f in zip(w, np.asarray(load, dtype=float), strict=True)])
        return moment * sign * w
    return (tdb.race_viscous_drag * w + tdb.race_coulomb_drag * sign) * w


def _slope(t: np.ndarray, v: np.ndarray) -> float:
    """Least-squares slope of ``v(t)``."""
    if t.size < 2:
        return 0.0
    tc = t - t.mean()
    return float(tc @ (v - v.mean()) / (tc @ tc))


def _trapezoid(t: np.ndarray, v: np.ndarray) -> float:
    return float(np.sum(0.5 * (v[1:] + v[:-1]) * np.diff(t))) if t.size > 1 else 0.0


@dataclass(frozen=True)
class PlaneMeasures:
    """What one window measured at one TDB plane."""

    name: str
    heat: float                  # J over the window, exact
    bearing_heat: float          # J of it the race's drag
    heat_power: float            # W over the second half
    bearing_power: float         # W over the second half
    race_speed: float            # rad/s at the end (0 for a bushing)
    race_rate: float             # rad/s^2 over the second half
    race_ratio: float            # the race's speed over the spin's, mean of the second half
    whirl: str                   # class of the last whirl window
    impacts: int                 # contact episodes begun in the window
    late_impacts: int            # ... in its second half
    peak_normal_force: float     # N
    peak_inner_pressure: float   # Pa (NaN for a bushing)
    peak_outer_pressure: float   # Pa
    damage: float                # Miner's sum over the window (0 for a bushing)
    ball_loads: tuple[float, ...] = ()   # N, the balls' loads by rank, mean of the 2nd half
    whirl_ratio: float = 0.0     # the orbit's mean angular rate over the spin's, 2nd half

    @property
    def friction_power(self) -> float:
        """The journal's friction power over the second half (W)."""
        return max(self.heat_power - self.bearing_power, 0.0)


@dataclass(frozen=True)
class WindowMeasures:
    """What one full window measured: the spin and every plane."""

    t0: float
    t1: float
    speed: float                 # rad/s at the end
    speed_rate: float            # rad/s^2 over the second half
    planes: tuple[PlaneMeasures, ...]
    mechanical_change: float     # J: kinetic + potential + strain, end minus start
    dissipated: float            # J: the TDBs' heat, the damping's and the drag's losses
    work: float                  # J: of the AMBs, drive, unbalances, cages, shocks
    energy_residual: float       # J: the window's energy audit residual at its end
    orbit_centre: np.ndarray = field(default_factory=lambda: np.zeros(0), repr=False)

    @property
    def length(self) -> float:
        return self.t1 - self.t0


def _whirl(result: MachineResult, name: str) -> str:
    found = classify_signals(PlaneSignals.of_result(result, name))
    return found[-1].whirl if found else "non-periodic"


def whirl_ratio(t: np.ndarray, z: np.ndarray, speed: np.ndarray) -> float:
    """The orbit ``z(t)``'s mean angular rate about the TDB centre over the spin's mean
    speed: 1 for a synchronous forward whirl, negative backward, near 0 at rest.

    >>> t = np.linspace(0.0, 1.0, 201)
    >>> round(whirl_ratio(t, np.exp(-30j * t), np.full(t.size, 10.0)), 6)
    -3.0
    """
    if t.size < 2 or t[-1] <= t[0]:
        return 0.0
    angle = np.unwrap(np.angle(z))
    return float((angle[-1] - angle[0]) / (t[-1] - t[0]) / np.mean(speed))


def _ranked_loads(q: np.ndarray) -> tuple[float, ...]:
    """The balls' loads sorted by size at each sample, then averaged over the samples."""
    return tuple(float(v) for v in np.mean(-np.sort(-q, axis=1), axis=0))


def _plane(result: MachineResult, k: int, late: np.ndarray, heat_start: float,
           internal_clearance: float | None) -> PlaneMeasures:
    tdb, trace = result.machine.tdbs[k], result.tdbs[k]
    t = result.t
    heat_end = float(result.final_state[result.layout.offset(f"{tdb.name}:heat")])
    begun = [e.start for e in trace.episodes if e.start > t[0] - 1e-15]
    inner = outer = math.nan
    damage = bearing_heat = bearing_power = race_rate = race_speed = race_ratio = 0.0
    ranked: tuple[float, ...] = ()
    if tdb.kind == "ball":
        loads = race_loads(result, k, internal_clearance)
        ranked = _ranked_loads(loads.ball_loads[late])
        power = race_drag_power(tdb, trace.race_speed, loads.equivalent_load)
        bearing_heat = _trapezoid(t, power)
        bearing_power = float(np.mean(power[late]))
        race_speed = float(trace.race_speed[-1])
        race_rate = _slope(t[late], trace.race_speed[late])
        race_ratio = float(np.mean(trace.race_speed[late]) / np.mean(result.speed[late]))
        life = drop_life(result, k, internal_clearance=internal_clearance, loads=loads)
        inner, outer, damage = (life.peak_inner_pressure_Pa, life.peak_outer_pressure_Pa,
                                life.damage_per_drop)
    heat = heat_end - heat_start
    e = trace.dissipated_energy
    heat_power = ((e[-1] - e[late][0]) / (t[-1] - t[late][0])) if late.sum() > 1 else 0.0
    return PlaneMeasures(
        name=tdb.name, heat=heat, bearing_heat=min(max(bearing_heat, 0.0), heat),
        heat_power=float(heat_power), bearing_power=bearing_power, race_speed=race_speed,
        race_rate=race_rate, race_ratio=race_ratio, whirl=_whirl(result, tdb.name),
        impacts=len(begun),
        late_impacts=sum(1 for s in begun if s >= t[late][0]),
        peak_normal_force=float(np.max(trace.normal_force, initial=0.0)),
        peak_inner_pressure=inner, peak_outer_pressure=outer, damage=damage,
        ball_loads=ranked,
        whirl_ratio=whirl_ratio(t[late], (trace.position - trace.ring_position)[late],
                                result.speed[late]))


def measure(result: MachineResult, t0: float, heat_start: dict[str, float],
            ball_gaps: dict[str, float] | None = None) -> WindowMeasures:
    """What the window ``result`` (from ``t0``, its first sample) measured; ``heat_start``
    is each TDB's ``NAME:heat`` state at ``t0`` (J); ``ball_gaps`` the ball sets' gaps as
    the window ran them (:func:`ambcontact.machine.energy.energy_audit`)."""
    t = result.t
    late = t >= t[0] + 0.5 * (t[-1] - t[0])
    speed = result.speed
    gaps = ball_gaps or {}
    planes = tuple(_plane(result, k, late, heat_start[tdb.name],
                          2.0 * gaps[tdb.name] if tdb.name in gaps else None)
                   for k, tdb in enumerate(result.machine.tdbs))
    audit = energy_audit(result, ball_gaps)
    stored = audit.kinetic + audit.potential + audit.strain
    return WindowMeasures(t0=t0, t1=float(result.t_final), speed=float(speed[-1]),
                          speed_rate=_slope(t[late], speed[late]), planes=planes,
                          mechanical_change=float(stored[-1] - stored[0]),
                          dissipated=float(audit.dissipated[-1] - audit.dissipated[0]),
                          work=float(audit.work[-1] - audit.work[0]),
                          energy_residual=float(audit.residual[-1]),
                          orbit_centre=result.states[late, :result.layout.turned].mean(axis=0))
