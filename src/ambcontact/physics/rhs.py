"""The assembled right-hand side of the rotor/AMB/TDB equations of motion.

:func:`evaluate` is the single place where every force is computed, so
that the equations of motion (:func:`rhs`; the integrator calls
:func:`evaluate` itself) and the diagnostics written to results
(:func:`diagnostics`) can never disagree. It reads the arrays once and
works on plain floats: numba then keeps the whole evaluation in
registers, with no reference counting of array views.
"""

import math

import numpy as np
from numba import njit

from . import layout as L
from .actuation import ramp, synchronous, whirl_position_velocity
from .amb import axis_force, coil_currents, linear_amb_force, pid_current
from .contact import normal_force, penetration
from .friction import friction_force, slip_velocity

_JIT = {"cache": True, "error_model": "numpy"}

# Taylor coefficients of cos and sin: (-1)^k / (2k)! and (-1)^k / (2k+1)!
_C2, _C4, _C6, _C8, _C10, _C12, _C14 = (
    (-1) ** k / math.factorial(2 * k) for k in range(1, 8))
_S3, _S5, _S7, _S9, _S11, _S13, _S15 = (
    (-1) ** k / math.factorial(2 * k + 1) for k in range(1, 8))


@njit(inline="always", **_JIT)
def _amb(model, x, y, vx, vy, int_x, int_y, rate_x, rate_y, p):
    """AMB force on the rotor and the four coil currents (+x, -x, +y, -y).

    ``rate_x, rate_y`` are the displacement rates the PID sees (the
    velocity, or its filtered estimate).
    """
    fx = fy = ixp = ixm = iyp = iym = 0.0
    if model != L.AMB_NONLINEAR:
        fx, fy = linear_amb_force(x, y, vx, vy, p[L.P_MASS], p[L.P_WN], p[L.P_XI])
    else:
        kp, ki, kd = p[L.P_KP], p[L.P_KI], p[L.P_KD]
        bias, imax = p[L.P_BIAS], p[L.P_IMAX]
        ixp, ixm = coil_currents(pid_current(x, int_x, rate_x, kp, ki, kd), bias, imax)
        iyp, iym = coil_currents(pid_current(y, int_y, rate_y, kp, ki, kd), bias, imax)
        km, gap, cp = p[L.P_KMAG], p[L.P_GAP], p[L.P_COS_POLE]
        fx = axis_force(x, ixp, ixm, km, gap, cp)
        fy = axis_force(y, iyp, iym, km, gap, cp)
    return fx, fy, ixp, ixm, iyp, iym


@njit(inline="always", **_JIT)
def _contact(x, yy, vx, vy, xb, yb, vxb, vyb, law, p):
    """Penetration, normal force, friction force, slip and the contact force on the rotor."""
    delta, nx, ny = penetration(x, yy, xb, yb, p[L.P_CLEARANCE])
    fn = ft = slip = cfx = cfy = 0.0
    if delta > 0.0:
        vx_rel = vx - vxb
        vy_rel = vy - vyb
        fn = normal_force(delta, vx_rel * nx + vy_rel * ny, law, p[L.P_CONTACT_K],
                          p[L.P_CONTACT_C])
        slip = slip_velocity(vx_rel, vy_rel, nx, ny, p[L.P_SPEED] * p[L.P_ROTOR_RADIUS])
        ft = friction_force(slip, fn, p[L.P_MU], p[L.P_SLIP_REG])
        # on the rotor: -fn along the outward normal n, ft along the tangent t = i n
        cfx = -fn * nx - ft * ny
        cfy = -fn * ny + ft * nx
    return delta, fn, ft, slip, cfx, cfy


@njit(inline="always", **_JIT)
def _base(t, c, s, p):
    """Position and velocity of the TDB base; ``c, s = cos, sin(Omega t)``."""
    return whirl_position_velocity(
        t, p[L.P_SEGMENT_START], p[L.P_WHIRL_RADIUS], p[L.P_SPEED], c, s, p[L.P_WHIRL_COS],
        p[L.P_WHIRL_SIN], p[L.P_WHIRL_START], p[L.P_WHIRL_TIME])


@njit(inline="always", **_JIT)
def _inputs(t, c, s, p):
    """Unbalance plus synchronous AMB force on the rotor ``(fx, fy)``; ``c, s = cos, sin(Omega t)``.

    Both are synchronous with phases measured from the key mark; the
    unbalance steps in at ``P_UNB_ON`` (switched on the segment start).
    """
    t_seg = p[L.P_SEGMENT_START]
    fu = p[L.P_UNB_FORCE] if t_seg >= p[L.P_UNB_ON] else 0.0
    ux, uy = synchronous(fu, c, s, p[L.P_UNB_COS], p[L.P_UNB_SIN])
    amp = ramp(p[L.P_AMBF_AMP], p[L.P_AMBF_START], p[L.P_AMBF_TIME], t, t_seg)
    sx, sy = synchronous(amp, c, s, p[L.P_AMBF_COS], p[L.P_AMBF_SIN])
    return ux + sx, uy + sy


@njit(inline="always", **_JIT)
def evaluate(t, c, s, y, p, ip, dydt):
    """Write ``dy/dt`` into ``dydt`` and return every force and contact quantity.

    ``c, s`` are ``cos, sin(Omega t)`` (see :func:`spin_phasor`): the
    integrator gets them for a whole step from one evaluation.

    All reads of ``y`` and ``ip`` happen here; the helpers see plain
    floats, which keeps numba from reference-counting array views in the
    hot loop.

    Returns
    -------
    tuple
        ``(penetration, normal, friction, slip, contact_fx, contact_fy,
        amb_fx, amb_fy, i_xp, i_xm, i_yp, i_ym, xb, yb, vxb, vyb, bx, by)``.
    """
    k_tdb, k_pid, k_fil = ip[L.IP_TDB], ip[L.IP_PID], ip[L.IP_FILTER]
    x, yy, vx, vy = y[L.X], y[L.Y], y[L.VX], y[L.VY]
    bx, by, bvx, bvy = _base(t, c, s, p)
    xb, yb, vxb, vyb = bx, by, bvx, bvy
    if k_tdb >= 0:
        xb, yb, vxb, vyb = y[k_tdb], y[k_tdb + 1], y[k_tdb + 2], y[k_tdb + 3]
    int_x = int_y = 0.0
    if k_pid >= 0:
        int_x, int_y = y[k_pid], y[k_pid + 1]
    rate_x, rate_y = vx, vy
    filt_x = filt_y = 0.0
    if k_fil >= 0:
        filt_x, filt_y = y[k_fil], y[k_fil + 1]
        rate_x = (x - filt_x) / p[L.P_TAU_D]
        rate_y = (yy - filt_y) / p[L.P_TAU_D]
    fx, fy, ixp, ixm, iyp, iym = _amb(ip[L.IP_AMB_MODEL], x, yy, vx, vy, int_x, int_y, rate_x,
                                      rate_y, p)
    delta, fn, ft, slip, cfx, cfy = _contact(x, yy, vx, vy, xb, yb, vxb, vyb,
                                             ip[L.IP_CONTACT_LAW], p)
    ex_x, ex_y = _inputs(t, c, s, p)
    inv_m = p[L.P_INV_MASS]
    dydt[L.X] = vx
    dydt[L.Y] = vy
    dydt[L.VX] = (fx + cfx + ex_x) * inv_m
    dydt[L.VY] = (fy + cfy + ex_y) * inv_m
    if k_tdb >= 0:
        kb, cb = p[L.P_TDB_K], p[L.P_TDB_C]
        inv_mb = p[L.P_INV_TDB_MASS]
        dydt[k_tdb] = vxb
        dydt[k_tdb + 1] = vyb
        dydt[k_tdb + 2] = (-kb * (xb - bx) - cb * (vxb - bvx) - cfx) * inv_mb
        dydt[k_tdb + 3] = (-kb * (yb - by) - cb * (vyb - bvy) - cfy) * inv_mb
    if k_pid >= 0:
        dydt[k_pid] = x
        dydt[k_pid + 1] = yy
    if k_fil >= 0:
        dydt[k_fil] = rate_x
        dydt[k_fil + 1] = rate_y
    return (delta, fn, ft, slip, cfx, cfy, fx, fy, ixp, ixm, iyp, iym, xb, yb, vxb, vyb,
            bx, by)


@njit(inline="always", **_JIT)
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


@njit(**_JIT)
def evaluate_into(t, y, p, ip, dydt, out):
    """:func:`evaluate` at ``t`` in the fixed frame, its quantities written into ``out``.

    ``out`` has ``N_DIAGNOSTICS`` slots (columns ``layout.D_*``). This
    is the one compiled copy of the model outside the integrator's hot
    loop (:func:`rhs`, :func:`diagnostics`): every inlined copy of
    :func:`evaluate` costs compile time. Returns the penetration (m).
    """
    angle = p[L.P_SPEED] * t
    v = evaluate(t, math.cos(angle), math.sin(angle), y, p, ip, dydt)
    for k in range(len(v)):
        out[k] = v[k]
    return v[0]


@njit(**_JIT)
def rhs(t, y, p, ip, dydt):
    """Write ``dy/dt`` of the rotor/AMB/TDB system into ``dydt``; return the penetration (m)."""
    return evaluate_into(t, y, p, ip, dydt, np.empty(L.N_DIAGNOSTICS))


@njit(inline="always", **_JIT)
def _tdb_position_velocity(t, y, p, ip):
    k = ip[L.IP_TDB]
    angle = p[L.P_SPEED] * t
    xb, yb, vxb, vyb = _base(t, math.cos(angle), math.sin(angle), p)
    if k >= 0:
        xb, yb, vxb, vyb = y[k], y[k + 1], y[k + 2], y[k + 3]
    return xb, yb, vxb, vyb


@njit(inline="always", **_JIT)
def penetration_of(t, y, p, ip):
    """Penetration ``|z - zB| - c_r`` of state ``y`` (m): the contact event function."""
    xb, yb, _, _ = _tdb_position_velocity(t, y, p, ip)
    return penetration(y[L.X], y[L.Y], xb, yb, p[L.P_CLEARANCE])[0]


@njit(**_JIT)
def diagnostics(t, y, p, ip):
    """Forces and contact quantities at every sample: shape ``(len(t), N_DIAGNOSTICS)``.

    Columns as ``layout.D_*``. The segment start of each sample is taken
    as the sample time itself, which is right everywhere except exactly at
    a step input.
    """
    q = p.copy()
    out = np.zeros((t.size, L.N_DIAGNOSTICS))
    dydt = np.empty(y.shape[1])
    for j in range(t.size):
        q[L.P_SEGMENT_START] = t[j]
        evaluate_into(t[j], y[j], q, ip, dydt, out[j])
    return out
