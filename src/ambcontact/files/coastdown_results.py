"""A coast-down's files: its records as NetCDF, its summary as JSON.

The dataset has the dimensions ``record`` (one per full window or averaged
step, at its end), ``tdb`` and ``node`` (the union of the TDBs' thermal
nodes: a bushing's races are NaN). Temperatures in kelvin; the JSON keys
say their units (``_s``, ``_rad_s``, ``_K``, ``_um``, ``_W``, ``_MPa``).

>>> sorted(SUMMARY_KEYS)[:3]
['averaged_time_s', 'conventions', 'detail']
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import xarray as xr

from .._version import __version__
from ..coastdown.result import CoastDownResult

#: The top-level keys of :func:`coastdown_summary`.
SUMMARY_KEYS = ("machine", "status", "status_message", "detail", "t_final_s",
                "start_speed_rad_s", "final_speed_rad_s", "stop_speed_rad_s", "temperature_limit_K",
                "full_time_s",
                "averaged_time_s", "records", "steps", "rhs_evaluations", "wall_time_s",
                "events", "tdbs", "energy", "conventions")

CONVENTIONS = {
    "temperatures": "kelvin",
    "clearance": "radial clearance between the journal and its race (or bushing), grown "
                 "with the temperatures",
    "internal_clearance": "a ball set's diametral internal clearance; negative: a thermal "
                          "preload",
    "modes": "full: a transient window integrated in full; averaged: the slow states "
             "advanced on the last window's rates",
    "units": "SI; keys ending _um are micrometres, _MPa megapascals",
}


def _nodes(result: CoastDownResult) -> list[str]:
    nodes: list[str] = []
    for names in result.nodes.values():
        nodes += [n for n in names if n not in nodes]
    return nodes


def _tdb_array(result: CoastDownResult, name: str) -> np.ndarray:
    return np.array([[getattr(t, name) for t in r.tdbs] for r in result.records], dtype=float)


def to_dataset(result: CoastDownResult) -> xr.Dataset:
    """The coast-down's records as an :class:`xarray.Dataset` (module docstring)."""
    nodes, names = _nodes(result), result.tdb_names()
    temperature = np.full((len(result.records), len(names), len(nodes)), np.nan)
    for i, r in enumerate(result.records):
        for k, (tdb, rec) in enumerate(zip(names, r.tdbs, strict=True)):
            for j, node in enumerate(result.nodes[tdb]):
                temperature[i, k, nodes.index(node)] = rec.temperature[j]

    def var(dims, values, units, long_name):
        return dims, values, {"units": units, "long_name": long_name}

    rt = ("record", "tdb")
    data = {
        "speed": var("record", result.speed, "rad/s", "spin speed"),
        "duration": var("record", np.array([r.duration for r in result.records]), "s",
                        "span of the record"),
        "mode": var("record", result.modes.astype(str), "", "full or averaged"),
        "temperature": var(("record", "tdb", "node"), temperature, "K", "node temperature"),
        "race_speed": var(rt, _tdb_array(result, "race_speed"), "rad/s", "inner race speed"),
        "clearance": var(rt, _tdb_array(result, "clearance"), "m", "radial clearance"),
        "internal_clearance": var(rt, _tdb_array(result, "internal_clearance"), "m",
                                  "diametral internal clearance (negative: preload)"),
        "friction_power": var(rt, _tdb_array(result, "friction_power"), "W",
                              "journal friction heat power"),
        "bearing_power": var(rt, _tdb_array(result, "bearing_power"), "W",
                             "bearing loss (race drag) heat power"),
        "whirl": var(rt, np.array([[t.whirl for t in r.tdbs] for r in result.records],
                                  dtype=str).reshape(len(result.records), len(names)),
                     "", "whirl class at the end"),
        "impacts": var(rt, _tdb_array(result, "impacts"), "1", "impacts in the record"),
        "peak_normal_force": var(rt, _tdb_array(result, "peak_normal_force"), "N",
                                 "peak journal contact force"),
        "peak_inner_pressure": var(rt, _tdb_array(result, "peak_inner_pressure"), "Pa",
                                   "peak Hertz pressure, inner raceway"),
        "peak_outer_pressure": var(rt, _tdb_array(result, "peak_outer_pressure"), "Pa",
                                   "peak Hertz pressure, outer raceway"),
        "damage": var(rt, _tdb_array(result, "damage"), "1", "Miner's sum so far"),
        "heat_in": var(rt, _tdb_array(result, "heat_in"), "J", "heat put in so far"),
        "heat_stored": var(rt, _tdb_array(result, "heat_stored"), "J", "heat stored"),
        "heat_lost": var(rt, _tdb_array(result, "heat_lost"), "J", "heat lost to the ambient"),
    }
    ds = xr.Dataset(data, coords={"t": ("record", result.t, {"units": "s",
                                                             "long_name": "machine time"}),
                                  "tdb": names, "node": nodes})
    ds.attrs.update({"ambcontact_version": __version__, "kind": "coastdown",
                     "machine": result.machine.name, "status": result.status.name.lower(),
                     "status_message": result.status.value,
                     "ambient_temperature_K": result.run.thermal.ambient_temperature,
                     "temperature_limit_K": result.run.coastdown.temperature_limit,
                     "conventions": "; ".join(f"{k}: {v}" for k, v in CONVENTIONS.items())})
    return ds


def _finite(value: float) -> float | None:
    return float(value) if value is not None and math.isfinite(value) else None


def _tdb_summary(result: CoastDownResult, k: int, name: str) -> dict[str, Any]:
    recs = [r.tdbs[k] for r in result.records]
    last = recs[-1]
    t0 = result.run.thermal.ambient_temperature
    nodes = result.nodes[name]
    peak = np.max([r.temperature for r in recs], axis=0)
    damage = last.damage
    inner = [r.peak_inner_pressure for r in recs]
    return {
        "name": name,
        "peak_temperature_K": dict(zip(nodes, peak.tolist(), strict=True)),
        "final_temperature_K": dict(zip(nodes, last.temperature.tolist(), strict=True)),
        "peak_rise_K": float(np.max(peak) - t0),
        "final_race_speed_rad_s": last.race_speed,
        "min_clearance_um": float(min(r.clearance for r in recs)) * 1e6,
        "min_internal_clearance_um": _finite(min(r.internal_clearance for r in recs) * 1e6),
        "peak_normal_force_N": float(max(r.peak_normal_force for r in recs)),
        "peak_contact_pressure_MPa": {
            "inner": _finite(np.nanmax(inner) / 1e6) if not np.all(np.isnan(inner)) else None,
            "outer": _finite(np.nanmax([r.peak_outer_pressure for r in recs]) / 1e6)
            if not np.all(np.isnan(inner)) else None},
        "impacts": int(sum(r.impacts for r in recs)),
        "heat_in_J": last.heat_in, "heat_stored_J": last.heat_stored,
        "heat_lost_J": last.heat_lost,
        "damage": damage,
        "coast_downs_to_end_of_life": (1.0 / damage) if damage > 0.0 else None,
        "whirl_at_end": last.whirl,
    }


def _energy(result: CoastDownResult, heat_in: float, stored: float, lost: float
            ) -> dict[str, float]:
    """The heat ledger of the networks and the energy ledger of the windows and steps (J)."""
    out = {"heat_in_J": heat_in, "heat_stored_J": stored, "heat_lost_J": lost,
           "thermal_residual_J": heat_in - stored - lost}
    for mode, label in (("full", "full_windows"), ("averaged", "averaged_steps")):
        ledger = result.energy(mode)
        out.update({f"{label}_{name}_J": value for name, value in ledger.items()})
    return out


def coastdown_summary(result: CoastDownResult) -> dict[str, Any]:
    """The JSON summary of a coast-down (:data:`SUMMARY_KEYS`)."""
    names = result.tdb_names()
    heat_in = sum(r.heat_in for r in result.records[-1].tdbs) if result.records else 0.0
    stored = sum(r.heat_stored for r in result.records[-1].tdbs) if result.records else 0.0
    lost = sum(r.heat_lost for r in result.records[-1].tdbs) if result.records else 0.0
    return {
        "machine": result.machine.name,
        "status": result.status.name.lower(),
        "status_message": result.status.value,
        "detail": result.detail or None,
        "t_final_s": result.t_final,
        "start_speed_rad_s": result.start_speed,
        "final_speed_rad_s": float(result.speed[-1]) if result.records else result.start_speed,
        "stop_speed_rad_s": result.run.coastdown.stop_speed(result.start_speed),
        "temperature_limit_K": result.run.coastdown.temperature_limit,
        "full_time_s": result.time_in("full"),
        "averaged_time_s": result.time_in("averaged"),
        "records": len(result.records),
        "steps": result.steps,
        "rhs_evaluations": result.rhs_evaluations,
        "wall_time_s": result.wall_time_s,
        "events": result.events,
        "tdbs": [_tdb_summary(result, k, n) for k, n in enumerate(names)] if result.records
        else [],
        "energy": _energy(result, heat_in, stored, lost),
        "conventions": CONVENTIONS,
    }
