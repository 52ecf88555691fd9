"""The engine against an earlier commit of itself, in one run: first-run compile and warm speed.

Both versions run side by side on this host, so that the ratios hold
however fast the (shared, noisy) host is at the time:

* **cold compile** (``--cold``): the three first runs a new user meets,
  each in a fresh process with an empty numba cache: ``ambcontact simulate``
  of the shipped ``rigid-body`` machine file, ``ambcontact paper`` and
  ``ambcontact drop`` of the ball-TDB machine ``rigid-body-ball``. Wall time
  and CPU time (the process's user and system time) of each.
* **warm speed**: each case (:data:`CASES`) timed in its own process that
  loads the kernels from the cache, best of ``--repeats`` runs, the two
  versions alternating for ``--rounds`` rounds; the figure is the median
  of the rounds' ratios (this version's time over the baseline's). Each
  run also reports its steps, evaluations and a hash of its final state,
  so that the table says whether the two versions computed the same run
  to the bit.

The baseline's sources are taken from git (``git archive``), so any commit
can be compared. Usage::

    python benchmarks/bench_engine_ab.py --baseline REF [--cold] [--rounds 5]
        [--repeats 5] [--cases fig4 drop machine] [--out FILE.json]
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))
from host import cpu_model

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
RESULTS = HERE / "results"

#: Each case: what one timed run does, through the public API only (both versions have it).
CASES = {
    "fig4": "paper Fig 4 (nonlinear 8-pole AMB, kick into persistent rub, 0.5 s)",
    "fig1": "paper Fig 1 (linearised AMB, kick into rub, 0.5 s)",
    "drop": "rigid-body-ball: every AMB fails at t = 0, gravity, free spin, 1 s, rtol 1e-5",
    "machine": "rigid-body: the shipped run (0.5 s from the centre, held speed)",
    "fig4-machine": "paper Fig 4 as the one-disk machine (presets.paper_machine), 0.5 s",
    "flexible-drop": "flexible-ball (a shaft of 44 coordinates): every AMB fails at t = 0, "
                     "gravity, free spin, 0.2 s, rtol 1e-5",
    "ross-rig": "ross-rig (212 coordinates): its shipped run, the first 0.02 s",
}

#: The child process: runs one case ``repeats`` times, prints one JSON line.
_CHILD = r"""
import hashlib, json, sys, time
import numpy as np
case, repeats = sys.argv[1], int(sys.argv[2])
from ambcontact import presets, simulate

def run():
    if case in ("fig4", "fig1"):
        r = simulate(presets.paper(case))
        return r.stats.steps, r.stats.rhs_evaluations, r.final_state
    from ambcontact.machine import simulate_machine
    from ambcontact.machine import AMBFailure, Gravity, MachineRun, Spin
    from ambcontact.engine.model import Solver
    if case == "fig4-machine":
        r = simulate_machine(*presets.paper_machine("fig4"))
        return r.stats.steps, r.stats.rhs_evaluations, r.final_state
    if case in ("drop", "flexible-drop"):
        run = MachineRun(solver=Solver(t_end=1.0 if case == "drop" else 0.2, rtol=1e-5,
                                       frame="fixed", max_steps=10**8),
                         failure=AMBFailure(stations="all", time=0.0),
                         gravity=Gravity(acceleration=(0.0, -9.81)), spin=Spin(free=True))
        name = "rigid-body-ball" if case == "drop" else "flexible-ball"
        r = simulate_machine(presets.machine(name), run)
    elif case == "ross-rig":
        from ambcontact.files.machine_file import default_run
        rig = presets.machine("ross-rig")
        shipped = default_run(rig)
        r = simulate_machine(rig, shipped.replace(solver=shipped.solver.replace(t_end=0.02)))
    else:
        r = simulate_machine(presets.machine("rigid-body"))
    return r.stats.steps, r.stats.rhs_evaluations, r.final_state

run()  # loads the kernels (and compiles them if the cache is empty)
best = float("inf")
for _ in range(repeats):
    t0 = time.perf_counter()
    steps, rhs, final = run()
    best = min(best, time.perf_counter() - t0)
digest = hashlib.sha256(np.ascontiguousarray(final).tobytes()).hexdigest()[:16]
print(json.dumps({"best_s": best, "steps": int(steps), "rhs": int(rhs), "final": digest}))
"""

#: The three first runs of a new user (arguments of ``ambcontact``), in a scratch directory.
COLD_COMMANDS = {
    "simulate rigid-body machine file": ["simulate", "rigid-body.toml", "--out", "sim-out",
                                         "--quiet"],
    "paper": ["paper", "--out", "paper-out", "--quiet"],
    "drop rigid-body-ball": ["drop", "--preset", "rigid-body-ball", "--out", "drop-out",
                             "--quiet"],
}


def baseline_sources(ref: str, where: Path) -> Path:
    """The package sources of commit ``ref``, unpacked under ``where``; their ``src``."""
    archive = subprocess.run(["git", "-C", str(ROOT), "archive", ref, "src"],
                             check=True, capture_output=True).stdout
    subprocess.run(["tar", "-x", "-C", str(where)], input=archive, check=True)
    return where / "src"


def environment(src: Path, cache: Path) -> dict:
    env = dict(os.environ, PYTHONPATH=str(src), NUMBA_CACHE_DIR=str(cache))
    env.pop("NUMBA_DISABLE_JIT", None)
    return env


def timed_command(argv: list[str], env: dict, cwd: Path) -> dict:
    """Wall and CPU time of one process (its own user and system time)."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    done = subprocess.run(argv, env=env, cwd=cwd, capture_output=True, text=True)
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    if done.returncode != 0:
        raise RuntimeError(f"{' '.join(argv)} failed ({done.returncode}): {done.stderr[-800:]}")
    return {"wall_s": round(wall, 2), "cpu_s": round(cpu, 2)}


def cold_compile(versions: dict[str, Path], scratch: Path) -> dict:
    """Each first-run command of each version, in a fresh process on an empty cache."""
    out: dict[str, dict] = {}
    for label, argv in COLD_COMMANDS.items():
        out[label] = {}
        for name, src in versions.items():
            work = Path(tempfile.mkdtemp(dir=scratch))
            env = environment(src, work / "numba-cache")
            cli = [sys.executable, "-c", "import sys; from ambcontact.cli import main; "
                   "sys.exit(main(sys.argv[1:]))"]
            if "rigid-body.toml" in argv:
                preset = subprocess.run([*cli, "preset", "rigid-body"], env=env, cwd=work,
                                        capture_output=True, text=True, check=True).stdout
                (work / "rigid-body.toml").write_text(preset)
            out[label][name] = timed_command([*cli, *argv], env, work)
            print(f"cold {label:34s} {name:9s} {out[label][name]}", flush=True)
    return out


def warm_round(case: str, src: Path, cache: Path, repeats: int) -> dict:
    done = subprocess.run([sys.executable, "-c", _CHILD, case, str(repeats)],
                          env=environment(src, cache), capture_output=True, text=True)
    if done.returncode != 0:
        raise RuntimeError(f"{case} failed: {done.stderr[-800:]}")
    return json.loads(done.stdout.strip().splitlines()[-1])


def warm_speed(versions: dict[str, Path], caches: dict[str, Path], cases: list[str],
               rounds: int, repeats: int) -> dict:
    """The cases' warm times, the versions alternating, and the median ratio."""
    out = {}
    for case in cases:
        runs: dict[str, list[dict]] = {name: [] for name in versions}
        for _ in range(rounds):
            for name, src in versions.items():
                runs[name].append(warm_round(case, src, caches[name], repeats))
        ratios = [c["best_s"] / b["best_s"]
                  for b, c in zip(runs["baseline"], runs["current"], strict=True)]
        first = {name: r[0] for name, r in runs.items()}
        out[case] = {
            "what": CASES[case],
            "baseline_best_s": min(r["best_s"] for r in runs["baseline"]),
            "current_best_s": min(r["best_s"] for r in runs["current"]),
            "median_ratio": round(statistics.median(ratios), 4),
            "ratios": [round(r, 4) for r in ratios],
            "steps": {name: f["steps"] for name, f in first.items()},
            "rhs_evaluations": {name: f["rhs"] for name, f in first.items()},
            "bit_identical": first["baseline"]["final"] == first["current"]["final"],
        }
        print(f"warm {case:8s} ratio {out[case]['median_ratio']:.3f} "
              f"({out[case]['current_best_s']:.4f} s against "
              f"{out[case]['baseline_best_s']:.4f} s), bit-identical "
              f"{out[case]['bit_identical']}", flush=True)
    return out


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--baseline", required=True, help="git commit to compare against")
    parser.add_argument("--cold", action="store_true", help="also time the first runs")
    parser.add_argument("--rounds", type=int, default=5)
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--cases", nargs="+", default=list(CASES), choices=list(CASES))
    parser.add_argument("--out", type=Path, default=RESULTS / "bench_engine_ab.json")
    args = parser.parse_args(argv)
    head = subprocess.run(["git", "-C", str(ROOT), "rev-parse", "--short", "HEAD"],
                          capture_output=True, text=True, check=True).stdout.strip()
    base = subprocess.run(["git", "-C", str(ROOT), "rev-parse", "--short", args.baseline],
                          capture_output=True, text=True, check=True).stdout.strip()
    with tempfile.TemporaryDirectory() as tmp:
        scratch = Path(tmp)
        versions = {"baseline": baseline_sources(args.baseline, scratch),
                    "current": ROOT / "src"}
        report = {"benchmark": "bench_engine_ab", "date": time.strftime("%Y-%m-%d"),
                  "command": "python benchmarks/" + " ".join([Path(__file__).name,
                                                             *(argv or sys.argv[1:])]),
                  "machine": {"cpu": cpu_model(), "cpus": os.cpu_count(),
                              "python": platform.python_version()},
                  "baseline": base, "current": head}
        if args.cold:
            report["cold_compile"] = cold_compile(versions, scratch)
        caches = {name: scratch / f"warm-cache-{name}" for name in versions}
        report["warm"] = warm_speed(versions, caches, args.cases, args.rounds, args.repeats)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(report, indent=2) + "\n")
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
