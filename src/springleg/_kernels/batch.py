"""Batched return maps: one stride from each of many apex states, in one compiled call."""

from __future__ import annotations

import math

import numpy as np

from springleg._kernels._jit import njit
from springleg._kernels.layout import (
    N_DENSE,
    N_FINAL,
    N_REC,
    R_VX_APEX,
    R_Y_APEX,
    SECTION_APEX,
)
from springleg._kernels.stride import run_strides


@njit
def apex_map(family, law, method, Ps, T, S, states, n_strides, out, codes):
    """Apex (height, speed) -> apex after ``n_strides`` strides, for each row of ``states``.

    ``family``, ``law``, ``method`` are tags (``tags.py``).  ``Ps`` holds one parameter vector
    per row of ``states``, or a single row used for all.  Writes the mapped states to ``out``
    (NaN where the run ended early) and the outcome code of each run to ``codes``.
    """
    rec = np.empty((n_strides, N_REC))
    dense = np.empty((0, N_DENSE))
    final = np.empty(N_FINAL)
    z0 = np.zeros(5)
    one = Ps.shape[0] == 1
    for i in range(states.shape[0]):
        z0[0] = 0.0
        z0[1] = 0.0
        z0[2] = states[i, 0]
        z0[3] = states[i, 1]
        z0[4] = 0.0
        P = Ps[0] if one else Ps[i]
        code, n_done, _ = run_strides(
            family, law, method, P, T, S, SECTION_APEX, z0, n_strides, rec, dense, final, 0.0
        )
        codes[i] = code
        if n_done == n_strides:
            out[i, 0] = rec[n_strides - 1, R_Y_APEX]
            out[i, 1] = rec[n_strides - 1, R_VX_APEX]
        else:
            out[i, 0] = math.nan
            out[i, 1] = math.nan
