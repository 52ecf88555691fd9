"""
Parameter studies, locally and on Dask
======================================

:mod:`ambcontact.sweep` runs many variants of one scenario and gathers
their outcomes in a labelled :class:`xarray.Dataset`: one variable per
outcome, the parameters as coordinates. The same study runs in this
process (:class:`~ambcontact.sweep.executors.InProcess`), on local worker
processes (:class:`~ambcontact.sweep.executors.LocalProcesses`) or on a
Dask cluster (:class:`~ambcontact.sweep.executors.DaskCluster`), and gives
the same dataset on each.

Here: a small AMB-force recovery map, 4 amplitudes x 4 phases, each case
the Fig. 5 set-up (persistent rub of Fig. 4, then the synchronous AMB force
ramped in over 0.1 s from t = 0.1 s) cut short at 0.25 s. Phases are
measured from the key mark, where the paper's unbalance sits. The command line's ``ambcontact sweep
recovery`` runs the full-size version of this map.

.. note::

   The blocks that run studies sit under ``if __name__ == "__main__":``.
   Dask starts its workers as fresh Python processes that import the main
   script again; when this tutorial runs as a script, the guard keeps them
   from running the study themselves. In a notebook, or while this page is
   built, the guard is always true.
"""

# %%
# The study
# ---------
# A :class:`~ambcontact.sweep.study.Study` is a name, a base scenario and a
# space of cases. A :class:`~ambcontact.sweep.spaces.Grid` varies scenario
# fields by their ``section.field`` names, as in scenario files.

import numpy as np

from ambcontact import presets
from ambcontact.sweep import OUTCOMES, Grid, InProcess, LocalProcesses, Study, run_study

base = presets.paper("fig5").with_solver(t_end=0.25)
grid = Grid({"amb_force.amplitude": np.linspace(0.0, 450.0, 4),
             "amb_force.phase_deg": [0.0, 90.0, 180.0, 270.0]})
study = Study("recovery-4x4", base, grid, attrs={"action": "synchronous AMB force"})
if __name__ == "__main__":
    print(study.n_cases, "cases over", grid.dims)

# %%
# Run it here, in this process
# ----------------------------
# :func:`~ambcontact.sweep.study.run_study` splits the cases into batches,
# runs them on the executor and assembles the dataset.

if __name__ == "__main__":  # see the note above
    run = run_study(study, executor=InProcess())
    ds = run.dataset
    print(run.summary()["status"], f"{run.computed_cases} cases computed")
    print(ds["recovered"].to_pandas())

# %%
# Every case has the same outcome variables
# (:data:`~ambcontact.sweep.outcomes.OUTCOMES`), e.g. the time to recover
# after the action starts (NaN where the rotor did not recover):

if __name__ == "__main__":
    print(list(OUTCOMES)[:8], "...")
    print((ds["time_to_recover_s"] * 1e3).round(1).to_pandas())

# %%
# On two local processes, with a store
# ------------------------------------
# With ``store=DIR`` every finished batch is written to disk as it
# arrives; the same call with ``resume=True`` computes only what is
# missing (here: nothing), and gives the same dataset.

import tempfile
from pathlib import Path

if __name__ == "__main__":  # see the note above
    with tempfile.TemporaryDirectory() as folder:
        store = Path(folder) / "store"
        local = run_study(study, executor=LocalProcesses(2), store=str(store))
        again = run_study(study, executor=LocalProcesses(2), store=str(store), resume=True)
    print(f"{local.workers} workers: {local.computed_cases} computed; "
          f"resumed: {again.computed_cases} computed, {again.reused_cases} read back")
    print("same dataset as in-process:", local.dataset.identical(ds),
          "| after resume:", again.dataset.identical(ds))

# %%
# On a Dask cluster
# -----------------
# Any Dask ``distributed`` cluster will do; the workers must have the same
# ambcontact installed. Here a local one on the loopback interface: two
# worker processes of one thread each. Pass its client to
# :class:`~ambcontact.sweep.executors.DaskCluster` (or an address such as
# ``"tcp://HOST:8786"`` of a running ``dask scheduler``).

from distributed import Client, LocalCluster

from ambcontact.sweep import DaskCluster

if __name__ == "__main__":  # see the note above
    cluster = LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                           host="127.0.0.1", dashboard_address=None)
    executor = DaskCluster(client=Client(cluster))
    try:
        on_dask = run_study(study, executor=executor)
    finally:
        executor.close()  # closes the client
        cluster.close()
    print(f"{on_dask.executor}, {on_dask.workers} workers: {on_dask.computed_cases} cases")
    print("same dataset as in-process:", on_dask.dataset.identical(ds))

# %%
# The map against the closed form
# -------------------------------
# :func:`ambcontact.report.sweep_figures.recovery_figure` draws the outcome
# of every case with the closed-form recovery boundary (hardware and paper
# forms) over it, the time to recover and the peak contact force during
# recovery. On a 4 x 4 grid with runs this short the picture is coarse;
# ``ambcontact sweep recovery`` draws the same at 32 x 32.

from ambcontact.report import sweep_figures

if __name__ == "__main__":
    fig_map = sweep_figures.recovery_figure(ds)
