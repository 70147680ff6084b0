"""Strides written the way a user would, with scipy's solve_ivp: the baseline of the benchmark.

Two strides, apex to apex, each with events for touchdown, liftoff and apex and RK45 at
rtol = atol = 1e-9; neither knows anything of springleg:

- ``make_stride``: the clock-driven C-leg, eq. (4) with the C-leg rest length (eq. 5) and the
  cosine stiffness (eq. 11);
- ``make_conservative_stride``: the conservative SLIP of eqs. (1)-(2) (a point mass on a
  linear spring leg with a free pivot at the foot), as in ``examples/human.toml``.

``conservative_fixed_points`` is the user's version of a fixed-point search on the
conservative apex map (mesh search and brentq), the baseline of the stability map.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.integrate import solve_ivp


def flight_phase(g, y_td):
    """Ballistic flow and the touchdown and apex events, as solve_ivp wants them."""

    def flight(t, s):
        return [s[2], s[3], 0.0, -g]

    def touchdown(t, s):
        return s[1] - y_td

    touchdown.terminal, touchdown.direction = True, -1

    def apex(t, s):
        return s[3]

    apex.terminal, apex.direction = True, -1
    return flight, touchdown, apex


def make_stride(M, g, b, w, k0, c2, rl, phi0, rtol=1e-9, atol=1e-9, method="RK45"):
    y_td = 2 * rl * math.cos(phi0) * math.cos(phi0)

    flight, touchdown, apex = flight_phase(g, y_td)

    def stance(t, s):
        r, rd = s
        phi = -phi0 + w * t
        l0 = 2 * rl * math.cos(phi)
        k = k0 * math.cos(c2 * (phi + phi0))
        return [rd, r * w * w - g * math.cos(phi) + k / M * (l0 - r) - b / M * rd]

    def liftoff(t, s):
        return s[0] - 2 * rl * math.cos(-phi0 + w * t)

    liftoff.terminal, liftoff.direction = True, 1

    def sweep_end(t, s):
        return -phi0 + w * t - phi0

    sweep_end.terminal, sweep_end.direction = True, 1

    opts = {"rtol": rtol, "atol": atol, "method": method}

    def stride(height, speed):
        """Apex (height, speed) -> next apex (height, speed)."""
        s1 = solve_ivp(flight, (0, 10), [0, height, speed, 0], events=touchdown, **opts)
        x, y, vx, vy = s1.y_events[0][0]
        phi = -phi0
        l0 = 2 * rl * math.cos(phi)
        rd = vx * math.sin(phi) + vy * math.cos(phi)
        s2 = solve_ivp(stance, (0, 10), [l0, rd], events=[liftoff, sweep_end], **opts)
        te = [ev[0] for ev in s2.t_events if ev.size]
        t_lo = min(te)
        i = [j for j, ev in enumerate(s2.t_events) if ev.size and ev[0] == t_lo][0]
        r, rd = s2.y_events[i][0]
        phi = -phi0 + w * t_lo
        vx = rd * math.sin(phi) + r * w * math.cos(phi)
        vy = rd * math.cos(phi) - r * w * math.sin(phi)
        s3 = solve_ivp(flight, (0, 10), [0, r * math.cos(phi), vx, vy], events=apex, **opts)
        return float(s3.y_events[0][0][1]), float(s3.y_events[0][0][2])

    return stride


def conservative_stance(M, g, k, l0):
    """Eq. (2) in the foot frame, state (x - x_foot, y, vx, vy), with the liftoff event (leg
    back at its rest length) and the ground event (a fall)."""

    def stance(t, s):
        dx, y = s[0], s[1]
        r = math.hypot(dx, y)
        f = k * (l0 - r) / M
        return [s[2], s[3], f * dx / r, -g + f * y / r]

    def liftoff(t, s):
        return math.hypot(s[0], s[1]) - l0

    liftoff.terminal, liftoff.direction = True, 1

    def ground(t, s):
        return s[1]

    ground.terminal, ground.direction = True, -1
    return stance, liftoff, ground


def make_conservative_stride(M, g, k, l0, theta0, rtol=1e-9, atol=1e-9, method="RK45"):
    """The conservative SLIP's stride: apex (height, speed) -> next apex (height, speed)."""
    y_td = l0 * math.cos(theta0)
    flight, touchdown, apex = flight_phase(g, y_td)
    stance, liftoff, ground = conservative_stance(M, g, k, l0)
    opts = {"rtol": rtol, "atol": atol, "method": method}

    def stride(height, speed):
        s1 = solve_ivp(flight, (0, 10), [0, height, speed, 0], events=touchdown, **opts)
        x, y, vx, vy = s1.y_events[0][0]
        s2 = solve_ivp(
            stance, (0, 10), [-l0 * math.sin(theta0), y, vx, vy], events=[liftoff, ground], **opts
        )
        if s2.t_events[0].size == 0:
            raise RuntimeError(f"the runner fell from apex ({height}, {speed})")
        dx, y, vx, vy = s2.y_events[0][0]
        s3 = solve_ivp(flight, (0, 10), [0, y, vx, vy], events=apex, **opts)
        return float(s3.y_events[0][0][1]), float(s3.y_events[0][0][2])

    return stride


def conservative_fixed_points(M, g, k, l0, theta0, energy, mesh=24, rtol=1e-10, atol=1e-12):
    """Fixed points of the conservative SLIP apex map at ``energy``, the way a user would:
    solve_ivp for every phase, a mesh of apex heights, brentq, and a finite-difference
    multiplier.  Returns [(apex height, multiplier), ...]."""
    from scipy.optimize import brentq

    y_td = l0 * math.cos(theta0)
    opts = {"rtol": rtol, "atol": atol, "method": "RK45"}

    flight, touchdown, apex = flight_phase(g, y_td)
    stance, liftoff, ground = conservative_stance(M, g, k, l0)

    def apex_map(h):
        v2 = 2 * (energy / M - g * h)
        if v2 < 0 or h <= y_td:
            return math.nan
        v = math.sqrt(v2)
        s1 = solve_ivp(flight, (0, 10), [0, h, v, 0], events=touchdown, **opts)
        x, y, vx, vy = s1.y_events[0][0]
        s2 = solve_ivp(
            stance, (0, 10), [-l0 * math.sin(theta0), y, vx, vy], events=[liftoff, ground], **opts
        )
        if s2.t_events[0].size == 0:
            return math.nan
        dx, y, vx, vy = s2.y_events[0][0]
        if vy <= 0 or vx < 0:
            return math.nan
        return y + vy * vy / (2 * g)

    top = energy / (M * g)
    hs = np.linspace(y_td + 1e-9, top - 1e-9 * top, mesh)
    F = np.array([apex_map(h) - h for h in hs])
    out = []
    for i in range(mesh - 1):
        if np.isfinite(F[i]) and np.isfinite(F[i + 1]) and F[i] * F[i + 1] < 0:
            root = brentq(lambda h: apex_map(h) - h, hs[i], hs[i + 1], xtol=1e-12)
            d = 1e-5 * root
            slope = (apex_map(root + d) - apex_map(root - d)) / (2 * d)
            out.append((root, slope))
    return out


if __name__ == "__main__":
    import time

    for name, stride, apex in (
        (
            "clock-driven C-leg",
            make_stride(2.69, 9.8, 10.0, 4.19, 4200.0, 1.0, 0.0675, math.radians(20)),
            (0.15, 0.5),
        ),
        (
            "human-scale conservative runner",
            make_conservative_stride(80.0, 9.81, 20000.0, 1.0, math.radians(22)),
            (1.0, 5.0),
        ),
    ):
        t = time.perf_counter()
        for _ in range(20):
            out = stride(*apex)
        print(f"{name}: {out}, {(time.perf_counter() - t) / 20 * 1e3:.2f} ms per stride")
