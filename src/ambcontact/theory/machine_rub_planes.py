"""Steady synchronous rub of a whole machine at two TDBs at once, paper form, every branch.

With planes ``a`` and ``b`` in contact (rigid centred rings, rigid
contact, ``docs/design.md#whole-machines``), the rotor sits at ``c_k n_k``
(``|n_k| = 1``) at plane ``k`` and each contact pushes ``-f_k q_k n_k``,
``q_k = 1 + i mu_k``, so in the key-mark frame ``w = z e^{-i Omega t}``

    c_k n_k + sum_j H(z_k, z_j) q_j f_j n_j = w_E(z_k),   k, j in {a, b},

two complex equations in the four reals ``f_a, f_b, arg n_a, arg n_b``.
For fixed angles they are linear in ``(f_a, f_b)``: four real equations
in two unknowns, solvable only on curves of the angle torus. The branches
are found by scanning the torus for the least-squares residual's local
minima and polishing each with a Newton solve of all four equations
(:func:`scipy.optimize.root`); a branch is kept when it solves them to
``1e-10 c`` with both forces positive. The scan is fine enough that a
scan twice as fine finds the same set (tested). Stability needs the
rotating-frame Jacobian (:mod:`.machine_rub_stability`).
"""

from __future__ import annotations

import cmath
import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import root

from ..errors import ParameterError
from ..machine import Machine
from .machine_rub import stator_compliance, synchronous_receptance, unbalance_response
from .rub import wrap_deg

#: Scan points per angle (the torus is scanned on SCAN x SCAN points).
SCAN = 120


@dataclass(frozen=True)
class MachineRubPair:
    """One steady forward synchronous rub with two TDB planes in contact at once.

    Attributes
    ----------
    tdbs : tuple of str
        The two TDBs in contact.
    contact_forces : tuple of float
        Normal force at each (N), positive.
    angles_deg : tuple of float
        Rotating-frame angle ``arg(w)`` of the rotor at each plane (deg).
    rotor_positions : tuple of complex
        Rotating-frame position at each plane (m): ``c_k n_k`` in the paper form.
    residual : float
        Largest residual of the two equations over the smaller clearance.
    normals : tuple of complex
        The unit contact normals ``n_k``.
    form : str
        ``"paper"`` or ``"hardware"`` (:data:`~.machine_rub.FORMS`).
    """

    tdbs: tuple[str, str]
    contact_forces: tuple[float, float]
    angles_deg: tuple[float, float]
    rotor_positions: tuple[complex, complex]
    residual: float
    normals: tuple[complex, complex] = (1.0 + 0j, 1.0 + 0j)
    form: str = "paper"


class _Equations:
    """The two-plane contact equations of one machine and one pair of TDBs."""

    def __init__(self, machine: Machine, names: tuple[str, str], speed: float | None,
                 form: str = "paper"):
        stations = {t.name: t for t in machine.tdbs}
        self.tdbs = [stations[n] for n in names]
        omega = machine.speed if speed is None else float(speed)
        h = synchronous_receptance(machine, omega)
        z = [t.position for t in self.tdbs]
        self.rotor = np.array([[h(z[k], z[j]) for j in range(2)] for k in range(2)])
        # the rings and contacts add to the diagonal only: each moves with its own force
        self.h = self.rotor + np.diag([stator_compliance(t, omega, form) for t in self.tdbs])
        self.q = np.array([1.0 + 1j * t.friction_coefficient for t in self.tdbs])
        self.c = np.array([t.clearance for t in self.tdbs])
        self.w_e = np.array([unbalance_response(machine, zk, speed, h) for zk in z])

    def residual(self, forces: np.ndarray, angles: np.ndarray) -> np.ndarray:
        """Complex residual of both equations (m)."""
        n = np.exp(1j * angles)
        return self.c * n + self.h @ (self.q * forces * n) - self.w_e

    def least_squares(self, a1: np.ndarray, a2: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Best real forces and the residual norm at every angle pair of the grids ``a1, a2``."""
        n1, n2 = np.exp(1j * a1), np.exp(1j * a2)
        # columns: the response at both planes to a unit force at plane 1, plane 2
        col1 = self.h[:, 0][:, None, None] * self.q[0] * n1
        col2 = self.h[:, 1][:, None, None] * self.q[1] * n2
        rhs = self.w_e[:, None, None] - np.stack([self.c[0] * n1, self.c[1] * n2])
        m = np.stack([np.concatenate([col1.real, col1.imag]),
                      np.concatenate([col2.real, col2.imag])], axis=-1)  # (4, ., ., 2)
        r = np.concatenate([rhs.real, rhs.imag])
        m = np.moveaxis(m, 0, -2)                                          # (., ., 4, 2)
        r = np.moveaxis(r, 0, -1)[..., None]                               # (., ., 4, 1)
        # the pseudo-inverse: where both columns point alike (a degenerate pair of
        # angles) it still gives the least-squares forces instead of failing
        forces = np.linalg.pinv(m) @ r
        norm = np.linalg.norm(m @ forces - r, axis=(-2, -1))
        return forces[..., 0], norm


def _local_minima(norm: np.ndarray) -> list[tuple[int, int]]:
    """Grid points no larger than their 8 neighbours on the periodic torus."""
    out = []
    shifted = [np.roll(np.roll(norm, di, 0), dj, 1)
               for di in (-1, 0, 1) for dj in (-1, 0, 1) if (di, dj) != (0, 0)]
    mask = np.all([norm <= s for s in shifted], axis=0)
    for i, j in zip(*np.nonzero(mask), strict=True):
        out.append((int(i), int(j)))
    return out


def _polish(eq: _Equations, forces: np.ndarray, angles: np.ndarray):
    scale = float(eq.c.min())

    def f(x):
        r = eq.residual(x[:2] * 1e3, x[2:]) / scale
        return np.concatenate([r.real, r.imag])

    sol = root(f, np.concatenate([forces / 1e3, angles]), method="hybr", tol=1e-14)
    return sol.x[:2] * 1e3, sol.x[2:], float(np.max(np.abs(f(sol.x))))


def machine_rub_pairs(machine: Machine, tdbs: tuple[str, str] | None = None,
                      speed: float | None = None, scan: int = SCAN,
                      form: str = "paper") -> list[MachineRubPair]:
    """Every steady rub with both ``tdbs`` in contact at once (default: the machine's two TDBs).

    Paper form, or the hardware form (each plane's ring and contact
    compliance on the diagonal, :func:`~.machine_rub.stator_compliance`);
    sorted by total contact force, largest first.

    Examples
    --------
    A symmetric rigid body forced at its centre rubs at both ends alike:

    >>> from ambcontact.machine import (AMBStation, Machine, RigidBodyRotor, TDBStation,
    ...                                 Unbalance)
    >>> amb = {"stiffness": 5e5, "damping": 800.0}
    >>> body = Machine(rotor=RigidBodyRotor(), speed=1000.0,
    ...     ambs=(AMBStation.equivalent("a1", 0.1, **amb), AMBStation.equivalent("a2", 0.5, **amb)),
    ...     tdbs=(TDBStation(name="t1", position=0.05), TDBStation(name="t2", position=0.55)),
    ...     unbalances=(Unbalance(position=0.3, magnitude=1e-2),))
    >>> [tuple(round(f, 1) for f in b.contact_forces) for b in machine_rub_pairs(body)]
    [(9369.0, 9369.0)]
    """
    names = tuple(t.name for t in machine.tdbs) if tdbs is None else tuple(tdbs)
    known = [t.name for t in machine.tdbs]
    if len(names) != 2 or len(set(names)) != 2 or not set(names) <= set(known):
        raise ParameterError("tdbs", names, "two different TDB names of the machine: "
                             + ", ".join(known))
    eq = _Equations(machine, names, speed, form)
    grid = np.linspace(-math.pi, math.pi, scan, endpoint=False)
    a1, a2 = np.meshgrid(grid, grid, indexing="ij")
    forces, norm = eq.least_squares(a1, a2)
    found: list[MachineRubPair] = []
    tol = 1e-10
    for i, j in _local_minima(norm):
        f, ang, res = _polish(eq, forces[i, j], np.array([a1[i, j], a2[i, j]]))
        if res > tol or np.any(f <= 0.0):
            continue
        ang = np.array([math.remainder(a, 2 * math.pi) for a in ang])
        if any(np.allclose(ang, np.radians(b.angles_deg), atol=1e-7) for b in found):
            continue
        n = np.exp(1j * ang)
        pos = eq.c * n if form == "paper" else eq.w_e - eq.rotor @ (eq.q * f * n)
        found.append(MachineRubPair(
            tdbs=names, contact_forces=(float(f[0]), float(f[1])),
            angles_deg=tuple(wrap_deg(math.degrees(cmath.phase(p))) for p in pos),
            rotor_positions=(complex(pos[0]), complex(pos[1])), residual=res,
            normals=(complex(n[0]), complex(n[1])), form=form))
    return sorted(found, key=lambda b: -sum(b.contact_forces))
