"""Monte Carlo evaluation of recovery policies, run through the sweep layer.

Each *draw* is a machine state the policies must deal with: unbalance
magnitude (inside the bi-stable band) and phase on the rotor, spin speed,
and the direction of the kick that throws the rotor into the TDB. Every
policy meets every draw (same sensor noise seed), so the success rates
compare like with like. A draw whose kick does not end in persistent
contact has nothing to recover from; it counts only as a check that no
action was taken.

A whole machine's campaign (:func:`machine_campaign_study`) draws the same
four things relative to its file: every unbalance scaled and turned
together on the rotor (:data:`MACHINE_RANGES`), the speed about the
file's, and the kick's direction; the supervisor watches one TDB plane
(:mod:`ambcontact.control.machine_loop`).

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
from ..sweep.machine_outcomes import machine_case_outcomes
from ..sweep.machines import MachineCase
from ..sweep.outcomes import case_outcomes
from ..sweep.parameters import with_parameters
from ..sweep.spaces import CaseList, RandomSample
from ..sweep.study import Study
from .closed_loop import simulate_supervised
from .machine_estimator import find_station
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
#: Default ranges of a machine's draw: a factor on every unbalance's magnitude, a turn added
#: to every unbalance's phase (deg), a factor on the file's speed, the kick's direction (deg).
MACHINE_RANGES = {"unbalance.scale": [0.5, 1.5], "unbalance.turn_deg": [-180.0, 180.0],
                  "speed.ratio": [0.9, 1.1], "kick.direction_deg": [-180.0, 180.0]}
#: A machine's default kick speed per ``c_r Omega`` at the watched TDB: the disk's 0.5 m/s
#: at the paper's 0.4 mm and 1000 rad/s.
KICK_PER_CLEARANCE_SPEED = KICK_SPEED / (0.4e-3 * 1000.0)
#: The summary's entries a machine case does not keep as outcomes (names, a list).
_NOT_OUTCOMES = ("policy", "status", "watch", "station", "other_tdbs_in_contact_at_end")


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


def machine_campaign_case(base: MachineCase, values: Mapping[str, Any]) -> MachineCase:
    """The machine and run of one case of a machine campaign: the draw on the base."""
    machine = base.machine
    scale, turn = values["unbalance.scale"], values["unbalance.turn_deg"]
    speed = machine.speed * values["speed.ratio"]
    machine = machine.replace(speed=speed, max_speed=max(machine.max_speed, speed),
                              unbalances=tuple(u.replace(magnitude=u.magnitude * scale,
                                                         phase_deg=u.phase_deg + turn)
                                               for u in machine.unbalances))
    kick, angle = values["kick_speed_m_s"], math.radians(values["kick.direction_deg"])
    initial = base.run.initial.replace(rotor_velocity=(kick * math.cos(angle),
                                                       kick * math.sin(angle)))
    return MachineCase(machine, base.run.replace(initial=initial))


def supervised_machine_case(case: MachineCase, values: Mapping[str, Any]) -> dict:
    """Run one case of a machine campaign in closed loop: the machine's outcomes plus the
    supervisor's numbers. ``values["limit_N"]`` (0: the policy's own) bounds the AMB
    policies' force; ``values["station"]`` ("" for the default) is where they act."""
    from .machine_loop import simulate_supervised_machine

    limit = values["limit_N"]
    make = POLICIES[values["policy"]]
    policy = make(limit=limit) if limit > 0.0 and make is not POLICIES["tdb"] else make()
    station = values["station"] if policy.actuator == "amb" and values["station"] else None
    sensors = Sensors(noise_m=float(values["noise_m"]), seed=int(values["draw"]))
    run = simulate_supervised_machine(case.machine, policy, sensors, watch=values["watch"],
                                      station=station, run=case.run)
    out = machine_case_outcomes(run.result)
    for key, value in run.summary.items():
        if key not in _NOT_OUTCOMES:
            out[key] = math.nan if value is None else value
    return out


def _drawn_cases(draws: int, seed: int, policies: Sequence[str], ranges: Mapping[str, Any],
                 limits: Limits | None, **constants: Any) -> CaseList:
    """``draws`` random draws of ``ranges`` x ``policies``, each case with ``constants``.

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
    sample = RandomSample(dict(ranges), n=draws, seed=seed)
    return CaseList([{**sample.case(i), "draw": i, **constants, "policy": name}
                     for i in range(draws) for name in policies])


def campaign_study(draws: int = 60, seed: int = 0, policies: Sequence[str] = tuple(POLICIES),
                   ranges: Mapping[str, Any] | None = None, noise_m: float = 1e-6,
                   t_end: float = T_END, limits: Limits | None = None) -> Study:
    """``draws`` random machine states x ``policies``, as a :class:`~ambcontact.sweep.Study`.

    A policy named twice is run once (the first place kept). The number of
    cases (``draws`` x policies) is checked against ``limits`` (default
    :class:`~ambcontact.sweep.limits.Limits`) before any case is made.
    """
    cases = _drawn_cases(draws, seed, policies, RANGES if ranges is None else ranges, limits,
                         noise_m=noise_m)
    return Study("supervise-evaluate", campaign_base(t_end), cases,
                 builder=campaign_case, runner=supervised_case,
                 attrs={"frame": "policy phases from the key mark; unbalance phase on the rotor"})


def machine_campaign_study(base: MachineCase, draws: int = 60, seed: int = 0,
                           policies: Sequence[str] = tuple(POLICIES),
                           ranges: Mapping[str, Any] | None = None, noise_m: float = 1e-6,
                           watch: str | None = None, station: str | None = None,
                           kick_speed: float | None = None, limit: float | None = None,
                           limits: Limits | None = None) -> Study:
    """:func:`campaign_study` for a whole machine: ``draws`` draws of :data:`MACHINE_RANGES`
    on ``base`` x ``policies``, the supervisor watching TDB ``watch`` (default the first).

    The kick's speed is ``kick_speed`` (m/s), by default
    :data:`KICK_PER_CLEARANCE_SPEED` times the watched clearance times the
    file's speed; the AMB policies act at ``station`` (default the AMB
    moving the watched plane most) with at most ``limit`` (N; default
    their own 600 N), the TDB policy whirls the watched TDB.

    >>> from ambcontact.presets import machine, machine_run
    >>> base = MachineCase(machine("rigid-body"), machine_run("rigid-body"))
    >>> study = machine_campaign_study(base, draws=2, policies=("amb", "baseline"))
    >>> study.n_cases, study.space.case(0)["watch"], round(study.space.case(0)["kick_speed_m_s"], 4)
    (4, 'nde-tdb', 0.3125)
    """
    if not base.machine.tdbs:
        raise ParameterError("machine.tdbs", "()", "at least one TDB for the supervisor to watch")
    watch = base.machine.tdbs[0].name if watch is None else watch
    tdb = find_station(base.machine.tdbs, watch, "--watch", "TDB")
    if station is not None:
        find_station(base.machine.ambs, station, "--station", "AMB")
    if kick_speed is None:
        kick_speed = KICK_PER_CLEARANCE_SPEED * tdb.clearance * base.machine.speed
    for name, value in (("--kick-speed", kick_speed), ("--limit", limit)):
        if value is not None and not (math.isfinite(value) and value > 0.0):
            raise ParameterError(name, value, "a finite number > 0")
    cases = _drawn_cases(draws, seed, policies, MACHINE_RANGES if ranges is None else ranges,
                         limits, noise_m=noise_m, kick_speed_m_s=kick_speed, watch=watch,
                         station=station or "", limit_N=0.0 if limit is None else limit)
    return Study("supervise-evaluate", base, cases, builder=machine_campaign_case,
                 runner=supervised_machine_case,
                 attrs={"frame": "policy phases from the key mark; unbalance turn on the rotor",
                        "machine": base.machine.name, "watch": watch})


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
