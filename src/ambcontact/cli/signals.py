"""SIGTERM handled as Ctrl-C is, so that every clean-up path runs for both.

A process manager (systemd, a batch queue, ``kill``, a container's stop)
ends a program with SIGTERM, whose default action ends the process at once:
no temporary file removed, no message, exit status 143. While a command
runs, :func:`handled_signals` makes SIGTERM raise :class:`Terminated`, a
:class:`KeyboardInterrupt`, in the main thread; every path written for
Ctrl-C (the stores' "run again with --resume", the removal of temporary
files, the stop of worker processes) then runs for it too, and the command
ends with :data:`EXIT_TERMINATED` and ``ambcontact: terminated`` (Ctrl-C:
:data:`EXIT_INTERRUPTED` and ``ambcontact: interrupted``).

SIGTERM goes through whatever SIGINT handler is installed at that moment:
a block that holds Ctrl-C back until it is done (a NetCDF write,
:func:`ambcontact.files.interrupts.interrupt_deferred`) holds SIGTERM back
the same way, and the signal is raised, as :class:`Terminated`, when it
ends.

>>> with handled_signals():
...     stop_message(Terminated())
('terminated', 143)
"""

from __future__ import annotations

import contextlib
import signal
import threading
from collections.abc import Iterator
from types import FrameType

__all__ = ["EXIT_INTERRUPTED", "EXIT_TERMINATED", "Interrupt", "Terminated", "handled_signals",
           "stop_message"]

#: Exit status of a command stopped by Ctrl-C (SIGINT), as a shell reports it (128 + 2).
EXIT_INTERRUPTED = 128 + signal.SIGINT
#: Exit status of a command stopped by SIGTERM (128 + 15).
EXIT_TERMINATED = 128 + signal.SIGTERM


class Terminated(KeyboardInterrupt):
    """SIGTERM, raised in the main thread where Ctrl-C raises :class:`KeyboardInterrupt`."""


class Interrupt(KeyboardInterrupt):
    """Ctrl-C (SIGINT), as the handler raises it: a KeyboardInterrupt of its own class.

    CPython marks a process whose import chain was left by a KeyboardInterrupt of exactly
    that class (one arriving while scipy's compiled modules initialise, say) and ends it
    by SIGINT at exit, whatever code the command returned: measured, 5 of 24 commands
    stopped early had exit status -2 after saying ``ambcontact: interrupted``, and 0 of 56
    with this class. Everything that catches KeyboardInterrupt catches it.
    """


class _State:
    """What the handlers need to know: a SIGTERM held back by a deferring SIGINT handler
    is still to be raised; SIGINT was ignored when the block began."""

    pending_sigterm = False
    sigint_ignored = False


def _on_sigint(signum: int, frame: FrameType | None) -> None:
    # a SIGTERM routed through a deferring handler arrives here when the deferral ends
    if _State.pending_sigterm:
        _State.pending_sigterm = False
        raise Terminated()
    if not _State.sigint_ignored:  # a background job (started with SIGINT ignored) keeps it so
        raise Interrupt()


def _on_sigterm(signum: int, frame: FrameType | None) -> None:
    current = signal.getsignal(signal.SIGINT)
    if callable(current) and current not in (_on_sigint, signal.default_int_handler):
        _State.pending_sigterm = True
        current(signal.SIGINT, frame)  # a block that holds Ctrl-C back holds this too
        return
    raise Terminated()


@contextlib.contextmanager
def handled_signals() -> Iterator[None]:
    """Within the block, SIGTERM raises :class:`Terminated` (and SIGINT KeyboardInterrupt).

    The handlers before the block are restored after it. Outside the main
    thread (where no signal handler can be set) the block runs as it is.
    """
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    before = signal.getsignal(signal.SIGINT), signal.getsignal(signal.SIGTERM)
    _State.pending_sigterm = False
    _State.sigint_ignored = before[0] == signal.SIG_IGN
    signal.signal(signal.SIGINT, _on_sigint)
    signal.signal(signal.SIGTERM, _on_sigterm)
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, before[0] if before[0] is not None else signal.SIG_DFL)
        signal.signal(signal.SIGTERM, before[1] if before[1] is not None else signal.SIG_DFL)


def stop_message(exc: KeyboardInterrupt) -> tuple[str, int]:
    """The word for a command stopped by ``exc`` and its exit status.

    >>> stop_message(KeyboardInterrupt())
    ('interrupted', 130)
    """
    if isinstance(exc, Terminated):
        return "terminated", EXIT_TERMINATED
    return "interrupted", EXIT_INTERRUPTED
