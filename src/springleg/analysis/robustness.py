"""Robustness of a periodic gait: steps down and up it survives, and its basin.

A step of height ``delta`` under the next touchdown is modelled from the gait's apex: stepping
down, the apex is ``delta`` higher above the new ground; stepping up, ``delta`` lower.  The run
then continues on level ground; it survives if it completes ``strides`` strides.  The largest
survivable step is found by bisection (to ``tol`` m) on [0, ten touchdown heights] (down) or
[0, apex height - touchdown height] (up).  The basin share is the fraction of a grid of apex
states (height x speed) from which ``strides`` strides end within ``rtol`` of the gait.
"""

from __future__ import annotations

import numpy as np

from springleg.analysis.fixedpoints import FixedPoint
from springleg.analysis.returnmap import ReturnMap
from springleg.engine.outcomes import Outcome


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
) -> float:
    """Largest step (m) down or up that the gait survives.

    Steps down are searched up to ``max_down`` (default ten touchdown heights); a result equal
    to that bound means "at least".
    """
    h, v = fp.apex_height, fp.apex_speed
    if direction == "down":
        lo, hi = 0.0, max_down if max_down is not None else 10.0 * model.touchdown_height

        def ok(d):
            return _survives(model, h + d, v, strides)
    else:
        lo, hi = 0.0, h - model.touchdown_height

        def ok(d):
            return _survives(model, h - d, v, strides)

    if ok(hi):
        return hi
    if not ok(lo):
        return 0.0
    while hi - lo > tol:
        mid = 0.5 * (lo + hi)
        if not lo < mid < hi:
            break  # the bracket is one ulp wide: tol was below the arithmetic's resolution
        if ok(mid):
            lo = mid
        else:
            hi = mid
    return lo


def basin_share(
    model,
    fp: FixedPoint,
    heights: np.ndarray,
    speeds: np.ndarray,
    *,
    strides: int = 100,
    rtol: float = 1e-4,
) -> tuple[float, np.ndarray]:
    """Share of the grid ``heights`` x ``speeds`` that converges to the gait, and the mask."""
    H, V = np.meshgrid(heights, speeds, indexing="ij")
    pts = np.column_stack([H.ravel(), V.ravel()])
    rmap = ReturnMap(model, strides=strides)
    out, _ = rmap.batch(pts)
    target = np.array([fp.apex_height, fp.apex_speed])
    with np.errstate(invalid="ignore"):
        close = np.all(np.abs(out - target) <= rtol * np.abs(target), axis=1)
    mask = close.reshape(H.shape)
    return float(mask.mean()), mask
