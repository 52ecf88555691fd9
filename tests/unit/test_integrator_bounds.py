"""Every run ends: a state far outside any physical range, or steps that never pass, stop it.

The step limit counts rejected steps as well as accepted ones, and a step
that the state makes NaN ends the run as a non-finite state
(``docs/design.md#integrator``). Each case here used to run until killed.
The machine file and the parameter types refuse such inputs before they
reach the engine (``docs/design.md#input-ranges-and-run-cost``); these
give them to the integration directly, to check that it ends on its own.
"""

import numpy as np

from ambcontact import presets
from ambcontact.engine import integration
from ambcontact.engine import integrator as I
from ambcontact.engine.model import Solver
from ambcontact.engine.runs import start_state
from ambcontact.machine import AMBFailure, Gravity, MachineRun, Spin
from ambcontact.machine.packing import pack_machine
from ambcontact.physics import layout as ML

RTOL = 1e-6


def _packed_drop():
    run = MachineRun(solver=Solver(t_end=0.03, frame="fixed", rtol=RTOL),
                     failure=AMBFailure(stations="all", time=0.02),
                     gravity=Gravity(acceleration=(0.0, -9.81)), spin=Spin(free=True))
    return pack_machine(presets.machine("rigid-body"), run)


def _integrated(packed, p, y0, max_steps):
    model = packed.model(p)
    now = start_state(y0, model, packed.frame, packed.n_contacts, RTOL, packed.atol,
                      packed.max_step)
    return integration.integrate(0.0, 0.03, now.y_final, now.step, now.in_contact, now.peak,
                                 model, packed.frame, packed.tolerances(RTOL), packed.max_step,
                                 max_steps, np.array([0.0]), packed.breakpoints)


def test_a_state_far_outside_any_range_ends_the_run_at_once():
    packed = _packed_drop()
    for index, value in ((0, 1e200), (2, 1e300)):  # a translation, then a tilt
        start = packed.y0.copy()
        start[index] = value
        out = _integrated(packed, packed.p.copy(), start, 10**6)
        assert out.status == I.ST_NON_FINITE, index
        assert out.n_rhs < 100


def test_a_clearance_of_1e_200_m_ends_within_the_step_limit():
    packed = _packed_drop()
    p = packed.p.copy()
    for k in range(int(packed.ip[ML.IP_N_TDB])):
        record = int(packed.ip[ML.IP_TDB_START]) + k * ML.IT_SIZE
        p[int(packed.ip[record + ML.IT_P]) + ML.T_CLEARANCE] = 1e-200
    out = _integrated(packed, p, packed.y0, 200)
    assert out.status != I.ST_SUCCESS
    assert out.n_steps + out.n_rejected <= 200
