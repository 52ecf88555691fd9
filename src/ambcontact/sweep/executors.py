"""Where a study's batches run: this process, local worker processes, or a Dask cluster.

Every executor has ``workers`` (how many batches run at once) and
``map_unordered(fn, tasks)``, which yields ``fn(task)`` for each task as
it finishes, in any order. A task lost with its worker (killed, out of
memory) is run again, up to ``retries`` more times; after that it is
yielded as a :class:`Lost` marker so that the study records its cases
instead of stopping.

>>> list(InProcess().map_unordered(abs, [-1, 2]))
[1, 2]
"""

from __future__ import annotations

import logging
import multiprocessing
import os
import signal
from collections.abc import Callable, Iterable, Iterator
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass
from typing import Any

from ..errors import AmbContactError, ParameterError
from . import worker

log = logging.getLogger(__name__)


class ExecutorError(AmbContactError):
    """An executor could not be set up (e.g. the Dask scheduler cannot be reached)."""


@dataclass(frozen=True)
class Lost:
    """A task that did not come back: its worker died more often than allowed."""

    task: Any
    reason: str


def available_cores() -> int:
    """Cores this process may run on."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # not on Linux
        return os.cpu_count() or 1


class InProcess:
    """Run the tasks one after another in this process (for debugging and small studies)."""

    workers = 1
    name = "in-process"

    def map_unordered(self, fn: Callable, tasks: Iterable) -> Iterator:
        for task in tasks:
            yield fn(task)


def _init_local_worker() -> None:
    # Ctrl-C goes to the whole process group: the coordinator handles it
    # and stops the workers, so they ignore it rather than print tracebacks.
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    worker.warm_up()


def _context():
    """Fork where the platform has it, else spawn.

    Forked workers inherit the compiled core the caller has loaded (see
    :func:`worker.warm_up`), so they start at once, and a script that
    runs a study needs no ``if __name__ == "__main__"`` guard. The pool is
    made before any thread of ours is started.
    """
    methods = multiprocessing.get_all_start_methods()
    return multiprocessing.get_context("fork" if "fork" in methods else "spawn")


def _stop(pool: ProcessPoolExecutor) -> None:
    """Stop a pool now, its running tasks too (their results are not wanted)."""
    terminate = getattr(pool, "terminate_workers", None)  # Python >= 3.14
    if terminate is not None:
        terminate()
    else:
        for proc in list(getattr(pool, "_processes", {}).values()):
            proc.terminate()
    pool.shutdown(wait=True, cancel_futures=True)


class LocalProcesses:
    """Run tasks on worker processes of this machine.

    Parameters
    ----------
    workers : int, optional
        Number of processes (default: every core this process may use).
    retries : int
        How many more times a task lost with a dead worker is tried.
    """

    name = "local processes"

    def __init__(self, workers: int | None = None, retries: int = 2):
        if workers is None:
            workers = available_cores()
        if isinstance(workers, bool) or not isinstance(workers, int) or workers < 1:
            raise ParameterError("workers", workers, "a whole number >= 1")
        self.workers = workers
        self.retries = retries

    def map_unordered(self, fn: Callable, tasks: Iterable) -> Iterator:
        pending = dict(enumerate(tasks))
        attempts = dict.fromkeys(pending, 0)
        while pending:
            worker.warm_up()
            pool = ProcessPoolExecutor(self.workers, mp_context=_context(),
                                       initializer=_init_local_worker)
            broken = False
            try:
                futures = {pool.submit(fn, task): key for key, task in pending.items()}
                while futures and not broken:
                    done, _ = wait(futures, return_when=FIRST_COMPLETED)
                    for fut in done:
                        key = futures.pop(fut)
                        try:
                            result = fut.result()
                        except BrokenProcessPool:
                            broken = True
                            continue
                        del pending[key]
                        yield result
            finally:
                _stop(pool)
            if broken:
                log.warning("a worker process died; restarting the pool for %d batches",
                            len(pending))
                for key in list(pending):
                    attempts[key] += 1
                    if attempts[key] > self.retries:
                        yield Lost(pending.pop(key), "its worker process died "
                                   f"{attempts[key]} times")


class DaskCluster:
    """Run tasks on a Dask distributed cluster.

    Parameters
    ----------
    address : str, optional
        Scheduler address, e.g. ``"tcp://127.0.0.1:8786"``.
    client : distributed.Client, optional
        An existing client (instead of ``address``).
    timeout : float
        Seconds to wait for the scheduler.

    Notes
    -----
    The workers must be able to import this version of ambcontact. Dask
    reschedules the tasks of a lost worker by itself; a task that brings
    down too many workers (the scheduler's ``allowed-failures``) comes back
    as :class:`Lost`.
    """

    name = "dask"

    def __init__(self, address: str | None = None, *, client: Any = None,
                 timeout: float = 20.0):
        try:
            import distributed
        except ImportError:
            raise ExecutorError("running on Dask needs the 'distributed' package: "
                                "pip install 'ambcontact[dask]'") from None
        self._distributed = distributed
        if client is None:
            if not isinstance(address, str) or "://" not in address:
                raise ParameterError("scheduler", address, "an address such as "
                                     "tcp://127.0.0.1:8786")
            try:
                client = distributed.Client(address, timeout=timeout)
            except (OSError, TimeoutError) as exc:
                raise ExecutorError(f"cannot reach the Dask scheduler at {address}: {exc}"
                                    ) from None
        self.client = client
        self.client.run(worker.warm_up)

    @property
    def workers(self) -> int:
        return max(1, sum(self.client.nthreads().values()))

    def map_unordered(self, fn: Callable, tasks: Iterable) -> Iterator:
        tasks = list(tasks)
        futures = self.client.map(fn, tasks, pure=False)
        key_of = {f.key: i for i, f in enumerate(futures)}
        try:
            for fut, result in self._distributed.as_completed(futures, with_results=True,
                                                              raise_errors=False):
                if isinstance(result, BaseException):
                    yield Lost(tasks[key_of[fut.key]], f"{type(result).__name__}: {result}")
                else:
                    yield result
        finally:
            self.client.cancel(futures)

    def close(self) -> None:
        self.client.close()


def make_executor(workers: int | None = None, scheduler: str | None = None
                  ) -> InProcess | LocalProcesses | DaskCluster:
    """The executor the command line asks for: Dask if ``scheduler``, else local processes."""
    if scheduler is not None:
        return DaskCluster(scheduler)
    return LocalProcesses(workers)
