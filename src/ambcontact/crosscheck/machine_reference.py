"""A plain-numpy right-hand side of a whole machine, written from the stations themselves.

It shares nothing with the compiled kernel but the state layout
(:mod:`ambcontact.machine.layout`): no packing, no index tables, the
matrices taken from the rotor and the forces from each station's fields,
as ``docs/design.md#whole-machines`` writes them. The tests compare the
kernel with it state by state, in and out of contact.

>>> from ambcontact.presets import machine
>>> from ambcontact.machine.run import MachineRun
>>> f = reference_machine_rhs(machine("rigid-body"), MachineRun())
>>> import numpy as np
>>> f(0.0, np.zeros(33))[:4].round(6).tolist()    # the unbalances alone, at t = 0
[0.0, 0.0, 0.0, 0.0]
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from ..machine import Machine
from ..machine.ball_bearing import ball_loads, ball_set_force
from ..machine.impact import ball_damping
from ..machine.layout import AUDIT, state_layout
from ..machine.run import MachineRun


def _friction(slip: float, normal: float, mu: float, eps: float) -> float:
    return -mu * normal * slip / math.hypot(slip, eps)


def _normal(delta: float, rate: float, law: str, k: float, c: float) -> float:
    if delta <= 0.0:
        return 0.0
    if law == "hertz":
        f = k * delta**1.5 + c * rate
    elif law == "hunt-crossley":
        f = k * delta**1.5 * (1.0 + 1.5 * c * rate)
    else:
        f = k * delta + c * rate
    return max(f, 0.0)


def _effective_mass(rotor, tdb) -> float:
    """``1 / (b M^-1 b^T)`` at the TDB's plane, ``b`` its map's ``x`` row."""
    b = rotor.displacement_map(tdb.position)[0]
    return 1.0 / (b @ np.linalg.inv(rotor.mass_matrix()) @ b)


def _ball_set_support(tdb, balls, alpha: float, ring: np.ndarray, housing: np.ndarray,
                      cage: float) -> np.ndarray:
    """The ball set's force on the race (N, ``x, y``), each ball damped by ``alpha`` (s/m)."""
    return ball_set_force(ring[:2] - housing[:2], cage, balls.stiffness_constant, tdb.balls,
                          tdb.bearing_clearance, ring[2:] - housing[2:], alpha)


def _palmgren(tdb, balls, speed: float, load: float) -> float:
    """Palmgren's ``M0 + M1`` (N m) in his units: ``d_m`` mm, ``nu`` mm^2/s, ``n`` rpm."""
    d_m, n = tdb.pitch_diameter * 1e3, abs(speed) * 60.0 / (2.0 * math.pi)
    nu_n = tdb.palmgren_viscosity * 1e6 * n
    m0 = tdb.palmgren_viscous_factor * d_m**3 * (1e-7 * nu_n ** (2.0 / 3.0) if nu_n >= 2000.0
                                                 else 160e-7) if n > 0.0 else 0.0
    f1 = tdb.palmgren_z * (load / balls.static_load_rating) ** tdb.palmgren_y
    return 1e-3 * (m0 + f1 * load * d_m)


def _magnets(amb, s: np.ndarray, current: np.ndarray) -> np.ndarray:
    """Opposed magnets ``k_m i^2 / g^2`` per axis, coils ``i0 +- i_c`` in ``[0, i0 + limit]``."""
    i0 = amb.bias_current
    top = i0 + amb.current_limit
    cos_a = math.cos(math.radians(amb.pole_angle_deg))
    plus = np.clip(i0 + current, 0.0, top)
    minus = np.clip(i0 - current, 0.0, top)
    g_plus = amb.air_gap - s * cos_a
    g_minus = amb.air_gap + s * cos_a
    return amb.magnet_constant * (plus**2 / g_plus**2 - minus**2 / g_minus**2)


def _power_left(run: MachineRun, t: float) -> float:
    """The failed coils' share of their current at ``t`` (``docs/design.md#rotor-drop``)."""
    failure = run.failure
    if not failure.active or t < failure.time or failure.mode != "power":
        return 1.0
    if failure.decay_time == 0.0:
        return 0.0
    return math.exp(-(t - failure.time) / failure.decay_time)


def _down(run: MachineRun, t: float, station: str) -> list[bool]:
    """Which axes of AMB ``station`` a controller or sensor failure holds down at ``t``."""
    failure = run.failure
    if (not failure.active or failure.mode == "power" or t < failure.time
            or (failure.restarts and t >= failure.restart_at)):
        return [False, False]
    return [failure.fails(station, axis) for axis in "xy"]


def _gravity(machine: Machine, run: MachineRun, acceleration=None) -> np.ndarray:
    """The weight ``m g`` (or ``m a`` for another uniform acceleration) at the centre of mass,
    as generalised forces."""
    rotor = machine.rotor
    a = run.gravity.acceleration if acceleration is None else acceleration
    weight = rotor.mass * np.asarray(a, dtype=float)
    return rotor.displacement_map(getattr(rotor, "centre_of_mass", 0.0)).T @ weight


def _shock(run: MachineRun, t: float) -> np.ndarray:
    """The base's half-sine acceleration at ``t`` (zero outside it)."""
    shock = run.shock
    if not shock.active or not shock.start <= t < shock.start + shock.duration:
        return np.zeros(2)
    return np.asarray(shock.peak_acceleration) * math.sin(math.pi * (t - shock.start)
                                                          / shock.duration)


def _pid_current(amb, layout, y: np.ndarray, s: np.ndarray, rate: np.ndarray,
                 dydt: np.ndarray) -> np.ndarray:
    """The AMB's own PID: its current, its integral's and its filter's rates into ``dydt``."""
    w = np.zeros(2)
    if amb.integral_gain != 0.0:
        k = layout.offset(f"{amb.name}:integral")
        w = y[k:k + 2]
        dydt[k:k + 2] = s
    if amb.derivative_filter_time > 0.0:
        k = layout.offset(f"{amb.name}:filter")
        rate = (s - y[k:k + 2]) / amb.derivative_filter_time
        dydt[k:k + 2] = rate
    return -(amb.proportional_gain * s + amb.integral_gain * w + amb.derivative_gain * rate)


def _general_currents(machine: Machine, run: MachineRun, layout, t: float, y: np.ndarray,
                      dydt: np.ndarray, held: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """The currents ``-(C z + D s)`` of the AMBs each general controller drives (``(x, y)``
    each) and its states' rates ``A z + B s`` into ``dydt``."""
    rotor = machine.rotor
    n = layout.n_coordinates
    ambs = {a.name: a for a in machine.ambs}
    out = {}
    for ctrl in machine.controllers:
        a, b, c, d = ctrl.matrices()
        sensed = np.array([rotor.displacement_map(ambs[name].sensor_position) @ y[:n]
                           for name in ctrl.ambs])                      # (m, 2): x, y
        if run.failure.mode in ("sensor", "sensor-stuck"):
            for r, name in enumerate(ctrl.ambs):
                lost = held.get(name, 0.0) if run.failure.mode == "sensor-stuck" else 0.0
                sensed[r] = np.where(_down(run, t, name), lost, sensed[r])
        z = np.zeros((ctrl.n_states, 2))
        if ctrl.n_states:
            k = layout.offset(f"{ctrl.name}:states")
            z = y[k:k + 2 * ctrl.n_states].reshape(ctrl.n_states, 2)
            dydt[k:k + 2 * ctrl.n_states] = (a @ z + b @ sensed).ravel()
        for r, name in enumerate(ctrl.ambs):
            out[name] = -(c[r] @ z + d[r] @ sensed)
    return out


def reference_machine_rhs(machine: Machine, run: MachineRun,
                          held: dict[str, np.ndarray] | None = None
                          ) -> Callable[[float, np.ndarray], np.ndarray]:
    """``f(t, y) -> dy/dt`` of ``machine`` in the fixed frame (no ramps: the AMB force and the
    TDB whirl at their full size from ``ramp_start + ramp_time`` on).

    A drop's failure acts from ``t >= failure.time``; a free spin's
    ``(phi, Omega)`` are states. ``held[AMB]`` is the ``(x, y)`` a frozen
    controller's current or a stuck sensor's reading holds after it.
    """
    held = {} if held is None else held
    rotor = machine.rotor
    layout = state_layout(machine, free_spin=run.spin.free)
    n = layout.n_coordinates
    m_inv = np.linalg.inv(rotor.mass_matrix())
    g = rotor.gyroscopic_matrix()
    c_rotor, k_rotor = rotor.damping_matrix(), rotor.stiffness_matrix()
    force = run.amb_force
    whirl = run.tdb_whirl
    weight = _gravity(machine, run)
    k_spin = layout.offset("spin")
    ball_constants: dict[str, tuple] = {}

    def ball_set(tdb) -> tuple:
        """A ball TDB's ball set and its balls' damping: constants of the run, found once
        (the damping from the restitution takes two quadratures)."""
        if tdb.name not in ball_constants:
            ball_constants[tdb.name] = (tdb.ball_set(),
                                        ball_damping(tdb, _effective_mass(rotor, tdb)))
        return ball_constants[tdb.name]

    def base(name: str, t: float, omega: float, angle: float) -> np.ndarray:
        """The TDB base's position and velocity: the whirl at full radius after its ramp."""
        if whirl.radius == 0.0 or name != whirl.station or t < whirl.ramp_start + whirl.ramp_time:
            return np.zeros(4)
        b = whirl.radius * np.exp(1j * (angle + math.radians(whirl.phase_deg)))
        return np.array([b.real, b.imag, (1j * omega * b).real, (1j * omega * b).imag])

    def spin_acceleration(t: float, omega: float, friction_torque: float) -> float:
        spin = run.spin
        drive = spin.drive_torque
        if spin.drive_until_failure and run.failure.active and t >= run.failure.time:
            drive = 0.0
        return (drive - spin.drag_torque(omega) + friction_torque) / rotor.polar_inertia

    def rhs(t: float, y: np.ndarray) -> np.ndarray:
        q, dq = y[:n], y[n:2 * n]
        omega, angle = machine.speed, machine.speed * t
        if k_spin >= 0:
            angle, omega = y[k_spin], y[k_spin + 1]
        dydt = np.zeros_like(y)
        power = dict.fromkeys(AUDIT, 0.0)
        base_accel = _shock(run, t)
        # in the base's frame the whole rotor feels -m a (as gravity, the other way)
        inertial = -_gravity(machine, run, base_accel)
        power["shock_work"] += inertial @ dq
        # the shaft's own damping and stiffness (a rigid rotor's are zero)
        gen = -omega * g @ dq - c_rotor @ dq - k_rotor @ q + weight + inertial
        power["damping_loss"] += dq @ c_rotor @ dq
        left = _power_left(run, t)
        general = _general_currents(machine, run, layout, t, y, dydt, held)
        for amb in machine.ambs:
            b_a = rotor.displacement_map(amb.position)
            b_s = rotor.displacement_map(amb.sensor_position)
            s = b_s @ q
            rate = b_s @ dq
            down = _down(run, t, amb.name)
            if run.failure.mode in ("sensor", "sensor-stuck"):
                # a lost sensor reads zero, a stuck one what it read: no rate either way
                s = np.where(down, held.get(amb.name, 0.0) if run.failure.mode ==
                             "sensor-stuck" else 0.0, s)
                rate = np.where(down, 0.0, rate)
            if amb.name in general:
                current = general[amb.name]
            else:
                current = _pid_current(amb, layout, y, s, rate, dydt)
            current = np.clip(current, -amb.current_limit, amb.current_limit)
            if run.failure.mode == "controller":
                current = np.where(down, 0.0, current)        # output zero, bias kept
            elif run.failure.mode == "controller-frozen":
                current = np.where(down, held.get(amb.name, 0.0), current)
            if amb.model == "nonlinear":
                f_amb = _magnets(amb, b_a @ q, current)
            else:
                f_amb = amb.force_displacement * (b_a @ q) + amb.force_current * current
            for axis, name in enumerate("xy"):
                if run.failure.fails(amb.name, name):
                    f_amb[axis] *= left**2
            if force.amplitude > 0.0 and amb.name == force.station and \
                    t >= force.ramp_start + force.ramp_time:
                e = force.amplitude * np.exp(1j * (angle + math.radians(force.phase_deg)))
                f_amb = f_amb + np.array([e.real, e.imag])
            gen += b_a.T @ f_amb
            power["amb_work"] += f_amb @ (b_a @ dq)
        torque = 0.0
        for tdb in machine.tdbs:
            b = rotor.displacement_map(tdb.position)
            z, v = b @ q, b @ dq
            housing = base(tdb.name, t, omega, angle)
            ring = housing
            k = layout.offset(f"{tdb.name}:ring")
            if k >= 0:
                ring = y[k:k + 4]
            d = z - ring[:2]
            r = math.hypot(*d)
            f_c = np.zeros(2)
            heat = 0.0
            race = layout.offset(f"{tdb.name}:race")
            race_speed = y[race] if race >= 0 else 0.0
            if r > tdb.clearance:
                nrm = d / r
                tng = np.array([-nrm[1], nrm[0]])
                v_rel = v - ring[2:]
                fn = _normal(r - tdb.clearance, v_rel @ nrm, tdb.contact_law,
                             tdb.contact_stiffness, tdb.contact_damping)
                elastic = _normal(r - tdb.clearance, 0.0, tdb.contact_law,
                                  tdb.contact_stiffness, 0.0)
                power["damping_loss"] += (fn - elastic) * (v_rel @ nrm)
                slip = omega * tdb.journal_radius - race_speed * tdb.race_radius + v_rel @ tng
                ft = _friction(slip, fn, tdb.friction_coefficient, tdb.slip_regularisation)
                f_c = -fn * nrm + ft * tng
                heat = -ft * slip
                torque += tdb.journal_radius * ft
                gen += b.T @ f_c
            dydt[layout.offset(f"{tdb.name}:heat")] = heat
            if race >= 0:
                ft = f_c @ np.array([-d[1], d[0]]) / r if r > tdb.clearance else 0.0
                eps = tdb.slip_regularisation / tdb.race_radius
                balls, alpha = ball_set(tdb)
                if tdb.race_drag_model == "palmgren":
                    load = np.hypot(*_ball_set_support(tdb, balls, alpha, ring, housing,
                                                       y[race + 1]))
                    drag = (_palmgren(tdb, balls, race_speed, load) * race_speed
                            / math.hypot(race_speed, eps))
                else:
                    drag = (tdb.race_viscous_drag * race_speed + tdb.race_coulomb_drag
                            * race_speed / math.hypot(race_speed, eps))
                dydt[race] = (-tdb.race_radius * ft - drag) / tdb.race_inertia
                dydt[race + 1] = balls.cage_ratio * race_speed
                dydt[layout.offset(f"{tdb.name}:heat")] += drag * race_speed
            if k >= 0:
                if race >= 0:
                    offset = ring[:2] - housing[:2]
                    moving = ring[2:] - housing[2:]
                    elastic = ball_set_force(offset, y[race + 1], balls.stiffness_constant,
                                             tdb.balls, tdb.bearing_clearance)
                    support = _ball_set_support(tdb, balls, alpha, ring, housing, y[race + 1])
                    power["damping_loss"] -= (support - elastic) @ moving
                    # the strain energy's change as the cage turns, by a central difference
                    h = 1e-6
                    strain = [np.sum(ball_loads(offset, y[race + 1] + e, balls.stiffness_constant,
                                                tdb.balls, tdb.bearing_clearance) ** (5 / 3))
                              / balls.stiffness_constant ** (2 / 3) / 2.5 for e in (h, -h)]
                    power["cage_work"] += ((strain[0] - strain[1]) / (2 * h)
                                           * balls.cage_ratio * race_speed)
                else:
                    support = -tdb.mount_stiffness * (ring[:2] - housing[:2])
                dydt[k:k + 2] = ring[2:]
                dydt[k + 2:k + 4] = (support - tdb.mount_damping * (ring[2:] - housing[2:])
                                     - f_c) / tdb.ring_mass - base_accel
                power["shock_work"] -= tdb.ring_mass * base_accel @ ring[2:]
                power["damping_loss"] += tdb.mount_damping * np.sum((ring[2:] - housing[2:]) ** 2)
        accel = 0.0
        if k_spin >= 0:
            accel = spin_acceleration(t, omega, torque)
            dydt[k_spin], dydt[k_spin + 1] = omega, accel
            power["drive_work"] = (accel * rotor.polar_inertia - torque
                                   + run.spin.drag_torque(omega)) * omega
            power["drag_loss"] = run.spin.drag_torque(omega) * omega
        else:
            power["drive_work"] = -torque * omega
        for u in machine.unbalances:
            if t < u.on_time:      # not stepped in yet
                continue
            f = u.magnitude * (omega**2 + 1j * accel) * np.exp(
                1j * (angle + math.radians(u.phase_deg)))
            b_u = rotor.displacement_map(u.position)
            gen += b_u.T @ np.array([f.real, f.imag])
            power["unbalance_work"] += np.array([f.real, f.imag]) @ (b_u @ dq)
        audit = layout.offset("audit")
        dydt[audit:audit + len(AUDIT)] = [power[name] for name in AUDIT]
        dydt[:n] = dq
        dydt[n:2 * n] = m_inv @ gen
        return dydt

    return rhs
