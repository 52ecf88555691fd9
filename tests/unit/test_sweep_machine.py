"""Machine studies: a study file's ``[base] file`` naming a machine file varies a whole machine.

References: each case equals the same machine simulated on its own with
``simulate_machine`` (the study layer adds no physics); local processes and
a resumed study give the dataset of one uninterrupted in-process run
exactly; a case the machine refuses is recorded as ``invalid``, never
raised.
"""

import json
import math
import re

import numpy as np
import pytest
import xarray as xr

from ambcontact.cli import main
from ambcontact.errors import ParameterError
from ambcontact.files.machine_file import default_run, machine_to_toml
from ambcontact.machine import simulate_machine
from ambcontact.presets import machine
from ambcontact.sweep import (
    Grid,
    InProcess,
    LocalProcesses,
    MachineCase,
    Study,
    run_study,
    with_machine_parameters,
)
from ambcontact.sweep.config import study_from_toml
from ambcontact.sweep.machine_outcomes import (
    PLANE_OUTCOMES,
    RUN_OUTCOMES,
    machine_case_outcomes,
)

SHIPPED = machine("rigid-body")
BASE = MachineCase(SHIPPED, default_run(SHIPPED)).with_solver(t_end=0.05)
GRID = Grid({"unbalance[0].magnitude": [4.6e-5, 3.0e-3], "kick.speed": [0.0, 0.3]})
PLANES = ("nde-tdb", "de-tdb")


def grid_study() -> Study:
    return Study("machine-grid", BASE, GRID)


@pytest.fixture(scope="module")
def reference():
    return run_study(grid_study(), executor=InProcess()).dataset


def _same(got, want, name: str) -> None:
    if isinstance(want, float) and math.isnan(want):
        assert math.isnan(got), name
    else:
        assert got == want, name


def test_each_case_equals_its_own_machine_run(reference):
    values = {"unbalance[0].magnitude": 3.0e-3, "kick.speed": 0.3}
    case = with_machine_parameters(BASE, values)
    assert case.machine.unbalances[0].magnitude == 3.0e-3
    assert case.run.initial.rotor_velocity == (0.3, 0.0)
    alone = machine_case_outcomes(simulate_machine(case.machine, case.run))
    row = reference.sel(values)
    for name, value in alone.items():
        _same(row[name].item(), value, name)
    assert alone["contact_episodes"] > 0  # the kick touches down
    assert alone["peak_contact_force_N"] == max(alone[f"{p}.peak_contact_force_N"]
                                                for p in PLANES)


def test_dataset_has_every_documented_outcome_per_plane(reference):
    names = [*RUN_OUTCOMES, *(f"{p}.{k}" for p in PLANES for k in PLANE_OUTCOMES)]
    assert list(reference.data_vars) == names
    assert reference["status"].dims == ("unbalance[0].magnitude", "kick.speed")
    assert (reference["status"] == "success").all()
    for name in names:
        assert reference[name].attrs["description"], name
    assert reference["nde-tdb.final_radius_mm"].attrs["units"] == "mm"
    assert reference["persistent_rub"].dtype == bool
    assert json.loads(reference.attrs["tdb_planes"]) == list(PLANES)
    assert "exp(-i Omega t)" in reference.attrs["convention_rotating_frame"]
    # the shipped unbalance at rest never touches; 65 times as much rubs on at both planes
    quiet = reference.isel({"unbalance[0].magnitude": 0, "kick.speed": 0})
    assert quiet["contact_episodes"] == 0 and np.isnan(quiet["nde-tdb.last_contact_end_s"])
    rub = reference["persistent_rub"].values.tolist()
    assert rub == [[False, False], [True, True]]
    for plane in PLANES:
        assert (reference[f"{plane}.persistent_rub"] <= reference["persistent_rub"]).all()
    assert np.isnan(reference["nde-tdb.last_contact_end_s"].values[1]).all()  # still rubbing


def test_local_processes_give_the_same_dataset(reference):
    run = run_study(grid_study(), executor=LocalProcesses(2), batch_size=1)
    xr.testing.assert_identical(run.dataset, reference)
    assert run.computed_cases == 4


def test_resume_computes_nothing_new(reference, tmp_path):
    store = tmp_path / "store"
    first = run_study(grid_study(), store=store, executor=InProcess(), batch_size=2)
    xr.testing.assert_identical(first.dataset, reference)
    again = run_study(grid_study(), store=store, resume=True, executor=InProcess())
    assert (again.computed_cases, again.reused_cases) == (0, 4)
    xr.testing.assert_identical(again.dataset, reference)
    summary = again.summary()
    assert summary["persistent_rub"] == 2
    assert summary["persistent_rub_by_tdb"] == {
        p: int(reference[f"{p}.persistent_rub"].sum()) for p in PLANES}


@pytest.mark.parametrize(("name", "hint"), [
    ("tdb[0].clearence", "did you mean 'tdb[0].clearance'"),
    ("tdb[2].clearance", "it has 2 [[tdb]]"),
    ("amb.proportional_gain", "amb[0].proportional_gain"),
    ("amb.proportional_gain", "amb.NAME.proportional_gain"),
    ("tdb.de.clearance", "the name of a [[tdb]] of the machine: nde-tdb, de-tdb"),
    ("tdb.de-tdb.clearence", "did you mean 'tdb[1].clearance'"),
    ("initial.rotor_velocity", "initial.rotor_velocity[1]"),
    ("tdb[0].name", "names label the outcomes"),
    ("rotr.mass", "did you mean 'rotor'"),
])
def test_an_unknown_parameter_is_refused_naming_it(name, hint):
    with pytest.raises(ParameterError, match="^" + re.escape(name)) as err:
        Study("bad", BASE, Grid({name: [1.0, 2.0]}))
    assert hint in str(err.value)


def test_cases_the_machine_refuses_are_invalid_while_the_others_run():
    study = Study("clearances", BASE, Grid({"tdb[0].clearance": [2.5e-4, 6.0e-4],
                                           "amb[1].proportional_gain": [13448.0, 1000.0]}))
    ds = run_study(study, executor=InProcess()).dataset
    assert ds["status"].values.tolist() == [["success", "invalid"], ["invalid", "invalid"]]
    assert "tdb[0].clearance = 0.0006" in ds["message"].values[1, 0]
    assert "air gap" in ds["message"].values[1, 0]
    assert "levitate" in ds["message"].values[0, 1]
    bad = ds.isel({"tdb[0].clearance": 1})
    assert np.isnan(bad["nde-tdb.peak_contact_force_N"]).all()
    assert (bad["de-tdb.contact_episodes"] == -1).all()


def test_a_failed_integration_keeps_its_status():
    # the levitated case takes 150 steps and 51 rejected ones, the kicked case over a thousand
    study = Study("steps", BASE, Grid({"kick.speed": [0.0, 0.3], "solver.max_steps": [400.0]}))
    ds = run_study(study, executor=InProcess()).dataset.squeeze("solver.max_steps")
    assert ds["status"].values.tolist() == ["success", "max_steps"]
    assert "max_steps" in ds["message"].values[1]
    assert ds["t_final_s"].values[1] < 0.05
    assert np.isnan(ds["de-tdb.mean_contact_force_last_10_revs_N"].values[1])


def failing_runner(case, values):
    raise RuntimeError("a bug in a runner")


def test_a_runner_that_raises_is_an_error_case_with_every_outcome():
    study = Study("boom", BASE, Grid({"kick.speed": [0.0, 0.3]}), runner=failing_runner)
    ds = run_study(study, executor=InProcess()).dataset
    assert (ds["status"] == "error").all()
    assert "RuntimeError: a bug in a runner" in ds["message"].values[0]
    assert list(ds.data_vars) == list(study.outcomes)
    assert (ds["nde-tdb.contact_episodes"] == -1).all() and not ds["persistent_rub"].any()


def test_speed_and_station_parameters_build_the_case():
    case = with_machine_parameters(BASE, {"machine.speed": 2000.0, "amb_force.station": "de",
                                          "amb_force.amplitude": 20.0,
                                          "amb_force.ramp_start": 0.0, "amb_force.ramp_time": 0.01,
                                          "initial.rotor_position[1]": 1e-5})
    assert (case.machine.speed, case.machine.max_speed) == (2000.0, 2000.0)
    assert (case.run.amb_force.station, case.run.amb_force.amplitude) == ("de", 20.0)
    assert case.run.initial.rotor_position == (0.0, 1e-5)
    with pytest.raises(ParameterError, match=r"^amb_force\.ramp_time"):  # ends after t_end
        with_machine_parameters(BASE, {"amb_force.amplitude": 20.0})


def test_a_station_named_is_the_station_numbered():
    """``amb.de.proportional_gain`` and ``tdb.nde-tdb.clearance`` set the keys of
    ``amb[1]`` and ``tdb[0]`` of the shipped machine, which are those stations."""
    named = with_machine_parameters(BASE, {"amb.de.proportional_gain": 15000.0,
                                           "tdb.nde-tdb.clearance": 2e-4})
    numbered = with_machine_parameters(BASE, {"amb[1].proportional_gain": 15000.0,
                                              "tdb[0].clearance": 2e-4})
    assert named.machine == numbered.machine
    assert named.machine.ambs[1].proportional_gain == 15000.0
    assert named.machine.tdbs[0].clearance == 2e-4


def _write_study(folder, space: str) -> None:
    (folder / "machine.toml").write_text(machine_to_toml(SHIPPED))
    (folder / "study.toml").write_text(
        'name = "machine-kicks"\n[base]\nfile = "machine.toml"\n[base.solver]\nt_end = 0.05\n'
        + space)


def test_a_study_file_naming_a_machine_file_is_a_machine_study(tmp_path):
    _write_study(tmp_path, '[grid]\n"unbalance[0].magnitude" = [4.6e-5, 3.0e-3]\n'
                           '"kick.speed" = [0.0, 0.3]\n')
    study = study_from_toml((tmp_path / "study.toml").read_text(), tmp_path)
    assert study.is_machine and study.base.run.solver.t_end == 0.05
    assert study.identity()["base"] == BASE.to_dict()
    with pytest.raises(ParameterError, match=r"^base\.tdb"):
        study_from_toml('[base]\nfile = "machine.toml"\n[base.tdb]\nclearance = 1e-4\n'
                        '[grid]\n"kick.speed" = [0.0]\n', tmp_path)


def test_command_line_machine_study_end_to_end(tmp_path, capsys, reference):
    _write_study(tmp_path, '[grid]\n"unbalance[0].magnitude" = [4.6e-5, 3.0e-3]\n'
                           '"kick.speed" = [0.0, 0.3]\n')
    out = tmp_path / "out"
    args = ["sweep", "custom", "--config", str(tmp_path / "study.toml"), "--out", str(out),
            "--workers", "2", "--quiet", "--json"]
    assert main(args) == 0
    info = json.loads(capsys.readouterr().out)
    assert info == json.loads((out / "summary.json").read_text())
    assert (info["cases"], info["computed_cases"], info["status"]) == (4, 4, {"success": 4})
    assert info["persistent_rub"] == 2 and set(info["persistent_rub_by_tdb"]) == set(PLANES)
    assert info["closed_form_agreement"] is None
    with xr.open_dataset(out / "machine-kicks.nc") as ds:
        for name in reference.data_vars:
            np.testing.assert_array_equal(ds[name].values, reference[name].values)
    assert (out / "machine-kicks.png").stat().st_size > 10_000
    assert main([*args[:-1], "--resume"]) == 0
    assert "4 cases (0 computed, 4 from the store)" in capsys.readouterr().out


def test_command_line_refuses_an_unknown_machine_parameter(tmp_path, capsys):
    _write_study(tmp_path, '[grid]\n"tdb[0].clearence" = [2e-4]\n')
    assert main(["sweep", "custom", "--config", str(tmp_path / "study.toml"), "--out",
                 str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "tdb[0].clearence" in err[0] and "tdb[0].clearance" in err[0]


def largest_excursion(result):
    """An extra outcome of a machine study: the de-tdb plane's largest excursion (m)."""
    return {"de_excursion_m": float(np.max(np.abs(result.tdb("de-tdb").position)))}


def test_a_machine_study_keeps_its_extra_outcomes_per_case():
    study = Study("extras", BASE, Grid({"kick.speed": [0.0, 0.3]}),
                  extra_outcomes=largest_excursion)
    ds = run_study(study, executor=InProcess()).dataset
    for k, kick in enumerate([0.0, 0.3]):
        case = with_machine_parameters(BASE, {"kick.speed": kick})
        expected = largest_excursion(simulate_machine(case.machine, case.run))["de_excursion_m"]
        assert float(ds["de_excursion_m"].values[k]) == expected
    assert ds["de_excursion_m"].values[1] > ds["de_excursion_m"].values[0]   # the kick shows


def test_extra_outcomes_beside_a_runner_of_ones_own_are_refused():
    with pytest.raises(ParameterError, match=r"^extra_outcomes"):
        Study("extras", BASE, Grid({"kick.speed": [0.0]}), extra_outcomes=largest_excursion,
              runner=failing_runner)
