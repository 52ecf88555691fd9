"""Time a rotor drop: compiled engine vs solve_ivp (LSODA, Radau) on the reference RHS.

The case is the shipped ``rigid-body-ball`` machine (two 6010-size ball
TDBs whose races spin up, Hunt-Crossley journal-on-race contacts) dropped
at full speed: every AMB fails at ``t = 0`` from the levitated rest under
gravity ``(0, -9.81)``, the spin a free state slowed by the friction. So
that no integrator steps over the failure's jump, the failure is at 0.

Method (as ``bench_machine.py``, whose segment-restarting solve_ivp driver
and accuracy measure are reused): every integrator gets the same ``rtol``,
the same ``atol`` vector and the same largest step
(:func:`ambcontact.machine.packing.pack_machine`); solve_ivp runs
:func:`ambcontact.crosscheck.machine_reference.reference_machine_rhs` in the
fixed frame (the engine's frame for a free spin), with contact onset and
loss at each plane as terminal events. The converged solution is the
engine at rtol 1e-11; the error is the largest error over the samples of
the rotor centre at either TDB plane or of either race's centre, over the
clearance, within the first ``--window`` seconds: a drop's bouncing is
chaotic, so runs at different tolerances part after some impacts (over
0.2 s the engine at rtol 1e-8 ends 0.9 ``c_r`` from the converged run) and
only the first impacts are comparable. The timings are of the whole run.
The engine's time is the median of three warm runs; solve_ivp runs once
each, within a wall-time budget (``--budget``), and a method that runs out
of it is reported as at least that slow.

Equal accuracy: with ``--ladder RTOL ...`` each solve_ivp method runs at
those tolerances, loosest first, until one is at least as accurate as the
engine (its trajectory error at most the engine's); that run is the
method's time at equal accuracy, and the headline ratio is the faster of
the two methods' against the engine (``equal_accuracy`` in the results). A
method that is never as accurate within the ladder, or runs out of its
budget, is reported as such. ``--rhs compiled`` gives solve_ivp the engine's
own compiled right-hand side (``integration.evaluate_fixed``) instead of the
plain-numpy reference: integrator against integrator, at a cost per call
of a few microseconds rather than Python's.

Usage::

    python benchmarks/bench_drop.py [--t-end 0.2] [--rtol 1e-8] [--budget 600]
        [--ladder 1e-8 1e-9 ...] [--rhs reference|compiled] [--out FILE.json]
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
from ambcontact.engine import integration
from ambcontact.engine.model import Solver
from ambcontact.machine import (
    AMBFailure,
    Gravity,
    MachineRun,
    Spin,
    simulate_machine,
)
from ambcontact.machine.packing import pack_machine
from ambcontact.physics import layout as ML
from bench_machine import Accuracy, solve_machine_reference

RTOL = 1e-8


def drop_run(t_end: float, rtol: float, scheme: str = "auto") -> MachineRun:
    return MachineRun(solver=Solver(t_end=t_end, rtol=rtol, frame="fixed", max_steps=10**8,
                                    scheme=scheme),
                      failure=AMBFailure(stations="all", time=0.0),
                      gravity=Gravity(acceleration=(0.0, -9.81)), spin=Spin(free=True))


def compiled_rhs(machine, run):
    """The engine's own right-hand side in the fixed frame, the failure acting from 0."""
    packed = pack_machine(machine, run)
    p = packed.p.copy()
    p[ML.P_SEGMENT_START] = 0.0
    model = packed.model(p)

    def rhs(t: float, y: np.ndarray) -> np.ndarray:
        return integration.evaluate_fixed(t, y, model, machine.speed, packed.n_contacts)[0]
    return rhs


def time_engine(case, run, error) -> tuple[dict, np.ndarray]:
    """The engine's median wall time over three warm runs, its counts and its error, and
    its output times."""
    simulate_machine(case, run)                      # compile
    walls, result = [], None
    for _ in range(3):
        t0 = time.perf_counter()
        result = simulate_machine(case, run)
        walls.append(time.perf_counter() - t0)
    row = {"wall_time_s": statistics.median(walls), "steps": result.stats.steps,
           "rejected_steps": result.stats.rejected_steps,
           "rhs_evaluations": result.stats.rhs_evaluations,
           "events": result.stats.events, **error(result.t, result.states)}
    print(f"engine: {row['wall_time_s'] * 1e3:.1f} ms, {row['steps']} steps "
          f"({row['rejected_steps']} rejected), error {row['trajectory_error']:.2e} c_r")
    return row, result.t


def time_solve_ivp(case, run, method, t_eval, error, engine, budget, rhs) -> dict:
    """One solve_ivp run within ``budget`` seconds, its error and its ratio to the engine."""
    sol = solve_machine_reference(case, run, method, t_eval, max_wall_time=budget, rhs=rhs)
    row = {"rtol": run.solver.rtol, "wall_time_s": sol.wall_time_s,
           "success": bool(sol.success), "message": sol.message, "nfev": sol.nfev,
           "njev": sol.njev}
    if sol.success:
        row.update(error(sol.t, sol.y))
        row["ratio"] = sol.wall_time_s / engine["wall_time_s"]
        text = f"error {row['trajectory_error']:.2e} c_r, {row['ratio']:.0f}x the engine"
    else:
        row["ratio_at_least"] = sol.wall_time_s / engine["wall_time_s"]
        text = f"stopped ({sol.message}): at least {row['ratio_at_least']:.0f}x the engine"
    print(f"{method} rtol {run.solver.rtol:g}: {sol.wall_time_s:.1f} s, {sol.nfev} RHS "
          f"calls, {text}")
    return row


def equal_accuracy(case, t_end, ladder, t_eval, error, engine, budget, rhs_for) -> dict:
    """Each method down ``ladder`` (loosest first) until it is as accurate as the engine."""
    out = {}
    for method in ("LSODA", "Radau"):
        runs, found = [], None
        for rtol in sorted(ladder, reverse=True):
            run = drop_run(t_end, rtol)
            row = time_solve_ivp(case, run, method, t_eval, error, engine, budget,
                                 rhs_for(run))
            runs.append(row)
            if not row["success"]:
                break                                # a finer rtol would be slower still
            if row["trajectory_error"] <= engine["trajectory_error"]:
                found = row
                break
        out[method] = {"runs": runs, "at_equal_accuracy": found}
    times = {m: r["at_equal_accuracy"]["wall_time_s"] for m, r in out.items()
             if r["at_equal_accuracy"] is not None}
    if times:
        best = min(times, key=times.get)
        out["better_method"] = best
        out["ratio"] = times[best] / engine["wall_time_s"]
        print(f"at equal accuracy: {best} is the better, {out['ratio']:.0f}x the engine")
    else:
        print("at equal accuracy: neither method reached the engine's accuracy in the ladder")
    return out


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--t-end", type=float, default=0.2)
    parser.add_argument("--rtol", type=float, default=RTOL, help="the engine's rtol")
    parser.add_argument("--budget", type=float, default=600.0,
                        help="wall-time budget of each solve_ivp run (s)")
    parser.add_argument("--window", type=float, default=0.02,
                        help="accuracy is compared over the first WINDOW seconds")
    parser.add_argument("--ladder", type=float, nargs="+",
                        help="solve_ivp's tolerances for the equal-accuracy comparison")
    parser.add_argument("--rhs", choices=("reference", "compiled"), default="reference",
                        help="solve_ivp's right-hand side")
    parser.add_argument("--out", help="write the results as JSON")
    args = parser.parse_args(argv)
    case = presets.machine("rigid-body-ball")
    run = drop_run(args.t_end, args.rtol)
    packed = pack_machine(case, run)
    accuracy = Accuracy(case, packed, args.rtol)
    truth_run = simulate_machine(case, drop_run(args.t_end, 1e-11))
    early = truth_run.t <= args.window
    truth = {"t": truth_run.t[early], "orbits": accuracy.orbits(truth_run.states[early]),
             "final": truth_run.states[early][-1]}

    def error(t: np.ndarray, y: np.ndarray) -> dict:
        keep = t <= args.window
        return accuracy(t[keep], y[keep], y[keep][-1], truth)

    def rhs_for(r: MachineRun):
        return compiled_rhs(case, r) if args.rhs == "compiled" else None

    engine, t_eval = time_engine(case, run, error)
    rows = {"engine": engine}
    if args.ladder:
        rows["equal_accuracy"] = equal_accuracy(case, args.t_end, args.ladder, t_eval, error,
                                                engine, args.budget, rhs_for)
    else:
        for method in ("LSODA", "Radau"):
            rows[method] = time_solve_ivp(case, run, method, t_eval, error, engine,
                                          args.budget, rhs_for(run))
    out = {"case": "rigid-body-ball drop at t = 0, free spin, gravity (0, -9.81)",
           "t_end_s": args.t_end, "accuracy_window_s": args.window, "rtol": args.rtol,
           "solve_ivp_rhs": args.rhs, "results": rows}
    if args.out:
        Path(args.out).write_text(json.dumps(out, indent=1, default=float) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
