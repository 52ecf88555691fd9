"""Shared fixtures: paper cases simulated once per test session."""

from __future__ import annotations

import functools

import matplotlib
import pytest

from ambcontact import presets, simulate

matplotlib.use("Agg")


@functools.cache
def paper_result(case: str):
    """The shipped preset's run of one paper case (cached across tests)."""
    return simulate(presets.paper(case))


@pytest.fixture(scope="session")
def paper():
    return paper_result
