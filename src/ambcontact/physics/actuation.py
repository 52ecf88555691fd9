"""Prescribed inputs: ramps, unbalance, synchronous AMB force, TDB base whirl.

Every synchronous input is ``A(t) exp(i(Omega t + phase))``: phases are
measured from the key mark, the unbalance's (``phi_u``) as the inputs'. A ramp with zero duration
is a step; steps switch on the *segment* start time ``t_seg`` (set by the
integrator at each breakpoint), so that no Runge-Kutta stage straddles a
jump.
"""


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
