"""Setting study parameters on a scenario by name.

A parameter name is either a field path ``section.field`` with the
sections of a scenario file (``rotor.speed``, ``amb_force.amplitude``,
``tdb_whirl.phase_deg``, ``solver.rtol`` ...), or one of the derived
names in :data:`DERIVED`, which set a pair field from polar parts:

* ``kick.speed`` (m/s) and ``kick.direction_deg``: the initial rotor
  velocity ``v (cos a, sin a)`` in the fixed frame, direction measured from
  +x (where the unbalance force points at ``t = 0`` when ``phi_u = 0``);
* ``start.radius`` (m) and ``start.angle_deg``: the initial rotor position.

A derived part that is not varied keeps its value in the base scenario.
All changes of one case are applied together and validated once, so
their order does not matter.

>>> from ambcontact import presets
>>> s = with_parameters(presets.paper("fig4"), {"kick.direction_deg": 90.0,
...                                              "amb_force.amplitude": 100.0})
>>> [round(v, 12) for v in s.initial.rotor_velocity], s.amb_force.amplitude
([0.0, 0.3], 100.0)
"""

from __future__ import annotations

import difflib
import math
from collections.abc import Mapping
from typing import Any

from ..errors import ParameterError
from ..model import Scenario
from ..serialize import SECTIONS, scenario_from_dict, scenario_to_dict

#: Derived parameter names: (the pair field they set, polar part, unit).
DERIVED: dict[str, tuple[str, str, str]] = {
    "kick.speed": ("initial.rotor_velocity", "magnitude", "m/s"),
    "kick.direction_deg": ("initial.rotor_velocity", "angle", "deg"),
    "start.radius": ("initial.rotor_position", "magnitude", "m"),
    "start.angle_deg": ("initial.rotor_position", "angle", "deg"),
}


def check_name(name: Any) -> str:
    """``name`` if it can name a parameter; a :class:`ParameterError` otherwise.

    Field names are checked against the scenario when a case is built;
    this catches what can never work (no section, unknown section).
    """
    if not isinstance(name, str):
        raise ParameterError("parameter", name, "a string such as 'amb_force.amplitude'")
    if name in DERIVED:
        return name
    section, _, key = name.partition(".")
    if not key or section not in SECTIONS:
        raise ParameterError(name, None, "a parameter 'section.field' with a section among "
                             + ", ".join(SECTIONS) + ", or one of " + ", ".join(DERIVED))
    return name


def check_names(base: Scenario, names: list[str] | tuple[str, ...]) -> None:
    """Raise a :class:`ParameterError` for a name that cannot set a field of ``base``.

    Catches a misspelt field once, before a study starts, instead of in
    every case.
    """
    tables = scenario_to_dict(base)
    for name in names:
        check_name(name)
        if name in DERIVED:
            continue
        section, key = name.split(".", 1)
        known = [k for k in tables[section] if k != "model"]
        if key not in known:
            close = difflib.get_close_matches(key, known, n=1, cutoff=0.6)
            guess = f"; did you mean '{section}.{close[0]}'?" if close else ""
            raise ParameterError(name, None, f"a field of [{section}]{guess} (known: "
                                 + ", ".join(known) + ")")


def _polar_parts(pair: list[float]) -> dict[str, float]:
    x, y = pair
    return {"magnitude": math.hypot(x, y), "angle": math.degrees(math.atan2(y, x))}


def with_parameters(base: Scenario, values: Mapping[str, Any]) -> Scenario:
    """``base`` with the named parameters set (see the module notes for names).

    Parameters
    ----------
    base : Scenario
        The scenario the study starts from.
    values : mapping
        Parameter name to value.

    Raises
    ------
    ParameterError
        For an unknown name or a value the model does not allow; the
        message names the parameter.
    """
    tables = scenario_to_dict(base)
    polar: dict[str, dict[str, float]] = {}
    for name, value in values.items():
        check_name(name)
        if name in DERIVED:
            path, part, _ = DERIVED[name]
            section, key = path.split(".")
            parts = polar.setdefault(path, _polar_parts(tables[section][key]))
            parts[part] = _number(name, value)
            continue
        section, key = name.split(".", 1)
        if key == "model" and section == "amb":
            raise ParameterError(name, value, "a field; to vary the AMB model run two studies")
        tables[section][key] = value.item() if hasattr(value, "item") else value
    for path, parts in polar.items():
        section, key = path.split(".")
        a = math.radians(parts["angle"])
        tables[section][key] = [parts["magnitude"] * math.cos(a), parts["magnitude"] * math.sin(a)]
    return scenario_from_dict(tables)


def _number(name: str, value: Any) -> float:
    try:
        number = float(value)
    except (TypeError, ValueError):
        raise ParameterError(name, value, "a number") from None
    if not math.isfinite(number):
        raise ParameterError(name, value, "a finite number")
    return number
