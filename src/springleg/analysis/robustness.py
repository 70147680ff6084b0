"""Robustness of a periodic gait: steps down and up it survives, and its basin.

A step of height ``delta`` under the next touchdown is modelled from the gait's apex: stepping
down, the apex is ``delta`` higher above the new ground; stepping up, ``delta`` lower.  The run
then continues on level ground; it survives if it completes ``strides`` strides.  The largest
survivable step is found by bisection (to ``tol`` m) on [0, ten touchdown heights] (down) or
[0, apex height - touchdown height] (up); a gait that survives the top of that range is
reported at the bound with ``at_bound`` set (its true tolerance is at least that).  The
basin share is the fraction of a grid of apex states (height x speed) from which
``strides`` strides end within ``rtol`` of the gait.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from springleg.analysis.fixedpoints import FixedPoint
from springleg.analysis.returnmap import ReturnMap
from springleg.engine.outcomes import Outcome
from springleg.errors import SpringlegError


@dataclass(frozen=True)
class StepTolerance:
    """The largest step (m) a gait survives, and the search range it was found in.

    ``at_bound`` is True when the gait survives the top of the range ``bound``: then
    ``height`` equals ``bound`` and means "at least this much", not a measured limit.

    Parameters
    ----------
    direction : {"down", "up"}
        A step down (the ground drops) or up.
    height : float
        The largest step survived (m).
    bound : float
        The top of the search range (m).
    at_bound : bool
        The gait survives ``bound``: ``height`` is a lower bound.
    """

    direction: str
    height: float
    bound: float
    at_bound: bool

    def to_dict(self) -> dict:
        return {
            "direction": self.direction,
            "height": float(self.height),
            "bound": float(self.bound),
            "at_bound": bool(self.at_bound),
        }


def _survives(model, h, v, strides) -> bool:
    rmap = ReturnMap(model, strides=strides)
    if h <= model.touchdown_height:
        return False
    _, codes = rmap.batch(np.array([[h, v]]))
    return int(codes[0]) == Outcome.STRIDE_LIMIT.code


def step_tolerance(
    model,
    fp: FixedPoint,
    direction: str = "down",
    *,
    strides: int = 30,
    tol: float = 1e-5,
    max_down: float | None = None,
) -> StepTolerance:
    """Largest step (m) down or up that the gait survives.

    Steps down are searched up to ``max_down`` (default ten touchdown heights), steps up to
    the apex height above the touchdown height.  A gait that survives the bound is returned
    with ``at_bound=True`` and the bound as its height.

    Parameters
    ----------
    model : ConservativeSLIP or ClockDrivenSLIP
        The model.
    fp : FixedPoint
        Its converged gait.
    direction : {"down", "up"}
        The step's direction.
    strides : int
        Strides the gait must run after the step to survive it.
    tol : float
        Width (m) at which the bisection on the step height stops.
    max_down : float, optional
        The largest step down searched (m); default ten touchdown heights.

    Returns
    -------
    StepTolerance

    Raises
    ------
    SpringlegError
        A direction other than "down" or "up".
    """
    if direction not in ("down", "up"):
        raise SpringlegError(f"direction must be 'down' or 'up', got {direction!r}")
    h, v = fp.apex_height, fp.apex_speed
    if direction == "down":
        lo, hi = 0.0, max_down if max_down is not None else 10.0 * model.touchdown_height

        def ok(d):
            return _survives(model, h + d, v, strides)
    else:
        lo, hi = 0.0, h - model.touchdown_height

        def ok(d):
            return _survives(model, h - d, v, strides)

    bound = hi
    if ok(hi):
        return StepTolerance(direction, hi, bound, True)
    if not ok(lo):
        return StepTolerance(direction, 0.0, bound, False)
    while hi - lo > tol:
        mid = 0.5 * (lo + hi)
        if not lo < mid < hi:
            break  # the bracket is one ulp wide: tol was below the arithmetic's resolution
        if ok(mid):
            lo = mid
        else:
            hi = mid
    return StepTolerance(direction, lo, bound, False)


def basin_share(
    model,
    fp: FixedPoint,
    heights: np.ndarray,
    speeds: np.ndarray,
    *,
    strides: int = 100,
    rtol: float = 1e-4,
) -> tuple[float, np.ndarray]:
    """Share of the grid ``heights`` x ``speeds`` that converges to the gait, and the mask.

    Parameters
    ----------
    model : ConservativeSLIP or ClockDrivenSLIP
        The model.
    fp : FixedPoint
        Its converged gait.
    heights, speeds : numpy.ndarray
        Apex heights (m) and apex speeds (m/s) of the grid of starts.
    strides : int
        Strides run from each start.
    rtol : float
        Relative distance to the gait's apex state within which a start has converged (1).

    Returns
    -------
    share : float
        The share of starts that converge (0 to 1).
    mask : numpy.ndarray of bool
        Which starts converge, ``heights`` by ``speeds``.
    """
    H, V = np.meshgrid(heights, speeds, indexing="ij")
    pts = np.column_stack([H.ravel(), V.ravel()])
    rmap = ReturnMap(model, strides=strides)
    out, _ = rmap.batch(pts)
    target = np.array([fp.apex_height, fp.apex_speed])
    with np.errstate(invalid="ignore"):
        close = np.all(np.abs(out - target) <= rtol * np.abs(target), axis=1)
    mask = close.reshape(H.shape)
    return float(mask.mean()), mask
