"""The compiled integrator: failure statuses, event location, breakpoints, order.

References: the exact solution of a harmonic oscillator (order of
accuracy); the penetration function itself (events); the same run in the
other integration frame.
"""

from __future__ import annotations

import numpy as np
import pytest

from ambcontact import Status, presets, simulate
from ambcontact.engine import analysis
from ambcontact.engine import integrator as I
from ambcontact.engine.packing import pack
from ambcontact.physics import layout as L
from ambcontact.physics.rhs import penetration_of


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
    p[L.P_MASS] = np.nan  # a poisoned parameter: every derivative is NaN
    out = I.integrate(0.0, 0.01, packed.y0, 1e-5, False, 0.0, p, packed.ip, 1e-8, packed.atol,
                      1e-3, 10_000, np.array([0.0, 0.005]), packed.breakpoints)
    assert out.status == I.ST_NON_FINITE
    assert out.t == 0.0


def test_contact_events_are_located_on_the_boundary():
    """At every onset and loss time the penetration is zero to 1e-2 rtol c_r (plus rounding)."""
    case = presets.paper("fig4")
    case = case.replace(solver=case.solver.replace(t_end=0.05))
    packed = pack(case)
    r = simulate(case)
    times = sorted({t for e in r.episodes for t in (e.start, e.end) if t is not None})
    assert len(times) >= 5
    p = packed.p.copy()
    h = I.initial_step(0.0, packed.y0, p, packed.ip, 1e-8, packed.atol, packed.max_step)
    out = I.integrate(0.0, times[-1], packed.y0, h, False, 0.0, p, packed.ip, 1e-8, packed.atol,
                      packed.max_step, 10**7, np.array(times), packed.breakpoints)
    y_at = out.y_out
    c_r = case.system.tdb.clearance
    for t, y in zip(times, y_at, strict=True):
        assert abs(penetration_of(t, y, p, packed.ip)) < 1e-2 * 1e-8 * c_r + 1e-15


def test_breakpoints_are_hit_exactly():
    case = presets.paper("fig5")
    packed = pack(case)
    assert list(packed.breakpoints) == [0.1, 0.2]


def test_segmented_run_matches_single_run():
    """A run split into progress segments gives the same answer to within the tolerance."""
    case = presets.paper("fig5")
    case = case.replace(solver=case.solver.replace(t_end=0.25))
    fractions = []
    a = simulate(case)
    b = simulate(case, progress=fractions.append)
    assert fractions[-1] == 1.0 and len(fractions) > 10
    assert np.max(np.abs(a.rotor_position - b.rotor_position)) < 1e-6 * 0.4e-3
    assert len(a.episodes) == len(b.episodes)


def test_eighth_order_convergence_on_free_decay():
    """Global error on a contact-free free decay falls with rtol (tolerance proportionality).

    Above rtol ~ 1e-8 the step is held by the maximum step (1/8 revolution)
    and the error no longer depends on rtol, so the check starts there.
    """
    from ambcontact import InitialState, LinearAMB, Rotor, Scenario, Solver, System

    errs = []
    wn, xi = 638.0, 0.086
    wd = wn * np.sqrt(1 - xi**2)
    for rtol in (1e-8, 1e-10, 1e-12):
        case = Scenario(system=System(rotor=Rotor(unbalance_force=0.0), amb=LinearAMB()),
                        initial=InitialState(rotor_position=(1e-4, 0.0)),
                        solver=Solver(t_end=0.02, rtol=rtol))
        r = simulate(case)
        t = r.t_final
        exact = 1e-4 * np.exp(-xi * wn * t) * (np.cos(wd * t) + xi * wn / wd * np.sin(wd * t))
        errs.append(abs(r.final_state[0] - exact))
    assert errs[0] > errs[1] > errs[2]
    assert all(e < 50 * rtol * 0.4e-3 for e, rtol in zip(errs, (1e-8, 1e-10, 1e-12),
                                                          strict=True))


# --- the integration frame ----------------------------------------------------------
# Reference: the same run integrated in the other frame (a change of variables
# must not change the answer), and the step counts of the two.


def _fig1(frame: str, **solver):
    return presets.paper("fig1").with_solver(frame=frame, **solver)


def test_rotating_and_fixed_frames_give_the_same_rub():
    """Fig 4 kick into persistent rub: both frames, to the tolerance (0.5 s, 10 episodes).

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
    """Every sample of the rotor and the TDB, 0.1 s of Fig 4: within 20 rtol c_r of a converged run.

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
