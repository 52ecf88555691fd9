"""ambcontact: rotors in active magnetic bearings that touch their touchdown bearings.

The main calls:

>>> from ambcontact import presets, simulate
>>> result = simulate(presets.paper("fig3"))
>>> round(float(abs(result.rotating_position[-1])) * 1e3, 3)  # contact-free radius, mm
0.166
"""

import logging

from . import presets
from .model import (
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
from .result import ContactEpisode, Result, Status
from .simulate import simulate

__version__ = "0.1.0"

# silent as a library: messages only where the application configures logging
logging.getLogger(__name__).addHandler(logging.NullHandler())

__all__ = [
    "TDB",
    "Contact",
    "ContactEpisode",
    "InitialState",
    "LinearAMB",
    "NonlinearAMB",
    "Result",
    "Rotor",
    "Scenario",
    "Solver",
    "Status",
    "SynchronousAMBForce",
    "System",
    "TDBWhirl",
    "presets",
    "simulate",
]
