"""A ball TDB's damped ball set: the kernel against the numpy reference, its energy, its inputs;
and the bushing TDBs it leaves as they were.

References: crosscheck/machine_reference.py (its ball set is
ambcontact.machine.ball_bearing.ball_set_force with the race's velocity,
not the kernel's loop); conservation of energy (machine/energy.py); the
drop of the bushing machine ``rigid-body`` as the code before the ball sets
were damped computed it (its first three episodes, pinned); the
restitution's conversion (machine/impact.py,
``docs/design.md#rolling-element-tdb``).
"""

from __future__ import annotations

import numpy as np
import pytest

from ambcontact import presets
from ambcontact.crosscheck.machine_reference import reference_machine_rhs
from ambcontact.engine import integration
from ambcontact.engine.model import Solver
from ambcontact.errors import ParameterError
from ambcontact.machine import AMBFailure, Gravity, MachineRun, Spin, simulate_machine
from ambcontact.machine.energy import energy_audit
from ambcontact.machine.impact import ball_damping
from ambcontact.machine.layout import AUDIT
from ambcontact.machine.packing import effective_mass, pack_machine
from ambcontact.physics import layout as ML

DROP = MachineRun(failure=AMBFailure(stations="all", time=0.0),
                  gravity=Gravity(acceleration=(0.0, -9.81)), spin=Spin(free=True))


@pytest.mark.parametrize("damping", [{"restitution": 0.7},
                                     {"restitution": 0.0, "ball_damping": 20.0,
                                      "bearing_clearance": 10e-6}])
def test_the_damped_ball_set_matches_the_numpy_reference(damping):
    base = presets.machine("rigid-body-ball")
    machine = base.replace(tdbs=(base.tdbs[0].replace(**damping), base.tdbs[1]))
    packed = pack_machine(machine, DROP)
    ref = reference_machine_rhs(machine, DROP)
    rng = np.random.default_rng(3)
    scale = packed.atol / DROP.solver.rtol
    layout = packed.layout
    race, ring = layout.offset("nde-tdb:race"), layout.offset("nde-tdb:ring")
    for _ in range(20):
        y = rng.normal(size=scale.size) * scale * 0.1
        y[ring:ring + 2] = rng.normal(size=2) * 20e-6         # the ball set loaded ...
        y[ring + 2:ring + 4] = rng.normal(size=2) * 0.05      # ... and moving
        y[race], y[race + 1] = rng.uniform(-100, 900), rng.uniform(0, 7)
        dydt, _ = integration.evaluate_fixed(0.0, y, packed.model(packed.p.copy()),
                                             machine.speed, packed.n_contacts)
        expected = ref(0.0, y)
        np.testing.assert_allclose(dydt, expected, rtol=1e-10,
                                   atol=1e-12 * np.abs(expected).max())
    assert packed.p[ML.N_HEADER + len(machine.ambs) * ML.AMB_SIZE + ML.T_BALL_ALPHA] > 0.0


def test_a_drop_on_damped_ball_sets_closes_its_energy_by_their_loss():
    """The preset's journal contacts and seats are undamped: the ball sets' loss is all of the
    audit's damping, and the audit closes only with it."""
    machine = presets.machine("rigid-body-ball")
    assert all(t.contact_damping == 0.0 == t.mount_damping for t in machine.tdbs)
    result = simulate_machine(machine, DROP.replace(solver=Solver(t_end=0.05, rtol=1e-8)))
    audit = energy_audit(result)
    at = result.layout.offset("audit") + AUDIT.index("damping_loss")
    loss = result.states[:, at]
    assert loss[-1] > 0.01                                  # joules, of a 0.09 J landing
    assert audit.relative_residual < 1e-9
    assert np.abs(audit.residual - loss).max() > 1e3 * np.abs(audit.residual).max()


def test_the_restitution_sets_the_ball_sets_damping_and_only_a_ball_sets():
    tdb = presets.machine("rigid-body-ball").tdbs[0]
    assert ball_damping(tdb, 11.53) == pytest.approx(7.950, abs=1e-3)
    assert ball_damping(tdb.replace(restitution=0.0, ball_damping=3.0), 11.53) == 3.0
    # a softer plane's weight loads its impact less: its balls need more damping
    assert ball_damping(tdb, 0.25) > ball_damping(tdb, 11.53) > ball_damping(tdb, 40.0)
    # the contact's and the mount's own damping take their share of it
    assert ball_damping(tdb.replace(mount_damping=2e3), 11.53) < ball_damping(tdb, 11.53)
    for fields in ({"kind": "bushing"}, {"contact_law": "linear"},
                   {"bearing_clearance": 1e-5}, {"ball_damping": 1.0}, {"restitution": 1.5}):
        with pytest.raises(ParameterError, match="restitution"):
            tdb.replace(**fields)
    with pytest.raises(ParameterError, match="restitution"):
        ball_damping(tdb.replace(mount_damping=1e6), 11.53)


def test_a_bushing_drop_is_what_it_was():
    """``rigid-body`` on its bushings: the first three contacts of a drop as before the ball
    sets were damped (to 1e-12; they were bit for bit the same when this was written)."""
    machine = presets.machine("rigid-body")
    run = DROP.replace(solver=Solver(t_end=0.05, rtol=1e-8),
                       failure=AMBFailure(stations="all", time=0.02))
    before = [(0.02719405888014019, 0.027262470810897544, 1386.689899070411),
              (0.027337254856763415, 0.029302981783293186, 2109.7175197646084),
              (0.03902573238262218, 0.03909405497820492, 817.3227454845422)]
    episodes = simulate_machine(machine, run).tdbs[0].episodes[:3]
    got = [(e.start, e.end, e.peak_force) for e in episodes]
    np.testing.assert_allclose(got, before, rtol=1e-12)
    packed = pack_machine(machine, run)
    first = ML.N_HEADER + len(machine.ambs) * ML.AMB_SIZE
    assert packed.p[first + ML.T_BALL_ALPHA] == 0.0
    assert effective_mass(machine.rotor, 0.3) == pytest.approx(machine.rotor.mass, rel=1e-12)
