"""Setting study parameters on a scenario by name.

A parameter name is either a field path ``section.field`` with the
sections of a scenario file (``rotor.speed``, ``amb_force.amplitude``,
``tdb_whirl.phase_deg``, ``solver.rtol`` ...), or one of the derived
names in :data:`DERIVED`, which set a pair field from polar parts:

* ``kick.speed`` (m/s) and ``kick.direction_deg``: the initial rotor
  velocity ``v (cos a, sin a)`` in the fixed frame, direction measured from
  +x (where the key mark points at ``t = 0``);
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

import dataclasses
import difflib
import math
from collections.abc import Mapping
from typing import Any

from ..engine.model import Scenario
from ..errors import ParameterError
from ..files.serialize import SECTIONS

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


_SYSTEM_PARTS = ("rotor", "amb", "tdb", "contact")


def _fields_of(base: Scenario, section: str) -> list[str]:
    obj = getattr(base.system, section) if section in _SYSTEM_PARTS else getattr(base, section)
    return [f.name for f in dataclasses.fields(obj)]


def check_names(base: Scenario, names: list[str] | tuple[str, ...]) -> None:
    """Raise a :class:`ParameterError` for a name that cannot set a field of ``base``.

    Catches a misspelt field once, before a study starts, instead of in
    every case.
    """
    for name in names:
        check_name(name)
        if name in DERIVED:
            continue
        section, key = name.split(".", 1)
        known = _fields_of(base, section)
        if key == "model" and section == "amb":
            raise ParameterError(name, None, "a field; to vary the AMB model run two studies")
        if key not in known:
            close = difflib.get_close_matches(key, known, n=1, cutoff=0.6)
            guess = f"; did you mean '{section}.{close[0]}'?" if close else ""
            raise ParameterError(name, None, f"a field of [{section}]{guess} (known: "
                                 + ", ".join(known) + ")")


def _polar_parts(pair: tuple[float, float]) -> dict[str, float]:
    x, y = pair
    return {"magnitude": math.hypot(x, y), "angle": math.degrees(math.atan2(y, x))}


def _plain(value: Any) -> Any:
    return value.item() if hasattr(value, "item") else value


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
    check_names(base, list(values))
    changes: dict[str, dict[str, Any]] = {}
    polar: dict[str, dict[str, float]] = {}
    for name, value in values.items():
        if name in DERIVED:
            path, part, _ = DERIVED[name]
            section, key = path.split(".")
            parts = polar.setdefault(path, _polar_parts(getattr(getattr(base, section), key)))
            parts[part] = finite_number(name, value)
            continue
        section, key = name.split(".", 1)
        changes.setdefault(section, {})[key] = _plain(value)
    for path, parts in polar.items():
        section, key = path.split(".")
        a = math.radians(parts["angle"])
        changes.setdefault(section, {})[key] = (parts["magnitude"] * math.cos(a),
                                                parts["magnitude"] * math.sin(a))
    # replace only the parts that change: each is validated on its own, then
    # the scenario once more for the cross-field checks
    system = {s: getattr(base.system, s).replace(**f) for s, f in changes.items()
              if s in _SYSTEM_PARTS}
    run = {s: getattr(base, s).replace(**f) for s, f in changes.items() if s not in _SYSTEM_PARTS}
    return base.replace(system=base.system.replace(**system) if system else base.system, **run)


def finite_number(name: str, value: Any) -> float:
    """``value`` as a finite float, or a :class:`ParameterError` naming ``name``."""
    try:
        number = float(value)
    except (TypeError, ValueError):
        raise ParameterError(name, value, "a number") from None
    if not math.isfinite(number):
        raise ParameterError(name, value, "a finite number")
    return number
