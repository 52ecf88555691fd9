"""Closed-form synchronous analysis (paper Section 3).

So far: the contact-free orbit (Eq. 4), the rotating-frame transient after
a step of unbalance (Eq. 11) and every steady forward synchronous rub with
a rigid TDB and rigid contact (Eqs 5-10) with its existence limits and
its stability, and the synchronous AMB forces and TDB whirls that leave no
steady rub (paper section 4), for the
linearised AMB (``wn``, ``xi``;
a nonlinear AMB is represented by its linearisation at the centre, which
its calibration makes equal to ``wn``, ``xi``).

Convention: ``w = z exp(-i(Omega t + phi_u))``, so the unbalance force is
real and positive in the rotating frame.
"""

from __future__ import annotations

import cmath
import math
from dataclasses import dataclass

import numpy as np

from .model import System


def _dynamic_stiffness(system: System) -> complex:
    """``m (wn^2 - Omega^2 + 2 i xi wn Omega)``: synchronous AMB dynamic stiffness (N/m)."""
    m = system.rotor.mass
    wn, xi = system.amb.natural_frequency, system.amb.damping_ratio
    om = system.rotor.speed
    return m * (wn**2 - om**2 + 2j * xi * wn * om)


def contact_free_orbit(system: System) -> complex:
    """Steady contact-free rotating-frame position ``w_E = r_E exp(-i phi)`` (m), Eq. (4).

    Examples
    --------
    >>> from ambcontact.model import System
    >>> round(abs(contact_free_orbit(System())) * 1e3, 3)
    0.166
    """
    return system.rotor.unbalance_force / _dynamic_stiffness(system)


def step_response_rotating(system: System, t: np.ndarray) -> np.ndarray:
    """Rotating-frame response ``w_R(t)`` to a step of unbalance at ``t = 0`` from rest, Eq. (11).

    The paper prints Eq. (11) with ``1 - exp(-xi wn t)(...)``; with that
    sign ``w_R(0) = 2 w_E``, not 0. Solving Eq. (3) from rest gives
    ``1 + exp(-xi wn t)(...)`` with the same bracket, which is what this
    function returns (and what the simulation reproduces).

    Parameters
    ----------
    system : System
        Rotor and (linearised) AMB; the TDB plays no part (no contact).
    t : ndarray
        Times after the step (s).
    """
    wn, xi = system.amb.natural_frequency, system.amb.damping_ratio
    om = system.rotor.speed
    wd = wn * np.sqrt(1.0 - xi**2)
    t = np.asarray(t, dtype=float)
    a = (-xi * wn - 1j * (om + wd)) / (2j * wd) * np.exp(-1j * (om - wd) * t)
    b = (-xi * wn - 1j * (om - wd)) / (2j * wd) * np.exp(-1j * (om + wd) * t)
    return contact_free_orbit(system) * (1.0 + np.exp(-xi * wn * t) * (a - b))


@dataclass(frozen=True)
class RubBranch:
    """One steady forward synchronous rub (rigid TDB, rigid contact; paper Eqs 5-10).

    Attributes
    ----------
    contact_force : float
        Normal contact force ``f_c`` (N), positive.
    psi_deg : float
        The paper's rub angle ``psi`` (deg): ``w_C = c_r exp(-i psi)``.
    angle_deg : float
        Our rotating-frame angle of the contact point, ``arg(w_C) = -psi`` (deg).
    driving_force : float
        Resultant synchronous driving force ``f_s = f_u c_r / r_E`` (N).
    stable : bool
        Whether the rub is an attractor of the rotor sliding on the
        clearance circle (see :func:`rub_stiffness`).
    """

    contact_force: float
    psi_deg: float
    angle_deg: float
    driving_force: float
    stable: bool


def _rub_quadratic(system: System) -> tuple[complex, complex]:
    """``Z = D c_r`` and ``q = 1 + i mu``: a rub satisfies ``f_u e^{i psi} = Z + f_c q``."""
    z = _dynamic_stiffness(system) * system.tdb.clearance
    q = 1.0 + 1j * system.contact.friction_coefficient
    return z, q


def rub_branches(system: System) -> list[RubBranch]:
    """Every steady forward synchronous rub, in closed form, largest contact force first.

    Eq. (5) gives ``f_c (1 + i mu) = f_u e^{i psi} - D c_r`` with
    ``D = m (wn^2 - Omega^2 + 2 i xi wn Omega)``. With ``f_c`` real (Eq. 8)
    the point ``Z + f_c q`` (``Z = D c_r``, ``q = 1 + i mu``) must lie on the
    circle of radius ``f_u``: a quadratic in ``f_c``,
    ``|q|^2 f_c^2 + 2 Re(Z conj q) f_c + |Z|^2 - f_u^2 = 0``, whose positive
    roots (Eq. 9) are the branches; ``psi = arg(Z + f_c q)``.

    Examples
    --------
    >>> from ambcontact.model import System
    >>> [round(b.contact_force) for b in rub_branches(System())]
    [1349, 644]
    """
    z, q = _rub_quadratic(system)
    fu = system.rotor.unbalance_force
    a = abs(q) ** 2
    b = (z * q.conjugate()).real
    c = abs(z) ** 2 - fu**2
    disc = b * b - a * c
    if disc < 0.0 or fu == 0.0:
        return []
    roots = {(-b + math.sqrt(disc)) / a, (-b - math.sqrt(disc)) / a}
    branches = []
    for fc in sorted(roots, reverse=True):
        if fc <= 0.0:
            continue
        psi = math.degrees(cmath.phase(z + fc * q))  # in (-180, 180]
        angle = 180.0 if psi == 180.0 else -psi  # arg(w_C), kept in (-180, 180]
        branches.append(RubBranch(contact_force=fc, psi_deg=psi, angle_deg=angle,
                                  driving_force=abs(z),
                                  stable=rub_stiffness(system, angle) > 0.0))
    return branches


def rub_stiffness(system: System, angle_deg: float) -> float:
    """Angular stiffness of the sliding rotor about a rub at ``arg(w) = angle_deg`` (1/s^2).

    With a rigid TDB and rigid contact the rotor keeps ``w = c_r e^{i theta}``
    and Eq. (3) splits along the normal (which gives ``f_c``) and the
    tangent. Eliminating ``f_c`` (friction ``-mu f_c`` along the tangent,
    the slip being positive) leaves

    ``theta'' + (2 xi wn + 2 mu Omega) theta' + mu theta'^2
    = -F (sin theta + mu cos theta) + mu Re K - Im K``

    with ``F = f_u / (m c_r)`` and ``K = wn^2 - Omega^2 + 2 i xi wn Omega``,
    whose equilibria are the branches of :func:`rub_branches`. Its damping
    ``2 xi wn + 2 mu Omega`` is positive, so a branch is an attractor
    exactly when the linearised stiffness ``F (cos theta - mu sin theta)``
    is positive.
    """
    f = system.rotor.unbalance_force / (system.rotor.mass * system.tdb.clearance)
    mu = system.contact.friction_coefficient
    theta = math.radians(angle_deg)
    return f * (math.cos(theta) - mu * math.sin(theta))


def rub_position(system: System, branch: RubBranch) -> complex:
    """Rotating-frame rotor position ``w_C = c_r exp(-i psi)`` of a branch (m)."""
    return system.tdb.clearance * cmath.exp(-1j * math.radians(branch.psi_deg))


def contact_free_max_unbalance(system: System) -> float:
    """Largest unbalance with a contact-free orbit inside the clearance, ``|D| c_r`` (N)."""
    return abs(_rub_quadratic(system)[0])


def rub_min_unbalance(system: System) -> float:
    """Smallest unbalance for which a steady rub exists (N).

    Two branches appear together where the quadratic's discriminant
    vanishes, ``f_u = |Im(Z conj q)| / |q|``, if its roots are positive
    there (``Re(Z conj q) < 0``, typically above the AMB resonance);
    otherwise a rub needs ``f_u > |Z|`` (no contact-free orbit left).
    """
    z, q = _rub_quadratic(system)
    zq = z * q.conjugate()
    if zq.real < 0.0:
        return abs(zq.imag) / abs(q)
    return abs(z)


# --- recovery: synchronous inputs that leave no steady rub --------------------------------
#
# In the rotating frame a synchronous AMB force A e^{i(Omega t + phi_u + phi)} is the
# constant A e^{i phi}, and a synchronous TDB whirl a e^{i(Omega t + phi_u + phi)} puts the
# (rigid) TDB centre at the constant b = a e^{i phi}. Either way the rub equation keeps the
# form of rub_branches with the unbalance f_u replaced by an effective force
#   f_eff = f_u + A e^{i phi}          (AMB force)
#   f_eff = f_u - D b                  (TDB whirl; the contact circle is centred on b)
# so no steady rub remains exactly when |f_eff| < rub_min_unbalance: a disc in the
# AMB-force plane centred on -f_u, and a disc in the TDB-centre plane centred on the
# contact-free orbit w_E = f_u / D, of radius rub_min_unbalance / |D|.


def _effective_unbalance_limit(system: System) -> float:
    """The unbalance below which no rub exists, at this speed (N)."""
    return rub_min_unbalance(system.replace(rotor=system.rotor.replace(unbalance_force=1.0)))


def amb_force_recovers(system: System, amplitude: float, phase_deg: float) -> bool:
    """Whether a synchronous AMB force (phase from the unbalance force) leaves no steady rub."""
    f_eff = system.rotor.unbalance_force + amplitude * cmath.exp(1j * math.radians(phase_deg))
    return abs(f_eff) < _effective_unbalance_limit(system)


def amb_recovery_min_force(system: System, phase_deg: float) -> float | None:
    """Smallest synchronous AMB force at ``phase_deg`` that leaves no steady rub (N).

    None where no amplitude does (the line of that phase misses the disc).

    Examples
    --------
    >>> from ambcontact.model import LinearAMB, System
    >>> round(amb_recovery_min_force(System(amb=LinearAMB()), 180.0), 1)
    188.3
    """
    fu = system.rotor.unbalance_force
    f_min = _effective_unbalance_limit(system)
    if fu < f_min:
        return 0.0
    c = math.cos(math.radians(phase_deg))
    disc = f_min**2 - fu**2 * (1.0 - c * c)
    if disc < 0.0 or -fu * c - math.sqrt(disc) <= 0.0:
        return None
    return -fu * c - math.sqrt(disc)


def tdb_whirl_recovers(system: System, radius: float, phase_deg: float) -> bool:
    """Whether a synchronous TDB whirl (phase from the unbalance force) leaves no steady rub."""
    b = radius * cmath.exp(1j * math.radians(phase_deg))
    f_eff = system.rotor.unbalance_force - _dynamic_stiffness(system) * b
    return abs(f_eff) < _effective_unbalance_limit(system)


def tdb_recovery_phase_window(system: System, radius: float) -> list[list[float]]:
    """Phases (deg, from the unbalance force) at which a TDB whirl of ``radius`` ends the rub.

    Returns ``[]`` or one interval ``[from, to]`` in (-180, 180], read
    counter-clockwise (``from > to`` when it wraps through 180), or
    ``[[-180, 180]]`` when every phase works.

    Examples
    --------
    >>> from ambcontact.model import LinearAMB, System
    >>> [[round(a, 1), round(b, 1)] for a, b in tdb_recovery_phase_window(
    ...     System(amb=LinearAMB()), 0.1e-3)]
    [[161.4, -140.4]]
    """
    w_e = contact_free_orbit(system)
    rho = _effective_unbalance_limit(system) / abs(_dynamic_stiffness(system))
    r_e = abs(w_e)
    if radius == 0.0 or r_e == 0.0:
        return [[-180.0, 180.0]] if r_e < rho else []
    cos_half = (radius**2 + r_e**2 - rho**2) / (2.0 * radius * r_e)
    if cos_half >= 1.0:
        return []
    if cos_half <= -1.0:
        return [[-180.0, 180.0]]
    centre = math.degrees(cmath.phase(w_e))
    half = math.degrees(math.acos(cos_half))
    return [[_wrap_deg(centre - half), _wrap_deg(centre + half)]]


def _wrap_deg(angle: float) -> float:
    """``angle`` in (-180, 180]."""
    a = math.fmod(angle + 180.0, 360.0)
    a = a + 360.0 if a <= 0.0 else a
    return a - 180.0


def summary(system: System, phases_deg=(180.0, 150.0, -150.0),
            tdb_radius: float = 0.1e-3) -> dict:
    """Every closed-form number of ``system`` as a JSON-ready dict.

    Lengths in mm, angles in degrees, phases of inputs from the unbalance
    force; the rub model is the paper's (rigid TDB, rigid contact).

    Examples
    --------
    >>> from ambcontact.model import LinearAMB, System
    >>> s = summary(System(amb=LinearAMB()))
    >>> [b["stable"] for b in s["rub_branches"]]
    [True, False]
    """
    w_e = contact_free_orbit(system)
    angle = math.degrees(cmath.phase(w_e))
    return {
        "model": "rigid TDB, rigid contact, linearised AMB (paper Eqs 4-10)",
        "contact_free": {"radius_mm": abs(w_e) * 1e3, "angle_deg": angle,
                         "phase_deg": -angle, "exists": abs(w_e) < system.tdb.clearance},
        "rub_branches": [{"contact_force_N": b.contact_force, "psi_deg": b.psi_deg,
                          "angle_deg": b.angle_deg, "driving_force_N": b.driving_force,
                          "stable": b.stable} for b in rub_branches(system)],
        "rub_min_unbalance_N": rub_min_unbalance(system),
        "contact_free_max_unbalance_N": contact_free_max_unbalance(system),
        "amb_recovery_min_force_N": {f"{p:g}": amb_recovery_min_force(system, p)
                                     for p in phases_deg},
        "tdb_radius_mm": tdb_radius * 1e3,
        "tdb_recovery_phase_window_deg": tdb_recovery_phase_window(system, tdb_radius),
        "conventions": {"angle": "arg(w) in (-180, 180], w = z exp(-i(Omega t + phi_u))",
                        "phase_deg": "the paper's phi: w_E = r_E exp(-i phi)",
                        "psi_deg": "the paper's psi: w_C = c_r exp(-i psi)",
                        "input_phases": "measured from the unbalance force"},
    }
