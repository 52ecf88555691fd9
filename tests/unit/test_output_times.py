"""The output grid ends at ``t_end`` when ``t_end`` falls on it only to rounding.

The fault this guards against: ``t_end = 50 T + 100 T`` (``T`` a revolution) is one ulp
short of the grid's 4801st point, ``150 T``; that point lay past the run's end, was never
sampled, and the last sample of every trace of both engines read NaN. Reference: the
grid's own definition (a sample ``samples_per_revolution`` times a revolution, from 0 to
``t_end`` inclusive).
"""

import math

import numpy as np

from ambcontact import presets, simulate
from ambcontact.engine.model import Solver
from ambcontact.machine import MachineRun, simulate_machine


def _t_end(speed: float) -> float:
    period = 2.0 * math.pi / speed
    t_end = 50 * period + 100 * period
    assert t_end < 150 * period          # the case: the grid's last point a rounding past
    return t_end


def test_the_disks_last_sample_is_taken_at_t_end():
    scenario = presets.paper("fig1")
    t_end = _t_end(scenario.system.rotor.speed)
    result = simulate(scenario.with_solver(t_end=t_end, samples_per_revolution=32))
    assert result.t.size == 4801 and result.t[-1] == t_end
    assert np.all(np.isfinite(result.rotor_position))


def test_a_machines_last_sample_is_taken_at_t_end():
    machine = presets.machine("rigid-body")
    t_end = _t_end(machine.speed)
    result = simulate_machine(machine, MachineRun(solver=Solver(t_end=t_end,
                                                                samples_per_revolution=32)))
    assert result.t.size == 4801 and result.t[-1] == t_end
    assert all(np.all(np.isfinite(trace.position)) for trace in result.tdbs)
