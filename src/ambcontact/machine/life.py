r"""Fatigue life and static overload of a rolling-element TDB from a drop's load history.

One drop loads a ball TDB's ball set for a fraction of a second; this
module turns the run's ball-set history into what a bearing engineer asks
of it: did the balls dent the races (static overload), and how much of the
bearing's fatigue life did the drop use (damage, and drops to end of life
at the simulated condition). SI units throughout (N, Pa, revolutions).

Model
-----
**1. Ball loads and contact pressures.** At each output sample the inner
race sits at ``d = ring_position - base_position`` in its housing and the
cage at its state's angle; every ball's load is the ball set's own
``Q_j = K_n max(d . e_j - P_d / 2, 0)^1.5``
(:func:`~ambcontact.machine.ball_bearing.ball_loads`: the elastic load,
the Hunt-Crossley damping term of a damped ball set left out). The most
loaded ball's Hertz pressure at the inner and the outer raceway is
:meth:`~ambcontact.machine.ball_bearing.BallSet.contact` at unit load
times ``Q^(1/3)`` (exact for a Hertz contact, whose ``p_max`` grows as
``Q^(1/3)`` at a fixed ellipticity) [1]_.

**2. Static overload.** ISO 76 [2]_ bounds the pressure at the centre of the
most heavily loaded contact that the basic static rating allows: 4,200 MPa
for radial ball bearings other than self-aligning ones, 4,600 MPa for
self-aligning ball bearings (:data:`PERMISSIBLE_PRESSURE`). The drop's
peak pressure over that bound is the static overload ratio; above 1 the
races are expected to keep a permanent dent of more than ``1e-4 D_w``.
The Hertz geometry is always the deep-groove one of
:class:`~ambcontact.machine.ball_bearing.BallSet`: ``bearing_type`` only
chooses the bound.

**3. The load a race feels.** ISO 281's life is counted in revolutions of
one ring relative to the other under the dynamic equivalent load ``P``
[3]_; for a radial deep-groove bearing under a radial load alone ``P =
F_r`` (``X = 1``, ``Y = 0``), here the ball set's total elastic load
``|sum_j Q_j e_j|``. A point of a race is stressed when it is in the load
zone: the point at angle ``theta`` of the housing frame carries the load a
ball there would carry, ``q(theta) = K_n max(d . e(theta) - P_d / 2,
0)^1.5``, whose largest value is ``q_max`` on the line of ``d``. So the
*equivalent load the point feels* is

.. math:: y(t) = P(t)\,q(\theta(t), t) / q_{\max}(t),

``P`` when the point is under the load line, 0 outside the load zone. A
point of the turning inner race moves, ``theta = theta_0 + phi_r(t)``
(``phi_r`` the race's angle, integrated from its speed history by the
trapezoidal rule); a point of the outer race stays where it is in the
housing. A race turning under a steady load ``P`` thus gives each of its
points one cycle from 0 to ``P`` per revolution relative to the load, the
cycle ISO 281's rating counts; a race at rest under a bouncing rotor gives
one cycle per bounce; whirl of the load with the race gives no cycle. The
balls' discreteness is not in ``y`` (ISO 281 counts revolutions, and the
rating holds the ball passes of a revolution).

**4. Cycle counting** of ``y`` by rainflow (ASTM E1049-85 [4]_, section 5.4;
the ``rainflow`` package's :func:`rainflow.extract_cycles`; half cycles of
the residue count 0.5), at ``race_points`` points equally spaced round
each race (36: the worst is at most 5 degrees off any point's phase).

**5. Miner's sum** [5]_ against ISO 281's basic rating life for ball
bearings, ``L_i = a_1 a_ISO (C / P_i)^3`` million revolutions, each cycle a
revolution at the load ``P_i`` = its range (a cycle from 0 to ``P`` has the
range ``P``): ``D = sum_i n_i / L_i``. ``a_1 = 1`` (10 % failure
probability) and ``a_ISO = 1`` unless ``life_factor`` gives their product;
the exponent 3 is ISO 281's (and Lundberg and Palmgren's) for point
contact. A race's damage is its most damaged point's; the drop's is the
larger of the two races' (the rating is the bearing's, both rings
together: a race turning under the load counts its revolutions on the
inner race, and a bearing at rest under bouncing counts the bounces on
both), and the drops to end of life at the simulated condition are
``1 / D``.

Not in the model: the bearing's axial load (none in the machine model),
the damping part of the ball loads, Lundberg and Palmgren's split of the
rating between the two rings, a fatigue limit (ISO 281's ``a_ISO`` from
``C_u``), lubrication and contamination, and the race's wear and heat; a
basic rating life is a 90 % survival statistic of many bearings, not one
bearing's life.

References
----------
.. [1] T. A. Harris and M. N. Kotzalas, *Rolling Bearing Analysis*, 5th ed.,
   vol. 1, CRC Press, 2007: *Contact stress and deformation*; vol. 2,
   *Advanced Concepts of Bearing Technology*, *Fatigue life: basic theory
   and rating standards* (Palmgren-Miner for a varying load).
.. [2] ISO 76:2006, *Rolling bearings -- Static load ratings*, 6.1.1
   (4,600 MPa for self-aligning, 4,200 MPa for all other radial ball
   bearings).
.. [3] ISO 281:2007, *Rolling bearings -- Dynamic load ratings and rating
   life*: 6.2 (dynamic equivalent radial load of radial ball bearings,
   ``X = 1``, ``Y = 0`` without an axial load), 7.2 (basic rating life
   ``L_10 = (C_r / P_r)^3`` million revolutions), 9 (``L_nm = a_1 a_ISO
   L_10``).
.. [4] ASTM E1049-85 (reapproved 2017), *Standard Practices for Cycle
   Counting in Fatigue Analysis*, 5.4 (rainflow counting) and its Fig. 6.
.. [5] M. A. Miner, Cumulative damage in fatigue, *Journal of Applied
   Mechanics* 12 (1945) A159-A164; A. Palmgren, Die Lebensdauer von
   Kugellagern, *VDI-Zeitschrift* 68 (1924) 339-341.

Examples
--------
A bearing of 18.1 kN dynamic rating turning a million revolutions under a
steady 1.81 kN uses a thousandth of its basic rating life:

>>> cycles = LoadCycles(ranges=np.array([1810.0]), means=np.array([905.0]),
...                     counts=np.array([1e6]))
>>> print(f"{miner_sum(cycles, 18.1e3):.4f}")
0.0010
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
import rainflow

from ..errors import ParameterError
from .ball_bearing import BallSet

if TYPE_CHECKING:
    from .stations import TDBStation
    from .transient import MachineResult

#: ISO 76's permissible pressure at the centre of the most heavily loaded ball/raceway
#: contact (Pa), by bearing type.
PERMISSIBLE_PRESSURE = {"radial ball": 4200e6, "self-aligning ball": 4600e6}
#: ISO 281's life exponent of ball bearings (point contact).
LIFE_EXPONENT = 3.0
#: ISO 281 counts basic rating lives in millions of revolutions.
MILLION = 1e6
#: Points round each race whose load histories are counted.
RACE_POINTS = 36
#: Largest turn of the race between two samples (rad): a cycle's peak sampled at worst
#: half of it off its phase loses ``1 - cos(pi / 16)^1.5``, 3 % of its range.
MAX_TURN_PER_SAMPLE = 2.0 * math.pi / 16.0


# ---------------------------------------------------------------------------
# Counting and Miner's sum
# ---------------------------------------------------------------------------

@dataclass(frozen=True, eq=False)
class LoadCycles:
    """Rainflow cycles of a load history: one entry per counted (half) cycle.

    Attributes
    ----------
    ranges : numpy.ndarray
        Each cycle's range, ``max - min`` (N).
    means : numpy.ndarray
        Each cycle's mean, ``(max + min) / 2`` (N).
    counts : numpy.ndarray
        1 for a full cycle, 0.5 for a half cycle (any count for a block).
    """

    ranges: np.ndarray
    means: np.ndarray
    counts: np.ndarray

    @property
    def total(self) -> float:
        """Number of cycles counted (half cycles as 0.5)."""
        return float(self.counts.sum())


def count_load_cycles(history: np.ndarray) -> LoadCycles:
    """Rainflow cycles of ``history`` by ASTM E1049-85 (the ``rainflow`` package).

    Parameters
    ----------
    history : array_like, 1-D
        The load at successive instants (any unit; finite).

    Returns
    -------
    LoadCycles
        In the order the counting closes them; a history of fewer than
        three reversals gives only half cycles, a constant one none.

    Raises
    ------
    ParameterError
        For a history that is not 1-D or has a non-finite value.

    Examples
    --------
    ASTM E1049-85's Fig. 6 history, ranges and counts summed by range:

    >>> c = count_load_cycles([-2, 1, -3, 5, -1, 3, -4, 4, -2])
    >>> {int(r): float(c.counts[c.ranges == r].sum()) for r in np.unique(c.ranges)}
    {3: 0.5, 4: 1.5, 6: 0.5, 8: 1.0, 9: 0.5}
    """
    y = np.asarray(history, dtype=float)
    if y.ndim != 1 or not np.all(np.isfinite(y)):
        raise ParameterError("history", history, "a 1-D array of finite loads")
    found = list(rainflow.extract_cycles(_reversals(y)))
    if not found:
        empty = np.zeros(0)
        return LoadCycles(ranges=empty, means=empty.copy(), counts=empty.copy())
    ranges, means, counts, _, _ = (np.array(v, dtype=float) for v in zip(*found, strict=True))
    return LoadCycles(ranges=ranges, means=means, counts=counts)


def _reversals(y: np.ndarray) -> np.ndarray:
    """The turning points of ``y`` with its ends (plateaus merged): what rainflow counts.

    Done in numpy because the package's own reduction is plain Python and a
    drop's histories are long; the counting itself is the package's.
    """
    if y.size < 3:
        return y
    keep = np.flatnonzero(np.diff(y))
    if keep.size == 0:
        return y[:1]
    z = np.append(y[keep], y[-1])  # consecutive duplicates dropped
    slope = np.sign(np.diff(z))
    turn = np.flatnonzero(slope[1:] != slope[:-1]) + 1
    return z[np.concatenate(([0], turn, [z.size - 1]))]


def rating_life(dynamic_rating: float, load: float | np.ndarray,
                life_factor: float = 1.0) -> float | np.ndarray:
    """ISO 281's rating life ``a_1 a_ISO (C / P)^3`` of a ball bearing, in revolutions.

    Parameters
    ----------
    dynamic_rating : float
        Basic dynamic radial load rating ``C_r`` (N), ``> 0``.
    load : float or array_like
        Dynamic equivalent radial load ``P`` (N), ``>= 0`` (0: an infinite life).
    life_factor : float
        ``a_1 a_ISO`` (1: the basic rating life ``L_10``), ``> 0``.

    Examples
    --------
    >>> print(f"{rating_life(18.1e3, 1.81e3):.3e} revolutions")
    1.000e+09 revolutions
    """
    _positive("dynamic_rating", dynamic_rating, "N")
    _positive("life_factor", life_factor, "the product a_1 a_ISO")
    p = np.asarray(load, dtype=float)
    if not np.all(np.isfinite(p) & (p >= 0.0)):
        raise ParameterError("load", load, "finite and >= 0 (N)")
    with np.errstate(divide="ignore"):
        life = life_factor * MILLION * (dynamic_rating / p) ** LIFE_EXPONENT
    return float(life) if life.ndim == 0 else life


def miner_sum(cycles: LoadCycles, dynamic_rating: float, life_factor: float = 1.0) -> float:
    """Palmgren-Miner damage ``sum_i n_i / L_i`` of load cycles, each a revolution at its range.

    ``L_i`` is :func:`rating_life` at the cycle's range (N): constant
    amplitude loading of ``n`` cycles of range ``P`` gives ``n / L_10(P)``.

    Examples
    --------
    >>> c = count_load_cycles([0.0, 1810.0] * 1000 + [0.0])
    >>> print(f"{c.total:g} cycles, D = {miner_sum(c, 18.1e3):.2e}")
    1000 cycles, D = 1.00e-06
    """
    life = rating_life(dynamic_rating, cycles.ranges, life_factor)
    return float(np.sum(cycles.counts / life))


def permissible_pressure(bearing_type: str = "radial ball") -> float:
    """ISO 76's permissible contact pressure of ``bearing_type`` (Pa).

    >>> permissible_pressure(), permissible_pressure("self-aligning ball")
    (4200000000.0, 4600000000.0)
    """
    if bearing_type not in PERMISSIBLE_PRESSURE:
        raise ParameterError("bearing_type", bearing_type,
                             "one of " + ", ".join(map(repr, PERMISSIBLE_PRESSURE)))
    return PERMISSIBLE_PRESSURE[bearing_type]


def _positive(name: str, value: object, what: str) -> None:
    ok = isinstance(value, int | float) and not isinstance(value, bool) and math.isfinite(
        value) and value > 0
    if not ok:
        raise ParameterError(name, value, f"a finite number > 0 ({what})")


# ---------------------------------------------------------------------------
# A drop's ball-set history
# ---------------------------------------------------------------------------

@dataclass(frozen=True, eq=False)
class RaceLoads:
    """A ball TDB's ball set over a run's samples.

    Attributes
    ----------
    time : numpy.ndarray
        Sample times (s).
    ball_loads : numpy.ndarray, shape (samples, balls)
        Each ball's elastic load ``Q_j`` (N).
    equivalent_load : numpy.ndarray
        ISO 281's dynamic equivalent radial load ``P = |sum_j Q_j e_j|`` (N).
    inner_pressure, outer_pressure : numpy.ndarray
        Hertz pressure at the centre of the most loaded ball's inner and
        outer raceway contact (Pa).
    race_angle : numpy.ndarray
        The inner race's angle relative to the outer ring, from its speed (rad).
    displacement : numpy.ndarray of complex
        The inner race's centre in its housing, ``x + i y`` (m).
    """

    time: np.ndarray
    ball_loads: np.ndarray
    equivalent_load: np.ndarray
    inner_pressure: np.ndarray
    outer_pressure: np.ndarray
    race_angle: np.ndarray
    displacement: np.ndarray

    @property
    def revolutions(self) -> float:
        """Revolutions of the inner race relative to the outer ring over the run."""
        return float(np.sum(np.abs(np.diff(self.race_angle)))) / (2.0 * math.pi)


def raceway_pressures(balls: BallSet, ball_load: float | np.ndarray
                      ) -> tuple[np.ndarray, np.ndarray]:
    """Hertz pressure at the centre of a ball's inner and outer raceway contact (Pa).

    :meth:`~ambcontact.machine.ball_bearing.BallSet.contact` at unit load,
    times ``Q^(1/3)``: a Hertz contact's ellipticity does not change with its
    load, and its ``p_max`` grows as ``Q^(1/3)`` [1], so one ellipse serves a
    whole history.

    Examples
    --------
    >>> b = BallSet(7, 11.5e-3, 43.5e-3, clearance=0.0)
    >>> inner, outer = raceway_pressures(b, np.array([5000.0]))
    >>> print(f"{inner[0] / 1e6:.0f} {b.contact(5000.0, True).max_pressure / 1e6:.0f} MPa")
    3570 3570 MPa
    """
    q = np.asarray(ball_load, dtype=float)
    if not np.all(np.isfinite(q) & (q >= 0.0)):
        raise ParameterError("ball_load", ball_load, "finite and >= 0 (N)")
    root = np.cbrt(q)
    return tuple(balls.contact(1.0, inner).max_pressure * root for inner in (True, False))


def _ball_tdb(result: MachineResult, tdb: str | int) -> tuple[TDBStation, int]:
    """The ball TDB named (or numbered) ``tdb`` and its index, or a ParameterError."""
    tdbs = result.machine.tdbs
    names = ", ".join(repr(t.name) for t in tdbs)
    if isinstance(tdb, str):
        index = next((i for i, t in enumerate(tdbs) if t.name == tdb), None)
        if index is None:
            raise ParameterError("tdb", tdb, f"the name of one of the machine's TDBs: {names}")
    elif isinstance(tdb, int) and not isinstance(tdb, bool) and -len(tdbs) <= tdb < len(tdbs):
        index = tdb % len(tdbs)
    else:
        raise ParameterError("tdb", tdb, f"a TDB's name or an index below {len(tdbs)} "
                             f"({names})")
    station = tdbs[index]
    if station.kind != "ball":
        raise ParameterError(f"tdb {station.name!r}", station.kind,
                             "a ball TDB (kind = \"ball\"): a bushing has no ball set, "
                             "no rating and no fatigue life here")
    return station, index


def _checked_samples(result: MachineResult, name: str, *arrays: np.ndarray) -> None:
    """Refuse a run with fewer than two samples or a non-finite one (a failed run's tail)."""
    if result.t.size < 2:
        raise ParameterError("result", f"{result.t.size} sample(s)",
                             "a run of at least two output samples (a longer t_end)")
    bad = sum(int(np.count_nonzero(~np.isfinite(a))) for a in arrays)
    if bad:
        raise ParameterError(f"result (TDB {name!r})", f"{bad} non-finite values",
                             f"a run whose samples are all finite (status: "
                             f"{result.status.value}); shorten t_end to where it ran")


def _loads_over_samples(d: np.ndarray, cage: np.ndarray, k_n: float, balls: int,
                        clearance: float) -> np.ndarray:
    """:func:`~.ball_bearing.ball_loads` at every sample at once, shape ``(samples, balls)``:
    the ring at ``d`` (complex, m), ball 0 at ``cage`` (rad); the same operations on each
    element, so the same loads to the bit."""
    psi = cage[:, None] + (2.0 * np.pi * np.arange(balls) / balls)[None, :]
    delta = d.real[:, None] * np.cos(psi) + d.imag[:, None] * np.sin(psi) - 0.5 * clearance
    return k_n * np.maximum(delta, 0.0) ** 1.5


def race_loads(result: MachineResult, tdb: str | int,
               internal_clearance: float | None = None) -> RaceLoads:
    """Ball loads, equivalent load and raceway pressures of a ball TDB over a run.

    Parameters
    ----------
    result : MachineResult
        A machine's run (a drop, or any run with a ball TDB).
    tdb : str or int
        The ball TDB's name or index among the machine's TDBs.
    internal_clearance : float, optional
        The ball set's diametral internal clearance as the run ran it (m), where it
        differs from the machine's: a coast-down's thermal preload, negative.

    Returns
    -------
    RaceLoads

    Raises
    ------
    ParameterError
        For an unknown TDB, a bushing, a run of fewer than two samples or
        with non-finite samples.
    """
    station, index = _ball_tdb(result, tdb)
    trace = result.tdbs[index]
    balls = station.ball_set()
    race = result.layout.offset(f"{station.name}:race")
    cage = result.states[:, race + 1]
    d = trace.ring_position - trace.base_position
    _checked_samples(result, station.name, d, cage, trace.race_speed)
    k_n, z = balls.stiffness_constant, balls.balls
    clearance = balls.clearance if internal_clearance is None else internal_clearance
    q = _loads_over_samples(d, cage, k_n, z, clearance)
    psi = cage[:, None] + 2.0 * np.pi * np.arange(z)[None, :] / z
    load = np.abs(np.sum(q * np.exp(1j * psi), axis=1))
    inner_pressure, outer_pressure = raceway_pressures(balls, q.max(axis=1))
    angle = np.concatenate(([0.0], np.cumsum(0.5 * (trace.race_speed[1:] + trace.race_speed[:-1])
                                             * np.diff(result.t))))
    return RaceLoads(time=result.t.copy(), ball_loads=q, equivalent_load=load,
                     inner_pressure=inner_pressure, outer_pressure=outer_pressure,
                     race_angle=angle,
                     displacement=d)


def point_load_histories(loads: RaceLoads, balls: BallSet, rotating: bool,
                         points: int = RACE_POINTS,
                         internal_clearance: float | None = None) -> np.ndarray:
    """The equivalent load ``y = P q(theta) / q_max`` felt by points of a race (N).

    Parameters
    ----------
    loads : RaceLoads
    balls : BallSet
        The TDB's ball set (its ``K_n`` cancels; its clearance sets the load zone).
    rotating : bool
        True: points of the inner race, turning with ``loads.race_angle``;
        False: points of the outer race, fixed in the housing.
    points : int
        Points equally spaced round the race, ``>= 4``.
    internal_clearance : float, optional
        As :func:`race_loads`' (the ball set's own if None).

    Returns
    -------
    numpy.ndarray, shape (points, samples)
    """
    if not (isinstance(points, int) and not isinstance(points, bool) and points >= 4):
        raise ParameterError("race_points", points, "an integer >= 4")
    start = loads.race_angle if rotating else np.zeros(loads.time.size)
    k_n = balls.stiffness_constant
    clearance = balls.clearance if internal_clearance is None else internal_clearance
    # q(theta) at the points: the ball set's own load law, with the points as its "balls"
    q = _loads_over_samples(loads.displacement, start, k_n, points, clearance)
    q_max = k_n * np.maximum(np.abs(loads.displacement) - 0.5 * clearance, 0.0) ** 1.5
    share = np.divide(q, q_max[:, None], out=np.zeros_like(q), where=q_max[:, None] > 0.0)
    return (loads.equivalent_load[:, None] * np.minimum(share, 1.0)).T


# ---------------------------------------------------------------------------
# One drop's life
# ---------------------------------------------------------------------------

@dataclass(frozen=True)
class DropLife:
    """Static overload and fatigue damage of one ball TDB from one run.

    Attributes
    ----------
    tdb : str
        The TDB's name.
    bearing_type : str
        The key of :data:`PERMISSIBLE_PRESSURE` the overload is judged by.
    peak_ball_load_N : float
        Largest elastic load of any ball (N).
    peak_inner_pressure_Pa, peak_outer_pressure_Pa : float
        Largest Hertz pressure at the inner and the outer raceway (Pa).
    permissible_pressure_Pa : float
        ISO 76's bound for the bearing type (Pa).
    static_overload_ratio : float
        The larger peak pressure over the bound.
    statically_overloaded : bool
        Whether that ratio exceeds 1.
    peak_equivalent_load_N : float
        Largest dynamic equivalent radial load ``P`` (N).
    dynamic_load_rating_N : float
        ``C_r`` of the ball set (ISO 281, from its geometry) (N).
    life_factor : float
        ``a_1 a_ISO`` of the rating life used.
    revolutions : float
        Inner race revolutions relative to the outer ring over the run.
    inner_cycles, outer_cycles : float
        Cycles counted at the most damaged point of each race.
    inner_damage, outer_damage : float
        Miner's sum at the most damaged point of each race.
    damage_per_drop : float
        The larger of the two.
    drops_to_end_of_life : float
        ``1 / damage_per_drop`` (``inf`` for a drop that never loaded the set).
    """

    tdb: str
    bearing_type: str
    peak_ball_load_N: float
    peak_inner_pressure_Pa: float
    peak_outer_pressure_Pa: float
    permissible_pressure_Pa: float
    static_overload_ratio: float
    statically_overloaded: bool
    peak_equivalent_load_N: float
    dynamic_load_rating_N: float
    life_factor: float
    revolutions: float
    inner_cycles: float
    outer_cycles: float
    inner_damage: float
    outer_damage: float
    damage_per_drop: float
    drops_to_end_of_life: float


def _worst_point(histories: np.ndarray, rating: float, life_factor: float
                 ) -> tuple[float, float]:
    """Miner's sum and cycles of the most damaged of the points' histories."""
    found = [count_load_cycles(h) for h in histories]
    damages = [miner_sum(c, rating, life_factor) for c in found]
    k = int(np.argmax(damages))
    return damages[k], found[k].total


def _check_sampling(loads: RaceLoads, name: str) -> None:
    """Refuse samples so sparse that the race turns past a cycle's peak between two."""
    turn = float(np.max(np.abs(np.diff(loads.race_angle)), initial=0.0))
    if turn > MAX_TURN_PER_SAMPLE:
        raise ParameterError(f"result (TDB {name!r})", f"{turn:.3g} rad between samples",
                             f"at most {MAX_TURN_PER_SAMPLE:.3g} rad of the race's turn "
                             "(16 samples a race revolution): raise "
                             "solver.samples_per_revolution")


def drop_life(result: MachineResult, tdb: str | int, *, bearing_type: str = "radial ball",
              life_factor: float = 1.0, race_points: int = RACE_POINTS,
              internal_clearance: float | None = None,
              loads: RaceLoads | None = None) -> DropLife:
    """Static overload (ISO 76) and fatigue damage (rainflow, Miner, ISO 281) of a ball TDB.

    The model is the module's (:mod:`ambcontact.machine.life`).

    Parameters
    ----------
    result : MachineResult
        The drop (any machine run with ball TDBs).
    tdb : str or int
        The ball TDB's name or index among the machine's TDBs.
    bearing_type : str
        ``"radial ball"`` (4,200 MPa) or ``"self-aligning ball"`` (4,600 MPa).
    life_factor : float
        ``a_1 a_ISO`` (ISO 281's life modification factors), 1 by default.
    race_points : int
        Points round each race whose histories are counted.
    internal_clearance : float, optional
        As :func:`race_loads`' (the ball set's own if None).
    loads : RaceLoads, optional
        The run's :func:`race_loads` at that clearance, where the caller has them already.

    Returns
    -------
    DropLife

    Raises
    ------
    ParameterError
        For an unknown TDB or a bushing, an unknown bearing type, a
        non-positive life factor, a run of fewer than two samples, with
        non-finite samples, or sampled more coarsely than 16 samples a
        race revolution.

    Examples
    --------
    The first 0.1 s of ``rigid-body-ball``'s drop:

    >>> from ambcontact.engine.model import Solver
    >>> from ambcontact.machine import AMBFailure, Gravity, MachineRun, Spin, simulate_machine
    >>> from ambcontact.presets import machine
    >>> run = MachineRun(solver=Solver(t_end=0.1), failure=AMBFailure(stations="all"),
    ...                  gravity=Gravity(acceleration=(0.0, -9.81)), spin=Spin(free=True))
    >>> life = drop_life(simulate_machine(machine("rigid-body-ball"), run), "nde-tdb")
    >>> bool(life.static_overload_ratio < 1), bool(0 < life.damage_per_drop < 1e-6)
    (True, True)
    """
    if not isinstance(bearing_type, str):
        raise ParameterError("bearing_type", bearing_type,
                             "one of " + ", ".join(map(repr, PERMISSIBLE_PRESSURE)))
    bound = permissible_pressure(bearing_type)
    _positive("life_factor", life_factor, "the product a_1 a_ISO")
    station, _ = _ball_tdb(result, tdb)
    if loads is None:
        loads = race_loads(result, tdb, internal_clearance)
    _check_sampling(loads, station.name)
    balls = station.ball_set()
    rating = balls.dynamic_load_rating
    inner_d, inner_n = _worst_point(point_load_histories(loads, balls, True, race_points,
                                                         internal_clearance),
                                    rating, life_factor)
    outer_d, outer_n = _worst_point(point_load_histories(loads, balls, False, race_points,
                                                         internal_clearance),
                                    rating, life_factor)
    damage = max(inner_d, outer_d)
    p_in, p_out = float(loads.inner_pressure.max()), float(loads.outer_pressure.max())
    ratio = max(p_in, p_out) / bound
    return DropLife(
        tdb=station.name, bearing_type=bearing_type,
        peak_ball_load_N=float(loads.ball_loads.max()),
        peak_inner_pressure_Pa=p_in, peak_outer_pressure_Pa=p_out,
        permissible_pressure_Pa=bound, static_overload_ratio=ratio,
        statically_overloaded=bool(ratio > 1.0),
        peak_equivalent_load_N=float(loads.equivalent_load.max()),
        dynamic_load_rating_N=rating, life_factor=float(life_factor),
        revolutions=loads.revolutions, inner_cycles=inner_n, outer_cycles=outer_n,
        inner_damage=inner_d, outer_damage=outer_d, damage_per_drop=damage,
        drops_to_end_of_life=1.0 / damage if damage > 0.0 else math.inf)


def drop_lives(result: MachineResult, **options) -> tuple[DropLife, ...]:
    """:func:`drop_life` of every ball TDB of the run's machine (bushings skipped).

    ``options`` are :func:`drop_life`'s keywords.
    """
    return tuple(drop_life(result, i, **options)
                 for i, t in enumerate(result.machine.tdbs) if t.kind == "ball")
