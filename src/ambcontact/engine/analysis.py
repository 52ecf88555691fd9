"""Numbers a user reads off a result: steady-state statistics and the JSON summary.

Conventions (``docs/design.md#conventions``): the rotating frame is the key mark's, ``w = z
exp(-i Omega t)``; angles are ``arg(w)`` in degrees in (-180, 180]; phases
are measured from the key mark.
"""

from __future__ import annotations

import math

import numpy as np

from .result import Result

CONVENTIONS = {
    "rotating_frame": "w = z exp(-i Omega t), the key-mark frame; unbalance phases are "
                      "measured from the key mark",
    "angle": "arg(w) in degrees, (-180, 180]",
    "input_phases": "measured from the key mark",
    "units": "SI; lengths in JSON keys ending _mm are millimetres",
}


def angle_deg(w: complex) -> float:
    """``arg(w)`` in degrees in (-180, 180].

    Examples
    --------
    >>> angle_deg(-1 + 0j)
    180.0
    """
    a = math.degrees(math.atan2(w.imag, w.real))
    return 180.0 if a == -180.0 else a


def _finite_last(result: Result, values: np.ndarray, n_revs: int) -> np.ndarray:
    mask = result.last_revolutions(n_revs) & np.isfinite(values.real)
    return values[mask]


def mean_contact_force(result: Result, n_revs: int = 10) -> float:
    """Mean normal contact force over the last ``n_revs`` revolutions (N)."""
    f = _finite_last(result, result.normal_force, n_revs)
    return float(f.mean()) if f.size else float("nan")


def orbit_radius_range(result: Result, n_revs: int = 10) -> tuple[float, float]:
    """Smallest and largest ``|z|`` over the last ``n_revs`` revolutions (m)."""
    r = np.abs(_finite_last(result, result.rotor_position, n_revs))
    return (float(r.min()), float(r.max())) if r.size else (float("nan"), float("nan"))


def mean_rotating_position(result: Result, n_revs: int = 10) -> complex:
    """Mean rotating-frame position over the last ``n_revs`` revolutions (m).

    With the nonlinear AMB a steady rub is a small orbit around this point
    rather than a fixed point.
    """
    w = _finite_last(result, result.rotating_position, n_revs)
    return complex(w.mean()) if w.size else complex("nan")


def final_rotating_position(result: Result) -> complex:
    """Rotor position ``w`` in the rotating frame at the last finite sample (m)."""
    w = result.rotating_position
    ok = np.flatnonzero(np.isfinite(w))
    return complex(w[ok[-1]]) if ok.size else complex("nan")


def last_contact_end(result: Result) -> float | None:
    """When contact was last lost (s); None if never, or if still in contact at the end."""
    if result.in_contact_at_end or not result.episodes:
        return None
    return result.episodes[-1].end


def amb_force_at_last_loss(result: Result) -> float | None:
    """Synchronous AMB force amplitude when contact was last lost (N), if it was.

    None when the rotor never lost contact, or is in contact at the end.
    """
    t = last_contact_end(result)
    return None if t is None else result.scenario.amb_force.amplitude_at(t)


def _position_mm(w: complex) -> dict:
    return {"u_mm": w.real * 1e3, "v_mm": w.imag * 1e3, "radius_mm": abs(w) * 1e3,
            "angle_deg": angle_deg(w)}


def _reached_end(result: Result) -> bool:
    """Whether the run succeeded and reached its end time (so its last revolutions are the
    window the statistics of :func:`summary` describe)."""
    return result.status.ok and result.t_final >= result.scenario.solver.t_end * (1 - 1e-12)


def summary(result: Result, n_revs: int = 10) -> dict:
    """The JSON summary of a run (keys documented in the README).

    The statistics of the last ``n_revs`` revolutions (mean contact force,
    orbit radius range, mean rotating-frame position) are None when the run
    failed or stopped before its end time: it never reached that window.

    Examples
    --------
    >>> from ambcontact import presets, simulate
    >>> s = summary(simulate(presets.paper("fig3")))
    >>> s["in_contact_at_end"], s["contact_episodes"]
    (False, 0)
    """
    w = final_rotating_position(result)
    steady = _reached_end(result)
    r_min, r_max = orbit_radius_range(result, n_revs) if steady else (None, None)
    peak = max((e.peak_force for e in result.episodes), default=0.0)
    mean_w = _position_mm(mean_rotating_position(result, n_revs)) if steady else {
        "u_mm": None, "v_mm": None, "radius_mm": None, "angle_deg": None}
    return {
        "status": result.status.name.lower(),
        "status_message": result.status.value,
        "t_final_s": result.t_final,
        "in_contact_at_end": result.in_contact_at_end,
        "contact_episodes": len(result.episodes),
        "last_contact_end_s": last_contact_end(result),
        "peak_contact_force_N": peak,
        "mean_contact_force_last_10_revs_N": mean_contact_force(result, n_revs) if steady
        else None,
        "rotating_frame_final": _position_mm(w),
        "orbit_radius_last_10_revs_mm": {"min": None if r_min is None else r_min * 1e3,
                                         "max": None if r_max is None else r_max * 1e3},
        "rotating_frame_mean_last_10_revs": mean_w,
        "amb_force_at_last_contact_loss_N": amb_force_at_last_loss(result),
        "steps": result.stats.steps,
        "rejected_steps": result.stats.rejected_steps,
        "rhs_evaluations": result.stats.rhs_evaluations,
        "wall_time_s": result.stats.wall_time_s,
        "integration_frame": result.scenario.solver.frame,
        "integration_scheme": result.integration_scheme,
        "conventions": CONVENTIONS,
    }
