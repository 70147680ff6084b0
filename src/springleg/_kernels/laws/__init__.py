"""Leg-force kinds: one module each, the same small functions in each.

| function | returns |
|---|---|
| ``rest_length(P, phi)`` | (l0, dl0/dphi) |
| ``force(P, r, phi)`` | F along the leg, pushing when positive (N) |
| ``force_slopes(P, r, phi)`` | (F, dF/dr, dF/dphi) |
| ``energy(P, r, phi)`` | energy stored in the leg (J) |
| ``knot_after(P, phi)`` | the next leg angle where the law's third derivative jumps |
| ``has_toe(P)`` | whether the law kinks at phi = 0 (the C-leg on its toe) |
| ``angle_free(P)`` | whether the force ignores the leg angle (then a flow need not form it) |

The generic functions below take the kind's tag (``tags.py``) first; ``KINDS`` is the table of
which module serves which tag.  The elastica leg's forces come from its table
(``springleg._kernels.elastic``), read by its own family; here it has its rest length only.
"""

from __future__ import annotations

import math

from springleg._kernels import tags
from springleg._kernels._jit import generics, njit
from springleg._kernels.laws import prbm, spring


@njit
def _no_force(P, r, phi):
    return math.nan


@njit
def _no_slopes(P, r, phi):
    return math.nan, math.nan, math.nan


@njit
def _no_knot(P, phi):
    return math.inf


@njit
def _always(P):
    return True


@njit
def _never(P):
    return False


KINDS = {
    tags.Spring: {
        "rest_length": spring.rest_length,
        "force": spring.force,
        "force_slopes": spring.force_slopes,
        "energy": spring.energy,
        "knot_after": spring.knot_after,
        "has_toe": spring.has_toe,
        "angle_free": spring.angle_free,
    },
    tags.Prbm: {
        "rest_length": prbm.rest_length,
        "force": prbm.force,
        "force_slopes": prbm.force_slopes,
        "energy": prbm.energy,
        "knot_after": prbm.knot_after,
        "has_toe": prbm.has_toe,
        "angle_free": _never,
    },
    tags.ElasticaTable: {
        "rest_length": spring.cleg_toe,
        "force": _no_force,
        "force_slopes": _no_slopes,
        "energy": _no_force,
        "knot_after": _no_knot,
        "has_toe": _always,
        "angle_free": _never,
    },
}


_INLINE = ("rest_length", "force", "angle_free")  # read by the flows, many times a step


_ARITY = {
    "rest_length": 2,
    "force": 3,
    "force_slopes": 3,
    "energy": 3,
    "knot_after": 2,
    "has_toe": 1,
    "angle_free": 1,
}
_GENERIC = generics(KINDS, _ARITY, _INLINE)
rest_length = _GENERIC["rest_length"]
force = _GENERIC["force"]
force_slopes = _GENERIC["force_slopes"]
energy = _GENERIC["energy"]
knot_after = _GENERIC["knot_after"]
has_toe = _GENERIC["has_toe"]
angle_free = _GENERIC["angle_free"]


@njit
def touchdown_height(law, P, angle):
    """Hip height when the leg touches down at ``angle`` (rad, >= 0) at rest length."""
    l0, _ = rest_length(law, P, -angle)
    return l0 * math.cos(angle)


@njit
def angle_for_height(law, P, height, min_angle):
    """Touchdown angle in [min_angle, pi/2) whose touchdown height is ``height`` (bisection).

    Touchdown height l0(-a) cos(a) falls monotonically with a on [0, pi/2) for every law here,
    so a hip lower than the nominal touchdown height meets the ground at a larger angle.
    Returns -1 when ``height`` is above the touchdown height at ``min_angle``.
    """
    if height > touchdown_height(law, P, min_angle):
        return -1.0
    lo = min_angle
    hi = 0.5 * math.pi
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if touchdown_height(law, P, mid) > height:
            lo = mid
        else:
            hi = mid
        if hi - lo < 1e-15:
            break
    return 0.5 * (lo + hi)
