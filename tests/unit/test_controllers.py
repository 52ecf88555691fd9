"""General linear AMB controllers (``docs/design.md#amb-controllers``).

The references: the built-in PID (the same controller written as a
transfer function must move the machine as it does), the plain-numpy
right-hand side (:mod:`ambcontact.crosscheck.machine_reference`, written
from the controller's matrices, sharing nothing with the kernel's index
tables), and the closed loop's own eigenvalues.
"""

import numpy as np
import pytest

from ambcontact import presets
from ambcontact.crosscheck.machine_reference import reference_machine_rhs
from ambcontact.engine import integration
from ambcontact.engine.model import Solver
from ambcontact.errors import ParameterError
from ambcontact.files.machine_file import machine_from_dict, machine_from_toml, machine_to_toml
from ambcontact.machine import (
    AMBFailure,
    LinearController,
    MachineRun,
    StationForce,
    check_levitation,
    linear_system,
    simulate_machine,
)
from ambcontact.machine.controllers import pid_transfer_function
from ambcontact.machine.layout import state_layout
from ambcontact.machine.packing import pack_machine
from ambcontact.machine.transient import _reset_integrals
from ambcontact.physics import layout as ML

from ..helpers.optional import lazy, skip_without

pytestmark = skip_without("control", "python-control (the control extra)")
control = lazy("control")


def _pid_as_transfer_function(machine, name="pid"):
    """The machine's PID (the same on both AMBs) as one python-control transfer function."""
    amb = machine.ambs[0]
    num, den = pid_transfer_function(amb.proportional_gain, amb.integral_gain,
                                     amb.derivative_gain, amb.derivative_filter_time)
    system = control.tf(num, den)
    return machine.replace(controllers=(LinearController.from_control(
        name, [a.name for a in machine.ambs], system),))


def _rub_run(rtol):
    """A synchronous force at the de AMB large enough to press its plane into its TDB."""
    return MachineRun(solver=Solver(t_end=0.1, rtol=rtol),
                      amb_force=StationForce(station="de", amplitude=4000.0, ramp_start=0.0,
                                             ramp_time=0.01))


def test_the_pid_as_a_transfer_function_has_the_pids_closed_loop():
    machine = presets.machine("rigid-body")
    general = _pid_as_transfer_function(machine)
    assert general.controllers[0].n_states == 4          # 2 states per axis on each AMB
    pid = np.sort_complex(np.linalg.eigvals(linear_system(machine).matrix))
    tf = np.sort_complex(np.linalg.eigvals(linear_system(general).matrix))
    np.testing.assert_allclose(tf, pid, rtol=1e-10, atol=1e-9 * np.abs(pid).max())


def test_the_pid_as_a_transfer_function_moves_the_machine_as_the_built_in_pid():
    """Through a rub at one plane, to 1e-8 of the orbit; the gap closes as rtol falls, so what
    is left is the integration's error (the states differ: a realisation, not the PID's).
    Measured 1.9e-6, 1.6e-7, 1.3e-8, 3.9e-9 at rtol 1e-9 to 1e-12."""
    machine = presets.machine("rigid-body")
    general = _pid_as_transfer_function(machine)
    gaps = []
    for rtol in (1e-10, 1e-12):
        pid, tf = simulate_machine(machine, _rub_run(rtol)), simulate_machine(general,
                                                                             _rub_run(rtol))
        assert pid.tdbs[1].normal_force.max() > 0.0                  # the rub is there
        a, b = pid.tdbs[1].position, tf.tdbs[1].position
        gaps.append(np.max(np.abs(a - b)) / np.max(np.abs(a)))
        np.testing.assert_allclose(tf.amb_current["de"], pid.amb_current["de"],
                                   atol=1e-5 * np.abs(pid.amb_current["de"]).max())
    assert gaps[1] < 1e-8
    assert gaps[1] < gaps[0]


def _mimo_machine():
    """A MIMO controller across both planes: a PD on the translation and the tilt of the rotor
    between the sensors, with a filter state per plane and a cross-coupling in D."""
    machine = presets.machine("rigid-body")
    a = np.array([[-2.0e4, 0.0], [0.0, -1.5e4]])
    b = np.array([[1.0, 0.2], [0.1, 1.0]])
    c = np.array([[-2.0e8, 1.0e7], [0.0, -1.8e8]])
    d = np.array([[2.0e4, -1.0e3], [-1.0e3, 2.1e4]])
    return machine.replace(controllers=(LinearController.from_state_space(
        "mimo", ("nde", "de"), a, b, c, d),))


@pytest.mark.parametrize("mode", ["none", "sensor", "controller"])
def test_the_kernel_matches_the_numpy_reference_with_a_mimo_controller(mode):
    machine = _mimo_machine()
    failure = AMBFailure() if mode == "none" else AMBFailure(time=0.0, stations="de", mode=mode)
    run = MachineRun(failure=failure)
    packed = pack_machine(machine, run)
    assert packed.layout.offset("mimo:states") >= 0
    ref = reference_machine_rhs(machine, run)
    rng = np.random.default_rng(7)
    scale = packed.atol / run.solver.rtol
    for _ in range(10):
        y = rng.normal(size=scale.size) * scale * 0.1
        t = rng.uniform(0.01, 0.05)
        p = packed.p.copy()
        p[ML.P_SEGMENT_START] = t   # the segment under way starts at t (the failure acts)
        dydt, _ = integration.evaluate_fixed(t, y, packed.model(p), machine.speed,
                                             packed.n_contacts)
        expected = ref(t, y)
        np.testing.assert_allclose(dydt, expected, rtol=1e-10, atol=1e-12 * np.abs(expected).max())


def test_a_controllers_states_are_planar_pairs_the_frame_turns():
    layout = state_layout(_mimo_machine())
    block = next(b for b in layout.blocks if b.kind == "controller")
    assert block.names == ("mimo:z0_x", "mimo:z0_y", "mimo:z1_x", "mimo:z1_y")
    assert block.planar and block.stop <= layout.turned
    # the AMBs it drives keep no PID states of their own
    assert layout.offset("nde:integral") == layout.offset("de:filter") == -1


def test_a_machine_file_carries_a_controller_both_ways():
    machine = _mimo_machine()
    text = machine_to_toml(machine)
    assert "[[controller]]" in text
    assert machine_from_toml(text) == machine
    # the transfer-function form of the file
    tables = {"rotor": {"kind": "rigid-body"},
              "amb": [{"name": "nde", "position": 0.1}, {"name": "de", "position": 0.5}],
              "controller": [{"name": "pd", "ambs": ["nde", "de"],
                              "numerator": [6.15e-3, 1.0e4], "denominator": [5e-5, 1.0]}]}
    ctrl = machine_from_dict(tables).controllers[0]
    assert ctrl.n_states == 2
    np.testing.assert_allclose(ctrl.frequency_response(0.0), 1e4 * np.eye(2))


@pytest.mark.parametrize("table, says", [
    ({"name": "k", "ambs": ["nde"], "numerator": [1.0, 0.0, 0.0], "denominator": [1.0, 1.0]},
     "controller[0].numerator"),
    ({"name": "k", "ambs": ["nde"], "a": [[1.0]], "b": [[1.0, 2.0]], "c": [[1.0]]},
     "controller[0].b"),
    ({"name": "k", "ambs": ["xyz"], "d": [[1.0]]}, "controller[0].ambs"),
    ({"name": "k", "ambs": ["nde"], "d": [[1.0]], "numerator": [1.0]}, "controller[0]"),
    ({"name": "k", "ambs": ["nde"], "gain": 3.0}, "controller[0].gain"),
])
def test_a_wrong_controller_table_is_named(table, says):
    tables = {"rotor": {"kind": "rigid-body"},
              "amb": [{"name": "nde", "position": 0.1}, {"name": "de", "position": 0.5}],
              "controller": [table]}
    with pytest.raises(ParameterError) as err:
        machine_from_dict(tables)
    assert str(err.value).startswith(says)


def test_an_amb_has_one_controller_at_most():
    machine = presets.machine("rigid-body")
    one = LinearController.from_transfer_function("a", ("nde",), [1e4], [1.0])
    two = LinearController.from_transfer_function("b", ("nde", "de"), [1e4], [1.0])
    with pytest.raises(ParameterError, match="no other controller"):
        machine.replace(controllers=(one, two))


def test_a_discrete_time_system_is_refused():
    with pytest.raises(ParameterError, match="continuous-time"):
        LinearController.from_control("k", ("nde",), control.tf([1.0], [1.0, 0.5], dt=1e-4))


def test_the_stability_check_covers_a_general_controller():
    """A PD whose derivative gain has the wrong sign: the closed loop is unstable, and said."""
    machine = presets.machine("rigid-body")
    amb = machine.ambs[0]
    num, den = pid_transfer_function(amb.proportional_gain, 0.0, -amb.derivative_gain,
                                     amb.derivative_filter_time)
    bad = machine.replace(controllers=(LinearController.from_transfer_function(
        "bad", ("nde", "de"), num, den),))
    with pytest.raises(ParameterError):
        check_levitation(bad)


def test_the_amplifier_limit_clips_a_controllers_current():
    machine = _pid_as_transfer_function(presets.machine("rigid-body"))
    r = simulate_machine(machine, _rub_run(1e-8))
    limit = machine.ambs[1].current_limit
    assert np.abs(r.amb_current["de"]).max() <= limit * (1 + 1e-12)


def test_a_restart_resets_the_controller_states_of_the_failed_axes():
    """The de AMB's y axis failed: every state of the controller on y restarts from zero (its
    input mixes both planes), those on x are kept; the nde PID has none to reset."""
    machine = _mimo_machine()
    run = MachineRun(failure=AMBFailure(time=0.01, stations="de:y", restart_at=0.03))
    packed = pack_machine(machine, run)
    y = _reset_integrals(packed, run, np.ones(packed.layout.size), machine)
    k = packed.layout.offset("mimo:states")
    assert y[k:k + 4].tolist() == [1.0, 0.0, 1.0, 0.0]
    assert np.count_nonzero(y == 0.0) == 2
