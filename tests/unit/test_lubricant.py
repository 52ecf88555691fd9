"""The lubricant's viscosity at its temperature (ambcontact.thermal.lubricant).

Reference: ASTM D341's Walther equation, ``log log (nu + 0.7) = A - B log T``
(nu in mm^2/s, T in K), a straight line through an oil's viscosities at 40 C
and 100 C; and, coupled, a coast-down whose lubricated TDBs thin as they heat
loses less speed to Palmgren's viscous moment than one at a constant viscosity.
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


def test_a_lubricated_tdb_that_thins_as_it_heats_drags_less():
    from ambcontact.coastdown.scheme import coast_down
    from ambcontact.machine import AMBFailure, CoastDown, Gravity, MachineRun, Spin
    from ambcontact.presets import machine

    base = machine("rigid-body-ball")
    run = MachineRun(failure=AMBFailure(stations="all", time=0.02),
                     gravity=Gravity(acceleration=(0.0, -9.81)), spin=Spin(free=True),
                     coastdown=CoastDown(t_end=10.0))
    speeds = []
    for nu_100 in (0.0, 5.4e-6):
        oiled = base.replace(tdbs=tuple(t.replace(
            race_drag_model="palmgren", palmgren_viscous_factor=2.0, palmgren_viscosity=32e-6,
            palmgren_viscosity_100=nu_100) for t in base.tdbs))
        speeds.append(coast_down(oiled, run).records[-1].speed)
    assert speeds[1] > speeds[0]    # the oil above 40 C is thinner: less viscous moment
