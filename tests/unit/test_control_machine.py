"""The recovery supervisor around a whole machine, watching one TDB plane.

References: the machine's steady rub and contact-free response in the
receptance form (:mod:`ambcontact.theory.machine_rub`), the true contact
state of the simulation (the supervisor never reads it), and the disk
supervisor's timeline and summary (the same schema).

The machine: the shipped rigid body with its amplifiers unlimited (the
receptances are those of the linear loop), damped contacts and one large
unbalance near the NDE AMB; kicked at 0.05 m/s along +y from the centre it
rubs persistently at nde-tdb (about 3965 N, the hardware form's larger
branch) while de-tdb runs free. From rest it touches nde-tdb three times
and settles contact-free.
"""

from __future__ import annotations

import cmath
import json
import math

import numpy as np
import pytest

from ambcontact import presets
from ambcontact.cli import main
from ambcontact.control import (
    ContactDetector,
    Sensors,
    amb_phase_choosing,
    open_loop_baseline,
    simulate_supervised,
    tdb_phase_choosing,
)
from ambcontact.control.machine_estimator import (
    PlaneModel,
    best_phase_deg,
    contact_force,
    contact_free_position,
)
from ambcontact.control.machine_loop import default_station, simulate_supervised_machine
from ambcontact.engine.model import Solver
from ambcontact.errors import ParameterError
from ambcontact.files.machine_file import machine_to_toml
from ambcontact.machine import (
    MachineInitial,
    MachineRun,
    StationForce,
    Unbalance,
    simulate_machine,
)
from ambcontact.theory.machine_rub import (
    machine_amb_recovery_min_force,
    machine_rub_branches,
    synchronous_receptance,
    unbalance_response,
)

WATCH, Z_T = "nde-tdb", 0.04
KICK = MachineInitial(rotor_velocity=(0.0, 0.05))
LIMIT = 1500.0  # N: the quasi-static least force at the best phase is 623 N, above the disk's 600


@pytest.fixture(scope="module")
def machine():
    m = presets.machine("rigid-body")
    return m.replace(ambs=tuple(a.replace(current_limit=1e3) for a in m.ambs),
                     tdbs=tuple(t.replace(contact_damping=2e4) for t in m.tdbs),
                     unbalances=(Unbalance(position=0.05, magnitude=1.2e-3),))


def _run(t_end: float) -> MachineRun:
    return MachineRun(solver=Solver(t_end=t_end), initial=KICK)


def test_the_kicked_machine_rubs_persistently_at_nde_tdb_only(machine):
    r = simulate_machine(machine, _run(0.4))
    nde, de = r.tdb("nde-tdb"), r.tdb("de-tdb")
    assert nde.in_contact_at_end and not de.in_contact_at_end
    steady = float(np.mean(nde.normal_force[r.last_revolutions(10)]))
    branch = machine_rub_branches(machine, WATCH, form="hardware")[0]
    assert steady == pytest.approx(branch.contact_force, rel=1e-3)  # 3965 N
    assert not simulate_machine(machine, MachineRun(solver=Solver(t_end=0.2))).in_contact_at_end


def test_the_estimator_inverts_the_theory_steady_rub_exactly(machine):
    model = PlaneModel.from_machine(machine, WATCH, "nde")
    branch = machine_rub_branches(machine, WATCH, form="hardware")[0]
    w_e = unbalance_response(machine, Z_T)
    assert abs(contact_free_position(model, branch.rotor_position) - w_e) < 1e-9 * abs(w_e)
    assert contact_force(model, branch.rotor_position) == pytest.approx(branch.contact_force,
                                                                        rel=1e-9)
    assert contact_force(model, 0.5 * model.clearance + 0j) == 0.0


def test_the_best_amb_phase_needs_the_least_force(machine):
    """arg(-w_E / H(z_T, z_A)) against the theory's least recovering force at each phase."""
    model = PlaneModel.from_machine(machine, WATCH, "nde")
    best = best_phase_deg(model, unbalance_response(machine, Z_T))
    need = {d: machine_amb_recovery_min_force(machine, WATCH, "nde", best + d)
            for d in (-10.0, 0.0, 10.0)}
    assert need[0.0] < need[-10.0] and need[0.0] < need[10.0]
    assert need[0.0] == pytest.approx(623.4, abs=0.5)


@pytest.mark.parametrize(("persist_revs", "tolerance"), [(8, 0.04), (30, 0.006)])
def test_contact_free_position_estimated_from_the_rub(machine, persist_revs, tolerance):
    """Measured: 2.3-2.8 % after 8 revolutions (the rub still settles), 0.1-0.4 % after 30."""
    detector = ContactDetector(machine.tdbs[0].clearance, persist_revs=persist_revs)
    run = simulate_supervised_machine(machine, amb_phase_choosing(LIMIT), Sensors(seed=1),
                                      detector, watch=WATCH, run=_run(0.25))
    w_e = unbalance_response(machine, Z_T)
    estimate = run.contact_free_estimate
    assert abs(estimate - w_e) < tolerance * abs(w_e)
    assert any(text.startswith("contact-free position estimate") for _, text in run.events)
    chosen = float(run.timeline["phase_deg"].values[-1])
    h_ta = synchronous_receptance(machine)(Z_T, 0.1)
    assert chosen == pytest.approx(math.degrees(cmath.phase(-estimate / h_ta)), abs=1e-9)


def test_amb_phase_choosing_at_nde_recovers_and_hands_back(machine):
    t_end = 0.7
    run = simulate_supervised_machine(machine, amb_phase_choosing(LIMIT), watch=WATCH,
                                      station="nde", run=_run(t_end))
    s = run.summary
    assert s["rubbed"] and s["recovered"], run.events
    assert s["recontacts_after_handback"] == 0 and s["withdrawals"] == 0
    assert (s["watch"], s["station"], s["other_tdbs_in_contact_at_end"]) == (WATCH, "nde", [])
    assert s["handback_s"] < t_end - 0.2
    assert 0.0 < s["time_to_recover_s"] < 0.35
    assert not run.result.in_contact_at_end
    revolution = 2 * math.pi / machine.speed
    assert 7 * revolution < s["detection_delay_s"] < 10 * revolution
    after = run.timeline["amplitude"].where(run.timeline.t > s["handback_s"] + 1e-9, drop=True)
    assert float(after.max()) == 0.0
    # contact was lost at an amplitude above the theory's quasi-static least force
    loss = next(text for _, text in run.events if text.startswith("contact loss seen"))
    assert 623.4 < float(loss.split()[-1]) < LIMIT


def test_the_baseline_at_a_wrong_fixed_phase_does_not_recover(machine):
    # 0 deg pushes with the unbalance: the contact force rises and the action is withdrawn
    run = simulate_supervised_machine(machine, open_loop_baseline(0.0, LIMIT), watch=WATCH,
                                      run=_run(0.9))
    s = run.summary
    assert s["rubbed"] and not s["recovered"] and s["gave_up"] and s["withdrawals"] == 2
    assert float(run.timeline["amplitude"].values[-1]) == 0.0
    assert run.result.tdb(WATCH).in_contact_at_end
    assert run.contact_free_estimate is None  # a fixed phase needs no estimate


def test_tdb_phase_choosing_whirls_the_watched_tdb(machine):
    run = simulate_supervised_machine(machine, tdb_phase_choosing(), watch=WATCH,
                                      run=_run(0.45))
    s = run.summary
    assert s["station"] == WATCH and s["recovered"] and s["recontacts_after_handback"] == 0
    base = run.result.tdb(WATCH).base_position
    assert np.max(np.abs(base)) > 1e-5 and abs(base[-1]) == 0.0
    assert np.all(run.result.tdb("de-tdb").base_position == 0.0)


def test_timeline_and_summary_have_the_disk_schema(machine):
    disk = simulate_supervised(presets.paper("fig4").with_solver(t_end=0.02),
                               amb_phase_choosing())
    seen = []
    run = simulate_supervised_machine(machine, amb_phase_choosing(), watch="de-tdb",
                                      run=MachineRun(solver=Solver(t_end=0.02)),
                                      progress=seen.append)
    for name, var in disk.timeline.data_vars.items():
        assert run.timeline[name].dtype == var.dtype and run.timeline[name].attrs == var.attrs
    assert disk.timeline.attrs.items() <= run.timeline.attrs.items()
    assert (run.timeline.attrs["tdb"], run.timeline.attrs["station"]) == ("de-tdb", "de")
    assert set(disk.summary) <= set(run.summary)
    assert run.timeline.sizes["t"] == 100  # 5 kHz for 0.02 s
    assert seen == sorted(seen) and seen[-1] == 1.0
    assert not run.summary["rubbed"] and run.events == ()


def test_default_station_is_the_amb_that_moves_the_watched_plane_most(machine):
    assert default_station(machine, "nde-tdb", "amb") == "nde"
    assert default_station(machine, "de-tdb", "amb") == "de"
    assert default_station(machine, "de-tdb", "tdb") == "de-tdb"


def test_bad_inputs(machine):
    short = MachineRun(solver=Solver(t_end=0.01))
    with pytest.raises(ParameterError, match=r"--watch.*nde-tdb, de-tdb"):
        simulate_supervised_machine(machine, amb_phase_choosing(), watch="nope", run=short)
    with pytest.raises(ParameterError, match="acts with the AMB"):
        simulate_supervised_machine(machine, amb_phase_choosing(), station="nde-tdb", run=short)
    with pytest.raises(ParameterError, match="acts with the TDB"):
        simulate_supervised_machine(machine, tdb_phase_choosing(), station="nde", run=short)
    with pytest.raises(ParameterError, match="watched TDB"):
        simulate_supervised_machine(machine, tdb_phase_choosing(), watch="nde-tdb",
                                    station="de-tdb", run=short)
    own = short.replace(amb_force=StationForce(station="nde", amplitude=10.0))
    with pytest.raises(ParameterError, match="supervisor commands them"):
        simulate_supervised_machine(machine, amb_phase_choosing(), run=own)
    with pytest.raises(ParameterError, match="at least one TDB"):
        simulate_supervised_machine(machine.replace(tdbs=()), amb_phase_choosing(), run=short)
    with pytest.raises(TypeError):
        simulate_supervised_machine("rigid-body", amb_phase_choosing())


@pytest.fixture(scope="module")
def machine_file(machine, tmp_path_factory):
    path = tmp_path_factory.mktemp("supervise") / "rub.toml"
    path.write_text(machine_to_toml(machine, MachineRun(initial=KICK)))
    return path


def test_cli_supervises_a_machine_file_end_to_end(machine_file, tmp_path, capsys):
    out = tmp_path / "run"
    assert main(["supervise", "run", str(machine_file), "--watch", WATCH, "--station", "nde",
                 "--limit", str(LIMIT), "--t-end", "0.6", "--out", str(out), "--json",
                 "--quiet"]) == 0
    info = json.loads(capsys.readouterr().out)
    assert info["recovered"] and info["recontacts_after_handback"] == 0
    assert (info["watch"], info["station"], info["policy"]) == (WATCH, "nde", "amb-estimated")
    assert any("handed back" in text for _, text in info["events"])
    for name in ("tdb_planes.png", "timeline.png", "results.nc", "timeline.nc"):
        assert (out / name).stat().st_size > 1000
    assert json.loads((out / "summary.json").read_text())["files"][0] == "tdb_planes.png"


@pytest.mark.parametrize(("extra", "says"), [
    (["--watch", "nope"], "--watch = 'nope'"),
    (["--station", "nope"], "--station = 'nope'"),
    (["--station", "nde-tdb"], "--station = 'nde-tdb'"),
    (["--case", "fig1"], "--case"),
    (["--amb", "linear"], "--amb"),
    (["--unbalance", "400"], "--unbalance"),
    (["--limit", "0"], "--limit"),
])
def test_cli_refuses_bad_machine_options_with_one_line(machine_file, capsys, extra, says):
    assert main(["supervise", "run", str(machine_file), "--t-end", "0.01", *extra]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("ambcontact: error:") and says in err[0]


def test_cli_refuses_machine_options_for_the_disk_and_runs_a_scenario_as_its_machine(
        tmp_path, capsys):
    """A scenario file is read as its one-disk machine (``paper-disk``), as the other machine
    commands read it; its watched plane is the disk's TDB. Reference: the disk supervisor's
    own run of the same case, ``supervise run --case fig4`` (the same detection)."""
    assert main(["supervise", "run", "--watch", "tdb"]) == 2
    assert "machine file only" in capsys.readouterr().err
    scenario = tmp_path / "disk.toml"
    assert main(["preset", "paper"]) == 0
    scenario.write_text(capsys.readouterr().out)
    assert main(["supervise", "run", str(scenario), "--t-end", "0.2", "--json", "--quiet"]) == 0
    mine = json.loads(capsys.readouterr().out)
    assert (mine["watch"], mine["station"]) == ("tdb", "amb")
    assert main(["supervise", "run", "--t-end", "0.2", "--json", "--quiet"]) == 0
    disk = json.loads(capsys.readouterr().out)
    assert mine["persistent_contact_detected_s"] == pytest.approx(
        disk["persistent_contact_detected_s"], rel=1e-9)
    assert main(["supervise", "run", str(scenario), "--case", "fig1"]) == 2
    assert "--case" in capsys.readouterr().err


def test_cli_detector_watches_a_machine_files_plane(machine_file, tmp_path, capsys):
    """The kicked machine's rub at nde-tdb is declared persistent after a few revolutions;
    its contact-free runs at 0.42 c raise no alarm (the detector's table, one row a run)."""
    assert main(["supervise", "detector", str(machine_file), "--watch", WATCH,
                 "--revolutions", "20", "--json"]) == 0
    info = json.loads(capsys.readouterr().out)
    delay = info["detection"]["rigid-body"]
    assert info["watch"] == WATCH and 1.0 < delay["detection_delay_revs"] < 20.0
    assert len(info["false_alarms"]) == 12
    assert all(row["false_onsets"] == 0 for row in info["false_alarms"][:3])
    assert main(["supervise", "detector", str(machine_file), "--revolutions", "10"]) == 0
    text = capsys.readouterr().out
    assert text.startswith(f"watching {WATCH}\n") and "persistent contact declared" in text
    assert main(["supervise", "detector", "--watch", WATCH]) == 2
    assert "machine file only" in capsys.readouterr().err


def test_a_machine_campaigns_case_is_its_draw_run_in_closed_loop(machine):
    """The draw's unbalance scale and turn, speed ratio and kick land on the machine and its
    run; the case's outcomes are those of the same closed loop run directly (reference:
    ``simulate_supervised_machine`` with the seeded sensors)."""
    from ambcontact.control.campaign import (
        machine_campaign_case,
        machine_campaign_study,
        supervised_machine_case,
    )
    from ambcontact.sweep.machines import MachineCase

    base = MachineCase(machine, _run(0.6))
    values = {"unbalance.scale": 1.5, "unbalance.turn_deg": 30.0, "speed.ratio": 1.05,
              "kick.direction_deg": 90.0, "kick_speed_m_s": 0.05, "draw": 3, "noise_m": 1e-6,
              "watch": WATCH, "station": "", "limit_N": LIMIT, "policy": "amb"}
    case = machine_campaign_case(base, values)
    (u,), (u0,) = case.machine.unbalances, machine.unbalances
    assert (u.magnitude, u.phase_deg) == pytest.approx((1.5 * u0.magnitude, u0.phase_deg + 30))
    assert case.machine.speed == pytest.approx(1.05 * machine.speed)
    assert case.run.initial.rotor_velocity == pytest.approx((0.0, 0.05), abs=1e-15)
    mine = supervised_machine_case(case, values)
    direct = simulate_supervised_machine(case.machine, amb_phase_choosing(LIMIT),
                                         Sensors(noise_m=1e-6, seed=3), watch=WATCH,
                                         run=case.run).summary
    assert direct["rubbed"]                                   # a case with something to do
    for key in ("rubbed", "recovered", "detection_delay_s", "time_to_recover_s",
                "withdrawals", "peak_contact_force_during_recovery_N"):
        expected = math.nan if direct[key] is None else direct[key]
        assert mine[key] == expected or (math.isnan(mine[key]) and math.isnan(expected)), key
    assert mine["status"] == "success"
    study = machine_campaign_study(base, draws=2, policies=("amb", "tdb"), limit=LIMIT)
    assert study.n_cases == 4 and {study.space.case(i)["policy"] for i in range(4)} == {
        "amb", "tdb"}
    with pytest.raises(ParameterError, match="--kick-speed"):
        machine_campaign_study(base, kick_speed=-1.0)
    with pytest.raises(ParameterError, match="--station"):
        machine_campaign_study(base, station="nde-tdb")


def test_cli_evaluates_the_policies_on_a_machine_file(machine_file, tmp_path, capsys):
    out = tmp_path / "ev"
    argv = ["supervise", "evaluate", str(machine_file), "--draws", "2", "--policies", "amb,tdb",
            "--t-end", "0.3", "--kick-speed", "0.05", "--limit", str(LIMIT), "--out", str(out),
            "--workers", "1", "--quiet"]
    assert main([*argv, "--json"]) == 0
    info = json.loads(capsys.readouterr().out)
    assert (info["machine"], info["watch"], info["run"]["cases"]) == ("rigid-body", WATCH, 4)
    assert set(info["policies"]) == {"amb", "tdb"}
    assert all(p["failed_runs"] == 0 for p in info["policies"].values())
    assert (out / "campaign.png").stat().st_size > 10_000
    assert main([*argv, "--resume"]) == 0
    assert "recovered" in capsys.readouterr().out
    assert main(["supervise", "evaluate", "--watch", WATCH, "--out", str(tmp_path / "x")]) == 2
    assert "machine file only" in capsys.readouterr().err
    assert main([*argv[:3], "--limit", "-5", "--out", str(tmp_path / "y")]) == 2
    assert "--limit" in capsys.readouterr().err
