"""The one interface between the integrator and a model: evaluate, and begin a segment.

A *model* is a tuple of arrays whose numba type says which equations it
holds (``docs/design.md#state-layout``):

* ``(p, ip)``: the paper's rigid disk (:mod:`.rhs`, parameters as
  :mod:`.layout`), one TDB plane;
* ``(p, ip, matrices, scratch)``: a whole machine
  (:mod:`.machine_rhs`), any number of AMB and TDB planes.

:func:`model_evaluate` and :func:`begin_segment` are resolved at compile
time from that type, so the integrator is compiled once per kind of model
and the disk's compiled code contains nothing of the machine's (and keeps
its speed and its compile time). Both are inlined into the caller.

``gap`` is the contact interface: ``gap[k]`` the penetration at TDB plane
``k`` (m, positive in contact) and ``gap[n + k]`` its normal force (N),
``n`` the number of planes.
"""

from numba import types
from numba.extending import overload

from . import layout as L
from . import machine_layout as ML
from .machine_rhs import evaluate_machine
from .rhs import evaluate


def model_evaluate(model, t, c, s, y, dydt, gap):
    """Write ``dy/dt`` into ``dydt`` and the contacts into ``gap``; ``c, s = cos, sin(Omega t)``.

    Compiled code only (resolved by the model's type).
    """
    raise NotImplementedError("model_evaluate runs in compiled code only")


def begin_segment(model, t):
    """Record ``t`` as the start of the current smooth segment (the step inputs switch there).

    Compiled code only.
    """
    raise NotImplementedError("begin_segment runs in compiled code only")


def _is_disk(model) -> bool:
    return isinstance(model, types.BaseTuple) and len(model.types) == 2


@overload(model_evaluate, inline="always", jit_options={"cache": True})
def _model_evaluate(model, t, c, s, y, dydt, gap):
    if _is_disk(model):
        def disk(model, t, c, s, y, dydt, gap):
            v = evaluate(t, c, s, y, model[0], model[1], dydt)
            gap[0] = v[L.D_PENETRATION]
            gap[1] = v[L.D_NORMAL_FORCE]
        return disk

    def machine(model, t, c, s, y, dydt, gap):
        evaluate_machine(t, c, s, y, model[0], model[1], model[2], model[3], dydt, gap)
    return machine


@overload(begin_segment, inline="always", jit_options={"cache": True})
def _begin_segment(model, t):
    if _is_disk(model):
        def disk(model, t):
            model[0][L.P_SEGMENT_START] = t
        return disk

    def machine(model, t):
        model[0][ML.P_SEGMENT_START] = t
    return machine
