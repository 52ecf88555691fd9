"""Every rotor model is a RotorModel: matrices over its coordinates and maps to its stations.

Reference: the properties the equations of motion need of any rotor
(docs/design.md#whole-machines): ``M`` symmetric and positive definite (a
kinetic energy), ``K`` symmetric and ``C`` positive semi-definite (a strain
energy, a loss), ``G`` skew (the gyroscopic forces do no work), and ``B(z)``
2 x n, moving every point of the rotor with a translation of the whole
(``B(z) T = I``, ``T`` the rotor's translation in ``q``).
"""

import numpy as np
import pytest

from ambcontact import presets
from ambcontact.machine import RigidBodyRotor, RigidDiskRotor, RotorModel, ShaftRotor
from ambcontact.machine.reduction import ReducedRotor


def _translation(rotor) -> np.ndarray:
    """``T`` (n x 2): the whole rotor moved by ``(x, y)``."""
    if hasattr(rotor, "translation_map"):
        return rotor.translation_map()
    if hasattr(rotor, "rigid_body_map"):
        return rotor.rigid_body_map()[:, :2]
    return np.eye(len(rotor.dofs))[:, :2]


ROTORS = {
    "disk": RigidDiskRotor(mass=4.25),
    "rigid body": RigidBodyRotor(),
    "shaft": presets.machine("flexible").rotor,
    "reduced shaft": ReducedRotor(full=ShaftRotor.uniform(1.0, 0.05, 10),
                                  positions=(0.0, 0.5, 1.0), modes=1),
}


@pytest.mark.parametrize("name", list(ROTORS))
def test_every_rotor_model_is_a_rotor_with_the_matrices_it_claims(name):
    rotor = ROTORS[name]
    assert isinstance(rotor, RotorModel)
    n = len(rotor.dofs)
    m, c, g, k = (rotor.mass_matrix(), rotor.damping_matrix(), rotor.gyroscopic_matrix(),
                  rotor.stiffness_matrix())
    assert all(a.shape == (n, n) for a in (m, c, g, k))
    scale = np.abs(m).max()
    np.testing.assert_allclose(m, m.T, atol=1e-12 * scale)
    assert np.linalg.eigvalsh(0.5 * (m + m.T)).min() > 0.0
    np.testing.assert_allclose(k, k.T, atol=1e-9 * max(np.abs(k).max(), 1.0))
    assert np.linalg.eigvalsh(0.5 * (c + c.T)).min() >= -1e-9 * max(np.abs(c).max(), 1.0)
    np.testing.assert_allclose(g, -g.T, atol=1e-12 * max(np.abs(g).max(), 1.0))
    assert rotor.polar_inertia >= 0.0
    for z in (0.0, 0.5):
        b = rotor.displacement_map(z)
        assert b.shape == (2, n)
        np.testing.assert_allclose(b @ _translation(rotor), np.eye(2), atol=1e-9)
