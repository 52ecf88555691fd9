"""Shared histories of a machine: a run continued from its checkpoint is the whole run.

Reference: the same run integrated from ``t = 0`` (docs/design.md#whole-machines):
the integrator stops and restarts on every input breakpoint, so continuing from the
history's end takes the same steps, and every sample, event and count must agree to the
bit.
"""

import numpy as np
import pytest

from ambcontact.engine.model import Solver
from ambcontact.errors import ParameterError
from ambcontact.machine import (
    AMBFailure,
    MachineInitial,
    MachineRun,
    StationForce,
    StationWhirl,
    simulate_machine,
)
from ambcontact.machine.checkpoint import history_of
from ambcontact.machine.transient import checkpoint
from ambcontact.presets import machine
from ambcontact.sweep import Grid, InProcess, MachineCase, Study, run_study
from ambcontact.sweep import machines as machine_studies

RIGID = machine("rigid-body")
KICKED = MachineRun(solver=Solver(t_end=0.12), initial=MachineInitial(rotor_velocity=(0.3, 0.0)))
INPUTS = {
    "amb-force": {"amb_force": StationForce(station="de", amplitude=40.0, phase_deg=150.0,
                                            ramp_start=0.05, ramp_time=0.02)},
    "tdb-whirl": {"tdb_whirl": StationWhirl(station="nde-tdb", radius=2e-5, ramp_start=0.04,
                                            ramp_time=0.0)},
}


def _same(a, b):
    assert a.t_final == b.t_final and a.status == b.status
    np.testing.assert_array_equal(a.states, b.states)
    for count in ("steps", "rejected_steps", "rhs_evaluations", "events"):
        assert getattr(a.stats, count) == getattr(b.stats, count)
    for ta, tb in zip(a.tdbs, b.tdbs, strict=True):
        assert ta.episodes == tb.episodes


@pytest.mark.parametrize("inputs", list(INPUTS), ids=list(INPUTS))
def test_a_run_continued_from_its_history_is_the_whole_run(inputs):
    run = KICKED.replace(**INPUTS[inputs])
    history = history_of(run)
    assert history.solver.t_end == min(v.ramp_start for v in INPUTS[inputs].values())
    whole = simulate_machine(RIGID, run)
    assert sum(len(t.episodes) for t in whole.tdbs) > 0        # it rubs: the case is not trivial
    _same(whole, simulate_machine(RIGID, run, start=checkpoint(RIGID, history)))


def test_only_a_run_whose_inputs_start_later_and_that_leaves_the_state_alone_has_one():
    assert history_of(KICKED) is None                              # no inputs
    late = KICKED.replace(**INPUTS["amb-force"])
    assert history_of(late.replace(failure=AMBFailure(stations="all", time=0.01,
                                                      mode="controller-frozen"))) is None


def test_a_checkpoint_of_another_history_is_refused():
    run = KICKED.replace(**INPUTS["amb-force"])
    other = history_of(KICKED.replace(**INPUTS["tdb-whirl"]))
    with pytest.raises(ParameterError, match="this machine's and run's own history"):
        simulate_machine(RIGID, run, start=checkpoint(RIGID, other))
    with pytest.raises(ParameterError, match="without them"):
        checkpoint(RIGID, run)


def test_a_recovery_study_runs_its_common_history_once_with_the_same_outcomes():
    """Three AMB force amplitudes from one kicked history: one checkpoint, and each case's
    outcomes those of its whole run."""
    machine_studies._shared_checkpoint.cache_clear()
    base = MachineCase(RIGID, KICKED.replace(**INPUTS["amb-force"]))
    study = Study("recovery", base, Grid({"amb_force.amplitude": [20.0, 40.0, 80.0]}))
    shared = run_study(study, executor=InProcess()).dataset
    info = machine_studies._shared_checkpoint.cache_info()
    assert (info.misses, info.hits) == (1, 2)
    for k, amplitude in enumerate([20.0, 40.0, 80.0]):
        run = base.run.replace(amb_force=base.run.amb_force.replace(amplitude=amplitude))
        whole = machine_studies.machine_case_outcomes(simulate_machine(RIGID, run))
        case = shared.isel({"amb_force.amplitude": k})
        assert float(case["t_final_s"]) == whole["t_final_s"]
        assert int(case["steps"]) == whole["steps"]
        assert float(case["de-tdb.peak_contact_force_N"]) == whole["de-tdb.peak_contact_force_N"]
