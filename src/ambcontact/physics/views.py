"""Arrays handed between compiled parts by their data's address: one word each.

A call between separately compiled numba functions passes each array as
seven words (its memory record, parent, size, item size, data, shape and
strides). The parts of a machine's evaluation (:mod:`.rhs`) take
seven arrays each, and on a small machine those calls had cost a quarter of
an evaluation: the paper's disk as a machine, 102 ns an evaluation against
88 ns with its parts taking addresses (``benchmarks/bench_one_engine.py``
measures the evaluation). Every model's evaluation now takes its arrays so
(:class:`Addresses`, ``physics/models.py``), as the integrator calls it 12 to
15 times a step. A part takes :func:`address` of each array and
indexes that address as the vector itself (numba reads and writes
``pointer[i]`` as it does ``array[i]``, with no check for an index counted
from the end), or rebuilds a matrix with :func:`matrix`, at no run-time
cost: no allocation, no reference count.

Neither has a length of its own (a matrix view reports :data:`UNSIZED`
rows): code that takes one indexes it, and never asks its size, iterates
over it or counts from its end. For compiled code only.
"""

from __future__ import annotations

from typing import NamedTuple

from numba import njit, types
from numba.core import cgutils
from numba.extending import intrinsic
from numba.np.arrayobj import make_array, populate_array

#: The rows a matrix view reports: far beyond any array, so that they are never taken for its
#: size.
UNSIZED = 1 << 62


@intrinsic
def address(typingctx, array):
    """The address of a C-contiguous array's first element, typed by its elements."""
    if not isinstance(array, types.Array) or array.layout != "C":
        return None

    def codegen(context, builder, signature, args):
        return cgutils.create_struct_proxy(signature.args[0])(context, builder,
                                                              value=args[0]).data

    return types.CPointer(array.dtype)(array), codegen


@intrinsic
def matrix(typingctx, pointer, columns):
    """The C-ordered 2-D array of ``columns`` columns at ``pointer``, :data:`UNSIZED` rows."""
    if not isinstance(pointer, types.CPointer) or not isinstance(columns, types.Integer):
        return None
    array_type = types.Array(pointer.dtype, 2, "C")

    def codegen(context, builder, signature, args):
        rows = context.get_constant(types.intp, UNSIZED)
        width = context.cast(builder, args[1], signature.args[1], types.intp)
        item = context.get_constant(
            types.intp, context.get_abi_sizeof(context.get_data_type(pointer.dtype)))
        # no memory record: nothing owns the data here
        view = make_array(array_type)(context, builder)
        populate_array(view, data=args[0], shape=[rows, width],
                       strides=[builder.mul(width, item), item], itemsize=item, meminfo=None)
        return view._getvalue()

    return array_type(pointer, columns), codegen


class Addresses(NamedTuple):
    """A model's arrays as its evaluation takes them: their data's addresses (a call passes
    each as one word, not seven), and the rotor matrices' row length."""

    y: types.CPointer
    p: types.CPointer
    ip: types.CPointer
    matrices: types.CPointer
    columns: int
    scratch: types.CPointer
    dydt: types.CPointer
    gap: types.CPointer


@njit(cache=True, inline="always", error_model="numpy")
def addresses(y, p, ip, matrices, scratch, dydt, gap):
    """The :class:`Addresses` of an evaluation's C-contiguous arrays."""
    return Addresses(address(y), address(p), address(ip), address(matrices), matrices.shape[1],
                     address(scratch), address(dydt), address(gap))


_F8 = types.CPointer(types.float64)
#: The numba type of :class:`Addresses`.
ADDRESSES = types.NamedTuple((_F8, _F8, types.CPointer(types.int64), _F8, types.int64, _F8, _F8,
                              _F8), Addresses)
