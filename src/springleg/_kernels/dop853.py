"""The Dormand-Prince 8(5,3) method: step, error norm, step control, dense output and events.

E. Hairer, S. P. Norsett and G. Wanner, "Solving Ordinary Differential Equations I", 2nd ed.,
Springer (1993), sec. II.10 (DOP853): 12 stages, first same as last, an error estimate that
blends the 5th- and 3rd-order embedded solutions, and a 7th-order dense output from three more
stages.  The coefficients are the published ones, as scipy holds them
(``scipy.integrate._ivp.dop853_coefficients``), read once at import.

Events are located on the dense output: the interpolant's state, with the flow evaluated there
for the guards' time derivatives, drives a safeguarded Newton iteration, so that an iterate
costs one flow evaluation instead of a 12-stage step; one real step to the located time then
puts the event's state on the integrator's own solution.
"""

from __future__ import annotations

import importlib.util
import math
from pathlib import Path

import numpy as np

from springleg._kernels import families, work
from springleg._kernels._jit import njit
from springleg._kernels.control import Controller
from springleg._kernels.events import newton_update


def _coefficients():
    """scipy's table of the DOP853 coefficients, read from its file: importing it through
    ``scipy.integrate`` would load all of that package (half a second at start-up)."""
    spec = importlib.util.find_spec("scipy")
    path = Path(spec.origin).parent / "integrate" / "_ivp" / "dop853_coefficients.py"
    try:
        file_spec = importlib.util.spec_from_file_location("_springleg_dop853", path)
        module = importlib.util.module_from_spec(file_spec)
        file_spec.loader.exec_module(module)
        return module
    except (OSError, ImportError):  # a scipy laid out otherwise: the public route
        from scipy.integrate._ivp import dop853_coefficients

        return dop853_coefficients


_c = _coefficients()
N_STAGES = 12
A = np.ascontiguousarray(_c.A, dtype=np.float64)  # (16, 16), rows 13-15: dense output
B = np.ascontiguousarray(_c.B, dtype=np.float64)
C = np.ascontiguousarray(_c.C, dtype=np.float64)
E3 = np.ascontiguousarray(_c.E3, dtype=np.float64)
E5 = np.ascontiguousarray(_c.E5, dtype=np.float64)
D = np.ascontiguousarray(_c.D, dtype=np.float64)  # (4, 16)

TMP = work.K0 + 15  # scratch row for stage states (a dense-output stage, formed later)

SAFETY = 0.9
MIN_FACTOR = 0.2
MAX_FACTOR = 10.0
EXPONENT = 1.0 / 8.0  # 1 / (order of the error estimate + 1)


@njit(inline=True)
def controller():
    """The step controller of the method."""
    return Controller(SAFETY, MIN_FACTOR, MAX_FACTOR, EXPONENT)


@njit(inline=True)
def _stage(family, law, P, T, phi_td, t, W, h, s, nd):
    """Stage ``s`` into row K0 + s of W: the flow at t + C[s] h and y + h sum_j A[s, j] K[j].
    Only the dynamic components of the stage state are formed (the quadratures are read by
    no flow); the state goes to row TMP."""
    for i in range(nd):
        acc = 0.0
        for j in range(s):
            acc += A[s, j] * W[work.K0 + j, i]
        W[TMP, i] = W[work.Y, i] + h * acc
    families.flow(family, law, P, T, phi_td, t + C[s] * h, W, TMP, work.K0 + s)


@njit(inline=True)
def step(family, law, P, T, phi_td, t, W, h, iyn, ifn):
    """One DOP853 step of size h from the state (t, W[Y]) with its flow in W[F].

    Writes the 8th-order solution to row ``iyn`` of W, f at it to row ``ifn`` (FSAL, also
    stage 12) and the 5th- and 3rd-order error estimates (without the factor h) to rows YE and
    YE + 1.  The stages are rows K0..K0 + 15; row K0 + 15 serves as scratch for stage states.
    """
    n = W.shape[1]
    nd = families.n_dynamic(family, law)
    for i in range(n):
        W[work.K0, i] = W[work.F, i]
    for s in range(1, N_STAGES):
        _stage(family, law, P, T, phi_td, t, W, h, s, nd)
    for i in range(n):
        acc = 0.0
        for j in range(N_STAGES):
            acc += B[j] * W[work.K0 + j, i]
        W[iyn, i] = W[work.Y, i] + h * acc
    families.flow(family, law, P, T, phi_td, t + h, W, iyn, ifn)
    for i in range(n):
        W[work.K0 + N_STAGES, i] = W[ifn, i]
    for i in range(nd):
        a5 = 0.0
        a3 = 0.0
        for j in range(N_STAGES + 1):
            a5 += E5[j] * W[work.K0 + j, i]
            a3 += E3[j] * W[work.K0 + j, i]
        W[work.YE, i] = a5
        W[work.YE + 1, i] = a3


@njit(inline=True)
def error(W, n_err, rtol, atol, h):
    """The DOP853 error norm of the step from W[Y] to W[YN]: |h| e5^2 / sqrt(n (e5^2 +
    0.01 e3^2)), each e the RMS-free sum of squares of its estimate scaled by the tolerance
    (Hairer et al., sec. II.10)."""
    s5 = 0.0
    s3 = 0.0
    for i in range(n_err):
        sc = atol + rtol * max(abs(W[work.Y, i]), abs(W[work.YN, i]))
        a = W[work.YE, i] / sc
        b = W[work.YE + 1, i] / sc
        s5 += a * a
        s3 += b * b
    if s5 == 0.0 and s3 == 0.0:
        return 0.0
    return abs(h) * s5 / math.sqrt((s5 + 0.01 * s3) * n_err)


@njit(borrows=True)
def prepare_dense(family, law, P, T, phi_td, t, W, h):
    """The 7th-order dense output of the step just taken (its three extra stages, then the
    coefficients into W[D0:D0 + 7])."""
    n = W.shape[1]
    K0 = work.K0
    D0 = work.D0
    for s in range(N_STAGES + 1, work.N_STAGES):
        for i in range(n):
            acc = 0.0
            for j in range(s):
                acc += A[s, j] * W[K0 + j, i]
            W[work.YT, i] = W[work.Y, i] + h * acc
        families.flow(family, law, P, T, phi_td, t + C[s] * h, W, work.YT, K0 + s)
    for i in range(n):
        dy = W[work.YN, i] - W[work.Y, i]
        W[D0, i] = dy
        W[D0 + 1, i] = h * W[work.F, i] - dy
        W[D0 + 2, i] = 2.0 * dy - h * (W[work.FN, i] + W[work.F, i])
        for r in range(4):
            acc = 0.0
            for j in range(work.N_STAGES):
                acc += D[r, j] * W[K0 + j, i]
            W[D0 + 3 + r, i] = h * acc


@njit(borrows=True)
def interpolate(W, x, io):
    """The dense output at the fraction x of the step into row ``io`` of W."""
    n = W.shape[1]
    for i in range(n):
        acc = 0.0
        for k in range(work.N_DENSE_COEF):
            acc += W[work.D0 + work.N_DENSE_COEF - 1 - k, i]
            acc *= x if k % 2 == 0 else 1.0 - x
        W[io, i] = W[work.Y, i] + acc


@njit(borrows=True)
def _trial(family, law, P, T, phi_td, t, W, h, s):
    """State, flow and guards at the sub-step s of the step of size h (into rows YT, FT,
    GUARD_T and RATE_T of W)."""
    interpolate(W, s / h, work.YT)
    families.flow(family, law, P, T, phi_td, t + s, W, work.YT, work.FT)
    families.guards(
        family, law, P, T, phi_td, t + s, W, work.YT, work.FT, work.GUARD_T, work.RATE_T
    )


@njit(borrows=True)
def locate(family, law, P, T, phi_td, t, W, i, ga, hb, h_guess, tol, max_iter, h):
    """Root of guard ``i`` in the step of size h from (t, y), on the dense output.

    The bracket [0, hb] (guard < 0 at 0, >= 0 at hb) keeps every iterate of the safeguarded
    Newton iteration inside; the first trial is ``h_guess``, the root of the guard's cubic
    interpolant.  Returns (the sub-step length of the event to ``tol``, or -1 if the
    interpolant's hint of a crossing was a false alarm; the iterations spent).
    """
    _trial(family, law, P, T, phi_td, t, W, h, hb)
    gb = W[work.GUARD_T, i]
    if not gb >= 0.0:
        return -1.0, 1
    ha = 0.0
    s = h_guess if 0.0 < h_guess < hb else 0.5 * hb
    for it in range(max_iter):
        _trial(family, law, P, T, phi_td, t, W, h, s)
        g = W[work.GUARD_T, i]
        dg = W[work.RATE_T, i]
        sn, ha, ga, hb, gb, done = newton_update(s, g, dg, ha, ga, hb, gb, tol)
        if done:
            return sn, it + 2
        s = sn
    return hb, max_iter + 1


@njit(borrows=True)
def advance_to(family, law, P, T, phi_td, t, W, he, h):
    """The state and its derivative a sub-step ``he`` into the step of size h, into rows YN
    and FN: a real step of that length, so that the event's state lies on the 8th-order
    solution (the dense output, one order lower, only locates it)."""
    if he == h:
        return
    step(family, law, P, T, phi_td, t, W, he, work.YN, work.FN)
