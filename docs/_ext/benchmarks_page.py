"""Write the table of the benchmarks page from ``benchmarks/results/*.json``.

At ``builder-inited`` this reads every results file the benchmark scripts
wrote and writes ``docs/generated/benchmarks_table.md`` (the folder is not
kept in git), which ``docs/benchmarks.md`` includes. One row a figure:
what was measured, its value, the same run's baseline, its date and the
machine it ran on, and the command that made it.

The results files come in several shapes, one per script, and they have
grown over time, so every field is optional here. When a file does not
record something (most record no command, several no date, none the CPU
model) the table says so: a command is then inferred from the file's name
and fields and marked as inferred; a missing date is taken from git (when
the file was committed) and marked as such. A file that is not valid JSON,
or whose shape this page does not know, is listed as such; nothing here
stops the build.
"""

from __future__ import annotations

import json
import math
import re
import subprocess
from collections.abc import Callable
from pathlib import Path

from sphinx.util import logging

LOG = logging.getLogger(__name__)

HERE = Path(__file__).resolve().parent
DOCS = HERE.parent
ROOT = DOCS.parent
RESULTS = ROOT / "benchmarks" / "results"
SCRIPTS = ROOT / "benchmarks"
OUT = DOCS / "generated" / "benchmarks_table.md"

NOT_RECORDED = "not recorded"


# -- formatting ------------------------------------------------------------------


def _num(x, digits: int = 3) -> str:
    """A number to ``digits`` significant figures: ``0.157``, ``243``, ``1e-8``, ``2.3e-7``."""
    if x is None:
        return NOT_RECORDED
    if isinstance(x, bool) or not isinstance(x, (int, float)):
        return str(x)
    if not math.isfinite(x) or x == 0:
        return str(x) if x else "0"
    if 100 <= abs(x) < 1e6:
        return f"{x:.0f}"
    if abs(x) >= 1e-3 and abs(x) < 100:
        return f"{x:.{digits}g}"
    mantissa, exponent = f"{x:.{digits - 1}e}".split("e")
    mantissa = mantissa.rstrip("0").rstrip(".")
    return f"{mantissa}e{int(exponent)}"


def _seconds(s) -> str:
    if not isinstance(s, (int, float)) or isinstance(s, bool):
        return NOT_RECORDED
    if s < 1.0:
        return f"{_num(s * 1e3)} ms"
    return f"{_num(s)} s"


def _ratio(r) -> str:
    return f"{_num(r)}x" if isinstance(r, (int, float)) and not isinstance(r, bool) else "?"


def _count(n) -> str:
    if not isinstance(n, (int, float)) or isinstance(n, bool):
        return NOT_RECORDED
    n = float(n)
    if n >= 1e6:
        return f"{n / 1e6:.2f} M"
    if n >= 1e4:
        return f"{n / 1e3:.0f} k"
    return f"{n:.0f}"


def _rtols(values) -> str:
    return " ".join(_num(v) for v in values)


def _cell(text: str) -> str:
    """Text for a table cell: pipes escaped, and Markdown's marks outside code spans."""
    parts = str(text).replace("\n", " ").split("`")
    for i in range(0, len(parts), 2):  # outside the code spans
        parts[i] = re.sub(r"([*_<>\[\]])", r"\\\1", parts[i])
    return "`".join(parts).replace("|", "\\|")


def _met(verdict: dict) -> str:
    target = verdict.get("target")
    if target is None:
        return ""
    met = verdict.get("met")
    word = "met" if met else ("not met" if met is False else "not judged")
    return f" (target {_num(target)}x: {word})"


# -- what each file records ---------------------------------------------------


def _machine(data: dict) -> str:
    machine = data.get("machine")
    if not isinstance(machine, dict) and "cpu" in data:
        # the engine A/B files of 2026-12-24 and -25 kept the host at the top level
        machine = {"cpu": data["cpu"], "cpus": data.get("cores")}
    if not isinstance(machine, dict):
        return f"CPU and cores {NOT_RECORDED}"
    cpu = machine.get("processor") or machine.get("cpu") or f"CPU {NOT_RECORDED}"
    cores = machine.get("cpus")
    return f"{cpu}, {cores} cores" if cores else f"{cpu}, cores {NOT_RECORDED}"


def _git_date(path: Path) -> str | None:
    try:
        done = subprocess.run(["git", "log", "-1", "--format=%cs", "--", str(path)],
                              cwd=ROOT, capture_output=True, text=True, timeout=20,
                              check=False)
    except (OSError, subprocess.SubprocessError):
        return None
    text = done.stdout.strip()
    return text or None


def _date(data: dict, path: Path) -> str:
    date = data.get("date")
    if isinstance(date, str) and date:
        return date.split("T")[0]
    committed = _git_date(path)
    if committed:
        return f"{NOT_RECORDED} (file committed {committed})"
    return NOT_RECORDED


def _script(stem: str) -> str | None:
    """The benchmark script whose name the results file's name starts with."""
    names = sorted((p.stem for p in SCRIPTS.glob("bench_*.py")), key=len, reverse=True)
    for name in names:
        if stem == name or stem.startswith(name + "_"):
            return name
    return None


def _shipped_flexible_elements() -> int | None:
    try:
        from ambcontact import presets

        return len(presets.machine("flexible-ball").rotor.element_lengths)
    except Exception:
        return None


def _inferred_args(script: str, stem: str, data: dict) -> list[str] | None:
    """The script's arguments that would write this file, from its name and fields."""
    out = ["--out", f"benchmarks/results/{stem}.json"]
    if script in ("bench_fig4", "bench_machine", "bench_ross_rig", "bench_sweep"):
        quick = data.get("quick", stem.endswith("_quick"))
        args = ["--quick"] if quick else []
        case = data.get("case")
        if script == "bench_ross_rig" and isinstance(case, dict) and case.get("modes") not in (
                None, 16):
            args += ["--modes", str(case["modes"])]
        return args  # these write their default file
    if script == "bench_drop":
        args = ["--t-end", _num(data["t_end_s"]), "--rtol", _num(data["rtol"])]
        equal = (data.get("results") or {}).get("equal_accuracy")
        if isinstance(equal, dict):
            ladder = sorted({run["rtol"] for method in equal.values() if isinstance(method, dict)
                             for run in method.get("runs", [])}, reverse=True)
            if ladder:
                args += ["--ladder", _rtols(ladder)]
        if data.get("solve_ivp_rhs"):
            args += ["--rhs", str(data["solve_ivp_rhs"])]
        return args + out
    if script == "bench_drop_schemes":
        return ["--rtol", _rtols(r["rtol"] for r in data["results"]), "--t-end",
                _num(data["t_end_s"]), "--repeats", str(data["repeats"]), *out]
    if script == "bench_drop_stiffness":
        return ["--t-end", _num(data["t_end_s"]), "--rtol", _num(data["rtol"]), *out]
    if script == "bench_drop_study":
        return ["--cases", str(data["cases"]), "--preset", str(data["preset"]), *out]
    if script == "bench_drop_target":
        baseline = all("DOP853" in r for r in data["results"])
        return (["--rtol", _rtols(r["rtol"] for r in data["results"]), "--t-end",
                 _num(data["t_end_s"]), "--repeats", str(data["repeats"])]
                + ([] if baseline else ["--baseline", "none"]) + out)
    if script == "bench_flexible_drop":
        modes = sorted(int(k.split("_")[1]) for k in data["results"] if k.startswith("modes_"))
        args = ["--t-end", _num(data["t_end_s"]), "--rtol", _num(data["rtol"]),
                "--modes", " ".join(map(str, modes))]
        if data.get("scheme"):
            args += ["--scheme", str(data["scheme"])]
        if data.get("shaft_elements"):
            shipped = _shipped_flexible_elements()
            if shipped and data["shaft_elements"] % shipped == 0:
                args += ["--refine", str(data["shaft_elements"] // shipped)]
            else:
                args += ["--refine", f"K (for {data['shaft_elements']} elements)"]
        return args + out
    if script == "bench_cached_vs_fresh":
        return ["--rounds", str(len(data["rounds"])), "--rtol", _num(data["rtol"]),
                "--repeats", str(data["repeats"]), *out]
    return None


def _command(script: str | None, stem: str, data: dict) -> str:
    recorded = data.get("command")
    if isinstance(recorded, list):
        recorded = " ".join(map(str, recorded))
    if isinstance(recorded, str) and recorded:
        return f"`{recorded}`"
    if script is None:
        return NOT_RECORDED
    try:
        args = _inferred_args(script, stem, data)
    except (KeyError, TypeError, ValueError, IndexError, AttributeError):
        args = None
    if args is None:
        return f"{NOT_RECORDED} (made by `benchmarks/{script}.py`)"
    return f"`{' '.join(['python', f'benchmarks/{script}.py', *args])}` (inferred)"


# -- the figures of each kind of file ---------------------------------------------

Row = tuple[str, str, str]  # what, value, same-run baseline


def _rows_vs_solve_ivp(data: dict) -> list[Row]:
    """bench_fig4, bench_machine, bench_ross_rig: the engine against solve_ivp."""
    rows = data["rows"]
    engine = rows[0]
    engine_s = engine["wall_s"]
    case = data.get("case")
    name = case.get("machine", "the case") if isinstance(case, dict) else str(case)
    what = (f"engine, {name}: {_num(data.get('t_end'))} s simulated at rtol "
            f"{_num(data.get('rtol'))} ({engine.get('frame', '?')} frame)")
    baselines = []
    for key, verdict in (data.get("verdicts") or {}).items():
        if key not in (data.get("targets") or {}) or not isinstance(verdict, dict):
            continue
        ratio = verdict.get("ratio")
        method = key.removeprefix("vs_").upper()
        match = None
        if isinstance(ratio, (int, float)):
            for row in rows[1:]:
                wall = row.get("wall_s")
                if (isinstance(wall, (int, float)) and method in row.get("method", "").upper()
                        and abs(wall / (ratio * engine_s) - 1) < 0.01):
                    match = row
        if match is not None:
            detail = (f"solve_ivp {method}, {match.get('frame', '?')} frame, rtol "
                      f"{_num(match.get('rtol'))}: {_seconds(match['wall_s'])}")
        else:
            detail = f"solve_ivp {method}"
        equal = "at equal accuracy" if verdict.get("equal_accuracy") else "not at equal accuracy"
        bound = ", at least" if verdict.get("lower_bound") else ""
        baselines.append(f"{detail}, {equal}{bound}: {_ratio(ratio)}{_met(verdict)}")
    target_ms = (data.get("targets") or {}).get("engine_ms")
    value = _seconds(engine_s)
    if isinstance(target_ms, (int, float)):
        met = "met" if engine_s * 1e3 < target_ms else "not met"
        value += f" (target < {_num(target_ms)} ms: {met})"
    steps = engine.get("steps")
    if steps is not None:
        value += f"; {_count(steps)} steps"
    out = [(what, value, "; ".join(baselines) or "none in this file")]
    full = data.get("full_order")
    if isinstance(full, dict) and "wall_s" in full:
        out.append(("engine, the same machine at full order", _seconds(full["wall_s"]),
                    f"the reduced run above: {_seconds(engine_s)}"))
    return out


def _rows_sweep(data: dict) -> list[Row]:
    out = []
    m = data.get("map_64x64")
    if isinstance(m, dict):
        out.append((f"recovery map, {m['cases']} cases on {m.get('workers', '?')} local workers",
                    f"{_seconds(m['wall_time_s'])} ({_num(m.get('cases_per_s'))} cases/s; "
                    f"{m.get('recovered', '?')} recover)", "none (an absolute time)"))
    e = data.get("efficiency")
    if isinstance(e, dict):
        one = sorted(e.get("one_worker_s") or [float("nan")])
        two = sorted(e.get("two_workers_s") or [float("nan")])
        out.append((f"parallel efficiency, 1 to 2 local workers ({e['cases']} cases)",
                    f"{_num(100 * e['efficiency'])} %",
                    f"one worker, the same cases: {_seconds(one[len(one) // 2])} "
                    f"(two: {_seconds(two[len(two) // 2])}; medians)"))
    d = data.get("dask")
    if isinstance(d, dict):
        local = sorted(d.get("local_s") or [float("nan")])
        out.append((f"Dask LocalCluster over local processes ({d['cases']} cases)",
                    f"{_num(d['dask_over_local'])}",
                    f"two local processes: {_seconds(local[len(local) // 2])} (median)"))
    s = data.get("shared_history")
    if isinstance(s, dict):
        out.append((f"sharing the run up to the ramp start, one process ({s['cases']} cases)",
                    f"{_num(s['speed_up'])}x faster ({_seconds(s['with_s'])})",
                    f"without sharing: {_seconds(s['without_s'])}"))
    return out


def _engine_of(results: dict) -> dict:
    return results["engine"]


def _rows_drop(data: dict) -> list[Row]:
    results = data["results"]
    engine = _engine_of(results)
    what = (f"engine, {data.get('case', 'a drop')}: {_num(data.get('t_end_s'))} s at rtol "
            f"{_num(data.get('rtol'))} (error {_num(engine.get('trajectory_error'))} c_r over "
            f"the first {_num(data.get('accuracy_window_s'))} s)")
    baselines = []
    equal = results.get("equal_accuracy")
    if isinstance(equal, dict):
        for method, found in equal.items():
            if not isinstance(found, dict):
                continue
            run = found.get("at_equal_accuracy")
            if isinstance(run, dict):
                baselines.append(f"solve_ivp {method} at equal accuracy (rtol "
                                 f"{_num(run.get('rtol'))}): {_seconds(run.get('wall_time_s'))}, "
                                 f"{_ratio(run.get('ratio'))}")
            else:
                runs = found.get("runs") or []
                last = runs[-1] if runs else {}
                baselines.append(f"solve_ivp {method}: never as accurate within its ladder "
                                 f"(last: rtol {_num(last.get('rtol'))}, "
                                 f"{last.get('message', NOT_RECORDED)})")
    else:
        for method, run in results.items():
            if method == "engine" or not isinstance(run, dict):
                continue
            baselines.append(f"solve_ivp {method}, same rtol: {_seconds(run.get('wall_time_s'))}, "
                             f"{_ratio(run.get('ratio'))} (error "
                             f"{_num(run.get('trajectory_error'))} c_r)")
    rhs = data.get("solve_ivp_rhs")
    if rhs:
        what += f"; solve_ivp on the {rhs} right-hand side"
    value = (f"{_seconds(engine.get('wall_time_s'))}; {_count(engine.get('rhs_evaluations'))} "
             f"evaluations")
    return [(what, value, "; ".join(baselines) or "none in this file")]


def _rows_drop_schemes(data: dict) -> list[Row]:
    out = []
    for r in data["results"]:
        a, b = r["DOPRI5"], r["DOP853"]
        out.append((f"DOPRI5, {data.get('case', 'a drop')}: {_num(data.get('t_end_s'))} s at rtol "
                    f"{_num(r['rtol'])}",
                    f"{_seconds(a['wall_time_s'])}; {_count(a.get('rhs_evaluations'))} "
                    f"evaluations; error {_num(a.get('trajectory_error'))} c_r",
                    f"DOP853, same rtol: {_seconds(b['wall_time_s'])}, "
                    f"{_count(b.get('rhs_evaluations'))} evaluations, error "
                    f"{_num(b.get('trajectory_error'))} c_r; "
                    f"{_ratio(r.get('time_ratio_dop853_over_dopri5'))} the time"))
    return out


def _rows_drop_stiffness(data: dict) -> list[Row]:
    results = data["results"]
    engine = results["engine"]
    others = []
    for method, run in results.items():
        if method == "engine" or not isinstance(run, dict):
            continue
        others.append(f"{method}: {_count(run.get('step_attempts_lu'))} LU factorisations, "
                      f"{_count(run.get('rhs_evaluations'))} evaluations "
                      f"({_seconds(run.get('wall_time_s'))})")
    return [(f"engine step attempts, {data.get('case', 'a drop')}: first "
             f"{_num(data.get('t_end_s'))} s at rtol {_num(data.get('rtol'))}",
             f"{_count(engine.get('step_attempts'))} attempts, "
             f"{_count(engine.get('rhs_evaluations'))} evaluations "
             f"({_seconds(engine.get('wall_time_s'))})",
             "; ".join(others) or "none in this file")]


def _rows_drop_study(data: dict) -> list[Row]:
    peak = data.get("peak_contact_force_N") or {}
    return [(f"drop study: {data.get('cases', '?')} drops of {data.get('preset', '?')} on "
             f"{data.get('workers', '?')} local workers",
             f"{_seconds(data.get('wall_time_s'))} ({data.get('succeeded', '?')} ran to the end; "
             f"median peak force {_num((peak.get('median') or 0) / 1e3)} kN, "
             f"{_num(100 * data.get('backward_whirl_share', float('nan')))} % in backward whirl)",
             "none (an absolute time)")]


def _rows_drop_target(data: dict) -> list[Row]:
    out = []
    target = data.get("target_s")
    for r in data["results"]:
        auto = r["auto"]
        mean = auto.get("mean_best_wall_time_s")
        value = f"{_seconds(mean)} a drop (mean of each drop's best)"
        if isinstance(target, (int, float)) and isinstance(mean, (int, float)):
            value += f"; target {_seconds(target)}: {'met' if mean <= target else 'not met'}"
        base = r.get("DOP853")
        baseline = (f"DOP853 on the same drops: {_seconds(base.get('mean_best_wall_time_s'))}; "
                    f"ratio {_num(r.get('time_ratio_to_baseline'))}"
                    if isinstance(base, dict) else "none in this run (--baseline none)")
        out.append((f"1 s drop, scheme auto ({auto.get('integration_scheme', '?')}), eight "
                    f"drops at rtol {_num(r['rtol'])}", value, baseline))
    return out


def _rows_flexible_drop(data: dict) -> list[Row]:
    results = data["results"]
    full = results.get("full") or {}
    full_end = full.get("t_end_s", data.get("t_end_s"))
    mesh = (f" on {data['shaft_elements']} shaft elements" if data.get("shaft_elements")
            else "")
    if full_end == data.get("t_end_s"):
        baseline = (f"full order ({full.get('states', '?')} states): "
                    f"{_seconds(full.get('wall_time_s'))}")
    else:
        baseline = (f"full order ({full.get('states', '?')} states) only over its first "
                    f"{_num(full_end)} s: {_seconds(full.get('wall_time_s'))}")
    out = []
    keys = sorted((k for k in results if k.startswith("modes_")),
                  key=lambda k: int(k.split("_")[1]))
    for key in keys:
        run = results[key]
        out.append((f"flexible-ball drop{mesh}, {key.split('_')[1]} modes + "
                    f"{run.get('static_modes', '?')} static: {_num(data.get('t_end_s'))} s at "
                    f"rtol {_num(data.get('rtol'))}, scheme {data.get('scheme', NOT_RECORDED)}",
                    f"{_seconds(run.get('wall_time_s'))} (orbit "
                    f"{_num(run.get('orbit_error_vs_full_over_window'))} c_r off full order)",
                    baseline))
    return out


def _rows_cached_vs_fresh(data: dict) -> list[Row]:
    fresh = [r["fresh"]["mean_best_wall_time_s"] for r in data["rounds"]]
    cached = [r["cached"]["mean_best_wall_time_s"] for r in data["rounds"]]
    return [(f"{data.get('case', 'drops')}: time loading the kernels from the cache over a "
             f"fresh compile, rtol {_num(data.get('rtol'))}",
             f"median ratio {_num(data['median_ratio_cached_to_fresh'])} over "
             f"{len(data['rounds'])} rounds",
             "the compiling process: " + ", ".join(_seconds(s) for s in fresh)
             + " a drop (cached: " + ", ".join(_seconds(s) for s in cached) + ")")]


def _rows_cyrk(data: dict) -> list[Row]:
    """bench_cyrk: the engine against CyRK's DOP853 at equal error, at 0.02 s and at the end."""
    out = []
    places = {"error_early": f"{_num(data.get('sample_early_s'))} s", "error_end": "the end"}
    for where, place in places.items():
        found = (data.get("equal_error") or {}).get(where) or {}
        pairs = []
        for side, label in (("at_engine_errors", "the engine's"), ("at_cyrk_errors", "CyRK's")):
            for e in found.get(side) or []:
                if isinstance(e.get("ratio"), (int, float)):
                    pairs.append(f"{_ratio(e['ratio'])} at {label} error of rtol "
                                 f"{_num(e.get('rtol'))} ({_num(e.get('error'))} c_r)")
        head = next((r for r in data["rows"] if r.get("rtol") == 1e-8), data["rows"][0])
        eng, cy = head["engine"], head["cyrk"]
        out.append((f"engine / CyRK {data.get('cyrk_version', '')} DOP853 (nbsolve2_ivp, numba "
                    f"cfunc, rotating frame), {data.get('case', 'fig4')}: time at equal error "
                    f"at {place}",
                    "; ".join(pairs) or "no run of one within the other's range of errors",
                    f"same rtol {_num(head.get('rtol'))}: engine {_seconds(eng.get('wall_s'))}, "
                    f"{_count(eng.get('nfev'))} evaluations, error {_num(eng.get(where))} c_r; "
                    f"CyRK {_seconds(cy.get('wall_s'))}, {_count(cy.get('nfev'))} evaluations, "
                    f"error {_num(cy.get(where))} c_r"))
    return out


def _rows_engine_ab(data: dict) -> list[Row]:
    """bench_engine_ab: first-run compiles and warm speed against an earlier commit."""
    base = data.get("baseline", "the baseline")
    out = []
    for what, pair in (data.get("cold_compile") or {}).items():
        now, then = pair["current"], pair["baseline"]
        out.append((f"first run, empty numba cache: {what}",
                    f"{_seconds(now['wall_s'])} wall, {_seconds(now['cpu_s'])} CPU",
                    f"commit {base}: {_seconds(then['wall_s'])} wall, "
                    f"{_seconds(then['cpu_s'])} CPU"))
    for case, warm in (data.get("warm") or {}).items():
        same = "the same run to the bit" if warm.get("bit_identical") else "a different run"
        out.append((f"warm: {warm.get('what', case)}",
                    f"median ratio {_num(warm['median_ratio'])} over "
                    f"{len(warm.get('ratios', []))} rounds ({same})",
                    f"commit {base}: best {_seconds(warm['baseline_best_s'])} against "
                    f"{_seconds(warm['current_best_s'])}"))
    return out


def _rows_cli_startup(data: dict) -> list[Row]:
    """bench_cli_startup: fresh processes' start-up, against the interpreter's own."""
    results = data["results"]
    bare = results.get("python -c pass", {}).get("median_s")
    return [(f"start-up of `{what}` (median of {data.get('runs', '?')} fresh processes)",
             _seconds(r["median_s"]), f"`python -c pass`: {_seconds(bare)}")
            for what, r in results.items() if what != "python -c pass"]


def _rows_coastdown(data: dict) -> list[Row]:
    """bench_coastdown: a coast-down to rest, and the averaged scheme against the full one."""
    rest, avg, full = (data["to_rest_averaged"], data["first_60_s_averaged"],
                       data["first_60_s_full"])
    errors = data["relative_error_60_s"]
    worst = max(errors, key=errors.get)
    return [(f"coast-down of rigid-body-ball to rest ({_num(rest['machine_time_s'])} s of "
             "machine time), warm",
             f"{_seconds(rest['wall_s'])}, {_num(rest['full_time_s'])} s of it in full windows",
             f"{_count(rest['steps'])} steps"),
            ("the first 60 s of it: averaged against full transient",
             f"{_ratio(data['speed_up_60_s'])} faster; largest relative error "
             f"{_num(errors[worst])} ({worst.replace('_', ' ')})",
             f"full {_seconds(full['wall_s'])}, averaged {_seconds(avg['wall_s'])}"),
            *_rows_whirl(data)]


def _rows_whirl(data: dict) -> list[Row]:
    """bench_coastdown's forward-whirl pair, where the file has it."""
    if "whirl_5_s_full" not in data:
        return []
    errors = data["whirl_relative_error_5_s"]
    worst = max(errors, key=errors.get)
    return [("the first 5 s of a forward whirl (1.5e-3 kg m a plane): averaged against full",
             f"{_ratio(data['whirl_speed_up_5_s'])} faster; largest relative error "
             f"{_num(errors[worst])} ({worst.replace('_', ' ')})",
             f"full {_seconds(data['whirl_5_s_full']['wall_s'])}, averaged "
             f"{_seconds(data['whirl_5_s_averaged']['wall_s'])}")]


def _rows_coastdown_study(data: dict) -> list[Row]:
    """bench_coastdown_study: a coast-down study on two local workers."""
    rise = data["peak_rise_K"]
    return [(f"{data['cases']} coast-downs of rigid-body-ball ({_num(data['t_end_s'])} s each "
             f"at most) on {data['workers']} local workers",
             f"{_seconds(data['wall_time_s'])}, {data['succeeded']} succeeded",
             f"peak rise {_num(rise['min'])} to {_num(rise['max'])} K (median "
             f"{_num(rise['median'])})")]


def _rows_machine_recovery(data: dict) -> list[Row]:
    """bench_machine_recovery: a machine study's shared histories against whole runs."""
    same = "the same dataset" if data.get("identical") else "the datasets DIFFER"
    return [(f"machine recovery study, {data['cases']} cases in one process: each continued "
             f"from its {_num(data['history_s'])} s history",
             f"{_seconds(data['shared_histories_s'])} ({_ratio(data['speed_up'])} faster; "
             f"{same})",
             f"every case run whole: {_seconds(data['whole_runs_s'])}")]


SUMMARIES: dict[str, Callable[[dict], list[Row]]] = {
    "bench_fig4": _rows_vs_solve_ivp,
    "bench_machine": _rows_vs_solve_ivp,
    "bench_ross_rig": _rows_vs_solve_ivp,
    "bench_sweep": _rows_sweep,
    "bench_drop": _rows_drop,
    "bench_drop_schemes": _rows_drop_schemes,
    "bench_drop_stiffness": _rows_drop_stiffness,
    "bench_drop_study": _rows_drop_study,
    "bench_drop_target": _rows_drop_target,
    "bench_flexible_drop": _rows_flexible_drop,
    "bench_cached_vs_fresh": _rows_cached_vs_fresh,
    "bench_cyrk": _rows_cyrk,
    "bench_engine_ab": _rows_engine_ab,
    "bench_cli_startup": _rows_cli_startup,
    "bench_coastdown": _rows_coastdown,
    "bench_coastdown_study": _rows_coastdown_study,
    "bench_machine_recovery": _rows_machine_recovery,
}


# -- the page ----------------------------------------------------------------------


def table(results: Path = RESULTS) -> str:
    """The Markdown of the table and of the files it could not read."""
    lines = ["| figure | value | same-run baseline | date; machine | command; results file |",
             "|---|---|---|---|---|"]
    unread: list[str] = []
    for path in sorted(results.glob("*.json")):
        name = f"`{path.name}`"
        try:
            data = json.loads(path.read_text(encoding="utf-8"))
        except (OSError, UnicodeDecodeError, ValueError) as exc:
            unread.append(f"- {name}: not readable as JSON ({type(exc).__name__}: "
                          f"{_cell(str(exc))[:200]})")
            continue
        if not isinstance(data, dict):
            unread.append(f"- {name}: holds a {type(data).__name__}, not a table of results")
            continue
        script = _script(path.stem)
        summary = SUMMARIES.get(script or "")
        if summary is None:
            unread.append(f"- {name}: a shape this page does not know (keys: "
                          f"{_cell(', '.join(map(str, list(data)[:12])))})")
            continue
        try:
            rows = summary(data)
        except (KeyError, TypeError, ValueError, IndexError, AttributeError,
                ZeroDivisionError) as exc:
            unread.append(f"- {name}: could not be summarised ({type(exc).__name__}: "
                          f"{_cell(str(exc))[:200]})")
            continue
        if path.stem.endswith("_quick"):
            rows = [(f"{what} [smoke run, `--quick`]", value, base) for what, value, base in rows]
        command, date, machine = _command(script, path.stem, data), _date(data, path), \
            _machine(data)
        run = f"{date}; {machine}"
        made = command if path.name in command else f"{command}; writes {name}"
        for what, value, base in rows:
            lines.append("| " + " | ".join(_cell(c) for c in (what, value, base, run, made))
                         + " |")
    text = "\n".join(lines) + "\n"
    if unread:
        text += "\nFiles in `benchmarks/results/` this page could not read:\n\n"
        text += "\n".join(unread) + "\n"
    return text


def write_table(app) -> None:
    text = table()
    OUT.parent.mkdir(parents=True, exist_ok=True)
    if not OUT.exists() or OUT.read_text(encoding="utf-8") != text:
        OUT.write_text(text, encoding="utf-8")
    LOG.info("benchmarks page: %d rows from %s", text.count("\n| ") - 1, RESULTS)


def setup(app):
    app.connect("builder-inited", write_table)
    return {"version": "1", "parallel_read_safe": True, "parallel_write_safe": True}
