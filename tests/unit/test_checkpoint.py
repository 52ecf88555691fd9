"""Shared histories: a run continued from a checkpoint equals the run from t = 0.

Reference: the uninterrupted run of the same scenario (bit-for-bit, since
the integrator stops and restarts on the input breakpoint either way).
"""

import numpy as np
import pytest

from ambcontact import presets, simulate
from ambcontact.engine.checkpoint import history_of, split_time
from ambcontact.engine.model import SynchronousAMBForce, TDBWhirl
from ambcontact.errors import ParameterError
from ambcontact.machine.scenario_run import checkpoint

FIELDS = ("rotor_position", "rotor_velocity", "tdb_position", "normal_force", "amb_force",
          "penetration")


def _same(a, b):
    for name in FIELDS:
        np.testing.assert_array_equal(getattr(a, name), getattr(b, name), err_msg=name)
    assert a.episodes == b.episodes
    assert (a.status, a.t_final, a.stats.steps) == (b.status, b.t_final, b.stats.steps)
    np.testing.assert_array_equal(a.final_state, b.final_state)


@pytest.mark.parametrize("case", ["fig5", "fig6b", "fig8"])
def test_continued_run_is_identical(case):
    scenario = presets.paper(case).with_solver(t_end=0.3)
    start = checkpoint(history_of(scenario))
    _same(simulate(scenario), simulate(scenario, start=start))


def test_one_checkpoint_serves_every_amplitude_and_phase():
    base = presets.paper("fig1").with_solver(t_end=0.3)
    cases = [base.replace(amb_force=SynchronousAMBForce(a, ph, ramp_start=0.1, ramp_time=0.1))
             for a, ph in ((150.0, 180.0), (400.0, -150.0), (600.0, 30.0))]
    histories = {history_of(c) for c in cases}
    assert len(histories) == 1
    start = checkpoint(histories.pop())
    for c in cases:
        _same(simulate(c), simulate(c, start=start))


def test_split_time_and_missing_history():
    assert history_of(presets.paper("fig4")) is None
    assert split_time(presets.paper("fig8")) == pytest.approx(0.1)
    stepped = presets.paper("fig4").replace(tdb_whirl=TDBWhirl(1e-4, 0.0, ramp_start=0.0,
                                                               ramp_time=0.1))
    assert history_of(stepped) is None


def test_checkpoint_of_another_history_is_refused():
    a = presets.paper("fig5").with_solver(t_end=0.3)
    b = a.replace(amb_force=SynchronousAMBForce(270.0, 180.0, ramp_start=0.12, ramp_time=0.1))
    with pytest.raises(ParameterError, match="start"):
        simulate(b, start=checkpoint(history_of(a)))
    with pytest.raises(ParameterError, match="history"):
        checkpoint(a)
    with pytest.raises(TypeError):
        simulate(a, start=0.1)


def test_continued_dopri5_run_is_identical():
    """A continued DOPRI5 run is the uninterrupted one too: its step control's memory (PI
    control's last error) restarts at every breakpoint as at a call's start."""
    scenario = presets.paper("fig5").with_solver(t_end=0.3, scheme="DOPRI5")
    start = checkpoint(history_of(scenario))
    _same(simulate(scenario), simulate(scenario, start=start))
