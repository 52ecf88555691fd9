"""numba's on-disk cache follows every kernel source, not only the file of each function.

The failure this guards against: after an edit of ``physics/friction.py``
the integrator's cached machine code (keyed by ``engine/integrator.py``
alone) was loaded, and the new friction law silently ignored.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from ambcontact import _numba_cache
from ambcontact.engine import integrator
from ambcontact.physics import friction

PACKAGE = Path(_numba_cache.__file__).resolve().parent


def test_every_module_that_compiles_with_numba_is_a_kernel_file():
    compiles = ("@njit", "@jit", "@overload", "@intrinsic", "@cfunc", "= njit(")
    users = {p.resolve() for p in PACKAGE.rglob("*.py")
             if any(word in p.read_text() for word in compiles)}
    users.discard(Path(_numba_cache.__file__).resolve())
    assert users <= set(_numba_cache.KERNEL_FILES)


def test_kernels_use_the_stamping_locator():
    for dispatcher in (friction.friction_force, integrator.march):
        locator = dispatcher._cache._impl._locator
        assert getattr(locator, "ambcontact_kernel_locator", False), type(locator).__name__
        assert locator.get_source_stamp()[1] == _numba_cache.kernel_sources_hash()


#: The Fig 1 disk pressed 1 % of its clearance into its TDB: the tangential acceleration
#: (the friction's, the only force along y there), from the one-plane evaluation's own
#: cached kernel (``physics/one_plane.py``), which calls the friction law in
#: ``physics/friction.py``.
_RUB = """
from ambcontact import presets
from ambcontact.engine import integration
from ambcontact.machine.disk_scenario import disk_machine
from ambcontact.machine.packing import pack_machine
machine, run = disk_machine(presets.paper("fig1"))
packed = pack_machine(machine, run)
y = packed.y0.copy()
y[packed.layout.offset("q")] = 1.01 * machine.tdbs[0].clearance
dydt, _ = integration.evaluate_fixed(0.0, y, packed.model(), machine.speed, packed.n_contacts)
print(dydt[packed.layout.offset("dq") + 1])
"""


def _friction_acceleration(src: Path) -> float:
    env = {k: v for k, v in os.environ.items() if k != "NUMBA_CACHE_DIR"}
    env["PYTHONPATH"] = str(src)
    done = subprocess.run([sys.executable, "-c", _RUB], capture_output=True, text=True,
                          env=env, cwd=src, timeout=600)
    assert done.returncode == 0, done.stderr[-2000:]
    return float(done.stdout.split()[-1])


def test_an_edited_kernel_is_recompiled(tmp_path):
    """Double the friction force in a copy of the package: the next run must see it.

    Reference: the same evaluation before the edit, in the same copy. The
    copy takes the package's cache along (its files' times kept), so that
    run loads what the earlier tests compiled rather than compile it again
    (or fills the cache itself, run alone): either way the copy holds the
    kernels compiled before the edit. The kernel is the right-hand side's
    (a few seconds to compile), not the integrator's: every kernel carries
    the same stamp of every kernel source (the test above), so one kernel
    file's cache following an edit of another is the whole check. Doubling
    mu doubles the friction's acceleration.
    """
    copy = tmp_path / "src"
    shutil.copytree(PACKAGE, copy / "ambcontact")
    before = _friction_acceleration(copy)
    law = copy / "ambcontact" / "physics" / "friction.py"
    text = law.read_text()
    old = "return -mu * normal * slip"
    assert old in text
    law.write_text(text.replace(old, "return -2.0 * mu * normal * slip"))
    after = _friction_acceleration(copy)
    assert before != 0.0 and after == pytest.approx(2.0 * before, rel=1e-6)
