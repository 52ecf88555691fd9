"""What the supervisor of a whole machine infers in a rub at the plane it watches.

The receptance form of :mod:`ambcontact.control.estimator`. The
supervisor knows its machine's closed-loop synchronous receptances
(:func:`ambcontact.theory.machine_rub.synchronous_receptance`, AMBs
included, so it needs no AMB force) and watches one TDB plane ``z_T``;
it acts at one station ``z_A`` (an AMB, or the watched TDB's base). In a
steady rub at ``z_T``, with ``W`` the measured synchronous displacement
there (key frame ``w = z e^{-i Omega t}``)::

    W = w_E - H_TT q f_n n + H(z_T, z_A) A,    q = 1 + i mu,

(``A`` the supervisor's own synchronous force, ``w_E`` the contact-free
position at the plane), so the contact-free position is

    w_E = W + H_TT q f_n n - H(z_T, z_A) A.

``f_n`` and ``n`` come from the contact geometry: the rotor sits outside
the clearance by the contact's and the ring mount's deflection,
``W - T b = n (c_r + S q f_n)`` (``S`` the stator compliance of
:func:`~ambcontact.theory.machine_rub.stator_compliance`, ``b`` the
commanded base whirl, ``T`` the mount's synchronous transfer, 1 for a
rigid ring), solved exactly as the quadratic ``|c_r + S q f| = |W - T b|``.
A contact law that is not linear (Hertz, Hunt-Crossley) has no such
compliance: there ``n = (W - T b)/|W - T b|`` and ``f_n`` is the law's
static force at the penetration, the ring mount neglected.

Best phases (key frame):

* AMB force ``phi = arg(-w_E / H(z_T, z_A))``: it moves ``w_E`` straight
  back towards the centre (on the disk, ``H = 1/D`` and ``w_E = U/D``, so
  this is the disk's ``arg U + 180 deg``);
* TDB whirl ``phi = arg(w_E / T)``: the base moves the ring by ``T b``, so
  the rub sees ``w_E - T b``; this is the centre of the disk's disc of
  recovering base positions (:func:`ambcontact.theory.recovery.tdb_best_phase_deg`).

>>> from ambcontact import presets
>>> model = PlaneModel.from_machine(presets.machine("rigid-body"), "nde-tdb", "nde")
>>> model.station, round(abs(model.h_ta / model.h_tt), 3)
('nde', 0.836)
"""

from __future__ import annotations

import cmath
import math
from dataclasses import dataclass

from ..errors import ParameterError
from ..theory.machine_rub import stator_compliance, synchronous_receptance


@dataclass(frozen=True)
class PlaneModel:
    """The supervisor's nominal knowledge of its machine at the watched TDB plane.

    Attributes
    ----------
    tdb, station : str
        Watched TDB and the station that acts (an AMB, or the watched TDB for a whirl).
    actuator : {"amb", "tdb"}
    speed : float
        Spin speed (rad/s).
    clearance : float
        Radial clearance of the watched TDB (m).
    friction : float
        Its friction coefficient.
    h_tt, h_ta : complex
        Receptances ``H(z_T, z_T)`` and ``H(z_T, z_A)`` (m/N; ``h_ta`` 0 for a whirl).
    compliance : complex or None
        Stator compliance ``S`` (m/N) of a linear contact; None for another law.
    transfer : complex
        Mount transfer ``T`` from base to ring (1 for a rigid ring).
    contact_stiffness : float
    contact_exponent : float
        1 for the linear law, 1.5 for a Hertzian one.
    """

    tdb: str
    station: str
    actuator: str
    speed: float
    clearance: float
    friction: float
    h_tt: complex
    h_ta: complex
    compliance: complex | None
    transfer: complex
    contact_stiffness: float
    contact_exponent: float

    @classmethod
    def from_machine(cls, machine, watch: str, station: str) -> PlaneModel:
        """Nominal model = the simulated ``machine`` (no model error).

        Parameters
        ----------
        machine : ambcontact.machine.Machine
        watch : str
            Name of the TDB the supervisor watches.
        station : str
            Name of the acting station: an AMB, or ``watch`` itself for a TDB whirl.
        """
        tdb = find_station(machine.tdbs, watch, "--watch", "TDB")
        ambs = {a.name: a for a in machine.ambs}
        if station not in ambs and station != watch:
            choices = ", ".join([*ambs, watch])
            raise ParameterError("--station", station, f"an AMB of the machine or the watched "
                                 f"TDB (a whirl acts at the plane it watches): {choices}")
        omega = machine.speed
        h = synchronous_receptance(machine)
        actuator = "amb" if station in ambs else "tdb"
        h_ta = h(tdb.position, ambs[station].position) if actuator == "amb" else 0j
        linear = tdb.contact_law == "linear"
        return cls(tdb=watch, station=station, actuator=actuator, speed=omega,
                   clearance=tdb.clearance, friction=tdb.friction_coefficient,
                   h_tt=h(tdb.position, tdb.position), h_ta=h_ta,
                   compliance=stator_compliance(tdb, omega) if linear else None,
                   transfer=mount_transfer(tdb, omega), contact_stiffness=tdb.contact_stiffness,
                   contact_exponent=1.0 if linear else 1.5)

    @property
    def q(self) -> complex:
        """``1 + i mu``."""
        return 1.0 + 1j * self.friction


def find_station(stations, name: str, option: str, kind: str):
    """The station called ``name``, or a :class:`ParameterError` naming the choices."""
    for s in stations:
        if s.name == name:
            return s
    names = ", ".join(s.name for s in stations) or f"none (the machine has no {kind})"
    raise ParameterError(option, name, f"the name of one of the machine's {kind}s: {names}")


def mount_transfer(tdb, omega: float) -> complex:
    """Synchronous transfer ``T`` from a TDB's base whirl to its ring (1 for a rigid ring)."""
    if tdb.rigid:
        return 1.0 + 0j
    k, c = tdb.mount_stiffness, tdb.mount_damping
    return (k + 1j * omega * c) / (k - tdb.ring_mass * omega**2 + 1j * omega * c)


def contact(model: PlaneModel, w: complex, base: complex = 0j) -> tuple[float, complex]:
    """Normal force ``f_n`` (N, 0 inside the clearance) and unit normal ``n`` of a steady rub."""
    rel = w - model.transfer * base
    r = abs(rel)
    if r == 0.0:
        return 0.0, 0j
    if r <= model.clearance:
        return 0.0, rel / r
    if model.compliance is None:
        f = model.contact_stiffness * (r - model.clearance) ** model.contact_exponent
        return f, rel / r
    sq = model.compliance * model.q
    f = _largest_root(model.clearance, sq, r)
    return f, rel / (model.clearance + sq * f)


def _largest_root(c_r: float, sq: complex, r: float) -> float:
    """The root ``f > 0`` of ``|c_r + sq f| = r`` (``r > c_r``: exactly one)."""
    a = abs(sq) ** 2
    b = c_r * sq.real
    disc = b * b - a * (c_r**2 - r**2)
    return (-b + math.sqrt(max(disc, 0.0))) / a


def contact_force(model: PlaneModel, w: complex, base: complex = 0j) -> float:
    """Normal contact force (N) from the synchronous displacement ``w`` (m); 0 inside."""
    return contact(model, w, base)[0]


def contact_free_position(model: PlaneModel, w: complex, action: complex = 0j,
                          base: complex = 0j) -> complex:
    """Contact-free position ``w_E`` (m, key frame) at the plane from a steady rub's ``W``.

    ``action`` is the supervisor's own synchronous AMB force (N), ``base``
    its commanded TDB base whirl (m), both key-frame phasors.
    """
    f, n = contact(model, w, base)
    return w + model.h_tt * model.q * f * n - model.h_ta * action


def best_phase_deg(model: PlaneModel, w_e: complex) -> float:
    """Key-frame phase (deg, in [-180, 180)) of the action against ``w_E``."""
    if model.actuator == "amb":
        target = -w_e / model.h_ta
    else:
        target = w_e / model.transfer
    return _wrap(math.degrees(cmath.phase(target)))


def _wrap(deg: float) -> float:
    # the convention of estimator._wrap: [-180, 180)
    return (deg + 180.0) % 360.0 - 180.0
