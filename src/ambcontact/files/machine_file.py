"""Machine files: a whole machine (rotor, AMB, TDB and unbalance stations) as commented TOML.

Tables: ``[machine]`` (name, running speed, speed range), ``[rotor]`` with
``kind = "rigid-body"``, ``"disk"`` or ``"shaft"`` (or ``ross_file = "FILE"``: a
rotor ROSS saved, its path from the machine file's folder, read by ROSS
with the optional extra), and arrays of tables ``[[amb]]``,
``[[tdb]]`` and ``[[unbalance]]``, one per station, and ``[[controller]]``,
one per general AMB controller (``a, b, c, d`` or ``numerator,
denominator``; :mod:`ambcontact.machine.controllers`). Optional tables
``[solver]``, ``[initial]``, ``[amb_force]`` and ``[tdb_whirl]`` hold the run that
``ambcontact simulate MACHINE.toml`` makes (:class:`~ambcontact.machine.MachineRun`;
:func:`run_from_dict`); the machine does not use them, but their keys are
checked. SI units, angles in degrees (phases from the key mark), axial
positions from the rotor's left end. Every key is written with its meaning
and unit; a wrong key is named by its path (``amb[1].positon``) with the
closest known key.

>>> from ambcontact.presets import machine
>>> text = machine_to_toml(machine("rigid-body"))
>>> '[[amb]]' in text and 'kind = "rigid-body"' in text
True
>>> machine_from_toml(text) == machine("rigid-body")
True
>>> run_from_toml(text).solver.t_end
0.5
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from .._version import __version__
from ..engine.model import Solver
from ..errors import MISSING, AmbContactError, ParameterError
from ..machine import (
    AMBFailure,
    AMBStation,
    Gravity,
    LinearController,
    Machine,
    MachineInitial,
    MachineRun,
    RigidBodyRotor,
    RigidDiskRotor,
    Shock,
    Spin,
    StationForce,
    StationWhirl,
    TDBStation,
    Unbalance,
)
from ..machine.coastdown import CoastDown, Thermal
from ..machine.disk_scenario import disk_machine
from ..machine.reduction import ReducedRotor
from ..machine.ross_import import shaft_from_ross_file
from ..machine.shaft import ShaftRotor
from .scenario_file import scenario_from_document
from .tables import (
    CommentedToml,
    build,
    field_comments,
    parse_toml,
    read_text,
    to_table,
    unknown_key,
)

ROTOR_KINDS: dict[str, type] = {"rigid-body": RigidBodyRotor, "disk": RigidDiskRotor,
                                 "shaft": ShaftRotor}
STATIONS: dict[str, type] = {"amb": AMBStation, "tdb": TDBStation, "unbalance": Unbalance}
#: Optional tables of the run (fields of :class:`~ambcontact.machine.MachineRun`), in file order.
RUN_TABLES: dict[str, type] = {"solver": Solver, "initial": MachineInitial,
                               "amb_force": StationForce, "tdb_whirl": StationWhirl,
                               "failure": AMBFailure, "gravity": Gravity, "shock": Shock,
                               "spin": Spin, "thermal": Thermal, "coastdown": CoastDown}
_MACHINE_KEYS = ("name", "speed", "max_speed")

_CONTROLLER_NOTES = {
    "name": "controller name",
    "ambs": "the AMBs it drives: its inputs (sensed displacement, m) and outputs (current, A)",
    "a": "z' = A z + B s per axis (x and y alike); or numerator, denominator of one SISO K(s)",
    "b": "", "c": "i = -(C z + D s): K(s) = C (sI - A)^-1 B + D opposes the displacement",
    "d": ""}

HEADER = """\
# ambcontact machine (version {version})
# SI units; angles in degrees. Axial positions are measured from the rotor's left
# end along the spin axis; the spin is positive about +z, from x towards y.
"""

RUN_HEADER = """\
# The run of 'ambcontact simulate MACHINE.toml' (optional tables; options on the
# command line override them). Phases are measured from the key mark: the
# rotating frame is w = z exp(-i Omega t), as for the unbalances.
"""


class MachineFileError(AmbContactError):
    """A machine file cannot be read (missing, not UTF-8, not TOML)."""


def machine_to_dict(m: Machine) -> dict[str, Any]:
    """The machine as plain tables (the inverse of :func:`machine_from_dict`).

    A reduced rotor is written as its full shaft and a ``[reduction]`` table
    (``modes`` or ``cutoff``); reading it back reduces again at the machine's
    stations.
    """
    rotor = m.rotor
    reduction = None
    if isinstance(rotor, ReducedRotor):
        reduction = {k: v for k, v in (("modes", rotor.modes), ("cutoff", rotor.cutoff))
                     if v is not None}
        rotor = rotor.full
    out: dict[str, Any] = {"machine": {k: getattr(m, k) for k in _MACHINE_KEYS},
                           "rotor": {"kind": rotor.kind, **to_table(rotor)}}
    if reduction is not None:
        out["reduction"] = reduction
    for key, attr in (("amb", "ambs"), ("tdb", "tdbs"), ("unbalance", "unbalances")):
        out[key] = [to_table(s) for s in getattr(m, attr)]
    if m.controllers:
        out["controller"] = [c.to_table() for c in m.controllers]
    return out


def _reduced(machine: Machine, table: Any) -> Machine:
    """``machine`` with its shaft reduced as the ``[reduction]`` table says."""
    if not isinstance(table, Mapping) or set(table) - {"modes", "cutoff"}:
        raise ParameterError("reduction", table, "a table with modes = N (elastic modes kept) "
                             "or cutoff = RAD_S")
    if not isinstance(machine.rotor, ShaftRotor):
        raise ParameterError("reduction", table, 'left out: only a [rotor] kind = "shaft" '
                             "is reduced")
    return ReducedRotor.for_machine(machine, **table)


def _ross_rotor(table: Mapping, base: Path | None) -> ShaftRotor:
    """``[rotor] ross_file = "FILE"``: a shaft ROSS saved, the path from the machine file's
    folder (:func:`~ambcontact.machine.ross_import.shaft_from_ross_file`)."""
    extra = sorted(set(table) - {"kind", "ross_file"})
    if extra:
        raise ParameterError(f"rotor.{extra[0]}", table[extra[0]],
                             "left out: with ross_file the rotor is ROSS's (only kind = "
                             '"shaft" may stand beside it)')
    if table.get("kind", "shaft") != "shaft":
        raise ParameterError("rotor.kind", table["kind"], '"shaft" with ross_file')
    path = table["ross_file"]
    if not isinstance(path, str) or not path:
        raise ParameterError("rotor.ross_file", path, "the path of a rotor file ROSS saved")
    full = Path(path) if base is None or Path(path).is_absolute() else base / path
    return shaft_from_ross_file(full)


def _rotor(table: Any, base: Path | None = None):
    if isinstance(table, Mapping) and "ross_file" in table:
        return _ross_rotor(table, base)
    if not isinstance(table, Mapping):
        raise ParameterError("rotor", table, "a table with kind = \"rigid-body\" or \"disk\"")
    if "kind" not in table:
        raise ParameterError("rotor.kind", MISSING, 'write kind = "rigid-body" or kind = "disk" '
                                                    "in [rotor]")
    kind = table["kind"]
    if not isinstance(kind, str) or kind not in ROTOR_KINDS:
        raise ParameterError("rotor.kind", kind, "one of " + ", ".join(map(repr, ROTOR_KINDS)))
    return build(ROTOR_KINDS[kind], "rotor", table, skip=("kind",))


def _stations(key: str, items: Any) -> tuple:
    if not isinstance(items, list):
        raise ParameterError(key, items, f"an array of tables, written [[{key}]]")
    return tuple(build(STATIONS[key], f"{key}[{k}]", t) for k, t in enumerate(items))


def _controllers(items: Any) -> tuple[LinearController, ...]:
    if not isinstance(items, list):
        raise ParameterError("controller", items, "an array of [[controller]] tables")
    return tuple(LinearController.from_table(f"controller[{k}]", t)
                 for k, t in enumerate(items))


def machine_from_dict(d: Mapping[str, Any], base: Path | None = None) -> Machine:
    """The machine a dict of tables describes; missing keys take their defaults.

    ``base`` is the folder a ``[rotor] ross_file`` path is taken from (the
    machine file's; default the working directory).

    Examples
    --------
    >>> m = machine_from_dict({"rotor": {"kind": "disk", "mass": 4.25},
    ...                        "amb": [{"name": "amb", "positon": 0.0}]})
    Traceback (most recent call last):
    ...
    ambcontact.errors.ParameterError: amb[0].positon = 0.0: must be a known key of \
[amb[0]]; did you mean 'position'? ...
    """
    if not isinstance(d, Mapping):
        raise ParameterError("machine file", d, "a document of tables")
    known = ["machine", "rotor", "reduction", *STATIONS, "controller", *RUN_TABLES]
    for key in d:
        if key not in known:
            raise unknown_key(str(key), d[key], str(key), known, "a machine file", what="table")
    head = d.get("machine", {})
    if not isinstance(head, Mapping):
        raise ParameterError("machine", head, "a table of " + ", ".join(_MACHINE_KEYS))
    for key in head:
        if key not in _MACHINE_KEYS:
            raise unknown_key(f"machine.{key}", head[key], str(key), list(_MACHINE_KEYS),
                              "[machine]")
    run_from_dict(d)  # the run tables are not the machine's, but their keys are checked too
    rotor = _rotor(d.get("rotor", {"kind": "rigid-body"}), base)
    stations = {f"{k}s" if k != "unbalance" else "unbalances": _stations(k, d.get(k, []))
                for k in STATIONS}
    machine = Machine(rotor=rotor, **stations, controllers=_controllers(d.get("controller", [])),
                      **head)
    return _reduced(machine, d["reduction"]) if "reduction" in d else machine


def run_from_dict(d: Mapping[str, Any]) -> MachineRun:
    """The run the optional ``[solver]``, ``[initial]``, ``[amb_force]``, ``[tdb_whirl]`` tables
    describe.

    Missing tables and keys take their defaults; the other tables (the
    machine's) are left to :func:`machine_from_dict`.

    Examples
    --------
    >>> run = run_from_dict({"solver": {"t_end": 0.2}, "amb_force": {"station": "nde"}})
    >>> run.solver.t_end, run.amb_force.station, run.initial.rotor_velocity
    (0.2, 'nde', (0.0, 0.0))
    >>> run_from_dict({"solver": {"t_ned": 0.2}})
    Traceback (most recent call last):
    ...
    ambcontact.errors.ParameterError: solver.t_ned = 0.2: must be a known key of [solver]; \
did you mean 't_end'? ...
    """
    if not isinstance(d, Mapping):
        raise ParameterError("machine file", d, "a document of tables")
    return MachineRun(**{name: build(cls, name, d[name]) for name, cls in RUN_TABLES.items()
                         if name in d})


def default_run(m: Machine) -> MachineRun:
    """The run a machine file is written with: the defaults, the AMB force at the first AMB and
    the TDB whirl at the first TDB.

    Both are off (amplitude and radius 0); naming a station makes each one key to switch on.
    """
    station = m.ambs[0].name if m.ambs else ""
    tdb = m.tdbs[0].name if m.tdbs else ""
    return MachineRun(amb_force=StationForce(station=station),
                      tdb_whirl=StationWhirl(station=tdb))


def _add_run(doc: CommentedToml, run: MachineRun) -> None:
    doc.comment(RUN_HEADER)
    for name in RUN_TABLES:
        part = getattr(run, name)
        doc.table(name, to_table(part), field_comments(part))


def _scalars_first(table: dict[str, Any]) -> dict[str, Any]:
    """``table`` with its single values before its lists, each in field order: a shaft's
    material and switches read before its long element and disk arrays."""
    return dict(sorted(table.items(), key=lambda item: isinstance(item[1], list)))


def machine_to_toml(m: Machine, run: MachineRun | None = None) -> str:
    """The machine as a commented TOML document, with its run (default :func:`default_run`).

    Tables in the order a reader meets the machine: ``[machine]``, ``[rotor]``
    (``[reduction]``), ``[[amb]]`` and the ``[[controller]]`` that drive them,
    ``[[tdb]]``, ``[[unbalance]]``, then the run's tables. Comments and arrays
    are laid out by :class:`~ambcontact.files.tables.CommentedToml`.
    """
    tables = machine_to_dict(m)
    notes = {"name": "machine name", "speed": "running speed Omega (rad/s)",
             "max_speed": "top of the speed range (rad/s), for Campbell diagrams"}
    doc = CommentedToml(HEADER.format(version=__version__))
    doc.table("machine", tables["machine"], notes)
    rotor = m.rotor.full if isinstance(m.rotor, ReducedRotor) else m.rotor
    rotor_notes = {"kind": '"rigid-body": translation and tilts with gyroscopics; '
                           '"disk": lateral motion only; "shaft": Timoshenko beam elements',
                   **field_comments(rotor)}
    doc.table("rotor", _scalars_first(tables["rotor"]), rotor_notes)
    if "reduction" in tables:
        doc.table("reduction", tables["reduction"], {
            "modes": "elastic free-free modes kept, with static corrections at every station",
            "cutoff": "keep the modes up to this frequency (rad/s)"})
    for key, attr in (("amb", "ambs"), ("controller", "controllers"), ("tdb", "tdbs"),
                      ("unbalance", "unbalances")):
        for part, table in zip(getattr(m, attr), tables.get(key, []), strict=True):
            notes = _CONTROLLER_NOTES if key == "controller" else field_comments(part)
            doc.table(key, table, notes, array=True)
    _add_run(doc, default_run(m) if run is None else run)
    return doc.text()


def machine_from_toml(text: str, source: str = "machine", base: Path | None = None) -> Machine:
    """Parse a TOML machine (errors name the key's path); ``base`` as :func:`machine_from_dict`."""
    data = parse_toml(text, source, MachineFileError)
    return machine_from_dict(data, base)


def run_from_toml(text: str, source: str = "machine") -> MachineRun:
    """Parse the run tables of a TOML machine (errors name the key's path)."""
    return run_from_dict(parse_toml(text, source, MachineFileError))


def is_machine_document(data: Mapping[str, Any]) -> bool:
    """Whether parsed TOML describes a machine.

    It does when it has a ``[machine]`` table, station arrays (``[[amb]]``,
    ...) or a ``[rotor]`` table with a ``kind`` (a scenario's has none).

    >>> is_machine_document({"rotor": {"kind": "disk"}}), is_machine_document({"rotor": {}})
    (True, False)
    """
    rotor = data.get("rotor")
    return ("machine" in data or any(isinstance(data.get(k), list) for k in STATIONS)
            or (isinstance(rotor, Mapping) and "kind" in rotor))


def is_machine_file(path: str | os.PathLike) -> bool:
    """Whether ``path`` is a readable TOML file that describes a machine.

    False for anything else (missing, unreadable, not TOML, a scenario):
    the reader of the other kind then says what is wrong with it.
    """
    try:
        text = read_text(Path(path), MachineFileError, "machine")
        return is_machine_document(parse_toml(text, os.fspath(path), MachineFileError))
    except (MachineFileError, OSError, ValueError):
        return False


def _check_has_rotor(data: Mapping[str, Any], source: str) -> None:
    """Refuse a file without a ``[rotor]`` table (an empty file, say): the defaults would
    stand in for the whole machine without a word."""
    if "rotor" in data:
        return
    lacks = ["[rotor]", *(f"[[{key}]]" for key in STATIONS if key not in data)]
    raise MachineFileError(f"{source}: not a whole machine: it lacks {', '.join(lacks)} "
                           "(write one with 'ambcontact preset rigid-body > FILE.toml')")


def load_machine(path: str | os.PathLike) -> Machine:
    """Read a machine file (it must have a ``[rotor]`` table), or a scenario file of the
    paper's disk as its machine (:func:`load_machine_run`)."""
    p = Path(path)
    text = read_text(p, MachineFileError, "machine")
    data = parse_toml(text, str(p), MachineFileError)
    if is_scenario_document(data):
        return disk_machine(scenario_from_document(data, text, str(p)))[0]
    machine = machine_from_dict(data, p.parent)
    _check_has_rotor(data, str(p))
    return machine


#: What only a scenario of the paper's disk has: single ``[amb]``, ``[tdb]`` and ``[contact]``
#: tables, and the spin and unbalance in ``[rotor]``.
_SCENARIO_TABLES = ("amb", "tdb", "contact")
_SCENARIO_ROTOR_KEYS = ("speed", "unbalance_force", "unbalance_phase_deg", "unbalance_on_time")


def is_scenario_document(data: Mapping[str, Any]) -> bool:
    """Whether parsed TOML is a scenario of the paper's disk: a table or key only a scenario
    has, and nothing of a machine's.

    >>> is_scenario_document({"rotor": {"mass": 4.25}, "contact": {}})
    True
    >>> is_scenario_document({"rotor": {"kind": "disk"}}), is_scenario_document({})
    (False, False)
    >>> is_scenario_document({"rotor": {"ross_file": "rig.json"}})
    False
    """
    rotor = data.get("rotor")
    return not is_machine_document(data) and (
        any(isinstance(data.get(k), Mapping) for k in _SCENARIO_TABLES)
        or (isinstance(rotor, Mapping) and any(k in rotor for k in _SCENARIO_ROTOR_KEYS)))


def load_machine_run(path: str | os.PathLike) -> tuple[Machine, MachineRun]:
    """Read a machine file: the machine and its run (the optional run tables); it must have
    a ``[rotor]`` table. A scenario file of the paper's disk is read as the one-disk
    machine it describes (:func:`ambcontact.machine.disk_scenario.disk_machine`).

    The run is checked against the machine (an AMB force at a station it
    has, no tilt of a rotor that cannot tilt).
    """
    p = Path(path)
    text = read_text(p, MachineFileError, "machine")
    data = parse_toml(text, str(p), MachineFileError)
    if is_scenario_document(data):
        return disk_machine(scenario_from_document(data, text, str(p)))
    machine, run = machine_from_dict(data, p.parent), run_from_dict(data)
    _check_has_rotor(data, str(p))
    run.check_against(machine)
    return machine, run
