"""Compiled adaptive Runge-Kutta integrator (DOP853 or DOPRI5) with contact events and breakpoints.

Two schemes of Dormand and Prince, with the coefficients of
:mod:`scipy.integrate` (the algorithms scipy's ``DOP853`` and ``RK45`` run,
compiled here with numba and driven by a model's compiled evaluation
(:mod:`ambcontact.physics.models`); Hairer, Norsett and Wanner, *Solving
ODEs I*, II.4-5 and II.10):

* ``SCHEME_DOP853``: order 8 with the 5th/3rd-order error estimate and the
  7th-order dense output, 12 evaluations a step. The disk's scheme (its
  golden results were made with it) and a held-speed machine's.
* ``SCHEME_DOPRI5``: order 5 with the 4th-order error estimate and the
  4th-order dense output (no extra evaluations), 6 evaluations a step. A
  drop's: its impacts and the races' own stiff mode keep the steps short,
  where the lower order needs fewer evaluations for the same accuracy,
  and every trial step of an event location, a peak search or a sample
  costs half (``docs/design.md#rolling-element-tdb``).

Beyond a textbook integrator it

* locates every sign change of the penetration ``|z - zB| - c_r``
  (contact onset and loss) by Illinois iteration on the step size, each
  trial being a full Runge-Kutta step, so that no step integrates across
  the kink of the contact force and the event time is accurate to a
  penetration of ``1e-2 rtol c_r``;
* rejects a step whose intermediate stages see a contact that its end
  points do not (a grazing touch shorter than a step);
* stops exactly on breakpoints (input steps and ramp ends) and restarts
  the right-hand side in the new segment;
* reports failure (step limit, step-size underflow, non-finite state) as
  a status code with the time it happened, instead of raising or looping;
* works, by default, in the synchronously rotating frame: every ``(x, y)``
  pair of the state is integrated as ``Y = y e^{-i Omega t}`` (see
  :func:`_frame_evaluate`). A settled orbit or a steady rub is then a
  constant, and the step is no longer held small by the stiff contact
  mode of the TDB acting on a solution that turns at ``Omega`` (explicit
  Runge-Kutta stages have stage order 1, so their error there scales with
  powers of ``h lambda`` times ``h^2 Omega^2``). Measured on the Fig 1
  kick into rub (linear AMB, 0.5 s): 7,599 steps against 46,640 in the
  fixed frame, 6.1x fewer, at equal accuracy (see
  ``docs/design.md#rotating-frame``). Inputs and outputs of
  :func:`integrate` stay in the fixed frame;
* samples the output by the 7th-order dense output where the step
  resolves the fastest active mode, and by a Runge-Kutta step to the
  sample where it does not (:func:`_sample_by_steps`).
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from numba import njit, types
from numba.core import cgutils
from numba.experimental.function_type import _get_jit_address
from numba.extending import intrinsic
from scipy.integrate._ivp import dop853_coefficients as _dop
from scipy.integrate._ivp.rk import RK45 as _RK45

from ..physics.actuation import spin_phasor
from ..physics.models import Model, evaluation_at
from ..physics.views import addresses

# DOP853 (scheme 0)
N_STAGES = _dop.N_STAGES  # 12
A = np.ascontiguousarray(_dop.A[:N_STAGES, :N_STAGES])
B = np.ascontiguousarray(_dop.B)
C = np.ascontiguousarray(_dop.C[:N_STAGES])
E3 = np.ascontiguousarray(_dop.E3)
E5 = np.ascontiguousarray(_dop.E5)
D = np.ascontiguousarray(_dop.D)
A_EXTRA = np.ascontiguousarray(_dop.A[N_STAGES + 1:])
C_EXTRA = np.ascontiguousarray(_dop.C[N_STAGES + 1:])
N_EXT = _dop.N_STAGES_EXTENDED  # 16
N_DENSE = _dop.INTERPOLATOR_POWER  # 7
# DOPRI5 (scheme 1): scipy's RK45 tableau; E45 is the error's weights on the 7 stages
# (the last the FSAL evaluation), P45 the dense output's on the powers x .. x^4
N_STAGES_45 = _RK45.n_stages  # 6
A45 = np.ascontiguousarray(_RK45.A)
B45 = np.ascontiguousarray(_RK45.B)
C45 = np.ascontiguousarray(_RK45.C)
E45 = np.ascontiguousarray(_RK45.E)
P45 = np.ascontiguousarray(_RK45.P)
N_DENSE_45 = P45.shape[1]  # 4

SCHEME_DOP853 = 0
SCHEME_DOPRI5 = 1
#: The schemes by name, as ``solver.scheme`` spells them.
SCHEMES = {"DOP853": SCHEME_DOP853, "DOPRI5": SCHEME_DOPRI5}


class WorkArrays(NamedTuple):
    """The stepping loop's scratch arrays (made once a run, written in place).

    Attributes
    ----------
    K : ndarray
        The Runge-Kutta stages, ``(N_EXT, n)`` (DOP853's 12 and its dense output's 4).
    F : ndarray
        The dense output's coefficients, ``(N_DENSE, n)``; a sample's step start kept
        there while the samples are stepped to.
    y_new, ystage, kbuf, yfix : ndarray
        A step's end, a stage's argument, a stage's rate and a state turned to the fixed
        frame, ``(n,)``.
    gap, gap_new : ndarray
        The contacts (penetrations, then normal forces) at a step's start and end,
        ``(2 n_c,)``.
    """

    K: np.ndarray
    F: np.ndarray
    y_new: np.ndarray
    ystage: np.ndarray
    kbuf: np.ndarray
    yfix: np.ndarray
    gap: np.ndarray
    gap_new: np.ndarray


class PeakScratch(NamedTuple):
    """The peak search's own scratch arrays (:func:`refine_peaks`).

    Attributes
    ----------
    K : ndarray
        A Runge-Kutta step's stages, ``(N_STAGES + 1, n)``.
    y_new, ystage, kbuf, yfix : ndarray
        That step's end, a stage's argument, a stage's rate and a state turned to the
        fixed frame, ``(n,)``.
    gap : ndarray
        The contacts at a trial, ``(2 n_c,)``.
    dense_a, dense_b : ndarray
        DOPRI5's dense outputs of the step before and of the step just taken,
        ``(N_DENSE_45, n)``.
    state : ndarray
        The state interpolated at a trial, ``(1, n)``.
    """

    K: np.ndarray
    y_new: np.ndarray
    ystage: np.ndarray
    kbuf: np.ndarray
    yfix: np.ndarray
    gap: np.ndarray
    dense_a: np.ndarray
    dense_b: np.ndarray
    state: np.ndarray


class Frame(NamedTuple):
    """The frame the integrator works in.

    Attributes
    ----------
    speed : float
        The spin speed ``Omega`` (rad/s) the frame turns at, if it turns.
    rotating : bool
        Whether the integrator works in the frame turning with the spin.
    turned : int
        How many leading states are planar ``(x, y)`` pairs, which the frame
        turns (the rest are scalars).
    """

    speed: float
    rotating: bool
    turned: int


class Contacts(NamedTuple):
    """Each contact plane's state, updated in place.

    Attributes
    ----------
    in_contact : ndarray of bool
        Whether the plane is in contact, ``(n_c,)``.
    peak : ndarray
        The peak normal force of its episode so far (N), ``(n_c,)``.
    gap : ndarray
        The contacts at the current time: penetrations, then normal forces,
        ``(2 n_c,)``.
    """

    in_contact: np.ndarray
    peak: np.ndarray
    gap: np.ndarray


class Output(NamedTuple):
    """The output's sample times ``(m,)`` and the states sampled there ``(m, n)``."""

    times: np.ndarray
    states: np.ndarray


class Events(NamedTuple):
    """The located events, one row each, grown by the caller when full.

    Attributes
    ----------
    time : ndarray
        When (s).
    kind : ndarray of int
        ``EV_ONSET`` or ``EV_LOSS``.
    peak : ndarray
        At a loss, the episode's peak normal force (N).
    plane : ndarray of int
        The contact plane.
    """

    time: np.ndarray
    kind: np.ndarray
    peak: np.ndarray
    plane: np.ndarray


class PeakHistory(NamedTuple):
    """What the peak search keeps of the step before (:func:`refine_peaks`).

    Attributes
    ----------
    y, f : ndarray
        Its start state and rate, ``(n,)``.
    force : ndarray
        Each plane's normal force at its start, ``(n_c,)``.
    marks : ndarray
        ``[t_back, smooth]``: its start, and 1 if it ended at neither an event
        nor a breakpoint (else 0).
    stages : ndarray
        Its DOPRI5 stages, ``(N_STAGES_45 + 1, n)``, kept for a search on
        the dense output.
    """

    y: np.ndarray
    f: np.ndarray
    force: np.ndarray
    marks: np.ndarray
    stages: np.ndarray


class PeakSearch(NamedTuple):
    """The peak search's memory (:class:`PeakHistory`), scratch (:class:`PeakScratch`) and
    the address of its compiled code (:func:`peak_search_address`)."""

    history: PeakHistory
    scratch: PeakScratch
    address: int


class Tolerances(NamedTuple):
    """How closely a run is integrated, and how its events are handled.

    Attributes
    ----------
    rtol : float
        Relative tolerance.
    atol : ndarray
        Absolute tolerance of each state.
    event_tol : float
        Penetration (m) to which a contact event is located.
    dense_limit : float
        The largest stiffness ``|h lambda|`` of a step whose samples come from its dense
        output (``docs/design.md#output-sampling``).
    scheme : int
        ``SCHEME_DOP853`` or ``SCHEME_DOPRI5``.
    dense_events : bool
        Whether a DOPRI5 run locates each event on its trial step's interpolant first.
    """

    rtol: float
    atol: np.ndarray
    event_tol: float
    dense_limit: float
    scheme: int
    dense_events: bool


def scheme_name(scheme: int) -> str:
    """The name of a scheme code (``solver.scheme``'s spelling).

    >>> scheme_name(SCHEME_DOPRI5)
    'DOPRI5'
    """
    return next(name for name, code in SCHEMES.items() if code == scheme)

_JIT = {"cache": True, "error_model": "numpy"}
# The stepping core allocates nothing, so it is compiled without numba's
# reference counting: with it, every array passed between the inlined
# kernels costs atomic increments in the innermost loop (measured: 3x).
# The model is compiled on its own and called by its address (its first-class
# function, ambcontact.physics.models.evaluation_at): no kernel here holds a copy
# of it, so each is compiled once for every model.
_CORE = {**_JIT, "_nrt": False}
# The functions only compiled code calls get no Python or C entry points: numba
# generates, optimises and emits machine code for those of every function it
# compiles (a tuple of arrays unboxed field by field), for nothing here.
_INNER = {**_CORE, "no_cpython_wrapper": True, "no_cfunc_wrapper": True}
# Which functions numba inlines (inline="always") is measured: each call site of an
# inlined body is typed and optimised again, and every separately compiled function is
# optimised again inside each caller (numba links a copy in). Inlined are the per-stage
# work (a stage, the frame's turns, the tableau's loop, which then sees the tableau as
# constants) and the two bodies the loop calls once a step from one place (a step's
# acceptance, its sampling); the rest are plain calls. Inlining those two left the loop's
# compile as it was (18.7 s against 20.6 s) and took Fig 4 from a median of 30.0 to
# 28.0 ms (six alternating processes each); inlining the Runge-Kutta step too, which
# has five call sites, doubled the compile for no further gain.

SAFETY = 0.9
MIN_FACTOR = 0.2
MAX_FACTOR = 10.0
# -1 / (q + 1), q the order of the error estimate as scipy counts it: 7 for DOP853, 4 for DOPRI5
ERROR_EXPONENT = -1.0 / 8.0
# DOPRI5's step control is Hairer's "stabilised" PI control (Gustafsson's), as in his DOPRI5
# code: h_new = h SAFETY err^-(1/5 - 0.75 beta) err_old^beta, err_old the last accepted
# step's error (at least CONTROL_START), beta = 0.04 his default. Where the stiff contact
# modes hold the steps at the stability bound, it keeps them from growing into the bound
# and being rejected: on a 1 s drop of rigid-body-ball at rtol 1e-6, 4.1 k rejected steps
# and 499 k evaluations against 10.0 k and 544 k with scipy's I control (beta = 0).
PI_BETA_45 = 0.04
ERROR_EXPONENT_45 = -(0.2 - 0.75 * PI_BETA_45)
#: ``err_old`` at a restart (a call's start or a breakpoint), Hairer's.
CONTROL_START = 1e-4
MAX_GRAZING_REJECTIONS = 30
# The dense output serves steps with |h lambda| up to this (Hairer's stiffness
# estimate, _stiffness); longer ones are sampled by steps (_sample_by_steps).
# Fixed-frame rubs run at about 0.8, rotating-frame rubs at 4-6, contact-free
# orbits well below 1.
DENSE_LIMIT = 2.0

# status codes (see ambcontact.engine.result.Status)
ST_SUCCESS = 0
ST_MAX_STEPS = 1
ST_STEP_UNDERFLOW = 2
ST_NON_FINITE = 3
ST_EVENTS_FULL = 4  # internal: the caller grows the event arrays
ST_PAUSED = 5  # internal: the call's share of steps is done; the caller goes on
ST_INTERRUPTED = 6  # the user interrupted the run (Ctrl-C, or a termination signal)
#: Steps of one call of the compiled stepping loop: between calls the run reports its
#: progress and sees an interrupt, and goes on from exactly where it stopped, so that
#: neither changes a step.
PAUSE_STEPS = 2000

# event kinds
EV_ONSET = 1
EV_LOSS = -1


@njit(inline="always", **_INNER)
def _rotate_pairs(v, c, s, n):
    """Rotate the ``(x, y)`` pairs of ``v[:n]`` in place by the angle with ``cos, sin = c, s``.

    The states from ``n`` on are scalars (not planar): no frame turns them.
    """
    for j in range(0, n, 2):
        x, y = v[j], v[j + 1]
        v[j] = c * x - s * y
        v[j + 1] = s * x + c * y


@njit(**_CORE)
def to_fixed(t, y, frame):
    """State ``y`` at time ``t`` from the integrator's frame to the fixed frame, in place.

    ``frame`` is a :class:`Frame`.
    """
    if frame.rotating:
        angle = frame.speed * t
        _rotate_pairs(y, math.cos(angle), math.sin(angle), frame.turned)


@njit(**_INNER)
def _to_frame(t, y, frame):
    """State ``y`` at time ``t`` from the fixed frame to the integrator's frame, in place."""
    if frame.rotating:
        angle = frame.speed * t
        _rotate_pairs(y, math.cos(angle), -math.sin(angle), frame.turned)


@njit(inline="always", **_INNER)
def _turned_to_fixed(y, yfix, c, s, frame):
    """``yfix``: the state ``y`` of the rotating frame in the fixed frame."""
    for j in range(y.size):
        yfix[j] = y[j]
    _rotate_pairs(yfix, c, s, frame.turned)


@njit(inline="always", **_INNER)
def _turned_back(dydt, y, c, s, frame):
    """The fixed frame's derivative ``dydt`` turned into the rotating frame's, in place."""
    # scalar states (from frame.turned on) have the same derivative in every frame
    w = frame.speed
    for j in range(0, frame.turned, 2):
        dx, dy = dydt[j], dydt[j + 1]
        dydt[j] = c * dx + s * dy + w * y[j + 1]
        dydt[j + 1] = c * dy - s * dx - w * y[j]


@njit(inline="always", **_INNER)
def _frame_evaluate(t, c, s, y, model, frame, dydt, yfix, gap):
    """Derivative of a state in the integrator's frame; the contacts into ``gap``.

    ``c, s = cos, sin(Omega t)``, ``frame`` a :class:`Frame`. In
    the rotating frame ``Y = y e^{-i Omega t}`` pair by pair (the first
    ``n_turned`` states; scalars stay as they are), so ``dY/dt =
    e^{-i Omega t} f(t, y) - i Omega Y``: the state is turned to the fixed
    frame (into the scratch array ``yfix``), the model is evaluated there
    as written (the nonlinear AMB is not rotationally symmetric), and its
    derivative is turned back. In the fixed frame the model is evaluated on
    ``y`` itself, with no copy and no turn.
    """
    evaluate = evaluation_at(model.evaluation)
    if not frame.rotating:
        # the fixed frame turns nothing: the model reads the state itself
        evaluate(t, c, s, addresses(y, model.p, model.ip, model.matrices, model.scratch, dydt,
                                    gap))
        return
    _turned_to_fixed(y, yfix, c, s, frame)
    evaluate(t, c, s, addresses(yfix, model.p, model.ip, model.matrices, model.scratch, dydt,
                                gap))
    _turned_back(dydt, y, c, s, frame)


@njit(**_INNER)
def _crossing(gap, in_contact):
    """``max_k s_k gap_k``, ``s_k = -1`` in contact: positive once any plane has crossed."""
    q = -np.inf
    for k in range(in_contact.size):
        q = max(q, (-1.0 if in_contact[k] else 1.0) * gap[k])
    return q


@njit(inline="always", **_INNER)
def _other_side(gap, in_contact):
    """Whether any plane's penetration in ``gap`` is on the other side of its contact state."""
    for k in range(in_contact.size):
        if (gap[k] > 0.0) != in_contact[k]:
            return True
    return False


@njit(inline="always", **_INNER)
def _stage(K, s, t, c0, s0, y, h, a, c, model, frame, ystage, kbuf, yfix, gap):
    """Stage ``s``: ``K[s] = f(t + c h, y + h sum_k a[k] K[k])``, its contacts into ``gap``.

    ``c0, s0 = cos, sin(Omega t)`` at the start of the step.
    """
    n = y.size
    for j in range(n):
        ystage[j] = y[j]
    for k in range(s):
        # DOP853's tableau is sparse: skipping its zeros saves a third of the work
        if a[k] != 0.0:
            ak = h * a[k]
            for j in range(n):
                ystage[j] += ak * K[k, j]
    cs, ss = spin_phasor(c0, s0, frame.speed * c * h)
    _frame_evaluate(t + c * h, cs, ss, ystage, model, frame, kbuf, yfix, gap)
    for j in range(n):
        K[s, j] = kbuf[j]


@njit(**_INNER)
def n_stages(scheme):
    """Evaluations of one step of ``scheme`` (its stages, the last being its FSAL evaluation's
    row of ``K``): 12 for DOP853, 6 for DOPRI5."""
    return N_STAGES_45 if scheme == SCHEME_DOPRI5 else N_STAGES


@njit(inline="always", **_INNER)
def _rk_stages(t, y, f, h, model, frame, K, y_new, ystage, kbuf, yfix, gap, in_contact,
               a_tab, b_tab, c_tab, n_st):
    """One step of the explicit tableau ``(a_tab, b_tab, c_tab)`` of ``n_st`` stages."""
    n = y.size
    for j in range(n):
        K[0, j] = f[j]
    other_side = False
    c0, s0 = math.cos(frame.speed * t), math.sin(frame.speed * t)
    for s in range(1, n_st):
        _stage(K, s, t, c0, s0, y, h, a_tab[s], c_tab[s], model, frame, ystage, kbuf, yfix,
               gap)
        if _other_side(gap, in_contact):
            other_side = True
    for j in range(n):
        y_new[j] = y[j]
    for k in range(n_st):
        if b_tab[k] != 0.0:
            bk = h * b_tab[k]
            for j in range(n):
                y_new[j] += bk * K[k, j]
    cs, ss = spin_phasor(c0, s0, frame.speed * h)
    _frame_evaluate(t + h, cs, ss, y_new, model, frame, kbuf, yfix, gap)
    for j in range(n):
        K[n_st, j] = kbuf[j]
    return other_side


@njit(**_INNER)
def _rk_step(t, y, f, h, model, frame, K, y_new, ystage, kbuf, yfix, gap, in_contact, scheme):
    """One step of size ``h`` of ``scheme``; fills ``K``, ``y_new`` and (at its end) ``gap``.

    Returns whether an intermediate stage saw the other side of a contact
    boundary; ``gap`` holds the contacts at the end of the step (from its
    FSAL evaluation, row ``n_stages(scheme)`` of ``K``).
    """
    if scheme == SCHEME_DOPRI5:
        return _rk_stages(t, y, f, h, model, frame, K, y_new, ystage, kbuf, yfix, gap,
                          in_contact, A45, B45, C45, N_STAGES_45)
    return _rk_stages(t, y, f, h, model, frame, K, y_new, ystage, kbuf, yfix, gap, in_contact,
                      A, B, C, N_STAGES)


@njit(**_INNER)
def _stiffness(K, y_new, ystage, h, n_st):
    """Hairer's estimate of ``|h lambda|`` for the step just taken (DOP853's and DOPRI5's
    stiffness test).

    The last stage (12th of DOP853, 6th of DOPRI5) and the FSAL evaluation
    are both at ``t + h``; their difference over the difference of their
    arguments is the largest eigenvalue of the Jacobian along that
    direction.
    """
    num = 0.0
    den = 0.0
    for j in range(y_new.size):
        num += (K[n_st, j] - K[n_st - 1, j]) ** 2
        den += (y_new[j] - ystage[j]) ** 2
    if den == 0.0:
        return 0.0
    return abs(h) * math.sqrt(num / den)


@njit(**_INNER)
def _error_norm(K, h, y, y_new, rtol, atol, e5, e3, scheme):
    """The step's error norm (scipy's formulas): DOP853's combined 5th/3rd-order one, or
    DOPRI5's 4th-order one.

    ``e5`` and ``e3`` are scratch arrays of the state's length.
    """
    n = y.size
    if scheme == SCHEME_DOPRI5:
        err = 0.0
        for j in range(n):
            acc = 0.0
            for k in range(N_STAGES_45 + 1):
                acc += E45[k] * K[k, j]
            err += (acc / (atol[j] + rtol * max(abs(y[j]), abs(y_new[j])))) ** 2
        return abs(h) * math.sqrt(err / n)
    for j in range(n):
        e5[j] = 0.0
        e3[j] = 0.0
    for k in range(N_STAGES + 1):
        if E5[k] != 0.0:
            for j in range(n):
                e5[j] += E5[k] * K[k, j]
        if E3[k] != 0.0:
            for j in range(n):
                e3[j] += E3[k] * K[k, j]
    err5 = 0.0
    err3 = 0.0
    for j in range(n):
        inv_scale = 1.0 / (atol[j] + rtol * max(abs(y[j]), abs(y_new[j])))
        err5 += (e5[j] * inv_scale) ** 2
        err3 += (e3[j] * inv_scale) ** 2
    if err5 == 0.0 and err3 == 0.0:
        return 0.0
    return abs(h) * err5 / np.sqrt((err5 + 0.01 * err3) * n)


@njit(**_INNER)
def _dense_coefficients_45(K, F, h):
    """DOPRI5's 4 coefficient rows of the dense output of a step of size ``h`` with stages
    ``K`` (no evaluation)."""
    for r in range(N_DENSE_45):
        for j in range(K.shape[1]):
            acc = 0.0
            for k in range(N_STAGES_45 + 1):
                acc += P45[k, r] * K[k, j]
            F[r, j] = h * acc


@njit(**_INNER)
def _dense_coefficients(t, y, y_new, h, model, frame, K, F, ystage, kbuf, yfix, gap, scheme):
    """The coefficient rows of the dense output of the step just taken: DOP853's 7 (its
    three extra stages evaluated here), or DOPRI5's 4 (from the step's own stages)."""
    n = y.size
    if scheme == SCHEME_DOPRI5:
        _dense_coefficients_45(K, F, h)
        return
    c0, s0 = math.cos(frame.speed * t), math.sin(frame.speed * t)
    for s in range(N_STAGES + 1, N_EXT):
        i = s - N_STAGES - 1
        _stage(K, s, t, c0, s0, y, h, A_EXTRA[i], C_EXTRA[i], model, frame, ystage, kbuf,
               yfix, gap)
    for j in range(n):
        dy = y_new[j] - y[j]
        F[0, j] = dy
        F[1, j] = h * K[0, j] - dy
        F[2, j] = 2.0 * dy - h * (K[N_STAGES, j] + K[0, j])
        for r in range(4):
            acc = 0.0
            for k in range(N_EXT):
                acc += D[r, k] * K[k, j]
            F[3 + r, j] = h * acc


@njit(**_INNER)
def _dense_eval(F, y, x, out, row, scheme):
    """Evaluate the dense output at the fraction ``x`` of the step into ``out[row]``."""
    n = y.size
    if scheme == SCHEME_DOPRI5:
        # y + sum_r F[r] x^(r + 1), by Horner's rule
        for j in range(n):
            acc = 0.0
            for r in range(N_DENSE_45 - 1, -1, -1):
                acc = (acc + F[r, j]) * x
            out[row, j] = acc + y[j]
        return
    for j in range(n):
        acc = 0.0
        for i in range(N_DENSE):
            acc += F[N_DENSE - 1 - i, j]
            if i % 2 == 0:
                acc *= x
            else:
                acc *= 1.0 - x
        out[row, j] = acc + y[j]


@njit(**_INNER)
def _evaluate_interpolated(F, y, x, t, out, row, model, frame, kbuf, yfix, gap, scheme):
    """The dense output ``F`` of the step from ``y`` at its fraction ``x`` (time ``t``) into
    ``out[row]``, and the model evaluated there (the derivative into ``kbuf``, the contacts
    into ``gap``)."""
    _dense_eval(F, y, x, out, row, scheme)
    angle = frame.speed * t
    _frame_evaluate(t, math.cos(angle), math.sin(angle), out[row], model, frame, kbuf, yfix,
                    gap)


@njit(**_INNER)
def _sample_by_steps(t, t_new, y, f, model, frame, work, in_contact, t_out, i_out, y_out,
                     counters, scheme):
    """Samples in ``(t, t_new]`` by Runge-Kutta steps from ``t``; returns the next ``i_out``.

    Used for steps too long for the dense output (``|h lambda| >
    DENSE_LIMIT``): in the rotating frame the steps of a settled rub go
    up to the stability limit of the TDB's contact mode, and the 7th-order
    interpolant amplifies that mode's small remnant up to 100-fold between
    step ends (measured 2e-6 c_r in the TDB position at rtol 1e-8, against
    1e-10 at the step ends). A step to each sample is as accurate as an
    accepted step, for 12 evaluations a sample (6 with DOPRI5). ``F`` (the dense output's
    rows, free here) holds the accepted step's end state and derivative,
    which ``K`` and ``y_new`` carry again on return.
    """
    K, keep, y_new, ystage = work.K, work.F, work.y_new, work.ystage
    kbuf, yfix, gap = work.kbuf, work.yfix, work.gap
    n = y.size
    n_st = n_stages(scheme)
    for j in range(n):
        keep[0, j] = y_new[j]
        keep[1, j] = K[n_st, j]
    while i_out < t_out.size and t_out[i_out] <= t_new:
        if t_out[i_out] == t_new:
            for j in range(n):
                y_out[i_out, j] = keep[0, j]
        else:
            _rk_step(t, y, f, t_out[i_out] - t, model, frame, K, y_new, ystage, kbuf, yfix,
                          gap, in_contact, scheme)
            counters[2] += n_st
            for j in range(n):
                y_out[i_out, j] = y_new[j]
        to_fixed(t_out[i_out], y_out[i_out], frame)
        i_out += 1
    for j in range(n):
        y_new[j] = keep[0, j]
        K[n_st, j] = keep[1, j]
    return i_out


@njit(**_INNER)
def _next_trial(a, qa, b, qb, trial, width, event_tol):
    """The Illinois iteration's next trial in the bracket ``(a, b)``, and the width the
    safeguard checks the bracket's progress against (:func:`_locate_event`)."""
    if -qa <= 0.5 * event_tol:
        hm = a + (0.5 * event_tol - qa) * (b - a) / (qb - qa)
    else:
        hm = (a * qb - b * qa) / (qb - qa)
    if trial % 3 == 0:
        if b - a > 0.5 * width:
            hm = 0.5 * (a + b)
        width = b - a
    if not (a < hm < b):
        hm = 0.5 * (a + b)
    return hm, width


@njit(**_INNER)
def _narrowed(hm, qm, a, qa, b, qb, side):
    """The bracket after the trial ``(hm, qm)``: ``(a, qa, b, qb, side)``, the end kept twice
    in a row having its ``q`` halved (Illinois')."""
    if qm > 0.0:
        if side == 1:
            qa *= 0.5
        return a, qa, hm, qm, 1
    if side == -1:
        qb *= 0.5
    return hm, qm, b, qb, -1


@njit(**_INNER)
def _dense_crossing(t, y, h, q_start, q_end, event_tol, model, frame, work, in_contact,
                    counters):
    """The first crossing on DOPRI5's interpolant of the trial step to ``h`` (its stages in
    ``work``): ``(x, slope)``, ``x`` just past the crossing (within ``event_tol`` on the
    interpolant) and ``slope`` the secant of ``q`` over the last bracket.

    :func:`_locate_event`'s safeguarded iteration, each trial the interpolated
    state and one evaluation instead of a Runge-Kutta step.
    """
    K, F, kbuf, yfix, gap = work.K, work.F, work.kbuf, work.yfix, work.gap
    _dense_coefficients_45(K, F, h)
    a, qa, b, qb = 0.0, q_start, h, q_end
    # the bracket's own q (Illinois halves the values it iterates on)
    q_a, q_b = qa, qb
    side = 0
    width = h
    for trial in range(1, 101):
        if qb <= event_tol or (b - a) <= 4e-16 * max(abs(t), abs(h)):
            break
        hm, width = _next_trial(a, qa, b, qb, trial, width, event_tol)
        # the interpolated state in F's spare row
        _evaluate_interpolated(F, y, hm / h, t + hm, F, N_DENSE_45, model, frame, kbuf, yfix,
                               gap, SCHEME_DOPRI5)
        counters[2] += 1
        qm = _crossing(gap, in_contact)
        if qm > 0.0:
            q_b = qm
        else:
            q_a = qm
        a, qa, b, qb, side = _narrowed(hm, qm, a, qa, b, qb, side)
    return b, (q_b - q_a) / (b - a)


@njit(**_INNER)
def _locate_event(t, y, f, h, model, frame, work, in_contact, q_start, q_end, event_tol,
                  counters, scheme, dense):
    """Shorten the step to the first contact boundary crossed; returns the new ``h``.

    ``q`` is :func:`_crossing`, positive once a plane has crossed. On
    return ``K``, ``y_new`` and ``gap`` of ``work`` hold the step to the
    far side of the boundary, within ``event_tol`` of it. The iteration is
    Illinois', with two safeguards. Every third trial
    bisects if the last three have not halved the bracket: a plane that
    has just flipped starts at ``q = 0`` to rounding, and the secant then
    crawls from it, 1e-7 of the step at a time, towards a crossing near
    the step's end. And once the near end is within half the tolerance,
    the next trial is put just past the crossing on the secant. On a 1 s
    drop of ``rigid-body-ball`` these and the error test before location
    (:func:`_accept_step`) took the trials per event from 10.6 to 5.4. It
    counts the evaluations of its trials in ``counters``.

    ``dense`` (DOPRI5) locates the crossing on the trial step's
    interpolant first (:func:`_dense_crossing`); the first two Runge-Kutta
    trials are then its time and a Newton step on its slope, aimed at half
    the tolerance past the boundary, before the iteration goes on from
    the bracket they leave. Every step taken is still a Runge-Kutta step
    from ``t``, to the same tolerance: on the drop above, 1.7 such trials
    and 5.2 evaluations on the interpolant per event.
    """
    K, y_new, ystage = work.K, work.y_new, work.ystage
    kbuf, yfix, gap = work.kbuf, work.yfix, work.gap
    a, qa = 0.0, q_start
    b, qb = h, q_end
    side = 0
    width = h
    # whether the work arrays hold the step to b (the trial step's error test overwrote
    # part of them)
    at_b = False
    guess, slope, newton = -1.0, 0.0, 0
    if dense:
        guess, slope = _dense_crossing(t, y, h, q_start, q_end, event_tol, model, frame, work,
                                       in_contact, counters)
        newton = 2 if slope > 0.0 else 0
    for trial in range(1, 101):
        if qb <= event_tol or (b - a) <= 4e-16 * max(abs(t), abs(h)):
            break
        hm, width = _next_trial(a, qa, b, qb, trial, width, event_tol)
        if guess > 0.0:
            hm = guess if a < guess < b else 0.5 * (a + b)
            width = b - a
        _rk_step(t, y, f, hm, model, frame, K, y_new, ystage, kbuf, yfix, gap, in_contact,
                      scheme)
        counters[2] += n_stages(scheme)
        qm = _crossing(gap, in_contact)
        guess = -1.0
        if newton > 0:
            newton -= 1
            guess = hm - (qm - 0.5 * event_tol) / slope
        at_b = qm > 0.0
        a, qa, b, qb, side = _narrowed(hm, qm, a, qa, b, qb, side)
    if not at_b:
        # the step to b again, unless the last trial was that step
        _rk_step(t, y, f, b, model, frame, K, y_new, ystage, kbuf, yfix, gap,
                      in_contact, scheme)
        counters[2] += n_stages(scheme)
    return b


@njit(**_INNER)
def _all_finite(v):
    for x in v:
        if not np.isfinite(x):
            return False
    return True


@njit(**_JIT)
def evaluate_fixed(t, y, model, omega, n_contacts):
    """``(dy/dt, gap)`` of the model in the fixed frame at ``t`` (for set-up and checks).

    ``gap`` holds the penetration of each contact plane, then its normal force.
    """
    dydt = np.empty(y.size)
    gap = np.empty(2 * n_contacts)
    angle = omega * t
    yfix = np.empty(y.size)
    # the fixed frame turns nothing (and a state may hold an odd number of scalars)
    _frame_evaluate(t, math.cos(angle), math.sin(angle), y, model, Frame(omega, False, 0), dydt,
                    yfix, gap)
    return dydt, gap


@njit(**_JIT)
def scratch_samples(t, y, model, omega, n_contacts, start, count):
    """A model's own diagnostics at each sample: ``scratch[start:start + count]`` after evaluating.

    For models that leave their diagnostics in their ``scratch`` array (the
    whole machine). Each sample is evaluated in the fixed frame by the same
    compiled model as the integration, its segment starting at the sample
    itself (right everywhere except exactly at a step input). ``model``'s
    parameters are written: pass a copy.
    """
    out = np.zeros((t.size, count))
    dydt = np.empty(y.shape[1])
    yfix = np.empty(y.shape[1])
    gap = np.empty(2 * n_contacts)
    scratch = model.scratch
    for j in range(t.size):
        model.p[model.segment_slot] = t[j]
        angle = omega * t[j]
        _frame_evaluate(t[j], math.cos(angle), math.sin(angle), y[j], model,
                        Frame(omega, False, 0), dydt, yfix, gap)
        for k in range(count):
            out[j, k] = scratch[start + k]
    return out


@njit(**_JIT)
def initial_step(t, y, model, omega, n_contacts, rtol, atol, max_step):
    """A starting step size (Hairer's algorithm, as in scipy's ``select_initial_step``)."""
    n = y.size
    f0 = evaluate_fixed(t, y, model, omega, n_contacts)[0]
    d0 = 0.0
    d1 = 0.0
    for j in range(n):
        scale = atol[j] + rtol * abs(y[j])
        d0 += (y[j] / scale) ** 2
        d1 += (f0[j] / scale) ** 2
    d0 = np.sqrt(d0 / n)
    d1 = np.sqrt(d1 / n)
    h0 = 1e-6 if (d0 < 1e-5 or d1 < 1e-5) else 0.01 * d0 / d1
    h0 = min(h0, max_step)
    y1 = y + h0 * f0
    f1 = evaluate_fixed(t + h0, y1, model, omega, n_contacts)[0]
    d2 = 0.0
    for j in range(n):
        scale = atol[j] + rtol * abs(y[j])
        d2 += ((f1[j] - f0[j]) / scale) ** 2
    d2 = np.sqrt(d2 / n) / h0
    if d1 <= 1e-15 and d2 <= 1e-15:
        h1 = max(1e-6, h0 * 1e-3)
    else:
        h1 = (0.01 / max(d1, d2)) ** (1.0 / 8.0)
    return min(100.0 * h0, h1, max_step)


@njit(**_CORE)
def restart(t, y, f, model, frame, yfix, gap):
    """Begin a smooth segment at ``t``: the contacts there into ``gap``.

    Turns ``y`` (fixed frame) into the integrator's frame in place and
    writes its derivative into ``f``.
    """
    _to_frame(t, y, frame)
    angle = frame.speed * t
    _frame_evaluate(t, math.cos(angle), math.sin(angle), y, model, frame, f, yfix, gap)


@njit(inline="always", **_INNER)
def _accept_step(t, t_stop, y, f, h, in_contact, q_start, min_step, model, frame, rtol, atol,
                 event_tol, work, counters, max_steps, scheme, control, dense):
    """Try steps from ``(t, y)`` until one is accepted, or fail.

    A trial step that crosses a contact boundary is cut back to the
    event (:func:`_locate_event`); one whose stages alone touch the other
    side is halved (a grazing touch, at most ``MAX_GRAZING_REJECTIONS``
    times); one with a non-finite state is quartered; one whose error
    norm exceeds 1 is shortened by the usual controller. Returns
    ``(status, h, h_try, to_stop, event, h_lambda, h_next)``: the step
    taken (its end in ``work``'s ``y_new``, its contacts in ``gap_new``),
    whether it ends on ``t_stop`` or on an event, its stiffness estimate
    and the proposal for the next step. ``control[0]`` is DOPRI5's
    ``err_old``, updated at acceptance (unused by DOP853).
    """
    K, y_new, ystage = work.K, work.y_new, work.ystage
    kbuf, yfix, gap, gap_new = work.kbuf, work.yfix, work.gap, work.gap_new
    n_st = n_stages(scheme)
    exponent = ERROR_EXPONENT_45 if scheme == SCHEME_DOPRI5 else ERROR_EXPONENT
    status = ST_SUCCESS
    grazing = 0
    h_lambda = 0.0
    rejected = False
    non_finite = False
    h_next = h
    h_try = h
    to_stop = False
    event = False
    while True:
        if not h >= min_step:  # a NaN step is no step either: the state made it so
            status = ST_NON_FINITE if non_finite or not np.isfinite(h) else ST_STEP_UNDERFLOW
            break
        if counters[0] + counters[1] >= max_steps:
            # every rejected trial counts against the run's step limit, so that no input
            # retries without end
            status = ST_MAX_STEPS
            break
        h_try = min(h, t_stop - t)
        to_stop = h_try == t_stop - t
        other = _rk_step(t, y, f, h_try, model, frame, K, y_new, ystage, kbuf, yfix, gap,
                         in_contact, scheme)
        counters[2] += n_st
        q_end = _crossing(gap, in_contact)
        event = q_end > 0.0
        if event:
            # a trial that fails its error test is shortened before any location: one
            # taken too long across a stiff contact can end anywhere (seen: q = 3e45), and
            # locating on it wastes up to 100 trials
            err = _error_norm(K, h_try, y, y_new, rtol, atol, ystage, kbuf, scheme)
            if not err <= 1.0:
                counters[1] += 1
                rejected = True
                h = h_try * (max(MIN_FACTOR, SAFETY * err ** exponent)
                             if np.isfinite(err) else 0.25)
                continue
        if event:
            h_found = _locate_event(t, y, f, h_try, model, frame, work, in_contact, q_start,
                                    q_end, event_tol, counters, scheme, dense)
            if h_found < min_step:
                # a "crossing" where time cannot advance is rounding at a boundary the state
                # sits on (a penetration of a few units of its last place), found from a
                # trial too long to trust: accepting it flips a plane back and forth at one
                # instant without end. Shorten the trial instead.
                counters[1] += 1
                rejected = True
                h = 0.25 * h_try
                continue
            h_try = h_found
            to_stop = False
        elif other and grazing < MAX_GRAZING_REJECTIONS:
            # a stage touched the other side of the boundary: shorten until an end sees it
            grazing += 1
            counters[1] += 1
            h = 0.5 * h_try
            continue
        if not _all_finite(y_new):
            non_finite = True
            counters[1] += 1
            rejected = True
            h = 0.25 * h_try
            continue
        for k in range(gap.size):
            gap_new[k] = gap[k]
        h_lambda = _stiffness(K, y_new, ystage, h_try, n_st)
        err = _error_norm(K, h_try, y, y_new, rtol, atol, ystage, kbuf, scheme)
        if err < 1.0:
            factor = MAX_FACTOR if err == 0.0 else min(MAX_FACTOR, SAFETY * err ** exponent)
            if scheme == SCHEME_DOPRI5:
                factor = min(MAX_FACTOR, factor * control[0] ** PI_BETA_45)
                control[0] = max(err, CONTROL_START)
            if rejected:
                factor = min(factor, 1.0)
            h_next = h_try * factor
            if h_try < h and not rejected:
                # a step cut short by a breakpoint or an event says nothing against h
                h_next = max(h_next, h)
            break
        counters[1] += 1
        rejected = True
        # a non-finite error norm (an overflow in a state far outside any physical range)
        # shortens the step as a non-finite state does; its power would make h NaN
        h = h_try * (max(MIN_FACTOR, SAFETY * err ** exponent) if np.isfinite(err) else 0.25)
        non_finite = non_finite or not np.isfinite(err)
    return status, h, h_try, to_stop, event, h_lambda, h_next


@njit(inline="always", **_INNER)
def _sample_step(t, t_new, h_try, h_lambda, dense_limit, y, f, model, frame, in_contact, out,
                 i_out, work, counters, scheme):
    """Fill the output samples inside the accepted step ``[t, t_new]``; returns the next ``i_out``.

    By the dense output where the step resolves the fastest active mode
    (``h_lambda <= dense_limit``, the model's :data:`DENSE_LIMIT` or lower), else by
    Runge-Kutta steps from ``t``
    (:func:`_sample_by_steps`), as the interpolant amplifies a stiff
    mode's remnant on long steps.
    """
    t_out, y_out = out.times, out.states
    K, F, y_new, ystage = work.K, work.F, work.y_new, work.ystage
    kbuf, yfix, gap = work.kbuf, work.yfix, work.gap
    if i_out < t_out.size and t_out[i_out] <= t_new:
        if h_lambda > dense_limit:
            i_out = _sample_by_steps(t, t_new, y, f, model, frame, work, in_contact, t_out,
                                     i_out, y_out, counters, scheme)
        else:
            _dense_coefficients(t, y, y_new, h_try, model, frame, K, F, ystage, kbuf, yfix, gap,
                                scheme)
            if scheme == SCHEME_DOP853:
                counters[2] += N_EXT - N_STAGES - 1
            while i_out < t_out.size and t_out[i_out] <= t_new:
                _dense_eval(F, y, (t_out[i_out] - t) / h_try, y_out, i_out, scheme)
                to_fixed(t_out[i_out], y_out[i_out], frame)
                i_out += 1
    return i_out


@njit(**_INNER)
def _update_contacts(t, event, gap_now, in_contact, peak, events, n_events):
    """After an accepted step ending at ``t``: the episodes' peaks, and the events if one ended it.

    Every plane in contact keeps the largest normal force of its episode.
    At an event each plane that crossed its boundary is recorded (an
    onset, or a loss with its episode's peak) and changes its state.
    Returns the number of events stored.
    """
    n_c = in_contact.size
    for k in range(n_c):
        if in_contact[k]:
            peak[k] = max(peak[k], gap_now[n_c + k])
    if event:
        ev_time, ev_kind, ev_peak, ev_plane = (events.time, events.kind, events.peak,
                                                events.plane)
        for k in range(n_c):
            if (-1.0 if in_contact[k] else 1.0) * gap_now[k] > 0.0:
                ev_time[n_events] = t
                ev_kind[n_events] = EV_LOSS if in_contact[k] else EV_ONSET
                ev_peak[n_events] = peak[k]
                ev_plane[n_events] = k
                n_events += 1
                in_contact[k] = not in_contact[k]
                peak[k] = 0.0
    return n_events


@njit(**_INNER)
def _restart_at_breakpoint(t, y, f, model, frame, breakpoints, i_bp, yfix, gap, counters):
    """Pass the breakpoint at ``t``: the step inputs switch, ``f`` is evaluated afresh.

    The contacts at ``t`` go into ``gap``; returns the index of the next breakpoint.
    """
    while i_bp < breakpoints.size and breakpoints[i_bp] <= t:
        i_bp += 1
    model.p[model.segment_slot] = t
    # through the fixed frame, exactly as a run split here passes the state on
    to_fixed(t, y, frame)
    restart(t, y, f, model, frame, yfix, gap)
    counters[2] += 1
    return i_bp


#: Golden-section ratio of Brent's search for an episode's peak force.
_GOLD = 0.3819660112501051
#: A local maximum of the force at the step ends is searched around only when it is above
#: this share of its episode's peak so far: the step ends read a peak at most a few per
#: cent low (7.4 % at rtol 1e-6, measured), so one further below cannot raise it, and a
#: rolling contact's many small maxima cost nothing.
PEAK_SEARCH_SHARE = 0.8


@njit(**_INNER)
def _force_after(t0, y0, f0, s, k, model, frame, search, in_contact, counters, scheme):
    """The normal force at plane ``k`` a Runge-Kutta step ``s`` after ``(t0, y0, f0)``."""
    K, y_new, ystage = search.K, search.y_new, search.ystage
    kbuf, yfix, gap = search.kbuf, search.yfix, search.gap
    _rk_step(t0, y0, f0, s, model, frame, K, y_new, ystage, kbuf, yfix, gap, in_contact,
                  scheme)
    counters[2] += n_stages(scheme)
    return gap[in_contact.size + k]


@njit(**_INNER)
def _dense_force(x, t_a, y_a, t_b, y_b, t_c, k, model, frame, search, in_contact, counters,
                 scheme):
    """The normal force at plane ``k`` at ``t_a + x`` from the dense output of the step
    around it (``search.dense_a`` for ``(t_a, t_b]``, ``search.dense_b`` for ``(t_b, t_c]``)
    and one evaluation."""
    kbuf, yfix, gap = search.kbuf, search.yfix, search.gap
    dense_a, dense_b, state = search.dense_a, search.dense_b, search.state
    t = t_a + x
    if t_b > t_a and t <= t_b:
        _evaluate_interpolated(dense_a, y_a, x / (t_b - t_a), t, state, 0, model, frame, kbuf,
                               yfix, gap, scheme)
    else:
        _evaluate_interpolated(dense_b, y_b, (t - t_b) / (t_c - t_b), t, state, 0, model,
                               frame, kbuf, yfix, gap, scheme)
    counters[2] += 1
    return gap[in_contact.size + k]


@njit(**_INNER)
def _force_at(x, t_a, y_a, f_a, t_b, y_b, f_b, t_c, k, model, frame, search, in_contact,
              counters, scheme, dense):
    """The force at ``t_a + x`` over two smooth steps, each from its own start: ``(t_a, y_a)``
    up to ``t_b``, ``(t_b, y_b)`` beyond, so that no trial step is longer than a taken one.
    ``dense``: from the steps' dense output instead (:func:`_dense_force`)."""
    if dense:
        return _dense_force(x, t_a, y_a, t_b, y_b, t_c, k, model, frame, search, in_contact,
                            counters, scheme)
    t = t_a + x
    if t <= t_b or t_b <= t_a:
        return _force_after(t_a, y_a, f_a, x, k, model, frame, search, in_contact, counters,
                            scheme)
    return _force_after(t_b, y_b, f_b, t - t_b, k, model, frame, search, in_contact, counters,
                        scheme)


@njit(**_INNER)
def _peak_force(t_a, y_a, f_a, t_b, y_b, f_b, t_c, k, model, frame, search, in_contact, rtol,
                counters, known, scheme, dense):
    """The largest normal force at plane ``k`` over ``(t_a, t_c]`` (Brent's minimisation of
    ``-F``, golden sections with parabolic steps), ``t_b`` the step end between.

    ``known = (F(t_a), F(t_b), F(t_c))``, the forces at the three step ends,
    when ``t_b`` lies between (the search around a local maximum at ``t_b``):
    Brent starts from them, with a parabolic step through all three, rather
    than spend a trial on ``F(t_b)``. Near its peak the force is quadratic
    in time, so locating the time to ``sqrt(rtol)`` of the interval gives
    the force to about ``rtol``.
    """
    a, b = 0.0, t_c - t_a
    d = e = 0.0
    if t_b > t_a:
        x, fx = t_b - t_a, -known[1]
        # the better end is the second-best point, the other the third
        if known[2] >= known[0]:
            w, fw, v, fv = b, -known[2], a, -known[0]
        else:
            w, fw, v, fv = a, -known[0], b, -known[2]
        e = b - a  # lets the first step be the parabola's
    else:
        x = w = v = _GOLD * (b - a)
        fx = fw = fv = -_force_at(x, t_a, y_a, f_a, t_b, y_b, f_b, t_c, k, model, frame,
                                  search, in_contact, counters, scheme, dense)
    # the time to sqrt(rtol) of the interval searched
    tol1 = math.sqrt(max(rtol, 1e-15)) * (t_c - t_a) + 1e-300
    for _ in range(60):
        m = 0.5 * (a + b)
        tol2 = 2.0 * tol1
        if abs(x - m) <= tol2 - 0.5 * (b - a):
            break
        parabolic = False
        if abs(e) > tol1:
            r = (x - w) * (fx - fv)
            q = (x - v) * (fx - fw)
            pp = (x - v) * q - (x - w) * r
            q = 2.0 * (q - r)
            if q > 0.0:
                pp = -pp
            q = abs(q)
            if abs(pp) < abs(0.5 * q * e) and q * (a - x) < pp < q * (b - x):
                e, d = d, pp / q
                parabolic = True
                if (x + d) - a < tol2 or b - (x + d) < tol2:
                    d = tol1 if x < m else -tol1
        if not parabolic:
            e = (b - x) if x < m else (a - x)
            d = _GOLD * e
        u = x + (d if abs(d) >= tol1 else (tol1 if d > 0 else -tol1))
        u = min(max(u, a + 1e-300), b)
        fu = -_force_at(u, t_a, y_a, f_a, t_b, y_b, f_b, t_c, k, model, frame, search,
                        in_contact, counters, scheme, dense)
        if fu <= fx:
            if u >= x:
                a = x
            else:
                b = x
            v, fv, w, fw, x, fx = w, fw, x, fx, u, fu
        else:
            if u < x:
                a = u
            else:
                b = u
            if fu <= fw or w == x:
                v, fv, w, fw = w, fw, u, fu
            elif fu <= fv or v == x or v == w:
                v, fv = u, fu
    return -fx, x


@njit(**_INNER)
def _searched_peak(t_a, y_a, f_a, t_b, y_b, f_b, t_c, k, known, model, frame, search,
                   in_contact, rtol, counters, scheme, dense):
    """The peak force at plane ``k`` over ``(t_a, t_c]`` by :func:`_peak_force`; searched on
    the dense output, the time found is evaluated by a Runge-Kutta step (the interpolant's
    own maximum reads high: the search maximises its error too)."""
    found, x = _peak_force(t_a, y_a, f_a, t_b, y_b, f_b, t_c, k, model, frame, search,
                           in_contact, rtol, counters, known, scheme, dense)
    if dense:
        found = _force_at(x, t_a, y_a, f_a, t_b, y_b, f_b, t_c, k, model, frame, search,
                          in_contact, counters, scheme, False)
    return found


@njit(**_INNER)
def refine_peaks(t, t_new, y, f, gap_now, gap_new, in_contact, peak, event, to_stop, model,
                  frame, rtol, history, search, counters, scheme, K, dense):
    """Raise each plane's episode peak to the largest force between the step ends around it.

    The integrator sees the normal force at step ends only, which an
    impact's peak falls between. Where the end values of a plane in
    contact have a local maximum at ``t`` (the previous step's end) above
    :data:`PEAK_SEARCH_SHARE` of the episode's peak so far, the peak lies
    within the two steps around it; where a contact begins and
    ends within the step just taken, within that one. Both are searched
    (:func:`_peak_force`): from the steps' own start states by Runge-Kutta
    steps, or, if ``dense``, on their dense output (DOPRI5's, whose
    samples come from it too), one evaluation a trial. Then the step just
    taken becomes the previous one (``history``, a :class:`PeakHistory`).
    ``K`` holds the stages of the step just taken.
    """
    y_back, f_back, force_back = history.y, history.f, history.force
    marks, k_back = history.marks, history.stages
    n_c = in_contact.size
    n = y.size
    # the dense outputs are made once a call: the two kinds of search below need
    # marks[1] > 0 and <= 0, so one call makes only one kind
    prepared = False
    for k in range(n_c):
        if not in_contact[k]:
            continue
        now, new = gap_now[n_c + k], gap_new[n_c + k]
        if (marks[1] > 0.0 and now >= force_back[k] and now > new
                and now > PEAK_SEARCH_SHARE * peak[k]):
            if dense and not prepared:
                # the dense outputs of the step before and of the step just taken
                _dense_coefficients_45(k_back, search.dense_a, t - marks[0])
                _dense_coefficients_45(K, search.dense_b, t_new - t)
                prepared = True
            found = _searched_peak(marks[0], y_back, f_back, t, y, f, t_new, k,
                                   (force_back[k], now, new), model, frame, search, in_contact,
                                   rtol, counters, scheme, dense)
            peak[k] = max(peak[k], found)
        elif marks[1] <= 0.0 and event and gap_new[k] < 0.0:
            # a contact that ends with the step it began with (a loss ends this step)
            if dense and not prepared:
                _dense_coefficients_45(K, search.dense_b, t_new - t)
                prepared = True
            found = _searched_peak(t, y, f, t, y, f, t_new, k, (0.0, 0.0, 0.0), model, frame,
                                   search, in_contact, rtol, counters, scheme, dense)
            peak[k] = max(peak[k], found)
    for j in range(n):
        y_back[j] = y[j]
        f_back[j] = f[j]
    for k in range(n_c):
        force_back[k] = gap_now[n_c + k]
    marks[0] = t
    marks[1] = 0.0 if (event or to_stop) else 1.0
    if dense and marks[1] > 0.0:
        # the next search may reach back into this step (only planes in contact search)
        for k in range(n_c):
            if in_contact[k]:
                for r in range(n_stages(scheme) + 1):
                    for j in range(n):
                        k_back[r, j] = K[r, j]
                break


_F1, _F2 = types.float64[::1], types.float64[:, ::1]
#: The types :func:`refine_peaks` is compiled for, as :func:`march` calls it (the arrays as
#: ``integration.loop_at`` makes them; ``tests/unit/test_integrator.py`` checks that they
#: are those of a real call).
PEAK_SEARCH = types.void(
    types.float64, types.float64, _F1, _F1, _F1, _F1, types.boolean[::1], _F1, types.boolean,
    types.boolean,
    types.NamedTuple((types.int64, types.int64, _F1, types.int64[::1], _F2, _F1), Model),
    types.NamedTuple((types.float64, types.boolean, types.int64), Frame), types.float64,
    types.NamedTuple((_F1, _F1, _F1, _F1, _F2), PeakHistory),
    types.NamedTuple((_F2, _F1, _F1, _F1, _F1, _F1, _F2, _F2, _F2), PeakScratch),
    types.int64[::1], types.int64, _F2, types.boolean)
_PEAK_SEARCH_FUNCTION = types.FunctionType(PEAK_SEARCH)
_PEAK_SEARCH_ADDRESS: list[int] = []


def peak_search_address() -> int:
    """The address of the compiled :func:`refine_peaks`, which :func:`march` calls by it.

    Called by address, the peak search is compiled once, on its own (by
    the second process of ``engine.core.prepare`` on a first run), not
    linked into the stepping loop and optimised again there. The first
    call in a process compiles it or loads it from numba's cache.

    >>> peak_search_address() > 0
    True
    """
    if not _PEAK_SEARCH_ADDRESS:
        refine_peaks.compile(PEAK_SEARCH.args)
        _PEAK_SEARCH_ADDRESS.append(_get_jit_address(refine_peaks, PEAK_SEARCH))
    return _PEAK_SEARCH_ADDRESS[0]


@intrinsic
def peak_search_at(typingctx, address):
    """:func:`refine_peaks` at ``address`` as numba's first-class function (compiled code
    only), called through its native address as the model's evaluation is
    (``physics.models.evaluation_at``)."""
    if not isinstance(address, types.Integer):
        return None

    def codegen(context, builder, signature, args):
        function = cgutils.create_struct_proxy(_PEAK_SEARCH_FUNCTION)(context, builder)
        function.c_addr = cgutils.get_null_value(cgutils.voidptr_t)
        function.py_addr = cgutils.get_null_value(cgutils.voidptr_t)
        function.jit_addr = builder.inttoptr(args[0], cgutils.voidptr_t)
        return function._getvalue()

    return _PEAK_SEARCH_FUNCTION(address), codegen


@njit(**_CORE)
def march(clock, t_end, y, f, contacts, model, frame, tolerances, max_step, max_steps, out,
           events, breakpoints, cursor, work, counters, peaks, control, pause_steps):
    """The stepping loop: advance ``(t, y, f)`` in place until ``t_end`` or a stop.

    ``clock = [t, h]``, the time and the next trial step, is updated in place
    with the state, so that whenever the caller sees the arrays they agree.

    Compiled without numba's reference counting (nothing here allocates),
    which keeps array views out of the hot loop. ``y`` and ``f`` are in
    the integrator's ``frame`` (a :class:`Frame`; :func:`_to_frame`).
    ``contacts`` (:class:`Contacts`) are each plane's contact state, its
    episode's peak force and the contacts at ``t`` (updated in place);
    ``tolerances`` a :class:`Tolerances`; ``out`` the output times and rows
    (:class:`Output`), ``events`` the event arrays (:class:`Events`),
    ``cursor = [i_out, i_bp, n_events]`` the next output row, next
    breakpoint and number of events (updated in place), ``work`` the scratch
    arrays (a :class:`WorkArrays`) and ``counters`` accumulates ``[steps,
    rejected, rhs evaluations]``; ``peaks`` (a :class:`PeakSearch`) holds what
    :func:`refine_peaks` keeps between steps;
    ``control`` the step control's memory (DOPRI5's
    ``err_old``, reset at each breakpoint). Returns the status;
    ``ST_EVENTS_FULL`` asks the caller for larger event arrays, ``ST_PAUSED``
    says that ``pause_steps`` steps are done: called again with the same
    arrays, the loop goes on exactly as if it had not stopped. ``max_steps``
    bounds the steps tried, accepted or rejected, of the whole run.
    """
    n = y.size
    in_contact, peak, gap_now = contacts.in_contact, contacts.peak, contacts.gap
    search_peaks = peak_search_at(peaks.address)
    rtol, atol, event_tol = tolerances.rtol, tolerances.atol, tolerances.event_tol
    dense_limit, scheme = tolerances.dense_limit, tolerances.scheme
    dense_events = tolerances.dense_events
    n_st = n_stages(scheme)
    # DOPRI5 sampled by its dense output everywhere: the peaks are searched on it too
    dense_peaks = scheme == SCHEME_DOPRI5 and not dense_limit < np.inf
    # and, if asked, the events located on it first
    dense_location = dense_events and scheme == SCHEME_DOPRI5
    K, y_new, yfix, gap, gap_new = work.K, work.y_new, work.yfix, work.gap, work.gap_new
    i_out, i_bp, n_events = cursor[0], cursor[1], cursor[2]
    t, h = clock[0], clock[1]
    status = ST_SUCCESS
    pause_at = counters[0] + pause_steps
    while t < t_end:
        if counters[0] + counters[1] >= max_steps:
            status = ST_MAX_STEPS
            break
        if counters[0] >= pause_at:
            status = ST_PAUSED
            break
        if n_events + in_contact.size > events.time.size:
            status = ST_EVENTS_FULL
            break
        t_stop = t_end
        if i_bp < breakpoints.size and breakpoints[i_bp] < t_stop:
            t_stop = breakpoints[i_bp]
        min_step = 10.0 * abs(np.nextafter(t, np.inf) - t)
        q_start = min(_crossing(gap_now, in_contact), 0.0)
        status, h, h_try, to_stop, event, h_lambda, h_next = _accept_step(
            t, t_stop, y, f, h, in_contact, q_start, min_step, model, frame, rtol, atol,
            event_tol, work, counters, max_steps, scheme, control, dense_location)
        if status != ST_SUCCESS:
            break
        counters[0] += 1
        t_new = t_stop if to_stop else t + h_try
        i_out = _sample_step(t, t_new, h_try, h_lambda, dense_limit, y, f, model, frame,
                             in_contact, out, i_out, work, counters, scheme)
        search_peaks(t, t_new, y, f, gap_now, gap_new, in_contact, peak, event, to_stop,
                     model, frame, rtol, peaks.history, peaks.scratch, counters, scheme, K,
                     dense_peaks)
        t = t_new
        for j in range(n):
            y[j] = y_new[j]
            f[j] = K[n_st, j]
        for k in range(gap_now.size):
            gap_now[k] = gap_new[k]
        n_events = _update_contacts(t, event, gap_now, in_contact, peak, events, n_events)
        if to_stop and t < t_end:
            # a breakpoint: a new smooth segment switches the step inputs; restart f there
            i_bp = _restart_at_breakpoint(t, y, f, model, frame, breakpoints, i_bp, yfix, gap,
                                          counters)
            # as at the start of a call: a run continued from a breakpoint is the same run
            control[0] = CONTROL_START
            for k in range(gap_now.size):
                gap_now[k] = gap[k]
        h = min(h_next, max_step)
    cursor[0], cursor[1], cursor[2] = i_out, i_bp, n_events
    clock[0], clock[1] = t, h
    return status
