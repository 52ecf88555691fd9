"""Steady synchronous rub of a whole machine at one TDB, receptance (Keogh-Cole) form.

The paper form (rigid TDB ring, rigid contact) of :mod:`.rub`, with the
disk's ``1 / D`` replaced by the machine's closed-loop synchronous
receptances (Keogh and Cole, *Proc. IMechE C* 217, 2003: the contact
condition written with the rotor's receptance at the contact plane).

**Frame.** ``w = z exp(-i Omega t)``: the rotating frame of the key mark,
the disk theory's; each :class:`~ambcontact.machine.Unbalance` contributes
its own ``exp(i phi_u)``, and the phase of a synchronous AMB force is
measured from the key mark too.

**Receptance.** ``H(z, z')``: forward rotating-frame displacement at ``z``
per unit forward synchronous force at ``z'`` (:func:`synchronous_receptance`).

**Rub.** With the others free, a steady rub at the TDB at ``z_T`` has the
rotor at ``w_C = c_r n`` there (``|n| = 1``) and contact force ``-f_c q n``,
``q = 1 + i mu``, so ``c_r n = w_E - H_TT f_c q n``:

``n (c_r + H_TT q f_c) = w_E``,  ``w_E = sum_u H(z_T, z_u) m_u e_u Omega^2 e^{i phi_u}``

and ``|n| = 1`` makes it the quadratic ``|H_TT q|^2 f_c^2 + 2 c_r Re(H_TT q) f_c
+ c_r^2 - |w_E|^2 = 0``; for the disk (``H_TT = 1 / D``) it is ``|D|^2`` times
the quadratic of :mod:`.rub`.
"""

from __future__ import annotations

import cmath
import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from ..errors import ParameterError
from ..machine import Machine, linear_system
from .rub import wrap_deg


def synchronous_receptance(machine: Machine, speed: float | None = None
                           ) -> Callable[[float, float], complex]:
    """Closed-loop synchronous forward receptance ``H(z, z')`` of ``machine`` (m/N).

    A forward force of complex amplitude ``F`` at ``z'`` (fixed-frame
    ``f_x = Re(F e^{i Omega t})``, ``f_y = Im(F e^{i Omega t})``, i.e.
    real-coordinate amplitudes ``(F, -i F)``) enters the ``q''`` rows of the
    linear system (:func:`ambcontact.machine.linear_system`) as
    ``M^-1 B(z')^T (F, -i F)``; the steady amplitudes solve ``(i Omega I - A)
    X = b``. The displacement at ``z`` is then ``(X_x, X_y) = B(z) X_q`` and
    ``x + i y = [(X_x + i X_y) e^{i Omega t} + conj(X_x - i X_y) e^{-i Omega t}] / 2``,
    so the forward amplitude is ``(X_x + i X_y) / 2``; this is what is
    returned. For an isotropic machine (every one here: both AMB axes alike,
    round rotor) ``X_y = -i X_x``, so it equals ``X_x`` and the backward part
    vanishes: in the rotating frame ``w = z e^{-i Omega t}`` the response is
    the constant ``H(z, z') F``.

    Parameters
    ----------
    machine : Machine
        Rotor and stations; the AMBs close the loop, TDBs and unbalances
        play no part.
    speed : float, optional
        Spin speed ``Omega`` (rad/s); default the machine's running speed.

    Returns
    -------
    callable
        ``H(z, z_prime) -> complex``, axial positions in m.

    Examples
    --------
    For a disk on a spring and damper it is ``1 / (k - m Omega^2 + i c Omega)``:

    >>> from ambcontact.machine import AMBStation, Machine, RigidDiskRotor
    >>> disk = Machine(rotor=RigidDiskRotor(mass=2.0), speed=1.0,
    ...                ambs=(AMBStation.equivalent("amb", 0.0, stiffness=3.0, damping=1.0),))
    >>> h = synchronous_receptance(disk)
    >>> complex(round(h(0.0, 0.0).real, 12), round(h(0.0, 0.0).imag, 12))
    (0.5-0.5j)
    """
    omega = machine.speed if speed is None else float(speed)
    n = len(machine.rotor.dofs)
    columns: dict[float, np.ndarray] = {}

    def receptance(z: float, z_prime: float) -> complex:
        if z_prime not in columns:
            columns[z_prime] = synchronous_state(machine, [(z_prime, 1.0)], omega)[:n]
        x = machine.rotor.displacement_map(z) @ columns[z_prime]
        return complex((x[0] + 1j * x[1]) / 2.0)

    return receptance


def synchronous_state(machine: Machine, forces: list[tuple[float, complex]],
                      speed: float | None = None) -> np.ndarray:
    """Steady complex amplitudes ``X`` of every state of the linear machine under forward forces.

    ``forces`` lists ``(z, F)``: a forward synchronous force of complex
    amplitude ``F`` at axial position ``z`` (as in
    :func:`synchronous_receptance`). Each state of
    :func:`~ambcontact.machine.linear_system` moves as ``Re(X e^{i Omega t})``;
    on an isotropic machine the pair of an ``x`` state and its ``y`` twin is
    then ``X_x e^{i Omega t}``, so ``X_x`` is that pair's constant value in
    the rotating frame ``w = z e^{-i Omega t}``.
    """
    omega = machine.speed if speed is None else float(speed)
    system = linear_system(machine, omega)
    a, n = system.matrix, system.n_coordinates
    rotor = machine.rotor
    b = np.zeros(a.shape[0], dtype=complex)
    for z, f in forces:
        b[n:2 * n] += np.linalg.solve(rotor.mass_matrix(),
                                      rotor.displacement_map(z).T @ np.array([1.0, -1j])) * f
    return np.linalg.solve(1j * omega * np.eye(a.shape[0]) - a, b)


def unbalance_response(machine: Machine, position: float, speed: float | None = None,
                       receptance: Callable[[float, float], complex] | None = None) -> complex:
    """Contact-free rotating-frame position ``w_E`` of the rotor at ``position`` (m).

    ``w_E = sum_u H(z, z_u) U_u Omega^2 e^{i phi_u}``, ``U_u`` each
    :class:`~ambcontact.machine.Unbalance`'s ``magnitude`` (kg m) and
    ``phi_u`` its phase; the frame is ``w = z e^{-i Omega t}``.

    Examples
    --------
    >>> from ambcontact.presets import machine
    >>> round(abs(unbalance_response(machine("rigid-body"), 0.04)) * 1e6, 2)     # um
    3.49
    """
    omega = machine.speed if speed is None else float(speed)
    h = synchronous_receptance(machine, omega) if receptance is None else receptance
    return sum((h(position, u.position) * u.magnitude * omega**2
                * cmath.exp(1j * math.radians(u.phase_deg)) for u in machine.unbalances),
               0j)


@dataclass(frozen=True)
class MachineRubBranch:
    """One steady forward synchronous rub of a machine at one TDB (others free).

    Attributes
    ----------
    tdb : str
        Name of the TDB in contact.
    contact_force : float
        Normal contact force ``f_c`` (N), positive.
    psi_deg : float
        Rub angle ``psi = -arg(n)`` (deg) of the contact normal, as in
        :class:`~ambcontact.theory.rub.RubBranch` (``w_C = c_r e^{-i psi}``).
    angle_deg : float
        Rotating-frame angle ``arg(w_C)`` of the rotor at the TDB plane (deg).
    driving_force : float
        ``c_r / |H_TT|`` (N), the disk's ``f_s = f_u c_r / r_E = |Z|``.
    rotor_position : complex
        Rotating-frame position of the rotor at the TDB plane (m): ``w_C = c_r
        n`` in the paper form, ``w_E - H_TT q f_c n`` in the hardware form.
    normal : complex
        The unit contact normal ``n`` (the contact force on the rotor is
        ``-f_c q n``).
    form : str
        ``"paper"`` or ``"hardware"`` (:data:`FORMS`).

    Stability: :func:`~ambcontact.theory.machine_rub_stability.steady_rub`
    (the Jacobian of the transient's rotating-frame equations at the rub).
    """

    tdb: str
    contact_force: float
    psi_deg: float
    angle_deg: float
    driving_force: float
    rotor_position: complex
    normal: complex = 1.0 + 0j
    form: str = "paper"


#: The forms of the machine rub theory: the paper's, and one with the TDB's own compliance.
FORMS = {
    "paper": "rigid TDB ring, rigid contact",
    "hardware": "each TDB ring on its mount, and the linear contact's compliance, at every "
                "plane in contact",
}


def stator_compliance(station, omega: float, form: str = "hardware") -> complex:
    """What a TDB in contact adds to the rotor's receptance at its plane (m/N).

    Per unit of ``q f_c n`` (the contact force on the ring, ``q = 1 + i
    mu``), so that it adds to ``H_TT``. The hardware form: the ring on its
    mount moves by ``H_B q f_c n``, ``H_B = 1 / (k_B - m_B Omega^2 + i c_B
    Omega)`` (0 for a rigid ring), and the rotor sits ``f_c / k_c`` past the
    clearance along ``n`` (a linear contact; a steady rub has no penetration
    rate, so the contact damping plays no part): ``H_B + 1 / (k_c q)``. 0 in
    the paper form. A Hertzian law is not linear in the force: refused.
    """
    if form == "paper":
        return 0j
    if form != "hardware":
        raise ParameterError("form", form, "one of " + ", ".join(FORMS))
    if station.contact_law != "linear":
        raise ParameterError(f"tdb {station.name!r} contact_law", station.contact_law,
                             "linear for the hardware form (a Hertzian contact's compliance "
                             "depends on the force; use the paper form)")
    ring = 0j if station.rigid else 1.0 / (station.mount_stiffness
                                           - station.ring_mass * omega**2
                                           + 1j * omega * station.mount_damping)
    q = 1.0 + 1j * station.friction_coefficient
    return ring + 1.0 / (station.contact_stiffness * q)


def _station(stations, name: str, kind: str):
    for s in stations:
        if s.name == name:
            return s
    raise ParameterError(kind, name, "one of " + ", ".join(repr(s.name) for s in stations))


def _closest_approach(c_r: float, h_q: complex) -> float:
    """``min over f >= 0 of |c_r + h_q f|`` (m): the smallest ``|w_E|`` with a rub."""
    return c_r * abs(h_q.imag) / abs(h_q) if h_q.real < 0.0 else c_r


def _roots(c_r: float, h_q: complex, r_e: float) -> list[float]:
    """Positive roots ``f_c`` of ``|c_r + h_q f_c| = r_e``, largest first."""
    a = abs(h_q) ** 2
    b = c_r * h_q.real
    c = c_r**2 - r_e**2
    disc = b * b - a * c
    if disc < 0.0 or r_e <= 0.0:
        return []
    roots = {(-b + math.sqrt(disc)) / a, (-b - math.sqrt(disc)) / a}
    return sorted((r for r in roots if r > 0.0), reverse=True)


def _contact_receptance(station, h: Callable[[float, float], complex],
                        omega: float, form: str) -> complex:
    """``(H_TT + stator compliance) q`` at a TDB in contact: what multiplies ``f_c n``."""
    h_tt = h(station.position, station.position)
    return (h_tt + stator_compliance(station, omega, form)) * (
        1.0 + 1j * station.friction_coefficient)


def machine_rub_branches(machine: Machine, tdb: str, speed: float | None = None,
                         form: str = "paper") -> list[MachineRubBranch]:
    """Every steady synchronous rub at TDB ``tdb`` (others free), largest force first.

    Paper form: the TDB ring rigid and centred, rigid contact, friction
    ``mu`` the station's ``friction_coefficient``. The roots ``f_c > 0`` of
    ``|c_r + H_TT q f_c| = |w_E|`` (module docstring), each with
    ``n = w_E / (c_r + H_TT q f_c)``. The hardware form replaces ``H_TT``
    by ``H_TT + H_B + 1/k_c`` (:func:`stator_compliance`).

    Parameters
    ----------
    machine : Machine
    tdb : str
        Name of the TDB station in contact.
    speed : float, optional
        Spin speed (rad/s); default the machine's running speed. The
        unbalance forces scale with its square.
    form : str
        ``"paper"`` (default) or ``"hardware"``.

    Examples
    --------
    The paper's disk (:func:`~ambcontact.theory.rub.rub_branches` with a
    linear AMB gives the same):

    >>> from ambcontact.machine import AMBStation, Machine, RigidDiskRotor, TDBStation, Unbalance
    >>> m, wn, xi, om = 4.25, 638.0, 0.086, 1000.0
    >>> disk = Machine(rotor=RigidDiskRotor(mass=m), speed=om,
    ...                ambs=(AMBStation.equivalent("amb", 0.0, m * wn**2, 2 * xi * wn * m),),
    ...                tdbs=(TDBStation(name="tdb", clearance=0.4e-3, friction_coefficient=0.05),),
    ...                unbalances=(Unbalance(magnitude=425.0 / om**2),))
    >>> [(round(b.contact_force, 1), round(b.angle_deg, 1))
    ...  for b in machine_rub_branches(disk, "tdb")]
    [(1348.8, -36.7), (643.6, -149.0)]
    """
    station = _station(machine.tdbs, tdb, "tdb")
    omega = machine.speed if speed is None else float(speed)
    h = synchronous_receptance(machine, omega)
    w_e = unbalance_response(machine, station.position, omega, h)
    h_tt = h(station.position, station.position)
    c_r = station.clearance
    q = 1.0 + 1j * station.friction_coefficient
    h_q = _contact_receptance(station, h, omega, form)
    out = []
    for fc in _roots(c_r, h_q, abs(w_e)):
        n = w_e / (c_r + h_q * fc)
        w_c = c_r * n if form == "paper" else w_e - h_tt * q * fc * n
        out.append(MachineRubBranch(
            tdb=tdb, contact_force=fc, psi_deg=wrap_deg(-math.degrees(cmath.phase(n))),
            angle_deg=wrap_deg(math.degrees(cmath.phase(w_c))),
            driving_force=c_r / abs(h_tt), rotor_position=w_c, normal=complex(n), form=form))
    return out


def machine_rub_min_response(machine: Machine, tdb: str, speed: float | None = None,
                             form: str = "paper") -> float:
    """Smallest contact-free ``|w_E|`` at TDB ``tdb`` for which a steady rub exists there (m).

    ``min over f >= 0 of |c_r + H_TT q f|``: ``c_r |Im(H_TT q)| / |H_TT q|`` if
    ``Re(H_TT q) < 0`` (the ray heads towards the centre), else ``c_r``. Times
    ``|D|`` it is the disk's :func:`~ambcontact.theory.rub.rub_min_unbalance`.
    The hardware form replaces ``H_TT`` by ``H_TT + H_B + 1/k_c``
    (:func:`stator_compliance`).

    Examples
    --------
    >>> from ambcontact.presets import machine
    >>> round(machine_rub_min_response(machine("rigid-body"), "nde-tdb") * 1e3, 4)   # mm
    0.0663
    """
    station = _station(machine.tdbs, tdb, "tdb")
    omega = machine.speed if speed is None else float(speed)
    h = synchronous_receptance(machine, omega)
    return _closest_approach(station.clearance,
                             _contact_receptance(station, h, omega, form))


def machine_amb_recovery_min_force(machine: Machine, tdb: str, amb: str, phase_deg: float,
                                   speed: float | None = None,
                                   form: str = "paper") -> float | None:
    """Smallest synchronous force at AMB ``amb`` that leaves no steady rub at ``tdb`` (N).

    The force ``A e^{i(Omega t + phi)}`` at the actuator plane moves the
    contact-free position at the TDB to ``w_eff = w_E + H(z_T, z_amb) A e^{i phi}``,
    and no rub remains exactly when ``|w_eff| < machine_rub_min_response`` (the
    disc picture of :mod:`.recovery`). ``phase_deg`` is measured from the
    key mark (from the unbalance force when that is at phase 0). Returns 0
    when no rub exists anyway and None where no amplitude works (the ray
    misses the disc); otherwise the amplitude where the ray enters the disc
    (an infimum, as in :func:`~ambcontact.theory.recovery.amb_recovery_min_force`).
    ``form``: the disc's radius in that form (:func:`machine_rub_min_response`).

    Examples
    --------
    >>> from ambcontact.machine import AMBStation, Machine, RigidDiskRotor, TDBStation, Unbalance
    >>> m, wn, xi, om = 4.25, 638.0, 0.086, 1000.0
    >>> disk = Machine(rotor=RigidDiskRotor(mass=m), speed=om,
    ...                ambs=(AMBStation.equivalent("amb", 0.0, m * wn**2, 2 * xi * wn * m),),
    ...                tdbs=(TDBStation(name="tdb", clearance=0.4e-3, friction_coefficient=0.05),),
    ...                unbalances=(Unbalance(magnitude=425.0 / om**2),))
    >>> round(machine_amb_recovery_min_force(disk, "tdb", "amb", 180.0), 1)
    188.3
    """
    station = _station(machine.tdbs, tdb, "tdb")
    actuator = _station(machine.ambs, amb, "amb")
    omega = machine.speed if speed is None else float(speed)
    h = synchronous_receptance(machine, omega)
    w_e = unbalance_response(machine, station.position, omega, h)
    r_min = _closest_approach(station.clearance,
                              _contact_receptance(station, h, omega, form))
    if abs(w_e) < r_min:
        return 0.0
    g = h(station.position, actuator.position) * cmath.exp(1j * math.radians(phase_deg))
    # |w_e + A g|^2 = r_min^2
    b = (w_e * g.conjugate()).real
    disc = b * b - abs(g) ** 2 * (abs(w_e) ** 2 - r_min**2)
    if abs(g) == 0.0 or disc < 0.0 or -b - math.sqrt(disc) <= 0.0:
        return None
    return (-b - math.sqrt(disc)) / abs(g) ** 2

