"""A coast-down's result: one record per full window or averaged step, and why it stopped.

Every record holds the state at its end (machine time ``t``, spin speed,
each TDB's race speed, node temperatures, clearances) and what its span
made (heat powers, whirl class, impacts, peak loads, fatigue damage so
far). Temperatures in kelvin, clearances in metres, powers in watts.
"""

from __future__ import annotations

import enum
from dataclasses import dataclass, field

import numpy as np

from ..machine.machine import Machine
from ..machine.run import MachineRun
from ..machine.transient import MachineResult


class CoastDownStatus(enum.Enum):
    """Why a coast-down stopped; the values are the messages."""

    AT_REST = "at rest"
    AT_SPEED = "reached the speed it was to stop at"
    END_TIME = "reached the end time"
    SEIZED = "seized: the thermal preload brings a ball to ISO 76's static ball load"
    CLEARANCE_LOST = "the journal grips its race: the radial clearance closed"
    OVER_TEMPERATURE = "a TDB passed its temperature limit"
    INTERRUPTED = "stopped: interrupted by the user"
    NUMERICAL = "stopped: the integration failed"

    @property
    def ok(self) -> bool:
        """Whether the coast-down ran as far as it was asked or to a physical end."""
        return self not in (CoastDownStatus.INTERRUPTED, CoastDownStatus.NUMERICAL)


@dataclass(frozen=True)
class TDBRecord:
    """One TDB at the end of a record's span."""

    race_speed: float
    temperature: np.ndarray
    clearance: float
    internal_clearance: float
    friction_power: float
    bearing_power: float
    whirl: str
    impacts: int
    peak_normal_force: float
    peak_inner_pressure: float
    peak_outer_pressure: float
    damage: float
    heat_in: float
    heat_stored: float
    heat_lost: float


@dataclass(frozen=True)
class CoastRecord:
    """One full window (``mode = "full"``) or averaged step (``"averaged"``).

    Its energy over its span (J): the change of the kinetic, potential and strain energy,
    what was dissipated (the TDBs' heat, which their networks store or lose, the damping's
    and the drag's losses) and the work put in; ``energy_residual`` is ``mechanical_change
    + dissipated - work``: the integration's error in a full window, in an averaged step
    what the averaged rates leave unaccounted.
    """

    t: float
    duration: float
    mode: str
    speed: float
    tdbs: tuple[TDBRecord, ...]
    mechanical_change: float = 0.0
    dissipated: float = 0.0
    work: float = 0.0
    energy_residual: float = 0.0


@dataclass(frozen=True, eq=False)
class CoastDownResult:
    """A coast-down from the failure to where it stopped.

    Attributes
    ----------
    machine, run : Machine, MachineRun
    status : CoastDownStatus
    detail : str
        What the status refers to (the TDB that seized, the engine's message).
    records : tuple of CoastRecord
    nodes : dict
        Each TDB's thermal nodes, in the order of its temperatures.
    start_speed : float
        The spin speed at the start (rad/s).
    events : dict
        First times (s) of each TDB's ``internal_clearance_lost``, ``clearance_lost``,
        ``seizure`` and ``over_temperature`` (a node above ``coastdown.temperature_limit``)
        (None if never).
    first_window : MachineResult
        The first full window (the drop's impacts), whole.
    steps, rhs_evaluations : int
        The integrator's work over every full window.
    wall_time_s : float
    """

    machine: Machine
    run: MachineRun
    status: CoastDownStatus
    detail: str
    records: tuple[CoastRecord, ...]
    nodes: dict[str, tuple[str, ...]]
    start_speed: float
    events: dict[str, dict[str, float | None]]
    first_window: MachineResult | None = field(repr=False)
    steps: int = 0
    rhs_evaluations: int = 0
    wall_time_s: float = 0.0

    @property
    def t(self) -> np.ndarray:
        """Machine time at the end of each record (s)."""
        return np.array([r.t for r in self.records])

    @property
    def speed(self) -> np.ndarray:
        """The spin speed at the end of each record (rad/s)."""
        return np.array([r.speed for r in self.records])

    @property
    def modes(self) -> np.ndarray:
        return np.array([r.mode for r in self.records])

    @property
    def t_final(self) -> float:
        return self.records[-1].t if self.records else 0.0

    def energy(self, mode: str | None = None) -> dict[str, float]:
        """The energy ledger summed over the records (of ``mode`` only, if given) (J)."""
        chosen = [r for r in self.records if mode is None or r.mode == mode]
        return {name: float(sum(getattr(r, name) for r in chosen))
                for name in ("mechanical_change", "dissipated", "work", "energy_residual")}

    def time_in(self, mode: str) -> float:
        """Machine time spent in ``mode`` (``"full"`` or ``"averaged"``) (s)."""
        return float(sum(r.duration for r in self.records if r.mode == mode))

    def tdb_names(self) -> list[str]:
        return [t.name for t in self.machine.tdbs]

    def series(self, tdb: str, name: str) -> np.ndarray:
        """One field of :class:`TDBRecord` of TDB ``tdb`` over the records."""
        k = self.tdb_names().index(tdb)
        return np.array([getattr(r.tdbs[k], name) for r in self.records])

    def temperature(self, tdb: str, node: str) -> np.ndarray:
        """Temperature of node ``node`` of TDB ``tdb`` over the records (K)."""
        k = self.tdb_names().index(tdb)
        i = self.nodes[tdb].index(node)
        return np.array([r.tdbs[k].temperature[i] for r in self.records])
