"""Prescribed inputs: ramps, unbalance, synchronous AMB force, TDB base whirl.

Every synchronous input is ``A(t) exp(i(Omega t + phase))``: phases are
measured from the key mark, the unbalance's (``phi_u``) as the inputs'. A ramp with zero duration
is a step; steps switch on the *segment* start time ``t_seg`` (set by the
integrator at each breakpoint), so that no Runge-Kutta stage straddles a
jump. :func:`spin_phasor` turns the key mark's phasor over a stage.
"""

import math

from numba import njit


@njit(cache=True, inline="always", error_model="numpy")
def ramp(target: float, start: float, duration: float, t: float, t_seg: float) -> float:
    """Ramp amplitude at ``t``: 0 before ``start``, ``target`` after ``start + duration``.

    Examples
    --------
    >>> ramp(270.0, 0.1, 0.1, 0.15, 0.1)  # half way up
    134.99999999999994
    >>> ramp(1.0, 0.1, 0.0, 0.1, 0.1)  # a step, on from its own segment
    1.0
    """
    if duration <= 0.0:
        return target if t_seg >= start else 0.0
    if t <= start:
        return 0.0
    if t >= start + duration:
        return target
    return target * (t - start) / duration


@njit(cache=True, inline="always", error_model="numpy")
def ramp_rate(target: float, start: float, duration: float, t: float) -> float:
    """Time derivative of :func:`ramp` (0 for a step and outside the ramp)."""
    if duration <= 0.0 or t <= start or t >= start + duration:
        return 0.0
    return target / duration


@njit(cache=True, inline="always", error_model="numpy")
def synchronous(amplitude: float, c: float, s: float, c_phase: float, s_phase: float
                ) -> tuple[float, float]:
    """``amplitude exp(i(Omega t + phase))`` from ``c, s = cos, sin(Omega t)``.

    The rotation by the phase is done with its precomputed cosine and sine
    so that one evaluation of the right-hand side needs one ``cos`` and one
    ``sin`` in all.
    """
    return amplitude * (c * c_phase - s * s_phase), amplitude * (s * c_phase + c * s_phase)


@njit(cache=True, inline="always", error_model="numpy")
def whirl_position_velocity(t: float, t_seg: float, radius: float, speed: float, c: float,
                            s: float, c_phase: float, s_phase: float, start: float,
                            duration: float) -> tuple[float, float, float, float]:
    """Position and velocity ``(x, y, vx, vy)`` of a ramped synchronous whirl."""
    a = ramp(radius, start, duration, t, t_seg)
    if a == 0.0:
        return 0.0, 0.0, 0.0, 0.0
    da = ramp_rate(radius, start, duration, t)
    ex, ey = synchronous(1.0, c, s, c_phase, s_phase)
    # d/dt [a e^{i theta}] = (da + i speed a) e^{i theta}
    return a * ex, a * ey, da * ex - speed * a * ey, da * ey + speed * a * ex


# Taylor coefficients of cos and sin: (-1)^k / (2k)! and (-1)^k / (2k+1)!
_C2, _C4, _C6, _C8, _C10, _C12, _C14 = (
    (-1) ** k / math.factorial(2 * k) for k in range(1, 8))
_S3, _S5, _S7, _S9, _S11, _S13, _S15 = (
    (-1) ** k / math.factorial(2 * k + 1) for k in range(1, 8))


@njit(cache=True, inline="always", error_model="numpy")
def spin_phasor(c0, s0, dx):
    """``cos, sin(a + dx)`` from ``c0, s0 = cos, sin(a)``.

    For the small angles of a Runge-Kutta stage (``|dx| < 0.25``) the
    rotation uses Taylor series exact to rounding (truncation below
    1e-21), which costs a fraction of two calls to ``cos`` and ``sin``.
    """
    if abs(dx) >= 0.25:
        cd, sd = math.cos(dx), math.sin(dx)
    else:
        # Horner in x^2 with the Taylor coefficients as products (a division
        # per term would cost more than the libm calls this replaces)
        x2 = dx * dx
        cd = 1.0 + x2 * (_C2 + x2 * (_C4 + x2 * (_C6 + x2 * (_C8 + x2 * (_C10 + x2 * (
            _C12 + x2 * _C14))))))
        sd = dx * (1.0 + x2 * (_S3 + x2 * (_S5 + x2 * (_S7 + x2 * (_S9 + x2 * (_S11 + x2 * (
            _S13 + x2 * _S15)))))))
    return c0 * cd - s0 * sd, s0 * cd + c0 * sd
