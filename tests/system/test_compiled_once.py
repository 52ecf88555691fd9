"""The integrator is compiled once for every model, and a second process compiles nothing.

The integrator calls a model's evaluation by its address
(``docs/design.md#the-model-interface``): its kernels hold no copy of any
model, so the paper's disk (a one-plane machine) and a whole machine run on the same
compiled loop, and
a process that finds the kernels in numba's cache loads them all from it.
"""

import subprocess
import sys

from ambcontact import presets, simulate
from ambcontact.engine import core
from ambcontact.engine import integrator as I
from ambcontact.engine.model import Solver
from ambcontact.machine import MachineRun, simulate_machine

# a short run of each kind, run here and (as source) in the second process
_RUNS = """
from ambcontact import presets, simulate
from ambcontact.engine.model import Solver
from ambcontact.machine import MachineRun, simulate_machine
simulate_machine(presets.machine("rigid-body"), MachineRun(solver=Solver(t_end=0.002)))
simulate(presets.paper("fig4").with_solver(t_end=0.002))   # a one-plane machine
"""
_PROBE = _RUNS + """
from ambcontact.engine import integrator as I
from ambcontact.physics import models
kernels = [I.march, I.restart, I.evaluate_fixed, I.initial_step, *models.EVALUATORS.values()]
print(sum(sum(k.stats.cache_misses.values()) for k in kernels),
      sum(sum(k.stats.cache_hits.values()) for k in kernels))
"""


def test_the_disk_and_a_machine_run_on_one_compiled_stepping_loop():
    simulate(presets.paper("fig4").with_solver(t_end=0.002))
    simulate_machine(presets.machine("rigid-body"), MachineRun(solver=Solver(t_end=0.002)))
    assert len(I.march.signatures) == 1


def test_a_second_process_loads_every_kernel_from_the_cache():
    exec(_RUNS, {})  # this process compiles (or loads) them and leaves them in the cache
    assert all(core.is_ready(kind) for kind in core.KINDS)
    done = subprocess.run([sys.executable, "-c", _PROBE], capture_output=True, text=True,
                          timeout=900)
    assert done.returncode == 0, done.stderr[-2000:]
    misses, hits = map(int, done.stdout.split())
    assert misses == 0, "a kernel was compiled again in a process that found it cached"
    assert hits >= 6  # the four entry points and the two evaluations, at least once each
