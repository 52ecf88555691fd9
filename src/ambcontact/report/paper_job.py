"""``ambcontact paper``: every case of the paper on the shipped preset, with a report.

Writes one PNG per figure, ``report.md`` (the paper's quoted numbers beside
ours), the same as a self-contained ``report.html``, and ``summary.json``
(the same numbers), and every case's results as NetCDF in ``results/``
(redraw them with ``ambcontact plot``). Phases are measured from
the unbalance force (our convention); the paper does not state its origin,
so for the TDB actuation we also report the window of phases that
recovers the rotor in our convention.
"""

from __future__ import annotations

import json
import math
from collections.abc import Callable
from pathlib import Path

import numpy as np

from .. import presets, theory
from ..engine import analysis
from ..engine.model import Scenario
from ..engine.result import Result
from ..engine.simulate import simulate

#: the numbers the paper quotes (Figs 3-8)
PAPER_NUMBERS = {
    "contact_free_radius_mm": 0.166,
    "fig4_persistent_rub": True,
    "amb_loss_force_N": {"180": 270.0, "150": 340.0, "-150": 425.0},
    "tdb_whirl_recovers": True,
    "tdb_whirl_phase_deg": 90.0,
}
TDB_PHASE_STEP_DEG = 5.0
STIFFNESSES = (1e8, 1e9, 5e9)


def _run_cases(tick: Callable[[str], None]) -> dict[str, Result]:
    results = {}
    for case in ("fig1", "fig3", "fig4", "fig5", "fig6a", "fig6b", "fig8"):
        tick(case)
        results[case] = simulate(presets.paper(case))
    return results


def tdb_phase_scan(base: Scenario, step_deg: float = TDB_PHASE_STEP_DEG,
                   tick: Callable[[str], None] = lambda _: None) -> list[tuple[float, bool]]:
    """Whether each TDB whirl phase (from the unbalance force) ends contact-free."""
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


def stiffness_study(tick: Callable[[str], None]) -> list[dict]:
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


def compute(tick: Callable[[str], None] = lambda _: None) -> tuple[dict, dict[str, Result]]:
    """Run everything; return the summary numbers and the results by case."""
    results = _run_cases(tick)
    fig8 = presets.paper("fig8")
    rows = tdb_phase_scan(fig8, tick=tick)
    windows = phase_windows(rows, TDB_PHASE_STEP_DEG)
    stiff = stiffness_study(tick)
    theory_radius = abs(theory.contact_free_orbit(results["fig3"].scenario.system)) * 1e3
    fig3 = analysis.summary(results["fig3"])
    ours = {
        "contact_free_radius_mm": fig3["rotating_frame_final"]["radius_mm"],
        "contact_free_radius_theory_mm": theory_radius,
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
    ours["theory_rigid_tdb"] = theory.summary(results["fig1"].scenario.system)
    ours["theory_hardware"] = theory.summary(results["fig1"].scenario.system, form="hardware")
    tick("fig1 with a rigid TDB")
    ours["theory_rigid_tdb"]["simulated"] = rigid_tdb_rub()
    numbers = {"paper": PAPER_NUMBERS, "ours": ours,
               "conventions": analysis.CONVENTIONS,
               "notes": {"tdb_whirl": "radius 0.1 mm ramped in over 0.1 s from t = 0.1 s; "
                                      "phases from the unbalance force",
                         "amb_force": "ramped from 0 at t = 0.1 s to the paper's value "
                                      "over 0.1 s and held"}}
    return numbers, results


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


def _best_phase(windows: list[list[float]]) -> float | None:
    """Middle of the widest recovering window (deg)."""
    if not windows:
        return None
    width = [((b - a) % 360.0) for a, b in windows]
    a, b = windows[int(np.argmax(width))]
    mid = a + ((b - a) % 360.0) / 2.0
    return (mid + 180.0) % 360.0 - 180.0


def draw(numbers: dict, results: dict[str, Result], out: Path) -> list[str]:
    """Write one PNG per figure into ``out``; return the file names."""
    from . import figures as plotting

    files = {}
    files["fig1.png"] = plotting.orbits(results["fig1"], title="Fig 1: linearised AMB, "
                                        "0.3 m/s kick -> persistent forward rub")
    fig3 = plotting.orbits(results["fig3"], title="Fig 3: step of unbalance 425 N from rest")
    w11 = theory.step_response_rotating(results["fig3"].scenario.system, results["fig3"].t)
    fig3.axes[1].plot(w11.real * 1e3, w11.imag * 1e3, "k:", lw=1.0, label="Eq. (11)")
    fig3.axes[1].legend(loc="best", fontsize="small")
    files["fig3.png"] = fig3
    files["fig4.png"] = plotting.orbits(results["fig4"], title="Fig 4: nonlinear AMB, "
                                        "0.3 m/s kick -> persistent forward rub")
    files["fig5.png"] = plotting.orbits(results["fig5"], title="Fig 5: synchronous AMB force "
                                        "at 180 deg (from unbalance), ramp to 270 N")
    files["fig6.png"] = plotting.rotating_overlay(
        [results["fig6a"], results["fig6b"]],
        ["+150 deg, ramp to 340 N", "-150 deg, ramp to 425 N"],
        title="Fig 6: synchronous AMB force, phase from unbalance force")
    files["fig7.png"] = plotting.contact_force_figure(
        results["fig6b"], title="Fig 7: contact force, AMB force at -150 deg to 425 N")
    best = _best_phase(numbers["ours"]["tdb_whirl_recovery_phase_windows_deg"])
    fig8 = [results["fig8"]]
    labels = ["0.1 mm at 90 deg (paper's value, our phase origin)"]
    if best is not None:
        base = presets.paper("fig8")
        fig8.append(simulate(base.replace(tdb_whirl=base.tdb_whirl.replace(phase_deg=best))))
        labels.append(f"0.1 mm at {best:.0f} deg (middle of our recovery window)")
    files["fig8.png"] = plotting.rotating_overlay(
        fig8, labels, title="Fig 8: synchronous TDB whirl, phase from unbalance force")
    for name, fig in files.items():
        plotting.save(fig, out / name)
    return list(files)


def _fmt(value, unit: str = "") -> str:
    if value is None:
        return "no loss of contact"
    if isinstance(value, bool):
        return "yes" if value else "no"
    return f"{value:.3g}{unit}"


def _windows(theory_numbers: dict) -> str:
    return ", ".join(f"[{a:+.0f}, {b:+.0f}] deg" for a, b in
                     theory_numbers["tdb_recovery_phase_window_deg"]) or "none"


def report_markdown(numbers: dict, figures: list[str]) -> str:
    """The report: the paper's numbers beside ours, then the figures."""
    paper, ours = numbers["paper"], numbers["ours"]
    windows = ", ".join(f"[{a:+.0f}, {b:+.0f}]" for a, b in
                        ours["tdb_whirl_recovery_phase_windows_deg"]) or "none"
    rows = [
        ("Contact-free orbit radius (Fig 3)", f"{paper['contact_free_radius_mm']} mm",
         f"{ours['contact_free_radius_mm']:.4f} mm (Eq. 4: "
         f"{ours['contact_free_radius_theory_mm']:.4f} mm)"),
        ("Persistent rub after 0.3 m/s kick, linearised AMB (Fig 1)", "yes",
         _fmt(ours["fig1_persistent_rub"])),
        ("Persistent rub after 0.3 m/s kick, nonlinear AMB (Fig 4)", "yes",
         _fmt(ours["fig4_persistent_rub"])),
    ]
    th, hw = ours["theory_rigid_tdb"], ours["theory_hardware"]
    for key in ("180", "150", "-150"):
        rows.append((f"AMB force amplitude at loss of contact, phase {key} deg (Figs 5-6)",
                     f"{paper['amb_loss_force_N'][key]:.0f} N",
                     _fmt(ours["amb_loss_force_N"][key], " N")
                     + f" (ramp target {ours['amb_ramp_target_N'][key]:.0f} N; quasi-static "
                     f"closed form: {_fmt(hw['amb_recovery_min_force_N'][key], ' N')} "
                     f"with the real TDB, {_fmt(th['amb_recovery_min_force_N'][key], ' N')} "
                     "in the paper form)"))
    rows.append(("TDB whirl 0.1 mm recovers (Fig 8)", "yes, at 90 deg (origin not stated)",
                 f"at 90 deg from unbalance: {_fmt(ours['tdb_whirl_recovers_at_paper_phase'])}; "
                 f"recovering phases: {windows} deg (closed form: "
                 f"{_windows(hw)} with the real TDB, {_windows(th)} in the paper form)"))
    lines = ["# ambcontact: the paper's cases on the shipped preset", "",
             "Phases are measured from the unbalance force; the rotating frame is "
             "w = z exp(-i(Omega t + phi_u)). The paper does not state its phase origin, so "
             "phases may differ from its values by a constant.", "",
             "| quantity | paper | ambcontact |", "|---|---|---|"]
    lines += [f"| {a} | {b} | {c} |" for a, b, c in rows]
    lines += ["", "Why the simulated thresholds lie above the closed forms: the closed forms are "
              "quasi-static (the rub is lost where its stable branch merges with the saddle), "
              "while the 0.1 s ramps keep rising during the few revolutions the rotor needs to "
              "slide off, so contact is lost late; slower ramps approach the closed form "
              "(tested). The TDB's mount moves the thresholds (hardware against paper form), "
              "and the simulated cases use the nonlinear 8-pole AMB, whose forces at 0.4 mm "
              "from the centre differ from the linearisation the theory uses (which also makes "
              "+150 and -150 deg unequal in the simulation while they are mirror images in "
              "the theory)."]
    lines += ["", "## Closed-form rub (rigid TDB, rigid contact; Eqs 5-10)", "",
              f"Bi-stable band of the unbalance: a rub exists above "
              f"{th['rub_min_unbalance_N']:.1f} N, the contact-free orbit below "
              f"{th['contact_free_max_unbalance_N']:.1f} N (f_u = 425 N).", "",
              "| branch | contact force (N) | psi (deg) | arg(w_C) (deg) | stable |",
              "|---|---|---|---|---|"]
    for i, b in enumerate(th["rub_branches"], 1):
        lines.append(f"| {i} | {b['contact_force_N']:.1f} | {b['psi_deg']:.2f} "
                     f"| {b['angle_deg']:.2f} | {_fmt(b['stable'])} |")
    fig1 = ours["cases"]["fig1"]
    sim = th["simulated"]
    hw1 = hw["rub_branches"][0]
    lines += ["", "The simulated Fig 1 rub (resilient TDB, compliant contact) settles at "
              f"{fig1['mean_contact_force_last_10_revs_N']:.1f} N, "
              f"arg(w) = {fig1['rotating_frame_mean_last_10_revs']['angle_deg']:.2f} deg; "
              f"the closed form with the real hardware gives {hw1['contact_force_N']:.1f} N "
              f"at {hw1['angle_deg']:.2f} deg ({'stable' if hw1['stable'] else 'unstable'}). "
              "With a rigid TDB (contact 5e9 N/m, damping 2e3 N s/m) the "
              f"simulation settles at {sim['mean_contact_force_N']:.1f} N, "
              f"arg(w) = {sim['angle_deg']:.2f} deg."]
    lines += ["", "## Steady rub against contact stiffness (Fig 4 case)", "",
              "| contact stiffness (N/m) | in contact at end | mean contact force (N) | "
              "radius (mm) | angle (deg) |", "|---|---|---|---|---|"]
    for r in ours["contact_stiffness_study"]:
        lines.append(f"| {r['contact_stiffness_N_per_m']:.0e} | {_fmt(r['in_contact_at_end'])} "
                     f"| {r['mean_contact_force_N']:.1f} | {r['radius_mm']:.4f} "
                     f"| {r['angle_deg']:.2f} |")
    lines += ["", "## Figures", ""] + [f"![{f}]({f})" for f in figures]
    return "\n".join(lines) + "\n"


def run_paper(out: str | Path, quiet: bool = False) -> int:
    """Run the paper job into folder ``out``; return the exit code."""
    from tqdm import tqdm

    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    total = 8 + int(360 / TDB_PHASE_STEP_DEG) + len(STIFFNESSES)
    with tqdm(total=total, desc="paper", disable=True if quiet else None, unit="run",
              leave=False) as bar:
        def tick(label: str) -> None:
            bar.set_postfix_str(label)
            bar.update()

        numbers, results = compute(tick)
    figures = draw(numbers, results, out)
    from ..files.results import save_netcdf

    (out / "results").mkdir(exist_ok=True)
    for case, result in results.items():
        save_netcdf(result, out / "results" / f"{case}.nc")
    (out / "summary.json").write_text(json.dumps(numbers, indent=2) + "\n")
    markdown = report_markdown(numbers, figures)
    (out / "report.md").write_text(markdown)
    from .html import from_report_markdown, write

    write(from_report_markdown(markdown, out), out / "report.html")
    if not quiet:
        print(f"wrote {len(figures)} figures, report.md, report.html and summary.json "
              f"to {out}/")
    return 0
