"""A reduced flexible rotor for contact transients: kept free-free modes and static corrections.

:class:`ReducedRotor` (``kind = "reduced"``) is a rotor with the interface
of :mod:`ambcontact.machine.rotors`, built from a full
:class:`~.shaft.ShaftRotor` by a Ritz basis ``T`` (``q_full = T q``), so
that ``Machine(rotor=ReducedRotor(...))`` runs on the engine unchanged:
``M_r = T^T M T``, ``C_r = T^T C T``, ``G_r = T^T G T``, ``K_r = T^T K
T`` and ``B_r(z) = B(z) T``. The engine's largest step follows the fastest
closed-loop mode (``packing.pack_machine``); the reduced rotor leaves out
the high bending modes of the full one, so its steps are longer.

The basis
---------
Built in the ``xz`` plane (coordinates ``x_i, theta_y_i``; the shaft is
axisymmetric and, without gyroscopics, its ``M`` and ``K`` are two equal
planar problems), then each planar vector ``u`` gives a pair of columns:
``u`` in the ``xz`` plane and the same shape turned by 90 deg about the
spin axis into the ``yz`` plane (``y_i = x_i``, ``theta_x_i =
-theta_y_i``). Reduced coordinates ``2j, 2j + 1`` therefore turn together
like ``(x, y)`` under a rotation about the axis, so the engine's rotating
frame (which turns the coordinates pair by pair) sees the synchronous
orbit as constant, as it does for the full rotor. In order:

1. the 2 rigid-body modes (translation, and tilt about the centre of
   mass), from :meth:`~.shaft.ShaftRotor.rigid_body_map`: exact;
2. the lowest ``modes`` elastic free-free modes of the non-rotating,
   undamped shaft (``scipy.linalg.eigh(K, M)``), or all of those up to
   ``cutoff`` (rad/s);
3. for each station position ``z_s`` a static correction mode: the
   *inertia-relief residual attachment mode*. A free-free shaft has a
   singular ``K``; a unit force ``f = B(z_s)^T e_x`` is balanced by the
   rigid-body inertia forces it causes, ``P f`` with ``P = I - M Phi_r
   Phi_r^T`` (``Phi_r`` the mass-normalised rigid modes), and the
   elastic static response, M-orthogonal to the rigid modes, is ``G_e f``
   with the inertia-relief flexibility ``G_e = P^T G_c P``, ``G_c`` the
   flexibility of the shaft held by statically determinate supports
   (here clamped at its left node; the result does not depend on the
   choice). Removing the kept modes' part leaves the residual
   flexibility ``G_e - Phi_k Lambda_k^-1 Phi_k^T`` (MacNeal's residual
   flexibility): ``psi_s = (G_e - Phi_k Lambda_k^-1 Phi_k^T) f``.

The vectors are then M-orthonormalised in that order (classical
Gram-Schmidt, twice); one whose M-norm falls below ``tolerance``
(default :data:`DEPENDENCE_TOLERANCE`) of its norm before projection is
nearly dependent on those before it and is dropped (a sensor collocated
with its actuator, two stations in one plane). So ``T^T M T = I`` to
rounding, and the static response of the free-free shaft to any force at
the stations (inertia relief) lies in the span of ``T``: under such
forces the reduced model's static deflection, at the stations and
everywhere along the shaft, is the full model's (checked to ``1e-10`` by
:func:`reduction_error`), and the kept modes are exact eigenvectors of the
reduced problem (Rayleigh-Ritz: every other reduced frequency bounds the
full one of its rank from above).

With a Craig-Bampton reduction (Craig and Bampton, 1968) the station
coordinates would be kept as physical coordinates with constraint modes;
the free-interface, residual-flexibility form used here (MacNeal, 1971;
Rubin, 1975; Craig and Kurdila, 2006, ch. 18) suits a free-free rotor
whose supports (AMBs, TDBs) are forces at the stations and keeps the
rigid-body modes exact.

Sources
-------
* R. R. Craig Jr. and A. J. Kurdila, *Fundamentals of Structural
  Dynamics*, 2nd ed., Wiley, 2006, ch. 18, component-mode synthesis:
  inertia relief and the elastic flexibility ``G_e = P^T G_c P`` of a free
  component, its inertia-relief attachment modes, residual flexibility and
  the free-interface and Craig-Bampton methods;
* R. H. MacNeal, "A hybrid method of component mode synthesis",
  *Computers and Structures* 1 (1971) 581-601 (residual flexibility);
* S. Rubin, "Improved component-mode representation for structural
  dynamic analysis", *AIAA Journal* 13 (1975) 995-1006 (residual
  flexibility of free-free components, with inertia relief);
* R. R. Craig Jr. and M. C. C. Bampton, "Coupling of substructures for
  dynamic analyses", *AIAA Journal* 6 (1968) 1313-1319.

Examples
--------
The flexible preset with 2 bending modes kept and a static correction at
each of its 5 station planes (AMBs, TDBs and the unbalance):

>>> from ambcontact.presets import machine
>>> full = machine("flexible")
>>> reduced = ReducedRotor.for_machine(full, modes=2)
>>> r = reduced.rotor
>>> r.kind, len(full.rotor.dofs), len(r.dofs), r.dofs[:6]
('reduced', 44, 18, ('rigid0', 'rigid1', 'rigid2', 'rigid3', 'mode0', 'mode1'))
>>> err = reduction_error(reduced)
>>> bool(err.static_error < 1e-10), bool(err.frequency_error.max() < 1e-10)
(True, True)
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np
import scipy.linalg

from ..engine.validation import Validated, between, param
from ..errors import ParameterError
from .machine import Machine
from .modes import modes as machine_modes
from .shaft import ShaftRotor

#: A basis vector whose M-norm after projection on those before it falls below this
#: fraction of its M-norm before is nearly dependent on them and is dropped.
DEPENDENCE_TOLERANCE = 1e-8
#: The largest entry of ``T^T M T - I``, and of ``T^T K T``'s off-diagonal over its largest
#: entry, that a built basis may have: both are rounding (twice-applied Gram-Schmidt, then
#: the Ritz rotation), under 1e-15 on the ``ross-rig`` preset with 2 to 40 modes.
ROUNDING = 1e-10

#: Planar rigid-body modes of a free-free shaft (translation and tilt in one plane).
PLANAR_RIGID = 2


def _xz(rotor: ShaftRotor) -> np.ndarray:
    """Indices of the ``xz`` plane's coordinates ``(x_i, theta_y_i)``, node after node."""
    nodes = 4 * np.arange(rotor.node_count)
    return np.column_stack([nodes, nodes + 3]).ravel()


def _planar(rotor: ShaftRotor, matrix: np.ndarray) -> np.ndarray:
    """``matrix`` (full coordinates) on the ``xz`` plane's coordinates."""
    idx = _xz(rotor)
    return matrix[np.ix_(idx, idx)]


def _embed(rotor: ShaftRotor, planar: np.ndarray) -> np.ndarray:
    """Pairs of full columns from planar ones: ``u`` in ``xz``, and ``u`` turned into ``yz``.

    Turning by 90 deg about the spin axis maps ``(x, y)`` to ``(-y, x)`` and
    ``(theta_x, theta_y)`` to ``(-theta_y, theta_x)``.
    """
    n, r = 4 * rotor.node_count, planar.shape[1]
    t = np.zeros((n, 2 * r))
    t[0::4, 0::2] = planar[0::2]           # x_i
    t[3::4, 0::2] = planar[1::2]           # theta_y_i
    t[1::4, 1::2] = planar[0::2]           # y_i = x_i
    t[2::4, 1::2] = -planar[1::2]          # theta_x_i = -theta_y_i
    return t


def _orthonormal(vectors: list[np.ndarray], mass: np.ndarray,
                 tolerance: float) -> tuple[np.ndarray, list[int]]:
    """M-orthonormal columns from ``vectors`` in order; ``(basis, indices kept)``.

    Classical Gram-Schmidt, twice ("twice is enough"); a vector whose
    M-norm falls below ``tolerance`` of its norm before projection is dropped.
    """
    basis: list[np.ndarray] = []
    kept: list[int] = []
    for k, v in enumerate(vectors):
        before = math.sqrt(float(v @ mass @ v))
        if before == 0.0:
            continue
        w = v.copy()
        for _ in range(2):
            if basis:
                q = np.column_stack(basis)
                w = w - q @ (q.T @ (mass @ w))
        after = math.sqrt(max(float(w @ mass @ w), 0.0))
        if after > tolerance * before:
            basis.append(w / after)
            kept.append(k)
    return np.column_stack(basis), kept


def _ritz(basis: np.ndarray, rigid: int, stiffness: np.ndarray) -> np.ndarray:
    """``basis`` with its flexible columns (after the first ``rigid``) turned into the
    eigenvectors of the reduced stiffness (Rayleigh-Ritz), in ascending order: the same
    subspace, still M-orthonormal, and ``T^T K T`` diagonal. The kept modes' Ritz values lie
    below the static corrections' pseudo-frequencies, so the columns keep their order.

    >>> k = np.array([[0.0, 0.0, 0.0], [0.0, 2.0, 0.5], [0.0, 0.5, 1.0]])
    >>> t = _ritz(np.eye(3), 1, k)
    >>> d = t.T @ k @ t
    >>> bool(np.allclose(d, np.diag(np.diag(d)))), bool(np.allclose(t.T @ t, np.eye(3)))
    (True, True)
    """
    flexible = basis[:, rigid:]
    k = flexible.T @ stiffness @ flexible
    _, rotation = np.linalg.eigh((k + k.T) / 2.0)
    out = basis.copy()
    out[:, rigid:] = flexible @ rotation
    return out


def _rigid_planar(rotor: ShaftRotor) -> np.ndarray:
    """The planar rigid-body modes: translation ``x``, tilt ``theta_y`` about the centre of mass."""
    return rotor.rigid_body_map(rotor.centre_of_mass)[_xz(rotor)][:, [0, 3]]


def free_free_modes(rotor: ShaftRotor) -> tuple[np.ndarray, np.ndarray]:
    """The planar elastic free-free modes of the non-rotating undamped shaft.

    Returns ``(omega, shapes)``: natural frequencies ascending (rad/s) and
    mass-normalised shapes over the ``xz`` plane's coordinates ``(x_i,
    theta_y_i)``; each is a degenerate pair of the full rotor (``xz`` and
    ``yz``). The 2 rigid-body modes are left out.

    Examples
    --------
    >>> omega, shapes = free_free_modes(ShaftRotor.uniform(1.0, 0.05, 10))
    >>> omega.size, shapes.shape, round(float(omega[0]))     # Euler-Bernoulli: 1454
    (20, (22, 20), 1444)
    """
    w2, shapes = scipy.linalg.eigh(_planar(rotor, rotor.stiffness_matrix()),
                                   _planar(rotor, rotor.mass_matrix()))
    return np.sqrt(np.abs(w2[PLANAR_RIGID:])), shapes[:, PLANAR_RIGID:]


def inertia_relief_flexibility(rotor: ShaftRotor) -> np.ndarray:
    """The planar elastic flexibility ``G_e = P^T G_c P`` of the free-free shaft (inertia relief).

    ``P = I - M Phi_r Phi_r^T`` balances a force by the rigid-body inertia
    forces it causes (``Phi_r`` the mass-normalised planar rigid modes);
    ``G_c`` is the flexibility of the shaft clamped at its left node (any
    statically determinate support gives the same ``G_e``). ``G_e f`` is
    the elastic static deflection under ``f``, M-orthogonal to the rigid
    modes (Craig and Kurdila, 2006).

    Examples
    --------
    A generalised inverse of the planar ``K``, M-orthogonal to the rigid modes:

    >>> r = ShaftRotor.uniform(1.0, 0.05, 4)
    >>> g = inertia_relief_flexibility(r)
    >>> xz = [0, 3, 4, 7, 8, 11, 12, 15, 16, 19]                # (x_i, theta_y_i)
    >>> m, k = r.mass_matrix()[np.ix_(xz, xz)], r.stiffness_matrix()[np.ix_(xz, xz)]
    >>> rigid = r.rigid_body_map(0.0)[np.ix_(xz, [0, 3])]
    >>> bool(np.allclose(g @ k @ g, g, rtol=0, atol=1e-12 * abs(g).max()))
    True
    >>> bool(np.allclose(rigid.T @ m @ g, 0.0, rtol=0, atol=1e-12 * abs(m @ g).max()))
    True
    """
    mass = _planar(rotor, rotor.mass_matrix())
    stiffness = _planar(rotor, rotor.stiffness_matrix())
    rigid, _ = _orthonormal(list(_rigid_planar(rotor).T), mass, DEPENDENCE_TOLERANCE)
    n = mass.shape[0]
    clamped = np.zeros((n, n))
    clamped[PLANAR_RIGID:, PLANAR_RIGID:] = np.linalg.inv(stiffness[PLANAR_RIGID:,
                                                                     PLANAR_RIGID:])
    relief = np.eye(n) - mass @ rigid @ rigid.T
    g = relief.T @ clamped @ relief
    return (g + g.T) / 2.0


def _check_modes(path: str, value: Any) -> None:
    if value is not None and not (isinstance(value, numbers.Integral)
                                  and not isinstance(value, bool) and value >= 0):
        raise ParameterError(path, value, "a number of modes (an integer >= 0), or none")


def _check_cutoff(path: str, value: Any) -> None:
    if value is not None and not (isinstance(value, numbers.Real) and not isinstance(value, bool)
                                  and math.isfinite(value) and value >= 0.0):
        raise ParameterError(path, value, "a frequency >= 0 (rad/s), or none")


def _check_positions(path: str, value: Any) -> None:
    if not (isinstance(value, tuple) and all(isinstance(v, numbers.Real)
                                             and not isinstance(v, bool) for v in value)):
        raise ParameterError(path, value, "a list of axial positions (m)")


@dataclass(frozen=True)
class ReducedRotor(Validated):
    """A :class:`~.shaft.ShaftRotor` reduced to kept modes and static corrections (module notes).

    Parameters
    ----------
    full : ShaftRotor
        The full-order rotor.
    positions : tuple of float
        Axial positions (m) whose static deflection must be exact: every
        AMB actuator and sensor, TDB and unbalance (:meth:`for_machine`).
    modes : int, optional
        Number of planar elastic free-free modes kept (each a pair, ``xz``
        and ``yz``, in the reduced coordinates). Give this or ``cutoff``.
    cutoff : float, optional
        Keep every elastic free-free mode up to this frequency (rad/s).
    tolerance : float
        Drop a basis vector nearly dependent on those before it (see
        :data:`DEPENDENCE_TOLERANCE`).

    Examples
    --------
    >>> full = ShaftRotor.uniform(1.0, 0.05, 10)
    >>> r = ReducedRotor(full=full, positions=(0.0, 0.5, 1.0), modes=1)
    >>> len(r.dofs), r.kept_modes, r.static_modes, r.mass == full.mass
    (12, 1, 3, True)
    >>> bool(np.allclose(r.mass_matrix(), np.eye(12)))
    True
    >>> r.displacement_map(0.5) @ r.translation_map()        # the whole rotor moved by (x, y)
    array([[1., 0.],
           [0., 1.]])
    """

    section = "rotor"
    full: ShaftRotor = field(default_factory=ShaftRotor)
    positions: tuple[float, ...] = param((), _check_positions,
                                         "axial positions with exact static deflection", "m")
    modes: int | None = param(None, _check_modes, "planar elastic free-free modes kept")
    cutoff: float | None = param(None, _check_cutoff,
                                 "keep the elastic free-free modes up to this frequency",
                                 "rad/s")
    tolerance: float = param(DEPENDENCE_TOLERANCE, between(0.0, 1e-2, lo_open=True),
                             "drop basis vectors nearly dependent on those before")
    _planar_basis: np.ndarray = field(default=None, init=False, repr=False, compare=False)
    _parts: tuple[int, int, int] = field(default=(0, 0, 0), init=False, repr=False,
                                         compare=False)
    _memo: dict = field(default_factory=dict, init=False, repr=False, compare=False)

    kind = "reduced"

    def _check_consistency(self) -> None:
        if not isinstance(self.full, ShaftRotor):
            raise ParameterError("rotor.full", self.full, "a ShaftRotor")
        if (self.modes is None) == (self.cutoff is None):
            raise ParameterError("rotor.modes", self.modes,
                                 "given, or else a cutoff (one of the two)")
        object.__setattr__(self, "positions", tuple(float(z) for z in self.positions))
        for k, z in enumerate(self.positions):
            self.full.check_position(f"rotor.positions[{k}]", z)
        self._build()

    def _build(self) -> None:
        full = self.full
        mass = _planar(full, full.mass_matrix())
        omega, shapes = free_free_modes(full)
        if self.modes is not None and self.modes > omega.size:
            raise ParameterError("rotor.modes", self.modes,
                                 f"at most the full rotor's {omega.size} elastic modes")
        count = self.modes if self.modes is not None else int(np.sum(omega <= self.cutoff))
        kept = shapes[:, :count]
        residual = inertia_relief_flexibility(full) - kept @ np.diag(omega[:count] ** -2) @ kept.T
        static = [residual @ full.displacement_map(z)[0, _xz(full)] for z in self.positions]
        vectors = [*_rigid_planar(full).T, *kept.T, *static]
        basis, used = _orthonormal(vectors, mass, self.tolerance)
        rigid = sum(1 for k in used if k < PLANAR_RIGID)
        basis = _ritz(basis, rigid, _planar(full, full.stiffness_matrix()))
        elastic = sum(1 for k in used if PLANAR_RIGID <= k < PLANAR_RIGID + count)
        object.__setattr__(self, "_planar_basis", basis)
        object.__setattr__(self, "_parts", (rigid, elastic, len(used) - rigid - elastic))
        self._memo.clear()
        for name, departure in (("T^T M T - I", self._departure("mass_matrix", True)),
                                ("T^T K T off its diagonal",
                                 self._departure("stiffness_matrix", False))):
            if departure > ROUNDING:
                raise ParameterError("rotor", f"{name}: {departure:.1e}",
                                     f"rounding only (at most {ROUNDING:g}); raise "
                                     "rotor.tolerance to drop nearly dependent vectors")

    def _cached(self, key: Any, make: Callable[[], Any]) -> Any:
        """``make()``, computed once: the rotor is immutable, and its full shaft rebuilds its
        matrices (and its totals, from them) at every call, which a numpy right-hand side
        calling ``displacement_map`` or ``centre_of_mass`` at every evaluation felt."""
        if key not in self._memo:
            self._memo[key] = make()
        return self._memo[key]

    # -- construction ---------------------------------------------------------------------

    @classmethod
    def for_machine(cls, machine: Machine, *, modes: int | None = None,
                    cutoff: float | None = None,
                    tolerance: float = DEPENDENCE_TOLERANCE) -> Machine:
        """A copy of ``machine`` on a reduced rotor, exact statically at each of its stations.

        The positions are every AMB actuator and sensor, TDB and unbalance
        (:func:`station_positions`); a machine already reduced is reduced
        again from its full rotor.

        Examples
        --------
        >>> from ambcontact.presets import machine
        >>> m = ReducedRotor.for_machine(machine("flexible"), cutoff=5000.0)
        >>> m.rotor.positions, m.rotor.kept_modes
        ((0.0, 0.1, 0.5, 0.9, 1.0), 2)
        """
        rotor = machine.rotor.full if isinstance(machine.rotor, ReducedRotor) else machine.rotor
        reduced = cls(full=rotor, positions=station_positions(machine), modes=modes,
                      cutoff=cutoff, tolerance=tolerance)
        return machine.replace(rotor=reduced)

    # -- the basis ------------------------------------------------------------------------

    @property
    def planar_basis(self) -> np.ndarray:
        """The M-orthonormal planar basis over ``(x_i, theta_y_i)`` (columns: rigid, modes,
        static)."""
        return self._planar_basis.copy()

    def _basis(self) -> np.ndarray:
        return self._cached("basis", lambda: _embed(self.full, self._planar_basis))

    @property
    def basis(self) -> np.ndarray:
        """``T`` (n_full x r): ``q_full = T q``; columns ``2j, 2j + 1`` a pair (``xz``, ``yz``)."""
        return self._basis().copy()

    @property
    def kept_modes(self) -> int:
        """Planar elastic free-free modes in the basis (each a pair of coordinates)."""
        return self._parts[1]

    @property
    def static_modes(self) -> int:
        """Planar static correction modes in the basis (after dropping dependent ones)."""
        return self._parts[2]

    @property
    def dofs(self) -> tuple[str, ...]:
        """``("rigid0", ..., "rigid3", "mode0", ..., "static0", ...)``, in pairs ``(xz, yz)``."""
        rigid, elastic, static = self._parts
        return (*(f"rigid{k}" for k in range(2 * rigid)),
                *(f"mode{k}" for k in range(2 * elastic)),
                *(f"static{k}" for k in range(2 * static)))

    def expand(self, q: np.ndarray) -> np.ndarray:
        """The full rotor's coordinates ``T q`` of reduced coordinates ``q`` (last axis)."""
        return np.asarray(q) @ self._basis().T

    def project(self, q_full: np.ndarray) -> np.ndarray:
        """The M-weighted least-squares reduced coordinates of full ones (columns of ``q_full``)."""
        t = self._basis()
        mt = self._cached("full_mass", self.full.mass_matrix) @ t
        return np.linalg.solve(t.T @ mt, mt.T @ np.asarray(q_full))

    # -- matrices -------------------------------------------------------------------------

    def _reduce(self, matrix: np.ndarray) -> np.ndarray:
        t = self._basis()
        return t.T @ matrix @ t

    def _symmetric(self, name: str, sign: float = 1.0) -> np.ndarray:
        def make() -> np.ndarray:
            m = self._reduce(getattr(self.full, name)())
            return (m + sign * m.T) / 2.0
        return self._cached(name, make).copy()

    def _departure(self, name: str, identity: bool) -> float:
        """How far ``T^T X T`` is from the identity, or off its diagonal over its largest."""
        m = self._symmetric(name)
        if identity:
            return float(np.max(np.abs(m - np.eye(m.shape[0]))))
        return float(np.max(np.abs(m - np.diag(np.diag(m)))) / np.max(np.abs(m)))

    def mass_matrix(self) -> np.ndarray:
        """The identity: ``T`` is M-orthonormal by construction, and ``T^T M T`` departs from
        it by rounding only (checked to :data:`ROUNDING` at every build). Exact, it has no
        off-diagonal entries for the machine kernel to multiply by
        (``physics.layout.IP_KIND_MINV``)."""
        return np.eye(len(self.dofs))

    def stiffness_matrix(self) -> np.ndarray:
        """``T^T K T``, diagonal: the flexible columns of ``T`` are the reduced problem's own
        modes (:func:`_ritz`), and its off-diagonal rounding is dropped (checked to
        :data:`ROUNDING` at every build), so that the kernel multiplies the diagonal only."""
        return np.diag(np.diag(self._symmetric("stiffness_matrix")))

    def damping_matrix(self) -> np.ndarray:
        """``T^T C T``."""
        return self._symmetric("damping_matrix")

    def gyroscopic_matrix(self) -> np.ndarray:
        """``T^T G T`` per unit speed (skew)."""
        return self._symmetric("gyroscopic_matrix", -1.0)

    # -- maps -----------------------------------------------------------------------------

    def displacement_map(self, position: float) -> np.ndarray:
        """``B(z) T`` (2 x r): ``(x, y)`` at ``z`` from the reduced coordinates."""
        return self._cached(("displacement", float(position)), lambda: self.full.displacement_map(
            position) @ self._basis()).copy()

    def tilt_map(self, position: float) -> np.ndarray:
        """``(theta_x, theta_y)`` of the cross-section at ``z`` (2 x r)."""
        return self._cached(("tilt", float(position)),
                            lambda: self.full.tilt_map(position) @ self._basis()).copy()

    def translation_map(self) -> np.ndarray:
        """The full rotor's translation map projected on ``T`` (exact: rigid modes are in ``T``)."""
        return self._cached("translation",
                            lambda: self.project(self.full.translation_map())).copy()

    def rigid_body_map(self, about: float | None = None) -> np.ndarray:
        """The full rotor's rigid-body map projected on ``T`` (exact: see
        :meth:`translation_map`)."""
        return self._cached(("rigid", about),
                            lambda: self.project(self.full.rigid_body_map(about))).copy()

    def check_position(self, path: str, position: float) -> None:
        """The full rotor's check: ``0 <= position <= length``."""
        self.full.check_position(path, position)

    # -- the full rotor's totals ----------------------------------------------------------

    @property
    def length(self) -> float:
        return self._cached("length", lambda: self.full.length)

    @property
    def mass(self) -> float:
        return self._cached("mass", lambda: self.full.mass)

    @property
    def polar_inertia(self) -> float:
        return self._cached("polar_inertia", lambda: self.full.polar_inertia)

    @property
    def centre_of_mass(self) -> float:
        return self._cached("centre_of_mass", lambda: self.full.centre_of_mass)

    @property
    def transverse_inertia(self) -> float:
        return self._cached("transverse_inertia", lambda: self.full.transverse_inertia)


def station_positions(machine: Machine) -> tuple[float, ...]:
    """Sorted distinct axial positions of every AMB actuator and sensor, TDB and unbalance (m).

    Examples
    --------
    >>> from ambcontact.presets import machine
    >>> station_positions(machine("flexible"))
    (0.0, 0.1, 0.5, 0.9, 1.0)
    """
    points = {a.position for a in machine.ambs} | {a.sensor_position for a in machine.ambs}
    points |= {s.position for s in (*machine.tdbs, *machine.unbalances)}
    return tuple(sorted(float(z) for z in points))


def full_order(machine: Machine) -> Machine:
    """``machine`` on its full rotor again (the check of a reduced one); unchanged if full.

    Examples
    --------
    >>> from ambcontact.presets import machine
    >>> m = machine("flexible")
    >>> full_order(ReducedRotor.for_machine(m, modes=2)) == m
    True
    """
    if isinstance(machine.rotor, ReducedRotor):
        return machine.replace(rotor=machine.rotor.full)
    return machine


@dataclass(frozen=True, eq=False)
class ReductionError:
    """How far a reduced rotor (and its machine) is from full order.

    Attributes
    ----------
    kept_modes, static_modes : int
        Planar elastic modes and static correction modes in the basis.
    frequencies_full : ndarray
        The full rotor's planar elastic free-free frequencies (rad/s), as
        many as the reduced model has (kept modes first, then as many more
        as there are static modes).
    frequencies_reduced : ndarray
        The reduced rotor's, ascending (rad/s).
    frequency_error : ndarray
        Relative errors of the kept modes' frequencies (rounding: they are
        in the basis).
    beyond_cutoff_error : ndarray
        Relative errors of the next frequencies, which only the static
        modes approximate (the reduced model's highest frequencies are
        pseudo-frequencies of the static modes).
    first_truncated : float
        The full rotor's lowest elastic frequency not kept (rad/s; ``inf``
        if all are kept).
    static_error : float
        Largest error of the station flexibility matrix (inertia-relief
        deflection at every station under a unit force at every station)
        over its largest entry: exact by construction, so rounding.
    closed_loop_full, closed_loop_reduced : ndarray
        With a machine: the full machine's closed-loop eigenvalues up to
        the band (see :func:`reduction_error`), and the nearest reduced one
        to each (1/s).
    closed_loop_error : ndarray
        ``|lambda_r - lambda| / |lambda|`` of each.
    """

    kept_modes: int
    static_modes: int
    frequencies_full: np.ndarray
    frequencies_reduced: np.ndarray
    frequency_error: np.ndarray
    beyond_cutoff_error: np.ndarray
    first_truncated: float
    static_error: float
    closed_loop_full: np.ndarray = field(default_factory=lambda: np.zeros(0, complex))
    closed_loop_reduced: np.ndarray = field(default_factory=lambda: np.zeros(0, complex))
    closed_loop_error: np.ndarray = field(default_factory=lambda: np.zeros(0))


def _reduced_planar(rotor: ReducedRotor) -> tuple[np.ndarray, np.ndarray]:
    """``(U^T M U, U^T K U)`` of the planar basis ``U``."""
    u = rotor.planar_basis
    m = u.T @ _planar(rotor.full, rotor.full.mass_matrix()) @ u
    k = u.T @ _planar(rotor.full, rotor.full.stiffness_matrix()) @ u
    return (m + m.T) / 2.0, (k + k.T) / 2.0


def _frequency_errors(rotor: ReducedRotor) -> tuple[np.ndarray, np.ndarray, float]:
    """``(full, reduced, first truncated)``: planar elastic frequencies (rad/s)."""
    m, k = _reduced_planar(rotor)
    rigid = rotor._parts[0]
    reduced = np.sqrt(np.abs(scipy.linalg.eigh(k, m, eigvals_only=True)[rigid:]))
    omega, _ = free_free_modes(rotor.full)
    first = float(omega[rotor.kept_modes]) if rotor.kept_modes < omega.size else math.inf
    return omega[:reduced.size], reduced, first


def _station_flexibility(rotor: ReducedRotor) -> tuple[np.ndarray, np.ndarray]:
    """The inertia-relief flexibility between the stations, full and reduced (m/N)."""
    full = rotor.full
    b = np.array([full.displacement_map(z)[0, _xz(full)] for z in rotor.positions])
    exact = b @ inertia_relief_flexibility(full) @ b.T
    _, k = _reduced_planar(rotor)
    rigid = rotor._parts[0]
    bu = (b @ rotor.planar_basis)[:, rigid:]
    return exact, bu @ np.linalg.solve(k[rigid:, rigid:], bu.T)


def _closed_loop(machine: Machine, band: float) -> tuple[np.ndarray, np.ndarray]:
    """The full machine's eigenvalues up to ``band`` (rad/s) and the reduced one nearest each."""
    full = machine_modes(full_order(machine)).eigenvalues
    full = full[np.abs(full) <= band]
    reduced = machine_modes(machine).eigenvalues
    nearest = np.array([reduced[np.argmin(np.abs(reduced - lam))] for lam in full], complex)
    return full, nearest


def reduction_error(reduced: ReducedRotor | Machine, band: float | None = None
                    ) -> ReductionError:
    """The error of a reduction: free-free frequencies, station statics, closed-loop modes.

    Given a machine on a :class:`ReducedRotor`, also its closed-loop modes
    (at its running speed) against the full machine's: those up to
    ``band`` (rad/s; default the highest kept free-free frequency, or half
    the first one when none is kept).

    Examples
    --------
    >>> from ambcontact.presets import machine
    >>> err = reduction_error(ReducedRotor.for_machine(machine("flexible"), modes=2))
    >>> err.kept_modes, err.static_modes
    (2, 5)
    >>> np.abs(err.closed_loop_full).round()       # up to the second bending mode, 3577 rad/s
    array([ 279.,  279.,  510.,  537., 1249., 1254., 3464.])
    >>> bool(err.closed_loop_error.max() < 1e-3)
    True
    """
    machine = reduced if isinstance(reduced, Machine) else None
    rotor = machine.rotor if machine is not None else reduced
    if not isinstance(rotor, ReducedRotor):
        raise ParameterError("rotor", rotor, "a ReducedRotor (or a machine on one)")
    full_w, reduced_w, first = _frequency_errors(rotor)
    relative = np.abs(reduced_w - full_w) / full_w
    exact, approx = _station_flexibility(rotor)
    static = float(np.max(np.abs(approx - exact)) / np.max(np.abs(exact))) if exact.size else 0.0
    out = ReductionError(rotor.kept_modes, rotor.static_modes, full_w, reduced_w,
                         relative[:rotor.kept_modes], relative[rotor.kept_modes:], first, static)
    if machine is None or not machine.ambs:
        return out
    if band is None:
        band = float(full_w[rotor.kept_modes - 1]) if rotor.kept_modes else 0.5 * first
    lam, lam_r = _closed_loop(machine, band)
    return replace(out, closed_loop_full=lam, closed_loop_reduced=lam_r,
                   closed_loop_error=np.abs(lam_r - lam) / np.abs(lam))
