"""Time the study layer: a 64 x 64 recovery map, 1 -> 2 worker efficiency, Dask vs local.

Cases are those of ``ambcontact sweep recovery`` on the paper preset: the
Fig 4 rub (nonlinear AMB, 0.3 m/s kick), a synchronous AMB force ramped in
over 0.1 s from 0.1 s, 0.4 s simulated per case, rtol 1e-8, amplitudes
0-600 N x phases 0-360 deg. Every study writes its batches to a store, as
the command line does.

Measured, all in this run (the machine is shared: compare the ratios):

1. the 64 x 64 map (4096 cases) on 2 local worker processes (target < 60 s);
2. parallel efficiency ``T1 / (2 T2)`` from 1 to 2 local workers on a
   smaller map, runs interleaved and repeated, medians (target >= 80 %);
3. the same smaller map on a Dask ``LocalCluster`` (2 worker processes, one
   thread each) against 2 local processes (target: within 15 %);
4. what sharing the run up to the ramp start saves, in one process.

The datasets of the local, Dask and single-worker runs must be identical;
the script checks it. Run ``python benchmarks/bench_sweep.py`` (``--quick``
for a smoke run); results go to ``benchmarks/results/bench_sweep.json``.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import statistics
import tempfile
import time
from dataclasses import replace
from pathlib import Path

import numpy as np
import xarray as xr

from ambcontact.sweep import DaskCluster, LocalProcesses, run_study, worker
from ambcontact.sweep.builtin import amb_recovery
from ambcontact.sweep.study import _tasks
from ambcontact.sweep.worker import run_batch, warm_up

RESULTS = Path(__file__).parent / "results"


def _timed_study(study, executor, batch_size=None) -> tuple[float, xr.Dataset]:
    with tempfile.TemporaryDirectory() as store:
        start = time.perf_counter()
        run = run_study(study, store=store, executor=executor, batch_size=batch_size)
        return time.perf_counter() - start, run.dataset


def big_map(n: int) -> dict:
    study = amb_recovery(n=n)
    seconds, ds = _timed_study(study, LocalProcesses(2))
    return {"cases": study.n_cases, "workers": 2, "wall_time_s": seconds,
            "cases_per_s": study.n_cases / seconds,
            "recovered": int(ds["recovered"].sum()),
            "persistent_contact": int(ds["persistent_contact"].sum())}


def efficiency(n: int, repeats: int) -> tuple[dict, xr.Dataset]:
    study = amb_recovery(n=n)
    t1, t2 = [], []
    reference = None
    for _ in range(repeats):
        for workers, times in ((1, t1), (2, t2)):
            seconds, ds = _timed_study(study, LocalProcesses(workers))
            times.append(seconds)
            if reference is None:
                reference = ds
            xr.testing.assert_identical(ds, reference)
    m1, m2 = statistics.median(t1), statistics.median(t2)
    return {"cases": study.n_cases, "one_worker_s": t1, "two_workers_s": t2,
            "efficiency": m1 / (2 * m2)}, reference


def dask_vs_local(n: int, repeats: int, reference: xr.Dataset) -> dict:
    from distributed import Client, LocalCluster

    study = amb_recovery(n=n)
    local, dask = [], []
    # memory_limit=0: no memory monitor polling on a machine with no core to spare
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, memory_limit=0,
                      host="127.0.0.1", dashboard_address=None) as cluster, \
            Client(cluster) as client:
        executor = DaskCluster(client=client)
        for _ in range(repeats):
            seconds, ds = _timed_study(study, executor)
            dask.append(seconds)
            xr.testing.assert_identical(ds, reference)
            local.append(_timed_study(study, LocalProcesses(2))[0])
    ml, md = statistics.median(local), statistics.median(dask)
    return {"cases": study.n_cases, "local_s": local, "dask_s": dask, "dask_over_local": md / ml}


def shared_history(n_cases: int) -> dict:
    """One process, the same cases with and without the shared run up to the ramp start."""
    study = amb_recovery(n=int(np.sqrt(n_cases)))
    warm_up()
    tasks = _tasks(study, study.n_cases, set())
    timings = {}
    for share in (False, True, False, True):
        task = replace(tasks[0], share_history=share)
        worker._checkpoints.clear()
        start = time.perf_counter()
        run_batch(task)
        timings.setdefault(share, []).append(time.perf_counter() - start)
    alone, shared = min(timings[False]), min(timings[True])
    return {"cases": study.n_cases, "without_s": alone, "with_s": shared,
            "speed_up": alone / shared}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="small maps, one repeat")
    args = parser.parse_args()
    big, small, repeats = (8, 6, 1) if args.quick else (64, 16, 4)
    warm_up()
    out = {"machine": {"cpus": os.cpu_count(), "python": platform.python_version()}}
    out["shared_history"] = shared_history(64 if not args.quick else 16)
    print(f"shared history: {out['shared_history']['speed_up']:.2f}x faster")
    out["efficiency"], reference = efficiency(small, repeats)
    print(f"1 -> 2 workers: efficiency {100 * out['efficiency']['efficiency']:.0f}% "
          f"({small}x{small} map)")
    out["dask"] = dask_vs_local(small, repeats, reference)
    print(f"Dask LocalCluster / local processes: {out['dask']['dask_over_local']:.3f}")
    out["map_64x64"] = big_map(big)
    m = out["map_64x64"]
    print(f"{big}x{big} recovery map: {m['wall_time_s']:.1f} s on 2 workers "
          f"({m['cases_per_s']:.0f} cases/s)")
    RESULTS.mkdir(exist_ok=True)
    name = "bench_sweep_quick.json" if args.quick else "bench_sweep.json"
    (RESULTS / name).write_text(json.dumps(out, indent=2))


if __name__ == "__main__":
    main()
