"""The energy audit of a machine's run: what is stored, what was dissipated, what was put in.

At every sample (``docs/design.md#energy-audit``):

- **kinetic**: the rotor's ``q'^T M q' / 2``, its spin ``I_p Omega^2 / 2``
  (a free spin only; a held speed's is constant), each ring's ``m v^2 / 2``
  and each race's ``J omega_r^2 / 2``;
- **potential**: gravity's ``-F_g . q``;
- **strain**: a flexible rotor's ``q^T K q / 2``, each contact's elastic
  energy (``k delta^2 / 2``, or ``k delta^2.5 / 2.5`` for the Hertz laws),
  each bushing mount's
  ``k_b |z_B - z_base|^2 / 2`` and each ball set's ``sum_j K_n d_j^2.5 / 2.5``;
- **dissipated**: each TDB's friction heat (with a race's drag), the
  contacts' and mounts' damping, the spin's drag;
- **work**: of the AMBs (their synchronous force too), of the drive (or of
  what holds a held speed against the friction), of the unbalances, and of
  each cage turning its loaded ball set (whose support varies with the
  balls' positions), and of a base shock's inertial forces.

The residual ``(kinetic + potential + strain)(t) - (...)(0) + dissipated -
work`` is zero for the exact solution; the dissipations and works are
states of the run, integrated with it, so the residual measures the
integration's error. A TDB whirl moves the housing, whose work is not
audited: ``complete`` is then False.

Examples
--------
>>> from ambcontact.presets import machine
>>> from ambcontact.machine import MachineRun, simulate_machine
>>> from ambcontact.engine.model import Solver
>>> run = MachineRun(solver=Solver(t_end=0.05, frame="fixed"))
>>> audit = energy_audit(simulate_machine(machine("rigid-body"), run))
>>> audit.complete, bool(audit.relative_residual < 1e-7)
(True, True)
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .ball_bearing import ball_angles
from .layout import AUDIT
from .packing import gravity_force
from .transient import MachineResult


@dataclass(frozen=True, eq=False)
class EnergyAudit:
    """The terms of the energy balance at each sample (J) and its residual."""

    t: np.ndarray
    kinetic: np.ndarray
    potential: np.ndarray
    strain: np.ndarray
    dissipated: np.ndarray
    work: np.ndarray
    complete: bool

    @property
    def residual(self) -> np.ndarray:
        stored = self.kinetic + self.potential + self.strain
        return stored - stored[0] + (self.dissipated - self.dissipated[0]) - (self.work
                                                                              - self.work[0])

    @property
    def relative_residual(self) -> float:
        """The largest ``|residual|`` over the largest size any term reaches."""
        terms = np.abs(np.vstack([self.kinetic, self.potential, self.strain, self.dissipated,
                                  self.work]))
        scale = float(np.nanmax(terms)) if terms.size else 0.0
        return float(np.nanmax(np.abs(self.residual))) / scale if scale > 0.0 else 0.0


def _contact_strain(law: str, k: float, delta: np.ndarray) -> np.ndarray:
    d = np.maximum(delta, 0.0)
    return 0.5 * k * d**2 if law == "linear" else k * d**2.5 / 2.5


def _ball_set_strain(tdb, offset: np.ndarray, cage: np.ndarray, gap: float) -> np.ndarray:
    balls = tdb.ball_set()
    angles = ball_angles(0.0, tdb.balls)[None, :] + cage[:, None]
    d = (offset.real[:, None] * np.cos(angles) + offset.imag[:, None] * np.sin(angles)
         - gap)
    return balls.stiffness_constant * np.sum(np.maximum(d, 0.0) ** 2.5, axis=1) / 2.5


def _tdb_terms(result: MachineResult, gaps: dict[str, float]
               ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Kinetic and strain energy of every TDB, and their friction heat."""
    y, layout = result.states, result.layout
    kinetic = np.zeros(result.t.size)
    strain = np.zeros(result.t.size)
    heat = np.zeros(result.t.size)
    for tdb, trace in zip(result.machine.tdbs, result.tdbs, strict=True):
        strain += _contact_strain(tdb.contact_law, tdb.contact_stiffness, trace.penetration)
        heat += trace.dissipated_energy
        k = layout.offset(f"{tdb.name}:ring")
        if k < 0:
            continue
        kinetic += 0.5 * tdb.ring_mass * (y[:, k + 2] ** 2 + y[:, k + 3] ** 2)
        offset = trace.ring_position - trace.base_position
        race = layout.offset(f"{tdb.name}:race")
        if race >= 0:
            kinetic += 0.5 * tdb.race_inertia * y[:, race] ** 2
            strain += _ball_set_strain(tdb, offset, y[:, race + 1],
                                       gaps.get(tdb.name, tdb.bearing_clearance / 2.0))
        else:
            strain += 0.5 * tdb.mount_stiffness * np.abs(offset) ** 2
    return kinetic, strain, heat


def energy_audit(result: MachineResult, ball_gaps: dict[str, float] | None = None
                 ) -> EnergyAudit:
    """The energy balance of ``result`` at each sample (:class:`EnergyAudit`).

    Parameters
    ----------
    result : MachineResult
    ball_gaps : dict, optional
        A ball set's gap ``P_d / 2`` (m) by TDB name where the run's differs from the
        machine's ``bearing_clearance / 2``: a coast-down's thermal preload, negative.

    Returns
    -------
    EnergyAudit
    """
    machine, y, layout = result.machine, result.states, result.layout
    n = layout.n_coordinates
    q, dq = y[:, :n], y[:, n:2 * n]
    kinetic = 0.5 * np.einsum("ij,jk,ik->i", dq, machine.rotor.mass_matrix(), dq)
    if result.free_spin:
        kinetic = kinetic + 0.5 * machine.rotor.polar_inertia * result.speed**2
    potential = -q @ gravity_force(machine, result.run.gravity.acceleration)
    ring_kinetic, strain, heat = _tdb_terms(result, ball_gaps or {})
    # a flexible rotor's bending (zero for a rigid one)
    strain = strain + 0.5 * np.einsum("ij,jk,ik->i", q, machine.rotor.stiffness_matrix(), q)
    audit = layout.offset("audit")
    parts = dict(zip(AUDIT, y[:, audit:audit + len(AUDIT)].T, strict=True))
    return EnergyAudit(
        t=result.t, kinetic=kinetic + ring_kinetic, potential=potential, strain=strain,
        dissipated=heat + parts["damping_loss"] + parts["drag_loss"],
        work=parts["amb_work"] + parts["drive_work"] + parts["unbalance_work"]
        + parts["cage_work"] + parts["shock_work"],
        complete=result.run.tdb_whirl.radius == 0.0)


__all__ = ["EnergyAudit", "energy_audit"]
