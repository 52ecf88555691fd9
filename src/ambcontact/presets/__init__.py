"""Shipped parameter sets: the paper's data set (:mod:`.paper`) and whole machines
(:mod:`.machines`)."""

from .machines import MACHINES, machine, machine_run
from .paper import PAPER_CASES, paper, paper_machine

PRESETS = {"paper": paper}

__all__ = ["MACHINES", "PAPER_CASES", "PRESETS", "machine", "machine_run", "paper", "paper_machine"]
