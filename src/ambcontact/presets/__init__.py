"""Shipped parameter sets. The paper's data set first (:mod:`.paper`)."""

from .paper import PAPER_CASES, paper

PRESETS = {"paper": paper}

__all__ = ["PAPER_CASES", "PRESETS", "paper"]
