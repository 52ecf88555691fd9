"""Typed exceptions of ambcontact.

Every error a user can cause by bad input is a :class:`ParameterError`: it
names the field, the value received and what is allowed, so that the
command line can print it as one line and exit with code 2.
"""

from __future__ import annotations


class AmbContactError(Exception):
    """Base class of every error raised on purpose by ambcontact."""


class ParameterError(AmbContactError, ValueError):
    """A parameter is out of range, of the wrong type, or inconsistent.

    Parameters
    ----------
    field : str
        Dotted path of the offending field, e.g. ``"tdb.mount_stiffness"``.
    value : object
        The value that was received.
    allowed : str
        What is allowed, or how to fix it.

    Examples
    --------
    >>> err = ParameterError("rotor.mass", -1.0, "a finite number > 0 (kg)")
    >>> str(err)
    'rotor.mass = -1.0: must be a finite number > 0 (kg)'
    """

    def __init__(self, field: str, value: object, allowed: str):
        self.field = field
        self.value = value
        self.allowed = allowed
        super().__init__(f"{field} = {value!r}: must be {allowed}")


class SimulationError(AmbContactError, RuntimeError):
    """A simulation could not be carried out (not raised for solver failures,
    which end with a :class:`~ambcontact.engine.result.Status` instead)."""
