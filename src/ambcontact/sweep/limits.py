"""The size of a study, worked out before it starts, against stated limits.

A study is sized from the lengths of its axes (nothing is allocated for
it first): its number of cases, the memory its outcomes take in this
process (kept case by case as batches finish, then the dataset), how it
is split into batches (each a file of the store), and the disk the store
needs. Past a limit :func:`check_size` raises :class:`LimitError`, which
the command line prints as one line with exit code 2.

========================  =========================================================
limit                     default
========================  =========================================================
cases of a study          :data:`MAX_CASES` (raise it with ``Limits(max_cases=...)``
                          or ``--max-cases``)
memory of its outcomes    :data:`MEMORY_FRACTION` of this machine's memory
                          (:func:`machine_memory`)
cases per batch           :data:`MAX_BATCH_SIZE`
batches (store files)     :data:`MAX_BATCHES`
store on disk             the free space of the store's file system
========================  =========================================================

>>> check_cases(4096, Limits())
>>> check_cases(10**12, Limits(), shape=(10**6, 10**6))  # doctest: +ELLIPSIS
Traceback (most recent call last):
...
ambcontact.sweep.limits.LimitError: the study has 1,000,000,000,000 cases (1000000 x 1000000), \
more than the limit of 1,000,000 cases: ...
>>> batch_cases(5, 2)
[(0, 3), (1, 4), (2,)]
"""

from __future__ import annotations

import math
import os
import shutil
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

from ..errors import AmbContactError, ParameterError

#: Cases a study may have unless the caller raises the limit.
MAX_CASES = 1_000_000
#: Fraction of this machine's memory a study's outcomes may take.
MEMORY_FRACTION = 0.5
#: Largest batch (cases per task): a batch is the work lost with a worker, and its result
#: travels back in one message.
MAX_BATCH_SIZE = 10_000
#: Most batches a study may have: each is a file in the store.
MAX_BATCHES = 100_000
#: Largest default batch: about eight batches a worker, at most this many cases each.
DEFAULT_MAX_BATCH = 64
#: Memory per outcome value of a case in the process that runs the study (bytes): the
#: case's record while the study runs (a dict of Python objects, about 830 bytes for the
#: 16 standard outcomes), its parameter values in the task list (about 290), and its share of
#: the dataset as it is assembled (about 630); 1,750 bytes a case measured with tracemalloc,
#: rounded up.
BYTES_PER_VALUE = 128
#: Outcome values allowed for a study with its own runner or extra outcomes (their number
#: is known only once a case has run).
EXTRA_VALUES = 16
#: Store file sizes (bytes): a NetCDF batch file is about 18 kB however small, plus about
#: 240 bytes a case (measured for 1 to 256 cases).
BATCH_FILE_BYTES = 18_000
CASE_FILE_BYTES = 250
#: Studies with at least this many cases are announced with their size before they start.
ANNOUNCE_CASES = 100_000


class LimitError(AmbContactError):
    """A study is larger than a stated limit; the message gives its size and the limit."""


@dataclass(frozen=True)
class Limits:
    """The limits a study is checked against before it starts (see the module notes).

    Parameters
    ----------
    max_cases : int
        Most cases of a study.
    memory_fraction : float
        Fraction of ``memory_bytes`` the study's outcomes may take.
    max_batch_size, max_batches : int
        Most cases per batch, and most batches.
    memory_bytes : int, optional
        Memory of this machine (default: :func:`machine_memory`).
    check_disk : bool
        Refuse a study whose store would not fit in the free disk space.
    """

    max_cases: int = MAX_CASES
    memory_fraction: float = MEMORY_FRACTION
    max_batch_size: int = MAX_BATCH_SIZE
    max_batches: int = MAX_BATCHES
    memory_bytes: int | None = None
    check_disk: bool = True

    def __post_init__(self) -> None:
        for name in ("max_cases", "max_batch_size", "max_batches"):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, int) or value < 1:
                raise ParameterError(f"limits.{name}", value, "a whole number >= 1")
        fraction = self.memory_fraction
        if isinstance(fraction, bool) or not isinstance(fraction, (int, float)) or not (
                0.0 < fraction <= 1.0):
            raise ParameterError("limits.memory_fraction", fraction, "a number in (0, 1]")
        mem = self.memory_bytes
        if mem is not None and (isinstance(mem, bool) or not isinstance(mem, int) or mem < 1):
            raise ParameterError("limits.memory_bytes", mem, "a whole number of bytes >= 1")


def size_text(n: float) -> str:
    """A byte count for people: ``'24.0 GB'``.

    >>> size_text(2.4e10), size_text(512)
    ('24.0 GB', '512 B')
    """
    for unit, scale in (("TB", 1e12), ("GB", 1e9), ("MB", 1e6), ("kB", 1e3)):
        if n >= scale:
            return f"{n / scale:.1f} {unit}"
    return f"{int(n)} B"


def _cgroup_limit() -> int | None:
    """Memory limit of this process's cgroup (v2 or v1), if it has one."""
    for path in ("/sys/fs/cgroup/memory.max", "/sys/fs/cgroup/memory/memory.limit_in_bytes"):
        try:
            text = Path(path).read_text().strip()
        except OSError:
            continue
        if text.isdigit() and int(text) < 2**62:
            return int(text)
    return None


def machine_memory() -> int | None:
    """Memory this process may use (bytes): physical memory, or a smaller cgroup limit.

    Read with ``os.sysconf`` (``/proc/meminfo`` where that is missing); None
    if neither tells.
    """
    total = None
    try:
        total = os.sysconf("SC_PHYS_PAGES") * os.sysconf("SC_PAGE_SIZE")
    except (AttributeError, ValueError, OSError):
        try:
            for line in Path("/proc/meminfo").read_text().splitlines():
                if line.startswith("MemTotal:"):
                    total = int(line.split()[1]) * 1024
        except (OSError, ValueError, IndexError):
            pass
    limit = _cgroup_limit()
    if total is None or total <= 0:
        return limit
    return total if limit is None else min(total, limit)


def _shape_text(shape: Sequence[int] | None) -> str:
    return "" if shape is None or len(shape) < 2 else " (" + " x ".join(map(str, shape)) + ")"


def check_cases(n_cases: int, limits: Limits, shape: Sequence[int] | None = None) -> None:
    """Raise :class:`LimitError` if a study of ``n_cases`` cases is past ``limits.max_cases``.

    Call it with the axis lengths before building the axes.
    """
    if n_cases > limits.max_cases:
        raise LimitError(f"the study has {n_cases:,} cases{_shape_text(shape)}, more than the "
                         f"limit of {limits.max_cases:,} cases: use fewer, or raise the limit "
                         "explicitly (--max-cases of 'ambcontact sweep', Limits(max_cases=...) "
                         "in Python)")


def memory_bytes(n_cases: int, n_values: int) -> int:
    """Memory the outcomes of a study take in the process that runs it (bytes)."""
    return n_cases * n_values * BYTES_PER_VALUE


def check_memory(n_cases: int, n_values: int, limits: Limits) -> int:
    """The study's memory (bytes); :class:`LimitError` past the limit."""
    need = memory_bytes(n_cases, n_values)
    have = limits.memory_bytes if limits.memory_bytes is not None else machine_memory()
    if have is not None and need > limits.memory_fraction * have:
        raise LimitError(f"the study's {n_cases:,} cases x {n_values} values (outcomes and "
                         f"parameters) need about "
                         f"{size_text(need)} of memory, more than "
                         f"{100 * limits.memory_fraction:.0f}% of this machine's "
                         f"{size_text(have)}: use fewer cases")
    return need


def default_batch_size(n_cases: int, workers: int, max_batches: int = MAX_BATCHES) -> int:
    """About eight batches per worker, at most :data:`DEFAULT_MAX_BATCH` cases each.

    Small enough to balance the load and lose little to a kill, large
    enough that the per-task cost (pickling, scheduling, one file write)
    stays small beside some tens of compiled runs; larger only where the
    study would otherwise have more than ``max_batches`` batches.
    """
    size = max(1, min(DEFAULT_MAX_BATCH, math.ceil(n_cases / (8 * max(1, workers)))))
    return max(size, math.ceil(n_cases / max_batches))


def n_batches(n_cases: int, batch_size: int) -> int:
    """Number of batches of ``batch_size`` cases."""
    return math.ceil(n_cases / batch_size)


def batch_cases(n_cases: int, batch_size: int) -> list[tuple[int, ...]]:
    """Case numbers of each batch: every ``n_batches``-th case, not a consecutive run.

    Neighbouring cases of a grid cost about the same (a whole row of a
    recovery map may rub to the end); spreading each batch across the grid
    makes the batches cost alike, so the workers finish together.

    >>> batch_cases(7, 3)
    [(0, 3, 6), (1, 4), (2, 5)]
    """
    count = n_batches(n_cases, batch_size)
    return [tuple(range(k, n_cases, count)) for k in range(count)]


def cases_of_batch(index: int, n_cases: int, batch_size: int) -> tuple[int, ...]:
    """Case numbers of batch ``index`` (as in :func:`batch_cases`)."""
    return tuple(range(index, n_cases, n_batches(n_cases, batch_size)))


def check_batching(n_cases: int, batch_size: int, limits: Limits) -> int:
    """The number of batches; :class:`LimitError` for a batch size past the limits."""
    if batch_size > limits.max_batch_size:
        raise LimitError(f"a batch size of {batch_size:,} cases is more than the limit of "
                         f"{limits.max_batch_size:,} (a batch is the work lost with a worker "
                         "and comes back in one message): use a smaller --batch-size")
    count = n_batches(n_cases, batch_size)
    if count > limits.max_batches:
        least = math.ceil(n_cases / limits.max_batches)
        raise LimitError(f"{n_cases:,} cases in batches of {batch_size:,} make {count:,} "
                         f"batches, more than the limit of {limits.max_batches:,} (each is a "
                         f"file in the store): use --batch-size {least:,} or more")
    return count


def store_bytes(n_cases: int, batches: int) -> int:
    """Disk space of a store of ``batches`` batches holding ``n_cases`` cases (bytes)."""
    return batches * BATCH_FILE_BYTES + n_cases * CASE_FILE_BYTES


def free_bytes(path: str | os.PathLike) -> int | None:
    """Free space of the file system that holds ``path`` (or its nearest existing parent)."""
    where = Path(path).absolute()
    while not where.exists() and where != where.parent:
        where = where.parent
    try:
        return shutil.disk_usage(where).free
    except OSError:
        return None


def check_disk(path: str | os.PathLike, n_cases: int, batches: int) -> int:
    """The disk space the batches still to store need; :class:`LimitError` past the free space."""
    need = store_bytes(n_cases, batches)
    free = free_bytes(path)
    if free is not None and need > free:
        raise LimitError(f"the store {path} needs about {size_text(need)} for {batches:,} "
                         f"batches ({n_cases:,} cases), but its disk has {size_text(free)} "
                         "free: make room or use another --store")
    return need
