"""The spring leg: F = k(phi) (l0(phi) - r), eq. (6), with the rest length and stiffness laws.

| code name | study | unit |
|---|---|---|
| ``phi`` | phi (theta in sec. 4), leg angle from the vertical, < 0 with the foot ahead | rad |
| ``P[P_REST_LENGTH]`` | l0 of a straight leg | m |
| ``P[P_RADIUS]`` | r_l, C-leg radius | m |
| ``P[P_STIFFNESS]`` | k, or k0 of eq. (11) | N/m |
| ``P[P_DECAY]`` | C2 of eq. (11) | 1 |
| ``P[P_TD_ANGLE]`` | phi0, nominal touchdown angle | rad |

Every law returns its value and its derivative along the leg angle, so that guards can be
differentiated along the flow and the energy bookkeeping stays exact.  The rest-length and
stiffness laws are read from ``P`` at run time (one compiled kind serves the constant, c-leg,
c-leg-toe, constant-stiffness and cosine legs).  Where the leg angle's course is known in
advance (the clock-driven family) the engine steps around the c-leg-toe law's kink at the toe
(``has_toe``); the conservative family's free leg angle leaves it to the error control.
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
    REST_CLEG_TOE,
    REST_CONSTANT,
    STIFF_CONSTANT,
    STIFF_COSINE,
    STIFF_LINEAR,
)


@njit(inline=True)
def cleg_toe(P, phi):
    """l0(phi) and dl0/dphi of the rolling C-leg: 2 r_l cos(phi), eq. (5), while it rolls
    towards its toe (phi < 0), then 2 r_l on the toe."""
    two_r = 2.0 * P[P_RADIUS]
    if phi > 0.0:
        return two_r, 0.0  # on the toe
    return two_r * math.cos(phi), -two_r * math.sin(phi)  # eq. (5) while rolling


@njit(inline=True)
def rest_length(P, phi):
    """Rest length l0(phi) and dl0/dphi: constant l0; eq. (5) l0 = 2 r_l cos(phi), the chord
    of a rigid half circle from the hip to its lowest point on flat ground; or c-leg-toe."""
    rest = int(P[P_REST_LAW])
    if rest == REST_CLEG:
        two_r = 2.0 * P[P_RADIUS]
        return two_r * math.cos(phi), -two_r * math.sin(phi)  # eq. (5)
    if rest == REST_CLEG_TOE:
        return cleg_toe(P, phi)
    return P[P_REST_LENGTH], 0.0


@njit(inline=True)
def stiffness(P, phi):
    """Radial stiffness k(phi) and dk/dphi: constant k; eq. (11) k = k0 cos(C2 (phi + phi0)),
    k0 at touchdown (phi = -phi0) and falling through stance; or k0 (1 + s (phi + phi0))."""
    k0 = P[P_STIFFNESS]
    law = int(P[P_STIFF_LAW])
    if law == STIFF_COSINE:
        c2 = P[P_DECAY]
        arg = c2 * (phi + P[P_TD_ANGLE])
        return k0 * math.cos(arg), -k0 * c2 * math.sin(arg)  # eq. (11)
    if law == STIFF_LINEAR:  # stiffening by the share P_DECAY per radian of sweep
        return k0 * (1.0 + P[P_DECAY] * (phi + P[P_TD_ANGLE])), k0 * P[P_DECAY]
    return k0, 0.0


@njit
def hooke(l0, dl0, k, dk, r):
    """Eq. (6), F = k (l0 - r) pushing when positive, with dF/dr and dF/dphi."""
    return k * (l0 - r), -k, dk * (l0 - r) + k * dl0


@njit(inline=True)
def force(P, r, phi):
    """The leg force alone (N): what the flows read."""
    l0, _ = rest_length(P, phi)
    k, _ = stiffness(P, phi)
    return k * (l0 - r)


@njit
def force_slopes(P, r, phi):
    """(F, dF/dr, dF/dphi)."""
    l0, dl0 = rest_length(P, phi)
    k, dk = stiffness(P, phi)
    return hooke(l0, dl0, k, dk, r)


@njit
def energy(P, r, phi):
    """Energy stored in the leg (J): k (l0 - r)^2 / 2."""
    l0, _ = rest_length(P, phi)
    k, _ = stiffness(P, phi)
    return 0.5 * k * (l0 - r) ** 2


@njit
def knot_after(P, phi):
    """The first leg angle above ``phi`` where the law's third derivative jumps: none."""
    return math.inf


@njit
def has_toe(P):
    """Whether the leg reaches a toe at phi = 0, where the law kinks (c-leg-toe)."""
    return int(P[P_REST_LAW]) == REST_CLEG_TOE


@njit(inline=True)
def angle_free(P):
    """Whether the force ignores the leg angle (a constant rest length and stiffness): a
    family whose leg angle costs a transcendental (the conservative SLIP's atan2) then skips
    it.  Any other law, a new one included, reads the angle."""
    return int(P[P_REST_LAW]) == REST_CONSTANT and int(P[P_STIFF_LAW]) == STIFF_CONSTANT
