"""Physics invariants of the compiled force kernels.

References: the contact model of DESIGN.md (a contact never pulls;
friction is tangential and opposes the slip; action equals reaction).
"""

from __future__ import annotations

import math

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from ambcontact import Contact, presets
from ambcontact.engine.packing import pack
from ambcontact.physics import layout as L
from ambcontact.physics.contact import normal_force
from ambcontact.physics.friction import friction_force, slip_velocity
from ambcontact.physics.rhs import diagnostics, rhs

finite = st.floats(-1e3, 1e3, allow_nan=False)


@settings(max_examples=300, deadline=None)
@given(delta=st.floats(-1e-3, 1e-3, allow_nan=False), rate=finite,
       law=st.sampled_from([L.LAW_LINEAR, L.LAW_HERTZ, L.LAW_HUNT_CROSSLEY]),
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


def test_slip_of_pure_spin_is_surface_speed():
    assert slip_velocity(0.0, 0.0, 0.6, 0.8, 14.6) == 14.6


def _states(n_states, in_contact, rng):
    y = np.zeros(n_states)
    angle = rng.uniform(-math.pi, math.pi)
    r = 0.4e-3 + (5e-6 if in_contact else -5e-6)
    y[L.X], y[L.Y] = r * math.cos(angle), r * math.sin(angle)
    y[L.VX], y[L.VY] = rng.normal(0, 0.2, 2)
    return y


def test_contact_force_is_normal_plus_friction_and_reaction_is_opposite():
    """On random states in contact: the force on the rotor is -fn n + ft t; the TDB gets -F."""
    rng = np.random.default_rng(1)
    case = presets.paper("fig4")
    case = case.replace(system=case.system.replace(contact=Contact(damping=50.0)))
    packed = pack(case)
    p, ip = packed.p.copy(), packed.ip
    m_b = case.system.tdb.mass
    for _ in range(50):
        y = _states(packed.n_states, True, rng)
        t = rng.uniform(0, 0.5)
        p[L.P_SEGMENT_START] = t
        d = diagnostics(np.array([t]), y[None, :], p, ip)[0]
        n = np.array([y[L.X], y[L.Y]]) / math.hypot(y[L.X], y[L.Y])
        tangent = np.array([-n[1], n[0]])
        force = np.array([d[L.D_CONTACT_FX], d[L.D_CONTACT_FY]])
        assert d[L.D_NORMAL_FORCE] > 0.0
        np.testing.assert_allclose(force @ n, -d[L.D_NORMAL_FORCE], rtol=1e-12)
        np.testing.assert_allclose(force @ tangent, d[L.D_FRICTION_FORCE], rtol=1e-12)
        assert d[L.D_FRICTION_FORCE] * d[L.D_SLIP] < 0.0
        # reaction: the TDB acceleration carries -F (mount forces vanish: TDB at rest on base)
        dydt = np.empty(packed.n_states)
        rhs(t, y, p, ip, dydt)
        k = ip[L.IP_TDB]
        np.testing.assert_allclose(m_b * dydt[k + 2:k + 4], -force, rtol=1e-12)


def test_no_force_apart():
    rng = np.random.default_rng(2)
    packed = pack(presets.paper("fig4"))
    for _ in range(20):
        y = _states(packed.n_states, False, rng)
        d = diagnostics(np.array([0.0]), y[None, :], packed.p, packed.ip)[0]
        assert d[L.D_NORMAL_FORCE] == d[L.D_CONTACT_FX] == d[L.D_CONTACT_FY] == 0.0
