"""Shared histories of a machine: run once the part many runs have in common, continue each.

As for the disk (:mod:`ambcontact.engine.checkpoint`): a study that varies
only a machine's synchronous AMB force or TDB whirl (a recovery map)
repeats the same run up to the moment they switch on. :func:`history_of`
names that common part, the run with those inputs removed and ending at
the earliest ramp start; :func:`ambcontact.machine.transient.checkpoint`
runs it once, and ``simulate_machine(machine, run, start=checkpoint)``
continues from there.
The integrator stops on every input breakpoint and restarts there, so the
continued run takes the steps a run from ``t = 0`` takes: the results are
identical, not merely close (``docs/design.md#whole-machines``).

>>> from ambcontact import presets
>>> from ambcontact.machine import MachineInitial, MachineRun, StationForce, simulate_machine
>>> from ambcontact.machine.transient import checkpoint
>>> from ambcontact.engine.model import Solver
>>> run = MachineRun(solver=Solver(t_end=0.1), initial=MachineInitial(rotor_velocity=(0.3, 0.0)),
...                  amb_force=StationForce(station="de", amplitude=30.0, ramp_start=0.05,
...                                         ramp_time=0.02))
>>> machine = presets.machine("rigid-body")
>>> history_of(run).solver.t_end     # the AMB force ramp starts at 0.05 s
0.05
>>> whole = simulate_machine(machine, run)
>>> resumed = simulate_machine(machine, run, start=checkpoint(machine, history_of(run)))
>>> bool((whole.states == resumed.states).all())
True
"""

from __future__ import annotations

from dataclasses import dataclass

from ..engine.checkpoint import input_starts
from ..engine.runs import RunState
from ..errors import ParameterError
from .machine import Machine
from .run import MachineRun, StationForce, StationWhirl


@dataclass(frozen=True, eq=False)
class MachineCheckpoint:
    """A machine's run stopped at the end of ``history``, ready to be continued.

    Attributes
    ----------
    machine : Machine
    history : MachineRun
        What was run: the run without its AMB force and TDB whirl, ending where they
        begin in the runs that continue it.
    run : RunState
        The integrator's state and the output so far.
    """

    machine: Machine
    history: MachineRun
    run: RunState

    @property
    def t(self) -> float:
        """Time the checkpoint was taken (s)."""
        return float(self.run.t_final)


def history_of(run: MachineRun) -> MachineRun | None:
    """The common part of ``run``: no AMB force or TDB whirl, ending at the earliest ramp
    start; None when no input starts after ``t = 0``, or when the run acts on the state
    on its own (a failure that holds a value or restarts: not shared yet)."""
    t = min(input_starts(run), default=0.0)
    if t <= 0.0 or run.failure.holds or run.failure.restarts:
        return None
    return run.replace(amb_force=StationForce(), tdb_whirl=StationWhirl(),
                       solver=run.solver.replace(t_end=t))


def continued_run(machine: Machine, run: MachineRun, start: MachineCheckpoint) -> RunState:
    """The run state ``simulate_machine(machine, run, start=...)`` continues from, after
    checking that it is this run's own history."""
    if not isinstance(start, MachineCheckpoint):
        raise TypeError(f"start must be a MachineCheckpoint, not {type(start).__name__}")
    if start.machine != machine or history_of(run) != start.history:
        raise ParameterError("start", f"a checkpoint at t = {start.t} s",
                             "the checkpoint of this machine's and run's own history "
                             "(history_of(run))")
    return start.run.copy()
