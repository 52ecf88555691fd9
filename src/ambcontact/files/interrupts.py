"""Keep Ctrl-C out of file writes.

>>> with interrupt_deferred():
...     pass
"""

from __future__ import annotations

import contextlib
import signal
import threading


@contextlib.contextmanager
def interrupt_deferred():
    """Hold back Ctrl-C until the block is done, then raise it.

    A KeyboardInterrupt inside the NetCDF writer can leave its file lock
    taken, and the clean-up then waits on that lock for ever; the write of
    one small batch is short, so the interrupt waits for it instead.
    """
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    received: list[int] = []
    previous = signal.signal(signal.SIGINT, lambda signum, frame: received.append(signum))
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)
        if received and callable(previous):
            previous(signal.SIGINT, None)
