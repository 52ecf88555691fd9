"""The paper's disk as a machine: a scenario read into one disk, one AMB station and one TDB.

The input adapter of the one engine (``docs/design.md#the-papers-disk-as-a-machine``):
a :class:`~ambcontact.engine.model.Scenario` (a preset of the paper, or a
scenario file) becomes a :class:`~.machine.Machine` with a
:class:`~.rotors.RigidDiskRotor`, its AMB as a station (the linearised AMB
as the equivalent spring-damper, the 8-pole AMB under its PID), its TDB as a
bushing station, and a :class:`~.run.MachineRun` with its solver, start,
synchronous AMB force and TDB whirl. The machine engine runs it as the disk
engine runs the scenario (``tests/validation/test_machine_transient.py``:
Figs 1, 3, 4, 5 and 8 to 1e-9 of the clearance with the linearised AMB and
1e-7 with the 8-pole one).

Phases: a scenario's, as a machine's, are measured from the key mark (the
unbalance's as the AMB force's and the TDB whirl's), so the adapter carries
them as they are.

Examples
--------
>>> from ambcontact import presets
>>> machine, run = disk_machine(presets.paper("fig4"))
>>> machine.rotor.kind, machine.ambs[0].model, machine.tdbs[0].kind
('disk', 'nonlinear', 'bushing')
>>> round(machine.unbalances[0].magnitude * machine.speed**2, 6)    # f_u = m e Omega^2 (N)
425.0
"""

from __future__ import annotations

from ..engine.model import LinearAMB, Scenario
from .machine import Machine
from .rotors import RigidDiskRotor
from .run import MachineInitial, MachineRun, StationForce, StationWhirl
from .stations import AMBStation, TDBStation, Unbalance

#: The station names the adapter gives.
AMB_NAME, TDB_NAME = "amb", "tdb"

#: The name of a scenario's machine: the paper's disk, as ``ambcontact preset`` calls it.
MACHINE_NAME = "paper-disk"


def _amb(scenario: Scenario) -> AMBStation:
    """The disk's AMB as a station: the equivalent spring-damper ``k = m wn^2``, ``c = 2 zeta
    wn m`` of the linearised AMB, or the 8-pole AMB under its PID."""
    r, a = scenario.system.rotor, scenario.system.amb
    if isinstance(a, LinearAMB):
        return AMBStation.equivalent(AMB_NAME, 0.0, r.mass * a.natural_frequency**2,
                                     2.0 * a.damping_ratio * a.natural_frequency * r.mass,
                                     current_limit=1e12, air_gap=1e-3)
    kp, ki, kd = a.gains(r.mass)
    return AMBStation(name=AMB_NAME, model="nonlinear", air_gap=a.nominal_gap,
                      force_displacement=a.negative_stiffness, force_current=a.current_gain,
                      pole_angle_deg=a.pole_angle_deg, proportional_gain=kp, integral_gain=ki,
                      derivative_gain=kd, derivative_filter_time=a.derivative_filter_time,
                      current_limit=a.max_current - a.bias_current)


def _tdb(scenario: Scenario) -> TDBStation:
    """The disk's TDB as a bushing: its ring on its mount (no ring if rigid), its contact."""
    t, c = scenario.system.tdb, scenario.system.contact
    return TDBStation(name=TDB_NAME, clearance=t.clearance,
                      ring_mass=0.0 if t.rigid else t.mass, mount_stiffness=t.mount_stiffness,
                      mount_damping=t.mount_damping, contact_law=c.law,
                      contact_stiffness=c.stiffness, contact_damping=c.damping,
                      friction_coefficient=c.friction_coefficient,
                      journal_radius=t.rotor_radius, slip_regularisation=c.slip_regularisation)


def disk_machine(scenario: Scenario) -> tuple[Machine, MachineRun]:
    """``scenario`` as a one-disk machine and its run (module docstring)."""
    rotor = scenario.system.rotor
    unbalance = Unbalance(magnitude=rotor.unbalance_force / rotor.speed**2,
                          phase_deg=rotor.unbalance_phase_deg, on_time=rotor.unbalance_on_time)
    machine = Machine(name=MACHINE_NAME, rotor=RigidDiskRotor(mass=rotor.mass),
                      ambs=(_amb(scenario),), tdbs=(_tdb(scenario),), unbalances=(unbalance,),
                      speed=rotor.speed, max_speed=rotor.speed)
    f, w = scenario.amb_force, scenario.tdb_whirl
    force = StationForce(station=AMB_NAME, amplitude=f.amplitude, phase_deg=f.phase_deg,
                         ramp_start=f.ramp_start, ramp_time=f.ramp_time)
    whirl = StationWhirl(station=TDB_NAME, radius=w.radius, phase_deg=w.phase_deg,
                         ramp_start=w.ramp_start, ramp_time=w.ramp_time)
    initial = scenario.initial
    start = MachineInitial(rotor_position=initial.rotor_position,
                           rotor_velocity=initial.rotor_velocity, ring_station=TDB_NAME,
                           ring_offset=initial.tdb_offset, ring_velocity=initial.tdb_velocity)
    run = MachineRun(solver=scenario.solver, amb_force=force, tdb_whirl=whirl, initial=start)
    return machine, run
