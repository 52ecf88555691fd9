"""What a study keeps of each case: a fixed table of scalar outcomes.

Every case gives the same variables, so that a study's results form one
labelled dataset. A case that could not be run (its parameters are
invalid, or the simulation raised) keeps its ``status`` and ``message``
and NaN (or ``False`` / ``-1``) elsewhere; it is never dropped. A run that
stopped before its end time (``max_steps``, a step-size underflow) keeps
what it did until then (its episodes, peak force, final position, steps),
but its verdicts and statistics of the end (:data:`END_OUTCOMES`: persistent
contact, recovery, the mean force of the last revolutions) are missing: its
end is not the run's end, and a study must not count it as a rub.

Conventions: the rotating frame is the key mark's, ``w = z exp(-i Omega t)``;
angles are ``arg(w)`` in degrees in (-180, 180]. The *action* is the
earliest control input in use (AMB force or TDB whirl); its start is the
start of its ramp.

>>> from ambcontact import presets, simulate
>>> out = case_outcomes(simulate(presets.paper("fig3")))
>>> out["status"], out["persistent_contact"], out["contact_episodes"]
('success', False, 0)
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..engine.analysis import (
    angle_deg,
    final_rotating_position,
    last_contact_end,
    mean_contact_force,
)
from ..engine.checkpoint import input_starts
from ..engine.result import Result

#: Status of a case whose parameters the model refuses.
STATUS_INVALID = "invalid"
#: Status of a case whose run raised an unexpected error.
STATUS_ERROR = "error"
#: Status of a case lost with its worker more often than the retry limit.
STATUS_LOST = "worker_lost"


@dataclass(frozen=True)
class Outcome:
    """One outcome variable: its dtype, unit and meaning."""

    dtype: str
    unit: str
    description: str

    @property
    def missing(self) -> Any:
        """Value of this outcome for a case that did not run."""
        return {"f": math.nan, "b": False, "i": -1, "U": ""}[np.dtype(self.dtype).kind]


NAN = math.nan

#: The outcomes of every case, in dataset order.
OUTCOMES: dict[str, Outcome] = {
    "status": Outcome("U", "", "how the case ended: success, max_steps, step_size_underflow, "
                      "non_finite_state, invalid, error or worker_lost"),
    "message": Outcome("U", "", "the reason, when the case did not succeed"),
    "persistent_contact": Outcome("bool", "", "in contact at the end of the run (False "
                                  "unless it reached its end time)"),
    "recovered": Outcome("bool", "", "in contact when the action started and free at the end "
                         "(False without an action)"),
    "time_to_recover_s": Outcome("float64", "s", "last loss of contact minus the action start "
                                 "(NaN unless recovered)"),
    "last_contact_end_s": Outcome("float64", "s", "when contact was last lost (NaN if never, "
                                  "or still in contact)"),
    "contact_episodes": Outcome("int64", "", "number of contact episodes"),
    "peak_contact_force_N": Outcome("float64", "N", "largest normal contact force of the run"),
    "peak_contact_force_after_action_N": Outcome("float64", "N", "largest normal contact force "
                                                 "from the action start on (NaN without one)"),
    "mean_contact_force_last_10_revs_N": Outcome("float64", "N", "mean normal contact force, "
                                                 "last 10 revolutions"),
    "final_u_mm": Outcome("float64", "mm", "rotating-frame position at the end, u = Re w"),
    "final_v_mm": Outcome("float64", "mm", "rotating-frame position at the end, v = Im w"),
    "final_radius_mm": Outcome("float64", "mm", "|w| at the end"),
    "final_angle_deg": Outcome("float64", "deg", "arg w at the end, (-180, 180]"),
    "t_final_s": Outcome("float64", "s", "time the run reached"),
    "steps": Outcome("int64", "", "integrator steps taken"),
}


#: Outcomes that judge the end of the run: missing unless it reached its end time.
END_OUTCOMES = ("persistent_contact", "recovered", "time_to_recover_s",
                "mean_contact_force_last_10_revs_N")


def action_start(result: Result) -> float | None:
    """Start of the earliest control input in use (s), or None if there is none."""
    return min(input_starts(result.scenario), default=None)


def _in_contact_at(result: Result, t: float) -> bool:
    return any(e.start <= t and (e.end is None or e.end > t) for e in result.episodes)


def _peak_after(result: Result, t: float) -> float:
    sampled = result.normal_force[result.t >= t]
    sampled = sampled[np.isfinite(sampled)]
    peaks = [e.peak_force for e in result.episodes if e.start >= t]
    return float(max([*peaks, *sampled.tolist(), 0.0]))


def case_outcomes(result: Result) -> dict[str, Any]:
    """The :data:`OUTCOMES` of one run."""
    t_a = action_start(result)
    persistent = result.in_contact_at_end
    recovered = t_a is not None and _in_contact_at(result, t_a) and not persistent
    last_end = last_contact_end(result)
    w = final_rotating_position(result)
    out = {
        "status": result.status.name.lower(),
        "message": "" if result.status.ok else result.status.value,
        "persistent_contact": persistent,
        "recovered": recovered,
        "time_to_recover_s": last_end - t_a if recovered and last_end is not None else NAN,
        "last_contact_end_s": NAN if last_end is None else last_end,
        "contact_episodes": len(result.episodes),
        "peak_contact_force_N": max((e.peak_force for e in result.episodes), default=0.0),
        "peak_contact_force_after_action_N": NAN if t_a is None else _peak_after(result, t_a),
        "mean_contact_force_last_10_revs_N": mean_contact_force(result),
        "final_u_mm": w.real * 1e3,
        "final_v_mm": w.imag * 1e3,
        "final_radius_mm": abs(w) * 1e3,
        "final_angle_deg": angle_deg(w),
        "t_final_s": result.t_final,
        "steps": result.stats.steps,
    }
    if not result.status.ok:  # stopped early: where it stopped is no end state
        out.update({name: OUTCOMES[name].missing for name in END_OUTCOMES})
    return out


def failed_outcomes(status: str, message: str,
                    table: Mapping[str, Outcome] | None = None) -> dict[str, Any]:
    """The outcomes of a case that did not run: its status and why, the rest missing.

    ``table`` is the study's table of outcomes (default :data:`OUTCOMES`, the
    disk's; a machine study's is
    :func:`~ambcontact.sweep.machine_outcomes.machine_outcome_table`).
    """
    out = {name: o.missing for name, o in (OUTCOMES if table is None else table).items()}
    out["status"], out["message"] = status, message
    return out


#: Extra outcomes of a study: a run's result -> {name: number}.
ExtraOutcomes = Callable[[Any], Mapping[str, float]]


def with_extra(record: dict[str, Any], extra: ExtraOutcomes | None,
               result: Any) -> dict[str, Any]:
    """``record`` with a study's extra outcomes of ``result`` (``extra(result) -> {name:
    number}``) added as floats; ``record`` as it is when there are none."""
    if extra is not None:
        record.update({k: float(v) for k, v in extra(result).items()})
    return record
