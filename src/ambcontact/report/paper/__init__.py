"""``ambcontact paper``: every case of the paper on the shipped preset, with a report.

Writes one PNG per figure, ``report.md`` (the paper's quoted numbers beside
ours), the same as a self-contained ``report.html``, and ``summary.json``
(the same numbers), and every case's results as NetCDF in ``results/``
(redraw them with ``ambcontact plot``). Phases are measured from
the key mark, where the paper's unbalance sits (our convention); the paper
does not state its origin, so for the TDB actuation we also report the
window of phases that recovers the rotor in our convention.

Modules
-------
cases
    Runs every case and computes the numbers (no drawing).
figures
    Draws the paper's figures from those results (no integration).
markdown
    Renders the numbers as ``report.md``.
job
    The command: computes, draws, writes every file.
"""

from .job import run_paper

__all__ = ["run_paper"]
