"""Studies on a real Dask distributed cluster: a scheduler and worker processes on loopback.

The scheduler and workers are started here as separate processes (the
``dask scheduler`` / ``dask worker`` programs), not in this process.
Reference: the same study on local processes; the datasets must be equal.
"""

import json
import os
import signal

import pytest
import xarray as xr

from ambcontact import presets
from ambcontact.sweep import DaskCluster, Grid, LocalProcesses, Study, run_study

from ..helpers.dask_cluster import LoopbackCluster

distributed = pytest.importorskip("distributed")

BASE = presets.paper("fig5").with_solver(t_end=0.3)
GRID = Grid({"amb_force.amplitude": [0.0, 200.0, 400.0, 600.0],
             "amb_force.phase_deg": [0.0, 90.0, 180.0, 270.0]})


@pytest.fixture(scope="module")
def cluster(tmp_path_factory):
    """One cluster for the tests that leave it as they found it."""
    c = LoopbackCluster(tmp_path_factory.mktemp("cluster"), 2)
    yield c
    c.close()


@pytest.fixture
def cluster_to_break(tmp_path):
    """A cluster of its own for a test that kills one of its workers."""
    c = LoopbackCluster(tmp_path, 2)
    yield c
    c.close()


@pytest.fixture(scope="module")
def local_reference():
    return run_study(Study("dask", BASE, GRID), executor=LocalProcesses(2)).dataset


def test_dask_cluster_gives_the_local_dataset(cluster, local_reference):
    assert cluster.address.startswith("tcp://127.0.0.1:")
    executor = DaskCluster(cluster.address)
    try:
        run = run_study(Study("dask", BASE, GRID), executor=executor, batch_size=2)
    finally:
        executor.close()
    assert run.workers == 2 and run.executor == "dask"
    xr.testing.assert_identical(run.dataset, local_reference)


def test_a_killed_dask_worker_loses_no_case(cluster_to_break, local_reference):
    executor = DaskCluster(cluster_to_break.address)
    victim = cluster_to_break.workers[0]

    def kill_after_first_batch(done: int, total: int) -> None:
        if done > 0 and victim.poll() is None:
            os.kill(victim.pid, signal.SIGKILL)

    try:
        run = run_study(Study("dask", BASE, GRID), executor=executor, batch_size=1,
                        progress=kill_after_first_batch)
    finally:
        executor.close()
    assert victim.poll() is not None, "the worker was not killed during the study"
    assert run.status_counts() == {"success": GRID.n_cases}
    xr.testing.assert_identical(run.dataset, local_reference)


def test_unreachable_scheduler_is_a_clear_error():
    from ambcontact.sweep.executors import ExecutorError

    with pytest.raises(ExecutorError, match="cannot reach the Dask scheduler"):
        DaskCluster("tcp://127.0.0.1:9", timeout=2)


def test_command_line_runs_on_the_scheduler(cluster, tmp_path):
    from ambcontact.cli import main

    out = tmp_path / "out"
    code = main(["sweep", "recovery", "--amplitudes", "0:600:3", "--phases", "2",
                 "--t-end", "0.25", "--scheduler", cluster.address, "--out", str(out),
                 "--quiet", "--json"])
    assert code == 0
    info = json.loads((out / "summary.json").read_text())
    assert info["executor"] == "dask" and info["cases"] == 6
