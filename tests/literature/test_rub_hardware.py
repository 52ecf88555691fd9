"""The rub theory with the real hardware (resilient TDB, linear contact; receptance form).

References: direct time simulation of the same machine (paper data, linear
AMB); the paper form as the rigid limit; the paper form's analytic
stability as a check of the eigenvalue route.
"""

from __future__ import annotations

import pytest

from ambcontact import TDB, Contact, SynchronousAMBForce, analysis, presets, simulate, theory


def test_simulated_fig1_rub_is_the_hardware_branch(paper):
    """Fig 1 (linear AMB, resilient TDB, 1e9 N/m contact) settles exactly on branch 1."""
    r = paper("fig1")
    high = theory.rub_branches(r.scenario.system, form="hardware")[0]
    assert high.stable
    assert analysis.mean_contact_force(r) == pytest.approx(high.contact_force, rel=1e-6)
    w = analysis.mean_rotating_position(r)
    assert abs(w - high.rotor_position) < 1e-6 * r.scenario.system.tdb.clearance


def test_rigid_limit_is_the_paper_form():
    sysm = presets.paper("fig1").system
    rigid = sysm.replace(tdb=TDB(rigid=True), contact=Contact(stiffness=1e12))
    for a, b in zip(theory.rub_branches(rigid, "hardware"), theory.rub_branches(rigid, "paper"),
                    strict=True):
        assert a.contact_force == pytest.approx(b.contact_force, rel=1e-5)  # f_c / k_c / c_r ~ 3e-6
        assert a.angle_deg == pytest.approx(b.angle_deg, abs=1e-3)
        assert a.stable == b.stable
    assert theory.rub_min_unbalance(rigid, "hardware") == pytest.approx(
        theory.rub_min_unbalance(rigid, "paper"), rel=1e-5)


def test_eigenvalue_verdicts_one_attractor_one_saddle():
    sysm = presets.paper("fig1").system
    stable = [b.stable for b in theory.rub_branches(sysm, "hardware")]
    assert stable == [True, False]


def test_hardware_form_needs_a_linear_contact():
    from ambcontact.errors import ParameterError

    sysm = presets.paper("fig1").system.replace(contact=Contact(law="hertz"))
    with pytest.raises(ParameterError, match=r"contact\.law"):
        theory.rub_branches(sysm, "hardware")
    with pytest.raises(ParameterError, match="form"):
        theory.rub_branches(sysm, "exact")


def test_hardware_threshold_bounds_slow_ramps_from_below():
    """Resilient TDB, linear AMB: simulated loss of contact under ramps of AMB force at 180 deg
    approaches the quasi-static closed-form threshold from above as the ramp slows."""
    case = presets.paper("fig1")
    threshold = theory.amb_recovery_min_force(case.system, 180.0, form="hardware")
    lost = []
    for ramp_time in (0.1, 0.4):
        force = SynchronousAMBForce(400.0, 180.0, ramp_start=0.1, ramp_time=ramp_time)
        r = simulate(case.replace(amb_force=force).with_solver(t_end=0.15 + ramp_time))
        lost.append(analysis.amb_force_at_last_loss(r))
    assert threshold < lost[1] < lost[0]
    assert lost[1] < 1.2 * threshold
