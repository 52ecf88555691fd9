"""The lubricant's viscosity at its temperature (ambcontact.thermal.lubricant).

Reference: ASTM D341's Walther equation, ``log log (nu + 0.7) = A - B log T``
(nu in mm^2/s, T in K), a straight line through an oil's viscosities at 40 C
and 100 C; and, coupled, a coast-down's window running a lubricated TDB at the
viscosity its balls' temperature gives.
"""

import math

import numpy as np
import pytest

from ambcontact.errors import ParameterError
from ambcontact.thermal.lubricant import T_40, T_100, WaltherOil


def test_the_line_runs_through_the_data_sheets_two_points():
    oil = WaltherOil(32e-6, 5.4e-6)
    assert oil.viscosity(T_40) == pytest.approx(32e-6, rel=1e-12)
    assert oil.viscosity(T_100) == pytest.approx(5.4e-6, rel=1e-12)


def test_walthers_coordinates_are_a_straight_line_in_log_temperature():
    oil = WaltherOil(68e-6, 8.6e-6)            # an ISO VG 68 oil
    t = np.array([290.0, 320.0, 350.0, 390.0, 420.0])
    y = [math.log10(math.log10(oil.viscosity(x) * 1e6 + 0.7)) for x in t]
    slope, intercept = np.polyfit(np.log10(t), y, 1)
    assert np.allclose(np.polyval([slope, intercept], np.log10(t)), y, atol=1e-12)
    assert slope == pytest.approx(-oil.slope, rel=1e-10)
    assert all(np.diff([oil.viscosity(x) for x in t]) < 0.0)     # thinner when hotter


def test_an_oil_thicker_when_hot_is_refused():
    with pytest.raises(ParameterError, match="viscosity_100"):
        WaltherOil(32e-6, 40e-6)


def test_a_coast_down_window_runs_the_oil_at_the_balls_temperature():
    from ambcontact.coastdown.full_window import _window_machine
    from ambcontact.coastdown.heat import tdb_heats
    from ambcontact.machine import Thermal
    from ambcontact.presets import machine

    base = machine("rigid-body-ball")
    oiled = base.replace(tdbs=tuple(t.replace(
        race_drag_model="palmgren", palmgren_viscous_factor=2.0, palmgren_viscosity=32e-6,
        palmgren_viscosity_100=5.4e-6) for t in base.tdbs))
    heats = tdb_heats(oiled, Thermal())
    for heat in heats:
        heat.advance(30.0, 0.0, 60.0)                  # the bearing's loss heats the balls
    window = _window_machine(oiled, heats, 1000.0)
    balls = heats[0].node("balls")
    assert balls > T_40                                 # past 40 C: thinner than 32 mm^2/s
    expected = WaltherOil(32e-6, 5.4e-6).viscosity(balls)
    assert window.tdbs[0].palmgren_viscosity == pytest.approx(expected, rel=1e-12)
    assert window.tdbs[0].palmgren_viscosity < 32e-6
