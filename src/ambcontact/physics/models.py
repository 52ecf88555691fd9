"""The one interface between the integrator and a model: evaluate, and begin a segment.

A *model* is a tuple of arrays whose numba type says which equations it
holds (``docs/design.md#state-layout``):

* ``(p, ip)``: the paper's rigid disk (:mod:`.rhs`, parameters as
  :mod:`ambcontact.physics.layout`), one TDB plane;
* ``(p, ip, matrices, scratch)``: a whole machine
  (:mod:`.machine_rhs`), any number of AMB and TDB planes.

:func:`is_disk` tells, from a model's numba type, which compiled evaluator
(:func:`evaluate_disk`, :func:`evaluate_whole_machine`) evaluates it, so
the integrator is compiled once per kind of model and the disk's compiled
code contains nothing of the machine's (it keeps its speed and its compile
time). :func:`begin_segment` is resolved the
same way, in the caller.

Every evaluator has the signature ``(model, t, c, s, y, dydt, gap)``,
``c, s = cos, sin(Omega t)``: it writes ``dy/dt`` into ``dydt`` and the
contacts into ``gap``: ``gap[k]`` the penetration at TDB plane ``k`` (m,
positive in contact) and ``gap[n + k]`` its normal force (N), ``n`` the
number of planes.
"""

from numba import njit, types
from numba.extending import overload

from . import layout as L
from . import machine_layout as ML
from .machine_rhs import evaluate_machine
from .rhs import evaluate

_INLINE = {"cache": True, "error_model": "numpy", "inline": "always"}


@njit(**_INLINE)
def evaluate_disk(model, t, c, s, y, dydt, gap):
    """The paper's disk (:func:`.rhs.evaluate`) behind the common signature."""
    v = evaluate(t, c, s, y, model[0], model[1], dydt)
    gap[0] = v[L.D_PENETRATION]
    gap[1] = v[L.D_NORMAL_FORCE]


@njit(**_INLINE)
def evaluate_whole_machine(model, t, c, s, y, dydt, gap):
    """A whole machine (:func:`.machine_rhs.evaluate_machine`) behind the common signature."""
    evaluate_machine(t, c, s, y, model[0], model[1], model[2], model[3], dydt, gap)


def is_disk(model) -> bool:
    """Whether the numba type ``model`` is the disk's ``(p, ip)``."""
    return isinstance(model, types.BaseTuple) and len(model.types) == 2


def begin_segment(model, t):
    """Record ``t`` as the start of the current smooth segment (the step inputs switch there).

    Compiled code only (resolved by the model's type).
    """
    raise NotImplementedError("begin_segment runs in compiled code only")


@overload(begin_segment, inline="always", jit_options={"cache": True})
def _begin_segment(model, t):
    slot = L.P_SEGMENT_START if is_disk(model) else ML.P_SEGMENT_START

    def impl(model, t):
        model[0][slot] = t
    return impl
