"""Compiled hot path.

Plain floats and float64 arrays in, nothing from the layers above. Every function here is
decorated with :func:`springleg._kernels._jit.njit`, which compiles with numba (cached on
disk) unless the environment variable ``SPRINGLEG_DISABLE_JIT=1`` (or numba's own
``NUMBA_DISABLE_JIT=1``) is set, in which case the same code runs as plain Python.
"""
