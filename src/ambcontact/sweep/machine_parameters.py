"""Setting the parameters of a machine study by the machine file's own paths.

A parameter name is a key of the machine file, written as its errors
name it:

* ``TABLE.KEY`` for the tables ``[machine]``, ``[rotor]``, ``[solver]``,
  ``[initial]``, ``[amb_force]``, ``[tdb_whirl]`` and a drop's ``[failure]``,
  ``[gravity]``, ``[shock]`` and ``[spin]``: ``machine.speed``, ``rotor.mass``,
  ``solver.t_end``, ``amb_force.amplitude``, ``amb_force.station`` (a name),
  ``failure.time``, ``spin.drag``, ``gravity.acceleration[1]``;
* ``STATION[k].KEY`` for the ``k``-th (from 0) ``[[amb]]``, ``[[tdb]]`` or
  ``[[unbalance]]``: ``amb[0].proportional_gain``, ``tdb[1].clearance``,
  ``unbalance[1].phase_deg``;
* ``STATION.NAME.KEY`` for the ``[[amb]]`` or ``[[tdb]]`` named ``NAME``:
  ``amb.nde.proportional_gain``, ``tdb.de-tdb.clearance`` (the same key as
  ``amb[0]...``, ``tdb[1]...`` of ``rigid-body``; unbalances have no names);
* ``PAIR[i]`` for one component (0: x, 1: y) of a pair:
  ``initial.rotor_velocity[1]``, ``initial.tilt[0]``;
* the derived names of the disk (:data:`~ambcontact.sweep.parameters.DERIVED`):
  ``kick.speed`` (m/s) and ``kick.direction_deg`` set ``initial.rotor_velocity``
  as ``v (cos a, sin a)``, the direction from +x in the fixed frame (the
  key mark at ``t = 0``); ``start.radius`` (m) and ``start.angle_deg`` set
  ``initial.rotor_position``. A part not varied keeps its base value.

Station names, ``machine.name`` and ``rotor.kind`` stay fixed (the names
label the outcomes). Varying ``machine.speed`` alone widens
``machine.max_speed`` to it when needed, as ``simulate --speed`` does.
Every name is checked against the base machine before the study starts
(:func:`check_machine_names`); each case is rebuilt from the machine
file's tables and validated as a whole (:func:`with_machine_parameters`),
so a case the machine refuses (a TDB clearance above the AMB air gap, gains
that do not levitate the rotor) raises a :class:`ParameterError` naming
the key, which a study records as an ``invalid`` case.

>>> from ambcontact.presets import machine
>>> from ambcontact.files.machine_file import default_run
>>> from ambcontact.sweep.machines import MachineCase
>>> base = MachineCase(machine("rigid-body"), default_run(machine("rigid-body")))
>>> case = with_machine_parameters(base, {"tdb[1].clearance": 2e-4, "kick.speed": 0.1,
...                                       "kick.direction_deg": 90.0})
>>> case.machine.tdbs[1].clearance, [round(v, 12) for v in case.run.initial.rotor_velocity]
(0.0002, [0.0, 0.1])
>>> named = with_machine_parameters(base, {"amb.de.proportional_gain": 1.5e4})
>>> named.machine.ambs[1].name, named.machine.ambs[1].proportional_gain
('de', 15000.0)
>>> check_machine_names(base, ["tdb.de.clearance"])  # doctest: +ELLIPSIS
Traceback (most recent call last):
...
ambcontact.errors.ParameterError: tdb.de.clearance = None: must be the name of a [[tdb]] \
of the machine: nde-tdb, de-tdb...
>>> check_machine_names(base, ["tdb[2].clearance"])  # doctest: +ELLIPSIS
Traceback (most recent call last):
...
ambcontact.errors.ParameterError: tdb[2].clearance = None: must be a station of the \
machine: it has 2 [[tdb]] (tdb[0] to tdb[1])...
"""

from __future__ import annotations

import difflib
import math
import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from ..errors import ParameterError
from ..machine import check_levitation
from .machines import MachineCase, case_from_dict
from .parameters import DERIVED, finite_number

#: Tables of a machine file that hold one set of keys.
TABLES = ("machine", "rotor", "solver", "initial", "amb_force", "tdb_whirl", "failure",
          "gravity", "shock", "spin", "thermal", "coastdown")
#: Arrays of tables of a machine file, one entry a station.
STATIONS = ("amb", "tdb", "unbalance")
#: Keys that cannot be varied, and why.
FIXED = {"name": "station and machine names label the outcomes",
         "kind": "a study varies one kind of rotor: run one study a kind"}

_PATH = re.compile(r"(?P<table>[A-Za-z_]+)(?:\[(?P<index>\d+)\])?\.(?P<key>[A-Za-z_]+)"
                   r"(?:\[(?P<part>\d+)\])?")
#: A station by its name: ``amb.nde.proportional_gain``.
_NAMED = re.compile(r"(?P<table>amb|tdb)\.(?P<station>[A-Za-z][A-Za-z0-9_-]*)"
                    r"\.(?P<key>[A-Za-z_]+)(?:\[(?P<part>\d+)\])?")
_EXAMPLES = ("a key of the machine file such as 'machine.speed', 'tdb[0].clearance', "
             "'tdb.de-tdb.clearance', 'unbalance[1].phase_deg', 'amb_force.amplitude' or "
             "'initial.rotor_velocity[1]', or one of " + ", ".join(DERIVED))


@dataclass(frozen=True)
class KeyPath:
    """Where a parameter sits in the machine file's tables."""

    table: str
    index: int | None
    key: str
    part: int | None
    station: str | None = None      # a station named, for its index to be found

    def container(self, tables: Mapping[str, Any]) -> Any:
        """The table (a dict) that holds :attr:`key`."""
        found = tables[self.table]
        return found if self.index is None else found[self.index]


def _parse(name: Any) -> KeyPath:
    if not isinstance(name, str):
        raise ParameterError("parameter", name, _EXAMPLES)
    match = _PATH.fullmatch(name)
    named = _NAMED.fullmatch(name) if match is None else None
    if match is None and named is None:
        raise ParameterError(name, None, _EXAMPLES)
    found = match or named
    index, part = (match.group("index") if match else None), found.group("part")
    return KeyPath(found.group("table"), None if index is None else int(index),
                   found.group("key"), None if part is None else int(part),
                   named.group("station") if named else None)


def _by_name(name: str, path: KeyPath, tables: Mapping[str, Any]) -> KeyPath:
    """``path`` with the index of the station it names."""
    names = [entry.get("name") for entry in tables.get(path.table, [])]
    if path.station not in names:
        raise ParameterError(name, None, f"the name of a [[{path.table}]] of the machine: "
                             + (", ".join(map(str, names)) if names else "it has none"))
    return KeyPath(path.table, names.index(path.station), path.key, path.part)


def _check_table(name: str, path: KeyPath, tables: Mapping[str, Any]) -> None:
    if path.table in STATIONS:
        count = len(tables.get(path.table, []))
        if path.index is None:
            by_name = (f" or by its name, {path.table}.NAME.{path.key}"
                       if path.table != "unbalance" else "")
            raise ParameterError(name, None, f"a station numbered from 0: write "
                                 f"{path.table}[0].{path.key}, ...{by_name} (the machine has "
                                 f"{count} [[{path.table}]])")
        if path.index >= count:
            have = f" ({path.table}[0] to {path.table}[{count - 1}])" if count else ""
            raise ParameterError(name, None, f"a station of the machine: it has {count} "
                                 f"[[{path.table}]]{have}")
    elif path.table in TABLES:
        if path.index is not None:
            raise ParameterError(name, None, f"a key of [{path.table}], written "
                                 f"{path.table}.{path.key} (one table, not an array)")
    else:
        close = difflib.get_close_matches(path.table, [*TABLES, *STATIONS], n=1, cutoff=0.6)
        guess = f"; did you mean '{close[0]}'?" if close else ""
        raise ParameterError(name, None, f"{_EXAMPLES}{guess} (tables: "
                             + ", ".join([*TABLES, *(f"{s}[k]" for s in STATIONS)]) + ")")


def _check_key(name: str, path: KeyPath, table: Mapping[str, Any]) -> None:
    where = path.table if path.index is None else f"{path.table}[{path.index}]"
    if path.key not in table:
        known = [k for k in table if k not in FIXED]
        close = difflib.get_close_matches(path.key, known, n=1, cutoff=0.6)
        guess = f"; did you mean '{where}.{close[0]}'?" if close else ""
        raise ParameterError(name, None, f"a key of [{where}]{guess} (known: "
                             + ", ".join(known) + ")")
    if path.key in FIXED:
        raise ParameterError(name, None, f"a key that can vary ({FIXED[path.key]})")
    value = table[path.key]
    if isinstance(value, list):
        if path.part is None:
            raise ParameterError(name, None, f"one component of the pair: {name}[0] (x) or "
                                 f"{name}[1] (y)" + (", or kick.* / start.*"
                                                     if path.table == "initial" else ""))
        if path.part >= len(value):
            raise ParameterError(name, None, f"a component {name.rsplit('[', 1)[0]}[0] "
                                 f"to [{len(value) - 1}]")
    elif path.part is not None:
        raise ParameterError(name, None, f"a key without a component: {where}.{path.key} is "
                             "one value")


def check_machine_names(base: MachineCase, names: Sequence[str]) -> None:
    """Raise a :class:`ParameterError` naming the first name that is no key of ``base``.

    Catches a misspelt or out-of-range key once, before a study starts.
    """
    tables = base.to_dict()
    for name in names:
        _locate(tables, name)


def _locate(tables: Mapping[str, Any], name: str) -> KeyPath | None:
    """Where ``name`` sits in ``tables`` (None for a derived name); refuses an unknown one."""
    if name in DERIVED:
        return None
    path = _parse(name)
    if path.station is not None:
        path = _by_name(name, path, tables)
    _check_table(name, path, tables)
    _check_key(name, path, path.container(tables))
    return path


def _polar(pair: Sequence[float]) -> dict[str, float]:
    x, y = pair
    return {"magnitude": math.hypot(x, y), "angle": math.degrees(math.atan2(y, x))}


def _plain(value: Any) -> Any:
    return value.item() if hasattr(value, "item") else value


def _set_derived(tables: dict[str, Any], values: Mapping[str, Any]) -> None:
    """Set the pairs the derived names (``kick.*``, ``start.*``) make from polar parts."""
    polar: dict[str, dict[str, float]] = {}
    for name, value in values.items():
        if name not in DERIVED:
            continue
        pair, part, _ = DERIVED[name]
        table, key = pair.split(".")
        parts = polar.setdefault(pair, _polar(tables[table][key]))
        parts[part] = finite_number(name, value)
    for pair, parts in polar.items():
        table, key = pair.split(".")
        a = math.radians(parts["angle"])
        tables[table][key] = [parts["magnitude"] * math.cos(a), parts["magnitude"] * math.sin(a)]


def _widen_speed_range(tables: dict[str, Any], values: Mapping[str, Any]) -> None:
    if "machine.speed" not in values or "machine.max_speed" in values:
        return
    head = tables["machine"]
    try:
        head["max_speed"] = max(float(head["max_speed"]), float(head["speed"]))
    except (TypeError, ValueError):  # a speed that is no number: the machine says so
        pass


def with_machine_parameters(base: MachineCase, values: Mapping[str, Any]) -> MachineCase:
    """``base`` with the named parameters set (see the module notes for names).

    Parameters
    ----------
    base : MachineCase
        The machine and run the study starts from.
    values : mapping
        Parameter name to value.

    Returns
    -------
    MachineCase
        The case, validated: the machine as a whole, its run against it
        (:meth:`~ambcontact.machine.MachineRun.check_against`) and its levitation
        (:func:`~ambcontact.machine.check_levitation`).

    Raises
    ------
    ParameterError
        For an unknown name, or a case the machine or its run refuses; the
        message names the key of the machine file.
    """
    tables = base.to_dict()
    for name, value in values.items():
        path = _locate(tables, name)
        if path is None:
            continue
        table = path.container(tables)
        if path.part is None:
            table[path.key] = _plain(value)
        else:
            table[path.key][path.part] = finite_number(name, value)
    _set_derived(tables, values)
    _widen_speed_range(tables, values)
    case = case_from_dict(tables, base.command)
    check_levitation(case.machine)
    return case
