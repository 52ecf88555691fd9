"""Force laws as plain-float compiled kernels (numba, nopython).

Nothing here imports plotting, I/O or the command line: the kernels see
only floats and the packed parameter arrays described in
:mod:`ambcontact.physics.layout`.
"""
