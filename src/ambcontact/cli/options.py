"""Option handling the commands share: which options were given, and the AMB model chosen."""

from __future__ import annotations

import sys

from ..engine.model import LinearAMB, NonlinearAMB


def given(**values):
    """Only the options the user gave (those not None).

    >>> given(speed=900.0, unbalance_force=None)
    {'speed': 900.0}
    """
    return {k: v for k, v in values.items() if v is not None}


def amb_of(kind: str | None, current: LinearAMB | NonlinearAMB) -> LinearAMB | NonlinearAMB:
    """The AMB of model ``kind`` (``"linear"`` or ``"nonlinear"``), with ``current``'s wn and xi.

    ``current`` itself when ``kind`` is None or already its model.

    >>> amb_of("nonlinear", LinearAMB()).kind
    'nonlinear'
    """
    if kind is None or kind == current.kind:
        return current
    cls = LinearAMB if kind == "linear" else NonlinearAMB
    return cls(natural_frequency=current.natural_frequency,
               damping_ratio=current.damping_ratio)


def progress_bar(quiet: bool, total: float = 1.0, desc: str = "simulating"):
    """A tqdm bar on stderr for the fraction of a run done; off with ``quiet`` or off a terminal.

    >>> progress_bar(True).disable
    True
    """
    from tqdm import tqdm

    return tqdm(total=total, desc=desc, disable=True if quiet else None, unit="run",
                bar_format="{l_bar}{bar}| {n:.0%} [{elapsed}<{remaining}]", file=sys.stderr,
                leave=False)


def fraction_ticker(bar):
    """A ``progress(fraction)`` callback that moves ``bar``, or None when the bar is off."""
    if bar.disable:
        return None

    def tick(fraction: float) -> None:
        bar.n = fraction
        bar.refresh()

    return tick
