"""Closed-form synchronous analysis (paper Section 3).

So far: the contact-free orbit (Eq. 4), the rotating-frame transient after
a step of unbalance (Eq. 11) and every steady forward synchronous rub with
a rigid TDB and rigid contact (Eqs 5-10) with its existence limits and
its stability, for the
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
