"""``ambcontact paper``: compute every case, draw, and write the report files.

The files are written as one set (:mod:`ambcontact.files.result_set`): a
failed write leaves the files of an earlier run as they were, all of them.
"""

from __future__ import annotations

from pathlib import Path

from ...files.atomic import write_text
from ...files.json_safe import to_json
from ...files.output_paths import check_output_folder
from ...files.result_set import result_set
from ...files.results import save_netcdf
from ..html import from_report_markdown, write
from .cases import N_RUNS, compute
from .figures import draw
from .markdown import report_markdown


def write_results(results: dict, out: Path) -> None:
    """Every case's results as NetCDF in ``out/results/``."""
    (out / "results").mkdir(exist_ok=True)
    for case, result in results.items():
        save_netcdf(result, out / "results" / f"{case}.nc")


def run_paper(out: str | Path, quiet: bool = False) -> int:
    """Run the paper job into folder ``out``; return the exit code.

    ``out`` is checked (a folder that takes files, or can be created) before
    anything is computed.
    """
    from tqdm import tqdm

    from ... import presets
    from ...engine.core import prepare_loudly
    from ...machine.scenario_run import evaluation_kind

    out = check_output_folder(out, "--out", files=("summary.json", "report.md", "report.html"))
    prepare_loudly(evaluation_kind(presets.paper("fig4")), quiet)   # every case's
    with tqdm(total=N_RUNS, desc="paper", disable=True if quiet else None, unit="run",
              leave=False) as bar:
        def tick(label: str) -> None:
            bar.set_postfix_str(label)
            bar.update()

        numbers, results = compute(tick)
    with result_set(out, what="the paper's report") as staging:  # every file, or none
        figures = draw(results, staging)
        write_results(results, staging)
        write_text(staging / "summary.json", to_json(numbers) + "\n", "the summary")
        markdown = report_markdown(numbers, figures)
        write_text(staging / "report.md", markdown, "the report")
        write(from_report_markdown(markdown, staging), staging / "report.html")
    # --quiet silences the progress bar only, as for every command: what was written is said
    print(f"wrote {len(figures)} figures, report.md, report.html and summary.json to {out}/")
    return 0
