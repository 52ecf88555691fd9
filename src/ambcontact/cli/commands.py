"""The ``ambcontact`` command line: a thin layer over the public API.

Exit codes: 0 success, 2 bad input, 3 numerical failure of a run, 130 stopped by
Ctrl-C (SIGINT), 143 stopped by SIGTERM, 141 (quietly) when the reader of the output
closed the pipe early (``ambcontact modes | head``). Python warnings (numpy's overflow
warnings among them) print as one ``ambcontact: warning:`` line each.
"""

from __future__ import annotations

import argparse
import importlib
import math
import sys
from collections.abc import Iterable, Sequence
from typing import TYPE_CHECKING, NamedTuple

from .._version import __version__
from ..errors import AmbContactError, Interrupted, ParameterError, one_line
from ..files.output_paths import CSV, HTML, NETCDF, check_output_file, check_output_folder
from .options import (
    amb_of,
    fraction_ticker,
    given,
    interrupted_exit,
    kept_on_interrupt,
    one_line_warnings,
    progress_bar,
    yes_no,
)
from .signals import handled_signals, stop_message

if TYPE_CHECKING:
    from ..engine.model import Scenario

EXIT_OK = 0
EXIT_BAD_INPUT = 2
EXIT_NUMERICAL = 3
#: A reader that closed the pipe early, as for a process ended by SIGPIPE (128 + 13).
EXIT_BROKEN_PIPE = 141


class UsageError(AmbContactError):
    """The command line's words are off (unknown option, missing or malformed value)."""


class _Parser(argparse.ArgumentParser):
    """argparse that reports bad options as one line and exit code 2."""

    def error(self, message: str) -> None:  # type: ignore[override]
        raise UsageError(f"{message} (see '{self.prog} --help')")


def _add_simulate(p: argparse.ArgumentParser) -> None:
    from .. import presets
    from ..engine.model import SCHEME_NAMES

    p.add_argument("scenario", nargs="?", metavar="FILE.toml",
                   help="scenario file (see 'ambcontact preset'); options override it, "
                        "except --preset and --case, which it replaces. A machine file "
                        "(ambcontact preset rigid-body) runs the whole machine: the disk's "
                        "own options are refused, --out is a folder")
    p.add_argument("--preset", choices=sorted(presets.PRESETS),
                   help="shipped parameter set (default: paper; not with a scenario file)")
    p.add_argument("--case", choices=sorted(presets.PAPER_CASES),
                   help="case of the preset to start from (default: fig4; not with a "
                        "scenario file)")
    p.add_argument("--amb", choices=["linear", "nonlinear"], help="AMB model")
    p.add_argument("--contact-stiffness", type=float, metavar="N_PER_M")
    p.add_argument("--rigid-tdb", action="store_true", help="TDB fixed to its base")
    p.add_argument("--speed", type=float, metavar="RAD_S", help="spin speed Omega")
    p.add_argument("--unbalance", type=float, metavar="N", help="unbalance force f_u")
    p.add_argument("--kick", type=float, nargs=2, metavar=("VX", "VY"),
                   help="initial rotor velocity (m/s)")
    p.add_argument("--t-end", type=float, metavar="S", help="end time (s)")
    p.add_argument("--amb-force", type=float, metavar="N",
                   help="synchronous AMB force amplitude after the ramp")
    p.add_argument("--amb-phase", type=float, metavar="DEG",
                   help="phase of the AMB force from the key mark")
    p.add_argument("--amb-station", metavar="NAME",
                   help="AMB station of the synchronous force (machine files only)")
    p.add_argument("--tdb-station", metavar="NAME",
                   help="TDB station whose base whirls (machine files only)")
    p.add_argument("--ramp-start", type=float, metavar="S", help="start of the input ramps")
    p.add_argument("--ramp-time", type=float, metavar="S", help="duration of the input ramps")
    p.add_argument("--tdb-whirl", type=float, metavar="M", help="TDB base whirl radius (m)")
    p.add_argument("--tdb-phase", type=float, metavar="DEG",
                   help="phase of the TDB whirl from the key mark")
    p.add_argument("--rtol", type=float, help="relative tolerance")
    p.add_argument("--max-steps", type=int, help="step limit of the run")
    p.add_argument("--frame", choices=("rotating", "fixed"),
                   help="coordinates the integrator works in (default rotating: synchronous "
                        "motion is constant there; results are in the fixed frame either way)")
    p.add_argument("--scheme", choices=SCHEME_NAMES,
                   help="Runge-Kutta scheme (default auto: DOPRI5 for a free-spin machine on "
                        "damped TDB contacts, DOP853 otherwise)")
    p.add_argument("--out", metavar="FILE.nc",
                   help="write the results as NetCDF (a machine file: a folder DIR, which "
                        "gets results.nc, summary.json and tdb_planes.png)")
    p.add_argument("--csv", metavar="FILE.csv", help="write the time histories as CSV")
    p.add_argument("--plot", metavar="FILE.png",
                   help="draw the orbits (fixed and rotating; a machine file: each TDB plane)")
    p.add_argument("--shapes", metavar="T1,T2,...",
                   help="machine files only, with --out DIR: also write DIR/shapes.png, the "
                        "rotor's deflected shape along its axis (x and y, fixed frame, um) at "
                        "these times (s), stations marked")
    p.add_argument("--json", action="store_true", help="print the summary as JSON")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.add_argument("--verbose", action="store_true", help="log the run's solver statistics")


#: ``ambcontact preset``'s name for a paper case written as a whole machine's file.
PAPER_DISK = "paper-disk"


def _add_preset(p: argparse.ArgumentParser) -> None:
    from .. import presets

    p.add_argument("name", nargs="?", default="paper",
                   choices=sorted([*presets.PRESETS, PAPER_DISK, *presets.MACHINES]),
                   help="paper (a scenario of the paper's disk), paper-disk (the same case as "
                        "a whole machine's file) or a whole machine")
    p.add_argument("--case", default="fig4", choices=sorted(presets.PAPER_CASES),
                   help="case of the paper and paper-disk presets (default: fig4)")
    p.add_argument("--list", action="store_true", help="name the shipped cases and machines")


def _run_preset(args: argparse.Namespace) -> int:
    from .. import presets

    if args.list:
        width = max(len(name) for name in ("paper", PAPER_DISK, *presets.MACHINES))
        print(f"{'paper':{width}s}  the paper's rigid disk in one AMB and one TDB (scenarios: "
              + ", ".join(sorted(presets.PAPER_CASES)) + ")")
        print(f"{PAPER_DISK:{width}s}  the same cases (--case) as one-disk machines (machine "
              "file)")
        for name, make in sorted(presets.MACHINES.items()):
            m = make()
            kinds = "/".join(sorted({t.kind for t in m.tdbs})) or "no"
            print(f"{name:{width}s}  {m.rotor.kind} rotor, {len(m.ambs)} AMBs, {len(m.tdbs)} "
                  f"{kinds} TDBs, {m.speed:g} rad/s (machine file)")
        return EXIT_OK
    if args.name == PAPER_DISK:
        from ..files.machine_file import machine_to_toml

        sys.stdout.write(machine_to_toml(*presets.paper_machine(args.case)))
        return EXIT_OK
    if args.name in presets.MACHINES:
        from ..files.machine_file import default_run, machine_to_toml
        from ..machine import MachineRun

        run = presets.machine_run(args.name)
        machine = presets.machine(args.name)
        sys.stdout.write(machine_to_toml(machine, None if run == MachineRun() else
                                         default_run(machine).replace(thermal=run.thermal)))
        return EXIT_OK
    from ..files.scenario_file import to_toml

    sys.stdout.write(to_toml(presets.PRESETS[args.name](args.case)))
    return EXIT_OK


def _add_report(p: argparse.ArgumentParser) -> None:
    p.add_argument("results", nargs="+", metavar="RESULTS.nc",
                   help="files of simulate --out, and DIR/results.nc of simulate MACHINE.toml "
                        "--out DIR or drop --out DIR")
    p.add_argument("-o", "--output", default="report.html", metavar="FILE.html")
    p.add_argument("--title", default="ambcontact results")


def _load_any_results(path: str):
    """A disk's results file as a Result, a machine's (or a drop's) as its dataset."""
    from ..files.machine_results import is_machine_results, load_machine_dataset
    from ..files.results import load_netcdf

    return load_machine_dataset(path) if is_machine_results(path) else load_netcdf(path)


def _run_report(args: argparse.Namespace) -> int:
    from ..report.html import write
    from ..report.machine_report import results_page

    check_output_file(args.output, "-o", HTML, "HTML")
    paths = list(dict.fromkeys(args.results))  # a file given twice is reported once
    results = [_load_any_results(path) for path in paths]
    print(write(results_page(results, labels=paths, title=args.title), args.output))
    return EXIT_OK


PLOT_KINDS = ("orbits", "rotating", "contact-force", "tdb")
#: The figure ``plot`` draws of a machine's results file.
MACHINE_PLOT_KINDS = ("planes",)


def _add_plot(p: argparse.ArgumentParser) -> None:
    p.add_argument("results", metavar="RESULTS.nc", help="file written by simulate --out")
    p.add_argument("--kind", choices=(*PLOT_KINDS, *MACHINE_PLOT_KINDS), default="orbits",
                   help="orbits (fixed and rotating frame), rotating, contact-force, tdb; a "
                        "machine's results file: planes (every TDB plane side by side, also "
                        "the default)")
    p.add_argument("-o", "--output", metavar="FILE.png", help="default: RESULTS-KIND.png")


def _run_plot(args: argparse.Namespace) -> int:
    from pathlib import Path

    from ..files.machine_results import is_machine_results
    from ..files.results import load_netcdf
    from ..report import figures as plotting

    if is_machine_results(args.results):
        return _plot_machine(args)
    if args.kind == "planes":
        raise ParameterError("--kind", "planes", "used with a machine's results file "
                             "(simulate MACHINE.toml --out DIR writes DIR/results.nc)")
    out = args.output or str(Path(args.results).with_suffix("")) + f"-{args.kind}.png"
    plotting.check_figure_path(out, "-o")
    result = load_netcdf(args.results)
    draw = {"orbits": plotting.orbits,
            "rotating": lambda r: plotting.rotating_overlay([r], [plotting.describe(r)]),
            "contact-force": plotting.contact_force_figure,
            "tdb": plotting.tdb_motion}[args.kind]
    print(plotting.save(draw(result), out))
    return EXIT_OK


def _plot_machine(args: argparse.Namespace) -> int:
    """``plot`` of a machine's results file: every TDB plane side by side."""
    from pathlib import Path

    from ..files.machine_results import load_machine_dataset
    from ..report import figures as plotting
    from ..report.machine_figures import tdb_planes

    if args.kind not in ("orbits", "planes"):
        raise ParameterError("--kind", args.kind, "planes (or the default) for a machine's "
                             "results file: its TDB planes side by side")
    out = args.output or str(Path(args.results).with_suffix("")) + "-planes.png"
    plotting.check_figure_path(out, "-o")
    print(plotting.save(tdb_planes(load_machine_dataset(args.results)), out))
    return EXIT_OK


def _add_paper(p: argparse.ArgumentParser) -> None:
    p.add_argument("--out", default="paper-out", metavar="DIR",
                   help="output folder (default: paper-out)")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.add_argument("--verbose", action="store_true", help="log each run's solver statistics")


def _phases(text: str) -> list[float]:
    """Finite degrees separated by commas; a phase given twice counts once."""
    try:
        phases = [float(v) for v in text.split(",") if v.strip()]
    except ValueError:
        phases = [math.nan]
    if not all(math.isfinite(p) for p in phases):
        raise argparse.ArgumentTypeError(
            "expected finite degrees separated by commas, e.g. 180,150,-150; got "
            f"{one_line(repr(text[:60] + ('...' if len(text) > 60 else '')))}")
    return list(dict.fromkeys(phases))


def _add_theory(p: argparse.ArgumentParser) -> None:
    from .. import presets

    p.add_argument("machine", nargs="?", metavar="MACHINE.toml",
                   help="a machine file (ambcontact preset rigid-body): the rub at each TDB "
                        "and at two at once, in the paper form unless --form says, each "
                        "branch marked feasible when the planes not in contact stay inside "
                        "their clearances; phases from the key mark")
    p.add_argument("--preset", default="paper", choices=sorted(presets.PRESETS))
    p.add_argument("--speed", type=float, metavar="RAD_S", help="spin speed Omega")
    p.add_argument("--unbalance", type=float, metavar="N", help="unbalance force f_u")
    p.add_argument("--phases", type=_phases, default=[180.0, 150.0, -150.0], metavar="DEG,...",
                   help="AMB force phases (from the key mark) to evaluate")
    p.add_argument("--tdb-radius", type=float, default=0.1e-3, metavar="M",
                   help="TDB whirl radius for the recovery window (default 1e-4 m)")
    p.add_argument("--form", choices=["hardware", "paper"], default=None,
                   help="hardware: resilient TDB and linear contact (the disk's default; a "
                        "machine file: each ring on its mount and its linear contact's "
                        "compliance); paper: rigid TDB and rigid contact (Eqs 5-10; a "
                        "machine file's default)")
    p.add_argument("--rigid-tdb", action="store_true", help="TDB fixed to its base")
    p.add_argument("--map", metavar="DIR",
                   help="write the speed x unbalance and recovery maps (PNG and NetCDF)")
    p.add_argument("--stability", action="store_true",
                   help="a machine file: also the stability of each rub branch, from the "
                        "rotating-frame Jacobian of the transient's model (compiles it on "
                        "first use)")
    p.add_argument("--json", action="store_true", help="print the results as JSON")


#: The files ``theory --map DIR`` writes.
MAP_FILES = tuple(f"{name}.{ext}" for name in ("bistability", "amb_recovery", "tdb_recovery")
                  for ext in ("nc", "png"))


def _write_theory_maps(sysm, form: str, out: str) -> list[str]:
    """The closed-form maps of ``sysm`` as PNG and NetCDF files in ``out``."""
    from ..files.result_set import result_set
    from ..files.results import save_dataset
    from ..report import figures as plotting
    from ..report.theory_maps import map_figures
    from ..theory.maps import machine_maps

    maps = _closed_form(machine_maps, sysm, form)
    figures = map_figures(maps, marker=(sysm.rotor.speed, sysm.rotor.unbalance_force))
    written = []
    with result_set(out, MAP_FILES, "the maps") as folder:  # every map, or none
        for name, ds in maps.items():
            save_dataset(ds, folder / f"{name}.nc", "the map")
            plotting.save(figures[name], folder / f"{name}.png")
            written += [f"{name}.nc", f"{name}.png"]
    return written


def _closed_form(function, sysm, *args, **kwargs):
    """``function(sysm, ...)``, an overflow in the closed forms reported as bad input."""
    try:
        return function(sysm, *args, **kwargs)
    except (OverflowError, ZeroDivisionError) as exc:
        rotor = sysm.rotor
        why = exc.args[-1] if exc.args else type(exc).__name__
        raise ParameterError("rotor.speed, rotor.unbalance_force",
                             (rotor.speed, rotor.unbalance_force),
                             f"small enough for the closed forms to be evaluated ({why})") \
            from None


def _run_theory(args: argparse.Namespace) -> int:
    from .. import presets, theory
    from ..files.json_safe import to_json

    if args.machine:
        return _run_machine_theory(args)
    if args.stability:
        raise ParameterError("--stability", True, "given with a machine file only (the disk's "
                             "branches always carry their stability)")
    args.form = args.form or "hardware"
    sysm = presets.PRESETS[args.preset]("fig1").system
    sysm = sysm.replace(rotor=sysm.rotor.replace(
        **given(speed=args.speed, unbalance_force=args.unbalance)))
    if args.rigid_tdb:
        sysm = sysm.replace(tdb=sysm.tdb.replace(rigid=True))
    if not (math.isfinite(args.tdb_radius) and args.tdb_radius >= 0.0):
        raise ParameterError("--tdb-radius", args.tdb_radius, "a finite number >= 0 (m)")
    if args.map:
        check_output_folder(args.map, "--map", MAP_FILES)
    info = _closed_form(theory.summary, sysm, args.phases, args.tdb_radius, form=args.form)
    if args.map:
        info["map_files"] = _write_theory_maps(sysm, args.form, args.map)
    if args.json:
        print(to_json(info))
        return EXIT_OK
    _print_theory(info)
    return EXIT_OK


def _phase_window(a: float, b: float) -> str:
    """A window of phases in words; one that wraps past 180 deg says so."""
    return f"{a:.1f} to {b:.1f} deg" + (" (through 180)" if a > b else "")


def _print_theory(info: dict) -> None:
    """The disk's closed forms (:func:`ambcontact.theory.summary`) in plain words."""
    free = info["contact_free"]
    print(f"model: {info['model']}")
    print(f"contact-free orbit: radius {free['radius_mm']:.4f} mm at {free['angle_deg']:.1f} deg, "
          + ("inside the clearance" if free["exists"] else
             "outside the clearance (the rotor cannot whirl free of contact)"))
    for i, b in enumerate(info["rub_branches"], 1):
        print(f"rub branch {i}: contact force {b['contact_force_N']:.1f} N at "
              f"{b['angle_deg']:.2f} deg ({'stable' if b['stable'] else 'unstable'})")
    print(f"a steady rub exists for unbalance forces above {info['rub_min_unbalance_N']:.1f} N; "
          f"the contact-free orbit for those below {info['contact_free_max_unbalance_N']:.1f} N")
    for phase, force in info["amb_recovery_min_force_N"].items():
        text = "none does" if force is None else f"{force:.1f} N"
        print(f"smallest synchronous AMB force at {phase} deg from the key mark that "
              f"ends the rub: {text}")
    windows = ", ".join(_phase_window(a, b) for a, b in info["tdb_recovery_phase_window_deg"])
    print(f"a TDB whirl of radius {info['tdb_radius_mm']:.3f} mm ends the rub at phases "
          f"from the key mark of {windows}" if windows else
          f"a TDB whirl of radius {info['tdb_radius_mm']:.3f} mm ends the rub at no phase")


def _stability_text(branch: dict) -> str:
    """`` (stable)``, `` (unstable: ...)`` or nothing, for a branch of ``theory --stability``."""
    if "stable" not in branch:
        return ""
    if branch["stable"] is None:
        return " (stability: no steady rub of the transient model near it)"
    lead = branch["leading_eigenvalue_per_s"]
    kind = "stable" if branch["stable"] else "unstable"
    return f" ({kind}: leading eigenvalue {lead['real']:.3g} +- {lead['imag']:.4g}i 1/s)"


def _feasible_text(branch: dict) -> str:
    """`` (feasible)``, or which plane not in contact would sit beyond its clearance."""
    beyond = {name: ratio for name, ratio in branch["other_planes_over_clearance"].items()
              if not ratio < 1.0}
    if branch["feasible"] or not beyond:
        return " (feasible)"
    where = ", ".join(f"{name} at {ratio:.2f} x its clearance" for name, ratio in beyond.items())
    return f" (NOT feasible: {where})"


def _print_pairs(pairs: list[dict]) -> None:
    for pair in pairs:
        (a, b), (fa, fb) = pair["tdbs"], pair["contact_forces_N"]
        print(f"rub at {a} and {b} at once: {fa:.1f} N at {pair['angles_deg'][0]:.2f} deg, "
              f"{fb:.1f} N at {pair['angles_deg'][1]:.2f} deg{_feasible_text(pair)}"
              f"{_stability_text(pair)}")


def _run_machine_theory(args: argparse.Namespace) -> int:
    """``theory MACHINE.toml``: the receptance form of the rub at every TDB of a machine."""
    from ..files.json_safe import to_json
    from ..files.machine_file import load_machine
    from ..theory import machine_summary
    from ..theory.machine_rub import FORMS

    for option, value in (("--unbalance", args.unbalance), ("--rigid-tdb", args.rigid_tdb or None),
                          ("--map", args.map)):
        if value is not None:
            raise ParameterError(option, value, "left out with a machine file (its unbalances "
                                 "and TDBs are in the file: a rigid ring has ring_mass = 0)")
    machine = load_machine(args.machine)
    if args.speed is not None and not (math.isfinite(args.speed) and args.speed > 0):
        raise ParameterError("--speed", args.speed, "a finite speed > 0 (rad/s)")
    form = args.form or "paper"
    info = machine_summary(machine, args.phases, args.speed, stability=args.stability,
                           form=form)
    if args.json:
        print(to_json(info))
        return EXIT_OK
    print(f"machine {info['machine']} at {info['speed_rad_s']:g} rad/s ({form} form: "
          f"{FORMS[form]}; phases from the key mark)")
    for tdb in info["tdbs"]:
        state = "inside" if tdb["contact_free"] else "OUTSIDE"
        print(f"{tdb['name']}: contact-free response {tdb['contact_free_response_mm']:.4f} mm "
              f"at {tdb['contact_free_angle_deg']:.1f} deg, {state} the clearance "
              f"{tdb['clearance_mm']:.3f} mm; a steady rub exists once that response exceeds "
              f"{tdb['rub_min_response_mm']:.4f} mm")
        if not tdb["rub_branches"]:
            print("  no steady rub here at this unbalance")
            continue
        for i, b in enumerate(tdb["rub_branches"], 1):
            print(f"  rub branch {i}: contact force {b['contact_force_N']:.1f} N at "
                  f"{b['angle_deg']:.2f} deg{_feasible_text(b)}{_stability_text(b)}")
        for amb, forces in tdb["amb_recovery_min_force_N"].items():
            text = ", ".join(f"{p} deg " + ("none does" if f is None else f"{f:.1f} N")
                             for p, f in forces.items())
            print(f"  smallest synchronous force of AMB {amb} that leaves no rub, by phase "
                  f"from the key mark: {text}")
    _print_pairs(info["rub_pairs"])
    return EXIT_OK


class Command(NamedTuple):
    """A command of ``ambcontact``: its one-line help, and where its functions live."""

    help: str
    module: str   #: relative to this package; imported only when the command is used
    add: str      #: ``add(parser)`` gives the command's parser its options
    run: str      #: ``run(args)`` runs it; its exit code


#: The commands, in the order ``ambcontact --help`` lists them.
COMMANDS: dict[str, Command] = {
    "simulate": Command("run one case and print or save its results",
                        ".commands", "_add_simulate", "_run_simulate"),
    "paper": Command("reproduce every case of the paper on the shipped preset",
                     ".commands", "_add_paper", "_run_paper"),
    "theory": Command("closed-form synchronous analysis (paper Eqs 4-10; a machine file: the "
                      "receptance form at each TDB)", ".commands", "_add_theory", "_run_theory"),
    "preset": Command("print a shipped case or machine as a commented file",
                      ".commands", "_add_preset", "_run_preset"),
    "plot": Command("redraw a figure from a results file (no recomputation)",
                    ".commands", "_add_plot", "_run_plot"),
    "report": Command("one self-contained HTML page from results files",
                      ".commands", "_add_report", "_run_report"),
    "sweep": Command("parameter studies on all cores or a Dask cluster",
                     ".sweep", "add_sweep", "run_sweep"),
    "supervise": Command("contact detection and recovery supervisor, closed loop",
                         ".supervise", "add_supervise", "run_supervise"),
    "modes": Command("natural frequencies, damping and whirl of a machine; Campbell diagram",
                     ".modes", "add_modes", "run_modes"),
    "drop": Command("drop the rotor onto its TDBs after an AMB failure",
                    ".drop", "add_drop", "run_drop"),
    "coastdown": Command("coast down from an AMB failure to rest, with the TDBs' heat, "
                         "thermal growth and life", ".coastdown", "add_coastdown",
                         "run_coastdown"),
}


def _function(command: str, which: str):
    """The ``add`` or ``run`` function of ``command``, its module imported now."""
    spec = COMMANDS[command]
    return getattr(importlib.import_module(spec.module, __package__), getattr(spec, which))


def build_parser(commands: Iterable[str] | None = None) -> argparse.ArgumentParser:
    """The argument parser of the ``ambcontact`` command.

    Every command is listed; only the options of those in ``commands`` are
    added (every command's when it is None), so that a command line imports
    only the module of the command it runs, and ``ambcontact --help`` none.

    Examples
    --------
    >>> build_parser(["preset"]).parse_args(["preset", "--list"]).list
    True
    """
    chosen = set(COMMANDS if commands is None else commands)
    parser = _Parser(prog="ambcontact", description=__doc__.splitlines()[0])
    parser.add_argument("--version", action="version", version=f"ambcontact {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    for name, spec in COMMANDS.items():
        p = sub.add_parser(name, help=spec.help)
        if name in chosen:
            _function(name, "add")(p)
    return parser


def _command_of(argv: Sequence[str]) -> list[str]:
    """The command an ``ambcontact`` command line names (its first word that is not an option:
    the top-level options take no value), as a list of one, or none."""
    return [word for word in argv if not word.startswith("-")][:1]


def scenario_from_args(args: argparse.Namespace) -> Scenario:
    """The scenario the ``simulate`` options describe (file or preset case, then overrides).

    A scenario file is the whole case: ``--preset`` and ``--case``, which
    choose a case to start from, cannot go with one.
    """
    if args.scenario:
        from ..files.scenario_file import load_scenario

        for option, value in (("--case", args.case), ("--preset", args.preset)):
            if value is not None:
                raise ParameterError(
                    option, value, "left out with a scenario file, which is the whole case "
                    "(to start from a case, write it to a file: 'ambcontact preset "
                    f"{args.preset or 'paper'} --case {args.case or 'fig4'} > FILE.toml')")
        sc = load_scenario(args.scenario)
    else:
        from .. import presets

        sc = presets.PRESETS[args.preset or "paper"](args.case or "fig4")
    sysm = sc.system
    rotor = sysm.rotor.replace(**given(speed=args.speed, unbalance_force=args.unbalance))
    tdb = sysm.tdb.replace(rigid=True) if args.rigid_tdb else sysm.tdb
    contact = sysm.contact.replace(**given(stiffness=args.contact_stiffness))
    sysm = sysm.replace(rotor=rotor, amb=amb_of(args.amb, sysm.amb), tdb=tdb, contact=contact)
    ramp = given(ramp_start=args.ramp_start, ramp_time=args.ramp_time)
    force = sc.amb_force.replace(**given(amplitude=args.amb_force, phase_deg=args.amb_phase),
                                 **ramp)
    whirl = sc.tdb_whirl.replace(**given(radius=args.tdb_whirl, phase_deg=args.tdb_phase),
                                 **ramp)
    initial = sc.initial
    if args.kick is not None:
        initial = initial.replace(rotor_velocity=tuple(args.kick))
    solver = sc.solver.replace(**given(t_end=args.t_end, rtol=args.rtol,
                                        max_steps=args.max_steps, frame=args.frame,
                                        scheme=args.scheme))
    return sc.replace(system=sysm, amb_force=force, tdb_whirl=whirl, initial=initial,
                      solver=solver)


def _check_simulate_outputs(args: argparse.Namespace) -> None:
    """Refuse, before the run, output paths of ``simulate`` that could not be written."""
    if args.out:
        check_output_file(args.out, "--out", NETCDF, "NetCDF")
    if args.csv:
        check_output_file(args.csv, "--csv", CSV, "CSV")
    if args.plot:
        from ..report.figures import check_figure_path

        check_figure_path(args.plot, "--plot")


def _run_simulate(args: argparse.Namespace) -> int:
    from ..engine.analysis import summary
    from ..engine.core import prepare_loudly
    from ..files.json_safe import to_json
    from ..files.machine_file import is_machine_file

    if args.scenario and is_machine_file(args.scenario):
        from .machine_simulate import run_machine_simulate

        return run_machine_simulate(args)
    if args.amb_station is not None:
        raise ParameterError("--amb-station", args.amb_station,
                             "given with a machine file only (the disk has one AMB)")
    if args.tdb_station is not None:
        raise ParameterError("--tdb-station", args.tdb_station,
                             "given with a machine file only (the disk has one TDB)")
    if args.shapes is not None:
        raise ParameterError("--shapes", args.shapes,
                             "given with a machine file only (the disk has no axial shape)")
    from ..machine.scenario_run import evaluation_kind, simulate

    _check_simulate_outputs(args)
    scenario = scenario_from_args(args)
    prepare_loudly(evaluation_kind(scenario), args.quiet)
    bar = progress_bar(args.quiet)
    with bar:
        result, stop = kept_on_interrupt(
            lambda: simulate(scenario, progress=fraction_ticker(bar)))
    _write_outputs(result, args)
    info = summary(result)
    if args.json:
        print(to_json(info))
    else:
        _print_summary(info)
    if stop is not None:
        return interrupted_exit(stop, result.t_final, args.out)
    return EXIT_OK if result.status.ok else EXIT_NUMERICAL


def _write_outputs(result, args: argparse.Namespace) -> None:
    if args.out:
        from ..files.results import save_netcdf

        save_netcdf(result, args.out)
    if args.csv:
        from ..files.results import save_csv

        save_csv(result, args.csv)
    if args.plot:
        from ..report import figures as plotting

        plotting.save(plotting.orbits(result), args.plot)


def _print_summary(info: dict) -> None:
    w = info["rotating_frame_final"]
    print(f"status: {info['status_message']}")
    print(f"contact episodes: {info['contact_episodes']}, "
          f"in contact at the end: {yes_no(info['in_contact_at_end'])}")
    mean = info["mean_contact_force_last_10_revs_N"]
    print("mean contact force, last 10 revolutions: "
          + ("none (the run stopped early)" if mean is None else f"{mean:.1f} N"))
    print(f"final rotating-frame position: u = {w['u_mm']:.4f} mm, v = {w['v_mm']:.4f} mm "
          f"(radius {w['radius_mm']:.4f} mm, angle {w['angle_deg']:.1f} deg)")
    print(f"steps: {info['steps']} in {info['wall_time_s'] * 1e3:.0f} ms")


def _error(text: str) -> None:
    """The one line of an error on stderr, however long or multi-line ``text`` is."""
    text = one_line(text)
    if len(text) > 1000:
        text = text[:970] + f"... ({len(text) - 970} characters cut)"
    print(f"ambcontact: error: {text}", file=sys.stderr)


def _run_paper(args: argparse.Namespace) -> int:
    from ..report.paper import run_paper

    return run_paper(args.out, quiet=args.quiet)


def _run_command(args: argparse.Namespace) -> int:
    """Run the command ``args`` names; its exit code."""
    if getattr(args, "verbose", False):
        import logging

        logging.basicConfig(level=logging.INFO, format="ambcontact: %(message)s",
                            stream=sys.stderr)
    return _function(args.command, "run")(args)


def _computation_errors() -> tuple[type[Exception], ...]:
    """The errors of a computation far outside any physical range; numpy's only when numpy was
    imported (a command that never imported it cannot raise it)."""
    numpy = sys.modules.get("numpy")
    return (ArithmeticError, *((numpy.linalg.LinAlgError,) if numpy is not None else ()))


def _silence_stdout() -> None:
    """Point standard output at /dev/null: what is still buffered for a closed pipe would
    otherwise fail again, as a traceback, when Python flushes it at exit."""
    import os

    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        os.close(devnull)
    except (OSError, ValueError):  # standard output is no file (a test's capture)
        pass


def stop_behind(err: BaseException) -> KeyboardInterrupt | None:
    """The Ctrl-C or SIGTERM that ``err`` was raised from, if any (its causes and contexts).

    >>> from ambcontact.cli.signals import Terminated
    >>> try:
    ...     try:
    ...         raise Terminated()
    ...     except Terminated as stop:
    ...         raise ImportError("initialization failed") from stop
    ... except ImportError as err:
    ...     type(stop_behind(err)).__name__, stop_behind(ImportError("other"))
    ('Terminated', None)
    """
    seen = set()
    while err is not None and id(err) not in seen:
        if isinstance(err, KeyboardInterrupt):
            return err
        seen.add(id(err))
        err = err.__cause__ or err.__context__
    return None


def _stopped(stop: KeyboardInterrupt) -> int:
    """Say that Ctrl-C or SIGTERM stopped the command (and what it kept); the exit code."""
    if isinstance(stop, Interrupted) and isinstance(stop.cause, KeyboardInterrupt):
        stop = stop.cause  # a run that kept what it computed: the signal that stopped it
    word, code = stop_message(stop)
    detail = f"; {stop.args[0]}" if stop.args else ""
    print(f"ambcontact: {word}{detail}", file=sys.stderr)
    return code


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``ambcontact`` console script.

    SIGTERM is handled as Ctrl-C is (:mod:`.signals`): exit code 143 and
    ``ambcontact: terminated``, 130 and ``ambcontact: interrupted`` for Ctrl-C.
    Python warnings print as one line each (:func:`.options.one_line_warnings`).
    """
    with handled_signals(), one_line_warnings():
        try:
            argv = sys.argv[1:] if argv is None else list(argv)
            return _run_command(build_parser(_command_of(argv)).parse_args(argv))
        except (ParameterError, AmbContactError) as err:
            _error(str(err))
            return EXIT_BAD_INPUT
        except BrokenPipeError:  # the reader left (``ambcontact modes | head``): no error
            _silence_stdout()
            return EXIT_BROKEN_PIPE
        except OSError as err:
            _error(f"{err.strerror or err}: {err.filename or ''}".rstrip(": "))
            return EXIT_BAD_INPUT
        except _computation_errors() as err:  # last line of defence
            _error(f"the computation failed ({err}): an input is far outside any physical "
                   "range (check the magnitudes of the machine's masses, speeds, stiffnesses "
                   "and unbalances)")
            return EXIT_BAD_INPUT
        except RecursionError:  # last line of defence: input nested beyond what Python parses
            _error("the input is nested too deeply")
            return EXIT_BAD_INPUT
        except MemoryError:  # last line of defence: a request larger than this machine
            _error("not enough memory for this request; make the run or study smaller")
            return EXIT_BAD_INPUT
        except KeyboardInterrupt as stop:  # Ctrl-C, or SIGTERM (signals.Terminated)
            return _stopped(stop)
        except ImportError as err:
            # a stop while an extension module initialised comes out as its ImportError
            stop = stop_behind(err)
            if stop is None:
                raise
            return _stopped(stop)
