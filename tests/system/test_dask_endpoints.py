"""``--scheduler`` at addresses that are not Dask, and a scheduler lost during a study.

Each test states the fault it would have caught. The servers are this test's
own, on loopback: a web server (``http.server``), a TCP server that accepts
and never answers, one that answers with random bytes, and a real Dask
scheduler with a worker (separate processes, as in tests/system/test_sweep_dask.py).
The commands run as real processes with a time limit, so that a hang fails
the test instead of stopping the suite. Reference: exit code 2 with one
``ambcontact: error:`` line that says what the endpoint is or is not, within
the timeout given.
"""

from __future__ import annotations

import http.server
import os
import signal
import socket
import socketserver
import subprocess
import sys
import threading
import time
from collections.abc import Iterator
from pathlib import Path

import pytest
import xarray as xr

from ambcontact.sweep.endpoints import scheduler_problem

from ..helpers.dask_cluster import LoopbackCluster

distributed = pytest.importorskip("distributed")

TIMEOUT = 3  # --scheduler-timeout of the tests (s)


class _Silent(socketserver.BaseRequestHandler):
    def handle(self) -> None:
        time.sleep(30)  # accepts, and never says a word


class _Junk(socketserver.BaseRequestHandler):
    def handle(self) -> None:
        self.request.sendall(os.urandom(64))
        time.sleep(30)


def _serve(server: socketserver.TCPServer) -> Iterator[str]:
    server.daemon_threads = True
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    try:
        yield f"tcp://127.0.0.1:{server.server_address[1]}"
    finally:
        server.shutdown()
        server.server_close()


@pytest.fixture(params=["web server", "silent", "junk"])
def not_dask(request) -> Iterator[tuple[str, str]]:
    """``(kind, address)`` of a loopback server that is no Dask scheduler."""
    handler = {"web server": http.server.SimpleHTTPRequestHandler, "silent": _Silent,
               "junk": _Junk}[request.param]
    server = socketserver.ThreadingTCPServer(("127.0.0.1", 0), handler)
    yield from ((request.param, address) for address in _serve(server))


def _sweep(tmp_path: Path, address: str, *extra: str) -> list[str]:
    return [sys.executable, "-m", "ambcontact.cli", "sweep", "basin", "--n", "2", "--t-end",
            "0.05", "--out", str(tmp_path / "out"), "--quiet", "--scheduler", address, *extra]


def _one_error(err: str) -> str:
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("ambcontact: error: "), err[-3000:]
    return lines[0]


def test_an_endpoint_that_is_not_dask_is_named_within_the_timeout(tmp_path, not_dask):
    # caught: pointed at a web server or a silent TCP server, --scheduler hung with no
    # output whatever --scheduler-timeout said; random bytes ended in "not enough memory
    # ... make the run or study smaller" (a huge allocation inside distributed)
    kind, address = not_dask
    clock = time.monotonic()
    done = subprocess.run(_sweep(tmp_path, address, "--scheduler-timeout", str(TIMEOUT)),
                          capture_output=True, text=True, timeout=60)
    took = time.monotonic() - clock
    assert done.returncode == 2
    line = _one_error(done.stderr)
    assert f"cannot reach the Dask scheduler at {address}: " in line
    assert "is not a Dask scheduler" in line and "memory" not in line
    words = "which is no Dask greeting" if kind == "junk" else (
        f"accepted the connection but said nothing within {TIMEOUT} s")
    assert words in line
    assert took < 30  # the interpreter's start and imports, and at most the timeout
    assert not (tmp_path / "out").exists()


def test_nothing_listening_is_said_at_once():
    clock = time.monotonic()
    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        free = sock.getsockname()[1]
    assert scheduler_problem(f"tcp://127.0.0.1:{free}", 5.0) == (
        "nothing listens there (connection refused)")
    assert time.monotonic() - clock < 2


@pytest.fixture
def cluster(tmp_path):
    c = LoopbackCluster(tmp_path, 1)
    yield c
    c.close()


def test_a_real_scheduler_passes_the_check(cluster):
    assert scheduler_problem(cluster.address, 5.0) == ""


def test_a_scheduler_killed_during_a_study_is_named_not_the_disk(cluster, tmp_path):
    # caught: killing the scheduler mid-study blamed the disk ("cannot write .../b000007.nc:
    # Timed out trying to connect": xarray took its NetCDF lock from the scheduler), or
    # recorded every case left as lost with its worker
    batches = tmp_path / "out" / "store" / "batches"
    proc = subprocess.Popen([sys.executable, "-m", "ambcontact.cli", "sweep", "basin", "--n",
                             "32", "--t-end", "1.0", "--batch-size", "1", "--out",
                             str(tmp_path / "out"), "--quiet", "--scheduler", cluster.address,
                             "--scheduler-timeout", str(TIMEOUT)],
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 180
    while time.monotonic() < deadline and len(list(batches.glob("b*.nc"))) < 3:
        assert proc.poll() is None, proc.communicate()[1][-3000:]
        time.sleep(0.05)
    os.killpg(cluster.scheduler.pid, signal.SIGKILL)
    clock = time.monotonic()
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == 2
    line = _one_error(err)
    assert f"lost the Dask scheduler at {cluster.address} during the study" in line
    assert "cannot write" not in line and "--resume" in line
    assert time.monotonic() - clock < 3 * TIMEOUT + 5
    for batch in batches.glob("b*.nc"):  # no case left was recorded as lost with a worker
        with xr.open_dataset(batch) as ds:
            assert set(ds["status"].values.astype(str)) == {"success"}
