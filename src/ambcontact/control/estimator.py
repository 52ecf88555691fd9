"""What the supervisor infers in a rub: the contact force and the unbalance (key frame).

It knows its machine (:class:`MachineModel`: mass, clearance, TDB and
contact stiffness, friction coefficient, all nominal) and measures the
synchronous displacement ``W`` and AMB force ``F`` of the last revolutions
in the key frame. In a steady rub the rotor sits outside the clearance by
the deflection of the contact and the TDB mount, so the normal force is::

    f_n = k_eff (|W - B| - c_r),   1/k_eff = 1/k_B + 1/k_c,

(``B`` the commanded TDB base whirl), and Newton's law for the synchronous
components, ``-m Omega^2 W = F + U + A - f_n (1 + i mu) n`` with
``n = (W - B)/|W - B|`` and ``A`` the supervisor's own synchronous force,
gives the unbalance force ``U`` (the paper's remark that "some directional
inference may be made from the location of C", made quantitative).

>>> from ambcontact.engine.model import System
>>> model = MachineModel.from_system(System())
>>> round(model.k_eff / 1e7, 3)
5.66
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from ..engine.model import System
from ..theory.recovery import tdb_best_lead_deg


@dataclass(frozen=True)
class MachineModel:
    """The supervisor's nominal knowledge of its machine."""

    mass: float
    speed: float
    clearance: float
    k_eff: float
    friction: float
    tdb_phase_offset_deg: float

    @classmethod
    def from_system(cls, system: System) -> MachineModel:
        """Nominal model = the simulated machine (no model error)."""
        k_c = system.contact.stiffness
        k_eff = k_c if system.tdb.rigid else 1.0 / (1.0 / system.tdb.mount_stiffness + 1.0 / k_c)
        form = "paper" if system.tdb.rigid or system.contact.law != "linear" else "hardware"
        return cls(mass=system.rotor.mass, speed=system.rotor.speed,
                   clearance=system.tdb.clearance, k_eff=k_eff,
                   friction=system.contact.friction_coefficient,
                   tdb_phase_offset_deg=tdb_best_lead_deg(system, form))


def contact_force(model: MachineModel, w: complex, base: complex = 0j) -> float:
    """Normal contact force (N) from the synchronous displacement ``w`` (m); 0 inside."""
    return max(0.0, model.k_eff * (abs(w - base) - model.clearance))


def unbalance(model: MachineModel, w: complex, amb_force: complex, action: complex = 0j,
              base: complex = 0j) -> complex:
    """Unbalance force ``U`` (N, key frame) from a steady rub's synchronous components."""
    rel = w - base
    n = rel / abs(rel) if rel != 0 else 0j
    f_n = contact_force(model, w, base)
    return (-model.mass * model.speed**2 * w - amb_force - action
            + f_n * (1.0 + 1j * model.friction) * n)


def best_phases_deg(model: MachineModel, u: complex) -> tuple[float, float]:
    """Key-frame phases of the AMB force (against ``U``) and TDB whirl (theory's best)."""
    a = math.degrees(math.atan2(u.imag, u.real))
    return _wrap(a + 180.0), _wrap(a + model.tdb_phase_offset_deg)


def _wrap(deg: float) -> float:
    # [-180, 180), not the reporting convention (-180, 180] of theory.rub.wrap_deg:
    # the two differ only at exactly 180, but the commanded phase is recorded
    # (timeline phase_deg, log) and sin(radians(-180)) = -sin(radians(180)) != 0,
    # so a switch would change supervised runs that hit it.
    return (deg + 180.0) % 360.0 - 180.0
