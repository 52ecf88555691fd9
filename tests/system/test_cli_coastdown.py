"""``ambcontact coastdown``: a coast-down from the command line (docs/design.md#coast-downs)."""

from __future__ import annotations

import json

import pytest
import xarray as xr

from ambcontact.cli.coastdown import OUT_FILES
from ambcontact.cli.commands import main
from ambcontact.files.machine_file import default_run, machine_to_toml
from ambcontact.presets import machine
from ambcontact.report.coastdown_figures import coastdown_overview


def test_coastdown_writes_its_files_and_a_summary_per_tdb(tmp_path, capsys):
    out = tmp_path / "cd"
    assert main(["coastdown", "--t-end", "4", "--out", str(out), "--json", "-q"]) == 0
    info = json.loads(capsys.readouterr().out)
    assert sorted(p.name for p in out.iterdir()) == sorted(OUT_FILES)
    assert info["status"] == "end_time" and info["t_final_s"] == pytest.approx(4.0)
    assert info["averaged_time_s"] > 0.0 and info["full_time_s"] > 0.0
    assert info["start_speed_rad_s"] == 1000.0 > info["final_speed_rad_s"]
    for tdb in info["tdbs"]:
        assert tdb["peak_rise_K"] > 0.0 and tdb["heat_in_J"] > 0.0
        # the heat ledger of each network closes
        assert tdb["heat_in_J"] == pytest.approx(tdb["heat_stored_J"] + tdb["heat_lost_J"],
                                                 rel=1e-10)
        assert tdb["min_internal_clearance_um"] < 0.0        # no clearance: a preload
        assert tdb["impacts"] > 1 and tdb["damage"] > 0.0
    page = (out / "report.html").read_text()
    assert "Per TDB" in page and "Heat ledger" in page and page.count("<img") == 1
    with xr.open_dataset(out / "coastdown.nc") as ds:
        assert ds["temperature"].dims == ("record", "tdb", "node")
        assert set(ds["mode"].values) == {"full", "averaged"}
        assert ds["temperature"].attrs["units"] == "K"


def test_coastdown_prints_where_it_stopped(capsys):
    assert main(["coastdown", "--t-end", "0.3", "--full", "-q"]) == 0
    text = capsys.readouterr().out
    assert "reached the end time" in text and "0.0 s averaged" in text
    assert "nde-tdb: peak rise" in text and "internal clearance lost at" in text


@pytest.mark.parametrize(("argv", "says"), [
    (["--until-speed", "2000"], "coastdown.until_speed = 2000.0: must be below the running"),
    (["--t-end", "0.01"], "before the end of the coast-down"),
    (["--fail-mode", "controller-frozen"], "invalid choice"),
])
def test_coastdown_refuses_what_it_cannot_run(argv, says, capsys):
    try:
        code = main(["coastdown", *argv, "-q"])
    except SystemExit as parse_error:          # argparse's own refusal
        code = parse_error.code
    assert code == 2
    assert says in capsys.readouterr().err


def test_the_flywheel_coasts_down_in_vacuum(tmp_path, capsys):
    """flywheel-ball comes with its vacuum: its TDBs lose heat by radiation only, far less
    than the same machine's in air, by convection (docs/design.md#coast-downs)."""
    assert main(["coastdown", "--preset", "flywheel-ball", "--t-end", "1", "--json", "-q"]) == 0
    vacuum = json.loads(capsys.readouterr().out)
    air = tmp_path / "air.toml"
    fly = machine("flywheel-ball")
    air.write_text(machine_to_toml(fly, default_run(fly)))        # [thermal] vacuum = false
    assert main(["coastdown", str(air), "--t-end", "1", "--json", "-q"]) == 0
    in_air = json.loads(capsys.readouterr().out)
    assert vacuum["start_speed_rad_s"] == 3000.0
    for v, a in zip(vacuum["tdbs"], in_air["tdbs"], strict=True):
        assert v["heat_lost_J"] < 0.2 * a["heat_lost_J"]
        assert v["heat_in_J"] == pytest.approx(v["heat_stored_J"] + v["heat_lost_J"],
                                               rel=1e-10)


def test_a_coast_down_stops_at_the_temperature_limit_when_asked(capsys, tmp_path):
    """3 K over the ambient (293.15 K) is reached within seconds of the drop; with
    ``--stop-at-limit`` the run ends at the window that passed it, within one averaged
    step's temperature bound (0.5 K) plus that window's rise of the limit; without, it is
    an event and the run goes on."""
    argv = ["coastdown", "--t-end", "5", "--temperature-limit", "296.15", "--json", "-q"]
    assert main([*argv, "--stop-at-limit", "--out", str(tmp_path)]) == 0
    stopped = json.loads(capsys.readouterr().out)
    with xr.open_dataset(tmp_path / "coastdown.nc") as ds:
        assert ds.attrs["ambient_temperature_K"] == 293.15
        assert ds.attrs["temperature_limit_K"] == 296.15
        labels = [line.get_label() for line in coastdown_overview(ds).axes[1].lines]
    assert "temperature limit (296.15 K)" in labels       # drawn: the rises reach it
    assert stopped["status"] == "over_temperature"
    assert stopped["detail"].startswith(("nde-tdb", "de-tdb"))
    first = min(e["over_temperature"] for e in stopped["events"].values()
                if e["over_temperature"] is not None)
    assert stopped["t_final_s"] == pytest.approx(first)
    peak = max(max(t["peak_temperature_K"].values()) for t in stopped["tdbs"])
    assert 296.15 < peak < 296.15 + 1.0
    assert main(argv) == 0
    went_on = json.loads(capsys.readouterr().out)
    assert went_on["status"] == "end_time" and went_on["t_final_s"] == pytest.approx(5.0)
    assert went_on["events"]["nde-tdb"]["over_temperature"] == pytest.approx(first)
