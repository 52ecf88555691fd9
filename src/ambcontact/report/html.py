"""Self-contained HTML reports: parameters, key numbers and figures in one file.

Figures are embedded as base64 PNG, so the page needs nothing beside it.
Computing stays elsewhere: this module takes results and figures.
"""

from __future__ import annotations

import base64
import html
import io
import os
from collections.abc import Iterable, Sequence
from pathlib import Path

from matplotlib.figure import Figure

from .._version import __version__
from ..engine.analysis import summary
from ..engine.result import Result
from ..files.atomic import write_text
from ..files.serialize import scenario_to_dict

_STYLE = """
body { font-family: sans-serif; max-width: 1100px; margin: 2em auto; color: #222; }
h1 { font-size: 1.5em; } h2 { font-size: 1.2em; margin-top: 2em; }
table { border-collapse: collapse; margin: 0.5em 0; font-size: 0.9em; }
td, th { border: 1px solid #ccc; padding: 0.25em 0.6em; text-align: left; }
th { background: #f3f3f3; }
img { max-width: 100%; border: 1px solid #eee; margin: 0.5em 0; }
.note { color: #555; font-size: 0.9em; }
table.conventions { color: #555; font-size: 0.85em; }
table.conventions td { border: none; padding: 0.1em 0.8em 0.1em 0; }
"""

#: How to read a page of the disk's results, stated under its title.
CONVENTIONS = {
    "rotating frame": "w = u + i v = z exp(-i Omega t), the key mark's: the unbalance force "
                      "points along exp(i phi_u) (+u for the paper's), and a steady forward "
                      "whirl is a fixed point",
    "angles": "arg(w), in degrees from -180 to 180",
    "input phases": "of the unbalance, the AMB force and the TDB whirl, measured from the key "
                    "mark",
    "units": "SI (N, s, rad/s), unless a heading says otherwise (mm, um)",
}


def figure_data_uri(fig: Figure, dpi: int = 110) -> str:
    """A figure as a ``data:image/png;base64,...`` URI."""
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=dpi)
    return "data:image/png;base64," + base64.b64encode(buf.getvalue()).decode("ascii")


def table(rows: Iterable[Sequence[object]], header: Sequence[str] | None = None,
          css_class: str | None = None) -> str:
    """An HTML table of escaped cells (of the CSS class ``css_class``, if given)."""
    out = [f'<table class="{html.escape(css_class)}">' if css_class else "<table>"]
    if header:
        out.append("<tr>" + "".join(f"<th>{html.escape(str(h))}</th>" for h in header) + "</tr>")
    for row in rows:
        out.append("<tr>" + "".join(f"<td>{html.escape(_cell(c))}</td>" for c in row) + "</tr>")
    out.append("</table>")
    return "\n".join(out)


def _cell(value: object) -> str:
    if isinstance(value, float):
        return f"{value:.6g}"
    if value is None:
        return "-"
    return str(value)


def page(title: str, sections: Sequence[tuple[str, str]],
         conventions: dict[str, str] | None = None) -> str:
    """A whole HTML document from ``(heading, html body)`` sections.

    ``conventions`` (default: the disk's, :data:`CONVENTIONS`) are stated under
    the title, a small table of what to read the numbers by.

    Examples
    --------
    >>> text = page("runs", [("a run", "<p>numbers</p>")], {"units": "SI"})
    >>> '<tr><td>units</td><td>SI</td></tr>' in text and "<h2>a run</h2>" in text
    True
    """
    parts = [f"<h2>{html.escape(h)}</h2>\n{body}" for h, body in sections]
    return (f"<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
            f"<title>{html.escape(title)}</title>\n<style>{_STYLE}</style>\n</head>\n<body>\n"
            f"<h1>{html.escape(title)}</h1>\n"
            f"<p class=\"note\">Made with ambcontact {__version__}. How to read the numbers:</p>\n"
            + table((conventions or CONVENTIONS).items(), css_class="conventions") + "\n"
            + "\n".join(parts) + "\n</body>\n</html>\n")


def images(figures: Sequence[tuple[str, Figure]]) -> str:
    """Embedded figures with their captions."""
    return "\n".join(f'<figure><img src="{figure_data_uri(fig)}" alt="{html.escape(cap)}">'
                     f"<figcaption>{html.escape(cap)}</figcaption></figure>"
                     for cap, fig in figures)


def _parameters(result: Result) -> str:
    rows = [(f"{section}.{key}", value)
            for section, tab in scenario_to_dict(result.scenario).items()
            for key, value in tab.items()]
    return table(rows, ["parameter", "value (SI units, degrees)"])


def _numbers(result: Result) -> str:
    s = summary(result)
    w, mean = s["rotating_frame_final"], s["rotating_frame_mean_last_10_revs"]
    rows = [("status", s["status_message"]),
            ("in contact at the end", "yes" if s["in_contact_at_end"] else "no"),
            ("contact episodes", s["contact_episodes"]),
            ("last loss of contact (s)", s["last_contact_end_s"]),
            ("peak contact force (N)", s["peak_contact_force_N"]),
            ("mean contact force, last 10 revolutions (N)",
             s["mean_contact_force_last_10_revs_N"]),
            ("rotating frame, final: u, v (mm)", f"{w['u_mm']:.4f}, {w['v_mm']:.4f}"),
            ("rotating frame, mean of last 10 revolutions: radius (mm), angle (deg)",
             "-" if mean["radius_mm"] is None  # a run that stopped early: no such window
             else f"{mean['radius_mm']:.4f}, {mean['angle_deg']:.2f}"),
            ("AMB force amplitude at last loss of contact (N)",
             s["amb_force_at_last_contact_loss_N"]),
            ("steps / wall time (s)", f"{s['steps']} / {s['wall_time_s']:.3f}")]
    return table(rows, ["quantity", "value"])


def result_section(result: Result) -> str:
    """The body of one disk run's section: its numbers, figures and parameters."""
    from . import figures as plotting

    figs = [("orbits in the fixed and the rotating frame", plotting.orbits(result)),
            ("contact force", plotting.contact_force_figure(result)),
            ("TDB motion", plotting.tdb_motion(result))]
    return (_numbers(result) + images(figs) + "<details><summary>parameters</summary>"
            + _parameters(result) + "</details>")


def results_report(results: Sequence[Result], labels: Sequence[str] | None = None,
                   title: str = "ambcontact results") -> str:
    """One page for one or more results: per run its numbers, figures and parameters.

    A page that also holds machines' runs: :func:`.machine_report.results_page`.
    """
    from . import figures as plotting

    labels = list(labels) if labels else [plotting.describe(r) for r in results]
    return page(title, [(label, result_section(r))
                        for label, r in zip(labels, results, strict=True)])


def write(text: str, path: str | os.PathLike) -> Path:
    """Write a page (UTF-8); returns its path.

    The page is written beside its place and renamed into it when complete
    (:mod:`ambcontact.files.atomic`): a failed write leaves an existing page
    as it was and raises :class:`~ambcontact.files.atomic.WriteError`.
    """
    p = Path(path)
    write_text(p, text, "the HTML page")
    return p


def from_report_markdown(markdown: str, folder: str | os.PathLike) -> str:
    """The paper job's ``report.md`` as a self-contained page (its PNGs from ``folder``).

    Handles the subset the report uses: ``#``/``##`` headings, pipe tables,
    ``![alt](file.png)`` images and plain paragraphs.
    """
    folder = Path(folder)
    title, sections, body, rows = "ambcontact report", [], [], []
    heading = "summary"

    def flush_table() -> None:
        if rows:
            body.append(table(rows[2:], rows[0]))
            rows.clear()

    for line in markdown.splitlines():
        if line.startswith("|"):
            rows.append([c.strip() for c in line.strip().strip("|").split("|")])
            continue
        flush_table()
        if line.startswith("# "):
            title = line[2:].strip()
        elif line.startswith("## "):
            sections.append((heading, "\n".join(body)))
            heading, body = line[3:].strip(), []
        elif line.startswith("![") and "](" in line:
            alt, name = line[2:].split("](", 1)
            data = base64.b64encode((folder / name.rstrip(")")).read_bytes()).decode("ascii")
            body.append(f'<figure><img src="data:image/png;base64,{data}" '
                        f'alt="{html.escape(alt)}"><figcaption>{html.escape(alt)}'
                        "</figcaption></figure>")
        elif line.strip():
            body.append(f"<p>{html.escape(line)}</p>")
    flush_table()
    sections.append((heading, "\n".join(body)))
    return page(title, [s for s in sections if s[1]])
