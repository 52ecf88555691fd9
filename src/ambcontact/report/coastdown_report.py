"""``report.html`` of a coast-down: why it stopped, each TDB's heat, clearances and life.

One self-contained page (:mod:`.html`): the coast-down's outcome, a table
per TDB (peak temperatures, smallest clearances, heat put in, stored and
lost, peak pressures, damage), the clearance events, the heat ledger and
the figure of :mod:`.coastdown_figures`.
"""

from __future__ import annotations

from typing import Any

from matplotlib.figure import Figure

from .html import images, page, table

CONVENTIONS = {
    "temperatures": "kelvin; rises over the ambient in the figure",
    "internal clearance": "diametral; below zero a thermal preload of the balls",
    "modes": "full windows integrated in full; averaged steps on the last window's rates",
    "units": "SI, unless a column says otherwise",
}

_ROWS = (("peak temperature rise (K)", "peak_rise_K"),
         ("smallest radial clearance (um)", "min_clearance_um"),
         ("smallest internal clearance (um)", "min_internal_clearance_um"),
         ("impacts", "impacts"), ("peak normal force (N)", "peak_normal_force_N"),
         ("heat put in (J)", "heat_in_J"), ("heat stored (J)", "heat_stored_J"),
         ("heat lost (J)", "heat_lost_J"), ("fatigue damage (Miner)", "damage"),
         ("coast-downs to end of life", "coast_downs_to_end_of_life"),
         ("whirl at the end", "whirl_at_end"))


def coastdown_report(info: dict[str, Any], figure: Figure) -> str:
    """The HTML page of the coast-down summarised by ``info``
    (:func:`ambcontact.files.coastdown_results.coastdown_summary`)."""
    outcome = table([("status", info["status_message"]), ("detail", info["detail"] or ""),
                     ("machine time (s)", info["t_final_s"]),
                     ("speed at start / end (rad/s)",
                      f"{info['start_speed_rad_s']:.1f} / {info['final_speed_rad_s']:.1f}"),
                     ("in full windows / averaged (s)",
                      f"{info['full_time_s']:.2f} / {info['averaged_time_s']:.2f}"),
                     ("integrator steps", info["steps"]),
                     ("wall time (s)", f"{info['wall_time_s']:.2f}")])
    tdbs = info["tdbs"]
    per_tdb = table([(label, *(t[key] for t in tdbs)) for label, key in _ROWS],
                    header=["", *(t["name"] for t in tdbs)])
    events = table([(name, *(e[k] for k in ("internal_clearance_lost", "clearance_lost",
                                            "seizure", "over_temperature")))
                    for name, e in info["events"].items()],
                   header=["TDB", "internal clearance lost (s)", "radial clearance lost (s)",
                           "seizure (s)", "over the temperature limit (s)"])
    energy = table([(key.removesuffix("_J").replace("_", " ") + " (J)", value)
                    for key, value in info["energy"].items()])
    return page(f"coast-down of {info['machine']}",
                [("Outcome", outcome), ("Per TDB", per_tdb), ("Clearance events", events),
                 ("Heat ledger", energy),
                 ("Figure", images([("speeds, temperatures, clearances and heat over "
                                     "machine time", figure)]))], CONVENTIONS)
