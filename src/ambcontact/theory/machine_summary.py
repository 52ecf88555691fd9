"""Every closed-form rub number of a machine in one dict: the ``theory MACHINE.toml`` output.

Per TDB the receptance-form rub (:mod:`.machine_rub`), for every pair of
TDBs the rubs with both in contact (:mod:`.machine_rub_planes`) and, on
request, the stability of each branch from the rotating-frame Jacobian of
the transient's model (:mod:`.machine_rub_stability`).
"""

from __future__ import annotations

import cmath
import functools
import itertools
import math

from ..errors import ParameterError
from ..machine import Machine
from .machine_rub import (
    machine_amb_recovery_min_force,
    machine_rub_branches,
    machine_rub_min_response,
    synchronous_receptance,
    unbalance_response,
)
from .machine_rub_planes import machine_rub_pairs
from .machine_rub_stability import branch_contacts, steady_rub
from .rub import wrap_deg

CONVENTIONS = {
    "rotating_frame": "w = z exp(-i Omega t): from the rotor's key mark",
    "phases": "AMB force phases from the key mark (each unbalance has its own)",
    "form": "paper: rigid TDB ring, rigid contact; rub_pairs: two TDBs in contact at once",
    "stability": "of the steady rub of the transient's own model (contact stiffness, "
                 "rings, amplifier limits), found from the branch's hardware form (rings "
                 "and contact compliance included): eigenvalues of the rotating-frame "
                 "Jacobian, stable when every real part is negative",
}


def _verdict(machine: Machine, names, hardware) -> dict:
    """``stable`` and the leading eigenvalue of the transient's rub near a hardware-form branch.

    ``hardware`` is ``(forces, normals)`` of that branch, or a reason there is none.
    """
    none = {"stable": None, "leading_eigenvalue_per_s": None, "transient_contact_forces_N": None}
    if isinstance(hardware, str):
        return none | {"note": hardware}
    stations = {t.name: t for t in machine.tdbs}
    forces, normals = hardware
    contacts = branch_contacts(names, forces, normals,
                               [stations[n].friction_coefficient for n in names])
    try:
        rub = steady_rub(machine, contacts)
    except ParameterError as err:
        return none | {"note": str(err)}
    lead = complex(rub.eigenvalues[0])
    return {"stable": rub.stable,
            "leading_eigenvalue_per_s": {"real": lead.real, "imag": abs(lead.imag)},
            "transient_contact_forces_N": [rub.contact_forces[n] for n in names]}


def _hardware(branches, compute) -> list:
    """The hardware-form counterpart of each paper branch, index by index, or why not."""
    try:
        found = compute()
    except ParameterError as err:
        return [str(err)] * len(branches)
    if len(found) != len(branches):
        return [f"the hardware form has {len(found)} branches here, the paper form "
                f"{len(branches)}"] * len(branches)
    return found


def _tdb_entry(machine: Machine, station, phases_deg, omega, h, stability: bool) -> dict:
    w_e = unbalance_response(machine, station.position, omega, receptance=h)
    paper = machine_rub_branches(machine, station.name, omega)
    hardware = _hardware(paper, lambda: machine_rub_branches(machine, station.name, omega,
                                                             form="hardware"))
    branches = []
    for b, hw in zip(paper, hardware, strict=True):
        entry = {"contact_force_N": b.contact_force, "angle_deg": b.angle_deg,
                 "psi_deg": b.psi_deg}
        if stability:
            start = hw if isinstance(hw, str) else ([hw.contact_force], [hw.normal])
            entry |= _verdict(machine, [station.name], start)
        branches.append(entry)
    return {
        "name": station.name,
        "clearance_mm": station.clearance * 1e3,
        "contact_free_response_mm": abs(w_e) * 1e3,
        "contact_free_angle_deg": wrap_deg(math.degrees(cmath.phase(w_e))),
        "contact_free": abs(w_e) < station.clearance,
        "rub_min_response_mm": machine_rub_min_response(machine, station.name, omega) * 1e3,
        "rub_branches": branches,
        "amb_recovery_min_force_N": {
            amb.name: {f"{p:g}": machine_amb_recovery_min_force(machine, station.name,
                                                               amb.name, p, omega)
                       for p in phases_deg}
            for amb in machine.ambs},
    }


def _pairs(machine: Machine, omega: float, stability: bool) -> list[dict]:
    out = []
    for a, b in itertools.combinations([t.name for t in machine.tdbs], 2):
        paper = machine_rub_pairs(machine, (a, b), omega)
        pairs = functools.partial(machine_rub_pairs, machine, (a, b), omega, form="hardware")
        hardware = _hardware(paper, pairs)
        for pair, hw in zip(paper, hardware, strict=True):
            entry = {"tdbs": [a, b], "contact_forces_N": list(pair.contact_forces),
                     "angles_deg": list(pair.angles_deg)}
            if stability:
                start = hw if isinstance(hw, str) else (hw.contact_forces, hw.normals)
                entry |= _verdict(machine, [a, b], start)
            out.append(entry)
    return out


def machine_summary(machine: Machine, phases_deg=(180.0, 150.0, -150.0),
                    speed: float | None = None, *, stability: bool = False) -> dict:
    """The closed-form rub numbers of a machine (the ``theory FILE.toml`` JSON).

    Per TDB: the contact-free response there (``|w_E|`` and its angle), whether
    it lies inside the clearance, the smallest response at which a rub exists,
    every rub branch, and for each AMB and phase (from the key mark) the
    smallest synchronous AMB force that leaves no rub (None: no amplitude).
    ``rub_pairs``: every rub with two TDBs in contact at once. With
    ``stability``, each branch also gets ``stable`` and its leading
    eigenvalue (this compiles the machine's transient model on first use).

    Examples
    --------
    >>> from ambcontact.presets import machine
    >>> info = machine_summary(machine("rigid-body"), [180.0])
    >>> [t["name"] for t in info["tdbs"]], info["tdbs"][0]["contact_free"], info["rub_pairs"]
    (['nde-tdb', 'de-tdb'], True, [])
    """
    omega = machine.speed if speed is None else float(speed)
    if omega != machine.speed:
        machine = machine.replace(speed=omega, max_speed=max(machine.max_speed, omega))
    h = synchronous_receptance(machine, omega)
    return {"machine": machine.name, "speed_rad_s": omega, "form": "paper",
            "tdbs": [_tdb_entry(machine, s, phases_deg, omega, h, stability)
                     for s in machine.tdbs],
            "rub_pairs": _pairs(machine, omega, stability),
            "conventions": CONVENTIONS}
