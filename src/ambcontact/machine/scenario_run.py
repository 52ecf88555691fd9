"""A scenario of the paper's disk run on the one engine, its results in the disk's terms.

:func:`simulate` reads a :class:`~ambcontact.engine.model.Scenario` into a
machine (:func:`~.disk_scenario.disk_machine`), runs it on the machine
engine (:func:`~.transient.simulate_machine`) and returns the scenario's
:class:`~ambcontact.engine.result.Result`: the disk's time histories, its
final state in the machine's layout (``docs/design.md#the-papers-disk-as-a-machine``).
:func:`checkpoint` runs a scenario's shared history once
(:func:`ambcontact.engine.checkpoint.history_of`), and ``simulate(case,
start=...)`` continues from it with the same steps as a whole run.

>>> from ambcontact import presets
>>> result = simulate(presets.paper("fig3"))
>>> result.status.ok, result.in_contact_at_end, result.layout.names[:4]
(True, False, ('q:x', 'q:y', 'dq:x', 'dq:y'))
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from ..engine.checkpoint import history_of
from ..engine.model import Scenario
from ..engine.result import Result
from ..errors import Interrupted, ParameterError
from .checkpoint import MachineCheckpoint
from .disk_scenario import AMB_NAME, disk_machine
from .machine import Machine
from .run import MachineRun, StationForce, StationWhirl
from .transient import MachineResult, simulate_machine
from .transient import checkpoint as machine_checkpoint
from .transient import evaluation_kind as machine_evaluation_kind


@dataclass(frozen=True, eq=False)
class Checkpoint:
    """A scenario's run stopped at the end of ``history``, ready to be continued.

    Attributes
    ----------
    history : Scenario
        What was run: a scenario with no control inputs, ending where they
        begin in the scenarios that continue it (:func:`~ambcontact.engine.checkpoint.history_of`).
    machine : MachineCheckpoint
        The same, as the machine engine ran it.
    """

    history: Scenario
    machine: MachineCheckpoint

    @property
    def t(self) -> float:
        """Time the checkpoint was taken (s)."""
        return self.machine.t


def _history_run(history: Scenario) -> tuple[Machine, MachineRun]:
    """``history`` as a machine and the run :func:`~.checkpoint.history_of` gives it: no
    AMB force or TDB whirl at all, not one of amplitude 0 at the adapter's stations."""
    machine, run = disk_machine(history)
    return machine, run.replace(amb_force=StationForce(), tdb_whirl=StationWhirl())


def checkpoint(history: Scenario) -> Checkpoint:
    """Run ``history`` (from :func:`~ambcontact.engine.checkpoint.history_of`) and keep
    where it ended.

    >>> from ambcontact import presets
    >>> case = presets.paper("fig5").with_solver(t_end=0.25)
    >>> start = checkpoint(history_of(case))   # the AMB force ramp starts at 0.1 s
    >>> whole, resumed = simulate(case), simulate(case, start=start)
    >>> start.t, bool((whole.rotor_position == resumed.rotor_position).all())
    (0.1, True)
    """
    if not isinstance(history, Scenario):
        raise TypeError(f"checkpoint() takes a Scenario, not {type(history).__name__}")
    if history.has_control_inputs:
        raise ParameterError("history", "a scenario with control inputs",
                             "a history without them (see history_of)")
    return Checkpoint(history=history, machine=machine_checkpoint(*_history_run(history)))


def _continued(scenario: Scenario, start: Checkpoint) -> MachineCheckpoint:
    """The machine checkpoint ``simulate(scenario, start=...)`` continues from, after
    checking that it is this scenario's own history."""
    if not isinstance(start, Checkpoint):
        raise TypeError(f"start must be a Checkpoint, not {type(start).__name__}")
    if history_of(scenario) != start.history:
        raise ParameterError("start", f"a checkpoint at t = {start.t} s",
                             "the checkpoint of this scenario's own history "
                             "(history_of(scenario))")
    return start.machine


def simulate(scenario: Scenario, *, progress: Callable[[float], None] | None = None,
             start: Checkpoint | None = None) -> Result:
    """Simulate ``scenario`` on the one engine and return its
    :class:`~ambcontact.engine.result.Result`.

    Parameters
    ----------
    scenario : Scenario
        The system, initial state, inputs and solver settings.
    progress : callable, optional
        Called with the fraction done (0 to 1) as the run proceeds; the run
        is the same to the bit with it and without it.
    start : Checkpoint, optional
        Continue from the end of this scenario's history (:func:`checkpoint`)
        instead of running it again; the result is the same as without it.

    Returns
    -------
    Result
        Its ``status`` says whether the end time was reached; samples
        after a failure are NaN.

    Raises
    ------
    ambcontact.errors.Interrupted
        On Ctrl-C: a :class:`KeyboardInterrupt` whose ``partial`` is the
        result of the run so far (status ``INTERRUPTED``).
    """
    if not isinstance(scenario, Scenario):
        raise TypeError(f"simulate() takes a Scenario, not {type(scenario).__name__}")
    machine, run = disk_machine(scenario)
    begun = None if start is None else _continued(scenario, start)
    try:
        result = simulate_machine(machine, run, progress=progress, start=begun)
    except Interrupted as stop:
        raise stop.carrying(scenario_result(scenario, stop.partial)) from None
    return scenario_result(scenario, result)


def evaluation_kind(scenario: Scenario) -> str:
    """The compiled evaluation :func:`simulate` calls for ``scenario``, for
    :func:`ambcontact.engine.core.prepare`.

    >>> from ambcontact import presets
    >>> evaluation_kind(presets.paper("fig4"))
    'one-plane'
    """
    return machine_evaluation_kind(*disk_machine(scenario))


def _ring_velocity(result: MachineResult) -> np.ndarray:
    """The TDB ring's velocity at each sample (complex, m/s): its states, or a rigid ring's
    base, ``d/dt (a e^{i theta}) = (a'/a + i Omega) a e^{i theta}`` of the ramped whirl."""
    trace = result.tdbs[0]
    k = result.layout.offset(f"{trace.name}:ring")
    if k >= 0:
        return result.states[:, k + 2] + 1j * result.states[:, k + 3]
    whirl, t = result.run.tdb_whirl, result.t
    ramping = (whirl.ramp_time > 0.0) & (t > whirl.ramp_start) & (
        t < whirl.ramp_start + whirl.ramp_time)
    growth = np.where(ramping, 1.0 / np.where(ramping, t - whirl.ramp_start, 1.0), 0.0)
    return trace.base_position * (growth + 1j * result.machine.speed)


def scenario_result(scenario: Scenario, result: MachineResult) -> Result:
    """The :class:`~ambcontact.engine.result.Result` of ``scenario`` from its machine's run
    (the disk's one TDB and one AMB; an 8-pole AMB's coil currents, None for the
    linearised one)."""
    trace = result.tdbs[0]
    states, n = result.states, result.layout.n_coordinates
    return Result(
        scenario=scenario, status=result.status, t_final=result.t_final, t=result.t,
        rotor_position=states[:, 0] + 1j * states[:, 1],
        rotor_velocity=states[:, n] + 1j * states[:, n + 1],
        tdb_position=trace.ring_position, tdb_velocity=_ring_velocity(result),
        base_position=trace.base_position, normal_force=trace.normal_force,
        friction_force=trace.friction_force, penetration=trace.penetration,
        amb_force=result.amb_force[AMB_NAME],
        coil_currents=result.coil_currents.get(AMB_NAME), episodes=trace.episodes,
        stats=result.stats, final_state=result.final_state, layout=result.layout,
        integration_scheme=result.integration_scheme)
