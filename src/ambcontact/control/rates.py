"""How the detector performs: latency on a rub, false alarms on noisy contact-free runs.

False alarms are counted on contact-free runs, sampled at
``samples_per_revolution`` a revolution, with Gaussian sensor noise. A
*false onset* is an entry into ``TOUCHING``; a *false persistent* is a
declaration of persistent contact, the one that would set the supervisor
acting.

- The paper's disk (:func:`report`): each run starts on the contact-free
  orbit of Eq. (4) (linearised AMB, orbit radii set by the unbalance
  force); the latency is that of the Fig 4 and Fig 1 rubs.
- A whole machine (:func:`machine_report`), watched at one TDB plane: the
  machine's unbalances are scaled so that the linear loop's contact-free
  orbit at that plane (:func:`~ambcontact.theory.machine_rub.unbalance_response`)
  has the asked radius (one unbalance at the plane if the machine has
  none). Each run starts with the rotor on that loop's steady orbit
  (:func:`on_the_orbit`: its controllers' states at zero, a flexible
  rotor's as the rigid-body motion nearest to it) and is counted after
  :data:`SETTLE_REVOLUTIONS`, once what is left of the start has gone. The
  latency is that of the machine's own run (its file's initial state and
  length), under the AMB policy.

>>> row = false_alarms(0.5, 3e-6, revolutions=20)
>>> row["false_onsets"], row["false_persistent"]
(0, 0)
"""

from __future__ import annotations

import math

import numpy as np

from ..engine.model import InitialState, Solver
from ..errors import ParameterError
from ..machine import (
    Machine,
    MachineInitial,
    MachineRun,
    RigidBodyRotor,
    RigidDiskRotor,
    Unbalance,
    simulate_machine,
)
from ..machine.scenario_run import simulate
from ..presets import paper
from ..theory.machine_rub import synchronous_receptance, synchronous_state, unbalance_response
from ..theory.orbit import contact_free_orbit, dynamic_stiffness
from .detector import ContactDetector, ContactState
from .machine_estimator import find_station
from .policies import amb_phase_choosing
from .sensors import Measurement

#: The false-alarm table's orbit radii (fractions of the clearance) and noise levels (m rms).
FRACTIONS = (0.42, 0.8, 0.9, 0.95)
NOISES = (1e-6, 3e-6, 10e-6)
#: Revolutions a machine's contact-free run settles for before its alarms are counted.
SETTLE_REVOLUTIONS = 50


def false_alarms(orbit_fraction: float, noise_m: float, revolutions: int = 300,
                 samples_per_revolution: int = 32, seed: int = 0) -> dict:
    """False onsets and persistent declarations on a contact-free orbit of radius ``f c_r``."""
    base = paper("fig1")
    system = base.system
    f_u = orbit_fraction * system.tdb.clearance * abs(dynamic_stiffness(system))
    system = system.replace(rotor=system.rotor.replace(unbalance_force=f_u))
    w = contact_free_orbit(system)
    v = 1j * system.rotor.speed * w
    period = 2.0 * math.pi / system.rotor.speed
    scenario = base.replace(system=system, initial=InitialState(
        rotor_position=(w.real, w.imag), rotor_velocity=(v.real, v.imag))).with_solver(
        t_end=revolutions * period, samples_per_revolution=samples_per_revolution)
    result = simulate(scenario)
    onsets, persistent, touched = _count_alarms(result.t, result.rotor_position, noise_m, seed,
                                                system.tdb.clearance, system.rotor.speed)
    return {"orbit_radius_mm": abs(w) * 1e3, "noise_um": noise_m * 1e6,
            "revolutions": revolutions, "true_contacts": len(result.episodes),
            "false_onsets": onsets, "false_persistent": persistent,
            "revolutions_with_a_touching_sample": touched,
            "false_onsets_per_1000_revs": 1000.0 * onsets / revolutions}


def _count_alarms(t: np.ndarray, z: np.ndarray, noise_m: float, seed: int, clearance: float,
                  speed: float) -> tuple[int, int, int]:
    """The detector on the samples ``z(t)`` (m, fixed frame) plus Gaussian noise: its false
    onsets, false persistent declarations and revolutions with a touching sample (the key
    mark's angle ``speed t``)."""
    rng = np.random.default_rng(seed)
    noise = noise_m * (rng.standard_normal(t.size) + 1j * rng.standard_normal(t.size))
    detector = ContactDetector(clearance)
    onsets = persistent = touched = 0
    state = ContactState.FREE
    for time_, measured in zip(t[1:], z[1:] + noise[1:], strict=True):
        count = detector.revolution_count
        new = detector.update(Measurement(time_, complex(measured), 0j, speed * time_))
        if detector.revolution_count != count:
            touched += detector.revolutions[-1].touching_fraction > 0.0
        onsets += new is ContactState.TOUCHING and state is ContactState.FREE
        persistent += new is ContactState.PERSISTENT and state is not ContactState.PERSISTENT
        state = new
    return onsets, persistent, touched


def detection_delays() -> dict:
    """Persistent-contact detection delay on the paper's Fig 4 (nonlinear) and Fig 1 rubs."""
    from .closed_loop import simulate_supervised

    out = {}
    for case in ("fig4", "fig1"):
        scenario = paper(case).with_solver(t_end=0.2)
        run = simulate_supervised(scenario, amb_phase_choosing())
        revolution = 2.0 * math.pi / scenario.system.rotor.speed
        delay = run.summary["detection_delay_s"]
        out[case] = {"contact_onset_detected_s": run.summary["contact_onset_detected_s"],
                     "persistent_detected_s": run.summary["persistent_contact_detected_s"],
                     "detection_delay_ms": 1e3 * delay, "detection_delay_revs": delay / revolution}
    return out


def report(fractions=FRACTIONS, noises=NOISES, revolutions: int = 300) -> dict:
    """Detection delays and the false-alarm table."""
    return {"detection": detection_delays(),
            "false_alarms": [false_alarms(f, n, revolutions) for f in fractions for n in noises]}


def unbalanced_for_orbit(machine: Machine, watch: str, radius: float) -> Machine:
    """``machine`` with its unbalances scaled so that the linear loop's contact-free orbit at
    TDB ``watch``'s plane has ``radius`` (m); one unbalance at that plane if it has none, or if
    theirs move the plane by nothing.

    >>> from ambcontact.presets import machine
    >>> m = unbalanced_for_orbit(machine("rigid-body"), "nde-tdb", 1e-5)
    >>> nde = find_station(m.tdbs, "nde-tdb", "watch", "TDB")
    >>> round(abs(unbalance_response(m, nde.position)) * 1e6, 9)   # um
    10.0
    """
    tdb = find_station(machine.tdbs, watch, "--watch", "TDB")
    receptance = synchronous_receptance(machine)
    now = abs(unbalance_response(machine, tdb.position, receptance=receptance))
    if machine.unbalances and now > 0.0:
        return machine.replace(unbalances=tuple(
            u.replace(magnitude=u.magnitude * radius / now) for u in machine.unbalances))
    per_kg_m = abs(receptance(tdb.position, tdb.position)) * machine.speed**2
    return machine.replace(unbalances=(Unbalance(position=tdb.position,
                                                 magnitude=radius / per_kg_m),))


def on_the_orbit(machine: Machine) -> MachineInitial:
    """The rotor's state at ``t = 0`` on the steady unbalance orbit of the linear loop
    (:func:`~ambcontact.theory.machine_rub.synchronous_state`); for a flexible rotor the
    rigid-body motion about its centre of mass nearest to it (least squares).

    >>> from ambcontact.presets import machine
    >>> m = machine("rigid-body")
    >>> start = on_the_orbit(m)
    >>> nde = m.tdbs[0].position
    >>> w = unbalance_response(m, nde)                 # the orbit at nde-tdb, at t = 0
    >>> z = m.rotor.displacement_map(nde) @ start.coordinates(m.rotor)[0]
    >>> bool(abs(complex(*z) - w) < 1e-9 * abs(w))
    True
    """
    forces = [(u.position, u.magnitude * machine.speed**2
               * complex(math.cos(math.radians(u.phase_deg)), math.sin(math.radians(u.phase_deg))))
              for u in machine.unbalances]
    x = synchronous_state(machine, forces)
    rotor = machine.rotor
    n = len(rotor.dofs)
    q, dq = x[:n].real, x[n:2 * n].real
    if isinstance(rotor, RigidDiskRotor):
        return MachineInitial(rotor_position=(q[0], q[1]), rotor_velocity=(dq[0], dq[1]))
    if not isinstance(rotor, RigidBodyRotor):
        rigid = rotor.rigid_body_map(rotor.centre_of_mass)
        q, dq = (np.linalg.lstsq(rigid, v, rcond=None)[0] for v in (q, dq))
    return MachineInitial(rotor_position=(q[0], q[1]), tilt=(q[2], q[3]),
                          rotor_velocity=(dq[0], dq[1]), tilt_rate=(dq[2], dq[3]))


def machine_false_alarms(machine: Machine, watch: str, orbit_fraction: float, noise_m: float,
                         revolutions: int = 300, samples_per_revolution: int = 32,
                         seed: int = 0) -> dict:
    """False onsets and persistent declarations at TDB ``watch``'s plane of ``machine``, on a
    contact-free orbit of radius ``f c_r`` there in the linear loop (the module's notes).

    ``orbit_radius_mm`` is the orbit the run kept (its mean radius while
    the alarms were counted), ``linear_orbit_radius_mm`` the one asked
    for. ``true_contacts`` counts the contacts the watched TDB really had
    meanwhile (an orbit near the clearance can be thrown into a lasting
    rub by what is left of the start); with any, the row's alarms are no
    false ones and read None.
    """
    return _alarm_rows(machine, watch, orbit_fraction, (noise_m,), revolutions,
                       samples_per_revolution, seed)[0]


def _alarm_rows(machine: Machine, watch: str, orbit_fraction: float, noises, revolutions: int,
                samples_per_revolution: int = 32, seed: int = 0) -> list[dict]:
    """:func:`machine_false_alarms` at each of ``noises``, from one run (the noise is the
    sensors', added to the samples)."""
    tdb = find_station(machine.tdbs, watch, "--watch", "TDB")
    unbalanced = unbalanced_for_orbit(machine, watch, orbit_fraction * tdb.clearance)
    period = 2.0 * math.pi / machine.speed
    settled = SETTLE_REVOLUTIONS * period
    run = MachineRun(solver=Solver(t_end=settled + revolutions * period,
                                   samples_per_revolution=samples_per_revolution),
                     initial=on_the_orbit(unbalanced))
    result = simulate_machine(unbalanced, run)
    trace = result.tdb(watch)
    counted = result.t >= settled - 1e-9 * period
    t, z = result.t[counted], trace.position[counted]
    contacts = sum(e.end is None or e.end >= settled for e in trace.episodes)
    run_row = {"orbit_radius_mm": float(np.mean(np.abs(z))) * 1e3,
               "linear_orbit_radius_mm": orbit_fraction * tdb.clearance * 1e3}
    rows = []
    for noise_m in noises:
        onsets = persistent = touched = None
        if not contacts:
            onsets, persistent, touched = _count_alarms(t, z, noise_m, seed, tdb.clearance,
                                                        machine.speed)
        rows.append({
            **run_row, "noise_um": noise_m * 1e6, "revolutions": revolutions,
            "true_contacts": contacts, "false_onsets": onsets, "false_persistent": persistent,
            "revolutions_with_a_touching_sample": touched,
            "false_onsets_per_1000_revs": None if contacts else 1000.0 * onsets / revolutions})
    return rows


def machine_detection_delay(machine: Machine, run: MachineRun, watch: str) -> dict:
    """Persistent-contact detection delay at TDB ``watch`` in ``machine``'s ``run`` (its initial
    state and length), with the AMB policy acting; None where the run has no persistent rub
    there."""
    from .machine_loop import simulate_supervised_machine

    supervised = simulate_supervised_machine(machine, amb_phase_choosing(), watch=watch,
                                             run=MachineRun(solver=run.solver,
                                                            initial=run.initial))
    summary = supervised.summary
    delay = summary["detection_delay_s"]
    if delay is not None and not math.isfinite(delay):
        delay = None
    revolution = 2.0 * math.pi / machine.speed
    return {"contact_onset_detected_s": summary["contact_onset_detected_s"],
            "persistent_detected_s": summary["persistent_contact_detected_s"],
            "detection_delay_ms": None if delay is None else 1e3 * delay,
            "detection_delay_revs": None if delay is None else delay / revolution}


def machine_report(machine: Machine, run: MachineRun, watch: str | None = None,
                   fractions=FRACTIONS, noises=NOISES, revolutions: int = 300) -> dict:
    """:func:`report` for a whole machine watched at TDB ``watch`` (default its first)."""
    if not machine.tdbs:
        raise ParameterError("machine.tdbs", "()", "at least one TDB for the detector to watch")
    watch = machine.tdbs[0].name if watch is None else watch
    find_station(machine.tdbs, watch, "--watch", "TDB")
    return {"watch": watch,
            "detection": {machine.name: machine_detection_delay(machine, run, watch)},
            "false_alarms": [row for f in fractions
                             for row in _alarm_rows(machine, watch, f, noises, revolutions)]}
