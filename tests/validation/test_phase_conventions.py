"""The phase conventions, checked by the rotor's symmetry: a machine turned whole moves turned.

Reference: rotational invariance. A machine whose AMBs and TDBs look the same
from every direction (the linearised AMB; an isotropic TDB on an isotropic
mount) and whose every phase and initial velocity is turned by one angle
must move as before, turned by that angle, at every instant. The 8-pole AMB
has its poles on the axes, so it looks the same only every 90 deg
(docs/design.md#nonlinear-8-pole-amb). Which phases turn with the machine is the phase
convention (docs/design.md#whole-machines):

- a machine's phases (its unbalances, the synchronous AMB force and the TDB
  whirl) are from the key mark: all of them turn;
- a disk scenario's input phases are from the unbalance force: only the
  unbalance's own phase turns (docs/design.md#conventions).

The numbers agree to the integration's tolerance, not to the bit: the step
control's error norm weighs the x and y components apart, so a turned run
takes slightly different steps. Turning by 40 deg with the 8-pole AMB is
the counter-check: its poles break the symmetry, and the runs part.
"""

from __future__ import annotations

import cmath
import math

import numpy as np
import pytest

from ambcontact import presets, simulate
from ambcontact.machine.disk_scenario import disk_machine
from ambcontact.machine.run import StationForce, StationWhirl
from ambcontact.machine.transient import simulate_machine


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


def test_a_disk_scenario_turned_with_its_unbalance_moves_turned():
    """A disk scenario's AMB force and TDB whirl are phased from the unbalance force: turning
    the unbalance (and the kick) alone turns the whole run."""
    case = presets.paper("fig1").with_solver(rtol=1e-10)
    case = case.replace(amb_force=case.amb_force.replace(amplitude=150.0, phase_deg=120.0,
                                                         ramp_start=0.05, ramp_time=0.05),
                        tdb_whirl=case.tdb_whirl.replace(radius=2e-5, phase_deg=-60.0,
                                                         ramp_start=0.05, ramp_time=0.05))
    degrees = 40.0
    turned = case.replace(
        system=case.system.replace(rotor=case.system.rotor.replace(unbalance_phase_deg=degrees)),
        initial=case.initial.replace(rotor_velocity=_turn(case.initial.rotor_velocity, degrees)))
    first, second = simulate(case), simulate(turned)
    turn = cmath.exp(1j * math.radians(degrees))
    clearance = case.system.tdb.clearance
    for name in ("rotor_position", "tdb_position", "base_position"):
        parting = np.max(np.abs(getattr(second, name) - turn * getattr(first, name)))
        assert parting < 1e-8 * clearance, name
    assert len(first.episodes) == len(second.episodes) >= 5
