"""The command line starts light: each command imports only what it uses.

``import ambcontact`` and ``import ambcontact.cli`` load none of numpy's
heavy neighbours (the compiled engine's numba, scipy.signal, xarray,
matplotlib); a command loads them when it needs them. Each check runs in a
fresh interpreter, since this test process has loaded everything already.
How long start-up takes is measured by ``benchmarks/bench_cli_startup.py``,
not here.
"""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

#: Modules a command pays for (about a second each on this project's machine).
HEAVY = ("numba", "scipy.signal", "matplotlib", "xarray")


def _fresh(code: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          timeout=300)


def _loaded_after(statement: str) -> list[str]:
    """The modules of :data:`HEAVY` loaded once ``statement`` ran in a fresh interpreter."""
    done = _fresh(f"import sys\n{statement}\n"
                  f"print(repr([m for m in {HEAVY!r} if m in sys.modules]))")
    assert done.returncode == 0, done.stderr
    return eval(done.stdout.strip().splitlines()[-1])


def _loaded_by_command(argv: list[str]) -> tuple[int, list[str]]:
    """The exit code of ``ambcontact ARGV`` run in a fresh interpreter, and what it loaded of
    :data:`HEAVY` (its output is swallowed)."""
    code = ("import contextlib, io, json, sys\nfrom ambcontact.cli import main\n"
            "with contextlib.redirect_stdout(io.StringIO()):\n"
            "    try:\n"
            f"        code = main({argv!r})\n"
            "    except SystemExit as stop:\n"
            "        code = stop.code\n"
            f"print(json.dumps([code, [m for m in {HEAVY!r} if m in sys.modules]]))")
    done = _fresh(code)
    assert done.returncode == 0, done.stderr
    found = json.loads(done.stdout.strip().splitlines()[-1])
    return found[0], found[1]


@pytest.mark.parametrize("statement", ["import ambcontact.cli", "import ambcontact",
                                       "from ambcontact.cli import main"])
def test_importing_the_package_or_its_command_line_loads_nothing_heavy(statement):
    assert _loaded_after(statement) == []


def test_import_ambcontact_does_not_even_load_numpy():
    done = _fresh("import sys, ambcontact; print('numpy' in sys.modules)")
    assert done.stdout.strip() == "False"


def test_every_public_name_is_there_when_reached_for():
    import ambcontact

    for name in ambcontact.__all__:
        assert getattr(ambcontact, name) is not None
    assert set(ambcontact.__all__) <= set(dir(ambcontact))
    from ambcontact import plotting, presets, simulate  # noqa: F401  (aliases and names)

    assert simulate.__module__ == "ambcontact.machine.scenario_run"
    with pytest.raises(AttributeError, match="no attribute 'nothing'"):
        ambcontact.nothing  # noqa: B018


def test_ambcontact_help_works_and_lists_every_command():
    from ambcontact.cli.commands import COMMANDS

    done = subprocess.run([sys.executable, "-m", "ambcontact.cli", "--help"],
                          capture_output=True, text=True, timeout=300)
    assert done.returncode == 0 and not done.stderr
    assert all(name in done.stdout for name in COMMANDS)
    assert all(spec.help.split()[0] in done.stdout for spec in COMMANDS.values())


@pytest.mark.parametrize("argv", [["--help"], ["--version"], ["preset", "--list"],
                                  ["preset", "ross-rig"], ["preset", "paper", "--case", "fig5"],
                                  ["theory", "--json"], ["modes", "--preset", "flexible"],
                                  ["drop", "--help"], ["sweep", "basin", "--help"],
                                  ["supervise", "run", "--help"]])
def test_a_command_loads_only_what_it_uses(argv):
    code, loaded = _loaded_by_command(argv)
    assert code == 0
    assert loaded == [], f"ambcontact {' '.join(argv)} loaded {loaded}"


def test_a_command_that_draws_loads_matplotlib(tmp_path):
    code, loaded = _loaded_by_command(["modes", "--campbell", str(tmp_path / "c.png")])
    assert code == 0 and "matplotlib" in loaded and "scipy.signal" not in loaded


#: A finder that stops the import of one module as a Ctrl-C would.
_CTRL_C_AT = """
import sys
class CtrlC:
    def find_spec(self, name, path=None, target=None):
        if name == {module!r}:
            raise KeyboardInterrupt
sys.meta_path.insert(0, CtrlC())
from ambcontact.cli import main
sys.exit(main({argv!r}))
"""


@pytest.mark.parametrize("module, argv", [("ambcontact.cli.commands", ["--help"]),
                                          ("numpy", ["preset", "--list"]),
                                          ("ambcontact.machine.scenario_run", ["simulate"])])
def test_ctrl_c_while_the_modules_load_is_one_line_and_exit_130(module, argv):
    done = _fresh(_CTRL_C_AT.format(module=module, argv=argv))
    assert done.returncode == 130
    assert done.stderr == "ambcontact: interrupted\n" and not done.stdout
