"""Time the Fig 4 contact run: compiled engine vs solve_ivp (DOP853, LSODA) on the reference RHS.

The case is ``presets.paper("fig1")``: linearised AMB, linear contact,
0.3 m/s kick along +x into persistent forward rub, 0.5 s, rtol 1e-8 (the
paper's Fig 4 kick with the linear AMB). All three integrators get the same
``rtol`` and the same ``atol`` vector (:func:`ambcontact.packing.pack`);
solve_ivp runs :func:`ambcontact.reference.reference_rhs` (plain Python)
segment by segment with contact onset and loss as terminal events
(:func:`ambcontact.reference.solve_reference`).

Accuracy is checked, not assumed: a converged final state comes from the
engine at rtol 1e-12 (cross-checked against the engine at 1e-11), and each
method's final-state error is reported (positions relative to the
clearance ``c_r``, velocities relative to ``c_r max(Omega, wn)``). The
timings are comparable only if the errors of the engine and of each
solve_ivp method are within ``ACCURACY_FACTOR`` of each other; the script
says so and exits with status 2 when they are not.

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
from ambcontact.packing import pack
from ambcontact.reference import solve_reference, state_layout

TARGETS = {"vs_dop853": 100.0, "vs_lsoda": 30.0, "engine_ms": 40.0}
ACCURACY_FACTOR = 10.0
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


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="0.1 s run for smoke testing")
    parser.add_argument("--repeats", type=int, default=None,
                        help="engine timing repeats (default 15, 5 with --quick)")
    parser.add_argument("--lsoda-cap", type=float, default=300.0,
                        help="wall-time cap of the LSODA run (s)")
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

    # converged final state
    fine = {r: simulate(case.replace(solver=case.solver.replace(rtol=r))) for r in (1e-11, 1e-12)}
    y_true = fine[1e-12].final_state
    conv_pos, conv_vel = _errors(fine[1e-11].final_state, y_true, case)
    print(f"converged reference: engine rtol 1e-12; engine 1e-11 differs by {conv_pos:.2e} c_r "
          f"(positions), {conv_vel:.2e} (velocities)")

    # engine: warm-up (compilation), then the median of several runs
    simulate(case)
    walls, cores = [], []
    for _ in range(repeats):
        start = time.perf_counter()
        res = simulate(case)
        walls.append(time.perf_counter() - start)
        cores.append(res.stats.wall_time_s)
    engine_s = statistics.median(walls)
    rows = [dict(method="engine (compiled DOP853)", rtol=rtol, wall_s=engine_s,
                 integrator_only_s=statistics.median(cores), steps=res.stats.steps,
                 nfev=res.stats.rhs_evaluations, events=res.stats.events,
                 success=res.status.ok, message=res.status.value,
                 error=_errors(res.final_state, y_true, case))]
    print(f"engine: median of {repeats} runs {engine_s * 1e3:.1f} ms "
          f"(integrator alone {rows[0]['integrator_only_s'] * 1e3:.1f} ms), "
          f"{len(res.episodes)} contact episodes, persistent rub at end: {res.in_contact_at_end}")

    engine_err = max(rows[0]["error"][0], rtol * 1e-3)

    def run(method: str, rt: float, cap: float | None) -> dict:
        print(f"running solve_ivp {method} at rtol {rt:g} on the reference RHS"
              + (f" (cap {cap:.0f} s)" if cap else "") + " ...", flush=True)
        sol = solve_reference(case, method=method, rtol=rt, max_wall_time=cap)
        row = dict(method=f"solve_ivp {method} (reference RHS)", rtol=rt, wall_s=sol.wall_time_s,
                   integrator_only_s=None, steps=sol.n_steps, nfev=sol.nfev, njev=sol.njev,
                   events=int(sol.event_times.size), success=sol.success, message=sol.message,
                   t_final=sol.t_final,
                   error=_errors(sol.y_final, y_true, case) if sol.success else None)
        rows.append(row)
        return row

    def error_factor(row: dict) -> float | None:
        """Final position error of ``row`` over the engine's (floored at 1e-3 rtol)."""
        return None if not row["success"] else max(row["error"][0], rtol * 1e-3) / engine_err

    comparisons = [("vs_dop853", "DOP853, same rtol", run("DOP853", rtol, None))]
    lsoda = run("LSODA", rtol, args.lsoda_cap)
    comparisons.append(("vs_lsoda", "LSODA, same rtol", lsoda))
    # LSODA's error at the same rtol need not match: tighten it until it does
    budget = args.lsoda_cap - lsoda["wall_s"]
    rt = rtol
    while (lsoda["success"] and error_factor(lsoda) > ACCURACY_FACTOR and rt > 1e-12
           and budget > 0):
        rt /= 10.0
        lsoda = run("LSODA", rt, budget)
        budget -= lsoda["wall_s"]
    if lsoda is not comparisons[-1][2]:
        comparisons.append(("vs_lsoda_equal_accuracy", f"LSODA, rtol {rt:g} (equal accuracy)",
                            lsoda))

    print()
    print(f"{'method':36s} {'rtol':>6s} {'wall time':>11s} {'steps':>8s} {'nfev':>9s} "
          f"{'events':>6s} {'err pos/c_r':>12s} {'err vel':>9s}")
    for row in rows:
        err = row["error"]
        err_s = f"{err[0]:12.2e} {err[1]:9.2e}" if err else f"{'n/a':>12s} {'n/a':>9s}"
        wall = (f"{row['wall_s'] * 1e3:.1f} ms" if row["wall_s"] < 10
                else f"{row['wall_s']:.2f} s")
        print(f"{row['method']:36s} {row['rtol']:6.0e} {wall:>11s} {row['steps']:8d} "
              f"{row['nfev']:9d} {row['events']:6d} {err_s}")
        if not row["success"]:
            print(f"    ({row['message']})")
    print()
    ratios, verdicts = {}, {}
    for key, label, row in comparisons:
        ratio = row["wall_s"] / engine_s
        ratios[key] = ratio
        target = TARGETS["vs_dop853" if "dop853" in key else "vs_lsoda"]
        factor = error_factor(row)
        same = factor is not None and 1.0 / ACCURACY_FACTOR <= factor <= ACCURACY_FACTOR
        verdicts[key] = dict(ratio=ratio, target=target, met=ratio >= target,
                             error_ratio=factor, equal_accuracy=same,
                             lower_bound=not row["success"])
        note = ("capped: no final state, the ratio is a lower bound" if factor is None else
                f"error ratio {factor:.2g} ({'within' if same else 'OUTSIDE'} "
                f"x{ACCURACY_FACTOR:g})")
        print(f"engine vs {label:34s}: {ratio:7.1f}x (target >= {target:g}x: "
              f"{'met' if ratio >= target else 'MISSED'}); {note}")
    ms = engine_s * 1e3
    print(f"engine absolute: {ms:.1f} ms (target < {TARGETS['engine_ms']:g} ms: "
          f"{'met' if ms < TARGETS['engine_ms'] else 'MISSED'})")
    accuracy_ok = verdicts["vs_dop853"]["equal_accuracy"] and any(
        v["equal_accuracy"] or v["lower_bound"] for k, v in verdicts.items() if "lsoda" in k)
    if not accuracy_ok:
        print("ACCURACY CHECK FAILED: no equal-accuracy comparison for every method")

    out = dict(
        case="paper fig1 (linear AMB, 0.3 m/s kick into persistent rub)", t_end=t_end,
        rtol=rtol, atol=pack(case).atol.tolist(), quick=args.quick, repeats=repeats,
        converged=dict(method="engine rtol 1e-12", check="engine rtol 1e-11",
                       difference_pos_over_cr=conv_pos, difference_vel=conv_vel),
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
