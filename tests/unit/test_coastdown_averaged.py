"""When a coast-down's motion counts as steady, and how a whirl's orbit crosses a step.

References: the whirl classes of ``ambcontact.machine.whirl`` (which of them are one
state to carry, docs/design.md#coast-downs) and a circular orbit
``z = r exp(i w t)``, whose state a time ``T`` later is its state turned by ``w T``.
"""

import numpy as np
import pytest

from ambcontact.coastdown.averaged import carry_orbit, steady, synchronous
from ambcontact.coastdown.window import PlaneMeasures, WindowMeasures, whirl_ratio


def _plane(whirl: str, ratio: float = 1.0, late_impacts: int = 0) -> PlaneMeasures:
    return PlaneMeasures(name="tdb", heat=1.0, bearing_heat=0.5, heat_power=10.0,
                         bearing_power=5.0, race_speed=990.0, race_rate=-1.0,
                         race_ratio=0.99, whirl=whirl, impacts=late_impacts,
                         late_impacts=late_impacts, peak_normal_force=1e3,
                         peak_inner_pressure=1e9, peak_outer_pressure=1e9, damage=0.0,
                         whirl_ratio=ratio)


def _window(*planes: PlaneMeasures, speed_rate: float = -1.0) -> WindowMeasures:
    return WindowMeasures(t0=0.0, t1=0.1, speed=1000.0, speed_rate=speed_rate, planes=planes,
                          mechanical_change=0.0, dissipated=0.0, work=0.0,
                          energy_residual=0.0)


@pytest.mark.parametrize("whirl", ["resting", "contact-free", "forward rub", "backward whirl"])
def test_two_windows_in_one_persistent_class_are_steady(whirl):
    assert steady(_window(_plane(whirl)), _window(_plane(whirl)), 0.2)


@pytest.mark.parametrize("whirl", ["bouncing", "backward whip", "non-periodic"])
def test_bouncing_a_whip_and_non_periodic_motion_are_never_averaged(whirl):
    assert not steady(_window(_plane(whirl)), _window(_plane(whirl)), 0.2)


@pytest.mark.parametrize(("before", "now"), [
    ((_plane("forward rub"),), (_plane("resting"),)),                        # class left
    ((_plane("forward rub", 1.0),), (_plane("forward rub", 0.5),)),          # ratio changed
    ((_plane("resting"),), (_plane("resting", late_impacts=1),)),            # an impact
    ((_plane("forward rub"), _plane("resting")),) * 2,                       # whirl at one
])
def test_a_change_of_the_motion_is_not_steady(before, now):
    assert not steady(_window(*before), _window(*now), 0.2)


def test_the_spins_rate_must_agree():
    assert not steady(_window(_plane("resting"), speed_rate=-1.0),
                      _window(_plane("resting"), speed_rate=-2.0), 0.2)


def test_a_whirl_in_time_with_the_spin_is_synchronous():
    assert synchronous(_window(_plane("forward rub", 1.01), _plane("forward rub", 0.99)))
    assert not synchronous(_window(_plane("forward rub", 1.01), _plane("forward rub", 0.9)))
    assert not synchronous(_window(_plane("backward whirl", -1.0)))
    assert not synchronous(_window(_plane("resting", 1.0)))


def test_the_whirl_ratio_of_a_forward_orbit_about_an_offset_centre():
    t = np.linspace(0.0, 0.2, 401)
    z = 1e-4 * np.exp(1j * 500.0 * t)                   # about the TDB centre
    assert whirl_ratio(t, z, np.full(t.size, 500.0)) == pytest.approx(1.0, rel=1e-12)
    assert whirl_ratio(t, np.conj(z), np.full(t.size, 250.0)) == pytest.approx(-2.0)


def test_a_carried_circular_orbit_is_the_orbit_later():
    """Two planar pairs, position and velocity, of ``z = c + r e^{iwt}`` at t = 0, carried by
    ``w T`` with the spin's speed unchanged, are the orbit's at ``T``; at a speed ``s`` times
    as high its velocity is ``s`` times as large."""
    w, r, centre, T = 300.0, 2e-4, 1e-5 - 3e-5j, 0.0137

    def state(t, scale=1.0):
        z = centre + r * np.exp(1j * w * t)
        v = 1j * w * scale * r * np.exp(1j * w * t)
        return np.array([z.real, z.imag, v.real, v.imag, 42.0])

    velocities = np.array([False, False, True, True])
    mean = np.array([centre.real, centre.imag, 0.0, 0.0])
    y = state(0.0)
    carry_orbit(y, mean, velocities, w * T, 1.0)
    np.testing.assert_allclose(y, state(T), rtol=0, atol=1e-15)
    y = state(0.0)
    carry_orbit(y, mean, velocities, w * T, 1.5)
    np.testing.assert_allclose(y, state(T, scale=1.5), rtol=0, atol=1e-15)
    assert y[4] == 42.0                                 # scalars are left alone
