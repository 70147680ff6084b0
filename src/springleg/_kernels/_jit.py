"""The one module that imports numba.

``SPRINGLEG_DISABLE_JIT=1`` runs every kernel as plain Python (coverage, debugging); compiled
code is cached on disk (``cache=True``) so that a second process does not recompile.

The model family is passed down the kernels as an integer that :func:`literally` turns into a
compile-time constant: each family gets its own compiled (and cached) specialisation, in which
the branches of the other family are pruned, without passing functions as arguments.
"""

from __future__ import annotations

import os

DISABLED = os.environ.get("SPRINGLEG_DISABLE_JIT", "0").strip().lower() not in (
    "",
    "0",
    "false",
    "no",
)

if DISABLED:

    def njit(func=None, *, inline=False):
        """Return ``func`` unchanged: kernels run as plain Python."""
        if func is None:
            return lambda f: f
        return func

    def literally(value):
        """Plain Python: the value itself."""
        return value

else:
    import numba

    if numba.config.DISABLE_JIT:
        DISABLED = True

    literally = numba.literally

    def njit(func=None, *, inline=False):
        """Compile ``func`` in nopython mode, cached on disk; ``inline=True`` inlines it into
        its callers (a hot path's small pieces, whose calls would cost more than they do)."""
        opts = {"cache": True, "nogil": True, "error_model": "numpy"}
        if inline:
            opts["inline"] = "always"
        if func is None:
            return numba.njit(**opts)
        return numba.njit(**opts)(func)
