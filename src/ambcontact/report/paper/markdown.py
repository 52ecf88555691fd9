"""``report.md`` of the paper job: the paper's numbers beside ours, the closed forms, the figures.

Each section is its own function of the numbers :func:`.cases.compute` returns.
"""

from __future__ import annotations

INTRO = ("Phases are measured from the key mark, where the paper's unbalance sits "
         "(phase 0); the rotating frame is w = z exp(-i Omega t). The paper does not state "
         "its phase origin, so phases may differ from its values by a constant.")
WHY_ABOVE = (
    "Why the simulated thresholds lie above the closed forms: the closed forms are "
    "quasi-static (the rub is lost where its stable branch merges with the saddle), "
    "while the 0.1 s ramps keep rising during the few revolutions the rotor needs to "
    "slide off, so contact is lost late; slower ramps approach the closed form "
    "(tested). The TDB's mount moves the thresholds (hardware against paper form), "
    "and the simulated cases use the nonlinear 8-pole AMB, whose forces at 0.4 mm "
    "from the centre differ from the linearisation the theory uses (which also makes "
    "+150 and -150 deg unequal in the simulation while they are mirror images in "
    "the theory).")


def _fmt(value, unit: str = "") -> str:
    """A number, a yes/no, or 'no loss of contact' for None."""
    if value is None:
        return "no loss of contact"
    if isinstance(value, bool):
        return "yes" if value else "no"
    return f"{value:.3g}{unit}"


def _windows(intervals: list[list[float]], unit: str = "") -> str:
    """Phase intervals as ``[from, to]``, each followed by ``unit``; "none" if there are none."""
    return ", ".join(f"[{a:+.0f}, {b:+.0f}]{unit}" for a, b in intervals) or "none"


def _comparison_rows(paper: dict, ours: dict) -> list[tuple[str, str, str]]:
    """``(quantity, paper, ambcontact)`` rows of the main table."""
    th, hw = ours["theory_rigid_tdb"], ours["theory_hardware"]
    rows = [
        ("Contact-free orbit radius (Fig 3)", f"{paper['contact_free_radius_mm']} mm",
         f"{ours['contact_free_radius_mm']:.4f} mm (Eq. 4: "
         f"{ours['contact_free_radius_theory_mm']:.4f} mm)"),
        ("Persistent rub after 0.3 m/s kick, linearised AMB (Fig 1)", "yes",
         _fmt(ours["fig1_persistent_rub"])),
        ("Persistent rub after 0.3 m/s kick, nonlinear AMB (Fig 4)", "yes",
         _fmt(ours["fig4_persistent_rub"])),
    ]
    for key in ("180", "150", "-150"):
        rows.append((f"AMB force amplitude at loss of contact, phase {key} deg (Figs 5-6)",
                     f"{paper['amb_loss_force_N'][key]:.0f} N",
                     _fmt(ours["amb_loss_force_N"][key], " N")
                     + f" (ramp target {ours['amb_ramp_target_N'][key]:.0f} N; quasi-static "
                     f"closed form: {_fmt(hw['amb_recovery_min_force_N'][key], ' N')} "
                     f"with the real TDB, {_fmt(th['amb_recovery_min_force_N'][key], ' N')} "
                     "in the paper form)"))
    rows.append(("TDB whirl 0.1 mm recovers (Fig 8)", "yes, at 90 deg (origin not stated)",
                 f"at 90 deg from the key mark: {_fmt(ours['tdb_whirl_recovers_at_paper_phase'])}; "
                 f"recovering phases: {_windows(ours['tdb_whirl_recovery_phase_windows_deg'])}"
                 f" deg (closed form: {_windows(hw['tdb_recovery_phase_window_deg'], ' deg')} "
                 f"with the real TDB, {_windows(th['tdb_recovery_phase_window_deg'], ' deg')} "
                 "in the paper form)"))
    return rows


def comparison_section(numbers: dict) -> list[str]:
    """The title, the conventions and the paper-against-ours table."""
    lines = ["# ambcontact: the paper's cases on the shipped preset", "", INTRO, "",
             "| quantity | paper | ambcontact |", "|---|---|---|"]
    lines += [f"| {a} | {b} | {c} |"
              for a, b, c in _comparison_rows(numbers["paper"], numbers["ours"])]
    return [*lines, "", WHY_ABOVE]


def rigid_tdb_section(ours: dict) -> list[str]:
    """The closed-form rub branches and the simulated rub beside them."""
    th, hw = ours["theory_rigid_tdb"], ours["theory_hardware"]
    lines = ["## Closed-form rub (rigid TDB, rigid contact; Eqs 5-10)", "",
             f"Bi-stable band of the unbalance: a rub exists above "
             f"{th['rub_min_unbalance_N']:.1f} N, the contact-free orbit below "
             f"{th['contact_free_max_unbalance_N']:.1f} N (f_u = 425 N).", "",
             "| branch | contact force (N) | psi (deg) | arg(w_C) (deg) | stable |",
             "|---|---|---|---|---|"]
    for i, b in enumerate(th["rub_branches"], 1):
        lines.append(f"| {i} | {b['contact_force_N']:.1f} | {b['psi_deg']:.2f} "
                     f"| {b['angle_deg']:.2f} | {_fmt(b['stable'])} |")
    fig1, sim, hw1 = ours["cases"]["fig1"], th["simulated"], hw["rub_branches"][0]
    lines += ["", "The simulated Fig 1 rub (resilient TDB, compliant contact) settles at "
              f"{fig1['mean_contact_force_last_10_revs_N']:.1f} N, "
              f"arg(w) = {fig1['rotating_frame_mean_last_10_revs']['angle_deg']:.2f} deg; "
              f"the closed form with the real hardware gives {hw1['contact_force_N']:.1f} N "
              f"at {hw1['angle_deg']:.2f} deg ({'stable' if hw1['stable'] else 'unstable'}). "
              "With a rigid TDB (contact 5e9 N/m, damping 2e3 N s/m) the "
              f"simulation settles at {sim['mean_contact_force_N']:.1f} N, "
              f"arg(w) = {sim['angle_deg']:.2f} deg."]
    return lines


def stiffness_section(ours: dict) -> list[str]:
    """The steady rub of Fig 4 against the contact stiffness."""
    lines = ["## Steady rub against contact stiffness (Fig 4 case)", "",
             "| contact stiffness (N/m) | in contact at end | mean contact force (N) | "
             "radius (mm) | angle (deg) |", "|---|---|---|---|---|"]
    for r in ours["contact_stiffness_study"]:
        lines.append(f"| {r['contact_stiffness_N_per_m']:.0e} | {_fmt(r['in_contact_at_end'])} "
                     f"| {r['mean_contact_force_N']:.1f} | {r['radius_mm']:.4f} "
                     f"| {r['angle_deg']:.2f} |")
    return lines


def report_markdown(numbers: dict, figures: list[str]) -> str:
    """The report: the paper's numbers beside ours, the closed forms, then the figures."""
    ours = numbers["ours"]
    sections = [comparison_section(numbers), rigid_tdb_section(ours), stiffness_section(ours),
                ["## Figures", "", *(f"![{f}]({f})" for f in figures)]]
    return "\n\n".join("\n".join(s) for s in sections) + "\n"
