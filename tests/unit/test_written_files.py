"""Machine and scenario files as ``ambcontact preset`` writes them: exact, and laid out to read.

Every shipped machine (``ambcontact preset --list``) and every case of the
paper preset (``ambcontact preset paper --case ...``) is written, read back
and compared with the object it came from: equal objects, and every float
the same to the bit (their ``repr`` is compared, which tells ``-0.0`` from
``0.0`` and any last-bit difference).

The layout rule (docs/design.md#stopping-writing-and-reading-files): no line is longer than
:data:`~ambcontact.files.tables.LINE_WIDTH` (100) characters unless it holds
a single value that alone is too long (one number or string, with nothing
but its key, or one array element); a comment beside its value starts at
column :data:`~ambcontact.files.tables.COMMENT_COLUMN` (48) or before, and
every comment beside a value in one table starts at the same column.
"""

from __future__ import annotations

import re
import tomllib

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ambcontact import presets
from ambcontact.cli.commands import main
from ambcontact.files.machine_file import (
    default_run,
    machine_from_toml,
    machine_to_dict,
    machine_to_toml,
    run_from_toml,
)
from ambcontact.files.scenario_file import from_toml
from ambcontact.files.serialize import scenario_to_dict
from ambcontact.files.tables import COMMENT_COLUMN, LINE_WIDTH, CommentedToml

_HEADER = re.compile(r"^\[\[?[a-z_]+\]\]?$")


def _written(capsys, *argv: str) -> str:
    assert main(["preset", *argv]) == 0
    return capsys.readouterr().out


def _single_value(line: str) -> bool:
    """Whether ``line`` holds one value and nothing else that could go on another line."""
    text = line.strip()
    if text.startswith("#"):
        return len(text.split()) <= 2  # one word too long to wrap
    key, _, value = text.partition(" = ")
    value = value if value else key          # an array element: "value,"
    return "#" not in value and value.rstrip(",").count(",") == 0 and " " not in value.strip()


def layout_problems(text: str) -> list[str]:
    """How ``text`` breaks the layout rule of this module's docstring (nothing: it keeps it)."""
    found, columns, table = [], {}, ""
    for number, line in enumerate(text.splitlines(), 1):
        if _HEADER.match(line):
            table = f"{line}@{number}"
        if len(line) > LINE_WIDTH and not _single_value(line):
            found.append(f"line {number} has {len(line)} characters: {line[:60]}...")
        code, hash_, _ = line.partition("  # ")
        if hash_ and code.strip() and not code.lstrip().startswith("#"):
            column = len(code) + 2
            if column > COMMENT_COLUMN:
                found.append(f"line {number}: comment at column {column}")
            columns.setdefault(table, set()).add(column)
    found += [f"{table}: comments at columns {sorted(c)}" for table, c in columns.items()
              if len(c) > 1]
    return found


@pytest.mark.parametrize("name", sorted(presets.MACHINES))
def test_every_machine_preset_reads_back_to_the_bit(name, capsys):
    machine = presets.machine(name)
    text = _written(capsys, name)
    # the run a preset comes with (flywheel-ball's is in vacuum) over the file's defaults
    run = default_run(machine).replace(thermal=presets.machine_run(name).thermal)
    assert text == machine_to_toml(machine, run)
    back = machine_from_toml(text)
    assert back == machine
    assert repr(machine_to_dict(back)) == repr(machine_to_dict(machine))
    assert run_from_toml(text) == run
    assert repr(run_from_toml(text)) == repr(run)


@pytest.mark.parametrize("case", sorted(presets.PAPER_CASES))
def test_every_paper_case_reads_back_to_the_bit(case, capsys):
    scenario = presets.paper(case)
    back = from_toml(_written(capsys, "paper", "--case", case))
    assert back == scenario
    assert repr(scenario_to_dict(back)) == repr(scenario_to_dict(scenario))


@pytest.mark.parametrize("argv", [[name] for name in sorted(presets.MACHINES)]
                         + [["paper", "--case", case] for case in sorted(presets.PAPER_CASES)])
def test_written_files_keep_the_layout_rule(argv, capsys):
    text = _written(capsys, *argv)
    assert not layout_problems(text)
    assert text.endswith("\n") and not text.endswith("\n\n")
    assert "\n\n\n" not in text


def test_the_layout_rule_catches_a_file_that_breaks_it():
    wide = "[rotor]\n" + "lengths = [" + ", ".join(["0.1"] * 40) + "]\n"
    far = "[amb]\n" + "a = 1" + " " * 60 + "# far\nb = 2  # near\n"
    assert layout_problems(wide) and len(layout_problems(far)) == 2
    assert not layout_problems("[x]\nname = \"" + "n" * 120 + "\"\n")


def test_a_long_array_is_wrapped_several_numbers_a_line(capsys):
    text = _written(capsys, "ross-rig")
    start = text.index("disk_masses = [\n")
    body = text[start:text.index("]", start)].splitlines()[1:]
    assert len(body) > 2 and all(line.startswith("    ") for line in body)
    assert all(line.count(",") >= 3 for line in body[:-1])
    # a long comment goes on the line above its wrapped array
    assert text[:start].splitlines()[-1] == "# mass of each disk (kg)"


def test_a_matrix_is_written_a_row_a_line():
    doc = CommentedToml("# m")
    rows = [[float(i * 10 + j) + 0.123456789 for j in range(8)] for i in range(4)]
    doc.table("controller", {"a": rows}, {"a": "state matrix"}, array=True)
    text = doc.text()
    assert tomllib.loads(text)["controller"][0]["a"] == rows
    assert text.count("\n    [") == 4 and not layout_problems(text)


finite = st.floats(allow_nan=False)


@settings(max_examples=200, deadline=None)
@given(values=st.lists(finite, min_size=0, max_size=60), single=finite,
       name=st.text(max_size=30))
def test_any_float_list_or_string_reads_back_to_the_bit(values, single, name):
    doc = CommentedToml("# fuzz")
    doc.table("t", {"name": name, "x": single, "xs": values}, {"x": "a number", "xs": "numbers"})
    back = tomllib.loads(doc.text())["t"]
    assert repr(back) == repr({"name": name, "x": single, "xs": values})
