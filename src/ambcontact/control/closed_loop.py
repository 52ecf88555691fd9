"""Closed-loop simulation: the supervisor runs inside the simulation at its own sample rate.

The run is integrated from sample to sample. At each sample the sensors
measure the state, the supervisor steps, and its commands (synchronous AMB
force amplitude and phase, TDB whirl radius and phase, key frame) are held
until the next sample: a zero-order hold on amplitude and phase, while the
synchronous waveform itself turns with the rotor (the AMB controller's
signal generator). Each sample is a restart of the integrator (its
derivative is evaluated afresh), so no Runge-Kutta step straddles a change
of command. Works for both AMB models.

A scenario runs on the one engine, as its machine
(:func:`~ambcontact.machine.disk_scenario.disk_machine`): :func:`supervised_loop` is the
loop of every machine's closed loop (:mod:`~ambcontact.control.machine_loop`), here with
the disk's supervisor and estimator (:mod:`~ambcontact.control.estimator`), acting at the
disk's one AMB or its one TDB; the result is the scenario's
:class:`~ambcontact.engine.result.Result`.

>>> from ambcontact import presets
>>> from ambcontact.control import amb_phase_choosing
>>> run = simulate_supervised(presets.paper("fig4").with_solver(t_end=0.6),
...                           amb_phase_choosing())
>>> run.summary["recovered"], run.summary["recontacts_after_handback"]
(True, 0)
"""

from __future__ import annotations

import dataclasses
import logging
import math
import time
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import xarray as xr

from ..engine import integrator
from ..engine.model import MAX_OUTPUT_SAMPLES, Scenario
from ..engine.result import Result
from ..engine.runs import RunBuilder, RunState, start_state
from ..errors import ParameterError
from ..machine import Machine, MachineRun
from ..machine.disk_scenario import TDB_NAME, disk_machine
from ..machine.packing import PackedMachine, pack_machine
from ..machine.scenario_run import scenario_result
from ..machine.transient import advance, output_times, result_of
from ..physics import layout as ML
from .detector import ContactDetector
from .estimator import MachineModel
from .machine_estimator import find_station
from .policies import RecoveryPolicy
from .sensors import Measurement, Sensors
from .supervisor import Supervisor, commanded_inputs

log = logging.getLogger(__name__)

#: A supervisor sampling this many times faster than the default sensors (5 kHz) is warned
#: of before the run starts: every sample restarts the integrator, so the run's cost grows
#: with the rate (0.05 s of the Fig 4 rub: 15 ms at 5 kHz, 0.21 s at 100 kHz, 2.9 s at 1 MHz).
SLOW_RATE_FACTOR = 20.0


@dataclass(frozen=True, eq=False)
class SupervisedRun:
    """A closed-loop run.

    Attributes
    ----------
    result : Result
        The simulated motion (the scenario has no inputs of its own).
    timeline : xarray.Dataset
        Per supervisor sample: detector state, supervisor mode, commanded
        amplitudes and key-frame phase, the contact-force estimate.
    events : tuple of (float, str)
        What the supervisor did and when.
    summary : dict
        Detection and recovery numbers (see :func:`recovery_summary`).
    """

    result: Result
    timeline: xr.Dataset
    events: tuple[tuple[float, str], ...]
    summary: dict


def _check(scenario: Scenario) -> None:
    if not isinstance(scenario, Scenario):
        raise TypeError(f"expected a Scenario, not {type(scenario).__name__}")
    if scenario.has_control_inputs:
        raise ParameterError("amb_force / tdb_whirl", "set in the scenario",
                             "left at zero: the supervisor commands them")


def check_sample_count(scenario: Scenario, sensors: Sensors) -> None:
    """Refuse a run of more supervisor samples than a result may hold (``MAX_OUTPUT_SAMPLES``)."""
    samples = scenario.solver.t_end * sensors.sample_rate_hz
    if samples > MAX_OUTPUT_SAMPLES:
        raise ParameterError("sensors.sample_rate_hz", sensors.sample_rate_hz,
                             f"low enough for at most {MAX_OUTPUT_SAMPLES:.0e} supervisor samples "
                             f"in the run (this one would take {samples:.2e})")


def sample_rate_warning(scenario: Scenario, sensors: Sensors) -> str | None:
    """Why a closed-loop run of ``scenario`` with ``sensors`` will be slow, or None.

    Each supervisor sample restarts the integrator; at :data:`SLOW_RATE_FACTOR`
    times the default rate or more the run costs about that many times as
    much as usual.

    :func:`simulate_supervised` logs it as a warning before the run starts.

    >>> from ambcontact import presets
    >>> case = presets.paper("fig4").with_solver(t_end=0.7)
    >>> sample_rate_warning(case, Sensors()) is None
    True
    >>> print(sample_rate_warning(case, Sensors(sample_rate_hz=5e6)))
    ... # doctest: +NORMALIZE_WHITESPACE
    supervisor sample rate 5e+06 Hz is 1000 times the default 5000 Hz: the integrator restarts
    at each of the run's 3,500,000 samples, so expect the run to take roughly 1000 times as long
    as usual
    """
    default = next(f.default for f in dataclasses.fields(Sensors) if f.name == "sample_rate_hz")
    factor = sensors.sample_rate_hz / default
    if factor < SLOW_RATE_FACTOR:
        return None
    samples = math.ceil(scenario.solver.t_end * sensors.sample_rate_hz - 1e-9)
    return (f"supervisor sample rate {sensors.sample_rate_hz:g} Hz is {factor:.0f} times the "
            f"default {default:g} Hz: the integrator restarts at each of the run's "
            f"{samples:,} samples, so expect the run to take roughly {factor:.0f} times as long "
            "as usual")


def simulate_supervised(scenario: Scenario, policy: RecoveryPolicy, sensors: Sensors | None = None,
                        detector: ContactDetector | None = None,
                        model: MachineModel | None = None, *,
                        progress: Callable[[float], None] | None = None) -> SupervisedRun:
    """Simulate ``scenario`` with a supervisor running ``policy`` in the loop.

    Parameters
    ----------
    scenario : Scenario
        Machine, initial state and solver settings, with no AMB force or TDB
        whirl of its own.
    policy : RecoveryPolicy
    sensors : Sensors, optional
        Default: 5 kHz, 1 um rms noise, no offset.
    detector : ContactDetector, optional
    model : MachineModel, optional
        What the supervisor knows; default the simulated machine itself.
    progress : callable, optional
        Called with the fraction of the run done (0 to 1), at most 200 times.
    """
    _check(scenario)
    sensors = Sensors() if sensors is None else sensors
    check_sample_count(scenario, sensors)
    slow = sample_rate_warning(scenario, sensors)
    if slow is not None:
        log.warning(slow)  # before the run; a command line prints sample_rate_warning()
    model = MachineModel.from_system(scenario.system) if model is None else model
    supervisor = Supervisor(model, policy, detector)
    machine, run = disk_machine(scenario)
    # the disk has one AMB and one TDB: the policy's actuator acts at its one station
    packed = pack_machine(machine, run).acting_at(policy.actuator, 0)
    clock = time.perf_counter()
    state, columns_of_run = supervised_loop(machine, run, packed, sensors, supervisor,
                                            TDB_NAME, progress)
    result = scenario_result(scenario, result_of(machine, run, packed, state, state.diag,
                                                 time.perf_counter() - clock))
    timeline_ds = timeline(columns_of_run, policy)
    return SupervisedRun(result, timeline_ds, tuple(supervisor.events),
                         recovery_summary(result, supervisor))


class Probe:
    """What the sensors see of a state: the rotor at the watched plane, the nearest AMB's force."""

    def __init__(self, machine: Machine, packed: PackedMachine, watch: str):
        tdb = find_station(machine.tdbs, watch, "--watch", "TDB")
        self.map = machine.rotor.displacement_map(tdb.position)
        self.n = packed.layout.n_coordinates
        self.speed = machine.speed
        self.packed = packed
        self.amb = None
        if machine.ambs:
            self.amb = min(range(len(machine.ambs)),
                           key=lambda k: abs(machine.ambs[k].position - tdb.position))
            self.nonlinear = machine.ambs[self.amb].model == "nonlinear"

    def measure(self, sensors: Sensors, p: np.ndarray, t: float, y: np.ndarray) -> Measurement:
        x, yy = self.map @ y[: self.n]
        force, currents = (0.0, 0.0), None
        if self.amb is not None:
            d = self.packed.diagnostics(p, np.array([t]), y[None, :])[0]
            d = d[self.amb * ML.N_DA:(self.amb + 1) * ML.N_DA]
            force = (d[ML.DA_FX], d[ML.DA_FY])
            if self.nonlinear:
                currents = d[ML.DA_I_XP:ML.DA_I_YM + 1]
        return sensors.measure(t, float(x), float(yy), force, self.speed, currents)


_COLUMNS = ("t", "state", "mode", "amplitude", "phase", "force_estimate")


def supervised_loop(machine: Machine, run: MachineRun, packed: PackedMachine, sensors: Sensors,
                    supervisor: Supervisor, watch: str,
                    progress: Callable[[float], None] | None) -> tuple[RunState, dict]:
    """Integrate ``run`` of ``machine`` from supervisor sample to sample, the supervisor's
    commands held between them (the module notes); the run's state with every sample's
    diagnostics, and the timeline's columns."""
    p = packed.p.copy()
    commanded_inputs(packed, p)
    t_end = run.solver.t_end
    t_out = output_times(machine, run)
    n = max(1, math.ceil(t_end / sensors.interval - 1e-9))
    samples = np.minimum(np.arange(1, n + 1) * sensors.interval, t_end)
    solver = run.solver
    builder = RunBuilder(start_state(packed.y0, packed.model(), packed.frame, packed.n_contacts,
                                     solver.rtol, packed.atol, packed.max_step), t_out.size)
    probe = Probe(machine, packed, watch)
    columns = {k: np.full(n, np.nan) for k in _COLUMNS}
    lo = 0
    tick_every = math.ceil(n / 200)
    for k, t_next in enumerate(samples):
        hi = int(np.searchsorted(t_out, t_next, side="right"))
        seg = advance(packed, p, builder.state, t_next, run, t_out[lo:hi])
        builder.add(seg, packed.diagnostics(p, t_out[lo:hi], seg.y_out))
        lo = hi
        if seg.status != integrator.ST_SUCCESS:
            break
        supervisor.step(probe.measure(sensors, p, seg.t, seg.y)).apply_to(packed, p)
        _record(columns, k, seg.t, supervisor)
        if progress is not None and ((k + 1) % tick_every == 0 or k + 1 == n):
            progress((k + 1) / n)
    return builder.finish(), columns


def _record(columns: dict, k: int, t: float, supervisor: Supervisor) -> None:
    for name, value in (("t", t), ("state", int(supervisor.detector.state)),
                        ("mode", int(supervisor.mode)), ("amplitude", supervisor.amplitude),
                        ("phase", supervisor.phase_deg),
                        ("force_estimate", supervisor.force_estimate)):
        columns[name][k] = value


def timeline(columns: dict, policy: RecoveryPolicy, **attrs: str) -> xr.Dataset:
    """Per supervisor sample: detector state, mode, commanded amplitude and phase, force estimate.

    ``attrs`` are added to the dataset's attributes (a machine's run names its plane).
    """
    keep = np.isfinite(columns["t"])
    unit = "N" if policy.actuator == "amb" else "m"
    return xr.Dataset(
        {"contact_state": ("t", columns["state"][keep].astype(np.int8),
                           {"flag_values": [0, 1, 2],
                            "flag_meanings": ["free", "touching", "persistent"]}),
         "mode": ("t", columns["mode"][keep].astype(np.int8),
                  {"flag_values": [0, 1, 2, 3, 4, 5], "flag_meanings":
                   ["monitor", "ramp_up", "hold", "ramp_down", "withdraw", "stopped"]}),
         "amplitude": ("t", columns["amplitude"][keep],
                       {"units": unit, "long_name": f"commanded {policy.actuator} amplitude"}),
         "phase_deg": ("t", columns["phase"][keep],
                       {"units": "deg", "long_name": "commanded phase from the key mark"}),
         "contact_force_estimate_N": ("t", columns["force_estimate"][keep],
                                      {"units": "N", "long_name": "supervisor's estimate"})},
        coords={"t": ("t", columns["t"][keep], {"units": "s"})},
        attrs={"policy": policy.name, "actuator": policy.actuator,
               "frame": "phases from the rotor's key mark (angle Omega t)", **attrs})


def recovery_summary(result: Result, supervisor: Supervisor) -> dict:
    """Detection and recovery numbers of a closed-loop run (times in s, forces in N).

    ``rubbed``: persistent contact was detected; ``detection_delay_s``: from
    the start of that contact episode to the detection; ``recovered``:
    handed back and contact-free at the end; ``time_to_recover_s``: action
    start to the true loss of contact; ``peak_contact_force_during_recovery_N``;
    ``recontacts_after_handback``: contact episodes that began after it.
    """
    det = supervisor.detector
    episodes = result.episodes
    t_det, t_act, t_back = det.persistent_time, supervisor.action_start, supervisor.handback_time
    delay = math.nan
    if t_det is not None:
        spanning = [e for e in episodes if e.start <= t_det and (e.end is None or e.end >= t_det)]
        if spanning:
            delay = t_det - spanning[0].start
    loss = math.nan
    peak = math.nan
    if t_act is not None:
        during = [e for e in episodes if e.end is not None and e.end >= t_act]
        if during:
            loss = during[0].end
        until = loss if math.isfinite(loss) else result.t_final
        window = (result.t >= t_act) & (result.t <= until)
        peak = float(np.nanmax(result.normal_force[window], initial=0.0))
    recontacts = 0 if t_back is None else sum(e.start > t_back for e in episodes)
    return {
        "policy": supervisor.policy.name,
        "status": result.status.name.lower(),
        "rubbed": t_det is not None,
        "contact_onset_detected_s": det.onset_time,
        "persistent_contact_detected_s": t_det,
        "detection_delay_s": delay,
        "action_start_s": t_act,
        "handback_s": t_back,
        "recovered": t_back is not None and not result.in_contact_at_end,
        "time_to_recover_s": loss - t_act if t_act is not None else math.nan,
        "peak_contact_force_during_recovery_N": peak,
        "recontacts_after_handback": int(recontacts),
        "attempts": supervisor.attempts,
        "withdrawals": supervisor.withdrawals,
        "gave_up": supervisor.gave_up,
        "in_contact_at_end": result.in_contact_at_end,
    }
