"""Whole machines: rotor models, AMB/TDB/unbalance stations, their linear system and modes.

A :class:`~ambcontact.machine.machine.Machine` is a rotor (a rigid disk, or a
rigid body that translates and tilts, with gyroscopic coupling) with any
number of AMB, TDB and unbalance stations at axial positions. Its linear
system at a spin speed (:mod:`.linear`) gives the closed-loop modes, the
Campbell diagram and the levitation check (:mod:`.modes`);
:func:`~.transient.simulate_machine` runs its transient with contact at
every TDB plane (:mod:`ambcontact.machine.layout`, :mod:`ambcontact.machine.packing`,
:mod:`ambcontact.machine.run`). Conventions:
``docs/design.md#whole-machines``.

>>> from ambcontact.presets import machine
>>> m = machine("rigid-body")
>>> found = modes(m)
>>> [round(f) for f in found.natural_frequencies_rad_s], found.whirl[:2]
([301, 301, 363, 405], ('forward', 'backward'))
"""

from typing import TYPE_CHECKING

from .._lazy import lazy_names
from .coastdown import CoastDown, Thermal
from .controllers import LinearController
from .drop import AMBFailure, Gravity, Shock, Spin
from .linear import LinearSystem, linear_system
from .machine import Machine
from .modes import Modes, campbell, check_levitation, modes
from .rotors import RigidBodyRotor, RigidDiskRotor, RotorModel
from .run import MachineInitial, MachineRun, StationForce, StationWhirl
from .shaft import ShaftDisk, ShaftRotor, ShaftSection
from .stations import AMBStation, TDBStation, Unbalance

# The transient loads the compiled engine (numba): only when a caller reaches for it, so that
# reading a machine file or its modes does not pay for that.
__getattr__, __dir__ = lazy_names(globals(), dict.fromkeys(
    ["MachineResult", "TDBTrace", "simulate_machine"], ".transient"))

if TYPE_CHECKING:
    from .transient import MachineResult, TDBTrace, simulate_machine

__all__ = [
    "AMBFailure",
    "AMBStation",
    "CoastDown",
    "Gravity",
    "LinearController",
    "LinearSystem",
    "Machine",
    "MachineInitial",
    "MachineResult",
    "MachineRun",
    "Modes",
    "RigidBodyRotor",
    "RigidDiskRotor",
    "RotorModel",
    "ShaftDisk",
    "ShaftRotor",
    "ShaftSection",
    "Shock",
    "Spin",
    "StationForce",
    "StationWhirl",
    "TDBStation",
    "TDBTrace",
    "Thermal",
    "Unbalance",
    "campbell",
    "check_levitation",
    "linear_system",
    "modes",
    "simulate_machine",
]
