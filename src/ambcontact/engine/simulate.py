"""The disk engine: a scenario through the disk's own compiled evaluation (physics/rhs.py).

The scenarios run on the one engine (:func:`ambcontact.machine.scenario_run.simulate`,
``ambcontact.simulate``); the disk engine stays while the recovery supervisor's closed
loop (:mod:`ambcontact.control.closed_loop`) runs on it, and as the reference the tests
compare the one engine with (``tests/validation/test_machine_transient.py``).

>>> from ambcontact import presets
>>> result = simulate_disk(presets.paper("fig3"))
>>> result.status.ok, result.in_contact_at_end, [b.name for b in result.layout.blocks]
(True, False, ['q', 'dq', 'tdb:ring'])
"""

from __future__ import annotations

import logging
import time

from ..errors import Interrupted
from . import core
from .model import Scenario
from .packing import pack
from .result import Result
from .runs import collect, output_times, run_segments

log = logging.getLogger(__name__)


def simulate_disk(scenario: Scenario, *, progress=None) -> Result:
    """Simulate ``scenario`` on the disk engine and return its
    :class:`~ambcontact.engine.result.Result` (its final state in the disk's layout,
    :func:`~.packing.disk_layout`).

    Raises
    ------
    ambcontact.errors.Interrupted
        On Ctrl-C: a :class:`KeyboardInterrupt` whose ``partial`` is the
        result of the run so far (status ``INTERRUPTED``).
    """
    if not isinstance(scenario, Scenario):
        raise TypeError(f"simulate_disk() takes a Scenario, not {type(scenario).__name__}")
    packed = pack(scenario)
    t_out = output_times(scenario)
    core.prepare("disk")  # before the clock: a first run's compile is not the run's time
    clock = time.perf_counter()
    try:
        run = run_segments(packed, scenario, t_out, progress)
    except Interrupted as stop:
        # the run so far, as a result whose status says it was interrupted
        raise stop.carrying(collect(scenario, packed, t_out, stop.partial,
                                    time.perf_counter() - clock)) from None
    wall = time.perf_counter() - clock
    result = collect(scenario, packed, t_out, run, wall)
    log.info("%s at t = %.6g s: %d steps (%d rejected), %d contact episodes, %.3f s",
             result.status.value, result.t_final, result.stats.steps,
             result.stats.rejected_steps, len(result.episodes), wall)
    return result
