"""The 8-pole AMB's force law: its coil currents and the magnet force along an axis."""

from numba import njit


@njit(cache=True, inline="always", error_model="numpy")
def coil_currents(control: float, bias: float, max_current: float) -> tuple[float, float]:
    """Currents ``(i0 + i_c, i0 - i_c)`` of the + and - magnets, clipped to ``[0, i_max]``."""
    plus = min(max(bias + control, 0.0), max_current)
    minus = min(max(bias - control, 0.0), max_current)
    return plus, minus


@njit(cache=True, inline="always", error_model="numpy")
def axis_force(displacement: float, i_plus: float, i_minus: float, k_mag: float,
               gap: float, cos_pole: float) -> float:
    """Net force of the two opposed magnets of one axis (N, positive towards +).

    One magnet pulls ``k_m i^2 / g^2`` with ``g = g0 - s cos(pole angle)``,
    ``s`` the displacement towards it.
    """
    g_plus = gap - displacement * cos_pole
    g_minus = gap + displacement * cos_pole
    return k_mag * (i_plus * i_plus / (g_plus * g_plus) - i_minus * i_minus / (g_minus * g_minus))
