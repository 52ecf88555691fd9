"""Stations along the rotor: magnetic bearings with their sensors and PID, touchdown bearings,
unbalances.

Forces and currents follow the engine's AMB model (``docs/design.md#whole-machines``):
each axis of an AMB pulls with ``f = k_s s_a + k_i i_c`` along the axis,
``s_a`` the rotor's displacement at the actuator, and its controller sets
``i_c = -(k_p s + k_I int(s) + k_D ds/dt)`` from the displacement ``s``
at the sensor (``sensor_offset`` along the axis from the actuator; 0:
collocated), the derivative through a first-order filter of time
constant ``derivative_filter_time`` (0: none).
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from ..engine.validation import (
    MAX_LENGTH,
    MAX_STIFFNESS,
    MAX_TIME,
    Validated,
    between,
    finite,
    nonnegative,
    one_of,
    param,
    positive,
    zero_or_between,
)
from ..errors import ParameterError

if TYPE_CHECKING:
    from .ball_bearing import JournalContactFit

MU_0 = 4e-7 * math.pi  # magnetic constant (H/m), to the 1e-10 of its 2019 definition
_NAME = re.compile(r"^[A-Za-z][A-Za-z0-9_-]{0,39}$")


def station_name(path: str, value: Any) -> None:
    """A name of letters, digits, ``-`` and ``_``, starting with a letter (at most 40)."""
    if not isinstance(value, str) or not _NAME.match(value):
        raise ParameterError(path, value, "a name of letters, digits, '-' and '_' that starts "
                                          "with a letter (at most 40 characters)")


@dataclass(frozen=True)
class AMBStation(Validated):
    """A radial AMB (both axes alike) with its displacement sensor and PID controller.

    Examples
    --------
    >>> amb = AMBStation.equivalent("nde", position=0.1, stiffness=1e6, damping=1e3)
    >>> amb.proportional_gain * amb.force_current, amb.force_displacement
    (1000000.0, 0.0)
    """

    section = "amb"
    name: str = param("amb", station_name, "station name")
    position: float = param(0.0, between(0.0, MAX_LENGTH, "m"), "axial position of the actuator",
                             "m")
    sensor_offset: float = param(0.0, finite("m"),
                                 "axial offset of the sensor from the actuator (0: collocated)",
                                 "m")
    air_gap: float = param(0.5e-3, between(1e-6, 0.1, "m"), "nominal magnetic air gap", "m")
    force_displacement: float = param(1.0e6, between(0.0, MAX_STIFFNESS, "N/m"),
                                      "force-displacement factor k_s (the negative stiffness)",
                                      "N/m")
    force_current: float = param(200.0, between(1e-6, 1e6, "N/A"), "force-current factor k_i",
                                  "N/A")
    proportional_gain: float = param(1.0e4, between(-1e12, 1e12, "A/m"),
                                     "PID proportional gain k_p", "A/m")
    integral_gain: float = param(0.0, between(0.0, 1e15, "A/(m s)"), "PID integral gain k_I",
                                 "A/(m s)")
    derivative_gain: float = param(6.0, between(0.0, 1e9, "A s/m"), "PID derivative gain k_D",
                                   "A s/m")
    derivative_filter_time: float = param(0.0, zero_or_between(1e-7, 10.0, "s"),
                                          "time constant of the derivative filter (0: none)",
                                          "s")
    current_limit: float = param(3.0, positive("A"), "amplifier limit of the control current",
                                 "A")
    model: str = param("linear", one_of("linear", "nonlinear"),
                       "linear: f = k_s s + k_i i_c; nonlinear: the 8-pole magnets whose "
                       "linearisation at the centre is k_s, k_i (bias from k_s, k_i, gap, "
                       "pole angle)")
    pole_angle_deg: float = param(22.5, positive("deg"),
                                  "pole half-angle from the magnet axis (nonlinear model)", "deg")

    def _check_consistency(self) -> None:
        if self.model == "nonlinear" and self.force_displacement <= 0.0:
            raise ParameterError(f"{self.section}.force_displacement", self.force_displacement,
                                 "above 0 for the nonlinear model (k_s = 0 means no bias "
                                 "current)")
        if self.pole_angle_deg >= 90.0:
            raise ParameterError(f"{self.section}.pole_angle_deg", self.pole_angle_deg,
                                 "below 90 deg")

    @property
    def bias_current(self) -> float:
        """Bias current ``i0 = k_s g0 / (k_i cos(alpha))`` of the 8-pole model (A).

        From ``k_i = 4 k_m i0 / g0^2`` and ``k_s = 4 k_m i0^2 cos(alpha) / g0^3``.
        """
        return self.force_displacement * self.air_gap / (
            self.force_current * math.cos(math.radians(self.pole_angle_deg)))

    @property
    def magnet_constant(self) -> float:
        """Magnet constant ``k_m = k_i g0^2 / (4 i0)`` of the 8-pole model (N m^2/A^2)."""
        return self.force_current * self.air_gap**2 / (4.0 * self.bias_current)

    @classmethod
    def from_geometry(cls, name: str, position: float, *, air_gap: float, pole_area: float,
                      turns: int, bias_current: float, pole_angle_deg: float = 22.5,
                      **fields: Any) -> AMBStation:
        """A station whose ``k_s`` and ``k_i`` follow from the magnets' geometry.

        Each axis has two opposed horseshoe magnets of ``turns`` per coil and
        two poles of area ``pole_area`` at ``pole_angle_deg`` from the axis,
        run at ``bias_current +- i_c``. With the iron's reluctance
        neglected, one magnet pulls ``k_m i^2 / g^2`` along its axis with
        ``k_m = mu_0 N^2 A cos(alpha) / 4`` (the flux density ``mu_0 N i /
        (2 g)`` across two gaps in series; Schweitzer and Maslen, *Magnetic
        Bearings*, 2009, ch. 4), and ``g = g_0 - s cos(alpha)``. Linearised
        at the centre: ``k_i = 4 k_m i_0 / g_0^2`` and ``k_s = 4 k_m i_0^2
        cos(alpha) / g_0^3``, the engine's 8-pole AMB
        (:class:`ambcontact.engine.model.NonlinearAMB`) with that ``k_m``.

        Examples
        --------
        >>> amb = AMBStation.from_geometry("nde", 0.1, air_gap=0.5e-3, pole_area=6e-4,
        ...                                turns=170, bias_current=2.5)
        >>> round(amb.force_current), round(amb.force_displacement)
        (201, 929950)
        """
        cos_a = math.cos(math.radians(pole_angle_deg))
        k_m = MU_0 * turns**2 * pole_area * cos_a / 4.0
        return cls(name=name, position=position, air_gap=air_gap,
                   force_current=4.0 * k_m * bias_current / air_gap**2,
                   force_displacement=4.0 * k_m * bias_current**2 * cos_a / air_gap**3,
                   pole_angle_deg=pole_angle_deg, **fields)

    @property
    def sensor_position(self) -> float:
        """Axial position of the sensor (m)."""
        return self.position + self.sensor_offset

    @classmethod
    def equivalent(cls, name: str, position: float, stiffness: float, damping: float,
                   **fields: Any) -> AMBStation:
        """A collocated bearing of net stiffness and damping: ``f = -stiffness s - damping ds/dt``.

        The controller is a PD on a unit force-current factor with no
        negative stiffness: the AMB as the spring and damper it is
        designed to be.
        """
        return cls(name=name, position=position, force_displacement=0.0, force_current=1.0,
                   proportional_gain=stiffness, integral_gain=0.0, derivative_gain=damping,
                   **fields)


#: Gravity of a TDB's default reference impact (m/s^2), the drops' default.
STANDARD_GRAVITY = 9.81


def free_fall_speed(clearance: float, gravity: float = STANDARD_GRAVITY) -> float:
    """The speed ``sqrt(2 g c_r)`` of a rotor let fall from the centre onto its TDB (m/s)."""
    return math.sqrt(2.0 * gravity * clearance)


def hunt_crossley_alpha(restitution: float, speed: float) -> float:
    """Hunt-Crossley ``alpha`` (s/m) for a coefficient of restitution at an impact speed.

    Flores et al. (2011): ``alpha = 8 (1 - e) / (5 e v)``, for ``F = K
    delta^1.5 (1 + alpha delta')`` (why this relation: :mod:`.impact`).

    >>> round(hunt_crossley_alpha(0.8, free_fall_speed(0.25e-3)), 3)
    5.711
    """
    if not (0.0 < restitution <= 1.0) or not (speed > 0.0):
        raise ParameterError("restitution", restitution,
                             "in (0, 1], with an impact speed above 0")
    return 8.0 * (1.0 - restitution) / (5.0 * restitution * speed)


def restitution_damping(restitution: float, impact_speed: float) -> float:
    """The ``hunt-crossley`` contact damping (s/m) that gives a coefficient of restitution.

    For a contact alone (a rigid ring, or a ring much heavier than the
    rotor): Flores et al. (2011), ``f = k delta^1.5 (1 + 8 (1 - e) / (5 e
    v) delta')`` for an impact at speed ``v``; the contact law writes ``f =
    k delta^1.5 (1 + 1.5 c delta')``, so ``c = 16 (1 - e) / (15 e v)``
    (:func:`hunt_crossley_alpha`). A ball TDB's restitution is its
    ``restitution`` field instead, which sizes the ball set's damping for the
    rotor's impact (:mod:`.impact`).

    >>> round(restitution_damping(0.8, 0.07), 3)
    3.81
    """
    return hunt_crossley_alpha(restitution, impact_speed) / 1.5


def _count(least: int, most: int):
    """An integer (not a bool) from ``least`` to ``most``."""
    def check(path: str, value) -> None:
        if isinstance(value, bool) or not isinstance(value, int) or not least <= value <= most:
            raise ParameterError(path, value, f"an integer from {least} to {most}")
    return check


@dataclass(frozen=True)
class TDBStation(Validated):
    """A touchdown bearing: its plane, radial clearance, and ring.

    ``kind = "bushing"``: a ring that does not spin, rigid (``ring_mass =
    0``) or on a mount to its base. ``kind = "ball"``: a rolling-element
    TDB, its inner race (mass ``ring_mass``, polar inertia
    ``race_inertia``) spinning up under the contact's friction against its
    drag, held to the housing by its ball set (``balls``,
    ``ball_diameter``, ``pitch_diameter``, ``bearing_clearance``; the Hertz
    contacts of :mod:`.ball_bearing`, each damped by ``ball_damping``) and by
    ``mount_damping`` in parallel. A ball TDB's ``restitution`` is the
    rotor's rebound off it at ``impact_speed``, and sets ``ball_damping``
    (:mod:`.impact`, ``docs/design.md#rolling-element-tdb``). Its race's
    drag is ``race_drag_model``: ``"constant"`` (``race_viscous_drag`` and
    ``race_coulomb_drag``) or ``"palmgren"`` (Palmgren's ``M0 + M1``,
    :mod:`ambcontact.thermal.friction_moment`, from the ``palmgren_*``
    fields, the ``pitch_diameter`` and the ball set's static rating ``C0r``).
    """

    section = "tdb"
    name: str = param("tdb", station_name, "station name")
    kind: str = param("bushing", one_of("bushing", "ball"),
                      "bushing (a ring that does not spin) or ball (a rolling-element TDB)")
    position: float = param(0.0, between(0.0, MAX_LENGTH, "m"), "axial position", "m")
    clearance: float = param(0.25e-3, between(1e-6, 0.01, "m"), "radial clearance c_r", "m")
    ring_mass: float = param(0.5, zero_or_between(1e-4, 1e4, "kg"),
                             "mass of the ring (0: rigid TDB)", "kg")
    mount_stiffness: float = param(5e7, between(1e2, MAX_STIFFNESS, "N/m"),
                                   "stiffness of the ring's mount", "N/m")
    mount_damping: float = param(2e3, between(0.0, 1e8, "N s/m"), "damping of the ring's mount",
                                 "N s/m")
    contact_stiffness: float = param(1e9, between(1e3, 1e15, "N/m, or N/m^1.5 for hertz laws"),
                                     "linear contact stiffness", "N/m")
    friction_coefficient: float = param(0.1, between(0.0, 5.0), "Coulomb friction coefficient mu")
    contact_law: str = param("linear", one_of("linear", "hertz", "hunt-crossley"),
                             "normal contact law (as the disk's [contact] law)")
    contact_damping: float = param(0.0, between(0.0, 1e8, "N s/m, or s/m for hunt-crossley"),
                                   "contact damping", "N s/m")
    journal_radius: float = param(0.025, between(1e-4, 10.0, "m"),
                                  "radius of the rotor's landing sleeve (sets the slip speed)",
                                  "m")
    slip_regularisation: float = param(1e-3, between(1e-8, 10.0, "m/s"),
                                       "slip speed below which friction is smoothed", "m/s")
    race_inertia: float = param(1e-4, between(1e-9, 1e3, "kg m^2"),
                                "ball: inner race polar inertia", "kg m^2")
    race_viscous_drag: float = param(1e-5, between(0.0, 1e3, "N m s/rad"),
                                     "ball: viscous drag torque of the bearing per unit race "
                                     "speed", "N m s/rad")
    race_coulomb_drag: float = param(0.01, between(0.0, 1e4, "N m"),
                                     "ball: Coulomb (load-independent) drag torque of the "
                                     "bearing", "N m")
    race_drag_model: str = param("constant", one_of("constant", "palmgren"),
                                 "ball: the bearing's drag on its race: constant (the viscous "
                                 "and Coulomb drags above) or palmgren (M0 + M1 from the race's "
                                 "speed and the ball set's load)")
    palmgren_viscous_factor: float = param(0.0, between(0.0, 50.0),
                                           "ball, palmgren: f0 of M0 = 1e-7 f0 (nu n)^(2/3) "
                                           "d_m^3 (N mm; 0: dry, no viscous moment)")
    palmgren_viscosity: float = param(0.0, between(0.0, 1e-2, "m^2/s"),
                                      "ball, palmgren: the lubricant's kinematic viscosity nu "
                                      "at its temperature (32e-6: ISO VG 32 at 40 C)", "m^2/s")
    palmgren_viscosity_100: float = param(0.0, zero_or_between(2e-6, 1e-2, "m^2/s"),
                                          "ball, palmgren: the lubricant's viscosity at 100 C; "
                                          "given, palmgren_viscosity is its viscosity at 40 C "
                                          "and a coast-down follows the balls' temperature "
                                          "(ASTM D341, thermal.lubricant; 0: constant)",
                                          "m^2/s")
    palmgren_z: float = param(0.0007, between(0.0, 0.1),
                              "ball, palmgren: z of M1 = f1 P1 d_m, f1 = z (P1 / C0r)^y "
                              "(deep-groove: 0.0007 light to 0.001 heavy series)")
    palmgren_y: float = param(0.5, between(0.0, 2.0),
                              "ball, palmgren: y of f1 = z (P1 / C0r)^y (deep-groove: 0.5)")
    balls: int = param(12, _count(3, 1000), "ball: number of balls")
    ball_diameter: float = param(7.9375e-3, between(1e-4, 1.0, "m"), "ball: ball diameter Dw", "m")
    pitch_diameter: float = param(0.0625, between(1e-3, 10.0, "m"), "ball: pitch diameter Dpw", "m")
    bearing_clearance: float = param(0.0, between(0.0, 1e-3, "m"),
                                     "ball: diametral internal clearance of the ball set", "m")
    ball_damping: float = param(0.0, between(0.0, 1e4, "s/m"),
                                "ball: Hunt-Crossley damping alpha of each ball's contacts, "
                                "Q = K d^1.5 (1 + alpha d') (0: none; with a restitution, "
                                "computed from it)", "s/m")
    restitution: float = param(0.0, between(0.0, 1.0),
                               "ball: coefficient of restitution of the rotor's impact on this "
                               "TDB, which sets ball_damping (0: ball_damping as given)")
    impact_speed: float = param(0.0, zero_or_between(1e-4, 100.0, "m/s"),
                                "ball: impact speed at which the restitution holds (0: the "
                                "free fall over the clearance, sqrt(2 g c_r), g = 9.81 m/s^2)",
                                "m/s")
    width: float = param(0.016, between(1e-4, 10.0, "m"),
                         "axial width of the races (or the bushing), for the TDB's thermal "
                         "network (coast-downs)", "m")
    outer_radius: float = param(0.0, zero_or_between(1e-4, 10.0, "m"),
                                "outer radius of the outer race (ball) or of the bushing, its "
                                "seat in the housing (0: the outer raceway plus 0.45 D_w; a "
                                "bushing 1.2 times its bore)", "m")
    housing_outer_radius: float = param(0.0, zero_or_between(1e-4, 10.0, "m"),
                                        "outer radius of the housing ring round the TDB, twice "
                                        "the width long (0: 1.5 times the seat's radius)", "m")
    seat_conductance: float = param(1e4, between(1.0, 1e7, "W/(m^2 K)"),
                                    "joint conductance of the TDB's seat in its housing",
                                    "W/(m^2 K)")

    def _check_consistency(self) -> None:
        if self.kind == "ball":
            if self.ring_mass == 0.0:
                raise ParameterError("tdb.ring_mass", self.ring_mass,
                                     "above 0 for a ball TDB (the inner race's mass)")
            if self.ball_diameter >= self.pitch_diameter:
                raise ParameterError("tdb.ball_diameter", self.ball_diameter,
                                     f"below the pitch diameter, {self.pitch_diameter} m")
            if 0.0 < self.palmgren_viscosity_100 and not (
                    self.race_drag_model == "palmgren"
                    and self.palmgren_viscosity_100 < self.palmgren_viscosity):
                raise ParameterError("tdb.palmgren_viscosity_100", self.palmgren_viscosity_100,
                                     "0, or below palmgren_viscosity (at 40 C, "
                                     f"{self.palmgren_viscosity} m^2/s) with race_drag_model "
                                     '"palmgren"')
        elif self.race_drag_model != "constant":
            raise ParameterError("tdb.race_drag_model", self.race_drag_model,
                                 '"constant" for a bushing (it has no race)')
        if self.restitution != 0.0:
            self._check_restitution()

    def _check_restitution(self) -> None:
        """A restitution is converted for two Hertz laws in series (:mod:`.impact`)."""
        need = None
        if self.kind != "ball":
            need = "0 for a bushing (its damping is contact_damping and mount_damping)"
        elif self.contact_law == "linear":
            need = "0 with a linear contact law (it is converted for a Hertz-type contact)"
        elif self.bearing_clearance != 0.0:
            need = "0 with an internal clearance (give ball_damping instead)"
        elif self.ball_damping != 0.0:
            need = "0 when ball_damping is given (the restitution sets it)"
        if need is not None:
            raise ParameterError("tdb.restitution", self.restitution, need)

    @property
    def rigid(self) -> bool:
        """Whether the ring is fixed to the housing (``ring_mass = 0``)."""
        return self.ring_mass == 0.0

    @property
    def reference_impact_speed(self) -> float:
        """The impact speed of the restitution: ``impact_speed``, or ``sqrt(2 g c_r)`` (m/s)."""
        return self.impact_speed if self.impact_speed > 0.0 else free_fall_speed(self.clearance)

    @property
    def damped(self) -> bool:
        """Whether the rotor's impact on this TDB is damped (the contact or the ball set)."""
        return self.contact_damping > 0.0 or (self.kind == "ball" and (
            self.ball_damping > 0.0 or 0.0 < self.restitution < 1.0))

    @property
    def race_radius(self) -> float:
        """Radius of the ring's bore, ``journal_radius + clearance`` (m)."""
        return self.journal_radius + self.clearance

    def ball_set(self):
        """The ball set of a ball TDB (:class:`~.ball_bearing.BallSet`, steel)."""
        from .ball_bearing import BallSet

        return BallSet(balls=self.balls, ball_diameter=self.ball_diameter,
                       pitch_diameter=self.pitch_diameter, clearance=self.bearing_clearance)

    def journal_contact_fit(self, race_width: float, load_range: tuple[float, float], *,
                            reference_load: float | None = None,
                            journal_youngs_modulus: float = 2.1e11,
                            journal_poisson_ratio: float = 0.3,
                            race_youngs_modulus: float = 2.1e11,
                            race_poisson_ratio: float = 0.3) -> JournalContactFit:
        """The Hertz constant of this station's journal in its bore, fitted over ``load_range``.

        :func:`~.ball_bearing.journal_contact_fit` with the station's
        ``journal_radius`` and ``clearance`` and the race's width
        ``race_width`` (m) as the contact length; steel (2.1e11 Pa, 0.3)
        by default. Returns a :class:`~.ball_bearing.JournalContactFit`.

        Examples
        --------
        >>> fit = TDBStation().journal_contact_fit(16e-3, (1e3, 3e3))
        >>> print(f"{fit.stiffness:.3g} N/m^1.5 within {fit.max_relative_error:.0%}")
        5.6e+11 N/m^1.5 within 17%
        """
        from .ball_bearing import journal_contact_fit

        return journal_contact_fit(self.journal_radius, self.clearance, race_width, load_range,
                                   reference_load=reference_load,
                                   journal_youngs_modulus=journal_youngs_modulus,
                                   journal_poisson_ratio=journal_poisson_ratio,
                                   race_youngs_modulus=race_youngs_modulus,
                                   race_poisson_ratio=race_poisson_ratio)

    @classmethod
    def with_journal_contact_from_geometry(cls, name: str, position: float, *,
                                           race_width: float,
                                           load_range: tuple[float, float],
                                           reference_load: float | None = None,
                                           journal_youngs_modulus: float = 2.1e11,
                                           journal_poisson_ratio: float = 0.3,
                                           race_youngs_modulus: float = 2.1e11,
                                           race_poisson_ratio: float = 0.3,
                                           **fields: Any) -> TDBStation:
        """A station whose Hertz ``contact_stiffness`` follows from the journal and the bore.

        The journal (``journal_radius``) in the bore (``journal_radius +
        clearance``) over the race's width ``race_width`` (m), Johnson's
        conformal line contact fitted with ``F = K delta^1.5`` over
        ``load_range`` (N), or matched at ``reference_load``
        (:meth:`journal_contact_fit`; steel, 2.1e11 Pa and 0.3, by default).
        ``contact_law`` is ``"hertz"`` unless ``fields`` says
        ``"hunt-crossley"``; ``"linear"`` and a given ``contact_stiffness``
        are refused. The other ``fields`` are the station's, as for the
        constructor. A 1.5 law holds the model only over a narrow range
        (about 17 % from 1 to 3 kN for ``rigid-body-ball``'s journal): see
        the fit's ``max_relative_error``.

        Examples
        --------
        >>> tdb = TDBStation.with_journal_contact_from_geometry(
        ...     "de-tdb", 0.56, race_width=16e-3, load_range=(2e3, 2e3),
        ...     contact_law="hunt-crossley", clearance=0.25e-3, journal_radius=0.025)
        >>> print(f"{tdb.contact_law}: {tdb.contact_stiffness:.4g} N/m^1.5")
        hunt-crossley: 5.365e+11 N/m^1.5
        """
        if "contact_stiffness" in fields:
            raise ParameterError("tdb.contact_stiffness", fields["contact_stiffness"],
                                 "left out: it is fitted from the geometry")
        law = fields.pop("contact_law", "hertz")
        if law == "linear":
            raise ParameterError("tdb.contact_law", law,
                                 "'hertz' or 'hunt-crossley' (the fit is a Hertz constant, "
                                 "N/m^1.5)")
        station = cls(name=name, position=position, contact_law=law, **fields)
        fit = station.journal_contact_fit(race_width, load_range, reference_load=reference_load,
                                          journal_youngs_modulus=journal_youngs_modulus,
                                          journal_poisson_ratio=journal_poisson_ratio,
                                          race_youngs_modulus=race_youngs_modulus,
                                          race_poisson_ratio=race_poisson_ratio)
        return station.replace(contact_stiffness=fit.stiffness)


@dataclass(frozen=True)
class Unbalance(Validated):
    """A mass unbalance: ``magnitude`` (mass times eccentricity) at an axial position.

    Several make static, couple and dynamic unbalance: equal phases at two
    planes are static, opposite phases a couple. An ``on_time`` steps the
    unbalance in during the run (a breakpoint: the integrator stops on it).
    """

    section = "unbalance"
    position: float = param(0.0, between(0.0, MAX_LENGTH, "m"), "axial position", "m")
    magnitude: float = param(0.0, nonnegative("kg m"), "mass times eccentricity", "kg m")
    phase_deg: float = param(0.0, finite("deg"), "angle of the unbalance at t = 0", "deg")
    on_time: float = param(0.0, between(0.0, MAX_TIME, "s"),
                           "time the unbalance steps in (0: present from the start)", "s")
