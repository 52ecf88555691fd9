"""Machine studies: a machine file's machine and run as a study's base, and the run of a case.

A study whose ``[base]`` names a machine file (``file = "machine.toml"``,
:func:`ambcontact.files.machine_file.is_machine_file`) varies a whole
machine: its base is a :class:`MachineCase` (the
:class:`~ambcontact.machine.Machine` and its
:class:`~ambcontact.machine.MachineRun`), its parameters are the machine
file's own paths (:mod:`.machine_parameters`), each case runs with
:func:`~ambcontact.machine.simulate_machine` (:func:`run_machine_case`) and
keeps the outcomes of every TDB plane (:mod:`.machine_outcomes`). Cases
whose AMB force or TDB whirl starts after ``t = 0`` share the run up to
that moment: each process keeps the last few checkpoints of their
histories and continues every case from its own
(:mod:`ambcontact.machine.checkpoint`: the same outcomes to the bit).

>>> from ambcontact.presets import machine
>>> from ambcontact.files.machine_file import default_run
>>> base = MachineCase(machine("rigid-body"), default_run(machine("rigid-body")))
>>> base.with_solver(t_end=0.05).run.solver.t_end, base.to_dict()["tdb"][1]["name"]
(0.05, 'de-tdb')
"""

from __future__ import annotations

import functools
import os
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ..errors import ParameterError
from ..files.machine_file import (
    RUN_TABLES,
    MachineFileError,
    machine_from_dict,
    machine_to_dict,
    run_from_dict,
)
from ..files.tables import parse_toml, read_text, to_table
from ..machine import Machine, MachineRun, simulate_machine
from ..machine.checkpoint import MachineCheckpoint, history_of
from ..machine.transient import checkpoint
from .machine_outcomes import machine_case_outcomes
from .outcomes import ExtraOutcomes, with_extra

#: Tables of a machine file that ``[base]`` of a study may override (station arrays excepted).
BASE_TABLES = ("machine", "rotor", *RUN_TABLES)
#: What each case of a machine study runs: a run as ``ambcontact simulate`` (or ``drop``)
#: does, or a whole coast-down (:mod:`.coastdowns`).
COMMANDS = ("simulate", "coastdown")
#: Simulated time of the warm-up run that loads the compiled machine core (s).
WARM_UP_T_END = 1e-3


@dataclass(frozen=True, eq=False)
class MachineCase:
    """A machine and its run: the base of a machine study, and each of its cases.

    Parameters
    ----------
    machine : Machine
    run : MachineRun
        Checked against the machine (:meth:`~ambcontact.machine.MachineRun.check_against`).
    """

    machine: Machine
    run: MachineRun
    command: str = "simulate"

    def __post_init__(self) -> None:
        if not isinstance(self.machine, Machine):
            raise ParameterError("machine", type(self.machine).__name__, "a Machine")
        if not isinstance(self.run, MachineRun):
            raise ParameterError("run", type(self.run).__name__, "a MachineRun")
        if self.command not in COMMANDS:
            raise ParameterError("base.command", self.command, " or ".join(
                f'"{c}"' for c in COMMANDS) + " (what each case runs)")
        self.run.check_against(self.machine)
        if self.command == "coastdown":
            from ..coastdown.scheme import check_coast_down

            check_coast_down(self.machine, self.run)
            check_failure_within(self.run, self.run.coastdown.t_end)
        else:
            check_failure_within(self.run)

    def to_dict(self) -> dict[str, Any]:
        """Every table of the machine file (the machine's, then the run's), as plain values."""
        tables = machine_to_dict(self.machine)
        tables.update({name: to_table(getattr(self.run, name)) for name in RUN_TABLES})
        return tables

    def with_solver(self, **changes: Any) -> MachineCase:
        """The same case with some solver settings changed (validated)."""
        return MachineCase(self.machine, self.run.replace(solver=self.run.solver.replace(
            **changes)), self.command)

    @property
    def tdb_names(self) -> tuple[str, ...]:
        """Names of the TDB planes, in the machine file's order."""
        return tuple(t.name for t in self.machine.tdbs)


def check_failure_within(run: MachineRun, t_end: float | None = None) -> None:
    """Refuse a failure at or after the end of the run (``t_end``, the solver's by default):
    it is no drop.

    The same rule as ``ambcontact drop --fail-at``; in a study, a case whose
    ``failure.time`` is past its ``t_end`` is then ``invalid``, not a
    ``success`` that never dropped.
    """
    failure = run.failure
    t_end = run.solver.t_end if t_end is None else t_end
    if failure.active and failure.time >= t_end:
        raise ParameterError("failure.time", failure.time,
                             f"before the end of the run, t_end = {t_end:g} s (a failure at "
                             "or after it is no drop)")


def case_from_dict(tables: Mapping[str, Any], command: str = "simulate") -> MachineCase:
    """The case the tables of a machine file describe (errors name the key's path)."""
    return MachineCase(machine_from_dict(tables), run_from_dict(tables), command)


def _override(tables: dict[str, Any], overrides: Mapping[str, Any]) -> None:
    for section, fields in overrides.items():
        if section not in BASE_TABLES:
            raise ParameterError(f"base.{section}", fields,
                                 "a table of the machine file among " + ", ".join(BASE_TABLES)
                                 + " (vary a station with a parameter such as "
                                 "'tdb[0].clearance')")
        if not isinstance(fields, Mapping):
            raise ParameterError(f"base.{section}", fields, f"a table of [{section}] keys")
        tables.setdefault(section, {}).update(fields)


def load_machine_case(path: str | os.PathLike,
                      overrides: Mapping[str, Any] | None = None,
                      command: str = "simulate") -> MachineCase:
    """Read a machine file as a study's base, its tables updated by ``overrides``.

    Parameters
    ----------
    path : path
        The machine file.
    overrides : mapping, optional
        Table name to keys that replace the file's (``{"solver": {"t_end":
        0.1}}``): the tables :data:`BASE_TABLES`.

    Raises
    ------
    MachineFileError
        If the file cannot be read or is not TOML.
    ParameterError
        For a wrong key or value, named by its path.
    """
    p = Path(path)
    tables = parse_toml(read_text(p, MachineFileError, "machine"), str(p), MachineFileError)
    _override(tables, overrides or {})
    return case_from_dict(tables, command)


def run_machine_case(case: MachineCase, values: Mapping[str, Any], *,
                     extra: ExtraOutcomes | None = None) -> dict[str, Any]:
    """The outcomes of one case of a machine study (the study's runner), with the study's
    ``extra`` outcomes of its :class:`~ambcontact.machine.MachineResult` if given.

    ``values`` (the case's parameters) are already in ``case``; a run that
    fails ends with its status, as the disk's do.
    """
    result = simulate_machine(case.machine, case.run, start=_start_for(case.machine, case.run))
    return with_extra(machine_case_outcomes(result), extra, result)


def _start_for(machine: Machine, run: MachineRun) -> MachineCheckpoint | None:
    """The checkpoint of ``run``'s history, computed once a process for the last few."""
    history = history_of(run)
    if history is None:
        return None
    try:
        return _shared_checkpoint(machine, history)
    except TypeError:      # a machine that holds arrays cannot be a cache key: run it whole
        return None


@functools.lru_cache(maxsize=8)
def _shared_checkpoint(machine: Machine, history: MachineRun) -> MachineCheckpoint:
    return checkpoint(machine, history)


_warm = False


def warm_up_machine(case: MachineCase) -> None:
    """Load the compiled machine core (numba's disk cache) with a short run of ``case``.

    Run once per process; local workers forked afterwards inherit it. A
    base that cannot run (e.g. gains that do not levitate it) is skipped:
    its cases say why.
    """
    global _warm
    if _warm:
        return
    _warm = True
    try:
        short = case.run.replace(solver=case.run.solver.replace(t_end=WARM_UP_T_END))
        simulate_machine(case.machine, short)
    except Exception:  # the cases themselves report what is wrong
        _warm = False
