"""The radial stress field, the mass-flow limit and the wall loads.

The kernels of this package (dop853, descent) are cached by numba keyed on all kernel sources (hopper.kernel_cache);
the solvers call them compiled ahead of time (hopper.stress.kernels), so that an answer does not wait for numba.
"""
