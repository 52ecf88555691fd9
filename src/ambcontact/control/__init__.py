"""Contact detection and recovery supervisors, verified in closed loop.

The supervisor sees only what an AMB controller sees (sampled, noisy
displacements, its AMB force, the rotor's key-mark angle), detects
persistent contact, applies a recovery action and hands back to normal
levitation. Phases here are measured from the rotor's key mark (angle
``Omega t``), as everywhere; the supervisor does not know where the
unbalance sits, and estimates it.
"""

from typing import TYPE_CHECKING

from .._lazy import lazy_names
from .detector import ContactDetector, ContactState
from .estimator import MachineModel
from .policies import (
    POLICIES,
    RecoveryPolicy,
    amb_phase_choosing,
    open_loop_baseline,
    tdb_phase_choosing,
)
from .sensors import Measurement, Sensors
from .supervisor import Command, Mode, Supervisor

# The closed loops run the compiled engine and give xarray Datasets: loaded on first use, so
# that the supervisor's options and policies are known without them.
__getattr__, __dir__ = lazy_names(globals(), {
    **dict.fromkeys(["SupervisedRun", "recovery_summary", "simulate_supervised"],
                    ".closed_loop"),
    **dict.fromkeys(["SupervisedMachineRun", "simulate_supervised_machine"], ".machine_loop"),
})

if TYPE_CHECKING:
    from .closed_loop import SupervisedRun, recovery_summary, simulate_supervised
    from .machine_loop import SupervisedMachineRun, simulate_supervised_machine

__all__ = ["POLICIES", "Command", "ContactDetector", "ContactState", "MachineModel",
           "Measurement", "Mode", "RecoveryPolicy", "Sensors", "SupervisedMachineRun",
           "SupervisedRun", "Supervisor", "amb_phase_choosing", "open_loop_baseline",
           "recovery_summary", "simulate_supervised", "simulate_supervised_machine",
           "tdb_phase_choosing"]
