"""Run a scenario through the compiled integrator and collect a :class:`Result`.

>>> from ambcontact import presets, simulate
>>> case = presets.paper("fig3")
>>> result = simulate(case)
>>> result.status.ok, result.in_contact_at_end
(True, False)
"""

from __future__ import annotations

import logging
import math
import time

import numpy as np

from . import integrator
from .checkpoint import Checkpoint, continued_run
from .model import Scenario
from .packing import Packed, pack
from .physics import layout as L
from .physics.rhs import diagnostics, penetration_of
from .result import ContactEpisode, Result, SolverStats, Status

log = logging.getLogger(__name__)


def output_times(scenario: Scenario) -> np.ndarray:
    """Uniform output grid from 0 to ``t_end`` (inclusive where it falls on the grid)."""
    dt = 2.0 * math.pi / scenario.system.rotor.speed / scenario.solver.samples_per_revolution
    n = math.floor(scenario.solver.t_end / dt * (1 + 1e-12)) + 1
    return np.arange(n) * dt


def _episodes(ev_time: np.ndarray, ev_kind: np.ndarray, ev_peak: np.ndarray,
              started_in_contact: bool, in_contact_at_end: bool, final_peak: float
              ) -> tuple[ContactEpisode, ...]:
    """Pair onset and loss events into episodes."""
    episodes = []
    start = 0.0 if started_in_contact else None
    for t, kind, peak in zip(ev_time, ev_kind, ev_peak, strict=True):
        if kind == integrator.EV_ONSET:
            start = float(t)
        elif start is not None:
            episodes.append(ContactEpisode(start, float(t), float(peak)))
            start = None
    if in_contact_at_end and start is not None:
        episodes.append(ContactEpisode(start, None, float(final_peak)))
    return tuple(episodes)


def _fresh_start(packed: Packed, scenario: Scenario) -> dict:
    """Integrator state at ``t = 0``: the packed initial state, the first trial step."""
    y = packed.y0.copy()
    in_contact = bool(penetration_of(0.0, y, packed.p, packed.ip) > 0.0)
    h = integrator.initial_step(0.0, y, packed.p, packed.ip, scenario.solver.rtol, packed.atol,
                                packed.max_step)
    empty = np.empty(0)
    return dict(status=integrator.ST_SUCCESS, t_final=0.0, y_final=y, step=h,
                in_contact=in_contact, peak=0.0, started_in_contact=in_contact,
                y_out=np.empty((0, y.size)), ev_time=empty, ev_kind=np.empty(0, np.int64),
                ev_peak=empty, totals=np.zeros(3, dtype=np.int64))


def _run_segments(packed: Packed, scenario: Scenario, t_out: np.ndarray, progress,
                  start: dict | None = None) -> dict:
    """Integrate in segments (one per progress tick) and concatenate.

    ``start`` is the run so far (as returned by this function, stopped at
    a breakpoint); without it the run starts at ``t = 0``.
    """
    start = _fresh_start(packed, scenario) if start is None else start
    p = packed.p.copy()
    y = start["y_final"].copy()
    t, h = start["t_final"], start["step"]
    in_contact, peak = start["in_contact"], start["peak"]
    rtol = scenario.solver.rtol
    ys = [start["y_out"]]
    evs = [(start["ev_time"], start["ev_kind"], start["ev_peak"])]
    totals = start["totals"].copy()
    status = start["status"]
    t_end = scenario.solver.t_end
    n_seg = 1 if progress is None else max(1, min(200, int(t_end / (20 * (t_out[1] - t_out[0])))))
    edges = np.linspace(t, t_end, n_seg + 1)
    for k in range(n_seg if status == integrator.ST_SUCCESS else 0):
        lo = np.searchsorted(t_out, edges[k], side="left" if k == 0 and t == 0.0 else "right")
        hi = np.searchsorted(t_out, edges[k + 1], side="right")
        steps_left = scenario.solver.max_steps - int(totals[0])
        out = integrator.integrate(t, edges[k + 1], y, h, in_contact, peak, p, packed.ip, rtol,
                                   packed.atol, packed.max_step, steps_left, t_out[lo:hi],
                                   packed.breakpoints)
        (status, t, y, h, in_contact, peak, y_out, _, ev_t, ev_k, ev_p, _,
         n_steps, n_rej, n_rhs) = out
        ys.append(y_out)
        evs.append((ev_t, ev_k, ev_p))
        totals += (n_steps, n_rej, n_rhs)
        if progress is not None:
            progress(t / t_end)
        if status != integrator.ST_SUCCESS:
            break
    return finish_run(t_out.size, ys, evs, status=status, t_final=t, y_final=y, step=h,
                      in_contact=in_contact, peak=peak,
                      started_in_contact=start["started_in_contact"], totals=totals)


def _padded(parts: list[np.ndarray], rows: int, columns: int) -> np.ndarray:
    """The pieces stacked, NaN below them up to ``rows`` (the samples a failed run missed)."""
    out = np.full((rows, columns), np.nan)
    done = np.concatenate(parts)
    out[: done.shape[0]] = done
    return out


def finish_run(n_out: int, ys: list[np.ndarray], evs: list[tuple], diags=None, **state) -> dict:
    """The run dict :func:`_collect` reads, from the pieces of a segmented integration.

    ``ys`` (and ``diags``, diagnostics evaluated per segment) are the
    sampled pieces, ``evs`` the ``(time, kind, peak)`` event arrays of
    each segment; ``state`` the integrator's final state and counters.
    """
    run = dict(state, y_out=_padded(ys, n_out, ys[0].shape[1]),
               ev_time=np.concatenate([e[0] for e in evs]),
               ev_kind=np.concatenate([e[1] for e in evs]),
               ev_peak=np.concatenate([e[2] for e in evs]))
    if diags is not None:
        run["diag"] = _padded(diags, n_out, L.N_DIAGNOSTICS)
    return run


def simulate(scenario: Scenario, *, progress=None, start: Checkpoint | None = None) -> Result:
    """Simulate ``scenario`` and return its :class:`~ambcontact.result.Result`.

    Parameters
    ----------
    scenario : Scenario
        The system, initial state, inputs and solver settings.
    progress : callable, optional
        Called with the fraction done (0 to 1) as the run proceeds; the run
        is then split into segments (same answer to within the tolerance).
    start : Checkpoint, optional
        Continue from the end of this scenario's history (see
        :mod:`ambcontact.checkpoint`) instead of running it again; the
        result is the same as without it.

    Returns
    -------
    Result
        Its ``status`` says whether the end time was reached; samples
        after a failure are NaN.
    """
    if not isinstance(scenario, Scenario):
        raise TypeError(f"simulate() takes a Scenario, not {type(scenario).__name__}")
    packed = pack(scenario)
    t_out = output_times(scenario)
    clock = time.perf_counter()
    begun = None if start is None else continued_run(scenario, start)
    run = _run_segments(packed, scenario, t_out, progress, begun)
    wall = time.perf_counter() - clock
    result = _collect(scenario, packed, t_out, run, wall)
    log.info("%s at t = %.6g s: %d steps (%d rejected), %d contact episodes, %.3f s",
             result.status.value, result.t_final, result.stats.steps,
             result.stats.rejected_steps, len(result.episodes), wall)
    return result


def _collect(scenario: Scenario, packed: Packed, t_out: np.ndarray, run: dict,
             wall: float) -> Result:
    """Build the Result: state columns, diagnostics, episodes and statistics."""
    y = run["y_out"]
    diag = run.get("diag")  # a supervised run evaluates them with the inputs of each interval
    if diag is None:
        diag = diagnostics(t_out, np.nan_to_num(y), packed.p, packed.ip)
    diag[np.isnan(y[:, 0])] = np.nan
    cplx = lambda a, b: diag[:, a] + 1j * diag[:, b]  # noqa: E731
    nonlinear = packed.ip[L.IP_AMB_MODEL] == L.AMB_NONLINEAR
    episodes = _episodes(run["ev_time"], run["ev_kind"], run["ev_peak"],
                         run["started_in_contact"], run["in_contact"], run["peak"])
    n_steps, n_rej, n_rhs = (int(v) for v in run["totals"])
    return Result(
        scenario=scenario,
        status=Status.from_code(int(run["status"])),
        t_final=float(run["t_final"]),
        t=t_out,
        rotor_position=y[:, L.X] + 1j * y[:, L.Y],
        rotor_velocity=y[:, L.VX] + 1j * y[:, L.VY],
        tdb_position=cplx(L.D_TDB_X, L.D_TDB_Y),
        tdb_velocity=cplx(L.D_TDB_VX, L.D_TDB_VY),
        base_position=cplx(L.D_BASE_X, L.D_BASE_Y),
        normal_force=diag[:, L.D_NORMAL_FORCE],
        friction_force=diag[:, L.D_FRICTION_FORCE],
        penetration=diag[:, L.D_PENETRATION],
        amb_force=cplx(L.D_AMB_FX, L.D_AMB_FY),
        coil_currents=diag[:, L.D_CURRENT_XP:L.D_CURRENT_YM + 1].copy() if nonlinear else None,
        episodes=episodes,
        stats=SolverStats(steps=n_steps, rejected_steps=n_rej, rhs_evaluations=n_rhs,
                          events=int(run["ev_time"].size), wall_time_s=wall),
        final_state=np.asarray(run["y_final"]).copy(),
    )
