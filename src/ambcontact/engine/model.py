"""Frozen, validated parameter types of the rotor/AMB/TDB model.

SI units throughout, angles in degrees. Complex positions of the paper are
given here as ``(x, y)`` pairs in the fixed frame. Every phase is measured
from the key mark, the unbalance's as the inputs': a synchronous input at
phase ``phi`` points along ``exp(i(Omega t + phi))``, and the paper's
unbalance sits at ``phi_u = 0``.

The defaults are the paper's data set (see :mod:`ambcontact.presets`).
Variants come from :meth:`replace`, which validates again:

>>> from ambcontact.engine.model import TDB
>>> TDB().replace(mount_stiffness=-1.0)
Traceback (most recent call last):
...
ambcontact.errors.ParameterError: tdb.mount_stiffness = -1.0: must be a finite number > 0 (N/m)
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from ..errors import ParameterError
from .validation import (
    MAX_TIME,
    Validated,
    between,
    boolean,
    finite,
    nonnegative,
    one_of,
    param,
    point,
    positive,
)


@dataclass(frozen=True)
class Rotor(Validated):
    """Rigid disk rotor spinning at constant speed, with unbalance."""

    section = "rotor"
    mass: float = param(4.25, positive("kg"), "rotor mass", "kg")
    speed: float = param(1000.0, positive("rad/s"), "spin speed Omega", "rad/s")
    unbalance_force: float = param(425.0, nonnegative("N"), "unbalance force amplitude f_u", "N")
    unbalance_phase_deg: float = param(0.0, finite("deg"),
                                       "unbalance phase phi_u from the key mark", "deg")
    unbalance_on_time: float = param(0.0, nonnegative("s"),
                                     "time the unbalance steps in (0: present from the start)",
                                     "s")


@dataclass(frozen=True)
class LinearAMB(Validated):
    """Linearised AMB: force ``-m wn^2 z - 2 xi wn m dz/dt`` (paper Eq. 2)."""

    section = "amb"
    natural_frequency: float = param(638.0, positive("rad/s"), "natural frequency wn", "rad/s")
    damping_ratio: float = param(0.086, between(0.0, 1.0, lo_open=True, hi_open=True),
                                 "damping ratio xi", "")

    @property
    def kind(self) -> str:
        return "linear"


@dataclass(frozen=True)
class NonlinearAMB(Validated):
    """Eight-pole AMB: four horseshoe magnets on the +-x, +-y axes under PID.

    One magnet pulls with ``k_m i^2 / g^2`` along its axis, ``g = g0 - s
    cos(pole_angle)`` where ``s`` is the rotor displacement towards it.
    Coil currents are ``i0 +- i_c`` per axis, clipped to ``[0, i_max]``,
    ``i_c = -(kp x + ki int(x) + kd dx/dt)``. The gains are calibrated
    (:meth:`gains`) so that the closed loop linearised at the centre has the
    complex pole pair of ``wn``, ``xi`` and a real integral pole at
    ``integral_pole_ratio * wn``.

    Design choices (the paper gives only ``g0``): bias current 2 A,
    magnet constant 3.2e-5 N m^2/A^2 (200 N bias pull per magnet), current
    limit 6 A.
    """

    section = "amb"
    natural_frequency: float = param(638.0, positive("rad/s"), "target natural frequency wn",
                                     "rad/s")
    damping_ratio: float = param(0.086, between(0.0, 1.0, lo_open=True, hi_open=True),
                                 "target damping ratio xi", "")
    nominal_gap: float = param(0.8e-3, positive("m"), "nominal magnetic gap g0", "m")
    bias_current: float = param(2.0, positive("A"), "bias current i0", "A")
    max_current: float = param(6.0, positive("A"), "coil current limit i_max", "A")
    magnet_constant: float = param(3.2e-5, positive("N m^2/A^2"), "magnet constant k_m",
                                   "N m^2/A^2")
    pole_angle_deg: float = param(22.5, between(0.0, 45.0, "deg", hi_open=True),
                                  "pole half-angle from the magnet axis", "deg")
    integral_pole_ratio: float = param(0.05, between(0.0, 1.0, hi_open=True),
                                       "integral pole as a fraction of wn (0: PD control)", "")
    derivative_filter_time: float = param(0.0, nonnegative("s"),
                                          "time constant of the derivative filter (0: none)",
                                          "s")

    @property
    def kind(self) -> str:
        return "nonlinear"

    def _check_consistency(self) -> None:
        if self.max_current <= self.bias_current:
            raise ParameterError("amb.max_current", self.max_current,
                                 f"greater than amb.bias_current = {self.bias_current} A")

    @property
    def current_gain(self) -> float:
        """Force per unit control current at the centre, ``4 k_m i0 / g0^2`` (N/A)."""
        return 4.0 * self.magnet_constant * self.bias_current / self.nominal_gap**2

    @property
    def negative_stiffness(self) -> float:
        """Open-loop negative stiffness at the centre, ``4 k_m i0^2 cos(a) / g0^3`` (N/m)."""
        c = math.cos(math.radians(self.pole_angle_deg))
        return 4.0 * self.magnet_constant * self.bias_current**2 * c / self.nominal_gap**3

    def gains(self, mass: float) -> tuple[float, float, float]:
        """PID gains ``(kp [A/m], ki [A/(m s)], kd [A s/m])`` for a rotor of ``mass``.

        They place the linearised closed-loop poles at the roots of
        ``(s^2 + 2 xi wn s + wn^2)(s + p)``, ``p = integral_pole_ratio * wn``
        (the derivative filter is not part of the calibration).

        Examples
        --------
        >>> kp, ki, kd = NonlinearAMB(integral_pole_ratio=0.0).gains(4.25)
        >>> amb = NonlinearAMB()
        >>> round(kd * NonlinearAMB().current_gain / (2 * 0.086 * 638 * 4.25), 6)
        1.0
        """
        wn, xi = self.natural_frequency, self.damping_ratio
        pole = self.integral_pole_ratio * wn
        ki_force = self.current_gain
        kd = mass * (2.0 * xi * wn + pole) / ki_force
        kp = (mass * (wn**2 + 2.0 * xi * wn * pole) + self.negative_stiffness) / ki_force
        ki = mass * wn**2 * pole / ki_force
        return kp, ki, kd


AMB = LinearAMB | NonlinearAMB


@dataclass(frozen=True)
class TDB(Validated):
    """Touchdown bearing: a ring on a resilient mount to a (possibly moving) base."""

    section = "tdb"
    mass: float = param(0.18, positive("kg"), "TDB ring mass m_B", "kg")
    mount_stiffness: float = param(6e7, positive("N/m"), "radial mount stiffness k_B", "N/m")
    mount_damping: float = param(2500.0, nonnegative("N s/m"), "radial mount damping c_B",
                                 "N s/m")
    inner_radius: float = param(15e-3, positive("m"), "TDB inner radius R_B", "m")
    clearance: float = param(0.4e-3, positive("m"), "radial clearance c_r", "m")
    rigid: bool = param(False, boolean(), "TDB fixed to its base (no mount dynamics)")

    def _check_consistency(self) -> None:
        if self.clearance >= self.inner_radius:
            raise ParameterError("tdb.clearance", self.clearance,
                                 f"smaller than tdb.inner_radius = {self.inner_radius} m")

    @property
    def rotor_radius(self) -> float:
        """Radius of the rotor's landing sleeve, ``R_B - c_r`` (m)."""
        return self.inner_radius - self.clearance


@dataclass(frozen=True)
class Contact(Validated):
    """Normal contact law and Coulomb friction at the rotor/TDB contact.

    Laws (``delta`` the penetration, never a pulling force):
    ``"linear"``: ``k delta + c d(delta)/dt``;
    ``"hertz"``: ``k delta^1.5 + c d(delta)/dt``;
    ``"hunt-crossley"``: ``k delta^1.5 (1 + 1.5 alpha d(delta)/dt)`` with
    ``alpha = damping``.
    The default stiffness 1e9 N/m is our choice (the paper gives none): a
    steel sleeve on a steel race; the steady rub hardly depends on it.
    """

    section = "contact"
    law: str = param("linear", one_of("linear", "hertz", "hunt-crossley"), "normal contact law")
    stiffness: float = param(1e9, positive("N/m or N/m^1.5"), "contact stiffness", "N/m")
    damping: float = param(0.0, nonnegative("N s/m, or s/m for hunt-crossley"),
                           "contact damping", "N s/m")
    friction_coefficient: float = param(0.05, between(0.0, 2.0), "Coulomb friction mu", "")
    slip_regularisation: float = param(1e-3, positive("m/s"),
                                       "slip speed below which friction is smoothed", "m/s")


def ramp_amplitude(target: float, start: float, duration: float, t: float) -> float:
    """Amplitude of a linear ramp from 0 at ``start`` to ``target`` after ``duration``.

    ``duration = 0`` is a step at ``start``.

    Examples
    --------
    >>> ramp_amplitude(270.0, start=0.0, duration=0.2, t=0.1)
    135.0
    """
    if t < start:
        return 0.0
    if duration == 0.0 or t >= start + duration:
        return target
    return target * (t - start) / duration


@dataclass(frozen=True)
class SynchronousAMBForce(Validated):
    """Synchronous AMB force ``A(t) exp(i(Omega t + phase))`` with ``A`` a ramp.

    The phase is measured from the key mark; the force is applied
    to the rotor exactly as commanded. ``amplitude = 0`` switches it off.
    """

    section = "amb_force"
    amplitude: float = param(0.0, nonnegative("N"), "amplitude reached after the ramp", "N")
    phase_deg: float = param(180.0, finite("deg"), "phase from the key mark", "deg")
    ramp_start: float = param(0.1, nonnegative("s"), "ramp start time", "s")
    ramp_time: float = param(0.1, nonnegative("s"), "ramp duration (0: step)", "s")

    def amplitude_at(self, t: float) -> float:
        """Force amplitude at time ``t`` (N)."""
        return ramp_amplitude(self.amplitude, self.ramp_start, self.ramp_time, t)


@dataclass(frozen=True)
class TDBWhirl(Validated):
    """Synchronous whirl of the TDB base, ``a(t) exp(i(Omega t + phase))``, ``a`` a ramp.

    The phase is measured from the key mark. ``radius = 0``
    switches it off.
    """

    section = "tdb_whirl"
    radius: float = param(0.0, nonnegative("m"), "whirl radius reached after the ramp", "m")
    phase_deg: float = param(90.0, finite("deg"), "phase from the key mark", "deg")
    ramp_start: float = param(0.1, nonnegative("s"), "ramp start time", "s")
    ramp_time: float = param(0.1, nonnegative("s"), "ramp duration (0: step)", "s")

    def radius_at(self, t: float) -> float:
        """Whirl radius at time ``t`` (m)."""
        return ramp_amplitude(self.radius, self.ramp_start, self.ramp_time, t)


@dataclass(frozen=True)
class InitialState(Validated):
    """Initial rotor and TDB states (fixed frame).

    By default the TDB ring starts at rest on its base; ``tdb_offset`` and
    ``tdb_velocity`` move it from there (resilient TDB only).
    """

    section = "initial"
    rotor_position: tuple[float, float] = param((0.0, 0.0), point("m"), "rotor centre (x, y)",
                                                "m")
    rotor_velocity: tuple[float, float] = param((0.0, 0.0), point("m/s"),
                                                "rotor velocity (vx, vy)", "m/s")
    tdb_offset: tuple[float, float] = param((0.0, 0.0), point("m"),
                                            "TDB ring centre relative to its base (x, y)", "m")
    tdb_velocity: tuple[float, float] = param((0.0, 0.0), point("m/s"),
                                              "TDB ring velocity relative to its base", "m/s")


#: ``solver.scheme``'s values: ``auto`` and the integrator's schemes (``integrator.SCHEMES``).
SCHEME_NAMES = ("auto", "DOP853", "DOPRI5")


@dataclass(frozen=True)
class Solver(Validated):
    """Run length, output sampling and error control."""

    section = "solver"
    t_end: float = param(0.5, between(1e-6, MAX_TIME, "s"), "end time of the run", "s")
    rtol: float = param(1e-8, between(1e-13, 1e-2), "relative tolerance", "")
    samples_per_revolution: int = param(64, between(4, 4096), "output samples per revolution", "")
    max_steps: int = param(5_000_000, between(100, 1e9), "step limit", "")
    frame: str = param("rotating", one_of("rotating", "fixed"),
                       "integrator coordinates: rotating (state times e^{-i Omega t}, "
                       "synchronous motion is constant) or fixed; results are in the fixed frame")
    scheme: str = param("auto", one_of(*SCHEME_NAMES),
                        "Runge-Kutta scheme: DOP853 (order 8, 12 evaluations a step), DOPRI5 "
                        "(order 5, 6), or auto: DOPRI5 for a machine whose spin is free (a "
                        "drop) on damped TDB contacts, DOP853 otherwise")

    def _check_consistency(self) -> None:
        for name in ("samples_per_revolution", "max_steps"):
            value = getattr(self, name)
            if value != int(value):
                raise ParameterError(f"solver.{name}", value, "a whole number")
            object.__setattr__(self, name, int(value))


@dataclass(frozen=True)
class System(Validated):
    """The machine: rotor, AMB, TDB and contact."""

    section = "system"
    rotor: Rotor = field(default_factory=Rotor)
    amb: LinearAMB | NonlinearAMB = field(default_factory=NonlinearAMB)
    tdb: TDB = field(default_factory=TDB)
    contact: Contact = field(default_factory=Contact)

    def _check_consistency(self) -> None:
        _check_types(self, rotor=Rotor, amb=(LinearAMB, NonlinearAMB), tdb=TDB,
                     contact=Contact)
        if isinstance(self.amb, NonlinearAMB) and self.tdb.clearance >= self.amb.nominal_gap:
            raise ParameterError("tdb.clearance", self.tdb.clearance,
                                 f"smaller than amb.nominal_gap = {self.amb.nominal_gap} m "
                                 "(the rotor must land before it reaches a magnet)")


#: cap on the samples of one run (each costs about 300 bytes of results in memory)
MAX_OUTPUT_SAMPLES = 5_000_000


def check_run_length(solver: Solver, speed: float, inputs) -> None:
    """Refuse a run too long to keep, or shorter than the ramps of its inputs.

    At most :data:`MAX_OUTPUT_SAMPLES` output samples at ``speed`` (rad/s);
    every input ``(name, input, size)`` in use (``size > 0``) must end its
    ramp within ``solver.t_end``. Shared by the disk's scenario and a
    machine's run.
    """
    samples = solver.t_end * speed / (2.0 * math.pi) * solver.samples_per_revolution
    if samples > MAX_OUTPUT_SAMPLES:
        raise ParameterError(
            "solver.t_end", solver.t_end,
            f"short enough for at most {MAX_OUTPUT_SAMPLES:.0e} output samples (this run "
            f"would write {samples:.2e}; lower solver.samples_per_revolution or t_end)")
    for name, inp, size in inputs:
        if size > 0.0 and inp.ramp_start + inp.ramp_time > solver.t_end:
            switch = "amplitude" if hasattr(inp, "amplitude") else "radius"
            raise ParameterError(
                f"{name}.ramp_time", inp.ramp_time,
                f"short enough for the ramp to end within the run ({name}.ramp_start + "
                f"{name}.ramp_time <= solver.t_end = {solver.t_end} s), as "
                f"{name}.{switch} = {size:g} switches it on")


@dataclass(frozen=True)
class Scenario(Validated):
    """One run: the system, its initial state, the control inputs and the solver settings."""

    section = "scenario"
    system: System = field(default_factory=System)
    initial: InitialState = field(default_factory=InitialState)
    amb_force: SynchronousAMBForce = field(default_factory=SynchronousAMBForce)
    tdb_whirl: TDBWhirl = field(default_factory=TDBWhirl)
    solver: Solver = field(default_factory=Solver)

    @property
    def has_control_inputs(self) -> bool:
        """Whether a synchronous AMB force or a TDB whirl is set.

        Examples
        --------
        >>> Scenario().has_control_inputs
        False
        """
        return self.amb_force.amplitude > 0.0 or self.tdb_whirl.radius > 0.0

    def with_solver(self, **changes) -> Scenario:
        """A copy with solver settings changed (``t_end``, ``rtol``, ...).

        Examples
        --------
        >>> Scenario().with_solver(t_end=0.05).solver.t_end
        0.05
        """
        return self.replace(solver=self.solver.replace(**changes))

    def _check_consistency(self) -> None:
        _check_types(self, system=System, initial=InitialState, amb_force=SynchronousAMBForce,
                     tdb_whirl=TDBWhirl, solver=Solver)
        check_run_length(self.solver, self.system.rotor.speed,
                         (("amb_force", self.amb_force, self.amb_force.amplitude),
                          ("tdb_whirl", self.tdb_whirl, self.tdb_whirl.radius)))
        initial = self.initial
        if self.system.tdb.rigid:
            for name in ("tdb_offset", "tdb_velocity"):
                if any(getattr(initial, name)):
                    raise ParameterError(f"initial.{name}", getattr(initial, name),
                                         "[0, 0] for a rigid TDB (it moves with its base)")
        (x, y), (xb, yb) = initial.rotor_position, initial.tdb_offset
        limit = self.system.tdb.clearance
        if math.hypot(x - xb, y - yb) > limit:
            raise ParameterError("initial.rotor_position", initial.rotor_position,
                                 f"inside the clearance circle (|z - zB| <= {limit} m)")


def _check_types(obj: Validated, **expected: type | tuple[type, ...]) -> None:
    for name, kind in expected.items():
        value = getattr(obj, name)
        if not isinstance(value, kind):
            names = kind.__name__ if isinstance(kind, type) else " or ".join(
                k.__name__ for k in kind)
            raise ParameterError(f"{obj.section}.{name}", value, f"a {names}")
