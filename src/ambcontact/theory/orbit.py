"""The contact-free synchronous orbit (paper Eq. 4) and its step-response transient (Eq. 11).

Convention: ``w = z exp(-i Omega t)``, the rotating frame of the key mark, in
which the unbalance force is the constant ``f_u exp(i phi_u)``
(:func:`unbalance_phasor`; real and positive for the paper's ``phi_u = 0``).
"""

from __future__ import annotations

import cmath
import math

import numpy as np

from ..engine.model import System


def dynamic_stiffness(system: System) -> complex:
    """``D = m (wn^2 - Omega^2 + 2 i xi wn Omega)``: synchronous AMB dynamic stiffness (N/m)."""
    m = system.rotor.mass
    wn, xi = system.amb.natural_frequency, system.amb.damping_ratio
    om = system.rotor.speed
    return m * (wn**2 - om**2 + 2j * xi * wn * om)


def unbalance_phasor(system: System) -> complex:
    """The unbalance force in the key mark's rotating frame, ``f_u exp(i phi_u)`` (N).

    >>> from ambcontact.engine.model import Rotor, System
    >>> unbalance_phasor(System(rotor=Rotor(unbalance_phase_deg=90.0))).imag
    425.0
    """
    rotor = system.rotor
    return rotor.unbalance_force * cmath.exp(1j * math.radians(rotor.unbalance_phase_deg))


def contact_free_orbit(system: System) -> complex:
    """Steady contact-free rotating-frame position ``w_E = r_E exp(-i phi)`` (m), Eq. (4).

    Examples
    --------
    >>> from ambcontact.engine.model import System
    >>> round(abs(contact_free_orbit(System())) * 1e3, 3)
    0.166
    """
    return unbalance_phasor(system) / dynamic_stiffness(system)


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
