"""Runs: the typed state of a run and its integration in segments.

A run is integrated by one or more calls of
:func:`ambcontact.engine.integration.integrate` (one per progress tick, per
supervisor sample, or the continuation of a checkpoint). Between calls the
run is a :class:`RunState`: where the integrator stopped and everything
sampled so far (:mod:`ambcontact.machine.transient` builds a machine's result from it).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, replace

import numpy as np

from ..errors import Interrupted
from . import integration, integrator
from .integrator import Frame
from .result import ContactEpisode


@dataclass(frozen=True, eq=False)
class RunState:
    """A run integrated up to ``t_final``: the integrator's state and the output so far.

    Attributes
    ----------
    status : int
        Integrator status code (:data:`ambcontact.engine.integrator.ST_SUCCESS` ...).
    t_final : float
        Time reached (s).
    y_final : ndarray
        State at ``t_final``, in the fixed frame.
    step : float
        The integrator's next trial step (s), so that a continuation goes on seamlessly.
    in_contact : ndarray of bool
        Contact state of each TDB plane at ``t_final``.
    peak : ndarray
        Peak normal force of the contact episode under way at ``t_final``, per plane (N).
    started_in_contact : ndarray of bool
        Contact state of each plane at ``t = 0``.
    y_out : ndarray
        Sampled states, one row per output time (NaN rows where a failed run stopped).
    ev_time, ev_kind, ev_peak, ev_plane : ndarray
        Contact events: time, kind (:data:`~ambcontact.engine.integrator.EV_ONSET` or
        :data:`~ambcontact.engine.integrator.EV_LOSS`), at a loss the episode's peak force,
        and the TDB plane.
    totals : ndarray
        Steps, rejected steps and right-hand-side evaluations so far.
    diag : ndarray or None
        Diagnostics per sample where the run evaluated them itself (a supervised run,
        whose inputs change between samples); None to compute them from ``y_out``.
    """

    status: int
    t_final: float
    y_final: np.ndarray
    step: float
    in_contact: np.ndarray
    peak: np.ndarray
    started_in_contact: np.ndarray
    y_out: np.ndarray
    ev_time: np.ndarray
    ev_kind: np.ndarray
    ev_peak: np.ndarray
    ev_plane: np.ndarray
    totals: np.ndarray
    diag: np.ndarray | None = None

    def copy(self) -> RunState:
        """A copy whose final state can be integrated further without touching this one."""
        return replace(self, y_final=np.array(self.y_final), in_contact=self.in_contact.copy(),
                       peak=self.peak.copy(), totals=self.totals.copy())


def uniform_grid(speed: float, samples_per_revolution: int, t_end: float) -> np.ndarray:
    """``samples_per_revolution`` times a revolution at ``speed`` (rad/s) from 0 to ``t_end``
    (s), ``t_end`` included where it falls on the grid to rounding.

    >>> t = uniform_grid(1000.0, 4, 50 * 2e-3 * math.pi + 100 * 2e-3 * math.pi)
    >>> t.size, bool(t[-1] == 50 * 2e-3 * math.pi + 100 * 2e-3 * math.pi)
    (601, True)
    """
    dt = 2.0 * math.pi / speed / samples_per_revolution
    n = math.floor(t_end / dt * (1 + 1e-12)) + 1
    # a last point within rounding above t_end is t_end itself: past the run's end it would
    # never be sampled and stay NaN
    return np.minimum(np.arange(n) * dt, t_end)


def start_state(y0: np.ndarray, model: tuple, frame: Frame, n_contacts: int,
                rtol: float, atol: np.ndarray, max_step: float) -> RunState:
    """The run of any model at ``t = 0``: its initial state, contacts and first trial step."""
    y = y0.copy()
    gap = integration.evaluate_fixed(0.0, y, model, frame.speed, n_contacts)[1]
    in_contact = gap[:n_contacts] > 0.0
    h = integration.initial_step(0.0, y, model, frame.speed, n_contacts, rtol, atol, max_step)
    empty = np.empty(0)
    return RunState(status=integrator.ST_SUCCESS, t_final=0.0, y_final=y, step=h,
                    in_contact=in_contact, peak=np.zeros(n_contacts),
                    started_in_contact=in_contact.copy(), y_out=np.empty((0, y.size)),
                    ev_time=empty, ev_kind=np.empty(0, np.int64), ev_peak=empty,
                    ev_plane=np.empty(0, np.int64), totals=np.zeros(3, dtype=np.int64))


def steps_left(max_steps: int, now: RunState) -> int:
    """What is left of a run's step limit (accepted and rejected steps count) after ``now``."""
    return max_steps - int(now.totals[0]) - int(now.totals[1])


class RunBuilder:
    """Collects the segments of a run as :func:`integration.integrate` returns them.

    Parameters
    ----------
    start : RunState
        The run so far; the builder continues from its end.
    n_out : int
        Number of output samples of the whole run.
    """

    def __init__(self, start: RunState, n_out: int):
        self.start = start
        self.n_out = n_out
        self.state = start.copy()
        self._ys = [start.y_out]
        self._evs = [(start.ev_time, start.ev_kind, start.ev_peak, start.ev_plane)]
        self._diags: list[np.ndarray] = []

    def add(self, seg: integration.Segment, diag: np.ndarray | None = None) -> None:
        """Append one integrated segment (and, optionally, its diagnostics per sample)."""
        self._ys.append(seg.y_out)
        self._evs.append((seg.ev_time, seg.ev_kind, seg.ev_peak, seg.ev_plane))
        if diag is not None:
            self._diags.append(diag)
        counts = np.array((seg.n_steps, seg.n_rejected, seg.n_rhs), dtype=np.int64)
        self.state = replace(self.state, status=seg.status, t_final=seg.t, y_final=seg.y,
                             step=seg.h, in_contact=seg.in_contact, peak=seg.peak,
                             totals=self.state.totals + counts)

    def finish(self) -> RunState:
        """The run with every segment's samples and events joined."""
        evs = self._evs
        return replace(self.state, y_out=_padded(self._ys, self.n_out, self._ys[0].shape[1]),
                       ev_time=np.concatenate([e[0] for e in evs]),
                       ev_kind=np.concatenate([e[1] for e in evs]),
                       ev_peak=np.concatenate([e[2] for e in evs]),
                       ev_plane=np.concatenate([e[3] for e in evs]),
                       diag=_padded(self._diags, self.n_out, self._diags[0].shape[1])
                       if self._diags else None)


#: The step of :func:`in_segments`: ``step(now, t_stop, t_out_part, progress)``.
Step = Callable[[RunState, float, np.ndarray, Callable[[float], None] | None],
                integration.Segment]


def in_segments(start: RunState, t_out: np.ndarray, t_end: float, progress,
                step: Step) -> RunState:
    """Integrate any model from ``start`` to ``t_end`` in one call of ``step`` and join it on.

    ``step(now, t_stop, t_out_part, tick)`` integrates from ``now`` to
    ``t_stop``, samples at ``t_out_part`` and calls ``tick`` with the time
    reached as it goes; ``progress``, if given, is called with the fraction
    of ``t_end`` done. The progress display does not cut the run: its steps
    are the same with it and without it (``docs/design.md#integrator``).

    Raises
    ------
    ambcontact.errors.Interrupted
        On Ctrl-C, with the run so far (a :class:`RunState`) as its ``partial``.
    """
    run = RunBuilder(start, t_out.size)
    if start.status != integrator.ST_SUCCESS:
        return run.finish()
    t0 = start.t_final
    lo = np.searchsorted(t_out, t0, side="left" if t0 == 0.0 else "right")
    tick = None if progress is None else (lambda t: progress(t / t_end))
    try:
        seg = step(run.state, t_end, t_out[lo:], tick)
    except Interrupted as stop:
        run.add(stop.partial)
        raise stop.carrying(run.finish()) from None
    run.add(seg)
    if progress is not None:
        progress(seg.t / t_end)
    return run.finish()


def _padded(parts: list[np.ndarray], rows: int, columns: int) -> np.ndarray:
    """The pieces stacked, NaN below them up to ``rows`` (the samples a failed run missed)."""
    out = np.full((rows, columns), np.nan)
    done = np.concatenate(parts)
    out[: done.shape[0]] = done
    return out


def episodes(run: RunState, plane: int = 0) -> tuple[ContactEpisode, ...]:
    """Pair the onset and loss events of one TDB plane into episodes."""
    out = []
    start = 0.0 if run.started_in_contact[plane] else None
    mine = run.ev_plane == plane
    for t, kind, peak in zip(run.ev_time[mine], run.ev_kind[mine], run.ev_peak[mine],
                             strict=True):
        if kind == integrator.EV_ONSET:
            start = float(t)
        elif start is not None:
            out.append(ContactEpisode(start, float(t), float(peak)))
            start = None
    if run.in_contact[plane] and start is not None:
        out.append(ContactEpisode(start, None, float(run.peak[plane])))
    return tuple(out)
