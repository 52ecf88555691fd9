"""Rotor/TDB contact geometry and normal force laws."""

import math

from numba import njit

from .layout import LAW_HERTZ, LAW_HUNT_CROSSLEY


@njit(cache=True, inline="always", error_model="numpy")
def penetration(x: float, y: float, xb: float, yb: float, clearance: float
                ) -> tuple[float, float, float]:
    """Penetration ``|z - zB| - c_r`` and the outward unit normal ``(nx, ny)``.

    At the exact centre the normal is taken along +x (any direction is
    correct there: the rotor is far from contact).
    """
    dx = x - xb
    dy = y - yb
    r = math.sqrt(dx * dx + dy * dy)
    if r == 0.0:
        return -clearance, 1.0, 0.0
    inv_r = 1.0 / r
    return r - clearance, dx * inv_r, dy * inv_r


@njit(cache=True, inline="always", error_model="numpy")
def normal_force(delta: float, delta_rate: float, law: int, stiffness: float,
                 damping: float) -> float:
    """Normal contact force for penetration ``delta`` (never negative: contact does not pull)."""
    if delta <= 0.0:
        return 0.0
    if law == LAW_HERTZ:
        f = stiffness * delta * math.sqrt(delta) + damping * delta_rate
    elif law == LAW_HUNT_CROSSLEY:
        f = stiffness * delta * math.sqrt(delta) * (1.0 + 1.5 * damping * delta_rate)
    else:
        f = stiffness * delta + damping * delta_rate
    return max(f, 0.0)
