"""Scenarios as plain nested dicts, safe for JSON and TOML, and back.

The dict has one table per parameter type, named by the type's
``section`` (the same names as in error messages): ``rotor``, ``amb``,
``tdb``, ``contact`` (the machine, :class:`~ambcontact.engine.model.System`),
then ``initial``, ``amb_force``, ``tdb_whirl`` and ``solver``. Each table
holds every field of its type in SI units, angles in degrees; pairs
``(x, y)`` become lists. The ``amb`` table carries ``model = "linear"`` or
``model = "nonlinear"``. Phases of the control inputs are measured from
the unbalance force.

:func:`scenario_from_dict` is the exact inverse of :func:`scenario_to_dict`.
It also reads hand-written tables: a missing table or field takes its
default (the paper's data set), an unknown key raises a
:class:`~ambcontact.errors.ParameterError` naming its dotted path and the
closest known key, and so does a value of the wrong type.

>>> from ambcontact import presets
>>> d = scenario_to_dict(presets.paper("fig5"))
>>> d["amb"]["model"], d["amb_force"]["amplitude"], d["initial"]["rotor_velocity"]
('nonlinear', 270.0, [0.3, 0.0])
>>> scenario_from_dict(d) == presets.paper("fig5")
True
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from typing import Any

from ..engine.model import (
    TDB,
    Contact,
    InitialState,
    LinearAMB,
    NonlinearAMB,
    Rotor,
    Scenario,
    Solver,
    SynchronousAMBForce,
    System,
    TDBWhirl,
)
from ..errors import MISSING, ParameterError
from .tables import build, to_table, unknown_key

__all__ = ["AMB_MODELS", "SECTIONS", "scenario_from_dict", "scenario_to_dict"]

#: Tables of the machine (fields of :class:`~ambcontact.engine.model.System`), in file order.
_SYSTEM_SECTIONS: dict[str, type] = {"rotor": Rotor, "amb": NonlinearAMB, "tdb": TDB,
                                     "contact": Contact}
#: Tables of the run (the other fields of :class:`~ambcontact.engine.model.Scenario`).
_RUN_SECTIONS: dict[str, type] = {"initial": InitialState, "amb_force": SynchronousAMBForce,
                                  "tdb_whirl": TDBWhirl, "solver": Solver}
#: Every table name, in the order :func:`scenario_to_dict` writes them.
SECTIONS: tuple[str, ...] = (*_SYSTEM_SECTIONS, *_RUN_SECTIONS)
#: Values of ``amb.model`` and the AMB type each one selects.
AMB_MODELS: dict[str, type] = {"linear": LinearAMB, "nonlinear": NonlinearAMB}
_MODEL_KEY = "model"


def scenario_to_dict(scenario: Scenario) -> dict[str, dict[str, Any]]:
    """Every field of ``scenario`` as a nested dict of plain values.

    Parameters
    ----------
    scenario : Scenario
        The scenario to write.

    Returns
    -------
    dict
        ``{section: {field: value}}`` with the sections of :data:`SECTIONS`;
        values are floats, ints, bools, strings or lists of floats, so the
        dict can go straight to :func:`json.dumps` or a TOML writer. The
        ``amb`` table starts with ``model = "linear" | "nonlinear"``.

    Examples
    --------
    >>> from ambcontact import presets
    >>> d = scenario_to_dict(presets.paper("fig3"))
    >>> list(d)
    ['rotor', 'amb', 'tdb', 'contact', 'initial', 'amb_force', 'tdb_whirl', 'solver']
    >>> d["amb"]
    {'model': 'linear', 'natural_frequency': 638.0, 'damping_ratio': 0.086}
    """
    if not isinstance(scenario, Scenario):
        raise TypeError(f"scenario_to_dict() takes a Scenario, not {type(scenario).__name__}")
    system = scenario.system
    out: dict[str, dict[str, Any]] = {}
    for name in _SYSTEM_SECTIONS:
        out[name] = to_table(getattr(system, name))
    out["amb"] = {_MODEL_KEY: system.amb.kind, **out["amb"]}
    for name in _RUN_SECTIONS:
        out[name] = to_table(getattr(scenario, name))
    return out


def _build_amb(table: Any) -> LinearAMB | NonlinearAMB:
    if not isinstance(table, Mapping):
        raise ParameterError("amb", table, "a table of AMB fields with a 'model' key")
    if _MODEL_KEY not in table:
        raise ParameterError(f"amb.{_MODEL_KEY}", MISSING,
                             'write model = "nonlinear" (the 8-pole AMB under PID) or '
                             'model = "linear" (the linearised AMB) in [amb]')
    model = table[_MODEL_KEY]
    if not isinstance(model, str) or model not in AMB_MODELS:
        raise ParameterError(f"amb.{_MODEL_KEY}", model,
                             "one of " + ", ".join(repr(m) for m in AMB_MODELS))
    other_model = next(m for m in AMB_MODELS if m != model)
    theirs = {f.name for f in dataclasses.fields(AMB_MODELS[other_model])}

    def belongs_elsewhere(key: str) -> str:
        return f" (it belongs to amb.{_MODEL_KEY} = {other_model!r})" if key in theirs else ""

    return build(AMB_MODELS[model], "amb", table, skip=(_MODEL_KEY,), hint=belongs_elsewhere)


def scenario_from_dict(d: Mapping[str, Any]) -> Scenario:
    """The :class:`~ambcontact.engine.model.Scenario` described by a dict of tables.

    The exact inverse of :func:`scenario_to_dict`. Missing tables and
    fields take their defaults; an ``amb`` table needs its ``model`` key.

    Parameters
    ----------
    d : mapping
        ``{section: {field: value}}``, e.g. from :func:`json.load` or
        :func:`tomllib.load`.

    Returns
    -------
    Scenario

    Raises
    ------
    ParameterError
        For an unknown table or key (naming its dotted path, e.g.
        ``tdb.mount_stiffnes``, and the closest known key), a value of the
        wrong type or out of range, or inconsistent values.

    Examples
    --------
    >>> s = scenario_from_dict({"amb": {"model": "linear"}, "solver": {"t_end": 0.1}})
    >>> type(s.system.amb).__name__, s.solver.t_end
    ('LinearAMB', 0.1)
    >>> scenario_from_dict({"tdb": {"mount_stiffnes": 6e7}})
    Traceback (most recent call last):
    ...
    ambcontact.errors.ParameterError: tdb.mount_stiffnes = 60000000.0: must be a known key \
of [tdb]; did you mean 'mount_stiffness'? (known: mass, mount_stiffness, mount_damping, \
inner_radius, clearance, rigid)
    """
    if not isinstance(d, Mapping):
        raise ParameterError("scenario", d, "a table (dict) of sections: " + ", ".join(SECTIONS))
    for key in d:
        if key not in SECTIONS:
            raise unknown_key(str(key), d[key], str(key), list(SECTIONS), "a scenario",
                           what="table")
    parts: dict[str, Any] = {}
    for name, cls in _SYSTEM_SECTIONS.items():
        if name in d:
            parts[name] = _build_amb(d[name]) if name == "amb" else build(cls, name, d[name])
    system = System(**parts)
    runs = {name: build(cls, name, d[name]) for name, cls in _RUN_SECTIONS.items() if name in d}
    return Scenario(system=system, **runs)
