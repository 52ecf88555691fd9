"""The state layout of a machine's transient: named blocks of the state vector.

One :class:`StateLayout` is built per machine (:func:`state_layout`) and
used by everything that touches the state: packing (offsets), the
absolute tolerances (a characteristic size per block), the results
(state names, the rotor's coordinates) and the results files. Every block
is a run of planar ``(x, y)`` pairs, which the integrator's rotating frame
turns by ``Omega t`` (``docs/design.md#state-layout``).

>>> from ambcontact.presets import machine
>>> layout = state_layout(machine("rigid-body"))
>>> [b.name for b in layout.blocks]        # doctest: +NORMALIZE_WHITESPACE
['q', 'dq', 'nde:integral', 'nde:filter', 'de:integral', 'de:filter', 'nde-tdb:ring',
 'de-tdb:ring', 'nde-tdb:heat', 'de-tdb:heat', 'audit']
>>> layout.size, layout.turned, layout.names[:4]
(33, 24, ('q:x', 'q:y', 'q:theta_x', 'q:theta_y'))
"""

from __future__ import annotations

from ..engine.state_layout import AUDIT, KINDS, SCALAR_KINDS, Block, StateLayout
from .machine import Machine

__all__ = ["AUDIT", "KINDS", "SCALAR_KINDS", "Block", "StateLayout", "state_layout"]


def state_layout(machine: Machine, free_spin: bool = False) -> StateLayout:
    """The state vector of ``machine``'s transient (:mod:`ambcontact.physics.layout`).

    ``free_spin`` adds the spin block ``(phi, Omega)``: the key mark's angle
    (rad) and the spin speed (rad/s), when the speed is a state
    (:class:`~.drop.Spin`).
    """
    dofs = machine.rotor.dofs
    blocks: list[Block] = []

    def add(name: str, names: list[str], kind: str) -> None:
        start = blocks[-1].stop if blocks else 0
        blocks.append(Block(name, start, tuple(names), kind))

    add("q", [f"q:{d}" for d in dofs], "position")
    add("dq", [f"dq:{d}" for d in dofs], "velocity")
    for amb in machine.ambs:
        if machine.controller_of(amb.name)[0] >= 0:
            continue                    # a general controller's, not its own PID's
        if amb.integral_gain != 0.0:
            add(f"{amb.name}:integral", [f"{amb.name}:int_x", f"{amb.name}:int_y"], "integral")
        if amb.derivative_filter_time > 0.0:
            add(f"{amb.name}:filter", [f"{amb.name}:filter_x", f"{amb.name}:filter_y"],
                "filter")
    for ctrl in machine.controllers:
        if ctrl.n_states:
            add(f"{ctrl.name}:states", ctrl.state_names(), "controller")
    for tdb in machine.tdbs:
        if not tdb.rigid:
            add(f"{tdb.name}:ring", [f"{tdb.name}:{s}" for s in ("x", "y", "vx", "vy")], "ring")
    # scalars last: the frame turns the leading pairs only
    for tdb in machine.tdbs:
        add(f"{tdb.name}:heat", [f"{tdb.name}:heat"], "energy")
    for tdb in machine.tdbs:
        if tdb.kind == "ball":
            add(f"{tdb.name}:race", [f"{tdb.name}:race_speed", f"{tdb.name}:cage_angle"],
                "race")
    add("audit", [f"audit:{name}" for name in AUDIT], "audit")
    if free_spin:
        add("spin", ["spin:angle", "spin:speed"], "spin")
    return StateLayout(blocks=tuple(blocks), n_coordinates=len(dofs))
