"""A rolling-element (ball) TDB: the right-hand side against the numpy reference, inputs.

References: crosscheck/machine_reference.py (written from the stations; its
ball set is ambcontact.machine.ball_bearing.ball_set_force, not the kernel's
loop); docs/design.md#rolling-element-tdb.
"""

from __future__ import annotations

import numpy as np
import pytest

from ambcontact import presets
from ambcontact.crosscheck.machine_reference import reference_machine_rhs
from ambcontact.engine import integration
from ambcontact.errors import ParameterError
from ambcontact.files.machine_file import machine_from_toml, machine_to_toml
from ambcontact.machine import AMBFailure, Gravity, MachineRun, Spin, TDBStation
from ambcontact.machine.packing import pack_machine
from ambcontact.physics import layout as ML


def _ball_machine(clearance=10e-6, **ball):
    base = presets.machine("rigid-body")
    return base.replace(tdbs=(
        base.tdbs[0].replace(kind="ball", ring_mass=0.2, contact_law="hertz",
                             contact_stiffness=5e9, contact_damping=100.0,
                             bearing_clearance=clearance, **ball),
        base.tdbs[1]))


#: Palmgren's race drag (an oil of 32 mm^2/s, f0 1.5, y 0.6 not to hide behind a square root)
#: and a spin's whole drag law, against the reference's own formulas.
PALMGREN = {"race_drag_model": "palmgren", "palmgren_viscous_factor": 1.5,
            "palmgren_viscosity": 32e-6, "palmgren_z": 0.001, "palmgren_y": 0.6}
DRAG_LAW = {"drag": 1e-3, "drag_constant": 0.05, "drag_quadratic": 2e-6, "drag_smoothing": 300.0}


@pytest.mark.parametrize("drags", [({}, {}), (PALMGREN, DRAG_LAW)], ids=["constant", "palmgren"])
@pytest.mark.parametrize("in_contact", [False, True])
def test_the_ball_tdb_right_hand_side_matches_the_numpy_reference(in_contact, drags):
    machine = _ball_machine(**drags[0])
    run = MachineRun(failure=AMBFailure(stations="all", time=0.0),
                     gravity=Gravity(acceleration=(0.0, -9.81)),
                     spin=Spin(free=True, **drags[1]))
    packed = pack_machine(machine, run)
    ref = reference_machine_rhs(machine, run)
    rng = np.random.default_rng(8)
    scale = packed.atol / run.solver.rtol
    layout = packed.layout
    race, ring = layout.offset("nde-tdb:race"), layout.offset("nde-tdb:ring")
    spin = layout.offset("spin")
    for _ in range(20):
        y = rng.normal(size=scale.size) * scale * 0.1
        y[ring:ring + 2] = rng.normal(size=2) * 20e-6         # the ball set loaded
        y[race], y[race + 1] = rng.uniform(-100, 900), rng.uniform(0, 7)
        y[spin], y[spin + 1] = rng.uniform(0, 50), rng.uniform(200, 1200)
        if in_contact:
            y[0], y[2:4] = 0.4e-3, 0.0
        t = rng.uniform(0.0, 0.03)
        p = packed.p.copy()
        p[ML.P_SEGMENT_START] = t
        dydt, gap = integration.evaluate_fixed(t, y, packed.model(p), machine.speed,
                                               packed.n_contacts)
        expected = ref(t, y)
        assert (gap[:2] > 0).all() == in_contact
        np.testing.assert_allclose(dydt, expected, rtol=1e-10,
                                   atol=1e-12 * np.abs(expected).max())


def test_a_ball_tdb_needs_a_race_mass_and_balls_inside_the_pitch_circle():
    with pytest.raises(ParameterError, match="ring_mass"):
        TDBStation(kind="ball", ring_mass=0.0)
    with pytest.raises(ParameterError, match="ball_diameter"):
        TDBStation(kind="ball", ball_diameter=0.1, pitch_diameter=0.05)
    with pytest.raises(ParameterError, match="balls"):
        TDBStation(kind="ball", balls=2)
    with pytest.raises(ParameterError, match="kind"):
        TDBStation(kind="roller")


def test_a_machine_file_carries_a_ball_tdb():
    machine = _ball_machine()
    assert machine_from_toml(machine_to_toml(machine)) == machine


def test_a_drop_reports_its_peak_force_against_the_ball_sets_ratings():
    from ambcontact.engine.model import Solver
    from ambcontact.files.drop_summary import drop_summary
    from ambcontact.machine import simulate_machine

    run = MachineRun(solver=Solver(t_end=0.06), failure=AMBFailure(stations="all"),
                     gravity=Gravity(acceleration=(0.0, -9.81)), spin=Spin(free=True))
    ball = drop_summary(simulate_machine(presets.machine("rigid-body-ball"), run))["tdbs"][0]
    balls = presets.machine("rigid-body-ball").tdbs[0].ball_set()
    assert ball["static_load_rating_N"] == balls.static_load_rating
    assert ball["peak_over_dynamic_rating"] == pytest.approx(
        ball["peak_normal_force_N"] / balls.dynamic_load_rating, rel=1e-12)
    bushing = drop_summary(simulate_machine(presets.machine("rigid-body"), run))["tdbs"][0]
    assert bushing["static_load_rating_N"] is None and bushing["peak_over_static_rating"] is None
