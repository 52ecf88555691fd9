"""Cross-checks of the compiled engine against the independent reference model.

The engine is the one engine's run of a scenario (``ambcontact.simulate``,
the paper's disk as a machine); the right-hand side checks below are its
compiled evaluation (the one-plane machine's), its states in the disk's
order.

The reference is :mod:`ambcontact.crosscheck.reference`: the equations of
docs/design.md#equations-of-motion written again in plain Python with
complex arithmetic and integrated with :func:`scipy.integrate.solve_ivp`
(DOP853). It shares no force code with :mod:`ambcontact.physics`, so
agreement checks both the kernels and the integrator.

Tolerances are stated in units of ``rtol`` times the natural size of each
state (the engine's ``atol / rtol``: ``c_r`` for positions, ``c_r
max(Omega, wn)`` for velocities, ``c_r / wn`` for PID integrals).
"""

from __future__ import annotations

import math
import zlib

import numpy as np
import pytest

from ambcontact import presets, simulate
from ambcontact.crosscheck.reference import (
    borrowed_packing,
    in_disk_order,
    pid_gains,
    reference_penetration,
    reference_rhs,
    solve_reference,
    state_layout,
)
from ambcontact.engine import integration
from ambcontact.engine.model import (
    Contact,
    LinearAMB,
    NonlinearAMB,
    Rotor,
    Scenario,
    SynchronousAMBForce,
    System,
    TDBWhirl,
)
from ambcontact.engine.state_layout import disk_layout
from ambcontact.machine.disk_scenario import disk_machine
from ambcontact.machine.packing import pack_machine
from ambcontact.physics import layout as ML

RTOL = 1e-9
T_END = 0.03

# Bounds on the engine-vs-reference difference, in units of RTOL x natural size.
# Both integrators keep local errors at RTOL; what they assert is the global
# error after several contact onsets and losses.
# fig1 (linear AMB): measured 0.08 (final state) and 0.8 (trajectory) with the
# engine in the fixed frame, 0.04 and 1.5 in the rotating frame: bound 20.
# fig4 (nonlinear AMB): measured 70 and 121 (fixed), 88 and 110 (rotating). The
# coil currents are clipped at 0 for about a fifth of the run (physics/amb.py
# coil_currents), a kink of the right-hand side that neither integrator
# locates (only contact is an event), so the error no longer scales with the
# tolerance: the engine at 1e-9,
# 1e-10 and 1e-11 all differ from the engine at 1e-12 by 1.5e-9 to 2.6e-9 in
# the final state. Bound 1000.
BOUNDS = {"fig1": 20.0, "fig4": 1000.0}


def _short(case: str) -> Scenario:
    scenario = presets.paper(case)
    return scenario.replace(solver=scenario.solver.replace(t_end=T_END, rtol=RTOL))


@pytest.fixture(scope="module", params=["fig1", "fig4"])
def reference_run(request):
    """A short contact run and its reference solution (fixed frame, the plain equations)."""
    case = request.param
    scenario = _short(case)
    ref = solve_reference(scenario, method="DOP853", rtol=RTOL,
                          t_eval=simulate(scenario).t)
    return case, scenario, ref


@pytest.fixture(scope="module", params=["rotating", "fixed"])
def pair(request, reference_run):
    """The engine's Result (in either integration frame) and the reference of one run.

    The reference always integrates the fixed-frame equations, so the
    rotating-frame engine is checked against a model that makes no change
    of variables.
    """
    case, scenario, ref = reference_run
    result = simulate(scenario.with_solver(frame=request.param))
    return case, scenario, result, ref


def test_runs_cross_several_contacts(pair):
    """Both runs reach t_end, through at least 5 contact episodes (reference: solve_ivp)."""
    _, _, result, ref = pair
    assert result.status.ok and ref.success, ref.message
    assert len(result.episodes) >= 5
    assert ref.t_final == pytest.approx(T_END, abs=0.0)


def test_final_state_agrees(pair):
    """Final rotor/TDB/controller state: engine vs solve_ivp DOP853 on the reference RHS.

    Asserted: ``|y_engine - y_ref| <= BOUNDS[case] x rtol x natural size``
    for every state (see ``BOUNDS`` for the measured values and why fig4's
    bound is larger).
    """
    case, scenario, result, ref = pair
    scale = borrowed_packing(scenario).atol / RTOL
    err = np.abs(in_disk_order(result) - ref.y_final) / scale
    assert np.max(err) <= BOUNDS[case] * RTOL, err / RTOL


def test_trajectory_agrees(pair):
    """Sampled rotor and TDB orbits: engine (dense output) vs solve_ivp DOP853 (dense output).

    Asserted at all 64-per-revolution samples: ``|z_e - z_ref|`` and
    ``|zB_e - zB_ref| <= BOUNDS[case] x rtol x c_r``.
    """
    case, scenario, result, ref = pair
    assert np.array_equal(ref.t, result.t)
    c_r = scenario.system.tdb.clearance
    lay = state_layout(scenario)
    z_ref = ref.y[:, 0] + 1j * ref.y[:, 1]
    zb_ref = ref.y[:, lay.tdb] + 1j * ref.y[:, lay.tdb + 1]
    assert np.max(np.abs(result.rotor_position - z_ref)) <= BOUNDS[case] * RTOL * c_r
    assert np.max(np.abs(result.tdb_position - zb_ref)) <= BOUNDS[case] * RTOL * c_r


def test_contact_times_agree(pair):
    """Contact onset/loss times: Result.episodes vs the terminal events of solve_ivp DOP853.

    Same number and order of onsets and losses. A position error ``e``
    moves a crossing by ``e / |d delta/dt|``, so each time is asserted to
    ``BOUNDS[case] x rtol x c_r / |radial speed at the event| + 1e-12 s``
    (the radial speed taken from the reference state at the event).
    """
    case, scenario, result, ref = pair
    times, kinds = [], []
    for episode in result.episodes:
        times.append(episode.start)
        kinds.append(1)
        if episode.end is not None:
            times.append(episode.end)
            kinds.append(-1)
    assert kinds == ref.event_kinds.tolist()
    c_r = scenario.system.tdb.clearance
    lay = state_layout(scenario)
    # radial speed at each reference event, from a short re-run to the event
    speeds = []
    for t_event in ref.event_times:
        y = solve_reference(scenario.replace(solver=scenario.solver.replace(t_end=t_event)),
                            rtol=RTOL, events=False, t_eval=np.array([t_event])).y_final
        d = complex(y[0] - y[lay.tdb], y[1] - y[lay.tdb + 1])
        dv = complex(y[2] - y[lay.tdb + 2], y[3] - y[lay.tdb + 3])
        speeds.append(abs((d.conjugate() * dv).real / abs(d)))
    bound = BOUNDS[case] * RTOL * c_r / np.array(speeds) + 1e-12
    assert np.all(np.abs(np.array(times) - ref.event_times) <= bound)


def test_rotating_frame_reference_takes_the_engines_steps():
    """solve_ivp DOP853 on the rotating-frame reference (numpy change of variables) vs the engine.

    The same scheme on the same equations in the same coordinates: the step
    counts agree to 10 % (measured 3,156 for solve_ivp, 3,060 for the one
    engine and 3,049 for the disk engine over 0.1 s of Fig 1's kick and rub,
    linear AMB) and the final states to ``BOUNDS`` (fig1).
    """
    scenario = presets.paper("fig1").with_solver(t_end=0.1, rtol=RTOL)
    ref = solve_reference(scenario, rtol=RTOL, frame="rotating")
    result = simulate(scenario)
    assert ref.success and result.stats.steps == pytest.approx(ref.n_steps, rel=0.1)
    err = np.abs(in_disk_order(result) - ref.y_final) / (
        borrowed_packing(scenario).atol / RTOL)
    assert np.max(err) <= BOUNDS["fig1"] * RTOL


# --- the right-hand side itself -------------------------------------------------------

LAWS = {"linear": (1e9, 200.0), "hertz": (5e10, 200.0), "hunt-crossley": (5e10, 0.3)}
AMBS = {
    "linear": LinearAMB(),
    "pid": NonlinearAMB(),
    "pd-filter": NonlinearAMB(integral_pole_ratio=0.0, derivative_filter_time=1e-4),
    "pid-filter": NonlinearAMB(derivative_filter_time=5e-5),
}
# (time, ramp time) pairs: before the ramps, on them, after them; steps (ramp time 0)
# before and after their start. The unbalance steps in at 0.02 s.
TIMES = [(0.01, 0.1), (0.05, 0.1), (0.137, 0.1), (0.31, 0.1), (0.09, 0.0), (0.1, 0.0),
         (0.4, 0.0)]


def _scenario(law: str, amb_name: str, rigid: bool, ramp_time: float) -> Scenario:
    stiffness, damping = LAWS[law]
    system = System(rotor=Rotor(unbalance_phase_deg=37.0, unbalance_on_time=0.02),
                    amb=AMBS[amb_name],
                    contact=Contact(law=law, stiffness=stiffness, damping=damping))
    system = system.replace(tdb=system.tdb.replace(rigid=rigid))
    return Scenario(system=system,
                    amb_force=SynchronousAMBForce(210.0, 150.0, ramp_start=0.1,
                                                  ramp_time=ramp_time),
                    tdb_whirl=TDBWhirl(0.05e-3, -70.0, ramp_start=0.1, ramp_time=ramp_time))


def _random_states(scenario: Scenario, t: float, rng: np.random.Generator, n: int
                   ) -> np.ndarray:
    """States around the contact circle: apart, grazing, deep, near-zero slip, clipped coils."""
    lay = state_layout(scenario)
    tdb = scenario.system.tdb
    c_r, speed = tdb.clearance, scenario.system.rotor.speed
    whirl = scenario.tdb_whirl
    a = whirl.radius_at(t)
    phase = speed * t + math.radians(whirl.phase_deg)
    base = a * np.exp(1j * phase)
    states = np.zeros((n, lay.n_states))
    for j in range(n):
        zb = base + (rng.normal(0, 2e-5) + 1j * rng.normal(0, 2e-5) if lay.tdb >= 0 else 0.0)
        vb = rng.normal(0, 0.3) + 1j * rng.normal(0, 0.3) if lay.tdb >= 0 else 0.0
        kind = j % 5
        delta = [rng.uniform(-1e-4, -1e-7), rng.uniform(0, 1e-8), rng.uniform(1e-7, 5e-6),
                 rng.uniform(1e-7, 5e-6), rng.uniform(-1e-4, 5e-6)][kind]
        n_hat = np.exp(1j * rng.uniform(-np.pi, np.pi))
        z = zb + (c_r + delta) * n_hat
        radial = rng.normal(0, [0.2, 0.2, 1.5, 0.2, 3.0][kind])
        tangential = rng.normal(0, 0.5)
        if kind == 3:  # slip within a few regularisation widths of zero
            tangential = -speed * tdb.rotor_radius + rng.normal(0, 2e-3)
        v_rel = (radial + 1j * tangential) * n_hat
        if lay.tdb < 0:  # rigid: the TDB moves with its base
            dphase = 1j * speed * base
            vb = dphase + (whirl.radius / whirl.ramp_time * np.exp(1j * phase)
                           if whirl.ramp_start < t < whirl.ramp_start + whirl.ramp_time else 0.0)
        v = vb + v_rel
        states[j, :4] = z.real, z.imag, v.real, v.imag
        if lay.tdb >= 0:
            states[j, lay.tdb:lay.tdb + 4] = zb.real, zb.imag, vb.real, vb.imag
        if lay.pid >= 0:
            states[j, lay.pid:lay.pid + 2] = rng.normal(0, 2e-5, 2)
        if lay.filt >= 0:
            tau = scenario.system.amb.derivative_filter_time
            states[j, lay.filt:lay.filt + 2] = (states[j, :2]
                                                - tau * states[j, 2:4] * rng.uniform(0.5, 1.5, 2))
    return states


def _compiled(scenario: Scenario, t: float):
    """The one engine's evaluation of ``scenario`` at ``t`` (the segment starting there), as
    a function of a state in the disk's order: its derivative in that order and its
    penetration."""
    machine, run = disk_machine(scenario)
    packed = pack_machine(machine, run)
    p = packed.p.copy()
    p[ML.P_SEGMENT_START] = t
    model = packed.model(p)
    order = [packed.layout.names.index(name) for name in disk_layout(scenario).names]

    def evaluated(y_disk: np.ndarray) -> tuple[np.ndarray, float]:
        y = np.zeros(packed.layout.size)
        y[order] = y_disk
        dydt, gap = integration.evaluate_fixed(t, y, model, machine.speed, 1)
        return dydt[order], gap[0]
    return evaluated


@pytest.mark.parametrize("rigid", [False, True], ids=["resilient", "rigid"])
@pytest.mark.parametrize("amb_name", list(AMBS))
@pytest.mark.parametrize("law", list(LAWS))
def test_rhs_matches_compiled(law, amb_name, rigid):
    """reference_rhs (plain Python, complex) vs the one engine's compiled evaluation at
    random states.

    Reference: :func:`ambcontact.crosscheck.reference.reference_rhs`, written from
    docs/design.md#equations-of-motion. 40 states per input time, in and out of contact, near zero
    slip, with coils clipped at 0 and at i_max, under a ramped and a stepped
    synchronous AMB force and TDB base whirl. Agreement to rounding:
    ``rtol 1e-11`` and ``atol 1e-11 x`` the largest value of each component.
    """
    rng = np.random.default_rng(zlib.crc32(f"{law}/{amb_name}/{rigid}".encode()))
    in_contact = 0
    for t, ramp_time in TIMES:
        scenario = _scenario(law, amb_name, rigid, ramp_time)
        compiled = _compiled(scenario, t)
        f_ref = reference_rhs(scenario)
        f_pen = reference_penetration(scenario)
        states = _random_states(scenario, t, rng, 40)
        got = np.empty_like(states)
        want = np.empty_like(states)
        pen = np.empty(len(states))
        for j, y in enumerate(states):
            got[j], pen[j] = compiled(y)
            want[j] = f_ref(t, y)
        in_contact += int(np.sum(pen > 0))
        scale = np.max(np.abs(want), axis=0)
        excess = np.abs(got - want) / (1e-11 * (np.abs(want) + scale))
        worst = np.unravel_index(np.argmax(excess), excess.shape)
        assert excess[worst] <= 1.0, (
            f"t = {t}, ramp_time = {ramp_time}, state {worst[0]}, component {worst[1]}: "
            f"compiled {got[worst]!r}, reference {want[worst]!r}")
        np.testing.assert_array_equal(pen > 0, [f_pen(t, y) > 0 for y in states])
    assert 0 < in_contact < len(TIMES) * 40


def test_layout_and_gains_agree_with_packing():
    """The reference's state order and PID calibration vs the one engine's packing and
    NonlinearAMB.gains: every block of the disk's order is one of the machine's, of the same
    kind and states."""
    for amb in AMBS.values():
        for rigid in (False, True):
            scenario = _scenario("linear", "linear", rigid, 0.1)
            scenario = scenario.replace(system=scenario.system.replace(amb=amb))
            machine = pack_machine(*disk_machine(scenario)).layout
            for block in disk_layout(scenario).blocks:
                assert machine.block(block.name).names == block.names
                assert machine.block(block.name).kind == block.kind
            lay = state_layout(scenario)
            assert lay.n_states == disk_layout(scenario).size
        if isinstance(amb, NonlinearAMB):
            np.testing.assert_allclose(pid_gains(amb, 4.25), amb.gains(4.25), rtol=1e-14)


def test_coils_clip_in_random_states():
    """The random states of test_rhs_matches_compiled reach both current limits (reference RHS)."""
    scenario = _scenario("linear", "pid", False, 0.1)
    amb = scenario.system.amb
    kp, ki, kd = pid_gains(amb, scenario.system.rotor.mass)
    y = _random_states(scenario, 0.05, np.random.default_rng(1), 200)
    control = -(kp * y[:, 0] + ki * y[:, 8] + kd * y[:, 2])
    assert np.any(amb.bias_current + control <= 0.0)
    assert np.any(np.abs(control) >= amb.max_current - amb.bias_current)
