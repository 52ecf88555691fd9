"""``ambcontact sweep``: the built-in studies and custom study files on the command line.

Every study writes to ``--out DIR``: the dataset (``STUDY.nc``), its figure
(``STUDY.png``), ``summary.json``, and the store of finished batches
(``DIR/store`` unless ``--store`` says otherwise), from which an
interrupted study continues with ``--resume``.

A study file whose ``[base]`` names a machine file runs a machine study
(:mod:`ambcontact.sweep.machines`): the same files, its outcomes per TDB
plane, and a summary that counts the cases in persistent rub (at any
plane and at each).

A study is sized from its axis lengths before anything is built
(:mod:`ambcontact.sweep.limits`): past a limit (cases, memory, batches,
disk) it is refused with exit code 2 and its size. Notes (fewer workers
than asked for, the size of a large study, a wait for a Dask worker) go
to stderr as ``ambcontact: note: ...``.
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path
from typing import TYPE_CHECKING

from ..errors import ParameterError

if TYPE_CHECKING:  # the sweep layer loads xarray only when a study runs
    import xarray as xr

STUDIES = ("recovery", "tdb-recovery", "basin", "bistability", "custom")
# the sweep layer is imported only when a study runs (it loads xarray); these restate its
# defaults for --help (sweep.executors CONNECT_TIMEOUT, WORKER_TIMEOUT; sweep.limits
# MAX_BATCH_SIZE, MAX_CASES), and tests/system/test_faults_sweep.py checks that they agree
_HELP_DEFAULTS = {"connect_s": 20.0, "worker_s": 60.0, "batch": 10_000, "cases": 1_000_000}


def _range(text: str) -> tuple[float, float, int]:
    """``START:STOP:NUM`` as numbers."""
    try:
        start, stop, num = text.split(":")
        return float(start), float(stop), int(num)
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"expected START:STOP:NUM, e.g. 0:600:64; got {text!r}") from None


def _common(p) -> None:
    p.add_argument("--out", default=None, metavar="DIR",
                   help="output folder (default: sweep-STUDY)")
    p.add_argument("--store", metavar="DIR", help="store of finished batches (default: OUT/store)")
    p.add_argument("--resume", action="store_true",
                   help="continue the study in the store; compute only missing cases")
    p.add_argument("--workers", type=int, metavar="N",
                   help="local worker processes (default: every core)")
    p.add_argument("--scheduler", metavar="tcp://HOST:PORT",
                   help="run on this Dask distributed scheduler instead")
    p.add_argument("--scheduler-timeout", type=float, metavar="S",
                   help="seconds to wait for the Dask scheduler and for a worker (default "
                        f"{_HELP_DEFAULTS['connect_s']:g} and {_HELP_DEFAULTS['worker_s']:g})")
    p.add_argument("--batch-size", type=int, metavar="N",
                   help=f"cases per task (at most {_HELP_DEFAULTS['batch']:,})")
    p.add_argument("--max-cases", type=int, metavar="N",
                   help=f"largest study allowed (default {_HELP_DEFAULTS['cases']:,} cases)")
    p.add_argument("--n", type=int, metavar="N", help="points per axis (default 32; 24 for "
                   "bistability)")
    p.add_argument("--t-end", type=float, metavar="S", help="simulated time per case")
    p.add_argument("--json", action="store_true", help="print the summary as JSON")
    p.add_argument("--quiet", action="store_true", help="no progress bar")


def add_sweep(p: argparse.ArgumentParser) -> None:
    """The studies of ``sweep``, each a subcommand."""
    studies = p.add_subparsers(dest="study", required=True, parser_class=type(p))
    rec = studies.add_parser("recovery", help="AMB force amplitude x phase from the Fig 4 rub")
    rec.add_argument("--amplitudes", type=_range, metavar="START:STOP:NUM",
                     help="AMB force amplitudes in N, e.g. 0:600:64")
    rec.add_argument("--phases", type=int, metavar="NUM",
                     help="phases from the key mark over 0-360 deg")
    tdb = studies.add_parser("tdb-recovery", help="TDB whirl radius x phase from the Fig 4 rub")
    tdb.add_argument("--radii", type=_range, metavar="START:STOP:NUM",
                     help="TDB whirl radii in m, e.g. 0:2e-4:32")
    tdb.add_argument("--phases", type=int, metavar="NUM",
                     help="phases from the key mark over 0-360 deg")
    bas = studies.add_parser("basin", help="initial kick speed x direction: which starts rub")
    bas.add_argument("--kick-speeds", type=_range, metavar="START:STOP:NUM",
                     help="initial kick speeds in m/s, e.g. 0:0.6:32")
    bas.add_argument("--directions", type=int, metavar="NUM", help="directions over 360 deg")
    bis = studies.add_parser("bistability", help="speed x unbalance against the closed form")
    bis.add_argument("--speeds", type=_range, metavar="START:STOP:NUM",
                     help="spin speeds in rad/s, e.g. 600:1400:24")
    bis.add_argument("--unbalances", type=_range, metavar="START:STOP:NUM",
                     help="unbalance forces in N, e.g. 50:1500:24")
    cus = studies.add_parser("custom", help="any parameter grid from a study file")
    cus.add_argument("--config", required=True, metavar="FILE.toml", help="the study file")
    for parser in (rec, tdb, bas, bis, cus):
        _common(parser)


def _linspace(spec: tuple[float, float, int] | None):
    import numpy as np

    if spec is None:
        return None
    start, stop, num = spec
    if num < 1:
        raise ParameterError("NUM", num, "a whole number >= 1")
    return np.linspace(start, stop, num)


def _circle(num: int | None, start: float):
    from ..sweep.builtin import full_circle

    if num is None:
        return None
    if num < 1:
        raise ParameterError("--phases", num, "a whole number >= 1")
    return full_circle(num, start)


def limits_of(args: argparse.Namespace):
    """The :class:`~ambcontact.sweep.limits.Limits` of a study: the defaults, ``--max-cases``."""
    from ..sweep.limits import Limits

    max_cases = getattr(args, "max_cases", None)
    if max_cases is None:
        return Limits()
    if max_cases < 1:
        raise ParameterError("--max-cases", max_cases, "a whole number >= 1")
    return Limits(max_cases=max_cases)


def _axis_lengths(args: argparse.Namespace) -> list[int]:
    """The axis lengths of a built-in study, from the options alone (nothing is made)."""
    import inspect

    from ..sweep import builtin

    default = inspect.signature(builtin.BUILTIN[args.study]).parameters["n"].default
    n = default if args.n is None else args.n

    def num(spec: tuple[float, float, int] | None) -> int:
        return n if spec is None else spec[2]

    def count(value: int | None) -> int:
        return n if value is None else value

    if args.study == "recovery":
        return [num(args.amplitudes), count(args.phases)]
    if args.study == "tdb-recovery":
        return [num(args.radii), count(args.phases)]
    if args.study == "basin":
        return [num(args.kick_speeds), count(args.directions)]
    return [num(args.speeds), num(args.unbalances), len(builtin.STARTS)]


def build_study(args: argparse.Namespace):
    """The study the options describe (its size checked before its axes are made)."""
    from ..sweep import builtin
    from ..sweep.config import load_study
    from ..sweep.limits import check_cases

    size = {} if args.n is None else {"n": args.n}
    if args.n is not None and args.n < 1:
        raise ParameterError("--n", args.n, "a whole number >= 1")
    limits = limits_of(args)
    if args.study != "custom":
        lengths = _axis_lengths(args)
        if min(lengths) >= 1:  # smaller ones are refused below, each by its option
            check_cases(math.prod(lengths), limits, lengths)
    if args.study == "custom":
        study = load_study(args.config, limits)
    elif args.study == "recovery":
        study = builtin.amb_recovery(_linspace(args.amplitudes), _circle(args.phases, 0.0),
                                     **size)
    elif args.study == "tdb-recovery":
        study = builtin.tdb_recovery(_linspace(args.radii), _circle(args.phases, 0.0), **size)
    elif args.study == "basin":
        study = builtin.basin(_linspace(args.kick_speeds), _circle(args.directions, -180.0),
                              **size)
    else:
        study = builtin.bistability(_linspace(args.speeds), _linspace(args.unbalances), **size)
    if args.t_end is not None:
        from dataclasses import replace

        study = replace(study, base=study.base.with_solver(t_end=args.t_end))
    return study


def _progress(quiet: bool, name: str):
    from tqdm import tqdm

    # no monitor thread: worker processes are forked from this one, best with no threads
    tqdm.monitor_interval = 0
    bar = tqdm(total=1, desc=name, unit="case", disable=True if quiet else None,
               file=sys.stderr, dynamic_ncols=True, smoothing=0.05)

    def tick(done: int, total: int) -> None:
        if bar.total != total:
            bar.total = total
            bar.n = bar.last_print_n = done  # cases from the store do not count in the rate
            bar.start_t = bar._time()
            bar.refresh()
        else:
            bar.update(done - bar.n)

    return bar, tick


def _comparison(study_name: str, ds) -> dict | None:
    from ..sweep import compare

    if "base_machine" in ds.attrs:  # the closed forms are the disk's
        return None
    if study_name.startswith("recovery"):
        return {f: compare.recovery_agreement(ds, f) for f in ("hardware", "paper")}
    if study_name == "bistability":
        return {f: compare.bistability_agreement(ds, f) for f in ("hardware", "paper")}
    return None


def store_of(args: argparse.Namespace, out: Path) -> Path:
    """The store folder: ``--store``, else ``OUT/store``."""
    return Path(args.store) if args.store else out / "store"


def note(text: str) -> None:
    """One line on stderr, ``ambcontact: note: ...`` (above the progress bar, if any)."""
    from tqdm import tqdm

    tqdm.write(f"ambcontact: note: {text}", file=sys.stderr)


#: The loggers of distributed and of its event loop's library, tornado.
_DASK_LOGGERS = ("distributed", "tornado")


def quiet_distributed() -> None:
    """Keep distributed's own log lines (tracebacks of a lost connection) off stderr.

    What went wrong reaches the user as this command's one line. distributed
    sets the levels of its loggers (and tornado's) itself, so each is set
    here; tornado logged the traceback of a read cut by a killed scheduler.
    """
    import logging

    try:
        import distributed  # noqa: F401  (its loggers exist once it is imported)
    except ImportError:  # make_executor says what to install
        return
    for name in [*_DASK_LOGGERS, *logging.root.manager.loggerDict]:
        if name.split(".")[0] in _DASK_LOGGERS:
            logging.getLogger(name).setLevel(logging.CRITICAL)


def run_cli_study(study, args: argparse.Namespace, out: Path):
    """Run ``study`` as the options say (executor, store, limits, progress bar).

    Returns the :class:`~ambcontact.sweep.StudyRun`. Ctrl-C or SIGTERM
    passes on as the same exception, its message saying how to resume.
    """
    from ..sweep import make_executor, run_study
    from ..sweep.executors import ExecutorError

    store = store_of(args, out)
    if args.scheduler is not None:
        quiet_distributed()
    executor = make_executor(args.workers, args.scheduler,
                             getattr(args, "scheduler_timeout", None), note)
    bar, tick = _progress(args.quiet, study.name)
    try:
        with bar:
            return run_study(study, store=str(store), resume=args.resume, executor=executor,
                             batch_size=args.batch_size, progress=None if bar.disable else tick,
                             limits=limits_of(args), notify=note)
    except ExecutorError as exc:  # the cluster was lost during the study
        raise ExecutorError(f"{exc}; finished batches are kept in {store}: run the same "
                            "command with --resume to compute only the rest") from None
    except KeyboardInterrupt as stop:  # Ctrl-C or SIGTERM: main says which, and this
        raise type(stop)(f"finished batches are kept in {store}: run the same command with "
                         "--resume to compute only the rest") from None
    finally:
        close = getattr(executor, "close", None)
        if close is not None:
            close()


def out_files(study_name: str) -> list[str]:
    """The files a study writes in its ``--out`` folder (:func:`run_sweep`)."""
    return [f"{study_name}.nc", f"{study_name}.png", "summary.json"]


def check_outputs(args: argparse.Namespace, out: Path, files: list[str]) -> None:
    """Refuse, before the study, an ``--out`` folder or a store that could not be written."""
    from ..files.output_paths import check_output_folder

    check_output_folder(out, "--out", files)
    check_output_folder(store_of(args, out), "--store" if args.store else "--out")


def run_sweep(args: argparse.Namespace) -> int:
    """Run the study, write its files (all of them, or none), print the summary."""
    from ..files.atomic import write_text
    from ..files.json_safe import to_json
    from ..files.result_set import result_set
    from ..report.figures import save
    from ..report.sweep_figures import figure_for
    from ..sweep.store import write_netcdf

    study = build_study(args)
    out = Path(args.out or f"sweep-{args.study}")
    files = out_files(study.name)
    check_outputs(args, out, files)
    run = run_cli_study(study, args, out)
    ds = run.dataset
    info = run.summary()
    info["files"] = files
    info["store"] = str(store_of(args, out))
    info["closed_form_agreement"] = _comparison(study.name, ds)
    with result_set(out, files, "the study's results") as staging:
        write_netcdf(ds, staging / files[0])  # a full disk: named as such, exit 2
        save(figure_for(drawable(ds)), staging / files[1])
        write_text(staging / files[2], to_json(info) + "\n", "the summary file")
    if args.json:
        print(to_json(info))
    else:
        _print(info, out, ds.attrs.get("action"))
    return 0


def drawable(ds: xr.Dataset) -> xr.Dataset:
    """``ds`` as the study figures read it (they draw the disk's ``persistent_contact``).

    A machine study's ``persistent_rub`` (at any TDB plane) is drawn as
    ``persistent_contact``; a disk study's dataset is returned as it is.
    """
    if "persistent_contact" in ds or "persistent_rub" not in ds:
        return ds
    return ds.assign(persistent_contact=ds["persistent_rub"])


def _status_words(status: str) -> str:
    """How cases of ``status`` ended, in words (a run's own status says it as a single run)."""
    from ..engine.result import Status
    from ..sweep.outcomes import STATUS_ERROR, STATUS_INVALID, STATUS_LOST

    words = {STATUS_INVALID: "refused by the model (parameters out of range)",
             STATUS_ERROR: "failed with an error", STATUS_LOST: "lost with their worker"}
    if status in words:
        return words[status]
    try:
        return Status[status.upper()].value
    except KeyError:
        return status


def _contact_line(info: dict, action: str | None) -> str:
    """How many cases end in a rub (and, in a study with an action, how many the action ended)."""
    if "persistent_rub" not in info:
        line = f"in contact at the end (a persistent rub): {info['persistent_contact']}"
        if action:
            line += f"; rub ended by the {action}: {info['recovered']}"
        return line
    planes = ", ".join(f"{k} {v}" for k, v in info["persistent_rub_by_tdb"].items())
    return f"in a persistent rub at the end: {info['persistent_rub']} (by TDB: {planes})"


def _print(info: dict, out: Path, action: str | None = None) -> None:
    """The summary of a study in plain words (``action``: the study's, if it has one)."""
    workers = f"{info['workers']} worker{'s' if info['workers'] != 1 else ''}"
    print(f"{info['study']}: {info['cases']} cases ({info['computed_cases']} computed, "
          f"{info['reused_cases']} from the store) in {info['wall_time_s']:.1f} s, "
          f"{info['cases_per_s']:.1f} cases a second on {workers} ({info['executor']})")
    ended = "; ".join(f"{count} {_status_words(status)}"
                      for status, count in info["status"].items())
    print(f"cases: {ended}")
    print(f"cases {_contact_line(info, action)}")
    for form, agree in (info["closed_form_agreement"] or {}).items():
        share = agree["agreement"]  # NaN when no case compares
        print(f"closed form ({form} form): " + (
            f"agrees with {100 * share:.1f}% of the cases" if math.isfinite(share) else
            "no case to compare (none was rubbing when the action began, or all failed)"))
    print(f"wrote {out}/: " + ", ".join(info["files"]))
