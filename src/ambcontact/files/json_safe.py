"""Valid JSON of every summary: non-finite numbers become null.

JSON has no NaN or Infinity (Python's :mod:`json` writes them, and most
other readers then refuse the whole document). Every command and file that
prints JSON goes through :func:`to_json`: NaN and infinities become
``null``, numpy scalars and arrays plain numbers and lists, tuples lists;
anything else that JSON cannot hold is an error rather than a bad file.

>>> import math
>>> import numpy as np
>>> to_json({"mean": math.nan, "peak": np.float64(3.5), "window": (1, np.inf)}, indent=None)
'{"mean": null, "peak": 3.5, "window": [1, null]}'
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping
from typing import Any

import numpy as np

__all__ = ["json_safe", "to_json"]


def json_safe(value: Any) -> Any:
    """A copy of ``value`` that :func:`json.dumps` writes as valid JSON.

    Non-finite floats become None; numpy scalars and arrays become Python
    numbers and lists; tuples become lists; mapping keys are kept.
    """
    if isinstance(value, bool | None | str):
        return value
    if isinstance(value, np.ndarray):
        return json_safe(value.tolist())
    if isinstance(value, np.generic):
        value = value.item()
    if isinstance(value, float):
        return value if math.isfinite(value) else None
    if isinstance(value, Mapping):
        return {k: json_safe(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [json_safe(v) for v in value]
    return value


def to_json(value: Any, indent: int | None = 2) -> str:
    """``value`` as JSON text, non-finite numbers as null (see :func:`json_safe`).

    Raises
    ------
    ValueError
        A non-finite number survived the conversion (never, by construction).
    TypeError
        A value JSON cannot hold.
    """
    return json.dumps(json_safe(value), indent=indent, allow_nan=False)
