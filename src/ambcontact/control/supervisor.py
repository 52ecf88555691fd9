"""The recovery supervisor: detect persistent contact, act, hand back to normal levitation.

One :meth:`Supervisor.step` per sample: the detector takes the
measurement, the state machine below decides, and the step returns the
commanded synchronous AMB force and TDB whirl (amplitude, key-frame phase),
held until the next sample.

    MONITOR --persistent contact--> RAMP_UP --loss seen--> HOLD --hold_revs--> RAMP_DOWN
       ^                              |  \\--contact force rises--> WITHDRAW --+    |
       |                              \\--limit, still rubbing--> RAMP_DOWN (gave up)
       +------------------------------------- amplitude back at 0 ---------+-----+

After ``max_attempts`` withdrawals, or once it has given up, the
supervisor takes no further action.

>>> from ambcontact.engine.model import System
>>> from ambcontact.control import MachineModel, Measurement, amb_phase_choosing
>>> sup = Supervisor(MachineModel.from_system(System()), amb_phase_choosing())
>>> sup.step(Measurement(2e-4, 1e-4 + 0j, 0j, 0.2)), sup.mode.name  # contact-free: nothing
(Command(amb_amplitude=0.0, amb_phase_deg=0.0, tdb_radius=0.0, tdb_phase_deg=0.0), 'MONITOR')
"""

from __future__ import annotations

import enum
import math
from dataclasses import dataclass
from typing import Protocol

import numpy as np

from .detector import ContactDetector, ContactState
from .estimator import MachineModel, best_phases_deg, contact_force, unbalance
from .policies import ACTIONS, RecoveryPolicy
from .sensors import Measurement


class Mode(enum.IntEnum):
    """What the supervisor is doing."""

    MONITOR = 0
    RAMP_UP = 1
    HOLD = 2
    RAMP_DOWN = 3
    WITHDRAW = 4
    STOPPED = 5


#: The inputs' ramps, zero while a supervisor commands them: each command is a step, on
#: from the segment start and held until the next sample.
STEPPED = ("amb_force.ramp_start", "amb_force.ramp_time", "tdb_whirl.ramp_start",
           "tdb_whirl.ramp_time")


class PackedInputs(Protocol):
    """A packed model's named inputs (:mod:`ambcontact.engine.inputs`)."""

    def set_input(self, p: np.ndarray, name: str, value: float) -> None: ...


@dataclass(frozen=True)
class Command:
    """Supervisor outputs, held until the next sample (phases from the key mark, deg)."""

    amb_amplitude: float = 0.0
    amb_phase_deg: float = 0.0
    tdb_radius: float = 0.0
    tdb_phase_deg: float = 0.0

    def apply_to(self, packed: PackedInputs, p: np.ndarray) -> None:
        """The command into ``p``, the packed model's inputs, by name."""
        for name, value in (("amb_force.amplitude", self.amb_amplitude),
                            ("amb_force.phase_deg", self.amb_phase_deg),
                            ("tdb_whirl.radius", self.tdb_radius),
                            ("tdb_whirl.phase_deg", self.tdb_phase_deg)):
            packed.set_input(p, name, value)


def commanded_inputs(packed: PackedInputs, p: np.ndarray) -> None:
    """``p`` as a supervisor starts it: every ramp a step (:data:`STEPPED`), no command."""
    for name in STEPPED:
        packed.set_input(p, name, 0.0)
    Command().apply_to(packed, p)


class Supervisor:
    """Detects persistent contact and runs one :class:`RecoveryPolicy` (see the module notes).

    Parameters
    ----------
    model : MachineModel
        What the supervisor knows of its machine.
    policy : RecoveryPolicy
    detector : ContactDetector, optional
        Default: a detector for the model's clearance.
    """

    def __init__(self, model: MachineModel, policy: RecoveryPolicy,
                 detector: ContactDetector | None = None):
        self.model = model
        self.policy = policy
        self.detector = detector or ContactDetector(model.clearance)
        self.mode = Mode.MONITOR
        self.amplitude = 0.0
        self.phase_deg = 0.0
        self.attempts = 0
        self.withdrawals = 0
        self.gave_up = False
        self.events: list[tuple[float, str]] = []
        self.action_start: float | None = None
        self.handback_time: float | None = None
        self.force_estimate = math.nan
        self._force_at_start = math.nan
        self._release_rate = 0.0
        self._hold_from = 0
        self._t_last: float | None = None
        # what each mode does with a sample (built once: step runs at the sample rate)
        self._handlers = {Mode.MONITOR: self._monitor, Mode.RAMP_UP: self._ramp_up,
                          Mode.HOLD: self._hold, Mode.RAMP_DOWN: self._ramp_down,
                          Mode.WITHDRAW: self._ramp_down, Mode.STOPPED: lambda *_: None}

    def _log(self, t: float, text: str) -> None:
        self.events.append((t, text))

    def command(self) -> Command:
        """The outputs now in force."""
        if self.policy.actuator == "amb":
            return Command(amb_amplitude=self.amplitude, amb_phase_deg=self.phase_deg)
        return Command(tdb_radius=self.amplitude, tdb_phase_deg=self.phase_deg)

    def _action_phasor(self) -> tuple[complex, complex]:
        """Synchronous AMB force and TDB base position now commanded (key frame)."""
        e = complex(math.cos(math.radians(self.phase_deg)), math.sin(math.radians(self.phase_deg)))
        if self.policy.actuator == "amb":
            return self.amplitude * e, 0j
        return 0j, self.amplitude * e

    def step(self, m: Measurement) -> Command:
        """Take one measurement; return the command for the next interval."""
        dt = 0.0 if self._t_last is None else m.t - self._t_last
        self._t_last = m.t
        revs_before = self.detector.revolution_count
        centre = 0j  # the commanded TDB base position, fixed frame, held since the last sample
        if self.policy.actuator == "tdb" and self.amplitude > 0.0:
            angle = m.rotor_angle + math.radians(self.phase_deg)
            centre = self.amplitude * complex(math.cos(angle), math.sin(angle))
        state = self.detector.update(m, centre)
        new_rev = self.detector.revolution_count != revs_before
        if new_rev:
            self._update_force_estimate()
        self._handlers[self.mode](m.t, dt, state, new_rev)
        return self.command()

    def _update_force_estimate(self) -> None:
        last = self.detector.revolutions[-1]
        _, base = self._action_phasor()
        self.force_estimate = self._contact_force(last.displacement, base)

    def _contact_force(self, w: complex, base: complex = 0j) -> float:
        """Normal contact force (N) the model infers from the synchronous displacement ``w``."""
        return contact_force(self.model, w, base)

    def _estimated_phase_deg(self, t: float, w: complex, f: complex) -> float:
        """The action's key-frame phase from a steady rub's ``W`` and ``F``; logs the estimate."""
        u = unbalance(self.model, w, f)
        amb, tdb = best_phases_deg(self.model, u)
        self._log(t, f"unbalance estimate {abs(u):.0f} N at "
                     f"{math.degrees(math.atan2(u.imag, u.real)):.1f} deg (key frame)")
        return amb if self.policy.actuator == "amb" else tdb

    def _revolutions(self) -> int:
        return self.detector.revolution_count

    def _monitor(self, t: float, dt: float, state: ContactState, new_rev: bool) -> None:
        if state is not ContactState.PERSISTENT:
            return
        sync = self.detector.synchronous(4)
        if sync is None:
            return
        w, f = sync
        self.attempts += 1
        if self.policy.phase_rule == "fixed":
            self.phase_deg = self.policy.fixed_phase_deg
        else:
            self.phase_deg = self._estimated_phase_deg(t, w, f)
        self._force_at_start = self._contact_force(w)
        if self.action_start is None:  # the first attempt's start: recovery time counts from it
            self.action_start = t
        self.mode = Mode.RAMP_UP
        self._log(t, f"persistent contact: {ACTIONS[self.policy.actuator]} at "
                     f"{self.phase_deg:.1f} deg from the key mark, attempt {self.attempts}")

    def _ramp_up(self, t: float, dt: float, state: ContactState, new_rev: bool) -> None:
        if state is ContactState.FREE:
            self.mode = Mode.HOLD
            self._hold_from = self._revolutions()
            self._log(t, f"contact loss seen at amplitude {self.amplitude:.4g}")
            return
        if new_rev and self._worse():
            self.withdrawals += 1
            self._log(t, f"withdrawn: estimated contact force rose from "
                         f"{self._force_at_start:.0f} N to {self.force_estimate:.0f} N")
            self._release(Mode.WITHDRAW, fast=True)
            return
        if self.amplitude >= self.policy.limit:
            if new_rev and self._revolutions() - self._hold_from >= self.policy.hold_revs:
                self.gave_up = True
                self._log(t, "gave up: limit reached in contact")
                self._release(Mode.RAMP_DOWN)
            return
        self.amplitude = min(self.policy.limit, self.amplitude + self.policy.rate * dt)
        if self.amplitude >= self.policy.limit:
            self._hold_from = self._revolutions()

    def _worse(self) -> bool:
        p = self.policy
        return (self.force_estimate > p.worse_factor * self._force_at_start
                and self.force_estimate > self._force_at_start + p.worse_margin)

    def _hold(self, t: float, dt: float, state: ContactState, new_rev: bool) -> None:
        if state is ContactState.PERSISTENT:
            self.mode = Mode.RAMP_UP
            self._log(t, "contact again during hold: ramping on")
        elif self._revolutions() - self._hold_from >= self.policy.hold_revs:
            self._release(Mode.RAMP_DOWN)
            self._log(t, "releasing the action: contact-free through the hold")

    def _release(self, mode: Mode, fast: bool = False) -> None:
        self.mode = mode
        time = self.policy.release_time * (0.5 if fast else 1.0)
        self._release_rate = self.amplitude / time if self.amplitude > 0 else 1.0

    def _ramp_down(self, t: float, dt: float, state: ContactState, new_rev: bool) -> None:
        self.amplitude = max(0.0, self.amplitude - self._release_rate * dt)
        if self.amplitude > 0.0:
            return
        withdrawn = self.mode is Mode.WITHDRAW
        if self.gave_up or (withdrawn and self.attempts >= self.policy.max_attempts):
            self.gave_up = True
            self.mode = Mode.STOPPED
            self._log(t, "stopped: no further action")
            return
        self.mode = Mode.MONITOR
        if not withdrawn:
            self.handback_time = t
            self._log(t, "handed back to normal levitation")
