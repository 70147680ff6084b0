"""Per-leg gait optimisation over what the robot controls, subject to a stable gait.

The controls are named parameters (default: the touchdown angle and the sweep rate of the
clock-driven model).  Objectives: ``"mean_speed"`` (maximise the mean forward speed),
``"cost_of_transport"`` (minimise) and ``"stability"`` (maximise the margin 1 - spectral
radius).  A grid over the box finds stable starts, shared by the objectives; Nelder-Mead
(scipy, with the box as bounds) refines the best ``starts`` of them and the best result is kept
(a local search).  ``search="global"`` first runs scipy's differential evolution over the box,
seeded with the best stable grid points, and refines its best with Nelder-Mead: narrow optima
between grid points (deadbeat gaits, spectral radius near 0) are found this way.  Either way
the result is the best found, not a proven global optimum.  A point without a stable periodic
gait scores a penalty, so the optimum is always a stable gait (confirmed by
``springleg fixed-point`` on the written config).  A control that ends within
``BOUND_TOL`` of its range's width from an edge of the box is listed in ``Optimum.at_bound``
(``"low"`` or ``"high"``): the optimum there is the box's, and a wider box may do better.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import differential_evolution, minimize

from springleg.analysis.fixedpoints import FixedPoint, find_fixed_point
from springleg.analysis.metrics import GaitMetrics, gait_metrics
from springleg.analysis.parameters import canonical, with_parameter
from springleg.errors import SpringlegError

OBJECTIVES = ("mean_speed", "cost_of_transport", "stability")
PENALTY = 1e6
BOUND_TOL = 1e-4  # of the range's width; Nelder-Mead's xatol is 1e-4 in the control's unit


@dataclass(frozen=True)
class Optimum:
    """The best stable gait found for one objective.

    ``at_bound`` maps each control that lies at an edge of its range to ``"low"`` or
    ``"high"`` (empty when the optimum is inside the box).
    """

    objective: str
    controls: dict[str, float]
    model: object
    fixed_point: FixedPoint
    metrics: GaitMetrics
    evaluations: int
    at_bound: dict[str, str] = field(default_factory=dict)


def _at_bound(names, u, lo, hi) -> dict[str, str]:
    out = {}
    for n, x, a, b in zip(names, u, lo, hi, strict=True):
        tol = BOUND_TOL * (b - a)
        if x <= a + tol:
            out[n] = "low"
        elif x >= b - tol:
            out[n] = "high"
    return out


def _score(objective: str, m: GaitMetrics) -> float:
    if objective == "mean_speed":
        return -m.mean_speed
    if objective == "cost_of_transport":
        return m.cost_of_transport
    return m.spectral_radius


class _Evaluator:
    """Periodic gaits at control points, each found once and scored for any objective."""

    def __init__(self, model, guess, names):
        self.model = model
        self.names = names
        self.seeds = [np.asarray(guess, dtype=float)]
        self.cache: dict[tuple, tuple | None] = {}
        self.count = 0

    def gait(self, u):
        """(model, fixed point, metrics) of the stable gait at controls u, or None."""
        key = tuple(np.round(np.asarray(u, dtype=float), 12))
        if key in self.cache:
            return self.cache[key]
        self.count += 1
        result = None
        try:
            m = self.model
            for n, val in zip(self.names, key, strict=True):
                m = with_parameter(m, n, float(val))
        except SpringlegError:
            self.cache[key] = None
            return None
        seeds = self.seeds
        # the last two gaits found (neighbours in the search) and the caller's guess
        for seed in [*seeds[-2:][::-1], seeds[0]] if len(seeds) > 1 else seeds:
            fp = find_fixed_point(m, seed, jacobian="fd", settle_strides=100)
            if fp.converged:
                if fp.stable:
                    self.seeds.append(np.array([fp.apex_height, fp.apex_speed]))
                    result = (m, fp, gait_metrics(m, fp))
                break
        self.cache[key] = result
        return result

    def score(self, objective, u) -> float:
        g = self.gait(u)
        if g is None:
            return PENALTY
        val = _score(objective, g[2])
        return val if math.isfinite(val) else PENALTY


def optimise_gaits(
    model,
    guess,
    objectives,
    bounds: dict[str, tuple[float, float]],
    *,
    grid: int = 4,
    maxiter: int = 40,
    starts: int = 3,
    search: str = "local",
    generations: int = 15,
    seed: int = 0,
) -> dict[str, Optimum | None]:
    """Best stable gait of ``model`` for each of ``objectives`` over the control box
    ``bounds``: one grid of gaits shared by all objectives, then Nelder-Mead per objective
    from its best ``starts`` grid points.  None for an objective when no grid point has a
    stable gait; ``search="global"`` adds differential evolution (``generations``
    generations of 8 members per control, ``seed`` for its random draws) before the
    refinement."""
    if search not in ("local", "global"):
        raise SpringlegError(f"search must be 'local' or 'global', got {search!r}")
    for objective in objectives:
        if objective not in OBJECTIVES:
            raise SpringlegError(
                f"objective must be one of {', '.join(OBJECTIVES)}, got {objective!r}"
            )
    names = list(bounds)
    for n in names:
        canonical(n)
    lo = np.array([bounds[n][0] for n in names], dtype=float)
    hi = np.array([bounds[n][1] for n in names], dtype=float)
    ev = _Evaluator(model, guess, names)
    axes = [np.linspace(a, b, grid) for a, b in zip(lo, hi, strict=True)]
    points = [np.array(u) for u in itertools.product(*axes)]
    for u in points:
        ev.gait(u)
    out: dict[str, Optimum | None] = {}
    for objective in objectives:
        scored = sorted(
            ((ev.score(objective, u), u) for u in points if ev.gait(u) is not None),
            key=lambda t: t[0],
        )
        if not scored:
            out[objective] = None
            continue
        best_val, best_u = scored[0]
        refine = [u for _, u in scored[:starts]]
        if search == "global":
            rng = np.random.default_rng(seed)
            size = 8 * len(names)
            pop = [u for _, u in scored[: size // 2]]
            pop += [lo + (hi - lo) * rng.random(len(names)) for _ in range(size - len(pop))]
            de = differential_evolution(
                lambda u, objective=objective: ev.score(objective, u),
                list(zip(lo, hi, strict=True)),
                init=np.array(pop),
                maxiter=generations,
                polish=False,
                seed=seed,
                tol=0.0,
            )
            if de.fun < PENALTY:
                refine.insert(0, de.x)
                if de.fun < best_val:
                    best_val, best_u = float(de.fun), de.x
        # refine from the best few points: the landscape can have several basins
        for start in refine:
            res = minimize(
                lambda u, objective=objective: ev.score(objective, u),
                start,
                method="Nelder-Mead",
                bounds=list(zip(lo, hi, strict=True)),
                options={"maxiter": maxiter, "xatol": 1e-4, "fatol": 1e-7},
            )
            if res.fun < best_val and ev.gait(res.x) is not None:
                best_val, best_u = float(res.fun), res.x
        m, fp, met = ev.gait(best_u)
        out[objective] = Optimum(
            objective,
            {n: float(x) for n, x in zip(names, best_u, strict=True)},
            m,
            fp,
            met,
            ev.count,
            _at_bound(names, best_u, lo, hi),
        )
    return out


def optimise_gait(
    model,
    guess,
    objective: str,
    bounds: dict[str, tuple[float, float]],
    *,
    grid: int = 4,
    maxiter: int = 40,
    starts: int = 3,
    search: str = "local",
) -> Optimum | None:
    """Best stable gait of ``model`` for ``objective`` over the control box ``bounds``
    (``optimise_gaits`` with one objective).  Returns None when no point of the grid has a
    stable gait."""
    if objective not in OBJECTIVES:
        raise SpringlegError(f"objective must be one of {', '.join(OBJECTIVES)}, got {objective!r}")
    return optimise_gaits(
        model,
        guess,
        (objective,),
        bounds,
        grid=grid,
        maxiter=maxiter,
        starts=starts,
        search=search,
    )[objective]
