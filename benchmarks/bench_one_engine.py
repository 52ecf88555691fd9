"""The paper's cases on the machine engine against the disk engine, in one run: the one-engine gap.

Each paper case runs twice in this process, warm: ``simulate_disk(case)`` on the
disk's own engine, and ``ambcontact.simulate(case)``: the same case read as the
one-disk ``paper-disk`` machine (``machine/disk_scenario.py``), run on the machine
engine and returned as the scenario's result (``machine/scenario_run.py``), the two
alternating for ``--rounds`` rounds, best of ``--repeats`` runs each. The
figure is the machine's time over the disk's, the median of the rounds'
(the target of the one engine is at most 1.05). Beside it, for each engine: steps, right-hand-side
evaluations per step, the number of states, and the cost of one evaluation
(a compiled loop calling the model's evaluation by its address at each of
the machine's output samples in turn, both engines on the same states, so
that the contact branches go as in the run; best of 20), and where each
engine's time goes: its evaluations (their count times that cost), the
rest of the compiled stepping loop (``integration.march``, timed around
each call), and what runs outside it (packing, checks, the result). The
split is approximate: the stages' states lie off the samples, and an
evaluation inside the loop shares the processor's caches and branch
history with the loop. A third run times the disk
engine with the event handling the machine engine uses (``careful``: each
episode's peak force searched for between step ends, crossing trials
error-tested before location), which the disk keeps only for its golden
results: its time over the disk's is ``careful_events_ratio``. So the
table says where a gap comes from.
Both engines must agree on the final rotor position to 1e-6 of the
clearance (their independent-reference tests ask more of each); the script
checks it.

``python benchmarks/bench_one_engine.py`` writes
``benchmarks/results/bench_one_engine.json``.
"""

from __future__ import annotations

import argparse
import contextlib
import datetime
import json
import os
import platform
import time
from pathlib import Path

import numpy as np
from numba import njit

from ambcontact import presets, simulate
from ambcontact.engine import integration
from ambcontact.engine.packing import Packed, pack
from ambcontact.engine.simulate import simulate_disk
from ambcontact.machine.disk_scenario import disk_machine
from ambcontact.machine.packing import pack_machine
from ambcontact.machine.transient import simulate_machine
from ambcontact.physics.models import evaluation_at
from ambcontact.physics.views import addresses
from host import cpu_model

OUT = Path(__file__).parent / "results" / "bench_one_engine.json"
CASES = ("fig1", "fig3", "fig4", "fig5", "fig8")
#: How close the two engines' final rotor positions must be (fraction of the clearance).
AGREEMENT = 1e-6


@njit(cache=False)
def _replay(address, t, c, s, states, p, ip, matrices, scratch, gap_size):
    """The model at ``address`` evaluated at each of a run's samples in turn (``c, s = cos,
    sin(Omega t)`` of each); a sum of one rate, so that none is dropped."""
    evaluate = evaluation_at(address)
    y = np.empty(states.shape[1])
    dydt = np.zeros(states.shape[1])
    gap = np.zeros(gap_size)
    total = 0.0
    for i in range(t.size):
        for j in range(y.size):
            y[j] = states[i, j]
        evaluate(t[i], c[i], s[i], addresses(y, p, ip, matrices, scratch, dydt, gap))
        total += dydt[0]
    return total


def evaluation_ns(model, t: np.ndarray, states: np.ndarray, speed: float, contacts: int,
                  repeats: int = 20) -> float:
    """Nanoseconds of one evaluation of ``model`` over a run's samples ``(t, states)``, in the
    fixed frame and in order, so that its contact branches go as in the run; best of
    ``repeats``. Each sample is evaluated with the segment start as packed (0)."""
    t = np.ascontiguousarray(t)
    args = (model.evaluation, t, np.cos(speed * t), np.sin(speed * t),
            np.ascontiguousarray(states), model.p, model.ip, model.matrices, model.scratch,
            2 * contacts)
    _replay(*args)
    best = np.inf
    for _ in range(repeats):
        start = time.perf_counter()
        _replay(*args)
        best = min(best, time.perf_counter() - start)
    return 1e9 * best / t.size


@contextlib.contextmanager
def _timed_loop(spent: list[float]):
    """Add the time of every call of the compiled stepping loop to ``spent[0]``."""
    march = integration.march

    def timed(*args):
        start = time.perf_counter()
        status = march(*args)
        spent[0] += time.perf_counter() - start
        return status

    integration.march = timed
    try:
        yield
    finally:
        integration.march = march


def _split(run, repeats: int) -> tuple[float, float]:
    """The best of ``repeats`` runs: its whole time and its time in the stepping loop (s)."""
    best = (np.inf, np.inf)
    for _ in range(repeats):
        spent = [0.0]
        with _timed_loop(spent):
            start = time.perf_counter()
            run()
            whole = time.perf_counter() - start
        best = min(best, (whole, spent[0]))
    return best


@contextlib.contextmanager
def _careful_disk():
    """The disk engine with the machine engine's (careful) event handling."""
    tolerances = Packed.tolerances
    Packed.tolerances = lambda self, rtol: tolerances(self, rtol)._replace(careful=True)
    try:
        yield
    finally:
        Packed.tolerances = tolerances


def measure(case: str, rounds: int, repeats: int) -> dict:
    """One case on both engines: times, work and the agreement of the final positions.

    Every figure is measured in each round, the engines alternating, and the
    best over the rounds kept (the ratio: the median of the rounds'), so that
    a slow spell of the shared host shifts no one figure against the others.
    """
    scenario = presets.paper(case)
    machine, run = disk_machine(scenario)
    disk, whole = simulate_disk(scenario), simulate_machine(machine, run)
    clearance = scenario.system.tdb.clearance
    gap = abs(disk.rotor_position[-1] - whole.tdbs[0].position[-1]) / clearance
    packed_disk, packed_machine = pack(scenario), pack_machine(machine, run)
    quiet = packed_machine.integration_model(packed_machine.p)
    # both evaluations replay the machine's samples: the same states, by name in each layout
    names = whole.layout.names
    disk_states = whole.states[:, [names.index(name) for name in disk.layout.names]]
    speed = scenario.system.rotor.speed
    with _careful_disk():
        careful_steps = simulate_disk(scenario).stats.steps
    ratios, careful_ratios = [], []
    splits = {"disk": [], "machine": []}
    ns = {"disk": [], "machine": []}
    for _ in range(rounds):
        d = _split(lambda: simulate_disk(scenario), repeats)
        m = _split(lambda: simulate(scenario), repeats)
        with _careful_disk():
            c = _split(lambda: simulate_disk(scenario), repeats)
        splits["disk"].append(d)
        splits["machine"].append(m)
        ratios.append(m[0] / d[0])
        careful_ratios.append(c[0] / d[0])
        ns["disk"].append(evaluation_ns(packed_disk.model(), whole.t, disk_states, speed, 1))
        ns["machine"].append(evaluation_ns(quiet, whole.t, whole.states, speed,
                                           packed_machine.n_contacts))

    def engine(name, result, states) -> dict:
        stats = result.stats
        whole_s, loop_s = min(splits[name])
        cost = min(ns[name])
        evaluations = 1e-6 * cost * stats.rhs_evaluations
        return {"ms": 1e3 * whole_s, "steps": stats.steps,
                "evaluations": stats.rhs_evaluations,
                "evaluations_per_step": stats.rhs_evaluations / stats.steps,
                "states": states, "evaluation_ns": cost,
                "time_split_ms": {"evaluations": evaluations,
                                  "rest_of_stepping_loop": 1e3 * loop_s - evaluations,
                                  "outside_the_loop": 1e3 * (whole_s - loop_s)}}

    return {
        "case": case,
        "ratio": float(np.median(ratios)),
        "ratios": ratios,
        "disk": engine("disk", disk, packed_disk.n_states),
        "machine": engine("machine", whole, packed_machine.y0.size),
        "careful_events_ratio": float(np.median(careful_ratios)),
        "careful_events_steps": careful_steps,
        "final_position_gap_over_clearance": float(gap),
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=5)
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--cases", nargs="+", default=list(CASES), choices=CASES)
    parser.add_argument("--out", type=Path, default=OUT)
    args = parser.parse_args()
    rows = []
    for case in args.cases:
        rows.append(measure(case, args.rounds, args.repeats))
        row = rows[-1]
        print(f"{case}: machine/disk {row['ratio']:.2f}x ({row['machine']['ms']:.1f} ms against "
              f"{row['disk']['ms']:.1f} ms); evaluations {row['machine']['evaluation_ns']:.0f} "
              f"against {row['disk']['evaluation_ns']:.0f} ns, "
              f"{row['machine']['evaluations_per_step']:.1f} against "
              f"{row['disk']['evaluations_per_step']:.1f} a step; the disk with careful "
              f"events {row['careful_events_ratio']:.2f}x", flush=True)
        for name in ("machine", "disk"):
            split = row[name]["time_split_ms"]
            print(f"    {name}: " + ", ".join(f"{k.replace('_', ' ')} {v:.1f} ms"
                                           for k, v in split.items()), flush=True)
    record = {
        "date": datetime.datetime.now(datetime.UTC).isoformat(timespec="seconds"),
        "command": "python benchmarks/bench_one_engine.py",
        "machine": {"cpu": cpu_model(), "cpus": os.cpu_count(),
                    "python": platform.python_version()},
        "rounds": args.rounds, "repeats": args.repeats, "target_ratio": 1.05,
        "cases": rows,
    }
    args.out.write_text(json.dumps(record, indent=2) + "\n")
    apart = [r["case"] for r in rows if r["final_position_gap_over_clearance"] > AGREEMENT]
    if apart:
        raise SystemExit(f"the engines' final positions differ by more than {AGREEMENT} of "
                         f"the clearance: {', '.join(apart)}")


if __name__ == "__main__":
    main()
