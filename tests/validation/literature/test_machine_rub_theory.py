"""Whole-machine synchronous rub, receptance (Keogh-Cole) form, against independent references.

References:
- the disk's closed form (paper Eqs 4-10, :func:`theory.rub_branches`,
  :func:`theory.amb_recovery_min_force`, paper form), which a machine of one
  rigid disk on one equivalent spring-damper AMB must reproduce, and the
  disk's receptance ``1 / (m (wn^2 - Omega^2 + 2 i xi wn Omega))`` (Eq. 4);
- a symmetric rigid body on two equal bearings at ``+-a``, forced at its
  centre of mass: only the cylindrical mode moves, a disk of the same mass
  on twice the stiffness and damping (e.g. Friswell, Penny, Garvey and
  Lees, *Dynamics of Rotating Machines*, 2010, section 3.6);
- on the shipped gyroscopic, non-collocated machine: the contact geometry
  ``|n| = 1``, the isotropy of the closed loop (no backward response to a
  forward force), numerical root finding (scipy brentq on
  ``|c_r + H q f| - |w_E|``), and the superposition of a synchronous AMB
  force with the unbalance (an AMB force at a plane is an unbalance there).
"""

from __future__ import annotations

import cmath
import math

import numpy as np
import pytest
from scipy.optimize import brentq, minimize_scalar

from ambcontact import TDB, Contact, System, presets, theory
from ambcontact.engine.model import LinearAMB, Rotor
from ambcontact.machine import (
    AMBStation,
    Machine,
    RigidBodyRotor,
    RigidDiskRotor,
    TDBStation,
    Unbalance,
    linear_system,
)
from ambcontact.machine.disk_scenario import disk_machine

MASS, WN, XI, SPEED, C_R, MU, FU = 4.25, 638.0, 0.086, 1000.0, 0.4e-3, 0.05, 425.0
PHASES = [180.0, 150.0, -150.0, 120.0, -170.0, 90.0]


def _disk(fu: float = FU, phase_deg: float = 0.0, speed: float = SPEED) -> Machine:
    return Machine(rotor=RigidDiskRotor(mass=MASS), speed=speed, max_speed=max(speed, 1500.0),
                   ambs=(AMBStation.equivalent("amb", 0.0, MASS * WN**2, 2 * XI * WN * MASS),),
                   tdbs=(TDBStation(name="tdb", clearance=C_R, friction_coefficient=MU),),
                   unbalances=(Unbalance(magnitude=fu / speed**2, phase_deg=phase_deg),))


def _paper_system(mass: float = MASS, fu: float = FU, phase_deg: float = 0.0,
                  speed: float = SPEED) -> System:
    return System(rotor=Rotor(mass=mass, unbalance_force=fu, unbalance_phase_deg=phase_deg,
                              speed=speed),
                  amb=LinearAMB(natural_frequency=WN, damping_ratio=XI),
                  tdb=TDB(clearance=C_R), contact=Contact(friction_coefficient=MU))


def _assert_same_branches(machine_branches, disk_branches):
    assert len(machine_branches) == len(disk_branches) > 0
    for b, d in zip(machine_branches, disk_branches, strict=True):
        assert b.contact_force == pytest.approx(d.contact_force, rel=1e-9)
        assert b.driving_force == pytest.approx(d.driving_force, rel=1e-9)
        assert b.psi_deg == pytest.approx(d.psi_deg, abs=1e-7)
        assert b.angle_deg == pytest.approx(d.angle_deg, abs=1e-7)


@pytest.mark.parametrize("form", ["paper", "hardware"])
def test_the_papers_fig1_read_as_a_machine_has_the_papers_branches(form):
    """The input adapter's machine of the paper's Fig 1 (its linearised AMB as the
    equivalent spring-damper) against Eqs 4-10 and their hardware form, on the scenario."""
    case = presets.paper("fig1")
    machine, _ = disk_machine(case)
    _assert_same_branches(theory.machine_rub_branches(machine, "tdb", form=form),
                          theory.rub_branches(case.system, form=form))


@pytest.mark.parametrize("speed", [300.0, 638.0, 1000.0, 2000.0])
def test_disk_receptance_is_one_over_the_dynamic_stiffness(speed):
    h = theory.synchronous_receptance(_disk(), speed)(0.0, 0.0)
    expected = 1.0 / (MASS * (WN**2 - speed**2 + 2j * XI * WN * speed))
    assert abs(h - expected) <= 1e-12 * abs(expected)


def test_disk_contact_free_orbit_is_the_papers():
    w_e = theory.unbalance_response(_disk(), 0.0)
    expected = theory.contact_free_orbit(_paper_system())
    assert abs(w_e - expected) <= 1e-12 * abs(expected)


@pytest.mark.parametrize("fu", [240.0, 425.0, 800.0, 1100.0, 2000.0])
def test_disk_branches_are_the_papers(fu):
    _assert_same_branches(theory.machine_rub_branches(_disk(fu), "tdb"),
                          theory.rub_branches(_paper_system(fu=fu), form="paper"))


def test_disk_with_an_unbalance_phase_has_the_papers_branches():
    """Both theories work in the key mark's frame, so with the unbalance at 30 deg their
    branches still agree, angle for angle."""
    _assert_same_branches(theory.machine_rub_branches(_disk(phase_deg=30.0), "tdb"),
                          theory.rub_branches(_paper_system(phase_deg=30.0), form="paper"))


@pytest.mark.parametrize("phase", PHASES)
def test_disk_recovery_threshold_with_an_unbalance_phase_is_the_papers(phase):
    ours = theory.machine_amb_recovery_min_force(_disk(phase_deg=30.0), "tdb", "amb", phase)
    paper = theory.amb_recovery_min_force(_paper_system(phase_deg=30.0), phase, form="paper")
    if paper is None:
        assert ours is None
    else:
        assert ours == pytest.approx(paper, rel=1e-9)


def test_disk_rub_threshold_is_the_papers():
    r_min = theory.machine_rub_min_response(_disk(), "tdb")
    d = theory.dynamic_stiffness(_paper_system())
    assert r_min * abs(d) == pytest.approx(theory.rub_min_unbalance(_paper_system()), rel=1e-12)


@pytest.mark.parametrize("phase", PHASES)
def test_disk_recovery_threshold_is_the_papers(phase):
    ours = theory.machine_amb_recovery_min_force(_disk(), "tdb", "amb", phase)
    paper = theory.amb_recovery_min_force(_paper_system(), phase, form="paper")
    if paper is None:
        assert ours is None
    else:
        assert ours == pytest.approx(paper, rel=1e-9)


def test_symmetric_rigid_body_is_a_disk_on_twice_the_bearing():
    """Bearings m wn^2 / 2 and xi wn m at +-0.2 m: the equivalent disk has wn, xi."""
    mass, z_g, a = 37.0, 0.3, 0.2
    rotor = RigidBodyRotor(mass=mass, transverse_inertia=1.13, polar_inertia=0.046, length=0.6,
                           centre_of_mass=z_g)
    k, c = mass * WN**2 / 2.0, XI * WN * mass
    fu = FU * mass / MASS            # same w_E as the paper's disk
    body = Machine(rotor=rotor, speed=SPEED,
                   ambs=(AMBStation.equivalent("a", z_g - a, k, c),
                         AMBStation.equivalent("b", z_g + a, k, c)),
                   tdbs=(TDBStation(name="mid", position=z_g, clearance=C_R,
                                    friction_coefficient=MU),),
                   unbalances=(Unbalance(position=z_g, magnitude=fu / SPEED**2),))
    disk = _paper_system(mass=mass, fu=fu)
    _assert_same_branches(theory.machine_rub_branches(body, "mid"),
                          theory.rub_branches(disk, form="paper"))
    for phase in (180.0, 150.0):
        ours = theory.machine_amb_recovery_min_force(body, "mid", "a", phase)
        # a force at z_G - a also tilts the body, but the tilt leaves the plane z_G still
        assert ours == pytest.approx(theory.amb_recovery_min_force(disk, phase), rel=1e-9)


# --- the shipped gyroscopic, non-collocated machine -------------------------------------

def _preset(scale: float = 1.0, friction: float | None = None) -> Machine:
    """``rigid-body`` with its unbalance scaled (and the friction of its TDBs changed)."""
    m = presets.machine("rigid-body")
    tdbs = m.tdbs if friction is None else tuple(
        t.replace(friction_coefficient=friction) for t in m.tdbs)
    return m.replace(tdbs=tdbs, unbalances=tuple(
        u.replace(magnitude=u.magnitude * scale) for u in m.unbalances))


def _scale_to(tdb: str, ratio: float, friction: float | None = None) -> float:
    """The unbalance scale that puts ``|w_E|`` at ``ratio`` times the rub threshold."""
    m = _preset(friction=friction)
    z = next(t.position for t in m.tdbs if t.name == tdb)
    return ratio * theory.machine_rub_min_response(m, tdb) / abs(
        theory.unbalance_response(m, z))


def test_preset_closed_loop_is_isotropic():
    """A forward force gives no backward response (both AMB axes alike, round rotor)."""
    m = presets.machine("rigid-body")
    system = linear_system(m)
    a, n = system.matrix, system.n_coordinates
    for z_f in (0.04, 0.15, 0.5):
        b = np.zeros(a.shape[0], complex)
        b[n:2 * n] = np.linalg.solve(m.rotor.mass_matrix(),
                                     m.rotor.displacement_map(z_f).T @ [1.0, -1j])
        x = np.linalg.solve(1j * m.speed * np.eye(a.shape[0]) - a, b)[:n]
        for z in (0.04, 0.3, 0.56):
            xx, xy = m.rotor.displacement_map(z) @ x
            assert abs(xx - 1j * xy) <= 1e-12 * abs(xx + 1j * xy)    # backward part
            assert theory.synchronous_receptance(m)(z, z_f) == pytest.approx(xx, rel=1e-12)


@pytest.mark.parametrize("tdb", ["nde-tdb", "de-tdb"])
@pytest.mark.parametrize("friction", [0.0, 0.1])
def test_preset_branches_lie_on_the_clearance_circle(tdb, friction):
    m = _preset(_scale_to(tdb, 1.5, friction), friction)
    station = next(t for t in m.tdbs if t.name == tdb)
    h = theory.synchronous_receptance(m)
    w_e = theory.unbalance_response(m, station.position)
    h_tt = h(station.position, station.position)
    branches = theory.machine_rub_branches(m, tdb)
    assert len(branches) == 2
    for b in branches:
        n = w_e / (station.clearance + h_tt * (1 + 1j * friction) * b.contact_force)
        assert abs(n) == pytest.approx(1.0, abs=1e-12)
        assert b.angle_deg == pytest.approx(math.degrees(cmath.phase(n)), abs=1e-9)
        assert b.psi_deg == pytest.approx(-b.angle_deg, abs=1e-9)
        # the rotor at the TDB plane: unbalance response plus that of the contact force
        w = w_e + h_tt * (-b.contact_force * (1 + 1j * friction) * n)
        assert abs(w - b.rotor_position) <= 1e-12 * station.clearance
        assert abs(b.rotor_position) == pytest.approx(station.clearance, rel=1e-12)


@pytest.mark.parametrize("tdb", ["nde-tdb", "de-tdb"])
def test_preset_existence_boundary_is_the_closed_form_minimum(tdb):
    count = lambda ratio: len(theory.machine_rub_branches(  # noqa: E731
        _preset(_scale_to(tdb, ratio)), tdb))
    assert count(1 - 1e-9) == 0
    assert count(1 + 1e-9) == 2
    assert count(0.5) == 0
    m = _preset()
    station = next(t for t in m.tdbs if t.name == tdb)
    # above |w_E| = c_r only the high-force branch is left
    c_ratio = station.clearance / theory.machine_rub_min_response(m, tdb)
    assert count(c_ratio * (1 - 1e-9)) == 2
    assert count(c_ratio * (1 + 1e-9)) == 1


@pytest.mark.parametrize("ratio", [1.01, 1.5, 3.0, 10.0])
def test_preset_roots_match_numerical_root_finding(ratio):
    tdb = "nde-tdb"
    m = _preset(_scale_to(tdb, ratio))
    station = next(t for t in m.tdbs if t.name == tdb)
    hq = theory.synchronous_receptance(m)(station.position, station.position) * (
        1 + 1j * station.friction_coefficient)
    r_e = abs(theory.unbalance_response(m, station.position))
    gap = lambda f: abs(station.clearance + hq * f) - r_e  # noqa: E731
    scale = station.clearance / abs(hq)
    low = minimize_scalar(gap, bounds=(0.0, 10 * scale), method="bounded",
                          options={"xatol": 1e-12 * scale}).x
    roots = [brentq(gap, low, 100 * ratio * scale, xtol=1e-14 * scale, rtol=1e-15)]
    if gap(0.0) > 0.0:
        roots.append(brentq(gap, 0.0, low, xtol=1e-14 * scale, rtol=1e-15))
    found = [b.contact_force for b in theory.machine_rub_branches(m, tdb)]
    assert found == pytest.approx(roots, rel=1e-9)


@pytest.mark.parametrize("phase", PHASES)
@pytest.mark.parametrize("amb", ["nde", "de"])
def test_preset_recovery_threshold_by_superposition(phase, amb):
    """An AMB force ``A e^{i phi}`` is an unbalance ``A / Omega^2`` at the actuator plane."""
    tdb = "nde-tdb"
    m = _preset(_scale_to(tdb, 1.5))
    a_min = theory.machine_amb_recovery_min_force(m, tdb, amb, phase)
    z_amb = next(s.position for s in m.ambs if s.name == amb)

    def count(amplitude):
        extra = Unbalance(position=z_amb, magnitude=amplitude / m.speed**2, phase_deg=phase)
        return len(theory.machine_rub_branches(m.replace(unbalances=(*m.unbalances, extra)),
                                               tdb))

    if a_min is None:
        assert all(count(a) > 0 for a in np.geomspace(1.0, 1e5, 60))
    else:
        assert a_min > 0.0
        assert count(a_min * (1 - 1e-7)) > 0
        assert count(a_min * (1 + 1e-7)) == 0


@pytest.mark.parametrize("amb", ["nde", "de"])
@pytest.mark.parametrize("offset", [0.0, -20.0, 20.0])
def test_preset_recovery_along_the_best_ray(amb, offset):
    """Pushing ``w_E`` straight at the centre needs ``(|w_E| - r_min) / |H(z_T, z_amb)|``.

    The far bearing (``de``) recovers the ``nde`` end too, near the opposite
    phase (the rotor tilts about a point between them).
    """
    tdb = "nde-tdb"
    m = _preset(_scale_to(tdb, 1.5))
    z_t = next(t.position for t in m.tdbs if t.name == tdb)
    z_amb = next(s.position for s in m.ambs if s.name == amb)
    h = theory.synchronous_receptance(m)(z_t, z_amb)
    w_e = theory.unbalance_response(m, z_t)
    r_min = theory.machine_rub_min_response(m, tdb)
    best = math.degrees(cmath.phase(-w_e / h))
    a_min = theory.machine_amb_recovery_min_force(m, tdb, amb, best + offset)
    if offset == 0.0:
        assert a_min == pytest.approx((abs(w_e) - r_min) / abs(h), rel=1e-9)
    else:
        assert a_min > (abs(w_e) - r_min) / abs(h)
    extra = lambda a: Unbalance(position=z_amb, magnitude=a / m.speed**2,  # noqa: E731
                                phase_deg=best + offset)
    for factor, expected in ((1 - 1e-7, 2), (1 + 1e-7, 0)):
        moved = m.replace(unbalances=(*m.unbalances, extra(a_min * factor)))
        assert len(theory.machine_rub_branches(moved, tdb)) == expected


def test_preset_recovery_is_not_needed_below_the_threshold():
    m = _preset(_scale_to("nde-tdb", 0.9))
    assert theory.machine_amb_recovery_min_force(m, "nde-tdb", "nde", 180.0) == 0.0


def test_unknown_station_names_are_refused():
    from ambcontact.errors import ParameterError

    with pytest.raises(ParameterError, match="tdb"):
        theory.machine_rub_branches(presets.machine("rigid-body"), "nope")
    with pytest.raises(ParameterError, match="amb"):
        theory.machine_amb_recovery_min_force(presets.machine("rigid-body"), "nde-tdb", "x",
                                              180.0)
