"""Coast-down studies through the sweep layer (ambcontact.sweep.coastdowns).

Reference: the trend of docs/design.md#coast-downs, a higher convection to the
ambient lowering a TDB's peak temperature under the same heat; and the study file's
``[base] command = "coastdown"`` giving the same cases as the API's MachineCase.
"""

import math

import pytest

from ambcontact.errors import ParameterError
from ambcontact.files.machine_file import machine_to_toml
from ambcontact.machine import AMBFailure, CoastDown, Gravity, MachineRun, Spin
from ambcontact.presets import machine
from ambcontact.sweep import Grid, InProcess, Study, run_study
from ambcontact.sweep.config import study_from_toml
from ambcontact.sweep.machines import MachineCase

RUN = MachineRun(failure=AMBFailure(stations="all", time=0.02),
                 gravity=Gravity(acceleration=(0.0, -9.81)), spin=Spin(free=True),
                 coastdown=CoastDown(t_end=6.0))


def test_a_coast_down_study_keeps_each_tdbs_heat_and_life():
    base = MachineCase(machine("rigid-body-ball"), RUN, command="coastdown")
    study = Study("cooling", base, Grid({"thermal.convection_coefficient": [2.0, 200.0]}))
    ds = run_study(study, executor=InProcess()).dataset
    assert list(ds["status"].values) == ["success", "success"]
    assert list(ds["stopped"].values) == ["end_time", "end_time"]
    rise = ds["nde-tdb.peak_rise_K"].values
    assert rise[1] < rise[0]                        # more convection, a cooler TDB
    assert all(ds["nde-tdb.heat_in_J"].values > 0.0)
    assert all(ds["de-tdb.damage"].values > 0.0)
    assert all(ds["nde-tdb.min_internal_clearance_um"].values < 0.0)
    assert all(math.isnan(v) for v in ds["seizure_s"].values)


def test_a_study_file_names_the_coast_down(tmp_path):
    (tmp_path / "ball.toml").write_text(machine_to_toml(machine("rigid-body-ball"), RUN))
    study = study_from_toml('[base]\nfile = "ball.toml"\ncommand = "coastdown"\n'
                            '[[cases]]\n"tdb[0].seat_conductance" = 1e3\n', tmp_path)
    assert study.base.command == "coastdown" and "nde-tdb.peak_rise_K" in study.outcomes


def test_a_command_needs_a_machine_file(tmp_path):
    with pytest.raises(ParameterError, match=r"base\.command"):
        study_from_toml('[base]\ncase = "fig4"\ncommand = "coastdown"\n'
                        '[grid]\n"kick.speed" = [0.1]\n', tmp_path)
