"""The coast-down's figure: spin and races, temperatures, clearances, heat, over machine time.

Four panels sharing the time axis, the averaged steps shaded: the spin and
race speeds; each TDB's node temperatures (rise over the ambient, K); the
radial and internal clearances (um; an internal clearance below zero is a
thermal preload); the heat powers by source (W). Read from the coast-down's
dataset (:func:`ambcontact.files.coastdown_results.to_dataset`), so that
``plot`` can redraw it from the file.
"""

from __future__ import annotations

import numpy as np
import xarray as xr
from matplotlib.figure import Figure


def _shade_averaged(ax, ds: xr.Dataset) -> None:
    t, d = ds["t"].values, ds["duration"].values
    for end, span, mode in zip(t, d, ds["mode"].values, strict=True):
        if str(mode) == "averaged":
            ax.axvspan(end - span, end, color="0.9", lw=0)


def _temperature_limit(ax, ds: xr.Dataset, ambient: float) -> None:
    """The temperature limit's rise over the ambient, where the rises come near it (within
    two thirds of it): drawn farther off, it would flatten every curve."""
    limit = ds.attrs.get("temperature_limit_K")
    if limit is None or ds["temperature"].size == 0:
        return
    rise, peak = float(limit) - ambient, float(np.nanmax(ds["temperature"].values)) - ambient
    if peak >= 2.0 / 3.0 * rise:
        ax.axhline(rise, color="tab:red", lw=1.2, ls=":",
                   label=f"temperature limit ({float(limit):g} K)")


def coastdown_overview(ds: xr.Dataset) -> Figure:
    """The four panels of a coast-down (module docstring)."""
    fig = Figure(figsize=(8.0, 9.0), layout="constrained")
    axes = fig.subplots(4, 1, sharex=True)
    t = ds["t"].values
    # files written before the ambient was kept: the coolest node at the first record
    ambient = float(ds.attrs.get("ambient_temperature_K", np.nanmin(ds["temperature"].values[0])
                                 if t.size else 0.0))
    axes[0].plot(t, ds["speed"].values, color="k", label="spin")
    for tdb in ds["tdb"].values:
        sel = ds.sel(tdb=tdb)
        axes[0].plot(t, sel["race_speed"].values, lw=1, label=f"{tdb} race")
        for node in ds["node"].values:
            rise = sel["temperature"].sel(node=node).values - ambient
            if np.all(np.isnan(rise)):
                continue
            axes[1].plot(t, rise, lw=1, label=f"{tdb} {node}")
        axes[2].plot(t, sel["clearance"].values * 1e6 - sel["clearance"].values[0] * 1e6,
                     lw=1, label=f"{tdb} radial (change)")
        if not np.all(np.isnan(sel["internal_clearance"].values)):
            axes[2].plot(t, sel["internal_clearance"].values * 1e6, lw=1, ls="--",
                         label=f"{tdb} internal")
        axes[3].plot(t, sel["friction_power"].values, lw=1, label=f"{tdb} journal friction")
        axes[3].plot(t, sel["bearing_power"].values, lw=1, ls="--",
                     label=f"{tdb} bearing loss")
    _temperature_limit(axes[1], ds, ambient)
    labels = ("speed (rad/s)", "rise over ambient (K)", "clearance (um)", "heat power (W)")
    for ax, label in zip(axes, labels, strict=True):
        _shade_averaged(ax, ds)
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, ncols=2, loc="best")
    axes[2].axhline(0.0, color="0.4", lw=0.8)
    axes[-1].set_xlabel("machine time (s); shaded: averaged steps")
    fig.suptitle(f"coast-down of {ds.attrs.get('machine', '')}: "
                 f"{ds.attrs.get('status_message', '')}")
    return fig
