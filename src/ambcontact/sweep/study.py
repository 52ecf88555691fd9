"""A parameter study: a base scenario, a space of cases, and the run that maps it.

:func:`run_study` splits the cases into batches, runs them on an executor
(local processes by default, or Dask), writes every finished batch to the
store as it arrives, and assembles a labelled :class:`xarray.Dataset`: one
variable per outcome (:data:`~ambcontact.sweep.outcomes.OUTCOMES`), the
parameters as coordinates. A resumed study computes only the missing
batches and gives the same dataset as an uninterrupted one.

The base may also be a whole machine, a
:class:`~ambcontact.sweep.machines.MachineCase`: its parameters are then the
machine file's paths (:mod:`.machine_parameters`), its cases run with
:func:`~ambcontact.machine.simulate_machine`, and its outcomes are those of
every TDB plane (:mod:`.machine_outcomes`); store, resume and executors are
the same.

>>> from ambcontact import presets
>>> study = Study("demo", presets.paper("fig3").with_solver(t_end=0.05),
...               Grid({"rotor.unbalance_force": [100.0, 425.0]}))
>>> from ambcontact.sweep import InProcess
>>> run = run_study(study, executor=InProcess())
>>> run.dataset["persistent_contact"].values.tolist(), run.computed_cases
([False, False], 2)
"""

from __future__ import annotations

import json
import logging
import math
import re
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import xarray as xr

from .._version import __version__
from ..engine.analysis import CONVENTIONS
from ..engine.model import Scenario
from ..errors import ParameterError
from ..files.serialize import scenario_to_dict
from .coastdowns import coastdown_outcome_table, run_coastdown_case
from .executors import LocalProcesses, Lost
from .limits import (
    ANNOUNCE_CASES,
    DEFAULT_MAX_BATCH,
    EXTRA_VALUES,
    Limits,
    batch_cases,
    check_batching,
    check_cases,
    check_disk,
    check_memory,
    default_batch_size,
    size_text,
)
from .machine_outcomes import CONVENTIONS as MACHINE_CONVENTIONS
from .machine_outcomes import machine_outcome_table
from .machine_parameters import check_machine_names, with_machine_parameters
from .machines import MachineCase, run_machine_case, warm_up_machine
from .outcomes import OUTCOMES, STATUS_LOST, Outcome, failed_outcomes
from .parameters import check_names, with_parameters
from .spaces import CaseList, Grid, RandomSample
from .store import StudyStore, has_manifest
from .worker import BatchResult, BatchTask, Builder, ExtraOutcomes, Runner, run_batch

log = logging.getLogger(__name__)

#: Largest default batch (kept under its old name; see :mod:`.limits`).
MAX_BATCH = DEFAULT_MAX_BATCH
#: What a study name may be: one plain file name (the study writes NAME.nc and NAME.png).
_NAME = re.compile(r"\w[\w.+-]{0,99}")


@dataclass(frozen=True, eq=False)
class Study:
    """What to run: a base scenario varied over a space of parameter values.

    Parameters
    ----------
    name : str
        Short name, kept in the dataset's attributes and used for the files of
        the command line (``NAME.nc``, ``NAME.png``): a plain file name of
        letters, digits and ``_ . + -``, not starting with ``.``, ``+`` or ``-``
        (see :func:`check_name`).
    base : Scenario or MachineCase
        The scenario every case starts from, or a whole machine and its run
        (:class:`~ambcontact.sweep.machines.MachineCase`).
    space : Grid, CaseList or RandomSample
        The cases.
    builder : callable
        ``builder(base, values) -> Scenario`` for one case; the default sets
        parameters by name (:func:`~ambcontact.sweep.parameters.with_parameters`;
        for a machine, :func:`~ambcontact.sweep.machine_parameters.with_machine_parameters`).
        Must be a module-level function (it is sent to worker processes).
    extra_outcomes : callable, optional
        ``extra_outcomes(result) -> {name: number}``: more variables per
        case, from its :class:`~ambcontact.engine.result.Result`, a machine's
        :class:`~ambcontact.machine.MachineResult` or a coast-down's result
        (module-level function; not beside a ``runner`` of one's own).
    runner : callable, optional
        ``runner(scenario, values) -> {outcome: value}`` in place of
        :func:`~ambcontact.machine.scenario_run.simulate` and the standard outcomes (e.g. a
        closed-loop run); outcomes it leaves out are recorded as missing. A
        machine study's default is
        :func:`~ambcontact.sweep.machines.run_machine_case`.
    attrs : dict
        More attributes for the dataset (e.g. the theory overlay's inputs).
    """

    name: str
    base: Scenario | MachineCase
    space: Grid | CaseList | RandomSample
    builder: Builder = with_parameters
    extra_outcomes: ExtraOutcomes | None = None
    attrs: dict = field(default_factory=dict)
    runner: Runner | None = None

    def __post_init__(self) -> None:
        check_name(self.name)
        if self.extra_outcomes is not None and self.runner is not None:
            # a runner of one's own makes every outcome: extras would go unasked for
            raise ParameterError("extra_outcomes", _qualname(self.extra_outcomes),
                                 "None beside a runner of the study's own (the runner "
                                 "returns every outcome it keeps)")
        if not isinstance(self.space, (Grid, CaseList, RandomSample)):
            raise ParameterError("space", type(self.space).__name__,
                                 "a Grid, CaseList or RandomSample")
        if isinstance(self.base, MachineCase):
            self._machine_defaults()
        elif not isinstance(self.base, Scenario):
            raise ParameterError("base", type(self.base).__name__, "a Scenario or a MachineCase")
        elif self.builder is with_parameters:
            check_names(self.base, self.space.names)

    def _machine_defaults(self) -> None:
        """A machine study's own builder and runner, unless others are given."""
        if self.builder is with_parameters:
            object.__setattr__(self, "builder", with_machine_parameters)
        if self.runner is None:
            object.__setattr__(self, "runner", run_coastdown_case
                               if self.base.command == "coastdown" else run_machine_case)
        if self.builder is with_machine_parameters:
            check_machine_names(self.base, self.space.names)

    @property
    def is_machine(self) -> bool:
        """Whether the study varies a whole machine (its base is a MachineCase)."""
        return isinstance(self.base, MachineCase)

    @property
    def outcomes(self) -> dict[str, Outcome]:
        """The outcome variables of every case, in dataset order."""
        if not self.is_machine:
            return OUTCOMES
        if self.base.command == "coastdown":
            return coastdown_outcome_table(self.base.machine)
        return machine_outcome_table(self.base.machine)

    @property
    def n_cases(self) -> int:
        return self.space.n_cases

    @property
    def n_values(self) -> int:
        """Values kept per case: the outcomes, the parameters, and room for a runner's own."""
        own = (self.runner not in (None, run_machine_case, run_coastdown_case)
               or self.extra_outcomes is not None)
        return len(self.outcomes) + len(self.space.names) + (EXTRA_VALUES if own else 0)

    def scenario(self, index: int) -> Scenario | MachineCase:
        """The scenario of case ``index`` (raises ParameterError if it is invalid)."""
        return self.builder(self.base, self.space.case(index))

    def base_dict(self) -> dict:
        """The base as plain tables: a scenario file's, or a machine file's."""
        return self.base.to_dict() if self.is_machine else scenario_to_dict(self.base)

    def identity(self) -> dict:
        """Everything that decides the results (what a store is checked against)."""
        return {"name": self.name, "base": self.base_dict(),
                "space": self.space.to_dict(), "builder": _qualname(self.builder),
                "extra_outcomes": _qualname(self.extra_outcomes),
                "runner": _qualname(self.runner), "version": __version__}


def check_name(name: Any) -> str:
    """``name`` if it can name a study; a :class:`ParameterError` otherwise.

    A study's files are ``NAME.nc`` and ``NAME.png`` in its output folder,
    so the name must be one plain file name: no folder part (``a/b``,
    ``../x``, ``/tmp/x``), nothing hidden.

    >>> check_name("recovery-amb")
    'recovery-amb'
    >>> check_name("../x")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    ambcontact.errors.ParameterError: name = '../x': must be a plain file name ...
    """
    if not isinstance(name, str) or _NAME.fullmatch(name) is None:
        raise ParameterError("name", name, "a plain file name (letters, digits and _ . + -, "
                             "not starting with . + or -, at most 100 characters): the study "
                             "writes NAME.nc and NAME.png inside its output folder")
    return name


def _qualname(fn: Callable | None) -> str | None:
    return None if fn is None else f"{fn.__module__}.{fn.__qualname__}"


@dataclass(frozen=True, eq=False)
class StudyRun:
    """The outcome of :func:`run_study`.

    Attributes
    ----------
    dataset : xarray.Dataset
        One variable per outcome over the study's dimensions.
    computed_cases, reused_cases : int
        Cases computed in this call, and read back from the store.
    wall_time_s : float
    workers : int
    executor : str
    """

    dataset: xr.Dataset
    computed_cases: int
    reused_cases: int
    wall_time_s: float
    workers: int
    executor: str

    def status_counts(self) -> dict[str, int]:
        """How many cases ended with each status."""
        values, counts = np.unique(self.dataset["status"].values.ravel().astype(str),
                                   return_counts=True)
        return {str(v): int(c) for v, c in zip(values, counts, strict=True)}

    def summary(self) -> dict:
        """Counts and timing, for the command line's JSON and end-of-run lines."""
        ds = self.dataset
        total = self.computed_cases + self.reused_cases
        rate = self.computed_cases / self.wall_time_s if self.wall_time_s > 0 else math.nan
        out = {"study": ds.attrs.get("study"), "cases": total,
               "computed_cases": self.computed_cases, "reused_cases": self.reused_cases,
               "status": self.status_counts(), **_contact_counts(ds),
               "wall_time_s": self.wall_time_s, "cases_per_s": rate,
               "workers": self.workers, "executor": self.executor}
        return out


def _contact_counts(ds: xr.Dataset) -> dict:
    """How many cases end in contact (and recover): the disk's, or a machine's by TDB plane.

    A disk study gives ``persistent_contact`` and ``recovered``; a machine
    study ``persistent_rub`` (at any plane) and ``persistent_rub_by_tdb``.
    """
    if "persistent_contact" in ds:
        return {"persistent_contact": int(ds["persistent_contact"].sum()),
                "recovered": int(ds["recovered"].sum())}
    planes = json.loads(ds.attrs.get("tdb_planes", "[]"))
    return {"persistent_rub": int(ds["persistent_rub"].sum()),
            "persistent_rub_by_tdb": {p: int(ds[f"{p}.persistent_rub"].sum()) for p in planes}}


def _tasks(study: Study, batch_size: int, skip: set[int]) -> list[BatchTask]:
    tasks = []
    for index, cases in enumerate(batch_cases(study.n_cases, batch_size)):
        if index in skip:
            continue
        tasks.append(BatchTask(index=index, cases=cases,
                               values=tuple(study.space.case(i) for i in cases),
                               base=study.base, builder=study.builder,
                               extra=study.extra_outcomes, runner=study.runner,
                               outcomes=study.outcomes if study.is_machine else None))
    return tasks


def _lost_result(lost: Lost) -> BatchResult:
    task = lost.task
    records = tuple(failed_outcomes(STATUS_LOST, lost.reason, task.outcomes)
                    for _ in task.cases)
    return BatchResult(task.index, task.cases, records, 0.0, -1)


def run_study(study: Study, *, store: str | None = None, resume: bool = False,
              executor: Any = None, batch_size: int | None = None,
              progress: Callable[[int, int], None] | None = None,
              limits: Limits | None = None,
              notify: Callable[[str], None] | None = None) -> StudyRun:
    """Run ``study`` and return its dataset.

    Parameters
    ----------
    study : Study
    store : path, optional
        Directory that keeps finished batches (see :mod:`.store`). Without
        it nothing is kept if the study is interrupted.
    resume : bool
        Continue the study already in ``store``: only missing batches run.
    executor : optional
        :class:`~.executors.LocalProcesses` (the default, every core),
        :class:`~.executors.DaskCluster` or :class:`~.executors.InProcess`.
    batch_size : int, optional
        Cases per task (default :func:`~.limits.default_batch_size`; a resumed
        study keeps the batch size it was started with).
    progress : callable, optional
        ``progress(done, total)`` after every batch (cases).
    limits : Limits, optional
        What the study is sized against before it starts (:mod:`.limits`;
        default :class:`~.limits.Limits`).
    notify : callable, optional
        ``notify(text)`` for notes before the start (fewer workers than asked
        for, the size of a large study); default a log warning.

    Raises
    ------
    LimitError
        If the study is past a limit (cases, memory, batches, disk); nothing
        has been computed or written then.
    StoreError
        If the store cannot be used or written (a full disk included).
    """
    limits = Limits() if limits is None else limits
    notify = log.warning if notify is None else notify
    n = study.n_cases
    check_cases(n, limits, study.space.shape)  # from the axis lengths, before anything is made
    memory = check_memory(n, study.n_values, limits)
    executor = LocalProcesses() if executor is None else executor
    if batch_size is None:
        batch_size = default_batch_size(n, executor.workers, limits.max_batches)
    elif isinstance(batch_size, bool) or not isinstance(batch_size, int) or batch_size < 1:
        raise ParameterError("batch_size", batch_size, "a whole number >= 1")
    n_batches = check_batching(n, batch_size, limits)
    clock = time.perf_counter()
    records: dict[int, dict] = {}
    saved: StudyStore | None = None
    try:  # the store is locked from its opening to the end of the study
        if store is not None:
            fresh = not has_manifest(store)
            if fresh and limits.check_disk:
                check_disk(store, n, n_batches)
            saved = StudyStore.open(store, study.identity(), batch_size, n, resume)
            batch_size = saved.batch_size
            n_batches = check_batching(n, batch_size, limits)
            records = saved.load_records()
            if not fresh and limits.check_disk:
                missing = n_batches - len(saved.completed())
                check_disk(store, n - len(records), missing)
        reused = len(records)
        skip = saved.completed() if saved is not None else set()
        tasks = _tasks(study, batch_size, skip)
        used = max(1, min(executor.workers, len(tasks)))
        _note_workers(executor, used, len(tasks), notify)
        if n >= ANNOUNCE_CASES:
            notify(f"study {study.name}: {n:,} cases in {n_batches:,} batches of up to "
                   f"{batch_size:,} on {used} workers; about {size_text(memory)} of memory")
        if progress is not None:
            progress(reused, n)
        if tasks and study.is_machine:
            warm_up_machine(study.base)  # once here: forked local workers inherit the loaded core
        computed = 0
        results = executor.map_unordered(run_batch, tasks)
        try:
            for result in results:
                if isinstance(result, Lost):
                    result = _lost_result(result)
                if saved is not None:
                    saved.save(result.index, result.cases, result.records,
                               {"wall_time_s": result.wall_time_s, "pid": result.pid})
                records.update(zip(result.cases, result.records, strict=True))
                computed += len(result.cases)
                if progress is not None:
                    progress(len(records), n)
        finally:
            close = getattr(results, "close", None)
            if close is not None:
                close()  # stops the workers at once if the loop ended early (an error, Ctrl-C)
        dataset = assemble(study, records)
    finally:
        if saved is not None:
            saved.close()
    return StudyRun(dataset, computed, reused, time.perf_counter() - clock, used,
                    getattr(executor, "name", type(executor).__name__))


def _note_workers(executor: Any, used: int, batches: int, notify: Callable[[str], None]) -> None:
    """Say so when fewer workers run than were asked for (explicitly), and why."""
    requested = getattr(executor, "requested", None)
    if requested is None or requested <= used or batches == 0:
        return
    why = []
    if executor.workers < requested:
        why.append(f"{executor.workers} cores this process may use")
    if batches < executor.workers:
        why.append(f"{batches} batch{'' if batches == 1 else 'es'} to run")
    notify(f"{requested} workers asked for; using {used} ({' and '.join(why)})")


def _dtype_of(values: list) -> str:
    """Dtype of an extra outcome from the values given (None counts as missing)."""
    present = [v for v in values if v is not None]
    if present and all(isinstance(v, (bool, np.bool_)) for v in present):
        return "bool"
    if present and all(isinstance(v, str) for v in present):
        return "U"
    if present and all(isinstance(v, (int, np.integer)) and not isinstance(v, bool)
                       for v in present):
        return "int64"
    return "float64"


def assemble(study: Study, records: dict[int, dict]) -> xr.Dataset:
    """The study's dataset from the outcomes of every case."""
    n = study.n_cases
    missing = sorted(set(range(n)) - set(records))
    if missing:
        raise RuntimeError(f"{len(missing)} cases have no outcome (first: {missing[0]})")
    table = study.outcomes
    extra = sorted({k for r in records.values() for k in r} - set(table))
    data = {}
    space = study.space
    for name in [*table, *extra]:
        outcome = table.get(name)
        given = [records[i][name] for i in range(n) if name in records[i]]
        dtype = _dtype_of(given) if outcome is None else outcome.dtype
        fill = Outcome(dtype, "", "").missing
        column = [records[i].get(name, fill) for i in range(n)]
        column = [fill if v is None else v for v in column]
        values = np.array(column, dtype=object if dtype == "U" else dtype).reshape(space.shape)
        attrs = {} if outcome is None else {"units": outcome.unit,
                                            "description": outcome.description}
        data[name] = (space.dims, values, attrs)
    return xr.Dataset(data, coords=space.coords(), attrs=_attrs(study))


def _attrs(study: Study) -> dict:
    """The dataset's attributes: the study, its base (scenario or machine), the conventions."""
    attrs: dict = {"study": study.name, "n_cases": study.n_cases,
                   "ambcontact_version": __version__}
    if study.is_machine:
        attrs["base_machine"] = json.dumps(study.base_dict())
        attrs["tdb_planes"] = json.dumps(list(study.base.tdb_names))
        conventions = MACHINE_CONVENTIONS
    else:
        attrs["base_scenario"] = json.dumps(study.base_dict())
        conventions = CONVENTIONS
    attrs["space"] = json.dumps(study.space.to_dict())
    attrs.update({f"convention_{k}": v for k, v in conventions.items()})
    return {**attrs, **study.attrs}
