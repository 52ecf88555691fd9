"""Synchronous inputs that leave no steady rub (paper section 4), in closed form.

In the rotating frame of the key mark a synchronous AMB force ``A e^{i(Omega t
+ phi)}`` is the constant ``A e^{i phi}``, and a synchronous whirl of the TDB
base ``a e^{i(Omega t + phi)}`` the constant ``b = a e^{i phi}``,
which moves the TDB centre by ``T b`` (``T`` the mount's synchronous
transfer, 1 for a rigid TDB). Either way the rub condition
``n (Z + f_c Q) = f_eff`` of :mod:`.rub` keeps its form with the unbalance
replaced by an effective force

``f_eff = f_u + A e^{i phi}`` (AMB force) or ``f_eff = f_u - D T b`` (TDB whirl),

``f_u = |f_u| e^{i phi_u}`` the unbalance force
(:func:`~ambcontact.theory.orbit.unbalance_phasor`), so no steady rub remains
exactly when ``|f_eff| < rub_threshold``: a disc in the AMB-force plane
centred on ``-f_u``, and a disc in the base plane centred on ``w_E / T`` of
radius ``rub_threshold / |D T|``. Phases are measured from the key mark, the
unbalance's as the inputs'; with the paper's ``phi_u = 0`` that is from the
unbalance force.
"""

from __future__ import annotations

import cmath
import math

from ..engine.model import System
from .orbit import unbalance_phasor
from .rub import rub_model, rub_threshold, wrap_deg


def amb_force_recovers(system: System, amplitude: float, phase_deg: float,
                       form: str = "paper") -> bool:
    """Whether a synchronous AMB force leaves no steady rub."""
    f_eff = unbalance_phasor(system) + amplitude * cmath.exp(1j * math.radians(phase_deg))
    return abs(f_eff) < rub_threshold(rub_model(system, form))


def amb_recovery_min_force(system: System, phase_deg: float, form: str = "paper"
                           ) -> float | None:
    """Smallest synchronous AMB force at ``phase_deg`` that leaves no steady rub (N).

    0 when no rub exists anyway; None where no amplitude works (the line of
    that phase misses the disc).

    Examples
    --------
    >>> from ambcontact.engine.model import LinearAMB, System
    >>> round(amb_recovery_min_force(System(amb=LinearAMB()), 180.0), 1)
    188.3
    """
    fu = system.rotor.unbalance_force
    f_min = rub_threshold(rub_model(system, form))
    if fu < f_min:
        return 0.0
    c = math.cos(math.radians(phase_deg - system.rotor.unbalance_phase_deg))
    disc = f_min**2 - fu**2 * (1.0 - c * c)
    if disc < 0.0 or -fu * c - math.sqrt(disc) <= 0.0:
        return None
    return -fu * c - math.sqrt(disc)


def _tdb_disc(system: System, form: str) -> tuple[complex, float]:
    """Centre and radius (m) of the disc of base positions that leave no rub."""
    model = rub_model(system, form)
    gain = model.d * model.tdb_transfer
    return unbalance_phasor(system) / gain, rub_threshold(model) / abs(gain)


def tdb_best_lead_deg(system: System, form: str = "paper") -> float:
    """How far the best TDB whirl phase leads the unbalance force (deg).

    The direction of the centre of the disc of recovering base positions,
    from the unbalance force's; it depends on the machine, not on the
    unbalance's size or phase, so a supervisor adds it to its estimate of
    the unbalance's phase.

    Examples
    --------
    >>> from ambcontact.engine.model import LinearAMB, System
    >>> round(tdb_best_lead_deg(System(amb=LinearAMB())), 1)
    -169.5
    """
    return tdb_best_phase_deg(system.replace(rotor=system.rotor.replace(unbalance_phase_deg=0.0)),
                              form)


def tdb_best_phase_deg(system: System, form: str = "paper") -> float:
    """TDB whirl phase (deg, from the key mark) that needs the smallest radius.

    The direction of the centre of the disc of recovering base positions:
    the unbalance's phase plus :func:`tdb_best_lead_deg`.

    Examples
    --------
    >>> from ambcontact.engine.model import LinearAMB, Rotor, System
    >>> round(tdb_best_phase_deg(System(amb=LinearAMB())), 1)
    -169.5
    >>> round(tdb_best_phase_deg(System(rotor=Rotor(unbalance_phase_deg=90.0), amb=LinearAMB())), 1)
    -79.5
    """
    centre, _ = _tdb_disc(system.replace(rotor=system.rotor.replace(unbalance_force=1.0)), form)
    return math.degrees(cmath.phase(centre))


def tdb_whirl_recovers(system: System, radius: float, phase_deg: float,
                       form: str = "paper") -> bool:
    """Whether a synchronous TDB base whirl leaves no steady rub."""
    centre, rho = _tdb_disc(system, form)
    return abs(radius * cmath.exp(1j * math.radians(phase_deg)) - centre) < rho


def tdb_recovery_phase_window(system: System, radius: float, form: str = "paper"
                              ) -> list[list[float]]:
    """Phases (deg) at which a TDB whirl of ``radius`` (m) leaves no steady rub.

    Returns ``[]`` or one interval ``[from, to]`` in (-180, 180], read
    counter-clockwise (``from > to`` when it wraps through 180), or
    ``[[-180, 180]]`` when every phase works.

    Examples
    --------
    >>> from ambcontact.engine.model import LinearAMB, System
    >>> [[round(a, 1), round(b, 1)] for a, b in tdb_recovery_phase_window(
    ...     System(amb=LinearAMB()), 0.1e-3)]
    [[161.4, -140.4]]
    """
    centre, rho = _tdb_disc(system, form)
    r_c = abs(centre)
    if radius == 0.0 or r_c == 0.0:
        return [[-180.0, 180.0]] if r_c < rho else []
    cos_half = (radius**2 + r_c**2 - rho**2) / (2.0 * radius * r_c)
    if cos_half >= 1.0:
        return []
    if cos_half <= -1.0:
        return [[-180.0, 180.0]]
    mid = math.degrees(cmath.phase(centre))
    half = math.degrees(math.acos(cos_half))
    return [[wrap_deg(mid - half), wrap_deg(mid + half)]]
