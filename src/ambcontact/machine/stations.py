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

import re
from dataclasses import dataclass
from typing import Any

from ..engine.validation import Validated, finite, nonnegative, param, positive
from ..errors import ParameterError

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
    position: float = param(0.0, nonnegative("m"), "axial position of the actuator", "m")
    sensor_offset: float = param(0.0, finite("m"),
                                 "axial offset of the sensor from the actuator (0: collocated)",
                                 "m")
    air_gap: float = param(0.5e-3, positive("m"), "nominal magnetic air gap", "m")
    force_displacement: float = param(1.0e6, nonnegative("N/m"),
                                      "force-displacement factor k_s (the negative stiffness)",
                                      "N/m")
    force_current: float = param(200.0, positive("N/A"), "force-current factor k_i", "N/A")
    proportional_gain: float = param(1.0e4, finite("A/m"), "PID proportional gain k_p", "A/m")
    integral_gain: float = param(0.0, nonnegative("A/(m s)"), "PID integral gain k_I",
                                 "A/(m s)")
    derivative_gain: float = param(6.0, nonnegative("A s/m"), "PID derivative gain k_D",
                                   "A s/m")
    derivative_filter_time: float = param(0.0, nonnegative("s"),
                                          "time constant of the derivative filter (0: none)",
                                          "s")
    current_limit: float = param(3.0, positive("A"), "amplifier limit of the control current",
                                 "A")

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


@dataclass(frozen=True)
class TDBStation(Validated):
    """A touchdown bearing: its plane, radial clearance, and ring (rigid, or on a mount)."""

    section = "tdb"
    name: str = param("tdb", station_name, "station name")
    position: float = param(0.0, nonnegative("m"), "axial position", "m")
    clearance: float = param(0.25e-3, positive("m"), "radial clearance c_r", "m")
    ring_mass: float = param(0.5, nonnegative("kg"), "mass of the ring (0: rigid TDB)", "kg")
    mount_stiffness: float = param(5e7, positive("N/m"), "stiffness of the ring's mount", "N/m")
    mount_damping: float = param(2e3, nonnegative("N s/m"), "damping of the ring's mount",
                                 "N s/m")
    contact_stiffness: float = param(1e9, positive("N/m"), "linear contact stiffness", "N/m")
    friction_coefficient: float = param(0.1, nonnegative(), "Coulomb friction coefficient mu")


@dataclass(frozen=True)
class Unbalance(Validated):
    """A mass unbalance: ``magnitude`` (mass times eccentricity) at an axial position.

    Several make static, couple and dynamic unbalance: equal phases at two
    planes are static, opposite phases a couple.
    """

    section = "unbalance"
    position: float = param(0.0, nonnegative("m"), "axial position", "m")
    magnitude: float = param(0.0, nonnegative("kg m"), "mass times eccentricity", "kg m")
    phase_deg: float = param(0.0, finite("deg"), "angle of the unbalance at t = 0", "deg")
