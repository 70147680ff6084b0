"""Stop rules for the project's iterative solvers.

Every iteration (elastica shooting, the elastica contact solve, fixed points, continuation)
stops on a residual measured against a stated scale, never on a step that must fall below a
fixed number of ulps.  A residual computed by an adaptive integrator, or from inputs that
another processor rounds differently, cannot be driven below its rounding level; an
iteration that has stopped improving there has converged as far as the arithmetic allows.

``ResidualTest`` is the rule: converged when ``|r| <= rtol * scale``; stagnated when, for
``patience`` iterations in a row, ``|r|`` has not fallen below ``shrink`` times the best so
far.  Stagnation counts as convergence when the current residual is within ``accept`` times the
tolerance (the rounding floor sits just above it), else as a failure.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

CONVERGED, STAGNATED, ITERATE = "converged", "stagnated", "iterate"


@dataclass
class ResidualTest:
    """Stop rule on a residual with a stated scale.

    Parameters
    ----------
    scale : float
        The size of the terms whose difference the residual is (for example the load of a
        beam, or the size of the state of a return map); ``|r| / scale`` is a relative error.
    rtol : float
        Converged when ``|r| <= rtol * scale``.
    accept : float
        A stagnated iteration whose current residual is ``<= accept * rtol * scale`` has
        reached the rounding floor: it counts as converged.
    patience : int
        Iterations without progress before the iteration is declared stagnated.
    shrink : float
        Progress means the residual fell below ``shrink`` times the best one so far.
    """

    scale: float
    rtol: float = 1e-10
    accept: float = 1e3
    patience: int = 3
    shrink: float = 0.5
    best: float = field(default=math.inf, init=False)
    stalls: int = field(default=0, init=False)

    def __post_init__(self) -> None:
        if not (math.isfinite(self.scale) and self.scale > 0.0):
            self.scale = 1.0

    @property
    def tolerance(self) -> float:
        return self.rtol * self.scale

    def update(self, residual: float) -> str:
        """Record ``|r|``; returns ``"converged"``, ``"stagnated"`` or ``"iterate"``."""
        r = abs(float(residual))
        if not math.isfinite(r):
            return STAGNATED
        if r <= self.tolerance:
            self.best = min(self.best, r)
            return CONVERGED
        if r < self.shrink * self.best:
            self.best = r
            self.stalls = 0
            return ITERATE
        self.best = min(self.best, r)
        self.stalls += 1
        if self.stalls >= self.patience:
            # the caller keeps the current iterate: it is the answer only if it, and not
            # merely an earlier one, lies on the rounding floor
            return CONVERGED if r <= self.accept * self.tolerance else STAGNATED
        return ITERATE

    def acceptable(self, residual: float) -> bool:
        """``residual`` (the current one) lies within the rounding floor of the tolerance."""
        r = abs(float(residual))
        return math.isfinite(r) and r <= self.accept * self.tolerance
