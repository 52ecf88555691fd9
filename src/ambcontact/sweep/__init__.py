"""Parameter studies: many cases on all cores or a Dask cluster, kept on disk as they finish.

The base is a scenario of the disk, or a whole machine (:class:`MachineCase`,
:mod:`.machines`) varied by the machine file's own paths.

>>> from ambcontact import presets
>>> from ambcontact.sweep import Grid, InProcess, Study, run_study
>>> study = Study("kicks", presets.paper("fig1").with_solver(t_end=0.05),
...               Grid({"kick.speed": [0.0, 0.3]}))
>>> ds = run_study(study, executor=InProcess()).dataset
>>> (ds["contact_episodes"] > 0).values.tolist()  # the kick touches, rest does not
[False, True]
"""

from .executors import DaskCluster, ExecutorError, InProcess, LocalProcesses, make_executor
from .limits import LimitError, Limits
from .machine_parameters import with_machine_parameters
from .machines import MachineCase, load_machine_case
from .outcomes import OUTCOMES, case_outcomes
from .parameters import DERIVED, with_parameters
from .spaces import CaseList, Grid, RandomSample, space_from_dict
from .store import StoreError, StudyStore
from .study import Study, StudyRun, run_study

__all__ = ["DERIVED", "OUTCOMES", "CaseList", "DaskCluster", "ExecutorError", "Grid",
           "InProcess", "LimitError", "Limits", "LocalProcesses", "MachineCase", "RandomSample",
           "StoreError", "Study", "StudyRun", "StudyStore", "case_outcomes",
           "load_machine_case", "make_executor", "run_study", "space_from_dict",
           "with_machine_parameters", "with_parameters"]
