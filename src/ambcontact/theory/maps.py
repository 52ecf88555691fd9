"""Closed-form maps: where a machine is contact-free, bi-stable or rubbing; recovery regions.

The maps are labelled :class:`xarray.Dataset` objects (computing only; the
figures are in :mod:`ambcontact.report.theory_maps`).
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from ..engine.model import System
from .orbit import contact_free_orbit
from .recovery import amb_force_recovers, tdb_whirl_recovers
from .rub import rub_branches

#: region codes of :func:`bistability_map`
REGIONS = {
    0: "contact-free only",
    1: "bi-stable (contact-free and a stable rub)",
    2: "contact-free, rub exists but unstable",
    3: "rub only",
    4: "neither (no contact-free orbit, no stable rub)",
}


def _region(system: System, form: str) -> tuple[int, int, int]:
    """Region code, number of rub branches and of stable ones."""
    free = abs(contact_free_orbit(system)) < system.tdb.clearance
    branches = rub_branches(system, form)
    stable = sum(b.stable for b in branches)
    if free:
        code = 0 if not branches else (1 if stable else 2)
    else:
        code = 3 if stable else 4
    return code, len(branches), stable


def bistability_map(system: System, speeds: np.ndarray, unbalances: np.ndarray,
                    form: str = "paper") -> xr.Dataset:
    """Region of every (speed, unbalance) point (codes in ``REGIONS``).

    Examples
    --------
    >>> from ambcontact.engine.model import LinearAMB, System
    >>> ds = bistability_map(System(amb=LinearAMB()), [1000.0], [100.0, 425.0, 2000.0])
    >>> ds.region.values.tolist()
    [[0, 1, 3]]
    """
    speeds = np.asarray(speeds, dtype=float)
    unbalances = np.asarray(unbalances, dtype=float)
    shape = (speeds.size, unbalances.size)
    region = np.zeros(shape, dtype=np.int8)
    n_branches = np.zeros(shape, dtype=np.int8)
    n_stable = np.zeros(shape, dtype=np.int8)
    for i, om in enumerate(speeds):
        for j, fu in enumerate(unbalances):
            s = system.replace(rotor=system.rotor.replace(speed=float(om),
                                                          unbalance_force=float(fu)))
            region[i, j], n_branches[i, j], n_stable[i, j] = _region(s, form)
    coords = {"speed": ("speed", speeds, {"units": "rad/s", "long_name": "spin speed Omega"}),
              "unbalance": ("unbalance", unbalances,
                            {"units": "N", "long_name": "unbalance force f_u"})}
    return xr.Dataset(
        {"region": (("speed", "unbalance"), region,
                    {"long_name": "closed-form region",
                     "flag_values": list(REGIONS), "flag_meanings": list(REGIONS.values())}),
         "rub_branches": (("speed", "unbalance"), n_branches, {"long_name": "rub branches"}),
         "stable_rub_branches": (("speed", "unbalance"), n_stable,
                                 {"long_name": "stable rub branches"})},
        coords=coords, attrs={"form": form, "kind": "bistability map"})


def amb_recovery_map(system: System, amplitudes: np.ndarray, phases_deg: np.ndarray,
                     form: str = "paper") -> xr.Dataset:
    """Whether each synchronous AMB force (amplitude, phase from the key mark) leaves no rub."""
    amplitudes = np.asarray(amplitudes, dtype=float)
    phases_deg = np.asarray(phases_deg, dtype=float)
    ok = np.array([[amb_force_recovers(system, a, p, form) for p in phases_deg]
                   for a in amplitudes])
    return xr.Dataset(
        {"recovers": (("amplitude", "phase"), ok,
                      {"long_name": "no steady rub remains"})},
        coords={"amplitude": ("amplitude", amplitudes, {"units": "N"}),
                "phase": ("phase", phases_deg,
                          {"units": "deg", "long_name": "phase from the key mark"})},
        attrs={"form": form, "kind": "AMB force recovery map"})


def tdb_recovery_map(system: System, radii: np.ndarray, phases_deg: np.ndarray,
                     form: str = "paper") -> xr.Dataset:
    """Whether each synchronous TDB whirl (radius, phase from the key mark) leaves no rub."""
    radii = np.asarray(radii, dtype=float)
    phases_deg = np.asarray(phases_deg, dtype=float)
    ok = np.array([[tdb_whirl_recovers(system, r, p, form) for p in phases_deg]
                   for r in radii])
    return xr.Dataset(
        {"recovers": (("radius", "phase"), ok, {"long_name": "no steady rub remains"})},
        coords={"radius": ("radius", radii, {"units": "m"}),
                "phase": ("phase", phases_deg,
                          {"units": "deg", "long_name": "phase from the key mark"})},
        attrs={"form": form, "kind": "TDB whirl recovery map"})


def machine_maps(system: System, form: str = "paper") -> dict[str, xr.Dataset]:
    """The three maps around the machine's running point, on grids sized from it.

    ``bistability``: speed 0.2-3 Omega (70 points) x unbalance 0.02-5 f_u
    (70); ``amb_recovery``: amplitude 0-2 f_u (100) x phase -180-178 deg
    (every 2 deg); ``tdb_recovery``: whirl radius 0-c_r (100) x the same
    phases. Phases are measured from the key mark.

    Examples
    --------
    >>> from ambcontact.engine.model import LinearAMB, System
    >>> maps = machine_maps(System(amb=LinearAMB()))
    >>> {name: dict(ds.sizes) for name, ds in maps.items()}["amb_recovery"]
    {'amplitude': 100, 'phase': 180}
    """
    om, fu = system.rotor.speed, system.rotor.unbalance_force
    phases = np.arange(-180.0, 180.0, 2.0)
    return {
        "bistability": bistability_map(system, np.linspace(0.2 * om, 3.0 * om, 70),
                                       np.linspace(0.02 * fu, 5.0 * fu, 70), form),
        "amb_recovery": amb_recovery_map(system, np.linspace(0.0, 2.0 * fu, 100), phases, form),
        "tdb_recovery": tdb_recovery_map(system, np.linspace(0.0, system.tdb.clearance, 100),
                                         phases, form),
    }
