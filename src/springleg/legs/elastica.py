"""Large-deflection (elastica) solver for a planar, inextensible Euler-Bernoulli beam.

A beam of unit length and unit bending stiffness (EI = 1), straight or with constant initial
curvature ``curvature`` = L / R, is clamped at the origin pointing along +x and loaded at its
free end by a force (fx, fy) (load index F L^2 / EI, components in the clamp frame, fixed in
direction) and a moment ``moment`` (M L / EI).  With arc length s, tangent angle theta and
bending moment m:

    x' = cos(theta),  y' = sin(theta),  theta' = curvature + m,  m' = fx sin(theta) - fy cos(theta)

with x = y = theta = 0 at s = 0 and m = moment at s = 1.  The two-point problem is solved by
shooting on m(0), Newton with the exact sensitivity (the variational equations), and load
stepping from zero load so that the solution followed is the one connected to the unloaded
beam.  Integration by scipy's DOP853 at rtol 1e-12: tip position and angle to about 1e-10.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.integrate import solve_ivp

from springleg import _validate as v
from springleg._solvers import CONVERGED, STAGNATED, ResidualTest
from springleg.errors import SpringlegError
from springleg.limits import MAX_LOAD_INDEX

# Newton on the root moment: the residual m(1) - M relative to the load, and the iterations
# allowed per load step; the shooting integrates at rtol 1e-12, so 1e-11 is reachable
RESIDUAL_RTOL = 1e-11
MAX_NEWTON = 50
# documented limits: the largest load index accepted, and the load steps one solve may take
MAX_LOAD_STEPS = 2000
MIN_LOAD_STEP = 1e-5


def _continuation(curvature, fx, fy, moment, load, steps) -> float:
    """Root moment at the full load, stepped from zero load along the connected branch."""
    x0, y0 = undeformed_point(curvature, 1.0)
    slope = moment + x0 * fy - y0 * fx  # linear theory: dm(0)/dlambda at zero load
    lam, m = 0.0, 0.0
    prev: tuple[float, float] | None = None
    dlam = 1.0 / steps if steps else min(1.0, 2.0 / max(load, 1e-300))
    for _ in range(MAX_LOAD_STEPS):
        dlam = min(dlam, 1.0 - lam)
        nxt = lam + dlam
        rate = slope if prev is None else (m - prev[1]) / (lam - prev[0])
        pred = m + rate * dlam
        scale = max(1.0, nxt * load)
        got, its = _newton(curvature, nxt * fx, nxt * fy, nxt * moment, pred, scale)
        # a converged corrector far from the predictor has jumped to another branch
        if got is None or abs(got - pred) > 0.25 * max(1.0, abs(rate * dlam)):
            dlam *= 0.5
            if dlam < MIN_LOAD_STEP:
                raise SpringlegError(
                    f"elastica: the load steps fail at {lam:.4g} of the load (a limit load "
                    "or a snap-through): reduce the load"
                )
            continue
        prev, lam, m = (lam, m), nxt, got
        if lam >= 1.0:
            return m
        if its <= 4:
            dlam *= 1.5
    raise SpringlegError(
        f"elastica: more than {MAX_LOAD_STEPS} load steps (reached {lam:.4g} of the load): "
        "reduce the load"
    )


@dataclass(frozen=True)
class ElasticaSolution:
    """Deformed beam: tip position, tip angle, root moment, and the shape on request.

    All in the unit beam's terms (length L = 1, EI = 1; see the module docstring).

    Parameters
    ----------
    curvature : float
        Initial curvature L / R (1).
    force : (float, float)
        End force (fx, fy), load index F L^2 / EI, in the clamp frame.
    moment : float
        End moment M L / EI.
    tip : (float, float)
        Tip position (x, y) (units of L).
    tip_angle : float
        Tangent angle at the tip (rad).
    root_moment : float
        Bending moment at the clamp, m(0) (units of EI / L).
    s : numpy.ndarray, optional
        Arc lengths of the shape's points (units of L), when asked for.
    shape : numpy.ndarray, optional
        (n, 3): x, y and theta at each of ``s``.
    """

    curvature: float
    force: tuple[float, float]
    moment: float
    tip: tuple[float, float]
    tip_angle: float  # tangent angle at the tip, rad
    root_moment: float  # m(0)
    s: np.ndarray | None = None
    shape: np.ndarray | None = None  # (n, 3): x, y, theta

    @property
    def undeformed_tip(self) -> tuple[float, float]:
        return undeformed_point(self.curvature, 1.0)

    @property
    def displacement(self) -> tuple[float, float]:
        """Tip displacement (u along the clamp direction, w across it)."""
        x0, y0 = self.undeformed_tip
        return self.tip[0] - x0, self.tip[1] - y0

    @property
    def rotation(self) -> float:
        """Change of the tip's direction (rad)."""
        return self.tip_angle - self.curvature


def undeformed_point(curvature: float, s: float) -> tuple[float, float]:
    """Point at arc length s of the unloaded beam (an arc of radius 1/curvature)."""
    if abs(curvature) < 1e-12:
        return s, 0.0
    r = 1.0 / curvature
    return r * math.sin(s * curvature), r * (1.0 - math.cos(s * curvature))


def _shoot(curvature, fx, fy, m0, dense=False):
    def rhs(s, z):
        x, y, th, m, dth, dm = z
        c, sn = math.cos(th), math.sin(th)
        return [c, sn, curvature + m, fx * sn - fy * c, dm, (fx * c + fy * sn) * dth]

    sol = solve_ivp(
        rhs,
        (0.0, 1.0),
        [0.0, 0.0, 0.0, m0, 0.0, 1.0],
        method="DOP853",
        rtol=1e-12,
        atol=1e-13,
        dense_output=dense,
    )
    return sol


def _newton(curvature, fx, fy, moment, m0, scale) -> tuple[float | None, int]:
    """Newton on the root moment at one load: (m(0), iterations), or (None, n) if it fails."""
    test = ResidualTest(scale=scale, rtol=RESIDUAL_RTOL)
    for it in range(1, MAX_NEWTON + 1):
        sol = _shoot(curvature, fx, fy, m0)
        res = sol.y[3, -1] - moment
        dres = sol.y[5, -1]
        if not (math.isfinite(res) and math.isfinite(dres)) or dres == 0.0:
            return None, it
        state = test.update(res)
        if state == CONVERGED:
            return m0 - res / dres, it  # one more step: free accuracy, noise-sized at the floor
        if state == STAGNATED:
            return None, it
        m0 -= res / dres
    return None, MAX_NEWTON


def solve_elastica(
    curvature: float,
    fx: float,
    fy: float,
    moment: float = 0.0,
    *,
    steps: int | None = None,
    shape_points: int = 0,
    guess: float | None = None,
) -> ElasticaSolution:
    """Solve the loaded beam; see the module docstring for the conventions.

    The load is applied in steps from zero (the solution followed is the one connected to
    the unloaded beam): a secant predictor on the root moment, Newton as the corrector, and
    the step halved where Newton fails or jumps away from the predictor.  ``steps`` sets the
    first step to 1/steps of the load (default: a load index of 2 per step); ``guess`` (the
    root moment) solves the full load in one step from it.

    Raises ``SpringlegError`` for non-finite input, a load index (|F| L^2 / EI + |M| L / EI)
    above ``MAX_LOAD_INDEX``, or when the steps fail (beyond a limit load or a snap-through).

    Parameters
    ----------
    curvature : float
        Initial curvature L / R of the unit beam (1; 0 straight, pi a half circle).
    fx, fy : float
        End force in the clamp frame, as load indices F L^2 / EI (1), fixed in direction.
    moment : float
        End moment M L / EI (1).
    steps : int, optional
        The first load step is 1/steps of the load (default: a load index of 2 per step).
    shape_points : int
        Points of the deformed shape to return (0: none).
    guess : float, optional
        The root moment to solve the full load from in one step.

    Returns
    -------
    ElasticaSolution

    Raises
    ------
    SpringlegError
        Non-finite input, a load index over the limit, or load steps that fail.
    """
    for name, val in (("curvature", curvature), ("fx", fx), ("fy", fy), ("moment", moment)):
        v.finite(name, val)
    load = math.hypot(fx, fy) + abs(moment)
    if load > MAX_LOAD_INDEX:
        raise SpringlegError(
            f"elastica: load index {load:.6g} is above the limit {MAX_LOAD_INDEX:g} "
            "(F L^2 / EI + |M| L / EI): give a smaller load"
        )
    if steps is not None and (isinstance(steps, bool) or not isinstance(steps, int) or steps < 1):
        raise SpringlegError(f"steps must be a whole number >= 1, got {steps!r}")
    if guess is not None:
        m0, _ = _newton(curvature, fx, fy, moment, float(guess), max(1.0, load))
        if m0 is None:
            raise SpringlegError(
                "elastica: no convergence from the given guess: drop the guess to step the load"
            )
    else:
        m0 = _continuation(curvature, fx, fy, moment, load, steps)
    sol = _shoot(curvature, fx, fy, m0, dense=shape_points > 0)
    s = shape = None
    if shape_points > 0:
        s = np.linspace(0.0, 1.0, shape_points)
        shape = sol.sol(s)[:3].T.copy()
    return ElasticaSolution(
        curvature=curvature,
        force=(fx, fy),
        moment=moment,
        tip=(float(sol.y[0, -1]), float(sol.y[1, -1])),
        tip_angle=float(sol.y[2, -1]),
        root_moment=float(m0),
        s=s,
        shape=shape,
    )


def cantilever_closed_form(load_index: float) -> tuple[float, float, float]:
    """Straight cantilever, end force perpendicular to it (fixed direction): the classical
    elliptic-integral solution (Bisshopp and Drucker, Q. Appl. Math. 3, 1945).

    Returns (x_tip, y_tip, tip_angle) for the unit beam with load index P = F L^2 / EI:
    sqrt(P) = K(k) - F(phi1, k), k^2 = (1 + sin(theta_tip)) / 2, sin(phi1) = 1 / (sqrt(2) k),
    y_tip = 1 - 2 (E(k) - E(phi1, k)) / sqrt(P), x_tip = sqrt(2 sin(theta_tip) / P).

    Parameters
    ----------
    load_index : float
        P = F L^2 / EI (1), > 0.

    Returns
    -------
    x_tip, y_tip : float
        Tip position of the unit beam (units of L).
    tip_angle : float
        Tangent angle at the tip (rad).

    Raises
    ------
    SpringlegError
        A load index that is not > 0.
    """
    from scipy.optimize import brentq
    from scipy.special import ellipe, ellipeinc, ellipk, ellipkinc

    p = float(load_index)
    if not p > 0:
        raise SpringlegError(f"load index must be > 0, got {load_index!r}")

    def parts(theta):
        m = (1.0 + math.sin(theta)) / 2.0
        phi1 = math.asin(min(1.0, 1.0 / math.sqrt(2.0 * m)))
        return m, phi1

    def f(theta):
        m, phi1 = parts(theta)
        return ellipk(m) - ellipkinc(phi1, m) - math.sqrt(p)

    theta = brentq(f, 1e-15, math.pi / 2 - 1e-15, xtol=1e-15)
    m, phi1 = parts(theta)
    y = 1.0 - 2.0 * (ellipe(m) - ellipeinc(phi1, m)) / math.sqrt(p)
    x = math.sqrt(2.0 * math.sin(theta) / p)
    return x, y, theta
