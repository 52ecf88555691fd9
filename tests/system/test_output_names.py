"""Output names that are not UTF-8 are refused before anything is computed.

A name given on the command line with bytes that are not UTF-8 (``--out
$'bad\\xff.nc'``) reaches Python as lone surrogates (PEP 383). The NetCDF
library encodes names as UTF-8 and failed with a UnicodeEncodeError (and a
traceback) after the whole computation. Reference: exit code 2 with one
``ambcontact: error:`` line that names the bytes; the functions that compute
are replaced by ones that fail the test if called.
"""

from __future__ import annotations

import contextlib
import io
import subprocess
import sys

import pytest

from ambcontact.cli import commands as cli
from ambcontact.cli import drop as drop_cli
from ambcontact.cli import sweep as sweep_cli
from ambcontact.files.output_paths import OutputPathError, check_output_file

BAD = "bad\udcff"  # the byte 0xff as the command line hands it over


def _never(*args, **kwargs):
    raise AssertionError("computed before the output name was checked")


def run(argv: list[str]) -> tuple[int, str]:
    err = io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
        code = cli.main(argv)
    return code, err.getvalue()


def test_a_non_utf8_name_from_a_real_command_line_exits_2_before_the_run(tmp_path):
    # caught: UnicodeEncodeError from netCDF4 (a traceback, exit 1) after computing
    out = bytes(tmp_path) + b"/bad\xff.nc"
    done = subprocess.run([sys.executable, "-m", "ambcontact.cli", "simulate", "--case", "fig4",
                           "--quiet", "--out", out], capture_output=True, timeout=120)
    err = done.stderr.decode("utf-8", "replace")
    assert done.returncode == 2, err[-2000:]
    assert len(err.splitlines()) == 1 and err.startswith("ambcontact: error: --out ")
    assert r"b'\xff'" in err and "UTF-8" in err
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("argv", [
    ["drop", "--out", "{dir}/" + BAD],
    ["sweep", "basin", "--n", "2", "--out", "{dir}/" + BAD],
    ["sweep", "basin", "--n", "2", "--out", "{dir}/o", "--store", "{dir}/" + BAD],
    ["simulate", "--case", "fig3", "--csv", "{dir}/" + BAD + ".csv"],
    ["modes", "--campbell", "{dir}/" + BAD + ".png"],
])
def test_every_command_refuses_a_non_utf8_output_name_first(tmp_path, monkeypatch, argv):
    monkeypatch.setattr("ambcontact.machine.scenario_run.simulate", _never)
    monkeypatch.setattr(drop_cli, "_machine_and_run", _never)
    monkeypatch.setattr(sweep_cli, "run_cli_study", _never)
    monkeypatch.setattr("ambcontact.machine.modes", _never)
    code, err = run([a.format(dir=tmp_path) for a in argv])
    assert code == 2, err
    assert err.count("\n") == 1 and "UTF-8" in err and r"b'\xff'" in err, err
    assert list(tmp_path.iterdir()) == []


def test_the_check_names_the_bytes():
    with pytest.raises(OutputPathError, match=r"its bytes b'\\xff' are not"):
        check_output_file(f"/tmp/{BAD}.nc", "--out")
