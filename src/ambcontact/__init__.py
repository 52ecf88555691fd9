"""ambcontact: rotors in active magnetic bearings that touch their touchdown bearings.

The main calls:

>>> from ambcontact import presets, simulate
>>> result = simulate(presets.paper("fig3"))
>>> round(float(abs(result.rotating_position[-1])) * 1e3, 3)  # contact-free radius, mm
0.166

The layers, lowest first (each imports only those before it; see
``docs/design.md#architecture``):

- :mod:`ambcontact.physics`: compiled force kernels and the state layout;
- :mod:`ambcontact.engine`: parameter types, packing, the integrator, runs, results;
- :mod:`ambcontact.presets`, :mod:`ambcontact.theory`: shipped cases, closed forms;
- :mod:`ambcontact.files`: scenario and results files;
- :mod:`ambcontact.sweep`, :mod:`ambcontact.control`: studies, the recovery supervisor;
- :mod:`ambcontact.report`: figures, the paper job, HTML reports;
- :mod:`ambcontact.cli`: the command line.

:mod:`ambcontact.crosscheck` is the independent plain-numpy model the tests
compare the engine with.
"""

import importlib
import logging

from . import presets
from ._version import __version__
from .engine.model import (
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
from .engine.result import ContactEpisode, Result, Status
from .engine.simulate import simulate

# silent as a library: messages only where the application configures logging
logging.getLogger(__name__).addHandler(logging.NullHandler())

#: Short names of modules, loaded on first use (``ambcontact.plotting``
#: would otherwise import matplotlib with the package).
_MODULE_ALIASES = {
    "analysis": "ambcontact.engine.analysis",
    "plotting": "ambcontact.report.figures",
    "io": "ambcontact.files.results",
    "scenario_file": "ambcontact.files.scenario_file",
    "theory": "ambcontact.theory",
    "control": "ambcontact.control",
    "sweep": "ambcontact.sweep",
}


def __getattr__(name: str):
    """Load a module named in ``_MODULE_ALIASES`` on first access (PEP 562)."""
    if name in _MODULE_ALIASES:
        module = importlib.import_module(_MODULE_ALIASES[name])
        globals()[name] = module
        return module
    raise AttributeError(f"module 'ambcontact' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_MODULE_ALIASES))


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
    "__version__",
    "presets",
    "simulate",
]
