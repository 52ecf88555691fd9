"""Study results against the closed forms: outcome classes, theory maps on the same axes.

Computing only; the figures are in :mod:`ambcontact.report.sweep_figures`.

Outcome classes of a recovery map (:data:`RECOVERY_CLASSES`) and of the
bi-stability study (:data:`BISTABILITY_CLASSES`) are small integer codes
with their meanings in the DataArray's ``flag_meanings`` attribute.
"""

from __future__ import annotations

import json

import numpy as np
import xarray as xr

from ..engine.model import Scenario
from ..files.serialize import scenario_from_dict
from ..theory.maps import amb_recovery_map, bistability_map, tdb_recovery_map

BASIN_CLASSES = {0: "contact-free at the end", 1: "persistent rub", 2: "failed"}
RECOVERY_CLASSES = {0: "recovered", 1: "persistent rub",
                    2: "free at the end, no rub when the action began", 3: "failed"}
BISTABILITY_CLASSES = {0: "contact-free from both starts", 1: "bi-stable (orbit free, kick rubs)",
                       2: "rub only (both starts rub)", 3: "orbit rubs, kick free", 4: "failed"}
#: Theory regions (codes of theory.maps.REGIONS) that each simulated class agrees with.
_BISTABILITY_MATCH = {0: (0, 2), 1: (1,), 2: (3, 4)}


def base_scenario(ds: xr.Dataset) -> Scenario:
    """The base scenario a study dataset was run from (kept in its attributes)."""
    return scenario_from_dict(json.loads(ds.attrs["base_scenario"]))


def _flags(codes: np.ndarray, dims, coords, meanings: dict, name: str) -> xr.DataArray:
    return xr.DataArray(codes, dims=dims, coords=coords, name=name,
                        attrs={"flag_values": list(meanings),
                               "flag_meanings": list(meanings.values())})


def recovery_classes(ds: xr.Dataset) -> xr.DataArray:
    """Class of every case of a recovery map (codes in :data:`RECOVERY_CLASSES`)."""
    ok = ds["status"] == "success"
    codes = xr.where(ds["recovered"], 0, xr.where(ds["persistent_contact"], 1, 2))
    codes = xr.where(ok, codes, 3).astype(np.int8)
    return _flags(codes.values, codes.dims, codes.coords, RECOVERY_CLASSES, "outcome_class")


def basin_classes(ds: xr.Dataset) -> xr.DataArray:
    """Class of every start of a basin study (codes in :data:`BASIN_CLASSES`)."""
    codes = xr.where(ds["status"] != "success", 2, xr.where(ds["persistent_contact"], 1, 0))
    codes = codes.astype(np.int8)
    return _flags(codes.values, codes.dims, codes.coords, BASIN_CLASSES, "outcome_class")


def _recovery_axes(ds: xr.Dataset) -> tuple[str, str, str]:
    if "amb_force.amplitude" in ds.dims:
        return "amb", "amb_force.amplitude", "amb_force.phase_deg"
    if "tdb_whirl.radius" in ds.dims:
        return "tdb", "tdb_whirl.radius", "tdb_whirl.phase_deg"
    raise ValueError("not a recovery map: it has neither amb_force.amplitude nor "
                     "tdb_whirl.radius as a dimension")


def theory_recovery(ds: xr.Dataset, form: str = "hardware") -> xr.DataArray:
    """Closed-form verdict "no steady rub remains" on the axes of a recovery map."""
    kind, size_dim, phase_dim = _recovery_axes(ds)
    system = base_scenario(ds).system
    sizes, phases = ds[size_dim].values, ds[phase_dim].values
    make = amb_recovery_map if kind == "amb" else tdb_recovery_map
    verdict = make(system, sizes, phases, form)["recovers"].values
    return xr.DataArray(verdict, dims=(size_dim, phase_dim),
                        coords={size_dim: sizes, phase_dim: phases}, name="theory_recovers",
                        attrs={"form": form, "long_name": "closed form: no steady rub remains"})


def recovery_agreement(ds: xr.Dataset, form: str = "hardware") -> dict:
    """How often the simulation's verdict matches the closed form's, over successful cases."""
    classes = recovery_classes(ds)
    theory = theory_recovery(ds, form).transpose(*classes.dims)
    rubbing = classes.isin([0, 1])  # cases that were rubbing when the action began
    sim = (classes == 0).values[rubbing.values]
    th = theory.values[rubbing.values]
    n = int(sim.size)
    return {"form": form, "cases_compared": n,
            "agreement": float((sim == th).mean()) if n else float("nan"),
            "recovered_where_theory_keeps_rub": int((sim & ~th).sum()),
            "rub_where_theory_recovers": int((~sim & th).sum())}


def bistability_classes(ds: xr.Dataset) -> xr.DataArray:
    """Class of every (speed, unbalance) point from its two starts (:data:`BISTABILITY_CLASSES`)."""
    orbit = ds["persistent_contact"].sel(start="orbit")
    kick = ds["persistent_contact"].sel(start="kick")
    failed = (ds["status"] != "success").any("start")
    codes = xr.where(~orbit & ~kick, 0, xr.where(~orbit & kick, 1, xr.where(orbit & kick, 2, 3)))
    codes = xr.where(failed, 4, codes).astype(np.int8)
    return _flags(codes.values, codes.dims, {k: codes[k] for k in codes.dims},
                  BISTABILITY_CLASSES, "outcome_class")


def theory_regions(ds: xr.Dataset, form: str = "hardware") -> xr.DataArray:
    """Closed-form regions (theory.maps.REGIONS) on the speed x unbalance axes of ``ds``."""
    system = base_scenario(ds).system
    speeds, unbalances = ds["rotor.speed"].values, ds["rotor.unbalance_force"].values
    region = bistability_map(system, speeds, unbalances, form)["region"]
    return xr.DataArray(region.values, dims=("rotor.speed", "rotor.unbalance_force"),
                        coords={"rotor.speed": speeds, "rotor.unbalance_force": unbalances},
                        name="theory_region", attrs=dict(region.attrs, form=form))


def bistability_agreement(ds: xr.Dataset, form: str = "hardware") -> dict:
    """Fraction of points where the simulated class falls in the matching theory region."""
    sim = bistability_classes(ds).values
    th = theory_regions(ds, form).values
    match = np.zeros(sim.shape, dtype=bool)
    for code, regions in _BISTABILITY_MATCH.items():
        match |= (sim == code) & np.isin(th, regions)
    compared = sim != 4
    return {"form": form, "points_compared": int(compared.sum()),
            "agreement": float(match[compared].mean()) if compared.any() else float("nan"),
            "simulated_classes": {BISTABILITY_CLASSES[c]: int((sim == c).sum())
                                  for c in BISTABILITY_CLASSES}}
