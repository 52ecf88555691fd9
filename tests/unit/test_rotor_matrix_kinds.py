"""Each rotor matrix's shape, as the machine kernel reads it (docs/design.md#reduction-for-contact).

The kernel skips a rotor matrix's exact zeros (``physics.layout.KIND_*``); a
reduced rotor's basis is made so that its mass is the identity and its stiffness diagonal.
Whether the kernel's products are right is the numpy reference's test
(``test_machine_transient.py::test_the_kernel_matches_the_numpy_reference_on_a_damped_shaft``,
full order and reduced); here, that the shapes are found and the reduction keeps its modes.
"""

from __future__ import annotations

import numpy as np
import pytest

from ambcontact.machine import MachineRun
from ambcontact.machine.packing import matrix_kind, pack_machine
from ambcontact.machine.reduction import ReducedRotor, free_free_modes
from ambcontact.physics import layout as ML
from ambcontact.presets import machine

SLOTS = (ML.IP_KIND_MINV, ML.IP_KIND_C, ML.IP_KIND_G, ML.IP_KIND_K)
Z, D, F = ML.KIND_ZERO, ML.KIND_DIAGONAL, ML.KIND_DENSE


def _kinds(m) -> tuple[int, ...]:
    ip = pack_machine(m, MachineRun()).ip
    return tuple(int(ip[s]) for s in SLOTS)


def test_matrix_kind_tells_zero_diagonal_and_dense_apart_by_exact_zeros():
    assert matrix_kind(np.zeros((3, 3))) == Z
    assert matrix_kind(np.diag([1.0, 0.0, 2.0])) == D
    almost = np.eye(3)
    almost[0, 2] = 1e-300                  # tiny is not zero: the kernel must multiply it
    assert matrix_kind(almost) == F


@pytest.mark.parametrize(("name", "reduced", "expected"), [
    ("rigid-body", False, (D, Z, F, Z)),    # M^-1 diagonal, no C or K, G couples the tilts
    ("ross-rig", False, (F, F, F, F)),      # a finite-element shaft
    ("ross-rig", True, (D, F, F, D)),       # reduced: identity mass, modal stiffness
])
def test_each_rotor_matrix_is_packed_with_its_shape(name, reduced, expected):
    m = machine(name)
    if reduced:
        m = ReducedRotor.for_machine(m, modes=8)
    assert _kinds(m) == expected


def test_a_reduced_rotor_has_identity_mass_and_diagonal_stiffness_and_keeps_its_modes():
    """The Ritz rotation of the flexible columns leaves the kept free-free modes where they
    were: the lowest diagonal stiffnesses are their ``omega^2`` (to 1e-9), and the rigid-body
    coordinates have none."""
    m = ReducedRotor.for_machine(machine("ross-rig"), modes=8)
    rotor = m.rotor
    assert np.array_equal(rotor.mass_matrix(), np.eye(len(rotor.dofs)))
    k = rotor.stiffness_matrix()
    assert np.array_equal(k, np.diag(np.diag(k)))
    omega, _ = free_free_modes(rotor.full)
    planar = np.diag(k)[0::2]                # (xz, yz) pairs
    rigid = len(planar) - rotor.kept_modes - rotor.static_modes
    assert np.all(np.abs(planar[:rigid]) < 1e-6 * planar.max())
    np.testing.assert_allclose(np.sqrt(planar[rigid:rigid + rotor.kept_modes]),
                               omega[:rotor.kept_modes], rtol=1e-9)
