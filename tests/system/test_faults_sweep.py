"""Parameter studies under faults: sized before they start, no process left behind, no silent
wait, a store that is wrong or full said so, outputs kept inside their folder, and a study
stopped (SIGKILL, Ctrl-C) or a worker lost resumed to the same dataset.

Each test states the fault it would have caught. References: exit code 2 with one
``ambcontact: error:`` line on stderr for bad input (README, command line); the
process table (``/proc``) for workers that outlive their parent; an uninterrupted
run of the same study, in this process, for the dataset after a full disk, a resume
(which must not recompute a stored batch) or a lost worker.
"""

from __future__ import annotations

import contextlib
import json
import logging
import multiprocessing
import os
import shutil
import signal
import subprocess
import sys
import time
import tracemalloc
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from ambcontact import presets
from ambcontact.cli import main
from ambcontact.errors import ParameterError
from ambcontact.sweep import (
    Grid,
    InProcess,
    LocalProcesses,
    RandomSample,
    StoreError,
    Study,
    executors,
    limits,
    run_study,
    with_parameters,
)
from ambcontact.sweep.config import load_study
from ambcontact.sweep.limits import LimitError, Limits

from ..helpers.dask_cluster import start_scheduler, stop

BASE = presets.paper("fig1").with_solver(t_end=0.02)
SMALL = 'name = "small"\n[base]\ncase = "fig1"\n[base.solver]\nt_end = 0.02\n' \
        '[grid]\n"kick.speed" = [0.0, 0.1, 0.2, 0.3]\n'
#: Stopped once its first batches are on disk, never run to its end: 1200 cases (about 40 s of
#: CPU), so that however late the signal comes on a loaded machine it finds the study running.
LONG_CASES = 1200
LONG = 'name = "long"\n[base]\ncase = "fig5"\n[base.solver]\nt_end = 0.3\n[grid]\n' \
       '"amb_force.amplitude" = {start = 0.0, stop = 600.0, num = 200}\n' \
       '"amb_force.phase_deg" = [0.0, 60.0, 120.0, 180.0, 240.0, 300.0]\n'


def _error_line(capsys) -> str:
    """The single ``ambcontact: error:`` line a refused command prints (and no traceback)."""
    err = capsys.readouterr().err.strip().splitlines()
    errors = [line for line in err if line.startswith("ambcontact: error:")]
    assert len(errors) == 1 and not any("Traceback" in line for line in err), err
    return errors[0]


def _config(folder: Path, text: str = SMALL) -> Path:
    path = folder / "study.toml"
    path.write_text(text)
    return path


# -- 1. Exhaustion: sized before it starts ----------------------------------------------------

@pytest.mark.parametrize("argv", [
    ["sweep", "recovery", "--amplitudes", "0:600:1000000", "--phases", "1000000"],
    ["sweep", "recovery", "--n", "100000"],
    ["sweep", "bistability", "--n", "1000"],
    ["sweep", "custom", "--config", "GRID"],
    ["sweep", "custom", "--config", "SAMPLE"],
    ["supervise", "evaluate", "--draws", "100000000"],
])
def test_a_huge_study_is_refused_at_once_from_its_axis_lengths(tmp_path, capsys, argv):
    # caught: a 1e6 x 1e6 grid filled 24 GB before the kernel killed it; --n 100000 and a
    # huge [sample] or --draws grew without a word
    grid = '[grid]\n"kick.speed" = {start = 0.0, stop = 1.0, num = 1000000}\n' \
           '"kick.direction_deg" = {start = 0.0, stop = 359.0, num = 1000000}\n'
    sample = '[sample]\nn = 1000000000000\n[sample.ranges]\n"kick.speed" = [0.0, 1.0]\n'
    files = {"GRID": grid, "SAMPLE": sample}
    argv = [str(_config(tmp_path, files[a])) if a in files else a for a in argv]
    out = tmp_path / "out"
    tracemalloc.start()
    clock = time.monotonic()
    try:
        code = main([*argv, "--out", str(out), "--quiet"])
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert code == 2 and time.monotonic() - clock < 10
    assert peak < 50e6  # nothing of the study's size was made
    line = _error_line(capsys)
    assert "cases" in line and "more than the limit of 1,000,000" in line
    assert not out.exists()


def test_the_python_api_refuses_before_making_tasks_and_says_the_size():
    # caught: run_study made one task per batch of a 1e12-case grid before anything else
    study = Study("huge", BASE, Grid({"kick.speed": np.linspace(0, 1, 10**6),
                                      "kick.direction_deg": np.linspace(0, 359, 10**6)}))
    clock = time.monotonic()
    with pytest.raises(LimitError, match=r"1,000,000,000,000 cases \(1000000 x 1000000\)"):
        run_study(study, executor=InProcess())
    assert time.monotonic() - clock < 5
    # a sample is drawn only when used, so that its size is checked first
    sample = RandomSample({"kick.speed": (0.0, 1.0)}, n=10**12)
    with pytest.raises(LimitError):
        run_study(Study("s", BASE, sample), executor=InProcess())


def test_the_memory_of_a_study_is_checked_against_this_machine(tmp_path, capsys):
    # caught: nothing compared the dataset a study builds with the memory it has
    assert limits.machine_memory() > 1e8
    with pytest.raises(LimitError, match=r"need about .* of memory, more than 50% of"):
        run_study(Study("m", BASE, Grid({"kick.speed": [0.0, 0.1]})), executor=InProcess(),
                  limits=Limits(memory_bytes=1000))
    # the case limit raised explicitly: the memory limit still holds
    assert main(["sweep", "recovery", "--amplitudes", "0:600:100000", "--phases", "100000",
                 "--max-cases", str(10**13), "--out", str(tmp_path / "o"), "--quiet"]) == 2
    assert "of memory" in _error_line(capsys)


@pytest.mark.parametrize(("extra", "match"), [
    (["--batch-size", "100000000"], "more than the limit of 10,000"),
    (["--n", "400", "--batch-size", "1"], "use --batch-size 2 or more"),
    (["--max-cases", "0"], "--max-cases"),
])
def test_absurd_batch_sizes_are_refused(tmp_path, capsys, extra, match):
    # caught: --batch-size took any number, and batch size 1 on a large study made a
    # file per case in the store
    assert main(["sweep", "recovery", *extra, "--out", str(tmp_path / "o"), "--quiet"]) == 2
    assert match in _error_line(capsys)
    assert not (tmp_path / "o").exists()


def test_default_batches_grow_rather_than_pass_the_batch_limit():
    assert limits.default_batch_size(4096, 2) == 64
    assert limits.default_batch_size(10**7, 2) == 100  # 100,000 batches, not 156,250
    assert limits.n_batches(10**7, limits.default_batch_size(10**7, 2)) <= limits.MAX_BATCHES


def test_workers_are_capped_at_cores_and_batches_with_a_note(tmp_path, capsys):
    # caught: --workers 1000 forked 1000 processes for a handful of cases
    out = tmp_path / "o"
    assert main(["sweep", "custom", "--config", str(_config(tmp_path)), "--workers", "1000",
                 "--out", str(out), "--quiet", "--json"]) == 0
    captured = capsys.readouterr()
    cores = executors.available_cores()
    used = min(cores, 4)
    assert f"ambcontact: note: 1000 workers asked for; using {used}" in captured.err
    assert json.loads(captured.out)["workers"] == used
    pids = set()
    for path in (out / "store" / "batches").glob("b*.nc"):
        with xr.open_dataset(path) as ds:
            pids.add(int(ds.attrs["pid"]))
    assert len(pids) <= used
    assert executors.LocalProcesses(1000).workers == cores


def test_help_states_the_limits_of_the_sweep_layer(capsys):
    from ambcontact.cli import sweep as cli_sweep

    assert cli_sweep._HELP_DEFAULTS == {
        "connect_s": executors.CONNECT_TIMEOUT, "worker_s": executors.WORKER_TIMEOUT,
        "batch": limits.MAX_BATCH_SIZE, "cases": limits.MAX_CASES}


# -- 2. No worker outlives its study ----------------------------------------------------------

def _start_time(pid: int) -> str | None:
    """Start time of a live process (field 22 of /proc/PID/stat); None if gone or a zombie."""
    try:
        stat = Path(f"/proc/{pid}/stat").read_text()
    except OSError:
        return None
    fields = stat[stat.rindex(")") + 2:].split()
    return None if fields[0] in ("Z", "X") else fields[19]


def _children(pid: int) -> dict[int, str]:
    """Live children of ``pid`` (scanning /proc/*/status for PPid), with their start times."""
    found = {}
    for entry in Path("/proc").iterdir():
        if not entry.name.isdigit():
            continue
        try:
            status = (entry / "status").read_text()
        except OSError:
            continue
        ppid = next((line.split()[1] for line in status.splitlines()
                     if line.startswith("PPid:")), None)
        if ppid == str(pid):
            start = _start_time(int(entry.name))
            if start is not None:
                found[int(entry.name)] = start
    return found


def _survivors(children: dict[int, str]) -> list[int]:
    return [pid for pid, start in children.items() if _start_time(pid) == start]


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="reads /proc")
def test_workers_exit_when_the_study_is_killed_with_sigkill(tmp_path):
    # caught: a SIGKILLed study left its forked workers running, each holding a core
    out = tmp_path / "out"
    proc = subprocess.Popen([sys.executable, "-m", "ambcontact.cli", "sweep", "custom",
                             "--config", str(_config(tmp_path, LONG)), "--out", str(out),
                             "--workers", "2", "--batch-size", "2", "--quiet"],
                            start_new_session=True, stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL)
    try:
        deadline = time.monotonic() + 120
        while time.monotonic() < deadline and proc.poll() is None and not list(
                (out / "store" / "batches").glob("b*.nc")):
            time.sleep(0.05)
        workers = _children(proc.pid)
        assert proc.poll() is None and len(workers) == 2, "the study was not running"
        os.kill(proc.pid, signal.SIGKILL)  # the main process only, not its group
        proc.wait(timeout=30)
        deadline = time.monotonic() + 10
        while _survivors(workers) and time.monotonic() < deadline:
            time.sleep(0.05)
        assert _survivors(workers) == []
    finally:
        with contextlib.suppress(ProcessLookupError):
            os.killpg(proc.pid, signal.SIGKILL)


def _guarded_child(parent_ready) -> None:
    """A child that sets only the portable guard (no prctl), then waits to be orphaned."""
    executors.sys.platform = "not-linux"  # this process only: skip the kernel guard
    executors.die_with_parent(os.getppid())
    parent_ready.send(os.getpid())
    time.sleep(60)
    os._exit(3)


def _middle(pipe) -> None:
    child = multiprocessing.get_context("fork").Process(target=_guarded_child, args=(pipe,))
    child.start()
    child.join(timeout=60)


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="reads /proc")
def test_the_parent_watch_alone_ends_an_orphaned_worker():
    # caught: without PR_SET_PDEATHSIG (other systems) nothing noticed the parent was gone
    ctx = multiprocessing.get_context("fork")
    here, there = ctx.Pipe()
    middle = ctx.Process(target=_middle, args=(there,))
    middle.start()
    try:
        assert here.poll(30)
        child = here.recv()
        start = _start_time(child)
        os.kill(middle.pid, signal.SIGKILL)
        middle.join(timeout=10)
        deadline = time.monotonic() + 5
        while _start_time(child) == start and time.monotonic() < deadline:
            time.sleep(0.05)
        assert _start_time(child) != start
    finally:
        if middle.is_alive():
            middle.kill()


def test_a_worker_whose_parent_is_already_gone_exits_at_once():
    # caught: a parent that died between the fork and the guard was never noticed
    proc = multiprocessing.get_context("fork").Process(target=executors.die_with_parent,
                                                       args=(1 if os.getpid() != 1 else 2,))
    proc.start()
    proc.join(timeout=10)
    assert proc.exitcode == 1


# -- 3. No silent wait for Dask workers -------------------------------------------------------

@pytest.fixture
def scheduler_without_workers(tmp_path):
    """A loopback Dask scheduler process with no workers (as in tests/system/test_sweep_dask.py)."""
    pytest.importorskip("distributed")
    proc, address = start_scheduler(tmp_path)
    try:
        yield address
    finally:
        stop(proc)


def test_a_scheduler_without_workers_is_said_and_ends_in_exit_2(tmp_path, capsys,
                                                                 scheduler_without_workers):
    # caught: the study waited for ever, without a word, for workers that never came
    address = scheduler_without_workers
    clock = time.monotonic()
    assert main(["sweep", "custom", "--config", str(_config(tmp_path)), "--scheduler", address,
                 "--scheduler-timeout", "2", "--out", str(tmp_path / "o"), "--quiet"]) == 2
    assert time.monotonic() - clock < 20
    err = capsys.readouterr().err
    assert f"ambcontact: note: the Dask scheduler at {address} has no workers; waiting up to 2 s" \
        in err
    errors = [line for line in err.splitlines() if line.startswith("ambcontact: error:")]
    assert len(errors) == 1 and "has had no workers for 2 s" in errors[0]
    assert "dask worker" in errors[0] and "Traceback" not in err


def test_a_cluster_left_without_workers_during_a_study_ends_the_wait(
        scheduler_without_workers, monkeypatch):
    # caught: a study whose workers all went away waited for ever
    threads = iter([1])  # one worker at the start, none after
    monkeypatch.setattr(executors.DaskCluster, "_threads", lambda self: next(threads, 0))
    executor = executors.DaskCluster(scheduler_without_workers, worker_timeout=2)
    try:
        clock = time.monotonic()
        with pytest.raises(executors.ExecutorError, match="has had no workers for"):
            run_study(Study("k", BASE, Grid({"kick.speed": [0.0, 0.1]})), executor=executor)
        assert time.monotonic() - clock < 15
    finally:
        executor.close()


# -- 4a. A wrong or full store ----------------------------------------------------------------

@pytest.fixture(scope="module")
def finished_store(tmp_path_factory):
    """A finished store of the SMALL study, four batches of one case, to copy and spoil."""
    folder = tmp_path_factory.mktemp("finished")
    config = _config(folder)
    run_study(load_study(config), store=folder / "store", executor=InProcess(), batch_size=1)
    return folder


def _spoilt_copy(finished_store: Path, tmp_path: Path) -> tuple[Path, Path]:
    shutil.copytree(finished_store / "store", tmp_path / "store")
    return _config(tmp_path), tmp_path / "store"


def _resume(config: Path, store: Path, out: Path) -> int:
    return main(["sweep", "custom", "--config", str(config), "--store", str(store), "--out",
                 str(out), "--resume", "--workers", "1", "--quiet"])


def test_a_batch_file_under_another_batchs_name_is_refused(finished_store, tmp_path, capsys):
    # caught: batch 1's file copied over batch 0's gave a traceback ("cases have no
    # outcome"), or with both present a dataset silently missing batch 0's cases
    config, store = _spoilt_copy(finished_store, tmp_path)
    batches = store / "batches"
    shutil.copy(batches / "b000001.nc", batches / "b000000.nc")
    assert _resume(config, store, tmp_path / "o") == 2
    line = _error_line(capsys)
    assert "b000000.nc holds batch 1, not batch 0" in line and "delete it" in line
    # an old-style file without its batch number: the case numbers tell
    with xr.open_dataset(batches / "b000001.nc") as ds:
        plain = ds.load()
    plain.attrs = {}
    plain.to_netcdf(batches / "b000000.nc")
    assert _resume(config, store, tmp_path / "o") == 2
    assert "holds cases 1, not those of batch 0 (0)" in _error_line(capsys)


def test_a_batch_of_another_study_or_a_stray_file_is_refused(finished_store, tmp_path, capsys):
    config, store = _spoilt_copy(finished_store, tmp_path)
    batches = store / "batches"
    with xr.open_dataset(batches / "b000002.nc") as ds:
        other = ds.load()
    other.attrs["identity_hash"] = "0123456789abcdef"
    other.to_netcdf(batches / "b000002.nc")
    assert _resume(config, store, tmp_path / "o") == 2
    assert "b000002.nc is a batch of another study" in _error_line(capsys)
    (batches / "b000002.nc").unlink()
    (batches / "notes.nc").write_text("x")
    assert _resume(config, store, tmp_path / "o") == 2
    assert "notes.nc is not a batch file of this store" in _error_line(capsys)
    (batches / "notes.nc").unlink()
    assert _resume(config, store, tmp_path / "o") == 0  # batch 2 recomputed


@contextlib.contextmanager
def _tmpfs(folder: Path, size: str):
    """A small tmpfs on ``folder`` (needs root); the test is skipped if it cannot be mounted."""
    folder.mkdir()
    done = subprocess.run(["mount", "-t", "tmpfs", "-o", f"size={size}", "tmpfs", str(folder)],
                          capture_output=True, text=True)
    if done.returncode != 0:
        pytest.skip(f"cannot mount a small tmpfs to fill (root needed): {done.stderr.strip()}")
    try:
        yield folder
    finally:
        if subprocess.run(["umount", str(folder)], capture_output=True).returncode != 0:
            subprocess.run(["umount", "-l", str(folder)], capture_output=True)


def _fill(folder: Path, leave: int = 0) -> Path:
    """Fill the disk of ``folder`` up to ``leave`` bytes free."""
    filler = folder / "filler"
    with open(filler, "ab") as handle:
        try:
            while (free := shutil.disk_usage(folder).free) > leave:
                handle.write(b"\0" * min(4096, free - leave))
                handle.flush()
        except OSError:
            pass
    return filler


def test_a_disk_filling_up_during_a_study_stops_it_with_the_reason(tmp_path):
    # caught: a full disk under the store came out as "RuntimeError: NetCDF: HDF error"
    # with a traceback, and left a partial temporary file behind
    study = load_study(_config(tmp_path))
    reference = run_study(study, executor=InProcess()).dataset
    with _tmpfs(tmp_path / "disk", "256k") as disk:
        store = disk / "store"
        filler: list[Path] = []

        def fill_after_first(done: int, total: int) -> None:
            if done and not filler:
                filler.append(_fill(disk))

        with pytest.raises(StoreError, match=r"no space left on its disk .*--resume") as err:
            run_study(study, store=store, executor=InProcess(), batch_size=1,
                      progress=fill_after_first)
        assert "\n" not in str(err.value) and "batches finished so far are kept" in str(err.value)
        assert sorted(p.name for p in (store / "batches").iterdir()) == ["b000000.nc"]
        filler[0].unlink()
        again = run_study(study, store=store, resume=True, executor=InProcess())
        assert (again.computed_cases, again.reused_cases) == (3, 1)
        xr.testing.assert_identical(again.dataset, reference)


def test_a_full_disk_on_the_command_line_is_exit_2_with_the_reason(tmp_path, capsys):
    # caught: a store or output folder on a full disk ended in a traceback
    config = _config(tmp_path)
    with _tmpfs(tmp_path / "disk", "64k") as disk:
        _fill(disk, leave=8192)
        assert main(["sweep", "custom", "--config", str(config), "--store", str(disk / "store"),
                     "--out", str(tmp_path / "o"), "--workers", "1", "--quiet"]) == 2
        line = _error_line(capsys)
        assert "free" in line and str(disk / "store") in line
        assert not (disk / "store").exists()  # refused before anything was written
        (disk / "filler").unlink()
        _fill(disk, leave=0)
        assert main(["sweep", "custom", "--config", str(config), "--store",
                     str(tmp_path / "store"), "--out", str(disk / "o"), "--workers", "1",
                     "--quiet"]) == 2
        line = _error_line(capsys)
        assert "small.nc: no space left on its disk" in line
        assert [p.name for p in (disk / "o").iterdir()] == []  # no partial file


# -- 4b. A closed loop that will be slow says so before it starts -----------------------------

def test_a_very_high_supervisor_rate_is_warned_of_before_the_run(caplog):
    # caught: Sensors(sample_rate_hz=5e6) made a run about 1000 times slower, silently
    from ambcontact.control import Sensors, amb_phase_choosing, simulate_supervised

    case = presets.paper("fig4").with_solver(t_end=4e-4)
    with caplog.at_level(logging.WARNING, logger="ambcontact.control.closed_loop"):
        simulate_supervised(case, amb_phase_choosing())
        assert caplog.records == []
        simulate_supervised(case, amb_phase_choosing(), Sensors(sample_rate_hz=5e6))
    [record] = caplog.records
    assert "1000 times the default 5000 Hz" in record.getMessage()
    assert "2,000 samples" in record.getMessage()


def test_the_slow_rate_warning_is_one_line_for_the_command_line():
    # the command line prints sample_rate_warning() as one stderr line (cli/supervise.py)
    from ambcontact.control import Sensors
    from ambcontact.control.closed_loop import sample_rate_warning

    case = presets.paper("fig4").with_solver(t_end=0.7)
    text = sample_rate_warning(case, Sensors(sample_rate_hz=5e6))
    assert "\n" not in text and "3,500,000 samples" in text
    assert sample_rate_warning(case, Sensors(sample_rate_hz=5e4)) is None


# -- 5. Outputs stay where they belong --------------------------------------------------------

@pytest.mark.parametrize("name", ["../x", "/tmp/x", "a/b", "..", ".hidden", "", "a\\b",
                                  "-rf", "x" * 101, "a\nb"])
def test_a_study_name_cannot_leave_its_output_folder(name):
    with pytest.raises(ParameterError, match="plain file name"):
        Study(name, BASE, Grid({"kick.speed": [0.0]}))


def test_a_study_file_with_a_path_for_a_name_is_refused(tmp_path, capsys):
    # caught: name = "../x" wrote x.nc and x.png beside the output folder
    config = _config(tmp_path, SMALL.replace('name = "small"', 'name = "../escaped"'))
    out = tmp_path / "deep" / "out"
    assert main(["sweep", "custom", "--config", str(config), "--out", str(out), "--quiet"]) == 2
    assert "plain file name" in _error_line(capsys)
    assert not list(tmp_path.rglob("escaped*"))


def test_a_resume_that_does_not_match_says_what_differs(finished_store, tmp_path,
                                                        monkeypatch):
    # caught: "holds a different study" without saying which part differs
    store = finished_store / "store"
    study = load_study(_config(tmp_path))

    def refusal(other: Study) -> str:
        with pytest.raises(StoreError) as err:
            run_study(other, store=store, resume=True, executor=InProcess())
        return str(err.value)

    text = refusal(Study("small", study.base.with_solver(t_end=0.03), study.space))
    assert "base.solver.t_end (0.02 in the store, 0.03 now)" in text
    text = refusal(Study("small", study.base, Grid({"kick.speed": [0.0, 0.1, 0.2, 0.4]})))
    assert 'space.axes["kick.speed"] ([0.0, 0.1, 0.2, 0.3] in the store, ' \
           '[0.0, 0.1, 0.2, 0.4] now)' in text
    text = refusal(Study("small", study.base, Grid({"kick.direction_deg": [0.0, 90.0, 180.0,
                                                                           270.0]})))
    assert 'space.axes["kick.speed"] only in the store' in text
    assert 'space.axes["kick.direction_deg"] not in the store' in text
    from ambcontact.sweep import study as study_module

    monkeypatch.setattr(study_module, "__version__", "99.0")
    assert "version (" in refusal(study) and '"99.0" now' in refusal(study)


# -- 6. A study stopped, or a worker lost, resumes to the same dataset ------------------------

#: Killed after four of its 18 batches (one worker), then resumed.
STUDY_FILE = """
name = "kill-test"
[base]
case = "fig5"
[base.solver]
t_end = 0.3
[grid]
"amb_force.amplitude" = {start = 0.0, stop = 600.0, num = 6}
"amb_force.phase_deg" = [0.0, 60.0, 120.0, 180.0, 240.0, 300.0]
"""
N_CASES = 36
BATCH = 2


def _sweep_command(config: Path, out: Path, *extra: str) -> list[str]:
    return [sys.executable, "-m", "ambcontact.cli", "sweep", "custom", "--config", str(config),
            "--out", str(out), "--workers", "1", "--batch-size", str(BATCH), "--quiet", *extra]


def _wait_for_batches(proc: subprocess.Popen, batches: Path, n: int) -> None:
    """Poll the store until ``n`` batch files are on disk; the study must still be running."""
    deadline = time.monotonic() + 120
    while (proc.poll() is None and time.monotonic() < deadline
           and len(list(batches.glob("b*.nc"))) < n):
        time.sleep(0.02)
    assert proc.poll() is None, "the study ended before it could be stopped"
    assert len(list(batches.glob("b*.nc"))) >= n, "no batch was written in 120 s"


def test_sigkilled_study_resumes_to_the_same_dataset(tmp_path):
    config = _config(tmp_path, STUDY_FILE)
    out = tmp_path / "out"
    batches = out / "store" / "batches"
    proc = subprocess.Popen(_sweep_command(config, out), start_new_session=True,
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    _wait_for_batches(proc, batches, 4)
    os.killpg(proc.pid, signal.SIGKILL)  # the coordinator and its workers, no clean-up
    proc.wait(timeout=30)
    before = {p.name: (p.stat().st_ino, p.stat().st_mtime_ns) for p in batches.glob("b*.nc")}
    assert 4 <= len(before) < N_CASES // BATCH

    done = subprocess.run(_sweep_command(config, out, "--resume", "--json"),
                          capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    info = json.loads(done.stdout)
    assert info["reused_cases"] == BATCH * len(before)
    assert info["computed_cases"] == N_CASES - BATCH * len(before)
    after = {p.name: (p.stat().st_ino, p.stat().st_mtime_ns) for p in batches.glob("b*.nc")}
    assert {k: after[k] for k in before} == before  # no stored batch was rewritten
    assert len(after) == N_CASES // BATCH

    reference = run_study(load_study(config), executor=InProcess()).dataset
    with xr.open_dataset(out / "kill-test.nc") as resumed:
        xr.testing.assert_identical(resumed.load(), reference)


def _kill_worker_once(base, values):
    """Builder that SIGKILLs its worker process the first time it sees phase 180."""
    marker = Path(os.environ["AMBCONTACT_TEST_MARKER"])
    if values["amb_force.phase_deg"] == 180.0 and not marker.exists():
        marker.write_text(str(os.getpid()))
        os.kill(os.getpid(), signal.SIGKILL)
    return with_parameters(base, values)


def test_a_killed_local_worker_is_replaced(tmp_path, monkeypatch):
    monkeypatch.setenv("AMBCONTACT_TEST_MARKER", str(tmp_path / "killed"))
    grid = Grid({"amb_force.amplitude": [0.0, 300.0, 600.0],
                 "amb_force.phase_deg": [0.0, 180.0]})
    base = presets.paper("fig5").with_solver(t_end=0.25)
    study = Study("kill-worker", base, grid, builder=_kill_worker_once)
    run = run_study(study, executor=LocalProcesses(2), batch_size=1)
    assert (tmp_path / "killed").exists()
    assert run.status_counts() == {"success": 6}
    plain = Study("kill-worker", base, grid)
    xr.testing.assert_equal(run.dataset, run_study(plain, executor=InProcess()).dataset)


def test_ctrl_c_keeps_finished_batches_and_says_how_to_resume(tmp_path):
    # caught: a study interrupted from the terminal lost its finished batches or ended in a
    # traceback. The signal comes as soon as the first batch is on disk, and the study is far
    # too long to have finished by then (it once finished first, and the test failed).
    out = tmp_path / "out"
    batches = out / "store" / "batches"
    proc = subprocess.Popen(_sweep_command(_config(tmp_path, LONG), out, "--workers", "2"),
                            start_new_session=True, stdout=subprocess.DEVNULL,
                            stderr=subprocess.PIPE, text=True)
    try:
        _wait_for_batches(proc, batches, 1)
        os.killpg(proc.pid, signal.SIGINT)  # what a terminal sends to the whole group on Ctrl-C
        _, err = proc.communicate(timeout=60)
    finally:
        with contextlib.suppress(ProcessLookupError):
            os.killpg(proc.pid, signal.SIGKILL)
    assert proc.returncode == 130, err
    assert "--resume" in err and "Traceback" not in err
    assert 1 <= len(list(batches.glob("b*.nc"))) < LONG_CASES // BATCH
