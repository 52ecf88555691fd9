"""Time a machine recovery study with shared histories against the same study without them.

The study: the shipped ``rigid-body`` machine with 2e-3 kg m of unbalance at
each plane, kicked at 0.3 m/s into a rub at both TDBs, 0.5 s, a synchronous
AMB force at the ``de`` AMB ramped in over 0.05 s from 0.3 s, amplitudes
0-2000 N x phases 0-330 deg (an 8 x 12 grid, 96 cases; one plane's force
ends none of these rubs: the study is for its time),
in this process (``InProcess``), warm. Every case continues from the
checkpoint of the common 0.3 s history (``machine/checkpoint.py``), which
the process computes once; the baseline, in the same run, runs every case
whole. The two datasets must be identical; the script checks it.

``python benchmarks/bench_machine_recovery.py`` writes
``benchmarks/results/bench_machine_recovery.json``.
"""

from __future__ import annotations

import datetime
import json
import os
import platform
import time
from pathlib import Path

import numpy as np
import xarray as xr

from ambcontact.engine.model import Solver
from ambcontact.machine import MachineInitial, MachineRun, StationForce, simulate_machine
from ambcontact.presets import machine
from ambcontact.sweep import Grid, InProcess, MachineCase, Study, run_study
from ambcontact.sweep import machines as machine_studies
from host import cpu_model

OUT = Path(__file__).parent / "results" / "bench_machine_recovery.json"


def _study() -> Study:
    shipped = machine("rigid-body")
    # 2e-3 kg m at each plane: the kicked rotor rubs on at both planes
    rigid = shipped.replace(unbalances=tuple(u.replace(magnitude=2e-3)
                                             for u in shipped.unbalances))
    run = MachineRun(solver=Solver(t_end=0.5), initial=MachineInitial(rotor_velocity=(0.3, 0.0)),
                     amb_force=StationForce(station="de", amplitude=60.0, ramp_start=0.3,
                                            ramp_time=0.05))
    return Study("machine-recovery", MachineCase(rigid, run),
                 Grid({"amb_force.amplitude": list(np.linspace(0.0, 2000.0, 8)),
                       "amb_force.phase_deg": list(np.arange(0.0, 360.0, 30.0))}))


def _timed(study: Study, share: bool) -> tuple[float, xr.Dataset]:
    machine_studies._shared_checkpoint.cache_clear()
    original = machine_studies._start_for
    if not share:
        machine_studies._start_for = lambda machine, run: None
    try:
        start = time.perf_counter()
        ds = run_study(study, executor=InProcess()).dataset
        return time.perf_counter() - start, ds
    finally:
        machine_studies._start_for = original


def main() -> None:
    study = _study()
    simulate_machine(study.base.machine, MachineRun(solver=Solver(t_end=0.01)))  # core loaded
    whole_s, whole = _timed(study, share=False)
    shared_s, shared = _timed(study, share=True)
    same = bool(whole.drop_vars("wall_time_s", errors="ignore").identical(
        shared.drop_vars("wall_time_s", errors="ignore")))
    record = {
        "date": datetime.datetime.now(datetime.UTC).isoformat(timespec="seconds"),
        "command": "python benchmarks/bench_machine_recovery.py",
        "machine": {"cpu": cpu_model(), "cpus": os.cpu_count(),
                    "python": platform.python_version()},
        "cases": study.n_cases,
        "history_s": 0.3,
        "t_end_s": 0.5,
        "whole_runs_s": whole_s,
        "shared_histories_s": shared_s,
        "speed_up": whole_s / shared_s,
        "identical": same,
        "rubbing_at_end": int(shared["persistent_rub"].sum()),
    }
    OUT.write_text(json.dumps(record, indent=2) + "\n")
    print(json.dumps(record, indent=2))
    if not same:
        raise SystemExit("the shared and whole studies differ")


if __name__ == "__main__":
    main()
