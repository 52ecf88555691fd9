"""The phase conventions, checked by the rotor's symmetry: a machine turned whole moves turned.

Reference: rotational invariance. A machine whose AMBs and TDBs look the same
from every direction (the linearised AMB; an isotropic TDB on an isotropic
mount) and whose every phase and initial velocity is turned by one angle
must move as before, turned by that angle, at every instant. The 8-pole AMB
has its poles on the axes, so it looks the same only every 90 deg
(docs/design.md#nonlinear-8-pole-amb). Which phases turn with the machine is the phase
convention (docs/design.md#conventions): every phase, a machine's as a disk
scenario's (the unbalance's, the synchronous AMB force's and the TDB
whirl's), is from the key mark, so all of them turn, and the closed-form
theory's numbers turn with them.

The numbers agree to the integration's tolerance, not to the bit: the step
control's error norm weighs the x and y components apart, so a turned run
takes slightly different steps. Two counter-checks show the tests could
fail: turning by 40 deg with the 8-pole AMB (its poles break the symmetry),
and turning a disk scenario's unbalance without its inputs.
"""

from __future__ import annotations

import cmath
import math

import numpy as np
import pytest

from ambcontact import presets, simulate, theory
from ambcontact.machine.disk_scenario import disk_machine
from ambcontact.machine.run import StationForce, StationWhirl
from ambcontact.machine.transient import simulate_machine
from ambcontact.theory.rub import wrap_deg


def _turn(pair: tuple[float, float], degrees: float) -> tuple[float, float]:
    c, s = math.cos(math.radians(degrees)), math.sin(math.radians(degrees))
    return c * pair[0] - s * pair[1], s * pair[0] + c * pair[1]


def _machine_with_every_input(case: str):
    """The paper's case as a one-disk machine, with an AMB force and a TDB whirl ramped in
    at phases of their own, so that every phase of the machine acts."""
    machine, run = disk_machine(presets.paper(case))
    return machine, run.replace(
        solver=run.solver.replace(rtol=1e-10),
        amb_force=StationForce(station="amb", amplitude=150.0, phase_deg=120.0,
                               ramp_start=0.05, ramp_time=0.05),
        tdb_whirl=StationWhirl(station="tdb", radius=2e-5, phase_deg=-60.0, ramp_start=0.05,
                               ramp_time=0.05))


def _turned_machine(machine, run, degrees: float):
    """Every phase from the key mark and the kick turned by ``degrees``."""
    unbalances = tuple(u.replace(phase_deg=u.phase_deg + degrees) for u in machine.unbalances)
    return machine.replace(unbalances=unbalances), run.replace(
        initial=run.initial.replace(rotor_velocity=_turn(run.initial.rotor_velocity, degrees)),
        amb_force=run.amb_force.replace(phase_deg=run.amb_force.phase_deg + degrees),
        tdb_whirl=run.tdb_whirl.replace(phase_deg=run.tdb_whirl.phase_deg + degrees))


def _parting(first, second, degrees: float, clearance: float) -> float:
    """The largest distance between the turned first run and the second, over the rotor,
    ring and base at the TDB (fraction of the clearance)."""
    turn = cmath.exp(1j * math.radians(degrees))
    a, b = first.tdbs[0], second.tdbs[0]
    return max(np.max(np.abs(b.position - turn * a.position)),
               np.max(np.abs(b.ring_position - turn * a.ring_position)),
               np.max(np.abs(b.base_position - turn * a.base_position))) / clearance


@pytest.mark.parametrize(("case", "degrees", "bound"), [
    ("fig1", 40.0, 1e-8),   # the linearised AMB: any angle (measured 4.9e-10)
    ("fig5", 90.0, 1e-6),   # the 8-pole AMB: a quarter turn (measured 3.6e-8)
])
def test_a_machine_turned_whole_moves_turned(case, degrees, bound):
    machine, run = _machine_with_every_input(case)
    first = simulate_machine(machine, run)
    second = simulate_machine(*_turned_machine(machine, run, degrees))
    assert _parting(first, second, degrees, machine.tdbs[0].clearance) < bound
    starts = [(e.start, f.start) for e, f in zip(first.tdbs[0].episodes,
                                                  second.tdbs[0].episodes, strict=True)]
    assert len(starts) >= 5  # the rub, its loss and the contacts between act
    assert max(abs(e - f) for e, f in starts) < 1e-9


def test_the_8_pole_amb_turned_by_40_degrees_parts_the_runs():
    """The counter-check: the poles on the axes break the symmetry (measured 0.12 of the
    clearance apart), so the test above could fail."""
    machine, run = _machine_with_every_input("fig5")
    first = simulate_machine(machine, run)
    second = simulate_machine(*_turned_machine(machine, run, 40.0))
    assert _parting(first, second, 40.0, machine.tdbs[0].clearance) > 1e-2


def _disk_scenario_with_every_input():
    """The paper's Fig 1 with an AMB force and a TDB whirl ramped in at phases of their own."""
    case = presets.paper("fig1").with_solver(rtol=1e-10)
    return case.replace(amb_force=case.amb_force.replace(amplitude=150.0, phase_deg=120.0,
                                                         ramp_start=0.05, ramp_time=0.05),
                        tdb_whirl=case.tdb_whirl.replace(radius=2e-5, phase_deg=-60.0,
                                                         ramp_start=0.05, ramp_time=0.05))


def _turned_scenario(case, degrees: float, inputs: bool = True):
    """The unbalance's phase and the kick turned by ``degrees``, and the inputs' phases with
    them unless ``inputs`` is False."""
    rotor = case.system.rotor
    turned = case.replace(
        system=case.system.replace(rotor=rotor.replace(
            unbalance_phase_deg=rotor.unbalance_phase_deg + degrees)),
        initial=case.initial.replace(rotor_velocity=_turn(case.initial.rotor_velocity, degrees)))
    if not inputs:
        return turned
    return turned.replace(
        amb_force=case.amb_force.replace(phase_deg=case.amb_force.phase_deg + degrees),
        tdb_whirl=case.tdb_whirl.replace(phase_deg=case.tdb_whirl.phase_deg + degrees))


def _disk_parting(first, second, degrees: float, clearance: float) -> float:
    """The largest distance between the turned first disk run and the second (fraction of
    the clearance), over the rotor, ring and base."""
    turn = cmath.exp(1j * math.radians(degrees))
    return max(np.max(np.abs(getattr(second, name) - turn * getattr(first, name)))
               for name in ("rotor_position", "tdb_position", "base_position")) / clearance


def test_a_disk_scenario_turned_whole_moves_turned():
    """A scenario on the one engine: the unbalance's, the AMB force's and the TDB whirl's
    phases, all from the key mark, and the kick turned by 40 deg (measured 3.2e-10 of the
    clearance on the disk's own engine)."""
    case = _disk_scenario_with_every_input()
    first, second = simulate(case), simulate(_turned_scenario(case, 40.0))
    assert _disk_parting(first, second, 40.0, case.system.tdb.clearance) < 1e-8
    assert len(first.episodes) == len(second.episodes) >= 5


def test_a_disk_scenarios_unbalance_turned_alone_parts_the_runs():
    """The counter-check: the inputs are phased from the key mark, not from the unbalance, so
    turning the unbalance without them changes the run (measured 0.13 of the clearance)."""
    case = _disk_scenario_with_every_input()
    second = simulate(_turned_scenario(case, 40.0, inputs=False))
    assert _disk_parting(simulate(case), second, 40.0, case.system.tdb.clearance) > 1e-2


@pytest.mark.parametrize("form", ["paper", "hardware"])
def test_the_closed_forms_turn_with_the_unbalance(form):
    """The closed-form theory of the paper's disk (Eqs 4-10 and their hardware form) in the
    key mark's frame: with the unbalance turned by 40 deg, every angle turns by 40 deg (the
    paper's psi by -40 deg), every force stays, and so does the lead of the best TDB whirl
    on the unbalance."""
    degrees = 40.0
    system = presets.paper("fig1").system
    turned = system.replace(rotor=system.rotor.replace(unbalance_phase_deg=degrees))
    turn = cmath.exp(1j * math.radians(degrees))
    w_e = theory.contact_free_orbit(system)
    assert abs(theory.contact_free_orbit(turned) - turn * w_e) < 1e-12 * abs(w_e)
    branches, turned_branches = theory.rub_branches(system, form), theory.rub_branches(turned, form)
    assert len(branches) == len(turned_branches) == 2
    for b, t in zip(branches, turned_branches, strict=True):
        assert t.contact_force == pytest.approx(b.contact_force, rel=1e-12)
        assert t.stable == b.stable
        assert t.angle_deg == pytest.approx(wrap_deg(b.angle_deg + degrees), abs=1e-9)
        assert t.psi_deg == pytest.approx(wrap_deg(b.psi_deg - degrees), abs=1e-9)
        assert abs(t.rotor_position - turn * b.rotor_position) < 1e-12 * abs(b.rotor_position)
    for phase in (180.0, 150.0, -150.0):
        assert theory.amb_recovery_min_force(turned, phase + degrees, form) == pytest.approx(
            theory.amb_recovery_min_force(system, phase, form), rel=1e-12)
    window = theory.tdb_recovery_phase_window(system, 0.1e-3, form)
    turned_window = theory.tdb_recovery_phase_window(turned, 0.1e-3, form)
    assert np.allclose(turned_window, [[wrap_deg(a + degrees) for a in w] for w in window],
                       atol=1e-9)
    assert theory.tdb_best_phase_deg(turned, form) == pytest.approx(
        wrap_deg(theory.tdb_best_phase_deg(system, form) + degrees), abs=1e-9)
    assert theory.tdb_best_lead_deg(turned, form) == theory.tdb_best_lead_deg(system, form)
