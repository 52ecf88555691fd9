"""The evaluation of a one-plane machine: a rigid disk, one AMB, one bushing TDB.

The paper's disk is the smallest machine (``docs/design.md#one-plane-machines``): a
rotor of two coordinates ``(x, y)`` whose every station map is the identity,
no damping, gyroscopic or stiffness matrix, one AMB station under its own PID
(or its linearised equivalent), one TDB station without a ball set, and its
unbalances. :func:`evaluate_one_plane` computes what
:func:`.rhs.evaluate_machine` computes for such a machine, the same
operations in the same order, with the station loops, the maps and the
matrix products written out: the same derivatives, contacts and diagnostics
to the bit (``tests/unit/test_one_plane.py``), at a fraction of the cost
(the benchmarks page gives it).
:func:`is_one_plane` says which packed machines qualify; the others, and a
one-plane machine in a run with a failure, gravity, a shock or a free spin,
take the general evaluation.
"""

import numpy as np
from numba import njit

from . import layout as ML
from .actuation import ramp, synchronous
from .rhs import (
    INLINE,
    actuator_force,
    arrays,
    clip,
    contact,
    pid_law,
    record_contact,
    tdb_base,
    unbalance_off,
)


@njit(**INLINE)
def _inputs(t, c, s, p, ip, y, dydt, k_audit):
    """The unbalances and the synchronous AMB force ``(fx, fy)``, added as the general
    evaluation adds them (from zero, in the same order), and their work."""
    fx = fy = 0.0
    start = ip[ML.IP_UNB_START]
    vx, vy = y[2], y[3]
    for u in range(ip[ML.IP_N_UNB]):
        po = ip[start + u * ML.IU_SIZE + ML.IU_P]
        if unbalance_off(p, po):
            continue
        ux, uy = synchronous(p[po + ML.U_FORCE], c, s, p[po + ML.U_COS], p[po + ML.U_SIN])
        fx += ux
        fy += uy
        if k_audit >= 0:
            dydt[k_audit + ML.AU_UNBALANCE] += ux * vx + uy * vy
    if ip[ML.IP_AMBF_ROW] >= 0:
        amp = ramp(p[ML.P_AMBF_AMP], p[ML.P_AMBF_START], p[ML.P_AMBF_TIME], t,
                   p[ML.P_SEGMENT_START])
        sx, sy = synchronous(amp, c, s, p[ML.P_AMBF_COS], p[ML.P_AMBF_SIN])
        fx += sx
        fy += sy
        if k_audit >= 0:
            dydt[k_audit + ML.AU_AMB] += sx * vx + sy * vy
    return fx, fy


@njit(**INLINE)
def _amb(y, p, ip, diag, dydt, k_audit, record):
    """The AMB's force on the rotor under its own PID, and its integral's and filter's
    rates; its reading, force and currents into the diagnostics."""
    rec = ip[ML.IP_AMB_START]
    po = ip[rec + ML.IA_P]
    d = ip[ML.IP_DIAG]
    x, yy = y[0], y[1]
    diag[d + ML.DA_SX] = x
    diag[d + ML.DA_SY] = yy
    ix, iy = pid_law(x, yy, y[2], y[3], y, ip[rec + ML.IA_INTEGRAL], ip[rec + ML.IA_FILTER],
                     p, po, dydt)
    imax = p[po + ML.A_IMAX]
    ix = clip(ix, imax)
    iy = clip(iy, imax)
    fx, fy = actuator_force(x, yy, ix, iy, ip[rec + ML.IA_MODEL], p, po, diag, d, record)
    if k_audit >= 0:
        dydt[k_audit + ML.AU_AMB] += fx * y[2] + fy * y[3]
    if record:
        diag[d + ML.DA_FX] = fx
        diag[d + ML.DA_FY] = fy
        diag[d + ML.DA_IX] = ix
        diag[d + ML.DA_IY] = iy
    return fx, fy


@njit(**INLINE)
def _tdb(t, c, s, speed, y, p, ip, diag, dydt, gap, k_audit, record):
    """The TDB's contact force on the rotor ``(fx, fy)`` and on its ring, the ring's rates,
    the friction's heat and the contact into ``gap``; returns the force and the friction
    torque on the spin."""
    rec = ip[ML.IP_TDB_START]
    po, k_ring = ip[rec + ML.IT_P], ip[rec + ML.IT_RING]
    x, yy, vx, vy = y[0], y[1], y[2], y[3]
    bx, by, bvx, bvy = tdb_base(t, c, s, speed, p, ip, 0)
    xb, yb, vxb, vyb = bx, by, bvx, bvy
    if k_ring >= 0:
        xb, yb, vxb, vyb = y[k_ring], y[k_ring + 1], y[k_ring + 2], y[k_ring + 3]
    delta, fn, ft, slip, cfx, cfy = contact(x, yy, vx, vy, xb, yb, vxb, vyb,
                                            speed * p[po + ML.T_JOURNAL_RADIUS],
                                            ip[rec + ML.IT_LAW], p, po, dydt, k_audit)
    torque = p[po + ML.T_JOURNAL_RADIUS] * ft if delta > 0.0 else 0.0
    if k_ring >= 0:
        cb, kb = p[po + ML.T_MOUNT_C], p[po + ML.T_MOUNT_K]
        inv_mb = p[po + ML.T_INV_RING_MASS]
        dydt[k_ring] = vxb
        dydt[k_ring + 1] = vyb
        # the general evaluation's ring, less its shock (none in a one-plane run)
        dydt[k_ring + 2] = (-kb * (xb - bx) - cb * (vxb - bvx) - cfx) * inv_mb - 0.0
        dydt[k_ring + 3] = (-kb * (yb - by) - cb * (vyb - bvy) - cfy) * inv_mb - 0.0
        if k_audit >= 0:
            dydt[k_audit + ML.AU_DAMPING] += cb * ((vxb - bvx) ** 2 + (vyb - bvy) ** 2)
    power = -ft * slip
    dydt[ip[rec + ML.IT_HEAT]] = power
    gap[0] = delta
    gap[1] = fn
    if record:
        record_contact(diag, ip[ML.IP_DIAG] + ip[ML.IP_N_AMB] * ML.N_DA, delta, fn, ft, slip,
                       cfx, cfy, x, yy, xb, yb, bx, by, power)
    return cfx, cfy, torque


@njit(**INLINE)
def evaluate_one_plane(t, c, s, at):
    """Write ``dy/dt`` of a one-plane machine into ``dydt``, its contact into ``gap`` and its
    diagnostics into ``scratch``, as :func:`.rhs.evaluate_machine` does.

    ``at`` holds the arrays' addresses (:class:`.views.Addresses`); ``c, s =
    cos, sin(Omega t)``. The generalised forces are summed as the general
    evaluation sums them: the unbalances, the synchronous AMB force, the
    AMB, the contact.
    """
    y, p, ip, mat, diag, dydt, gap = arrays(at)
    speed = p[ML.P_SPEED]
    k_audit = ip[ML.IP_AUDIT]
    if k_audit >= 0:
        for j in range(ML.N_AUDIT):
            dydt[k_audit + j] = 0.0
    record = p[ML.P_DIAGNOSTICS] != 0.0
    fx, fy = _inputs(t, c, s, p, ip, y, dydt, k_audit)
    ax, ay = _amb(y, p, ip, diag, dydt, k_audit, record)
    fx += ax
    fy += ay
    cx, cy, torque = _tdb(t, c, s, speed, y, p, ip, diag, dydt, gap, k_audit, record)
    fx += cx
    fy += cy
    if k_audit >= 0:
        # a held speed: whatever holds it balances the friction torque
        dydt[k_audit + ML.AU_DRIVE] -= torque * speed
    dydt[0] = y[2]
    dydt[1] = y[3]
    dydt[2] = mat[0, 0] * fx
    dydt[3] = mat[1, 1] * fy


def is_one_plane(ip: np.ndarray, matrices: np.ndarray, p: np.ndarray) -> bool:
    """Whether :func:`evaluate_one_plane` evaluates the packed machine ``ip, matrices, p``
    (:mod:`.layout`) as the general evaluation does.

    >>> from ambcontact import presets
    >>> from ambcontact.machine import MachineRun
    >>> from ambcontact.machine.packing import pack_machine
    >>> disk = pack_machine(*presets.paper_machine("fig4"))
    >>> is_one_plane(disk.ip, disk.matrices, disk.p)
    True
    >>> body = pack_machine(presets.machine("rigid-body"), MachineRun())
    >>> is_one_plane(body.ip, body.matrices, body.p)
    False
    """
    n = int(ip[ML.IP_N_Q])
    if n != 2 or ip[ML.IP_N_AMB] != 1 or ip[ML.IP_N_TDB] != 1 or ip[ML.IP_N_CTRL] != 0:
        return False
    if max(ip[ML.IP_SPIN], ip[ML.IP_GRAVITY], ip[ML.IP_SHOCK]) >= 0:
        return False
    if p[ML.P_FAIL_TIME] != np.inf:
        return False
    if (ip[ML.IP_KIND_MINV] != ML.KIND_DIAGONAL
            or any(ip[k] != ML.KIND_ZERO for k in (ML.IP_KIND_C, ML.IP_KIND_G, ML.IP_KIND_K))):
        return False
    amb, tdb = ip[ML.IP_AMB_START], ip[ML.IP_TDB_START]
    if ip[amb + ML.IA_CONTROLLER] >= 0 or ip[tdb + ML.IT_RACE] >= 0:
        return False
    rows = [ip[amb + ML.IA_ACTUATOR_ROW], ip[amb + ML.IA_SENSOR_ROW], ip[tdb + ML.IT_ROW]]
    rows += [ip[ip[ML.IP_UNB_START] + u * ML.IU_SIZE + ML.IU_ROW]
             for u in range(ip[ML.IP_N_UNB])]
    if ip[ML.IP_AMBF_ROW] >= 0:
        rows.append(ip[ML.IP_AMBF_ROW])
    identity = np.eye(2)
    return all(np.array_equal(matrices[r:r + 2, :2], identity) for r in rows)
