"""Arrays handed to a compiled function by address (physics/views.py) are the arrays themselves."""

import numpy as np
from numba import njit

from ambcontact.physics.views import UNSIZED, address, matrix, vector


@njit(cache=False)
def _add_row_sums(at_m, columns, at_out, rows):
    """``out[i] += sum(m[i, :])`` through the views of both arrays; the view's length."""
    m = matrix(at_m, columns)
    out = vector(at_out)
    for i in range(rows):
        for j in range(columns):
            out[i] += m[i, j]
    return out.shape[0], m.shape[1]


@njit(cache=False)
def _through_views(m, out):
    return _add_row_sums(address(m), m.shape[1], address(out), m.shape[0])


@njit(cache=False)
def _read_ints(at, count):
    v = vector(at)
    total = 0
    for k in range(count):
        total += v[k]
    return total


@njit(cache=False)
def _int_total(ip):
    return _read_ints(address(ip), ip.size)


def test_a_view_reads_and_writes_the_array_behind_its_address():
    m = np.arange(12.0).reshape(3, 4)
    out = np.ones(3)
    length, columns = _through_views(m, out)
    np.testing.assert_array_equal(out, 1.0 + m.sum(axis=1))
    assert (length, columns) == (UNSIZED, 4)


def test_an_integer_array_keeps_its_element_type():
    ip = np.array([3, -7, 2**40], dtype=np.int64)
    assert _int_total(ip) == 3 - 7 + 2**40
