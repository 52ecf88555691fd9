"""``ambcontact coastdown [MACHINE.toml]``: from an AMB failure to rest, with the TDBs' heat.

The machine and its run come from the machine file (or ``--preset``), as
for ``drop``: the file's ``[failure]``, ``[gravity]``, ``[spin]``,
``[thermal]`` and ``[coastdown]`` tables, the options over them, the
drop's defaults under them. ``--out DIR`` writes :data:`OUT_FILES`.
"""

from __future__ import annotations

import argparse
import sys
from typing import Any

from ..errors import ParameterError
from ..files.json_safe import to_json
from ..files.output_paths import check_output_folder
from .drop import add_failure_options
from .options import given, interrupted_exit, kept_on_interrupt

#: The files ``coastdown --out DIR`` writes in ``DIR``.
OUT_FILES = ("coastdown.nc", "summary.json", "coastdown.png", "report.html")

_EXIT_OK = 0
_EXIT_NUMERICAL = 3


def add_coastdown(p: argparse.ArgumentParser) -> None:
    """The options of the ``coastdown`` command."""
    from ..machine.drop import FAILURE_MODES
    from ..presets import MACHINES

    p.add_argument("machine", nargs="?", metavar="FILE.toml",
                   help="machine file (default: --preset)")
    p.add_argument("--preset", default="rigid-body-ball", choices=sorted(MACHINES),
                   help="shipped machine, when no file is given (default rigid-body-ball)")
    until = p.add_mutually_exclusive_group()
    until.add_argument("--to-rest", action="store_true",
                       help="run to rest (the default unless the file's [coastdown] says "
                            "otherwise)")
    until.add_argument("--until-speed", type=float, metavar="RAD_S",
                       help="stop when the spin speed falls to RAD_S")
    p.add_argument("--t-end", type=float, metavar="S",
                   help="stop at this machine time at the latest (default 3600 s)")
    p.add_argument("--full", action="store_true",
                   help="integrate in full throughout, no averaged steps (slow: the "
                        "reference the averaged scheme is checked against)")
    p.add_argument("--vacuum", action="store_true",
                   help="the TDBs run in vacuum: radiation only")
    p.add_argument("--temperature-limit", type=float, metavar="K",
                   help="a TDB node above this is over its limit (default 423.15 K, 150 C)")
    p.add_argument("--stop-at-limit", action="store_true",
                   help="stop when a TDB node passes the temperature limit (default: report "
                        "it and run on)")
    # a failure that holds a value (frozen, stuck) is refused: every window would read it
    add_failure_options(p, [m for m in FAILURE_MODES if "-" not in m],
                        "what fails: the power (default), the controller or the sensor")
    p.add_argument("--gravity", type=float, nargs=2, metavar=("GX", "GY"),
                   help="gravity in the fixed frame, m/s^2 (default 0 -9.81: horizontal, y up)")
    p.add_argument("--drag-law", type=float, nargs=3, metavar=("C0", "C1", "C2"),
                   help="the spin's drag torque c0 + c1 Omega + c2 Omega |Omega| (N m, "
                        "N m s/rad, N m s^2/rad^2): windage, seals")
    p.add_argument("--rtol", type=float, help="relative tolerance (default 1e-8)")
    p.add_argument("--out", metavar="DIR", help="write " + ", ".join(OUT_FILES) + " in DIR")
    p.add_argument("--json", action="store_true", help="print the summary as JSON")
    p.add_argument("-q", "--quiet", action="store_true", help="no progress bar")
    # the drop options a coast-down does not take (drop_run reads them)
    p.set_defaults(restart_at=None, soft_start=None, shock=None, shock_at=None,
                   shock_duration=None, held_spin=False, drag=None, scheme=None)


def _machine_and_run(args: argparse.Namespace):
    from .drop import drop_run

    if args.machine:
        from ..files.machine_file import load_machine_run

        machine, run = load_machine_run(args.machine)
    else:
        from ..presets import machine as preset
        from ..presets import machine_run

        machine, run = preset(args.preset), machine_run(args.preset)
    run = drop_run(run, args, None)
    settings = run.coastdown.replace(**given(t_end=args.t_end, until_speed=args.until_speed,
                                             temperature_limit=args.temperature_limit))
    if args.to_rest:
        settings = settings.replace(until_speed=0.0)
    if args.full:
        settings = settings.replace(averaging=False)
    if args.stop_at_limit:
        settings = settings.replace(stop_at_temperature_limit=True)
    thermal = run.thermal.replace(vacuum=True) if args.vacuum else run.thermal
    if run.failure.time >= settings.t_end:
        raise ParameterError("--fail-at", run.failure.time,
                             f"before the end of the coast-down, t_end = {settings.t_end} s")
    return machine, run.replace(coastdown=settings, thermal=thermal)


class _Progress:
    """A tqdm bar: the fraction done (of the time, or of the speed to lose, whichever is
    further), with the machine time, the spin speed and the mode beside it."""

    def __init__(self, quiet: bool, start: float, stop: float, t_end: float):
        from tqdm import tqdm

        self.bar = tqdm(total=1.0, desc="coasting down", disable=True if quiet else None,
                        bar_format="{l_bar}{bar}| {n:.0%} [{elapsed}] {postfix}",
                        file=sys.stderr, leave=False)
        self.start, self.stop, self.t_end = start, stop, t_end

    def __call__(self, t: float, speed: float, mode: str) -> None:
        lost = (self.start - abs(speed)) / max(self.start - self.stop, 1e-300)
        self.bar.n = min(max(lost, t / self.t_end, 0.0), 1.0)
        self.bar.set_postfix_str(f"t = {t:.1f} s, {speed:.0f} rad/s, {mode}")


def print_coastdown(info: dict[str, Any], out: str | None) -> None:
    """The text summary of a coast-down."""
    print(f"coast-down of {info['machine']}: {info['status_message']}"
          + (f" ({info['detail']})" if info["detail"] else ""))
    print(f"spin: {info['start_speed_rad_s']:.1f} rad/s at the start, "
          f"{info['final_speed_rad_s']:.1f} rad/s at {info['t_final_s']:.1f} s; "
          f"{info['full_time_s']:.1f} s in full windows, {info['averaged_time_s']:.1f} s "
          "averaged")
    for tdb in info["tdbs"]:
        hottest = max(tdb["peak_temperature_K"], key=tdb["peak_temperature_K"].get)
        internal = tdb["min_internal_clearance_um"]
        life = tdb["coast_downs_to_end_of_life"]
        print(f"{tdb['name']}: peak rise {tdb['peak_rise_K']:.1f} K ({hottest}), heat "
              f"{tdb['heat_in_J']:.0f} J in ({tdb['heat_stored_J']:.0f} stored, "
              f"{tdb['heat_lost_J']:.0f} lost); smallest clearance "
              f"{tdb['min_clearance_um']:.1f} um radial"
              + ("" if internal is None else f", {internal:.2f} um internal")
              + (f"; damage {tdb['damage']:.2e}, {life:.3g} coast-downs to end of life"
                 if life else ""))
    for name, found in info["events"].items():
        said = [f"{k.replace('_', ' ')} at {v:.2f} s" for k, v in found.items() if v is not None]
        if said:
            print(f"  {name}: " + ", ".join(said))
    print(f"steps: {info['steps']} in {info['wall_time_s']:.1f} s")
    if out:
        print(f"wrote {', '.join(OUT_FILES)} in {out}")


def _write(result, info: dict[str, Any], out: str) -> None:
    from ..files.coastdown_results import to_dataset
    from ..files.machine_results import save_summary_json
    from ..files.result_set import result_set
    from ..files.results import save_dataset
    from ..report.coastdown_figures import coastdown_overview
    from ..report.coastdown_report import coastdown_report
    from ..report.figures import save
    from ..report.html import write

    ds = to_dataset(result)
    with result_set(out, OUT_FILES, "the coast-down's results") as folder:
        nc, summary, png, page = (folder / name for name in OUT_FILES)
        save_dataset(ds, nc, "the results file")
        save_summary_json(info, summary)
        figure = coastdown_overview(ds)
        save(figure, png)
        write(coastdown_report(info, figure), page)


def run_coastdown(args: argparse.Namespace) -> int:
    """``coastdown``: check, run with a progress bar, write, print; the exit code."""
    from ..coastdown.scheme import check_coast_down, coast_down
    from ..files.coastdown_results import coastdown_summary

    if args.out:
        check_output_folder(args.out, "--out", OUT_FILES)
    machine, run = _machine_and_run(args)
    check_coast_down(machine, run)
    from ..engine.core import prepare_loudly  # here: it loads the compiled engine

    prepare_loudly("machine", args.quiet)
    settings = run.coastdown
    progress = _Progress(args.quiet, machine.speed, settings.stop_speed(machine.speed),
                         settings.t_end)
    with progress.bar:
        result, stop = kept_on_interrupt(
            lambda: coast_down(machine, run, progress=progress))
    info = coastdown_summary(result)
    if args.out and result.records:
        _write(result, info, args.out)
    if args.json:
        print(to_json(info))
    else:
        print_coastdown(info, args.out)
    if stop is not None:
        return interrupted_exit(stop, result.t_final, args.out)
    return _EXIT_OK if result.status.ok else _EXIT_NUMERICAL
