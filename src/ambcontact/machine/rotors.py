"""Rotor models as matrices over generalised coordinates, and the map to lateral displacements.

Every rotor gives its mass matrix ``M``, its gyroscopic matrix ``G`` (per
unit spin speed, so the equations read ``M q'' + Omega G q' + ... = B^T
f``) and, for any axial position ``z``, the map ``B(z)`` from ``q`` to the
lateral displacement ``(x, y)`` there. Axial positions ``z`` are measured
along the spin axis from the rotor's left end; the spin is positive about
``+z`` (from ``x`` towards ``y``), so forward whirl turns from ``x`` to ``y``.

Every rotor model is a :class:`RotorModel`: the rigid disk and rigid body here,
the finite-element shaft (:mod:`.shaft`, a ROSS rotor's too) and its
reduction (:mod:`.reduction`).

Coordinates of the rigid body (``docs/design.md#whole-machines``):
``q = (x, y, theta_x, theta_y)`` at the centre of mass, the tilts about
the ``x`` and ``y`` axes (right-handed). A point at ``z`` moves by ``x +
(z - z_G) theta_y``, ``y - (z - z_G) theta_x``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol, runtime_checkable

import numpy as np

from ..engine.validation import MAX_LENGTH, Validated, between, param, zero_or_between
from ..errors import ParameterError

#: Physical ranges of a rigid rotor (``docs/design.md#input-ranges-and-run-cost``): its mass
#: (kg), from a gram to a thousand tonnes, and its moments of inertia (kg m^2).
MASS_RANGE = (1e-3, 1e6)
INERTIA_RANGE = (1e-9, 1e7)


@runtime_checkable
class RotorModel(Protocol):
    """What a machine needs of its rotor model: matrices over ``q`` and maps to the stations.

    The equations are ``M q'' + (C + Omega G) q' + K q = sum_s B_s^T f_s``
    (``docs/design.md#whole-machines``), ``n = len(dofs)`` coordinates.

    Attributes
    ----------
    dofs : tuple of str
        Names of the generalised coordinates ``q``.
    polar_inertia : float
        Moment of inertia about the spin axis (kg m^2; 0: none, and no free spin).

    Examples
    --------
    >>> isinstance(RigidBodyRotor(), RotorModel), isinstance("a rotor", RotorModel)
    (True, False)
    """

    @property
    def dofs(self) -> tuple[str, ...]: ...

    @property
    def polar_inertia(self) -> float: ...

    def mass_matrix(self) -> np.ndarray:
        """``M`` (n x n, symmetric, positive definite)."""
        ...

    def damping_matrix(self) -> np.ndarray:
        """``C`` (n x n): the rotor's own damping (zero for a rigid rotor)."""
        ...

    def gyroscopic_matrix(self) -> np.ndarray:
        """``G`` (n x n, skew) per unit spin speed."""
        ...

    def stiffness_matrix(self) -> np.ndarray:
        """``K`` (n x n): the rotor's own stiffness (zero for a rigid rotor)."""
        ...

    def displacement_map(self, position: float) -> np.ndarray:
        """``B(z)`` (2 x n): ``q`` to the lateral displacement ``(x, y)`` at ``z`` (m)."""
        ...


@dataclass(frozen=True)
class RigidDiskRotor(Validated):
    """A rigid disk: lateral motion ``(x, y)`` only, every station at its plane.

    Examples
    --------
    >>> RigidDiskRotor(mass=4.25).displacement_map(0.0)
    array([[1., 0.],
           [0., 1.]])
    """

    section = "rotor"
    mass: float = param(4.25, between(*MASS_RANGE, "kg"), "rotor mass", "kg")
    polar_inertia: float = param(0.0, zero_or_between(*INERTIA_RANGE, "kg m^2"),
                                 "polar moment of inertia (0: none; a free spin needs it)",
                                 "kg m^2")

    kind = "disk"
    dofs = ("x", "y")
    length = 0.0

    def mass_matrix(self) -> np.ndarray:
        return self.mass * np.eye(2)

    def gyroscopic_matrix(self) -> np.ndarray:
        return np.zeros((2, 2))

    def stiffness_matrix(self) -> np.ndarray:
        """``K``: a rigid rotor has none of its own (the stations hold it)."""
        return np.zeros((2, 2))

    def damping_matrix(self) -> np.ndarray:
        return np.zeros((2, 2))

    def displacement_map(self, position: float) -> np.ndarray:
        """``B(z)``: ``(x, y)`` at ``z`` from ``q`` (every plane is the disk's own)."""
        return np.eye(2)

    def translation_map(self) -> np.ndarray:
        """``T``: the coordinates ``q = T (x, y)`` of the whole rotor moved by ``(x, y)``."""
        return np.eye(2)

    def check_position(self, path: str, position: float) -> None:
        if position != 0.0:
            raise ParameterError(path, position, "0 (a disk has one plane)")


@dataclass(frozen=True)
class RigidBodyRotor(Validated):
    """A rigid body that translates and tilts, with gyroscopic coupling.

    ``transverse_inertia`` is about an axis through the centre of mass
    normal to the spin axis; ``polar_inertia`` about the spin axis.

    Examples
    --------
    >>> r = RigidBodyRotor(mass=37.0, transverse_inertia=1.13, polar_inertia=0.046,
    ...                    length=0.6, centre_of_mass=0.3)
    >>> r.displacement_map(0.5)     # 0.2 m right of the centre of mass
    array([[ 1. ,  0. ,  0. ,  0.2],
           [ 0. ,  1. , -0.2,  0. ]])
    """

    section = "rotor"
    mass: float = param(37.0, between(*MASS_RANGE, "kg"), "rotor mass", "kg")
    transverse_inertia: float = param(1.13, between(*INERTIA_RANGE, "kg m^2"),
                                      "transverse moment of inertia about the centre of mass",
                                      "kg m^2")
    polar_inertia: float = param(0.046, zero_or_between(*INERTIA_RANGE, "kg m^2"),
                                 "polar moment of inertia", "kg m^2")
    length: float = param(0.6, between(1e-3, MAX_LENGTH, "m"),
                          "axial length (stations lie in [0, length])", "m")
    centre_of_mass: float = param(0.3, between(0.0, MAX_LENGTH, "m"),
                                  "axial position of the centre of mass from the left end", "m")

    kind = "rigid-body"
    dofs = ("x", "y", "theta_x", "theta_y")

    def _check_consistency(self) -> None:
        if self.centre_of_mass > self.length:
            raise ParameterError("rotor.centre_of_mass", self.centre_of_mass,
                                 f"within the rotor, [0, {self.length}] m")

    def mass_matrix(self) -> np.ndarray:
        m, it = self.mass, self.transverse_inertia
        return np.diag([m, m, it, it])

    def gyroscopic_matrix(self) -> np.ndarray:
        """``G`` per unit speed: ``I_t theta_x'' + Omega I_p theta_y' = M_x`` and so on."""
        g = np.zeros((4, 4))
        g[2, 3] = self.polar_inertia
        g[3, 2] = -self.polar_inertia
        return g

    def stiffness_matrix(self) -> np.ndarray:
        """``K``: a rigid rotor has none of its own (the stations hold it)."""
        return np.zeros((4, 4))

    def damping_matrix(self) -> np.ndarray:
        return np.zeros((4, 4))

    def displacement_map(self, position: float) -> np.ndarray:
        s = position - self.centre_of_mass
        return np.array([[1.0, 0.0, 0.0, s], [0.0, 1.0, -s, 0.0]])

    def translation_map(self) -> np.ndarray:
        """``T``: the coordinates ``q = T (x, y)`` of the whole rotor moved by ``(x, y)``."""
        return np.eye(4, 2)

    def check_position(self, path: str, position: float) -> None:
        if not 0.0 <= position <= self.length:
            raise ParameterError(path, position, f"within the rotor, [0, {self.length}] m")

