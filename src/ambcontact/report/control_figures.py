"""Figures of closed-loop runs and of the policy campaign (drawing only).

Conventions: time in s, forces in N, TDB whirl radius in mm; commanded
phases are measured from the rotor's key mark.
"""

from __future__ import annotations

import numpy as np
import xarray as xr
from matplotlib.figure import Figure

from ..control.closed_loop import SupervisedRun

_MODES = ["monitor", "ramp up", "hold", "ramp down", "withdraw", "stopped"]
_STATES = ["free", "touching", "persistent"]


_SHORT = {"persistent contact": "action on", "contact loss seen": "loss seen",
          "releasing": "release", "handed back": "handed back", "withdrawn": "withdrawn",
          "gave up": "gave up", "stopped": "stopped", "contact again": "contact again"}


def _event_labels(events) -> list[tuple[float, str]]:
    """One short label per event time (events at the same instant share a line)."""
    labels: dict[float, list[str]] = {}
    for t, text in events:
        short = next((v for k, v in _SHORT.items() if text.startswith(k)), None)
        if short is not None:
            labels.setdefault(round(t, 6), []).append(short)
    return [(t, ", ".join(names)) for t, names in labels.items()]


def timeline_figure(run: SupervisedRun, title: str | None = None) -> Figure:
    """Contact force, detector state and supervisor mode, and the applied action, against time."""
    tl, result = run.timeline, run.result
    fig = Figure(figsize=(10.0, 8.0), layout="constrained")
    ax_f, ax_s, ax_a = fig.subplots(3, 1, sharex=True)
    ax_f.plot(result.t, result.normal_force, color="C3", lw=0.8, label="true contact force")
    estimate = tl["contact_force_estimate_N"].where(tl["contact_state"] > 0)
    ax_f.plot(tl.t, estimate, color="k", lw=1.0, ls="--",
              label="supervisor's estimate (per revolution)")
    ax_f.set_ylabel("normal contact force (N)")
    ax_f.legend(loc="upper right", fontsize="small")
    ax_s.step(tl.t, tl["contact_state"], where="post", color="C0", label="detector")
    ax_s.step(tl.t, tl["mode"] + 3.5, where="post", color="C1", label="supervisor")
    ax_s.set_yticks(list(range(3)) + [m + 3.5 for m in range(len(_MODES))],
                    _STATES + _MODES, fontsize="small")
    ax_s.set_ylabel("state")
    ax_s.legend(loc="upper right", fontsize="small")
    amb = tl.attrs.get("actuator") == "amb"
    scale, unit = (1.0, "N") if amb else (1e3, "mm")
    ax_a.plot(tl.t, tl["amplitude"] * scale, color="C2")
    ax_a.set_ylabel(f"commanded {'AMB force' if amb else 'TDB whirl radius'} ({unit})")
    ax_p = ax_a.twinx()
    active = tl["phase_deg"].where(tl["amplitude"] > 0)
    ax_p.plot(tl.t, active, color="C4", lw=0.8, ls=":")
    ax_p.set_ylabel("phase from the key mark (deg)", color="C4")
    ax_a.set_xlabel("time (s)")
    ax_p.set_ylim(-180.0, 180.0)
    ax_p.set_yticks([-180, -90, 0, 90, 180])
    for t, label in _event_labels(run.events):
        for ax in (ax_f, ax_s, ax_a):
            ax.axvline(t, color="0.6", lw=0.6, zorder=0)
        ax_f.annotate(label, (t, 0.98), xycoords=("data", "axes fraction"), rotation=90,
                      va="top", ha="right", fontsize="x-small", color="0.3")
    fig.suptitle(title or f"closed loop, policy {run.summary['policy']}: "
                          f"{'recovered' if run.summary['recovered'] else 'not recovered'}")
    return fig


def _draw_axes(ds: xr.Dataset) -> tuple[tuple[str, str], tuple[str, str]]:
    """The campaign's drawn variables to plot each case at, with their labels: the disk's
    unbalance phase and force, or a machine's turn and scale of its unbalances."""
    if "unbalance.turn_deg" in ds:
        return (("unbalance.turn_deg", "turn of every unbalance on the rotor, from the file's "
                 "phases (deg)"), ("unbalance.scale", "factor on every unbalance of the file"))
    return (("rotor.unbalance_phase_deg", "unbalance phase on the rotor, from the key mark "
             "(deg)"), ("rotor.unbalance_force", "unbalance force f_u (N)"))


def campaign_figure(ds: xr.Dataset, report: dict, title: str | None = None) -> Figure:
    """Success rate per policy, where each policy succeeds, and how long recovery takes."""
    names = list(report)
    fig = Figure(figsize=(5.0 * (len(names) + 1), 8.0), layout="constrained")
    grid = fig.add_gridspec(2, len(names) + 1)
    ax_rate = fig.add_subplot(grid[0, 0])
    rates = [100 * report[n]["success_rate"] for n in names]
    ax_rate.bar(names, rates, color=[f"C{i}" for i in range(len(names))])
    for i, r in enumerate(rates):
        ax_rate.text(i, r + 1, f"{r:.0f}%", ha="center")
    ax_rate.set_ylim(0, 110)
    ax_rate.set_ylabel("success rate over draws in persistent rub (%)")
    ax_time = fig.add_subplot(grid[1, 0])
    policy = ds["policy"].values.astype(str)
    ok = ds["recovered"].values.astype(bool) & ds["rubbed"].values.astype(bool)
    data = [1e3 * ds["time_to_recover_s"].values[(policy == n) & ok] for n in names]
    ax_time.boxplot([d if d.size else [np.nan] for d in data], tick_labels=names)
    ax_time.set_ylabel("time to recover from the action start (ms)")
    for i, name in enumerate(names):
        ax = fig.add_subplot(grid[:, i + 1])
        mine = (policy == name) & ds["rubbed"].values.astype(bool)
        (x_name, x_label), (y_name, y_label) = _draw_axes(ds)
        phase = ds[x_name].values[mine]
        force = ds[y_name].values[mine]
        good = ds["recovered"].values.astype(bool)[mine]
        ax.scatter(phase[good], force[good], marker="o", color="C2", label="recovered")
        ax.scatter(phase[~good], force[~good], marker="x", color="C3", label="not recovered")
        ax.set_xlabel(x_label)
        ax.set_ylabel(y_label)
        ax.set_title(f"{name}: {report[name]['recovered']} of "
                     f"{report[name]['draws_with_persistent_rub']}")
        ax.legend(loc="upper right", fontsize="small")
    fig.suptitle(title or "recovery policies, Monte Carlo over unbalance, speed and kick")
    return fig
