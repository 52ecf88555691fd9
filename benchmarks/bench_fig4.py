"""Time the Fig 1 contact run: compiled engine vs solve_ivp (DOP853, LSODA) on the reference RHS.

The case is ``presets.paper("fig1")``: linearised AMB, linear contact,
0.3 m/s kick along +x into persistent forward rub, 0.5 s, rtol 1e-8 (the
paper's Fig 4 kick with the linear AMB). Every integrator gets the same
``rtol`` and the same ``atol`` vector (:func:`ambcontact.crosscheck.reference.borrowed_packing`);
solve_ivp runs :func:`ambcontact.crosscheck.reference.reference_rhs` (plain Python)
segment by segment with contact onset and loss as terminal events
(:func:`ambcontact.crosscheck.reference.solve_reference`).

The engine integrates in the synchronously rotating frame by default
(``solver.frame``), where the settled rub is constant. So that the headline
ratio measures compilation and not the change of variables, solve_ivp runs
the same change of variables (:func:`ambcontact.crosscheck.reference.rotating_frame`);
the fixed-frame runs of both are reported beside it. The LSODA target is
checked against LSODA's faster frame.

Accuracy is checked, not assumed: a converged solution comes from the
engine at rtol 1e-12 in the fixed frame (checked against 1e-11 and against
the rotating frame), sampled on the output grid (64 a revolution). Every
method delivers those samples (solve_ivp through ``t_eval``), and its error
is the largest rotor or TDB position error over them, over the clearance
``c_r``; the final-state errors are reported too (velocities over ``c_r
max(Omega, wn)``), but they do not measure a run that ends on an attracting
rub. The timings are comparable only if the errors of the engine and of
each solve_ivp method are within ``ACCURACY_FACTOR`` of each other (each
method is tightened or loosened until they are); the script says so and
exits with status 2 when they are not. A method that is then still more
than ``BRACKET_FACTOR`` less accurate than the engine is also run one
decade tighter, which brackets its time at the engine's accuracy.

Run ``python benchmarks/bench_fig4.py`` (``--quick`` for a 0.1 s smoke
run). Results go to ``benchmarks/results/bench_fig4.json``
(``bench_fig4_quick.json`` with ``--quick``).
"""

from __future__ import annotations

import argparse
import json
import math
import os
import platform
import statistics
import sys
import time
from pathlib import Path

import numba
import numpy as np
import scipy

from ambcontact import presets, simulate
from ambcontact.crosscheck.reference import (
    borrowed_packing,
    in_disk_order,
    solve_reference,
    state_layout,
)

TARGETS = {"vs_dop853": 100.0, "vs_lsoda": 30.0, "engine_ms": 40.0}
ACCURACY_FACTOR = 10.0
BRACKET_FACTOR = 1.5  # a solve_ivp run less accurate than this also gets one tighter run
RESULTS = Path(__file__).resolve().parent / "results" / "bench_fig4.json"


def _errors(y: np.ndarray, y_ref: np.ndarray, scenario) -> tuple[float, float]:
    """Final-state error: (positions / c_r, velocities / (c_r max(Omega, wn)))."""
    lay = state_layout(scenario)
    c_r = scenario.system.tdb.clearance
    w = max(scenario.system.rotor.speed, scenario.system.amb.natural_frequency)
    pos, vel = [0, 1], [2, 3]
    if lay.tdb >= 0:
        pos += [lay.tdb, lay.tdb + 1]
        vel += [lay.tdb + 2, lay.tdb + 3]
    d = np.abs(np.asarray(y) - y_ref)
    return float(np.max(d[pos]) / c_r), float(np.max(d[vel]) / (c_r * w))


def _orbits(y: np.ndarray, scenario) -> np.ndarray:
    """Rotor and TDB positions (complex, one column each) from sampled states ``y``."""
    k = state_layout(scenario).tdb
    return np.stack([y[:, 0] + 1j * y[:, 1], y[:, k] + 1j * y[:, k + 1]], axis=1)


def _trajectory_error(orbits: np.ndarray, truth: dict, scenario) -> float:
    """Largest rotor or TDB position error over every output sample, over c_r."""
    return float(np.max(np.abs(orbits - truth["orbits"])) / scenario.system.tdb.clearance)


def _accuracy(final: np.ndarray, orbits: np.ndarray, truth: dict, scenario) -> dict:
    pos, vel = _errors(final, truth["final"], scenario)
    return dict(error=(pos, vel), trajectory_error=_trajectory_error(orbits, truth, scenario))


def _engine_orbits(res) -> np.ndarray:
    return np.stack([res.rotor_position, res.tdb_position], axis=1)


def _engine_row(case, repeats: int, truth: dict) -> dict:
    """Median wall time of ``repeats`` runs of ``case`` (after a warm-up) and its work."""
    simulate(case)
    walls, cores = [], []
    for _ in range(repeats):
        start = time.perf_counter()
        res = simulate(case)
        walls.append(time.perf_counter() - start)
        cores.append(res.stats.wall_time_s)
    frame = case.solver.frame
    return dict(method=f"engine (compiled DOP853, {frame})", frame=frame, rtol=case.solver.rtol,
                wall_s=statistics.median(walls), integrator_only_s=statistics.median(cores),
                steps=res.stats.steps, nfev=res.stats.rhs_evaluations, events=res.stats.events,
                episodes=len(res.episodes), in_contact_at_end=res.in_contact_at_end,
                success=res.status.ok, message=res.status.value,
                **_accuracy(in_disk_order(res), _engine_orbits(res), truth, case))


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="0.1 s run for smoke testing")
    parser.add_argument("--repeats", type=int, default=None,
                        help="engine timing repeats (default 15, 5 with --quick)")
    parser.add_argument("--cap", type=float, default=300.0,
                        help="wall-time cap of each solve_ivp method and its retries (s)")
    parser.add_argument("--output", type=Path, default=None,
                        help=f"results file (default {RESULTS.name}, "
                             "bench_fig4_quick.json with --quick)")
    args = parser.parse_args(argv)
    if args.output is None:
        args.output = RESULTS.with_name("bench_fig4_quick.json") if args.quick else RESULTS

    case = presets.paper("fig1")
    t_end = 0.1 if args.quick else case.solver.t_end
    case = case.replace(solver=case.solver.replace(t_end=t_end))
    rtol = case.solver.rtol
    repeats = args.repeats or (5 if args.quick else 15)
    print(f"case: paper fig1 (linear AMB, linear contact, 0.3 m/s kick), t_end = {t_end} s, "
          f"rtol = {rtol:g}, atol = rtol x natural size (packing)")

    # converged solution: the fixed-frame equations as written, sampled on the output
    # grid, checked against a looser run and against the rotating frame
    fine = {(frame, r): simulate(case.with_solver(rtol=r, frame=frame))
            for frame, r in (("fixed", 1e-12), ("fixed", 1e-11), ("rotating", 1e-12))}
    best_run = fine["fixed", 1e-12]
    truth = dict(t=best_run.t, final=in_disk_order(best_run), orbits=_engine_orbits(best_run))
    checks = {key: _accuracy(in_disk_order(r), _engine_orbits(r), truth, case)
              for key, r in fine.items() if key != ("fixed", 1e-12)}
    for (frame, r), acc in checks.items():
        print(f"converged reference (engine rtol 1e-12, fixed frame) against the engine at "
              f"rtol {r:g}, {frame} frame: trajectory {acc['trajectory_error']:.2e} c_r, "
              f"final positions {acc['error'][0]:.2e} c_r, velocities {acc['error'][1]:.2e}")

    # engine: warm-up (compilation), then the median of several runs, in each frame
    rows = []
    for frame in ("rotating", "fixed"):
        rows.append(_engine_row(case.with_solver(frame=frame), repeats, truth))
        print(f"{rows[-1]['method']}: median of {repeats} runs {rows[-1]['wall_s'] * 1e3:.1f} ms "
              f"(integrator alone {rows[-1]['integrator_only_s'] * 1e3:.1f} ms), "
              f"{rows[-1]['steps']} steps, {rows[-1]['episodes']} contact episodes, "
              f"persistent rub at end: {rows[-1]['in_contact_at_end']}")
    engine, engine_fixed = rows
    engine_s = engine["wall_s"]

    def run(method: str, frame: str, rt: float, cap: float | None) -> dict:
        print(f"running solve_ivp {method} at rtol {rt:g} on the reference RHS, {frame} frame"
              + (f" (cap {cap:.0f} s)" if cap else "") + " ...", flush=True)
        # sampled on the engine's output grid: both sides deliver the same samples
        sol = solve_reference(case, method=method, rtol=rt, max_wall_time=cap, frame=frame,
                              t_eval=truth["t"])
        accuracy = (_accuracy(sol.y_final, _orbits(sol.y, case), truth, case) if sol.success
                    else dict(error=None, trajectory_error=None))
        row = dict(method=f"solve_ivp {method} (reference RHS, {frame})", frame=frame, rtol=rt,
                   wall_s=sol.wall_time_s, integrator_only_s=None, steps=None,
                   nfev=sol.nfev, njev=sol.njev, events=int(sol.event_times.size),
                   success=sol.success, message=sol.message, t_final=sol.t_final, **accuracy)
        rows.append(row)
        return row

    def error_factor(row: dict, base: dict) -> float | None:
        """Trajectory error of ``row`` over ``base``'s (both floored at 1e-3 rtol).

        The whole sampled run, not the final state: the settled rub is an
        attracting equilibrium in the rotating frame, which any method lands
        on exactly whatever its error on the way.
        """
        if not row["success"]:
            return None
        floor = rtol * 1e-3
        return max(row["trajectory_error"], floor) / max(base["trajectory_error"], floor)

    def at_equal_accuracy(method: str, frame: str, base: dict, budget: float
                          ) -> tuple[dict, dict]:
        """``method`` at ``base``'s rtol, then tightened or loosened until its error matches."""
        first = row = run(method, frame, rtol, budget)
        budget -= row["wall_s"]
        rt = rtol
        while row["success"] and budget > 0:
            factor = error_factor(row, base)
            if factor > ACCURACY_FACTOR and rt > 1e-12:
                rt /= 10.0
            elif factor < 1.0 / ACCURACY_FACTOR and rt < 1e-4:
                rt *= 10.0  # more accurate than the engine: let it be as cheap as it can
            else:
                break
            row = run(method, frame, rt, budget)
            budget -= row["wall_s"]
        return first, row

    # (key, label, solve_ivp row, engine row it is timed against). The headline pairs
    # one scheme on one set of equations in one frame: the engine against solve_ivp
    # running the same change of variables in Python, at equal accuracy.
    comparisons = []

    def compare(key: str, method: str, frame: str, base: dict) -> tuple[dict, dict]:
        first, equal = at_equal_accuracy(method, frame, base, args.cap)
        label = f"{method}, {frame} frame"
        if base is not engine:
            label += f" (engine {base['frame']})"
        if equal is not first:
            comparisons.append((f"{key}_same_rtol", f"{label}, same rtol", first, base))
        comparisons.append((key, f"{label}, rtol {equal['rtol']:g}", equal, base))
        factor = error_factor(equal, base)
        if factor is not None and factor > BRACKET_FACTOR and equal["rtol"] > 1e-12:
            # within ACCURACY_FACTOR but still less accurate than the engine: one run
            # tighter brackets the time solve_ivp needs for the engine's accuracy
            tighter = run(method, frame, equal["rtol"] / 10.0, args.cap)
            comparisons.append((f"{key}_tighter", f"{label}, rtol {tighter['rtol']:g}",
                                tighter, base))
        return first, equal

    compare("vs_dop853", "DOP853", "rotating", engine)
    plain, _ = compare("fixed_frame_vs_dop853_fixed_frame", "DOP853", "fixed", engine_fixed)
    # what a user gets against writing the model as is for solve_ivp
    comparisons.append(("vs_dop853_fixed_frame", "DOP853, fixed frame, same rtol", plain,
                        engine))
    lsoda = {frame: compare(f"vs_lsoda_{frame}", "LSODA", frame, engine)[1]
             for frame in ("rotating", "fixed")}
    # LSODA's target is checked against its faster frame, at equal accuracy
    best = min(lsoda.values(), key=lambda row: row["wall_s"] if row["success"] else math.inf)
    comparisons.append(("vs_lsoda", f"LSODA, faster frame ({best['frame']}), "
                        f"rtol {best['rtol']:g}", best, engine))

    print()
    print(f"{'method':48s} {'rtol':>6s} {'wall time':>11s} {'steps':>8s} {'nfev':>9s} "
          f"{'events':>6s} {'traj err/c_r':>12s} {'final pos':>10s} {'final vel':>10s}")
    for row in rows:
        err = row["error"]
        err_s = (f"{row['trajectory_error']:12.2e} {err[0]:10.2e} {err[1]:10.2e}" if err
                 else f"{'n/a':>12s} {'n/a':>10s} {'n/a':>10s}")
        wall = (f"{row['wall_s'] * 1e3:.1f} ms" if row["wall_s"] < 10
                else f"{row['wall_s']:.2f} s")
        steps = "n/a" if row["steps"] is None else str(row["steps"])
        print(f"{row['method']:48s} {row['rtol']:6.0e} {wall:>11s} {steps:>8s} "
              f"{row['nfev']:9d} {row['events']:6d} {err_s}")
        if not row["success"]:
            print(f"    ({row['message']})")
    print()
    ratios, verdicts = {}, {}
    for key, label, row, base in comparisons:
        ratio = row["wall_s"] / base["wall_s"]
        ratios[key] = ratio
        target = TARGETS.get(key)
        factor = error_factor(row, base)
        same = factor is not None and 1.0 / ACCURACY_FACTOR <= factor <= ACCURACY_FACTOR
        verdicts[key] = dict(ratio=ratio, target=target, engine=base["method"],
                             met=None if target is None else ratio >= target,
                             error_ratio=factor, equal_accuracy=same,
                             lower_bound=not row["success"])
        note = ("capped: no final state, the ratio is a lower bound" if factor is None else
                f"error ratio {factor:.2g} ({'within' if same else 'OUTSIDE'} "
                f"x{ACCURACY_FACTOR:g})")
        goal = ("" if target is None else
                f" (target >= {target:g}x: {'met' if ratio >= target else 'MISSED'})")
        print(f"engine vs {label:50s}: {ratio:7.1f}x{goal}; {note}")
    ratios["rotating_frame_gain"] = engine_fixed["wall_s"] / engine_s
    print(f"the rotating frame makes the engine {ratios['rotating_frame_gain']:.1f}x faster "
          f"({engine_fixed['steps']} -> {engine['steps']} steps)")
    ms = engine_s * 1e3
    print(f"engine absolute: {ms:.1f} ms (target < {TARGETS['engine_ms']:g} ms: "
          f"{'met' if ms < TARGETS['engine_ms'] else 'MISSED'})")
    accuracy_ok = all(verdicts[key]["equal_accuracy"] or verdicts[key]["lower_bound"]
                      for key in ("vs_dop853", "fixed_frame_vs_dop853_fixed_frame", "vs_lsoda"))
    # equal-rtol rows are listed for reference; only the equal-accuracy ones carry targets
    if not accuracy_ok:
        print("ACCURACY CHECK FAILED: no equal-accuracy comparison for every method")

    out = dict(
        case="paper fig1 (linear AMB, 0.3 m/s kick into persistent rub)", t_end=t_end,
        rtol=rtol, atol=borrowed_packing(case).atol.tolist(), quick=args.quick, repeats=repeats,
        converged=dict(method="engine rtol 1e-12, fixed frame",
                       checks=[dict(frame=frame, rtol=r, trajectory_over_cr=acc["trajectory_error"],
                                    final_pos_over_cr=acc["error"][0],
                                    final_vel=acc["error"][1])
                               for (frame, r), acc in checks.items()]),
        accuracy_measure="largest rotor or TDB position error over the output samples / c_r",
        rows=[{**r, "error_pos_over_cr": r["error"][0] if r["error"] else None,
               "error_vel": r["error"][1] if r["error"] else None} for r in rows],
        ratios=ratios, verdicts=verdicts, engine_ms=ms, targets=TARGETS,
        accuracy_factor=ACCURACY_FACTOR, accuracy_ok=accuracy_ok,
        machine=dict(platform=platform.platform(), processor=platform.processor(),
                     cpus=os.cpu_count(), python=sys.version.split()[0],
                     numpy=np.__version__, scipy=scipy.__version__, numba=numba.__version__),
        date=time.strftime("%Y-%m-%dT%H:%M:%S%z"),
    )
    for r in out["rows"]:
        r.pop("error")
    args.output.parent.mkdir(parents=True, exist_ok=True)
    args.output.write_text(json.dumps(out, indent=2, default=_jsonable) + "\n")
    print(f"written {args.output}")
    return 0 if accuracy_ok else 2


def _jsonable(value):
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, float) and not math.isfinite(value):
        return None
    raise TypeError(type(value).__name__)


if __name__ == "__main__":
    sys.exit(main())
