"""Parameter studies: spaces, parameters, outcomes, batching, the store and resume.

References: each case of a study equals the same scenario simulated on its
own (the study layer adds no physics); a resumed study equals an
uninterrupted one exactly.
"""

import json

import numpy as np
import pytest
import xarray as xr

from ambcontact import presets, simulate
from ambcontact.errors import ParameterError
from ambcontact.sweep import (
    CaseList,
    Grid,
    InProcess,
    LocalProcesses,
    RandomSample,
    StoreError,
    Study,
    case_outcomes,
    run_study,
    with_parameters,
)
from ambcontact.sweep.config import study_from_toml
from ambcontact.sweep.study import batch_cases, default_batch_size

BASE = presets.paper("fig5").with_solver(t_end=0.25)
GRID = Grid({"amb_force.amplitude": [0.0, 250.0, 500.0], "amb_force.phase_deg": [0.0, 180.0]})


def small_study(**kw):
    return Study("small", BASE, GRID, **kw)


@pytest.fixture(scope="module")
def reference():
    return run_study(small_study(), executor=InProcess()).dataset


def test_each_case_equals_its_own_simulation(reference):
    case = {"amb_force.amplitude": 500.0, "amb_force.phase_deg": 180.0}
    alone = case_outcomes(simulate(with_parameters(BASE, case)))
    row = reference.sel({"amb_force.amplitude": 500.0, "amb_force.phase_deg": 180.0})
    for name, value in alone.items():
        got = row[name].item()
        if isinstance(value, float) and np.isnan(value):
            assert np.isnan(got), name
        else:
            assert got == value, name


def test_dataset_layout_and_meaning(reference):
    assert reference["status"].dims == ("amb_force.amplitude", "amb_force.phase_deg")
    assert reference["amb_force.phase_deg"].values.tolist() == [0.0, 180.0]
    assert reference["final_radius_mm"].attrs["units"] == "mm"
    assert "rotating" in reference.attrs["convention_rotating_frame"] or \
        "w = z" in reference.attrs["convention_rotating_frame"]
    # no action: in persistent rub, not "recovered"; 500 N at 180 deg recovers (Fig 5 region)
    no_action = reference.sel({"amb_force.amplitude": 0.0})
    assert no_action["persistent_contact"].all() and not no_action["recovered"].any()
    assert bool(reference["recovered"].sel({"amb_force.amplitude": 500.0,
                                            "amb_force.phase_deg": 180.0}))
    assert np.isnan(no_action["peak_contact_force_after_action_N"]).all()


def test_local_processes_give_the_same_dataset(reference):
    run = run_study(small_study(), executor=LocalProcesses(2), batch_size=2)
    xr.testing.assert_identical(run.dataset, reference)
    assert run.computed_cases == 6 and run.workers == 2


def test_resume_computes_only_missing_batches(reference, tmp_path):
    store = tmp_path / "store"
    first = run_study(small_study(), store=store, executor=InProcess(), batch_size=2)
    xr.testing.assert_identical(first.dataset, reference)
    files = sorted((store / "batches").glob("b*.nc"))
    assert len(files) == 3
    files[1].unlink()
    kept = {p.name: p.stat().st_mtime_ns for p in files if p.exists()}
    again = run_study(small_study(), store=store, resume=True, executor=InProcess())
    assert (again.computed_cases, again.reused_cases) == (2, 4)
    xr.testing.assert_identical(again.dataset, reference)
    assert {p.name: p.stat().st_mtime_ns for p in files if p.name in kept} == kept


def test_store_refuses_a_rerun_without_resume_and_another_study(tmp_path):
    store = tmp_path / "store"
    run_study(small_study(), store=store, executor=InProcess())
    with pytest.raises(StoreError, match="--resume"):
        run_study(small_study(), store=store, executor=InProcess())
    other = Study("small", BASE.with_solver(t_end=0.3), GRID)
    with pytest.raises(StoreError, match="different study"):
        run_study(other, store=store, resume=True, executor=InProcess())
    (tmp_path / "junk").mkdir()
    (tmp_path / "junk" / "x.txt").write_text("x")
    with pytest.raises(StoreError, match="not a study store"):
        run_study(small_study(), store=tmp_path / "junk", executor=InProcess())


def _explode(base, values):
    if values["rotor.unbalance_force"] > 400.0:
        raise RuntimeError("boom")
    return with_parameters(base, values)


def test_failed_cases_are_recorded_not_dropped():
    base = presets.paper("fig1").with_solver(t_end=0.02)
    cases = CaseList([{"rotor.mass": -1.0, "solver.max_steps": 1_000_000},
                      {"rotor.mass": 4.25, "solver.max_steps": 100},
                      {"rotor.mass": 4.25, "solver.max_steps": 1_000_000}])
    ds = run_study(Study("fail", base, cases), executor=InProcess()).dataset
    assert ds["status"].values.tolist() == ["invalid", "max_steps", "success"]
    assert "rotor.mass" in ds["message"].values[0]
    assert np.isnan(ds["final_radius_mm"].values[0]) and ds["steps"].values[0] == -1
    crashing = Study("crash", base, Grid({"rotor.unbalance_force": [300.0, 500.0]}),
                     builder=_explode)
    ds = run_study(crashing, executor=LocalProcesses(2), batch_size=1).dataset
    assert ds["status"].values.tolist() == ["success", "error"]
    assert "RuntimeError: boom" in ds["message"].values[1]


def test_spaces():
    assert batch_cases(7, 3) == [(0, 3, 6), (1, 4), (2, 5)]
    assert sorted(c for b in batch_cases(100, 7) for c in b) == list(range(100))
    assert default_batch_size(4096, 2) == 64 and default_batch_size(10, 2) == 1
    sample = RandomSample({"rotor.unbalance_force": [300.0, 500.0],
                           "amb_force.phase_deg": [0.0, 90.0, 180.0]}, n=50, seed=3)
    values = [sample.case(i) for i in range(50)]
    assert all(300.0 <= v["rotor.unbalance_force"] <= 500.0 for v in values)
    assert {v["amb_force.phase_deg"] for v in values} <= {0.0, 90.0, 180.0}
    again = RandomSample(sample.ranges, n=50, seed=3)
    assert [again.case(i) for i in range(50)] == values
    assert RandomSample(sample.ranges, n=50, seed=4).case(0) != values[0]
    assert GRID.case(5) == {"amb_force.amplitude": 500.0, "amb_force.phase_deg": 180.0}


@pytest.mark.parametrize(("make", "match"), [
    (lambda: Grid({}), "grid"),
    (lambda: Grid({"rotor.speed": []}), "non-empty"),
    (lambda: Grid({"rotor.speed": [1.0, 1.0]}), "repeated"),
    (lambda: Grid({"rotor.speed": [1.0, float("nan")]}), "finite"),
    (lambda: Study("x", BASE, Grid({"rotor.sped": [1.0]})), "did you mean 'rotor.speed'"),
    (lambda: Study("x", BASE, Grid({"rotorspeed": [1.0]})), "section"),
    (lambda: RandomSample({"rotor.speed": [2.0, 1.0]}, n=3), "low < high"),
    (lambda: RandomSample({"rotor.speed": [1.0, 2.0]}, n=0), "sample.n"),
    (lambda: CaseList([{"rotor.speed": 1.0}, {"rotor.mass": 1.0}]), "same parameters"),
    (lambda: run_study(small_study(), executor=InProcess(), batch_size=0), "batch_size"),
    (lambda: LocalProcesses(0), "workers"),
])
def test_bad_studies_raise_clear_errors(make, match):
    with pytest.raises(ParameterError, match=match):
        make()


def test_derived_parameters():
    kicked = with_parameters(presets.paper("fig4"), {"kick.speed": 0.5,
                                                     "kick.direction_deg": 180.0})
    assert kicked.initial.rotor_velocity == pytest.approx((-0.5, 0.0), abs=1e-15)
    moved = with_parameters(presets.paper("fig4"), {"start.radius": 1e-4,
                                                    "start.angle_deg": 90.0})
    assert moved.initial.rotor_position == pytest.approx((0.0, 1e-4), abs=1e-18)
    with pytest.raises(ParameterError, match=r"kick\.speed"):
        with_parameters(presets.paper("fig4"), {"kick.speed": "fast"})


def test_study_file(tmp_path):
    text = """
name = "file-study"
[base]
case = "fig1"
[base.solver]
t_end = 0.1
[grid]
"rotor.unbalance_force" = {start = 300.0, stop = 500.0, num = 3}
"kick.direction_deg" = [0.0, 90.0]
"""
    study = study_from_toml(text)
    assert study.name == "file-study" and study.n_cases == 6
    assert study.base.solver.t_end == 0.1
    assert study.identity()["space"]["axes"]["kick.direction_deg"] == [0.0, 90.0]
    json.dumps(study.identity())
    for bad, match in [("[grid]\nx = 1", "grid"), ("[base]\ncase = 'fig9'\n[grid]\n"
                       "'rotor.speed' = [1.0]", "base.case"), ("color = 1", "color"),
                       ("[grid]\n'rotor.speed' = {start = 1, stop = 2}", "start, stop, num"),
                       ("[sample]\nn = 3\n[sample.ranges]\n'rotor.speed' = [2.0, 1.0]",
                        "low < high"), ("[grid", "TOML")]:
        with pytest.raises(ParameterError, match=match):
            study_from_toml(bad)


def peak_ring_excursion(result):
    """An extra outcome of a disk study: the TDB ring's largest excursion (m)."""
    return {"ring_excursion_m": float(np.max(np.abs(result.tdb_position)))}


def test_a_disk_study_keeps_its_extra_outcomes_per_case():
    cases = CaseList([{"amb_force.amplitude": 0.0}, {"amb_force.amplitude": 500.0}])
    ds = run_study(Study("extras", BASE, cases, extra_outcomes=peak_ring_excursion),
                   executor=InProcess()).dataset
    for k, amplitude in enumerate([0.0, 500.0]):
        case = with_parameters(BASE, {"amb_force.amplitude": amplitude})
        expected = peak_ring_excursion(simulate(case))["ring_excursion_m"]
        assert float(ds["ring_excursion_m"].values[k]) == expected
