"""Field checks shared by the frozen parameter types of :mod:`ambcontact.engine.model`.

Each dataclass field declares its check and unit in its metadata; the
:class:`Validated` mixin runs them all when an instance is built, so an
invalid object can never exist.
"""

from __future__ import annotations

import dataclasses
import math
import numbers
from collections.abc import Callable
from typing import Any, ClassVar

from ..errors import ParameterError

Check = Callable[[str, Any], None]

#: Physical ranges shared by many fields (``docs/design.md#input-ranges-and-run-cost``):
#: the longest rotor or axial position (m), the stiffest spring (N/m) any machine has, and
#: the latest time (s) an input may act at (11.6 days).
MAX_LENGTH = 100.0
MAX_STIFFNESS = 1e13
MAX_TIME = 1e6


def _is_real(value: Any) -> bool:
    """A real number (numpy's scalars too), not a bool."""
    if type(value) is float or type(value) is int:    # the common case, without the ABC
        return True
    return (isinstance(value, numbers.Real) and not isinstance(value, bool)
            and type(value).__name__ != "bool")


def _plain(value: Any) -> Any:
    """A real number as Python's int or float (numpy scalars from Python code); else as is."""
    if not _is_real(value) or type(value) in (int, float):
        return value
    return int(value) if isinstance(value, numbers.Integral) else float(value)


def _real(path: str, value: Any, unit: str, lo: float, hi: float,
          lo_open: bool, hi_open: bool, what: str) -> None:
    try:
        ok = _is_real(value) and math.isfinite(value)
    except OverflowError:  # an int too large for a float
        ok = False
    if ok:
        ok = (value > lo if lo_open else value >= lo) and (value < hi if hi_open else value <= hi)
    if not ok:
        raise ParameterError(path, value, f"{what}{f' ({unit})' if unit else ''}")


def positive(unit: str = "") -> Check:
    """A finite number > 0."""
    return lambda p, v: _real(p, v, unit, 0.0, math.inf, True, True, "a finite number > 0")


def nonnegative(unit: str = "") -> Check:
    """A finite number >= 0."""
    return lambda p, v: _real(p, v, unit, 0.0, math.inf, False, True, "a finite number >= 0")


def finite(unit: str = "") -> Check:
    """Any finite number."""
    return lambda p, v: _real(p, v, unit, -math.inf, math.inf, True, True, "a finite number")


def between(lo: float, hi: float, unit: str = "", *, lo_open: bool = False,
            hi_open: bool = False) -> Check:
    """A finite number in the interval [lo, hi] (ends open on request)."""
    left = "(" if lo_open else "["
    right = ")" if hi_open else "]"
    text = f"a finite number in {left}{lo:g}, {hi:g}{right}"
    return lambda p, v: _real(p, v, unit, lo, hi, lo_open, hi_open, text)


def zero_or_between(lo: float, hi: float, unit: str = "") -> Check:
    """0 (the field's "off" or "rigid"), or a finite number in [lo, hi]: a physical range
    whose small end is not 0, for a field where 0 means something else."""
    text = f"0 or a finite number in [{lo:g}, {hi:g}]"

    def check(path: str, value: Any) -> None:
        if _is_real(value) and value == 0:
            return
        _real(path, value, unit, lo, hi, False, False, text)
    return check


def one_of(*choices: str) -> Check:
    """One of the given strings."""
    def check(path: str, value: Any) -> None:
        if value not in choices:
            raise ParameterError(path, value, "one of " + ", ".join(repr(c) for c in choices))
    return check


def boolean() -> Check:
    """True or False."""
    def check(path: str, value: Any) -> None:
        if not isinstance(value, bool):
            raise ParameterError(path, value, "true or false")
    return check


def point(unit: str = "", bound: float = math.inf) -> Check:
    """A pair (x, y) of finite numbers, each within ``+-bound`` (a physical range)."""
    within = "" if math.isinf(bound) else f" within +-{bound:g}"

    def check(path: str, value: Any) -> None:
        ok = isinstance(value, (tuple, list)) and len(value) == 2
        if ok:
            try:
                ok = all(_is_real(c) and math.isfinite(c) and abs(c) <= bound for c in value)
            except OverflowError:  # an int too large for a float
                ok = False
        if not ok:
            raise ParameterError(path, value,
                                 f"a pair [x, y] of finite numbers{within} ({unit})")
    return check


def param(default: Any, check: Check, doc: str, unit: str = "") -> Any:
    """A dataclass field carrying its check, unit and one-line description."""
    return dataclasses.field(default=default,
                             metadata={"check": check, "unit": unit, "doc": doc})


class Validated:
    """Mixin: run every field's check after ``__init__``.

    Subclasses set ``section`` to the name used in error messages and
    scenario files (``"rotor"``, ``"tdb"``, ...).
    """

    section: ClassVar[str] = ""

    def __post_init__(self) -> None:
        for f in dataclasses.fields(self):  # type: ignore[arg-type]
            check = f.metadata.get("check")
            value = getattr(self, f.name)
            if isinstance(value, (list, tuple)) and check is not None:
                # Lists arrive from TOML; store tuples so instances stay hashable.
                value = tuple(_plain(v) for v in value)
                object.__setattr__(self, f.name, value)
            elif _is_real(value) and type(value) not in (int, float):
                value = _plain(value)  # numpy scalars: stored as Python numbers
                object.__setattr__(self, f.name, value)
            if check is not None:
                check(f"{self.section}.{f.name}", value)
            if _is_real(value) and not isinstance(value, float) and f.metadata.get("unit"):
                object.__setattr__(self, f.name, float(value))
        self._check_consistency()

    def _check_consistency(self) -> None:
        """Cross-field checks; overridden where a type has any."""

    def replace(self, **changes: Any) -> Any:
        """A copy with some fields changed, validated again.

        Examples
        --------
        >>> from ambcontact.engine.model import Rotor
        >>> Rotor().replace(speed=1200.0).speed
        1200.0
        """
        return dataclasses.replace(self, **changes)  # type: ignore[type-var]
