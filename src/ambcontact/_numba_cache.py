"""numba's on-disk cache for this package, keyed on the sources of every compiled kernel.

numba keys a cached function by the file that defines it, and only that
file. The integrator inlines kernels from ``physics/`` and reads the
constants of ``physics/layout.py``: after an edit there (a ``git pull``,
or a developer's change), the integrator's old machine code would be
loaded and the new physics silently ignored. Here every compiled function
of the package is stamped with a hash of all of :data:`KERNEL_FILES`, so
a change to any one of them recompiles them all.

:func:`install` adds the stamping locators in front of numba's own; it
runs when :mod:`ambcontact.physics` is imported, before any kernel is
decorated. It keeps numba's choice of directory (``NUMBA_CACHE_DIR``,
else ``__pycache__`` beside the source, else the user-wide cache) and
affects no function outside this package.

>>> install() is None  # idempotent
True
>>> len(kernel_sources_hash())
64
"""

from __future__ import annotations

import hashlib
from pathlib import Path

from numba.core import caching

PACKAGE = Path(__file__).resolve().parent
#: The sources compiled into the engine's kernels (``tests/system/test_numba_cache.py``
#: checks that every module using numba is among them).
KERNEL_FILES = (*sorted((PACKAGE / "physics").glob("*.py")), PACKAGE / "engine" / "integrator.py")


def kernel_sources_hash() -> str:
    """SHA-256 over the names and contents of :data:`KERNEL_FILES`."""
    digest = hashlib.sha256()
    for path in KERNEL_FILES:
        digest.update(path.relative_to(PACKAGE).as_posix().encode())
        digest.update(path.read_bytes())
    return digest.hexdigest()


def _is_kernel_file(py_file: str) -> bool:
    try:
        return Path(py_file).resolve() in KERNEL_FILES
    except OSError:
        return False


def _stamped(base: type) -> type:
    """``base`` (one of numba's locators), its source stamp extended by the kernels' hash."""
    stamp = kernel_sources_hash()

    class KernelSourcesLocator(base):
        ambcontact_kernel_locator = True

        def get_source_stamp(self):
            return (base.get_source_stamp(self), stamp)

        @classmethod
        def from_function(cls, py_func, py_file):
            if not _is_kernel_file(py_file):
                return None
            return super().from_function(py_func, py_file)

    KernelSourcesLocator.__name__ = KernelSourcesLocator.__qualname__ = (
        f"KernelSources{base.__name__}")
    return KernelSourcesLocator


def install() -> None:
    """Put the stamping locators first in numba's list (once per process)."""
    locators = caching.CacheImpl._locator_classes
    if any(getattr(c, "ambcontact_kernel_locator", False) for c in locators):
        return
    locators[:0] = [_stamped(base) for base in (caching.UserProvidedCacheLocator,
                                                 caching.InTreeCacheLocator,
                                                 caching.UserWideCacheLocator)]
