"""The detector's report for a whole machine, watched at one TDB plane.

References: the linear loop's contact-free orbit
(:func:`ambcontact.theory.machine_rub.unbalance_response`), which the scaled
unbalances must give and the run must keep; the disk supervisor's own detection delay
on the paper's Fig 4 rub, which the paper's disk read as a machine must repeat; the
true contact state of each run, which decides whether an alarm is false.
"""

import math

import pytest

from ambcontact import presets
from ambcontact.control.rates import (
    detection_delays,
    machine_detection_delay,
    machine_false_alarms,
    on_the_orbit,
    unbalanced_for_orbit,
)
from ambcontact.theory.machine_rub import unbalance_response

WATCH = "nde-tdb"


@pytest.fixture(scope="module")
def rigid_body():
    return presets.machine("rigid-body")


def test_a_machine_without_unbalance_gets_one_at_the_watched_plane(rigid_body):
    bare = rigid_body.replace(unbalances=())
    plane = rigid_body.tdbs[0].position              # nde-tdb
    m = unbalanced_for_orbit(bare, WATCH, 1e-4)
    assert [u.position for u in m.unbalances] == [plane]
    assert abs(unbalance_response(m, plane)) == pytest.approx(1e-4, rel=1e-12)


def test_the_run_starts_on_the_orbit_and_keeps_it(rigid_body):
    """At 0.42 c the shipped machine's amplifiers stay below their limit: the loop is linear,
    and the orbit the run keeps is the theory's, to 1e-3; no alarm, false or true."""
    row = machine_false_alarms(rigid_body, WATCH, 0.42, 1e-6, revolutions=60)
    assert row["orbit_radius_mm"] == pytest.approx(row["linear_orbit_radius_mm"], rel=1e-3)
    assert row["true_contacts"] == row["false_onsets"] == row["false_persistent"] == 0
    start = on_the_orbit(unbalanced_for_orbit(rigid_body, WATCH, 1e-4))
    assert math.hypot(*start.rotor_velocity) > 0.0 and any(start.tilt)


def test_noise_near_the_clearance_sets_off_onsets_but_never_persistent_contact(rigid_body):
    row = machine_false_alarms(rigid_body, WATCH, 0.95, 10e-6, revolutions=100)
    assert row["true_contacts"] == 0
    assert row["false_onsets"] > 0 and row["false_persistent"] == 0
    assert row["revolutions_with_a_touching_sample"] > 50


def test_a_run_in_contact_for_real_counts_no_false_alarms(rigid_body):
    """At 0.9 c (linear) the rest of the start throws the shipped machine into a lasting rub:
    its orbit grows past the clearance, and the row says so instead of counting alarms."""
    row = machine_false_alarms(rigid_body, WATCH, 0.9, 1e-6, revolutions=60)
    assert row["true_contacts"] > 0 and row["orbit_radius_mm"] > 0.25
    assert row["false_onsets"] is None and row["false_persistent"] is None


def test_the_papers_disk_as_a_machine_detects_its_rub_as_the_disk_does():
    machine, run = presets.paper_machine("fig4")
    mine = machine_detection_delay(machine, run.replace(solver=run.solver.replace(t_end=0.2)),
                                   "tdb")
    disk = detection_delays()["fig4"]
    assert mine["persistent_detected_s"] == pytest.approx(disk["persistent_detected_s"],
                                                          rel=1e-9)
    assert mine["detection_delay_revs"] == pytest.approx(disk["detection_delay_revs"], rel=1e-6)


def test_a_run_without_persistent_contact_has_no_delay(rigid_body):
    run = presets.machine_run("rigid-body")
    assert machine_detection_delay(rigid_body, run, WATCH)["detection_delay_ms"] is None
