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


@pytest.mark.parametrize("contact", [False, True], ids=["contact-free", "with-contact"])
def test_the_energy_closes_with_the_heat_stored_and_lost(contact):
    """The windows' energy audit: the change of kinetic, potential and strain energy plus what
    was dissipated (the TDBs' heat, which their networks store or lose, the damping, the drag)
    less the work put in. Contact-free: a levitated rotor coasting on its drag."""
    ball = machine("rigid-body-ball")
    run = _run(1.0, False)
    if not contact:
        run = run.replace(failure=AMBFailure(), spin=Spin(free=True, drag=1e-3))
    cd = coast_down(ball, run)
    ledger = cd.energy("full")
    scale = max(abs(ledger["mechanical_change"]), ledger["dissipated"])
    assert abs(ledger["energy_residual"]) < (1e-8 if not contact else 1e-7) * scale
    heat = sum(t.heat_in for t in cd.records[-1].tdbs)
    kept = sum(t.heat_stored + t.heat_lost for t in cd.records[-1].tdbs)
    assert heat == pytest.approx(kept, rel=1e-11, abs=1e-12)
    if contact:
        assert heat > 0.5 * ledger["dissipated"]          # most of it is the TDBs' heat
    else:
        assert heat == 0.0 and cd.records[-1].tdbs[0].whirl == "contact-free"
