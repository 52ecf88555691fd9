"""Time a coast-down study: 100 coast-downs of ``rigid-body-ball`` on two local workers.

Each case is a coast-down (:mod:`ambcontact.sweep.coastdowns`) of the
shipped ``rigid-body-ball`` after every AMB fails at 0.02 s under gravity,
spin free, in air, over the first 60 s of machine time (or to rest), with
the failure speed, both TDBs' clearance and friction, the spin's viscous
drag, the convection to the ambient and the TDBs' seat conductance drawn at
random (:class:`ambcontact.sweep.RandomSample`, seed 0), through the sweep
layer on ``LocalProcesses(2)`` into a store, as ``ambcontact sweep custom``
does with ``[base] command = "coastdown"``. It records the wall time, the
cases that ended as they should, and the spread of the peak temperature
rise, the smallest internal clearance and the damage.

Usage::

    python benchmarks/bench_coastdown_study.py [--cases 100] [--t-end 60]

writes ``benchmarks/results/bench_coastdown_study.json``.
"""

from __future__ import annotations

import argparse
import datetime
import json
import os
import platform
import tempfile
import time
from pathlib import Path

import numpy as np

from ambcontact import presets
from ambcontact.machine import AMBFailure, CoastDown, Gravity, MachineRun, Spin
from ambcontact.sweep import LocalProcesses, RandomSample, Study, run_study
from ambcontact.sweep.machines import MachineCase
from host import cpu_model

OUT = Path(__file__).parent / "results" / "bench_coastdown_study.json"
RANGES = {"machine.speed": (600.0, 1000.0),
          "tdb[0].clearance": (0.2e-3, 0.3e-3), "tdb[1].clearance": (0.2e-3, 0.3e-3),
          "tdb[0].friction_coefficient": (0.05, 0.2), "tdb[1].friction_coefficient": (0.05, 0.2),
          "spin.drag": (0.0, 1e-4),
          "thermal.convection_coefficient": (2.0, 50.0),
          "tdb[0].seat_conductance": (1e3, 1e5), "tdb[1].seat_conductance": (1e3, 1e5)}


def _spread(values: np.ndarray) -> dict[str, float]:
    return {q: float(np.percentile(values, p)) for q, p in
            (("min", 0), ("median", 50), ("p90", 90), ("max", 100))}


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cases", type=int, default=100)
    parser.add_argument("--t-end", type=float, default=60.0)
    args = parser.parse_args(argv)
    run = MachineRun(failure=AMBFailure(stations="all", time=0.02),
                     gravity=Gravity(acceleration=(0.0, -9.81)), spin=Spin(free=True),
                     coastdown=CoastDown(t_end=args.t_end))
    base = MachineCase(presets.machine("rigid-body-ball"), run, command="coastdown")
    run_study(Study("warm", MachineCase(base.machine, run.replace(
        coastdown=CoastDown(t_end=0.3)), command="coastdown"),
        RandomSample(RANGES, n=1, seed=1)))                          # compile first
    study = Study("coastdowns", base, RandomSample(RANGES, n=args.cases, seed=0))
    with tempfile.TemporaryDirectory() as store:
        start = time.perf_counter()
        ds = run_study(study, store=Path(store) / "store", executor=LocalProcesses(2)).dataset
        wall = time.perf_counter() - start
    ok = ds["status"].values == "success"
    numbers = {
        "date": datetime.datetime.now(datetime.UTC).isoformat(timespec="seconds"),
        "command": "python benchmarks/bench_coastdown_study.py",
        "machine": {"cpu": cpu_model(), "cpus": os.cpu_count(),
                    "python": platform.python_version()},
        "cases": args.cases, "workers": 2, "t_end_s": args.t_end, "wall_time_s": wall,
        "succeeded": int(ok.sum()),
        "stopped": {s: int((ds["stopped"].values == s).sum())
                    for s in sorted(set(ds["stopped"].values[ok]))},
        "peak_rise_K": _spread(ds["nde-tdb.peak_rise_K"].values[ok]),
        "min_internal_clearance_um": _spread(ds["nde-tdb.min_internal_clearance_um"].values[ok]),
        "damage": _spread(ds["nde-tdb.damage"].values[ok]),
    }
    OUT.write_text(json.dumps(numbers, indent=2) + "\n")
    print(json.dumps(numbers, indent=2))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
