"""The paper's figures, drawn from the results of :func:`.cases.compute` (no integration here)."""

from __future__ import annotations

from pathlib import Path

from matplotlib.figure import Figure

from ... import theory
from ...engine.result import Result
from .. import figures as plotting
from .cases import FIG8_BEST


def _fig3(result: Result) -> Figure:
    """Fig 3 with the closed-form step response of Eq. (11) over the rotating-frame orbit."""
    w11 = theory.step_response_rotating(result.scenario.system, result.t)

    def closed_form(_fixed, rotating) -> None:  # named in the figure's one legend
        rotating.plot(w11.real * 1e3, w11.imag * 1e3, "k:", lw=1.0, label="Eq. (11)")

    return plotting.orbits(result, title="Fig 3: step of unbalance 425 N from rest",
                           extra=closed_form)


def _fig8(results: dict[str, Result]) -> Figure:
    """Fig 8: the paper's phase, and the middle of our recovery window where there is one."""
    runs = [results["fig8"]]
    labels = ["0.1 mm at 90 deg (paper's value, our phase origin)"]
    if FIG8_BEST in results:
        best = results[FIG8_BEST]
        runs.append(best)
        labels.append(f"0.1 mm at {best.scenario.tdb_whirl.phase_deg:.0f} deg "
                      "(middle of our recovery window)")
    return plotting.rotating_overlay(
        runs, labels, title="Fig 8: synchronous TDB whirl, phase from the key mark")


def paper_figures(results: dict[str, Result]) -> dict[str, Figure]:
    """Every figure of the paper, by file name."""
    return {
        "fig1.png": plotting.orbits(results["fig1"], title="Fig 1: linearised AMB, "
                                    "0.3 m/s kick -> persistent forward rub"),
        "fig3.png": _fig3(results["fig3"]),
        "fig4.png": plotting.orbits(results["fig4"], title="Fig 4: nonlinear AMB, "
                                    "0.3 m/s kick -> persistent forward rub"),
        "fig5.png": plotting.orbits(results["fig5"], title="Fig 5: synchronous AMB force "
                                    "at 180 deg (from the key mark), ramp to 270 N"),
        "fig6.png": plotting.rotating_overlay(
            [results["fig6a"], results["fig6b"]],
            ["+150 deg, ramp to 340 N", "-150 deg, ramp to 425 N"],
            title="Fig 6: synchronous AMB force, phase from the key mark"),
        "fig7.png": plotting.contact_force_figure(
            results["fig6b"], title="Fig 7: contact force, AMB force at -150 deg to 425 N"),
        "fig8.png": _fig8(results),
    }


def draw(results: dict[str, Result], out: Path) -> list[str]:
    """Write one PNG per figure into ``out``; return the file names."""
    files = paper_figures(results)
    for name, fig in files.items():
        plotting.save(fig, out / name)
    return list(files)
