"""Batched return maps: one stride from each of many apex states, in one compiled call."""

from __future__ import annotations

import math

import numpy as np

from springleg._kernels._jit import literally, njit
from springleg._kernels.layout import (
    FAMILY_CLOCK,
    FAMILY_CONSERVATIVE,
    LAW_ELASTICA,
    LAW_PRBM,
    LAW_SPRING,
    LAW_SPRING_TOE,
    N_DENSE,
    N_FINAL,
    N_REC,
    R_VX_APEX,
    R_Y_APEX,
    SECTION_APEX,
)
from springleg._kernels.stride import run_strides


@njit
def apex_map(family, law, Ps, T, S, states, n_strides, out, codes):
    """Apex (height, speed) -> apex after ``n_strides`` strides, for each row of ``states``.

    ``Ps`` holds one parameter vector per row of ``states``, or a single row used for all.
    Writes the mapped states to ``out`` (NaN where the run ended early) and the outcome code
    of each run to ``codes``.
    """
    literally(family)
    literally(law)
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
            family, law, P, T, S, SECTION_APEX, z0, n_strides, rec, dense, final, 0.0
        )
        codes[i] = code
        if n_done == n_strides:
            out[i, 0] = rec[n_strides - 1, R_Y_APEX]
            out[i, 1] = rec[n_strides - 1, R_VX_APEX]
        else:
            out[i, 0] = math.nan
            out[i, 1] = math.nan


@njit
def apex_map_conservative(Ps, T, S, states, n_strides, out, codes):
    """:func:`apex_map` for the conservative family with a spring law."""
    apex_map(FAMILY_CONSERVATIVE, LAW_SPRING, Ps, T, S, states, n_strides, out, codes)


@njit
def apex_map_clock(Ps, T, S, states, n_strides, out, codes):
    """:func:`apex_map` for the clock-driven family with a spring law."""
    apex_map(FAMILY_CLOCK, LAW_SPRING, Ps, T, S, states, n_strides, out, codes)


@njit
def apex_map_conservative_prbm(Ps, T, S, states, n_strides, out, codes):
    """:func:`apex_map` for the conservative family with the PRBM C-leg."""
    apex_map(FAMILY_CONSERVATIVE, LAW_PRBM, Ps, T, S, states, n_strides, out, codes)


@njit
def apex_map_clock_prbm(Ps, T, S, states, n_strides, out, codes):
    """:func:`apex_map` for the clock-driven family with the PRBM C-leg."""
    apex_map(FAMILY_CLOCK, LAW_PRBM, Ps, T, S, states, n_strides, out, codes)


@njit
def apex_map_conservative_toe(Ps, T, S, states, n_strides, out, codes):
    """:func:`apex_map`: conservative family, spring law, c-leg-toe rest length."""
    apex_map(FAMILY_CONSERVATIVE, LAW_SPRING_TOE, Ps, T, S, states, n_strides, out, codes)


@njit
def apex_map_clock_toe(Ps, T, S, states, n_strides, out, codes):
    """:func:`apex_map`: clock-driven family, spring law, c-leg-toe rest length."""
    apex_map(FAMILY_CLOCK, LAW_SPRING_TOE, Ps, T, S, states, n_strides, out, codes)


@njit
def apex_map_clock_elastica(Ps, T, S, states, n_strides, out, codes):
    """:func:`apex_map`: clock-driven family, the elastica C-leg."""
    apex_map(FAMILY_CLOCK, LAW_ELASTICA, Ps, T, S, states, n_strides, out, codes)


APEX_MAPS = {
    (FAMILY_CLOCK, LAW_ELASTICA): apex_map_clock_elastica,
    (FAMILY_CONSERVATIVE, LAW_SPRING_TOE): apex_map_conservative_toe,
    (FAMILY_CLOCK, LAW_SPRING_TOE): apex_map_clock_toe,
    (FAMILY_CONSERVATIVE, LAW_SPRING): apex_map_conservative,
    (FAMILY_CLOCK, LAW_SPRING): apex_map_clock,
    (FAMILY_CONSERVATIVE, LAW_PRBM): apex_map_conservative_prbm,
    (FAMILY_CLOCK, LAW_PRBM): apex_map_clock_prbm,
}
