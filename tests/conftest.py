"""Shared fixtures (paper cases simulated once per session), the layers' markers, the workers.

Each test is marked by the folder it lives in (``docs/testing.md``): ``unit``
(``tests/unit/``, and the doctests of the package and the README), ``validation``
(``tests/validation/``: literature, golden values, cross-checks) or ``system``
(``tests/system/``: the command line, faults, Dask, the browser); ``slow`` marks long ones
in any layer. ``python -m pytest -m unit`` runs one layer.

The tests run on pytest-xdist's workers (``-n auto`` in pyproject.toml, at most
:data:`MAX_WORKERS`); before the workers start, the controlling process fills numba's
cache once (:mod:`tests.helpers.warm_up`).
"""

from __future__ import annotations

import functools
import os
import warnings
from pathlib import Path

import matplotlib
import pytest

from ambcontact import presets, simulate

from .helpers import warm_up

matplotlib.use("Agg")

TESTS = Path(__file__).resolve().parent
LAYERS = ("unit", "validation", "system")
#: The files that take longest, longest first (seconds on one of two busy workers, measured
#: 2026-12-24): they start first, so that none is left running alone at the end of a run.
#: A file that is not listed runs after these, in the order collected.
RUN_FIRST = (
    "system/test_numba_cache.py",                        # 69: recompiles the kernels
    "validation/literature/test_ross_rig_against_ross.py",  # 56: ROSS's own modal analyses
    "system/test_faults_sweep.py",                       # 50
    "system/test_cli.py",                                # 48
    "system/test_cli_sweep.py",                          # 44
    "system/test_fuzz_commands.py",                      # 43
    "system/test_faults_cli.py",                         # 40
    "system/test_fuzz.py",                               # 36
    "system/test_sweep_dask.py",                         # 25
    "validation/test_crosscheck.py",                     # 22
    "unit/test_drop.py",                                 # 19
    "unit/test_ross_rig_preset.py",                      # 18
    "system/test_cli_machine_simulate.py",               # 17
    "unit/test_sweep_drop.py",                           # 16
    "system/test_cli_drop.py",                           # 13
    "system/test_cli_supervise.py",                      # 11
)
#: ``-n auto`` uses this machine's cores, up to this many workers (each holds up to 2 GB
#: and the tests start processes of their own); PYTEST_XDIST_AUTO_NUM_WORKERS overrides.
MAX_WORKERS = 4


@functools.cache
def paper_result(case: str):
    """The shipped preset's run of one paper case (cached across tests)."""
    return simulate(presets.paper(case))


@pytest.fixture(scope="session")
def paper():
    return paper_result


@pytest.fixture(scope="session")
def paper_job(tmp_path_factory) -> Path:
    """The folder ``ambcontact paper --out DIR`` wrote (run once a session; do not modify)."""
    from ambcontact.cli import main

    out = tmp_path_factory.mktemp("paper")
    assert main(["paper", "--out", str(out), "--quiet"]) == 0
    return out


def _layer(item: pytest.Item) -> str | None:
    """The layer of a test: its folder under tests/, or ``unit`` for a doctest elsewhere."""
    path = Path(str(item.path)).resolve()
    if path.is_relative_to(TESTS):
        parts = path.relative_to(TESTS).parts
        if len(parts) > 1 and parts[0] in LAYERS:
            return parts[0]
    return "unit" if isinstance(item, pytest.DoctestItem) else None


def pytest_collection_modifyitems(config: pytest.Config, items: list[pytest.Item]) -> None:
    loose = set()
    for item in items:
        layer = _layer(item)
        if layer is None:
            loose.add(os.path.relpath(item.path, config.rootpath))
        else:
            item.add_marker(layer)
    first = {TESTS / name: rank for rank, name in enumerate(RUN_FIRST)}
    items.sort(key=lambda item: first.get(Path(str(item.path)).resolve(), len(first)))
    for path in sorted(loose):
        warnings.warn(pytest.PytestWarning(
            f"{path} is in no layer folder: move it to tests/unit, tests/validation or "
            "tests/system (docs/testing.md), where its tests get their layer's marker"),
            stacklevel=1)


def pytest_xdist_auto_num_workers(config: pytest.Config) -> int:
    if "PYTEST_XDIST_AUTO_NUM_WORKERS" in os.environ:
        return int(os.environ["PYTEST_XDIST_AUTO_NUM_WORKERS"])
    cores = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count()
    return max(1, min(cores or 1, MAX_WORKERS))


def pytest_sessionstart(session: pytest.Session) -> None:
    """Fill numba's cache in the controlling process, before xdist spawns its workers.

    xdist starts its workers in its own ``pytest_sessionstart``, which runs last; a worker
    has ``workerinput`` and skips this.
    """
    config = session.config
    if hasattr(config, "workerinput") or os.environ.get("PYTEST_XDIST_WORKER"):
        return
    if config.option.collectonly or warm_up.skipped():
        return
    reporter = config.pluginmanager.get_plugin("terminalreporter")
    say = reporter.write if reporter else lambda text, **_: None
    say(f"numba warm-up for the tests, compiling what the cache lacks "
        f"({warm_up.SKIP_VARIABLE}=1 skips it): ")
    result = warm_up.warm_up(cwd=config.rootpath)
    if reporter:
        reporter.write_line(result)
