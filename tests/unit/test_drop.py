"""A rotor drop: AMB failure, gravity and a free spin (docs/design.md#rotor-drop).

References: the plain-numpy right-hand side of crosscheck/machine_reference.py
(written from the stations, sharing only the state layout); conservation of
energy with the friction heat as a state; the held-speed engine for a free
spin that no torque acts on. The closed forms are in
tests/validation/literature/test_drop_closed_forms.py.
"""

from __future__ import annotations

import numpy as np
import pytest

from ambcontact import presets
from ambcontact.crosscheck.machine_reference import reference_machine_rhs
from ambcontact.engine import integration
from ambcontact.engine.model import Solver
from ambcontact.errors import ParameterError
from ambcontact.files.machine_file import machine_to_toml, run_from_toml
from ambcontact.machine import (
    AMBFailure,
    Gravity,
    MachineRun,
    Shock,
    Spin,
    simulate_machine,
)
from ambcontact.machine.packing import gravity_force, pack_machine
from ambcontact.machine.run import MachineInitial, StationForce
from ambcontact.physics import layout as ML

G = (0.0, -9.81)


def _rigid_rings(machine, **tdb):
    return machine.replace(tdbs=tuple(t.replace(ring_mass=0.0, **tdb) for t in machine.tdbs))


@pytest.mark.parametrize("in_contact", [False, True])
@pytest.mark.parametrize("decay, mode", [(0.0, "power"), (0.004, "power"),
                                         (0.0, "controller"), (0.0, "sensor"),
                                         (0.0, "controller-frozen"), (0.0, "sensor-stuck")])
def test_the_drop_right_hand_side_matches_the_numpy_reference(in_contact, decay, mode):
    machine = presets.machine("rigid-body")
    machine = machine.replace(ambs=(machine.ambs[0].replace(model="nonlinear"),
                                    machine.ambs[1]))
    run = MachineRun(failure=AMBFailure(stations="nde:y", time=0.01, decay_time=decay,
                                        mode=mode),
                     gravity=Gravity(acceleration=(1.0, -9.81)),
                     shock=Shock(peak_acceleration=(30.0, -50.0), start=0.005, duration=0.02),
                     spin=Spin(free=True, drive_torque=0.3, drag=1e-3),
                     amb_force=StationForce(station="de", amplitude=30.0, ramp_start=0.0,
                                            ramp_time=0.0))
    packed = pack_machine(machine, run)
    held = np.array([3e-2, -0.4]) if mode == "controller-frozen" else np.array([4e-5, -7e-5])
    po = int(packed.ip[packed.ip[ML.IP_AMB_START] + ML.IA_P])       # the nde AMB's record
    packed.p[po + ML.A_HELD_X:po + ML.A_HELD_Y + 1] = held          # what t_f would leave
    ref = reference_machine_rhs(machine, run, held={"nde": held})
    rng = np.random.default_rng(5)
    scale = packed.atol / run.solver.rtol
    k = packed.layout.offset("spin")
    for _ in range(20):
        y = rng.normal(size=scale.size) * scale * 0.1
        y[k], y[k + 1] = rng.uniform(0, 50), rng.uniform(200, 1200)
        if in_contact:
            y[0], y[2:4] = 0.4e-3, 0.0
        t = rng.uniform(0.0, 0.03)
        p = packed.p.copy()
        p[ML.P_SEGMENT_START] = t          # the failure acts from the segment at t_f on
        dydt, gap = integration.evaluate_fixed(t, y, packed.model(p), machine.speed,
                                               packed.n_contacts)
        expected = ref(t, y)
        assert (gap[:2] > 0).all() == in_contact
        np.testing.assert_allclose(dydt, expected, rtol=1e-10,
                                   atol=1e-12 * np.abs(expected).max())


def _energy(machine, result, tdbs):
    """Kinetic (lateral and spin), gravity's potential, contact strain and friction heat (J)."""
    n = result.layout.n_coordinates
    q, dq = result.states[:, :n], result.states[:, n:2 * n]
    kinetic = 0.5 * np.einsum("ij,jk,ik->i", dq, machine.rotor.mass_matrix(), dq)
    kinetic += 0.5 * machine.rotor.polar_inertia * result.speed**2
    potential = -q @ gravity_force(machine, G)
    strain = sum(0.5 * t.contact_stiffness * np.maximum(tr.penetration, 0.0) ** 2
                 for t, tr in zip(tdbs, result.tdbs, strict=True))
    heat = sum(tr.dissipated_energy for tr in result.tdbs)
    return kinetic + potential + strain + heat


def test_a_drop_without_amb_or_damping_conserves_energy_with_the_heat():
    """Friction turns spin and orbit into heat and nothing else: the sum stays, to rtol."""
    base = presets.machine("rigid-body").replace(unbalances=())
    machine = _rigid_rings(base, friction_coefficient=0.3)
    drifts = []
    for rtol in (1e-7, 1e-9):
        run = MachineRun(solver=Solver(t_end=0.1, frame="fixed", rtol=rtol),
                         initial=MachineInitial(rotor_velocity=(0.05, 0.0), tilt_rate=(0.1, 0.0)),
                         failure=AMBFailure(stations="all"), gravity=Gravity(acceleration=G),
                         spin=Spin(free=True))
        result = simulate_machine(machine, run)
        heat = sum(tr.dissipated_energy[-1] for tr in result.tdbs)
        energy = _energy(machine, result, machine.tdbs)
        assert heat > 0.1 * energy[0] and sum(len(t.episodes) for t in result.tdbs) > 4
        drifts.append(np.max(np.abs(energy - energy[0])) / energy[0])
    assert drifts[0] < 1e-6 and drifts[1] < 1e-8 and drifts[1] < drifts[0] / 10


def test_a_free_spin_that_no_torque_acts_on_moves_as_the_held_speed():
    machine = presets.machine("rigid-body")
    solver = Solver(t_end=0.1, frame="fixed")
    held = simulate_machine(machine, MachineRun(solver=solver))
    free = simulate_machine(machine, MachineRun(solver=solver, spin=Spin(free=True)))
    np.testing.assert_array_equal(free.speed, machine.speed)
    np.testing.assert_allclose(free.key_mark_angle, machine.speed * free.t, rtol=1e-12)
    size = pack_machine(machine, MachineRun(solver=solver)).atol / solver.rtol
    n = held.layout.size
    assert np.max(np.abs(free.states[:, :n] - held.states) / size) < 1e-6


def test_one_failed_axis_loses_its_force_and_the_others_keep_theirs():
    machine = presets.machine("rigid-body").replace(unbalances=())
    run = MachineRun(solver=Solver(t_end=0.05), failure=AMBFailure(stations="de:x", time=0.02),
                     gravity=Gravity(acceleration=G))
    result = simulate_machine(machine, run)
    after = result.t >= 0.02
    assert np.all(result.amb_force["de"][after].real == 0.0)
    assert np.all(result.amb_force["de"][after].imag != 0.0)
    assert np.all(result.amb_force["nde"][after].real != 0.0)
    # before the failure the machine rests levitated: the AMBs carry the weight
    before = ~after
    weight = machine.rotor.mass * 9.81
    total = result.amb_force["de"][before].imag + result.amb_force["nde"][before].imag
    np.testing.assert_allclose(total, weight, rtol=1e-6)


def test_a_failed_magnet_decays_as_the_square_of_its_current():
    machine = presets.machine("rigid-body")
    tau = 0.5e-3
    held = MachineRun(solver=Solver(t_end=0.021, frame="fixed"), gravity=Gravity(acceleration=G))
    failed = held.replace(failure=AMBFailure(stations="nde", time=0.02, decay_time=tau))
    a, b = simulate_machine(machine, held), simulate_machine(machine, failed)
    # within 0.3 ms of the failure the rotor has moved a little (3e-3 of the force): the
    # force is the decay times the held force to 1e-2, where a decay as the current (not
    # its square) would be 80 % off at the end
    after = (a.t > 0.02) & (a.t < 0.0203)
    decay = np.exp(-2 * (a.t[after] - 0.02) / tau)
    np.testing.assert_allclose(b.amb_force["nde"][after], decay * a.amb_force["nde"][after],
                               rtol=1e-2)


def test_drop_inputs_are_checked_against_the_machine():
    machine = presets.machine("rigid-body")
    for bad, key in ((AMBFailure(stations="middle"), "failure.stations"),
                     (AMBFailure(stations="nde:z"), "failure.stations")):
        with pytest.raises(ParameterError, match=key):
            pack_machine(machine, MachineRun(failure=bad))
    disk = presets.machine("rigid-body").replace(
        rotor=presets.machine("rigid-body").rotor.replace(polar_inertia=0.0))
    with pytest.raises(ParameterError, match="polar_inertia"):
        pack_machine(disk, MachineRun(spin=Spin(free=True)))
    with pytest.raises(ParameterError, match=r"failure\.stations"):
        AMBFailure(stations="")
    with pytest.raises(ParameterError, match=r"gravity\.acceleration"):
        Gravity(acceleration=(0.0, float("nan")))


def test_a_machine_file_carries_the_drop_tables():
    machine = presets.machine("rigid-body")
    run = MachineRun(failure=AMBFailure(stations="de", time=0.1, decay_time=0.003),
                     gravity=Gravity(acceleration=G), spin=Spin(free=True, drag=1e-4))
    text = machine_to_toml(machine, run)
    assert "[failure]" in text and "[gravity]" in text and "[spin]" in text
    assert run_from_toml(text) == run


@pytest.mark.parametrize("name, t_end", [("rigid-body", 0.012), ("rigid-body-ball", 0.009)])
def test_a_short_drop_follows_the_numpy_reference_integrated_by_scipy(name, t_end):
    """The fall and the first impacts: the engine against solve_ivp (DOP853, no events) on
    crosscheck/machine_reference.py, both at rtol 1e-10 (measured 1e-10 and 6e-10 c_r)."""
    from scipy.integrate import solve_ivp

    machine = presets.machine(name)
    run = MachineRun(solver=Solver(t_end=t_end, rtol=1e-10, frame="fixed"),
                     failure=AMBFailure(stations="all"), gravity=Gravity(acceleration=G),
                     spin=Spin(free=True))
    mine = simulate_machine(machine, run)
    packed = pack_machine(machine, run)
    theirs = solve_ivp(reference_machine_rhs(machine, run), (0.0, t_end), packed.y0,
                       method="DOP853", rtol=1e-10, atol=packed.atol, t_eval=mine.t,
                       max_step=packed.max_step)
    assert theirs.success and all(trace.episodes for trace in mine.tdbs)
    c = machine.tdbs[0].clearance
    for tdb, trace in zip(machine.tdbs, mine.tdbs, strict=True):
        z = theirs.y[:4].T @ machine.rotor.displacement_map(tdb.position).T
        assert np.max(np.abs(z[:, 0] + 1j * z[:, 1] - trace.position)) < 5e-9 * c
    assert theirs.y[-1, -1] == pytest.approx(mine.speed[-1], rel=1e-12)


def test_a_lost_sensor_leaves_the_controller_blind_to_the_rotor():
    """With the sensors reading zero, two different kicks give the same AMB currents once
    the derivative filters have forgotten the signal (after 20 filter times)."""
    machine = presets.machine("rigid-body").replace(unbalances=())
    runs = [MachineRun(solver=Solver(t_end=0.004, frame="fixed"),
                       initial=MachineInitial(rotor_velocity=v),
                       failure=AMBFailure(stations="all", mode="sensor"))
            for v in ((0.01, 0.0), (0.0, -0.02))]
    a, b = (simulate_machine(machine, run) for run in runs)
    late = a.t > 20 * machine.ambs[0].derivative_filter_time
    assert not np.allclose(a.coordinates[late], b.coordinates[late])
    for name in ("nde", "de"):
        np.testing.assert_allclose(a.amb_current[name][late], b.amb_current[name][late],
                                   atol=1e-9)


def test_the_flexible_machine_on_ball_tdbs_drops_reduced_onto_its_races():
    """``flexible-ball``: the shaft lands on both ball TDBs and spins their races up; reduced to
    two modes plus the static corrections it follows the full order over the first impacts."""
    from ambcontact.machine.reduction import ReducedRotor

    machine = presets.machine("flexible-ball")
    assert all(t.kind == "ball" for t in machine.tdbs)
    run = MachineRun(solver=Solver(t_end=0.03), failure=AMBFailure(stations="all"),
                     gravity=Gravity(acceleration=(0.0, -9.81)), spin=Spin(free=True))
    full = simulate_machine(machine, run)
    reduced = simulate_machine(ReducedRotor.for_machine(machine, modes=2), run)
    for a, b in zip(full.tdbs, reduced.tdbs, strict=True):
        assert a.episodes and b.episodes and a.race_speed[-1] > 10.0
        assert b.episodes[0].start == pytest.approx(a.episodes[0].start, rel=1e-3)


#: Two drops of a 1,000-case study (benchmarks/bench_drop_study.py, seed 0: cases 13 and 252)
#: that once froze at one instant: an onset located at a penetration of one unit of the last
#: place, then a trial step too long to trust "crossed" back by rounding where time could not
#: advance, and the plane flipped in and out of contact at that instant without end (5 M steps,
#: or a step-size underflow).
FROZEN_DROPS = [
    {"failure.time": 0.010671711506109287, "machine.speed": 591.9174437017773,
     "tdb[0].friction_coefficient": 0.152470424203236,
     "tdb[1].friction_coefficient": 0.31528359581959714,
     "tdb[0].clearance": 0.000290421865387566, "tdb[1].clearance": 0.000259912672708792,
     "unbalance[0].phase_deg": 274.59469846959735},
    {"failure.time": 0.029880535424199682, "machine.speed": 897.2164185611133,
     "tdb[0].friction_coefficient": 0.2430424871672417,
     "tdb[1].friction_coefficient": 0.3251581243631932,
     "tdb[0].clearance": 0.0002695427890167585, "tdb[1].clearance": 0.00024290187395575286,
     "unbalance[0].phase_deg": 185.18000416279858},
]


@pytest.mark.parametrize("values", FROZEN_DROPS, ids=["case-13", "case-252"])
def test_a_drop_does_not_freeze_at_a_boundary_it_sits_on(values):
    from ambcontact.sweep.machine_parameters import with_machine_parameters
    from ambcontact.sweep.machines import MachineCase

    run = MachineRun(solver=Solver(t_end=0.05, max_steps=200_000),
                     failure=AMBFailure(stations="all", time=0.02),
                     gravity=Gravity(acceleration=(0.0, -9.81)), spin=Spin(free=True))
    case = with_machine_parameters(MachineCase(presets.machine("rigid-body"), run), values)
    result = simulate_machine(case.machine, case.run)
    assert result.status.ok and result.t_final == 0.05
    episodes = [e for trace in result.tdbs for e in trace.episodes]
    assert episodes and all(e.end is None or e.end > e.start for e in episodes)


def test_a_dopri5_drop_samples_by_its_free_interpolant(monkeypatch):
    """DOPRI5 in the fixed frame takes every sample from its dense output (machine/packing.py).

    Reference: the same drop sampled by a Runge-Kutta step to each sample
    (the trajectory is the same: samples do not feed back). 0.1 s of the
    ``rigid-body-ball`` drop at rtol 1e-6: the rotor's states within 1
    rtol of their natural size (measured 0.17), the races' velocities
    within 1000 (measured 89; their natural size is the clearance times the
    machine's fastest frequency, 1000 rad/s, while they ring at 3e4-1e5
    rad/s), for fewer evaluations (measured 38.3 k against 44.4 k; 32.8 k against 41.6 k
    since the events are located on the interpolant first).
    """
    from ambcontact.machine import packing

    case = presets.machine("rigid-body-ball")
    run = MachineRun(solver=Solver(t_end=0.1, rtol=1e-6), failure=AMBFailure(stations="all"),
                     gravity=Gravity(acceleration=(0.0, -9.81)), spin=Spin(free=True))
    dense = simulate_machine(case, run)
    monkeypatch.setattr(packing, "DENSE_LIMIT_45_FIXED", -1.0)
    stepped = simulate_machine(case, run)
    assert (dense.stats.steps, dense.stats.events) == (stepped.stats.steps, stepped.stats.events)
    assert dense.stats.rhs_evaluations < 0.95 * stepped.stats.rhs_evaluations
    packed = packing.pack_machine(case, run)
    off = np.abs(dense.states - stepped.states) / (packed.atol / 1e-6) / 1e-6
    layout = packed.layout
    rotor = slice(0, 2 * layout.n_coordinates)
    assert np.max(off[:, rotor]) < 1.0
    rings = [layout.offset(f"{t.name}:ring") + k for t in case.tdbs for k in (2, 3)]
    assert np.max(off[:, rings]) < 1000.0


def test_a_dopri5_drop_locates_its_events_on_its_free_interpolant(monkeypatch):
    """DOPRI5 in the fixed frame locates each contact event on its trial step's interpolant
    first (engine/integrator.py, ``_dense_crossing``), then by Runge-Kutta steps to the
    same tolerance.

    References: the penetration itself, at each event's time, within the event tolerance
    (``1e-2 rtol c_r``; measured 0.90 of it at worst); and the same drop located by
    Runge-Kutta trials alone (``DENSE_EVENTS_45_FIXED`` off). 0.1 s of the
    ``rigid-body-ball`` drop at rtol 1e-6: the same first 50 events at the same planes
    (of 102; the 55th, a separation of 77 us at 134 N as the rotor settles on its damped
    ball sets, is a graze one run finds and the other does not, and the drops part there),
    the six of the first bounce at the same times to 1e-9 s (measured 9.6e-11 s; after
    the first flight they part by up to 1.1e-7 s), for fewer evaluations.
    """
    from ambcontact.machine import packing

    case = presets.machine("rigid-body-ball")
    rtol = 1e-6
    run = MachineRun(solver=Solver(t_end=0.1, rtol=rtol), failure=AMBFailure(stations="all"),
                     gravity=Gravity(acceleration=G), spin=Spin(free=True))
    dense = simulate_machine(case, run)
    packed = pack_machine(case, run)
    assert packed.dense_events

    def events(result):
        return sorted((t, k) for k, trace in enumerate(result.tdbs) for e in trace.episodes
                      for t in (e.start, e.end) if t is not None and t > 0.0)

    located = events(dense)
    times = np.array([t for t, _ in located])
    h = integration.initial_step(0.0, packed.y0, packed.model(), 0.0, 2, rtol, packed.atol,
                                 packed.max_step)
    out = integration.integrate(0.0, times[-1], packed.y0, h, [False, False], [0.0, 0.0],
                                packed.model(packed.p.copy()), packed.frame,
                                packed.tolerances(rtol), packed.max_step, 10**7, times,
                                packed.breakpoints)
    assert np.array_equal(out.ev_time, times)
    gaps = [abs(integration.evaluate_fixed(t, y, packed.model(), 0.0, 2)[1][k])
            for (t, k), y in zip(located, out.y_out, strict=True)]
    assert max(gaps) <= 1e-2 * rtol * case.tdbs[0].clearance + 1e-15

    monkeypatch.setattr(packing, "DENSE_EVENTS_45_FIXED", False)
    stepped = simulate_machine(case, run)
    by_steps = events(stepped)
    assert [k for _, k in located[:50]] == [k for _, k in by_steps[:50]]
    assert len(located) > 50
    assert np.max(np.abs(times[:6] - [t for t, _ in by_steps[:6]])) < 1e-9
    assert dense.stats.rhs_evaluations < 0.97 * stepped.stats.rhs_evaluations


def test_a_dopri5_drop_searches_its_peaks_on_its_free_interpolant(monkeypatch):
    """DOPRI5 sampled by its dense output searches each episode's peak on it too
    (engine/integrator.py, ``_refine_peaks``): a trial is one evaluation of the interpolated
    state, and the peak found is evaluated by a Runge-Kutta step from its step's start.

    Reference: the same drop with the peaks searched by a Runge-Kutta step a trial (a finite
    ``DENSE_LIMIT_45_FIXED`` that no step reaches: the samples stay on the dense output, so
    the trajectory is the same bit for bit, the peaks not feeding back). 0.1 s of the
    ``rigid-body-ball`` drop at rtol 1e-6: every peak within rtol (measured 3.3e-7), for
    fewer evaluations (measured 32.8 k against 35.5 k).
    """
    from ambcontact.machine import packing

    case = presets.machine("rigid-body-ball")
    run = MachineRun(solver=Solver(t_end=0.1, rtol=1e-6), failure=AMBFailure(stations="all"),
                     gravity=Gravity(acceleration=(0.0, -9.81)), spin=Spin(free=True))
    dense = simulate_machine(case, run)
    monkeypatch.setattr(packing, "DENSE_LIMIT_45_FIXED", 1e300)
    stepped = simulate_machine(case, run)
    assert np.array_equal(dense.states, stepped.states)
    assert dense.stats.rhs_evaluations < 0.95 * stepped.stats.rhs_evaluations

    def peaks(result):
        return np.array([e.peak_force for trace in result.tdbs for e in trace.episodes])

    assert peaks(dense).size == peaks(stepped).size > 20
    assert np.max(np.abs(peaks(dense) / peaks(stepped) - 1.0)) < 1e-6
