"""``ambcontact supervise``: one closed-loop case, or the Monte Carlo evaluation of policies.

``supervise run MACHINE.toml`` runs the supervisor around a whole machine
(:func:`ambcontact.control.machine_loop.simulate_supervised_machine`),
watching the TDB ``--watch`` and acting at ``--station``; the disk's own
options are refused with the reason (:data:`MACHINE_REFUSED`).
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

from ..errors import ParameterError
from ..files.atomic import write_text
from ..files.json_safe import to_json
from ..files.output_paths import check_output_folder
from .options import amb_of, fraction_ticker, given, progress_bar, yes_no

#: The files ``supervise run --out DIR`` and ``supervise evaluate --out DIR`` write.
RUN_FILES = ("orbits.png", "timeline.png", "results.nc", "timeline.nc", "summary.json")
#: The files ``supervise run MACHINE.toml --out DIR`` writes.
MACHINE_RUN_FILES = ("tdb_planes.png", "timeline.png", "results.nc", "timeline.nc",
                     "summary.json")
#: The disk's options a machine file cannot take: (option, attribute of the namespace, why).
MACHINE_REFUSED: tuple[tuple[str, str, str], ...] = (
    ("--case", "case", "the file is the whole machine"),
    ("--amb", "amb", "the machine's AMBs are its [[amb]] stations, each under its PID"),
    ("--unbalance", "unbalance", "the unbalances are the file's [[unbalance]] stations"),
    ("--unbalance-phase", "unbalance_phase",
     "each [[unbalance]] of the file has its own phase_deg"),
)
EVALUATE_FILES = ("campaign.nc", "campaign.png", "summary.json")


def _add_watch(parser: argparse.ArgumentParser) -> None:
    """``--watch TDB``: which plane of a machine file the sensors watch."""
    parser.add_argument("--watch", metavar="TDB",
                        help="machine files only: the TDB whose plane the sensors watch "
                             "(default the file's first)")


def add_supervise(p: argparse.ArgumentParser) -> None:
    """The subcommands of ``supervise``: ``run``, ``detector`` and ``evaluate``."""
    from ..control.policies import POLICIES
    from ..presets import PAPER_CASES

    cmds = p.add_subparsers(dest="supervise", required=True, parser_class=type(p))
    run = cmds.add_parser("run", help="one closed-loop case with plots")
    run.add_argument("machine", nargs="?", metavar="MACHINE.toml",
                     help="a machine file (ambcontact preset rigid-body; a scenario file is read "
                          "as its one-disk machine): the supervisor watches one TDB plane of the "
                          "whole machine (--watch) and acts at one station (--station)")
    run.add_argument("--case", choices=sorted(PAPER_CASES),
                     help="paper case to start from, without its inputs (default fig4)")
    run.add_argument("--amb", choices=["linear", "nonlinear"], help="AMB model")
    run.add_argument("--policy", default="amb", choices=sorted(POLICIES))
    run.add_argument("--baseline-phase", type=float, default=180.0, metavar="DEG",
                     help="phase of the baseline from the key mark (default 180)")
    run.add_argument("--unbalance", type=float, metavar="N")
    run.add_argument("--unbalance-phase", type=float, metavar="DEG",
                     help="where the unbalance sits, from the key mark")
    run.add_argument("--speed", type=float, metavar="RAD_S")
    run.add_argument("--kick", type=float, nargs=2, metavar=("VX", "VY"))
    run.add_argument("--noise", type=float, default=1e-6, metavar="M",
                     help="displacement noise, rms per axis (default 1e-6 m)")
    run.add_argument("--offset", type=float, nargs=2, default=(0.0, 0.0), metavar=("X", "Y"),
                     help="sensor offset (m)")
    run.add_argument("--sample-rate", type=float, default=5000.0, metavar="HZ")
    run.add_argument("--t-end", type=float, default=0.7, metavar="S")
    run.add_argument("--limit", type=float, metavar="N_OR_M",
                     help="largest amplitude of the action (N, or m for the TDB whirl; default "
                          "the policy's, 600 N or 0.2 mm)")
    _add_watch(run)
    run.add_argument("--station", metavar="NAME",
                     help="machine files only: the AMB that acts (default the one moving the "
                          "watched plane most), or the watched TDB for --policy tdb")
    run.add_argument("--out", metavar="DIR", help="write orbits (a machine file: every TDB "
                     "plane), timeline, results and summary")
    run.add_argument("--json", action="store_true", help="print the summary as JSON")
    run.add_argument("--quiet", action="store_true", help="no progress bar")
    det = cmds.add_parser("detector", help="detection delay and false-alarm table")
    det.add_argument("machine", nargs="?", metavar="MACHINE.toml",
                     help="a machine file (or a scenario file, read as its one-disk machine): "
                          "the detector watches one of its TDB planes (--watch); without one, "
                          "the paper's disk")
    _add_watch(det)
    det.add_argument("--revolutions", type=int, default=300,
                     help="length of each contact-free run (default 300)")
    det.add_argument("--json", action="store_true")
    ev = cmds.add_parser("evaluate", help="Monte Carlo success rates of the policies")
    ev.add_argument("machine", nargs="?", metavar="MACHINE.toml",
                    help="a machine file (or a scenario file, read as its one-disk machine): "
                         "each draw scales and turns its unbalances together, sets its speed "
                         "within 10 %% and kicks it in a random direction; without one, the "
                         "paper's Fig 4 disk")
    ev.add_argument("--draws", type=int, default=60, help="random machine states (default 60)")
    ev.add_argument("--seed", type=int, default=0)
    ev.add_argument("--policies", default=",".join(POLICIES), metavar="NAME,...",
                    help="policies to compare, separated by commas (a name given twice "
                         "counts once)")
    ev.add_argument("--noise", type=float, default=1e-6, metavar="M")
    ev.add_argument("--t-end", type=float, default=0.7, metavar="S")
    _add_watch(ev)
    ev.add_argument("--station", metavar="NAME",
                    help="machine files only: the AMB the AMB policies act at (default the one "
                         "moving the watched plane most)")
    ev.add_argument("--kick-speed", type=float, metavar="M_S",
                    help="machine files only: speed of each draw's kick (default 1.25 times "
                         "the watched clearance times the speed: the disk's 0.5 m/s)")
    ev.add_argument("--limit", type=float, metavar="N",
                    help="machine files only: largest force of the AMB policies (default "
                         "theirs, 600 N)")
    ev.add_argument("--out", default="supervise-evaluate", metavar="DIR")
    ev.add_argument("--store", metavar="DIR", help="store of finished batches (default OUT/store)")
    ev.add_argument("--resume", action="store_true")
    ev.add_argument("--workers", type=int, metavar="N")
    ev.add_argument("--scheduler", metavar="tcp://HOST:PORT")
    ev.add_argument("--batch-size", type=int, metavar="N")
    ev.add_argument("--json", action="store_true")
    ev.add_argument("--quiet", action="store_true")


def _scenario(args: argparse.Namespace):
    from ..engine.model import SynchronousAMBForce, TDBWhirl
    from ..presets import paper

    sc = paper(args.case or "fig4").replace(amb_force=SynchronousAMBForce(),
                                             tdb_whirl=TDBWhirl())
    rotor = sc.system.rotor.replace(**given(unbalance_force=args.unbalance,
                                             unbalance_phase_deg=args.unbalance_phase,
                                             speed=args.speed))
    system = sc.system.replace(rotor=rotor, amb=amb_of(args.amb, sc.system.amb))
    initial = sc.initial if args.kick is None else sc.initial.replace(
        rotor_velocity=tuple(args.kick))
    return sc.replace(system=system, initial=initial).with_solver(t_end=args.t_end)


def _policy(args: argparse.Namespace):
    from ..control import POLICIES

    limit = {} if args.limit is None else {"limit": args.limit}
    if args.limit is not None and not (math.isfinite(args.limit) and args.limit > 0.0):
        raise ParameterError("--limit", args.limit, "a finite number > 0 (N, or m)")
    if args.policy == "baseline":
        return POLICIES["baseline"](args.baseline_phase, **limit)
    return POLICIES[args.policy](**limit)


def _sensors(args: argparse.Namespace):
    from ..control import Sensors

    return Sensors(sample_rate_hz=args.sample_rate, noise_m=args.noise,
                   offset_m=tuple(args.offset))


def _run(args: argparse.Namespace) -> int:
    from ..control import simulate_supervised
    from ..control.closed_loop import check_sample_count, sample_rate_warning
    from ..files.result_set import result_set
    from ..files.results import save_dataset, save_netcdf
    from ..report import figures as plotting
    from ..report.control_figures import timeline_figure

    if args.machine:
        return _run_machine(args)
    for option, value in (("--watch", args.watch), ("--station", args.station)):
        if value is not None:
            raise ParameterError(option, value, "given with a machine file only (the disk has "
                                 "one AMB and one TDB)")
    if args.out:
        check_output_folder(args.out, "--out", RUN_FILES)
    policy = _policy(args)
    sensors = _sensors(args)
    scenario = _scenario(args)
    check_sample_count(scenario, sensors)
    slow = sample_rate_warning(scenario, sensors)
    if slow:  # the library only logs it, and logging is silent unless configured
        print(f"ambcontact: warning: {slow}", file=sys.stderr)
    with progress_bar(args.quiet, desc="closed loop") as bar:
        run = simulate_supervised(scenario, policy, sensors, progress=fraction_ticker(bar))
    info = {**run.summary, "events": [[t, text] for t, text in run.events]}
    if args.out:
        info["files"] = list(RUN_FILES)
        with result_set(args.out, RUN_FILES, "the closed loop's results") as out:
            plotting.save(plotting.orbits(run.result), out / "orbits.png")
            plotting.save(timeline_figure(run), out / "timeline.png")
            save_netcdf(run.result, out / "results.nc")
            save_dataset(run.timeline, out / "timeline.nc", "the timeline")
            write_text(out / "summary.json", to_json(info), "the summary")
    if args.json:
        print(to_json(info))
    else:
        _print_run(run.events, run.summary)
    return 0 if run.result.status.ok else 3


def _machine_and_run(args: argparse.Namespace):
    """The machine file's machine and run, with ``--speed``, ``--t-end`` and ``--kick``."""
    from ..files.machine_file import load_machine_run
    from .machine_simulate import machine_of_args

    for option, attribute, why in MACHINE_REFUSED:
        if getattr(args, attribute) is not None:
            raise ParameterError(option, getattr(args, attribute),
                                 f"left out with a machine file ({why})")
    machine, run = load_machine_run(args.machine)  # a scenario file: its one-disk machine
    machine = machine_of_args(machine, args)
    initial = run.initial
    if args.kick is not None:
        initial = initial.replace(rotor_velocity=tuple(args.kick))
    return machine, run.replace(solver=run.solver.replace(t_end=args.t_end), initial=initial)


def _run_machine(args: argparse.Namespace) -> int:
    """``supervise run MACHINE.toml``: the closed loop around a whole machine."""
    from ..control.closed_loop import sample_rate_warning
    from ..control.machine_loop import simulate_supervised_machine

    if args.out:
        check_output_folder(args.out, "--out", MACHINE_RUN_FILES)
    policy, sensors = _policy(args), _sensors(args)
    machine, machine_run = _machine_and_run(args)
    slow = sample_rate_warning(machine_run, sensors)
    if slow:
        print(f"ambcontact: warning: {slow}", file=sys.stderr)
    with progress_bar(args.quiet, desc="closed loop") as bar:
        run = simulate_supervised_machine(machine, policy, sensors, watch=args.watch,
                                          station=args.station, run=machine_run,
                                          progress=fraction_ticker(bar))
    info = {**run.summary, "events": [[t, text] for t, text in run.events]}
    if args.out:
        _write_machine_outputs(run, info, Path(args.out))
    if args.json:
        print(to_json(info))
    else:
        _print_run(run.events, run.summary,
                   f"watching {run.summary['watch']}, acting at {run.summary['station']}")
    return 0 if run.result.status.ok else 3


def _write_machine_outputs(run, info: dict, out: Path) -> None:
    """The files of :data:`MACHINE_RUN_FILES` in ``out``; their names into ``info``."""
    from types import SimpleNamespace

    from ..files.machine_results import to_dataset
    from ..files.result_set import result_set
    from ..files.results import save_dataset
    from ..report import figures as plotting
    from ..report.control_figures import timeline_figure
    from ..report.machine_figures import tdb_planes

    ds = to_dataset(run.result)
    # the timeline figure reads the watched plane's times and true contact force
    view = SimpleNamespace(result=run.plane, timeline=run.timeline, events=run.events,
                           summary=run.summary)
    info["files"] = list(MACHINE_RUN_FILES)
    with result_set(out, MACHINE_RUN_FILES, "the closed loop's results") as staging:
        plotting.save(tdb_planes(ds), staging / "tdb_planes.png")
        plotting.save(timeline_figure(view, f"closed loop at {run.plane.name}, policy "
                                            f"{run.summary['policy']}: " + (
                                                "recovered" if run.summary["recovered"]
                                                else "not recovered")),
                      staging / "timeline.png")
        save_dataset(ds, staging / "results.nc", "the results file")
        save_dataset(run.timeline, staging / "timeline.nc", "the timeline")
        write_text(staging / "summary.json", to_json(info), "the summary")


def _print_run(events, s: dict, header: str | None = None) -> None:
    if header:
        print(header)
    for t, text in events:
        print(f"{t:8.4f} s  {text}")
    print(f"recovered: {yes_no(s['recovered'])}; persistent contact detected "
          f"{1e3 * s['detection_delay_s']:.1f} ms after it began; contacts again after the "
          f"hand-back: {s['recontacts_after_handback']}")


#: ``supervise evaluate``'s options for a machine file only.
MACHINE_EVALUATE_OPTIONS = (("--watch", "watch"), ("--station", "station"),
                            ("--kick-speed", "kick_speed"), ("--limit", "limit"))


def _campaign(args: argparse.Namespace, policies: list[str]):
    """The campaign's study: of the paper's disk, or of the machine file given."""
    from ..control.campaign import campaign_study, machine_campaign_study

    if not args.machine:
        for option, attribute in MACHINE_EVALUATE_OPTIONS:
            if getattr(args, attribute) is not None:
                raise ParameterError(option, getattr(args, attribute), "given with a machine "
                                     "file only (the disk's campaign is the paper's)")
        return campaign_study(draws=args.draws, seed=args.seed, policies=policies,
                              noise_m=args.noise, t_end=args.t_end)
    from ..files.machine_file import load_machine_run
    from ..sweep.machines import MachineCase

    machine, run = load_machine_run(args.machine)  # a scenario file: its one-disk machine
    if not (math.isfinite(args.t_end) and args.t_end > 0.0):
        raise ParameterError("--t-end", args.t_end, "a finite number > 0 (s)")
    base = MachineCase(machine, run.replace(solver=run.solver.replace(t_end=args.t_end)))
    return machine_campaign_study(base, draws=args.draws, seed=args.seed, policies=policies,
                                  noise_m=args.noise, watch=args.watch, station=args.station,
                                  kick_speed=args.kick_speed, limit=args.limit)


def _evaluate(args: argparse.Namespace) -> int:
    from ..control.campaign import policy_report
    from ..files.result_set import result_set
    from ..files.results import save_dataset
    from ..report.control_figures import campaign_figure
    from ..report.figures import save
    from .sweep import run_cli_study, store_of

    if not (math.isfinite(args.noise) and args.noise >= 0.0):
        raise ParameterError("--noise", args.noise, "a finite number >= 0 (m)")
    # a policy named twice is run once: its draws must not count twice
    policies = list(dict.fromkeys(p.strip() for p in args.policies.split(",") if p.strip()))
    study = _campaign(args, policies)
    out = check_output_folder(args.out, "--out", EVALUATE_FILES)
    check_output_folder(store_of(args, out), "--store" if args.store else "--out")
    run = run_cli_study(study, args, out)
    report = policy_report(run.dataset)
    info = {"policies": report, "run": run.summary(), "draws": args.draws, "seed": args.seed,
            **({"machine": study.attrs["machine"], "watch": study.attrs["watch"]}
               if args.machine else {}),
            "files": list(EVALUATE_FILES)}
    with result_set(out, EVALUATE_FILES, "the campaign's results") as staging:
        save_dataset(run.dataset, staging / "campaign.nc", "the campaign dataset")
        title = (f"{info['machine']}, watched at {info['watch']}: recovery policies, Monte Carlo "
                 "over unbalance, speed and kick" if args.machine else None)
        save(campaign_figure(run.dataset, report, title), staging / "campaign.png")
        write_text(staging / "summary.json", to_json(info), "the summary")
    if args.json:
        print(to_json(info))
    else:
        for name, r in report.items():
            print(f"{name}: recovered {r['recovered']} of {r['draws_with_persistent_rub']} "
                  f"draws in persistent rub ({100 * r['success_rate']:.0f}%), median "
                  f"{1e3 * r['time_to_recover_s_median']:.0f} ms, re-contacts "
                  f"{r['recontacts_after_handback']}, withdrawals {r['withdrawals']}")
        print(f"wrote {out}/: " + ", ".join(info["files"]))
    return 0


def _detector(args: argparse.Namespace) -> int:
    from ..control.rates import machine_report, report

    if args.revolutions < 10:
        raise ParameterError("--revolutions", args.revolutions, "a whole number >= 10")
    if args.machine:
        from ..files.machine_file import load_machine_run

        machine, run = load_machine_run(args.machine)  # a scenario file: its one-disk machine
        info = machine_report(machine, run, args.watch, revolutions=args.revolutions)
    elif args.watch is not None:
        raise ParameterError("--watch", args.watch, "given with a machine file only (the disk "
                             "has one TDB)")
    else:
        info = report(revolutions=args.revolutions)
    if args.json:
        print(to_json(info))
        return 0
    _print_detector(info)
    return 0


def _print_detector(info: dict) -> None:
    """The detector's report as text: a line per rub, a row per contact-free run."""
    if "watch" in info:
        print(f"watching {info['watch']}")
    for case, d in info["detection"].items():
        if d["detection_delay_ms"] is None:
            print(f"{case}: no persistent contact in its run (nothing to detect)")
            continue
        print(f"{case}: persistent contact declared {d['detection_delay_ms']:.1f} ms "
              f"({d['detection_delay_revs']:.1f} revolutions) after the rub began")
    print("orbit (mm)  noise (um)  false onsets / 1000 revs  false persistent")
    for row in info["false_alarms"]:
        if row["false_onsets_per_1000_revs"] is None:
            n = row["true_contacts"]
            print(f"{row['orbit_radius_mm']:9.3f}  {row['noise_um']:10.1f}  in contact for real "
                  f"({n} contact{'s' * (n != 1)} while counted)")
            continue
        print(f"{row['orbit_radius_mm']:9.3f}  {row['noise_um']:10.1f}  "
              f"{row['false_onsets_per_1000_revs']:24.1f}  {row['false_persistent']:16d}")


def run_supervise(args: argparse.Namespace) -> int:
    """Dispatch ``supervise run`` / ``evaluate`` / ``detector``."""
    return {"run": _run, "evaluate": _evaluate, "detector": _detector}[args.supervise](args)
