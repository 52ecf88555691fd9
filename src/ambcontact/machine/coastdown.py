"""What a coast-down is given: the TDBs' thermal surroundings and how far to run.

Two optional tables of a machine's run (``docs/design.md#coast-downs``):

- :class:`Thermal`: the air or vacuum round the TDBs, the ambient's
  temperature, and how each heat is shared between the two bodies it
  arises between (:class:`~ambcontact.thermal.tdb_network.HeatSplit`). The
  TDBs' own dimensions for their networks are fields of each TDB
  (``width``, ``outer_radius``, ``housing_outer_radius``,
  ``seat_conductance``).
- :class:`CoastDown`: where the coast-down stops (at rest, at a speed, at a
  time) and how it advances: full transient windows, and, where the motion
  is steady, averaged steps of the slow states between them.

Every temperature is in kelvin.

Examples
--------
>>> CoastDown().stop_speed(1000.0)
1.0
>>> CoastDown(until_speed=300.0).stop_speed(1000.0)
300.0
>>> Thermal(vacuum=True).split().journal_share
0.5
"""

from __future__ import annotations

from dataclasses import dataclass

from ..engine.validation import MAX_TIME, Validated, between, boolean, param
from ..errors import ParameterError

#: A coast-down "to rest" stops below this fraction of the speed at its start.
REST_FRACTION = 1e-3


@dataclass(frozen=True)
class Thermal(Validated):
    """The surroundings of the TDBs' thermal networks and the heat's split."""

    section = "thermal"
    ambient_temperature: float = param(293.15, between(1.0, 2000.0, "K"),
                                       "temperature of the ambient and of every node at the "
                                       "start", "K")
    vacuum: bool = param(False, boolean(),
                         "the TDBs run in vacuum: radiation only, no convection or gas in "
                         "the gap")
    convection_coefficient: float = param(10.0, between(0.0, 1e4, "W/(m^2 K)"),
                                          "convection to the ambient in air", "W/(m^2 K)")
    emissivity: float = param(0.3, between(0.01, 1.0),
                              "emissivity of the steel surfaces (radiation in vacuum)")
    journal_share: float = param(0.5, between(0.0, 1.0),
                                 "share of the journal's friction heat that enters the journal "
                                 "(the rest: the inner race or bushing)")
    ball_share: float = param(0.5, between(0.0, 1.0),
                              "share of the bearing's own loss (its race drag) that enters the "
                              "balls")
    inner_race_share: float = param(0.5, between(0.0, 1.0),
                                    "share of the rest of the bearing's loss that enters the "
                                    "inner race (the rest: the outer race)")
    rotor_conductance: float = param(0.0, between(0.0, 1e4, "W/K"),
                                     "conduction from each journal into the rotor, held at the "
                                     "ambient", "W/K")
    frame_conductance: float = param(0.0, between(0.0, 1e4, "W/K"),
                                     "conduction from each housing into the frame, held at the "
                                     "ambient", "W/K")

    def split(self):
        """The heat's split (:class:`~ambcontact.thermal.tdb_network.HeatSplit`)."""
        from ..thermal.tdb_network import HeatSplit

        return HeatSplit(self.journal_share, self.ball_share, self.inner_race_share)


@dataclass(frozen=True)
class CoastDown(Validated):
    """Where a coast-down stops and how it advances between full transient windows."""

    section = "coastdown"
    until_speed: float = param(0.0, between(0.0, 1e6, "rad/s"),
                               "stop when the spin speed falls to this (0: at rest, "
                               f"{REST_FRACTION:g} of the speed at the failure)", "rad/s")
    t_end: float = param(3600.0, between(1e-3, MAX_TIME, "s"),
                         "stop at this machine time at the latest", "s")
    averaging: bool = param(True, boolean(),
                            "advance the slow states on averaged rates where the motion is "
                            "steady (false: full transient throughout)")
    window_revolutions: float = param(20.0, between(10.0, 1e4),
                                      "a full transient window: this many revolutions at the "
                                      "speed it starts at ...")
    min_window: float = param(0.05, between(1e-3, 100.0, "s"), "... at least this long", "s")
    max_window: float = param(0.5, between(1e-3, 1000.0, "s"), "... at most this long", "s")
    speed_step: float = param(0.05, between(1e-4, 0.5),
                              "an averaged step changes the spin speed by at most this "
                              "fraction")
    temperature_step: float = param(0.5, between(1e-3, 100.0, "K"),
                                    "an averaged step changes no temperature by more than "
                                    "this", "K")
    rate_agreement: float = param(0.2, between(1e-3, 1.0),
                                  "steady: two windows' rates of the spin and the races agree "
                                  "within this fraction")
    temperature_limit: float = param(423.15, between(250.0, 2000.0, "K"),
                                     "a TDB node above this is reported as over its limit "
                                     "(423.15 K, 150 C: the S0 class of dimensional "
                                     "stabilisation of rolling bearing steel; set it per "
                                     "bearing)", "K")
    max_averaged_step: float = param(60.0, between(1e-3, MAX_TIME, "s"),
                                     "longest averaged step", "s")
    stop_at_temperature_limit: bool = param(False, boolean(),
                                            "stop when a TDB node passes temperature_limit "
                                            "(false: report it and run on)")

    def _check_consistency(self) -> None:
        if self.max_window < self.min_window:
            raise ParameterError("coastdown.max_window", self.max_window,
                                 f"at least coastdown.min_window = {self.min_window} s")

    def stop_speed(self, start_speed: float) -> float:
        """The speed the coast-down stops at (rad/s): ``until_speed``, or rest."""
        return self.until_speed if self.until_speed > 0.0 else REST_FRACTION * abs(start_speed)

    def window(self, speed: float) -> float:
        """The length of a full transient window started at ``speed`` (s)."""
        revolutions = self.window_revolutions * 6.283185307179586 / max(abs(speed), 1e-12)
        return min(max(revolutions, self.min_window), self.max_window)
