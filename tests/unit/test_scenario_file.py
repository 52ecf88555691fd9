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


def _written_before_the_key_mark(scenario) -> str:
    """``scenario`` as a file was written while its inputs were phased from the unbalance."""
    from ambcontact.files.scenario_file import HEADER, UNBALANCE_PHASES_HEADER

    text = to_toml(scenario)
    new = HEADER.splitlines()[2] + "\n" + HEADER.splitlines()[3]
    assert new in text
    return text.replace(new, UNBALANCE_PHASES_HEADER + "; the rotating frame is w = z "
                        "exp(-i(Omega t + phi_u)).")


def test_a_file_phased_from_the_unbalance_is_read_from_the_key_mark(tmp_path):
    case = presets.paper("fig5")
    case = case.replace(system=case.system.replace(
        rotor=case.system.rotor.replace(unbalance_phase_deg=40.0)))
    path = tmp_path / "old.toml"
    path.write_text(_written_before_the_key_mark(case))
    with pytest.warns(UserWarning, match=r"from the unbalance force .* 220 deg"):
        read = load_scenario(path)
    assert read.amb_force.phase_deg == 220.0
    assert read.tdb_whirl.phase_deg == case.tdb_whirl.phase_deg + 40.0
    from ambcontact.files.machine_file import load_machine_run

    with pytest.warns(UserWarning):
        _, run = load_machine_run(path)
    assert run.amb_force.phase_deg == 220.0


def test_a_file_phased_from_the_key_mark_or_with_its_unbalance_at_0_is_read_as_it_is(
        tmp_path, recwarn):
    turned = presets.paper("fig5").replace(system=presets.paper("fig5").system.replace(
        rotor=presets.paper("fig5").system.rotor.replace(unbalance_phase_deg=40.0)))
    assert from_toml(to_toml(turned)) == turned
    old_at_0 = _written_before_the_key_mark(presets.paper("fig5"))
    assert from_toml(old_at_0) == presets.paper("fig5")
    assert not recwarn.list
