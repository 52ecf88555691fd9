"""The paper's qualitative results on the shipped preset.

Reference: the paper, Figs 3-8 (contact-free orbit; persistent rub after
the 0.3 m/s kick; recovery under ramped synchronous AMB force at 180, +150
and -150 deg; recovery under synchronous TDB whirl).
"""

from __future__ import annotations

import pytest

from ambcontact import presets, simulate
from ambcontact.engine import analysis


def test_fig3_contact_free(paper):
    r = paper("fig3")
    assert r.status.ok and not r.episodes


@pytest.mark.parametrize("case", ["fig1", "fig4"])
def test_kick_ends_in_persistent_rub(paper, case):
    r = paper(case)
    assert r.status.ok
    assert r.in_contact_at_end
    # bouncing first, then one contact that lasts over the last 0.4 s
    assert len(r.episodes) > 1
    assert r.episodes[-1].start < 0.1
    assert analysis.mean_contact_force(r) > 100.0


@pytest.mark.parametrize("case", ["fig5", "fig6a", "fig6b"])
def test_ramped_amb_force_recovers(paper, case):
    r = paper(case)
    assert not r.in_contact_at_end
    loss = analysis.amb_force_at_last_loss(r)
    assert 0 < loss <= r.scenario.amb_force.amplitude
    # the rotor stays contact-free for at least the last 0.2 s
    assert analysis.last_contact_end(r) < r.scenario.solver.t_end - 0.2


def test_loss_force_ordering_follows_the_paper(paper):
    """The paper needs 270 N at 180 deg, 340 N at +150 deg, 425 N at -150 deg: 180 is easiest."""
    f180, f150, fm150 = (analysis.amb_force_at_last_loss(paper(c))
                         for c in ("fig5", "fig6a", "fig6b"))
    assert f180 < f150 and f180 < fm150


def test_tdb_whirl_recovers_in_our_phase_window():
    """0.1 mm synchronous TDB whirl recovers the rotor at 180 deg from the key mark, where the
    paper's unbalance sits.

    (The paper's 90 deg is in its own, unstated, phase origin.)
    """
    base = presets.paper("fig8")
    r = simulate(base.replace(tdb_whirl=base.tdb_whirl.replace(phase_deg=180.0)))
    assert not r.in_contact_at_end
    assert analysis.last_contact_end(r) < 0.3
