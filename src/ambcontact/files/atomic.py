"""Writes that finish or leave the old file as it was.

Every file is first written to a hidden temporary sibling in the same
directory (``.NAME.PID-TOKEN.tmpSUFFIX``: the suffix is kept, so writers
that choose their format by it still do), flushed to disk, and then renamed
over the target with :func:`os.replace`, which is atomic on one file system.
A write that fails (disk full, quota, I/O error, Ctrl-C) removes the
temporary file, leaves an existing file untouched and raises
:class:`WriteError` with the reason.

>>> import pathlib, tempfile
>>> path = pathlib.Path(tempfile.mkdtemp()) / "notes.txt"
>>> write_text(path, "first")
>>> with atomic_write(path) as tmp:
...     tmp.write_text("second")
6
>>> path.read_text(), sorted(p.name for p in path.parent.iterdir())
('second', ['notes.txt'])
"""

from __future__ import annotations

import contextlib
import os
import secrets
import shutil
from collections.abc import Iterator
from pathlib import Path

from ..errors import AmbContactError

__all__ = ["WriteError", "atomic_write", "reason", "write_bytes", "write_text"]


class WriteError(AmbContactError, OSError):
    """A file could not be written (disk full, quota, permission, I/O error).

    The file it was meant to replace, if any, is unchanged.
    """


def reason(exc: BaseException) -> str:
    """The short reason of an error from the operating system or a writer.

    >>> reason(OSError(28, "No space left on device"))
    'No space left on device'
    """
    if isinstance(exc, OSError) and exc.strerror:
        return exc.strerror
    return str(exc) or type(exc).__name__


def _target(path: str | os.PathLike) -> Path:
    """The file to replace: a symbolic link is followed, so the link stays a link."""
    p = Path(path)
    return Path(os.path.realpath(p)) if p.is_symlink() else p


def _temporary(final: Path) -> Path:
    return final.with_name(f".{final.stem}.{os.getpid()}-{secrets.token_hex(4)}"
                           f".tmp{final.suffix}")


def _flush(path: Path) -> None:
    """Push the written bytes to the disk, so a crash after the rename keeps them."""
    fd = os.open(path, os.O_RDONLY)
    try:
        os.fsync(fd)
    finally:
        os.close(fd)


@contextlib.contextmanager
def atomic_write(path: str | os.PathLike, what: str = "file") -> Iterator[Path]:
    """Yield a temporary path to write; on success it replaces ``path``.

    Parameters
    ----------
    path : str or path-like
        The file to write (its directory must exist).
    what : str
        How to name the file in the error message ("the results file", ...).

    Raises
    ------
    WriteError
        The block raised an :class:`OSError` (or the flush or rename
        failed); the temporary file is removed and ``path`` is unchanged.
        Other exceptions pass through, also after removing the temporary
        file.
    """
    final = _target(path)
    tmp = _temporary(final)
    try:
        yield tmp
        if final.exists():
            with contextlib.suppress(OSError):
                shutil.copymode(final, tmp)  # a replaced file keeps its permissions
        _flush(tmp)
        os.replace(tmp, final)
    except BaseException as exc:
        with contextlib.suppress(OSError):
            tmp.unlink(missing_ok=True)
        if isinstance(exc, OSError) and not isinstance(exc, AmbContactError):
            raise WriteError(f"cannot write {what} {os.fspath(path)!r}: {reason(exc)}"
                             f"{_unchanged(final)}") from exc
        raise


def _unchanged(final: Path) -> str:
    return "; the existing file is unchanged" if final.exists() else ""


def write_bytes(path: str | os.PathLike, data: bytes, what: str = "file") -> None:
    """Write ``data`` to ``path`` atomically (see :func:`atomic_write`)."""
    with atomic_write(path, what) as tmp, open(tmp, "wb") as handle:
        handle.write(data)


def write_text(path: str | os.PathLike, text: str, what: str = "file") -> None:
    """Write ``text`` (UTF-8) to ``path`` atomically (see :func:`atomic_write`)."""
    write_bytes(path, text.encode("utf-8"), what)
