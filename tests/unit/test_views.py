"""Arrays handed to a compiled function by address (physics/views.py) are the arrays themselves."""

import numpy as np
from numba import njit

from ambcontact.physics.views import UNSIZED, address, matrix


@njit(cache=False)
def _add_row_sums(at_m, columns, at_out, rows):
    """``out[i] += sum(m[i, :])`` through the matrix's view and the vector's address; the
    view's shape."""
    m = matrix(at_m, columns)
    for i in range(rows):
        for j in range(columns):
            at_out[i] += m[i, j]
    return m.shape[0], m.shape[1]


@njit(cache=False)
def _through_views(m, out):
    return _add_row_sums(address(m), m.shape[1], address(out), m.shape[0])


@njit(cache=False)
def _read_ints(at, count):
    total = 0
    for k in range(count):
        total += at[k]
    return total


@njit(cache=False)
def _int_total(ip):
    return _read_ints(address(ip), ip.size)


def test_an_address_and_a_view_read_and_write_the_arrays_behind_them():
    m = np.arange(12.0).reshape(3, 4)
    out = np.ones(3)
    rows, columns = _through_views(m, out)
    np.testing.assert_array_equal(out, 1.0 + m.sum(axis=1))
    assert (rows, columns) == (UNSIZED, 4)


def test_an_integer_array_keeps_its_element_type():
    ip = np.array([3, -7, 2**40], dtype=np.int64)
    assert _int_total(ip) == 3 - 7 + 2**40


def _compiled_functions(module) -> list:
    """The functions of ``module``'s source compiled by numba (decorated with ``njit``)."""
    import ast
    from pathlib import Path

    tree = ast.parse(Path(module.__file__).read_text())
    return [f for f in tree.body if isinstance(f, ast.FunctionDef)
            and any(isinstance(d, ast.Call) and getattr(d.func, "id", "") == "njit"
                    for d in f.decorator_list)]


def test_the_machine_parts_never_ask_a_view_for_its_size():
    """An address has no length and a matrix view reports UNSIZED rows: a part of the machine's
    evaluation, or of the one-plane evaluation, that takes its arrays by address (``arrays``)
    or is handed them must only index them, and never from the end (an address reads before
    its data there). Read from the source."""
    import ast

    import ambcontact.physics.one_plane as one_plane
    import ambcontact.physics.rhs as rhs

    parts = [f for f in _compiled_functions(rhs)
             if any(isinstance(n, ast.Call) and getattr(n.func, "id", "") == "arrays"
                    for n in ast.walk(f))]
    assert {f.name for f in parts} >= {"_ambs", "_tdbs", "_inputs", "_spin"}
    parts += _compiled_functions(one_plane)
    assert "evaluate_one_plane" in {f.name for f in parts}
    for part in parts:
        for node in ast.walk(part):
            assert not (isinstance(node, ast.Call) and getattr(node.func, "id", "") == "len"), \
                part.name
            assert not (isinstance(node, ast.Attribute) and node.attr in ("size", "shape")), \
                part.name
            if isinstance(node, ast.Subscript):  # no index counted from the end
                assert not any(isinstance(n, ast.UnaryOp) and isinstance(n.op, ast.USub)
                               for n in ast.walk(node.slice)), part.name
