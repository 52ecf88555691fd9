"""Figures of study results: recovery maps, basins, bi-stability against the closed forms.

Drawing only: the classes and closed-form verdicts come from
:mod:`ambcontact.sweep.compare`. Figures are :class:`matplotlib.figure.Figure`
objects (headless, no pyplot state); save them with
:func:`ambcontact.report.figures.save`.

Conventions: phases from the key mark (deg), kick directions from
+x in the fixed frame (deg), forces in N, whirl radii in mm.
"""

from __future__ import annotations

import numpy as np
import xarray as xr
from matplotlib.colors import BoundaryNorm, ListedColormap
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Patch

from ..sweep import compare
from .map_layout import cell_ticks, legend_below

_CLASS_COLOURS = ["#31a354", "#de2d26", "#9ecae1", "#636363", "#fdae6b"]
_THEORY_STYLES = {"hardware": ("k", "-"), "paper": ("k", "--")}

_LABELS = {
    "amb_force.amplitude": ("synchronous AMB force amplitude (N)", 1.0),
    "amb_force.phase_deg": ("AMB force phase from the key mark (deg)", 1.0),
    "tdb_whirl.radius": ("TDB whirl radius (mm)", 1e3),
    "tdb_whirl.phase_deg": ("TDB whirl phase from the key mark (deg)", 1.0),
    "kick.speed": ("initial kick speed (m/s)", 1.0),
    "kick.direction_deg": ("kick direction from +x, fixed frame (deg)", 1.0),
    "rotor.speed": ("spin speed Omega (rad/s)", 1.0),
    "rotor.unbalance_force": ("unbalance force f_u (N)", 1.0),
}


def _label_scale(dim: str) -> tuple[str, float]:
    return _LABELS.get(dim, (dim, 1.0))


def _categorical(ds: xr.Dataset | xr.DataArray, dim: str) -> bool:
    return ds[dim].dtype.kind in "USO"


def _coord(ds: xr.Dataset | xr.DataArray, dim: str) -> np.ndarray:
    """Axis positions: scaled values, or 0, 1, ... for named categories (e.g. contact laws)."""
    if _categorical(ds, dim):
        return np.arange(ds[dim].size, dtype=float)
    return ds[dim].values * _label_scale(dim)[1]


def _axis_ticks(ax, ds: xr.Dataset | xr.DataArray, x_dim: str, y_dim: str | None) -> None:
    """Named categories as tick labels, and the ticks of angle axes on the cells."""
    for dim, set_ticks in ((x_dim, ax.set_xticks), (y_dim, ax.set_yticks)):
        if dim is None:
            continue
        if _categorical(ds, dim):
            set_ticks(_coord(ds, dim), ds[dim].values.astype(str))
        elif dim.endswith("_deg"):
            ticks = cell_ticks(_coord(ds, dim), angle=True)
            if ticks is not None:
                set_ticks(ticks, [f"{t:.3g}" for t in ticks])


def _class_map(ax, classes: xr.DataArray, x_dim: str, y_dim: str,
               colours: list[str] = _CLASS_COLOURS) -> list[Patch]:
    meanings = dict(zip(classes.attrs["flag_values"], classes.attrs["flag_meanings"],
                        strict=True))
    cmap = ListedColormap(colours[:len(meanings)])
    norm = BoundaryNorm(np.arange(len(meanings) + 1) - 0.5, cmap.N)
    ax.pcolormesh(_coord(classes, x_dim), _coord(classes, y_dim),
                  classes.transpose(y_dim, x_dim).values, cmap=cmap, norm=norm,
                  shading="nearest")
    ax.set_xlabel(_label_scale(x_dim)[0])
    ax.set_ylabel(_label_scale(y_dim)[0])
    _axis_ticks(ax, classes, x_dim, y_dim)
    present = set(np.unique(classes.values).tolist())
    return [Patch(color=colours[k], label=v) for k, v in meanings.items() if k in present]


def _value_map(fig, ax, values: xr.DataArray, x_dim: str, y_dim: str, label: str) -> None:
    mesh = ax.pcolormesh(_coord(values, x_dim), _coord(values, y_dim),
                         values.transpose(y_dim, x_dim).values, shading="nearest",
                         cmap="viridis")
    fig.colorbar(mesh, ax=ax, label=label)
    ax.set_xlabel(_label_scale(x_dim)[0])
    ax.set_ylabel(_label_scale(y_dim)[0])
    _axis_ticks(ax, values, x_dim, y_dim)


def _theory_contour(ax, verdict: xr.DataArray, x_dim: str, y_dim: str, form: str
                    ) -> Line2D | None:
    data = verdict.transpose(y_dim, x_dim).values.astype(float)
    if data.min() == data.max():
        return None
    colour, style = _THEORY_STYLES.get(form, ("k", ":"))
    ax.contour(_coord(verdict, x_dim), _coord(verdict, y_dim), data, levels=[0.5],
               colors=colour, linestyles=style, linewidths=1.5)
    return Line2D([], [], color=colour, linestyle=style,
                  label=f"closed form ({form}): recovery boundary")


def recovery_figure(ds: xr.Dataset, forms: tuple[str, ...] = ("hardware", "paper"),
                    title: str | None = None) -> Figure:
    """Recovery map: outcome class with the closed-form boundary, time to recover, peak force."""
    classes = compare.recovery_classes(ds)
    y_dim, x_dim = classes.dims
    fig = Figure(figsize=(16.0, 5.2), layout="constrained")
    ax_c, ax_t, ax_f = fig.subplots(1, 3)
    handles = _class_map(ax_c, classes, x_dim, y_dim)
    for form in forms:
        line = _theory_contour(ax_c, compare.theory_recovery(ds, form), x_dim, y_dim, form)
        if line is not None:
            handles.append(line)
    legend_below(fig, handles)
    ax_c.set_title("outcome (contact lost and not regained = recovered)")
    recover_ms = ds["time_to_recover_s"] * 1e3
    _value_map(fig, ax_t, recover_ms, x_dim, y_dim, "time to recover from the action start (ms)")
    ax_t.set_title("time to recover")
    _value_map(fig, ax_f, ds["peak_contact_force_after_action_N"], x_dim, y_dim,
               "peak normal contact force after the action start (N)")
    ax_f.set_title("peak contact force during recovery")
    fig.suptitle(title or f"{ds.attrs.get('action', 'recovery')} map: "
                          f"{ds.attrs.get('n_cases', '')} simulated cases")
    return fig


def basin_figure(ds: xr.Dataset, title: str | None = None) -> Figure:
    """Which initial kicks end in persistent rub, and the contact force they end with."""
    y_dim, x_dim = "kick.speed", "kick.direction_deg"
    fig = Figure(figsize=(12.0, 5.2), layout="constrained")
    ax_c, ax_f = fig.subplots(1, 2)
    handles = _class_map(ax_c, compare.basin_classes(ds), x_dim, y_dim,
                         ["#9ecae1", "#de2d26", "#636363"])
    legend_below(fig, handles)
    ax_c.set_title("basin of the persistent rub")
    _value_map(fig, ax_f, ds["mean_contact_force_last_10_revs_N"], x_dim, y_dim,
               "mean contact force, last 10 revolutions (N)")
    ax_f.set_title("contact force at the end")
    fig.suptitle(title or f"basin of attraction: {ds.attrs.get('n_cases', '')} cases")
    return fig


def bistability_figure(ds: xr.Dataset, form: str = "hardware", title: str | None = None
                       ) -> Figure:
    """Simulated classes from two starts over speed x unbalance, closed-form regions beside."""
    from ..theory.maps import REGIONS
    from .theory_maps import REGION_COLOURS

    classes = compare.bistability_classes(ds)
    regions = compare.theory_regions(ds, form)
    y_dim, x_dim = "rotor.speed", "rotor.unbalance_force"
    fig = Figure(figsize=(14.0, 5.5), layout="constrained")
    ax_s, ax_t = fig.subplots(1, 2, sharey=True)
    # the colours of the matching closed-form regions, so that agreement reads at a glance
    colours = [REGION_COLOURS[0], REGION_COLOURS[1], REGION_COLOURS[3], REGION_COLOURS[2],
               "#636363"]
    handles = _class_map(ax_s, classes, x_dim, y_dim, colours)
    legend_below(fig, handles, "outside lower left", "simulated")
    ax_s.set_title("simulated: from the contact-free orbit and from a kick\n"
                   "(one kick probes the rub's basin: simulated bi-stability is a lower bound)")
    cmap = ListedColormap(REGION_COLOURS)
    ax_t.pcolormesh(_coord(regions, x_dim), _coord(regions, y_dim),
                    regions.transpose(y_dim, x_dim).values, cmap=cmap,
                    norm=BoundaryNorm(np.arange(len(REGIONS) + 1) - 0.5, cmap.N),
                    shading="nearest")
    present = set(np.unique(regions.values).tolist())
    legend_below(fig, [Patch(color=REGION_COLOURS[k], label=v) for k, v in REGIONS.items()
                        if k in present], "outside lower right", f"closed form ({form} form)")
    ax_t.set_xlabel(_label_scale(x_dim)[0])
    ax_t.set_title(f"closed form ({form} form)")
    agreement = compare.bistability_agreement(ds, form)["agreement"]
    fig.suptitle(title or f"bi-stability: simulation agrees with the closed form at "
                          f"{100 * agreement:.0f}% of {classes.size} points")
    return fig


def generic_figure(ds: xr.Dataset, title: str | None = None) -> Figure:
    """Persistent contact and peak contact force over the first two dimensions of any study."""
    fig = Figure(figsize=(12.0, 5.0), layout="constrained")
    ax_c, ax_f = fig.subplots(1, 2)
    dims = [d for d in ds["status"].dims]
    if "case" in dims:
        names = [c for c in ds.coords if c != "case"][:2]
        x = ds[names[0]].values
        y = ds[names[1]].values if len(names) > 1 else np.zeros_like(x, dtype=float)
        for ax, var in ((ax_c, "persistent_contact"), (ax_f, "peak_contact_force_N")):
            points = ax.scatter(x, y, c=ds[var].values.astype(float), cmap="viridis", s=18)
            fig.colorbar(points, ax=ax, label=var)
            ax.set_xlabel(names[0])
            ax.set_ylabel(names[1] if len(names) > 1 else "")
    elif len(dims) == 1:
        x = _coord(ds, dims[0])
        ax_c.step(x, ds["persistent_contact"].values.astype(int), where="mid")
        ax_c.set_ylabel("persistent contact (1 = yes)")
        ax_f.plot(x, ds["peak_contact_force_N"].values, "o-")
        ax_f.set_ylabel("peak contact force (N)")
        for ax in (ax_c, ax_f):
            ax.set_xlabel(_label_scale(dims[0])[0])
            _axis_ticks(ax, ds, dims[0], None)
    else:
        y_dim, x_dim = dims[0], dims[1]
        rest = {d: 0 for d in dims[2:]}
        for ax, var in ((ax_c, "persistent_contact"), (ax_f, "peak_contact_force_N")):
            _value_map(fig, ax, ds[var].isel(rest).astype(float), x_dim, y_dim, var)
    ax_c.set_title("persistent contact at the end")
    ax_f.set_title("peak contact force")
    fig.suptitle(title or f"study {ds.attrs.get('study', '')}: {ds.attrs.get('n_cases', '')} "
                          "cases")
    return fig


def figure_for(ds: xr.Dataset) -> Figure:
    """The figure that suits a study's dataset (by its dimensions)."""
    dims = set(ds["status"].dims)
    if dims == {"amb_force.amplitude", "amb_force.phase_deg"} or dims == {
            "tdb_whirl.radius", "tdb_whirl.phase_deg"}:
        return recovery_figure(ds)
    if dims == {"kick.speed", "kick.direction_deg"}:
        return basin_figure(ds)
    if dims == {"rotor.speed", "rotor.unbalance_force", "start"}:
        return bistability_figure(ds)
    return generic_figure(ds)
