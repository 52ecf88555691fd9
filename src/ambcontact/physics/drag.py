r"""Drag laws of a coasting rotor and of a rolling-element TDB's race, compiled.

- :func:`spin_drag`: the torque against a free spin, ``c0 sgn_e(Omega) +
  c1 Omega + c2 Omega |Omega|`` (windage, a bearing's or a seal's drag,
  user-given; ``docs/design.md#rotor-drop``). The constant part's sign is
  smoothed as the contact's Coulomb friction is, ``Omega / sqrt(Omega^2 +
  e^2)`` over a speed ``e``.
- :func:`palmgren_moment`: Palmgren's friction moment of a rolling bearing,
  ``M = M0 + M1`` (N m), SI in and out, the formulas of
  :mod:`ambcontact.thermal.friction_moment` (which gives them, their units
  and their references) in compiled form: ``M0 = 1e-7 f0 (nu n)^(2/3)
  d_m^3`` for ``nu n >= 2000`` (``nu`` in mm^2/s, ``n`` in rpm, ``d_m`` in
  mm, ``M`` in N mm), ``160e-7 f0 d_m^3`` below, and ``M1 = f1 P1 d_m`` with
  ``f1 = z (P1 / C0)^y`` (a radial load on a deep-groove ball bearing:
  ``P0 = P1``). Its magnitude: the race's drag turns it against the race's
  speed (``rhs._race``).

Each is compiled and cached on its own (``docs/design.md#integrator``,
"Compiled once, in parts"); :func:`palmgren_moment` keeps its Python entry
point, so that the tests call the compiled function itself.
"""

import math

from numba import njit

#: ``nu n`` (mm^2/s times rpm) below which Palmgren's ``M0`` is constant.
VISCOUS_THRESHOLD = 2000.0
#: rad/s to rpm.
RPM_PER_RAD_S = 60.0 / (2.0 * math.pi)


@njit(cache=True, error_model="numpy", _nrt=False, no_cfunc_wrapper=True)
def palmgren_moment(speed, load, pitch_diameter, viscosity, f0, z, y, static_rating):
    """Palmgren's ``M0 + M1`` (N m, >= 0) at the race's relative ``speed`` (rad/s, either
    sign) under the radial ``load`` (N, >= 0).

    ``pitch_diameter`` ``d_m`` (m), ``viscosity`` the lubricant's kinematic
    viscosity (m^2/s), ``f0`` Palmgren's viscous factor, ``z, y`` of ``f1 = z
    (P1 / C0)^y``, ``static_rating`` ``C0`` (N). At rest there is no
    viscous moment, as in :func:`ambcontact.thermal.friction_moment.viscous_moment`.
    """
    d_mm = pitch_diameter * 1e3
    n = RPM_PER_RAD_S * abs(speed)
    nu_n = viscosity * 1e6 * n
    m0 = 0.0
    if n > 0.0:
        if nu_n >= VISCOUS_THRESHOLD:
            m0 = 1e-7 * f0 * nu_n ** (2.0 / 3.0) * d_mm * d_mm * d_mm
        else:
            m0 = 160e-7 * f0 * d_mm * d_mm * d_mm
    # N mm to N m; f1 P1 d_m with d_m in m is N m already
    return 1e-3 * m0 + z * (load / static_rating) ** y * load * pitch_diameter


@njit(cache=True, error_model="numpy", _nrt=False, no_cpython_wrapper=True,
      no_cfunc_wrapper=True)
def spin_drag(speed, constant, smoothing, viscous, quadratic):
    """The drag torque against a spin ``speed`` (N m, the sign of the speed):
    ``c0 speed / sqrt(speed^2 + e^2) + c1 speed + c2 speed |speed|``, each term skipped when
    its coefficient is 0 (a viscous drag alone is ``c1 speed`` to the bit)."""
    drag = viscous * speed
    if constant != 0.0:
        drag += constant * speed / math.sqrt(speed * speed + smoothing * smoothing)
    if quadratic != 0.0:
        drag += quadratic * speed * abs(speed)
    return drag
