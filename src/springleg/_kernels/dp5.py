"""The Dormand-Prince 5(4) method: step, error norm, step control and event location.

Coefficients: J. R. Dormand and P. J. Prince, "A family of embedded Runge-Kutta formulae",
J. Comput. Appl. Math. 6 (1980) 19-26 (the 5th-order solution is propagated, FSAL).
"""

from __future__ import annotations

import math

from springleg._kernels import families, work
from springleg._kernels._jit import njit
from springleg._kernels.control import Controller
from springleg._kernels.events import newton_update

SAFETY = 0.9
MIN_FACTOR = 0.2
MAX_FACTOR = 5.0
EXPONENT = 1.0 / 5.0  # 1 / (order of the error estimate + 1)

C2, C3, C4, C5 = 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0
A21 = 1.0 / 5.0
A31, A32 = 3.0 / 40.0, 9.0 / 40.0
A41, A42, A43 = 44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0
A51, A52, A53, A54 = 19372.0 / 6561.0, -25360.0 / 2187.0, 64448.0 / 6561.0, -212.0 / 729.0
A61, A62, A63, A64, A65 = (
    9017.0 / 3168.0,
    -355.0 / 33.0,
    46732.0 / 5247.0,
    49.0 / 176.0,
    -5103.0 / 18656.0,
)
B1, B3, B4, B5, B6 = 35.0 / 384.0, 500.0 / 1113.0, 125.0 / 192.0, -2187.0 / 6784.0, 11.0 / 84.0
# difference between the 5th- and 4th-order weights
E1 = 71.0 / 57600.0
E3 = -71.0 / 16695.0
E4 = 71.0 / 1920.0
E5 = -17253.0 / 339200.0
E6 = 22.0 / 525.0
E7 = -1.0 / 40.0


@njit(inline=True)
def controller():
    """The step controller of the method."""
    return Controller(SAFETY, MIN_FACTOR, MAX_FACTOR, EXPONENT)


@njit(inline=True)
def step(family, law, P, T, phi_td, t, W, h, iyn, ifn):
    """One Dormand-Prince step of size h from the state (t, W[Y]) with its flow in W[F].

    Writes the 5th-order solution to row ``iyn`` of W, f at it to row ``ifn`` (FSAL) and the
    embedded error estimate of the dynamic components to row YE.  The stages k2..k6 are rows
    K0..K0 + 4, the stage state row K0 + 5.  The components past ``n_dynamic(family)`` are
    quadratures (works) that no flow reads, so their intermediate stage values are never
    formed: only their final combination.
    """
    n = W.shape[1]
    nd = families.n_dynamic(family, law)
    y = work.Y
    f0 = work.F
    k2 = work.K0
    k3 = work.K0 + 1
    k4 = work.K0 + 2
    k5 = work.K0 + 3
    k6 = work.K0 + 4
    tmp = work.K0 + 5
    for i in range(nd):
        W[tmp, i] = W[y, i] + h * A21 * W[f0, i]
    families.flow(family, law, P, T, phi_td, t + C2 * h, W, tmp, k2)
    for i in range(nd):
        W[tmp, i] = W[y, i] + h * (A31 * W[f0, i] + A32 * W[k2, i])
    families.flow(family, law, P, T, phi_td, t + C3 * h, W, tmp, k3)
    for i in range(nd):
        W[tmp, i] = W[y, i] + h * (A41 * W[f0, i] + A42 * W[k2, i] + A43 * W[k3, i])
    families.flow(family, law, P, T, phi_td, t + C4 * h, W, tmp, k4)
    for i in range(nd):
        W[tmp, i] = W[y, i] + h * (
            A51 * W[f0, i] + A52 * W[k2, i] + A53 * W[k3, i] + A54 * W[k4, i]
        )
    families.flow(family, law, P, T, phi_td, t + C5 * h, W, tmp, k5)
    for i in range(nd):
        W[tmp, i] = W[y, i] + h * (
            A61 * W[f0, i] + A62 * W[k2, i] + A63 * W[k3, i] + A64 * W[k4, i] + A65 * W[k5, i]
        )
    families.flow(family, law, P, T, phi_td, t + h, W, tmp, k6)
    for i in range(n):
        W[iyn, i] = W[y, i] + h * (
            B1 * W[f0, i] + B3 * W[k3, i] + B4 * W[k4, i] + B5 * W[k5, i] + B6 * W[k6, i]
        )
    families.flow(family, law, P, T, phi_td, t + h, W, iyn, ifn)
    for i in range(nd):
        W[work.YE, i] = h * (
            E1 * W[f0, i] + E3 * W[k3, i] + E4 * W[k4, i] + E5 * W[k5, i] + E6 * W[k6, i]
            + E7 * W[ifn, i]
        )  # fmt: skip


@njit(inline=True)
def error(W, n_err, rtol, atol, h):
    """RMS of the error estimate (row YE of W) of the step from W[Y] to W[YN] over the first
    ``n_err`` components, scaled by tolerance."""
    acc = 0.0
    for i in range(n_err):
        sc = atol + rtol * max(abs(W[work.Y, i]), abs(W[work.YN, i]))
        e = W[work.YE, i] / sc
        acc += e * e
    return math.sqrt(acc / n_err)


@njit(borrows=True)
def locate(family, law, P, T, phi_td, t, W, i, ga, hb, h_guess, tol, max_iter, h):
    """Root of guard ``i`` in a step from (t, y): safeguarded Newton on real sub-steps.

    Each trial time is reached by a Dormand-Prince step of that length from the step start
    (into rows YT, FT of W), so the located state lies on the integrator's own solution; the
    guard's time derivative along the flow gives the Newton step, and the bracket [0, hb]
    (guard < 0 at 0, >= 0 at hb) keeps every iterate inside.  The first trial is ``h_guess``,
    the root of the guard's cubic interpolant.  Returns (the sub-step length of the event to
    ``tol``, or -1 if the interpolant's hint of a crossing was a false alarm; the iterations
    spent).
    """
    yt = work.YT
    ft = work.FT
    gt = work.GUARD_T
    dgt = work.RATE_T
    step(family, law, P, T, phi_td, t, W, hb, yt, ft)
    families.guards(family, law, P, T, phi_td, t + hb, W, yt, ft, gt, dgt)
    gb = W[gt, i]
    if not gb >= 0.0:
        return -1.0, 1
    ha = 0.0
    h = h_guess if 0.0 < h_guess < hb else 0.5 * hb
    for it in range(max_iter):
        step(family, law, P, T, phi_td, t, W, h, yt, ft)
        families.guards(family, law, P, T, phi_td, t + h, W, yt, ft, gt, dgt)
        hn, ha, ga, hb, gb, done = newton_update(h, W[gt, i], W[dgt, i], ha, ga, hb, gb, tol)
        if done:
            return hn, it + 2
        h = hn
    return hb, max_iter + 1


@njit(borrows=True)
def advance_to(family, law, P, T, phi_td, t, W, he, h):
    """The state and its derivative a sub-step ``he`` into the step of size h, into rows YN
    and FN: a real step of that length, on the integrator's own solution."""
    if he == h:
        return
    step(family, law, P, T, phi_td, t, W, he, work.YN, work.FN)


@njit(borrows=True)
def prepare_dense(family, law, P, T, phi_td, t, W, h):
    """Nothing to prepare: events are located on real sub-steps."""
    return None
