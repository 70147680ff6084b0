"""Per-leg gait optimisation over what the robot controls, subject to a stable gait.

The controls are named parameters (default: the touchdown angle and the sweep rate of the
clock-driven model).  Objectives: ``"speed"`` (maximise the mean forward speed),
``"cost_of_transport"`` (minimise) and ``"stability"`` (maximise the margin 1 - spectral
radius).  A grid over the box finds stable starts; Nelder-Mead (scipy, with the box as bounds)
refines the best ``starts`` of them and the best result is kept (a local search: the best
found, not a proven global optimum).  A point without a stable periodic gait scores a penalty,
so the optimum is always a stable gait (confirmed by ``springleg fixed-point`` on the written
config).
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import minimize

from springleg.analysis.fixedpoints import FixedPoint, find_fixed_point
from springleg.analysis.metrics import GaitMetrics, gait_metrics
from springleg.analysis.parameters import canonical, with_parameter
from springleg.errors import SpringlegError

OBJECTIVES = ("speed", "cost_of_transport", "stability")
PENALTY = 1e6


@dataclass(frozen=True)
class Optimum:
    objective: str
    controls: dict[str, float]
    model: object
    fixed_point: FixedPoint
    metrics: GaitMetrics
    evaluations: int


def _score(objective: str, m: GaitMetrics) -> float:
    if objective == "speed":
        return -m.speed
    if objective == "cost_of_transport":
        return m.cost_of_transport
    return m.spectral_radius


def optimise_gait(
    model,
    guess,
    objective: str,
    bounds: dict[str, tuple[float, float]],
    *,
    grid: int = 4,
    maxiter: int = 40,
    starts: int = 3,
) -> Optimum | None:
    """Best stable gait of ``model`` for ``objective`` over the control box ``bounds``.

    Returns None when no point of the grid has a stable gait.
    """
    if objective not in OBJECTIVES:
        raise SpringlegError(f"objective must be one of {', '.join(OBJECTIVES)}, got {objective!r}")
    names = list(bounds)
    for n in names:
        canonical(n)
    lo = np.array([bounds[n][0] for n in names], dtype=float)
    hi = np.array([bounds[n][1] for n in names], dtype=float)
    seeds = [np.asarray(guess, dtype=float)]
    count = [0]
    cache: dict[tuple, tuple[float, object]] = {}

    def build(u):
        m = model
        for n, val in zip(names, u, strict=True):
            m = with_parameter(m, n, float(val))
        return m

    def evaluate(u):
        key = tuple(np.round(u, 12))
        if key in cache:
            return cache[key][0]
        count[0] += 1
        try:
            m = build(u)
        except SpringlegError:
            cache[key] = (PENALTY, None)
            return PENALTY
        best = None
        # the last two gaits found (neighbours in the search) and the caller's guess
        for seed in [*seeds[-2:][::-1], seeds[0]] if len(seeds) > 1 else seeds:
            fp = find_fixed_point(m, seed, jacobian="fd", settle_strides=100)
            if fp.converged:
                best = fp
                break
        if best is None or not best.stable:
            cache[key] = (PENALTY, None)
            return PENALTY
        seeds.append(np.array([best.apex_height, best.apex_speed]))
        met = gait_metrics(m, best)
        val = _score(objective, met)
        if not math.isfinite(val):
            val = PENALTY
        cache[key] = (val, (m, best, met))
        return val

    axes = [np.linspace(a, b, grid) for a, b in zip(lo, hi, strict=True)]
    scored = []
    for u in itertools.product(*axes):
        val = evaluate(np.array(u))
        if val < PENALTY:
            scored.append((val, np.array(u)))
    if not scored:
        return None
    scored.sort(key=lambda t: t[0])
    best_val, u = scored[0]
    # refine from the best few grid points: the landscape can have several basins
    for _, start in scored[:starts]:
        res = minimize(
            evaluate,
            start,
            method="Nelder-Mead",
            bounds=list(zip(lo, hi, strict=True)),
            options={"maxiter": maxiter, "xatol": 1e-4, "fatol": 1e-7},
        )
        if res.fun < best_val and evaluate(res.x) < PENALTY:
            best_val, u = float(res.fun), res.x
    m, fp, met = cache[tuple(np.round(u, 12))][1]
    return Optimum(
        objective, {n: float(x) for n, x in zip(names, u, strict=True)}, m, fp, met, count[0]
    )
