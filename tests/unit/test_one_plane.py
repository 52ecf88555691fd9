"""The one-plane evaluation computes what the general machine evaluation computes, to the bit.

Reference: the general evaluation (``physics/rhs.py``) of the same packed
machine, on the same states. A one-plane machine (``docs/design.md#one-plane-machines``)
is evaluated by ``physics/one_plane.py``, the same operations in the same order with the
station maps and the rotor's matrices written out; so its derivatives, contacts and
diagnostics must equal the general evaluation's exactly, and a whole run must take the
same steps.
"""

from __future__ import annotations

import numpy as np
import pytest

from ambcontact import presets
from ambcontact.engine import integrator as I
from ambcontact.engine.model import NonlinearAMB, Solver
from ambcontact.machine import AMBFailure, Gravity, MachineRun, Spin
from ambcontact.machine.disk_scenario import disk_machine
from ambcontact.machine.packing import PackedMachine, pack_machine
from ambcontact.machine.transient import simulate_machine
from ambcontact.physics import layout as ML
from ambcontact.physics import models


def _scenario(name: str):
    """The paper's case ``name``, or one of its variants: a rigid TDB, Hertz's contact, a
    filtered PID, the unbalance at 40 deg, the unbalance stepping in at 0.05 s."""
    case, _, variant = name.partition(":")
    scenario = presets.paper(case).with_solver(t_end=0.25)
    system = scenario.system
    if variant == "rigid":
        system = system.replace(tdb=system.tdb.replace(rigid=True))
    elif variant == "hertz":
        system = system.replace(contact=system.contact.replace(law="hertz", stiffness=5e9))
    elif variant == "filter":
        system = system.replace(amb=NonlinearAMB(derivative_filter_time=5e-5))
    elif variant == "phase":
        system = system.replace(rotor=system.rotor.replace(unbalance_phase_deg=40.0))
    elif variant == "late":
        system = system.replace(rotor=system.rotor.replace(unbalance_on_time=0.05))
    return scenario.replace(system=system)


def _model(packed, kind: str) -> models.Model:
    """The packed machine evaluated by the evaluation of ``kind``, on copies of its arrays."""
    return models.Model(models.evaluation_address(kind), ML.P_SEGMENT_START, packed.p.copy(),
                        packed.ip, packed.matrices, packed.scratch.copy())


def _evaluated(packed, kind: str, t: np.ndarray, states: np.ndarray):
    """Every sample's derivatives and contacts, and its diagnostics, by ``kind``."""
    speed, n_c = float(packed.p[ML.P_SPEED]), packed.n_contacts
    model = _model(packed, kind)
    rates = np.array([np.concatenate(I.evaluate_fixed(t_j, y_j, model, speed, n_c))
                      for t_j, y_j in zip(t, states, strict=True)])
    ip = packed.ip
    count = int(ip[ML.IP_N_AMB]) * ML.N_DA + int(ip[ML.IP_N_TDB]) * ML.N_DT
    diagnostics = I.scratch_samples(t, states, _model(packed, kind), speed, n_c,
                                    int(ip[ML.IP_DIAG]), count)
    return rates, diagnostics


CASES = ["fig1", "fig3", "fig4", "fig5", "fig8", "fig4:rigid", "fig4:hertz", "fig4:filter",
         "fig5:phase", "fig4:late"]


@pytest.mark.parametrize("name", CASES)
def test_the_one_plane_evaluation_is_the_general_one_on_a_runs_states(name):
    machine, run = disk_machine(_scenario(name))
    packed = pack_machine(machine, run)
    assert packed.evaluation_kind == "one-plane"
    result = simulate_machine(machine, run)
    rng = np.random.default_rng(7)
    # the run's samples, and the same shaken (rates and positions off the trajectory)
    states = np.concatenate([result.states, result.states * rng.normal(1.0, 0.3,
                                                                      result.states.shape)])
    t = np.concatenate([result.t, result.t])
    one_plane, general = (_evaluated(packed, kind, t, states) for kind in ("one-plane",
                                                                           "machine"))
    assert np.any(one_plane[0][:, -1] > 0.0)  # in contact, somewhere (fig3: shaken only)
    assert np.array_equal(one_plane[0], general[0])
    assert np.array_equal(one_plane[1], general[1])


@pytest.mark.parametrize("name", ["fig5", "fig5:late"])
def test_a_one_plane_run_is_the_general_run_to_the_bit(monkeypatch, name):
    machine, run = disk_machine(_scenario(name).with_solver(t_end=0.3))
    one_plane = simulate_machine(machine, run)
    monkeypatch.setattr(PackedMachine, "evaluation_kind", property(lambda self: "machine"))
    general = simulate_machine(machine, run)
    assert one_plane.stats.steps == general.stats.steps
    assert np.array_equal(one_plane.states, general.states)
    assert np.array_equal(one_plane.final_state, general.final_state)
    assert np.array_equal(one_plane.tdbs[0].normal_force, general.tdbs[0].normal_force)
    assert [e.start for e in one_plane.tdbs[0].episodes] == [
        e.start for e in general.tdbs[0].episodes]


_DROP = MachineRun(solver=Solver(t_end=0.01), failure=AMBFailure(stations="all"))


@pytest.mark.parametrize(("machine", "run"), [
    (presets.machine("rigid-body"), MachineRun()),                     # two planes
    (presets.paper_machine("fig4")[0], _DROP),                         # a failure
    (presets.paper_machine("fig4")[0],
     MachineRun(gravity=Gravity(acceleration=(0.0, -9.81)))),          # gravity
    (presets.paper_machine("fig4")[0].replace(
        rotor=presets.paper_machine("fig4")[0].rotor.replace(polar_inertia=0.01)),
     MachineRun(spin=Spin(free=True))),                                # a free spin
], ids=["rigid-body", "failure", "gravity", "free-spin"])
def test_what_a_one_plane_evaluation_leaves_out_takes_the_general_one(machine, run):
    assert pack_machine(machine, run).evaluation_kind == "machine"
