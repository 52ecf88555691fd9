"""The built-in studies: recovery maps, basins of attraction, bi-stability.

Each function returns a :class:`~ambcontact.sweep.study.Study` on the
paper preset (or a given base), with axes the caller may override.

* :func:`amb_recovery` - synchronous AMB force amplitude x phase, from the
  persistent rub of Fig. 4 (force ramped in over 0.1 s from 0.1 s, as in
  Figs 5-6); outcome: recovered or not, time to recover, peak force.
* :func:`tdb_recovery` - TDB whirl radius x phase, same start (Fig. 8).
* :func:`basin` - initial kick speed x direction with no action: which
  starts end in persistent rub.
* :func:`bistability` - speed x unbalance, each point run from two starts:
  on the contact-free orbit of Eq. (4) and from the centre with the Fig. 1
  kick; the two outcomes tell contact-free, bi-stable and rub-only apart.

Phases are measured from the key mark, 0 to 360 deg on the recovery maps
(so that the region round 180 deg, opposite the paper's unbalance at phase
0, is in one piece); kick directions from +x (where the key mark, and the
paper's unbalance force, point at ``t = 0``).

>>> study = amb_recovery(amplitudes=[0.0, 300.0], phases=[180.0])
>>> study.n_cases, study.space.dims
(2, ('amb_force.amplitude', 'amb_force.phase_deg'))
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from ..engine.model import InitialState, LinearAMB, Scenario
from ..errors import ParameterError
from ..presets import paper
from ..theory.orbit import contact_free_orbit
from .parameters import with_parameters
from .spaces import Grid
from .study import Study

#: Simulated time of each case of the recovery and basin maps (s).
T_END = 0.4
#: The two starts of the bi-stability study.
STARTS = ("orbit", "kick")
#: Fraction of the clearance the orbit start is held inside when Eq. (4) lies outside it.
ORBIT_START_LIMIT = 0.95


def _axis(values: Any, default: np.ndarray) -> np.ndarray:
    return default if values is None else np.asarray(values, dtype=float)


def full_circle(n: int, start: float = -180.0) -> np.ndarray:
    """``n`` angles from ``start`` (inclusive) round to ``start + 360`` deg (exclusive)."""
    return np.linspace(start, start + 360.0, n, endpoint=False)


def amb_recovery(amplitudes=None, phases=None, base: Scenario | None = None,
                 n: int = 32) -> Study:
    """AMB force recovery map (defaults: 0-600 N x a full circle of phases, ``n`` each)."""
    base = paper("fig5").with_solver(t_end=T_END) if base is None else base
    grid = Grid({"amb_force.amplitude": _axis(amplitudes, np.linspace(0.0, 600.0, n)),
                 "amb_force.phase_deg": _axis(phases, full_circle(n, 0.0))})
    return Study("recovery-amb", base, grid, attrs={"action": "synchronous AMB force"})


def tdb_recovery(radii=None, phases=None, base: Scenario | None = None, n: int = 32) -> Study:
    """TDB whirl recovery map (defaults: 0-0.2 mm x a full circle of phases)."""
    base = paper("fig8").with_solver(t_end=T_END) if base is None else base
    grid = Grid({"tdb_whirl.radius": _axis(radii, np.linspace(0.0, 0.2e-3, n)),
                 "tdb_whirl.phase_deg": _axis(phases, full_circle(n, 0.0))})
    return Study("recovery-tdb", base, grid, attrs={"action": "synchronous TDB whirl"})


def basin(kick_speeds=None, directions=None, base: Scenario | None = None,
          n: int = 32) -> Study:
    """Basin of the persistent rub over the initial kick (defaults: 0-0.6 m/s x a full circle)."""
    base = paper("fig4").with_solver(t_end=T_END) if base is None else base
    grid = Grid({"kick.speed": _axis(kick_speeds, np.linspace(0.0, 0.6, n)),
                 "kick.direction_deg": _axis(directions, full_circle(n))})
    return Study("basin", base, grid)


def bistability_case(base: Scenario, values: Mapping[str, Any]) -> Scenario:
    """One case of :func:`bistability`: speed and unbalance set, then the start.

    ``start = "orbit"`` begins on the contact-free orbit of Eq. (4) (held
    at :data:`ORBIT_START_LIMIT` of the clearance when it lies outside);
    ``start = "kick"`` begins at the centre with the base's kick.
    """
    values = dict(values)
    start = values.pop("start", "kick")
    if start not in STARTS:
        raise ParameterError("start", start, "one of " + ", ".join(STARTS))
    case = with_parameters(base, values)
    if start == "kick":
        return case
    z = contact_free_orbit(case.system)    # at t = 0 the key mark's frame is the fixed one
    limit = ORBIT_START_LIMIT * case.system.tdb.clearance
    if abs(z) > limit:
        z *= limit / abs(z)
    v = 1j * case.system.rotor.speed * z
    return case.replace(initial=InitialState(rotor_position=(z.real, z.imag),
                                             rotor_velocity=(v.real, v.imag)))


def bistability(speeds=None, unbalances=None, base: Scenario | None = None, n: int = 24,
                t_end: float = 0.5) -> Study:
    """Speed x unbalance x start (defaults: 600-1400 rad/s x 50-1500 N, linear AMB)."""
    if base is None:
        base = paper("fig1").with_solver(t_end=t_end)
    if not isinstance(base.system.amb, LinearAMB):
        raise ParameterError("base.system.amb", type(base.system.amb).__name__,
                             "the linearised AMB (the closed-form regions assume it)")
    grid = Grid({"rotor.speed": _axis(speeds, np.linspace(600.0, 1400.0, n)),
                 "rotor.unbalance_force": _axis(unbalances, np.linspace(50.0, 1500.0, n)),
                 "start": np.array(STARTS)})
    return Study("bistability", base, grid, builder=bistability_case)


#: Built-in studies by command-line name.
BUILTIN = {"recovery": amb_recovery, "tdb-recovery": tdb_recovery, "basin": basin,
           "bistability": bistability}
