"""A Dask scheduler and workers on 127.0.0.1, each its own process, for the tests that need one."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path


def start(module: str, *args: str) -> subprocess.Popen:
    """``python -m distributed.cli.MODULE ARGS`` in its own session, quiet."""
    return subprocess.Popen([sys.executable, "-m", f"distributed.cli.{module}", *args],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                            start_new_session=True)


def start_scheduler(folder: Path) -> tuple[subprocess.Popen, str]:
    """A scheduler on a free port and its address, once its scheduler file holds it.

    The scheduler creates its file before it writes it: a read between the
    two found it empty, so the file is read until it parses.
    """
    scheduler_file = folder / "scheduler.json"
    proc = start("dask_scheduler", "--host", "127.0.0.1", "--port", "0", "--no-dashboard",
                 "--scheduler-file", str(scheduler_file))
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline and proc.poll() is None:
        try:
            return proc, json.loads(scheduler_file.read_text())["address"]
        except (FileNotFoundError, json.JSONDecodeError, KeyError):
            time.sleep(0.1)
    stop(proc)
    raise RuntimeError(f"the Dask scheduler wrote no address to {scheduler_file}")


def stop(proc: subprocess.Popen) -> None:
    """Kill ``proc``'s session and wait for it."""
    if proc.poll() is None:
        os.killpg(proc.pid, signal.SIGKILL)
    proc.wait(timeout=30)


class LoopbackCluster:
    """A scheduler and ``n`` single-threaded workers, each its own process, on 127.0.0.1."""

    def __init__(self, folder: Path, n: int):
        import distributed

        self.scheduler, self.address = start_scheduler(folder)
        self.workers = [start("dask_worker", self.address, "--host", "127.0.0.1",
                              "--nthreads", "1", "--no-nanny", "--no-dashboard",
                              "--memory-limit", "0") for _ in range(n)]
        with distributed.Client(self.address, timeout=30) as client:
            client.wait_for_workers(n, timeout=60)

    def close(self) -> None:
        for proc in [*self.workers, self.scheduler]:
            stop(proc)
