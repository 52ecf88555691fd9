"""Run a scenario through the compiled integrator and collect a :class:`Result`.

>>> from ambcontact import presets, simulate
>>> case = presets.paper("fig3")
>>> result = simulate(case)
>>> result.status.ok, result.in_contact_at_end
(True, False)
"""

from __future__ import annotations

import logging
import time

from .checkpoint import Checkpoint, continued_run
from .model import Scenario
from .packing import pack
from .result import Result
from .runs import collect, output_times, run_segments

log = logging.getLogger(__name__)


def simulate(scenario: Scenario, *, progress=None, start: Checkpoint | None = None) -> Result:
    """Simulate ``scenario`` and return its :class:`~ambcontact.engine.result.Result`.

    Parameters
    ----------
    scenario : Scenario
        The system, initial state, inputs and solver settings.
    progress : callable, optional
        Called with the fraction done (0 to 1) as the run proceeds; the run
        is then split into segments (same answer to within the tolerance).
    start : Checkpoint, optional
        Continue from the end of this scenario's history (see
        :mod:`ambcontact.engine.checkpoint`) instead of running it again; the
        result is the same as without it.

    Returns
    -------
    Result
        Its ``status`` says whether the end time was reached; samples
        after a failure are NaN.
    """
    if not isinstance(scenario, Scenario):
        raise TypeError(f"simulate() takes a Scenario, not {type(scenario).__name__}")
    packed = pack(scenario)
    t_out = output_times(scenario)
    clock = time.perf_counter()
    begun = None if start is None else continued_run(scenario, start)
    run = run_segments(packed, scenario, t_out, progress, begun)
    wall = time.perf_counter() - clock
    result = collect(scenario, packed, t_out, run, wall)
    log.info("%s at t = %.6g s: %d steps (%d rejected), %d contact episodes, %.3f s",
             result.status.value, result.t_final, result.stats.steps,
             result.stats.rejected_steps, len(result.episodes), wall)
    return result
