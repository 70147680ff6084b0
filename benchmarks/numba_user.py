"""Strides written the way a user would with numba: the benchmark's compiled baseline.

The same two strides as ``scipy_user.py`` (the clock-driven C-leg and the conservative SLIP
of ``examples/human.toml``), apex to apex, compiled with numba and knowing nothing of
springleg:

- the stance integrated with the Dormand-Prince 8(5,3) pair (DOP853; Hairer, Norsett and
  Wanner, "Solving Ordinary Differential Equations I", 2nd ed., sec. II.10), its published
  coefficients read from scipy, with Hairer's error norm, the standard step control (safety
  0.9, factors 0.2 to 10 as scipy's, no growth right after a rejection) and Hairer's
  first-step rule;
- the end of stance located on the 7th-order dense output (regula falsi, Anderson-Bjorck);
- flight in closed form.

It is what the issue calls a compiled stride at the neighbourhood of this machine's limit: a
small stance right-hand side, no outcome codes, records or statistics.  The benchmark times a
run of strides, each from the last one's apex, as ``simulate()`` does.
"""

from __future__ import annotations

import math

import numba as nb
import numpy as np
from scipy.integrate._ivp import dop853_coefficients as _c

A = np.ascontiguousarray(_c.A, dtype=np.float64)
B = np.ascontiguousarray(_c.B, dtype=np.float64)
C = np.ascontiguousarray(_c.C, dtype=np.float64)
E3 = np.ascontiguousarray(_c.E3, dtype=np.float64)
E5 = np.ascontiguousarray(_c.E5, dtype=np.float64)
D = np.ascontiguousarray(_c.D, dtype=np.float64)


# rows of the work array W (n columns: the state's components)
K0 = 0  # 16 stages (12 of the step, 3 more for the dense output)
Y, F, YN, FN, TMP = 16, 17, 18, 19, 20
DENSE = 21  # 7 rows: the dense output's coefficients
N_ROWS = 28


@nb.njit
def _norm(W, iv, rtol, atol, n):
    s = 0.0
    for i in range(n):
        a = W[iv, i] / (atol + rtol * abs(W[Y, i]))
        s += a * a
    return math.sqrt(s / n)


@nb.njit
def _interpolate(W, x, n):
    """The dense output at the fraction x of the step into row TMP."""
    for i in range(n):
        acc = 0.0
        for k in range(7):
            acc += W[DENSE + 6 - k, i]
            acc *= x if k % 2 == 0 else 1.0 - x
        W[TMP, i] = W[Y, i] + acc


@nb.njit
def _stage_state(W, s, h, n):
    for i in range(n):
        acc = 0.0
        for j in range(s):
            acc += A[s, j] * W[K0 + j, i]
        W[TMP, i] = W[Y, i] + h * acc


def make_stance(rhs, guard, n):
    """``stance(p, W, t_max, rtol, atol)`` for an ``n``-component state: integrates the state
    in row Y of W from t = 0 until ``guard(t, W, row, p)`` crosses zero upwards (the state at
    the event is left in row Y) or t reaches t_max, and returns (t, steps).
    ``rhs(t, W, row, p, out_row)`` writes the derivative of a row's state to another row.
    The state's size, the right-hand side and the guard are compile-time constants."""

    @nb.njit
    def stance(p, W, t_max, rtol, atol):
        return _stance(rhs, guard, n, p, W, t_max, rtol, atol)

    return stance


@nb.njit(inline="always")
def _stance(rhs, guard, n, p, W, t_max, rtol, atol):
    rhs(0.0, W, Y, p, F)
    # Hairer's first step
    d0 = _norm(W, Y, rtol, atol, n)
    d1 = _norm(W, F, rtol, atol, n)
    h0 = 1e-6 if d0 < 1e-5 or d1 < 1e-5 else 0.01 * d0 / d1
    for i in range(n):
        W[TMP, i] = W[Y, i] + h0 * W[F, i]
    rhs(h0, W, TMP, p, FN)
    for i in range(n):
        W[FN, i] = (W[FN, i] - W[F, i]) / h0
    d2 = _norm(W, FN, rtol, atol, n)
    big = max(d1, d2)
    h1 = max(1e-6, h0 * 1e-3) if big <= 1e-15 else (0.01 / big) ** (1.0 / 8.0)
    h = min(100.0 * h0, h1)
    t = 0.0
    steps = 0
    rejected = False
    g0 = guard(t, W, Y, p)
    if g0 >= 0.0:
        g0 = -1e-300  # starting on the guard: armed from the start
    while steps < 100_000:
        steps += 1
        last = t + h >= t_max
        if last:
            h = t_max - t
        for i in range(n):
            W[K0, i] = W[F, i]
        for s in range(1, 12):
            _stage_state(W, s, h, n)
            rhs(t + C[s] * h, W, TMP, p, K0 + s)
        for i in range(n):
            acc = 0.0
            for j in range(12):
                acc += B[j] * W[K0 + j, i]
            W[YN, i] = W[Y, i] + h * acc
        rhs(t + h, W, YN, p, FN)
        s5 = 0.0
        s3 = 0.0
        for i in range(n):
            W[K0 + 12, i] = W[FN, i]
            a5 = 0.0
            a3 = 0.0
            for j in range(13):
                a5 += E5[j] * W[K0 + j, i]
                a3 += E3[j] * W[K0 + j, i]
            sc = atol + rtol * max(abs(W[Y, i]), abs(W[YN, i]))
            s5 += (a5 / sc) ** 2
            s3 += (a3 / sc) ** 2
        err = 0.0 if s5 == 0.0 else abs(h) * s5 / math.sqrt((s5 + 0.01 * s3) * n)
        if not err <= 1.0:  # rejected (a non-finite step too)
            h *= 0.2 if not math.isfinite(err) else max(0.2, 0.9 * err ** (-1.0 / 8.0))
            rejected = True
            continue
        g1 = guard(t + h, W, YN, p)
        if g1 >= 0.0:
            # the dense output's three more stages, then regula falsi on the interpolant
            for s in range(13, 16):
                _stage_state(W, s, h, n)
                rhs(t + C[s] * h, W, TMP, p, K0 + s)
            for i in range(n):
                dy = W[YN, i] - W[Y, i]
                W[DENSE, i] = dy
                W[DENSE + 1, i] = h * W[F, i] - dy
                W[DENSE + 2, i] = 2.0 * dy - h * (W[FN, i] + W[F, i])
                for r in range(4):
                    acc = 0.0
                    for j in range(16):
                        acc += D[r, j] * W[K0 + j, i]
                    W[DENSE + 3 + r, i] = h * acc
            lo, hi, glo, ghi = 0.0, 1.0, g0, g1
            x = 1.0
            side = 0
            for _ in range(60):
                x_old = x
                x = lo - glo * (hi - lo) / (ghi - glo)
                _interpolate(W, x, n)
                if abs(x - x_old) * h <= 1e-13:
                    break
                g = guard(t + x * h, W, TMP, p)
                if g == 0.0:
                    break
                # Anderson-Bjorck: the end kept twice in a row has its value scaled down
                if g > 0.0:
                    if side == 1:
                        m = 1.0 - g / ghi
                        glo *= m if m > 0.0 else 0.5
                    hi, ghi, side = x, g, 1
                else:
                    if side == -1:
                        m = 1.0 - g / glo
                        ghi *= m if m > 0.0 else 0.5
                    lo, glo, side = x, g, -1
            for i in range(n):
                W[Y, i] = W[TMP, i]
            return t + x * h, steps
        t += h
        for i in range(n):
            W[Y, i] = W[YN, i]
            W[F, i] = W[FN, i]
        g0 = g1
        if last:
            return t, steps
        grow = 10.0 if err == 0.0 else min(10.0, max(0.2, 0.9 * err ** (-1.0 / 8.0)))
        h *= min(1.0, grow) if rejected else grow  # no growth right after a rejection
        rejected = False
    return t, steps


# ------------------------------------------------------------ the conservative SLIP


@nb.njit
def _slip_rhs(t, W, iy, p, io):
    M, g, k, l0 = p[0], p[1], p[2], p[3]
    dx, y = W[iy, 0], W[iy, 1]
    r = math.sqrt(dx * dx + y * y)
    f = k * (l0 - r) / (M * r)
    W[io, 0] = W[iy, 2]
    W[io, 1] = W[iy, 3]
    W[io, 2] = f * dx
    W[io, 3] = -g + f * y


@nb.njit
def _slip_liftoff(t, W, iy, p):
    return math.sqrt(W[iy, 0] ** 2 + W[iy, 1] ** 2) - p[3]


_slip_stance = make_stance(_slip_rhs, _slip_liftoff, 4)


@nb.njit
def _slip_run(p, height, speed, n, rtol, atol, out):
    g, l0, theta0 = p[1], p[3], p[4]
    y_td = l0 * math.cos(theta0)
    W = np.zeros((N_ROWS, 4))
    steps = 0
    for i in range(n):
        if not height > y_td:
            return steps, i  # the runner fell: no touchdown
        vy = -math.sqrt(2.0 * g * (height - y_td))
        W[Y, 0] = -l0 * math.sin(theta0)
        W[Y, 1] = y_td
        W[Y, 2] = speed
        W[Y, 3] = vy
        _, k_steps = _slip_stance(p, W, 10.0, rtol, atol)
        steps += k_steps
        y, vy = W[Y, 1], W[Y, 3]
        height = y + vy * vy / (2.0 * g) if vy > 0.0 else y
        speed = W[Y, 2]
        out[i, 0] = height
        out[i, 1] = speed
    return steps, n


def make_numba_conservative_run(M, g, k, l0, theta0, rtol=1e-9, atol=1e-9):
    """``run(height, speed, n)``: the apexes of up to n strides from an apex (an array of
    (height, speed) rows, one a stride run), and the integration steps they took; the run
    ends early where the runner falls (an apex below the touchdown height)."""
    p = np.array([M, g, k, l0, theta0], dtype=np.float64)

    def run(height, speed, n):
        out = np.empty((n, 2))
        steps, done = _slip_run(p, height, speed, n, rtol, atol, out)
        return out[:done], steps

    return run


# ------------------------------------------------------------ the clock-driven C-leg


@nb.njit
def _clock_rhs(t, W, iy, p, io):
    M, g, b, w, k0, c2, rl, phi0 = p[0], p[1], p[2], p[3], p[4], p[5], p[6], p[7]
    r, rd = W[iy, 0], W[iy, 1]
    phi = -phi0 + w * t
    l0 = 2.0 * rl * math.cos(phi)
    k = k0 * math.cos(c2 * (phi + phi0))
    W[io, 0] = rd
    W[io, 1] = r * w * w - g * math.cos(phi) + k / M * (l0 - r) - b / M * rd


@nb.njit
def _clock_liftoff(t, W, iy, p):
    return W[iy, 0] - 2.0 * p[6] * math.cos(-p[7] + p[3] * t)


_clock_stance = make_stance(_clock_rhs, _clock_liftoff, 2)


@nb.njit
def _clock_run(p, height, speed, n, rtol, atol, out):
    g, w, rl, phi0 = p[1], p[3], p[6], p[7]
    y_td = 2.0 * rl * math.cos(phi0) * math.cos(phi0)
    W = np.zeros((N_ROWS, 2))
    steps = 0
    t_sweep = 2.0 * phi0 / w  # the sweep's end: phi = +phi0
    for i in range(n):
        if not height > y_td:
            return steps, i  # the runner fell: no touchdown
        vy = -math.sqrt(2.0 * g * (height - y_td))
        phi = -phi0
        W[Y, 0] = 2.0 * rl * math.cos(phi)
        W[Y, 1] = speed * math.sin(phi) + vy * math.cos(phi)
        t_lo, k_steps = _clock_stance(p, W, t_sweep, rtol, atol)
        steps += k_steps
        r, rd = W[Y, 0], W[Y, 1]
        phi = -phi0 + w * t_lo
        vx = rd * math.sin(phi) + r * w * math.cos(phi)
        vy = rd * math.cos(phi) - r * w * math.sin(phi)
        y = r * math.cos(phi)
        height = y + vy * vy / (2.0 * g) if vy > 0.0 else y
        speed = vx
        out[i, 0] = height
        out[i, 1] = speed
    return steps, n


def make_numba_clock_run(M, g, b, w, k0, c2, rl, phi0, rtol=1e-9, atol=1e-9):
    """``run(height, speed, n)`` of the clock-driven C-leg (as ``scipy_user.make_stride``)."""
    p = np.array([M, g, b, w, k0, c2, rl, phi0], dtype=np.float64)

    def run(height, speed, n):
        out = np.empty((n, 2))
        steps, done = _clock_run(p, height, speed, n, rtol, atol, out)
        return out[:done], steps

    return run
