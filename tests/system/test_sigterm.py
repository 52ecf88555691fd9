"""SIGTERM is handled as Ctrl-C is, and no temporary file outlives its writer.

Each test states the fault it would have caught. References: exit status 143
(128 + SIGTERM) with the one line ``ambcontact: terminated`` (Ctrl-C: 130 and
``ambcontact: interrupted``), as a shell reports a program that a signal
stopped; the folder listing for temporary files (``.NAME.PID-TOKEN.tmp*``,
``ambcontact.files.atomic``). The commands run as real processes and get
real signals.
"""

from __future__ import annotations

import contextlib
import io
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from ambcontact.cli import commands as cli
from ambcontact.cli.signals import EXIT_TERMINATED, Interrupt, Terminated, handled_signals
from ambcontact.files.atomic import TEMPORARY_NAME, remove_stale_temporaries, writer_is_gone
from ambcontact.files.interrupts import interrupt_deferred
from ambcontact.files.output_paths import check_output_folder

from ..helpers.cli import SLOW_WRITER

pytestmark = pytest.mark.skipif(not sys.platform.startswith("linux"), reason="POSIX signals, "
                                "/proc")

STUDY = """
name = "term"
[base]
case = "fig5"
[base.solver]
t_end = 0.3
[grid]
"amb_force.amplitude" = {start = 0.0, stop = 600.0, num = 30}
"amb_force.phase_deg" = [0.0, 60.0, 120.0, 180.0, 240.0, 300.0]
"""


def temporaries(folder: Path) -> list[Path]:
    """Every temporary file or staging folder (of files.atomic's naming) under ``folder``."""
    return [p for p in folder.rglob(".*") if TEMPORARY_NAME.fullmatch(p.name)]


def stopped_line(err: str, word: str) -> str:
    """The one line a stopped command prints, checked: ``ambcontact: WORD...``, no traceback."""
    lines = err.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in err, err[-3000:]
    assert lines[0].startswith(f"ambcontact: {word}"), lines
    return lines[0]


def dead_pid() -> int:
    """The id of a process that has ended."""
    proc = subprocess.Popen([sys.executable, "-c", "pass"])
    proc.wait()
    return proc.pid


def test_sigterm_raises_terminated_in_the_main_thread_and_is_held_back_like_ctrl_c():
    # caught: SIGTERM's default action ended the process with no clean-up at all; a
    # SIGTERM inside a NetCDF write must wait for the write, as Ctrl-C does
    before = signal.getsignal(signal.SIGTERM)
    with handled_signals():
        with pytest.raises(Terminated):
            os.kill(os.getpid(), signal.SIGTERM)
            time.sleep(5)
        finished = []
        with pytest.raises(Terminated):
            with interrupt_deferred():
                os.kill(os.getpid(), signal.SIGTERM)
                time.sleep(0.2)
                finished.append(True)
        assert finished == [True]
        with pytest.raises(KeyboardInterrupt) as ctrl_c:
            os.kill(os.getpid(), signal.SIGINT)
            time.sleep(5)
        assert not isinstance(ctrl_c.value, Terminated)
    assert signal.getsignal(signal.SIGTERM) == before


def test_main_says_terminated_and_exits_143(monkeypatch):
    def terminated(args):
        os.kill(os.getpid(), signal.SIGTERM)
        time.sleep(5)

    monkeypatch.setattr(cli, "_run_preset", terminated)
    err = io.StringIO()
    with contextlib.redirect_stderr(err):
        assert cli.main(["preset"]) == EXIT_TERMINATED == 143
    assert err.getvalue() == "ambcontact: terminated\n"


def test_ctrl_c_raises_a_keyboard_interrupt_of_its_own_class():
    # caught: a SIGINT while scipy's compiled modules initialised ended the command by
    # SIGINT (exit status -2) after it had said "ambcontact: interrupted" and returned 130:
    # CPython marks a process that a KeyboardInterrupt of exactly that class left in an
    # import chain (the signal fuzz, in CI; 5 of 24 early stops, measured)
    with handled_signals():
        with pytest.raises(KeyboardInterrupt) as stop:
            os.kill(os.getpid(), signal.SIGINT)
            time.sleep(5)
    assert type(stop.value) is Interrupt and type(stop.value) is not KeyboardInterrupt
    assert cli.stop_message(stop.value) == ("interrupted", 130)


def test_a_stop_while_an_extension_module_initialises_is_a_stop(monkeypatch):
    # caught: SIGTERM inside the import of scipy's compiled HiGHS module came out as
    # "ImportError: initialization failed", raised from Terminated, and a traceback
    def importing(args):
        try:
            os.kill(os.getpid(), signal.SIGTERM)
            time.sleep(5)
        except Terminated as stop:
            raise ImportError("initialization failed") from stop

    monkeypatch.setattr(cli, "_run_preset", importing)
    err = io.StringIO()
    with contextlib.redirect_stderr(err):
        assert cli.main(["preset"]) == EXIT_TERMINATED
    assert err.getvalue() == "ambcontact: terminated\n"

    def broken(args):
        raise ImportError("no module named nothing")

    monkeypatch.setattr(cli, "_run_preset", broken)
    with pytest.raises(ImportError, match="nothing"):      # no stop behind it: raised
        cli.main(["preset"])


@pytest.mark.parametrize("whom", ["process", "group"])
def test_sigterm_stops_a_study_as_ctrl_c_does(tmp_path, whom):
    # caught: `kill PID` (or a process manager stopping the group) ended a study with exit
    # 143, no word, and no hint that --resume continues it
    config = tmp_path / "study.toml"
    config.write_text(STUDY)
    out = tmp_path / "out"
    batches = out / "store" / "batches"
    proc = subprocess.Popen([sys.executable, "-m", "ambcontact.cli", "sweep", "custom",
                             "--config", str(config), "--out", str(out), "--workers", "1",
                             "--batch-size", "2", "--quiet"], start_new_session=True,
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and len(list(batches.glob("b*.nc"))) < 2:
        time.sleep(0.05)
    (os.kill if whom == "process" else os.killpg)(proc.pid, signal.SIGTERM)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 143, err[-3000:]
    line = stopped_line(err, "terminated")
    assert f"finished batches are kept in {out / 'store'}" in line and "--resume" in line
    assert 2 <= len(list(batches.glob("b*.nc"))) < 90
    assert temporaries(tmp_path) == []


def _slow_write(argv: list[str]) -> subprocess.CompletedProcess:
    """Run ``argv`` with :data:`SLOW_WRITER`; SIGTERM it while it writes its first file."""
    proc = subprocess.Popen([sys.executable, "-c", SLOW_WRITER, *argv], text=True,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    line = proc.stdout.readline()
    assert line.startswith("written "), (line, proc.stderr.read()[-3000:] if proc.poll() else "")
    assert Path(line.split(" ", 1)[1].strip()).exists()  # the temporary file, being written
    proc.send_signal(signal.SIGTERM)
    out, err = proc.communicate(timeout=60)
    return subprocess.CompletedProcess(argv, proc.returncode, line + out, err)


def test_sigterm_inside_a_results_write_finishes_the_file_and_leaves_no_temporary(tmp_path):
    # caught: a SIGTERM while `simulate --out` wrote left its hidden .run.PID-TOKEN.tmp.nc
    # for ever (and ended the process at once, with no message)
    done = _slow_write(["simulate", "--case", "fig3", "--t-end", "0.05", "--quiet",
                        "--out", str(tmp_path / "run.nc")])
    assert done.returncode == 143
    stopped_line(done.stderr, "terminated")
    assert temporaries(tmp_path) == []
    assert [p.name for p in tmp_path.iterdir()] == ["run.nc"]  # the write was let finish


def test_temporary_files_of_writers_that_are_gone_are_removed_and_others_kept(tmp_path):
    # caught: a writer killed outright (SIGKILL) left its temporary files for ever
    gone, alive = dead_pid(), os.getpid()
    stale = tmp_path / f".results.{gone}-0123abcd.tmp.nc"
    staging = tmp_path / f".set.{gone}-89abcdef.tmp"
    busy = tmp_path / f".summary.{alive}-00ff00ff.tmp.json"  # this process: still at work
    reused = tmp_path / f".drop.{alive}-11111111.tmp.png"  # our id, but older than us
    mine = tmp_path / ".notes"  # not ours to touch
    for path in (stale, busy, reused, mine):
        path.write_text("x")
    staging.mkdir()
    (staging / "results.nc").write_text("x")
    os.utime(reused, (1e9, 1e9))  # 2001: before this process started
    assert [writer_is_gone(p) for p in (stale, staging, busy, reused, mine)] == [
        True, True, False, True, False]
    check_output_folder(tmp_path, "--out")
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted([busy.name, mine.name])
    assert remove_stale_temporaries(tmp_path) == []


def test_the_next_run_removes_a_killed_runs_temporary_file(tmp_path):
    # caught: nothing ever removed what a SIGKILLed `simulate --out` left behind
    stale = tmp_path / f".run.{dead_pid()}-0123abcd.tmp.nc"
    stale.write_bytes(b"\0" * 1000)
    err = io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
        code = cli.main(["simulate", "--case", "fig3", "--t-end", "0.01", "--quiet", "--out",
                         str(tmp_path / "run.nc")])
    assert code == 0, err.getvalue()
    assert [p.name for p in tmp_path.iterdir()] == ["run.nc"]
