"""Coast-down studies: each case of a machine study run as a whole coast-down.

A machine study whose base is a coast-down (``[base] command =
"coastdown"`` in a study file, or ``MachineCase(..., command="coastdown")``)
runs each case with :func:`ambcontact.coastdown.scheme.coast_down`: from the
failure to rest, a speed or a time as the case's ``[coastdown]`` table says,
its TDBs' heat and growth included (``docs/design.md#coast-downs``). The
parameters are the machine file's paths, as in any machine study: the
failure speed (``machine.speed``), a clearance (``tdb[0].clearance``), the
friction (``tdb[0].friction_coefficient``), the drag (``spin.drag``), the
cooling (``thermal.convection_coefficient``, ``tdb[0].seat_conductance``)...

Its outcomes: :data:`RUN_OUTCOMES` and, for each TDB plane, the variables
:data:`PLANE_OUTCOMES` named ``PLANE.KEY``. ``persistent_rub`` (resting or
rubbing on a TDB at the end) and ``peak_contact_force_N`` are kept under the
names a drop study has, so that the study's figure and summary read the same.
Temperatures in kelvin.

>>> from ambcontact.presets import machine
>>> sorted(coastdown_outcome_table(machine("rigid-body-ball")))[:3]
['de-tdb.damage', 'de-tdb.heat_in_J', 'de-tdb.impacts']
"""

from __future__ import annotations

import math
from typing import Any

from ..coastdown.result import CoastDownResult, CoastDownStatus
from ..coastdown.scheme import coast_down
from ..engine.result import Status
from ..errors import ParameterError
from ..machine import Machine
from .machine_outcomes import plane_outcome_table, with_planes
from .outcomes import OUTCOMES, Outcome, with_extra

#: Run-wide outcomes of a coast-down case, in dataset order.
RUN_OUTCOMES: dict[str, Outcome] = {
    "status": OUTCOMES["status"],
    "message": OUTCOMES["message"],
    "stopped": Outcome("<U16", "", "why the coast-down stopped: at_rest, at_speed, end_time, "
                       "seized, clearance_lost, over_temperature (ambcontact.coastdown.result)"),
    "persistent_rub": Outcome("bool", "", "on a TDB at the end (resting or rubbing) at any "
                              "plane"),
    "peak_contact_force_N": Outcome("float64", "N", "largest normal contact force of the "
                                    "coast-down at any TDB plane"),
    "final_speed_rad_s": Outcome("float64", "rad/s", "spin speed where it stopped"),
    "t_final_s": Outcome("float64", "s", "machine time where it stopped"),
    "seizure_s": Outcome("float64", "s", "when a TDB seized (NaN if none did)"),
    "full_time_s": Outcome("float64", "s", "machine time integrated in full windows"),
    "steps": OUTCOMES["steps"],
}

#: Outcomes of each TDB plane (dataset variables ``PLANE.KEY``), in dataset order.
PLANE_OUTCOMES: dict[str, Outcome] = {
    "persistent_rub": Outcome("bool", "", "on this TDB at the end"),
    "peak_contact_force_N": Outcome("float64", "N", "largest normal contact force here"),
    "peak_temperature_K": Outcome("float64", "K", "hottest node's peak temperature"),
    "peak_rise_K": Outcome("float64", "K", "hottest node's peak rise over the ambient"),
    "min_internal_clearance_um": Outcome("float64", "um", "smallest internal clearance of a "
                                         "ball set (negative: a preload; NaN for a bushing)"),
    "internal_clearance_lost_s": Outcome("float64", "s", "when the internal clearance closed "
                                         "(NaN if never)"),
    "over_temperature_s": Outcome("float64", "s", "when a node first passed the temperature "
                                  "limit (NaN if never)"),
    "heat_in_J": Outcome("float64", "J", "heat put into this TDB's network"),
    "damage": Outcome("float64", "", "fatigue damage of the coast-down (Miner's sum)"),
    "impacts": Outcome("int64", "", "impacts in the full windows"),
}


def coastdown_outcome_table(machine: Machine) -> dict[str, Outcome]:
    """Every outcome of a coast-down case of ``machine``: the run's, then each plane's."""
    return plane_outcome_table(machine, RUN_OUTCOMES, PLANE_OUTCOMES)


def _nan(value: float | None) -> float:
    return math.nan if value is None else float(value)


def _plane(result: CoastDownResult, k: int, name: str) -> dict[str, Any]:
    recs = [r.tdbs[k] for r in result.records]
    peak = max(float(r.temperature.max()) for r in recs)
    internal = [r.internal_clearance for r in recs]
    return {
        "persistent_rub": recs[-1].whirl not in ("contact-free", "non-periodic"),
        "peak_contact_force_N": max(r.peak_normal_force for r in recs),
        "peak_temperature_K": peak,
        "peak_rise_K": peak - result.run.thermal.ambient_temperature,
        "min_internal_clearance_um": min(internal) * 1e6 if not math.isnan(internal[0])
        else math.nan,
        "internal_clearance_lost_s": _nan(result.events[name]["internal_clearance_lost"]),
        "over_temperature_s": _nan(result.events[name]["over_temperature"]),
        "heat_in_J": recs[-1].heat_in,
        "damage": recs[-1].damage,
        "impacts": int(sum(r.impacts for r in recs)),
    }


def _engine_status(message: str) -> str:
    """The engine's status whose message a failed coast-down carries, as a study names it."""
    try:
        return Status(message).name.lower()
    except ValueError:
        return "error"


def coastdown_case_outcomes(result: CoastDownResult) -> dict[str, Any]:
    """Every outcome of one coast-down (:func:`coastdown_outcome_table` of its machine)."""
    failed = result.status is CoastDownStatus.NUMERICAL
    planes = {n: _plane(result, k, n) for k, n in enumerate(result.tdb_names())} \
        if result.records else {}
    seizures = [e["seizure"] for e in result.events.values() if e["seizure"] is not None]
    out: dict[str, Any] = {
        "status": _engine_status(result.detail) if failed else "success",
        "message": result.detail if failed else "",
        "stopped": result.status.name.lower(),
        "persistent_rub": any(p["persistent_rub"] for p in planes.values()),
        "peak_contact_force_N": max((p["peak_contact_force_N"] for p in planes.values()),
                                    default=0.0),
        "final_speed_rad_s": float(result.speed[-1]) if result.records else math.nan,
        "t_final_s": result.t_final,
        "seizure_s": min(seizures) if seizures else math.nan,
        "full_time_s": result.time_in("full"),
        "steps": result.steps,
    }
    return with_planes(out, planes)


def run_coastdown_case(case, values, *, extra=None) -> dict[str, Any]:
    """The outcomes of one case of a coast-down study (the study's runner), with the study's
    ``extra`` outcomes of its :class:`~ambcontact.coastdown.result.CoastDownResult`."""
    if case.command != "coastdown":
        raise ParameterError("base.command", case.command, '"coastdown" for this runner')
    result = coast_down(case.machine, case.run)
    return with_extra(coastdown_case_outcomes(result), extra, result)
