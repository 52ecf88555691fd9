"""Integration runs: the compiled stepping loop driven from Python, a share of steps a call.

:func:`integrate` allocates the loop's arrays, calls the compiled loop
(:func:`ambcontact.engine.integrator.march`) :data:`~ambcontact.engine.
integrator.PAUSE_STEPS` steps at a time, and between calls reports the
progress and sees Ctrl-C. The loop goes on from exactly where it stopped,
so the run's steps do not depend on either (``docs/design.md#integrator``).
This module holds no compiled code: editing it does not recompile the
kernels (:mod:`ambcontact._numba_cache`).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from ..errors import Interrupted

# the compiled evaluations of a model, for set-up, samples and checks, are the integrator's
from .integrator import (
    CONTROL_START,
    N_DENSE,
    N_DENSE_45,
    N_EXT,
    N_STAGES,
    N_STAGES_45,
    PAUSE_STEPS,
    ST_EVENTS_FULL,
    ST_INTERRUPTED,
    ST_PAUSED,
    Contacts,
    Events,
    Frame,
    Output,
    PeakHistory,
    PeakScratch,
    PeakSearch,
    WorkArrays,
    evaluate_fixed,
    initial_step,
    march,
    peak_search_address,
    restart,
    scratch_samples,
    to_fixed,
)

__all__ = ["Segment", "evaluate_fixed", "initial_step", "integrate", "scratch_samples"]


class Segment(NamedTuple):
    """What one call of :func:`integrate` returns.

    Attributes
    ----------
    status : int
        ``ST_SUCCESS``, ``ST_MAX_STEPS``, ``ST_STEP_UNDERFLOW`` or ``ST_NON_FINITE``.
    t : float
        Time reached (s): ``t_end`` on success, else when the failure happened.
    y : ndarray
        State at ``t``, in the fixed frame.
    h : float
        The next trial step (s), for a seamless continuation.
    in_contact : ndarray of bool
        Contact state of each TDB plane at ``t``.
    peak : ndarray
        Peak normal force of the contact episode under way at ``t`` at each plane (N).
    y_out : ndarray
        The state at each output time (NaN rows past a failure).
    n_out : int
        Output rows filled.
    ev_time, ev_kind, ev_peak, ev_plane : ndarray
        Contact events located in this call, in time order: time (s), kind
        (``EV_ONSET`` or ``EV_LOSS``), at a loss the peak normal force of
        its episode (N), and the index of the TDB plane.
    n_steps, n_rejected, n_rhs : int
        Accepted steps, rejected steps and right-hand-side evaluations.
    """

    status: int
    t: float
    y: np.ndarray
    h: float
    in_contact: np.ndarray
    peak: np.ndarray
    y_out: np.ndarray
    n_out: int
    ev_time: np.ndarray
    ev_kind: np.ndarray
    ev_peak: np.ndarray
    ev_plane: np.ndarray
    n_steps: int
    n_rejected: int
    n_rhs: int


def integrate(t0, t_end, y0, h, in_contact, peak, model, frame, tolerances, max_step,
              max_steps, t_out, breakpoints, progress=None) -> Segment:
    """Integrate from ``t0`` to ``t_end``; sample the state at the times ``t_out``.

    The integrator reads no model parameter: the model is evaluated
    through its evaluator (:mod:`ambcontact.physics.models`), and the spin
    speed, the frame and the tolerances come in here.

    Parameters
    ----------
    t0, t_end : float
        Start and end time (s).
    y0 : ndarray
        State at ``t0``, in the fixed frame.
    h : float
        First trial step (s); the last accepted proposal is returned so
        that a run split into segments continues seamlessly.
    in_contact : ndarray of bool
        Contact state of each TDB plane at ``t0`` (decides which side of
        an exact zero of its penetration the run starts on).
    peak : ndarray
        Peak normal force of the contact episode under way at ``t0`` at each plane.
    model : tuple
        The packed model (:mod:`ambcontact.physics.models`); its segment
        start is written here.
    frame : Frame
        The spin speed (rad/s), whether to integrate in the frame turning
        with it (``docs/design.md#rotating-frame``), and how many leading
        states are ``(x, y)`` pairs the frame turns (the rest are scalars):
        a :class:`~ambcontact.engine.integrator.Frame`, or any triple of those.
    tolerances : Tolerances
        The run's tolerances and event handling
        (:class:`~ambcontact.engine.integrator.Tolerances`).
    max_step : float
        Largest step allowed (s).
    max_steps : int
        Step limit of this call.
    t_out : ndarray
        Increasing output times in ``[t0, t_end]``.
    breakpoints : ndarray
        Increasing times where an input is not smooth.
    progress : callable, optional
        Called with the time reached (s) every :data:`PAUSE_STEPS` steps.
        The run is the same to the bit with it or without it.

    Returns
    -------
    Segment
        Where the integration stopped, the samples and the events.

    Raises
    ------
    ambcontact.errors.Interrupted
        On Ctrl-C (a :class:`KeyboardInterrupt`): its ``partial`` is the
        segment integrated so far, with the status ``ST_INTERRUPTED``.
    """
    omega, rotating, n_turned = frame
    if not (0 <= n_turned <= np.size(y0) and n_turned % 2 == 0):
        # the frame turns (x, y) pairs: an odd count would reach past the state
        raise ValueError(f"frame turns {n_turned} states: an even number, at most "
                         f"{np.size(y0)}")
    return Segment(*_integrate(t0, t_end, y0, h, np.asarray(in_contact, dtype=np.bool_),
                               np.asarray(peak, dtype=float), model,
                               Frame(float(omega), bool(rotating), int(n_turned)), tolerances,
                               max_step, max_steps, t_out, breakpoints, progress))


def _work_arrays(n: int, n_c: int) -> WorkArrays:
    """The stepping loop's scratch (:class:`~.integrator.WorkArrays`) for ``n`` states and
    ``n_c`` contact planes."""
    return WorkArrays(np.empty((N_EXT, n)), np.empty((N_DENSE, n)), np.empty(n), np.empty(n),
                      np.empty(n), np.empty(n), np.empty(2 * n_c), np.empty(2 * n_c))


def _peak_arrays(n: int, n_c: int, address: int) -> PeakSearch:
    """What the peak search keeps between steps (the previous step, with DOPRI5's stages), its
    own scratch (a Runge-Kutta step's, the two steps' dense outputs and the interpolated
    state) and its address (:func:`.integrator.refine_peaks`)."""
    return PeakSearch(
        PeakHistory(np.empty(n), np.empty(n), np.zeros(n_c), np.zeros(2),
                    np.empty((N_STAGES_45 + 1, n))),
        PeakScratch(np.empty((N_STAGES + 1, n)), np.empty(n), np.empty(n), np.empty(n),
                    np.empty(n), np.empty(2 * n_c), np.empty((N_DENSE_45, n)),
                    np.empty((N_DENSE_45, n)), np.empty((1, n))),
        address)


def _grown(events: Events) -> Events:
    """The event arrays at twice their length, the events so far kept."""
    out = []
    for arr in events:
        grown = np.empty(2 * arr.size, dtype=arr.dtype)
        grown[:arr.size] = arr
        out.append(grown)
    return Events(*out)


class Loop(NamedTuple):
    """The stepping loop's whole state between two calls of :func:`march` (its arrays are
    written in place)."""

    clock: np.ndarray
    y: np.ndarray
    f: np.ndarray
    contacts: Contacts
    out: Output
    events: Events
    cursor: np.ndarray
    work: WorkArrays
    counters: np.ndarray
    peaks: PeakSearch
    control: np.ndarray


def loop_at(t0, y0, h, in_contact, peak, t_out, breakpoints, max_step,
            peak_search: int | None = None) -> Loop:
    """The loop's arrays at ``t0``, before the first evaluation.

    ``peak_search`` is the peak search's address (by default the compiled one's,
    compiled or loaded on first use; any integer will do to read the arrays' types).
    """
    n = y0.size
    n_c = in_contact.size
    y_out = np.full((t_out.size, n), np.nan)
    i_out = int(np.searchsorted(t_out, t0, side="right"))
    y_out[:i_out] = y0
    i_bp = int(np.searchsorted(breakpoints, t0, side="right"))
    return Loop(clock=np.array([t0, min(h, max_step)]), y=np.array(y0, dtype=float),
                 f=np.empty(n),
                 contacts=Contacts(in_contact.copy(), peak.copy(), np.empty(2 * n_c)),
                 out=Output(t_out, y_out),
                 events=Events(np.empty(64), np.empty(64, dtype=np.int64), np.empty(64),
                               np.empty(64, dtype=np.int64)),
                 cursor=np.array([i_out, i_bp, 0], dtype=np.int64), work=_work_arrays(n, n_c),
                 counters=np.zeros(3, dtype=np.int64),
                 peaks=_peak_arrays(n, n_c, peak_search_address() if peak_search is None
                                    else peak_search),
                 control=np.full(1, CONTROL_START))


def march_arguments(loop: Loop, t_end, model, frame, tolerances, max_step, max_steps,
                     breakpoints) -> tuple:
    """The arguments of :func:`march` for ``loop``."""
    return (loop.clock, t_end, loop.y, loop.f, loop.contacts, model, frame, tolerances,
            max_step, max_steps, loop.out, loop.events, breakpoints, loop.cursor, loop.work,
            loop.counters, loop.peaks, loop.control, PAUSE_STEPS)


def _integrate(t0, t_end, y0, h, in_contact, peak, model, frame, tolerances, max_step,
               max_steps, t_out, breakpoints, progress):
    """The body of :func:`integrate`; returns the fields of a :class:`Segment`.

    The arrays are made here, in Python, and the compiled stepping loop
    (:func:`march`) fills them, :data:`PAUSE_STEPS` steps a call: between
    calls Python reports the progress and sees Ctrl-C, which ends the run
    with what it has (``ST_INTERRUPTED``) rather than inside compiled code.
    """
    loop = loop_at(t0, y0, h, in_contact, peak, t_out, breakpoints, max_step)
    model.p[model.segment_slot] = t0
    restart(t0, loop.y, loop.f, model, frame, loop.work.yfix, loop.contacts.gap)
    loop.counters[2] += 1
    status = ST_PAUSED
    try:
        while status in (ST_PAUSED, ST_EVENTS_FULL):
            if status == ST_EVENTS_FULL:
                loop = loop._replace(events=_grown(loop.events))
            status = march(*march_arguments(loop, t_end, model, frame, tolerances, max_step,
                                              max_steps, breakpoints))
            if status == ST_PAUSED and progress is not None:
                progress(loop.clock[0])
    except KeyboardInterrupt as stop:
        # the loop's arrays and clock agree between calls: the run so far is kept
        status, cause = ST_INTERRUPTED, stop
    t, h = float(loop.clock[0]), float(loop.clock[1])
    to_fixed(t, loop.y, frame)
    n_ev = loop.cursor[2]
    events = loop.events
    fields = (status, t, loop.y, h, loop.contacts.in_contact, loop.contacts.peak,
              loop.out.states, loop.cursor[0], events.time[:n_ev], events.kind[:n_ev],
              events.peak[:n_ev], events.plane[:n_ev], loop.counters[0], loop.counters[1],
              loop.counters[2])
    if status == ST_INTERRUPTED:
        raise Interrupted(Segment(*fields), cause)
    return fields
