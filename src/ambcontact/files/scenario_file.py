"""Scenario files: a whole case as commented TOML, and back.

The tables and keys are those of :mod:`ambcontact.files.serialize`; every key
is written with a comment giving its meaning and SI unit. Reading accepts
partial files (missing keys take the paper's values) and names any wrong
key by its dotted path.

>>> from ambcontact import presets
>>> text = to_toml(presets.paper("fig5"))
>>> "[amb_force]" in text and "amplitude = 270.0" in text
True
>>> from_toml(text) == presets.paper("fig5")
True
"""

from __future__ import annotations

import os
import warnings
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from .._version import __version__
from ..engine.model import NonlinearAMB, Scenario
from ..errors import AmbContactError
from .atomic import write_text
from .serialize import scenario_from_dict, scenario_to_dict
from .tables import CommentedToml, field_comments, parse_toml, read_text

HEADER = """\
# ambcontact scenario (version {version})
# SI units; angles in degrees. Positions (x, y) are in the fixed frame.
# Phases (of the unbalance, the synchronous AMB force and the TDB whirl) are
# measured from the key mark; the rotating frame is w = z exp(-i Omega t).
"""


#: What the header of a scenario file said while the inputs' phases were measured from the
#: unbalance force: a file that says it is read in its own convention.
UNBALANCE_PHASES_HEADER = ("# Phases of the synchronous AMB force and of the TDB whirl are "
                           "measured from\n# the unbalance force")


class ScenarioFileError(AmbContactError):
    """A scenario file cannot be read (missing, not UTF-8, not TOML)."""


def scenario_from_document(data: Mapping[str, Any], text: str, source: str = "scenario"
                           ) -> Scenario:
    """The scenario of a parsed scenario file ``data`` (its ``text`` as read), its phases from
    the key mark.

    A file whose header says its inputs' phases are measured from the unbalance force
    (:data:`UNBALANCE_PHASES_HEADER`, as files were written before the phases were the key
    mark's) has the unbalance's phase added to its AMB force's and TDB whirl's, with a
    warning, so that it runs as it was written.

    >>> import warnings
    >>> turned = {"rotor": {"unbalance_phase_deg": 40.0}}
    >>> with warnings.catch_warnings(record=True):
    ...     scenario_from_document(turned, UNBALANCE_PHASES_HEADER).amb_force.phase_deg
    220.0
    """
    scenario = scenario_from_dict(data)
    turn = scenario.system.rotor.unbalance_phase_deg
    if turn == 0.0 or UNBALANCE_PHASES_HEADER not in text.replace("\r\n", "\n"):
        return scenario
    force, whirl = scenario.amb_force, scenario.tdb_whirl
    warnings.warn(f"{source}: its phases are from the unbalance force (its header says so); "
                  f"read from the key mark, the AMB force's is {force.phase_deg + turn:g} deg "
                  f"and the TDB whirl's {whirl.phase_deg + turn:g} deg (the unbalance's "
                  f"{turn:g} deg added)", stacklevel=2)
    return scenario.replace(amb_force=force.replace(phase_deg=force.phase_deg + turn),
                            tdb_whirl=whirl.replace(phase_deg=whirl.phase_deg + turn))


def to_toml(scenario: Scenario) -> str:
    """The scenario as a commented TOML document
    (:class:`~ambcontact.files.tables.CommentedToml`)."""
    tables = scenario_to_dict(scenario)
    objects = {**{k: getattr(scenario.system, k) for k in ("rotor", "amb", "tdb", "contact")},
               **{k: getattr(scenario, k) for k in ("initial", "amb_force", "tdb_whirl",
                                                     "solver")}}
    doc = CommentedToml(HEADER.format(version=__version__))
    for name, table in tables.items():
        notes = field_comments(objects[name])
        if name == "amb":
            notes["model"] = ('"nonlinear": 8-pole AMB under PID; "linear": '
                              "-m wn^2 z - 2 xi wn m dz/dt")
            if isinstance(scenario.system.amb, NonlinearAMB):
                notes["model"] += " (nonlinear keys below)"
        doc.table(name, table, notes)
    return doc.text()


def from_toml(text: str, source: str = "scenario") -> Scenario:
    """Parse a TOML scenario (errors name the key's dotted path)."""
    return scenario_from_document(parse_toml(text, source, ScenarioFileError), text, source)


def load_scenario(path: str | os.PathLike) -> Scenario:
    """Read a scenario file."""
    p = Path(path)
    text = read_text(p, ScenarioFileError, "scenario")
    return from_toml(text, str(p))


def save_scenario(scenario: Scenario, path: str | os.PathLike) -> Path:
    """Write a scenario file (atomically: :mod:`ambcontact.files.atomic`); returns its path."""
    p = Path(path)
    write_text(p, to_toml(scenario), "the scenario file")
    return p
