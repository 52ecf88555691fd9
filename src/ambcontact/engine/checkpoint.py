"""Shared histories: run the part of many scenarios that is the same once, continue each.

A study that varies only the control inputs (the AMB force or the TDB
whirl of a recovery map) repeats the same run up to the moment the inputs
switch on. :func:`history_of` names that common part: the scenario with
its inputs removed, ending at the earliest ramp start.
:func:`ambcontact.machine.scenario_run.checkpoint` runs it once, and
``simulate(case, start=checkpoint)`` continues from there. The integrator
stops exactly on every input breakpoint and restarts its derivative there,
so the continued run takes the same steps as a run from ``t = 0``: the
results are identical, not merely close.

>>> from ambcontact import presets
>>> case = presets.paper("fig5").with_solver(t_end=0.25)
>>> history_of(case).solver.t_end  # the AMB force ramp starts at 0.1 s
0.1
"""

from __future__ import annotations

from .model import Scenario, SynchronousAMBForce, TDBWhirl


def input_starts(scenario: Scenario) -> list[float]:
    """Ramp starts of the control inputs in use (AMB force, TDB whirl), in s; of a scenario,
    or of a machine's run (:mod:`ambcontact.machine.checkpoint`), whose inputs have the same
    fields."""
    return [inp.ramp_start for inp, size in ((scenario.amb_force, scenario.amb_force.amplitude),
                                              (scenario.tdb_whirl, scenario.tdb_whirl.radius))
            if size > 0.0]


def split_time(scenario: Scenario) -> float | None:
    """Earliest ramp start of the control inputs in use, or None if there is none after 0."""
    t = min(input_starts(scenario), default=0.0)
    return t if t > 0.0 else None


def history_of(scenario: Scenario) -> Scenario | None:
    """The common part of ``scenario``: no control inputs, ending at :func:`split_time`.

    None when the scenario has no input that starts after ``t = 0``. Two
    scenarios with equal histories can share one :func:`checkpoint`.
    """
    t = split_time(scenario)
    if t is None:
        return None
    return scenario.replace(amb_force=SynchronousAMBForce(),
                            tdb_whirl=TDBWhirl()).with_solver(t_end=t)
