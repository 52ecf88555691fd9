"""The right-hand side of a whole machine: a rotor in matrices, AMB and TDB stations.

The rotor obeys (``docs/design.md#whole-machines``)

    M q'' + (C + Omega G) q' + K q = sum_s B_s^T f_s,

with ``f_s`` the force at station ``s`` (AMB, TDB contact, unbalance,
synchronous AMB force) and ``B_s`` the map from the rotor's coordinates
``q`` to the station's lateral displacement ``(x, y)``. The AMB of each
station pulls ``f = k_s a + k_i i`` per axis, ``a`` the displacement at
the actuator, under the current ``i = -(k_p s + k_I w + k_D r)`` from the
displacement ``s`` at its sensor, clipped to the amplifier limit; ``r``
is the sensed rate, or its first-order filtered estimate. Each TDB is
today's contact (:mod:`.contact`, :mod:`.friction`) at its own plane,
with a rigid ring or a ring on a mount. Indices: :mod:`.layout`.

A drop (``docs/design.md#rotor-drop``) adds gravity (a constant
generalised force), the failure of AMB axes (their force times
``exp(-rate (t - t_f))`` from the segment that starts at ``t_f``) and a
free spin: the key mark's angle ``phi`` and the speed ``Omega`` are then
states, ``I_p Omega' = T_drive - T_drag(Omega) + sum_k R_k F_t,k``, and the
unbalances pull ``m e (Omega^2 e^{i phi} + Omega' i e^{i phi})`` at their
phases. The unbalance's reaction on the spin (of order ``m e`` times
the rotor's lateral acceleration) is left out.

Nothing here allocates: the integrator's core is compiled without
reference counting, and the generalised forces and the diagnostics go
into the model's own ``scratch`` array.
"""

import math

from numba import njit

from . import layout as ML
from .actuation import ramp, synchronous, whirl_position_velocity
from .amb import axis_force, coil_currents
from .contact import normal_force, penetration
from .drag import palmgren_moment, spin_drag
from .friction import friction_force, slip_velocity
from .views import matrix

# The AMBs and the TDBs are each a part compiled and cached on its own: inlined by numba,
# the whole machine was one body that took most of a minute to compile. Each part's
# helpers, called once or twice each, are inlined into it: a call between separately
# compiled functions passes each array as its seven words, and the helpers' calls had
# cost about a fifth of an evaluation. The parts themselves take their arrays by address
# (:class:`.views.Addresses`), and the evaluation that calls them is inlined into the model's
# entry point (``models.evaluate_whole_machine``): another quarter of an evaluation on
# the paper's disk as a machine. The inputs and the free spin, small, are inlined there
# too (5 % of an evaluation of the paper's disk as a machine, for half a second more of
# its compile). Only compiled code calls them: no entry points for Python.
_PART = {"cache": True, "error_model": "numpy", "_nrt": False, "no_cpython_wrapper": True,
         "no_cfunc_wrapper": True}
INLINE = {**_PART, "inline": "always"}


@njit(**INLINE)
def arrays(at):
    """The arrays behind :class:`.views.Addresses`: ``y, p, ip, mat, scratch, dydt, gap``.

    The vectors are their addresses themselves, which index as arrays do but
    never count an index from the end: an array's index of unknown sign is
    checked for it at every read (8 % of an evaluation of the paper's disk as
    a machine). The rotor's matrices are a 2-D view (:func:`.views.matrix`).
    """
    return at.y, at.p, at.ip, matrix(at.matrices, at.columns), at.scratch, at.dydt, at.gap


@njit(**INLINE)
def _station(mat, row, y, start, n):
    """``B y[start:start + n]`` at the station whose map starts at ``row``: ``(x, y)``."""
    x = 0.0
    yy = 0.0
    for j in range(n):
        x += mat[row, j] * y[start + j]
        yy += mat[row + 1, j] * y[start + j]
    return x, yy


#: From this many coordinates on, a dense rotor matrix's product is taken column by column
#: (:func:`_dense_product`); below it, row by row (:func:`_entry`), which on the 4
#: coordinates of a rigid body was 9 % of an evaluation the faster.
COLUMNS_FROM = 8


@njit(**INLINE)
def _entry(mat, base, i, kind, v, start, n):
    """Row ``i`` of the rotor matrix of shape ``kind`` stored transposed from row ``base``,
    times ``v[start:start + n]``: its diagonal entry's product, 0, or its row's sum."""
    if kind == ML.KIND_ZERO:
        return 0.0
    if kind == ML.KIND_DIAGONAL:
        return mat[base + i, i] * v[start + i]
    total = 0.0
    for j in range(n):
        total += mat[base + j, i] * v[start + j]
    return total


@njit(**INLINE)
def _dense_product(mat, base, v, start, out, at, n):
    """``out[at:at + n] = A v[start:start + n]``, ``A`` a dense rotor matrix stored
    transposed from row ``base``.

    It is added column by column, each column (a contiguous row of ``mat``) times one
    coordinate into the whole product, which the processor does as vector arithmetic;
    each element's sum still runs over the columns in order, as a row sum would (the same
    bits). One row sum at a time waited on each addition in turn: a shaft of 44
    coordinates spent most of its evaluation there.
    """
    for i in range(n):
        out[at + i] = 0.0
    for j in range(n):
        vj = v[start + j]
        for i in range(n):
            out[at + i] += mat[base + j, i] * vj


@njit(**INLINE)
def _rotor_forces(speed, y, ip, mat, scratch, n):
    """The rotor's rows, ``f - Omega G q' - K q - C q'`` into ``scratch[n:2n]`` (``f`` the
    generalised forces in ``scratch[:n]``); returns ``q'^T C q'``. On a rotor of
    :data:`COLUMNS_FROM` coordinates or more, a dense matrix's product goes through the work
    after the diagnostics; the others are read row by row."""
    w = ip[ML.IP_DIAG] + ip[ML.IP_N_AMB] * ML.N_DA + ip[ML.IP_N_TDB] * ML.N_DT
    by_columns = n >= COLUMNS_FROM
    kind_c, kind_g, kind_k = ip[ML.IP_KIND_C], ip[ML.IP_KIND_G], ip[ML.IP_KIND_K]
    column_c = by_columns and kind_c == ML.KIND_DENSE
    column_g = by_columns and kind_g == ML.KIND_DENSE
    column_k = by_columns and kind_k == ML.KIND_DENSE
    if column_c:
        _dense_product(mat, n, y, n, scratch, w, n)
    if column_g:
        _dense_product(mat, 2 * n, y, n, scratch, w + n, n)
    if column_k:
        _dense_product(mat, 3 * n, y, 0, scratch, w + 2 * n, n)
    loss = 0.0
    for i in range(n):
        damping = scratch[w + i] if column_c else _entry(mat, n, i, kind_c, y, n, n)
        gyroscopic = scratch[w + n + i] if column_g else _entry(mat, 2 * n, i, kind_g, y, n, n)
        stiffness = (scratch[w + 2 * n + i] if column_k
                     else _entry(mat, 3 * n, i, kind_k, y, 0, n))
        scratch[n + i] = scratch[i] - speed * gyroscopic - stiffness - damping
        loss += y[n + i] * damping
    return loss


@njit(**INLINE)
def _apply(mat, row, fx, fy, forces, n):
    """Add ``B^T (fx, fy)`` of the station at ``row`` to the generalised forces."""
    for j in range(n):
        forces[j] += mat[row, j] * fx + mat[row + 1, j] * fy


@njit(**INLINE)
def clip(value, limit):
    return min(max(value, -limit), limit)


@njit(**INLINE)
def magnets(ax, ay, ix, iy, p, po, diag, d, record):
    """The 8-pole AMB's force at actuator displacement ``(ax, ay)`` under control currents
    ``(ix, iy)``: coils at ``i0 +- i_c``, clipped to ``[0, i0 + limit]`` (:mod:`.amb`); the
    coil currents into the diagnostics if ``record``."""
    bias, top = p[po + ML.A_BIAS], p[po + ML.A_BIAS] + p[po + ML.A_IMAX]
    ixp, ixm = coil_currents(ix, bias, top)
    iyp, iym = coil_currents(iy, bias, top)
    km, gap, cp = p[po + ML.A_KMAG], p[po + ML.A_GAP], p[po + ML.A_COS_POLE]
    if record:
        diag[d + ML.DA_I_XP] = ixp
        diag[d + ML.DA_I_XM] = ixm
        diag[d + ML.DA_I_YP] = iyp
        diag[d + ML.DA_I_YM] = iym
    return axis_force(ax, ixp, ixm, km, gap, cp), axis_force(ay, iyp, iym, km, gap, cp)


@njit(**INLINE)
def actuator_force(ax, ay, ix, iy, model, p, po, diag, d, record):
    """The force of AMB ``po`` at actuator displacement ``(ax, ay)`` under control currents
    ``(ix, iy)``: the 8-pole magnets' (:func:`magnets`), or ``k_s a + k_i i`` per axis."""
    if model == ML.AMB_NONLINEAR:
        return magnets(ax, ay, ix, iy, p, po, diag, d, record)
    ks, ki = p[po + ML.A_KS], p[po + ML.A_KI]
    return ks * ax + ki * ix, ks * ay + ki * iy


@njit(**INLINE)
def _power_left(t, p):
    """The failed magnets' share of their current at ``t``: 1 before the failure, then
    ``exp(-(t - t_f) / tau)`` (0 if the current goes at once); after a restart at ``t_r``
    ``sqrt((t - t_r) / T_soft)`` up to 1, so that the force ramps in linearly."""
    t_f = p[ML.P_FAIL_TIME]
    segment = p[ML.P_SEGMENT_START]
    if segment < t_f or p[ML.P_FAIL_MODE] != ML.FAIL_POWER:
        return 1.0
    t_r = p[ML.P_RESTART_TIME]
    if segment >= t_r:
        soft = p[ML.P_SOFT_START]
        return math.sqrt((t - t_r) / soft) if segment < t_r + soft else 1.0
    rate = p[ML.P_FAIL_RATE]
    return math.exp(-0.5 * rate * (t - t_f)) if rate >= 0.0 else 0.0


@njit(**INLINE)
def _fault(p):
    """The failure acting on the segment under way: its ``FAIL_*`` mode, or -1 for none
    (from the failure time to a restart)."""
    segment = p[ML.P_SEGMENT_START]
    if segment < p[ML.P_FAIL_TIME] or segment >= p[ML.P_RESTART_TIME]:
        return -1
    return int(p[ML.P_FAIL_MODE])


@njit(**INLINE)
def _fail(fx, fy, ix, iy, left, p, po, diag, d, record):
    """A failed axis's force scales as the square of the current left (bias and control
    current decay together), its currents as the current left (the coils' recorded ones
    too if ``record``)."""
    if p[po + ML.A_FAIL_X] != 0.0:
        fx *= left * left
        ix *= left
        if record:
            diag[d + ML.DA_I_XP] *= left
            diag[d + ML.DA_I_XM] *= left
    if p[po + ML.A_FAIL_Y] != 0.0:
        fy *= left * left
        iy *= left
        if record:
            diag[d + ML.DA_I_YP] *= left
            diag[d + ML.DA_I_YM] *= left
    return fx, fy, ix, iy


@njit(**INLINE)
def _failed_axes(vx, vy, held, p, po):
    """``(vx, vy)`` of AMB ``po`` with each failed axis's value replaced: by the value held at
    the failure (``A_HELD_*``) if ``held``, else by zero."""
    if p[po + ML.A_FAIL_X] != 0.0:
        vx = p[po + ML.A_HELD_X] if held else 0.0
    if p[po + ML.A_FAIL_Y] != 0.0:
        vy = p[po + ML.A_HELD_Y] if held else 0.0
    return vx, vy


@njit(**INLINE)
def _sensors(y, p, ip, mat, diag, fault, n):
    """Every AMB's sensor reading into its diagnostics (a lost sensor reads zero, a stuck one
    its reading at the failure)."""
    start = ip[ML.IP_AMB_START]
    d0 = ip[ML.IP_DIAG]
    for a in range(ip[ML.IP_N_AMB]):
        rec = start + a * ML.IA_SIZE
        po = ip[rec + ML.IA_P]
        sx, sy = _station(mat, ip[rec + ML.IA_SENSOR_ROW], y, 0, n)
        if fault == ML.FAIL_SENSOR or fault == ML.FAIL_STUCK:
            sx, sy = _failed_axes(sx, sy, fault == ML.FAIL_STUCK, p, po)
        d = d0 + a * ML.N_DA
        diag[d + ML.DA_SX] = sx
        diag[d + ML.DA_SY] = sy


@njit(**INLINE)
def _state_space_row(p, on_states, on_inputs, y, k, nc, diag, ip, ka, m, d0, axis):
    """One row of ``[A B] (z, s)`` or ``[C D] (z, s)`` on one axis.

    The row of the state matrix is at ``p[on_states:]``, of the input matrix at
    ``p[on_inputs:]``; the states ``z`` from ``y[k + axis]`` in steps of 2, the inputs
    the sensor readings of the ``m`` AMBs listed at ``ip[ka:]``.
    """
    acc = 0.0
    for col in range(nc):
        acc += p[on_states + col] * y[k + 2 * col + axis]
    for col in range(m):
        acc += p[on_inputs + col] * diag[d0 + ip[ka + col] * ML.N_DA + ML.DA_SX + axis]
    return acc


@njit(**INLINE)
def _controllers(y, p, ip, diag, dydt):
    """Each general controller's states' rates and its AMBs' currents, per axis:
    ``z' = A z + B s``, ``i = -(C z + D s)`` (the currents before the limit, into the
    AMBs' ``DA_IX, DA_IY``)."""
    d0 = ip[ML.IP_DIAG]
    for c in range(ip[ML.IP_N_CTRL]):
        rec = ip[ML.IP_CTRL_START] + c * ML.IC_SIZE
        pa, k, nc, m, ka = (ip[rec + ML.IC_P], ip[rec + ML.IC_STATE], ip[rec + ML.IC_N],
                            ip[rec + ML.IC_M], ip[rec + ML.IC_AMBS])
        pb = pa + nc * nc
        pc = pb + nc * m
        pd = pc + m * nc
        for axis in range(2):
            for j in range(nc):
                dydt[k + 2 * j + axis] = _state_space_row(p, pa + j * nc, pb + j * m, y, k,
                                                          nc, diag, ip, ka, m, d0, axis)
            for row in range(m):
                diag[d0 + ip[ka + row] * ML.N_DA + ML.DA_IX + axis] = -_state_space_row(
                    p, pc + row * nc, pd + row * m, y, k, nc, diag, ip, ka, m, d0, axis)


@njit(**INLINE)
def _pid(y, p, ip, mat, diag, fault, dydt, a, n):
    """The control currents of AMB ``a``'s own PID, and its integrals' and filter's rates."""
    rec = ip[ML.IP_AMB_START] + a * ML.IA_SIZE
    po = ip[rec + ML.IA_P]
    k_int, k_fil = ip[rec + ML.IA_INTEGRAL], ip[rec + ML.IA_FILTER]
    d = ip[ML.IP_DIAG] + a * ML.N_DA
    sx, sy = diag[d + ML.DA_SX], diag[d + ML.DA_SY]
    rx, ry = _station(mat, ip[rec + ML.IA_SENSOR_ROW], y, n, n)
    if fault == ML.FAIL_SENSOR or fault == ML.FAIL_STUCK:
        # a lost sensor reads zero, a stuck one a constant: the rate is zero
        rx, ry = _failed_axes(rx, ry, False, p, po)
    return pid_law(sx, sy, rx, ry, y, k_int, k_fil, p, po, dydt)


@njit(**INLINE)
def pid_law(sx, sy, rx, ry, y, k_int, k_fil, p, po, dydt):
    """The control currents ``-(k_p s + k_I w + k_D r)`` of the PID of AMB ``po`` from its
    reading ``(sx, sy)`` and rate ``(rx, ry)`` (replaced by the filter's estimate if it has
    one), and its integrals' and filter's rates."""
    if k_fil >= 0:
        inv_tau = p[po + ML.A_INV_TAU]
        rx = (sx - y[k_fil]) * inv_tau
        ry = (sy - y[k_fil + 1]) * inv_tau
        dydt[k_fil] = rx
        dydt[k_fil + 1] = ry
    wx = wy = 0.0
    if k_int >= 0:
        wx, wy = y[k_int], y[k_int + 1]
        dydt[k_int] = sx
        dydt[k_int + 1] = sy
    kp, kint, kd = p[po + ML.A_KP], p[po + ML.A_KINT], p[po + ML.A_KD]
    return -(kp * sx + kint * wx + kd * rx), -(kp * sy + kint * wy + kd * ry)


@njit(**_PART)
def _ambs(t, at, n, record):
    """Every AMB's force on the rotor and its controller states' rates (and their work); its
    force and currents into the diagnostics if ``record``."""
    y, p, ip, mat, scratch, dydt, _ = arrays(at)
    forces = diag = scratch
    k_audit = ip[ML.IP_AUDIT]
    start = ip[ML.IP_AMB_START]
    d0 = ip[ML.IP_DIAG]
    left = _power_left(t, p)
    fault = _fault(p)
    _sensors(y, p, ip, mat, diag, fault, n)
    _controllers(y, p, ip, diag, dydt)
    for a in range(ip[ML.IP_N_AMB]):
        rec = start + a * ML.IA_SIZE
        po = ip[rec + ML.IA_P]
        row_a = ip[rec + ML.IA_ACTUATOR_ROW]
        d = d0 + a * ML.N_DA
        if ip[rec + ML.IA_CONTROLLER] >= 0:
            ix, iy = diag[d + ML.DA_IX], diag[d + ML.DA_IY]
        else:
            ix, iy = _pid(y, p, ip, mat, diag, fault, dydt, a, n)
        imax = p[po + ML.A_IMAX]
        ix = clip(ix, imax)
        iy = clip(iy, imax)
        if fault == ML.FAIL_CONTROLLER or fault == ML.FAIL_FROZEN:
            # the controller's output is zero (the coils keep their bias) or held
            ix, iy = _failed_axes(ix, iy, fault == ML.FAIL_FROZEN, p, po)
        ax, ay = _station(mat, row_a, y, 0, n)
        fx, fy = actuator_force(ax, ay, ix, iy, ip[rec + ML.IA_MODEL], p, po, diag, d, record)
        if left != 1.0:
            fx, fy, ix, iy = _fail(fx, fy, ix, iy, left, p, po, diag, d, record)
        _apply(mat, row_a, fx, fy, forces, n)
        if k_audit >= 0:
            vx, vy = _station(mat, row_a, y, n, n)
            dydt[k_audit + ML.AU_AMB] += fx * vx + fy * vy
        if record:
            diag[d + ML.DA_FX] = fx
            diag[d + ML.DA_FY] = fy
            diag[d + ML.DA_IX] = ix
            diag[d + ML.DA_IY] = iy


@njit(**INLINE)
def unbalance_off(p, po):
    """Whether the unbalance whose record starts at ``p[po]`` has not stepped in yet: its
    on-time, a breakpoint, is after the segment's start (0: on from the start, even before
    ``t = 0``)."""
    on = p[po + ML.U_ON]
    return on > 0.0 and p[ML.P_SEGMENT_START] < on


@njit(**INLINE)
def tdb_base(t, c, s, speed, p, ip, k):
    """Position and velocity of TDB ``k``'s base: its ramped synchronous whirl, or at rest."""
    if k != ip[ML.IP_WHIRL_TDB]:
        return 0.0, 0.0, 0.0, 0.0
    return whirl_position_velocity(t, p[ML.P_SEGMENT_START], p[ML.P_WHIRL_RADIUS],
                                   speed, c, s, p[ML.P_WHIRL_COS], p[ML.P_WHIRL_SIN],
                                   p[ML.P_WHIRL_START], p[ML.P_WHIRL_TIME])


@njit(**INLINE)
def _ball_set(dx, dy, vx, vy, cage, p, po, at):
    """The ball set's force on the inner race displaced by ``(dx, dy)`` from its housing at
    velocity ``(vx, vy)``: ``-sum_j Q_j e_j`` over the balls at ``cage + 2 pi j / Z``, each
    ``Q_j = max(K d_j^1.5 (1 + alpha d_j'), 0)`` for ``d_j = d . e_j - P_d / 2 > 0``
    (:mod:`ambcontact.machine.ball_bearing`; Hunt-Crossley damping on the race's velocity
    ``d_j' = v . e_j``, so that the cage's turning loses nothing: the rolling's losses are
    the race's drag); ``dV/d(cage)`` of the set's strain energy ``V = sum_j K d_j^2.5 /
    2.5``, which turning the cage changes (the varying compliance) and the energy audit
    books as the cage's work; and the damping's loss ``sum_j (Q_j - K d_j^1.5) d_j'``.

    The sums are taken in the cage's frame, over the balls' packed directions there
    (``cos, sin`` of ``2 pi j / Z`` from ``p[at]``): no ball's direction waits on the
    last one's, as a turn from ball to ball would.
    """
    k, gap, alpha = p[po + ML.T_BALL_K], p[po + ML.T_BALL_GAP], p[po + ML.T_BALL_ALPHA]
    balls = int(p[po + ML.T_BALLS])
    c, s = math.cos(cage), math.sin(cage)
    # the displacement and the velocity in the cage's frame
    u = dx * c + dy * s
    v = dy * c - dx * s
    rate_u = vx * c + vy * s
    rate_v = vy * c - vx * s
    fu = fv = dv = loss = 0.0
    for j in range(balls):
        cj, sj = p[at + 2 * j], p[at + 2 * j + 1]
        d = u * cj + v * sj - gap
        if d > 0.0:
            q = k * d * math.sqrt(d)
            rate = rate_u * cj + rate_v * sj
            # a ball pushes, never pulls: its damped load stops at zero
            qd = max(q * (1.0 + alpha * rate), 0.0)
            fu -= qd * cj
            fv -= qd * sj
            dv += q * (v * cj - u * sj)
            loss += (qd - q) * rate
    return fu * c - fv * s, fv * c + fu * s, dv, loss


@njit(**INLINE)
def _race(race_speed, ft, load, p, po, dydt, k):
    """A ball TDB's race: ``J omega_r' = -R_i F_t - c omega_r - T_c sgn(omega_r)`` (the
    friction on the race is the rotor's, reversed, at the bore), or with Palmgren's moment
    ``M0(omega_r) + M1(load)`` in place of the constants' drag (``load`` the ball set's
    radial force on the race, N), the cage turning at its ratio of the race; returns the
    drag's power (heat in the bearing)."""
    radius = p[po + ML.T_RACE_RADIUS]
    # the Coulomb drag smoothed as the contact friction is, over the same surface speed
    eps = p[po + ML.T_SLIP_REG] / radius
    if p[po + ML.T_RACE_DRAG_MODEL] == ML.RACE_DRAG_PALMGREN:
        moment = palmgren_moment(race_speed, load, p[po + ML.T_PITCH_DIAMETER],
                                 p[po + ML.T_PALMGREN_VISCOSITY], p[po + ML.T_PALMGREN_F0],
                                 p[po + ML.T_PALMGREN_Z], p[po + ML.T_PALMGREN_Y],
                                 p[po + ML.T_STATIC_RATING])
        drag = moment * race_speed / math.sqrt(race_speed * race_speed + eps * eps)
    else:
        drag = (p[po + ML.T_RACE_VISCOUS] * race_speed
                + p[po + ML.T_RACE_COULOMB] * race_speed / math.sqrt(race_speed * race_speed
                                                                     + eps * eps))
    dydt[k] = (-radius * ft - drag) * p[po + ML.T_INV_RACE_INERTIA]
    dydt[k + 1] = p[po + ML.T_CAGE_RATIO] * race_speed
    return drag * race_speed


@njit(**INLINE)
def contact(x, yy, vx, vy, xb, yb, vxb, vyb, surface, law, p, po, dydt, k_audit):
    """The contact of a journal at ``(x, yy)`` with the ring of TDB ``po`` at ``(xb, yb)``:
    ``(penetration, normal force, friction force, slip, fx, fy)``, the force on the journal
    (:mod:`.contact`, :mod:`.friction`; ``surface`` the slip speed of the journal's surface
    over the ring's); the normal force's loss beyond its elastic part into the audit."""
    delta, nx, ny = penetration(x, yy, xb, yb, p[po + ML.T_CLEARANCE])
    fn = ft = slip = cfx = cfy = 0.0
    if delta > 0.0:
        vx_rel = vx - vxb
        vy_rel = vy - vyb
        rate = vx_rel * nx + vy_rel * ny
        fn = normal_force(delta, rate, law, p[po + ML.T_CONTACT_K], p[po + ML.T_CONTACT_C])
        if k_audit >= 0:
            # what the normal force does beyond its elastic part is dissipated
            elastic = normal_force(delta, 0.0, law, p[po + ML.T_CONTACT_K], 0.0)
            dydt[k_audit + ML.AU_DAMPING] += (fn - elastic) * rate
        slip = slip_velocity(vx_rel, vy_rel, nx, ny, surface)
        ft = friction_force(slip, fn, p[po + ML.T_MU], p[po + ML.T_SLIP_REG])
        cfx = -fn * nx - ft * ny
        cfy = -fn * ny + ft * nx
    return delta, fn, ft, slip, cfx, cfy


@njit(**INLINE)
def record_contact(diag, d, delta, fn, ft, slip, cfx, cfy, x, yy, xb, yb, bx, by, power):
    """A contact's diagnostics from ``diag[d]`` on (:mod:`.layout`, ``DT_*``)."""
    diag[d + ML.DT_PENETRATION] = delta
    diag[d + ML.DT_NORMAL] = fn
    diag[d + ML.DT_FRICTION] = ft
    diag[d + ML.DT_SLIP] = slip
    diag[d + ML.DT_FX] = cfx
    diag[d + ML.DT_FY] = cfy
    diag[d + ML.DT_X] = x
    diag[d + ML.DT_Y] = yy
    diag[d + ML.DT_RING_X] = xb
    diag[d + ML.DT_RING_Y] = yb
    diag[d + ML.DT_BASE_X] = bx
    diag[d + ML.DT_BASE_Y] = by
    diag[d + ML.DT_POWER] = power


@njit(**_PART)
def _tdbs(t, c, s, speed, shock_x, shock_y, at, n, record):
    """Every TDB's contact force on the rotor and ring, and the contacts into ``gap``.

    A rigid ring moves with its base; a ring on a mount is pulled towards it;
    ``(shock_x, shock_y)`` is the base's acceleration. Returns the friction
    torque on the spin, ``sum_k R_k F_t,k``. The contact's diagnostics into
    ``diag`` if ``record``.
    """
    y, p, ip, mat, scratch, dydt, gap = arrays(at)
    forces = diag = scratch
    start = ip[ML.IP_TDB_START]
    n_tdb = ip[ML.IP_N_TDB]
    d0 = ip[ML.IP_DIAG] + ip[ML.IP_N_AMB] * ML.N_DA
    k_audit = ip[ML.IP_AUDIT]
    torque = 0.0
    for k in range(n_tdb):
        rec = start + k * ML.IT_SIZE
        po, row, k_ring = ip[rec + ML.IT_P], ip[rec + ML.IT_ROW], ip[rec + ML.IT_RING]
        k_race = ip[rec + ML.IT_RACE]
        race_speed = y[k_race] if k_race >= 0 else 0.0
        x, yy = _station(mat, row, y, 0, n)
        vx, vy = _station(mat, row, y, n, n)
        bx, by, bvx, bvy = tdb_base(t, c, s, speed, p, ip, k)
        xb, yb, vxb, vyb = bx, by, bvx, bvy
        if k_ring >= 0:
            xb, yb, vxb, vyb = y[k_ring], y[k_ring + 1], y[k_ring + 2], y[k_ring + 3]
        surface = speed * p[po + ML.T_JOURNAL_RADIUS]
        if k_race >= 0:
            # the race's bore moves too: rolling is Omega R = omega_r (R + c) - w c
            surface -= race_speed * p[po + ML.T_RACE_RADIUS]
        delta, fn, ft, slip, cfx, cfy = contact(x, yy, vx, vy, xb, yb, vxb, vyb, surface,
                                                ip[rec + ML.IT_LAW], p, po, dydt, k_audit)
        if delta > 0.0:
            _apply(mat, row, cfx, cfy, forces, n)
            # the tangential force ft at the journal's surface turns the spin (z) by R ft
            torque += p[po + ML.T_JOURNAL_RADIUS] * ft
        load = 0.0
        if k_ring >= 0:
            cb = p[po + ML.T_MOUNT_C]
            if k_race >= 0:
                sx, sy, dv, loss = _ball_set(xb - bx, yb - by, vxb - bvx, vyb - bvy,
                                             y[k_race + 1], p, po, ip[rec + ML.IT_BALLS])
                # the ball set's radial load on the race: Palmgren's P1
                load = math.sqrt(sx * sx + sy * sy)
                if k_audit >= 0:
                    dydt[k_audit + ML.AU_CAGE] += dv * p[po + ML.T_CAGE_RATIO] * race_speed
                    dydt[k_audit + ML.AU_DAMPING] += loss
            else:
                kb = p[po + ML.T_MOUNT_K]
                sx, sy = -kb * (xb - bx), -kb * (yb - by)
            inv_mb = p[po + ML.T_INV_RING_MASS]
            dydt[k_ring] = vxb
            dydt[k_ring + 1] = vyb
            dydt[k_ring + 2] = (sx - cb * (vxb - bvx) - cfx) * inv_mb - shock_x
            dydt[k_ring + 3] = (sy - cb * (vyb - bvy) - cfy) * inv_mb - shock_y
            if k_audit >= 0 and inv_mb > 0.0:
                # the ring's inertial force in the base's frame, -m a, on its velocity
                dydt[k_audit + ML.AU_SHOCK] -= (shock_x * vxb + shock_y * vyb) / inv_mb
            if k_audit >= 0:
                dydt[k_audit + ML.AU_DAMPING] += cb * ((vxb - bvx) ** 2 + (vyb - bvy) ** 2)
        power = -ft * slip  # >= 0: friction opposes the slip
        if k_race >= 0:
            power += _race(race_speed, ft, load, p, po, dydt, k_race)
        dydt[ip[rec + ML.IT_HEAT]] = power
        gap[k] = delta
        gap[n_tdb + k] = fn
        if record:
            record_contact(diag, d0 + k * ML.N_DT, delta, fn, ft, slip, cfx, cfy, x, yy, xb,
                           yb, bx, by, power)
    return torque


@njit(**INLINE)
def _inputs(t, c, s, speed, free, at, n):
    """The unbalances, the synchronous AMB force and gravity.

    ``c, s = cos, sin`` of the key mark's angle (``Omega t``, or the free
    spin's ``phi``). Phases are from the key mark
    (``docs/design.md#whole-machines``); a step of the AMB force switches
    on the segment start.
    """
    y, p, ip, mat, forces, dydt, _ = arrays(at)
    start = ip[ML.IP_UNB_START]
    for u in range(ip[ML.IP_N_UNB]):
        rec = start + u * ML.IU_SIZE
        po = ip[rec + ML.IU_P]
        if unbalance_off(p, po):
            continue
        amp = p[po + ML.U_MASS_ECCENTRICITY] * speed * speed if free else p[po + ML.U_FORCE]
        fx, fy = synchronous(amp, c, s, p[po + ML.U_COS], p[po + ML.U_SIN])
        _apply(mat, ip[rec + ML.IU_ROW], fx, fy, forces, n)
        _unbalance_work(fx, fy, ip[rec + ML.IU_ROW], y, ip, mat, dydt, n)
    g = ip[ML.IP_GRAVITY]
    if g >= 0:
        for j in range(n):
            forces[j] += p[g + j]
    row = ip[ML.IP_AMBF_ROW]
    if row >= 0:
        amp = ramp(p[ML.P_AMBF_AMP], p[ML.P_AMBF_START], p[ML.P_AMBF_TIME], t,
                   p[ML.P_SEGMENT_START])
        fx, fy = synchronous(amp, c, s, p[ML.P_AMBF_COS], p[ML.P_AMBF_SIN])
        _apply(mat, row, fx, fy, forces, n)
        k_audit = ip[ML.IP_AUDIT]
        if k_audit >= 0:
            # the synchronous force is the AMB's too
            vx, vy = _station(mat, row, y, n, n)
            dydt[k_audit + ML.AU_AMB] += fx * vx + fy * vy


@njit(**INLINE)
def _shock(t, p):
    """The base's acceleration ``(a_x, a_y)`` at ``t``: a half-sine over the segments
    that start within it (its start and end are breakpoints), else 0."""
    t0, length = p[ML.P_SHOCK_START], p[ML.P_SHOCK_DURATION]
    segment = p[ML.P_SEGMENT_START]
    if length <= 0.0 or segment < t0 or segment >= t0 + length:
        return 0.0, 0.0
    s = math.sin(math.pi * (t - t0) / length)
    return p[ML.P_SHOCK_AX] * s, p[ML.P_SHOCK_AY] * s


@njit(**INLINE)
def _shock_forces(ax, ay, y, p, ip, forces, dydt, n):
    """The shock's inertial force on the rotor, ``-M T a``, and its work in the audit."""
    k = ip[ML.IP_SHOCK]
    k_audit = ip[ML.IP_AUDIT]
    for j in range(n):
        f = p[k + j] * ax + p[k + n + j] * ay
        forces[j] += f
        if k_audit >= 0:
            dydt[k_audit + ML.AU_SHOCK] += f * y[n + j]


@njit(**INLINE)
def _unbalance_work(fx, fy, row, y, ip, mat, dydt, n):
    """The power of an unbalance's force at its station, into the energy audit."""
    k_audit = ip[ML.IP_AUDIT]
    if k_audit >= 0:
        vx, vy = _station(mat, row, y, n, n)
        dydt[k_audit + ML.AU_UNBALANCE] += fx * vx + fy * vy


@njit(**INLINE)
def _spin(t, c, s, speed, friction_torque, at, n):
    """A free spin's rates, ``phi' = Omega`` and ``I_p Omega' = T_drive - T_drag(Omega) +
    friction`` (:func:`.drag.spin_drag`), and the unbalances' tangential pull ``m e Omega'``
    that its acceleration adds."""
    y, p, ip, mat, forces, dydt, _ = arrays(at)
    k = ip[ML.IP_SPIN]
    drive = p[ML.P_DRIVE_TORQUE] if p[ML.P_SEGMENT_START] < p[ML.P_DRIVE_OFF] else 0.0
    drag = spin_drag(speed, p[ML.P_DRAG_CONSTANT], p[ML.P_DRAG_SMOOTHING], p[ML.P_DRAG],
                     p[ML.P_DRAG_QUADRATIC])
    accel = (drive - drag + friction_torque) * p[ML.P_INV_POLAR]
    dydt[k] = speed
    dydt[k + 1] = accel
    start = ip[ML.IP_UNB_START]
    for u in range(ip[ML.IP_N_UNB]):
        rec = start + u * ML.IU_SIZE
        po = ip[rec + ML.IU_P]
        if unbalance_off(p, po):
            continue
        # i e^{i phi}: the key mark a quarter turn on, cos -> -sin, sin -> cos
        fx, fy = synchronous(p[po + ML.U_MASS_ECCENTRICITY] * accel, -s, c, p[po + ML.U_COS],
                             p[po + ML.U_SIN])
        _apply(mat, ip[rec + ML.IU_ROW], fx, fy, forces, n)
        _unbalance_work(fx, fy, ip[rec + ML.IU_ROW], y, ip, mat, dydt, n)
    k_audit = ip[ML.IP_AUDIT]
    if k_audit >= 0:
        dydt[k_audit + ML.AU_DRIVE] += drive * speed
        dydt[k_audit + ML.AU_DRAG] += drag * speed


@njit(**INLINE)
def evaluate_machine(t, c, s, at):
    """Write ``dy/dt`` of the machine into ``dydt``, its contacts into ``gap``.

    ``at`` holds the arrays' addresses (:class:`.views.Addresses`). ``c, s =
    cos, sin(Omega t)``, or of the free spin's ``phi`` (a state).
    ``gap[k]`` is the penetration at TDB ``k``, ``gap[n_tdb + k]`` its
    normal force; the diagnostics of every station are left in
    ``scratch`` (:mod:`.layout`).
    """
    y, p, ip, mat, scratch, dydt, _ = arrays(at)
    n = ip[ML.IP_N_Q]
    for j in range(n):
        scratch[j] = 0.0
    k_spin = ip[ML.IP_SPIN]
    free = k_spin >= 0
    speed = p[ML.P_SPEED]
    if free:
        speed = y[k_spin + 1]
        c = math.cos(y[k_spin])
        s = math.sin(y[k_spin])
    k_audit = ip[ML.IP_AUDIT]
    if k_audit >= 0:
        for j in range(ML.N_AUDIT):
            dydt[k_audit + j] = 0.0
    _inputs(t, c, s, speed, free, at, n)
    shock_x = shock_y = 0.0
    if ip[ML.IP_SHOCK] >= 0:
        shock_x, shock_y = _shock(t, p)
        _shock_forces(shock_x, shock_y, y, p, ip, scratch, dydt, n)
    # the output's diagnostics; the integration's stages skip them (2.4 % of a drop's time)
    record = p[ML.P_DIAGNOSTICS] != 0.0
    _ambs(t, at, n, record)
    torque = _tdbs(t, c, s, speed, shock_x, shock_y, at, n, record)
    if free:
        _spin(t, c, s, speed, torque, at, n)
    elif k_audit >= 0:
        # a held speed: whatever holds it balances the friction torque
        dydt[k_audit + ML.AU_DRIVE] -= torque * speed
    loss = _rotor_forces(speed, y, ip, mat, scratch, n)
    if k_audit >= 0:
        # the rotor's own (structural) damping, q'^T C q' (zero for a rigid rotor)
        dydt[k_audit + ML.AU_DAMPING] += loss
    kind = ip[ML.IP_KIND_MINV]
    columns = n >= COLUMNS_FROM and kind == ML.KIND_DENSE
    if columns:
        _dense_product(mat, 0, scratch, n, dydt, n, n)
    for i in range(n):
        dydt[i] = y[n + i]
        if not columns:
            dydt[n + i] = _entry(mat, 0, i, kind, scratch, n, n)

