"""The paper job's computation: every case of the paper, the phase scan, the stiffness study.

Nothing here draws; :mod:`~ambcontact.report.paper.figures` draws from what
:func:`compute` returns.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from ... import presets, theory
from ...engine import analysis
from ...engine.model import Scenario
from ...engine.result import Result
from ...machine.scenario_run import simulate

#: the numbers the paper quotes (Figs 3-8)
PAPER_NUMBERS = {
    "contact_free_radius_mm": 0.166,
    "fig4_persistent_rub": True,
    "amb_loss_force_N": {"180": 270.0, "150": 340.0, "-150": 425.0},
    "tdb_whirl_recovers": True,
    "tdb_whirl_phase_deg": 90.0,
}
PAPER_CASES = ("fig1", "fig3", "fig4", "fig5", "fig6a", "fig6b", "fig8")
TDB_PHASE_STEP_DEG = 5.0
STIFFNESSES = (1e8, 1e9, 5e9)
#: The run of Fig 8 at the middle of our recovery window, beside the paper's phase.
FIG8_BEST = "fig8_best_phase"
#: Simulations the job runs, for its progress bar.
N_RUNS = len(PAPER_CASES) + int(360 / TDB_PHASE_STEP_DEG) + len(STIFFNESSES) + 2

Tick = Callable[[str], None]


def _no_tick(_: str) -> None:
    """Progress callback that shows nothing."""


def run_cases(tick: Tick = _no_tick) -> dict[str, Result]:
    """Every case of the paper on the shipped preset, by name."""
    results = {}
    for case in PAPER_CASES:
        tick(case)
        results[case] = simulate(presets.paper(case))
    return results


def tdb_phase_scan(base: Scenario, step_deg: float = TDB_PHASE_STEP_DEG,
                   tick: Tick = _no_tick) -> list[tuple[float, bool]]:
    """Whether each TDB whirl phase (from the key mark) ends contact-free."""
    rows = []
    for phase in np.arange(-180.0, 180.0, step_deg):
        tick(f"TDB phase {phase:+.0f} deg")
        r = simulate(base.replace(tdb_whirl=base.tdb_whirl.replace(phase_deg=float(phase))))
        rows.append((float(phase), not r.in_contact_at_end))
    return rows


def phase_windows(rows: list[tuple[float, bool]], step_deg: float) -> list[list[float]]:
    """Runs of recovering phases as ``[from, to]`` intervals (deg), wrapping through 180.

    Examples
    --------
    >>> phase_windows([(-180.0, True), (-90.0, False), (0.0, False), (90.0, True)], 90.0)
    [[90.0, 180.0]]
    """
    ok = [phase for phase, good in rows if good]
    if not ok:
        return []
    if len(ok) == len(rows):
        return [[-180.0, 180.0]]
    windows: list[list[float]] = []
    for phase in ok:
        if windows and math.isclose(phase - windows[-1][1], step_deg):
            windows[-1][1] = phase
        else:
            windows.append([phase, phase])
    first, last = windows[0], windows[-1]
    if len(windows) > 1 and math.isclose(first[0], -180.0) and math.isclose(
            last[1] + step_deg, 180.0):
        windows = [[last[0], first[1] + 360.0], *windows[1:-1]]
    return [[w[0], w[1] - 360.0 if w[1] > 180.0 else w[1]] for w in windows]


def stiffness_study(tick: Tick = _no_tick) -> list[dict]:
    """Steady rub of the Fig 4 case for several contact stiffnesses."""
    rows = []
    base = presets.paper("fig4")
    for k in STIFFNESSES:
        tick(f"contact stiffness {k:.0e} N/m")
        sc = base.replace(system=base.system.replace(
            contact=base.system.contact.replace(stiffness=k)))
        s = analysis.summary(simulate(sc))
        rows.append({"contact_stiffness_N_per_m": k,
                     "in_contact_at_end": s["in_contact_at_end"],
                     "mean_contact_force_N": s["mean_contact_force_last_10_revs_N"],
                     "radius_mm": s["rotating_frame_final"]["radius_mm"],
                     "angle_deg": s["rotating_frame_final"]["angle_deg"]})
    return rows


def rigid_tdb_rub() -> dict:
    """The Fig 1 kick with a rigid TDB and a stiff, damped contact: the simulated rub."""
    case = presets.paper("fig1")
    sysm = case.system.replace(tdb=case.system.tdb.replace(rigid=True),
                               contact=case.system.contact.replace(stiffness=5e9, damping=2e3))
    s = analysis.summary(simulate(case.replace(system=sysm)))
    return {"contact_stiffness_N_per_m": 5e9, "contact_damping_N_s_per_m": 2e3,
            "in_contact_at_end": s["in_contact_at_end"],
            "mean_contact_force_N": s["mean_contact_force_last_10_revs_N"],
            "angle_deg": s["rotating_frame_mean_last_10_revs"]["angle_deg"]}


def best_phase(windows: list[list[float]]) -> float | None:
    """Middle of the widest recovering window (deg), None if no phase recovers.

    >>> best_phase([[150.0, -170.0], [0.0, 10.0]])
    170.0
    """
    if not windows:
        return None
    width = [((b - a) % 360.0) for a, b in windows]
    a, b = windows[int(np.argmax(width))]
    mid = a + ((b - a) % 360.0) / 2.0
    return (mid + 180.0) % 360.0 - 180.0


def _simulated_numbers(results: dict[str, Result], rows: list[tuple[float, bool]],
                       windows: list[list[float]], stiff: list[dict]) -> dict:
    """Our side of the comparison table, from the runs."""
    fig3 = analysis.summary(results["fig3"])
    return {
        "contact_free_radius_mm": fig3["rotating_frame_final"]["radius_mm"],
        "contact_free_radius_theory_mm":
            abs(theory.contact_free_orbit(results["fig3"].scenario.system)) * 1e3,
        "fig1_persistent_rub": results["fig1"].in_contact_at_end,
        "fig4_persistent_rub": results["fig4"].in_contact_at_end,
        "amb_loss_force_N": {
            key: analysis.amb_force_at_last_loss(results[case])
            for key, case in (("180", "fig5"), ("150", "fig6a"), ("-150", "fig6b"))},
        "amb_ramp_target_N": {"180": 270.0, "150": 340.0, "-150": 425.0},
        "tdb_whirl_recovers_at_paper_phase": not results["fig8"].in_contact_at_end,
        "tdb_whirl_recovery_phase_windows_deg": windows,
        "tdb_whirl_phase_scan": [{"phase_deg": p, "recovers": ok} for p, ok in rows],
        "contact_stiffness_study": stiff,
        "cases": {case: analysis.summary(r) for case, r in results.items()},
    }


def compute(tick: Tick = _no_tick) -> tuple[dict, dict[str, Result]]:
    """Run everything; return the summary numbers and the results by case.

    The results hold every case of :data:`PAPER_CASES` and, where some
    TDB whirl phase recovers, :data:`FIG8_BEST`: Fig 8 at the middle of
    the widest recovering window.
    """
    results = run_cases(tick)
    fig8 = presets.paper("fig8")
    rows = tdb_phase_scan(fig8, tick=tick)
    windows = phase_windows(rows, TDB_PHASE_STEP_DEG)
    ours = _simulated_numbers(results, rows, windows, stiffness_study(tick))
    system = results["fig1"].scenario.system
    ours["theory_rigid_tdb"] = theory.summary(system)
    ours["theory_hardware"] = theory.summary(system, form="hardware")
    tick("fig1 with a rigid TDB")
    ours["theory_rigid_tdb"]["simulated"] = rigid_tdb_rub()
    best = best_phase(windows)
    if best is not None:
        tick(f"fig8 at {best:.0f} deg")
        results[FIG8_BEST] = simulate(fig8.replace(tdb_whirl=fig8.tdb_whirl.replace(
            phase_deg=best)))
    numbers = {"paper": PAPER_NUMBERS, "ours": ours,
               "conventions": analysis.CONVENTIONS,
               "notes": {"tdb_whirl": "radius 0.1 mm ramped in over 0.1 s from t = 0.1 s; "
                                      "phases from the key mark (the unbalance's "
                                      "at 0)",
                         "amb_force": "ramped from 0 at t = 0.1 s to the paper's value "
                                      "over 0.1 s and held"}}
    return numbers, results
