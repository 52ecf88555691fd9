"""The work of one batch of cases, as run in a worker process (local or Dask).

A batch is a few dozen cases, so that the cost of shipping a task stays
small beside the simulations. Cases whose control inputs start after
``t = 0`` share the run up to that moment: each worker keeps the last few
:class:`~ambcontact.machine.scenario_run.Checkpoint` objects and continues every case
from its history's checkpoint (identical results, see
:mod:`ambcontact.engine.checkpoint`).
"""

from __future__ import annotations

import os
import time
import traceback
from collections import OrderedDict
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

from ..engine.checkpoint import history_of
from ..engine.model import Scenario
from ..errors import ParameterError
from ..machine.scenario_run import Checkpoint, checkpoint, simulate
from .outcomes import (
    STATUS_ERROR,
    STATUS_INVALID,
    ExtraOutcomes,
    Outcome,
    case_outcomes,
    failed_outcomes,
    with_extra,
)
from .parameters import with_parameters

#: Scenario builder: (base, parameter values) -> the case's scenario (a
#: :class:`~ambcontact.sweep.machines.MachineCase` in a machine study).
Builder = Callable[[Any, Mapping[str, Any]], Any]
#: A study's own way to run a case: (scenario, parameter values) -> outcomes.
Runner = Callable[[Any, Mapping[str, Any]], Mapping[str, Any]]

_CACHE_SIZE = 8
_checkpoints: OrderedDict[Scenario, Checkpoint] = OrderedDict()


@dataclass(frozen=True)
class BatchTask:
    """Cases ``cases`` of a study, with their parameter values.

    ``outcomes`` is the study's table of outcomes, which a case that did not
    run fills with missing values (None: the disk's
    :data:`~ambcontact.sweep.outcomes.OUTCOMES`).
    """

    index: int
    cases: tuple[int, ...]
    values: tuple[dict, ...]
    base: Any
    builder: Builder = with_parameters
    extra: ExtraOutcomes | None = None
    share_history: bool = True
    runner: Runner | None = None
    outcomes: Mapping[str, Outcome] | None = None


@dataclass(frozen=True)
class BatchResult:
    """Outcomes of every case of a batch, in the task's order."""

    index: int
    cases: tuple[int, ...]
    records: tuple[dict, ...]
    wall_time_s: float
    pid: int


def _start_for(scenario: Scenario) -> Checkpoint | None:
    history = history_of(scenario)
    if history is None:
        return None
    if history not in _checkpoints:
        _checkpoints[history] = checkpoint(history)
        while len(_checkpoints) > _CACHE_SIZE:
            _checkpoints.popitem(last=False)
    _checkpoints.move_to_end(history)
    return _checkpoints[history]


def run_case(task: BatchTask, values: Mapping[str, Any]) -> dict:
    """Outcomes of one case; a case that fails says so in its ``status``."""
    try:
        scenario = task.builder(task.base, values)
    except ParameterError as exc:
        return failed_outcomes(STATUS_INVALID, str(exc), task.outcomes)
    except Exception as exc:  # a custom builder's bug: recorded like a failed run
        return failed_outcomes(STATUS_ERROR, _describe(exc), task.outcomes)
    try:
        if task.runner is not None:
            if task.extra is None:
                return dict(task.runner(scenario, values))
            # a machine study's runner (Study refuses extras beside a runner of one's own)
            return dict(task.runner(scenario, values, extra=task.extra))
        start = _start_for(scenario) if task.share_history else None
        result = simulate(scenario, start=start)
        return with_extra(case_outcomes(result), task.extra, result)
    except Exception as exc:  # a failing case is recorded, never allowed to stop the study
        return failed_outcomes(STATUS_ERROR, _describe(exc), task.outcomes)


def _describe(exc: Exception) -> str:
    """``Type: message (file:line)`` of where an exception was raised."""
    last = traceback.extract_tb(exc.__traceback__)[-1]
    return f"{type(exc).__name__}: {exc} ({os.path.basename(last.filename)}:{last.lineno})"


def run_batch(task: BatchTask) -> BatchResult:
    """Run every case of ``task`` (the function shipped to workers)."""
    clock = time.perf_counter()
    records = tuple(run_case(task, v) for v in task.values)
    return BatchResult(task.index, task.cases, records, time.perf_counter() - clock, os.getpid())


_warm = False


def warm_up() -> None:
    """Load the compiled core (from the disk cache) before the first task arrives."""
    global _warm
    if _warm:
        return
    _warm = True
    from ..presets import paper

    simulate(paper("fig4").with_solver(t_end=1e-3))
    simulate(paper("fig1").with_solver(t_end=1e-3))
