"""A TDB's temperatures through a coast-down: its network, advanced exactly under steady heat.

Each TDB of a machine gets the thermal network of
:mod:`ambcontact.thermal.tdb_network` from its own dimensions (the TDB's
``width``, ``outer_radius``, ``housing_outer_radius``,
``seat_conductance``) and the run's ``[thermal]`` table. A ball TDB's ball
contacts conduct as the Hertz ellipses of the balls loaded by the rotor's
effective mass at the plane under standard gravity (9.81 m/s^2, as the
restitution's reference load, :mod:`ambcontact.machine.impact`): the
network is linear, its conductances those of one stated load.

Over an interval ``dt`` with constant heat ``Q`` the network's ``C T' = Q
- A T + g T_a`` has the exact solution ``T(dt) = T_s + e^{M dt} (T(0) -
T_s)``, ``M = -C^{-1} A``, ``T_s = A^{-1} (Q + g T_a)``, and the heat lost
to the ambient is ``g . (int T dt - T_a dt)`` with ``int_0^dt e^{M s} ds``
from the exponential of the augmented matrix ``[[M, I], [0, 0]] dt``
(Van Loan, IEEE Trans. Autom. Control 23, 1978). So :meth:`TDBHeat.advance`
has no step-size error: the heat put in equals the heat stored plus the
heat lost to rounding, and a coast-down's coupling error is only that each
window's heat is spread evenly over it.

Examples
--------
>>> from ambcontact.presets import machine
>>> from ambcontact.machine import Thermal
>>> heat = tdb_heats(machine("rigid-body-ball"), Thermal())[0]
>>> heat.nodes
('journal', 'inner_race', 'balls', 'outer_race', 'housing')
>>> heat.advance(60.0, friction_power=40.0, bearing_power=10.0)
>>> bool(abs(heat.heat_in - heat.stored - heat.heat_lost) < 1e-9 * heat.heat_in)
True
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from scipy.linalg import expm

from ..machine.coastdown import Thermal
from ..machine.machine import Machine
from ..machine.packing import effective_mass
from ..machine.stations import TDBStation
from ..thermal.growth import BallTDBGrowth, radial_clearance
from ..thermal.network import ThermalNetwork
from ..thermal.tdb_network import (
    STEEL,
    BallContacts,
    BallTDBGeometry,
    BushingTDBGeometry,
    HeatSplit,
    Material,
    Surroundings,
    ball_tdb_network,
    bushing_tdb_network,
)

#: The reference acceleration of the ball contacts' load (m/s^2), as the restitution's.
REFERENCE_GRAVITY = 9.81
#: A bushing's outer radius when the TDB gives none: this times its bore.
BUSHING_RADIUS_FACTOR = 1.2


def surroundings(thermal: Thermal) -> Surroundings:
    """The air or vacuum of ``thermal``."""
    return Surroundings(vacuum=thermal.vacuum,
                        convection_coefficient=thermal.convection_coefficient)


def _material(thermal: Thermal) -> Material:
    return Material(emissivity=thermal.emissivity)


def contacts_of(tdb: TDBStation, loads: np.ndarray) -> BallContacts | None:
    """The Hertz ellipses of the balls loaded by ``loads`` (N, one a ball; None if none is)."""
    balls = tdb.ball_set()
    loaded = np.asarray(loads, dtype=float)
    loaded = loaded[loaded > 0.0]
    if loaded.size == 0:
        return None
    return BallContacts.of([balls.contact(f, True) for f in loaded],
                           [balls.contact(f, False) for f in loaded])


def reference_contacts(machine: Machine, tdb: TDBStation) -> BallContacts:
    """The loaded balls' Hertz ellipses under the rotor's effective mass at the plane."""
    from ..machine.ball_bearing import ball_loads, equilibrium_displacement

    balls = tdb.ball_set()
    load = effective_mass(machine.rotor, tdb.position) * REFERENCE_GRAVITY
    d = equilibrium_displacement(load, balls.stiffness_constant, tdb.balls,
                                 tdb.bearing_clearance)
    return contacts_of(tdb, ball_loads(d, 0.0, balls.stiffness_constant, tdb.balls,
                                       tdb.bearing_clearance))


def tdb_network(machine: Machine, tdb: TDBStation, thermal: Thermal,
                contacts: BallContacts | None = None) -> ThermalNetwork:
    """The thermal network of ``tdb`` (:mod:`ambcontact.thermal.tdb_network`); a ball TDB's
    ball contacts ``contacts``, the reference load's if None."""
    steel = _material(thermal)
    common = {"surroundings": surroundings(thermal), "journal": steel, "housing": steel,
              "seat_conductance": tdb.seat_conductance,
              "rotor_conductance": thermal.rotor_conductance,
              "frame_conductance": thermal.frame_conductance,
              "ambient_temperature": thermal.ambient_temperature}
    housing = tdb.housing_outer_radius or None
    if tdb.kind == "ball":
        geometry = BallTDBGeometry(
            journal_radius=tdb.journal_radius, clearance=tdb.clearance, width=tdb.width,
            balls=tdb.balls, ball_diameter=tdb.ball_diameter,
            pitch_diameter=tdb.pitch_diameter, outer_race_outer_radius=tdb.outer_radius or None,
            housing_outer_radius=housing)
        return ball_tdb_network(geometry, contacts or reference_contacts(machine, tdb),
                                race=steel, ball=steel, **common)
    outer = tdb.outer_radius or BUSHING_RADIUS_FACTOR * tdb.race_radius
    geometry = BushingTDBGeometry(journal_radius=tdb.journal_radius, clearance=tdb.clearance,
                                  width=tdb.width, bushing_outer_radius=outer,
                                  housing_outer_radius=housing)
    return bushing_tdb_network(geometry, bushing=steel, **common)


def _propagators(network: ThermalNetwork, dt: float) -> tuple[np.ndarray, np.ndarray]:
    """``e^{M dt}`` and ``int_0^dt e^{M s} ds`` (Van Loan's augmented exponential)."""
    n = network.size
    m = -network.system_matrix / network.capacity[:, None]
    block = np.zeros((2 * n, 2 * n))
    block[:n, :n] = m * dt
    block[:n, n:] = np.eye(n) * dt
    e = expm(block)
    return e[:n, :n], e[:n, n:]


@dataclass(eq=False)
class TDBHeat:
    """One TDB's temperatures, its heat ledger and its clearances as they grow.

    Attributes
    ----------
    name : str
        The TDB's name.
    network : ThermalNetwork
    split : HeatSplit
    growth : BallTDBGrowth or None
        A ball TDB's clearances (None for a bushing, whose radial clearance
        :meth:`clearance` gives).
    temperature : ndarray
        The nodes' temperatures (K).
    heat_in, heat_lost : float
        Heat put in and heat lost to the ambient since the start (J).
    """

    name: str
    tdb: TDBStation
    network: ThermalNetwork
    split: HeatSplit
    growth: BallTDBGrowth | None
    temperature: np.ndarray = field(init=False)
    heat_in: float = 0.0
    heat_lost: float = 0.0
    machine: Machine | None = field(default=None, repr=False)
    thermal: Thermal | None = field(default=None, repr=False)

    def __post_init__(self) -> None:
        self.temperature = np.full(self.network.size, self.network.ambient_temperature)
        self._start = self.temperature.copy()
        self._cache: dict[float, tuple[np.ndarray, np.ndarray]] = {}

    @property
    def nodes(self) -> tuple[str, ...]:
        return self.network.names

    @property
    def ball(self) -> bool:
        return self.growth is not None

    @property
    def stored(self) -> float:
        """Heat stored since the start, ``sum C (T - T_0)`` (J)."""
        return float(self.network.capacity @ (self.temperature - self._start))

    def node(self, name: str) -> float:
        """The temperature of node ``name`` (K)."""
        return float(self.temperature[self.network.index(name)])

    def heat(self, friction_power: float, bearing_power: float) -> np.ndarray:
        """The heat into each node (W) from the journal's friction and the bearing's loss."""
        if self.ball:
            return self.split.ball_tdb(friction_power, bearing_power)
        return self.split.bushing(friction_power + bearing_power)

    def advance(self, dt: float, friction_power: float, bearing_power: float = 0.0) -> None:
        """Advance the temperatures by ``dt`` (s) under constant heat (W), exactly."""
        if dt <= 0.0:
            return
        net = self.network
        q = self.heat(friction_power, bearing_power)
        key = round(dt, 12)
        if key not in self._cache:
            self._cache = {key: _propagators(net, dt)} if len(self._cache) > 64 else {
                **self._cache, key: _propagators(net, dt)}
        step, integral = self._cache[key]
        g_amb = net.ambient_conductance
        steady = np.linalg.solve(net.system_matrix, q + g_amb * net.ambient_temperature)
        offset = self.temperature - steady
        mean_excess = (steady - net.ambient_temperature) * dt + integral @ offset
        self.heat_lost += float(g_amb @ mean_excess)
        self.heat_in += float(np.sum(q)) * dt
        self.temperature = steady + step @ offset

    def load_balls(self, loads: np.ndarray) -> None:
        """The ball contacts' conductances from now on those of ``loads`` (N, one a ball),
        the temperatures as they are (the capacities do not change); kept if none is
        loaded."""
        contacts = contacts_of(self.tdb, loads) if self.ball else None
        if contacts is None or self.machine is None or self.thermal is None:
            return
        self.network = tdb_network(self.machine, self.tdb, self.thermal, contacts)
        self._cache = {}

    def clearance(self) -> float:
        """The radial clearance between the journal and its race or bushing now (m)."""
        t0 = self.network.ambient_temperature
        race = self.node("inner_race" if self.ball else "bushing")
        return float(radial_clearance(self.tdb.clearance, self.tdb.journal_radius,
                                      self.node("journal") - t0, race - t0,
                                      STEEL.expansion, STEEL.expansion))

    def internal_clearance(self) -> float:
        """A ball set's diametral internal clearance now (m; negative: a thermal preload)."""
        if not self.ball:
            return math.nan
        return float(self.growth.clearances(self.node("journal"), self.node("inner_race"),
                                            self.node("balls"), self.node("outer_race"))[1])

    def seized(self) -> bool:
        """The seizure criterion: the internal clearance closed and the thermal preload
        alone bringing a ball to ISO 76's static ball load ``Q_0``."""
        return self.ball and self.internal_clearance() <= -self.growth.seizure_interference

    def copy(self) -> TDBHeat:
        other = TDBHeat(self.name, self.tdb, self.network, self.split, self.growth,
                        heat_in=self.heat_in, heat_lost=self.heat_lost, machine=self.machine,
                        thermal=self.thermal)
        other.temperature = self.temperature.copy()
        other._start = self._start
        other._cache = self._cache
        return other


def _growth(tdb: TDBStation, thermal: Thermal) -> BallTDBGrowth | None:
    if tdb.kind != "ball":
        return None
    balls = tdb.ball_set()
    return BallTDBGrowth(journal_radius=tdb.journal_radius, clearance=tdb.clearance,
                         ball_diameter=tdb.ball_diameter, pitch_diameter=tdb.pitch_diameter,
                         bearing_clearance=tdb.bearing_clearance,
                         stiffness_constant=balls.stiffness_constant,
                         static_ball_load=balls.static_ball_load,
                         race_expansion=STEEL.expansion, journal_expansion=STEEL.expansion,
                         reference_temperature=thermal.ambient_temperature)


def tdb_heats(machine: Machine, thermal: Thermal) -> list[TDBHeat]:
    """A :class:`TDBHeat` for every TDB of ``machine``, at the ambient temperature."""
    return [TDBHeat(t.name, t, tdb_network(machine, t, thermal), thermal.split(),
                    _growth(t, thermal), machine=machine, thermal=thermal)
            for t in machine.tdbs]
