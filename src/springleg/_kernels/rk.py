"""Dormand-Prince 5(4) step, error norm, and the guard-crossing test used for events.

Coefficients: J. R. Dormand and P. J. Prince, "A family of embedded Runge-Kutta formulae",
J. Comput. Appl. Math. 6 (1980) 19-26 (the 5th-order solution is propagated, FSAL).
"""

from __future__ import annotations

import math

from springleg._kernels._jit import njit
from springleg._kernels.stance import n_dynamic, rhs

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


@njit
def dp5_step(family, law, P, T, phi_td, t, y, f0, h, K, ynew, fnew, yerr):
    """One Dormand-Prince step of size h from (t, y) with f0 = f(t, y).

    Writes the 5th-order solution to ``ynew``, f at it to ``fnew`` (FSAL) and the embedded
    error estimate of the dynamic components to ``yerr``.  ``K`` is a (6, n) work array.
    The components past ``n_dynamic(family)`` are quadratures (works) that no flow reads, so
    their intermediate stage values are never formed: only their final combination.
    """
    n = y.shape[0]
    nd = n_dynamic(family, law)
    k2 = K[0]
    k3 = K[1]
    k4 = K[2]
    k5 = K[3]
    k6 = K[4]
    tmp = K[5]
    for i in range(nd):
        tmp[i] = y[i] + h * A21 * f0[i]
    rhs(family, law, P, T, phi_td, t + C2 * h, tmp, k2)
    for i in range(nd):
        tmp[i] = y[i] + h * (A31 * f0[i] + A32 * k2[i])
    rhs(family, law, P, T, phi_td, t + C3 * h, tmp, k3)
    for i in range(nd):
        tmp[i] = y[i] + h * (A41 * f0[i] + A42 * k2[i] + A43 * k3[i])
    rhs(family, law, P, T, phi_td, t + C4 * h, tmp, k4)
    for i in range(nd):
        tmp[i] = y[i] + h * (A51 * f0[i] + A52 * k2[i] + A53 * k3[i] + A54 * k4[i])
    rhs(family, law, P, T, phi_td, t + C5 * h, tmp, k5)
    for i in range(nd):
        tmp[i] = y[i] + h * (A61 * f0[i] + A62 * k2[i] + A63 * k3[i] + A64 * k4[i] + A65 * k5[i])
    rhs(family, law, P, T, phi_td, t + h, tmp, k6)
    for i in range(n):
        ynew[i] = y[i] + h * (B1 * f0[i] + B3 * k3[i] + B4 * k4[i] + B5 * k5[i] + B6 * k6[i])
    rhs(family, law, P, T, phi_td, t + h, ynew, fnew)
    for i in range(nd):
        yerr[i] = h * (
            E1 * f0[i] + E3 * k3[i] + E4 * k4[i] + E5 * k5[i] + E6 * k6[i] + E7 * fnew[i]
        )


@njit
def error_norm(y, ynew, yerr, n_err, rtol, atol):
    """RMS of the error estimate over the first ``n_err`` components, scaled by tolerance."""
    acc = 0.0
    for i in range(n_err):
        sc = atol + rtol * max(abs(y[i]), abs(ynew[i]))
        e = yerr[i] / sc
        acc += e * e
    return math.sqrt(acc / n_err)


@njit
def _hermite(s, g0, d0, g1, d1, h):
    s2 = s * s
    s3 = s2 * s
    return (
        (2.0 * s3 - 3.0 * s2 + 1.0) * g0
        + (s3 - 2.0 * s2 + s) * h * d0
        + (-2.0 * s3 + 3.0 * s2) * g1
        + (s3 - s2) * h * d1
    )


@njit
def crossing_fraction(g0, d0, g1, d1, h):
    """Where in a step a guard first reaches zero from below, or -1 if it does not.

    ``g0, g1`` are the guard at the ends of a step of size ``h``, ``d0, d1`` its time
    derivatives there.  Besides a sign change between the ends, the cubic Hermite interpolant
    of the guard is checked at its interior extrema, so that a guard which rises above zero
    and falls back inside one step (two crossings, which end-point tests miss; scipy issue
    9228) is found.  Returns the fraction s in (0, 1] of the step by which the guard has
    crossed: the caller brackets the root on [0, s h].  A guard that is not strictly negative
    at the start of the step never fires.
    """
    if not g0 < 0.0:
        return -1.0
    # p'(s) = a s^2 + b s + c for the cubic Hermite interpolant p of the guard
    a = 6.0 * g0 + 3.0 * h * d0 - 6.0 * g1 + 3.0 * h * d1
    b = -6.0 * g0 - 4.0 * h * d0 + 6.0 * g1 - 2.0 * h * d1
    c = h * d0
    best = 2.0
    if a != 0.0:
        disc = b * b - 4.0 * a * c
        if disc >= 0.0:
            sq = math.sqrt(disc)
            q = -0.5 * (b + math.copysign(sq, b))
            r1 = q / a
            r2 = c / q if q != 0.0 else r1
            for s in (r1, r2):
                if 0.0 < s < 1.0 and _hermite(s, g0, d0, g1, d1, h) >= 0.0 and s < best:
                    best = s
    elif b != 0.0:
        s = -c / b
        if 0.0 < s < 1.0 and _hermite(s, g0, d0, g1, d1, h) >= 0.0:
            best = s
    if best <= 1.0:
        return best
    if g1 >= 0.0:
        return 1.0
    return -1.0


@njit
def hermite_root(g0, d0, g1, d1, h, s_end):
    """First zero in (0, s_end] of the cubic Hermite interpolant of a guard (bisection).

    ``crossing_fraction`` guarantees the interpolant is negative at 0 and >= 0 at ``s_end``;
    the root is a starting guess for locating the event on the integrator's solution.
    """
    lo = 0.0
    hi = s_end
    for _ in range(40):
        mid = 0.5 * (lo + hi)
        if _hermite(mid, g0, d0, g1, d1, h) >= 0.0:
            hi = mid
        else:
            lo = mid
    return 0.5 * (lo + hi)
