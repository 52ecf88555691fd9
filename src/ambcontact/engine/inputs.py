"""Named inputs of a packed model: what control code sets by name, not by slot.

A run's synchronous AMB force and TDB whirl sit in slots of the packed
float parameters ``p`` (:mod:`ambcontact.physics.layout`); the
names here are those of the run's tables (``amb_force.amplitude``, ...). A
phase (deg) is written as its cosine and sine, as the compiled inputs read
it. A packed machine has ``set_input(p, name, value)``.

Examples
--------
>>> import numpy as np
>>> from ambcontact.physics import layout as ML
>>> p = np.zeros(ML.P_WHIRL_TIME + 1)
>>> set_input(p, ML, "amb_force.phase_deg", 90.0)
>>> round(float(p[ML.P_AMBF_COS]), 12), float(p[ML.P_AMBF_SIN])
(0.0, 1.0)
"""

from __future__ import annotations

import math
from types import ModuleType

import numpy as np

from ..errors import ParameterError

#: Each input's slots, by their names in a layout module (two: a phase's cosine and sine).
INPUTS: dict[str, tuple[str, ...]] = {
    "amb_force.amplitude": ("P_AMBF_AMP",),
    "amb_force.phase_deg": ("P_AMBF_COS", "P_AMBF_SIN"),
    "amb_force.ramp_start": ("P_AMBF_START",),
    "amb_force.ramp_time": ("P_AMBF_TIME",),
    "tdb_whirl.radius": ("P_WHIRL_RADIUS",),
    "tdb_whirl.phase_deg": ("P_WHIRL_COS", "P_WHIRL_SIN"),
    "tdb_whirl.ramp_start": ("P_WHIRL_START",),
    "tdb_whirl.ramp_time": ("P_WHIRL_TIME",),
}


def set_input(p: np.ndarray, layout: ModuleType, name: str, value: float) -> None:
    """Write input ``name`` (:data:`INPUTS`) into ``p`` at its slots in ``layout``.

    Raises
    ------
    ambcontact.errors.ParameterError
        For a name that is no input.
    """
    slots = INPUTS.get(name)
    if slots is None:
        raise ParameterError("input", name, "one of " + ", ".join(INPUTS))
    if len(slots) == 2:
        angle = math.radians(value)
        p[getattr(layout, slots[0])] = math.cos(angle)
        p[getattr(layout, slots[1])] = math.sin(angle)
    else:
        p[getattr(layout, slots[0])] = value

