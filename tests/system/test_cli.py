"""The command line: JSON output, options reaching the model, bad input as one line."""

from __future__ import annotations

import contextlib
import io
import json
import subprocess
import sys
import warnings

import pytest

from ambcontact.cli import commands as cli


def run(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "ambcontact.cli", *args], capture_output=True,
                          text=True, timeout=300)


#: Warnings a Python process does not print by default (``python -W default`` would).
_HIDDEN = (DeprecationWarning, PendingDeprecationWarning, ImportWarning, ResourceWarning)


def run_here(*args: str) -> tuple[int, str]:
    """``ambcontact ARGS`` run in this process: its exit code and what it would print on
    stderr, a warning the process would show included (as one line; it takes two there)."""
    err = io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()), \
            warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("default")
        code = cli.main(list(args))
    shown = [w for w in caught if not issubclass(w.category, _HIDDEN)]
    return code, err.getvalue() + "".join(f"{w.category.__name__}: {w.message}\n" for w in shown)


def test_simulate_json_keys_and_values(capsys):
    code = cli.main(["simulate", "--amb", "linear", "--t-end", "0.2", "--json", "--quiet"])
    assert code == 0
    info = json.loads(capsys.readouterr().out)
    for key in ("in_contact_at_end", "contact_episodes", "last_contact_end_s",
                "mean_contact_force_last_10_revs_N", "rotating_frame_final",
                "orbit_radius_last_10_revs_mm", "status", "steps"):
        assert key in info
    assert set(info["rotating_frame_final"]) == {"u_mm", "v_mm", "radius_mm", "angle_deg"}
    assert set(info["orbit_radius_last_10_revs_mm"]) == {"min", "max"}
    assert info["in_contact_at_end"] is True and info["status"] == "success"


def test_options_reach_the_scenario():
    args = cli.build_parser().parse_args(
        ["simulate", "--amb", "linear", "--contact-stiffness", "2e9", "--rigid-tdb",
         "--speed", "900", "--unbalance", "300", "--kick", "0.1", "0.2", "--t-end", "0.3",
         "--amb-force", "100", "--amb-phase", "170", "--ramp-start", "0.05",
         "--ramp-time", "0.02", "--tdb-whirl", "5e-5", "--tdb-phase", "30", "--rtol", "1e-7",
         "--frame", "fixed"])
    sc = cli.scenario_from_args(args)
    assert sc.system.amb.kind == "linear"
    assert sc.system.contact.stiffness == 2e9 and sc.system.tdb.rigid
    assert sc.system.rotor.speed == 900 and sc.system.rotor.unbalance_force == 300
    assert sc.initial.rotor_velocity == (0.1, 0.2)
    assert (sc.amb_force.amplitude, sc.amb_force.phase_deg) == (100, 170)
    assert (sc.tdb_whirl.radius, sc.tdb_whirl.phase_deg) == (5e-5, 30)
    assert sc.amb_force.ramp_start == sc.tdb_whirl.ramp_start == 0.05
    assert sc.solver.t_end == 0.3 and sc.solver.rtol == 1e-7 and sc.solver.frame == "fixed"


def test_frame_option_changes_the_work_not_the_answer(capsys):
    """--frame: the JSON names the frame; the rub agrees to the tolerance, the steps do not."""
    info = {}
    for frame in ("rotating", "fixed"):
        assert cli.main(["simulate", "--amb", "linear", "--t-end", "0.2", "--json", "--quiet",
                         "--frame", frame]) == 0
        info[frame] = json.loads(capsys.readouterr().out)
        assert info[frame]["integration_frame"] == frame
    rot, fix = info["rotating"], info["fixed"]
    assert rot["rotating_frame_final"]["radius_mm"] == pytest.approx(
        fix["rotating_frame_final"]["radius_mm"], abs=1e-8 * 0.4)
    assert 2 * rot["steps"] < fix["steps"]


@pytest.mark.parametrize("args", [
    ["simulate", "--speed", "-3"],
    ["simulate", "--speed", "abc"],
    ["simulate", "--bogus"],
    ["simulate", "--kick", "1"],
    ["simulate", "--kick", "nan", "0"],
    ["simulate", "--amb", "magnetic"],
    ["simulate", "--rtol", "5"],
    ["simulate", "--frame", "inertial"],
    ["simulate", "--contact-stiffness", "0"],
    ["simulate", "--ramp-time", "-1"],
    ["simulate", "--out", "/nonexistent-dir/x.nc", "--t-end", "0.01"],
    [],
    ["frobnicate"],
])
def test_bad_options_one_line_exit_2(args):
    code, err = run_here(*args)  # an exception would fail the test here with its traceback
    assert code == 2, err
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith("ambcontact: error:")


def test_a_bad_option_ends_the_process_with_exit_2_and_one_line():
    """The same as the process sees it: ``python -m ambcontact.cli``, its exit code and stderr."""
    proc = run("simulate", "--bogus")
    assert proc.returncode == 2, proc.stderr
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("ambcontact: error:"), proc.stderr
    assert "Traceback" not in proc.stderr and proc.stdout == ""


def test_numerical_failure_exits_3(capsys):
    code = cli.main(["simulate", "--max-steps", "200", "--quiet", "--json"])
    assert code == 3
    info = json.loads(capsys.readouterr().out)
    assert info["status"] == "max_steps" and info["t_final_s"] < 0.5


def test_theory_json(capsys):
    assert cli.main(["theory", "--json", "--phases", "180,90", "--tdb-radius", "1e-4"]) == 0
    info = json.loads(capsys.readouterr().out)
    assert set(info["contact_free"]) >= {"radius_mm", "phase_deg", "exists"}
    assert [set(b) >= {"contact_force_N", "psi_deg", "driving_force_N", "stable"}
            for b in info["rub_branches"]] == [True, True]
    assert info["amb_recovery_min_force_N"]["90"] is None
    assert info["amb_recovery_min_force_N"]["180"] > 0
    assert info["rub_min_unbalance_N"] < 425 < info["contact_free_max_unbalance_N"]
    assert len(info["tdb_recovery_phase_window_deg"]) == 1
    assert info["form"] == "hardware"


def test_theory_forms_differ(capsys):
    out = {}
    for extra in ([], ["--form", "paper"], ["--rigid-tdb"]):
        assert cli.main(["theory", "--json", *extra]) == 0
        out[" ".join(extra)] = json.loads(capsys.readouterr().out)
    forces = {k: round(v["rub_branches"][0]["contact_force_N"]) for k, v in out.items()}
    # hardware: resilient TDB; paper: rigid TDB and contact; rigid TDB with 1e9 N/m contact
    assert forces == {"": 1401, "--form paper": 1349, "--rigid-tdb": 1352}


@pytest.mark.parametrize("args", [["theory", "--phases", "a,b"], ["theory", "--speed", "-1"],
                                  ["theory", "--tdb-radius", "-1e-4"]])
def test_theory_bad_options(args):
    code, err = run_here(*args)
    assert code == 2 and len(err.strip().splitlines()) == 1


def test_library_is_silent_and_verbose_logs():
    code = ("import ambcontact; from ambcontact import presets, simulate; "
            "simulate(presets.paper('fig3'))")
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          timeout=300)
    assert proc.returncode == 0 and proc.stdout == "" and proc.stderr == ""
    proc = run("simulate", "--case", "fig3", "--t-end", "0.02", "--quiet", "--verbose")
    assert proc.returncode == 0
    assert "ambcontact: reached the end time" in proc.stderr


def test_a_paper_case_written_as_a_machine_runs_as_the_disk_does(tmp_path, capsys):
    """``preset paper-disk --case fig1`` writes the one-disk machine; simulating it on the
    machine engine gives the Fig 1 rub of ``simulate --case fig1`` (reference: the disk
    engine; the two agree to 1e-9 of the clearance, tests/validation/test_machine_transient.py)."""
    assert cli.main(["preset", "paper-disk", "--case", "fig1"]) == 0
    path = tmp_path / "fig1.toml"
    path.write_text(capsys.readouterr().out)
    assert "[[amb]]" in path.read_text() and 'kind = "disk"' in path.read_text()
    assert cli.main(["simulate", str(path), "--quiet", "--json"]) == 0
    (plane,) = json.loads(capsys.readouterr().out)["tdbs"]
    assert cli.main(["simulate", "--case", "fig1", "--quiet", "--json"]) == 0
    disk = json.loads(capsys.readouterr().out)
    assert plane["mean_contact_force_last_10_revs_N"] == pytest.approx(
        disk["mean_contact_force_last_10_revs_N"], rel=1e-7)
    assert plane["contact_episodes"] == disk["contact_episodes"]


def test_preset_list_names_every_shipped_machine_with_its_tdbs(capsys):
    from ambcontact import presets

    assert cli.main(["preset", "--list"]) == 0
    lines = capsys.readouterr().out.splitlines()
    named = {line.split()[0]: line for line in lines}
    assert set(named) == {"paper", "paper-disk", *presets.MACHINES}
    assert "ball TDBs" in named["rigid-body-ball"] and "bushing TDBs" in named["ross-rig"]
    # one column for the descriptions, however long the names
    starts = {len(line) - len(line[len(name):].lstrip()) for name, line in named.items()}
    assert len(starts) == 1
