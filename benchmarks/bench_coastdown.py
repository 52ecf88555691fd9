"""Time a whole coast-down of ``rigid-body-ball``, and its averaged scheme against the full one.

Five runs of the shipped ``rigid-body-ball`` after every AMB fails at
0.02 s under gravity, spin free, in air, warm (the compiled core loaded
first), in this process:

1. the coast-down to rest, averaged (``ambcontact coastdown``'s defaults);
2. the first 60 s averaged, and
3. the first 60 s in full (every second integrated): the baseline of the
   averaged scheme's speed-up and error;
4. and 5. the first 5 s, averaged and in full, of the same machine with
   1.5e-3 kg m of static unbalance at each plane, whose journals whirl
   forward in their TDBs in time with the spin (rtol 1e-6, as its test in
   ``tests/validation/test_coastdown_overlap.py``).

The JSON gives each run's wall time, machine time, time in full windows,
integrator steps, and for each pair the averaged run's relative error
against the full one in spin speed, the speed lost, race speed, every
node's temperature rise and the heat put in, with the speed-up (full over
averaged wall time) in the same run. ``python benchmarks/bench_coastdown.py``
writes ``benchmarks/results/bench_coastdown.json``.
"""

from __future__ import annotations

import datetime
import json
import os
import platform
import time
from pathlib import Path

import numpy as np

from ambcontact.coastdown.scheme import coast_down
from ambcontact.engine import core
from ambcontact.engine.model import Solver
from ambcontact.machine import AMBFailure, CoastDown, Gravity, MachineRun, Spin
from ambcontact.presets import machine
from host import cpu_model

OUT = Path(__file__).parent / "results" / "bench_coastdown.json"


def _run(t_end: float, averaging: bool, rtol: float = 1e-8) -> MachineRun:
    return MachineRun(solver=Solver(rtol=rtol), failure=AMBFailure(stations="all", time=0.02),
                      gravity=Gravity(acceleration=(0.0, -9.81)), spin=Spin(free=True),
                      coastdown=CoastDown(t_end=t_end, averaging=averaging))


def _whirling():
    """``rigid-body-ball`` whirling forward under 1.5e-3 kg m of static unbalance a plane."""
    ball = machine("rigid-body-ball")
    return ball.replace(unbalances=tuple(u.replace(magnitude=1.5e-3, phase_deg=0.0)
                                         for u in ball.unbalances))


def _timed(run: MachineRun, which=None):
    start = time.perf_counter()
    result = coast_down(which or machine("rigid-body-ball"), run)
    wall = time.perf_counter() - start
    return result, {"wall_s": wall, "machine_time_s": result.t_final,
                    "full_time_s": result.time_in("full"), "steps": result.steps,
                    "status": result.status.value, "final_speed_rad_s": float(result.speed[-1])}


def _errors(averaged, full) -> dict[str, float]:
    a, f = averaged.records[-1], full.records[-1]
    rises = [np.max(np.abs((x.temperature - y.temperature) / (y.temperature - 293.15)))
             for x, y in zip(a.tdbs, f.tdbs, strict=True)]
    return {"speed": abs(a.speed / f.speed - 1.0),
            "speed_lost": abs((1000.0 - a.speed) / (1000.0 - f.speed) - 1.0),
            "race_speed": max(abs(x.race_speed / y.race_speed - 1.0)
                              for x, y in zip(a.tdbs, f.tdbs, strict=True)),
            "temperature_rise": float(max(rises)),
            "heat_in": max(abs(x.heat_in / y.heat_in - 1.0)
                           for x, y in zip(a.tdbs, f.tdbs, strict=True))}


def main() -> None:
    core.prepare("machine")
    coast_down(machine("rigid-body-ball"), _run(0.2, False))       # warm every entry point
    _, to_rest = _timed(_run(3600.0, True))
    averaged, short = _timed(_run(60.0, True))
    full, baseline = _timed(_run(60.0, False))
    whirl_averaged, whirl_short = _timed(_run(5.0, True, 1e-6), _whirling())
    whirl_full, whirl_baseline = _timed(_run(5.0, False, 1e-6), _whirling())
    record = {
        "date": datetime.datetime.now(datetime.UTC).isoformat(timespec="seconds"),
        "command": "python benchmarks/bench_coastdown.py",
        "machine": {"cpu": cpu_model(), "cpus": os.cpu_count(),
                    "python": platform.python_version()},
        "to_rest_averaged": to_rest,
        "first_60_s_averaged": short,
        "first_60_s_full": baseline,
        "speed_up_60_s": baseline["wall_s"] / short["wall_s"],
        "relative_error_60_s": _errors(averaged, full),
        "whirl_5_s_averaged": whirl_short,
        "whirl_5_s_full": whirl_baseline,
        "whirl_speed_up_5_s": whirl_baseline["wall_s"] / whirl_short["wall_s"],
        "whirl_relative_error_5_s": _errors(whirl_averaged, whirl_full),
    }
    OUT.write_text(json.dumps(record, indent=2) + "\n")
    print(json.dumps(record, indent=2))


if __name__ == "__main__":
    main()
