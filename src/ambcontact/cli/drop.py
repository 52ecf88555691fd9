"""``ambcontact drop [MACHINE.toml]``: the rotor dropped onto its TDBs after an AMB failure.

The machine and its run come from the machine file (or ``--preset``); its
``[failure]``, ``[gravity]`` and ``[spin]`` tables, where given, set the
drop, and the options override them. What the file leaves unset takes the
drop's defaults: every AMB fails at :data:`DEFAULT_FAIL_AT`, at once,
under gravity ``(0, -9.81)`` m/s^2 (a horizontal machine, ``y`` up), with a
free spin from the running speed. ``--out DIR`` writes :data:`OUT_FILES`.
"""

from __future__ import annotations

import argparse
import math
from typing import Any

from ..engine.model import SCHEME_NAMES
from ..errors import ParameterError
from ..files.json_safe import to_json
from ..files.output_paths import check_output_folder
from ..machine import AMBFailure, Gravity, Machine, MachineRun
from .options import (
    fraction_ticker,
    given,
    interrupted_exit,
    kept_on_interrupt,
    progress_bar,
    warn_sagged_rest,
)

#: The files ``drop --out DIR`` writes in ``DIR``.
OUT_FILES = ("results.nc", "summary.json", "drop.png", "whirl.png", "report.html")
#: When every AMB fails if neither the file nor ``--fail-at`` says (s): the rotor
#: levitates for this long first.
DEFAULT_FAIL_AT = 0.02
#: Gravity if neither the file nor ``--gravity`` gives one (m/s^2, fixed frame).
DEFAULT_GRAVITY = (0.0, -9.81)
#: The run's length if neither the file's [solver] table nor ``--t-end`` gives one (s).
DEFAULT_T_END = 0.5

_EXIT_OK = 0
_EXIT_NUMERICAL = 3


def add_failure_options(p: argparse.ArgumentParser, modes, mode_help: str) -> None:
    """The AMB failure's options, which ``drop`` and ``coastdown`` share: which AMBs fail,
    how (one of ``modes``), when, and the coils' decay."""
    p.add_argument("--fail", metavar="WHAT",
                   help='which AMBs fail: "all" (default), an AMB\'s name, or NAME:x / NAME:y')
    p.add_argument("--fail-mode", choices=modes, help=mode_help)
    p.add_argument("--fail-at", type=float, metavar="S",
                   help=f"failure time t_f (default {DEFAULT_FAIL_AT} s)")
    p.add_argument("--decay", type=float, metavar="S",
                   help="coil current decay time L/R after the failure (default 0: at once)")


def add_drop(p: argparse.ArgumentParser) -> None:
    """The options of the ``drop`` command."""
    from ..machine.drop import FAILURE_MODES
    from ..presets import MACHINES

    p.add_argument("machine", nargs="?", metavar="FILE.toml",
                   help="machine file (default: --preset)")
    p.add_argument("--preset", default="rigid-body", choices=sorted(MACHINES),
                   help="shipped machine, when no file is given (default rigid-body)")
    add_failure_options(p, FAILURE_MODES,
                        "what fails: the power (default), the controller (output zero; "
                        "controller-frozen: held at its value at the failure) or the sensor "
                        "(reads zero; sensor-stuck: reads its value at the failure)")
    p.add_argument("--restart-at", type=float, metavar="S",
                   help="restart the failed AMBs at S, their PID integrals reset (a "
                        "re-levitation)")
    p.add_argument("--restart-when-safe", type=float, metavar="S",
                   help="the power is back at S: the supervisor restarts the failed AMBs at "
                        "the first revolution without backward whirl at any plane")
    p.add_argument("--soft-start", type=float, metavar="S",
                   help="after the restart, ramp the AMB force in over S (default 0)")
    p.add_argument("--gravity", type=float, nargs=2, metavar=("GX", "GY"),
                   help="gravity in the fixed frame, m/s^2 (default 0 -9.81: horizontal, y up)")
    p.add_argument("--shock", type=float, nargs=2, metavar=("AX", "AY"),
                   help="a half-sine base shock of this peak acceleration (m/s^2, fixed frame; "
                        "9.81 per g)")
    p.add_argument("--shock-at", type=float, metavar="S", help="when the shock begins (s)")
    p.add_argument("--shock-duration", type=float, metavar="S",
                   help="length of the half-sine (default 0.01 s)")
    p.add_argument("--held-spin", action="store_true",
                   help="hold the spin speed (default: a free spin that friction slows)")
    p.add_argument("--drag", type=float, metavar="N_M_S",
                   help="viscous drag torque per unit speed (N m s/rad)")
    p.add_argument("--drag-law", type=float, nargs=3, metavar=("C0", "C1", "C2"),
                   help="the spin's drag torque c0 + c1 Omega + c2 Omega |Omega| (N m, "
                        "N m s/rad, N m s^2/rad^2; c0's sign smoothed over spin.drag_smoothing)"
                        "; not with --drag")
    p.add_argument("--t-end", type=float, metavar="S",
                   help=f"end time (default: the file's [solver] t_end, else {DEFAULT_T_END} s)")
    p.add_argument("--rtol", type=float, help="relative tolerance (default 1e-8)")
    p.add_argument("--scheme", choices=SCHEME_NAMES,
                   help="Runge-Kutta scheme (default auto: DOPRI5 on damped TDB contacts, "
                        "DOP853 on undamped ones)")
    p.add_argument("--out", metavar="DIR", help="write " + ", ".join(OUT_FILES) + " in DIR")
    p.add_argument("--json", action="store_true", help="print the summary as JSON")
    p.add_argument("-q", "--quiet", action="store_true", help="no progress bar")


def _machine_and_run(args: argparse.Namespace) -> tuple[Machine, MachineRun]:
    if args.machine:
        from ..files.machine_file import load_machine_run

        machine, run = load_machine_run(args.machine)
        t_end = args.t_end
    else:
        from ..presets import machine as preset

        machine, run = preset(args.preset), MachineRun()
        t_end = DEFAULT_T_END if args.t_end is None else args.t_end
    return machine, drop_run(run, args, t_end)


def drop_run(run: MachineRun, args: argparse.Namespace, t_end: float | None) -> MachineRun:
    """``run`` as a drop: the file's drop tables, the options over them, the defaults under."""
    failure = run.failure if run.failure.active else AMBFailure(stations="all",
                                                                time=DEFAULT_FAIL_AT)
    failure = failure.replace(**given(stations=args.fail, time=args.fail_at,
                                      mode=args.fail_mode,
                                      decay_time=args.decay, restart_at=args.restart_at,
                                      soft_start=args.soft_start))
    gravity = run.gravity if run.gravity.active else Gravity(acceleration=DEFAULT_GRAVITY)
    if args.gravity is not None:
        gravity = Gravity(acceleration=tuple(args.gravity))
    shock = run.shock.replace(**given(start=args.shock_at, duration=args.shock_duration))
    if args.shock is not None:
        shock = shock.replace(peak_acceleration=tuple(args.shock))
    spin = run.spin.replace(free=not args.held_spin, **given(drag=args.drag))
    law = getattr(args, "drag_law", None)
    if law is not None:
        if args.drag is not None:
            raise ParameterError("--drag-law", " ".join(f"{c:g}" for c in law),
                                 "given without --drag (its C1 is the viscous drag)")
        spin = spin.replace(drag_constant=law[0], drag=law[1], drag_quadratic=law[2])
    solver = run.solver.replace(**given(t_end=t_end, rtol=args.rtol, scheme=args.scheme))
    if failure.time >= solver.t_end:
        raise ParameterError("--fail-at", failure.time,
                             f"before the end of the run, t_end = {solver.t_end} s")
    return run.replace(solver=solver, failure=failure, gravity=gravity, shock=shock, spin=spin)


def print_drop(info: dict[str, Any], out: str | None) -> None:
    """The text summary of a drop: what failed, the spin, then each TDB plane.

    Every number the summary may leave out (None: not reached, not judged,
    a run of one sample) prints as ``n/a`` or says why.
    """
    drop = info["drop"]
    print(_inputs_line(info))
    print(f"status: {info['status_message']}")
    print(_spin_line(drop))
    for tdb in drop["tdbs"]:
        for line in _plane_lines(tdb):
            print(line)
    chosen = drop.get("supervised_restart")
    if chosen is not None:
        when = ("gave up" if chosen["restart_at_s"] is None
                else f"restarted at {chosen['restart_at_s']:.4f} s")
        print(f"supervisor: power back at {_number(chosen['available_at_s'], '{:g} s')}, "
              f"{when} ({chosen['reason']})")
    if drop["relevitation"] is not None:
        print(_relevitation_line(drop["relevitation"], info))
    wall = info["wall_time_s"]
    print(f"steps: {info['steps']} in {_number(None if wall is None else wall * 1e3, '{:.0f} ms')}")
    if out:
        print(f"wrote {', '.join(OUT_FILES)} in {out}")


def _inputs_line(info: dict[str, Any]) -> str:
    """What failed, gravity, and how the run was integrated."""
    drop = info["drop"]
    failure, g = drop["failure"], drop["gravity_m_s2"]
    which = "every AMB" if failure["stations"] == "all" else f"AMB {failure['stations']}"
    failed = ("no AMB fails" if failure["time_s"] is None else
              f"{which} fails ({failure['mode']}) at {_number(failure['time_s'], '{:g} s')}, "
              f"coil current decay time {_number(failure['decay_time_s'], '{:g} s')}")
    return (f"drop of {info['machine']}: {failed}, gravity ({_number(g[0], '{:g}')}, "
            f"{_number(g[1], '{:g}')}) m/s^2 in the fixed frame; integrated in the "
            f"{info['integration_frame']} frame by {info['integration_scheme']}")


def _spin_line(drop: dict[str, Any]) -> str:
    speed = drop["spin_speed_rad_s"]
    return (f"spin ({'free' if drop['free_spin'] else 'held'}): "
            f"{_number(speed['start'], '{:.1f} rad/s')} at the start, "
            f"{_number(speed['end'], '{:.1f} rad/s')} at the end")


def _plane_lines(tdb: dict[str, Any]) -> list[str]:
    """One TDB plane: where it started, its contacts and loads, a ball set's ratings."""
    first = tdb["first_contact_s"]
    lines = [f"{tdb['name']}: first contact "
             + ("never" if first is None else f"at {_number(first, '{:.5f} s')}")
             + f", {tdb['impacts']} impacts, peak normal force "
             f"{_number(tdb['peak_normal_force_N'], '{:.0f} N')}, max penetration "
             f"{_number(tdb['max_penetration_um'], '{:.2f} um')}, friction heat "
             f"{_number(tdb['friction_heat_J'], '{:.3g} J')}",
             f"  started {_number(tdb.get('start_over_clearance'), '{:.2f}')} of its clearance "
             f"off-centre (the levitated rest under gravity: "
             f"{_number(tdb.get('rest_over_clearance'), '{:.2f}')})"]
    if tdb["static_load_rating_N"] is not None:
        lines.append(
            f"  peak over the ball set's ratings: "
            f"{_number(tdb['peak_over_static_rating'], '{:.2f}')} C0r "
            f"({_kilo(tdb['static_load_rating_N'])}), "
            f"{_number(tdb['peak_over_dynamic_rating'], '{:.2f}')} Cr "
            f"({_kilo(tdb['dynamic_load_rating_N'])})")
        lines.append(_life_line(tdb))
    return lines


def _life_line(tdb: dict[str, Any]) -> str:
    """A ball TDB's raceway pressures against ISO 76 and its fatigue damage (ISO 281)."""
    if tdb.get("life_note"):
        return f"  life not assessed: {tdb['life_note']}"
    pressure = tdb.get("peak_contact_pressure_MPa") or {}
    return (f"  peak contact pressure {_number(pressure.get('inner'), '{:.0f}')} MPa inner, "
            f"{_number(pressure.get('outer'), '{:.0f}')} MPa outer "
            f"({_number(tdb.get('static_overload_ratio'), '{:.2f}')} of ISO 76's 4200 MPa); "
            f"damage {_number(tdb.get('damage_per_drop'), '{:.2e}')} a drop "
            f"(rainflow, Miner, ISO 281 L10), "
            f"{_number(tdb.get('drops_to_end_of_life'), '{:.3g}')} drops to end of life")


def _relevitation_line(again: dict[str, Any], info: dict[str, Any]) -> str:
    """The restart's verdict, or why there is none and how long a run would give one."""
    head = f"restart at {_number(again['restart_s'], '{:g} s')}: "
    judged = _number(again["judged_from_s"], "{:.4f} s")
    if again["success"] is not None:
        verdict = "re-levitated" if again["success"] else "NOT re-levitated"
        return (head + f"{verdict} (judged from {judged}; largest orbit then "
                f"{_number(again['max_orbit_after_um'], '{:.1f} um')})")
    end = _number(info.get("t_final_s"), "{:g} s")
    if again["judged_from_s"] is not None:
        return (head + f"not judged: the run stopped at {end} ({info['status_message']}), "
                f"before its end (it would be judged from {judged})")
    when = again.get("judgeable_from_s")
    later = ("the rotor no longer turns" if when is None else
             f"it could be judged from about {when:.4f} s on (at the last spin speed): "
             "run longer (--t-end)")
    return head + f"not judged: the run ends at {end}, too early to judge it; {later}"


def _kilo(newtons: float | None) -> str:
    return _number(None if newtons is None else newtons / 1e3, "{:.1f} kN")


def _number(value: float | None, text: str) -> str:
    """``value`` formatted by ``text``, or ``n/a`` for None or a non-finite number."""
    if value is None or not math.isfinite(value):
        return "n/a"
    return text.format(value)


def _write(result, info: dict[str, Any], out: str) -> None:
    from ..files.machine_results import save_summary_json, to_dataset
    from ..files.result_set import result_set
    from ..files.results import save_dataset
    from ..report.drop_figures import drop_overview
    from ..report.drop_report import drop_report
    from ..report.figures import save
    from ..report.html import write
    from ..report.whirl_figures import whirl_overview

    ds = to_dataset(result)
    with result_set(out, OUT_FILES, "the drop's results") as folder:  # all files, or none
        nc, summary, png, whirl, page = (folder / name for name in OUT_FILES)
        save_dataset(ds, nc, "the results file")
        save_summary_json(info, summary)
        figures = (drop_overview(ds), whirl_overview(ds))
        save(figures[0], png)
        save(figures[1], whirl)
        write(drop_report(result, info, figures), page)


def run_drop(args: argparse.Namespace) -> int:
    """``drop``: check, run with a progress bar, write, print; the exit code."""
    from ..files.machine_results import run_summary
    from ..machine import simulate_machine

    if args.out:
        check_output_folder(args.out, "--out", OUT_FILES)
    machine, run = _machine_and_run(args)
    run.check_against(machine)
    warn_sagged_rest(machine, run)
    from ..engine.core import prepare_loudly  # here: it loads the compiled engine

    prepare_loudly("machine", args.quiet)
    bar = progress_bar(args.quiet, desc="dropping")
    supervised = stop = None
    with bar:
        if args.restart_when_safe is None:
            result, stop = kept_on_interrupt(
                lambda: simulate_machine(machine, run, progress=fraction_ticker(bar)))
        else:
            from ..control.relevitation import restart_when_safe

            if args.restart_at is not None:
                raise ParameterError("--restart-at", args.restart_at,
                                     "left out with --restart-when-safe (the supervisor "
                                     "chooses the restart)")
            supervised = restart_when_safe(machine, run, args.restart_when_safe)
            result = supervised.result
    info = run_summary(result)
    if supervised is not None:
        info["drop"]["supervised_restart"] = {"available_at_s": args.restart_when_safe,
                                              "restart_at_s": supervised.restart_at,
                                              "reason": supervised.reason}
    if args.out:
        _write(result, info, args.out)
    if args.json:
        print(to_json(info))
    else:
        print_drop(info, args.out)
    if stop is not None:
        return interrupted_exit(stop, result.t_final, args.out)
    return _EXIT_OK if result.status.ok else _EXIT_NUMERICAL
