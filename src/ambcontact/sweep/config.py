"""Study files: a custom parameter study described in TOML.

A study file names its base scenario and its cases::

    name = "unbalance-vs-kick"        # optional
    [base]
    case = "fig4"                     # a paper case (default fig4), or
    # file = "scenario.toml"          # a scenario or machine file (relative to this file)
    [base.solver]                     # then any scenario tables, overriding the base
    t_end = 0.3

    [grid]                            # every combination of the axes ...
    "rotor.unbalance_force" = {start = 300.0, stop = 600.0, num = 16}
    "kick.direction_deg" = [0.0, 90.0, 180.0, 270.0]

    # ... or [sample] with n, seed and [sample.ranges], or [[cases]] tables.

Parameter names are those of :mod:`ambcontact.sweep.parameters`. A base
``file`` that is a machine file (:func:`~ambcontact.files.machine_file.is_machine_file`)
makes a machine study (``command = "coastdown"`` in ``[base]`` runs each case as a
whole coast-down, :mod:`ambcontact.sweep.coastdowns`): ``[base.machine]``, ``[base.rotor]``,
``[base.solver]``, ``[base.initial]`` and ``[base.amb_force]`` then override
the machine file's tables, and the parameters are the machine file's paths
(:mod:`ambcontact.sweep.machine_parameters`, e.g. ``"tdb[0].clearance"``).
Every error names the key in the file. The number of cases is checked against
the limits (:mod:`ambcontact.sweep.limits`) from the axis lengths, before
any axis is made.

>>> study = study_from_toml('''
... [base]
... case = "fig1"
... [base.solver]
... t_end = 0.1
... [grid]
... "kick.speed" = {start = 0.0, stop = 0.3, num = 4}
... ''')
>>> study.n_cases, study.base.solver.t_end
(4, 0.1)
"""

from __future__ import annotations

import math
import os
import tomllib
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from ..engine.model import Scenario
from ..errors import AmbContactError, ParameterError
from ..files.machine_file import is_machine_file
from ..files.serialize import scenario_from_dict, scenario_to_dict
from ..files.tables import read_text
from ..presets import PAPER_CASES, paper
from .limits import Limits, check_cases
from .machines import MachineCase, load_machine_case
from .spaces import CaseList, Grid, RandomSample
from .study import Study

_TOP_KEYS = ("name", "base", "grid", "sample", "cases")


def _axis_length(name: str, spec: Any) -> int:
    """How many values an axis of ``[grid]`` has, without making them."""
    if isinstance(spec, Mapping):
        unknown = set(spec) - {"start", "stop", "num"}
        if unknown or not {"start", "stop", "num"} <= set(spec):
            raise ParameterError(f"grid.{name}", dict(spec),
                                 "a list of values or a table {start, stop, num}")
        num = spec["num"]
        if isinstance(num, bool) or not isinstance(num, int) or num < 1:
            raise ParameterError(f"grid.{name}.num", num, "a whole number >= 1")
        return num
    if isinstance(spec, (list, tuple)):
        if not spec:
            # found by fuzzing: an empty axis made the study 0 cases long, so the size
            # checks passed and the other axes were then made, however long
            raise ParameterError(f"grid.{name}", [], "a list of at least one value")
        return len(spec)
    return 1


def _axis_values(name: str, spec: Any) -> Any:
    if isinstance(spec, Mapping):
        num = _axis_length(name, spec)
        try:
            return np.linspace(float(spec["start"]), float(spec["stop"]), num)
        except (TypeError, ValueError):
            raise ParameterError(f"grid.{name}", dict(spec), "numbers for start and stop"
                                 ) from None
    return spec


def _from_file(file: Any, folder: Path, tables: dict[str, Any],
               command: str | None = None) -> Scenario | MachineCase:
    """The base a ``[base] file`` names: a machine file's machine, else a scenario file's."""
    from ..files.scenario_file import load_scenario

    if not isinstance(file, str):
        raise ParameterError("base.file", file, "a path to a scenario or machine file")
    if is_machine_file(folder / file):
        return load_machine_case(folder / file, tables, command or "simulate")
    if command is not None:
        raise ParameterError("base.command", command, "given with a machine file only "
                             f"({file} is a scenario of the disk)")
    return _with_tables(load_scenario(folder / file), tables)


def _with_tables(start: Scenario, table: Mapping[str, Any]) -> Scenario:
    """``start`` with the scenario tables of ``[base]`` overriding its own."""
    tables = scenario_to_dict(start)
    for section, fields in table.items():
        if not isinstance(fields, Mapping):
            raise ParameterError(f"base.{section}", fields, "a table of scenario fields")
        if section == "amb" and "model" in fields and fields["model"] != tables["amb"]["model"]:
            tables["amb"] = {}
        tables.setdefault(section, {}).update(fields)
    return scenario_from_dict(tables)


def _base(table: Any, folder: Path) -> Scenario | MachineCase:
    if table is None:
        return paper("fig4")
    if not isinstance(table, Mapping):
        raise ParameterError("base", table, "a table with case or file, and scenario tables")
    table = dict(table)
    case, file = table.pop("case", None), table.pop("file", None)
    command = table.pop("command", None)
    if case is not None and file is not None:
        raise ParameterError("base.file", file, "given alone (not with base.case)")
    if file is not None:
        return _from_file(file, folder, table, command)
    if command is not None:
        raise ParameterError("base.command", command, "given with a machine file (base.file)")
    case = "fig4" if case is None else case
    if case not in PAPER_CASES:
        raise ParameterError("base.case", case, "one of " + ", ".join(PAPER_CASES))
    return _with_tables(paper(case), table)


def _space(doc: Mapping[str, Any], limits: Limits) -> Grid | CaseList | RandomSample:
    given = [k for k in ("grid", "sample", "cases") if k in doc]
    if len(given) != 1:
        raise ParameterError("study", given or None,
                             "exactly one of [grid], [sample] or [[cases]]")
    kind = given[0]
    spec = doc[kind]
    if kind == "grid":
        if not isinstance(spec, Mapping):
            raise ParameterError("grid", spec, "a table of parameter = values")
        shape = [_axis_length(k, v) for k, v in spec.items()]
        check_cases(math.prod(shape), limits, shape)
        try:
            return Grid({k: _axis_values(k, v) for k, v in spec.items()})
        except ParameterError as exc:
            if exc.field.startswith("grid"):
                raise
            raise ParameterError(f"grid.{exc.field}", exc.value, exc.allowed) from None
    if kind == "cases":
        if isinstance(spec, list):
            check_cases(len(spec), limits)
        return CaseList(spec)
    if not isinstance(spec, Mapping) or set(spec) - {"n", "seed", "ranges"}:
        raise ParameterError("sample", spec, "a table with n, seed and [sample.ranges]")
    sample = RandomSample(spec.get("ranges"), spec.get("n"), spec.get("seed", 0))
    check_cases(sample.n_cases, limits)  # the values are drawn only when used
    return sample


def study_from_toml(text: str, folder: str | os.PathLike = ".",
                    limits: Limits | None = None) -> Study:
    """The study a TOML study file describes (``folder`` anchors relative paths).

    ``limits`` (default :class:`~ambcontact.sweep.limits.Limits`) bound its
    number of cases, checked before its axes are made.
    """
    try:
        doc = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ParameterError("study file", "not valid TOML", f"valid TOML ({exc})") from None
    for key in doc:
        if key not in _TOP_KEYS:
            raise ParameterError(key, doc[key], "a key of a study file: " + ", ".join(_TOP_KEYS))
    name = doc.get("name", "custom")
    if not isinstance(name, str) or not name:
        raise ParameterError("name", name, "a non-empty string")
    space = _space(doc, Limits() if limits is None else limits)
    return Study(name, _base(doc.get("base"), Path(folder)), space)


class StudyFileError(AmbContactError):
    """A study file cannot be read (missing, not a regular file, too large, not UTF-8)."""


def load_study(path: str | os.PathLike, limits: Limits | None = None) -> Study:
    """Read a study file (see the module notes)."""
    path = Path(path)
    return study_from_toml(read_text(path, StudyFileError, "study"), path.parent, limits)
