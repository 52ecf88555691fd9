"""Time a flexible machine's drop: 1 s on ball TDBs, reduced to a few modes, full order beside.

The case is the shipped ``flexible-ball`` machine (a 1 m shaft whose first
bending mode lies in its speed range, a 6010-size ball TDB at each end):
every AMB fails at ``t = 0`` from the levitated rest under gravity ``(0,
-9.81)``, the spin a free state slowed by the friction. The rotor is
reduced (:class:`ambcontact.machine.reduction.ReducedRotor`) to ``N``
elastic free-free modes plus a static correction mode at every station
(the issue's budget: at most 16 modes and 2 s warm for 1 s of drop); the
full-order run is timed beside it.

Accuracy: a drop's bouncing is chaotic (runs part after some impacts), so
each reduced run is compared with the full-order run over the first
``--window`` seconds only: the largest distance between their rotor
centres at either TDB plane, over the clearance. The engine's times are the
median of three warm runs.

Usage::

    python benchmarks/bench_flexible_drop.py [--t-end 1.0] [--rtol 1e-8] [--modes 2 4 8]
        [--scheme auto|DOP853|DOPRI5] [--out FILE.json]

``--scheme`` is ``solver.scheme`` (``auto``, the default, takes DOPRI5 for
this drop on damped contacts).
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).parent))
from ambcontact import presets
from ambcontact.machine import simulate_machine
from ambcontact.machine.reduction import ReducedRotor
from bench_drop import drop_run


def timed(machine, run, repeats: int = 3):
    """The run (after a warm-up) and the median of ``repeats`` wall times of its integration."""
    result = simulate_machine(machine, run)
    times = [result.stats.wall_time_s]
    for _ in range(repeats - 1):
        result = simulate_machine(machine, run)
        times.append(result.stats.wall_time_s)
    return result, statistics.median(times)


def orbit_error(result, reference, window: float) -> float:
    """The largest distance of the TDB planes' centres from the reference's, over the clearance,
    up to ``window``."""
    early = result.t <= window
    c = min(t.clearance for t in result.machine.tdbs)
    return max(float(np.max(np.abs(a.position[early] - b.position[early])))
               for a, b in zip(result.tdbs, reference.tdbs, strict=True)) / c


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--t-end", type=float, default=1.0)
    parser.add_argument("--rtol", type=float, default=1e-8)
    parser.add_argument("--modes", type=int, nargs="+", default=[2, 4, 8])
    parser.add_argument("--window", type=float, default=0.02)
    parser.add_argument("--scheme", choices=("auto", "DOP853", "DOPRI5"), default="auto")
    parser.add_argument("--out", help="write the results as JSON")
    args = parser.parse_args(argv)
    case = presets.machine("flexible-ball")
    run = drop_run(args.t_end, args.rtol, args.scheme)
    full, full_time = timed(case, run)
    s = full.stats
    results = {"full": {"states": full.states.shape[1], "wall_time_s": full_time,
                        "steps": s.steps, "rejected_steps": s.rejected_steps,
                        "events": s.events, "status": full.status.name}}
    print(f"full order: {full.states.shape[1]} states, {full_time:.3f} s, {s.steps} steps, "
          f"{s.events} events, {full.status.name}")
    for kept in args.modes:
        reduced = ReducedRotor.for_machine(case, modes=kept)
        result, wall = timed(reduced, run)
        s = result.stats
        err = orbit_error(result, full, args.window)
        results[f"modes_{kept}"] = {
            "states": result.states.shape[1], "static_modes": reduced.rotor.static_modes,
            "wall_time_s": wall, "steps": s.steps, "rejected_steps": s.rejected_steps,
            "events": s.events, "status": result.status.name,
            "orbit_error_vs_full_over_window": err, "speed_up_vs_full": full_time / wall}
        print(f"{kept} modes + {reduced.rotor.static_modes} static: {result.states.shape[1]} "
              f"states, {wall:.3f} s ({full_time / wall:.1f}x full), {s.steps} steps, "
              f"{s.events} events, orbit {err:.2e} c_r off full order over the first "
              f"{args.window} s, {result.status.name}")
    if args.out:
        Path(args.out).write_text(json.dumps({
            "case": "flexible-ball drop at t = 0, free spin, gravity (0, -9.81)",
            "t_end_s": args.t_end, "rtol": args.rtol, "scheme": args.scheme,
            "accuracy_window_s": args.window,
            "results": results}, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
