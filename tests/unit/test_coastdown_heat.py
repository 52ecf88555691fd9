"""A TDB's temperatures in a coast-down (ambcontact.coastdown.heat), against references.

References: scipy's Radau solution of the same network (``thermal.network.integrate``,
an independent integration of ``C T' = Q - A T + g T_a``), its steady state solved by
hand (``thermal.network.steady_state``), and conservation: the heat put in is the heat
stored plus the heat lost, which the exact propagator keeps to rounding
(docs/design.md#coast-downs).
"""

import numpy as np
import pytest

from ambcontact.coastdown.heat import tdb_heats
from ambcontact.machine import Thermal
from ambcontact.presets import machine
from ambcontact.thermal.network import integrate, steady_state


@pytest.fixture(params=["rigid-body-ball", "rigid-body"])
def heat(request):
    return tdb_heats(machine(request.param), Thermal())[0]


def test_the_exact_step_matches_an_independent_integration(heat):
    q = heat.heat(30.0, 8.0)
    reference = integrate(heat.network, q, (0.0, 120.0), t_eval=[120.0], rtol=1e-11)
    for _ in range(4):                       # four steps of 30 s: no step-size error
        heat.advance(30.0, 30.0, 8.0)
    np.testing.assert_allclose(heat.temperature - 293.15,
                               reference.temperature[-1] - 293.15, rtol=1e-7, atol=1e-9)


def test_the_heat_put_in_is_stored_or_lost(heat):
    for dt, friction, bearing in ((0.1, 200.0, 5.0), (7.0, 0.0, 30.0), (600.0, 1.0, 20.0)):
        heat.advance(dt, friction, bearing)
    assert heat.heat_in == pytest.approx(0.1 * 205.0 + 7.0 * 30.0 + 600.0 * 21.0, rel=1e-14)
    assert abs(heat.heat_in - heat.stored - heat.heat_lost) < 1e-11 * heat.heat_in


def test_a_long_step_reaches_the_steady_state_solved_by_hand(heat):
    heat.advance(1e6, 10.0, 2.0)
    np.testing.assert_allclose(heat.temperature, steady_state(heat.network, heat.heat(10.0, 2.0)),
                               rtol=1e-12)


def test_a_ball_tdbs_clearances_follow_its_temperatures():
    heat = tdb_heats(machine("rigid-body-ball"), Thermal())[0]
    c0 = heat.clearance()
    heat.advance(60.0, 0.0, 30.0)     # the bearing's loss heats the races and balls
    assert heat.clearance() > c0      # the inner race grows away from the cooler journal
    assert heat.internal_clearance() < 0.0       # no clearance to start with: a preload
    assert not heat.seized()


@pytest.mark.parametrize(("limit", "passed"), [(294.0, True), (1000.0, False)])
def test_a_tdb_over_its_temperature_limit_is_reported_with_its_time(limit, passed):
    from ambcontact.coastdown.scheme import coast_down
    from ambcontact.machine import AMBFailure, CoastDown, Gravity, MachineRun, Spin

    run = MachineRun(failure=AMBFailure(stations="all", time=0.02),
                     gravity=Gravity(acceleration=(0.0, -9.81)), spin=Spin(free=True),
                     coastdown=CoastDown(t_end=1.0, temperature_limit=limit))
    cd = coast_down(machine("rigid-body-ball"), run)
    when = cd.events["nde-tdb"]["over_temperature"]
    assert (when is not None) is passed
    if passed:       # the first record whose hottest node is over 294 K
        first = next(r for r in cd.records if r.tdbs[0].temperature.max() > limit)
        assert when == first.t and cd.status.value == "reached the end time"
