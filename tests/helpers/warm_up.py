"""numba's disk cache filled once per test run, before pytest-xdist starts its workers.

Without it every worker compiles, at the same time, the kernels its first simulation
needs (minutes of CPU each on a cold cache). ``tests/conftest.py`` runs :func:`warm_up`
in the controlling process only, before the workers are spawned; the workers, and the
processes the tests start, then load the kernels from the cache.

The runs go through the public API only (a millisecond of a paper case, of a whole
machine, and a drop onto ball TDBs), so that they keep compiling what the tests use
whatever the integrator's internals become. The one-plane evaluation and the general
one are compiled in two processes side by side. On a warm cache the whole warm-up costs a
second or two (the imports). ``AMBCONTACT_SKIP_WARMUP=1`` skips it.

Run alone (e.g. by CI, while something else is being installed)::

    python -m tests.helpers.warm_up
"""

from __future__ import annotations

import os
import subprocess
import sys
import time
from pathlib import Path

SKIP_VARIABLE = "AMBCONTACT_SKIP_WARMUP"

#: How many kernels this process compiled and how many it loaded (numba's own counters of
#: every dispatcher in a loaded ambcontact module), printed as the last line of each run.
_COUNT = """
import sys
from numba.core.dispatcher import Dispatcher
misses = hits = 0
for name, module in list(sys.modules.items()):
    if name.startswith("ambcontact"):
        for value in list(vars(module).values()):
            if isinstance(value, Dispatcher):
                misses += sum(value.stats.cache_misses.values())
                hits += sum(value.stats.cache_hits.values())
print(misses, hits)
"""

#: One script a process: the paper's disk (a one-plane machine, an evaluation of its own);
#: a whole machine kicked into contact, then a drop (AMBs failed, gravity, a free spin)
#: onto the ball TDBs of ``rigid-body-ball``.
RUNS = {
    "one-plane": """
from ambcontact import presets, simulate   # the paper's disk: a one-plane machine
simulate(presets.paper("fig4").with_solver(t_end=1e-3))
""",
    "machine": """
from ambcontact import Solver, presets
from ambcontact.machine import (AMBFailure, Gravity, MachineInitial, MachineRun, Spin,
                                simulate_machine)
kick = MachineRun(solver=Solver(t_end=1e-3), initial=MachineInitial(rotor_velocity=(0.3, 0.0)))
simulate_machine(presets.machine("rigid-body"), kick)
drop = MachineRun(solver=Solver(t_end=2e-3), failure=AMBFailure(stations="all"),
                  gravity=Gravity(acceleration=(0.0, -9.81)), spin=Spin(free=True))
simulate_machine(presets.machine("rigid-body-ball"), drop)
""",
}


def skipped() -> bool:
    """Whether ``AMBCONTACT_SKIP_WARMUP`` asks to skip the warm-up."""
    return os.environ.get(SKIP_VARIABLE, "").strip().lower() not in ("", "0", "false", "no")


def warm_up(cwd: Path | str | None = None, timeout: float = 1800.0) -> str:
    """Run every script of :data:`RUNS` in its own process, at once; one line on how it went.

    The processes inherit this one's environment (``PYTHONPATH``, ``NUMBA_CACHE_DIR``), so
    they fill the cache the tests read. A run that fails is reported in the line, not
    raised: the tests that need it will say what is wrong.
    """
    clock = time.monotonic()
    procs = {name: subprocess.Popen([sys.executable, "-c", script + _COUNT], cwd=cwd,
                                    stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
             for name, script in RUNS.items()}
    compiled = loaded = 0
    failed = []
    for name, proc in procs.items():
        try:
            out, err = proc.communicate(timeout=max(1.0, timeout - (time.monotonic() - clock)))
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.communicate()
            failed.append(f"{name}: timed out")
            continue
        if proc.returncode != 0:
            last = err.strip().splitlines()[-1:] or [f"exit code {proc.returncode}"]
            failed.append(f"{name}: {last[0]}")
            continue
        misses, hits = map(int, out.split()[-2:])
        compiled, loaded = compiled + misses, loaded + hits
    took = time.monotonic() - clock
    if failed:
        return f"failed after {took:.1f} s ({'; '.join(failed)})"
    return f"{took:.1f} s ({compiled} kernels compiled, {loaded} loaded from the cache)"


if __name__ == "__main__":
    print(f"numba warm-up for the tests: {warm_up()}", flush=True)
