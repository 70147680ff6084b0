"""Conservative SLIP, eqs. (1)-(2): a point mass on a massless leg with a free pivot at the foot.

Stance state ``[dx, y, u, v, W_spring, W_slide]`` in the frame of the foot, which slides at the
constant speed ``v_s`` (Fig. 5; the frame is inertial, so eq. (2) keeps its form there),
dx = x - x_foot, u = vx - v_s::

    x'' = (F/M) sin(theta),   y'' = -g + (F/M) cos(theta),   F = F(r, theta)      eq. (2)

g is the magnitude (the study folds the sign into g = -9.8).  The spring and slide work are
quadratures: dE_body = W_spring + W_slide.
"""

from __future__ import annotations

import math

from springleg._kernels import laws
from springleg._kernels._jit import njit
from springleg._kernels.layout import (
    END_REST_LENGTH,
    END_ZERO_FORCE,
    G_GROUND,
    G_LIFTOFF,
    G_SWEEP,
    LIFTOFF_ZERO_FORCE,
    P_GRAVITY,
    P_GROUND_CLEARANCE,
    P_LIFTOFF_RULE,
    P_MASS,
    P_ROLL_SPEED,
    P_SWEEP_LIMIT,
    R_U_LO,
    R_W_DAMPER,
    R_W_MOTOR,
    R_W_SLIDE,
    R_W_SPRING,
)
from springleg._kernels.state import ConservativeStance

# stance state: the layout the model indexes too (``_kernels/state.py``)
DX = int(ConservativeStance.DX)
Y = int(ConservativeStance.Y)
U = int(ConservativeStance.U)
VY = int(ConservativeStance.VY)
W_SPRING = int(ConservativeStance.SPRING_WORK)
W_SLIDE = int(ConservativeStance.SLIDE_WORK)
N_DYNAMIC = 4


@njit(inline=True)
def n_dynamic(law):
    """Leading state components the flow reads (the rest are quadratures)."""
    return N_DYNAMIC


@njit(inline=True)
def flow(law, P, T, phi_td, t, W, iy, io):
    """Eq. (2) in the foot frame, with the spring and slide work as quadratures: the
    derivative of the state in row ``iy`` of ``W`` into row ``io``."""
    m = P[P_MASS]
    dx = W[iy, DX]
    yy = W[iy, Y]
    u = W[iy, U]
    v = W[iy, VY]
    r = math.sqrt(dx * dx + yy * yy)
    theta = 0.0 if laws.angle_free(law, P) else math.atan2(dx, yy)
    f = laws.force(law, P, r, theta)  # eq. (6): pushing when positive
    s = dx / r
    c = yy / r
    W[io, DX] = u
    W[io, Y] = v
    W[io, U] = f / m * s  # eq. (2)
    W[io, VY] = -P[P_GRAVITY] + f / m * c  # eq. (2)
    W[io, W_SPRING] = f * (s * u + c * v)
    W[io, W_SLIDE] = P[P_ROLL_SPEED] * f * s


@njit(inline=True)
def polar(law, P, T, phi_td, t, y):
    """(r, r', theta, theta') of the hip about the foot."""
    return _polar(y[DX], y[Y], y[U], y[VY])


@njit(inline=True)
def _polar(dx, yy, u, v):
    r2 = dx * dx + yy * yy
    r = math.sqrt(r2)
    rd = (dx * u + yy * v) / r
    return r, rd, math.atan2(dx, yy), (u * yy - dx * v) / r2


@njit(inline=True)
def guards(law, P, T, phi_td, t, W, iy, jf, ig, jg):
    """Liftoff (r - l0(theta), or minus the leg force), ground (clearance - y), sweep
    (theta - limit), and their time derivatives along the flow; each fires on - to +.  The
    state is row ``iy`` of ``W`` (its derivative row ``jf``, unused); the guards go to row
    ``ig``, their rates to row ``jg``."""
    r, rd, phi, phid = _polar(W[iy, DX], W[iy, Y], W[iy, U], W[iy, VY])
    if int(P[P_LIFTOFF_RULE]) == LIFTOFF_ZERO_FORCE:
        # r'' from the Cartesian acceleration: r'' = (a . e_r) + r phi'^2
        fs, dfdr, dfdphi = laws.force_slopes(law, P, r, phi)
        W[ig, G_LIFTOFF] = -fs
        W[jg, G_LIFTOFF] = -(dfdr * rd + dfdphi * phid)
    else:
        l0, dl0 = laws.rest_length(law, P, phi)
        W[ig, G_LIFTOFF] = r - l0
        W[jg, G_LIFTOFF] = rd - dl0 * phid
    W[ig, G_GROUND] = P[P_GROUND_CLEARANCE] - W[iy, Y]
    W[jg, G_GROUND] = -W[iy, VY]
    W[ig, G_SWEEP] = phi - P[P_SWEEP_LIMIT]
    W[jg, G_SWEEP] = phid


@njit
def touchdown(law, P, T, angle, x_td, y_td, vx, vy, ys):
    """The reset flight -> stance: the foot placed at rest length, ``angle`` ahead of the hip;
    the velocity is kept.  Returns (phi_td, foot, foot as recorded, energy after)."""
    l0, _ = laws.rest_length(law, P, -angle)
    foot = x_td + l0 * math.sin(angle)
    ys[DX] = x_td - foot
    ys[Y] = y_td
    ys[U] = vx - P[P_ROLL_SPEED]
    ys[VY] = vy
    ys[W_SPRING] = 0.0
    ys[W_SLIDE] = 0.0
    m = P[P_MASS]
    return -angle, foot, foot, 0.5 * m * (vx * vx + vy * vy) + m * P[P_GRAVITY] * y_td


@njit
def to_ground(law, P, T, phi_td, t, y, foot0):
    """Body position and velocity in the ground frame at stance time t, and the foot's place."""
    vs = P[P_ROLL_SPEED]
    foot = foot0 + vs * t
    return foot + y[DX], y[Y], vs + y[U], y[VY], foot


@njit(inline=True)
def compression(law, P, T, phi_td, t, W, iy):
    """(l0 - r, its rate, True) at the state in row ``iy`` of ``W``: the leg's compression,
    never out of range."""
    r, rd, phi, phid = _polar(W[iy, DX], W[iy, Y], W[iy, U], W[iy, VY])
    l0, dl0 = laws.rest_length(law, P, phi)
    return l0 - r, dl0 * phid - rd, True


@njit
def kink_time(law, P, phi_td):
    """No known time of the law's kink: the leg angle is free (-1)."""
    return -1.0


@njit(inline=True)
def next_break(law, P, phi_td, t, t_kink):
    """No break times: the leg angle's course is not known in advance."""
    return t_kink


@njit
def jumps_at_kink(law, P):
    """The flow is continuous everywhere."""
    return False


@njit
def at_kink(law, P, T, phi_td, t, y):
    """Nothing happens at a kink."""
    return None


@njit
def liftoff_end(law, P):
    """How a liftoff guard ends stance (END_REST_LENGTH or END_ZERO_FORCE)."""
    if int(P[P_LIFTOFF_RULE]) == LIFTOFF_ZERO_FORCE:
        return END_ZERO_FORCE
    return END_REST_LENGTH


@njit
def records(law, P, T, phi_td, t, y, row):
    """The stance's work and the energy left in the leg at liftoff into the stride's row."""
    r, _, phi, _ = polar(law, P, T, phi_td, t, y)
    row[R_W_MOTOR] = 0.0
    row[R_W_DAMPER] = 0.0
    row[R_W_SPRING] = y[W_SPRING]
    row[R_W_SLIDE] = y[W_SLIDE]
    row[R_U_LO] = laws.energy(law, P, r, phi)
