r"""Radial load-deflection of the ball set of a deep-groove ball bearing.

The race-to-housing path of a rolling-element touchdown bearing: the
inner ring, displaced by ``d = (dx, dy)`` from the outer ring, is pushed
back by the balls it squeezes. SI units throughout (lengths in metres,
forces in newtons, stiffness constants in N/m^1.5). The contact angle is
zero (a radial deep-groove bearing); centrifugal and gyroscopic ball
loads, ring flexibility and friction are left out.

Model
-----
**1. One ball on one raceway (Hertz point contact).** Ball diameter
``Dw``, pitch diameter ``Dpw``, ``gamma = Dw / Dpw``, groove curvature
ratio ``f = r / Dw`` (groove radius ``r``). The principal relative
curvatures at the contact, in the rolling direction ``x`` and across the
groove ``y``, are [1]_ (*Rolling bearing macrogeometry*)::

    inner ring:  rho_x = 2/Dw + 2/(Dpw - Dw),  rho_y = 2/Dw - 1/(f_i Dw)
    outer ring:  rho_x = 2/Dw - 2/(Dpw + Dw),  rho_y = 2/Dw - 1/(f_o Dw)

Their sum and the curvature difference are

.. math:: \Sigma\rho = \rho_x + \rho_y, \qquad
          F(\rho) = \frac{\rho_x - \rho_y}{\Sigma\rho},

i.e. Harris's ``(1/Dw) (4 - 1/f_i + 2 gamma/(1 - gamma))`` and
``(1/f_i + 2 gamma/(1 - gamma)) / (4 - 1/f_i + 2 gamma/(1 - gamma))``
(and the same for the outer ring with ``-gamma``). The contact ellipse's
ellipticity ``kappa = a/b`` (``a`` across the groove) solves, exactly, [1]_
(*Contact stress and deformation*)

.. math:: F(\rho) = \frac{(\kappa^2 + 1)\,\mathcal{E} - 2\mathcal{K}}
                         {(\kappa^2 - 1)\,\mathcal{E}},

with the complete elliptic integrals ``K`` and ``E`` of parameter
``m = 1 - 1/kappa^2`` (SciPy's :func:`~scipy.special.ellipk` and
:func:`~scipy.special.ellipe` take the *parameter* ``m = k^2``, not the
modulus ``k``); it is found by a bracketed root search in ``ln kappa``,
on the equivalent form ``F = 1 - (2/3) (1 - m) R_D(0, 1 - m, 1) / E(m)``
(Carlson's :func:`~scipy.special.elliprd`, from ``K - E = (m/3) R_D``,
DLMF 19.25.1), which stays accurate for nearly circular contacts.
The dimensionless approach

.. math:: \delta^* = \frac{2\mathcal{K}}{\pi}
                     \left(\frac{\pi}{2\kappa^2\mathcal{E}}\right)^{1/3}

gives the approach of ball and ring for a load ``Q`` (both bodies of one
material, Young's modulus ``E``, Poisson ratio ``nu``)

.. math:: \delta = \delta^* \frac{\Sigma\rho}{2}
          \left(\frac{3 Q}{2\Sigma\rho}\,\frac{2(1-\nu^2)}{E}\right)^{2/3}
          \quad\Longleftrightarrow\quad Q = K\,\delta^{3/2},\quad
          K = \frac{2^{3/2}\,E}{3(1-\nu^2)}\,
              \frac{1}{(\delta^*)^{3/2}\sqrt{\Sigma\rho}}.

With ``E`` about 208 GPa and ``nu = 0.3`` this is Harris's
``K = 2.15e5 (Sigma rho)^(-1/2) (delta*)^(-3/2)`` (N/mm^1.5, ``Sigma rho``
in 1/mm). For a sphere on a plane (``kappa = delta* = 1``) it is the
classical ``delta^3 = 9 Q^2 / (16 E*^2 R)``.

**2. The ball between its two rings.** The inner and outer contacts carry
the same load and their approaches add, so [1]_ (*Distribution of internal
loading in statically loaded bearings*)

.. math:: K_n = \left(K_i^{-2/3} + K_o^{-2/3}\right)^{-3/2}.

**3. The ball set.** Ball ``j`` of ``Z`` sits at ``psi_j = cage_angle +
2 pi j / Z`` (unit vector ``e_j``). With diametral internal clearance
``P_d`` its deflection and load are [1]_

.. math:: \delta_j = \mathbf d\cdot\mathbf e_j - P_d/2, \qquad
          Q_j = K_n \max(\delta_j, 0)^{3/2},

and the ball set pushes the inner ring with ``-sum_j Q_j e_j``
(:func:`ball_set_force`).

**4. Static equilibrium under a radial load** ``W`` at ``load_angle``
(:func:`equilibrium_displacement`, :func:`radial_deflection`). Writing
``d = s (cos phi, sin phi)``, the load's component along ``d`` fixes ``s``
(monotone in ``s``, one :func:`~scipy.optimize.brentq`), and the
perpendicular balance fixes ``phi``: by the symmetry of the ball set the
displacement lies between the ball nearest the load line and the
midpoint between that ball and its neighbour on the load's side, which
brackets a second :func:`~scipy.optimize.brentq`. A load on a ball or
midway between two balls moves the ring straight along the load;
any other angle gives a small perpendicular component as well.

**5. Contact stress and load ratings.** The contact ellipse of one ball
contact under a load ``Q`` has the semi-axes ``a = a* c``, ``b = b* c``
(``c = (3 Q / (2 Sigma rho) 2 (1 - nu^2) / E)^(1/3)``, ``a* = (2 kappa^2 E_2 / pi)^(1/3)``,
``b* = (2 E_2 / (pi kappa))^(1/3)``, ``E_2`` the complete elliptic integral of
the second kind of parameter ``m = 1 - 1/kappa^2``) and the central pressure
``p_max = 3 Q / (2 pi a b)`` [1]_ (:func:`contact_ellipse`,
:func:`raceway_contact`). ISO 76 [2]_ defines the basic static radial load
rating ``C_0r`` of radial ball bearings (self-aligning ones aside) as the
radial load that produces 4200 MPa at the centre of the most heavily loaded
ball/raceway contact, with the load distribution ``Q_max = 5 F_r / (Z cos
alpha)``: :attr:`BallSet.static_load_rating` is ``Z Q_0 / 5`` with ``Q_0`` the
ball load that brings the more stressed of the two contacts to 4200 MPa.
With ISO 76's own assumptions (``f_i = 0.52``, ``f_o = 0.53``, ``E = 207 GPa``,
``nu = 0.3``) this reproduces the standard's ``f_0`` table of
``C_0r = f_0 i Z D_w^2 cos alpha`` to 0.5 % (the tests).
:meth:`BallSet.static_load_limit` instead takes the most loaded ball from
the set's own equilibrium with its clearance. The basic dynamic radial load
rating is ISO 281's formula [3]_ (:func:`dynamic_load_rating`).

**6. The journal in the race's bore** (:func:`journal_contact_load`,
:func:`journal_contact_fit`). The shaft's journal (radius ``R_1``) lands
in the bore of the inner race (``R_2 = R_1 + c``, ``c`` the radial
clearance) along the race's width ``L``: a conformal line contact, for
which Hertz's theory gives the contact's width but no load-deflection
power law. Johnson's approach of each body's centre to the contact [4]_,
with the Hertz half-width ``b`` of the conformal pair, is the model
(Pereira, Ramalho and Ambrosio [5]_ call it the Johnson model of the
internal contact and find it, with Radzimovsky's, the one fit for
practice); its inverse is closed, through Lambert's ``W_{-1}``. It is
close to ``F ~ delta^1.17`` for steel and sub-millimetre clearances, so a
Hertz constant of ``F = K delta^1.5`` (the engine's ``hertz`` and
``hunt-crossley`` laws) is a fit over a stated load range, and its error
is part of the answer.

Defaults (typical values, not those of any particular bearing): groove
ratios ``f_i = 0.52`` and ``f_o = 0.53`` (deep-groove bearings use about
0.51 to 0.54; the outer groove is usually the more open), bearing steel
``E = 208 GPa``, ``nu = 0.3`` (AISI 52100 is quoted between about 200
and 210 GPa).

References
----------
.. [1] T. A. Harris and M. N. Kotzalas, *Rolling Bearing Analysis*,
   5th ed., vol. 1, *Essential Concepts of Bearing Technology*, CRC Press,
   2007: chapters *Rolling bearing macrogeometry*, *Contact stress and
   deformation* and *Distribution of internal loading in statically loaded
   bearings* (Stribeck's ``Q_max = 4.37 F_r / Z`` for zero clearance).
.. [2] ISO 76:2006, *Rolling bearings -- Static load ratings*.
.. [3] ISO 281:2007, *Rolling bearings -- Dynamic load ratings and rating
   life*, 5.1 (radial ball bearings).
.. [4] K. L. Johnson, *Contact Mechanics*, Cambridge University Press,
   1985: the two-dimensional Hertz contact of cylinders (half-width
   ``b^2 = 4 P R / (pi E*)``, load ``P`` per unit length) and the
   compression of a cylinder's centre to its line contact,
   ``P (1 - nu^2) / (pi E) (2 ln(4 R / b) - 1)``.
.. [5] C. M. Pereira, A. L. Ramalho and J. A. Ambrosio, A critical overview
   of internal and external cylinder contact force models, *Nonlinear
   Dynamics* 63 (2011) 681-697: the Johnson model of the internal contact,
   ``delta = F / (pi L E*) (ln(4 pi L E* Delta R / F) - 1)``, and the
   authors' own fitted law ``F = (a Delta R + b) L E* delta^n / Delta R``
   (``a = 0.965``, ``b = 0.0965``, ``n = Y Delta R^-0.005``, lengths in
   mm, ``E*`` in N/mm^2), used by the tests as a cross-check.

Examples
--------
The ball set of a deep-groove bearing with seven 11.5 mm balls on a
43.5 mm pitch circle and no clearance, under 1 kN:

>>> bearing = BallSet(balls=7, ball_diameter=11.5e-3, pitch_diameter=43.5e-3,
...                   clearance=0.0)
>>> print(f"K_n = {bearing.stiffness_constant:.4g} N/m^1.5")
K_n = 1.045e+10 N/m^1.5
>>> print(f"{bearing.deflection(1000.0) * 1e6:.2f} um")
15.21 um

Its load ratings, and the peak pressure of a ball carrying 5 kN:

>>> print(f"C_0r = {bearing.static_load_rating / 1e3:.2f} kN, "
...       f"C_r = {bearing.dynamic_load_rating / 1e3:.2f} kN")
C_0r = 11.40 kN, C_r = 22.38 kN
>>> print(f"{bearing.max_contact_pressure(5000.0) / 1e6:.0f} MPa")
3570 MPa
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property

import numpy as np
from scipy.optimize import brentq
from scipy.special import ellipe, ellipkm1, elliprd, lambertw

from ..errors import ParameterError

#: Default groove curvature ratios r / Dw (typical deep-groove values).
INNER_GROOVE_RATIO = 0.52
OUTER_GROOVE_RATIO = 0.53
#: Default bearing steel: Young's modulus (Pa) and Poisson ratio.
STEEL_YOUNGS_MODULUS = 208e9
STEEL_POISSON_RATIO = 0.3

#: ISO 76: contact pressure at the centre of the most heavily loaded contact
#: that defines the basic static load rating of radial ball bearings other
#: than self-aligning ones (Pa).
STATIC_RATING_PRESSURE = 4200e6
#: ISO 76's most heavily loaded ball for the static rating:
#: ``Q_max = 5 F_r / (i Z cos alpha)`` (Stribeck's 4.37 for zero clearance,
#: rounded up to allow for clearance [1]).
STATIC_LOAD_FACTOR = 5.0

# ln(kappa) bracket for the ellipticity: at 1e-10, F ~ 3 m / 8 ~ 1e-10 is
# below _CIRCULAR; at 15 (kappa ~ 3e6) F differs from 1 by ~3e-12, far
# beyond any real groove.
_LOG_KAPPA_MIN = 1e-10
_LOG_KAPPA_MAX = 15.0
# Curvature differences below this are treated as a circular contact.
_CIRCULAR = 1e-9
# Relative tolerance of the equilibrium root searches.
_RTOL = 1e-13
# Load angles this close (rad) to a ball or a midpoint count as on it.
_SNAP = 1e-12


# ---------------------------------------------------------------------------
# Hertz contact of one ball with one raceway
# ---------------------------------------------------------------------------

def raceway_curvatures(ball_diameter: float, pitch_diameter: float, groove_ratio: float,
                       inner: bool) -> tuple[float, float]:
    """Curvature sum and curvature difference of a ball on a raceway, contact angle 0.

    Parameters
    ----------
    ball_diameter, pitch_diameter : float
        ``Dw`` and ``Dpw`` (m), ``0 < Dw < Dpw``.
    groove_ratio : float
        ``f = r / Dw`` of the raceway's groove, ``> 0.5``.
    inner : bool
        True for the inner ring (convex raceway), False for the outer ring.

    Returns
    -------
    curvature_sum : float
        ``Sigma rho`` (1/m).
    curvature_difference : float
        ``F(rho)``, between 0 and 1.

    Examples
    --------
    >>> s, f = raceway_curvatures(11.5e-3, 43.5e-3, 0.52, inner=True)
    >>> print(f"{s:.1f} 1/m, F = {f:.4f}")
    243.1 1/m, F = 0.9450
    """
    # The race's radius in the rolling direction at the contact: convex
    # (Dpw - Dw)/2 for the inner ring, concave (Dpw + Dw)/2 for the outer.
    race = 2.0 / (pitch_diameter - ball_diameter) if inner else -2.0 / (
        pitch_diameter + ball_diameter)
    rolling = 2.0 / ball_diameter + race
    # Across the groove the ball (convex) sits in the concave groove radius f Dw.
    transverse = 2.0 / ball_diameter - 1.0 / (groove_ratio * ball_diameter)
    total = rolling + transverse
    return total, (rolling - transverse) / total


def _curvature_difference_of(log_kappa: float) -> float:
    """``F(rho)`` of the ellipse of ellipticity ``exp(log_kappa)`` (Hertz's equation).

    Written as ``1 - (2/3) p R_D(0, p, 1) / E(1 - p)``, ``p = 1/kappa^2``,
    with ``K - E = (m/3) R_D(0, 1 - m, 1)`` (DLMF 19.25.1): the textbook
    form subtracts nearly equal terms and loses all digits as ``kappa -> 1``.
    """
    p = math.exp(-2.0 * log_kappa)  # complementary parameter 1 - m
    return 1.0 - (2.0 / 3.0) * p * elliprd(0.0, p, 1.0) / ellipe(1.0 - p)


def ellipticity(curvature_difference: float) -> float:
    """Exact ellipticity ``kappa = a / b`` of a Hertz contact from ``F(rho)``.

    Parameters
    ----------
    curvature_difference : float
        ``F(rho)``, in ``[0, 1)``.

    Returns
    -------
    float
        ``kappa >= 1`` (1: a circular contact).

    Raises
    ------
    ValueError
        For ``F(rho)`` outside ``[0, 1)`` or so close to 1 that the ellipse
        is longer than about 3e6 times its width.

    Examples
    --------
    >>> _, f = raceway_curvatures(11.5e-3, 43.5e-3, 0.52, inner=True)
    >>> print(f"{ellipticity(0.0):.3f} {ellipticity(f):.3f}")
    1.000 9.802
    """
    f = curvature_difference
    if not (math.isfinite(f) and 0.0 <= f < 1.0):
        raise ParameterError("curvature_difference", f, "a number in [0, 1)")
    if f < _CIRCULAR:
        return 1.0
    if _curvature_difference_of(_LOG_KAPPA_MAX) < f:
        raise ParameterError("curvature_difference", f,
                             "below 1 - 3e-12 (a contact ellipse shorter than 3e6 widths)")
    log_kappa = brentq(lambda x: _curvature_difference_of(x) - f,
                       _LOG_KAPPA_MIN, _LOG_KAPPA_MAX, xtol=1e-15, rtol=1e-15)
    return math.exp(log_kappa)


def dimensionless_deflection(kappa: float) -> float:
    """Harris's dimensionless approach ``delta*`` of a contact of ellipticity ``kappa``.

    ``delta* = (2 K / pi) (pi / (2 kappa^2 E))^(1/3)``, ``m = 1 - 1/kappa^2``.

    Examples
    --------
    >>> print(f"{dimensionless_deflection(1.0):.4f} {dimensionless_deflection(9.802):.4f}")
    1.0000 0.5907
    """
    p = 1.0 / kappa**2
    k, e = ellipkm1(p), ellipe(1.0 - p)
    return 2.0 * k / math.pi * (math.pi / (2.0 * kappa**2 * e)) ** (1.0 / 3.0)


def contact_stiffness(curvature_sum: float, curvature_difference: float,
                      youngs_modulus: float = STEEL_YOUNGS_MODULUS,
                      poisson_ratio: float = STEEL_POISSON_RATIO) -> float:
    """Load-deflection constant ``K`` of a Hertz point contact, ``Q = K delta^1.5``.

    Both bodies are of the same material.

    Parameters
    ----------
    curvature_sum : float
        ``Sigma rho`` (1/m), ``> 0``.
    curvature_difference : float
        ``F(rho)`` in ``[0, 1)``.
    youngs_modulus : float
        ``E`` (Pa).
    poisson_ratio : float
        ``nu``.

    Returns
    -------
    float
        ``K`` (N/m^1.5).

    Examples
    --------
    A 10 mm steel ball on a flat (``Sigma rho = 2/R``, circular contact),
    against ``K = (4/3) E* sqrt(R)`` with ``E* = E / (2 (1 - nu^2))``:

    >>> k = contact_stiffness(2 / 5e-3, 0.0)
    >>> e_star = 208e9 / (2 * (1 - 0.3**2))
    >>> print(f"{k / (4 / 3 * e_star * math.sqrt(5e-3)):.6f}")
    1.000000
    """
    delta_star = dimensionless_deflection(ellipticity(curvature_difference))
    modulus = 2.0**1.5 * youngs_modulus / (3.0 * (1.0 - poisson_ratio**2))
    return modulus / (delta_star**1.5 * math.sqrt(curvature_sum))


def series_stiffness(k_inner: float, k_outer: float) -> float:
    """``K_n`` of a ball loaded through two contacts in series (the approaches add).

    Examples
    --------
    Two equal contacts in series are ``2^1.5`` times softer:

    >>> print(f"{series_stiffness(1.0, 1.0) * 2**1.5:.6f}")
    1.000000
    """
    return (k_inner ** (-2.0 / 3.0) + k_outer ** (-2.0 / 3.0)) ** -1.5


# ---------------------------------------------------------------------------
# Contact stress of one ball contact
# ---------------------------------------------------------------------------

@dataclass(frozen=True)
class ContactEllipse:
    """The contact ellipse of a Hertz point contact and the pressure at its centre.

    Attributes
    ----------
    semi_major : float
        ``a`` (m): across the groove for a ball on a raceway.
    semi_minor : float
        ``b = a / kappa`` (m): along the rolling direction.
    max_pressure : float
        ``p_max = 3 Q / (2 pi a b)`` (Pa), the contact stress of ISO 76.
    """

    semi_major: float
    semi_minor: float
    max_pressure: float


def contact_ellipse(load: float, curvature_sum: float, curvature_difference: float,
                    youngs_modulus: float = STEEL_YOUNGS_MODULUS,
                    poisson_ratio: float = STEEL_POISSON_RATIO) -> ContactEllipse:
    """Semi-axes and maximum pressure of a Hertz point contact under ``load``.

    Both bodies are of the same material. With the exact ellipticity
    ``kappa`` (:func:`ellipticity`) and the complete elliptic integral of the
    second kind ``E`` of parameter ``m = 1 - 1/kappa^2`` (SciPy's
    :func:`~scipy.special.ellipe` takes ``m = k^2``), Harris's dimensionless
    semi-axes ``a* = (2 kappa^2 E / pi)^(1/3)`` and ``b* = (2 E / (pi kappa))^(1/3)``
    give [1] (*Contact stress and deformation*)::

        a = a* c,  b = b* c,  c = (3 Q / (2 Sigma rho) * 2 (1 - nu^2) / E_young)^(1/3)
        p_max = 3 Q / (2 pi a b)

    so that ``p_max`` grows as ``Q^(1/3)``. For a sphere of radius ``R`` on a
    plane (``kappa = 1``, ``E = pi/2``) this is the classical
    ``a^3 = 3 Q R / (4 E*)``, ``E* = E_young / (2 (1 - nu^2))``.

    Parameters
    ----------
    load : float
        Contact load ``Q >= 0`` (N).
    curvature_sum, curvature_difference : float
        ``Sigma rho`` (1/m, ``> 0``) and ``F(rho)`` in ``[0, 1)``
        (:func:`raceway_curvatures`).
    youngs_modulus, poisson_ratio : float
        ``E_young`` (Pa) and ``nu`` of both bodies.

    Returns
    -------
    ContactEllipse
        All zero for ``Q = 0``.

    Raises
    ------
    ValueError
        For a negative or non-finite load, ``Sigma rho <= 0`` or ``F(rho)``
        outside ``[0, 1)``.

    Examples
    --------
    A 10 mm steel ball pressed on a flat with 1 kN, against the closed form
    ``p_max = (6 Q E*^2 / (pi^3 R^2))^(1/3)``:

    >>> c = contact_ellipse(1000.0, 2 / 5e-3, 0.0)
    >>> e_star = 208e9 / (2 * (1 - 0.3**2))
    >>> closed = (6 * 1000.0 * e_star**2 / (math.pi**3 * 5e-3**2)) ** (1 / 3)
    >>> print(f"{c.max_pressure / 1e6:.0f} MPa, ratio {c.max_pressure / closed:.12f}")
    4659 MPa, ratio 1.000000000000
    >>> print(f"a = b = {c.semi_major * 1e3:.4f} mm")
    a = b = 0.3201 mm
    """
    _require(_is_number(load) and load >= 0, "load", load, "a finite number >= 0 (N)")
    _require(_is_number(curvature_sum) and curvature_sum > 0, "curvature_sum",
             curvature_sum, "a finite number > 0 (1/m)")
    kappa = ellipticity(curvature_difference)
    e = float(ellipe(1.0 - 1.0 / kappa**2))  # parameter m = 1 - 1/kappa^2, not modulus
    scale = (3.0 * load / (2.0 * curvature_sum) * 2.0 * (1.0 - poisson_ratio**2)
             / youngs_modulus) ** (1.0 / 3.0)
    a = (2.0 * kappa**2 * e / math.pi) ** (1.0 / 3.0) * scale
    b = (2.0 * e / (math.pi * kappa)) ** (1.0 / 3.0) * scale
    if load == 0.0:
        return ContactEllipse(0.0, 0.0, 0.0)
    return ContactEllipse(a, b, 1.5 * load / (math.pi * a * b))


def contact_load_at_pressure(pressure: float, curvature_sum: float,
                             curvature_difference: float,
                             youngs_modulus: float = STEEL_YOUNGS_MODULUS,
                             poisson_ratio: float = STEEL_POISSON_RATIO) -> float:
    """Contact load ``Q`` whose maximum Hertz pressure is ``pressure`` (N).

    The inverse of :func:`contact_ellipse`: ``p_max`` grows as ``Q^(1/3)``,
    so ``Q = (pressure / p_max(1 N))^3`` newtons exactly.

    Examples
    --------
    >>> s, f = raceway_curvatures(11.5e-3, 43.5e-3, 0.52, inner=True)
    >>> q = contact_load_at_pressure(4200e6, s, f)
    >>> print(f"{q:.1f} N -> {contact_ellipse(q, s, f).max_pressure / 1e6:.3f} MPa")
    8144.5 N -> 4200.000 MPa
    """
    _require(_is_number(pressure) and pressure > 0, "pressure", pressure,
             "a finite number > 0 (Pa)")
    unit = contact_ellipse(1.0, curvature_sum, curvature_difference, youngs_modulus,
                           poisson_ratio).max_pressure
    return (pressure / unit) ** 3


def raceway_contact(load: float, ball_diameter: float, pitch_diameter: float,
                    groove_ratio: float, inner: bool,
                    youngs_modulus: float = STEEL_YOUNGS_MODULUS,
                    poisson_ratio: float = STEEL_POISSON_RATIO) -> ContactEllipse:
    """Contact ellipse and maximum pressure of a ball loaded with ``load`` on one raceway.

    :func:`raceway_curvatures` then :func:`contact_ellipse`; the arguments
    are theirs (``inner`` True for the inner ring, False for the outer).

    Examples
    --------
    The 7-ball bearing of the module's example, one ball with 1 kN: the
    inner contact (convex race, tighter groove) is the more stressed.

    >>> for inner in (True, False):
    ...     c = raceway_contact(1000.0, 11.5e-3, 43.5e-3, 0.52 if inner else 0.53, inner)
    ...     print(f"a = {c.semi_major * 1e3:.3f} mm, b = {c.semi_minor * 1e3:.3f} mm, "
    ...           f"p_max = {c.max_pressure / 1e6:.0f} MPa")
    a = 1.497 mm, b = 0.153 mm, p_max = 2088 MPa
    a = 1.221 mm, b = 0.220 mm, p_max = 1777 MPa
    """
    total, difference = raceway_curvatures(ball_diameter, pitch_diameter, groove_ratio, inner)
    return contact_ellipse(load, total, difference, youngs_modulus, poisson_ratio)


# ---------------------------------------------------------------------------
# The ball set
# ---------------------------------------------------------------------------

def ball_angles(cage_angle: float, balls: int) -> np.ndarray:
    """Angular positions ``psi_j = cage_angle + 2 pi j / Z`` of the balls (rad).

    >>> np.round(ball_angles(0.0, 4) / np.pi, 3).tolist()
    [0.0, 0.5, 1.0, 1.5]
    """
    return cage_angle + 2.0 * np.pi * np.arange(balls) / balls


def ball_loads(displacement: np.ndarray, cage_angle: float, k_n: float, balls: int,
               clearance: float) -> np.ndarray:
    """Load ``Q_j = K_n max(d . e_j - P_d / 2, 0)^1.5`` of every ball (N).

    Parameters
    ----------
    displacement : array_like, shape (2,)
        Inner ring's displacement ``d`` from the outer ring's centre (m).
    cage_angle : float
        Angle of ball 0 (rad).
    k_n : float
        Ball's load-deflection constant ``K_n`` (N/m^1.5).
    balls : int
        Number of balls ``Z``.
    clearance : float
        Diametral internal clearance ``P_d`` (m).

    Returns
    -------
    numpy.ndarray, shape (balls,)

    Examples
    --------
    Three balls, 1 um past a clearance of 2 um, straight onto ball 0:

    >>> ball_loads(np.array([2e-6, 0.0]), 0.0, 1e10, 3, 2e-6).round(6).tolist()
    [10.0, 0.0, 0.0]
    """
    psi = ball_angles(cage_angle, balls)
    delta = displacement[0] * np.cos(psi) + displacement[1] * np.sin(psi) - 0.5 * clearance
    return k_n * np.maximum(delta, 0.0) ** 1.5


def ball_set_force(displacement: np.ndarray, cage_angle: float, k_n: float, balls: int,
                   clearance: float, velocity: np.ndarray | None = None,
                   damping: float = 0.0) -> np.ndarray:
    """Force of the ball set on the inner ring, ``-sum_j Q_j e_j`` (N).

    Not validated: it is meant for the inner loop of a simulation. The
    arguments are those of :func:`ball_loads`; with the inner ring's
    ``velocity`` (m/s) and a Hunt-Crossley ``damping`` ``alpha`` (s/m), each
    loaded ball carries ``max(Q_j (1 + alpha v . e_j), 0)``.

    Returns
    -------
    numpy.ndarray, shape (2,)
        The restoring force ``(Fx, Fy)`` on the inner ring; zero while the
        displacement stays within the clearance.

    Examples
    --------
    >>> ball_set_force(np.array([2e-6, 0.0]), 0.0, 1e10, 3, 2e-6).round(6).tolist()
    [-10.0, -0.0]
    >>> ball_set_force(np.array([0.5e-6, 0.0]), 0.0, 1e10, 3, 2e-6).tolist()
    [-0.0, -0.0]
    >>> ball_set_force(np.array([2e-6, 0.0]), 0.0, 1e10, 3, 2e-6, velocity=np.array([0.1, 0.0]),
    ...                damping=5.0).round(6).tolist()
    [-15.0, -0.0]
    """
    psi = ball_angles(cage_angle, balls)
    q = ball_loads(displacement, cage_angle, k_n, balls, clearance)
    if velocity is not None:
        rate = velocity[0] * np.cos(psi) + velocity[1] * np.sin(psi)
        q = np.maximum(q * (1.0 + damping * rate), 0.0)
    return -np.array([q @ np.cos(psi), q @ np.sin(psi)])


def _require(ok: bool, name: str, value: object, allowed: str) -> None:
    if not ok:
        raise ParameterError(name, value, allowed)


def _is_number(value: object) -> bool:
    """A finite real number (not a bool, which would pass for 0 or 1)."""
    return (isinstance(value, int | float | np.integer | np.floating)
            and not isinstance(value, bool) and math.isfinite(value))


def _check_balls(balls: object) -> None:
    _require(isinstance(balls, int | np.integer) and not isinstance(balls, bool)
             and balls >= 3, "balls", balls, "an integer >= 3 (fewer cannot hold the ring)")


def _check_clearance(clearance: object) -> None:
    _require(_is_number(clearance) and clearance >= 0, "clearance", clearance,
             "a finite number >= 0 (m, diametral)")


def _check_ball_set(load: float, k_n: float, balls: int, clearance: float) -> None:
    _require(_is_number(load) and load >= 0, "load", load, "a finite number >= 0 (N)")
    _require(_is_number(k_n) and k_n > 0, "k_n", k_n, "a finite number > 0 (N/m^1.5)")
    _check_balls(balls)
    _check_clearance(clearance)


def _magnitude(direction: float, load: float, load_angle: float, cage_angle: float,
               k_n: float, balls: int, clearance: float) -> float:
    """The ``s`` at which the balls balance the load's component along ``direction``."""
    e = np.array([math.cos(direction), math.sin(direction)])
    target = load * math.cos(load_angle - direction)  # > 0: |angle| <= pi/Z <= pi/3

    def excess(s: float) -> float:
        return -ball_set_force(s * e, cage_angle, k_n, balls, clearance) @ e - target

    # Below s_lo no ball touches; at s_hi the most loaded ball alone pushes
    # twice the load along e (every loaded ball pushes along +e), a margin
    # that keeps the bracket safe from rounding.
    reach = float(np.max(np.cos(ball_angles(cage_angle, balls) - direction)))
    s_lo = 0.5 * clearance / reach
    s_hi = (0.5 * clearance + (2.0 * load / (k_n * reach)) ** (2.0 / 3.0)) / reach
    return brentq(excess, s_lo, s_hi, xtol=_RTOL * s_hi, rtol=_RTOL)


def equilibrium_displacement(load: float, k_n: float, balls: int, clearance: float,
                             load_angle: float = 0.0, cage_angle: float = 0.0) -> np.ndarray:
    """Displacement of the inner ring at which the ball set carries a radial load.

    Parameters
    ----------
    load : float
        Magnitude ``W >= 0`` of the radial load on the inner ring (N).
    k_n : float
        Ball's load-deflection constant ``K_n`` (N/m^1.5).
    balls : int
        Number of balls ``Z >= 3``.
    clearance : float
        Diametral internal clearance ``P_d >= 0`` (m).
    load_angle : float
        Direction of the load (rad).
    cage_angle : float
        Angle of ball 0 (rad).

    Returns
    -------
    numpy.ndarray, shape (2,)
        ``d`` with ``ball_set_force(d, ...) = -W (cos load_angle, sin load_angle)``.
        For ``W = 0`` the ring is centred (any ``d`` within the clearance
        is an equilibrium).

    Raises
    ------
    ValueError
        For a negative or non-finite load, ``k_n <= 0``, fewer than three
        balls or a negative clearance.

    Examples
    --------
    A load a quarter pitch off ball 0 also moves the ring slightly sideways:

    >>> d = equilibrium_displacement(1000.0, 1e10, 7, 0.0, load_angle=np.pi / 14)
    >>> f = ball_set_force(d, 0.0, 1e10, 7, 0.0)
    >>> np.allclose(f, [-1000 * np.cos(np.pi / 14), -1000 * np.sin(np.pi / 14)])
    True
    """
    _check_ball_set(load, k_n, balls, clearance)
    if load == 0.0:
        return np.zeros(2)
    pitch = 2.0 * math.pi / balls
    # The ball nearest the load line and the load's offset from it in (-pitch/2, pitch/2].
    nearest = cage_angle + round((load_angle - cage_angle) / pitch) * pitch
    offset = load_angle - nearest

    def magnitude(direction: float) -> float:
        return _magnitude(direction, load, load_angle, cage_angle, k_n, balls, clearance)

    def sideways(direction: float) -> float:
        # Balls' plus load's force across `direction`; zero at equilibrium.
        e = np.array([math.cos(direction), math.sin(direction)])
        normal = np.array([-e[1], e[0]])
        force = ball_set_force(magnitude(direction) * e, cage_angle, k_n, balls, clearance)
        return force @ normal + load * math.sin(load_angle - direction)

    # On a ball or midway between two the ring moves straight along the load
    # (symmetry). Within _SNAP of them rounding could spoil the bracket's
    # signs, and the sideways shift is negligible anyway.
    if abs(offset) < _SNAP:
        direction = nearest
    elif 0.5 * pitch - abs(offset) < _SNAP:
        direction = load_angle
    else:
        # The displacement lies between the ball and the midpoint on the load's side.
        midpoint = nearest + math.copysign(0.5 * pitch, offset)
        direction = brentq(sideways, min(nearest, midpoint), max(nearest, midpoint),
                           xtol=1e-15, rtol=_RTOL)
    return magnitude(direction) * np.array([math.cos(direction), math.sin(direction)])


def radial_deflection(load: float, k_n: float, balls: int, clearance: float,
                      load_angle: float = 0.0) -> float:
    """Deflection of the inner ring along a radial load, ball 0 at angle 0 (m).

    Parameters are those of :func:`equilibrium_displacement` (with
    ``cage_angle = 0``: ``load_angle = 0`` puts the load on a ball,
    ``pi / Z`` midway between two). For a load on a ball or midway the
    perpendicular displacement vanishes by symmetry; otherwise it is small
    and is not part of the result.

    Examples
    --------
    With zero clearance the deflection grows as ``W^(2/3)``:

    >>> d1 = radial_deflection(1000.0, 1e10, 8, 0.0)
    >>> d8 = radial_deflection(8000.0, 1e10, 8, 0.0)
    >>> print(f"{d8 / d1:.6f}")
    4.000000
    >>> print(f"{radial_deflection(1000.0, 1e10, 8, 20e-6) * 1e6:.3f} um")
    26.160 um
    """
    d = equilibrium_displacement(load, k_n, balls, clearance, load_angle)
    return float(d @ np.array([math.cos(load_angle), math.sin(load_angle)]))


# ---------------------------------------------------------------------------
# Basic dynamic load rating (ISO 281)
# ---------------------------------------------------------------------------

# ISO 281:2007, Table 2, fc of single-row radial contact groove ball bearings
# against Dw cos(alpha) / Dpw = 0.01, 0.02, ..., 0.40 (the values as
# transcribed in two separate public implementations of the standard; the
# tests check them against a catalogue rating).
_FC_RATIO = np.linspace(0.01, 0.40, 40)
_FC = np.array([
    29.1, 35.8, 40.3, 43.8, 46.7, 49.1, 51.1, 52.8, 54.3, 55.5,
    56.6, 57.5, 58.2, 58.8, 59.3, 59.6, 59.8, 59.9, 60.0, 59.9,
    59.8, 59.6, 59.3, 59.0, 58.6, 58.2, 57.7, 57.1, 56.6, 56.0,
    55.3, 54.6, 53.9, 53.2, 52.4, 51.7, 50.9, 50.0, 49.2, 48.4,
])
#: ISO 281's rating factor b_m of deep-groove (radial contact groove) ball bearings.
DEEP_GROOVE_RATING_FACTOR = 1.3
# ISO 281's ball formula with Dw^1.8 holds up to 25.4 mm balls (m).
_DW_MAX_281 = 25.4e-3


def dynamic_load_rating(balls: int, ball_diameter: float, pitch_diameter: float) -> float:
    """Basic dynamic radial load rating ``C_r`` of a single-row deep-groove ball bearing (N).

    ISO 281 for radial ball bearings with ``D_w <= 25.4 mm`` [3]::

        C_r = b_m f_c (i cos alpha)^0.7 Z^(2/3) D_w^1.8      (D_w in mm, C_r in N)

    with one row (``i = 1``), ``alpha = 0``, ``b_m = 1.3`` and ``f_c``
    interpolated linearly in ISO 281's table against ``D_w cos(alpha) / D_pw``
    (0.01 to 0.40). Neither the groove conformities nor the elastic
    constants enter: the rating is the standard's, for bearing steel of
    conventional quality. Catalogue values of premium bearing lines exceed
    it (their makers use adjusted factors).

    Parameters
    ----------
    balls : int
        ``Z >= 3``.
    ball_diameter, pitch_diameter : float
        ``D_w <= 25.4 mm`` and ``D_pw`` (m), ``D_w / D_pw`` in ``[0.01, 0.40]``.

    Raises
    ------
    ValueError
        Outside those ranges (the formula for larger balls, with
        ``D_w^1.4``, is not implemented).

    Examples
    --------
    A 6205 (nine 7.94 mm balls on a 39.04 mm pitch circle):

    >>> print(f"{dynamic_load_rating(9, 7.94e-3, 39.04e-3) / 1e3:.2f} kN")
    14.03 kN
    """
    _check_balls(balls)
    _positive("ball_diameter", ball_diameter, "m")
    _positive("pitch_diameter", pitch_diameter, "m")
    _require(ball_diameter <= _DW_MAX_281, "ball_diameter", ball_diameter,
             "<= 25.4e-3 m (ISO 281's D_w^1.8 formula; larger balls are not implemented)")
    ratio = ball_diameter / pitch_diameter
    _require(_FC_RATIO[0] - 1e-12 <= ratio <= _FC_RATIO[-1] + 1e-12, "pitch_diameter",
             pitch_diameter, f"such that ball_diameter / pitch_diameter is in [0.01, 0.40] "
             f"(ISO 281's f_c table), not {ratio:.4g}")
    f_c = float(np.interp(ratio, _FC_RATIO, _FC))
    return DEEP_GROOVE_RATING_FACTOR * f_c * balls ** (2.0 / 3.0) * (ball_diameter * 1e3) ** 1.8


# ---------------------------------------------------------------------------
# The bearing's geometry in one value
# ---------------------------------------------------------------------------

def _positive(name: str, value: object, unit: str) -> None:
    _require(_is_number(value) and value > 0, name, value, f"a finite number > 0 ({unit})")


@dataclass(frozen=True)
class BallSet:
    """The ball set of a radial deep-groove ball bearing (contact angle 0).

    Parameters
    ----------
    balls : int
        Number of balls ``Z >= 3``.
    ball_diameter : float
        ``Dw`` (m).
    pitch_diameter : float
        ``Dpw > Dw`` (m).
    clearance : float
        Diametral internal clearance ``P_d >= 0`` (m).
    inner_groove_ratio, outer_groove_ratio : float
        Groove curvature ratios ``r / Dw``, ``> 0.5`` (typical defaults).
    youngs_modulus : float
        ``E`` of rings and balls (Pa); bearing steel by default.
    poisson_ratio : float
        ``nu`` of rings and balls, in ``(-1, 0.5)``.

    Raises
    ------
    ValueError
        For fewer than three balls, ``Dw >= Dpw``, a groove ratio ``<= 0.5``,
        a negative clearance or a non-finite value.

    Examples
    --------
    >>> bearing = BallSet(7, 11.5e-3, 43.5e-3, clearance=10e-6)
    >>> print(f"{bearing.cage_ratio:.4f}")
    0.3678
    >>> bearing.force(np.array([4e-6, 0.0]), 0.0).tolist()
    [-0.0, -0.0]
    >>> BallSet(2, 11.5e-3, 43.5e-3, 0.0)  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    ambcontact.errors.ParameterError: balls = 2: must be an integer >= 3 ...
    """

    balls: int
    ball_diameter: float
    pitch_diameter: float
    clearance: float
    inner_groove_ratio: float = INNER_GROOVE_RATIO
    outer_groove_ratio: float = OUTER_GROOVE_RATIO
    youngs_modulus: float = STEEL_YOUNGS_MODULUS
    poisson_ratio: float = STEEL_POISSON_RATIO

    def __post_init__(self) -> None:
        _check_balls(self.balls)
        _positive("ball_diameter", self.ball_diameter, "m")
        _positive("pitch_diameter", self.pitch_diameter, "m")
        _require(self.pitch_diameter > self.ball_diameter, "pitch_diameter",
                 self.pitch_diameter, f"> ball_diameter = {self.ball_diameter!r} (m)")
        _check_clearance(self.clearance)
        for name in ("inner_groove_ratio", "outer_groove_ratio"):
            ratio = getattr(self, name)
            _require(_is_number(ratio) and ratio > 0.5, name, ratio,
                     "a finite number > 0.5 (the groove radius exceeds the ball's)")
        _positive("youngs_modulus", self.youngs_modulus, "Pa")
        nu = self.poisson_ratio
        _require(_is_number(nu) and -1 < nu < 0.5, "poisson_ratio", nu,
                 "a number in (-1, 0.5)")

    def _contact(self, inner: bool) -> float:
        return contact_stiffness(*self._curvatures(inner), self.youngs_modulus,
                                 self.poisson_ratio)

    @cached_property
    def inner_contact_stiffness(self) -> float:
        """``K_i`` of a ball on the inner raceway (N/m^1.5)."""
        return self._contact(inner=True)

    @cached_property
    def outer_contact_stiffness(self) -> float:
        """``K_o`` of a ball on the outer raceway (N/m^1.5)."""
        return self._contact(inner=False)

    @cached_property
    def stiffness_constant(self) -> float:
        """``K_n`` of one ball between the two rings (N/m^1.5), computed once."""
        return series_stiffness(self.inner_contact_stiffness, self.outer_contact_stiffness)

    @property
    def cage_ratio(self) -> float:
        """Cage speed over inner-ring speed with the outer ring fixed, ``(1 - Dw/Dpw)/2``."""
        return 0.5 * (1.0 - self.ball_diameter / self.pitch_diameter)

    def force(self, displacement: np.ndarray, cage_angle: float) -> np.ndarray:
        """Restoring force on the inner ring (N), see :func:`ball_set_force`."""
        return ball_set_force(displacement, cage_angle, self.stiffness_constant, self.balls,
                              self.clearance)

    def deflection(self, load: float, load_angle: float = 0.0) -> float:
        """Deflection along a radial load (m), see :func:`radial_deflection`."""
        return radial_deflection(load, self.stiffness_constant, self.balls, self.clearance,
                                 load_angle)

    # -- contact stress and load ratings ------------------------------------

    def _curvatures(self, inner: bool) -> tuple[float, float]:
        ratio = self.inner_groove_ratio if inner else self.outer_groove_ratio
        return raceway_curvatures(self.ball_diameter, self.pitch_diameter, ratio, inner)

    def contact(self, ball_load: float, inner: bool = True) -> ContactEllipse:
        """Contact ellipse and pressure of a ball carrying ``ball_load`` (N) on one ring.

        See :func:`raceway_contact`; ``inner`` selects the inner (True) or
        outer (False) raceway.
        """
        return contact_ellipse(ball_load, *self._curvatures(inner), self.youngs_modulus,
                               self.poisson_ratio)

    def max_contact_pressure(self, ball_load: float) -> float:
        """The larger of the inner and outer ``p_max`` of a ball carrying ``ball_load`` (Pa).

        For a simulation's peak ball load, to compare with
        :data:`STATIC_RATING_PRESSURE`.
        """
        return max(self.contact(ball_load, inner).max_pressure for inner in (True, False))

    def _ball_load_at(self, pressure: float) -> float:
        """Ball load at which the more stressed of the two contacts reaches ``pressure``."""
        return min(contact_load_at_pressure(pressure, *self._curvatures(inner),
                                            self.youngs_modulus, self.poisson_ratio)
                   for inner in (True, False))

    @cached_property
    def static_ball_load(self) -> float:
        """Ball load ``Q_0`` that brings the more stressed contact to 4200 MPa (N).

        The larger of the inner and outer pressures counts (usually the
        inner one; with a very small ``Dw / Dpw`` the outer ring's more
        open groove can be the critical one).
        """
        return self._ball_load_at(STATIC_RATING_PRESSURE)

    @cached_property
    def static_load_rating(self) -> float:
        """Basic static radial load rating ``C_0r`` by ISO 76's definition (N).

        The radial load that produces :data:`STATIC_RATING_PRESSURE` at the
        centre of the most heavily loaded ball/raceway contact, with ISO 76's
        load distribution ``Q_max = 5 F_r / Z`` [2]: ``C_0r = Z Q_0 / 5``
        (:attr:`static_ball_load`). The clearance does not enter, as in the
        standard; :meth:`static_load_limit` solves the set's own equilibrium.
        """
        return self.balls * self.static_ball_load / STATIC_LOAD_FACTOR

    def static_load_limit(self, pressure: float = STATIC_RATING_PRESSURE,
                          load_angle: float = 0.0) -> float:
        """Radial load at which the most heavily loaded contact reaches ``pressure`` (N).

        The load distribution is the model's equilibrium with the set's own
        clearance (:func:`equilibrium_displacement`, cage angle 0, so
        ``load_angle = 0`` loads a ball directly, the worst case), not
        ISO 76's ``Q_max = 5 F_r / Z``. With zero clearance it exceeds
        :attr:`static_load_rating` by ``5 / (Z Q_max / F_r)``, about
        ``5 / 4.37``; a clearance lowers it.

        Raises
        ------
        ValueError
            For a pressure that is not a finite number ``> 0``, or a
            non-finite load angle.
        """
        _require(_is_number(load_angle), "load_angle", load_angle, "a finite number (rad)")
        target = self._ball_load_at(pressure)
        k_n, balls, clearance = self.stiffness_constant, self.balls, self.clearance

        def excess(load: float) -> float:
            d = equilibrium_displacement(load, k_n, balls, clearance, load_angle)
            return float(ball_loads(d, 0.0, k_n, balls, clearance).max()) - target

        # Z Q_max >= F_r always, so 2 Z Q_0 overshoots; F_r = 0 loads no ball.
        return brentq(excess, 0.0, 2.0 * balls * target, xtol=1e-12 * target, rtol=1e-12)

    @cached_property
    def dynamic_load_rating(self) -> float:
        """Basic dynamic radial load rating ``C_r`` by ISO 281 (N), see :func:`dynamic_load_rating`.

        Raises ``ValueError`` on access for balls over 25.4 mm or
        ``Dw / Dpw`` outside ``[0.01, 0.40]``.
        """
        return dynamic_load_rating(self.balls, self.ball_diameter, self.pitch_diameter)


# ---------------------------------------------------------------------------
# The journal in the race's bore (conformal line contact)
# ---------------------------------------------------------------------------

#: Default steel of the journal contact (shaft and race), Young's modulus (Pa)
#: and Poisson ratio.
JOURNAL_YOUNGS_MODULUS = 2.1e11
JOURNAL_POISSON_RATIO = 0.3
#: Exponent of the engine's ``hertz`` and ``hunt-crossley`` contact laws.
HERTZ_EXPONENT = 1.5
# Loads sampled (log-spaced) for the least-squares fit of a Hertz constant.
_FIT_SAMPLES = 257
# Below this distance 1 - e^2 s from the branch point of W_{-1}, its series.
_BRANCH = 1e-6


@dataclass(frozen=True)
class _JournalPair:
    """The elastic pair of :func:`journal_contact_load`, load per unit length ``P``.

    ``delta = (P / (pi E*)) (ln(A / P) - 1)``: Johnson's compression of both
    bodies, ``sum_i P h_i / pi (2 ln(4 R_i / b) - 1)`` with ``h_i = (1 -
    nu_i^2) / E_i`` and ``b^2 = 4 P R* / (pi E*)``, ``1/E* = h_1 + h_2``,
    ``R* = R_1 R_2 / c``, collected into one logarithm.
    """

    modulus: float  # E* (Pa)
    log_a: float  # ln A, A in N/m
    radius: float  # R* (m)

    @classmethod
    def of(cls, journal_radius: float, clearance: float, e1: float, nu1: float, e2: float,
           nu2: float) -> _JournalPair:
        h1, h2 = (1.0 - nu1**2) / e1, (1.0 - nu2**2) / e2
        h = h1 + h2
        r1, r2 = journal_radius, journal_radius + clearance
        radius = r1 * r2 / clearance
        log_a = (2.0 * (h1 * math.log(4.0 * r1) + h2 * math.log(4.0 * r2)) / h
                 - math.log(4.0 * radius * h / math.pi))
        return cls(1.0 / h, log_a, radius)

    @property
    def deflection_limit(self) -> float:
        """Largest approach of the model (m), at ``P = A / e^2`` (beyond, it turns back)."""
        return math.exp(self.log_a - 2.0) / (math.pi * self.modulus)

    def deflection(self, load_per_length: np.ndarray) -> np.ndarray:
        p = np.asarray(load_per_length, dtype=float)
        safe = np.where(p > 0.0, p, 1.0)
        return np.where(p > 0.0, safe / (math.pi * self.modulus)
                        * (self.log_a - np.log(safe) - 1.0), 0.0)

    def load(self, delta: np.ndarray) -> np.ndarray:
        # x = P / A solves x (-ln x - 1) = s = pi E* delta / A: x = -s / W_{-1}(-e s).
        s = np.maximum(np.asarray(delta, dtype=float), 0.0) * (
            math.pi * self.modulus * math.exp(-self.log_a))
        q = np.maximum(1.0 - math.e**2 * s, 0.0)  # 0 at the branch point -1/e
        p = np.sqrt(2.0 * q)
        near = -1.0 - p - p**2 / 3.0 - 11.0 * p**3 / 72.0 - 43.0 * p**4 / 540.0
        with np.errstate(divide="ignore", invalid="ignore"):
            w = np.where(q < _BRANCH, near, lambertw(-math.e * s, -1).real)
            x = np.where(s > 0.0, np.minimum(-s / w, math.exp(-2.0)), 0.0)
        return math.exp(self.log_a) * x

    def half_width(self, load_per_length: float) -> float:
        return math.sqrt(4.0 * load_per_length * self.radius / (math.pi * self.modulus))


def _journal_pair(journal_radius: float, clearance: float, length: float, e1: float,
                  nu1: float, e2: float, nu2: float) -> _JournalPair:
    _positive("journal_radius", journal_radius, "m")
    _positive("clearance", clearance, "m, radial")
    _positive("length", length, "m")
    for name, e, nu in (("journal", e1, nu1), ("race", e2, nu2)):
        _positive(f"{name}_youngs_modulus", e, "Pa")
        _require(_is_number(nu) and -1.0 < nu <= 0.5, f"{name}_poisson_ratio", nu,
                 "a number in (-1, 0.5]")
    return _JournalPair.of(journal_radius, clearance, e1, nu1, e2, nu2)


def journal_contact_load(delta: float | np.ndarray, journal_radius: float, clearance: float,
                         length: float,
                         journal_youngs_modulus: float = JOURNAL_YOUNGS_MODULUS,
                         journal_poisson_ratio: float = JOURNAL_POISSON_RATIO,
                         race_youngs_modulus: float = JOURNAL_YOUNGS_MODULUS,
                         race_poisson_ratio: float = JOURNAL_POISSON_RATIO,
                         ) -> float | np.ndarray:
    r"""Load of the journal pressed into the race's bore by ``delta`` (N), Johnson's model.

    A journal of radius ``R_1`` in a bore of radius ``R_2 = R_1 + c`` along
    a length ``L`` (the race's width), both bodies elastic. With the load
    per unit length ``P = F / L``, ``h_i = (1 - nu_i^2) / E_i``, the contact
    modulus ``1/E* = h_1 + h_2`` and the relative radius ``R* = R_1 R_2 /
    c``, the Hertz half-width of the contact is ``b^2 = 4 P R* / (pi E*)``
    and each body's centre approaches the contact by ``P h_i / pi (2
    ln(4 R_i / b) - 1)`` [4], so

    .. math:: \delta = \sum_i \frac{P h_i}{\pi}
              \left(2 \ln\frac{4 R_i}{b} - 1\right)
              = \frac{P}{\pi E^*}\left(\ln\frac{A}{P} - 1\right),

    with ``A`` from the radii and the elastic constants; for equal elastic
    constants ``A = 4 pi E* c`` and this is the Johnson model of Pereira et
    al. [5], ``delta = F / (pi L E*) (ln(4 pi L E* c / F) - 1)``, in which
    the journal's radius drops out (it sets only ``b``). It is inverted in
    closed form: ``P = -A s / W_{-1}(-e s)``, ``s = pi E* delta / A``
    (Lambert's ``W`` on its lower branch, the one on which the load grows
    with ``delta``). The load is exactly proportional to ``L`` and close
    to linear in ``delta``: its local exponent ``d ln F / d ln delta =
    (Lambda - 1) / (Lambda - 2)``, ``Lambda = ln(A / P)``, tends to 1 as
    the load vanishes (about 1.17 for the steel journal of ``rigid-body-
    ball`` at 2 kN).

    The model holds while ``b`` is small against ``R_1`` (Hertz's
    assumption; see :attr:`JournalContactFit.max_half_width`), and up to
    ``delta = A / (pi E* e^2)``, where its deflection stops growing with
    the load.

    Parameters
    ----------
    delta : float or array_like
        Penetration (m): the approach of the journal's and the bore's
        centres beyond first touch, the engine's ``|z - z_B| - c_r``; no
        force where ``delta <= 0``.
    journal_radius : float
        ``R_1 > 0`` (m).
    clearance : float
        Radial clearance ``c = R_2 - R_1 > 0`` (m).
    length : float
        Contact length ``L > 0`` (m), the race's width.
    journal_youngs_modulus, journal_poisson_ratio : float
        ``E_1`` (Pa) and ``nu_1`` of the shaft (steel by default).
    race_youngs_modulus, race_poisson_ratio : float
        ``E_2`` (Pa) and ``nu_2`` of the race (steel by default).

    Returns
    -------
    float or numpy.ndarray
        ``F`` (N), of the shape of ``delta``.

    Notes
    -----
    The race is one elastic body bounded by its bore, as in Pereira et
    al.'s internal contact; the bending of a thin ring between the balls
    that carry it is not in the model.

    Raises
    ------
    ParameterError
        For a non-positive or non-finite geometry or modulus, a Poisson ratio
        outside ``(-1, 0.5]``, a non-finite ``delta`` or one beyond the
        model's range.

    Examples
    --------
    The journal of ``rigid-body-ball`` (25 mm, 0.25 mm clearance, a 16 mm
    race, steel) pressed in by 2.4 um, and twice as long a contact:

    >>> f = journal_contact_load(2.4e-6, 25e-3, 0.25e-3, 16e-3)
    >>> print(f"{f:.0f} N, x{journal_contact_load(2.4e-6, 25e-3, 0.25e-3, 32e-3) / f:.6f}")
    1996 N, x2.000000
    >>> journal_contact_load(np.array([-1e-6, 0.0, 1e-6]), 25e-3, 0.25e-3, 16e-3).round(1)
    array([  0. ,   0. , 726.3])
    """
    pair = _journal_pair(journal_radius, clearance, length, journal_youngs_modulus,
                         journal_poisson_ratio, race_youngs_modulus, race_poisson_ratio)
    d = np.asarray(delta, dtype=float)
    _require(bool(np.all(np.isfinite(d))), "delta", delta, "finite (m)")
    limit = pair.deflection_limit
    _require(bool(np.all(d <= limit * (1.0 + 1e-12))), "delta", delta,  # rounding at the end
             f"<= {limit:.4g} m, the largest approach of Johnson's model for this "
             "geometry (A / (pi E* e^2))")
    force = length * pair.load(d)
    return float(force) if force.ndim == 0 else force


def journal_contact_deflection(load: float | np.ndarray, journal_radius: float,
                               clearance: float, length: float,
                               journal_youngs_modulus: float = JOURNAL_YOUNGS_MODULUS,
                               journal_poisson_ratio: float = JOURNAL_POISSON_RATIO,
                               race_youngs_modulus: float = JOURNAL_YOUNGS_MODULUS,
                               race_poisson_ratio: float = JOURNAL_POISSON_RATIO,
                               ) -> float | np.ndarray:
    """Approach ``delta`` of the journal and the race's bore under a load (m).

    Johnson's formula itself, explicit in the load (the inverse of
    :func:`journal_contact_load`, whose parameters these are; ``load`` in N,
    ``>= 0``, at most the model's largest load ``L A / e^2``).

    Examples
    --------
    >>> d = journal_contact_deflection(2000.0, 25e-3, 0.25e-3, 16e-3)
    >>> print(f"{d * 1e6:.3f} um -> {journal_contact_load(d, 25e-3, 0.25e-3, 16e-3):.6f} N")
    2.404 um -> 2000.000000 N
    """
    pair = _journal_pair(journal_radius, clearance, length, journal_youngs_modulus,
                         journal_poisson_ratio, race_youngs_modulus, race_poisson_ratio)
    f = np.asarray(load, dtype=float)
    _require(bool(np.all(np.isfinite(f) & (f >= 0.0))), "load", load,
             "finite and >= 0 (N)")
    largest = length * math.exp(pair.log_a - 2.0)
    _require(bool(np.all(f <= largest * (1.0 + 1e-12))), "load", load,
             f"<= {largest:.4g} N, the largest load of Johnson's model for this geometry "
             "(L A / e^2)")
    d = pair.deflection(f / length)
    return float(d) if d.ndim == 0 else d


@dataclass(frozen=True)
class JournalContactFit:
    """A Hertz constant for the journal-on-race contact, fitted over a load range.

    Attributes
    ----------
    stiffness : float
        ``K`` (N/m^1.5) of ``F = K delta^1.5``, the engine's ``hertz`` and
        ``hunt-crossley`` laws.
    max_relative_error : float
        Largest ``|K delta^1.5 / F(delta) - 1|`` over the load range, ``F``
        Johnson's model (exact: the ratio is monotone between the range's
        ends and the model's one turning point, which are all evaluated).
    model_exponent : float
        Exponent ``n`` of the power law ``F = K_n delta^n`` that fits
        Johnson's model best over the range (least squares in log space):
        how far the contact is from Hertz's 1.5.
    load_range : tuple of float
        The loads fitted over (N).
    deflection_range : tuple of float
        The model's approaches at those loads (m).
    max_half_width : float
        Hertz half-width ``b`` of the contact at the largest load (m);
        Johnson's model assumes ``b`` small against the journal's radius.
    """

    stiffness: float
    max_relative_error: float
    model_exponent: float
    load_range: tuple[float, float]
    deflection_range: tuple[float, float]
    max_half_width: float


def journal_contact_fit(journal_radius: float, clearance: float, length: float,
                        load_range: tuple[float, float], *,
                        reference_load: float | None = None,
                        journal_youngs_modulus: float = JOURNAL_YOUNGS_MODULUS,
                        journal_poisson_ratio: float = JOURNAL_POISSON_RATIO,
                        race_youngs_modulus: float = JOURNAL_YOUNGS_MODULUS,
                        race_poisson_ratio: float = JOURNAL_POISSON_RATIO,
                        ) -> JournalContactFit:
    """The Hertz constant ``K`` that best stands in for the journal-on-race contact.

    Johnson's model (:func:`journal_contact_load`) is sampled at 257 loads
    spaced evenly in ``ln F`` over ``load_range``; ``K`` minimises the
    squared error of ``ln F`` (the geometric mean of ``F / delta^1.5``),
    or, with ``reference_load``, matches the model exactly at that load.
    For steel and sub-millimetre clearances the model grows as about
    ``delta^1.17``, not ``delta^1.5``, so a wide load range costs accuracy:
    the error is returned with ``K`` (about 17 % for a load range of 3:1,
    56 % for 20:1 at ``rigid-body-ball``'s journal).

    Parameters
    ----------
    journal_radius, clearance, length : float
        ``R_1``, radial clearance ``c`` and contact length ``L`` (the race's
        width), m, all ``> 0``.
    load_range : tuple of float
        ``(F_min, F_max)``, ``0 < F_min <= F_max`` (N), below the model's
        largest load.
    reference_load : float, optional
        Match ``K delta^1.5`` to the model at this load (N, ``> 0``)
        instead of the least-squares fit; the error is still over
        ``load_range``.
    journal_youngs_modulus, journal_poisson_ratio, race_youngs_modulus, race_poisson_ratio : float
        As :func:`journal_contact_load` (steel, 2.1e11 Pa and 0.3, by default).

    Returns
    -------
    JournalContactFit

    Raises
    ------
    ParameterError
        For invalid geometry or moduli (as :func:`journal_contact_load`), or
        a load range that is not two finite loads ``0 < F_min <= F_max``.

    Examples
    --------
    The journal of ``rigid-body-ball``, matched at 2 kN (a range of one
    load), then fitted over 1 to 3 kN:

    >>> fit = journal_contact_fit(25e-3, 0.25e-3, 16e-3, (2e3, 2e3))
    >>> print(f"K = {fit.stiffness:.4g} N/m^1.5, n = {fit.model_exponent:.3f}")
    K = 5.365e+11 N/m^1.5, n = 1.167
    >>> fit = journal_contact_fit(25e-3, 0.25e-3, 16e-3, (1e3, 3e3))
    >>> print(f"K = {fit.stiffness:.4g} N/m^1.5, within {fit.max_relative_error:.0%}, "
    ...       f"b = {fit.max_half_width * 1e3:.2f} mm")
    K = 5.599e+11 N/m^1.5, within 17%, b = 2.29 mm
    """
    pair = _journal_pair(journal_radius, clearance, length, journal_youngs_modulus,
                         journal_poisson_ratio, race_youngs_modulus, race_poisson_ratio)
    ok = isinstance(load_range, tuple | list) and len(load_range) == 2 and all(
        _is_number(f) for f in load_range)
    _require(ok and 0.0 < load_range[0] <= load_range[1], "load_range", load_range,
             "two finite loads (F_min, F_max) with 0 < F_min <= F_max (N)")
    lo, hi = float(load_range[0]), float(load_range[1])
    largest = length * math.exp(pair.log_a - 2.0)
    _require(hi < largest, "load_range", load_range,
             f"below {largest:.4g} N, the largest load of Johnson's model for this geometry")
    if reference_load is not None:
        _require(_is_number(reference_load) and 0.0 < reference_load < largest,
                 "reference_load", reference_load,
                 f"a finite load > 0 and below {largest:.4g} N")

    def approach(f: np.ndarray) -> np.ndarray:
        return pair.deflection(f / length)

    loads = np.geomspace(lo, hi, _FIT_SAMPLES) if hi > lo else np.array([lo])
    deltas = approach(loads)
    log_k = np.log(loads) - HERTZ_EXPONENT * np.log(deltas)
    if reference_load is None:
        k = float(np.exp(np.mean(log_k)))
    else:
        k = float(reference_load / approach(np.array(reference_load)) ** HERTZ_EXPONENT)
    if hi > lo:
        n = float(np.polyfit(np.log(deltas), np.log(loads), 1)[0])
    else:  # one load: the model's local exponent there
        big_lambda = pair.log_a - math.log(lo / length)
        n = (big_lambda - 1.0) / (big_lambda - 2.0)
    # K delta^1.5 / F is monotone but for one turning point, where the local
    # exponent (Lambda - 1) / (Lambda - 2) is 1.5 (Lambda = ln(A / P) = 4).
    checks = [lo, hi]
    turning = length * math.exp(pair.log_a - 4.0)
    if lo < turning < hi:
        checks.append(turning)
    checks_f = np.array(checks)
    ratio = k * approach(checks_f) ** HERTZ_EXPONENT / checks_f
    d_lo, d_hi = (float(v) for v in approach(np.array([lo, hi])))
    return JournalContactFit(stiffness=k, max_relative_error=float(np.max(np.abs(ratio - 1.0))),
                             model_exponent=n, load_range=(lo, hi),
                             deflection_range=(d_lo, d_hi),
                             max_half_width=pair.half_width(hi / length))
