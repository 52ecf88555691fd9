"""The compiled integrator: failure statuses, event location, breakpoints, order.

References: the exact solution of a damped oscillator (order of
accuracy); the penetration function itself (events); the same run split
into calls at its breakpoints (breakpoints); the same run in the other
integration frame (docs/design.md#integrator, #rotating-frame).
"""

from __future__ import annotations

import numpy as np
import pytest

from ambcontact import Status, presets, simulate
from ambcontact.engine import analysis, integration
from ambcontact.engine import integrator as I
from ambcontact.machine.disk_scenario import disk_machine
from ambcontact.machine.packing import pack_machine
from ambcontact.physics import layout as ML


def pack(case):
    """The paper's case packed as the one engine runs it: its one-plane machine."""
    return pack_machine(*disk_machine(case))


def test_step_limit_ends_with_status_and_time():
    case = presets.paper("fig4")
    case = case.replace(solver=case.solver.replace(max_steps=500))
    r = simulate(case)
    assert r.status is Status.MAX_STEPS
    assert 0.0 < r.t_final < case.solver.t_end
    assert np.isnan(r.rotor_position[-1])
    assert np.isfinite(r.rotor_position[0])


def test_non_finite_state_ends_with_status():
    packed = pack(presets.paper("fig3"))
    p = packed.p.copy()
    # a poisoned parameter, the unbalance force: every acceleration is NaN
    p[packed.ip[packed.ip[ML.IP_UNB_START] + ML.IU_P] + ML.U_FORCE] = np.nan
    out = integration.integrate(0.0, 0.01, packed.y0, 1e-5, [False], [0.0], packed.model(p),
                                packed.frame, packed.tolerances(1e-8), 1e-3, 10_000,
                                np.array([0.0, 0.005]), packed.breakpoints)
    assert out.status == I.ST_NON_FINITE
    assert out.t == 0.0


def test_status_codes_are_the_integrators():
    """Result.status reads the integrator's own codes: each maps to its own Status."""
    codes = {I.ST_SUCCESS: Status.SUCCESS, I.ST_MAX_STEPS: Status.MAX_STEPS,
             I.ST_STEP_UNDERFLOW: Status.STEP_SIZE_UNDERFLOW,
             I.ST_NON_FINITE: Status.NON_FINITE_STATE, I.ST_INTERRUPTED: Status.INTERRUPTED}
    assert {code: Status.from_code(code) for code in codes} == codes
    assert set(codes.values()) == set(Status)


@pytest.mark.parametrize("scheme", ["DOP853", "DOPRI5"])
def test_contact_events_are_located_on_the_boundary(scheme):
    """At every onset and loss time the penetration is zero to 1e-2 rtol c_r (plus rounding),
    by either scheme: the run's events, and the run integrated again to them."""
    case = presets.paper("fig4").with_solver(t_end=0.05, scheme=scheme)
    packed = pack(case)
    assert packed.scheme == I.SCHEMES[scheme]
    r = simulate(case)
    times = sorted({t for e in r.episodes for t in (e.start, e.end) if t is not None})
    assert len(times) >= 5
    p = packed.p.copy()
    h = integration.initial_step(0.0, packed.y0, packed.model(p), packed.frame[0], 1, 1e-8,
                                 packed.atol, packed.max_step)
    out = integration.integrate(0.0, times[-1], packed.y0, h, [False], [0.0], packed.model(p),
                                packed.frame, packed.tolerances(1e-8), packed.max_step, 10**7,
                                np.array(times), packed.breakpoints)
    y_at = out.y_out
    c_r = case.system.tdb.clearance
    for t, y in zip(times, y_at, strict=True):
        gap = integration.evaluate_fixed(t, y, packed.model(p), packed.frame[0], 1)[1]
        assert abs(gap[0]) < 1e-2 * 1e-8 * c_r + 1e-15


def _call(packed, case, t0, t_end, y0, h, in_contact, peak, t_out, breakpoints):
    return integration.integrate(t0, t_end, y0, h, in_contact, peak,
                                 packed.model(packed.p.copy()), packed.frame,
                                 packed.tolerances(case.solver.rtol), packed.max_step, 10**7,
                                 np.array(t_out), breakpoints)


def test_breakpoints_are_hit_exactly():
    """Fig 5 (AMB force ramped in from 0.1 to 0.2 s), 0 to 0.25 s: in rub at 0.1 s, lost at 0.189 s.

    Reference: the same run split into three calls that end on the
    breakpoints, each handing its state, step proposal and contact state
    to the next (a call always ends exactly on its ``t_end``). The single
    call must step exactly onto 0.1 and 0.2 s and restart there as a new
    call would, so its final state is the split run's bit for bit, and its
    samples at the breakpoints are the calls' end states (asserted to
    1e-15 of each state's natural size; measured bit for bit). Control:
    without the breakpoints the single call steps across them and misses
    both (measured 1.8e-7 of the natural size at 0.2 s).
    """
    case = presets.paper("fig5")
    packed = pack(case)
    assert list(packed.breakpoints) == [0.1, 0.2]
    size = packed.atol / case.solver.rtol  # natural size of each state
    h0 = integration.initial_step(0.0, packed.y0, packed.model(packed.p.copy()), packed.frame[0], 1,
                                  case.solver.rtol, packed.atol, packed.max_step)
    ends = [0.1, 0.2, 0.25]
    single = _call(packed, case, 0.0, 0.25, packed.y0, h0, [False], [0.0], ends,
                   packed.breakpoints)
    calls, y, h, in_contact, peak, t0 = [], packed.y0, h0, [False], [0.0], 0.0
    for t_end in ends:
        seg = _call(packed, case, t0, t_end, y, h, in_contact, peak, [t_end], packed.breakpoints)
        assert seg.status == I.ST_SUCCESS and seg.t == t_end
        calls.append(seg)
        y, h, in_contact, peak, t0 = seg.y, seg.h, seg.in_contact, seg.peak, t_end
    assert single.status == I.ST_SUCCESS and single.ev_time[-1] > 0.1  # the ramp ends the rub
    assert np.array_equal(single.y, calls[-1].y)
    assert single.n_steps == sum(c.n_steps for c in calls)
    for row, seg in zip(single.y_out[:2], calls[:2], strict=True):
        assert np.max(np.abs(row - seg.y) / size) <= 1e-15
    blind = _call(packed, case, 0.0, 0.25, packed.y0, h0, [False], [0.0], ends, np.array([]))
    assert not np.array_equal(blind.y, calls[-1].y)
    assert np.max(np.abs(blind.y_out[1] - calls[1].y) / size) > 1e-12


def test_progress_does_not_change_the_run():
    """A run is the same to the bit with a progress display and without: the compiled loop
    pauses for it every ``PAUSE_STEPS`` steps and goes on from its own state
    (``docs/design.md#integrator``)."""
    case = presets.paper("fig5")
    case = case.replace(solver=case.solver.replace(t_end=0.25))
    fractions = []
    a = simulate(case)
    b = simulate(case, progress=fractions.append)
    assert fractions[-1] == 1.0 and len(fractions) >= 3 and fractions == sorted(fractions)
    assert (a.stats.steps, a.stats.rhs_evaluations) == (b.stats.steps, b.stats.rhs_evaluations)
    assert np.array_equal(a.rotor_position, b.rotor_position)
    assert np.array_equal(a.final_state, b.final_state)
    assert a.episodes == b.episodes


def test_eighth_order_convergence_on_free_decay():
    """The observed order: global error against steps on a contact-free free decay is N^-8.

    Reference: the closed form of the damped oscillator (linear AMB, paper
    Eq. 2, no unbalance, released at rest 0.1 mm off centre, far inside
    the clearance), ``x0 e^{-xi wn t} (cos wd t + xi wn / wd sin wd t)``.
    The error is the largest over the output samples of 0.05 s (five
    periods of the AMB mode, default rotating frame). Five tolerances from
    1e-8 to 1e-12 set the step count N (86 steps at 1e-8, more than the 64
    the maximum step allows, so the error control sets them all); the
    least-squares slope of log(error) against log(N) is DOP853's order, 8
    (measured 7.99 from 86 to 270 steps, errors 1.8e-7 to 1.9e-11 x0),
    asserted within 0.5. The error is also proportional to rtol (slope
    measured 0.99, asserted within 0.1).
    """
    from ambcontact import InitialState, LinearAMB, Rotor, Scenario, Solver, System

    wn, xi, x0 = 638.0, 0.086, 1e-4
    wd = wn * np.sqrt(1 - xi**2)
    rtols = np.array([1e-8, 1e-9, 1e-10, 1e-11, 1e-12])
    steps, errs = [], []
    for rtol in rtols:
        case = Scenario(system=System(rotor=Rotor(unbalance_force=0.0), amb=LinearAMB()),
                        initial=InitialState(rotor_position=(x0, 0.0)),
                        solver=Solver(t_end=0.05, rtol=rtol))
        r = simulate(case)
        assert r.status is Status.SUCCESS and not r.episodes
        t = r.t
        exact = x0 * np.exp(-xi * wn * t) * (np.cos(wd * t) + xi * wn / wd * np.sin(wd * t))
        steps.append(r.stats.steps)
        errs.append(np.max(np.abs(r.rotor_position - exact)))
    assert np.all(np.diff(steps) > 0)
    order = -np.polyfit(np.log(steps), np.log(errs), 1)[0]
    assert 7.5 < order < 8.5
    proportionality = np.polyfit(np.log(rtols), np.log(errs), 1)[0]
    assert 0.9 < proportionality < 1.1
    assert errs[-1] > 1e3 * np.finfo(float).eps * x0  # the fit is not on the rounding floor


# --- the integration frame ----------------------------------------------------------
# Reference: the same run integrated in the other frame (a change of variables
# must not change the answer), and the step counts of the two.


def _fig1(frame: str, **solver):
    return presets.paper("fig1").with_solver(frame=frame, **solver)


def test_rotating_and_fixed_frames_give_the_same_rub():
    """Fig 1 (linear AMB) kick into persistent rub: both frames agree (0.5 s, 10 episodes).

    The settled rub is attracting, so the final rotating-frame position
    agrees far below ``rtol c_r``; the episodes agree in number and, to
    within 1e-6 s, in start time (the bouncing transient is sensitive).
    """
    rot, fix = simulate(_fig1("rotating")), simulate(_fig1("fixed"))
    c_r = rot.scenario.system.tdb.clearance
    assert rot.in_contact_at_end and fix.in_contact_at_end
    assert abs(rot.rotating_position[-1] - fix.rotating_position[-1]) < 1e-9 * c_r
    assert len(rot.episodes) == len(fix.episodes) == 10
    starts = np.array([[a.start, b.start] for a, b in zip(rot.episodes, fix.episodes,
                                                          strict=True)])
    assert np.max(np.abs(starts[:, 0] - starts[:, 1])) < 1e-6
    # sampled forces come from the dense output: a penetration error of rtol c_r
    # is a force error of k_c rtol c_r (4e-3 N here; measured 2e-4 N)
    mean_force = [analysis.mean_contact_force(r) for r in (rot, fix)]
    k_c = rot.scenario.system.contact.stiffness
    assert mean_force[0] == pytest.approx(mean_force[1], abs=k_c * 1e-8 * c_r)


def test_rotating_frame_takes_far_fewer_steps_on_a_settled_rub():
    """The settled rub is constant in the rotating frame: measured 7,599 against 46,640 steps.

    In the fixed frame the step is held near 1.06e-5 s by the TDB's
    contact mode (78,000 rad/s) acting on a solution turning at Omega;
    asserted: at least 4x fewer steps in the rotating frame.
    """
    rot, fix = simulate(_fig1("rotating")), simulate(_fig1("fixed"))
    assert 4 * rot.stats.steps < fix.stats.steps


def test_both_frames_converge_to_one_answer():
    """Tighter tolerances bring the two frames together (rtol 1e-7 to 1e-10, final state)."""
    gaps = []
    for rtol in (1e-7, 1e-10):
        a = simulate(_fig1("rotating", rtol=rtol, t_end=0.05))
        b = simulate(_fig1("fixed", rtol=rtol, t_end=0.05))
        gaps.append(np.max(np.abs(a.rotor_position - b.rotor_position)))
    assert gaps[1] < gaps[0] / 30
    assert gaps[1] < 1e-9 * 0.4e-3


def test_rotating_frame_samples_are_accurate_between_step_ends():
    """Every sample of the rotor and the TDB, 0.1 s of Fig 1: within 20 rtol c_r of a converged run.

    Reference: the fixed frame at rtol 1e-12. Measured 3.5e-8 c_r (3.5
    rtol); the dense output of the long rotating-frame steps gave 1.8e-6.
    """
    for spr in (64, 256):
        run = simulate(_fig1("rotating", t_end=0.1, samples_per_revolution=spr))
        fine = simulate(_fig1("fixed", rtol=1e-12, t_end=0.1, samples_per_revolution=spr))
        err = max(np.max(np.abs(run.rotor_position - fine.rotor_position)),
                  np.max(np.abs(run.tdb_position - fine.tdb_position)))
        assert err < 20 * 1e-8 * 0.4e-3


def test_contact_free_orbit_is_sampled_by_interpolation():
    """Fig 3 (no contact): every step resolves the motion, so no sample costs a step.

    Measured 277 steps and 4,156 evaluations (15 a step: 12 stages and
    the dense output); stepping to each of the 5,000 samples would cost
    about 28,000.
    """
    run = simulate(presets.paper("fig3"))
    assert run.stats.rhs_evaluations < 20 * run.stats.steps


# --- the DOPRI5 scheme --------------------------------------------------------------
# References: the damped oscillator's closed form (order), the penetration function
# (events) and the DOP853 scheme at a tight tolerance (samples, a drop).


def _free_decay(rtol: float, scheme: str, samples_per_revolution: int = 64):
    """A linear-AMB rotor released at rest 0.1 mm off centre for 0.05 s: the run and its
    largest error over the samples against the closed form, over ``x0``."""
    from ambcontact import InitialState, LinearAMB, Rotor, Scenario, Solver, System

    wn, xi, x0 = 638.0, 0.086, 1e-4
    wd = wn * np.sqrt(1 - xi**2)
    case = Scenario(system=System(rotor=Rotor(unbalance_force=0.0), amb=LinearAMB()),
                    initial=InitialState(rotor_position=(x0, 0.0)),
                    solver=Solver(t_end=0.05, rtol=rtol, scheme=scheme,
                                  samples_per_revolution=samples_per_revolution))
    r = simulate(case)
    assert r.status is Status.SUCCESS and not r.episodes
    t = r.t
    exact = x0 * np.exp(-xi * wn * t) * (np.cos(wd * t) + xi * wn / wd * np.sin(wd * t))
    return r, np.max(np.abs(r.rotor_position - exact)) / x0


def test_fifth_order_convergence_on_free_decay():
    """DOPRI5's observed order on the free decay above: global error against steps is N^-5.

    Reference: the damped oscillator's closed form, as for DOP853. Five
    tolerances from 1e-7 to 1e-11 set the steps (the error control sets
    them all: more than the 64 the largest step allows); the least-squares
    slope of log(error) against log(N) is the order, 5 (measured 5.04 from
    235 to 1,474 steps, errors 5.7e-6 to 5.5e-10 x0), asserted within 0.5,
    and the error is proportional to rtol (measured 1.00), asserted within
    0.1.
    """
    rtols = np.array([1e-7, 1e-8, 1e-9, 1e-10, 1e-11])
    steps, errs = [], []
    for rtol in rtols:
        r, err = _free_decay(rtol, "DOPRI5")
        steps.append(r.stats.steps)
        errs.append(err)
    assert np.all(np.diff(steps) > 0) and steps[0] > 64
    order = -np.polyfit(np.log(steps), np.log(errs), 1)[0]
    assert 4.5 < order < 5.5
    proportionality = np.polyfit(np.log(rtols), np.log(errs), 1)[0]
    assert 0.9 < proportionality < 1.1
    assert errs[-1] > 1e3 * np.finfo(float).eps


def test_dopri5_samples_by_its_free_interpolant():
    """DOPRI5's samples come from its 4th-order dense output at no extra evaluation.

    Fig 3 (no contact): 6 evaluations a step attempt (5 stages and the FSAL
    evaluation; measured 6.00) for its 2,038 samples. The free decay above
    at rtol 1e-9 sampled 4,096 times a revolution (32,595 samples, 55 a
    step) costs the evaluations of 16 a revolution (measured 3,541 both)
    and is as accurate against the closed form: 55.25 against 55.23 rtol.
    """
    run = simulate(presets.paper("fig3").with_solver(scheme="DOPRI5"))
    assert run.stats.rhs_evaluations < 6.1 * (run.stats.steps + run.stats.rejected_steps) + 10
    coarse, err_coarse = _free_decay(1e-9, "DOPRI5", samples_per_revolution=16)
    dense, err_dense = _free_decay(1e-9, "DOPRI5", samples_per_revolution=4096)
    assert dense.t.size > 20 * dense.stats.steps
    assert dense.stats.rhs_evaluations == coarse.stats.rhs_evaluations
    assert err_dense < 1.05 * err_coarse


def test_dopri5_and_dop853_agree_on_the_fig4_rub():
    """Fig 4's rub (0.2 s, rotating frame) by either scheme at rtol 1e-9: the same orbit to
    1e-6 c_r at every sample (measured 3.4e-8 c_r), the same contact episodes (10)."""
    case = presets.paper("fig4").with_solver(t_end=0.2, rtol=1e-9)
    a = simulate(case)
    b = simulate(case.with_solver(scheme="DOPRI5"))
    c_r = case.system.tdb.clearance
    assert np.max(np.abs(a.rotor_position - b.rotor_position)) < 1e-6 * c_r
    assert len(a.episodes) == len(b.episodes)


def test_the_peak_search_is_compiled_for_the_types_the_loop_calls_it_with():
    # The stepping loop calls the peak search by address, through a signature written out in
    # integrator.PEAK_SEARCH: an array or tuple of another type there would not match the
    # arrays a run makes. Each argument that comes from Python is checked against them.
    from numba import typeof

    from ambcontact.machine import MachineRun
    from ambcontact.machine.packing import pack_machine

    packed = pack_machine(presets.machine("rigid-body-ball"), MachineRun())
    n, n_c = 6, 2
    loop = integration.loop_at(0.0, np.zeros(n), 1e-3, np.zeros(n_c, dtype=np.bool_),
                               np.zeros(n_c), np.zeros(3), np.zeros(0), 1.0, peak_search=0)
    args = I.PEAK_SEARCH.args
    assert args[2] == typeof(loop.y) and args[4] == typeof(loop.contacts.gap)
    assert args[5] == typeof(loop.work.gap_new) and args[6] == typeof(loop.contacts.in_contact)
    assert args[7] == typeof(loop.contacts.peak) and args[17] == typeof(loop.work.K)
    assert args[13] == typeof(loop.peaks.history) and args[14] == typeof(loop.peaks.scratch)
    assert args[15] == typeof(loop.counters)
    assert args[10] == typeof(packed.model()) and args[11] == typeof(packed.frame)
    assert I.peak_search_address() > 0
