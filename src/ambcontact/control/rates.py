"""How the detector performs: latency on the paper's rub, false alarms on noisy contact-free runs.

False alarms are counted on contact-free runs that start on the
contact-free orbit of Eq. (4) (linearised AMB, orbit radii set by the
unbalance force), sampled at ``samples_per_revolution`` a revolution, with
Gaussian sensor noise. A *false onset* is an entry into ``TOUCHING``; a
*false persistent* is a declaration of persistent contact, the one that
would set the supervisor acting.

>>> row = false_alarms(0.5, 3e-6, revolutions=20)
>>> row["false_onsets"], row["false_persistent"]
(0, 0)
"""

from __future__ import annotations

import math

import numpy as np

from ..engine.model import InitialState
from ..engine.simulate import simulate
from ..presets import paper
from ..theory.orbit import contact_free_orbit, dynamic_stiffness
from .detector import ContactDetector, ContactState
from .policies import amb_phase_choosing
from .sensors import Measurement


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
    rng = np.random.default_rng(seed)
    noise = noise_m * (rng.standard_normal(result.t.size) + 1j * rng.standard_normal(result.t.size))
    detector = ContactDetector(system.tdb.clearance)
    onsets = persistent = touched = 0
    state = ContactState.FREE
    for t, z in zip(result.t[1:], result.rotor_position[1:] + noise[1:], strict=True):
        count = detector.revolution_count
        new = detector.update(Measurement(t, complex(z), 0j, system.rotor.speed * t))
        if detector.revolution_count != count:
            touched += detector.revolutions[-1].touching_fraction > 0.0
        onsets += new is ContactState.TOUCHING and state is ContactState.FREE
        persistent += new is ContactState.PERSISTENT and state is not ContactState.PERSISTENT
        state = new
    return {"orbit_radius_mm": abs(w) * 1e3, "noise_um": noise_m * 1e6,
            "revolutions": revolutions, "true_contacts": len(result.episodes),
            "false_onsets": onsets, "false_persistent": persistent,
            "revolutions_with_a_touching_sample": touched,
            "false_onsets_per_1000_revs": 1000.0 * onsets / revolutions}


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


def report(fractions=(0.42, 0.8, 0.9, 0.95), noises=(1e-6, 3e-6, 10e-6),
           revolutions: int = 300) -> dict:
    """Detection delays and the false-alarm table."""
    return {"detection": detection_delays(),
            "false_alarms": [false_alarms(f, n, revolutions) for f in fractions for n in noises]}
