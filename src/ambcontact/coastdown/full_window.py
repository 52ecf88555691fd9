"""One full transient window of a coast-down, integrated from where the coast-down stands.

The window's machine is the coast-down's with the clearances its TDBs'
temperatures give (:mod:`.heat`): the radial clearance, and a ball set's
internal clearance, whose closed part (a thermal preload, ``P_d < 0``) is
written into the packed inputs as the ball set's gap. The window is packed
at the start speed (its absolute tolerances those of the drop), starts
from the contacts its inputs find, continues the integrator's state, keeps
its start as its first sample, and is measured (:mod:`.window`); the
networks then advance over it under the heat it made
(``docs/design.md#coast-downs``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from ..engine import core, integration
from ..engine.runs import RunState, in_segments, start_state
from ..machine.drop import Spin
from ..machine.impact import ball_damping
from ..machine.machine import Machine
from ..machine.packing import PackedMachine, effective_mass, pack_machine
from ..machine.run import MachineRun
from ..machine.transient import MachineResult, advance, result_of
from ..thermal.lubricant import WaltherOil
from .heat import TDBHeat, tdb_heats
from .window import WindowMeasures, measure


def explicit_damping(machine: Machine) -> Machine:
    """``machine`` with each ball TDB's restitution turned into its ``ball_damping``, so that
    the clearances may change from window to window and the damping stays as it was."""
    tdbs = []
    for tdb in machine.tdbs:
        if tdb.kind == "ball" and tdb.restitution != 0.0:
            alpha = ball_damping(tdb, effective_mass(machine.rotor, tdb.position))
            tdb = tdb.replace(restitution=0.0, ball_damping=alpha, impact_speed=0.0)
        tdbs.append(tdb)
    return machine.replace(tdbs=tuple(tdbs))


def _window_machine(machine: Machine, heats: list[TDBHeat], speed: float) -> Machine:
    """The machine as the window starts: its speed, the clearances grown (an internal
    clearance closed is written into the packed inputs by :func:`_write_preloads`)."""
    tdbs = []
    for tdb, heat in zip(machine.tdbs, heats, strict=True):
        changed = {"clearance": heat.clearance()}
        if heat.ball:
            changed["bearing_clearance"] = max(heat.internal_clearance(), 0.0)
        if tdb.palmgren_viscosity_100 > 0.0:
            # the oil is in the ball set: its viscosity at the balls' temperature
            oil = WaltherOil(tdb.palmgren_viscosity, tdb.palmgren_viscosity_100)
            changed["palmgren_viscosity"] = oil.viscosity(heat.node("balls"))
            changed["palmgren_viscosity_100"] = 0.0
        tdbs.append(tdb.replace(**changed))
    top = max(machine.max_speed, abs(speed))
    return machine.replace(tdbs=tuple(tdbs), speed=max(abs(speed), 1e-3), max_speed=top)


def _ball_gaps(heats: list[TDBHeat]) -> dict[str, float]:
    """Each ball set's gap ``P_d / 2`` (m) as the window runs it."""
    return {h.name: 0.5 * h.internal_clearance() for h in heats if h.ball}


def _write_preloads(packed: PackedMachine, p: np.ndarray, heats: list[TDBHeat]) -> None:
    """A closed internal clearance into the ball set's gap: ``P_d / 2 < 0`` preloads every
    ball (the compiled ball set's ``K_n (d - P_d / 2)^1.5``)."""
    for k, heat in enumerate(heats):
        internal = heat.internal_clearance()
        if heat.ball and internal < 0.0:
            packed.set_station(p, "tdb", k, "ball_gap", 0.5 * internal)


@dataclass
class Stand:
    """Where the coast-down stands: the integrator's state, the temperatures, the damage."""

    state: RunState
    heats: list[TDBHeat]
    damage: np.ndarray
    spin: int                    # where the key mark's angle and the spin speed sit
    drag_law: Spin               # the spin's drag (an averaged step books its loss)
    velocities: np.ndarray       # which of the planar states are velocities (a whirl's
                                 # part of them scales with the spin across a step)
    steps: int = 0
    rhs: int = 0


def planar_velocities(packed: PackedMachine) -> np.ndarray:
    """Which of the planar states (those the rotating frame turns) are velocities: the
    rotor's and the TDB rings'."""
    layout = packed.layout
    return np.array([b.kind == "velocity" or name.endswith((":vx", ":vy"))
                     for b in layout.blocks if b.planar for name in b.names], dtype=bool)


def speed_offsets(machine: Machine, packed: PackedMachine) -> tuple[int, list[int]]:
    """Where the spin's and every race's state sit (a race's -1 for a bushing)."""
    layout = packed.layout
    return layout.offset("spin"), [layout.offset(f"{t.name}:race") for t in machine.tdbs]


def open_stand(machine: Machine, run: MachineRun) -> tuple[Machine, Stand, list[int]]:
    """Where a coast-down of ``machine`` under ``run`` starts: the machine it integrates
    (:func:`explicit_damping`), its stand at the start, and each race's state offset.
    The numerical core is compiled here, if it is not yet, once the inputs have passed
    their checks."""
    machine = explicit_damping(machine)
    packed = pack_machine(machine, run.replace(solver=run.solver.replace(
        t_end=run.coastdown.window(machine.speed))))
    core.prepare(packed.evaluation_kind)
    state = start_state(packed.y0, packed.model(), packed.frame, packed.n_contacts,
                        run.solver.rtol, packed.atol, packed.max_step)
    heats = tdb_heats(machine, run.thermal)
    spin, races = speed_offsets(machine, packed)
    stand = Stand(state=state, heats=heats, damage=np.zeros(len(heats)), spin=spin,
                  drag_law=run.spin, velocities=planar_velocities(packed))
    return machine, stand, races


def run_full_window(machine: Machine, run: MachineRun, stand: Stand, length: float,
                    first: bool) -> tuple[WindowMeasures | None, MachineResult]:
    """Integrate one window of ``length`` from where ``stand`` is; advance the temperatures."""
    y = stand.state.y_final
    window_machine = _window_machine(machine, stand.heats, speed=float(y[stand.spin + 1]))
    window_run = run.replace(solver=run.solver.replace(t_end=max(length, 1e-6)))
    # packed at the start speed: the absolute tolerances of the speeds and energies scale
    # with it, and would tighten, and the steps shorten, as the rotor slows
    packed = pack_machine(window_machine.replace(speed=machine.speed,
                                                 max_speed=machine.max_speed),
                          window_run, check_cost=first)
    p = packed.p.copy()
    _write_preloads(packed, p, stand.heats)
    t0 = stand.state.t_final
    # the samples evenly over the window, at least samples_per_revolution a revolution
    dt = 2.0 * math.pi / window_machine.speed / run.solver.samples_per_revolution
    n = max(math.ceil(length / dt), 2)
    t_out = t0 + (length / n) * np.arange(1, n + 1)
    heat_start = {t.name: float(y[packed.layout.offset(f"{t.name}:heat")])
                  for t in machine.tdbs}
    # the contacts as the window's inputs find them: a window may end between a contact's
    # loss and its location, and its clearances differ from the last window's
    gap = integration.evaluate_fixed(t0, y, packed.model(p), packed.frame.speed,
                                     packed.n_contacts)[1][:packed.n_contacts]
    touching = gap > 0.0
    start = replace(stand.state, y_out=np.empty((0, y.size)), ev_time=np.empty(0),
                    ev_kind=np.empty(0, np.int64), ev_peak=np.empty(0),
                    ev_plane=np.empty(0, np.int64), totals=np.zeros(3, dtype=np.int64),
                    in_contact=touching, started_in_contact=touching.copy(),
                    peak=np.where(touching, stand.state.peak, 0.0))

    def step(now, t_stop, out, tick):
        return advance(packed, p, now, t_stop, window_run, out, tick)

    state = in_segments(start, t_out, float(t_out[-1]), None, step)
    # the window's start as its first sample: its energy and heat are counted from there
    state = replace(state, y_out=np.vstack([y[None, :], state.y_out]))
    t_out = np.concatenate(([t0], t_out))
    diag = packed.diagnostics(p, t_out, state.y_out)
    result = result_of(window_machine, window_run, packed, state, diag, 0.0, t=t_out)
    stand.state = state
    stand.steps += int(state.totals[0] + state.totals[1])
    stand.rhs += int(state.totals[2])
    if not result.status.ok:
        return None, result
    m = measure(result, t0, heat_start, _ball_gaps(stand.heats))
    span = m.length
    for heat, plane in zip(stand.heats, m.planes, strict=True):
        heat.load_balls(np.array(plane.ball_loads))  # the contacts the window loaded
        heat.advance(span, (plane.heat - plane.bearing_heat) / span, plane.bearing_heat / span)
    stand.damage = stand.damage + np.array([pl.damage for pl in m.planes])
    return m, result
