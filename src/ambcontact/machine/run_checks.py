"""A machine's run checked before it is integrated: where it starts, and what it will cost.

``docs/design.md#input-ranges-and-run-cost``. Every field has a physical
range of its own (checked as the object is built); what the ranges cannot
see is checked here, once the machine and its run are put together:

- **Start** (:func:`check_start`): the rotor starts inside every TDB's
  clearance (or in it by no more than a rotor resting on the TDB is, its
  contact yielding under ten times its weight) and inside every AMB's air
  gap. The start is the levitated rest under gravity with ``[initial]``
  added; starting 10 mm into a 0.25 mm clearance gave a 9.7 MN "impact".
- **Cost** (:func:`run_cost`, :func:`check_run_cost`): the output samples,
  the memory their histories take, and an estimate of the steps. An
  explicit Runge-Kutta step stays stable only while ``|h lambda|`` is
  below about 3 on the real axis, so a run of ``t_end`` whose fastest time
  scale ``1 / rate`` is engaged takes about ``t_end rate / 3`` steps, and
  at least ``t_end / max_step``. The time scales are the closed loop's
  eigenvalues (modes and filters), each ring on its mount and each contact
  (the rotor's lightest mass at the plane, or the ring, on the contact's
  stiffness at a reference force). On the shipped machines' drops (in
  contact most of the time) the estimate is the steps taken to a factor of
  two; a contact-free run takes fewer. A run that would spend a large step
  limit and still not end, or need more memory than :data:`MAX_RUN_BYTES`,
  is refused before it starts, with the estimate and what sets it.

>>> from ambcontact.presets import machine
>>> from ambcontact.machine import MachineRun
>>> cost = run_cost(machine("rigid-body"), MachineRun())
>>> cost.samples, cost.fastest.what
(5093, 'tdb[0] (nde-tdb): the ring on the contact')
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import ParameterError
from ..physics import layout as ML
from .layout import StateLayout, state_layout
from .linear import closed_loop_eigenvalues
from .machine import Machine
from .run import MachineRun

#: ``|h lambda|`` below which an explicit Runge-Kutta step is stable on the real axis
#: (about 3.3 for DOP853 and DOPRI5, rounded down): a time scale ``1 / rate`` allows steps
#: up to ``STABLE_STEP / rate``.
STABLE_STEP = 3.0
#: Steps beyond which a run that would not end within its step limit is refused up front
#: (the default ``solver.max_steps``): below it, a run cut short by its limit costs little.
STEP_BUDGET = 5_000_000
#: Largest memory a run's histories may take (bytes): the samples of every state and of
#: every station's diagnostics, held twice while the results are assembled.
MAX_RUN_BYTES = 2 * 2**30
#: A contact's stiffness is taken at the force of the rotor's weight at this acceleration
#: (m/s^2, ten g): a drop's impacts and a rub load a TDB by a few times the weight.
REFERENCE_ACCELERATION = 100.0


@dataclass(frozen=True)
class TimeScale:
    """A rate (1/s) of the model, what sets it, and the fields that do."""

    rate: float
    what: str
    fields: tuple[str, ...] = ()


@dataclass(frozen=True)
class RunCost:
    """What a run will take: its output samples, the bytes of their histories, an estimate
    of its steps with its fastest time scale engaged, and that time scale."""

    samples: int
    bytes: float
    steps: float
    fastest: TimeScale


# --------------------------------------------------------------------------- start


def _base_at_start(run: MachineRun, name: str) -> complex:
    """Where TDB ``name``'s base is at ``t = 0``: moved only by a whirl stepped in then."""
    whirl = run.tdb_whirl
    if (whirl.station == name and whirl.radius > 0.0 and whirl.ramp_time == 0.0
            and whirl.ramp_start <= 0.0):
        return whirl.radius * complex(math.cos(math.radians(whirl.phase_deg)),
                                      math.sin(math.radians(whirl.phase_deg)))
    return 0j


#: What the start is, by the field that put the rotor there.
_STARTS = {"initial.rotor_position": "the start",
           "initial.tilt": "the start",
           "gravity.acceleration": "the levitated rest under gravity (AMBs without integral "
                                   "action hold the weight off-centre by the weight over "
                                   "their net stiffness)"}


def _start_field(run: MachineRun) -> tuple[str, object]:
    """The field that put the rotor where it starts: ``[initial]``, else gravity's rest."""
    initial = run.initial
    if any(initial.rotor_position):
        return "initial.rotor_position", initial.rotor_position
    if any(initial.tilt):
        return "initial.tilt", initial.tilt
    return "gravity.acceleration", run.gravity.acceleration


def resting_penetration(machine: Machine, tdb) -> float:
    """How far a start may lie past ``tdb``'s clearance (m): its contact's deflection under
    the reference force (:data:`REFERENCE_ACCELERATION` times the rotor's mass), which holds
    a rotor that rests on its TDBs, pressed in by its weight."""
    force = machine.rotor.mass * REFERENCE_ACCELERATION
    deflection = force / tdb.contact_stiffness
    return deflection if tdb.contact_law == "linear" else deflection ** (2.0 / 3.0)


def check_start(machine: Machine, run: MachineRun, layout: StateLayout,
                y0: np.ndarray) -> None:
    """Refuse a start outside a TDB's clearance or an AMB's air gap (``y0``: the whole state).

    The rotor at each TDB plane must lie within the clearance of the ring
    (where the ring starts, on its base), as the disk's ``|z - z_B| <= c_r``,
    but for the contact's deflection of a rotor resting on it
    (:func:`resting_penetration`); at each AMB actuator within the air gap.
    """
    q = y0[:layout.n_coordinates]
    rotor = machine.rotor
    field, value = _start_field(run)
    for k, tdb in enumerate(machine.tdbs):
        ring = layout.offset(f"{tdb.name}:ring")
        centre = (complex(y0[ring], y0[ring + 1]) if ring >= 0
                  else _base_at_start(run, tdb.name))
        x, y = rotor.displacement_map(tdb.position) @ q
        offset = abs(complex(x, y) - centre)
        resting = resting_penetration(machine, tdb)
        if not offset <= tdb.clearance + resting:
            raise ParameterError(field, value, _beyond(
                f"tdb[{k}] ({tdb.name})", offset, tdb.clearance, "clearance", field)
                + f", more than the {resting:.3g} m its contact yields under ten times the "
                "rotor's weight")
    for k, amb in enumerate(machine.ambs):
        offset = float(np.hypot(*(rotor.displacement_map(amb.position) @ q)))
        if not offset < amb.air_gap:
            raise ParameterError(field, value, _beyond(f"amb[{k}] ({amb.name})", offset,
                                                       amb.air_gap, "air gap", field))


def _beyond(plane: str, offset: float, limit: float, what: str, field: str) -> str:
    far = f"{offset - limit:.3g} m beyond" if math.isfinite(offset) else "infinitely far past"
    return (f"a start inside every TDB's clearance and every AMB's air gap: at {plane} "
            f"{_STARTS[field]} lies {far} its {limit:g} m {what} ({offset:.3g} m off-centre)")


# --------------------------------------------------------------------------- cost


def _lightest_mass(machine: Machine, position: float) -> float:
    """The smallest mass the rotor offers to a force at ``position`` (kg):
    ``1 / max eig(B M^-1 B^T)``."""
    rotor = machine.rotor
    b = rotor.displacement_map(position)
    flexibility = b @ np.linalg.solve(rotor.mass_matrix(), b.T)
    return 1.0 / float(np.max(np.linalg.eigvalsh(0.5 * (flexibility + flexibility.T))))


def _stiffness_at(law: str, stiffness: float, force: float) -> float:
    """A contact's stiffness ``dF/d delta`` at ``force`` (N/m): ``stiffness`` itself for the
    linear law, ``1.5 k^(2/3) F^(1/3)`` for the Hertz laws (``F = k delta^1.5``)."""
    if law == "linear":
        return stiffness
    return 1.5 * stiffness ** (2.0 / 3.0) * force ** (1.0 / 3.0)


def _contact_damping(tdb, force: float) -> float:
    """The contact's damping (N s/m) at ``force``: its own for the linear law, ``1.5 c F``
    for Hunt-Crossley's, none for Hertz's."""
    if tdb.contact_law == "linear":
        return tdb.contact_damping
    return 1.5 * tdb.contact_damping * force if tdb.contact_law == "hunt-crossley" else 0.0


def _rate(stiffness: float, damping: float, mass: float) -> float:
    """A mass on a spring and a damper: the faster of ``sqrt(k / m)`` and ``c / m`` (1/s)."""
    return max(math.sqrt(stiffness / mass), damping / mass)


def _tdb_scales(machine: Machine, k: int, force: float) -> list[TimeScale]:
    """The rates of TDB ``k``: its contact on the rotor and on the ring, the ring on its mount
    (a ball TDB's race on its ball set)."""
    tdb = machine.tdbs[k]
    where, path = f"tdb[{k}] ({tdb.name})", f"tdb[{k}]"
    contact = (f"{path}.contact_stiffness", f"{path}.contact_damping")
    stiffness = _stiffness_at(tdb.contact_law, tdb.contact_stiffness, force)
    damping = _contact_damping(tdb, force)
    scales = [TimeScale(_rate(stiffness, damping, _lightest_mass(machine, tdb.position)),
                        f"{where}: the rotor on the contact", contact)]
    if tdb.rigid:
        return scales
    if tdb.kind == "ball":
        mount = _stiffness_at("hertz", tdb.ball_set().stiffness_constant, force)
        fields: tuple[str, ...] = (f"{path}.ball_diameter", f"{path}.pitch_diameter")
    else:
        mount, fields = tdb.mount_stiffness, (f"{path}.mount_stiffness",)
    ring = (f"{path}.ring_mass",)
    return [*scales,
            TimeScale(_rate(stiffness, damping, tdb.ring_mass),
                      f"{where}: the ring on the contact", (*contact, *ring)),
            TimeScale(_rate(mount, tdb.mount_damping, tdb.ring_mass),
                      f"{where}: the ring on its mount",
                      (*fields, f"{path}.mount_damping", *ring))]


def time_scales(machine: Machine, eigenvalues: np.ndarray | None = None) -> list[TimeScale]:
    """Every rate the run's steps must resolve (1/s), fastest first.

    The closed loop's fastest eigenvalue (``|lambda|``: its modes and its
    derivative filters' poles; ``eigenvalues`` if already at hand), and per
    TDB its contact on the rotor, its ring on the contact and on its mount
    (:data:`REFERENCE_ACCELERATION` sets the contact's force).
    """
    if eigenvalues is None:
        eigenvalues = closed_loop_eigenvalues(machine)
    scales = [TimeScale(float(np.max(np.abs(eigenvalues))),
                        "the closed loop's fastest eigenvalue (the AMBs' gains and derivative "
                        "filters on the rotor's masses and stiffness)")]
    force = machine.rotor.mass * REFERENCE_ACCELERATION
    for k in range(len(machine.tdbs)):
        scales += _tdb_scales(machine, k, force)
    return sorted(scales, key=lambda s: -s.rate)


def _spin_scale(machine: Machine, run: MachineRun) -> TimeScale | None:
    """A free spin's drag law on its polar inertia: ``(c0 / e + c1 + 2 c2 Omega) / I_p``, the
    law's steepest slope up to the running speed (``c0``'s at rest); None without one."""
    spin = run.spin
    if not spin.free:  # a held speed (the disk's rotor has no polar inertia to read)
        return None
    inertia = machine.rotor.polar_inertia
    slope = (spin.drag_constant / spin.drag_smoothing + spin.drag
             + 2.0 * spin.drag_quadratic * machine.speed)
    if slope == 0.0 or inertia <= 0.0:
        return None
    return TimeScale(slope / inertia, "the spin's drag law on the rotor's polar inertia",
                     ("spin.drag_constant", "spin.drag_smoothing", "spin.drag",
                      "spin.drag_quadratic"))


def run_cost(machine: Machine, run: MachineRun, max_step: float | None = None,
             eigenvalues: np.ndarray | None = None) -> RunCost:
    """The samples, memory and steps (an estimate, module notes) of ``run`` on ``machine``.

    ``max_step``: the integrator's largest step (s), if known; the run then
    takes at least ``t_end / max_step`` steps. ``eigenvalues``: the closed
    loop's, if already at hand (:func:`time_scales`).
    """
    solver = run.solver
    samples = math.floor(solver.t_end * machine.speed / (2.0 * math.pi)
                         * solver.samples_per_revolution * (1 + 1e-12)) + 1
    layout = state_layout(machine, free_spin=run.spin.free)
    diagnostics = len(machine.ambs) * ML.N_DA + len(machine.tdbs) * ML.N_DT
    fastest = time_scales(machine, eigenvalues)[0]
    spin = _spin_scale(machine, run)
    if spin is not None and spin.rate > fastest.rate:
        fastest = spin
    steps = solver.t_end * fastest.rate / STABLE_STEP
    if max_step is not None and solver.t_end / max_step > steps:
        steps = solver.t_end / max_step
        fastest = TimeScale(1.0 / max_step, "the largest step, which resolves the running "
                            "speed and the closed loop's modes")
    return RunCost(samples=samples, bytes=2.0 * samples * (layout.size + diagnostics) * 8.0,
                   steps=steps, fastest=fastest)


def check_run_cost(machine: Machine, run: MachineRun, max_step: float | None = None,
                   eigenvalues: np.ndarray | None = None) -> None:
    """Refuse a run whose memory or steps (:func:`run_cost`) are out of proportion.

    Out of proportion: histories beyond :data:`MAX_RUN_BYTES`, or more steps
    than ``solver.max_steps`` allows when they are more than
    :data:`STEP_BUDGET` too (a run that would spend a large step limit and
    still not end). The error names ``solver.t_end`` (what makes the run that
    long) with the estimate, and what sets it.
    """
    cost = run_cost(machine, run, max_step, eigenvalues)
    t_end = run.solver.t_end
    if cost.bytes > MAX_RUN_BYTES:
        raise ParameterError(
            "solver.t_end", t_end,
            f"short enough for the run's histories to fit in {MAX_RUN_BYTES / 2**30:g} GiB "
            f"(this run would keep {cost.samples:,} samples of every state, about "
            f"{cost.bytes / 2**30:.3g} GiB: lower solver.samples_per_revolution or t_end)")
    # a run cut short on purpose by a small step limit costs little: let it stop there
    if cost.steps > run.solver.max_steps and cost.steps > STEP_BUDGET:
        scale = cost.fastest
        fields = f" (set by {', '.join(scale.fields)})" if scale.fields else ""
        raise ParameterError(
            "solver.t_end", t_end,
            f"short enough for solver.max_steps = {run.solver.max_steps:,}: the run would "
            f"take about {cost.steps:.3g} steps, as its fastest time scale, "
            f"{1.0 / scale.rate:.3g} s, is {scale.what}{fields}; shorten the run, raise "
            "solver.max_steps, or soften what is that fast")
