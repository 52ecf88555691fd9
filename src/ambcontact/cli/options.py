"""Option handling the commands share: which options were given, and the AMB model chosen."""

from __future__ import annotations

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
