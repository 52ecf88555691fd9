"""Regularised Coulomb friction at the contact point."""

import math

from numba import njit


@njit(cache=True, inline="always", error_model="numpy")
def slip_velocity(vx_rel: float, vy_rel: float, nx: float, ny: float, surface_speed: float
                  ) -> float:
    """Slip of the rotor surface over the TDB along the tangent ``t = i n`` (m/s).

    ``surface_speed`` is ``Omega (R_B - c_r)``; ``(vx_rel, vy_rel)`` is the
    rotor centre velocity relative to the TDB.
    """
    return surface_speed + vy_rel * nx - vx_rel * ny


@njit(cache=True, inline="always", error_model="numpy")
def friction_force(slip: float, normal: float, mu: float, regularisation: float) -> float:
    """Tangential friction force on the rotor along ``t`` (N): ``-mu f_n`` times a smooth sign.

    The sign function ``s / sqrt(s^2 + eps^2)`` keeps the force continuous
    through zero slip.
    """
    return -mu * normal * slip / math.sqrt(slip * slip + regularisation * regularisation)
