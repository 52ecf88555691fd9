"""The recovery supervisor in closed loop around a whole machine, watching one TDB plane.

:func:`~ambcontact.control.closed_loop.simulate_supervised` for a
:class:`~ambcontact.machine.Machine`. The machine's run is integrated from
sample to sample (each sample a restart of the integrator, as the disk's):
the sensors measure the rotor at the watched TDB's plane (``x, y`` from
the state through ``rotor.displacement_map(tdb.position)``), today's
:class:`~ambcontact.control.detector.ContactDetector` classifies it against
that TDB's clearance, and a :class:`MachineSupervisor` (the disk's state
machine, with the receptance estimator of
:mod:`ambcontact.control.machine_estimator`) commands a synchronous force at
one AMB station or a whirl of the watched TDB's base. Commands go into the
machine's packed input slots (``P_AMBF_*``, ``P_WHIRL_*``) as steps held
until the next sample.

The acting station is set in the packed integers on a copy
(``ip[IP_AMBF_ROW]`` = that AMB's own actuator row from its ``ip`` record,
``ip[IP_WHIRL_TDB]`` = the TDB's index): the run itself carries no input,
so packing does not set them, and no dummy input is needed.

>>> from ambcontact import presets
>>> from ambcontact.control import amb_phase_choosing
>>> from ambcontact.engine.model import Solver
>>> from ambcontact.machine import MachineRun
>>> run = simulate_supervised_machine(presets.machine("rigid-body"), amb_phase_choosing(),
...                                   run=MachineRun(solver=Solver(t_end=0.02)))
>>> run.summary["watch"], run.summary["station"], run.summary["rubbed"]
('nde-tdb', 'nde', False)
"""

from __future__ import annotations

import logging
import math
import time
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import xarray as xr

from ..engine.result import ContactEpisode, Status
from ..errors import ParameterError
from ..machine import Machine, MachineResult, MachineRun, check_levitation
from ..machine.packing import PackedMachine, pack_machine
from ..machine.transient import result_of
from ..theory.machine_rub import synchronous_receptance
from .closed_loop import (
    check_sample_count,
    recovery_summary,
    sample_rate_warning,
    supervised_loop,
    timeline,
)
from .detector import ContactDetector
from .machine_estimator import (
    PlaneModel,
    best_phase_deg,
    contact_force,
    contact_free_position,
    find_station,
)
from .policies import RecoveryPolicy
from .sensors import Sensors
from .supervisor import Supervisor

log = logging.getLogger(__name__)


class MachineSupervisor(Supervisor):
    """The disk's :class:`~ambcontact.control.supervisor.Supervisor` with the receptance estimator.

    ``contact_free_estimate`` is the last contact-free position ``w_E``
    (m, key frame) it inferred at the watched plane, None before any.
    """

    def __init__(self, model: PlaneModel, policy: RecoveryPolicy,
                 detector: ContactDetector | None = None):
        super().__init__(model, policy, detector)  # type: ignore[arg-type]
        self.contact_free_estimate: complex | None = None

    def _contact_force(self, w: complex, base: complex = 0j) -> float:
        return contact_force(self.model, w, base)  # type: ignore[arg-type]

    def _estimated_phase_deg(self, t: float, w: complex, f: complex) -> float:
        action, base = self._action_phasor()
        w_e = contact_free_position(self.model, w, action, base)  # type: ignore[arg-type]
        self.contact_free_estimate = w_e
        self._log(t, f"contact-free position estimate {1e3 * abs(w_e):.4f} mm at "
                     f"{math.degrees(math.atan2(w_e.imag, w_e.real)):.1f} deg (key frame) "
                     f"at {self.model.tdb}")
        return best_phase_deg(self.model, w_e)  # type: ignore[arg-type]


@dataclass(frozen=True, eq=False)
class WatchedPlane:
    """The watched TDB plane over the run, in the form :func:`recovery_summary` reads.

    Attributes
    ----------
    name : str
    t : ndarray
        Output times (s).
    t_final : float
    status : Status
    normal_force : ndarray
        True normal contact force at the plane (N).
    episodes : tuple of ContactEpisode
    in_contact_at_end : bool
    """

    name: str
    t: np.ndarray
    t_final: float
    status: Status
    normal_force: np.ndarray
    episodes: tuple[ContactEpisode, ...]
    in_contact_at_end: bool

    @classmethod
    def of(cls, result: MachineResult, name: str) -> WatchedPlane:
        """The plane ``name`` of ``result``."""
        trace = result.tdb(name)
        return cls(name, result.t, result.t_final, result.status, trace.normal_force,
                   trace.episodes, trace.in_contact_at_end)


@dataclass(frozen=True, eq=False)
class SupervisedMachineRun:
    """A closed-loop run of a whole machine.

    Attributes
    ----------
    result : MachineResult
        The simulated motion (its ``run`` has no inputs of its own; the
        supervisor's are in the timeline).
    timeline : xarray.Dataset
        Per supervisor sample, as :class:`~ambcontact.control.closed_loop.SupervisedRun`'s.
    events : tuple of (float, str)
    summary : dict
        :func:`~ambcontact.control.closed_loop.recovery_summary` of the
        watched plane, with ``watch``, ``station`` and
        ``other_tdbs_in_contact_at_end``.
    plane : WatchedPlane
    contact_free_estimate : complex or None
        The supervisor's last contact-free position ``w_E`` at the watched
        plane (m, key frame; :mod:`~ambcontact.control.machine_estimator`),
        None if it never inferred one (no rub, or a fixed-phase policy).
    """

    result: MachineResult
    timeline: xr.Dataset
    events: tuple[tuple[float, str], ...]
    summary: dict
    plane: WatchedPlane
    contact_free_estimate: complex | None = None


def default_station(machine: Machine, watch: str, actuator: str) -> str:
    """The acting station by default: the watched TDB for a whirl, else the AMB moving it most.

    The AMB with the largest ``|H(z_T, z_A)|``, the one whose force moves
    the watched plane most.
    """
    if actuator == "tdb":
        return watch
    if not machine.ambs:
        raise ParameterError("--station", "", "an AMB station (the machine has none)")
    tdb = find_station(machine.tdbs, watch, "--watch", "TDB")
    h = synchronous_receptance(machine)
    return max(machine.ambs, key=lambda a: abs(h(tdb.position, a.position))).name


def _check(machine: Machine, run: MachineRun, policy: RecoveryPolicy, model: PlaneModel) -> None:
    if run.amb_force.amplitude > 0.0 or run.tdb_whirl.radius > 0.0:
        raise ParameterError("amb_force / tdb_whirl", "set in the run",
                             "left at zero: the supervisor commands them")
    if policy.actuator != model.actuator:
        want = ("an AMB station" if policy.actuator == "amb"
                else f"the watched TDB, {model.tdb!r} (a whirl acts at the plane it watches)")
        raise ParameterError("--station", model.station, f"{want} for the policy "
                             f"{policy.name!r}, which acts with the {policy.actuator.upper()}")
    run.check_against(machine)


def simulate_supervised_machine(machine: Machine, policy: RecoveryPolicy,
                                sensors: Sensors | None = None,
                                detector: ContactDetector | None = None, *,
                                watch: str | None = None, station: str | None = None,
                                run: MachineRun | None = None,
                                progress: Callable[[float], None] | None = None
                                ) -> SupervisedMachineRun:
    """Simulate ``machine`` with a supervisor watching TDB ``watch`` and acting at ``station``.

    Parameters
    ----------
    machine : Machine
    policy : RecoveryPolicy
        An AMB policy acts at an AMB station; the TDB policy whirls the watched TDB.
    sensors : Sensors, optional
        Default: 5 kHz, 1 um rms noise, no offset; they measure the rotor at the watched plane.
    detector : ContactDetector, optional
        Default: today's, for the watched TDB's clearance.
    watch : str, optional
        Name of the watched TDB; default the machine's first.
    station : str, optional
        Acting station; default :func:`default_station`.
    run : MachineRun, optional
        Solver settings and initial state (default 0.5 s from rest), no inputs of its own.
    progress : callable, optional
        Called with the fraction of the run done (0 to 1), at most 200 times.
    """
    if not isinstance(machine, Machine):
        raise TypeError(f"expected a Machine, not {type(machine).__name__}")
    run = MachineRun() if run is None else run
    if not machine.tdbs:
        raise ParameterError("machine.tdbs", "()", "at least one TDB for the supervisor to watch")
    if run.failure.holds or run.failure.restarts:
        raise ParameterError("failure", run.failure.mode if run.failure.holds else
                             run.failure.restart_at,
                             "a failure that neither holds a value (frozen, stuck) nor restarts "
                             "in a supervised run (use 'ambcontact drop')")
    watch = machine.tdbs[0].name if watch is None else watch
    find_station(machine.tdbs, watch, "--watch", "TDB")
    station = default_station(machine, watch, policy.actuator) if station is None else station
    model = PlaneModel.from_machine(machine, watch, station)
    _check(machine, run, policy, model)
    check_levitation(machine)
    sensors = Sensors() if sensors is None else sensors
    check_sample_count(run, sensors)  # both read only run.solver.t_end
    slow = sample_rate_warning(run, sensors)
    if slow is not None:
        log.warning(slow)
    supervisor = MachineSupervisor(model, policy, detector)
    packed = _acting(pack_machine(machine, run), machine, model)
    clock = time.perf_counter()
    state, columns = supervised_loop(machine, run, packed, sensors, supervisor, watch, progress)
    result = result_of(machine, run, packed, state, state.diag, time.perf_counter() - clock)
    plane = WatchedPlane.of(result, watch)
    summary = {**recovery_summary(plane, supervisor), "watch": watch, "station": station,
               "other_tdbs_in_contact_at_end": [t.name for t in result.tdbs
                                                if t.name != watch and t.in_contact_at_end]}
    return SupervisedMachineRun(result, timeline_dataset(columns, policy, model),
                                tuple(supervisor.events), summary, plane,
                                supervisor.contact_free_estimate)


def _acting(packed: PackedMachine, machine: Machine, model: PlaneModel) -> PackedMachine:
    """``packed`` with its synchronous AMB force or TDB whirl addressed to the acting station."""
    stations = machine.ambs if model.actuator == "amb" else machine.tdbs
    return packed.acting_at(model.actuator, [s.name for s in stations].index(model.station))


def timeline_dataset(columns: dict, policy: RecoveryPolicy, model: PlaneModel) -> xr.Dataset:
    """The timeline of :class:`~ambcontact.control.closed_loop.SupervisedRun`, plus the plane.

    The same variables and attributes, and ``tdb`` and ``station``
    attributes naming the watched TDB and the acting station.
    """
    return timeline(columns, policy, tdb=model.tdb, station=model.station)
