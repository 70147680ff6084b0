"""What a run writes: dense samples, the final state, and the finite-state rule at its end."""

from __future__ import annotations

import math

from springleg._kernels._jit import njit
from springleg._kernels.layout import (
    D_FOOT_X,
    D_PHASE,
    D_T,
    D_VX,
    D_VY,
    D_X,
    D_Y,
    F_PHASE,
    F_STEP,
    F_T,
    F_VX,
    F_VY,
    F_X,
    F_Y,
    OUT_NON_FINITE,
    PHASE_FLIGHT,
)


@njit
def dense_row(dense, nd, t, x, yb, vx, vy, phase, foot):
    """Sample ``nd`` (if ``dense`` has room for it); returns the samples counted so far."""
    if nd < dense.shape[0]:
        row = dense[nd]
        row[D_T] = t
        row[D_X] = x
        row[D_Y] = yb
        row[D_VX] = vx
        row[D_VY] = vy
        row[D_PHASE] = phase
        row[D_FOOT_X] = foot
    return nd + 1


@njit
def dense_flight(dense, nd, g, t0, x0, y0, vx, vy0, t1, dt):
    """Closed-form flight samples on [t0, t1) every dt (eq. 1)."""
    if dense.shape[0] == 0 or dt <= 0.0:
        return nd
    n = int(math.floor((t1 - t0) / dt))
    for j in range(n + 1):
        s = j * dt
        if t0 + s >= t1:
            break
        nd = dense_row(
            dense,
            nd,
            t0 + s,
            x0 + vx * s,
            y0 + vy0 * s - 0.5 * g * s * s,
            vx,
            vy0 - g * s,
            PHASE_FLIGHT,
            math.nan,
        )
    return nd


@njit
def set_final(final, t, x, yb, vx, vy, phase):
    """The state where the run ended."""
    final[F_T] = t
    final[F_X] = x
    final[F_Y] = yb
    final[F_VX] = vx
    final[F_VY] = vy
    final[F_PHASE] = phase


@njit
def all_finite(a):
    """Whether every entry of ``a`` is finite."""
    for j in range(a.shape[0]):
        if not math.isfinite(a[j]):
            return False
    return True


@njit
def end(code, n_done, nd, final, h, t0, x0, y0, vx0, vy0):
    """Return from a run, never with a non-finite final state: if the state where the run
    ended overflowed (extreme parameters), the run ends with OUT_NON_FINITE at the start of
    the stride (t0, ... : the last finite state, an apex or the initial state)."""
    final[F_STEP] = h
    if not all_finite(final[:F_PHASE]):
        set_final(final, t0, x0, y0, vx0, vy0, PHASE_FLIGHT)
        return OUT_NON_FINITE, n_done, nd
    return code, n_done, nd
