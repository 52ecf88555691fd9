"""The critical speeds of a rotor lying on its TDBs: where a coast-down must not average.

With the AMBs failed the rotor rests on its TDBs under gravity. Each TDB
plane then holds it by a spring: the journal's contact on its ring at the
rotor's weight share, in series with what holds the ring (a ball set's
radial stiffness at that load, a bushing's mount; a rigid ring nothing),
each linearised at the load ``m_eff 9.81 N`` of the restitution's
reference (:mod:`ambcontact.machine.impact`). The rotor's undamped,
non-gyroscopic natural frequencies on those springs (the ring masses left
out, gyroscopic splitting too) are the critical speeds a coast-down's
spin passes through: an averaged step stops short of each, and full windows
cross it (:mod:`.scheme`). The springs act in every direction, as they do
on a rotor that rolls round its clearance; one lying still in the bottom
of the clearance is stiffer vertically than sideways, which this does not
split.

>>> from ambcontact.presets import machine
>>> [round(w) for w in critical_speeds(machine("rigid-body-ball"))]  # rad/s
[1755, 2608]
"""

from __future__ import annotations

import math

import numpy as np
from scipy.linalg import eigh

from ..machine.ball_bearing import radial_deflection
from ..machine.machine import Machine
from ..machine.packing import effective_mass
from ..machine.stations import TDBStation
from .heat import REFERENCE_GRAVITY


def _contact_stiffness(tdb: TDBStation, load: float) -> float:
    """The journal contact's tangent stiffness at ``load`` (N/m)."""
    if tdb.contact_law == "linear":
        return tdb.contact_stiffness
    k = tdb.contact_stiffness                   # F = k delta^1.5: dF/d delta = 1.5 k^(2/3) F^(1/3)
    return 1.5 * k ** (2.0 / 3.0) * load ** (1.0 / 3.0)


def _ring_stiffness(tdb: TDBStation, load: float) -> float:
    """What holds the ring, at ``load`` (N/m; infinite for a rigid ring)."""
    if tdb.kind == "ball":
        balls = tdb.ball_set()
        lo, hi = 0.9 * load, 1.1 * load
        d_lo, d_hi = (radial_deflection(w, balls.stiffness_constant, tdb.balls,
                                        tdb.bearing_clearance) for w in (lo, hi))
        return (hi - lo) / (d_hi - d_lo)
    return math.inf if tdb.rigid else tdb.mount_stiffness


def support_stiffness(machine: Machine, tdb: TDBStation) -> float:
    """The TDB plane's spring on a rotor resting on it (N/m): contact and ring in series."""
    load = effective_mass(machine.rotor, tdb.position) * REFERENCE_GRAVITY
    ring = _ring_stiffness(tdb, load)
    contact = _contact_stiffness(tdb, load)
    return contact if math.isinf(ring) else 1.0 / (1.0 / contact + 1.0 / ring)


def critical_speeds(machine: Machine) -> list[float]:
    """The rotor's natural frequencies on its TDBs' springs (rad/s), lowest first, each
    once (the ``x`` and ``y`` pairs alike)."""
    rotor = machine.rotor
    mass = rotor.mass_matrix()
    stiffness = np.array(rotor.stiffness_matrix(), dtype=float)
    for tdb in machine.tdbs:
        rows = rotor.displacement_map(tdb.position)        # (2, n): x and y at the plane
        stiffness = stiffness + support_stiffness(machine, tdb) * (rows.T @ rows)
    values = eigh(stiffness, mass, eigvals_only=True)
    frequencies = np.sqrt(np.clip(values, 0.0, None))
    unique: list[float] = []
    for w in np.sort(frequencies):
        if w > 0.0 and not any(abs(w - u) <= 1e-6 * u for u in unique):
            unique.append(float(w))
    return unique


def step_crossing(criticals: list[float], speed: float, rate: float, length: float,
                  margin: float) -> float:
    """``length`` shortened so that the speed stays ``margin`` (s of the rate) short of any
    critical speed it would cross at ``rate`` (rad/s^2); 0 if it is that close already."""
    if rate == 0.0:
        return length
    end = speed + rate * length
    for w in criticals:
        if min(speed, end) < w < max(speed, end):
            length = min(length, max(abs(speed - w) / abs(rate) - margin, 0.0))
    return length
