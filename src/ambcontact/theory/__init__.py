"""Closed-form synchronous analysis (paper Sections 3 and 4), no plotting or I/O.

* :mod:`.orbit`: the contact-free orbit (Eq. 4) and its transient (Eq. 11);
* :mod:`.rub`: every steady forward rub, its existence limits and stability,
  in the paper's form (rigid TDB, rigid contact) or with the real hardware
  (resilient TDB, linear contact);
* :mod:`.recovery`: the synchronous AMB forces and TDB whirls that leave no
  steady rub;
* :mod:`.machine_rub`: the rub of a whole machine at one TDB and its AMB
  recovery force, paper form, from the closed-loop receptances;
* :mod:`.machine_rub_planes`: every rub with two TDBs in contact at once;
* :mod:`.machine_rub_stability`: a machine's steady rub in its transient
  model and its stability, from the rotating-frame Jacobian;
* :mod:`.machine_summary`: all of these for one machine, as ``theory
  MACHINE.toml`` prints them;
* :mod:`.maps`: the same over grids (speed x unbalance regions, recovery
  regions), as xarray Datasets.

The AMB is the linearised one (``wn``, ``xi``); a nonlinear AMB is
represented by its linearisation at the centre, which its calibration makes
equal to ``wn``, ``xi``. Conventions: ``w = z exp(-i Omega t)``, the key mark's frame;
angles ``arg(w)`` in (-180, 180]; phases from the key mark, the unbalance's
as the inputs' (the paper's unbalance at ``phi_u = 0``).
"""

from __future__ import annotations

import cmath
import math
from typing import TYPE_CHECKING

from .._lazy import lazy_names
from ..engine.model import System
from .machine_rub import (
    MachineRubBranch,
    machine_amb_recovery_min_force,
    machine_rub_branches,
    machine_rub_min_response,
    synchronous_receptance,
    synchronous_state,
    unbalance_response,
)
from .machine_rub_planes import MachineRubPair, machine_rub_pairs
from .orbit import contact_free_orbit, dynamic_stiffness, step_response_rotating
from .recovery import (
    amb_force_recovers,
    amb_recovery_min_force,
    tdb_best_lead_deg,
    tdb_best_phase_deg,
    tdb_recovery_phase_window,
    tdb_whirl_recovers,
)
from .rub import (
    FORMS,
    RubBranch,
    contact_free_max_unbalance,
    rotating_eigenvalues,
    rub_branches,
    rub_min_unbalance,
    rub_model,
    rub_position,
    rub_stiffness,
)

# Loaded on first use: the stability of a machine's rub packs its transient model (the
# compiled engine), and the maps are xarray Datasets; the disk's closed forms need neither.
__getattr__, __dir__ = lazy_names(globals(), {
    **dict.fromkeys(["SteadyRub", "branch_contacts", "steady_rub"], ".machine_rub_stability"),
    "machine_summary": ".machine_summary",
    **dict.fromkeys(["REGIONS", "amb_recovery_map", "bistability_map", "machine_maps",
                     "tdb_recovery_map"], ".maps"),
})

if TYPE_CHECKING:
    from .machine_rub_stability import SteadyRub, branch_contacts, steady_rub
    from .machine_summary import machine_summary
    from .maps import REGIONS, amb_recovery_map, bistability_map, machine_maps, tdb_recovery_map

__all__ = [
    "FORMS",
    "REGIONS",
    "MachineRubBranch",
    "MachineRubPair",
    "RubBranch",
    "SteadyRub",
    "amb_force_recovers",
    "amb_recovery_map",
    "amb_recovery_min_force",
    "bistability_map",
    "branch_contacts",
    "contact_free_max_unbalance",
    "contact_free_orbit",
    "dynamic_stiffness",
    "machine_amb_recovery_min_force",
    "machine_maps",
    "machine_rub_branches",
    "machine_rub_min_response",
    "machine_rub_pairs",
    "machine_summary",
    "rotating_eigenvalues",
    "rub_branches",
    "rub_min_unbalance",
    "rub_model",
    "rub_position",
    "rub_stiffness",
    "steady_rub",
    "step_response_rotating",
    "summary",
    "synchronous_receptance",
    "synchronous_state",
    "tdb_best_lead_deg",
    "tdb_best_phase_deg",
    "tdb_recovery_map",
    "tdb_recovery_phase_window",
    "tdb_whirl_recovers",
    "unbalance_response",
]

MODELS = {
    "paper": "rigid TDB, rigid contact, linearised AMB (paper Eqs 4-10)",
    "hardware": "resilient TDB (the ring on its mount), linear contact, linearised AMB",
    "hardware, rigid TDB": "rigid TDB (fixed to its base), linear contact, linearised AMB",
}


def model_words(system: System, form: str = "paper") -> str:
    """The model the closed forms of ``form`` take for ``system``, in words (:data:`MODELS`).

    >>> from ambcontact.engine.model import TDB, System
    >>> model_words(System(tdb=TDB(rigid=True)), "hardware")
    'rigid TDB (fixed to its base), linear contact, linearised AMB'
    """
    used = rub_model(system, form).form
    return MODELS["hardware, rigid TDB" if used == "hardware" and system.tdb.rigid else used]


def summary(system: System, phases_deg=(180.0, 150.0, -150.0), tdb_radius: float = 0.1e-3,
            form: str = "paper") -> dict:
    """Every closed-form number of ``system`` as a JSON-ready dict.

    Lengths in mm, angles in degrees, phases from the key mark.

    Examples
    --------
    >>> from ambcontact.engine.model import LinearAMB, System
    >>> s = summary(System(amb=LinearAMB()))
    >>> [b["stable"] for b in s["rub_branches"]]
    [True, False]
    """
    w_e = contact_free_orbit(system)
    angle = math.degrees(cmath.phase(w_e))
    return {
        "model": model_words(system, form),
        "form": form,
        "contact_free": {"radius_mm": abs(w_e) * 1e3, "angle_deg": angle,
                         "phase_deg": -angle, "exists": abs(w_e) < system.tdb.clearance},
        "rub_branches": [{"contact_force_N": b.contact_force, "psi_deg": b.psi_deg,
                          "angle_deg": b.angle_deg, "radius_mm": abs(b.rotor_position) * 1e3,
                          "driving_force_N": b.driving_force, "stable": b.stable}
                         for b in rub_branches(system, form)],
        "rub_min_unbalance_N": rub_min_unbalance(system, form),
        "contact_free_max_unbalance_N": contact_free_max_unbalance(system),
        "amb_recovery_min_force_N": {f"{p:g}": amb_recovery_min_force(system, p, form)
                                     for p in phases_deg},
        "tdb_radius_mm": tdb_radius * 1e3,
        "tdb_recovery_phase_window_deg": tdb_recovery_phase_window(system, tdb_radius, form),
        "conventions": {"angle": "arg(w) in (-180, 180], w = z exp(-i Omega t), the key-mark "
                                 "frame",
                        "phase_deg": "the paper's phi: w_E = r_E exp(-i phi)",
                        "psi_deg": "the paper's psi of the contact normal: n = exp(-i psi)",
                        "input_phases": "measured from the key mark, as the unbalance's"},
    }
