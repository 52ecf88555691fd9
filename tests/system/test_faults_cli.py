"""Faults of the commands other than ``sweep``: failed writes, bad output paths, hostile input.

* A write that fails (a full disk: a real, tiny tmpfs) leaves the file it
  would have replaced byte for byte, and the command exits 2 with one line.
* Output paths are refused before the computation: the functions that
  compute are replaced by ones that fail the test if called.
* Whatever a user types or a file holds ends in exit 2 and one short line.
* JSON is strict JSON (no NaN); duplicates in list options count once;
  ``--case`` with a scenario file is refused; a failed run reports null
  statistics; numpy scalars are numbers.
"""

from __future__ import annotations

import contextlib
import errno
import gc
import hashlib
import io
import json
import math
import os
import subprocess
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from ambcontact.cli import commands as cli
from ambcontact.errors import AmbContactError, ParameterError
from ambcontact.files import atomic, output_paths
from ambcontact.files.json_safe import to_json
from ambcontact.files.results import load_netcdf

SHORT = ["--case", "fig3", "--quiet"]  # the contact-free Fig 3 case: fast


def run(argv: list[str]) -> tuple[int, str, str]:
    """``main(argv)`` in this process: exit code, stdout, stderr."""
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        code = cli.main(argv)
    return code, out.getvalue(), err.getvalue()


def one_error_line(err: str, limit: int = 600) -> str:
    lines = err.splitlines()
    assert len(lines) == 1, err[:2000]
    assert lines[0].startswith("ambcontact: error: ") and "Traceback" not in err
    assert len(lines[0]) < limit, f"{len(lines[0])} characters"
    return lines[0]


def strict_json(text: str):
    """``json.loads`` that refuses NaN and Infinity, as strict JSON readers do."""
    def refuse(name):
        raise AssertionError(f"{name} in JSON output")
    return json.loads(text, parse_constant=refuse)


def _mount(where: Path, *options: str) -> None:
    where.mkdir(parents=True, exist_ok=True)
    proc = subprocess.run(["mount", "-t", "tmpfs", "-o", ",".join(options), "tmpfs", str(where)],
                          capture_output=True, text=True)
    if proc.returncode != 0:
        pytest.skip(f"cannot mount a tmpfs here (needs root or CAP_SYS_ADMIN): "
                    f"{proc.stderr.strip()}")


@contextlib.contextmanager
def tmpfs(where: Path, *options: str):
    """A small tmpfs at ``where`` for the block (skips the test where mount is not allowed)."""
    _mount(where, *options)
    try:
        yield where
    finally:
        gc.collect()  # close file handles a failed writer may have left open
        if subprocess.run(["umount", str(where)], capture_output=True).returncode != 0:
            subprocess.run(["umount", "-l", str(where)], check=False)  # busy: detach it


def fill(disk: Path) -> None:
    """Take every free byte of the file system of ``disk``."""
    fd = os.open(disk / "filler", os.O_CREAT | os.O_WRONLY)
    try:
        while True:
            os.write(fd, b"\0" * 1024)
    except OSError as exc:
        assert exc.errno == errno.ENOSPC
    finally:
        os.close(fd)


def digest(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


# ---- 1. a failed write keeps the old file -------------------------------------------------

def test_full_disk_keeps_existing_results_and_exits_2(tmp_path):
    """simulate --out/--csv/--plot, plot -o and report -o over existing files on a full disk.

    Would have caught: files truncated in place (the old writers opened the
    target itself: a full disk left a 0-byte PNG or CSV and an 8 kB NetCDF
    stub), the NetCDF library's "Permission denied"/"HDF error" shown for a
    full disk, and tracebacks from RuntimeError.
    """
    with tmpfs(tmp_path / "disk", "size=512k") as disk:
        nc, csv, png, html = disk / "run.nc", disk / "run.csv", disk / "run.png", disk / "r.html"
        code, _, err = run(["simulate", *SHORT, "--t-end", "0.01", "--out", str(nc),
                            "--csv", str(csv), "--plot", str(png)])
        assert code == 0, err
        html.write_text("<p>an earlier report</p>")
        before = {p: digest(p) for p in (nc, csv, png, html)}
        fill(disk)
        longer = ["simulate", *SHORT, "--t-end", "0.3"]  # more data than the old files
        for argv in ([*longer, "--out", str(nc)], [*longer, "--csv", str(csv)],
                     [*longer, "--plot", str(png)], ["plot", str(nc), "-o", str(png)],
                     ["report", str(nc), "-o", str(html)]):
            code, _, err = run(argv)
            assert code == 2, (argv, err)
            line = one_error_line(err)
            assert "No space left on device" in line and "unchanged" in line, line
        assert {p: digest(p) for p in before} == before
        assert load_netcdf(nc).status.ok
        assert sorted(p.name for p in disk.iterdir()) == ["filler", "r.html", "run.csv",
                                                          "run.nc", "run.png"]  # no temp files


def test_full_disk_map_folder_and_scenario_file(tmp_path):
    """theory --map and save_scenario on a full disk: exit 2 / WriteError, old files intact."""
    from ambcontact import presets
    from ambcontact.files.scenario_file import save_scenario

    with tmpfs(tmp_path / "disk", "size=256k") as disk:
        case = disk / "case.toml"
        save_scenario(presets.paper("fig1"), case)
        before = digest(case)
        fill(disk)
        with pytest.raises(atomic.WriteError, match="No space left"):
            save_scenario(presets.paper("fig5"), case)
        assert digest(case) == before
        code, _, err = run(["theory", "--map", str(disk / "maps")])
        assert code == 2 and "No space left on device" in one_error_line(err)


def test_atomic_write_cleans_up_and_keeps_permissions_and_links(tmp_path):
    target = tmp_path / "data.txt"
    atomic.write_text(target, "old")
    target.chmod(0o640)
    with pytest.raises(ZeroDivisionError), atomic.atomic_write(target) as tmp:
        tmp.write_text("half")
        1 / 0  # noqa: B018 - a writer that fails halfway
    with pytest.raises(atomic.WriteError, match="cannot write"), \
            atomic.atomic_write(target) as tmp:
        raise OSError(errno.EIO, "Input/output error")
    assert target.read_text() == "old" and sorted(os.listdir(tmp_path)) == ["data.txt"]
    atomic.write_text(target, "new")
    assert target.read_text() == "new" and (target.stat().st_mode & 0o777) == 0o640
    link = tmp_path / "link.txt"
    link.symlink_to(target)
    atomic.write_text(link, "through the link")
    assert link.is_symlink() and target.read_text() == "through the link"


# ---- 2. output paths refused before the computation ---------------------------------------

def _never(name):
    def fail(*args, **kwargs):
        raise AssertionError(f"{name} ran although an output path is bad")
    return fail


@pytest.fixture
def bad_places(tmp_path):
    (tmp_path / "a_file").write_text("not a directory")
    (tmp_path / "a_dir").mkdir()
    return tmp_path


BAD_FILES = [  # (path under tmp_path, words the message must hold)
    ("missing/x", "does not exist"),
    ("a_file/x", "is a file, not a directory"),
    ("a_dir", "is a directory"),
]


@pytest.mark.parametrize("place, words", BAD_FILES)
@pytest.mark.parametrize("option, suffix", [("--out", ".nc"), ("--csv", ".csv"),
                                            ("--plot", ".png")])
def test_simulate_refuses_bad_output_paths_before_running(bad_places, monkeypatch, place,
                                                          words, option, suffix):
    """Would have caught: a 30 s run (here: one that fails the test if it starts) whose
    results then cannot be written, and "Permission denied" shown for a missing folder."""
    monkeypatch.setattr("ambcontact.machine.scenario_run.simulate", _never("simulate"))
    path = bad_places / (place if place == "a_dir" else place + suffix)
    code, _, err = run(["simulate", "--t-end", "30", "--quiet", option, str(path)])
    assert code == 2 and words in one_error_line(err)


@pytest.mark.parametrize("option, name, words", [
    ("--out", "run.txt", "NetCDF files end in .nc"),
    ("--csv", "run.tsv", "CSV files end in .csv"),
    ("--plot", "run.xyz", "'.xyz' is not supported"),
    ("--plot", "run.nc", "'.nc' is not supported"),
])
def test_simulate_refuses_unknown_formats_before_running(tmp_path, monkeypatch, option, name,
                                                         words):
    monkeypatch.setattr("ambcontact.machine.scenario_run.simulate", _never("simulate"))
    code, _, err = run(["simulate", "--quiet", option, str(tmp_path / name)])
    assert code == 2 and words in one_error_line(err)


def test_every_command_checks_its_outputs_first(bad_places, monkeypatch):
    """theory --map, paper --out, plot -o, report -o, supervise run/evaluate --out, --store."""
    import ambcontact.cli.sweep
    import ambcontact.control
    import ambcontact.files.results
    import ambcontact.report.paper.job
    import ambcontact.theory

    monkeypatch.setattr(ambcontact.theory, "summary", _never("theory.summary"))
    monkeypatch.setattr(ambcontact.report.paper.job, "compute", _never("the paper job"))
    monkeypatch.setattr(ambcontact.files.results, "load_netcdf", _never("load_netcdf"))
    monkeypatch.setattr(ambcontact.control, "simulate_supervised", _never("the closed loop"))
    monkeypatch.setattr(ambcontact.cli.sweep, "run_cli_study", _never("the campaign"))
    f, d = bad_places / "a_file", bad_places / "a_dir"
    cases = [
        (["theory", "--map", str(f)], "is a file, not a directory"),
        (["theory", "--map", str(f / "maps")], "is a file, not a directory"),
        (["paper", "--out", str(f / "out"), "--quiet"], "is a file, not a directory"),
        (["plot", "x.nc", "-o", str(d / "no" / "x.png")], "does not exist"),
        (["plot", "x.nc", "-o", str(d / "x.pgf2")], "not supported"),
        (["report", "x.nc", "-o", str(d / "x.pdf")], "HTML files end in .html"),
        (["report", "x.nc", "-o", str(d)], "is a directory"),
        (["supervise", "run", "--out", str(f)], "is a file, not a directory"),
        (["supervise", "evaluate", "--out", str(f / "ev")], "is a file, not a directory"),
        (["supervise", "evaluate", "--out", str(d / "ev"), "--store", str(f)],
         "is a file, not a directory"),
    ]
    (d / "maps_here").mkdir()
    (d / "maps_here" / "bistability.nc").mkdir()  # a directory where a map file goes
    cases.append((["theory", "--map", str(d / "maps_here")], "'bistability.nc' inside it"))
    for argv, words in cases:
        code, _, err = run(argv)
        assert code == 2, (argv, err)
        assert words in one_error_line(err), (argv, err)


def test_read_only_file_system_is_named(tmp_path, monkeypatch):
    monkeypatch.setattr("ambcontact.machine.scenario_run.simulate", _never("simulate"))
    with tmpfs(tmp_path / "ro", "ro", "size=64k") as ro:
        code, _, err = run(["simulate", "--quiet", "--out", str(ro / "x.nc")])
        assert code == 2 and "read-only file system" in one_error_line(err)
        code, _, err = run(["theory", "--map", str(ro / "maps")])
        assert code == 2 and "read-only file system" in one_error_line(err)


@pytest.mark.skipif(os.geteuid() == 0, reason="root bypasses directory permissions; the "
                    "message logic is tested with a read-only mount and a refused create")
def test_permission_denied_is_named(tmp_path, monkeypatch):
    monkeypatch.setattr("ambcontact.machine.scenario_run.simulate", _never("simulate"))
    locked = tmp_path / "locked"
    locked.mkdir(mode=0o555)
    try:
        code, _, err = run(["simulate", "--quiet", "--out", str(locked / "x.nc")])
        assert code == 2 and "permission denied" in one_error_line(err)
    finally:
        locked.chmod(0o755)


def test_permission_denied_message_logic(tmp_path, monkeypatch):
    """The folder refuses to create files (EACCES, as for a user without write permission)."""
    real_open = os.open

    def refusing(path, flags, *args):
        if ".ambcontact-probe-" in os.fspath(path):
            raise PermissionError(errno.EACCES, "Permission denied", os.fspath(path))
        return real_open(path, flags, *args)

    monkeypatch.setattr(output_paths.os, "open", refusing)
    with pytest.raises(output_paths.OutputPathError, match="permission denied: cannot create"):
        output_paths.check_output_file(tmp_path / "x.nc", "--out", output_paths.NETCDF)
    with pytest.raises(output_paths.OutputPathError, match="folder cannot be created"):
        output_paths.check_output_folder(tmp_path / "new" / "deeper", "--map")


# ---- 3. no tracebacks, short messages -----------------------------------------------------

@pytest.mark.parametrize("argv", [
    ["theory", "--phases", "nan,1"],
    ["theory", "--phases", "inf"],
    ["theory", "--phases", "180,,-inf"],
    ["theory", "--tdb-radius", "inf"],
    ["theory", "--speed", "1e308"],
    ["theory", "--unbalance", "1e308"],
    ["supervise", "run", "--policy", "baseline", "--baseline-phase", "nan"],
    ["supervise", "run", "--sample-rate", "1e12"],
    ["supervise", "evaluate", "--noise", "inf"],
])
def test_non_finite_and_huge_numbers_exit_2(argv, tmp_path):
    """Would have caught: theory --phases inf (ValueError: math domain error), nan accepted
    (a "nan" key and NaN in the JSON), --speed 1e308 (OverflowError), a 10^10-sample
    supervisor run (MemoryError), --tdb-radius inf and --noise inf accepted."""
    if argv[:2] == ["supervise", "evaluate"]:
        argv = [*argv, "--out", str(tmp_path / "ev")]
    code, _, err = run(argv)
    assert code == 2
    one_error_line(err)


def test_unsupported_figure_format_from_python(tmp_path):
    from matplotlib.figure import Figure

    from ambcontact.report.figures import save

    fig = Figure()
    fig.add_subplot().plot([0, 1])
    with pytest.raises(ParameterError, match=r"\.png"):
        save(fig, tmp_path / "figure.xyz")
    assert list(tmp_path.iterdir()) == []


DEEP = 10_000
HOSTILE_FILES = {
    "nested arrays": "[rotor]\nmass = " + "[" * DEEP + "]" * DEEP + "\n",
    "nested inline tables": "[rotor]\nmass = " + "{a = " * DEEP + "1" + "}" * DEEP + "\n",
    "nested tables": "[rotor." + ".".join(["a"] * DEEP) + "]\n",
    "nested unknown tables": "[" + ".".join(["x"] * DEEP) + "]\n",
    "long array": "[rotor]\nmass = [" + ", ".join(["1.0"] * 100_000) + "]\n",
    "long key": "[rotor]\n" + "k" * 1_000_000 + " = 1.0\n",
    "long string": '[amb]\nmodel = "' + "x" * 1_000_000 + '"\n',
    "5000-digit integer": "[rotor]\nmass = " + "9" * 5000 + "\n",
    "400-digit integer": "[rotor]\nmass = " + "9" * 400 + "\n",
    "key with a line break": '[rotor]\n"ma\\nss" = 1.0\n',
}


@pytest.mark.parametrize("name", sorted(HOSTILE_FILES))
def test_hostile_scenario_files_exit_2_with_one_short_line(name, tmp_path):
    """Would have caught: RecursionError from tomllib and from repr() of a deep table,
    ValueError for a 5000-digit integer, OverflowError for a 400-digit one, and a
    message as long as the array it quotes."""
    path = tmp_path / "case.toml"
    path.write_text(HOSTILE_FILES[name])
    code, _, err = run(["simulate", str(path), "--quiet"])
    assert code == 2
    one_error_line(err, limit=400)


def test_a_two_million_element_value_gives_a_short_message():
    from ambcontact.files.serialize import scenario_from_dict

    with pytest.raises(ParameterError) as info:
        scenario_from_dict({"rotor": {"mass": [1.0] * 2_000_000}})
    assert len(str(info.value)) < 300 and info.value.field == "rotor.mass"


nested = st.recursive(
    st.one_of(st.floats(), st.integers(), st.text(max_size=300), st.binary(max_size=50),
              st.none()),
    lambda children: st.one_of(st.lists(children, max_size=30),
                               st.dictionaries(st.text(max_size=20), children, max_size=30)),
    max_leaves=200)


@settings(max_examples=200, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(field=st.text(max_size=500), value=nested, allowed=st.text(max_size=3000))
def test_error_messages_are_one_short_line(field, value, allowed):
    """Any field, value and text: one line, a bounded length."""
    for err in (ParameterError(field, value, allowed), AmbContactError(field + allowed)):
        text = str(err)
        assert "\n" not in text and "\r" not in text
        assert len(text) <= 1000 + 60


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(text=st.one_of(
    st.text(alphabet="0123456789.,-+eEinfa ", max_size=30),
    st.lists(st.floats(allow_nan=True, allow_infinity=True), min_size=1,
             max_size=4).map(lambda xs: ",".join(map(repr, xs)))))
def test_theory_phases_never_give_a_traceback(text):
    code, out, err = run(["theory", "--json", "--phases", text])
    assert code in (0, 2)
    if code == 2:
        one_error_line(err)
    else:
        strict_json(out)


# ---- 4. output that is right --------------------------------------------------------------

def test_failed_run_reports_null_statistics_in_strict_json(capsys):
    """Would have caught: a max-steps run reporting a 'mean contact force of the last 10
    revolutions' (522.7 N) and a minimum orbit radius of 0.0 for a window it never reached."""
    code, out, _ = run(["simulate", "--max-steps", "200", "--quiet", "--json"])
    assert code == 3
    info = strict_json(out)
    assert info["status"] == "max_steps"
    assert info["mean_contact_force_last_10_revs_N"] is None
    assert info["orbit_radius_last_10_revs_mm"] == {"min": None, "max": None}
    assert set(info["rotating_frame_mean_last_10_revs"].values()) == {None}
    assert info["rotating_frame_final"]["radius_mm"] > 0  # where it stopped is a fact
    code, out, _ = run(["simulate", "--max-steps", "200", "--quiet"])
    assert code == 3 and "none (the run stopped early)" in out


def test_theory_and_supervise_json_are_strict(tmp_path):
    code, out, _ = run(["theory", "--json", "--phases", "180,180,90"])
    assert code == 0
    info = strict_json(out)
    assert list(info["amb_recovery_min_force_N"]) == ["180", "90"]
    # a run too short to detect contact: delays and times are NaN inside, null outside
    out_dir = tmp_path / "sup"
    code, out, _ = run(["supervise", "run", "--t-end", "0.02", "--json", "--out",
                        str(out_dir)])
    assert code == 0
    info = strict_json(out)
    assert info["detection_delay_s"] is None and info["time_to_recover_s"] is None
    strict_json((out_dir / "summary.json").read_text())


def test_json_helper():
    text = to_json({"a": math.nan, "b": [np.inf, np.float32(1.5), np.int64(3)],
                    "c": (np.bool_(True), None), "d": np.array([1.0, np.nan])}, indent=None)
    assert strict_json(text) == {"a": None, "b": [None, 1.5, 3], "c": [True, None],
                                 "d": [1.0, None]}


def test_duplicate_policies_count_once(monkeypatch, tmp_path):
    """Would have caught: --policies amb,amb running every draw twice under one name,
    doubling draws_with_persistent_rub and recovered in the report."""
    import ambcontact.control.campaign as campaign

    assert campaign.campaign_study(draws=2, policies=("amb", "amb")).n_cases == 2
    seen = []

    def capture(**kwargs):
        seen.append(kwargs["policies"])
        raise ParameterError("stop", None, "a stop after the policies were read")

    monkeypatch.setattr(campaign, "campaign_study", capture)
    code, _, _ = run(["supervise", "evaluate", "--policies", "amb, amb,tdb,amb",
                      "--out", str(tmp_path / "ev")])
    assert code == 2 and seen == [["amb", "tdb"]]


def test_report_lists_a_file_given_twice_once(tmp_path):
    nc = tmp_path / "run.nc"
    assert run(["simulate", *SHORT, "--t-end", "0.01", "--out", str(nc)])[0] == 0
    html = tmp_path / "r.html"
    assert run(["report", str(nc), str(nc), "-o", str(html)])[0] == 0
    assert html.read_text().count(f"<h2>{nc}</h2>") == 1


def test_case_with_a_scenario_file_is_refused(tmp_path, monkeypatch):
    """README: options override the file; --case and --preset, which choose a case to start
    from, are refused with one (they used to be ignored silently)."""
    case = tmp_path / "case.toml"
    code, text, _ = run(["preset", "paper", "--case", "fig1"])
    case.write_text(text)
    for extra in (["--case", "fig5"], ["--preset", "paper"]):
        code, _, err = run(["simulate", str(case), "--quiet", *extra])
        line = one_error_line(err)
        assert code == 2 and extra[0] in line and "scenario file" in line
    args = cli.build_parser().parse_args(["simulate", str(case), "--t-end", "0.2"])
    sc = cli.scenario_from_args(args)
    assert sc.system.amb.kind == "linear" and sc.solver.t_end == 0.2  # the file, overridden
    args = cli.build_parser().parse_args(["simulate"])
    assert cli.scenario_from_args(args).system.amb.kind == "nonlinear"  # fig4 by default


@pytest.mark.parametrize("make", [np.float32, np.float64, np.int64, np.int32])
def test_numpy_scalars_are_numbers(make):
    """Would have caught: Rotor(unbalance_force=np.float32(1000.0)) refused as "not a
    number", np.int64 refused for solver.max_steps, and np.float64 kept, which wrote
    'np.float64(0.3)' into TOML scenario files."""
    from ambcontact import presets
    from ambcontact.engine.model import InitialState, Rotor, Solver
    from ambcontact.files.scenario_file import from_toml, to_toml

    rotor = Rotor(unbalance_force=make(1000), speed=make(900))
    assert type(rotor.unbalance_force) is float and rotor.unbalance_force == 1000.0
    solver = Solver(max_steps=make(1000), samples_per_revolution=make(32))
    assert type(solver.max_steps) is int and solver.max_steps == 1000
    initial = InitialState(rotor_velocity=(make(1), make(0)))
    assert all(type(v) in (int, float) for v in initial.rotor_velocity)
    sc = presets.paper("fig4")
    sc = sc.replace(system=sc.system.replace(rotor=rotor), solver=solver, initial=initial)
    assert from_toml(to_toml(sc)) == sc
    with pytest.raises(ParameterError):
        Rotor(speed=make(0))


# ---- 5. messages that help ----------------------------------------------------------------

def test_amb_table_without_model_says_what_to_write(tmp_path):
    path = tmp_path / "case.toml"
    path.write_text("[amb]\nnatural_frequency = 700.0\n")
    code, _, err = run(["simulate", str(path), "--quiet"])
    line = one_error_line(err)
    assert code == 2
    assert 'write model = "nonlinear"' in line and 'model = "linear"' in line
