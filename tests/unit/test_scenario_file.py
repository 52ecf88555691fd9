"""Scenario files: preset -> TOML -> scenario round trip, partial files, clear errors."""

from __future__ import annotations

import pytest

from ambcontact import LinearAMB, presets
from ambcontact.cli import main
from ambcontact.errors import AmbContactError, ParameterError
from ambcontact.files.scenario_file import from_toml, load_scenario, save_scenario, to_toml


@pytest.mark.parametrize("case", sorted(presets.PAPER_CASES))
def test_round_trip_of_every_paper_case(case, tmp_path):
    sc = presets.paper(case)
    assert from_toml(to_toml(sc)) == sc
    assert load_scenario(save_scenario(sc, tmp_path / "case.toml")) == sc


def test_every_key_has_a_comment():
    text = to_toml(presets.paper("fig4"))
    keys = [line for line in text.splitlines() if " = " in line and not line.startswith("#")]
    assert keys and all("  # " in line for line in keys)
    assert "measured from the key mark" in text


def test_partial_file_takes_the_paper_values():
    sc = from_toml('[rotor]\nspeed = 1200.0\n[amb]\nmodel = "linear"\n')
    assert sc.system.rotor.speed == 1200.0
    assert isinstance(sc.system.amb, LinearAMB)
    assert sc.system.tdb == presets.paper("fig4").system.tdb


@pytest.mark.parametrize(("text", "match"), [
    ("[tdb]\nmount_stiffnes = 1e7\n", r"tdb\.mount_stiffnes.*mount_stiffness"),
    ("[tdb]\nmount_stiffness = -1.0\n", r"tdb\.mount_stiffness = -1\.0"),
    ("[rotorr]\nmass = 1.0\n", r"rotorr"),
    ("[tdb\n", r"not valid TOML"),
])
def test_bad_files_name_the_problem(text, match):
    with pytest.raises((ParameterError, AmbContactError), match=match):
        from_toml(text)


def test_missing_file():
    with pytest.raises(AmbContactError, match="no such scenario file"):
        load_scenario("/nonexistent/case.toml")


def test_command_line_preset_then_simulate_with_override(tmp_path, capsys):
    assert main(["preset", "paper", "--case", "fig3"]) == 0
    path = tmp_path / "case.toml"
    path.write_text(capsys.readouterr().out)
    assert load_scenario(path) == presets.paper("fig3")
    assert main(["simulate", str(path), "--t-end", "0.05", "--json", "--quiet"]) == 0
    assert '"t_final_s": 0.05' in capsys.readouterr().out
    bad = tmp_path / "bad.toml"
    bad.write_text("[solver]\nrtol = 5\n")
    assert main(["simulate", str(bad)]) == 2
    assert capsys.readouterr().err.count("\n") == 1
