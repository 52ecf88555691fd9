"""Steady forward synchronous rub in closed form: every branch, existence and stability.

Two forms of the same condition:

* ``"paper"``: rigid TDB and rigid contact (paper Eqs 5-10);
* ``"hardware"``: the system's resiliently mounted TDB (``mB, kB, cB``;
  rigid if ``tdb.rigid``) and its linear contact stiffness (receptance
  form).

In the rotating frame of the key mark (``w = z exp(-i Omega t)``) a steady
rub has a constant contact normal ``n`` and contact force ``-f_c (1 + i mu) n``
on the rotor, and the unbalance force is ``f_u = |f_u| exp(i phi_u)``
(:func:`~ambcontact.theory.orbit.unbalance_phasor`). With ``D`` the AMB
dynamic stiffness (:func:`~ambcontact.theory.orbit.dynamic_stiffness`),
``D_B = kB - mB Omega^2 + i Omega cB`` that of the TDB on its mount and
``q = 1 + i mu``, the rotor ``D w = f_u - f_c q n``, the TDB
``D_B w_B = f_c q n`` and the contact ``w - w_B = (c_r + f_c / k_c) n``
combine into

``n (Z + f_c Q) = f_u``,  ``Z = D c_r``,  ``Q = q + D q / D_B + D / k_c``

(``Q = q`` in the paper form). ``|n| = 1`` makes it a quadratic in ``f_c``
whose positive roots are all the branches.
"""

from __future__ import annotations

import cmath
import math
from dataclasses import dataclass

import numpy as np

from ..engine.model import System
from ..errors import ParameterError
from .orbit import dynamic_stiffness, unbalance_phasor

FORMS = ("paper", "hardware")


@dataclass(frozen=True)
class RubModel:
    """Coefficients of the rub condition ``n (Z + f_c Q) = f_eff``.

    ``tdb_transfer`` is the TDB-centre displacement per unit base
    displacement at synchronous frequency (1 for a rigid TDB).
    """

    form: str
    z: complex
    q: complex
    tdb_transfer: complex
    d: complex
    d_tdb: complex | None


def rub_model(system: System, form: str = "paper") -> RubModel:
    """The rub coefficients of ``system`` in the given form (see the module docstring)."""
    if form not in FORMS:
        raise ParameterError("form", form, "one of 'paper', 'hardware'")
    d = dynamic_stiffness(system)
    q = 1.0 + 1j * system.contact.friction_coefficient
    z = d * system.tdb.clearance
    if form == "paper":
        return RubModel(form, z, q, 1.0 + 0j, d, None)
    if system.contact.law != "linear":
        raise ParameterError("contact.law", system.contact.law,
                             "'linear' for the hardware form of the rub theory")
    big_q = q + d / system.contact.stiffness
    if system.tdb.rigid:
        return RubModel(form, z, big_q, 1.0 + 0j, d, None)
    tdb, om = system.tdb, system.rotor.speed
    d_tdb = tdb.mount_stiffness - tdb.mass * om**2 + 1j * om * tdb.mount_damping
    transfer = (tdb.mount_stiffness + 1j * om * tdb.mount_damping) / d_tdb
    return RubModel(form, z, big_q + d * q / d_tdb, transfer, d, d_tdb)


@dataclass(frozen=True)
class RubBranch:
    """One steady forward synchronous rub.

    Attributes
    ----------
    contact_force : float
        Normal contact force ``f_c`` (N), positive.
    psi_deg : float
        The paper's rub angle ``psi`` (deg), of the contact normal:
        ``n = exp(-i psi)`` (``w_C = c_r exp(-i psi)`` in the paper form).
    angle_deg : float
        Our rotating-frame angle of the rotor, ``arg(w)`` (deg).
    driving_force : float
        Resultant synchronous driving force ``f_s = f_u c_r / r_E`` (N).
    stable : bool
        Whether the rub is an attractor.
    rotor_position, tdb_position : complex
        Rotating-frame positions of the rotor and TDB centres (m).
    """

    contact_force: float
    psi_deg: float
    angle_deg: float
    driving_force: float
    stable: bool
    rotor_position: complex
    tdb_position: complex


def _roots(model: RubModel, f_eff: float) -> list[float]:
    """Positive roots ``f_c`` of ``|Z + f_c Q| = f_eff``, largest first."""
    a = abs(model.q) ** 2
    b = (model.z * model.q.conjugate()).real
    c = abs(model.z) ** 2 - f_eff**2
    disc = b * b - a * c
    if disc < 0.0 or f_eff <= 0.0:
        return []
    roots = {(-b + math.sqrt(disc)) / a, (-b - math.sqrt(disc)) / a}
    return sorted((r for r in roots if r > 0.0), reverse=True)


def _positions(system: System, model: RubModel, fc: float, n: complex
               ) -> tuple[complex, complex]:
    """Rotor and TDB centres of a rub with force ``fc`` and normal ``n``."""
    if model.form == "paper":
        return system.tdb.clearance * n, 0j
    w_b = 0j if model.d_tdb is None else fc * (1.0 + 1j * system.contact.friction_coefficient) \
        * n / model.d_tdb
    return w_b + (system.tdb.clearance + fc / system.contact.stiffness) * n, w_b


def rub_branches(system: System, form: str = "paper") -> list[RubBranch]:
    """Every steady forward synchronous rub in closed form, largest contact force first.

    Examples
    --------
    >>> from ambcontact.engine.model import System
    >>> [round(b.contact_force) for b in rub_branches(System())]
    [1349, 644]
    >>> [round(b.contact_force, 1) for b in rub_branches(System(), form="hardware")]
    [1400.8, 678.3]
    """
    model = rub_model(system, form)
    fu = unbalance_phasor(system)
    branches = []
    for fc in _roots(model, abs(fu)):
        n = fu / (model.z + fc * model.q)
        w, w_b = _positions(system, model, fc, n)
        psi = -math.degrees(cmath.phase(n))
        branches.append(RubBranch(
            contact_force=fc, psi_deg=wrap_deg(psi), angle_deg=wrap_deg(
                math.degrees(cmath.phase(w))),
            driving_force=abs(model.z),
            stable=_is_stable(system, model, fc, n, w, w_b),
            rotor_position=w, tdb_position=w_b))
    return branches


def rub_position(system: System, branch: RubBranch) -> complex:
    """Rotating-frame rotor position of a branch (m)."""
    return branch.rotor_position


def contact_free_max_unbalance(system: System) -> float:
    """Largest unbalance with a contact-free orbit inside the clearance, ``|D| c_r`` (N)."""
    return abs(dynamic_stiffness(system)) * system.tdb.clearance


def rub_threshold(model: RubModel) -> float:
    """The effective synchronous force below which no rub exists (N).

    Two branches appear together where the quadratic's discriminant
    vanishes, ``|f| = |Im(Z conj Q)| / |Q|``, if its roots are positive
    there (``Re(Z conj Q) < 0``, typically above the AMB resonance);
    otherwise a rub needs ``|f| > |Z|`` (no contact-free orbit left).
    """
    zq = model.z * model.q.conjugate()
    return abs(zq.imag) / abs(model.q) if zq.real < 0.0 else abs(model.z)


def rub_min_unbalance(system: System, form: str = "paper") -> float:
    """Smallest unbalance for which a steady rub exists (N)."""
    return rub_threshold(rub_model(system, form))


def rub_stiffness(system: System, angle_deg: float) -> float:
    """Angular stiffness of the sliding rotor about a paper-form rub at ``arg(w)`` (1/s^2).

    With a rigid TDB and rigid contact the rotor keeps ``w = c_r e^{i (theta +
    phi_u)}``, ``theta`` its angle from the unbalance force (``angle_deg`` is
    from the key mark), and Eq. (3) splits along the normal (which gives
    ``f_c``) and the tangent. Eliminating ``f_c`` (friction ``-mu f_c`` along the tangent,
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
    theta = math.radians(angle_deg - system.rotor.unbalance_phase_deg)
    return f * (math.cos(theta) - mu * math.sin(theta))


def _is_stable(system: System, model: RubModel, fc: float, n: complex, w: complex,
               w_b: complex) -> bool:
    if model.form == "paper":
        return rub_stiffness(system, math.degrees(cmath.phase(n))) > 0.0
    return bool(np.max(rotating_eigenvalues(system, w, w_b).real) < 0.0)


def _rotating_rhs(system: System, x: np.ndarray) -> np.ndarray:
    """Rotating-frame equations of motion in contact (linear AMB, linear contact).

    State ``[u, v, du, dv]`` of the rotor, then ``[uB, vB, duB, dvB]`` of
    the TDB unless it is rigid. Friction opposes a positive slip (the
    rotor surface speed dominates the whirl), as in a forward rub.
    """
    rotor, tdb, contact = system.rotor, system.tdb, system.contact
    om, m = rotor.speed, rotor.mass
    wn, xi = system.amb.natural_frequency, system.amb.damping_ratio
    w, wd = complex(x[0], x[1]), complex(x[2], x[3])
    w_b, wd_b = (complex(x[4], x[5]), complex(x[6], x[7])) if x.size > 4 else (0j, 0j)
    d = w - w_b
    n = d / abs(d)
    delta = abs(d) - tdb.clearance
    rate = (n.conjugate() * (wd - wd_b)).real
    fn = max(contact.stiffness * delta + contact.damping * rate, 0.0)
    force = -fn * (1.0 + 1j * contact.friction_coefficient) * n
    amb = -m * wn**2 * w - 2.0 * xi * wn * m * (wd + 1j * om * w)
    wdd = -2j * om * wd + om**2 * w + (amb + unbalance_phasor(system) + force) / m
    out = [wd.real, wd.imag, wdd.real, wdd.imag]
    if x.size > 4:
        mount = -tdb.mount_stiffness * w_b - tdb.mount_damping * (wd_b + 1j * om * w_b)
        wdd_b = -2j * om * wd_b + om**2 * w_b + (mount - force) / tdb.mass
        out += [wd_b.real, wd_b.imag, wdd_b.real, wdd_b.imag]
    return np.array(out)


def rotating_eigenvalues(system: System, w: complex, w_b: complex = 0j) -> np.ndarray:
    """Eigenvalues (1/s) of the rotating-frame dynamics linearised about a steady rub.

    The Jacobian comes from central differences of the equations of motion
    in contact; a rub is an attractor when every real part is negative.
    """
    x0 = np.array([w.real, w.imag, 0.0, 0.0])
    if not system.tdb.rigid:
        x0 = np.concatenate([x0, [w_b.real, w_b.imag, 0.0, 0.0]])
    c_r, om = system.tdb.clearance, system.rotor.speed
    # small against the penetration, so that every difference stays in contact
    h = min(1e-7 * c_r, 1e-3 * max(abs(w - w_b) - c_r, 0.0))
    steps = np.where(np.arange(x0.size) % 4 < 2, h, h * om)
    jac = np.empty((x0.size, x0.size))
    for k, h in enumerate(steps):
        e = np.zeros(x0.size)
        e[k] = h
        jac[:, k] = (_rotating_rhs(system, x0 + e) - _rotating_rhs(system, x0 - e)) / (2 * h)
    return np.linalg.eigvals(jac)


def wrap_deg(angle: float) -> float:
    """``angle`` in (-180, 180]."""
    a = math.fmod(angle + 180.0, 360.0)
    a = a + 360.0 if a <= 0.0 else a
    return a - 180.0
