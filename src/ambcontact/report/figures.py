"""Figures of results: orbits in the fixed and rotating frames, contact force, TDB motion.

Every function takes finished results (from :func:`ambcontact.simulate` or
:func:`ambcontact.files.results.load_netcdf`) and draws; none integrates. Figures are
built with :class:`matplotlib.figure.Figure`, not pyplot, so they work
headless and leave no global state; functions taking ``ax`` draw into a
given Axes (from pyplot or not) and return it.

Conventions: lengths in mm (TDB motion in µm), forces in N, time in s; the
rotating frame is the key mark's, ``w = z exp(-i Omega t)``, the paper's
unbalance force along +u; phases are measured from the key mark.

>>> from ambcontact import presets, simulate
>>> fig = orbits(simulate(presets.paper("fig3")))
>>> [ax.get_title() for ax in fig.axes]
['fixed frame', 'rotating frame']
"""

from __future__ import annotations

import math
import os
from collections.abc import Callable, Sequence
from pathlib import Path

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.lines import Line2D

from ..engine.result import Result
from ..errors import ParameterError
from ..files.atomic import atomic_write
from ..files.output_paths import OutputPathError, check_output_file

__all__ = [
    "ROTATING_FRAME_LABEL",
    "check_figure_path",
    "contact_force",
    "contact_force_figure",
    "describe",
    "figure_formats",
    "orbit_fixed",
    "orbit_rotating",
    "orbits",
    "rotating_overlay",
    "save",
    "tdb_motion",
]

MM = 1e3
UM = 1e6
#: Text naming the rotating frame, used in axis labels.
ROTATING_FRAME_LABEL = r"rotating frame $w = z\,e^{-i\Omega t}$, key mark along +u"
CLEARANCE_LABEL = "clearance circle"
_THETA = np.linspace(0.0, 2.0 * math.pi, 361)


def _check(result: Result) -> Result:
    if not isinstance(result, Result):
        raise TypeError(f"expected a Result, not {type(result).__name__}")
    return result


def _new_axes(ax: Axes | None, figsize: tuple[float, float] = (5.0, 5.0)) -> Axes:
    if ax is not None:
        return ax
    return Figure(figsize=figsize, layout="constrained").add_subplot()


def _deg(value: float) -> str:
    return f"{value:+g}°" if value not in (0.0, 180.0) else f"{value:g}°"


def describe(result: Result) -> str:
    """A one-line description of the run's AMB model and control inputs.

    Examples
    --------
    >>> from ambcontact import presets, simulate
    >>> from dataclasses import replace
    >>> r = simulate(presets.paper("fig3"))
    >>> describe(r)
    'linear AMB, no control input'
    >>> describe(replace(r, scenario=presets.paper("fig6b")))
    'nonlinear AMB, AMB force 425 N at -150° (phase from the key mark)'
    """
    s = result.scenario
    parts = [f"{s.system.amb.kind} AMB"]
    inputs = []
    if s.amb_force.amplitude > 0.0:
        inputs.append(f"AMB force {s.amb_force.amplitude:g} N at {_deg(s.amb_force.phase_deg)}")
    if s.tdb_whirl.radius > 0.0:
        inputs.append(f"TDB whirl {s.tdb_whirl.radius * MM:g} mm at "
                      f"{_deg(s.tdb_whirl.phase_deg)}")
    if inputs:
        parts.append(", ".join(inputs) + " (phase from the key mark)")
    else:
        parts.append("no control input")
    return ", ".join(parts)


def _clearance(ax: Axes, radius_mm: float, centre: complex = 0j) -> None:
    ax.plot(centre.real + radius_mm * np.cos(_THETA), centre.imag + radius_mm * np.sin(_THETA),
            ls="--", color="0.4", lw=1.0,
            label=f"{CLEARANCE_LABEL}, $c_r$ = {radius_mm:g} mm")


def _ends(ax: Axes, z: np.ndarray, color: str | None = None) -> None:
    ok = np.flatnonzero(np.isfinite(z))
    if not ok.size:
        return
    first, last = z[ok[0]], z[ok[-1]]
    ax.plot(first.real, first.imag, "o", ms=6, mfc="white", color=color or "k",
            label="start", zorder=5)
    ax.plot(last.real, last.imag, "s", ms=6, color=color or "k", label="end", zorder=5)


def _square(ax: Axes) -> None:
    ax.set_aspect("equal", adjustable="datalim")
    ax.grid(True, lw=0.4, alpha=0.5)


_LEGEND = {"fontsize": "x-small", "framealpha": 0.85}


def _unique(*axes: Axes) -> dict[str, object]:
    """Legend entries of ``axes`` by label, first handle of each label kept."""
    keep: dict[str, object] = {}
    for ax in axes:
        for h, n in zip(*ax.get_legend_handles_labels(), strict=True):
            keep.setdefault(n, h)
    return keep


def _marker_proxies(keep: dict[str, object]) -> dict[str, object]:
    """Start/end entries last and in black, whatever colour the first run had."""
    proxies = {"start": Line2D([], [], ls="none", marker="o", mfc="white", color="k"),
               "end": Line2D([], [], ls="none", marker="s", color="k")}
    out = {n: h for n, h in keep.items() if n not in proxies}
    out.update({n: h for n, h in proxies.items() if n in keep})
    return out


def _figure_legend(fig: Figure, keep: dict[str, object], ncols: int) -> None:
    fig.legend(list(keep.values()), list(keep.keys()), loc="outside lower center",
               ncols=ncols, **_LEGEND)


def _axes_legend(ax: Axes, own_figure: bool) -> None:
    """Below the axes in a figure of our own (orbits fill the axes), else inside."""
    if own_figure:
        _figure_legend(ax.figure, _unique(ax), ncols=3)
    else:
        ax.legend(loc="best", **_LEGEND)


def orbit_fixed(result: Result, ax: Axes | None = None, *, tdb: bool = True,
                legend: bool = True) -> Axes:
    """Rotor orbit ``x, y`` (mm) in the fixed frame with the clearance circle.

    Parameters
    ----------
    result : Result
    ax : Axes, optional
        Drawn into; a new figure when omitted.
    tdb : bool
        Also draw the path of the TDB centre (when it moves).
    legend : bool
        Draw a legend: below the axes when the function made the figure,
        inside a given ``ax`` otherwise.

    Returns
    -------
    Axes
    """
    r = _check(result)
    own_figure = ax is None
    ax = _new_axes(ax)
    z = r.rotor_position * MM
    ax.plot(z.real, z.imag, lw=0.6, color="C0", label="rotor centre")
    zb = r.tdb_position * MM
    if tdb and np.nanmax(np.abs(zb), initial=0.0) > 0.0:
        ax.plot(zb.real, zb.imag, lw=0.6, color="C3", label="TDB centre")
    _clearance(ax, r.scenario.system.tdb.clearance * MM)
    _ends(ax, z)
    ax.set_xlabel("x (mm), fixed frame")
    ax.set_ylabel("y (mm), fixed frame")
    ax.set_title("fixed frame")
    _square(ax)
    if legend:
        _axes_legend(ax, own_figure)
    return ax


def orbit_rotating(result: Result, ax: Axes | None = None, *, label: str | None = None,
                   color: str | None = None, clearance: bool = True,
                   legend: bool = True) -> Axes:
    """Rotor orbit ``u, v`` (mm) in the synchronously rotating frame.

    ``w = u + i v = z exp(-i Omega t)``, the key mark's frame: the unbalance
    force points along ``exp(i phi_u)`` (+u for the paper's) and steady
    forward whirl is a fixed point.

    Parameters
    ----------
    result : Result
    ax : Axes, optional
        Drawn into; a new figure when omitted.
    label : str, optional
        Legend entry of the orbit (default ``"rotor centre"``).
    color : str, optional
        Line colour.
    clearance : bool
        Draw the clearance circle (radius ``c_r``).
    legend : bool
        Draw a legend: below the axes when the function made the figure,
        inside a given ``ax`` otherwise.

    Returns
    -------
    Axes
    """
    r = _check(result)
    own_figure = ax is None
    ax = _new_axes(ax)
    w = r.rotating_position * MM
    line, = ax.plot(w.real, w.imag, lw=0.8, color=color, label=label or "rotor centre")
    if clearance:
        _clearance(ax, r.scenario.system.tdb.clearance * MM)
    _ends(ax, w, color=line.get_color() if label else None)
    ax.set_xlabel(f"u (mm)\n{ROTATING_FRAME_LABEL}")
    ax.set_ylabel("v (mm), rotating frame")
    ax.set_title("rotating frame")
    _square(ax)
    if legend:
        _axes_legend(ax, own_figure)
    return ax


def orbits(result: Result, title: str | None = None,
           extra: Callable[[Axes, Axes], None] | None = None) -> Figure:
    """Fixed-frame and rotating-frame orbits side by side (paper Figs 3-5, 8).

    Parameters
    ----------
    result : Result
    title : str, optional
        Figure title; by default the AMB model and control inputs
        (:func:`describe`).
    extra : callable, optional
        ``extra(fixed_axes, rotating_axes)`` draws more (a closed form over
        the orbit) before the figure's one legend is made, which then names
        it too.

    Returns
    -------
    Figure
    """
    r = _check(result)
    fig = Figure(figsize=(10.0, 5.2), layout="constrained")
    left, right = fig.subplots(1, 2)
    orbit_fixed(r, left, legend=False)
    orbit_rotating(r, right, legend=False)
    if extra is not None:
        extra(left, right)
    _figure_legend(fig, _unique(left, right), ncols=5)
    fig.suptitle(title if title is not None else describe(r))
    return fig


def rotating_overlay(results: Sequence[Result], labels: Sequence[str] | None = None,
                     title: str | None = None) -> Figure:
    """Several runs' orbits in one rotating-frame axes (paper Fig. 6).

    Parameters
    ----------
    results : sequence of Result
    labels : sequence of str, optional
        One legend entry per result; by default :func:`describe` of each
        (input phases are measured from the key mark).
    title : str, optional

    Returns
    -------
    Figure
    """
    results = list(results)
    if not results:
        raise ParameterError("results", results, "at least one Result")
    for r in results:
        _check(r)
    if labels is None:
        labels = [describe(r) for r in results]
    labels = list(labels)
    if len(labels) != len(results):
        raise ParameterError("labels", labels, f"one label per result ({len(results)})")
    fig = Figure(figsize=(6.5, 6.5 + 0.2 * len(results)), layout="constrained")
    ax = fig.add_subplot()
    for k, (r, text) in enumerate(zip(results, labels, strict=True)):
        orbit_rotating(r, ax, label=text, color=f"C{k}", clearance=False, legend=False)
    radii = sorted({r.scenario.system.tdb.clearance for r in results})
    for c in radii:
        _clearance(ax, c * MM)
    ax.set_title("")  # one panel: the x label names the frame, the title is the figure's
    _figure_legend(fig, _marker_proxies(_unique(ax)), ncols=1)
    fig.suptitle(title if title is not None else "rotating frame")
    return fig


def contact_force(result: Result, ax: Axes | None = None) -> Axes:
    """Normal contact force (N) against time (s) (paper Fig. 7).

    When the run has a synchronous AMB force, its amplitude ramp ``A(t)``
    is drawn on a twin axis (N).

    Parameters
    ----------
    result : Result
    ax : Axes, optional

    Returns
    -------
    Axes
        The axes of the contact force (the twin, if any, shares its x-axis).
    """
    r = _check(result)
    ax = _new_axes(ax, (7.0, 4.0))
    ax.plot(r.t, r.normal_force, lw=0.6, color="C0", label="normal contact force")
    ax.set_xlabel("time (s)")
    ax.set_ylabel("normal contact force (N)")
    ax.set_xlim(0.0, r.scenario.solver.t_end)
    peak = np.nanmax(r.normal_force, initial=0.0)
    ax.set_ylim(0.0, 1.3 * peak if peak > 0.0 else 1.0)
    ax.grid(True, lw=0.4, alpha=0.5)
    handles, names = ax.get_legend_handles_labels()
    f = r.scenario.amb_force
    if f.amplitude > 0.0:
        twin = ax.twinx()
        amp = np.array([f.amplitude_at(float(t)) for t in r.t])
        twin.plot(r.t, amp, color="C1", lw=1.5, ls="-.",
                  label=f"synchronous AMB force amplitude, {_deg(f.phase_deg)} "
                        "(phase from the key mark)")
        twin.set_ylabel("synchronous AMB force amplitude (N)", color="C1")
        twin.set_ylim(0.0, 1.3 * f.amplitude)
        twin.tick_params(axis="y", colors="C1")
        h2, n2 = twin.get_legend_handles_labels()
        handles, names = handles + h2, names + n2
    ax.legend(handles, names, loc="upper right", **_LEGEND)
    if f.amplitude > 0.0:
        ax.set_zorder(twin.get_zorder() + 1)  # legend above the twin's line
        ax.patch.set_visible(False)
    return ax


def contact_force_figure(result: Result, title: str | None = None) -> Figure:
    """:func:`contact_force` in a figure of its own.

    Parameters
    ----------
    result : Result
    title : str, optional
        By default :func:`describe` of the run.

    Returns
    -------
    Figure
    """
    r = _check(result)
    fig = Figure(figsize=(7.5, 4.2), layout="constrained")
    contact_force(r, fig.add_subplot())
    fig.suptitle(title if title is not None else describe(r))
    return fig


def tdb_motion(result: Result, title: str | None = None) -> Figure:
    """TDB centre orbit (µm, fixed frame) and its radius against time.

    Parameters
    ----------
    result : Result
    title : str, optional
        By default :func:`describe` of the run.

    Returns
    -------
    Figure
        Left: ``xB, yB`` (µm), with the base path when the base moves;
        right: ``|zB|`` (µm) against time (s).
    """
    r = _check(result)
    fig = Figure(figsize=(10.0, 4.5), layout="constrained")
    left, right = fig.subplots(1, 2, width_ratios=[1.0, 1.4])
    zb = r.tdb_position * UM
    base = r.base_position * UM
    moving_base = np.nanmax(np.abs(base), initial=0.0) > 0.0
    left.plot(zb.real, zb.imag, lw=0.6, color="C3", label="TDB centre")
    if moving_base:
        left.plot(base.real, base.imag, lw=0.8, ls="--", color="0.4", label="TDB base")
    left.set_xlabel("$x_B$ (µm), fixed frame")
    left.set_ylabel("$y_B$ (µm), fixed frame")
    left.set_title("TDB centre orbit")
    _square(left)
    left.legend(loc="best", **_LEGEND)
    right.plot(r.t, np.abs(zb), lw=0.6, color="C3", label="TDB centre radius $|z_B|$")
    if moving_base:
        right.plot(r.t, np.abs(base), lw=1.0, ls="--", color="0.4", label="base radius")
    right.set_xlabel("time (s)")
    right.set_ylabel("TDB centre radius $|z_B|$ (µm)")
    right.set_xlim(0.0, r.scenario.solver.t_end)
    right.set_ylim(bottom=0.0)
    right.grid(True, lw=0.4, alpha=0.5)
    right.legend(loc="best", **_LEGEND)
    fig.suptitle(title if title is not None else describe(r))
    return fig


#: Formats matplotlib writes through Pillow (present only if this Pillow can save them).
_PILLOW_FORMATS = {"avif", "gif", "jpeg", "jpg", "tif", "tiff", "webp"}


def figure_formats() -> list[str]:
    """The file suffixes (without the dot) :func:`save` can write on this machine.

    matplotlib's formats, less those whose helper is missing: ``pgf`` needs
    the TeX program of ``rcParams["pgf.texsystem"]``, the Pillow formats a
    Pillow that saves them.

    >>> {"png", "pdf", "svg"} <= set(figure_formats())
    True
    """
    import shutil

    import matplotlib
    from matplotlib.backend_bases import FigureCanvasBase

    out = []
    for fmt in FigureCanvasBase.get_supported_filetypes():
        if fmt == "pgf" and shutil.which(matplotlib.rcParams["pgf.texsystem"]) is None:
            continue
        if fmt in _PILLOW_FORMATS and not _pillow_saves(fmt):
            continue
        out.append(fmt)
    return sorted(out)


def _pillow_saves(fmt: str) -> bool:
    from PIL import Image

    Image.init()
    return Image.registered_extensions().get(f".{fmt}") in Image.SAVE


def _figure_path(path: str | os.PathLike) -> tuple[Path, bool]:
    """The file a figure goes to (``.png`` added to a name without suffix), and whether
    its format is one of :func:`figure_formats`."""
    out = Path(path)
    if not out.suffix:
        out = out.with_suffix(".png")
    return out, out.suffix[1:].lower() in figure_formats()


def _suffixes() -> str:
    return ", ".join("." + f for f in figure_formats())


def check_figure_path(path: str | os.PathLike, option: str) -> Path:
    """Check, before any work, that a figure can be saved at ``path``; return the file.

    Raises
    ------
    ~ambcontact.files.output_paths.OutputPathError
        An unsupported format, a missing or read-only folder, ... (named).
    """
    if Path(path).is_dir():  # not DIR.png beside it: the user meant a file in DIR
        raise OutputPathError(option, path, "is a directory; give a file name")
    out, known = _figure_path(path)
    if not known:
        raise OutputPathError(option, path, f"figures are written as {_suffixes()}; "
                                            f"{out.suffix!r} is not supported")
    return check_output_file(out, option)


def save(fig: Figure, path: str | os.PathLike, dpi: int = 150) -> Path:
    """Write ``fig`` as PNG (or the format of the suffix) and close it.

    The file is written beside its place and renamed into it when complete
    (:mod:`ambcontact.files.atomic`), so a failed write leaves an existing
    file as it was.

    Parameters
    ----------
    fig : Figure
    path : str or path-like
        A missing suffix becomes ``.png``; other suffixes must be one of
        :func:`figure_formats`.
    dpi : int
        Resolution (150 gives about 1500 x 780 pixels for :func:`orbits`).

    Returns
    -------
    Path
        Where the figure went.

    Raises
    ------
    ParameterError
        An unsupported format.
    ~ambcontact.files.atomic.WriteError
        The file could not be written (disk full, permission, ...).
    """
    if not isinstance(fig, Figure):
        raise TypeError(f"save() takes a matplotlib Figure, not {type(fig).__name__}")
    out, known = _figure_path(path)
    try:
        if not known:
            raise ParameterError("figure file", os.fspath(out),
                                 f"a file name ending in one of {_suffixes()}")
        with atomic_write(out, "the figure") as tmp:
            fig.savefig(tmp, dpi=dpi, format=out.suffix[1:].lower())
    finally:
        if getattr(fig.canvas, "manager", None) is not None:  # created through pyplot
            import matplotlib.pyplot as plt

            plt.close(fig)
    return out
