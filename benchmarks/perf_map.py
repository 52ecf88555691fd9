"""Where a run's time goes in compiled code: Linux ``perf`` samples named by numba function.

numba's machine code has no symbols that ``perf`` can read, so its samples
show as bare addresses. This script runs a case warm, then writes
``/tmp/perf-PID.map`` (perf's map of just-in-time code: start, size, name)
for every compiled function of the package in this process, and runs the
case again ``--repeat`` times for ``perf`` to sample::

    perf record -e cpu-clock -F 2000 -o /tmp/perf.data \\
        python benchmarks/perf_map.py --case fig4-machine
    perf report -i /tmp/perf.data --no-children --sort sym -n

A function's size is taken to its neighbour's start, so samples of a
function numba linked into its caller (a machine evaluation's parts are
copies inside ``models.evaluate_whole_machine``) are counted as the
caller's. Python's own frames come out under ``libpython``. Measured this
way on Fig 4, the evaluation in a run costs more than in a tight loop: its
contact branches are not predicted as well.
"""

from __future__ import annotations

import argparse
import os
import sys
import time

from numba.core.registry import CPUDispatcher

from ambcontact import presets, simulate
from ambcontact.machine.disk_scenario import disk_machine
from ambcontact.machine.transient import simulate_machine

CASES = ("fig4", "fig4-machine", "rigid-body")


def _run(case: str):
    """The case as a function of no arguments."""
    if case == "fig4":
        scenario = presets.paper("fig4")
        return lambda: simulate(scenario)
    if case == "fig4-machine":
        machine, run = disk_machine(presets.paper("fig4"))
    else:
        from ambcontact.files.machine_file import default_run
        machine = presets.machine(case)
        run = default_run(machine)
    return lambda: simulate_machine(machine, run)


def compiled_functions() -> list[tuple[int, str]]:
    """``(address, module.name)`` of every compiled overload of the package, by address."""
    found = {}
    for module_name, module in list(sys.modules.items()):
        if not module_name.startswith("ambcontact"):
            continue
        for obj in vars(module).values():
            if not isinstance(obj, CPUDispatcher):
                continue
            # named where it is defined (a module that imports it holds the same function)
            where = obj.py_func.__module__.rsplit(".", 1)[-1]
            for compiled in obj.overloads.values():
                address = compiled.library.get_pointer_to_function(
                    compiled.fndesc.llvm_func_name)
                if address:
                    found[address] = f"{where}.{obj.py_func.__name__}"
    return sorted(found.items())


def write_perf_map(functions: list[tuple[int, str]], path: str) -> None:
    """perf's map of ``functions``: each one up to the next one's start (at most 1 MiB)."""
    with open(path, "w") as out:
        for (start, name), (after, _) in zip(functions, [*functions[1:], (0, "")], strict=True):
            size = after - start if after > start else 1 << 16
            out.write(f"{start:x} {min(size, 1 << 20):x} {name}\n")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--case", choices=CASES, default="fig4-machine")
    parser.add_argument("--repeat", type=int, default=100)
    args = parser.parse_args()
    run = _run(args.case)
    run()  # compiled (or loaded) before the map is written, so that every function is there
    path = f"/tmp/perf-{os.getpid()}.map"
    write_perf_map(compiled_functions(), path)
    start = time.perf_counter()
    for _ in range(args.repeat):
        run()
    print(f"{args.case}: {1e3 * (time.perf_counter() - start) / args.repeat:.1f} ms a run; "
          f"perf map {path}")


if __name__ == "__main__":
    main()
