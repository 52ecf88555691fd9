"""The result of a simulation: status, time histories, contact episodes, solver statistics.

Conventions: positions are complex, ``z = x + i y`` in the fixed frame
(m); the rotating frame is the key mark's, ``w = z exp(-i Omega t)``, in which
the unbalance force points along ``exp(i phi_u)`` (+u for the paper's
``phi_u = 0``) and steady forward whirl is a fixed point. Angles are
``arg(w)`` in degrees in (-180, 180].
"""

from __future__ import annotations

import enum
import math
from dataclasses import dataclass, field

import numpy as np

from .integrator import ST_INTERRUPTED, ST_MAX_STEPS, ST_NON_FINITE, ST_STEP_UNDERFLOW, ST_SUCCESS
from .model import Scenario
from .state_layout import StateLayout


class Status(enum.Enum):
    """How a run ended; the value is the message shown to users."""

    SUCCESS = "reached the end time"
    MAX_STEPS = "stopped: the step limit (solver.max_steps) was reached"
    STEP_SIZE_UNDERFLOW = "stopped: the step size fell below the resolution of the time axis"
    NON_FINITE_STATE = "stopped: the state became non-finite (NaN or infinity)"
    INTERRUPTED = "stopped: interrupted by the user"

    @classmethod
    def from_code(cls, code: int) -> Status:
        """The status of an integrator code (``integrator.ST_*``)."""
        return _CODES[code]

    @property
    def ok(self) -> bool:
        return self is Status.SUCCESS


# the codes are the integrator's (one definition, docs/design.md#failure-statuses)
_CODES = {ST_SUCCESS: Status.SUCCESS, ST_MAX_STEPS: Status.MAX_STEPS,
          ST_STEP_UNDERFLOW: Status.STEP_SIZE_UNDERFLOW, ST_NON_FINITE: Status.NON_FINITE_STATE,
          ST_INTERRUPTED: Status.INTERRUPTED}


@dataclass(frozen=True)
class ContactEpisode:
    """One uninterrupted contact: onset and loss times (s) and peak normal force (N).

    ``end`` is ``None`` when the contact lasts to the end of the run.
    """

    start: float
    end: float | None
    peak_force: float

    @property
    def duration(self) -> float | None:
        return None if self.end is None else self.end - self.start


@dataclass(frozen=True)
class SolverStats:
    """Work done by the integrator."""

    steps: int
    rejected_steps: int
    rhs_evaluations: int
    events: int
    wall_time_s: float


@dataclass(frozen=True, eq=False)
class Result:
    """Time histories of one run.

    Attributes
    ----------
    scenario : Scenario
        What was run.
    status : Status
        How it ended; ``t_final`` is when.
    t : ndarray
        Output times (s), uniform, ``solver.samples_per_revolution`` a revolution.
    rotor_position, rotor_velocity, tdb_position, tdb_velocity, base_position : ndarray
        Complex, fixed frame (m, m/s).
    normal_force, friction_force, penetration : ndarray
        Contact normal force (N, >= 0), friction force along the tangent
        ``i n`` (N, negative opposes a positive slip), penetration
        ``|z - zB| - c_r`` (m, negative when apart).
    amb_force : ndarray
        Complex AMB feedback force on the rotor (N).
    coil_currents : ndarray or None
        ``(len(t), 4)`` currents of the +x, -x, +y, -y magnets (A); None for
        the linearised AMB.
    episodes : tuple of ContactEpisode
    stats : SolverStats
    final_state : ndarray
        The full state vector at ``t_final``, laid out as :attr:`layout`.
    layout : StateLayout
        The named blocks of the state vector: the machine's the one engine
        ran (:func:`ambcontact.machine.layout.state_layout`).
    integration_scheme : str
        The Runge-Kutta scheme the integrator used (``"DOP853"`` or
        ``"DOPRI5"``; ``solver.scheme`` with ``auto`` resolved).
    """

    scenario: Scenario
    status: Status
    t_final: float
    t: np.ndarray
    rotor_position: np.ndarray
    rotor_velocity: np.ndarray
    tdb_position: np.ndarray
    tdb_velocity: np.ndarray
    base_position: np.ndarray
    normal_force: np.ndarray
    friction_force: np.ndarray
    penetration: np.ndarray
    amb_force: np.ndarray
    coil_currents: np.ndarray | None
    episodes: tuple[ContactEpisode, ...]
    stats: SolverStats
    final_state: np.ndarray = field(repr=False)
    layout: StateLayout = field(repr=False)
    integration_scheme: str = "DOP853"

    @property
    def revolution(self) -> float:
        """Period of one revolution (s)."""
        return 2.0 * math.pi / self.scenario.system.rotor.speed

    @property
    def rotating_position(self) -> np.ndarray:
        """Rotor position in the synchronously rotating frame of the key mark,
        ``w = z e^{-i Omega t}``."""
        return self.rotor_position * np.exp(-1j * self.scenario.system.rotor.speed * self.t)

    @property
    def tdb_rotating_position(self) -> np.ndarray:
        """TDB centre in the rotating frame."""
        return self.tdb_position * np.exp(-1j * self.scenario.system.rotor.speed * self.t)

    @property
    def in_contact_at_end(self) -> bool:
        """True when the last episode lasts to the end of the run."""
        return bool(self.episodes) and self.episodes[-1].end is None

    def last_revolutions(self, n: int = 10) -> np.ndarray:
        """Boolean mask of the samples in the last ``n`` revolutions before ``t_final``."""
        return (self.t >= self.t_final - n * self.revolution) & (self.t <= self.t_final)
