"""Monte Carlo evaluation of recovery policies, run through the sweep layer.

Each *draw* is a machine state the policies must deal with: unbalance
magnitude (inside the bi-stable band) and phase on the rotor, spin speed,
and the direction of the kick that throws the rotor into the TDB. Every
policy meets every draw (same sensor noise seed), so the success rates
compare like with like. A draw whose kick does not end in persistent
contact has nothing to recover from; it counts only as a check that no
action was taken.

>>> study = campaign_study(draws=2, policies=("amb", "baseline"))
>>> study.n_cases, sorted(set(study.space.case(i)["policy"] for i in range(4)))
(4, ['amb', 'baseline'])
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
import xarray as xr

from ..engine.model import Scenario
from ..errors import ParameterError
from ..presets import paper
from ..sweep.limits import Limits, check_cases
from ..sweep.outcomes import case_outcomes
from ..sweep.parameters import with_parameters
from ..sweep.spaces import CaseList, RandomSample
from ..sweep.study import Study
from .closed_loop import simulate_supervised
from .policies import POLICIES
from .sensors import Sensors

#: Default ranges of a draw: over 900-1100 rad/s the closed form (hardware form) puts the
#: bi-stable band of the paper machine at 290-705 N or wider, so 300-600 N lies inside it.
RANGES = {"rotor.unbalance_force": [300.0, 600.0], "rotor.unbalance_phase_deg": [-180.0, 180.0],
          "rotor.speed": [900.0, 1100.0], "kick.direction_deg": [-180.0, 180.0]}
#: Speed of the kick (m/s) and simulated time of a case (s).
KICK_SPEED = 0.5
T_END = 0.7
_NOT_SCENARIO = ("policy", "draw", "noise_m")


def campaign_base(t_end: float = T_END) -> Scenario:
    """The Fig 4 machine (nonlinear AMB) with a 0.5 m/s kick, ``t_end`` long."""
    return paper("fig4").replace(initial=paper("fig4").initial.replace(
        rotor_velocity=(KICK_SPEED, 0.0))).with_solver(t_end=t_end)


def campaign_case(base: Scenario, values: Mapping[str, Any]) -> Scenario:
    """The scenario of one case: the draw's parameters on the base (policy set aside)."""
    return with_parameters(base, {k: v for k, v in values.items() if k not in _NOT_SCENARIO})


def supervised_case(scenario: Scenario, values: Mapping[str, Any]) -> dict:
    """Run one case in closed loop: the standard outcomes plus the supervisor's numbers."""
    policy = POLICIES[values["policy"]]()
    sensors = Sensors(noise_m=float(values.get("noise_m", 1e-6)), seed=int(values["draw"]))
    run = simulate_supervised(scenario, policy, sensors)
    out = case_outcomes(run.result)
    for key, value in run.summary.items():
        if key in ("policy", "status"):
            continue
        out[key] = math.nan if value is None else value
    return out


def campaign_study(draws: int = 60, seed: int = 0, policies: Sequence[str] = tuple(POLICIES),
                   ranges: Mapping[str, Any] | None = None, noise_m: float = 1e-6,
                   t_end: float = T_END, limits: Limits | None = None) -> Study:
    """``draws`` random machine states x ``policies``, as a :class:`~ambcontact.sweep.Study`.

    A policy named twice is run once (the first place kept). The number of
    cases (``draws`` x policies) is checked against ``limits`` (default
    :class:`~ambcontact.sweep.limits.Limits`) before any case is made.
    """
    policies = list(dict.fromkeys(policies))  # duplicates would count their draws twice
    unknown = [p for p in policies if p not in POLICIES]
    if unknown or not policies:
        raise ParameterError("policies", list(policies), "names among " + ", ".join(POLICIES))
    if isinstance(draws, bool) or not isinstance(draws, int) or draws < 1:
        raise ParameterError("draws", draws, "a whole number >= 1")
    check_cases(draws * len(policies), Limits() if limits is None else limits,
                (draws, len(policies)))
    sample = RandomSample(dict(RANGES if ranges is None else ranges), n=draws, seed=seed)
    cases = [{**sample.case(i), "draw": i, "noise_m": noise_m, "policy": name}
             for i in range(draws) for name in policies]
    return Study("supervise-evaluate", campaign_base(t_end), CaseList(cases),
                 builder=campaign_case, runner=supervised_case,
                 attrs={"frame": "policy phases from the key mark; unbalance phase on the rotor"})


def policy_report(ds: xr.Dataset) -> dict:
    """Per policy: success rate over the draws that rubbed, recovery time, peak force, re-contacts.

    A draw counts when the supervisor detected persistent contact in it
    (the same for every policy: the motion before the action does not
    depend on the policy).
    """
    report = {}
    policy = ds["policy"].values.astype(str)
    rubbed = ds["rubbed"].values.astype(bool)
    for name in dict.fromkeys(policy):
        mine = policy == name
        rub = mine & rubbed
        ok = rub & ds["recovered"].values.astype(bool)
        times = ds["time_to_recover_s"].values[ok]
        peaks = ds["peak_contact_force_during_recovery_N"].values[rub]
        report[name] = {
            "draws": int(mine.sum()), "draws_with_persistent_rub": int(rub.sum()),
            "recovered": int(ok.sum()),
            "success_rate": float(ok.sum() / rub.sum()) if rub.any() else math.nan,
            "time_to_recover_s_median": float(np.median(times)) if times.size else math.nan,
            "time_to_recover_s_max": float(times.max()) if times.size else math.nan,
            "peak_contact_force_N_median": float(np.nanmedian(peaks)) if peaks.size else math.nan,
            "recontacts_after_handback": int(ds["recontacts_after_handback"].values[mine].sum()),
            "withdrawals": int(ds["withdrawals"].values[mine].sum()),
            "actions_without_rub": int((mine & ~rubbed & np.isfinite(
                ds["action_start_s"].values.astype(float))).sum()),
            "failed_runs": int((ds["status"].values[mine] != "success").sum()),
        }
    return report
