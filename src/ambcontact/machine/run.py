"""What a machine's transient run is given: solver settings, initial state, a synchronous AMB force.

Phases are measured from the key mark (the rotating frame ``w = z
e^{-i Omega t}`` of ``docs/design.md#whole-machines``), as the machine's
unbalances are.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..engine.model import Solver, check_run_length
from ..engine.validation import MAX_TIME, Validated, between, finite, param, point
from ..errors import ParameterError
from .coastdown import CoastDown, Thermal
from .drop import AMBFailure, Gravity, Shock, Spin
from .machine import Machine
from .rotors import RigidBodyRotor
from .stations import station_name


@dataclass(frozen=True)
class MachineInitial(Validated):
    """The rotor's state at ``t = 0``: a translation and, for a rigid body, a tilt; one TDB's
    ring may start off its base (``ring_station``, ``ring_offset``, ``ring_velocity``).

    Examples
    --------
    >>> from ambcontact.machine import RigidBodyRotor
    >>> q, dq = MachineInitial(rotor_velocity=(0.0, 0.05)).coordinates(RigidBodyRotor())
    >>> q.tolist(), dq.tolist()
    ([0.0, 0.0, 0.0, 0.0], [0.0, 0.05, 0.0, 0.0])
    """

    section = "initial"
    rotor_position: tuple[float, float] = param((0.0, 0.0), point("m", 1.0),
                                                "centre-of-mass displacement (x, y)", "m")
    rotor_velocity: tuple[float, float] = param((0.0, 0.0), point("m/s", 100.0),
                                                "centre-of-mass velocity (vx, vy)", "m/s")
    tilt: tuple[float, float] = param((0.0, 0.0), point("rad", 1.0),
                                      "tilts (theta_x, theta_y) of a rigid body", "rad")
    tilt_rate: tuple[float, float] = param((0.0, 0.0), point("rad/s", 1e3),
                                           "tilt rates of a rigid body", "rad/s")
    ring_station: str = param("", lambda path, v: station_name(path, v) if v != "" else None,
                              "name of the TDB whose ring starts off its base")
    ring_offset: tuple[float, float] = param((0.0, 0.0), point("m", 1.0),
                                             "that ring's start off its base (x, y)", "m")
    ring_velocity: tuple[float, float] = param((0.0, 0.0), point("m/s", 100.0),
                                               "that ring's velocity at t = 0 (vx, vy)", "m/s")

    @property
    def ring_moved(self) -> bool:
        """Whether a ring starts off its base or moving."""
        return any(self.ring_offset) or any(self.ring_velocity)

    def check_ring(self, machine: Machine) -> None:
        """Refuse a ring start at a TDB that has no ring of its own (a rigid one moves with
        its base)."""
        if not self.ring_moved:
            return
        rings = [t.name for t in machine.tdbs if not t.rigid]
        if self.ring_station not in rings:
            raise ParameterError("initial.ring_station", self.ring_station,
                                 "the name of a TDB whose ring is not rigid: "
                                 + ", ".join(rings) if rings else
                                 "a TDB whose ring is not rigid (every TDB's is)")

    def coordinates(self, rotor) -> tuple[np.ndarray, np.ndarray]:
        """``(q, q')`` of ``rotor`` at ``t = 0``: a flexible rotor moved as a rigid body
        about its centre of mass."""
        if isinstance(rotor, RigidBodyRotor):
            return (np.array([*self.rotor_position, *self.tilt]),
                    np.array([*self.rotor_velocity, *self.tilt_rate]))
        if hasattr(rotor, "rigid_body_map"):       # a flexible rotor, full or reduced
            rigid = rotor.rigid_body_map(rotor.centre_of_mass)
            return (rigid @ np.array([*self.rotor_position, *self.tilt]),
                    rigid @ np.array([*self.rotor_velocity, *self.tilt_rate]))
        if any(self.tilt) or any(self.tilt_rate):
            raise ParameterError("initial.tilt", self.tilt, "(0, 0) for a rotor that cannot tilt")
        return np.array(self.rotor_position), np.array(self.rotor_velocity)


@dataclass(frozen=True)
class StationForce(Validated):
    """A synchronous force ``A(t) e^{i(Omega t + phase)}`` commanded at one AMB station.

    ``A`` ramps from 0 at ``ramp_start`` to ``amplitude`` over ``ramp_time``
    (0: a step); ``amplitude = 0`` switches it off.
    """

    section = "amb_force"
    station: str = param("", lambda path, v: station_name(path, v) if v != "" else None,
                         "name of the AMB station")
    amplitude: float = param(0.0, between(0.0, 1e8, "N"), "amplitude reached after the ramp",
                             "N")
    phase_deg: float = param(180.0, finite("deg"), "phase from the key mark", "deg")
    ramp_start: float = param(0.1, between(0.0, MAX_TIME, "s"), "ramp start time", "s")
    ramp_time: float = param(0.1, between(0.0, MAX_TIME, "s"), "ramp duration (0: step)", "s")


@dataclass(frozen=True)
class StationWhirl(Validated):
    """A synchronous whirl ``a(t) e^{i(Omega t + phase)}`` of one TDB's base (its housing).

    ``a`` ramps from 0 at ``ramp_start`` to ``radius`` over ``ramp_time`` (0:
    a step); a rigid ring moves with its base, a ring on a mount is pulled
    along by it. ``radius = 0`` switches it off.
    """

    section = "tdb_whirl"
    station: str = param("", lambda path, v: station_name(path, v) if v != "" else None,
                         "name of the TDB station")
    radius: float = param(0.0, between(0.0, 0.1, "m"), "whirl radius reached after the ramp",
                          "m")
    phase_deg: float = param(90.0, finite("deg"), "phase from the key mark", "deg")
    ramp_start: float = param(0.1, between(0.0, MAX_TIME, "s"), "ramp start time", "s")
    ramp_time: float = param(0.1, between(0.0, MAX_TIME, "s"), "ramp duration (0: step)", "s")


@dataclass(frozen=True)
class MachineRun(Validated):
    """Solver settings, the initial state, the synchronous inputs and a drop of a machine's run.

    ``failure``, ``gravity``, ``shock`` and ``spin`` make a drop (:mod:`.drop`); a free
    spin runs in the fixed frame (``docs/design.md#rotor-drop``).
    """

    section = "run"
    solver: Solver = field(default_factory=Solver)
    initial: MachineInitial = field(default_factory=MachineInitial)
    amb_force: StationForce = field(default_factory=StationForce)
    tdb_whirl: StationWhirl = field(default_factory=StationWhirl)
    failure: AMBFailure = field(default_factory=AMBFailure)
    gravity: Gravity = field(default_factory=Gravity)
    shock: Shock = field(default_factory=Shock)
    spin: Spin = field(default_factory=Spin)
    thermal: Thermal = field(default_factory=Thermal)
    coastdown: CoastDown = field(default_factory=CoastDown)

    def _check_consistency(self) -> None:
        for name, kind in (("solver", Solver), ("initial", MachineInitial),
                           ("amb_force", StationForce), ("tdb_whirl", StationWhirl),
                           ("failure", AMBFailure), ("gravity", Gravity), ("shock", Shock),
                           ("spin", Spin), ("thermal", Thermal), ("coastdown", CoastDown)):
            if not isinstance(getattr(self, name), kind):
                raise ParameterError(f"run.{name}", getattr(self, name), f"a {kind.__name__}")

    def check_against(self, machine: Machine) -> None:
        """Refuse a run that does not fit ``machine`` (a clear :class:`ParameterError`).

        As the disk's scenario: at most ``MAX_OUTPUT_SAMPLES`` output samples,
        ramps that end within the run; then inputs at stations the machine has.
        """
        check_run_length(self.solver, machine.speed,
                         (("amb_force", self.amb_force, self.amb_force.amplitude),
                          ("tdb_whirl", self.tdb_whirl, self.tdb_whirl.radius)))
        names = [a.name for a in machine.ambs]
        force = self.amb_force
        if force.amplitude > 0.0 and force.station not in names:
            raise ParameterError("amb_force.station", force.station,
                                 "the name of one of the machine's AMBs: " + ", ".join(names)
                                 if names else "an AMB station (the machine has none)")
        tdbs = [t.name for t in machine.tdbs]
        whirl = self.tdb_whirl
        if whirl.radius > 0.0 and whirl.station not in tdbs:
            raise ParameterError("tdb_whirl.station", whirl.station,
                                 "the name of one of the machine's TDBs: " + ", ".join(tdbs)
                                 if tdbs else "a TDB station (the machine has none)")
        self.initial.coordinates(machine.rotor)
        self.initial.check_ring(machine)
        self.failure.check_stations(names)
        if self.spin.free and machine.rotor.polar_inertia <= 0.0:
            raise ParameterError("rotor.polar_inertia", machine.rotor.polar_inertia,
                                 "above 0 for a free spin (spin.free = true)")
