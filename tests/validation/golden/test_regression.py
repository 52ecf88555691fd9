"""Golden regression values of the shipped preset (not literature: our own earlier output).

They guard against unintended changes; update them only with a reason in
the commit message. Tolerances are loose against solver noise, tight
against model changes. Recorded on the disk's own engine; the one engine
(the paper's disk as a machine) gives every one of them at these digits,
so they stand as recorded.
"""

from __future__ import annotations

import pytest

from ambcontact.engine import analysis

GOLDEN = {
    # case: (mean contact force N, final |w| mm, final arg(w) deg)
    "fig1": (1400.78, 0.42483, -39.013),
    "fig4": (1572.52, 0.42577, -39.103),
}
LOSS_FORCE_N = {"fig5": 240.58, "fig6a": 315.76, "fig6b": 368.27}


@pytest.mark.parametrize("case", sorted(GOLDEN))
def test_steady_rub(paper, case):
    r = paper(case)
    force, radius, angle = GOLDEN[case]
    w = analysis.final_rotating_position(r)
    assert analysis.mean_contact_force(r) == pytest.approx(force, rel=1e-4)
    assert abs(w) * 1e3 == pytest.approx(radius, rel=1e-4)
    assert analysis.angle_deg(w) == pytest.approx(angle, abs=0.01)


@pytest.mark.parametrize("case", sorted(LOSS_FORCE_N))
def test_amb_force_at_loss_of_contact(paper, case):
    assert analysis.amb_force_at_last_loss(paper(case)) == pytest.approx(LOSS_FORCE_N[case],
                                                                       rel=1e-3)
