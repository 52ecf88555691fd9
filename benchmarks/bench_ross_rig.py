"""Time a rub on ROSS's AMB rig, reduced: compiled engine vs solve_ivp LSODA, and full order.

The machine is the shipped ``ross-rig`` (``presets.machine("ross-rig")``: ROSS's
``rotor_amb_example()`` shaft, 53 nodes, 212 coordinates; AMBs ``amb12`` and ``amb43``,
TDBs ``tdb15`` and ``tdb41`` next to them with 0.5 mm clearance, resilient 0.1 kg rings
on 1.25e7 N/m mounts, linear contact 2e8 N/m, friction 0.1; 400 rad/s), with three
changes (:func:`benchmark_case`):

- its G 2.5 unbalance replaced by one large unbalance at the ``tdb15`` plane,
  ``Unbalance(position=0.1804, magnitude=4e-3)`` (640 N at 400 rad/s): its contact-free
  orbit there is 3.1 times the clearance, at ``tdb41`` 0.4 times (the closed-loop
  receptances, theory/machine_rub.py);
- contact damping 2e3 N s/m at both TDBs (the preset has none; a damping ratio of
  0.22 for the ring on the contact stiffness);
- the AMBs' control current limit raised from 10 A to 1e3 A, so that the bearings stay
  linear and the rub is the run's only nonlinearity (as ``bench_machine.py``).

It lands at ``tdb15`` at 2.5 ms, bounces four times and from 19 ms rubs without a
break to the end, near 830 N, while ``tdb41`` stays 0.75 of its clearance clear
(``case_check`` in the results checks this on the converged run).

The rotor is reduced (:meth:`ambcontact.machine.reduction.ReducedRotor.for_machine`) to
``--modes`` elastic free-free modes (default 16, the most the project's target allows) and the
inertia-relief static corrections at the 4 station planes: 4 rigid-body, 32 modal and 8
static coordinates against the full 212.

Method (as ``benchmarks/bench_machine.py``, whose reference solver and accuracy measure
are reused): the engine and solve_ivp's LSODA get the same ``rtol``, the same ``atol``
vector and the same largest step (:func:`ambcontact.machine.packing.pack_machine`), the
same reduced matrices; LSODA runs
:func:`ambcontact.crosscheck.machine_reference.reference_machine_rhs` (plain numpy; the
script first checks it equal to the compiled kernel's right-hand side at a state in
contact, to 1e-12 of the largest rate) segment by segment with contact onset and loss at
each TDB plane as terminal events, in the engine's rotating frame (turning the
``layout.turned`` states as the engine does) and in the fixed
frame; it is tightened or loosened until its error is within a factor 10 of the
engine's. The converged solution is the engine's
on the same reduced machine at rtol 1e-12 in the fixed frame (checked against 1e-11 and
the rotating frame), sampled 64 times a revolution; errors are the largest error of the
rotor centre at either TDB plane or of either ring's centre over the samples, over the
clearance. The full-order machine runs on the engine beside it (same rtol, rotating
frame), timed, and its orbits give the reduction's own error.

The largest step. ``packing.step_frequency`` bounds the step by the closed-loop modes
up to three times the top speed (3600 rad/s here: the second bending pair at 2.5e3
rad/s, so 0.30 ms), not by the static corrections' pseudo-frequencies (3.2e5 rad/s with
16 modes kept) nor the full shaft's highest mode (1.4e6 rad/s), which would have made
it 2.5 us and 0.56 us. Those fast modes still bound an explicit method's step by its
stability: the engine's mean step is reported beside the largest.

Timing: the engine's time is the median of ``--repeats`` calls of
:func:`~ambcontact.machine.simulate_machine` after one warm-up (the whole call, and the
integrator alone beside it); each solve_ivp run and the full-order run are timed once.

Measured (2 shared cores, 0.5 s, 16 modes; ``results/bench_ross_rig.json``, one run on
2026-12-20): the engine 1.71 s a call in the fixed frame, 1.76 s rotating (27605
steps, mean 18 us against the 299 us largest: the static corrections' 3.2e5 rad/s
bound the explicit step), trajectory error 4.0e-6 c_r; LSODA at equal accuracy (rtol
1e-9, error 6.5e-6) 288 s in the fixed frame (801k evaluations, never stiff: no
Jacobian) and 345 s in the rotating frame, so **164x** against the faster (target
100x); the full order on the engine 181 s (128453 steps, mean 3.9 us: the shaft's
1.4e6 rad/s mode), 103x the reduced machine, which it matches to 4.6e-5 c_r at the TDB
planes. The run of 2026-12-15 gave 68.6x (engine 1.59 s, LSODA 109 s); since then a
reduced rotor's mass is the identity and its stiffness diagonal, and the kernel
multiplies only their diagonals (``docs/design.md#reduction-for-contact``). The host's
speed varied by 2x between those days and by 1.3x within this run, so only same-run
ratios compare.

Run ``python benchmarks/bench_ross_rig.py`` (``--quick`` for a 0.1 s smoke run).
Results go to ``benchmarks/results/bench_ross_rig.json`` (``bench_ross_rig_quick.json``
with ``--quick``).
"""

from __future__ import annotations

import argparse
import json
import math
import os
import platform
import statistics
import sys
import time
from pathlib import Path

import numba
import numpy as np
import scipy

from ambcontact.crosscheck.machine_reference import reference_machine_rhs
from ambcontact.engine.model import Solver
from ambcontact.machine import Machine, MachineRun, Unbalance, simulate_machine
from ambcontact.machine.packing import fastest_frequency, pack_machine, step_frequency
from ambcontact.machine.reduction import ReducedRotor, reduction_error
from ambcontact.physics.rhs import evaluate_machine
from ambcontact.presets import machine as preset_machine
from ambcontact.theory.machine_rub import unbalance_response
from bench_machine import Accuracy, _episodes, _jsonable, solve_machine_reference

TARGETS = {"vs_lsoda": 100.0}
ACCURACY_FACTOR = 10.0
RESULTS = Path(__file__).resolve().parent / "results" / "bench_ross_rig.json"
UNBALANCE_MAGNITUDE = 4e-3
CONTACT_DAMPING = 2e3
CURRENT_LIMIT = 1e3
RUBBING, FREE = "tdb15", "tdb41"
#: The rub must be unbroken from this time on (s): the landing's first bounces end by 19 ms.
SETTLED_BY = 0.05


def benchmark_case() -> Machine:
    """The full-order ``ross-rig`` machine with the changes of the module docstring.

    >>> case = benchmark_case()
    >>> len(case.rotor.dofs), case.unbalances[0].position
    (212, 0.1804)
    """
    m = preset_machine("ross-rig")
    plane = m.tdbs[0].position
    return m.replace(ambs=tuple(a.replace(current_limit=CURRENT_LIMIT) for a in m.ambs),
                     tdbs=tuple(t.replace(contact_damping=CONTACT_DAMPING) for t in m.tdbs),
                     unbalances=(Unbalance(position=plane, magnitude=UNBALANCE_MAGNITUDE),))


def case_check(case: Machine, result) -> dict:
    """Whether ``result`` rubs at ``tdb15`` without a break from :data:`SETTLED_BY` to the end
    and never touches ``tdb41``."""
    rub, free = result.tdb(RUBBING), result.tdb(FREE)
    last = result.last_revolutions(10)
    final = rub.episodes[-1] if rub.episodes else None
    return dict(
        rubbing_plane=RUBBING, free_plane=FREE, episodes=_episodes(result),
        rub_onset_s=rub.episodes[0].start if rub.episodes else None,
        last_episode_start_s=final.start if final else None,
        rub_persistent=bool(final and final.end is None and final.start < SETTLED_BY),
        free_plane_free=not free.episodes,
        contact_free_orbit_over_cr={t.name: abs(unbalance_response(case, t.position))
                                    / t.clearance for t in case.tdbs},
        normal_force_last_10_revs_N=[float(np.min(rub.normal_force[last])),
                                     float(np.max(rub.normal_force[last]))],
        free_plane_largest_penetration_over_cr=float(np.max(free.penetration)
                                                     / case.tdbs[1].clearance))


def check_reference(case: Machine, run: MachineRun) -> float:
    """Largest difference of the reference RHS from the compiled kernel's, over the largest rate.

    At the initial state moved into contact at the first TDB plane (both frames alike: the
    fixed-frame right-hand sides are compared at ``t = 1 ms``).
    """
    packed = pack_machine(case, run)
    n = packed.layout.n_coordinates
    y = packed.y0.copy()
    b = case.rotor.displacement_map(case.tdbs[0].position)
    y[:n] += np.linalg.lstsq(b, np.array([1.2, 0.2]) * case.tdbs[0].clearance, rcond=None)[0]
    y[n:2 * n] += 0.01 * case.speed * y[:n]
    t = 1e-3
    ours = np.zeros_like(y)
    p, ip, mat, scratch = packed.model(packed.p.copy())
    evaluate_machine(t, math.cos(case.speed * t), math.sin(case.speed * t), y, p, ip, mat,
                     scratch, ours, np.zeros(2 * len(case.tdbs)))
    theirs = reference_machine_rhs(case, run)(t, y)
    return float(np.max(np.abs(ours - theirs)) / np.max(np.abs(theirs)))


class _WallTimeExceeded(Exception):
    """Raised inside the right-hand side when the wall-time cap is reached."""


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="0.1 s run for smoke testing")
    parser.add_argument("--modes", type=int, default=16,
                        help="elastic free-free modes kept (default 16)")
    parser.add_argument("--repeats", type=int, default=None,
                        help="engine timing repeats (default 15, 5 with --quick)")
    parser.add_argument("--cap", type=float, default=900.0,
                        help="wall-time cap of each solve_ivp method and its retries (s)")
    parser.add_argument("--no-full", action="store_true", help="skip the full-order run")
    parser.add_argument("--output", type=Path, default=None,
                        help=f"results file (default {RESULTS.name}, "
                             "bench_ross_rig_quick.json with --quick)")
    args = parser.parse_args(argv)
    if args.output is None:
        args.output = RESULTS.with_name("bench_ross_rig_quick.json") if args.quick else RESULTS

    full = benchmark_case()
    case = ReducedRotor.for_machine(full, modes=args.modes)
    t_end = 0.1 if args.quick else 0.5
    rtol = 1e-8
    base_run = MachineRun(solver=Solver(t_end=t_end, rtol=rtol, frame="rotating"))
    repeats = args.repeats or (5 if args.quick else 15)

    def with_solver(**changes) -> MachineRun:
        return base_run.replace(solver=base_run.solver.replace(**changes))

    packed = pack_machine(case, base_run)
    packed_full = pack_machine(full, base_run)
    report = reduction_error(case)
    steps_info = dict(
        reduced=dict(coordinates=len(case.rotor.dofs), kept_modes=case.rotor.kept_modes,
                     static_modes=case.rotor.static_modes,
                     highest_kept_free_free_rad_s=float(report.frequencies_full[
                         case.rotor.kept_modes - 1]) if case.rotor.kept_modes else None,
                     static_pseudo_frequencies_rad_s=report.frequencies_reduced[
                         case.rotor.kept_modes:].tolist(),
                     fastest_closed_loop_rad_s=fastest_frequency(case),
                     step_frequency_rad_s=step_frequency(case), max_step_s=packed.max_step,
                     max_step_if_fastest_s=2 * math.pi / fastest_frequency(case) / 8),
        full=dict(coordinates=len(full.rotor.dofs),
                  fastest_closed_loop_rad_s=fastest_frequency(full),
                  step_frequency_rad_s=step_frequency(full), max_step_s=packed_full.max_step,
                  max_step_if_fastest_s=2 * math.pi / fastest_frequency(full) / 8))
    accuracy = Accuracy(case, packed, rtol)
    reference_error = check_reference(case, base_run)
    print(f"the reference RHS against the compiled kernel's at a state in contact: "
          f"{reference_error:.1e} of the largest rate")
    if reference_error > 1e-12:
        print("REFERENCE CHECK FAILED: the numpy right-hand side is not the kernel's")
        return 2
    print(f"case: ross-rig, unbalance {UNBALANCE_MAGNITUDE:g} kg m at the {RUBBING} plane, "
          f"contact damping {CONTACT_DAMPING:g} N s/m, current limit {CURRENT_LIMIT:g} A; "
          f"reduced to {case.rotor.kept_modes} modes + {case.rotor.static_modes} static "
          f"({len(case.rotor.dofs)} of {len(full.rotor.dofs)} coordinates); t_end = {t_end} s, "
          f"rtol = {rtol:g}, {packed.layout.size} states")
    r, f = steps_info["reduced"], steps_info["full"]
    print(f"largest step: reduced {r['max_step_s'] * 1e6:.1f} us (modes up to "
          f"{r['step_frequency_rad_s']:.0f} rad/s; the fastest closed-loop mode, "
          f"{r['fastest_closed_loop_rad_s']:.3g} rad/s, a static correction's, would give "
          f"{r['max_step_if_fastest_s'] * 1e6:.2f} us); full order {f['max_step_s'] * 1e6:.1f} "
          f"us (its fastest mode {f['fastest_closed_loop_rad_s']:.3g} rad/s: "
          f"{f['max_step_if_fastest_s'] * 1e6:.2f} us)")

    fine = {(frame, rt): simulate_machine(case, with_solver(rtol=rt, frame=frame))
            for frame, rt in (("fixed", 1e-12), ("fixed", 1e-11), ("rotating", 1e-12))}
    best_run = fine["fixed", 1e-12]
    truth = dict(t=best_run.t, final=best_run.final_state,
                 orbits=accuracy.orbits(best_run.states))
    checks = {key: accuracy(res.t, res.states, res.final_state, truth)
              for key, res in fine.items() if key != ("fixed", 1e-12)}
    for (frame, rt), acc in checks.items():
        print(f"converged reference (engine rtol 1e-12, fixed frame) against the engine at "
              f"rtol {rt:g}, {frame} frame: trajectory {acc['trajectory_error']:.2e} c_r")

    check = case_check(case, best_run)
    case_ok = check["rub_persistent"] and check["free_plane_free"]
    print(f"case check: {RUBBING} episodes {len(check['episodes'][RUBBING])}, the last from "
          f"{check['last_episode_start_s']:.4f} s to the end; {FREE} episodes "
          f"{check['episodes'][FREE]}; normal force over the last 10 revolutions "
          f"{check['normal_force_last_10_revs_N'][0]:.1f} to "
          f"{check['normal_force_last_10_revs_N'][1]:.1f} N; {FREE} stays "
          f"{-check['free_plane_largest_penetration_over_cr']:.2f} c_r clear: "
          + ("persistent rub at one plane only" if case_ok else "CASE CHECK FAILED"))

    rows = []

    def engine_row(frame: str) -> dict:
        run = with_solver(frame=frame)
        simulate_machine(case, run)
        walls, cores = [], []
        for _ in range(repeats):
            start = time.perf_counter()
            res = simulate_machine(case, run)
            walls.append(time.perf_counter() - start)
            cores.append(res.stats.wall_time_s)
        row = dict(method=f"engine (compiled DOP853, reduced, {frame})", frame=frame,
                   rtol=rtol, wall_s=statistics.median(walls),
                   integrator_only_s=statistics.median(cores), steps=res.stats.steps,
                   rejected_steps=res.stats.rejected_steps, nfev=res.stats.rhs_evaluations,
                   mean_step_s=t_end / res.stats.steps, events=res.stats.events,
                   success=res.status.ok, message=res.status.value,
                   **accuracy(res.t, res.states, res.final_state, truth))
        rows.append(row)
        print(f"{row['method']}: median of {repeats} runs {row['wall_s'] * 1e3:.1f} ms "
              f"(integrator alone {row['integrator_only_s'] * 1e3:.1f} ms), {row['steps']} "
              f"steps (mean {row['mean_step_s'] * 1e6:.1f} us, {row['rejected_steps']} "
              f"rejected), {row['nfev']} RHS evaluations", flush=True)
        return row

    engine, engine_fixed = engine_row("rotating"), engine_row("fixed")

    def run_lsoda(frame: str, rt: float, cap: float) -> dict:
        print(f"running solve_ivp LSODA at rtol {rt:g} on the reference RHS, {frame} frame "
              f"(cap {cap:.0f} s) ...", flush=True)
        sol = solve_machine_reference(case, with_solver(rtol=rt, frame=frame), "LSODA",
                                      truth["t"], max_wall_time=cap)
        acc = (accuracy(sol.t, sol.y, sol.y_final, truth) if sol.success
               else dict(error=None, trajectory_error=None))
        row = dict(method=f"solve_ivp LSODA (reference RHS, reduced, {frame})", frame=frame,
                   rtol=rt, wall_s=sol.wall_time_s, integrator_only_s=None, steps=None,
                   rejected_steps=None, nfev=sol.nfev, njev=sol.njev, nlu=sol.nlu,
                   events=int(sol.event_times.size), restarts=sol.n_calls,
                   success=sol.success, message=sol.message, t_final=sol.t_final, **acc)
        rows.append(row)
        print(f"    {sol.wall_time_s:.2f} s, {sol.nfev} RHS evaluations, {sol.njev} "
              f"Jacobians, trajectory error "
              + (f"{acc['trajectory_error']:.2e} c_r" if sol.success else sol.message),
              flush=True)
        return row

    def error_factor(row: dict, base: dict) -> float | None:
        if not row["success"]:
            return None
        floor = rtol * 1e-3
        return max(row["trajectory_error"], floor) / max(base["trajectory_error"], floor)

    def at_equal_accuracy(frame: str, base: dict) -> tuple[dict, dict]:
        budget = args.cap
        first = row = run_lsoda(frame, rtol, budget)
        budget -= row["wall_s"]
        rt = rtol
        while row["success"] and budget > 0:
            factor = error_factor(row, base)
            if factor > ACCURACY_FACTOR and rt > 1e-12:
                rt /= 10.0
            elif factor < 1.0 / ACCURACY_FACTOR and rt < 1e-4:
                rt *= 10.0
            else:
                break
            row = run_lsoda(frame, rt, budget)
            budget -= row["wall_s"]
        return first, row

    lsoda = {frame: at_equal_accuracy(frame, engine) for frame in ("rotating", "fixed")}
    best = min((equal for _, equal in lsoda.values()),
               key=lambda row: row["wall_s"] if row["success"] else math.inf)

    full_row = None
    if not args.no_full:
        print("running the full-order machine on the engine (rotating frame) ...", flush=True)
        simulate_machine(full, MachineRun(solver=Solver(t_end=1e-4)))
        start = time.perf_counter()
        res = simulate_machine(full, base_run)
        wall = time.perf_counter() - start
        reduction = max(float(np.max(np.abs(res.tdb(t.name).position
                                             - best_run.tdb(t.name).position)))
                        / t.clearance for t in case.tdbs)
        force = res.tdb(RUBBING).normal_force[res.last_revolutions(10)]
        full_row = dict(method="engine (compiled DOP853, full order, rotating)",
                        frame="rotating", rtol=rtol, wall_s=wall,
                        integrator_only_s=res.stats.wall_time_s, steps=res.stats.steps,
                        rejected_steps=res.stats.rejected_steps,
                        nfev=res.stats.rhs_evaluations, mean_step_s=t_end / res.stats.steps,
                        events=res.stats.events, episodes=_episodes(res),
                        success=res.status.ok, message=res.status.value,
                        reduction_error_over_cr=reduction,
                        normal_force_last_10_revs_N=[float(force.min()), float(force.max())])
        print(f"    {wall:.1f} s, {res.stats.steps} steps (mean "
              f"{full_row['mean_step_s'] * 1e6:.2f} us), {res.stats.rhs_evaluations} RHS "
              f"evaluations; the reduced orbit (converged) differs from it by {reduction:.2e} "
              f"c_r at the TDB planes", flush=True)

    print()
    print(f"{'method':50s} {'rtol':>6s} {'wall time':>11s} {'steps':>7s} {'nfev':>9s} "
          f"{'traj err/c_r':>12s}")
    for row in rows + ([full_row] if full_row else []):
        err = row.get("trajectory_error")
        wall = (f"{row['wall_s'] * 1e3:.1f} ms" if row["wall_s"] < 10
                else f"{row['wall_s']:.2f} s")
        steps = "n/a" if row["steps"] is None else str(row["steps"])
        err_s = f"{err:12.2e}" if err is not None else f"{'n/a':>12s}"
        print(f"{row['method']:50s} {row['rtol']:6.0e} {wall:>11s} {steps:>7s} "
              f"{row['nfev']:9d} {err_s}")
    print()
    comparisons = [(f"vs_lsoda_{frame}", f"LSODA, {frame} frame, rtol {eq['rtol']:g}", eq)
                   for frame, (_, eq) in lsoda.items()]
    comparisons += [(f"vs_lsoda_{frame}_same_rtol", f"LSODA, {frame} frame, same rtol", first)
                    for frame, (first, eq) in lsoda.items() if eq is not first]
    comparisons.append(("vs_lsoda", f"LSODA, faster frame ({best['frame']}), rtol "
                        f"{best['rtol']:g}", best))
    ratios, verdicts = {}, {}
    for key, label, row in comparisons:
        ratio = row["wall_s"] / engine["wall_s"]
        ratios[key] = ratio
        target = TARGETS.get(key)
        factor = error_factor(row, engine)
        same = factor is not None and 1.0 / ACCURACY_FACTOR <= factor <= ACCURACY_FACTOR
        verdicts[key] = dict(ratio=ratio, target=target, met=None if target is None
                             else ratio >= target, error_ratio=factor, equal_accuracy=same,
                             lower_bound=not row["success"])
        note = ("capped: the ratio is a lower bound" if factor is None else
                f"error ratio {factor:.2g} ({'within' if same else 'OUTSIDE'} "
                f"x{ACCURACY_FACTOR:g})")
        goal = ("" if target is None else
                f" (target >= {target:g}x: {'met' if ratio >= target else 'MISSED'})")
        print(f"engine vs {label:45s}: {ratio:7.1f}x{goal}; {note}")
    ratios["rotating_frame_gain"] = engine_fixed["wall_s"] / engine["wall_s"]
    if full_row:
        ratios["reduced_vs_full_order"] = full_row["wall_s"] / engine["wall_s"]
        print(f"engine, reduced vs full order: {ratios['reduced_vs_full_order']:.1f}x "
              f"({full_row['steps']} -> {engine['steps']} steps)")
    accuracy_ok = verdicts["vs_lsoda"]["equal_accuracy"] or verdicts["vs_lsoda"]["lower_bound"]
    if not accuracy_ok:
        print("ACCURACY CHECK FAILED: no equal-accuracy comparison with LSODA")

    out = dict(
        case=dict(machine="ross-rig (presets.machine)", unbalance=dict(
            position=case.unbalances[0].position, magnitude=UNBALANCE_MAGNITUDE),
            contact_damping=CONTACT_DAMPING, current_limit=CURRENT_LIMIT,
            modes=args.modes, speed=case.speed,
            tdbs=[dict(name=t.name, position=t.position, clearance=t.clearance,
                       ring_mass=t.ring_mass, contact_stiffness=t.contact_stiffness,
                       contact_damping=t.contact_damping,
                       friction_coefficient=t.friction_coefficient) for t in case.tdbs]),
        case_check=check, case_ok=case_ok, t_end=t_end, rtol=rtol, steps=steps_info,
        reference_rhs_vs_kernel=reference_error,
        quick=args.quick, repeats=repeats,
        converged=dict(method="engine rtol 1e-12, fixed frame, reduced",
                       checks=[dict(frame=frame, rtol=rt,
                                    trajectory_over_cr=acc["trajectory_error"])
                               for (frame, rt), acc in checks.items()]),
        accuracy_measure="largest error of the rotor centre at either TDB plane or of either "
                         "ring centre over the output samples / c_r",
        rows=[{**row, "error_pos": row["error"][0] if row.get("error") else None,
               "error_rate": row["error"][1] if row.get("error") else None}
              for row in rows],
        full_order=full_row, ratios=ratios, verdicts=verdicts,
        engine_ms=engine["wall_s"] * 1e3, targets=TARGETS, accuracy_factor=ACCURACY_FACTOR,
        accuracy_ok=accuracy_ok,
        machine=dict(platform=platform.platform(), processor=platform.processor(),
                     cpus=os.cpu_count(), python=sys.version.split()[0],
                     numpy=np.__version__, scipy=scipy.__version__, numba=numba.__version__),
        date=time.strftime("%Y-%m-%dT%H:%M:%S%z"),
    )
    for row in out["rows"]:
        row.pop("error", None)
    args.output.parent.mkdir(parents=True, exist_ok=True)
    args.output.write_text(json.dumps(out, indent=2, default=_jsonable) + "\n")
    print(f"written {args.output}")
    return 0 if accuracy_ok and case_ok else 2


if __name__ == "__main__":
    sys.exit(main())
