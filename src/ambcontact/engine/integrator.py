"""Compiled adaptive DOP853 integrator with contact events and breakpoints.

The scheme is Dormand and Prince's explicit Runge-Kutta method of order 8
with the 5th/3rd-order error estimate and the 7th-order dense output
(Hairer, Norsett and Wanner, *Solving ODEs I*, II.10), with the
coefficients of :mod:`scipy.integrate` (the same algorithm scipy's
``DOP853`` runs, compiled here with numba and driven by the compiled
right-hand side :func:`ambcontact.physics.rhs.rhs`).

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
from numba import njit
from scipy.integrate._ivp import dop853_coefficients as _dop

from ..physics import layout as L
from ..physics.rhs import evaluate, rhs, spin_phasor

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

_JIT = {"cache": True, "error_model": "numpy"}
# The stepping core allocates nothing, so it is compiled without numba's
# reference counting: with it, every array passed between the inlined
# kernels costs atomic increments in the innermost loop (measured: 3x).
# The model is compiled once, in _frame_evaluate, which every stage calls
# (not inlined by numba): inlining it at each of the 28 call sites took
# 51 s of the first compilation against 13 s now, for a run time within
# 2 % (interleaved runs of Figs 1 and 4). The step functions are separate
# calls too, for the same reason.
_CORE = {**_JIT, "_nrt": False}

SAFETY = 0.9
MIN_FACTOR = 0.2
MAX_FACTOR = 10.0
ERROR_EXPONENT = -1.0 / 8.0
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

# event kinds
EV_ONSET = 1
EV_LOSS = -1


@njit(inline="always", **_JIT)
def _rotate_pairs(v, c, s):
    """Rotate every ``(x, y)`` pair of ``v`` in place by the angle with ``cos, sin = c, s``."""
    for j in range(0, v.size, 2):
        x, y = v[j], v[j + 1]
        v[j] = c * x - s * y
        v[j + 1] = s * x + c * y


@njit(inline="always", **_JIT)
def _to_fixed(t, y, p, ip):
    """State ``y`` at time ``t`` from the integrator's frame to the fixed frame, in place."""
    if ip[L.IP_FRAME] == L.FRAME_ROTATING:
        angle = p[L.P_SPEED] * t
        _rotate_pairs(y, math.cos(angle), math.sin(angle))


@njit(inline="always", **_JIT)
def _to_frame(t, y, p, ip):
    """State ``y`` at time ``t`` from the fixed frame to the integrator's frame, in place."""
    if ip[L.IP_FRAME] == L.FRAME_ROTATING:
        angle = p[L.P_SPEED] * t
        _rotate_pairs(y, math.cos(angle), -math.sin(angle))


@njit(**_CORE)
def _frame_evaluate(t, c, s, y, p, ip, dydt, yfix):
    """Derivative of a state in the integrator's frame; returns ``(penetration, normal force)``.

    ``c, s = cos, sin(Omega t)``. In the rotating frame ``Y = y e^{-i
    Omega t}`` pair by pair, so ``dY/dt = e^{-i Omega t} f(t, y) - i Omega
    Y``: the state is turned to the fixed frame (into the scratch array
    ``yfix``), the model is evaluated there as written (the nonlinear
    AMB is not rotationally symmetric), and its derivative is turned
    back. In the fixed frame the rotations are by exactly zero (``c, s =
    1, 0``), which leaves every number unchanged.
    """
    w = p[L.P_SPEED]
    cf, sf = c, s
    if ip[L.IP_FRAME] != L.FRAME_ROTATING:
        w, cf, sf = 0.0, 1.0, 0.0
    for j in range(y.size):
        yfix[j] = y[j]
    _rotate_pairs(yfix, cf, sf)
    v = evaluate(t, c, s, yfix, p, ip, dydt)
    for j in range(0, y.size, 2):
        dx, dy = dydt[j], dydt[j + 1]
        dydt[j] = cf * dx + sf * dy + w * y[j + 1]
        dydt[j + 1] = cf * dy - sf * dx - w * y[j]
    return v[L.D_PENETRATION], v[L.D_NORMAL_FORCE]


@njit(inline="always", **_JIT)
def _stage(K, s, t, c0, s0, y, h, a, c, p, ip, ystage, kbuf, yfix):
    """Stage ``s``: ``K[s] = f(t + c h, y + h sum_k a[k] K[k])``; returns its penetration.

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
    cs, ss = spin_phasor(c0, s0, p[L.P_SPEED] * c * h)
    delta = _frame_evaluate(t + c * h, cs, ss, ystage, p, ip, kbuf, yfix)[0]
    for j in range(n):
        K[s, j] = kbuf[j]
    return delta


@njit(inline="always", **_JIT)
def _rk_step(t, y, f, h, p, ip, K, y_new, ystage, kbuf, yfix, in_contact):
    """One DOP853 step of size ``h``; fills ``K`` and ``y_new``.

    Returns ``(other_side, penetration, normal_force)``: whether an
    intermediate stage saw the other side of the contact boundary, and
    the contact state at the end of the step (from its FSAL evaluation).
    """
    n = y.size
    for j in range(n):
        K[0, j] = f[j]
    other_side = False
    c0, s0 = math.cos(p[L.P_SPEED] * t), math.sin(p[L.P_SPEED] * t)
    for s in range(1, N_STAGES):
        delta = _stage(K, s, t, c0, s0, y, h, A[s], C[s], p, ip, ystage, kbuf, yfix)
        if (delta > 0.0) != in_contact:
            other_side = True
    for j in range(n):
        y_new[j] = y[j]
    for k in range(N_STAGES):
        if B[k] != 0.0:
            bk = h * B[k]
            for j in range(n):
                y_new[j] += bk * K[k, j]
    cs, ss = spin_phasor(c0, s0, p[L.P_SPEED] * h)
    delta, fn = _frame_evaluate(t + h, cs, ss, y_new, p, ip, kbuf, yfix)
    for j in range(n):
        K[N_STAGES, j] = kbuf[j]
    return other_side, delta, fn


# The same step as a separate function, for the event search: the hot loop
# inlines _rk_step, the rare event search calls this copy.
_rk_step_call = njit(**_CORE)(_rk_step.py_func)


@njit(inline="always", **_JIT)
def _stiffness(K, y_new, ystage, h):
    """Hairer's estimate of ``|h lambda|`` for the step just taken (DOP853's stiffness test).

    Stage 12 and the FSAL evaluation are both at ``t + h``; their
    difference over the difference of their arguments is the largest
    eigenvalue of the Jacobian along that direction.
    """
    num = 0.0
    den = 0.0
    for j in range(y_new.size):
        num += (K[N_STAGES, j] - K[N_STAGES - 1, j]) ** 2
        den += (y_new[j] - ystage[j]) ** 2
    if den == 0.0:
        return 0.0
    return abs(h) * math.sqrt(num / den)


@njit(inline="always", **_JIT)
def _error_norm(K, h, y, y_new, rtol, atol, e5, e3):
    """DOP853's combined 5th/3rd-order error norm (scipy's formula).

    ``e5`` and ``e3`` are scratch arrays of the state's length.
    """
    n = y.size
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


@njit(**_CORE)
def _dense_coefficients(t, y, y_new, h, p, ip, K, F, ystage, kbuf, yfix):
    """The 7 coefficient rows of the dense output of the step just taken."""
    n = y.size
    c0, s0 = math.cos(p[L.P_SPEED] * t), math.sin(p[L.P_SPEED] * t)
    for s in range(N_STAGES + 1, N_EXT):
        i = s - N_STAGES - 1
        _stage(K, s, t, c0, s0, y, h, A_EXTRA[i], C_EXTRA[i], p, ip, ystage, kbuf, yfix)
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


@njit(inline="always", **_JIT)
def _dense_eval(F, y, x, out, row):
    """Evaluate the dense output at the fraction ``x`` of the step into ``out[row]``."""
    n = y.size
    for j in range(n):
        acc = 0.0
        for i in range(N_DENSE):
            acc += F[N_DENSE - 1 - i, j]
            if i % 2 == 0:
                acc *= x
            else:
                acc *= 1.0 - x
        out[row, j] = acc + y[j]


@njit(**_CORE)
def _sample_by_steps(t, t_new, y, f, p, ip, K, y_new, ystage, kbuf, yfix, in_contact, t_out,
                     i_out, y_out, keep, counters):
    """Samples in ``(t, t_new]`` by Runge-Kutta steps from ``t``; returns the next ``i_out``.

    Used for steps too long for the dense output (``|h lambda| >
    DENSE_LIMIT``): in the rotating frame the steps of a settled rub go
    up to the stability limit of the TDB's contact mode, and the 7th-order
    interpolant amplifies that mode's small remnant up to 100-fold between
    step ends (measured 2e-6 c_r in the TDB position at rtol 1e-8, against
    1e-10 at the step ends). A step to each sample is as accurate as an
    accepted step, for 12 evaluations a sample. ``keep``
    (two spare rows) holds the accepted step's end state and derivative,
    which ``K`` and ``y_new`` carry again on return.
    """
    n = y.size
    for j in range(n):
        keep[0, j] = y_new[j]
        keep[1, j] = K[N_STAGES, j]
    while i_out < t_out.size and t_out[i_out] <= t_new:
        if t_out[i_out] == t_new:
            for j in range(n):
                y_out[i_out, j] = keep[0, j]
        else:
            _rk_step_call(t, y, f, t_out[i_out] - t, p, ip, K, y_new, ystage, kbuf, yfix,
                          in_contact)
            counters[2] += N_STAGES
            for j in range(n):
                y_out[i_out, j] = y_new[j]
        _to_fixed(t_out[i_out], y_out[i_out], p, ip)
        i_out += 1
    for j in range(n):
        y_new[j] = keep[0, j]
        K[N_STAGES, j] = keep[1, j]
    return i_out


@njit(**_CORE)
def _locate_event(t, y, f, h, p, ip, K, y_new, ystage, kbuf, yfix, in_contact, q_start, q_end,
                  event_tol):
    """Shorten the step to the contact boundary; returns ``(h, penetration, normal force)``.

    ``q`` is the penetration signed so that the boundary is crossed when
    ``q > 0``. On return ``K`` and ``y_new`` hold the step to the far side
    of the boundary, within ``event_tol`` of it.
    """
    sign = -1.0 if in_contact else 1.0
    a, qa = 0.0, q_start
    b, qb = h, q_end
    side = 0
    for _ in range(100):
        if qb <= event_tol or (b - a) <= 4e-16 * max(abs(t), abs(h)):
            break
        hm = (a * qb - b * qa) / (qb - qa)
        if not (a < hm < b):
            hm = 0.5 * (a + b)
        qm = sign * _rk_step_call(t, y, f, hm, p, ip, K, y_new, ystage, kbuf, yfix,
                                    in_contact)[1]
        if qm > 0.0:
            b, qb = hm, qm
            if side == 1:
                qa *= 0.5
            side = 1
        else:
            a, qa = hm, qm
            if side == -1:
                qb *= 0.5
            side = -1
    _, delta, fn = _rk_step_call(t, y, f, b, p, ip, K, y_new, ystage, kbuf, yfix, in_contact)
    return b, delta, fn


@njit(inline="always", **_JIT)
def _all_finite(v):
    for x in v:
        if not np.isfinite(x):
            return False
    return True


@njit(**_JIT)
def _grow(arr):
    out = np.empty(2 * arr.size, dtype=arr.dtype)
    out[: arr.size] = arr
    return out


@njit(**_JIT)
def initial_step(t, y, p, ip, rtol, atol, max_step):
    """A starting step size (Hairer's algorithm, as in scipy's ``select_initial_step``)."""
    n = y.size
    f0 = np.empty(n)
    rhs(t, y, p, ip, f0)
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
    f1 = np.empty(n)
    rhs(t + h0, y1, p, ip, f1)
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


@njit(inline="always", **_JIT)
def _restart(t, y, f, p, ip, yfix):
    """Begin a smooth segment at ``t``; returns the penetration.

    Turns ``y`` (fixed frame) into the integrator's frame in place and
    writes its derivative into ``f``.
    """
    _to_frame(t, y, p, ip)
    angle = p[L.P_SPEED] * t
    return _frame_evaluate(t, math.cos(angle), math.sin(angle), y, p, ip, f, yfix)[0]


@njit(inline="always", **_JIT)
def _accept_step(t, t_stop, y, f, h, in_contact, q_start, min_step, p, ip, rtol, atol,
                 event_tol, work, counters):
    """Try steps from ``(t, y)`` until one is accepted, or fail.

    A trial step that crosses the contact boundary is cut back to the
    event (:func:`_locate_event`); one whose stages alone touch the other
    side is halved (a grazing touch, at most ``MAX_GRAZING_REJECTIONS``
    times); one with a non-finite state is quartered; one whose error
    norm exceeds 1 is shortened by the usual controller. Returns
    ``(status, h, h_try, to_stop, event, delta_new, fn_new, h_lambda,
    h_next)``: the step taken (its end in ``work``'s ``y_new``), whether
    it ends on ``t_stop`` or on an event, its end's penetration and normal
    force, its stiffness estimate and the proposal for the next step.
    """
    K, y_new, ystage, kbuf, yfix = work[0], work[2], work[3], work[4], work[5]
    sign = -1.0 if in_contact else 1.0
    status = ST_SUCCESS
    grazing = 0
    h_lambda = 0.0
    rejected = False
    non_finite = False
    h_next = h
    h_try = h
    to_stop = False
    event = False
    delta_new = 0.0
    fn_new = 0.0
    while True:
        if h < min_step:
            status = ST_NON_FINITE if non_finite else ST_STEP_UNDERFLOW
            break
        h_try = min(h, t_stop - t)
        to_stop = h_try == t_stop - t
        other, delta_new, fn_new = _rk_step(t, y, f, h_try, p, ip, K, y_new, ystage, kbuf,
                                            yfix, in_contact)
        counters[2] += N_STAGES
        q_end = sign * delta_new
        event = q_end > 0.0
        if event:
            h_try, delta_new, fn_new = _locate_event(t, y, f, h_try, p, ip, K, y_new, ystage,
                                                     kbuf, yfix, in_contact, q_start, q_end,
                                                     event_tol)
            to_stop = False
            counters[2] += 2 * N_STAGES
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
        h_lambda = _stiffness(K, y_new, ystage, h_try)
        err = _error_norm(K, h_try, y, y_new, rtol, atol, ystage, kbuf)
        if err < 1.0:
            factor = MAX_FACTOR if err == 0.0 else min(MAX_FACTOR,
                                                       SAFETY * err ** ERROR_EXPONENT)
            if rejected:
                factor = min(factor, 1.0)
            h_next = h_try * factor
            if h_try < h and not rejected:
                # a step cut short by a breakpoint or an event says nothing against h
                h_next = max(h_next, h)
            break
        counters[1] += 1
        rejected = True
        h = h_try * max(MIN_FACTOR, SAFETY * err ** ERROR_EXPONENT)
    return status, h, h_try, to_stop, event, delta_new, fn_new, h_lambda, h_next


@njit(inline="always", **_JIT)
def _sample_step(t, t_new, h_try, h_lambda, y, f, p, ip, in_contact, out, i_out, work,
                 counters):
    """Fill the output samples inside the accepted step ``[t, t_new]``; returns the next ``i_out``.

    By the dense output where the step resolves the fastest active mode
    (``h_lambda <= DENSE_LIMIT``), else by Runge-Kutta steps from ``t``
    (:func:`_sample_by_steps`), as the interpolant amplifies a stiff
    mode's remnant on long steps.
    """
    t_out, y_out = out
    K, F, y_new, ystage, kbuf, yfix = work
    if i_out < t_out.size and t_out[i_out] <= t_new:
        if h_lambda > DENSE_LIMIT:
            # F (the dense output's rows) is free here: it keeps the step's end
            i_out = _sample_by_steps(t, t_new, y, f, p, ip, K, y_new, ystage, kbuf, yfix,
                                     in_contact, t_out, i_out, y_out, F, counters)
        else:
            _dense_coefficients(t, y, y_new, h_try, p, ip, K, F, ystage, kbuf, yfix)
            counters[2] += N_EXT - N_STAGES - 1
            while i_out < t_out.size and t_out[i_out] <= t_new:
                _dense_eval(F, y, (t_out[i_out] - t) / h_try, y_out, i_out)
                _to_fixed(t_out[i_out], y_out[i_out], p, ip)
                i_out += 1
    return i_out


@njit(inline="always", **_JIT)
def _record_event(t, in_contact, peak, events, n_events):
    """Store the contact event at ``t`` (onset, or loss with its episode's peak force)."""
    ev_time, ev_kind, ev_peak = events
    ev_time[n_events] = t
    ev_kind[n_events] = EV_LOSS if in_contact else EV_ONSET
    ev_peak[n_events] = peak
    return n_events + 1


@njit(inline="always", **_JIT)
def _restart_at_breakpoint(t, y, f, p, ip, breakpoints, i_bp, yfix, counters):
    """Pass the breakpoint at ``t``: the step inputs switch, ``f`` is evaluated afresh.

    Returns the penetration at ``t`` and the index of the next breakpoint.
    """
    while i_bp < breakpoints.size and breakpoints[i_bp] <= t:
        i_bp += 1
    p[L.P_SEGMENT_START] = t
    # through the fixed frame, exactly as a run split here passes the state on
    _to_fixed(t, y, p, ip)
    delta = _restart(t, y, f, p, ip, yfix)
    counters[2] += 1
    return delta, i_bp


@njit(**_CORE)
def _march(t, t_end, y, f, delta, h, in_contact, peak, p, ip, rtol, atol, max_step, max_steps,
           out, events, breakpoints, cursor, work, counters):
    """The stepping loop: advance ``(t, y, f)`` in place until ``t_end`` or a stop.

    Compiled without numba's reference counting (nothing here allocates),
    which keeps array views out of the hot loop. ``y`` and ``f`` are in
    the integrator's frame (:func:`_to_frame`). ``out = (t_out, y_out)``
    are the output times and rows, ``events = (ev_time, ev_kind,
    ev_peak)`` the event arrays, ``cursor = [i_out, i_bp, n_events]``
    the next output row, next breakpoint and number of events (updated
    in place), ``work`` the scratch arrays ``(K, F, y_new, ystage, kbuf,
    yfix)`` and ``counters`` accumulates ``[steps, rejected, rhs
    evaluations]``. Returns ``(status, t, penetration, h, in_contact,
    peak)``; ``ST_EVENTS_FULL`` asks the caller for larger event arrays.
    """
    n = y.size
    K, y_new, yfix = work[0], work[2], work[5]
    i_out, i_bp, n_events = cursor[0], cursor[1], cursor[2]
    status = ST_SUCCESS
    event_tol = 1e-2 * rtol * p[L.P_CLEARANCE]
    while t < t_end:
        if counters[0] >= max_steps:
            status = ST_MAX_STEPS
            break
        if n_events >= events[0].size:
            status = ST_EVENTS_FULL
            break
        t_stop = t_end
        if i_bp < breakpoints.size and breakpoints[i_bp] < t_stop:
            t_stop = breakpoints[i_bp]
        min_step = 10.0 * abs(np.nextafter(t, np.inf) - t)
        q_start = min((-1.0 if in_contact else 1.0) * delta, 0.0)
        status, h, h_try, to_stop, event, delta_new, fn_new, h_lambda, h_next = _accept_step(
            t, t_stop, y, f, h, in_contact, q_start, min_step, p, ip, rtol, atol, event_tol,
            work, counters)
        if status != ST_SUCCESS:
            break
        counters[0] += 1
        t_new = t_stop if to_stop else t + h_try
        i_out = _sample_step(t, t_new, h_try, h_lambda, y, f, p, ip, in_contact, out, i_out,
                             work, counters)
        t = t_new
        delta = delta_new
        for j in range(n):
            y[j] = y_new[j]
            f[j] = K[N_STAGES, j]
        if in_contact:
            peak = max(peak, fn_new)
        if event:
            n_events = _record_event(t, in_contact, peak, events, n_events)
            in_contact = not in_contact
            peak = 0.0
        if to_stop and t < t_end:
            # a breakpoint: a new smooth segment switches the step inputs; restart f there
            delta, i_bp = _restart_at_breakpoint(t, y, f, p, ip, breakpoints, i_bp, yfix,
                                                 counters)
        h = min(h_next, max_step)
    cursor[0], cursor[1], cursor[2] = i_out, i_bp, n_events
    return status, t, delta, h, in_contact, peak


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
    in_contact : bool
        Contact state at ``t``.
    peak : float
        Peak normal force of the contact episode under way at ``t`` (N).
    y_out : ndarray
        The state at each output time (NaN rows past a failure).
    n_out : int
        Output rows filled.
    ev_time, ev_kind, ev_peak : ndarray
        Contact events located in this call: time (s), kind (``EV_ONSET``
        or ``EV_LOSS``), and at a loss the peak normal force of its episode (N).
    n_steps, n_rejected, n_rhs : int
        Accepted steps, rejected steps and right-hand-side evaluations.
    """

    status: int
    t: float
    y: np.ndarray
    h: float
    in_contact: bool
    peak: float
    y_out: np.ndarray
    n_out: int
    ev_time: np.ndarray
    ev_kind: np.ndarray
    ev_peak: np.ndarray
    n_steps: int
    n_rejected: int
    n_rhs: int


def integrate(t0, t_end, y0, h, in_contact, peak, p, ip, rtol, atol, max_step, max_steps,
              t_out, breakpoints) -> Segment:
    """Integrate from ``t0`` to ``t_end``; sample the state at the times ``t_out``.

    Parameters
    ----------
    t0, t_end : float
        Start and end time (s).
    y0 : ndarray
        State at ``t0``.
    h : float
        First trial step (s); the last accepted proposal is returned so
        that a run split into segments continues seamlessly.
    in_contact : bool
        Contact state at ``t0`` (decides which side of an exact zero of
        the penetration the run starts on).
    peak : float
        Peak normal force of the contact episode under way at ``t0``.
    p, ip : ndarray
        Packed float and integer parameters (``p[P_SEGMENT_START]`` is
        written here).
    rtol : float
        Relative tolerance.
    atol : ndarray
        Absolute tolerance of each state.
    max_step : float
        Largest step allowed (s).
    max_steps : int
        Step limit of this call.
    t_out : ndarray
        Increasing output times in ``[t0, t_end]``.
    breakpoints : ndarray
        Increasing times where an input is not smooth.

    Returns
    -------
    Segment
        Where the integration stopped, the samples and the events.
    """
    return Segment(*_integrate(t0, t_end, y0, h, in_contact, peak, p, ip, rtol, atol, max_step,
                               max_steps, t_out, breakpoints))


@njit(**_JIT)
def _integrate(t0, t_end, y0, h, in_contact, peak, p, ip, rtol, atol, max_step, max_steps,
               t_out, breakpoints):
    """The compiled body of :func:`integrate`; returns the fields of a :class:`Segment`."""
    n = y0.size
    y = y0.copy()
    f = np.empty(n)
    K = np.empty((N_EXT, n))
    F = np.empty((N_DENSE, n))
    y_new = np.empty(n)
    ystage = np.empty(n)
    kbuf = np.empty(n)
    yfix = np.empty(n)
    y_out = np.full((t_out.size, n), np.nan)
    ev_time = np.empty(64)
    ev_kind = np.empty(64, dtype=np.int64)
    ev_peak = np.empty(64)
    counters = np.zeros(3, dtype=np.int64)
    work = (K, F, y_new, ystage, kbuf, yfix)
    i_out = 0
    while i_out < t_out.size and t_out[i_out] <= t0:
        y_out[i_out, :] = y
        i_out += 1
    i_bp = 0
    while i_bp < breakpoints.size and breakpoints[i_bp] <= t0:
        i_bp += 1
    cursor = np.array([i_out, i_bp, 0], dtype=np.int64)
    p[L.P_SEGMENT_START] = t0
    delta = _restart(t0, y, f, p, ip, yfix)
    counters[2] += 1
    t = t0
    h = min(h, max_step)
    while True:
        status, t, delta, h, in_contact, peak = _march(
            t, t_end, y, f, delta, h, in_contact, peak, p, ip, rtol, atol, max_step, max_steps,
            (t_out, y_out), (ev_time, ev_kind, ev_peak), breakpoints, cursor, work, counters)
        if status != ST_EVENTS_FULL:
            break
        ev_time = _grow(ev_time)
        ev_kind = _grow(ev_kind)
        ev_peak = _grow(ev_peak)
    _to_fixed(t, y, p, ip)
    n_events = cursor[2]
    return (status, t, y, h, in_contact, peak, y_out, cursor[0], ev_time[:n_events],
            ev_kind[:n_events], ev_peak[:n_events], counters[0], counters[1], counters[2])
