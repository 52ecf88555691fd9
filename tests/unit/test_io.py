"""Results files (NetCDF, CSV) and scenario dicts: round trips and clear errors."""

from __future__ import annotations

import csv
import dataclasses
import json
import re

import numpy as np
import pytest
import xarray as xr

from ambcontact import LinearAMB, Scenario, Solver, System, presets, simulate
from ambcontact.engine.result import Status
from ambcontact.engine.state_layout import disk_layout
from ambcontact.errors import AmbContactError, ParameterError
from ambcontact.files.results import (
    MAGNETS,
    ResultsFileError,
    load_netcdf,
    save_csv,
    save_netcdf,
    to_dataset,
)
from ambcontact.files.serialize import scenario_from_dict, scenario_to_dict

ARRAYS = ("t", "rotor_position", "rotor_velocity", "tdb_position", "tdb_velocity",
          "base_position", "normal_force", "friction_force", "penetration", "amb_force",
          "final_state")


@pytest.fixture(scope="module")
def linear_run():
    """Linearised AMB, kicked into contact (episodes, one still open at the end)."""
    return simulate(presets.paper("fig1").with_solver(t_end=0.03))


@pytest.fixture(scope="module")
def nonlinear_run():
    """Nonlinear AMB with a synchronous AMB force ramp (coil currents present)."""
    s = presets.paper("fig5")
    return simulate(s.replace(amb_force=s.amb_force.replace(ramp_start=0.01, ramp_time=0.01))
                    .with_solver(t_end=0.03))


@pytest.fixture(params=["linear", "nonlinear"])
def run(request, linear_run, nonlinear_run):
    return linear_run if request.param == "linear" else nonlinear_run


def assert_same_result(a, b):
    for name in ARRAYS:
        x, y = getattr(a, name), getattr(b, name)
        assert x.dtype == y.dtype, name
        assert x.shape == y.shape, name
        np.testing.assert_array_equal(x, y, err_msg=name)
    if a.coil_currents is None:
        assert b.coil_currents is None
    else:
        np.testing.assert_array_equal(a.coil_currents, b.coil_currents)
    assert a.scenario == b.scenario
    assert a.layout == b.layout
    assert a.episodes == b.episodes
    assert a.stats == b.stats
    assert a.status is b.status
    assert a.t_final == b.t_final


def test_netcdf_round_trip(run, tmp_path):
    path = tmp_path / "run.nc"
    save_netcdf(run, path)
    back = load_netcdf(path)
    assert_same_result(run, back)
    assert run.episodes, "the test run should touch the TDB"
    assert back.in_contact_at_end == run.in_contact_at_end


def test_netcdf_round_trip_without_episodes(tmp_path):
    result = simulate(presets.paper("fig3").replace(solver=Solver(t_end=0.01)))
    assert result.episodes == ()
    save_netcdf(result, tmp_path / "free.nc")
    assert_same_result(result, load_netcdf(tmp_path / "free.nc"))


def test_netcdf_round_trip_of_a_failed_run(tmp_path):
    s = presets.paper("fig4").with_solver(t_end=0.05)
    result = simulate(s.replace(solver=s.solver.replace(max_steps=200)))
    assert result.status is Status.MAX_STEPS
    assert np.isnan(result.rotor_position[-1])
    save_netcdf(result, tmp_path / "failed.nc")
    assert_same_result(result, load_netcdf(tmp_path / "failed.nc"))


def test_dataset_contents(nonlinear_run, linear_run):
    ds = to_dataset(nonlinear_run)
    assert ds["time"].attrs["units"] == "s"
    for name in ("rotor_x", "rotor_y", "rotor_vx", "rotor_vy", "tdb_x", "tdb_y", "tdb_vx",
                 "tdb_vy", "base_x", "base_y", "rotating_u", "rotating_v", "normal_force",
                 "friction_force", "penetration", "amb_force_x", "amb_force_y"):
        assert ds[name].dims == ("time",), name
    for name, var in ds.variables.items():
        assert var.attrs.get("units"), name
        assert var.attrs.get("long_name"), name
        assert not np.iscomplexobj(var.values), name
    assert ds["coil_current"].dims == ("time", "magnet")
    assert list(ds["magnet"].values) == list(MAGNETS)
    assert "rotating frame" in ds["rotating_u"].attrs["long_name"]
    w = nonlinear_run.rotating_position
    np.testing.assert_array_equal(ds["rotating_u"].values, w.real)
    np.testing.assert_array_equal(ds["rotating_v"].values, w.imag)
    assert ds.sizes["episode"] == len(nonlinear_run.episodes)
    assert json.loads(ds.attrs["scenario"]) == scenario_to_dict(nonlinear_run.scenario)
    assert ds.attrs["status"] == "SUCCESS"
    assert ds.attrs["status_message"] == Status.SUCCESS.value
    assert ds.attrs["solver_steps"] == nonlinear_run.stats.steps
    assert "measured from the key mark" in ds.attrs["conventions"]
    assert "coil_current" not in to_dataset(linear_run)
    assert "magnet" not in to_dataset(linear_run).dims


def test_open_episode_is_nan_in_file(linear_run):
    assert linear_run.in_contact_at_end
    ends = to_dataset(linear_run)["episode_end"].values
    assert np.isnan(ends[-1])
    assert np.isfinite(ends[:-1]).all()


def test_csv_header_and_rows(run, tmp_path):
    path = tmp_path / "run.csv"
    save_csv(run, path)
    with path.open(newline="") as fh:
        rows = list(csv.reader(fh))
    header = rows[0]
    assert header[:4] == ["time_s", "rotor_x_m", "rotor_y_m", "rotor_vx_m_per_s"]
    for col in ("rotating_u_m", "normal_force_N", "penetration_m", "amb_force_y_N"):
        assert col in header
    currents = [h for h in header if h.startswith("coil_current")]
    if run.coil_currents is None:
        assert currents == []
    else:
        assert currents == ["coil_current_xp_A", "coil_current_xm_A", "coil_current_yp_A",
                            "coil_current_ym_A"]
    assert len(rows) == 1 + run.t.size
    assert all(len(r) == len(header) for r in rows)
    data = np.loadtxt(path, delimiter=",", skiprows=1)
    np.testing.assert_array_equal(data[:, 0], run.t)
    np.testing.assert_array_equal(data[:, header.index("rotor_y_m")], run.rotor_position.imag)


def test_missing_file(tmp_path):
    with pytest.raises(ResultsFileError, match="no results file"):
        load_netcdf(tmp_path / "nope.nc")
    assert issubclass(ResultsFileError, AmbContactError)


def test_foreign_netcdf(tmp_path):
    path = tmp_path / "other.nc"
    xr.Dataset({"a": ("x", np.arange(3.0))}, attrs={"title": "not ours"}).to_netcdf(
        path, engine="netcdf4")
    with pytest.raises(ResultsFileError, match="not an ambcontact results file"):
        load_netcdf(path)


def test_not_netcdf_at_all(tmp_path):
    path = tmp_path / "text.nc"
    path.write_text("time,x\n0,1\n")
    with pytest.raises(ResultsFileError, match="not a readable NetCDF file"):
        load_netcdf(path)


def test_damaged_results_file(linear_run, tmp_path):
    path = tmp_path / "damaged.nc"
    to_dataset(linear_run).drop_vars("rotor_y").to_netcdf(path, engine="netcdf4")
    with pytest.raises(ResultsFileError, match="incomplete or damaged"):
        load_netcdf(path)


# --- scenario dicts ---------------------------------------------------------------------

@pytest.mark.parametrize("case", ["fig1", "fig3", "fig4", "fig6b", "fig8"])
def test_scenario_dict_round_trip(case):
    s = presets.paper(case)
    d = scenario_to_dict(s)
    assert scenario_from_dict(d) == s
    assert scenario_from_dict(json.loads(json.dumps(d))) == s


def test_scenario_dict_is_plain():
    d = scenario_to_dict(presets.paper("fig4").replace(
        system=System(amb=LinearAMB(natural_frequency=700.0))))
    assert d["amb"] == {"model": "linear", "natural_frequency": 700.0, "damping_ratio": 0.086}
    assert d["initial"]["rotor_position"] == [0.0, 0.0]

    def walk(v):
        if isinstance(v, dict):
            for x in v.values():
                walk(x)
        elif isinstance(v, list):
            for x in v:
                walk(x)
        else:
            assert type(v) in (float, int, bool, str), v
    walk(d)


def test_unknown_key_suggests_closest():
    d = scenario_to_dict(presets.paper("fig4"))
    d["tdb"]["mount_stiffnes"] = d["tdb"].pop("mount_stiffness")
    with pytest.raises(ParameterError, match=re.escape("tdb.mount_stiffnes")) as info:
        scenario_from_dict(d)
    assert "did you mean 'mount_stiffness'" in str(info.value)
    assert info.value.field == "tdb.mount_stiffnes"


def test_unknown_section_suggests_closest():
    with pytest.raises(ParameterError, match="did you mean 'tdb_whirl'"):
        scenario_from_dict({"tdb_whril": {}})


def test_key_of_the_other_amb_model():
    with pytest.raises(ParameterError, match=re.escape("amb.bias_current")) as info:
        scenario_from_dict({"amb": {"model": "linear", "bias_current": 2.0}})
    assert "nonlinear" in str(info.value)


@pytest.mark.parametrize("d, field", [
    ({"rotor": {"mass": "heavy"}}, "rotor.mass"),
    ({"rotor": 4.25}, "rotor"),
    ({"amb": {"natural_frequency": 638.0}}, "amb.model"),
    ({"amb": {"model": "magnetic"}}, "amb.model"),
    ({"initial": {"rotor_velocity": [0.3]}}, "initial.rotor_velocity"),
    ({"tdb": {"rigid": "yes"}}, "tdb.rigid"),
    ({"solver": {"samples_per_revolution": 64.5}}, "solver.samples_per_revolution"),
    (["rotor"], "scenario"),
])
def test_wrong_types_raise_parameter_error(d, field):
    with pytest.raises(ParameterError) as info:
        scenario_from_dict(d)
    assert info.value.field == field


def test_partial_dict_takes_defaults():
    s = scenario_from_dict({"amb": {"model": "linear"}, "solver": {"t_end": 0.1}})
    assert s == Scenario(system=System(amb=LinearAMB()), solver=Solver(t_end=0.1))


def test_a_file_of_the_disk_engine_reads_with_the_disks_layout(tmp_path):
    """A results file written by the disk engine (before the scenarios ran on the one
    engine) keeps its final state in the disk's layout; the one engine's, in its
    machine's; one whose state names are neither is refused."""
    case = presets.paper("fig4").with_solver(t_end=0.01)
    one = simulate(case)
    # a result as the disk engine laid it out: its final state in the disk's order
    order = [one.layout.names.index(name) for name in disk_layout(case).names]
    disk = dataclasses.replace(one, final_state=one.final_state[order], layout=disk_layout(case))
    assert disk.layout != one.layout
    for result in (disk, one):
        save_netcdf(result, tmp_path / "r.nc")
        assert_same_result(result, load_netcdf(tmp_path / "r.nc"))
    ds = to_dataset(one).assign_coords(state=[f"s{k}" for k in range(one.layout.size)])
    ds.to_netcdf(tmp_path / "odd.nc")
    with pytest.raises(ResultsFileError, match="neither the scenario's machine's nor its disk"):
        load_netcdf(tmp_path / "odd.nc")
