"""The command line: a thin layer over the public API.

Modules
-------
commands
    ``ambcontact`` and its commands (simulate, preset, plot, report, theory, paper).
options
    Option parsing the commands share.
signals
    SIGTERM handled as Ctrl-C is (exit codes 143 and 130).
sweep
    ``ambcontact sweep``.
supervise
    ``ambcontact supervise``.
modes
    ``ambcontact modes``.
machine_simulate
    ``ambcontact simulate MACHINE.toml`` (a whole machine, summarised per TDB plane).
drop
    ``ambcontact drop``.
coastdown
    ``ambcontact coastdown``.

The console script's :func:`main` lives here, and this module imports nearly
nothing: each command's modules load when it runs (``docs/design.md#architecture``).
"""

from __future__ import annotations

import sys
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from collections.abc import Sequence

#: The exit code of a command stopped by Ctrl-C (as :mod:`.commands` says).
_EXIT_INTERRUPTED = 130


def main(argv: Sequence[str] | None = None) -> int:
    """The ``ambcontact`` console script: :func:`.commands.main`, imported only now.

    This module imports nearly nothing, so that a Ctrl-C while the command's
    modules load (numpy, the compiled engine) ends in one line,
    ``ambcontact: interrupted``, and exit code 130, not a traceback.
    """
    try:
        from .commands import main as run
    except KeyboardInterrupt:
        print("ambcontact: interrupted", file=sys.stderr)
        return _EXIT_INTERRUPTED
    except ImportError as err:
        # Ctrl-C while an extension module initialised comes out as its ImportError
        if not isinstance(err.__cause__ or err.__context__, KeyboardInterrupt):
            raise
        print("ambcontact: interrupted", file=sys.stderr)
        return _EXIT_INTERRUPTED
    return run(argv)


__all__ = ["main"]
