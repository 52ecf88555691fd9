"""The 1 s rotor drop by each Runge-Kutta scheme: DOP853 against DOPRI5, same run.

The case is ``bench_drop.py``'s: the shipped ``rigid-body-ball`` machine
dropped at full speed (every AMB fails at ``t = 0`` from the levitated rest
under gravity ``(0, -9.81)``, the spin free), run for ``--t-end`` seconds
at each ``--rtol`` by each scheme (``solver.scheme``). Per run: the wall
time (the median of ``--repeats`` warm runs, the schemes alternating so
that both see the same load on this shared machine), the steps, rejected
steps and right-hand-side evaluations (exact), and the accuracy over the
first ``--window`` seconds against the converged run (DOP853 at rtol 1e-11):

* ``trajectory_error``: the largest error of the rotor centre at either TDB
  plane or of either race's centre, over the clearance
  (``bench_machine.Accuracy``; a drop is chaotic, so only its first
  impacts compare);
* ``peak_error``: the largest relative error of the peak normal forces of
  the first 12 contact episodes at each plane.

The ratio is DOP853's time over DOPRI5's at the same rtol; at equal
accuracy compare the rows by their errors.

Usage::

    python benchmarks/bench_drop_schemes.py [--rtol 1e-5 1e-6 1e-7 1e-8] [--t-end 1.0]
        [--repeats 3] [--out FILE.json]
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).parent))
from ambcontact import presets
from ambcontact.machine import simulate_machine
from ambcontact.machine.packing import pack_machine
from bench_drop import drop_run
from bench_machine import Accuracy

SCHEMES = ("DOP853", "DOPRI5")
N_PEAKS = 12


def first_peaks(result) -> list[np.ndarray]:
    return [np.array([e.peak_force for e in tr.episodes[:N_PEAKS]]) for tr in result.tdbs]


def peak_error(peaks: list[np.ndarray], truth: list[np.ndarray]) -> float:
    worst = 0.0
    for p, q in zip(peaks, truth, strict=True):
        n = min(p.size, q.size)
        worst = max(worst, float(np.max(np.abs(p[:n] / q[:n] - 1.0))) if n else 0.0)
    return worst


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rtol", type=float, nargs="+", default=[1e-5, 1e-6, 1e-7, 1e-8])
    parser.add_argument("--t-end", type=float, default=1.0)
    parser.add_argument("--window", type=float, default=0.02)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--out", help="write the results as JSON")
    args = parser.parse_args(argv)
    case = presets.machine("rigid-body-ball")
    t_acc = max(0.1, args.window)
    truth_run = simulate_machine(case, drop_run(t_acc, 1e-11, "DOP853"))
    accuracy = Accuracy(case, pack_machine(case, drop_run(t_acc, 1e-6, "DOP853")), 1e-6)
    early = truth_run.t <= args.window
    truth = {"t": truth_run.t[early], "orbits": accuracy.orbits(truth_run.states[early]),
             "final": truth_run.states[early][-1]}
    truth_peaks = first_peaks(truth_run)
    rows = []
    for rtol in args.rtol:
        errors, walls, last = {}, {s: [] for s in SCHEMES}, {}
        for scheme in SCHEMES:
            short = simulate_machine(case, drop_run(t_acc, rtol, scheme))   # also compiles
            keep = short.t <= args.window
            errors[scheme] = {
                "trajectory_error": accuracy(short.t[keep], short.states[keep],
                                             short.states[keep][-1], truth)["trajectory_error"],
                "peak_error": peak_error(first_peaks(short), truth_peaks)}
        for _ in range(args.repeats):
            for scheme in SCHEMES:
                t0 = time.perf_counter()
                last[scheme] = simulate_machine(case, drop_run(args.t_end, rtol, scheme))
                walls[scheme].append(time.perf_counter() - t0)
        row = {"rtol": rtol}
        for scheme in SCHEMES:
            s = last[scheme].stats
            row[scheme] = {"wall_time_s": statistics.median(walls[scheme]), "steps": s.steps,
                           "rejected_steps": s.rejected_steps,
                           "rhs_evaluations": s.rhs_evaluations, "events": s.events,
                           **errors[scheme]}
            print(f"rtol {rtol:g} {scheme}: {row[scheme]['wall_time_s']:.3f} s, {s.steps} steps "
                  f"({s.rejected_steps} rejected), {s.rhs_evaluations} evaluations; error "
                  f"{errors[scheme]['trajectory_error']:.2e} c_r, peaks "
                  f"{errors[scheme]['peak_error']:.1e}", flush=True)
        row["time_ratio_dop853_over_dopri5"] = (row["DOP853"]["wall_time_s"]
                                               / row["DOPRI5"]["wall_time_s"])
        row["evaluation_ratio_dop853_over_dopri5"] = (row["DOP853"]["rhs_evaluations"]
                                                     / row["DOPRI5"]["rhs_evaluations"])
        rows.append(row)
    out = {"case": "rigid-body-ball drop at t = 0, free spin, gravity (0, -9.81)",
           "t_end_s": args.t_end, "accuracy_window_s": args.window,
           "repeats": args.repeats, "results": rows}
    if args.out:
        Path(args.out).write_text(json.dumps(out, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
