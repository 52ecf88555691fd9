"""Independent plain-Python right-hand side of the model, for checking and benchmarking.

The compiled engine (:mod:`ambcontact.physics`, :mod:`ambcontact.engine.integrator`)
is checked against this module, which writes the equations of motion
(``docs/design.md#equations-of-motion``) again from scratch, in the paper's complex
notation ``z = x + i y``, and integrates them with :func:`scipy.integrate.solve_ivp`.
It deliberately does not import :mod:`ambcontact.physics`: a slip in a
compiled kernel then shows up as a disagreement instead of being copied.
It borrows from the package only the parameter objects of
:mod:`ambcontact.engine.model` and, in :func:`solve_reference`, the initial state,
absolute tolerances, breakpoints and largest step of the one engine's run
(:func:`borrowed_packing`: the scenario's machine packed), and the disk's state
order (:func:`ambcontact.engine.state_layout.disk_layout`, read by
:func:`state_layout`), as the machine's reference shares a machine's.

Equations (SI units, every phase measured from the key mark,
``e(t) = exp(i Omega t)``, ``t_seg`` the start of the smooth segment)::

    m z''   = F_amb + F_c + [f_u H(t_seg - t_u) e^{i phi_u} + A(t) e^{i phi_AMB}] e(t)
    mB zB'' = -kB (zB - zb) - cB (zB' - zb') - F_c
    zb      = a(t) e^{i phi_TDB} e(t),
    zb'     = (a'(t) + i Omega a(t)) e^{i phi_TDB} e(t)

with ``F_c = -f_n n + f_t i n`` on the rotor, ``n = (z - zB)/|z - zB|``,
penetration ``delta = |z - zB| - c_r``, ``f_n`` from the contact law
(clamped at 0), ``f_t = -mu f_n s / sqrt(s^2 + eps^2)`` and slip ``s =
Omega (R_B - c_r) + Re(conj(i n) (z' - zB'))``. A rigid TDB follows its
base (``zB = zb``). Steps (zero-duration ramps and the unbalance switch)
are decided on the segment start ``t_seg`` (``t`` itself when no segment
is given), exactly as the engine does, so that no Runge-Kutta stage
straddles a jump.

Examples
--------
>>> from ambcontact import presets
>>> case = presets.paper("fig3")
>>> f = reference_rhs(case)
>>> dydt = f(0.0, np.zeros(8))
>>> round(float(dydt[2]), 6)  # unbalance 425 N / 4.25 kg along +x at t = 0
100.0
"""

from __future__ import annotations

import cmath
import math
import time
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from scipy.integrate import solve_ivp

from ..engine.model import NonlinearAMB, Scenario
from ..engine.state_layout import disk_layout
from ..machine.disk_scenario import disk_machine
from ..machine.packing import pack_machine

__all__ = [
    "ReferenceSolution",
    "StateLayout",
    "pid_gains",
    "reference_penetration",
    "reference_rhs",
    "rotating_frame",
    "solve_reference",
    "state_layout",
]


@dataclass(frozen=True)
class StateLayout:
    """Offsets of the state blocks (-1 when a block is absent) and the state count.

    Rotor ``x, y, vx, vy`` first; then the TDB ``xB, yB, vxB, vyB`` unless
    it is rigid; then the PID integrals ``int x, int y`` (nonlinear AMB with
    an integral pole); then the derivative filter states (nonlinear AMB with
    a filter time constant).
    """

    tdb: int
    pid: int
    filt: int
    n_states: int


def state_layout(scenario: Scenario) -> StateLayout:
    """The state layout of ``scenario``: the offsets of the disk's order
    (:func:`ambcontact.engine.state_layout.disk_layout`), the one thing the two share.

    Examples
    --------
    >>> from ambcontact import presets
    >>> state_layout(presets.paper("fig4"))
    StateLayout(tdb=4, pid=8, filt=-1, n_states=10)
    """
    layout = disk_layout(scenario)
    return StateLayout(layout.offset("tdb:ring"), layout.offset("amb:integral"),
                       layout.offset("amb:filter"), layout.size)


def pid_gains(amb: NonlinearAMB, mass: float) -> tuple[float, float, float]:
    """PID gains ``(kp, ki, kd)``: linearised poles at ``(s^2 + 2 xi wn s + wn^2)(s + p)``.

    Derived here again from the magnet law: at the centre one axis gives
    ``F = k_s x + k_i i_c`` with ``k_i = 4 k_m i0 / g0^2`` and ``k_s = 4 k_m
    i0^2 cos(a) / g0^3``; with ``i_c = -(kp x + ki int x + kd x')`` the
    characteristic polynomial ``m s^3 + k_i kd s^2 + (k_i kp - k_s) s + k_i ki``
    is matched to ``m (s^2 + 2 xi wn s + wn^2)(s + p)``, ``p = ratio wn``.

    Parameters
    ----------
    amb : NonlinearAMB
        The bearing.
    mass : float
        Rotor mass (kg).

    Returns
    -------
    tuple of float
        ``kp`` (A/m), ``ki`` (A/(m s)), ``kd`` (A s/m).
    """
    wn, xi = amb.natural_frequency, amb.damping_ratio
    g0, i0, km = amb.nominal_gap, amb.bias_current, amb.magnet_constant
    k_i = 4.0 * km * i0 / g0**2
    k_s = 4.0 * km * i0**2 * math.cos(math.radians(amb.pole_angle_deg)) / g0**3
    pole = amb.integral_pole_ratio * wn
    kd = mass * (2.0 * xi * wn + pole) / k_i
    kp = (mass * (wn**2 + 2.0 * xi * wn * pole) + k_s) / k_i
    ki = mass * wn**2 * pole / k_i
    return kp, ki, kd


def _ramp(target: float, start: float, duration: float, t: float, t_seg: float
          ) -> tuple[float, float]:
    """Ramp value and rate at ``t``; a zero-duration ramp is a step decided on ``t_seg``."""
    if duration <= 0.0:
        return (target if t_seg >= start else 0.0), 0.0
    if t <= start:
        return 0.0, 0.0
    if t >= start + duration:
        return target, 0.0
    return target * (t - start) / duration, target / duration


def _base_motion(scenario: Scenario) -> Callable[[float, complex, float], tuple[complex, complex]]:
    """``(zb, zb')`` of the TDB base as a function of ``(t, exp(i Omega t), t_seg)``."""
    whirl = scenario.tdb_whirl
    rotor = scenario.system.rotor
    radius, start, duration, speed = (whirl.radius, whirl.ramp_start, whirl.ramp_time,
                                      rotor.speed)
    phasor = cmath.exp(1j * math.radians(whirl.phase_deg))

    def base(t: float, rot: complex, t_seg: float) -> tuple[complex, complex]:
        a, da = _ramp(radius, start, duration, t, t_seg)
        if a == 0.0:
            return 0j, 0j
        e = phasor * rot
        return a * e, (da + 1j * speed * a) * e

    return base


def reference_penetration(scenario: Scenario) -> Callable[[float, np.ndarray], float]:
    """Penetration ``|z - zB| - c_r`` (m) of a state: the contact event function.

    Parameters
    ----------
    scenario : Scenario
        The run (for the clearance, the TDB model and its base motion).

    Returns
    -------
    callable
        ``g(t, y) -> float``, positive in contact. Step inputs of the base
        are decided on ``t`` itself.
    """
    lay = state_layout(scenario)
    clearance = scenario.system.tdb.clearance
    speed = scenario.system.rotor.speed
    base = _base_motion(scenario)
    k = lay.tdb

    def penetration(t: float, y: np.ndarray) -> float:
        if k >= 0:
            zb = complex(y[k], y[k + 1])
        else:
            zb = base(t, cmath.exp(1j * (speed * t)), t)[0]
        return abs(complex(y[0], y[1]) - zb) - clearance

    return penetration


def reference_rhs(scenario: Scenario, *, segment_start: float | None = None
                  ) -> Callable[[float, np.ndarray], np.ndarray]:
    """Right-hand side ``f(t, y) -> dy/dt`` of ``scenario``, in plain Python.

    Parameters
    ----------
    scenario : Scenario
        The system and inputs (solver settings are not used).
    segment_start : float, optional
        Start of the smooth segment on which step inputs (zero-duration
        ramps and the unbalance switch) are decided. ``None`` decides them
        on ``t`` itself: on for ``t >= start``.

    Returns
    -------
    callable
        ``f(t, y)`` with ``y`` laid out as :func:`state_layout`; returns a
        new float array.
    """
    sysm = scenario.system
    rotor, amb, tdb, contact = sysm.rotor, sysm.amb, sysm.tdb, sysm.contact
    lay = state_layout(scenario)
    k_tdb, k_pid, k_fil = lay.tdb, lay.pid, lay.filt
    m, speed = rotor.mass, rotor.speed
    inv_m = 1.0 / m
    unb = rotor.unbalance_force * cmath.exp(1j * math.radians(rotor.unbalance_phase_deg))
    unb_on = rotor.unbalance_on_time
    force = scenario.amb_force
    f_phasor = cmath.exp(1j * math.radians(force.phase_deg))
    f_amp, f_start, f_time = force.amplitude, force.ramp_start, force.ramp_time
    base = _base_motion(scenario)
    mb, kb, cb = tdb.mass, tdb.mount_stiffness, tdb.mount_damping
    clearance, surface = tdb.clearance, speed * tdb.rotor_radius
    law, kc, cc = contact.law, contact.stiffness, contact.damping
    mu, eps2 = contact.friction_coefficient, contact.slip_regularisation**2
    nonlinear = isinstance(amb, NonlinearAMB)
    if nonlinear:
        kp, ki, kd = pid_gains(amb, m)
        g0, i0, imax, km = (amb.nominal_gap, amb.bias_current, amb.max_current,
                            amb.magnet_constant)
        cos_pole = math.cos(math.radians(amb.pole_angle_deg))
        tau = amb.derivative_filter_time
    else:
        k_amb = m * amb.natural_frequency**2
        c_amb = 2.0 * amb.damping_ratio * amb.natural_frequency * m

    def magnets(s: float, integral: float, rate: float) -> float:
        """Net pull of the two magnets of one axis on displacement ``s`` (N)."""
        ic = -(kp * s + ki * integral + kd * rate)
        i_plus = min(max(i0 + ic, 0.0), imax)
        i_minus = min(max(i0 - ic, 0.0), imax)
        return km * ((i_plus / (g0 - s * cos_pole))**2 - (i_minus / (g0 + s * cos_pole))**2)

    def normal(delta: float, rate: float) -> float:
        if law == "linear":
            f = kc * delta + cc * rate
        elif law == "hertz":
            f = kc * delta**1.5 + cc * rate
        else:  # hunt-crossley, damping = alpha
            f = kc * delta**1.5 * (1.0 + 1.5 * cc * rate)
        return f if f > 0.0 else 0.0

    def f(t: float, y: np.ndarray) -> np.ndarray:
        s = y.tolist()
        t_seg = t if segment_start is None else segment_start
        z, v = complex(s[0], s[1]), complex(s[2], s[3])
        rot = cmath.exp(1j * (speed * t))
        zb0, vb0 = base(t, rot, t_seg)
        if k_tdb >= 0:
            zb, vb = complex(s[k_tdb], s[k_tdb + 1]), complex(s[k_tdb + 2], s[k_tdb + 3])
        else:
            zb, vb = zb0, vb0
        rate = v
        if nonlinear:
            integral = complex(s[k_pid], s[k_pid + 1]) if k_pid >= 0 else 0j
            if k_fil >= 0:
                rate = (z - complex(s[k_fil], s[k_fil + 1])) / tau
            f_amb = complex(magnets(z.real, integral.real, rate.real),
                            magnets(z.imag, integral.imag, rate.imag))
        else:
            f_amb = -k_amb * z - c_amb * v
        d = z - zb
        r = abs(d)
        f_c = 0j
        if r - clearance > 0.0:
            n = d / r
            v_rel = v - vb
            fn = normal(r - clearance, (n.conjugate() * v_rel).real)
            tangent = 1j * n
            slip = surface + (tangent.conjugate() * v_rel).real
            ft = -mu * fn * slip / math.sqrt(slip * slip + eps2)
            f_c = -fn * n + ft * tangent
        amp = _ramp(f_amp, f_start, f_time, t, t_seg)[0]
        drive = ((unb if t_seg >= unb_on else 0j) + amp * f_phasor) * rot
        acc = (f_amb + f_c + drive) * inv_m
        out = [v.real, v.imag, acc.real, acc.imag]
        if k_tdb >= 0:
            acc_b = (-kb * (zb - zb0) - cb * (vb - vb0) - f_c) / mb
            out += [vb.real, vb.imag, acc_b.real, acc_b.imag]
        if k_pid >= 0:
            out += [z.real, z.imag]
        if k_fil >= 0:
            out += [rate.real, rate.imag]
        return np.array(out)

    return f


@dataclass(frozen=True, eq=False)
class ReferenceSolution:
    """Result of :func:`solve_reference`.

    Attributes
    ----------
    t : ndarray
        Output times (s): ``t_eval`` if given, else every accepted step.
    y : ndarray
        States at ``t``, shape ``(len(t), n_states)`` (the engine's
        orientation, not scipy's).
    t_final : float
        Time reached (``t_end`` unless a failure or the wall-time cap).
    y_final : ndarray
        State at ``t_final``.
    event_times : ndarray
        Contact onset and loss times found by the event function (s).
    event_kinds : ndarray
        ``+1`` onset, ``-1`` loss, for each of ``event_times``.
    nfev, njev, nlu : int
        Right-hand side and Jacobian evaluations and LU decompositions
        summed over all ``solve_ivp`` calls.
    n_steps : int
        Accepted steps (counted only when ``t_eval`` is None, else -1).
    n_calls : int
        Number of ``solve_ivp`` restarts (segments plus events).
    wall_time_s : float
        Wall time of the whole solution (s).
    success : bool
        Whether ``t_end`` was reached.
    message : str
        Why it stopped.
    """

    t: np.ndarray
    y: np.ndarray
    t_final: float
    y_final: np.ndarray
    event_times: np.ndarray
    event_kinds: np.ndarray
    nfev: int
    njev: int
    nlu: int
    n_steps: int
    n_calls: int
    wall_time_s: float
    success: bool
    message: str


class _WallTimeExceeded(Exception):
    """Raised inside the right-hand side when the wall-time cap is reached."""


def _capped(fun: Callable[[float, np.ndarray], np.ndarray], deadline: float
            ) -> Callable[[float, np.ndarray], np.ndarray]:
    """``fun`` that raises :class:`_WallTimeExceeded` once ``time.perf_counter() > deadline``."""
    calls = [0]

    def capped(t: float, y: np.ndarray) -> np.ndarray:
        calls[0] += 1
        if calls[0] % 256 == 0 and time.perf_counter() > deadline:
            raise _WallTimeExceeded
        return fun(t, y)

    return capped


def _event(penetration: Callable[[float, np.ndarray], float], direction: float
           ) -> Callable[[float, np.ndarray], float]:
    """Terminal ``solve_ivp`` event on the penetration crossing zero in ``direction``."""

    def event(t: float, y: np.ndarray) -> float:
        return penetration(t, y)

    event.terminal = True
    event.direction = direction
    return event


def turned(y: np.ndarray, angle: float | np.ndarray, n_turned: int | None = None
           ) -> np.ndarray:
    """``y`` (each row, for 2-d ``y``) with its ``(x, y)`` pairs times ``e^{i angle}``.

    Only the first ``n_turned`` states (default all) are pairs; the rest,
    a machine's scalars (``StateLayout.turned``), stay as they are.
    """
    y = np.asarray(y, dtype=float)
    n = y.shape[-1] if n_turned is None else n_turned
    out = y.copy()
    z = (y[..., 0:n:2] + 1j * y[..., 1:n:2]) * np.exp(1j * np.asarray(angle))
    out[..., 0:n:2], out[..., 1:n:2] = z.real, z.imag
    return out


def rotating_frame(fun: Callable[[float, np.ndarray], np.ndarray], speed: float,
                   n_turned: int | None = None) -> Callable[[float, np.ndarray], np.ndarray]:
    """The right-hand side ``fun`` (fixed frame) rewritten for ``Y = y e^{-i speed t}``.

    Each ``(x, y)`` pair of the state is one complex number; ``dY/dt =
    e^{-i speed t} fun(t, y) - i speed Y``. This is the change of
    variables the engine makes with ``solver.frame = "rotating"``, written
    again in numpy. Only the first ``n_turned`` states (default all: the
    disk's) are pairs; a machine's scalars are not turned.

    Examples
    --------
    >>> spin = rotating_frame(lambda t, y: np.array([-y[1], y[0]]), 1.0)
    >>> rate = spin(0.3, np.array([1.0, 0.0]))  # a point turning with the frame stands still
    >>> bool(np.allclose(rate, 0.0, atol=1e-15))
    True
    """

    def rotating(t: float, y: np.ndarray) -> np.ndarray:
        n = y.size if n_turned is None else n_turned
        dy = turned(np.asarray(fun(t, turned(y, speed * t, n))), -speed * t, n)
        dy[0:n:2] += speed * y[1:n:2]
        dy[1:n:2] -= speed * y[0:n:2]
        return dy

    return rotating


@dataclass(frozen=True)
class BorrowedPacking:
    """What :func:`solve_reference` takes from the one engine: the start and the absolute
    tolerances (in the disk's order), the breakpoints and the largest step."""

    y0: np.ndarray
    atol: np.ndarray
    breakpoints: np.ndarray
    max_step: float


def borrowed_packing(scenario: Scenario) -> BorrowedPacking:
    """The one engine's packing of ``scenario`` (its machine,
    :func:`~ambcontact.machine.packing.pack_machine`), the states in the disk's order.

    >>> from ambcontact import presets
    >>> packed = borrowed_packing(presets.paper("fig4"))
    >>> packed.y0.size, float(packed.y0[2]), round(packed.max_step, 12)   # a kick; T / 8
    (10, 0.3, 0.000785398163)
    """
    packed = pack_machine(*disk_machine(scenario))
    names = packed.layout.names
    order = [names.index(name) for name in disk_layout(scenario).names]
    return BorrowedPacking(packed.y0[order], packed.atol[order], packed.breakpoints,
                           packed.max_step)


def in_disk_order(result) -> np.ndarray:
    """The final state of a scenario's :class:`~ambcontact.engine.result.Result` in the
    disk's order (:func:`~ambcontact.engine.state_layout.disk_layout`), the reference's: its
    blocks by name, the machine's energy and audit integrals left out.

    >>> from ambcontact import presets, simulate
    >>> result = simulate(presets.paper("fig4").with_solver(t_end=0.01))
    >>> result.final_state.size, in_disk_order(result).size
    (18, 10)
    """
    blocks = (result.layout.block(b.name) for b in disk_layout(result.scenario).blocks)
    return np.concatenate([result.final_state[b.start:b.stop] for b in blocks])


def solve_reference(scenario: Scenario, method: str = "DOP853", rtol: float | None = None,
                    t_eval: np.ndarray | None = None, events: bool = True,
                    max_wall_time: float | None = None, frame: str = "fixed"
                    ) -> ReferenceSolution:
    """Integrate ``scenario`` with :func:`scipy.integrate.solve_ivp` on :func:`reference_rhs`.

    The run is split at the breakpoints of the one engine's run (:func:`borrowed_packing`)
    (input steps and ramp ends), each segment a fresh ``solve_ivp`` call
    whose step inputs are decided on its start. With ``events`` the
    penetration is a terminal event, so the solver also stops at every
    contact onset and loss and restarts there instead of stepping across
    the kink of the contact force.

    Parameters
    ----------
    scenario : Scenario
        The run; ``solver.t_end`` is its length.
    method : str
        ``solve_ivp`` method (``"DOP853"``, ``"LSODA"``, ``"Radau"``, ...).
    rtol : float, optional
        Relative tolerance (default ``scenario.solver.rtol``). The absolute
        tolerances are the engine's: ``rtol`` times the natural size of each
        state (:func:`borrowed_packing`).
    t_eval : ndarray, optional
        Increasing output times in ``[0, t_end]``; default every step.
    events : bool
        Stop and restart at contact onset and loss.
    max_wall_time : float, optional
        Give up after this many seconds (``success`` is then False and
        ``message`` says so).
    frame : {"fixed", "rotating"}
        Coordinates ``solve_ivp`` works in (:func:`rotating_frame`); the
        solution is returned in the fixed frame either way.

    Returns
    -------
    ReferenceSolution
    """
    rtol = scenario.solver.rtol if rtol is None else float(rtol)
    if frame not in ("fixed", "rotating"):
        raise ValueError(f"frame must be 'fixed' or 'rotating', not {frame!r}")
    rotating = frame == "rotating"
    speed = scenario.system.rotor.speed if rotating else 0.0
    lay = state_layout(scenario)
    packed = borrowed_packing(scenario.replace(solver=scenario.solver.replace(rtol=rtol)))
    if packed.y0.size != lay.n_states:
        raise RuntimeError(f"state layout: reference has {lay.n_states} states, "
                           f"packing has {packed.y0.size}")
    t_end = scenario.solver.t_end
    edges = [0.0, *(float(b) for b in packed.breakpoints), t_end]
    fixed_pen = reference_penetration(scenario)

    def rotating_pen(t: float, y: np.ndarray) -> float:
        return fixed_pen(t, turned(y, speed * t))

    # the fixed frame calls the plain functions: no rotation by zero on every call
    pen = rotating_pen if rotating else fixed_pen

    t_eval = None if t_eval is None else np.asarray(t_eval, dtype=float)
    deadline = None if max_wall_time is None else time.perf_counter() + max_wall_time
    ts, ys, ev_t, ev_k = [], [], [], []
    nfev = njev = nlu = n_steps = n_calls = 0
    i_eval = 0
    t, y = 0.0, packed.y0.copy()
    in_contact = pen(0.0, y) > 0.0
    success, message = True, "reached the end time"
    start = time.perf_counter()
    for seg in range(len(edges) - 1):
        t_seg_end = edges[seg + 1]
        base_rhs = reference_rhs(scenario, segment_start=edges[seg])
        if rotating:
            base_rhs = rotating_frame(base_rhs, speed)
        fun = base_rhs if deadline is None else _capped(base_rhs, deadline)
        while t < t_seg_end:
            event = None
            if events:
                event = _event(pen, -1.0 if in_contact else 1.0)
            sub_eval, extra = None, False
            if t_eval is not None:
                hi = int(np.searchsorted(t_eval, t_seg_end, side="right"))
                sub_eval = t_eval[i_eval:hi]
                # always ask for the segment end too: the state there starts the next one
                extra = sub_eval.size == 0 or sub_eval[-1] != t_seg_end
                if extra:
                    sub_eval = np.append(sub_eval, t_seg_end)
            try:
                sol = solve_ivp(fun, (t, t_seg_end), y, method=method, rtol=rtol,
                                atol=packed.atol, t_eval=sub_eval,
                                events=event, max_step=packed.max_step)
            except _WallTimeExceeded:
                success = False
                message = (f"stopped: wall-time cap of {max_wall_time} s reached "
                           f"(last restart at t = {t:.6g} s)")
                break
            n_calls += 1
            nfev += sol.nfev
            njev += sol.njev
            nlu += sol.nlu
            if sol.status == -1:
                success, message = False, f"solve_ivp failed after t = {t}: {sol.message}"
                break
            # (solve_ivp returns lists when no t_eval point was reached)
            t_out = np.asarray(sol.t, dtype=float)
            y_out = np.asarray(sol.y, dtype=float).reshape(lay.n_states, -1).T
            if sol.status == 0:
                t, y = t_seg_end, y_out[-1].copy()
                if extra:
                    t_out, y_out = t_out[:-1], y_out[:-1]
            else:
                t = float(sol.t_events[0][0])
                y = np.asarray(sol.y_events[0][0], dtype=float)
                ev_t.append(t)
                ev_k.append(-1 if in_contact else 1)
                in_contact = not in_contact
            if t_eval is None:
                # every accepted step; the first point repeats the previous end
                keep = slice(1, None) if ts else slice(None)
                ts.append(t_out[keep])
                ys.append(y_out[keep])
                n_steps += t_out.size - 1
            else:
                ts.append(t_out)
                ys.append(y_out)
                i_eval += t_out.size
        if not success:
            break
    wall = time.perf_counter() - start
    n = lay.n_states
    t_all = np.concatenate(ts) if ts else np.empty(0)
    y_all = np.concatenate(ys) if ys else np.empty((0, n))
    return ReferenceSolution(
        t=t_all, y=turned(y_all, speed * t_all[:, None]) if rotating else y_all,
        t_final=t, y_final=turned(y, speed * t) if rotating else y, event_times=np.array(ev_t),
        event_kinds=np.array(ev_k),
        nfev=nfev, njev=njev, nlu=nlu, n_steps=n_steps if t_eval is None else -1,
        n_calls=n_calls, wall_time_s=wall, success=success, message=message)

