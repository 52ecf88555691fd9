"""Physics invariants of the compiled force kernels.

References: the contact model of docs/design.md#contact and
docs/design.md#friction (a contact never pulls; friction opposes the slip;
action equals reaction), and the kinematics of the contact point (a rigid
sleeve spinning at ``Omega`` over a ring that does not spin), whose
velocities are found by finite differences of positions, not by the
kernels' formulas.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ambcontact import Contact, presets
from ambcontact.engine import integration
from ambcontact.machine.disk_scenario import disk_machine
from ambcontact.machine.packing import pack_machine
from ambcontact.physics import layout as ML
from ambcontact.physics.contact import normal_force
from ambcontact.physics.friction import friction_force, slip_velocity

finite = st.floats(-1e3, 1e3, allow_nan=False)


@settings(max_examples=300, deadline=None)
@given(delta=st.floats(-1e-3, 1e-3, allow_nan=False), rate=finite,
       law=st.sampled_from([ML.LAW_LINEAR, ML.LAW_HERTZ, ML.LAW_HUNT_CROSSLEY]),
       damping=st.floats(0.0, 1e5))
def test_contact_never_pulls(delta, rate, law, damping):
    f = normal_force(delta, rate, law, 1e9, damping)
    assert f >= 0.0
    if delta <= 0.0:
        assert f == 0.0


@settings(max_examples=300, deadline=None)
@given(slip=st.floats(-50, 50, allow_nan=False), fn=st.floats(0, 1e4))
def test_friction_opposes_slip_and_is_bounded(slip, fn):
    ft = friction_force(slip, fn, 0.05, 1e-3)
    assert ft * slip <= 0.0
    assert abs(ft) <= 0.05 * fn * (1 + 1e-12)


# Finite-difference step (s): truncation and rounding both ~1e-10 of the velocities here.
FD_STEP = 1e-8


def _surface_slip(n: complex, v_rel: complex, speed: float, radius: float) -> float:
    """Slip by kinematics: velocity of the sleeve's contact point over the ring's, along ``i n``.

    The sleeve point ``z + R e^{i(theta + Omega t)}`` (``e^{i theta} = n``)
    turns with the rotor; the ring point moves with the ring only. Both are
    differentiated by central differences; only the difference matters.
    """
    def point(tau):
        return v_rel * tau + radius * n * complex(math.cos(speed * tau), math.sin(speed * tau))
    velocity = (point(FD_STEP) - point(-FD_STEP)) / (2 * FD_STEP)
    return ((1j * n).conjugate() * velocity).real


def test_slip_is_the_velocity_of_the_sleeve_over_the_ring():
    """Slip against the contact point's kinematics (finite differences), three cases.

    Pure spin slips at the surface speed (exact); a backward whirl around
    the ring at ``-Omega R / r`` rolls without slip (the rolling limit);
    random relative velocities match the finite-difference slip to 1e-8.
    """
    speed, radius, r = 1000.0, 0.0146, 0.4e-3
    assert slip_velocity(0.0, 0.0, 0.6, 0.8, speed * radius) == speed * radius
    rng = np.random.default_rng(3)
    for _ in range(20):
        n = complex(*rng.normal(size=2))
        n /= abs(n)
        rolling = 1j * (-speed * radius / r) * r * n  # dz/dt of z = r n turning at -Omega R / r
        assert abs(slip_velocity(rolling.real, rolling.imag, n.real, n.imag,
                                 speed * radius)) < 1e-12 * speed * radius
        v_rel = complex(*rng.normal(0.0, 0.3, 2))
        expected = _surface_slip(n, v_rel, speed, radius)
        got = slip_velocity(v_rel.real, v_rel.imag, n.real, n.imag, speed * radius)
        assert got == pytest.approx(expected, rel=1e-8)


def _pack(case):
    """The paper's case as the one engine packs it (its one-plane machine)."""
    return pack_machine(*disk_machine(case))


def _contact(packed, t, y, p=None):
    """The TDB's diagnostics at ``(t, y)``: the one engine's, its one AMB's before them."""
    d = packed.diagnostics(packed.p if p is None else p, np.array([t]), y[None, :])[0]
    return d[ML.N_DA:ML.N_DA + ML.N_DT]


def _states(packed, in_contact, rng, tdb_velocity=False):
    """The rotor (``q``, ``dq``: x, y, vx, vy) near the clearance circle at a random angle."""
    y = np.zeros(packed.layout.size)
    angle = rng.uniform(-math.pi, math.pi)
    r = 0.4e-3 + (5e-6 if in_contact else -5e-6)
    y[0], y[1] = r * math.cos(angle), r * math.sin(angle)
    y[2], y[3] = rng.normal(0, 0.2, 2)
    if tdb_velocity:  # the ring on its base (no mount deflection), moving
        k = packed.layout.offset("tdb:ring")
        y[k + 2:k + 4] = rng.normal(0, 0.05, 2)
    return y


def test_contact_power_is_normal_work_plus_friction_work_and_the_tdb_gets_the_reaction():
    """Work balance of the contact force on 50 random contact states (linear law, damping 50).

    The power of the force ``F`` on the rotor's translation, on its spin
    (torque of ``F`` at the contact point times ``Omega``) and of ``-F`` on
    the ring equals ``-f_n delta' + f_t s``, with ``delta'`` and ``s`` found
    by finite differences of the geometry (``|z - zB| - c_r`` along the
    motion; the sleeve and ring contact points), not by the kernels; and
    ``f_n = k delta + c delta'`` with that ``delta'`` (the linear law).
    Reaction: the ring's acceleration with the rotor in contact, minus the
    same with the rotor moved to the centre, is ``-F / m_B``.
    """
    rng = np.random.default_rng(1)
    case = presets.paper("fig4")
    case = case.replace(system=case.system.replace(contact=Contact(damping=50.0)))
    packed = _pack(case)
    p = packed.p.copy()
    k = packed.layout.offset("tdb:ring")
    m_b, c_r = case.system.tdb.mass, case.system.tdb.clearance
    k_c, c_c = case.system.contact.stiffness, case.system.contact.damping
    speed = case.system.rotor.speed
    radius = case.system.tdb.inner_radius - c_r
    for _ in range(50):
        y = _states(packed, True, rng, tdb_velocity=True)
        t = rng.uniform(0, 0.5)
        p[ML.P_SEGMENT_START] = t
        d = _contact(packed, t, y, p)
        rel = complex(y[0] - y[k], y[1] - y[k + 1])
        v_rel = complex(y[2] - y[k + 2], y[3] - y[k + 3])
        n = rel / abs(rel)
        delta = abs(rel) - c_r
        rate = (abs(rel + v_rel * FD_STEP) - abs(rel - v_rel * FD_STEP)) / (2 * FD_STEP)
        slip = _surface_slip(n, v_rel, speed, radius)
        force = complex(d[ML.DT_FX], d[ML.DT_FY])
        fn, ft = d[ML.DT_NORMAL], d[ML.DT_FRICTION]
        assert fn == pytest.approx(k_c * delta + c_c * rate, rel=1e-8)
        torque = radius * (n.conjugate() * force).imag  # (R n) x F, about the rotor centre
        power = (force.conjugate() * v_rel).real + speed * torque
        expected = -fn * rate + ft * slip
        assert power == pytest.approx(expected, abs=1e-8 * (abs(fn * rate) + abs(ft * slip)))
        assert ft * slip < 0.0  # friction dissipates
        # reaction: what the contact adds to the ring's acceleration
        model = packed.model(p)
        dydt = integration.evaluate_fixed(t, y, model, speed, 1)[0].copy()
        y_apart = y.copy()
        y_apart[0] = y_apart[1] = 0.0
        apart = integration.evaluate_fixed(t, y_apart, model, speed, 1)[0]
        np.testing.assert_allclose(m_b * (dydt[k + 2:k + 4] - apart[k + 2:k + 4]),
                                   [-force.real, -force.imag], rtol=1e-12, atol=1e-12 * abs(force))


def test_no_force_apart():
    rng = np.random.default_rng(2)
    packed = _pack(presets.paper("fig4"))
    for _ in range(20):
        d = _contact(packed, 0.0, _states(packed, False, rng))
        assert d[ML.DT_NORMAL] == d[ML.DT_FX] == d[ML.DT_FY] == 0.0
