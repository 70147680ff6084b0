"""Step-size control, shared by the methods: a controller is a named tuple of constants.

After a step of size h with error norm err (relative to the tolerance; the step is accepted
when err <= 1) the next step is ``h * clip(safety * err^-exponent, min_factor, max_factor)``
(Hairer, Norsett and Wanner, "Solving Ordinary Differential Equations I", sec. II.4).
"""

from __future__ import annotations

from collections import namedtuple

from springleg._kernels._jit import njit

Controller = namedtuple("Controller", ["safety", "min_factor", "max_factor", "exponent"])

FIRST_STEP = 0.01  # the first stance step of a run: this fraction of sqrt(M/k)
MIN_STEP = 1e-15  # a rejected step below this times max(1 s, tau): the solver has failed


@njit(inline=True)
def after_accepted(c, h, err):
    """The next step after an accepted one."""
    if err == 0.0:
        return h * c.max_factor
    return h * min(c.max_factor, max(c.min_factor, c.safety * err**-c.exponent))


@njit(inline=True)
def after_rejected(c, h, err):
    """The retry after a rejected step."""
    return h * max(c.min_factor, c.safety * err**-c.exponent)
