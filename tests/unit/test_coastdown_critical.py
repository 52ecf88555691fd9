"""The critical speeds of a rotor on its TDBs (ambcontact.coastdown.critical).

References: a rigid rotor on two equal springs at equal distances from its centre of
mass has the closed-form bounce and rock frequencies ``sqrt(2 k / m)`` and ``sqrt(2 k a^2
/ I_t)``; a Hertz contact's tangent stiffness is ``1.5 K^(2/3) F^(1/3)``; and the
averaged step's rule: it stops short of a critical speed it would cross.
"""

import math

import pytest

from ambcontact.coastdown.critical import critical_speeds, step_crossing, support_stiffness
from ambcontact.presets import machine


def test_a_rigid_rotor_on_two_springs_bounces_and_rocks_as_its_closed_forms():
    m = machine("rigid-body-ball")
    k = support_stiffness(m, m.tdbs[0])
    rotor = m.rotor
    a = abs(m.tdbs[0].position - rotor.centre_of_mass)      # both TDBs 0.26 m out
    expected = sorted([math.sqrt(2 * k / rotor.mass),
                       math.sqrt(2 * k * a * a / rotor.transverse_inertia)])
    assert critical_speeds(m) == pytest.approx(expected, rel=1e-9)


def test_the_hertz_contact_and_the_ball_set_are_in_series():
    m = machine("rigid-body-ball")
    tdb = m.tdbs[0]
    load = 11.4 * 9.81  # about the effective mass at the plane
    contact = 1.5 * tdb.contact_stiffness ** (2 / 3) * load ** (1 / 3)
    assert support_stiffness(m, tdb) < contact        # softer than the contact alone


def test_an_averaged_step_stops_short_of_a_critical_speed():
    # at 1000 rad/s slowing 10 rad/s^2: 700 rad/s is 30 s away, 0.5 s of margin
    assert step_crossing([700.0], 1000.0, -10.0, 60.0, 0.5) == pytest.approx(29.5)
    assert step_crossing([700.0], 1000.0, -10.0, 20.0, 0.5) == 20.0   # not reached
    assert step_crossing([1200.0], 1000.0, -10.0, 60.0, 0.5) == 60.0  # above: passed
    assert step_crossing([999.0], 1000.0, -10.0, 60.0, 0.5) == 0.0    # too close: full
