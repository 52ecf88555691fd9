"""Figures of the closed-form maps of :mod:`ambcontact.theory.maps` (drawing only)."""

from __future__ import annotations

import numpy as np
import xarray as xr
from matplotlib.colors import BoundaryNorm, ListedColormap
from matplotlib.figure import Figure
from matplotlib.patches import Patch

from ..theory.maps import REGIONS
from .map_layout import cell_ticks, legend_below

REGION_COLOURS = ["#9ecae1", "#fdae6b", "#c7e9c0", "#e6550d", "#bdbdbd"]


def bistability_figure(ds: xr.Dataset, title: str | None = None,
                       marker: tuple[float, float] | None = None) -> Figure:
    """Speed x unbalance map of the closed-form regions; ``marker`` = (speed, unbalance)."""
    fig = Figure(figsize=(8.0, 5.5), layout="constrained")
    ax = fig.add_subplot()
    cmap = ListedColormap(REGION_COLOURS)
    norm = BoundaryNorm(np.arange(len(REGIONS) + 1) - 0.5, cmap.N)
    ax.pcolormesh(ds.unbalance, ds.speed, ds.region, cmap=cmap, norm=norm, shading="nearest")
    if marker is not None:
        ax.plot(marker[1], marker[0], "k*", ms=12, label="this machine")
    ax.set_xlabel("unbalance force f_u (N)")
    ax.set_ylabel("spin speed Omega (rad/s)")
    present = sorted(set(np.unique(ds.region.values).tolist()))
    handles = [Patch(color=REGION_COLOURS[k], label=REGIONS[k]) for k in present]
    if marker is not None:
        handles += ax.get_legend_handles_labels()[0]
    legend_below(fig, handles)
    ax.set_title(title or f"closed-form regions ({ds.attrs.get('form', '')} form)")
    return fig


def recovery_figure(ds: xr.Dataset, title: str | None = None) -> Figure:
    """Recovery region over (phase, amplitude) of an AMB force or (phase, radius) of a TDB whirl."""
    fig = Figure(figsize=(8.0, 5.0), layout="constrained")
    ax = fig.add_subplot()
    if "amplitude" in ds.coords:
        y, label = ds.amplitude, "synchronous AMB force amplitude (N)"
    else:
        y, label = ds.radius * 1e3, "TDB whirl radius (mm)"
    cmap = ListedColormap(["#f0f0f0", "#31a354"])
    ax.pcolormesh(ds.phase, y, ds.recovers.astype(int), cmap=cmap, vmin=0, vmax=1,
                  shading="nearest")
    ax.set_xlabel("phase from the key mark (deg)")
    ax.set_ylabel(label)
    ticks = cell_ticks(np.asarray(ds.phase.values, dtype=float), angle=True)
    if ticks is not None:
        ax.set_xticks(ticks, [f"{t:.3g}" for t in ticks])
    legend_below(fig, [Patch(color="#31a354", label="no steady rub remains"),
                       Patch(facecolor="#f0f0f0", edgecolor="0.6", label="a steady rub remains")])
    ax.set_title(title or f"{ds.attrs.get('kind', 'recovery map')} "
                          f"({ds.attrs.get('form', '')} form)")
    return fig


def map_figures(maps: dict[str, xr.Dataset], marker: tuple[float, float] | None = None
                ) -> dict[str, Figure]:
    """A figure for each map of :func:`ambcontact.theory.maps.machine_maps`, by the same name.

    ``marker`` = (speed, unbalance) of the machine, starred on the bi-stability map.
    """
    return {name: bistability_figure(ds, marker=marker) if "region" in ds else recovery_figure(ds)
            for name, ds in maps.items()}
