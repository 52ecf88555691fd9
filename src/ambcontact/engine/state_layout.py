"""The state layout: named blocks of a model's state vector (the disk's and a machine's).

A :class:`StateLayout` is built once per model and used by everything that
touches the state: packing (offsets), the absolute tolerances (a
characteristic size per block), the integrator (how many leading states
its rotating frame turns: the planar blocks come first), the results
(state names) and the results files (``docs/design.md#state-layout``).
A machine's is :func:`ambcontact.machine.layout.state_layout`; :func:`disk_layout` is
the paper's disk's in its own order.

>>> layout = StateLayout((Block("q", 0, ("q:x", "q:y"), "position"),
...                       Block("dq", 2, ("dq:x", "dq:y"), "velocity")), n_coordinates=2)
>>> layout.size, layout.turned, layout.offset("dq"), layout.offset("ring")
(4, 4, 2, -1)
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

from .model import NonlinearAMB, Scenario

#: What each kind of block holds; the tolerances scale by kind. Scalars: ``energy``
#: (the heat each TDB's friction has dissipated), ``race`` (a ball TDB's race speed and
#: cage angle), ``audit`` (the energy audit's integrals: the work of the AMBs, the
#: drive, the unbalances and the cages, what damping and drag dissipated) and ``spin``
#: (the key mark's angle and the speed of a free spin); the others are planar pairs
#: (``controller``: a general AMB controller's states, :mod:`ambcontact.machine.controllers`).
KINDS = ("position", "velocity", "integral", "filter", "controller", "ring", "energy", "race",
         "audit", "spin")
SCALAR_KINDS = ("energy", "race", "audit", "spin")
#: The energy audit's integrals, in the order of ``physics.layout.AU_*`` (J).
AUDIT = ("amb_work", "drive_work", "unbalance_work", "damping_loss", "drag_loss",
         "cage_work", "shock_work")


@dataclass(frozen=True)
class Block:
    """A contiguous run of states: its name, first index, state names and kind.

    A block is made of ``(x, y)`` pairs (planar, turned by the rotating
    frame), or of scalars (:data:`SCALAR_KINDS`).
    """

    name: str
    start: int
    names: tuple[str, ...]
    kind: str

    @property
    def size(self) -> int:
        return len(self.names)

    @property
    def stop(self) -> int:
        return self.start + self.size

    @property
    def planar(self) -> bool:
        return self.kind not in SCALAR_KINDS


@dataclass(frozen=True)
class StateLayout:
    """The blocks of a model's state vector, in order."""

    blocks: tuple[Block, ...]
    n_coordinates: int

    @property
    def size(self) -> int:
        return self.blocks[-1].stop if self.blocks else 0

    # cached: a closed loop's integrator asks at every supervisor sample
    @cached_property
    def names(self) -> tuple[str, ...]:
        return tuple(n for b in self.blocks for n in b.names)

    @cached_property
    def turned(self) -> int:
        """How many leading states the rotating frame turns (the planar blocks' states)."""
        return sum(b.size for b in self.blocks if b.planar)

    def block(self, name: str) -> Block:
        """The block called ``name`` (``KeyError`` if there is none)."""
        for b in self.blocks:
            if b.name == name:
                return b
        raise KeyError(name)

    def offset(self, name: str) -> int:
        """First index of block ``name``, or -1 where the model has no such block."""
        try:
            return self.block(name).start
        except KeyError:
            return -1


def disk_layout(scenario: Scenario) -> StateLayout:
    """The paper's disk's state vector in the disk's own order, as named blocks: the order
    of the plain-numpy reference (:mod:`ambcontact.crosscheck.reference`) and of results
    files written before the scenarios ran on the one engine.

    ``q`` (the disk's ``x, y``), ``dq``, then a resilient TDB's ring, then
    the nonlinear AMB's PID integral and derivative filter where it has
    them; every block planar.

    >>> from ambcontact import presets
    >>> disk_layout(presets.paper("fig4")).names      # doctest: +NORMALIZE_WHITESPACE
    ('q:x', 'q:y', 'dq:x', 'dq:y', 'tdb:x', 'tdb:y', 'tdb:vx', 'tdb:vy', 'amb:int_x',
     'amb:int_y')
    """
    blocks: list[Block] = []

    def add(name: str, names: tuple[str, ...], kind: str) -> None:
        blocks.append(Block(name, blocks[-1].stop if blocks else 0, names, kind))

    add("q", ("q:x", "q:y"), "position")
    add("dq", ("dq:x", "dq:y"), "velocity")
    if not scenario.system.tdb.rigid:
        add("tdb:ring", ("tdb:x", "tdb:y", "tdb:vx", "tdb:vy"), "ring")
    amb = scenario.system.amb
    if isinstance(amb, NonlinearAMB):
        if amb.integral_pole_ratio > 0.0:
            add("amb:integral", ("amb:int_x", "amb:int_y"), "integral")
        if amb.derivative_filter_time > 0.0:
            add("amb:filter", ("amb:filter_x", "amb:filter_y"), "filter")
    return StateLayout(blocks=tuple(blocks), n_coordinates=2)
