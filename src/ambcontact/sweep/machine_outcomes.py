"""What a machine study keeps of each case: run-wide outcomes and the outcomes of every TDB plane.

A machine study's dataset has the run-wide variables :data:`RUN_OUTCOMES`
and, for each TDB plane of the machine (``[[tdb]]`` of the machine file),
the variables :data:`PLANE_OUTCOMES` named ``PLANE.KEY`` with the plane's
station name, e.g. ``nde-tdb.persistent_rub``. Like the disk's
(:mod:`.outcomes`), a case that could not be run keeps its ``status`` and
``message`` and NaN (or ``False`` / ``-1``) elsewhere, and a run that
stopped before its end time has no verdict of its end: ``persistent_rub``
is False for it, as the disk's ``persistent_contact`` is
(:data:`~ambcontact.sweep.outcomes.END_OUTCOMES`).

Conventions (those of ``ambcontact simulate MACHINE.toml --json``,
:func:`ambcontact.files.machine_results.plane_summary`): the key-mark
frame ``w = z exp(-i Omega t)``, ``z`` the rotor centre at the TDB plane in
the fixed frame; angles ``arg(w)`` in degrees in (-180, 180]. Statistics
of the last revolutions are NaN unless the run succeeded and reached its
end time.

>>> from ambcontact.presets import machine
>>> sorted(machine_outcome_table(machine("rigid-body")))[:3]
['backward_whirl', 'contact_episodes', 'de-tdb.contact_episodes']
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from ..files.drop_summary import relevitation
from ..files.machine_results import CONVENTIONS as SUMMARY_CONVENTIONS
from ..files.machine_results import plane_summary, reached_end
from ..machine import Machine, MachineResult, TDBTrace
from ..machine.whirl import classify_whirl, time_in
from .outcomes import OUTCOMES, Outcome

#: The conventions of a machine study's dataset (attributes ``convention_*``).
CONVENTIONS: dict[str, str] = {
    **SUMMARY_CONVENTIONS,
    "units": "SI; variables ending _mm are in millimetres",
    "outcomes": "run-wide variables, and PLANE.KEY for outcome KEY at the TDB plane PLANE "
                "(its [[tdb]] name)",
}

#: Run-wide outcomes of a machine case, in dataset order.
RUN_OUTCOMES: dict[str, Outcome] = {
    "status": OUTCOMES["status"],
    "message": OUTCOMES["message"],
    "persistent_rub": Outcome("bool", "", "in contact at the end of the run at any TDB plane "
                              "(False unless it reached its end time)"),
    "contact_episodes": Outcome("int64", "", "contact episodes of every TDB plane together"),
    "peak_contact_force_N": Outcome("float64", "N", "largest normal contact force of the run "
                                    "at any TDB plane"),
    "backward_whirl": Outcome("bool", "", "any TDB plane in backward whirl (rolling or "
                              "whipping) in some window of the run"),
    "final_speed_rad_s": Outcome("float64", "rad/s", "spin speed at the end (a free spin's "
                                 "state, or the held speed)"),
    "relevitated": Outcome("int64", "", "after a restart: 1 re-levitated, 0 not, -1 no "
                           "restart or not judged (files.drop_summary.relevitation)"),
    "t_final_s": OUTCOMES["t_final_s"],
    "steps": OUTCOMES["steps"],
}

#: Outcomes of each TDB plane (dataset variables ``PLANE.KEY``), in dataset order.
PLANE_OUTCOMES: dict[str, Outcome] = {
    "persistent_rub": Outcome("bool", "", "in contact at this plane at the end of the run "
                              "(False unless it reached its end time)"),
    "contact_episodes": Outcome("int64", "", "contact episodes at this plane"),
    "peak_contact_force_N": Outcome("float64", "N", "largest normal contact force at this "
                                    "plane (0 without contact)"),
    "mean_contact_force_last_10_revs_N": Outcome("float64", "N", "mean normal contact force "
                                                 "at this plane, last 10 revolutions (NaN "
                                                 "unless the run reached its end)"),
    "last_contact_end_s": Outcome("float64", "s", "when contact at this plane was last lost "
                                  "(NaN if never, or still in contact)"),
    "final_u_mm": Outcome("float64", "mm", "key-mark frame position at this plane at the end, "
                          "u = Re w"),
    "final_v_mm": Outcome("float64", "mm", "key-mark frame position at this plane at the end, "
                          "v = Im w"),
    "final_radius_mm": Outcome("float64", "mm", "|w| at this plane at the end"),
    "final_angle_deg": Outcome("float64", "deg", "arg w at this plane at the end, (-180, 180]"),
    "friction_heat_J": Outcome("float64", "J", "energy this TDB's friction (and a race's "
                               "drag) dissipated over the run"),
    "time_in_backward_whirl_s": Outcome("float64", "s", "time this plane spent in backward "
                                        "whirl, rolling or whipping (machine.whirl)"),
}


def plane_key(plane: str, key: str) -> str:
    """The dataset variable of outcome ``key`` at the TDB plane ``plane``.

    >>> plane_key("nde-tdb", "persistent_rub")
    'nde-tdb.persistent_rub'
    """
    return f"{plane}.{key}"


def plane_outcome_table(machine: Machine, run_outcomes: dict[str, Outcome],
                        plane_outcomes: dict[str, Outcome]) -> dict[str, Outcome]:
    """``run_outcomes``, then ``plane_outcomes`` for each TDB plane of ``machine`` (named
    ``PLANE.KEY``, :func:`plane_key`)."""
    table = dict(run_outcomes)
    for tdb in machine.tdbs:
        for key, outcome in plane_outcomes.items():
            table[plane_key(tdb.name, key)] = Outcome(outcome.dtype, outcome.unit,
                                                      f"{tdb.name}: {outcome.description}")
    return table


def with_planes(out: dict[str, Any], planes: dict[str, dict[str, Any]]) -> dict[str, Any]:
    """``out`` with each plane's outcomes added under ``PLANE.KEY``."""
    for name, values in planes.items():
        out.update({plane_key(name, k): v for k, v in values.items()})
    return out


def machine_outcome_table(machine: Machine) -> dict[str, Outcome]:
    """Every outcome of a case of ``machine``: :data:`RUN_OUTCOMES`, then each plane's."""
    return plane_outcome_table(machine, RUN_OUTCOMES, PLANE_OUTCOMES)


def _number(value: float | None) -> float:
    return math.nan if value is None else float(value)


def _backward_time(result: MachineResult, trace: TDBTrace) -> float:
    found = classify_whirl(result, trace)
    return time_in(found, "backward whirl") + time_in(found, "backward whip")


def _last_finite(values: np.ndarray) -> float:
    ok = np.flatnonzero(np.isfinite(values))
    return float(values[ok[-1]]) if ok.size else math.nan


def plane_outcomes(result: MachineResult, trace: TDBTrace) -> dict[str, Any]:
    """The :data:`PLANE_OUTCOMES` of one TDB plane of a run (keys without the plane name)."""
    summary = plane_summary(result, trace)
    final = summary["rotating_frame_final"]
    last_end = None if trace.in_contact_at_end or not trace.episodes else trace.episodes[-1].end
    return {
        # a run stopped early did not end in contact: it stopped there
        "persistent_rub": bool(trace.in_contact_at_end) and reached_end(result),
        "contact_episodes": len(trace.episodes),
        "peak_contact_force_N": float(max((e.peak_force for e in trace.episodes), default=0.0)),
        "mean_contact_force_last_10_revs_N": _number(
            summary["mean_contact_force_last_10_revs_N"]),
        "last_contact_end_s": _number(last_end),
        "final_u_mm": _number(final["u_mm"]),
        "final_v_mm": _number(final["v_mm"]),
        "final_radius_mm": _number(final["radius_mm"]),
        "final_angle_deg": _number(final["angle_deg"]),
        "friction_heat_J": _last_finite(trace.dissipated_energy),
        "time_in_backward_whirl_s": _backward_time(result, trace),
    }


def _relevitated(result: MachineResult) -> int:
    found = relevitation(result)
    return -1 if found is None or found["success"] is None else int(found["success"])


def machine_case_outcomes(result: MachineResult) -> dict[str, Any]:
    """Every outcome of one machine run (:func:`machine_outcome_table` of its machine)."""
    planes = {t.name: plane_outcomes(result, t) for t in result.tdbs}
    out: dict[str, Any] = {
        "status": result.status.name.lower(),
        "message": "" if result.status.ok else result.status.value,
        "persistent_rub": any(p["persistent_rub"] for p in planes.values()),
        "contact_episodes": sum(p["contact_episodes"] for p in planes.values()),
        "peak_contact_force_N": max((p["peak_contact_force_N"] for p in planes.values()),
                                    default=0.0),
        "backward_whirl": any(p["time_in_backward_whirl_s"] > 0.0 for p in planes.values()),
        "final_speed_rad_s": _last_finite(result.speed),
        "relevitated": _relevitated(result),
        "t_final_s": float(result.t_final),
        "steps": int(result.stats.steps),
    }
    return with_planes(out, planes)
