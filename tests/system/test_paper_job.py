"""``ambcontact paper``: every figure, the report and the summary are written and agree."""

from __future__ import annotations

import json

import pytest

from ambcontact.report.paper.cases import phase_windows


def test_writes_every_figure_report_and_summary(paper_job):
    for name in ("fig1", "fig3", "fig4", "fig5", "fig6", "fig7", "fig8"):
        png = paper_job / f"{name}.png"
        assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
        assert png.stat().st_size > 10_000
    for case in ("fig1", "fig3", "fig4", "fig5", "fig6a", "fig6b", "fig8"):
        assert (paper_job / "results" / f"{case}.nc").stat().st_size > 10_000
    report = (paper_job / "report.md").read_text()
    assert "| quantity | paper | ambcontact |" in report
    assert "measured from the key mark" in report


def test_summary_numbers(paper_job):
    numbers = json.loads((paper_job / "summary.json").read_text())
    ours = numbers["ours"]
    assert ours["contact_free_radius_mm"] == pytest.approx(0.166, abs=5e-4)
    assert ours["fig1_persistent_rub"] and ours["fig4_persistent_rub"]
    for key, target in ours["amb_ramp_target_N"].items():
        assert 0 < ours["amb_loss_force_N"][key] <= target
    assert ours["tdb_whirl_recovery_phase_windows_deg"]
    th = ours["theory_rigid_tdb"]
    assert [b["stable"] for b in th["rub_branches"]] == [True, False]
    assert th["simulated"]["mean_contact_force_N"] == pytest.approx(
        th["rub_branches"][0]["contact_force_N"], rel=2e-3)
    assert "key-mark frame" in numbers["conventions"]["rotating_frame"]


def test_summary_is_strict_json_and_rewrites_leave_no_temporary_files(paper_job):
    """summary.json holds no NaN or Infinity (null instead); every file was renamed into place."""
    def refuse(name):
        raise AssertionError(f"{name} in summary.json")

    json.loads((paper_job / "summary.json").read_text(), parse_constant=refuse)
    assert not [p for p in paper_job.rglob(".*") if ".tmp" in p.name]


def test_phase_windows_wrap_through_180():
    rows = [(p, p >= 150 or p <= -150) for p in range(-180, 180, 10)]
    assert phase_windows([(float(p), ok) for p, ok in rows], 10.0) == [[150.0, -150.0]]
    assert phase_windows([(0.0, False), (90.0, False)], 90.0) == []
