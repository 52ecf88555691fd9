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

import logging
from typing import TYPE_CHECKING

from ._lazy import lazy_names
from ._version import __version__

# silent as a library: messages only where the application configures logging
logging.getLogger(__name__).addHandler(logging.NullHandler())

#: The public names and where each lives: loaded on first use (PEP 562), so that
#: ``import ambcontact`` (and ``ambcontact --help``) does not pay for numpy and the compiled
#: engine until a name is reached for.
_NAMES = {
    **dict.fromkeys(["TDB", "Contact", "InitialState", "LinearAMB", "NonlinearAMB", "Rotor",
                     "Scenario", "Solver", "SynchronousAMBForce", "System", "TDBWhirl"],
                    ".engine.model"),
    **dict.fromkeys(["ContactEpisode", "Result", "Status"], ".engine.result"),
    "simulate": ".machine.scenario_run",
}
#: Short names of modules, loaded on first use (``ambcontact.plotting``
#: would otherwise import matplotlib with the package).
_MODULE_ALIASES = {
    "presets": ".presets",
    "analysis": ".engine.analysis",
    "plotting": ".report.figures",
    "io": ".files.results",
    "scenario_file": ".files.scenario_file",
    "theory": ".theory",
    "control": ".control",
    "sweep": ".sweep",
}

__getattr__, __dir__ = lazy_names(globals(), _NAMES, _MODULE_ALIASES)

if TYPE_CHECKING:  # what the names are, for type checkers and editors
    from . import presets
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
    from .machine.scenario_run import simulate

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
