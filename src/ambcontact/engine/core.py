"""The numerical core, compiled once: a phase of its own, said out loud, on both cores.

The compiled kernels are cached on disk by numba; a process that finds them
loads them in a second or so. On a first run (or after an upgrade) they are
compiled, which takes tens of seconds: :func:`prepare` does it before a run
starts, so that the run's own ``wall_time_s`` leaves it out, tells the user
(``notice``) and shares the work between two processes. The integrator
calls the model's evaluation and its own peak search by address
(:mod:`ambcontact.physics.models`, :func:`.integrator.peak_search_address`),
so these two compile in a second process while this one compiles the
stepping loop and the integrator's other entry points.

>>> seconds = prepare("one-plane")
>>> seconds >= 0.0 and is_ready("one-plane")
True
"""

from __future__ import annotations

import logging
import os
import subprocess
import sys
import time
from collections.abc import Callable

import numpy as np
from numba import typeof

from ..physics import models
from . import integration
from . import integrator as I

log = logging.getLogger(__name__)

#: The kinds of model, as :func:`ambcontact.physics.models.evaluation_address` names them: a
#: one-plane machine's evaluation is a kind of its own, its integrator the machine's.
KINDS = ("machine", "one-plane")
#: What a user reads while the core compiles.
NOTICE = "compiling the numerical core (first run only, about half a minute)"

_READY: set[str] = set()


def _dummy_model(kind: str) -> models.Model:
    """A model of ``kind`` with arrays of the right types (its values unused)."""
    p, ip = np.zeros(4), np.zeros(4, dtype=np.int64)
    return models.Model(0, 0, p, ip, np.zeros((2, 2)), np.zeros(2))


def _integrator_signatures(kind: str) -> list[tuple[object, tuple]]:
    """Each integrator entry point a run of ``kind`` calls, with the types it is called with.

    Made from arrays built as a run builds them (:func:`integration.loop_at`),
    so that they are the types of a real call.
    """
    n, n_c = 4, 1
    y, t_out = np.zeros(n), np.zeros(2)
    model = _dummy_model(kind)
    frame = I.Frame(0.0, False, 0)
    tolerances = I.Tolerances(1e-6, np.ones(n), 1e-8, 1.0, I.SCHEME_DOP853, False)
    loop = integration.loop_at(0.0, y, 1e-3, np.zeros(n_c, dtype=np.bool_), np.zeros(n_c), t_out,
                               np.zeros(0), 1.0, peak_search=0)
    march = integration.march_arguments(loop, 1.0, model, frame, tolerances, 1.0, 10, np.zeros(0))
    gap = np.zeros(2 * n_c)
    calls = [(I.march, march), (I.restart, (0.0, y, y, model, frame, y, gap)),
             (I.to_fixed, (0.0, y, frame)),
             (I.evaluate_fixed, (0.0, y, model, 0.0, n_c)),
             (I.initial_step, (0.0, y, model, 0.0, n_c, 1e-6, y, 1.0)),
             (I.scratch_samples, (t_out, np.zeros((2, n)), model, 0.0, n_c, 0, 1))]
    return [(kernel, tuple(typeof(a) for a in args)) for kernel, args in calls]


def _compile_integrator(kind: str) -> None:
    for kernel, signature in _integrator_signatures(kind):
        kernel.compile(signature)


def _compile_side(kind: str) -> None:
    """What the second process compiles: the model's evaluation and the peak search, the two
    parts the stepping loop calls by address (about as long as the loop itself)."""
    models.evaluation_address(kind)
    I.peak_search_address()


def _cached(kernel, signature: tuple) -> bool:
    """Whether numba's on-disk cache holds ``kernel`` for ``signature``, for this source."""
    try:
        index = kernel._cache._cache_file._load_index()
    except Exception:  # numba's cache is private API: when in doubt, compile
        return False
    return any(key[0] == signature for key in index)


def is_ready(kind: str) -> bool:
    """Whether a run of ``kind`` would start without compiling (in this process or cached)."""
    if kind in _READY:
        return True
    dispatcher = models.EVALUATORS[kind]
    return (_cached(dispatcher, models.EVALUATION.args)
            and _cached(I.refine_peaks, I.PEAK_SEARCH.args)
            and all(_cached(k, s) for k, s in _integrator_signatures(kind)))


def prepare(kind: str, notice: Callable[[str], None] | None = None) -> float:
    """Compile (or load) everything a run of ``kind`` calls; the seconds it took.

    On a cache miss ``notice`` (if given) is called with :data:`NOTICE`
    first, and the model's evaluation and the peak search compile in a
    second process while this one compiles the stepping loop and the other
    entry points (about as long); this process then loads what the other
    one wrote. Idempotent: later calls return 0.
    """
    if kind not in KINDS:
        raise ValueError(f"kind {kind!r}: one of {', '.join(KINDS)}")
    if kind in _READY:
        return 0.0
    start = time.perf_counter()
    helper = None
    if not is_ready(kind):
        if notice is not None:
            notice(NOTICE)
        helper = _compile_elsewhere(kind)
    _compile_integrator(kind)  # compiles, or loads from the cache
    if helper is not None:
        helper.wait()  # before loading what it writes: one writer of each cache entry
    _compile_side(kind)  # loads what the other process compiled (or compiles it)
    _READY.add(kind)
    seconds = time.perf_counter() - start
    log.info("numerical core for the %s ready in %.1f s", kind, seconds)
    return seconds


def prepare_loudly(kind: str, quiet: bool = False) -> None:
    """:func:`prepare`, for a command: on stderr, that the core compiles and how long it took
    (nothing if ``quiet``, or when it was ready)."""
    def notice(text: str) -> None:
        print(f"ambcontact: {text} ...", file=sys.stderr, flush=True)

    seconds = prepare(kind, None if quiet else notice)
    if seconds > 1.0 and not quiet:
        print(f"ambcontact: numerical core ready in {seconds:.0f} s", file=sys.stderr)


def _compile_elsewhere(kind: str) -> subprocess.Popen | None:
    """A process compiling :func:`_compile_side` into the cache, or None if it can't start."""
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(p for p in sys.path if p))
    try:
        return subprocess.Popen([sys.executable, "-m", __name__, kind], env=env,
                                stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    except OSError:
        return None


if __name__ == "__main__":  # the other process of prepare()
    _compile_side(sys.argv[1])
