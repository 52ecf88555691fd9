"""``ambcontact simulate MACHINE.toml``: a whole machine's transient, summarised per TDB plane.

The machine and its run come from the machine file (its optional
``[solver]``, ``[initial]`` and ``[amb_force]`` tables); the options that
make sense for a machine override them, the disk's own options are refused
with the reason. ``--out DIR`` writes :data:`OUT_FILES`: the NetCDF results
(``time``, ``tdb``, ``amb``, ``state`` and ``episode`` dimensions), the JSON
summary and the figure of every TDB plane side by side; with ``--shapes
T1,T2,...`` also :data:`SHAPES_FILE`, the rotor's deflected shape along its
axis at those times (:func:`ambcontact.report.shape_figures.deflected_shapes`).
"""

from __future__ import annotations

import argparse
import logging
import math
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from ..errors import ParameterError
from ..files.json_safe import to_json
from ..files.output_paths import OutputPathError, check_output_folder
from ..machine import Machine, MachineResult, MachineRun
from .options import (
    fraction_ticker,
    given,
    interrupted_exit,
    kept_on_interrupt,
    progress_bar,
    warn_sagged_rest,
    yes_no,
)

log = logging.getLogger(__name__)

#: The files ``simulate MACHINE.toml --out DIR`` writes in ``DIR``.
OUT_FILES = ("results.nc", "summary.json", "tdb_planes.png")
#: The figure ``--shapes T1,T2,...`` adds to the ``--out`` folder.
SHAPES_FILE = "shapes.png"
_SHAPES_TEXT = "a comma-separated list of times in seconds, e.g. 0.01,0.02"

#: The disk's options a machine file cannot take: (option, attribute of the namespace, why).
DISK_ONLY: tuple[tuple[str, str, str], ...] = (
    ("--preset", "preset", "the file is the whole machine"),
    ("--case", "case", "the file is the whole machine"),
    ("--amb", "amb", "the machine's AMBs are its [[amb]] stations, each under its PID"),
    ("--contact-stiffness", "contact_stiffness",
     "each [[tdb]] of the file has its own contact_stiffness"),
    ("--rigid-tdb", "rigid_tdb", "a TDB ring is rigid with ring_mass = 0 in its [[tdb]]"),
    ("--unbalance", "unbalance", "the unbalances are the file's [[unbalance]] stations"),
    ("--csv", "csv", "--out DIR writes the results as NetCDF, the summary and the figure"),
)

_EXIT_OK = 0
_EXIT_NUMERICAL = 3


def refuse_disk_options(args: argparse.Namespace) -> None:
    """Raise a :class:`ParameterError` for the first disk-only option given with a machine file."""
    for option, attribute, why in DISK_ONLY:
        value = getattr(args, attribute, None)
        if value is not None and value is not False:
            raise ParameterError(option, value, f"left out with a machine file ({why})")


def parse_times(text: str, option: str = "--shapes") -> tuple[float, ...]:
    """The times (s) of a comma-separated list such as ``"0.01,0.02"``.

    Examples
    --------
    >>> parse_times(" 0.01, 2e-2 ")
    (0.01, 0.02)
    >>> parse_times("0.01,soon")
    Traceback (most recent call last):
    ...
    ambcontact.errors.ParameterError: --shapes = '0.01,soon': must be a comma-separated list \
of times in seconds, e.g. 0.01,0.02 ('soon' is not a number)
    """
    times = []
    for word in str(text).split(","):
        try:
            value = float(word)
        except ValueError:
            raise ParameterError(option, text, f"{_SHAPES_TEXT} ({word.strip()!r} is not a "
                                 "number)") from None
        if not math.isfinite(value):
            raise ParameterError(option, text, f"{_SHAPES_TEXT} ({word.strip()!r} is not "
                                 "finite)")
        times.append(value)
    return tuple(times)


def shape_times(args: argparse.Namespace, run: MachineRun) -> tuple[float, ...]:
    """The ``--shapes`` times, checked before the run: with ``--out``, within ``[0, t_end]``."""
    if getattr(args, "shapes", None) is None:
        return ()
    times = parse_times(args.shapes)
    if not args.out:
        raise ParameterError("--shapes", args.shapes,
                             f"given with --out DIR (it writes DIR/{SHAPES_FILE})")
    t_end = run.solver.t_end
    for t in times:
        if not 0.0 <= t <= t_end:
            raise ParameterError("--shapes", args.shapes,
                                 f"times within the run, [0, {t_end:g}] s ({t:g} s is not)")
    return times


def out_files(args: argparse.Namespace) -> tuple[str, ...]:
    """The files ``--out`` writes: :data:`OUT_FILES`, and :data:`SHAPES_FILE` with ``--shapes``."""
    extra = (SHAPES_FILE,) if getattr(args, "shapes", None) is not None else ()
    return (*OUT_FILES, *extra)


def check_outputs(args: argparse.Namespace) -> None:
    """Refuse, before the run, an ``--out`` folder or ``--plot`` file that could not be written."""
    if args.out:
        out = Path(args.out)
        if out.suffix.lower() == ".nc" and not out.is_dir():
            raise OutputPathError("--out", args.out, "a folder with a machine file (it gets "
                                  + ", ".join(OUT_FILES) + "), not a .nc file name")
        check_output_folder(out, "--out", out_files(args))
    if args.plot:
        from ..report.figures import check_figure_path

        check_figure_path(args.plot, "--plot")


def machine_of_args(machine: Machine, args: argparse.Namespace) -> Machine:
    """``machine`` at the ``--speed`` given (its speed range widened to it if need be)."""
    if args.speed is None:
        return machine
    if not (math.isfinite(args.speed) and args.speed > 0.0):
        raise ParameterError("--speed", args.speed, "a finite speed > 0 (rad/s)")
    return machine.replace(speed=args.speed, max_speed=max(machine.max_speed, args.speed))


def run_of_args(run: MachineRun, args: argparse.Namespace) -> MachineRun:
    """The machine file's ``run`` with the options given on the command line."""
    solver = run.solver.replace(**given(t_end=args.t_end, rtol=args.rtol,
                                        max_steps=args.max_steps, frame=args.frame,
                                        scheme=args.scheme))
    initial = run.initial
    if args.kick is not None:
        initial = initial.replace(rotor_velocity=tuple(args.kick))
    force = run.amb_force.replace(**given(
        station=args.amb_station, amplitude=args.amb_force, phase_deg=args.amb_phase,
        ramp_start=args.ramp_start, ramp_time=args.ramp_time))
    whirl = run.tdb_whirl.replace(**given(
        station=args.tdb_station, radius=args.tdb_whirl, phase_deg=args.tdb_phase,
        ramp_start=args.ramp_start, ramp_time=args.ramp_time))
    return run.replace(solver=solver, initial=initial, amb_force=force, tdb_whirl=whirl)


def machine_and_run(args: argparse.Namespace) -> tuple[Machine, MachineRun]:
    """The machine file of ``args.scenario`` and its run, with the options applied and checked."""
    from ..files.machine_file import load_machine_run

    machine, run = load_machine_run(args.scenario)
    machine = machine_of_args(machine, args)
    run = run_of_args(run, args)
    run.check_against(machine)
    return machine, run


def write_outputs(result: MachineResult, info: dict[str, Any], args: argparse.Namespace,
                  shapes: Sequence[float] = ()) -> tuple[str, ...]:
    """Write what ``--out``, ``--plot`` and ``--shapes`` ask for; the files written in ``--out``."""
    if not (args.out or args.plot):
        return ()
    from ..files.machine_results import save_summary_json, to_dataset
    from ..files.result_set import result_set
    from ..files.results import save_dataset
    from ..report.figures import save
    from ..report.machine_figures import tdb_planes

    ds = to_dataset(result)
    written: tuple[str, ...] = ()
    if args.out:
        # every file it may write is the set's: a shapes.png of an earlier run goes too
        with result_set(args.out, (*OUT_FILES, SHAPES_FILE), "the results") as folder:
            nc, summary, png = (folder / name for name in OUT_FILES)
            save_dataset(ds, nc, "the results file")
            save_summary_json(info, summary)
            save(tdb_planes(ds), png)
            written = OUT_FILES + write_shapes(result, shapes, folder)
    if args.plot:
        save(tdb_planes(ds), args.plot)
    return written


def write_shapes(result: MachineResult, times: Sequence[float], folder: Path) -> tuple[str, ...]:
    """Draw :data:`SHAPES_FILE` in ``folder`` at the ``times`` the run reached; the file names.

    A run that stopped early leaves out the times after it stopped, with a
    warning on stderr (and the figure, if none is left).
    """
    if not times:
        return ()
    from ..report.figures import save
    from ..report.shape_figures import deflected_shapes

    reached = [t for t in times if t <= result.t_final]
    if len(reached) < len(times):
        left = ", ".join(f"{t:g}" for t in times if t > result.t_final)
        print(f"ambcontact: warning: --shapes: the run stopped at t = {result.t_final:g} s "
              f"({result.status.value}); left out {left} s"
              + ("" if reached else f", so no {SHAPES_FILE}"), file=sys.stderr)
    if not reached:
        return ()
    save(deflected_shapes(result, reached), folder / SHAPES_FILE)
    return (SHAPES_FILE,)


def _statistic(value: float | str | None, text: str) -> str:
    return "none (the run stopped early)" if value is None else text.format(value)


def print_summary(info: dict[str, Any], out: str | None = None,
                  files: Sequence[str] = OUT_FILES) -> None:
    """The text summary of a machine's run: the run, then each TDB plane (and ``files`` in
    ``out``)."""
    print(f"machine {info['machine']} at {info['speed_rad_s']:g} rad/s (rotating frame "
          "w = z exp(-i Omega t), angles from the key mark)")
    print(f"status: {info['status_message']}")
    for tdb in info["tdbs"]:
        w, r = tdb["rotating_frame_final"], tdb["orbit_radius_last_10_revs_mm"]
        print(f"{tdb['name']}: contact episodes: {tdb['contact_episodes']}, "
              f"in contact at the end: {yes_no(tdb['in_contact_at_end'])}")
        print("  mean contact force, last 10 revolutions: "
              + _statistic(tdb["mean_contact_force_last_10_revs_N"], "{:.1f} N"))
        print(f"  final rotating-frame position: u = {w['u_mm']:.4f} mm, v = {w['v_mm']:.4f} mm "
              f"(radius {w['radius_mm']:.4f} mm, angle {w['angle_deg']:.1f} deg)")
        radius = None if r["min"] is None else f"{r['min']:.4f} to {r['max']:.4f} mm"
        print("  orbit radius, last 10 revolutions: " + _statistic(radius, "{}"))
    if not info["tdbs"]:
        print("the machine has no TDB plane")
    print(f"steps: {info['steps']} in {info['wall_time_s'] * 1e3:.0f} ms")
    if out:
        print(f"wrote {', '.join(files)} in {out}")


def run_machine_simulate(args: argparse.Namespace) -> int:
    """``simulate MACHINE.toml``: check, run with a progress bar, write, print; the exit code."""
    from ..files.machine_results import run_summary
    from ..machine import simulate_machine

    refuse_disk_options(args)
    check_outputs(args)
    machine, run = machine_and_run(args)
    shapes = shape_times(args, run)
    warn_sagged_rest(machine, run)
    from ..engine.core import prepare_loudly  # here: it loads the compiled engine
    from ..machine.transient import evaluation_kind

    prepare_loudly(evaluation_kind(machine, run), args.quiet)
    bar = progress_bar(args.quiet)
    with bar:
        result, stop = kept_on_interrupt(
            lambda: simulate_machine(machine, run, progress=fraction_ticker(bar)))
    log.info("%s at t = %.6g s: %d steps (%d rejected), %d contact episodes, %.3f s",
             result.status.value, result.t_final, result.stats.steps,
             result.stats.rejected_steps, sum(len(t.episodes) for t in result.tdbs),
             result.stats.wall_time_s)
    info = run_summary(result)
    written = write_outputs(result, info, args, shapes)
    if args.json:
        print(to_json(info))
    else:
        print_summary(info, args.out, written)
    if stop is not None:
        return interrupted_exit(stop, result.t_final, args.out)
    return _EXIT_OK if result.status.ok else _EXIT_NUMERICAL
