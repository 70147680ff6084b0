"""The one module that imports numba.

``SPRINGLEG_DISABLE_JIT=1`` runs every kernel as plain Python (coverage, debugging); compiled
code is cached on disk (``cache=True``) so that a second process does not recompile.
"""

from __future__ import annotations

import os

DISABLED = os.environ.get("SPRINGLEG_DISABLE_JIT", "0").strip().lower() not in ("", "0", "false", "no")

if DISABLED:

    def njit(func):
        """Return ``func`` unchanged: kernels run as plain Python."""
        return func

else:
    import numba

    if numba.config.DISABLE_JIT:
        DISABLED = True

    def njit(func):
        """Compile ``func`` in nopython mode, cached on disk."""
        return numba.njit(cache=True, nogil=True, error_model="numpy")(func)
