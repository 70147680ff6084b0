"""Per-leg gait optimisation over what the robot controls, subject to a stable gait.

The controls are named parameters (default: the touchdown angle and the sweep rate of the
clock-driven model).  Objectives: ``"mean_speed"`` (maximise the mean forward speed),
``"cost_of_transport"`` (minimise) and ``"stability"`` (maximise the margin 1 - spectral
radius).  A point without a stable periodic gait scores a penalty, so the optimum is always a
stable gait (confirmed by ``springleg fixed-point`` on the written config).

The search (``search_box``) runs from independent starts and compares where they end:

- ``search="local"``: Nelder-Mead from the best grid point of each distinct basin of a grid
  over the box (a grid point no stable neighbour beats), then from the best point of its
  frontier (next to a point without a stable gait), then from the next best grid points,
  ``starts`` starts in all;
- ``search="global"`` first runs scipy's differential evolution ``restarts`` times over the
  box, each from its own Latin hypercube (seeds ``seed``, ``seed + 1``, ...; no grid point in
  its population, so its answer does not depend on the grid), each polished by Nelder-Mead;
  then the grid starts as above from two grids, of ``grid`` and ``grid + 1`` points per
  control, whose inner points interleave.  Narrow optima between grid points (deadbeat
  gaits, spectral radius near 0) are found this way.

Nelder-Mead works in coordinates scaled to the box (0 to 1 per control) and stops when its
simplex is smaller than ``STOP_TOL`` of each control's width (stated in the control's unit in
``Optimum.stop_tol``) and its values differ by less than a thousandth of the objective's
tolerance, or after ``maxiter`` iterations (then the candidate's ``converged`` is False).
Two ends are the same optimum when they differ by at most ``control_tol`` in every control
(default ``AGREE_TOL`` of its width, in the control's unit) and by at most ``objective_tol``
in the objective (``OBJECTIVE_TOL``: 0.01 m/s, 0.001 cost of transport, 0.01 spectral
radius).  After the starts, Nelder-Mead starts once more at the best end from a wider
simplex: an isolated optimum brings it back.  The optimum is *settled* when at least two
independent starts end within ``objective_tol`` of the best and all ends there (the
restart's too) are the same optimum; otherwise ``Optimum.alternatives`` lists the other
distinct ends with their values (flag ``optimum_unsettled``): the best was found from one
start only, two optima tie, or the best is not a point.  The stability optimum is often not
a point: where the dominant Floquet multiplier changes sign, the spectral radius is 0 along
a curve of deadbeat gaits (for the study's legs beside the period-doubling boundary, where
the multiplier reaches -1 and the period-1 gait ends).  These tolerances are far above
rounding, so another processor's last bits do not change the verdict.  The result is the
best found, not a proven global optimum.

A control that ends within ``BOUND_TOL`` of its range's width from an edge of the box is
listed in ``at_bound`` (``"low"`` or ``"high"``): the optimum there is the box's, and a wider
box may do better; such a gait (for stability: the slowest sweep rate, where the gait barely
moves) is flagged ``optimum_at_bound`` rather than read as the leg's.
"""

from __future__ import annotations

import functools
import itertools
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import differential_evolution, minimize

from springleg.analysis.fixedpoints import FixedPoint, find_fixed_point
from springleg.analysis.metrics import GaitMetrics, gait_metrics
from springleg.analysis.parameters import canonical, with_parameter
from springleg.errors import SpringlegError

OBJECTIVES = ("mean_speed", "cost_of_transport", "stability")
PENALTY = 1e6
BOUND_TOL = 1e-4  # of the range's width: a control this close to an edge is at the bound
# Nelder-Mead stops when its simplex spans less than this share of each control's width
STOP_TOL = 1e-3
# two candidates closer than this share of each control's width are the same optimum: ten
# stopping tolerances, so that two runs into one minimum agree however they approach it
AGREE_TOL = 1e-2
# two candidates whose objectives differ by less than this tie: a designer reads no
# difference below it (mean speed in m/s, of gaits of 0.5-2 m/s; cost of transport,
# dimensionless, of gaits of 0.01-0.3; spectral radius, dimensionless, below 1)
OBJECTIVE_TOL = {"mean_speed": 1e-2, "cost_of_transport": 1e-3, "stability": 1e-2}
# the report's flag names for an optimum
AT_BOUND_FLAG = "optimum_at_bound"
UNSETTLED_FLAG = "optimum_unsettled"
SEARCHES = ("local", "global")
# the simplex of a polish after differential evolution and of the restart at the best, a
# share of each control's width: five agreement tolerances, so that a restart that ends
# within one of where it began found the same optimum, not its own start
RESTART_STEP = 5e-2
RESTART = "restart at the best"


@dataclass(frozen=True)
class Candidate:
    """Where one start of a search ended.

    Parameters
    ----------
    controls : dict of str to float
        The controls at the end, in their units (degrees where the name says so).
    value : float
        The objective there: for ``search_box`` the minimised function's value; for
        ``optimise_gaits`` the objective's quantity (mean speed in m/s, cost of transport,
        or the spectral radius for ``"stability"``, whose margin is 1 minus it).
    start : str
        Where the search began (a grid point or a differential evolution seed).
    converged : bool
        Whether Nelder-Mead stopped on its tolerances (False: on ``maxiter``).
    at_bound : dict of str to str
        Controls at an edge of the box, ``"low"`` or ``"high"``.
    metrics : GaitMetrics or None
        The gait's metrics (``optimise_gaits``; None from ``search_box``).
    """

    controls: dict[str, float]
    value: float
    start: str
    converged: bool = True
    at_bound: dict[str, str] = field(default_factory=dict)
    metrics: GaitMetrics | None = None

    def __post_init__(self):
        if not math.isfinite(self.value):
            raise SpringlegError(f"a candidate's value must be finite, got {self.value!r}")


@dataclass(frozen=True)
class BoxSearch:
    """The ends of a search from independent starts, and whether they agree.

    Parameters
    ----------
    best : Candidate
        The reported optimum: the end of lowest value.
    settled : bool
        At least two independent starts end within ``objective_tol`` of the best, and all
        ends there (the restart at the best too) lie within ``control_tol`` of it in every
        control.
    alternatives : tuple of Candidate
        When not settled, the other distinct ends (one per optimum, the best of each),
        lowest value first; empty when settled.
    candidates : tuple of Candidate
        Every start's end, in the order the starts ran.
    seed : int or None
        The first differential evolution seed (None for a local search).
    control_tol, stop_tol : dict of str to float
        The agreement and stopping tolerances, in each control's unit.
    objective_tol : float
        The objective's agreement tolerance, in its unit.
    """

    best: Candidate
    settled: bool
    alternatives: tuple[Candidate, ...]
    candidates: tuple[Candidate, ...]
    seed: int | None
    control_tol: dict[str, float]
    stop_tol: dict[str, float]
    objective_tol: float


@dataclass(frozen=True)
class Optimum:
    """The best stable gait found for one objective, and whether the search settled it.

    Parameters
    ----------
    objective : str
        One of ``OBJECTIVES``.
    controls : dict of str to float
        The optimum's controls, in their units (degrees where the name says so).
    model
        The model at those controls.
    fixed_point : FixedPoint
        Its stable periodic gait.
    metrics : GaitMetrics
        The gait's metrics (mean speed, cost of transport, spectral radius, ...).
    evaluations : int
        Control points at which a gait was sought.
    at_bound : dict of str to str
        Each control at an edge of its range, ``"low"`` or ``"high"`` (empty inside the
        box): there the optimum is the box's, and a wider box may do better.
    settled : bool
        Whether independent starts found the same optimum: at least two of them end within
        ``objective_tol`` of its value, and every end there lies within ``control_tol`` of
        it in every control.
    alternatives : tuple of Candidate
        When not settled, the other distinct ends with their values and gaits
        (``Candidate.value``, ``Candidate.metrics``), best first; empty when settled.
    candidates : tuple of Candidate
        Every start's end, in the order the starts ran.
    seed : int or None
        The first differential evolution seed of a global search (None: none ran).
    control_tol, stop_tol : dict of str to float
        The agreement and the stopping tolerance of each control, in its unit.
    objective_tol : float
        The objective's agreement tolerance, in its unit (``OBJECTIVE_TOL``).

    Notes
    -----
    ``flags`` names the conditions the report marks: ``optimum_at_bound`` and
    ``optimum_unsettled``.
    """

    objective: str
    controls: dict[str, float]
    model: object
    fixed_point: FixedPoint
    metrics: GaitMetrics
    evaluations: int
    at_bound: dict[str, str] = field(default_factory=dict)
    settled: bool = False
    alternatives: tuple[Candidate, ...] = ()
    candidates: tuple[Candidate, ...] = ()
    seed: int | None = None
    control_tol: dict[str, float] = field(default_factory=dict)
    stop_tol: dict[str, float] = field(default_factory=dict)
    objective_tol: float = 0.0

    @property
    def flags(self) -> list[str]:
        """``optimum_at_bound`` when a control is at an edge of the box,
        ``optimum_unsettled`` when independent starts disagree."""
        out = [AT_BOUND_FLAG] if self.at_bound else []
        if not self.settled:
            out.append(UNSETTLED_FLAG)
        return out


def _at_bound(names, u, lo, hi) -> dict[str, str]:
    out = {}
    for n, x, a, b in zip(names, u, lo, hi, strict=True):
        tol = BOUND_TOL * (b - a)
        if x <= a + tol:
            out[n] = "low"
        elif x >= b - tol:
            out[n] = "high"
    return out


def _grid_starts(points, scores, grid: int, starts: int) -> list[int]:
    """Indices of the grid points to start from, ``starts`` at most: the best of each basin
    (a stable point that no stable neighbour on the grid beats), best first; then the best
    point of the frontier (stable points next to one without a stable gait, where an optimum
    of a narrow band along the edge of the stable region lies between grid points: deadbeat
    gaits beside a period-doubling boundary); then the next best points."""
    n = len(points)
    shape = (grid,) * (len(points[0]) if n else 0)
    stable = [i for i in range(n) if scores[i] < PENALTY]
    order = sorted(stable, key=lambda i: scores[i])
    minima, frontier = [], []
    for i in order:
        idx = np.unravel_index(i, shape)
        beaten = edge = False
        for step in itertools.product((-1, 0, 1), repeat=len(shape)):
            j = tuple(a + s for a, s in zip(idx, step, strict=True))
            if any(s != 0 for s in step) and all(0 <= a < grid for a in j):
                other = scores[int(np.ravel_multi_index(j, shape))]
                beaten = beaten or other < scores[i]
                edge = edge or other >= PENALTY
        if not beaten:
            minima.append(i)
        elif edge:
            frontier.append(i)
    chosen = minima[:starts]
    chosen += frontier[: min(1, starts - len(chosen))]
    chosen += [i for i in order if i not in chosen][: starts - len(chosen)]
    return chosen


def _same(a: Candidate, b: Candidate, tol: dict[str, float]) -> bool:
    return all(abs(a.controls[n] - b.controls[n]) <= tol[n] for n in tol)


def search_box(
    fun: Callable[[np.ndarray], float],
    bounds: dict[str, tuple[float, float]],
    *,
    grid: int | Sequence[int] = 4,
    starts: int = 3,
    maxiter: int = 40,
    search: str = "local",
    generations: int = 15,
    popsize: int = 8,
    restarts: int = 2,
    seed: int = 0,
    control_tol: dict[str, float] | None = None,
    objective_tol: float = 1e-2,
) -> BoxSearch | None:
    """Minimise ``fun`` over the box ``bounds`` from independent starts and compare them.

    The starts: ``restarts`` differential evolution runs (``search="global"`` only), then
    for each grid the best point of each distinct basin, the best of its frontier and the
    next best points, ``starts`` per grid; each end polished by Nelder-Mead.  Nelder-Mead is
    then started once more at the best end, from a simplex of ``RESTART_STEP`` of each
    control's width: an isolated optimum brings it back, a valley or plateau of equal values
    lets it end elsewhere.

    Parameters
    ----------
    fun : callable
        The function of the controls (an array in the order of ``bounds``) to minimise;
        ``PENALTY`` or more marks a point outside the feasible set.
    bounds : dict of str to (float, float)
        Each control's range, in its unit.
    grid : int or sequence of int
        Grid points per control; several numbers give several grids (``(4, 5)``: two
        grids whose inner points interleave).
    starts : int
        Nelder-Mead starts per grid.
    maxiter : int
        Nelder-Mead iterations per start at most.
    search : {"local", "global"}
        ``"global"`` adds ``restarts`` differential evolution runs (strategy ``rand1bin``,
        Latin hypercube initial population, no grid point in it) before the grid starts.
    generations, popsize : int
        Differential evolution's generations, and members per control.
    restarts : int
        Differential evolution runs, seeded ``seed``, ``seed + 1``, ... (0: none).
    seed : int
        The first differential evolution seed.
    control_tol : dict of str to float, optional
        Agreement tolerance per control, in its unit (default ``AGREE_TOL`` of its width).
    objective_tol : float
        Agreement tolerance of ``fun``'s values.

    Returns
    -------
    BoxSearch or None
        None when no start reached a feasible point.  Settled when at least two
        independent starts (the restart at the best not counted) end within
        ``objective_tol`` of the best value, and every end within ``objective_tol`` of it,
        the restart's included, lies within ``control_tol`` of it in every control.

    Raises
    ------
    SpringlegError
        For an unknown ``search``, an empty or reversed range, or a count out of range.
    """
    if search not in SEARCHES:
        raise SpringlegError(f"search must be 'local' or 'global', got {search!r}")
    names = list(bounds)
    if not names:
        raise SpringlegError("bounds must name at least one control, got none")
    for n in names:
        a, b = bounds[n]
        if not (math.isfinite(a) and math.isfinite(b) and a < b):
            raise SpringlegError(f"the range of {n} must be finite with low < high, got {a}, {b}")
    grids = (grid,) if isinstance(grid, int) else tuple(grid)
    if not grids or min(grids) < 2:
        raise SpringlegError(f"grid must be at least 2 points per control, got {grid}")
    for label, v in (("starts", starts), ("maxiter", maxiter)):
        if v < 1:
            raise SpringlegError(f"{label} must be at least 1, got {v}")
    if restarts < 0 or (search == "global" and restarts and min(generations, popsize) < 1):
        raise SpringlegError(
            "restarts must be 0 or more, and generations and popsize at least 1, got "
            f"{restarts}, {generations}, {popsize}"
        )
    if not (math.isfinite(objective_tol) and objective_tol > 0):
        raise SpringlegError(f"objective_tol must be positive, got {objective_tol}")
    lo = np.array([bounds[n][0] for n in names], dtype=float)
    hi = np.array([bounds[n][1] for n in names], dtype=float)
    width = hi - lo
    tol = {n: float(AGREE_TOL * w) for n, w in zip(names, width, strict=True)}
    if control_tol is not None:
        unknown = set(control_tol) - set(names)
        if unknown:
            raise SpringlegError(
                f"control_tol names {', '.join(sorted(unknown))}, not a control of the box"
            )
        for n, t in control_tol.items():
            if not (math.isfinite(t) and t > 0):
                raise SpringlegError(f"control_tol of {n} must be positive, got {t}")
        tol.update({n: float(t) for n, t in control_tol.items()})
    stop = {n: float(STOP_TOL * w) for n, w in zip(names, width, strict=True)}

    def to_u(z):
        return lo + width * np.clip(np.asarray(z, dtype=float), 0.0, 1.0)

    def scaled(z):
        val = float(fun(to_u(z)))
        return val if math.isfinite(val) else PENALTY

    def polish(z0, step, label) -> Candidate | None:
        z0 = np.clip(np.asarray(z0, dtype=float), 0.0, 1.0)
        simplex = [z0]
        for k in range(len(names)):
            z = z0.copy()  # a step into the box from an edge
            z[k] = z0[k] + step if z0[k] + step <= 1.0 else z0[k] - step
            simplex.append(z)
        res = minimize(
            scaled,
            z0,
            method="Nelder-Mead",
            bounds=[(0.0, 1.0)] * len(names),
            options={
                "maxiter": maxiter,
                "xatol": STOP_TOL,
                "fatol": 1e-3 * objective_tol,
                "initial_simplex": np.array(simplex),
            },
        )
        if res.fun >= PENALTY:
            return None
        u = to_u(res.x)
        return Candidate(
            {n: float(x) for n, x in zip(names, u, strict=True)},
            float(res.fun),
            label,
            bool(res.success),
            _at_bound(names, u, lo, hi),
        )

    ends: list[Candidate] = []
    if search == "global":
        for r in range(restarts):
            de = differential_evolution(
                scaled,
                [(0.0, 1.0)] * len(names),
                strategy="rand1bin",  # best1bin collapses onto the widest basin
                popsize=popsize,
                maxiter=generations,
                init="latinhypercube",
                polish=False,
                rng=seed + r,
                tol=0.0,  # a fixed number of generations: no stop on the population's spread
            )
            if de.fun < PENALTY:
                c = polish(de.x, RESTART_STEP, f"differential evolution (seed {seed + r})")
                if c is not None:
                    ends.append(c)
    for g in grids:
        axes = [np.linspace(0.0, 1.0, g) for _ in names]
        points = [np.array(z) for z in itertools.product(*axes)]
        scores = [scaled(z) for z in points]
        # half a grid spacing: the first simplex spans the start's own cell
        for i in _grid_starts(points, scores, g, starts):
            u = to_u(points[i])
            label = "grid point (" + ", ".join(f"{x:.4g}" for x in u) + ")"
            if any(c.start == label for c in ends):
                continue  # a point two grids share: one start
            c = polish(points[i], 0.5 / (g - 1), label)
            if c is not None:
                ends.append(c)
    if not ends:
        return None
    first = min(ends, key=lambda c: c.value)
    z_best = (np.array([first.controls[n] for n in names]) - lo) / width
    again = polish(z_best, RESTART_STEP, RESTART)
    if again is not None:
        ends.append(again)
    low = min(c.value for c in ends)
    tied = [c for c in ends if c.value <= low + objective_tol]
    best = min(tied, key=lambda c: c.value)
    # one start alone cannot show that the answer does not depend on where it began
    confirmed = len({c.start for c in tied} - {RESTART}) >= 2
    settled = confirmed and again is not None and all(_same(c, best, tol) for c in tied)
    alternatives: list[Candidate] = []
    if not settled:
        for c in sorted(ends, key=lambda c: c.value):
            if not _same(c, best, tol) and not any(_same(c, a, tol) for a in alternatives):
                alternatives.append(c)
    return BoxSearch(
        best,
        settled,
        tuple(alternatives),
        tuple(ends),
        seed if search == "global" and restarts else None,
        tol,
        stop,
        float(objective_tol),
    )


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


def _value(objective: str, m: GaitMetrics) -> float:
    return -_score(objective, m) if objective == "mean_speed" else _score(objective, m)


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
    restarts: int = 2,
    popsize: int = 8,
    control_tol: dict[str, float] | None = None,
) -> dict[str, Optimum | None]:
    """Best stable gait of ``model`` for each of ``objectives`` over the control box
    ``bounds``, from independent starts (``search_box``), with whether they agree.

    Parameters
    ----------
    model
        The model whose controls are varied (``with_parameter`` names).
    guess : (float, float)
        Apex height (m) and speed (m/s) to start the first fixed-point search from.
    objectives : iterable of str
        Names from ``OBJECTIVES``.
    bounds : dict of str to (float, float)
        Each control's range, in its unit (degrees where the name says so).
    grid, maxiter, starts, search, generations, seed, restarts, popsize, control_tol
        As for ``search_box`` (``generations`` generations of ``popsize`` members per
        control, ``seed`` for the first differential evolution run).  A global search
        starts from two grids, ``grid`` and ``grid + 1`` points per control.  The
        objective's tolerance is ``OBJECTIVE_TOL``.

    Returns
    -------
    dict of str to Optimum or None
        Per objective its optimum, or None when no start reached a stable gait.  The grid's
        gaits are found once and shared by the objectives.

    Raises
    ------
    SpringlegError
        For an unknown objective, control or search, or a bad range or count.
    """
    if search not in SEARCHES:
        raise SpringlegError(f"search must be 'local' or 'global', got {search!r}")
    for objective in objectives:
        if objective not in OBJECTIVES:
            raise SpringlegError(
                f"objective must be one of {', '.join(OBJECTIVES)}, got {objective!r}"
            )
    names = list(bounds)
    for n in names:
        canonical(n)
    ev = _Evaluator(model, guess, names)
    out: dict[str, Optimum | None] = {}
    for objective in objectives:
        found = search_box(
            functools.partial(ev.score, objective),
            bounds,
            # a global search adds a grid of one point more per control, whose points fall
            # between the first's: a narrow basin one grid misses the other may hold
            grid=(grid,) if search == "local" else (grid, grid + 1),
            starts=starts,
            maxiter=maxiter,
            search=search,
            generations=generations,
            popsize=popsize,
            restarts=restarts,
            seed=seed,
            control_tol=control_tol,
            objective_tol=OBJECTIVE_TOL[objective],
        )
        if found is None:
            out[objective] = None
            continue

        def with_gait(c: Candidate, objective=objective) -> Candidate:
            met = ev.gait([c.controls[n] for n in names])[2]
            return Candidate(
                c.controls, _value(objective, met), c.start, c.converged, c.at_bound, met
            )

        best = found.best
        m, fp, met = ev.gait([best.controls[n] for n in names])
        out[objective] = Optimum(
            objective,
            dict(best.controls),
            m,
            fp,
            met,
            ev.count,
            dict(best.at_bound),
            found.settled,
            tuple(with_gait(c) for c in found.alternatives),
            tuple(with_gait(c) for c in found.candidates),
            found.seed,
            found.control_tol,
            found.stop_tol,
            found.objective_tol,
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
    generations: int = 15,
    seed: int = 0,
) -> Optimum | None:
    """Best stable gait of ``model`` for one objective over the control box ``bounds``
    (``optimise_gaits`` with one objective).

    Parameters
    ----------
    model
        The model whose controls are varied (``with_parameter`` names).
    guess : (float, float)
        Apex height (m) and speed (m/s) to start the first fixed-point search from.
    objective : str
        One of ``OBJECTIVES``.
    bounds : dict of str to (float, float)
        Each control's range, in its unit (degrees where the name says so).
    grid, maxiter, starts, search, generations, seed
        As for ``optimise_gaits``.

    Returns
    -------
    Optimum or None
        None when no start reached a stable gait.

    Raises
    ------
    SpringlegError
        For an unknown objective, control or search, or a bad range or count.
    """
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
        generations=generations,
        seed=seed,
    )[objective]
