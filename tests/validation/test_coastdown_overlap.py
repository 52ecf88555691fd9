"""The coast-down's averaged scheme against its full transient, and its heat against a drop.

References: the full transient integration of the same coast-down (``averaging =
false``: every second integrated) over the first 60 s after the failure, which the
averaged run must match to 1 % in spin speed, race speeds, node temperature rises and
heat (docs/design.md#coast-downs); the same over the first 3 s of a persistent
synchronous forward whirl, and the full transient across one averaged step, where the
step must carry the whirl's orbit; and ``simulate_machine``'s drop of the same machine,
whose TDB heat over the first windows the coast-down's networks must receive.
"""

import copy

import numpy as np
import pytest

from ambcontact.coastdown.averaged import averaged_step, recent_rates, steady
from ambcontact.coastdown.full_window import open_stand, run_full_window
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
    _agree_to_one_percent(a, f)


def _agree_to_one_percent(a, f):
    """The changes over the overlap, not only the values: the speed lost, each race's speed,
    each node's rise and each TDB's heat, within 1 %."""
    assert 1000.0 - a.speed == pytest.approx(1000.0 - f.speed, rel=0.01)
    for ta, tf in zip(a.tdbs, f.tdbs, strict=True):
        assert ta.race_speed == pytest.approx(tf.race_speed, rel=0.01)
        np.testing.assert_allclose(ta.temperature - 293.15, tf.temperature - 293.15,
                                   rtol=0.01)
        assert ta.heat_in == pytest.approx(tf.heat_in, rel=0.01)


def _whirling():
    """``rigid-body-ball`` with a static unbalance of 1.5e-3 kg m at each plane: at 1000 rad/s
    its 1.5 kN beats the weight, and the journals whirl forward in their TDBs, in time
    with the spin (a blade lost, say)."""
    ball = machine("rigid-body-ball")
    return ball.replace(unbalances=tuple(u.replace(magnitude=1.5e-3, phase_deg=0.0)
                                         for u in ball.unbalances))


@pytest.fixture(scope="module")
def whirl_overlap():
    return (coast_down(_whirling(), _run(3.0, True, rtol=1e-6)),
            coast_down(_whirling(), _run(3.0, False, rtol=1e-6)))


def test_a_persistent_forward_whirl_is_averaged_and_matches_the_full_transient(whirl_overlap):
    averaged, full = whirl_overlap
    assert averaged.time_in("averaged") > 0.5 * 3.0
    assert all(t.whirl == "forward rub" for r in full.records[2:] for t in r.tdbs)
    a, f = averaged.records[-1], full.records[-1]
    assert [t.whirl for t in a.tdbs] == ["forward rub"] * 2      # still whirling after steps
    _agree_to_one_percent(a, f)


def test_an_averaged_step_carries_a_synchronous_whirl_where_the_full_transient_takes_it():
    """Across a 0.4 s step (about 63.4 turns of the key mark) the orbit of a whirl locked to
    the unbalance must come out where integrating the step in full takes it; left as it lay
    it would stand 2.7 rad behind."""
    run = _run(3.0, True, rtol=1e-6)
    machine_, stand, races = open_stand(_whirling(), run)
    window = run.coastdown.window(machine_.speed)
    windows = []
    for k in range(3):
        windows.append(run_full_window(machine_, run, stand, window, k == 0)[0])
    assert steady(windows[-2], windows[-1], run.coastdown.rate_agreement)
    carried, integrated = copy.deepcopy(stand), copy.deepcopy(stand)
    averaged_step(machine_, carried, recent_rates(*windows[-2:]), 0.4, stand.spin, races)
    run_full_window(machine_, run, integrated, 0.4, False)
    ya, yf = carried.state.y_final, integrated.state.y_final
    c = machine_.tdbs[0].clearance
    orbit_speed = machine_.speed * np.hypot(*yf[:2])
    assert np.max(np.abs(ya[:2] - yf[:2])) < 0.1 * c                   # x, y of the rotor
    assert np.max(np.abs(ya[4:6] - yf[4:6])) < 0.1 * orbit_speed        # its velocity
    left = stand.state.y_final                                       # not carried
    assert np.max(np.abs(left[:2] - yf[:2])) > 1.0 * c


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
