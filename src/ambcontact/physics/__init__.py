"""Force laws as plain-float compiled kernels (numba, nopython).

Nothing here imports plotting, I/O or the command line: the kernels see
only floats and the packed parameter arrays described in
:mod:`ambcontact.physics.layout`.
"""

from .._numba_cache import install as _install_kernel_cache

# before any kernel module is imported: their cached machine code is keyed on
# every kernel source, not only their own file
_install_kernel_cache()
