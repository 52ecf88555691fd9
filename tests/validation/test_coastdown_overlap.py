"""The coast-down's averaged scheme against its full transient, and its heat against a drop.

References: the full transient integration of the same coast-down (``averaging =
false``: every second integrated) over the first 60 s after the failure, which the
averaged run must match to 1 % in spin speed, race speeds, node temperature rises and
heat (docs/design.md#coast-downs); and ``simulate_machine``'s drop of the same machine,
whose TDB heat over the first windows the coast-down's networks must receive.
"""

import numpy as np
import pytest

from ambcontact.coastdown.scheme import coast_down
from ambcontact.engine.model import Solver
from ambcontact.machine import (
    AMBFailure,
    CoastDown,
    Gravity,
    MachineRun,
    Spin,
    simulate_machine,
)
from ambcontact.presets import machine


def _run(t_end: float, averaging: bool, **solver) -> MachineRun:
    return MachineRun(solver=Solver(**solver), failure=AMBFailure(stations="all", time=0.02),
                      gravity=Gravity(acceleration=(0.0, -9.81)), spin=Spin(free=True),
                      coastdown=CoastDown(t_end=t_end, averaging=averaging))


@pytest.fixture(scope="module")
def overlap():
    ball = machine("rigid-body-ball")
    return (coast_down(ball, _run(60.0, True, rtol=1e-6)),
            coast_down(ball, _run(60.0, False, rtol=1e-6)))


def test_the_averaged_run_saves_most_of_the_integration(overlap):
    averaged, full = overlap
    assert averaged.time_in("averaged") > 0.8 * 60.0
    assert averaged.steps < 0.2 * full.steps


def test_the_averaged_run_matches_the_full_transient_to_one_percent(overlap):
    averaged, full = overlap
    a, f = averaged.records[-1], full.records[-1]
    assert a.t == pytest.approx(60.0) and f.t == pytest.approx(60.0)
    assert a.speed == pytest.approx(f.speed, rel=0.01)
    # the changes over the 60 s, not only the values: the speed lost, each rise
    assert 1000.0 - a.speed == pytest.approx(1000.0 - f.speed, rel=0.01)
    for ta, tf in zip(a.tdbs, f.tdbs, strict=True):
        assert ta.race_speed == pytest.approx(tf.race_speed, rel=0.01)
        np.testing.assert_allclose(ta.temperature - 293.15, tf.temperature - 293.15,
                                   rtol=0.01)
        assert ta.heat_in == pytest.approx(tf.heat_in, rel=0.01)


def test_the_networks_receive_the_heat_a_drop_makes():
    ball = machine("rigid-body-ball")
    cd = coast_down(ball, _run(0.5, False))
    drop = simulate_machine(ball, _run(0.5, False).replace(
        solver=Solver(t_end=cd.t_final)))
    for k, trace in enumerate(drop.tdbs):
        made = trace.dissipated_energy[-1] - trace.dissipated_energy[0]
        # the coast-down's clearances grow by a few nm over 0.5 s: the drops differ by that
        assert cd.records[-1].tdbs[k].heat_in == pytest.approx(made, rel=2e-3)
