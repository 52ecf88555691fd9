"""Time the paper's Fig 4 case: the engine against CyRK's C++ DOP853 at equal error.

The case is ``presets.paper("fig4")``: the nonlinear 8-pole AMB under PID,
the resilient TDB, linear contact, a 0.3 m/s kick along +x into a
persistent forward rub, 0.5 s. The engine runs it as ``ambcontact.simulate``
does (DOP853, the synchronously rotating frame, contact events located,
64 samples a revolution with their diagnostics, a ``Result``).

CyRK (a benchmark-only baseline, ``pip install ambcontact[bench]``; this
script exits with a message when it is absent) runs its C++ DOP853
(``nbsolve2_ivp``) on a numba ``cfunc`` written here for it: the same
equations (``docs/design.md#equations-of-motion``, read from the
parameter objects as the plain-numpy cross-check does,
:mod:`ambcontact.crosscheck.reference`) in the same rotating frame
(``Y = y e^{-i Omega t}`` for every pair of the state), with the same
``rtol``, the same absolute tolerance of every state
(:func:`ambcontact.crosscheck.reference.borrowed_packing`), the same largest step and the
engine's sample times as ``t_eval``. How it differs from the engine:

- no event location: CyRK's numba path has no events, so contact onset and
  loss (the kink of the penalty force ``k delta`` at ``delta = 0``) are
  stepped across and found by the step control alone, with no grazing
  check; the contact law itself is the engine's (linear penalty, clamped
  at zero, the regularised Coulomb friction);
- it delivers the state at the samples only: no diagnostics (forces,
  currents), no episodes, no ``Result``;
- the RHS handles only what Fig 4 has: nonlinear AMB with an integral
  state and no derivative filter, a resilient TDB, the linear law, the
  unbalance from ``t = 0`` and no inputs (checked; the script stops
  otherwise).

Before timing, the model is checked to be the same: CyRK's samples against
the engine's at the case's rtol, and both against the reference. The
reference is the engine at rtol 1e-12 in the fixed frame (events located),
checked against ``scipy.integrate.solve_ivp`` DOP853 at rtol 1e-12 on the
RHS written here (no events). The error of a run is the larger of the
rotor's and the TDB's position error, over the clearance ``c_r``, at the
sample nearest 0.02 s (in the bouncing transient) and at ``t_end`` (the
settled rub, an attracting state in the rotating frame: that error says
little about the path).

For each rtol, each solver's warm wall time is the best of ``--repeats``
runs in this process, the two alternating. Time at equal error is read off
each solver's log time against log error (interpolated, never
extrapolated) and given as the ratio engine / CyRK at the engine's error
for each of its rtols, at 0.02 s and at the end.

Where the engine's time goes: its counters (steps, rejected steps,
evaluations) against CyRK's (evaluations counted by a second, counting
copy of the cfunc), and the engine's time with fewer samples (dense output
and the diagnostics of each sample) and its integrator's own clock
(``stats.wall_time_s``, which leaves out building the ``Result``).

Run ``python benchmarks/bench_cyrk.py`` (``--quick`` for two rtols and
three repeats). Results go to ``benchmarks/results/bench_cyrk.json``.
"""

from __future__ import annotations

import argparse
import ctypes
import json
import math
import os
import platform
import sys
import time
from pathlib import Path

import numba
import numpy as np
import scipy
from numba import njit
from scipy.integrate import solve_ivp

from ambcontact import presets, simulate
from ambcontact.crosscheck.reference import borrowed_packing, in_disk_order, pid_gains, turned
from ambcontact.engine.model import NonlinearAMB
from ambcontact.engine.state_layout import disk_layout
from ambcontact.machine.disk_scenario import disk_machine
from ambcontact.machine.packing import pack_machine
from ambcontact.physics import layout as ML
from ambcontact.physics.models import evaluation_at
from ambcontact.physics.views import addresses

sys.path.insert(0, str(Path(__file__).parent))
from host import cpu_model

try:
    import CyRK
    from CyRK import nbsolve2_ivp
    from CyRK.nb.numba_solver import c_get_args_ptr, cyjit
except ImportError:  # benchmark-only dependency
    CyRK = None

RESULTS = Path(__file__).resolve().parent / "results" / "bench_cyrk.json"
RTOLS = (1e-6, 1e-7, 1e-8, 1e-9, 1e-10, 1e-11)
T_EARLY = 0.02  # s: the sample nearest this time, in the bouncing transient
REFERENCE_RTOL = 1e-12

# args of the cfunc, by index
(A_OMEGA, A_INV_M, A_FU_X, A_FU_Y, A_KP, A_KI, A_KD, A_I0, A_IMAX, A_KM, A_G0, A_COS_POLE,
 A_MB_INV, A_KB, A_CB, A_CR, A_SURFACE, A_KC, A_CC, A_MU, A_EPS2, A_COUNT, N_ARGS) = range(23)


def case_args(case) -> np.ndarray:
    """The cfunc's parameters from ``case``'s parameter objects (Fig 4's structure only)."""
    sysm = case.system
    rotor, amb, tdb, contact = sysm.rotor, sysm.amb, sysm.tdb, sysm.contact
    unsupported = []
    if not isinstance(amb, NonlinearAMB) or amb.integral_pole_ratio <= 0.0:
        unsupported.append("an AMB other than the nonlinear one with an integral state")
    elif amb.derivative_filter_time > 0.0:
        unsupported.append("a derivative filter")
    if tdb.rigid:
        unsupported.append("a rigid TDB")
    if contact.law != "linear":
        unsupported.append(f"the {contact.law} contact law")
    if rotor.unbalance_on_time > 0.0:
        unsupported.append("an unbalance switched on later")
    if case.amb_force.amplitude != 0.0 or case.tdb_whirl.radius != 0.0:
        unsupported.append("control inputs")
    if unsupported:
        raise SystemExit("bench_cyrk: the CyRK right-hand side is Fig 4's; this case has "
                         + ", ".join(unsupported))
    kp, ki, kd = pid_gains(amb, rotor.mass)
    a = np.zeros(N_ARGS)
    phase = math.radians(rotor.unbalance_phase_deg)
    a[A_OMEGA] = rotor.speed
    a[A_INV_M] = 1.0 / rotor.mass
    a[A_FU_X] = rotor.unbalance_force * math.cos(phase)
    a[A_FU_Y] = rotor.unbalance_force * math.sin(phase)
    a[A_KP], a[A_KI], a[A_KD] = kp, ki, kd
    a[A_I0], a[A_IMAX], a[A_KM] = amb.bias_current, amb.max_current, amb.magnet_constant
    a[A_G0] = amb.nominal_gap
    a[A_COS_POLE] = math.cos(math.radians(amb.pole_angle_deg))
    a[A_MB_INV], a[A_KB], a[A_CB] = 1.0 / tdb.mass, tdb.mount_stiffness, tdb.mount_damping
    a[A_CR], a[A_SURFACE] = tdb.clearance, rotor.speed * tdb.rotor_radius
    a[A_KC], a[A_CC] = contact.stiffness, contact.damping
    a[A_MU], a[A_EPS2] = contact.friction_coefficient, contact.slip_regularisation**2
    return a


@njit(inline="always", error_model="numpy")
def _magnets(s, integral, rate, a):
    """Net pull of the two magnets of one axis (N)."""
    ic = -(a[A_KP] * s + a[A_KI] * integral + a[A_KD] * rate)
    i0, imax = a[A_I0], a[A_IMAX]
    ip = min(max(i0 + ic, 0.0), imax)
    im = min(max(i0 - ic, 0.0), imax)
    gp = a[A_G0] - s * a[A_COS_POLE]
    gm = a[A_G0] + s * a[A_COS_POLE]
    return a[A_KM] * (ip * ip / (gp * gp) - im * im / (gm * gm))


@njit(inline="always", error_model="numpy")
def rotating_rhs(dy, t, y, a):
    """Fig 4's ``dY/dt`` in the rotating frame; ``y`` and ``dy`` index 0-9 as the engine's.

    State (rotating frame, every pair ``Y = y e^{-i Omega t}``): rotor
    ``x, y, vx, vy``; TDB ring ``xB, yB, vxB, vyB``; PID integrals.
    """
    w = a[A_OMEGA]
    c = math.cos(w * t)
    s = math.sin(w * t)
    # to the fixed frame: y = Y e^{i Omega t}
    x = c * y[0] - s * y[1]
    yy = s * y[0] + c * y[1]
    vx = c * y[2] - s * y[3]
    vy = s * y[2] + c * y[3]
    xb = c * y[4] - s * y[5]
    yb = s * y[4] + c * y[5]
    vxb = c * y[6] - s * y[7]
    vyb = s * y[6] + c * y[7]
    ix = c * y[8] - s * y[9]
    iy = s * y[8] + c * y[9]
    # AMB
    fx = _magnets(x, ix, vx, a)
    fy = _magnets(yy, iy, vy, a)
    # contact (penalty, clamped; no event location)
    dx = x - xb
    dyy = yy - yb
    r = math.sqrt(dx * dx + dyy * dyy)
    cfx = 0.0
    cfy = 0.0
    if r > a[A_CR]:
        nx = dx / r
        ny = dyy / r
        vrx = vx - vxb
        vry = vy - vyb
        fn = a[A_KC] * (r - a[A_CR]) + a[A_CC] * (vrx * nx + vry * ny)
        if fn > 0.0:
            slip = a[A_SURFACE] + vry * nx - vrx * ny
            ft = -a[A_MU] * fn * slip / math.sqrt(slip * slip + a[A_EPS2])
            cfx = -fn * nx - ft * ny
            cfy = -fn * ny + ft * nx
    # unbalance, synchronous
    ux = a[A_FU_X] * c - a[A_FU_Y] * s
    uy = a[A_FU_X] * s + a[A_FU_Y] * c
    inv_m = a[A_INV_M]
    ax = (fx + cfx + ux) * inv_m
    ay = (fy + cfy + uy) * inv_m
    kb, cb, inv_mb = a[A_KB], a[A_CB], a[A_MB_INV]
    axb = (-kb * xb - cb * vxb - cfx) * inv_mb
    ayb = (-kb * yb - cb * vyb - cfy) * inv_mb
    # back to the rotating frame: dY = e^{-i Omega t} f - i Omega Y
    dy[0] = c * vx + s * vy + w * y[1]
    dy[1] = c * vy - s * vx - w * y[0]
    dy[2] = c * ax + s * ay + w * y[3]
    dy[3] = c * ay - s * ax - w * y[2]
    dy[4] = c * vxb + s * vyb + w * y[5]
    dy[5] = c * vyb - s * vxb - w * y[4]
    dy[6] = c * axb + s * ayb + w * y[7]
    dy[7] = c * ayb - s * axb - w * y[6]
    dy[8] = c * x + s * yy + w * y[9]
    dy[9] = c * yy - s * x - w * y[8]


def _cfuncs():
    """The cfunc CyRK calls, and a copy that counts its calls in ``args[A_COUNT]``."""

    def diffeq(dy, t, y, a):
        rotating_rhs(dy, t, y, a)

    def counting(dy, t, y, a):
        a[A_COUNT] += 1.0
        rotating_rhs(dy, t, y, a)

    return cyjit(diffeq).address, cyjit(counting).address


@njit(error_model="numpy")
def rhs_array(t, y, a):
    """The same RHS on arrays, for ``solve_ivp``."""
    dy = np.empty(10)
    rotating_rhs(dy, t, y, a)
    return dy


def run_cyrk(address, case, rtol, t_eval, args):
    """One CyRK run; returns (fixed-frame states at ``t_eval``, accepted steps, args after)."""
    packed = borrowed_packing(case.with_solver(rtol=rtol))
    sol = nbsolve2_ivp(address, (0.0, case.solver.t_end), packed.y0.copy(), method="DOP853",
                       t_eval=t_eval, rtol=rtol, atols=packed.atol, args=args,
                       max_step=packed.max_step, expected_size=t_eval.size)
    try:
        if not sol.success:
            raise RuntimeError(f"CyRK failed at rtol {rtol:g}: {sol.message}")
        y = np.array(sol.y).T  # (samples, states), rotating frame
        steps = int(sol.steps_taken)
        used = np.ctypeslib.as_array(
            ctypes.cast(c_get_args_ptr(sol._ptr), ctypes.POINTER(ctypes.c_double)),
            shape=(N_ARGS,)).copy()
    finally:
        sol.free()
    return turned(y, case.system.rotor.speed * t_eval[:, None]), steps, used


def _positions(y):
    """Rotor and TDB positions (complex) of fixed-frame states ``y`` (rows)."""
    y = np.atleast_2d(y)
    return np.stack([y[:, 0] + 1j * y[:, 1], y[:, 4] + 1j * y[:, 5]], axis=1)


def _error(pos, pos_ref, c_r):
    return float(np.max(np.abs(pos - pos_ref)) / c_r)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rtol", type=float, nargs="+", default=None,
                        help="rtols of both solvers (default " + " ".join(map(str, RTOLS))
                             + "; 1e-7 1e-8 with --quick)")
    parser.add_argument("--repeats", type=int, default=None,
                        help="timed runs of each solver at each rtol, the best kept "
                             "(default 9, 3 with --quick)")
    parser.add_argument("--quick", action="store_true", help="two rtols, three repeats")
    parser.add_argument("--output", type=Path, default=RESULTS, help="results file")
    args = parser.parse_args(argv)
    if CyRK is None:
        print("bench_cyrk: CyRK is not installed (a benchmark-only dependency: "
              "pip install 'ambcontact[bench]' or pip install CyRK); skipped")
        return 0
    rtols = args.rtol or ((1e-7, 1e-8) if args.quick else RTOLS)
    repeats = args.repeats or (3 if args.quick else 9)
    command = " ".join(["python", "benchmarks/bench_cyrk.py", *(argv if argv is not None
                                                                else sys.argv[1:])])

    case = presets.paper("fig4")
    t_end = case.solver.t_end
    c_r = case.system.tdb.clearance
    a = case_args(case)
    print(f"CyRK {CyRK.__version__}; case: paper fig4 (nonlinear AMB, 0.3 m/s kick), "
          f"t_end {t_end} s, rtols {' '.join(f'{r:g}' for r in rtols)}, best of {repeats}")

    # the engine's samples, and the reference on them
    print("reference: engine at rtol 1e-12, fixed frame ...", flush=True)
    ref = simulate(case.with_solver(rtol=REFERENCE_RTOL, frame="fixed"))
    t_s = np.asarray(ref.t, dtype=float)
    i_early = int(np.argmin(np.abs(t_s - T_EARLY)))
    t_eval = np.append(t_s, t_end) if t_s[-1] < t_end else t_s.copy()
    ref_early = np.array([ref.rotor_position[i_early], ref.tdb_position[i_early]])
    ref_end = _positions(in_disk_order(ref))[0]
    ref_all = np.stack([ref.rotor_position, ref.tdb_position], axis=1)

    def errors(pos_samples, pos_end):
        return dict(error_early=_error(pos_samples[i_early], ref_early, c_r),
                    error_end=_error(pos_end, ref_end, c_r),
                    error_max_samples=_error(pos_samples, ref_all, c_r))

    def engine_errors(res):
        pos = np.stack([res.rotor_position, res.tdb_position], axis=1)
        return errors(pos, _positions(in_disk_order(res))[0])

    def cyrk_errors(y):
        pos = _positions(y)
        return errors(pos[:t_s.size], pos[-1])

    # the reference checked: solve_ivp DOP853 at 1e-12 on the RHS written here
    print("check: solve_ivp DOP853 at rtol 1e-12 on the CyRK right-hand side ...", flush=True)
    packed = borrowed_packing(case.with_solver(rtol=REFERENCE_RTOL))
    rhs_array(0.0, packed.y0, a)  # compile
    start = time.perf_counter()
    sol = solve_ivp(lambda t, y: rhs_array(t, y, a), (0.0, t_end), packed.y0, method="DOP853",
                    rtol=REFERENCE_RTOL, atol=packed.atol, max_step=packed.max_step,
                    t_eval=t_eval)
    scipy_s = time.perf_counter() - start
    y_scipy = turned(sol.y.T, case.system.rotor.speed * t_eval[:, None])
    check_scipy = dict(method="solve_ivp DOP853, rtol 1e-12, the CyRK RHS (no events)",
                       nfev=int(sol.nfev), wall_s=scipy_s, **cyrk_errors(y_scipy))
    check_engine = dict(method="engine rtol 1e-12, rotating frame",
                        **engine_errors(simulate(case.with_solver(rtol=REFERENCE_RTOL))))
    for chk in (check_scipy, check_engine):
        print(f"  {chk['method']} against the reference: at {t_s[i_early]:.4f} s "
              f"{chk['error_early']:.2e} c_r, at the end {chk['error_end']:.2e} c_r, "
              f"largest over the samples {chk['error_max_samples']:.2e} c_r")

    address, counting = _cfuncs()

    # the same model: CyRK against the engine at the case's rtol
    res = simulate(case)
    y_c, _, _ = run_cyrk(address, case, case.solver.rtol, t_eval, a)
    pos_c = _positions(y_c)
    pos_e = np.stack([res.rotor_position, res.tdb_position], axis=1)
    same = dict(rtol=case.solver.rtol,
                max_over_samples=_error(pos_c[:t_s.size], pos_e, c_r),
                at_early=_error(pos_c[i_early], pos_e[i_early], c_r),
                at_end=_error(pos_c[-1], _positions(in_disk_order(res))[0], c_r))
    print(f"same model: CyRK against the engine at rtol {case.solver.rtol:g}: largest over "
          f"the samples {same['max_over_samples']:.2e} c_r, at {t_s[i_early]:.4f} s "
          f"{same['at_early']:.2e}, at the end {same['at_end']:.2e}")

    rows = []
    for rtol in rtols:
        c = case.with_solver(rtol=rtol)
        res = simulate(c)  # warm-up (compiles nothing new) and the counters
        y_c, steps_c, used = run_cyrk(counting, c, rtol, t_eval, a.copy())
        nfev_c = int(used[A_COUNT])
        run_cyrk(address, c, rtol, t_eval, a)
        walls_e, cores_e, walls_c = [], [], []
        for _ in range(repeats):
            t0 = time.perf_counter()
            r = simulate(c)
            walls_e.append(time.perf_counter() - t0)
            cores_e.append(r.stats.wall_time_s)
            t0 = time.perf_counter()
            run_cyrk(address, c, rtol, t_eval, a)
            walls_c.append(time.perf_counter() - t0)
        st = res.stats
        engine = dict(wall_s=min(walls_e), integrator_only_s=min(cores_e), steps=st.steps,
                      rejected=st.rejected_steps, nfev=st.rhs_evaluations, events=st.events,
                      evaluations_per_step_attempt=st.rhs_evaluations
                      / (st.steps + st.rejected_steps),
                      **engine_errors(res))
        cyrk = dict(wall_s=min(walls_c), steps=steps_c, nfev=nfev_c,
                    evaluations_per_accepted_step=nfev_c / steps_c, **cyrk_errors(y_c))
        rows.append(dict(rtol=rtol, engine=engine, cyrk=cyrk,
                         time_ratio_engine_over_cyrk=engine["wall_s"] / cyrk["wall_s"]))
        print(f"rtol {rtol:g}: engine {engine['wall_s'] * 1e3:.1f} ms (integrator "
              f"{engine['integrator_only_s'] * 1e3:.1f} ms), {st.steps} steps + {st.rejected_steps}"
              f" rejected, {st.rhs_evaluations} evaluations, error {engine['error_early']:.2e} / "
              f"{engine['error_end']:.2e} c_r; CyRK {cyrk['wall_s'] * 1e3:.1f} ms, {steps_c} "
              f"steps, {nfev_c} evaluations, error {cyrk['error_early']:.2e} / "
              f"{cyrk['error_end']:.2e} c_r", flush=True)

    equal = {where: _equal_error(rows, where) for where in ("error_early", "error_end")}
    for where, found in equal.items():
        for side, runs in found.items():
            for e in runs:
                ratio = "outside the other's range" if e["ratio"] is None else f"{e['ratio']:.2f}"
                print(f"equal {where}, {side}: rtol {e['rtol']:g} ({e['error']:.2e} c_r): "
                      f"engine / CyRK {ratio}")

    breakdown = dict(samples=_breakdown(case, repeats, address, a),
                     per_evaluation=per_evaluation(case, in_disk_order(res)))
    pe = breakdown["per_evaluation"]
    print(f"one evaluation: engine model {pe['engine_model_ns']:.0f} ns, CyRK RHS "
          f"{pe['cyrk_rhs_ns']:.0f} ns")

    out = dict(
        case="paper fig4 (nonlinear AMB, 0.3 m/s kick into persistent rub)", t_end=t_end,
        command=command, cyrk_version=CyRK.__version__, repeats=repeats,
        timing="best of repeats, warm, the engine and CyRK alternating in one process; "
               "engine: ambcontact.simulate (samples, diagnostics, Result); CyRK: nbsolve2_ivp "
               "with t_eval the engine's samples and t_end, the states copied out",
        differences="CyRK: no event location (contact onset and loss found by step control), "
                    "no grazing check, no diagnostics or Result; same equations, frame, rtol, "
                    "atol vector and largest step",
        sample_early_s=float(t_s[i_early]),
        accuracy_measure="largest of the rotor's and the TDB's position error / c_r, at the "
                         "sample nearest 0.02 s and at t_end",
        reference=dict(method="engine rtol 1e-12, fixed frame", checks=[check_scipy,
                                                                        check_engine]),
        same_model=same, rows=rows, equal_error=equal, breakdown=breakdown,
        machine=dict(cpu=cpu_model(), platform=platform.platform(), cpus=os.cpu_count(),
                     python=sys.version.split()[0], numpy=np.__version__,
                     scipy=scipy.__version__, numba=numba.__version__,
                     cyrk=CyRK.__version__),
        date=time.strftime("%Y-%m-%dT%H:%M:%S%z"),
    )
    args.output.parent.mkdir(parents=True, exist_ok=True)
    args.output.write_text(json.dumps(out, indent=2) + "\n")
    print(f"written {args.output}")
    return 0


def _curve(rows, who, where):
    """``who``'s (log error, log time) points, sorted by error."""
    pts = sorted((math.log(r[who][where]), math.log(r[who]["wall_s"])) for r in rows
                 if r[who][where] > 0)
    return np.array([q[0] for q in pts]), np.array([q[1] for q in pts])


def _time_at(curve, error):
    """Time interpolated at ``error`` on ``curve`` (log-log), None outside its range."""
    xs, ys = curve
    if error <= 0 or xs.size < 2 or not xs[0] <= math.log(error) <= xs[-1]:
        return None
    return float(math.exp(np.interp(math.log(error), xs, ys)))


def _equal_error(rows, where):
    """engine / CyRK time at equal error ``where``, both ways.

    ``at_engine_errors``: at each engine run's error, CyRK's time read off its
    curve; ``at_cyrk_errors``: at each CyRK run's error, the engine's. Read
    off piecewise-linear log time against log error, sorted by error (an
    error that does not fall with rtol makes the curve so ordered, not
    monotone in rtol); never extrapolated.
    """
    curves = {who: _curve(rows, who, where) for who in ("engine", "cyrk")}
    out = dict(at_engine_errors=[], at_cyrk_errors=[])
    for r in rows:
        e = r["engine"][where]
        other = _time_at(curves["cyrk"], e)
        out["at_engine_errors"].append(dict(
            rtol=r["rtol"], error=e, engine_s=r["engine"]["wall_s"], cyrk_s=other,
            ratio=None if other is None else r["engine"]["wall_s"] / other))
        e = r["cyrk"][where]
        other = _time_at(curves["engine"], e)
        out["at_cyrk_errors"].append(dict(
            rtol=r["rtol"], error=e, cyrk_s=r["cyrk"]["wall_s"], engine_s=other,
            ratio=None if other is None else other / r["cyrk"]["wall_s"]))
    return out


def _breakdown(case, repeats, address, args):
    """The engine at the case's rtol with fewer samples, and its integrator's own clock.

    The sample rates alternate within each round (the host's speed drifts);
    CyRK beside them with ``t_eval`` the full grid and only ``(T_EARLY,
    t_end)``, so that its own cost of the samples is measured the same way.
    """
    rates = (64, 16, 4)  # 4 is the least the solver takes
    cases = {n: case.with_solver(samples_per_revolution=n) for n in rates}
    grids = {"samples": None, "two points": np.array([T_EARLY, case.solver.t_end])}
    walls = {n: [] for n in rates}
    cores = {n: [] for n in rates}
    cyrk = {k: [] for k in grids}
    last = {}
    for n, c in cases.items():
        last[n] = simulate(c)
    grids["samples"] = np.append(last[64].t, case.solver.t_end)
    for g in grids.values():
        run_cyrk(address, case, case.solver.rtol, g, args)
    for _ in range(repeats):
        for n, c in cases.items():
            t0 = time.perf_counter()
            r = simulate(c)
            walls[n].append(time.perf_counter() - t0)
            cores[n].append(r.stats.wall_time_s)
        for k, g in grids.items():
            t0 = time.perf_counter()
            run_cyrk(address, case, case.solver.rtol, g, args)
            cyrk[k].append(time.perf_counter() - t0)
    out = dict(engine=[], cyrk=[])
    for n in rates:
        st = last[n].stats
        out["engine"].append(dict(samples_per_revolution=n, samples=int(last[n].t.size),
                                  wall_s=min(walls[n]), integrator_only_s=min(cores[n]),
                                  steps=st.steps, rejected=st.rejected_steps,
                                  nfev=st.rhs_evaluations, events=st.events))
        print(f"engine, {n} samples a revolution ({last[n].t.size}): {min(walls[n]) * 1e3:.1f} "
              f"ms (integrator {min(cores[n]) * 1e3:.1f} ms), {st.steps} steps + "
              f"{st.rejected_steps} rejected, {st.rhs_evaluations} evaluations", flush=True)
    for k, g in grids.items():
        out["cyrk"].append(dict(t_eval=k, points=int(g.size), wall_s=min(cyrk[k])))
        print(f"CyRK, t_eval {k} ({g.size}): {min(cyrk[k]) * 1e3:.1f} ms", flush=True)
    return out


@njit(error_model="numpy")
def _rhs_call(dy, t, y, a):
    rotating_rhs(dy, t, y, a)


@njit(error_model="numpy")
def _loop_cyrk_rhs(n, y, a):
    """``n`` evaluations of the CyRK RHS (a plain call, not inlined) at ``y``."""
    dy = np.empty(10)
    acc = 0.0
    for k in range(n):
        _rhs_call(dy, 1e-6 * k, y, a)
        acc += dy[3]
    return acc


@njit(error_model="numpy")
def _loop_engine_model(n, address, y, p, ip, matrices, scratch):
    """``n`` evaluations of the engine's model through its address (fixed frame, no turn)."""
    evaluate = evaluation_at(address)
    dy = np.empty(y.size)
    gap = np.zeros(2)
    acc = 0.0
    w = p[ML.P_SPEED]
    for k in range(n):
        t = 1e-6 * k
        evaluate(t, math.cos(w * t), math.sin(w * t),
                 addresses(y, p, ip, matrices, scratch, dy, gap))
        acc += dy[3]
    return acc


def per_evaluation(case, y_fixed, n=2_000_000, repeats=5):
    """ns per evaluation: the engine's model by address against the CyRK RHS, one state."""
    packed = pack_machine(*disk_machine(case))
    m = packed.model()
    names = packed.layout.names
    y_disk, y_fixed = y_fixed, np.zeros(packed.layout.size)   # the engine's own order
    y_fixed[[names.index(name) for name in disk_layout(case).names]] = y_disk
    a = case_args(case)
    y_rot = y_disk.copy()  # at t = 0 the frames agree; the loops move t, the cost does not
    _loop_cyrk_rhs(10, y_rot, a)
    _loop_engine_model(10, m.evaluation, y_fixed, m.p, m.ip, m.matrices, m.scratch)
    best_e = best_c = math.inf
    for _ in range(repeats):
        t0 = time.perf_counter()
        _loop_engine_model(n, m.evaluation, y_fixed, m.p, m.ip, m.matrices, m.scratch)
        best_e = min(best_e, time.perf_counter() - t0)
        t0 = time.perf_counter()
        _loop_cyrk_rhs(n, y_rot, a)
        best_c = min(best_c, time.perf_counter() - t0)
    return dict(state="the engine's final state (in the settled rub)", calls=n,
                engine_model_ns=best_e / n * 1e9, cyrk_rhs_ns=best_c / n * 1e9,
                note="engine: the model alone (its evaluation by address, with cos and sin "
                     "of each t, no frame turn: the integrator turns outside it); CyRK: the "
                     "cfunc's body with its two turns, called as a plain function")


if __name__ == "__main__":
    sys.exit(main())
