"""A bounded fuzz of signals: commands stopped at random moments stop cleanly.

Each trial starts a real command (``sweep``, ``supervise run``, ``simulate``,
``drop`` and ``coastdown``) in a folder
that holds an earlier run's files, waits until the command handles SIGTERM
(its ``/proc`` signal mask says so), then a random time, and sends SIGINT
(to its process group, as a terminal does) or SIGTERM (to it, as ``kill``
does, or to its group, as a process manager does). The times and signals
come from a seeded generator, so a failure is repeated by its test id.

Reference, for each trial: exit status 130 after SIGINT and 143 after
SIGTERM (0 if the command finished first; killed by the signal itself, with
nothing said, only once it had written its whole set and was exiting), one
line on stderr,
``ambcontact: interrupted`` or ``ambcontact: terminated`` (with a study's
resume hint), no traceback; no temporary file or staging folder left (the
naming of ``ambcontact.files.atomic``); the earlier run's files byte for byte,
or a whole new set, never a mix.

About 60 s on two cores as it stands. ``AMBCONTACT_SIGNAL_FUZZ_TRIALS=N``
runs N trials of each command (default 2; 1 of each compiled run), and
``AMBCONTACT_SIGNAL_FUZZ_SEED`` draws another set of moments.
"""

from __future__ import annotations

import os
import random
import signal
import subprocess
import sys
import time
from dataclasses import dataclass
from pathlib import Path

import pytest

from ambcontact.files.atomic import TEMPORARY_NAME

pytestmark = [pytest.mark.slow,
              pytest.mark.skipif(not sys.platform.startswith("linux"), reason="reads /proc")]

SEED = os.environ.get("AMBCONTACT_SIGNAL_FUZZ_SEED", "2026-12-24")
TRIALS = int(os.environ.get("AMBCONTACT_SIGNAL_FUZZ_TRIALS", "0") or 0)

STUDY = """
name = "fuzz"
[base]
case = "fig5"
[base.solver]
t_end = 0.3
[grid]
"amb_force.amplitude" = {start = 0.0, stop = 600.0, num = 8}
"amb_force.phase_deg" = [0.0, 60.0, 120.0, 180.0, 240.0, 300.0]
"""


@dataclass(frozen=True)
class Command:
    """A command to stop: its arguments (``{dir}`` the trial's folder), the files of its result
    set in ``{dir}/out``, and how long after it is ready a signal may come (s)."""

    argv: tuple[str, ...]
    files: tuple[str, ...]
    latest: float
    trials: int = 2
    single_file: bool = False


COMMANDS = {
    "sweep": Command(("sweep", "custom", "--config", "{dir}/study.toml", "--out", "{dir}/out",
                      "--workers", "1", "--batch-size", "2", "--quiet"),
                     ("fuzz.nc", "fuzz.png", "summary.json"), latest=8.0),
    "supervise run": Command(("supervise", "run", "--quiet", "--out", "{dir}/out"),
                             ("orbits.png", "timeline.png", "results.nc", "timeline.nc",
                              "summary.json"), latest=8.0),
    "simulate": Command(("simulate", "--case", "fig4", "--t-end", "100", "--quiet", "--out",
                         "{dir}/out/run.nc"), ("run.nc",), latest=6.0, trials=1,
                        single_file=True),
    "drop": Command(("drop", "--t-end", "20", "--quiet", "--out", "{dir}/out"),
                    ("results.nc", "summary.json", "drop.png", "whirl.png", "report.html"),
                    latest=6.0, trials=1),
    "coastdown": Command(("coastdown", "--t-end", "600", "--quiet", "--out", "{dir}/out"),
                         ("coastdown.nc", "summary.json", "coastdown.png", "report.html"),
                         latest=6.0, trials=1),
}


def _trials() -> list:
    out = []
    for name, command in COMMANDS.items():
        for trial in range(TRIALS or command.trials):
            out.append(pytest.param(name, trial, id=f"{name}-{trial}"))
    return out


def _handles_sigterm(pid: int) -> bool:
    """Whether process ``pid`` has its own SIGTERM handler (``/proc/PID/status``, SigCgt)."""
    try:
        status = Path(f"/proc/{pid}/status").read_text()
    except OSError:
        return False
    caught = next(int(line.split()[1], 16) for line in status.splitlines()
                  if line.startswith("SigCgt:"))
    return bool(caught >> (signal.SIGTERM - 1) & 1)


def _earlier_set(out: Path, files: tuple[str, ...]) -> dict[str, bytes]:
    """Files standing for an earlier run's set in ``out``; their bytes."""
    out.mkdir(parents=True)
    earlier = {name: f"an earlier run's {name}\n".encode() for name in files}
    for name, data in earlier.items():
        (out / name).write_bytes(data)
    return earlier


def _check_set(out: Path, earlier: dict[str, bytes]) -> bool:
    """The earlier set byte for byte, or a whole new one: never some of each. Whether it was
    the earlier one."""
    now = {name: (out / name).read_bytes() if (out / name).is_file() else None
           for name in earlier}
    kept = [name for name in earlier if now[name] == earlier[name]]
    assert kept in ([], list(earlier)), f"a mixed set: kept {kept} of {list(earlier)}"
    if not kept:
        assert all(data for data in now.values()), f"a set with files missing: {now.keys()}"
    return bool(kept)


def _stop(proc: subprocess.Popen, rng: random.Random, latest: float) -> signal.Signals:
    """Wait for ``proc`` to handle SIGTERM, then a random time; send a random stop signal."""
    deadline = time.monotonic() + 120
    while not _handles_sigterm(proc.pid):
        assert proc.poll() is None and time.monotonic() < deadline, "never got ready"
        time.sleep(0.01)
    time.sleep(rng.uniform(0.0, latest))
    sig = rng.choice([signal.SIGINT, signal.SIGTERM])
    to_group = sig == signal.SIGINT or rng.random() < 0.5
    if proc.poll() is None:
        (os.killpg if to_group else os.kill)(proc.pid, sig)
    return sig


@pytest.mark.parametrize(("name", "trial"), _trials())
def test_a_command_stopped_at_a_random_moment_stops_cleanly(tmp_path, name, trial):
    command = COMMANDS[name]
    rng = random.Random(f"{SEED}/{name}/{trial}")
    (tmp_path / "study.toml").write_text(STUDY)
    out = tmp_path / "out"
    earlier = _earlier_set(out, command.files)
    argv = [a.format(dir=tmp_path) for a in command.argv]
    proc = subprocess.Popen([sys.executable, "-m", "ambcontact.cli", *argv], text=True,
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                            start_new_session=True)
    try:
        sig = _stop(proc, rng, command.latest)
        _, err = proc.communicate(timeout=180)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()
    code = proc.returncode
    left = [p for p in tmp_path.rglob(".*") if TEMPORARY_NAME.fullmatch(p.name)]
    assert left == [], f"temporary files left: {left}"
    kept = _check_set(out, earlier)
    assert "Traceback" not in err
    if code == -sig:
        # the signal's own action: the command had finished, handlers restored, and the
        # interpreter was exiting (a shell reports 128 + signal, as for a handled stop)
        assert err == "" and not kept, f"killed by {sig.name} before it finished: {err[-3000:]}"
    elif code != 0:  # 0: it finished before the signal came
        word = "interrupted" if sig == signal.SIGINT else "terminated"
        assert code == 128 + sig, f"exit status {code} after {sig.name}: {err[-3000:]}"
        lines = err.strip().splitlines()
        assert len(lines) == 1 and lines[0].startswith(f"ambcontact: {word}"), err[-3000:]
