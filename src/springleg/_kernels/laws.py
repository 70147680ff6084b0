"""Leg laws: rest length and stiffness as functions of the leg angle.

Each law returns its value and its derivative with respect to the leg angle phi (rad), so that
guards can be differentiated along the flow and energy bookkeeping stays exact.

| code name | study | unit |
|---|---|---|
| ``phi`` | phi (theta in sec. 4), leg angle from the vertical, < 0 with the foot ahead | rad |
| ``P[P_REST_LENGTH]`` | l0 of a straight leg | m |
| ``P[P_RADIUS]`` | r_l, C-leg radius | m |
| ``P[P_STIFFNESS]`` | k, or k0 of eq. (11) | N/m |
| ``P[P_DECAY]`` | C2 of eq. (11) | 1 |
| ``P[P_TD_ANGLE]`` | phi0, nominal touchdown angle | rad |
"""

from __future__ import annotations

import math

from springleg._kernels._jit import njit
from springleg._kernels.layout import (
    P_DECAY,
    P_RADIUS,
    P_REST_LAW,
    P_REST_LENGTH,
    P_STIFF_LAW,
    P_STIFFNESS,
    P_TD_ANGLE,
    REST_CLEG,
    STIFF_COSINE,
)


@njit
def rest_length(P, phi):
    """Rest length l0(phi) and dl0/dphi.

    Constant law: l0.  C-leg law, eq. (5): l0 = 2 r_l cos(phi), the chord of a rigid half circle
    from the hip to its lowest point on flat ground.
    """
    if int(P[P_REST_LAW]) == REST_CLEG:
        two_r = 2.0 * P[P_RADIUS]
        return two_r * math.cos(phi), -two_r * math.sin(phi)  # eq. (5)
    return P[P_REST_LENGTH], 0.0


@njit
def stiffness(P, phi):
    """Radial stiffness k(phi) and dk/dphi.

    Constant law: k.  Cosine law, eq. (11): k = k0 cos(C2 (phi + phi0)), so k = k0 at touchdown
    (phi = -phi0) and falls through stance.
    """
    k0 = P[P_STIFFNESS]
    if int(P[P_STIFF_LAW]) == STIFF_COSINE:
        c2 = P[P_DECAY]
        arg = c2 * (phi + P[P_TD_ANGLE])
        return k0 * math.cos(arg), -k0 * c2 * math.sin(arg)  # eq. (11)
    return k0, 0.0


@njit
def touchdown_height(P, angle):
    """Hip height when the leg touches down at ``angle`` (rad, >= 0) at rest length."""
    l0, _ = rest_length(P, -angle)
    return l0 * math.cos(angle)


@njit
def angle_for_height(P, height, min_angle):
    """Touchdown angle in [min_angle, pi/2) whose touchdown height is ``height`` (bisection).

    Touchdown height l0(-a) cos(a) falls monotonically with a on [0, pi/2) for every law here,
    so a hip lower than the nominal touchdown height meets the ground at a larger angle.
    Returns -1 when ``height`` is above the touchdown height at ``min_angle``.
    """
    if height > touchdown_height(P, min_angle):
        return -1.0
    lo = min_angle
    hi = 0.5 * math.pi
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if touchdown_height(P, mid) > height:
            lo = mid
        else:
            hi = mid
        if hi - lo < 1e-15:
            break
    return 0.5 * (lo + hi)
