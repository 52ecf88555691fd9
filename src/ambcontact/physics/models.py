"""The one interface between the integrator and a model: a compiled evaluation called by address.

A *model* is a :class:`Model`: the address of its compiled evaluation and
the arrays it reads (``docs/design.md#the-model-interface``). Every
evaluation has the signature :data:`EVALUATION`,

    evaluate(t, c, s, addresses(y, p, ip, matrices, scratch, dydt, gap))

``c, s = cos, sin(Omega t)``: it writes ``dy/dt`` into ``dydt`` and the
contacts into ``gap``: ``gap[k]`` the penetration at TDB plane ``k`` (m,
positive in contact) and ``gap[n + k]`` its normal force (N), ``n`` the
number of planes. It takes the arrays by their data's addresses
(:class:`.views.Addresses`): a call passes an array as seven words, its
address as one, and the integrator evaluates the model 12 to 15 times a
step. Two are compiled: :func:`evaluate_whole_machine` (:mod:`.rhs`)
and :func:`evaluate_one_plane_machine` (:mod:`.one_plane`), which a machine
of one plane takes (:func:`.one_plane.is_one_plane`), the paper's disk among
them.

Why by address: the integrator calls the evaluation through a function
pointer (numba's first-class function type, built by
:func:`evaluation_at`), so its kernels are compiled once for every model
and none of them holds a copy of a model's machine code. numba links a
copy of every function a kernel calls directly into that kernel and
optimises it again there, which had made the first run of a whole machine
compile for two and a half minutes.
"""

from __future__ import annotations

import warnings
from typing import NamedTuple

import numpy as np
from numba import njit, types
from numba.core import cgutils
from numba.core.errors import NumbaExperimentalFeatureWarning
from numba.experimental.function_type import _get_jit_address
from numba.extending import intrinsic

from . import layout as ML
from .one_plane import evaluate_one_plane
from .rhs import evaluate_machine
from .views import ADDRESSES

# numba calls its first-class function type experimental and says so at every compile of
# a caller; the use here (a pointer to a function compiled for one signature) is its core
_NUMBA_WARNS = warnings.filterwarnings
_NUMBA_WARNS("ignore", category=NumbaExperimentalFeatureWarning)

#: The signature every model's evaluation is compiled for.
EVALUATION = types.void(types.float64, types.float64, types.float64, ADDRESSES)
#: Its first-class function type, as the integrator's kernels call it.
EVALUATION_FUNCTION = types.FunctionType(EVALUATION)

# called by address only: no entry points for Python
_EVALUATION_JIT = {"cache": True, "error_model": "numpy", "_nrt": False, "no_cpython_wrapper": True,
                   "no_cfunc_wrapper": True}


@njit(**_EVALUATION_JIT)
def evaluate_whole_machine(t, c, s, at):
    """A whole machine (:func:`.rhs.evaluate_machine`) behind the common signature."""
    evaluate_machine(t, c, s, at)


@njit(**_EVALUATION_JIT)
def evaluate_one_plane_machine(t, c, s, at):
    """A one-plane machine (:func:`.one_plane.evaluate_one_plane`) behind the common
    signature."""
    evaluate_one_plane(t, c, s, at)


class Model(NamedTuple):
    """What the integrator evaluates: a compiled evaluation's address and its arrays.

    Attributes
    ----------
    evaluation : int
        Address of the compiled evaluation (:func:`evaluation_address`).
    segment_slot : int
        Index in ``p`` of the current smooth segment's start, which the
        integrator writes at every restart (the step inputs switch there).
    p, ip : ndarray
        Float and integer parameters.
    matrices : ndarray
        The rotor's matrices and station maps (2-d).
    scratch : ndarray
        Work and diagnostics array of the evaluation.
    """

    evaluation: int
    segment_slot: int
    p: np.ndarray
    ip: np.ndarray
    matrices: np.ndarray
    scratch: np.ndarray


#: The compiled evaluation of each kind of model.
EVALUATORS = {"machine": evaluate_whole_machine, "one-plane": evaluate_one_plane_machine}
_ADDRESSES: dict[str, int] = {}


def evaluation_address(kind: str) -> int:
    """The address of the compiled evaluation of ``kind`` (a key of :data:`EVALUATORS`).

    The first call in a process compiles it, or loads it from numba's
    on-disk cache.

    >>> evaluation_address("one-plane") > 0
    True
    """
    if kind not in _ADDRESSES:
        dispatcher = EVALUATORS[kind]
        dispatcher.compile(EVALUATION.args)
        _ADDRESSES[kind] = _get_jit_address(dispatcher, EVALUATION)
    return _ADDRESSES[kind]


def machine_model(p: np.ndarray, ip: np.ndarray, matrices: np.ndarray, scratch: np.ndarray,
                  kind: str) -> Model:
    """A whole machine's packed arrays (:mod:`.layout`) evaluated by the evaluation
    of ``kind``: ``"machine"``, or ``"one-plane"`` where :func:`.one_plane.is_one_plane`."""
    return Model(evaluation_address(kind), ML.P_SEGMENT_START, p, ip, matrices, scratch)


@intrinsic
def evaluation_at(typingctx, address):
    """The evaluation at ``address`` as numba's first-class function (compiled code only).

    The function is called through its native address (numba's own
    calling convention), as a direct call of a separately compiled
    function would be; no Python object stands behind it.
    """
    if not isinstance(address, types.Integer):
        return None

    def codegen(context, builder, signature, args):
        function = cgutils.create_struct_proxy(EVALUATION_FUNCTION)(context, builder)
        pointer = builder.inttoptr(args[0], cgutils.voidptr_t)
        function.c_addr = cgutils.get_null_value(cgutils.voidptr_t)
        function.py_addr = cgutils.get_null_value(cgutils.voidptr_t)
        function.jit_addr = pointer
        return function._getvalue()

    return EVALUATION_FUNCTION(address), codegen
