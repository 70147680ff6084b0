"""Damped clock-driven SLIP, eqs. (3)-(4): the leg swept at a constant rate by the hip motor.

Stance state ``[r, r', W_motor, W_damper, W_spring, W_slide]``, polar about the foot, which
slides at the constant speed ``v_s`` (Fig. 5), with phi = phi_td + C1 t held by the motor::

    r'' = [r phi'^2] - g cos(phi) + F(r, phi) / M - (b/M) r'                  eq. (4)

The bracketed centripetal term is absent from eq. (4) as printed; ``P[P_CENTRIPETAL]`` chooses.
g here is the magnitude (the study folds the sign into g = -9.8).

The motor supplies the tangential force that holds phi' constant,
``F_motor = M (2 r' phi' - g sin(phi)) - F_damper,t``, with torque ``r F_motor`` and power
``r F_motor phi'``.  The quadratures satisfy, over any part of a stance with the centripetal
term on, ``dE_body = W_motor + W_spring - W_damper + W_slide`` exactly.

Rolling contact (``P[P_FOOT_MOTION] = FOOT_ROLL``, C-leg rest lengths): the hip motor turns
the leg, a rigid half circle, at psi' = C1 (as it turns the elastica leg).  While the leg
rolls, its chord (the virtual leg from the contact to the hip) turns at C1 / 2 (the inscribed
angle) and the contact advances r_l per radian of leg rotation, at r_l C1: the foot frame is
inertial between touchdown and the toe.  On the toe (phi >= 0, c-leg-toe law) the chord turns
with the leg at C1 about a fixed foot.  ``sweep`` gives phi(t) piecewise.  Where the chord's
rate doubles at the toe the motor, holding the leg's angle, changes the body's velocity along
e_phi by -C1 (2 r_l - r) / 2 (zero for an unloaded leg): its energy is counted as motor work.
The leg force's work through the moving contact is the motor's too (the ground does no work on
a rolling contact), so there is no slide work.
"""

from __future__ import annotations

import math

from springleg._kernels import laws
from springleg._kernels._jit import njit
from springleg._kernels.families.conservative import liftoff_end
from springleg._kernels.layout import (
    DAMP_VELOCITY,
    FOOT_ROLL,
    G_GROUND,
    G_LIFTOFF,
    G_SWEEP,
    LIFTOFF_ZERO_FORCE,
    P_CENTRIPETAL,
    P_DAMPING,
    P_DAMPING_MODE,
    P_FOOT_MOTION,
    P_GRAVITY,
    P_GROUND_CLEARANCE,
    P_LIFTOFF_RULE,
    P_MASS,
    P_RADIUS,
    P_ROLL_SPEED,
    P_SWEEP_LIMIT,
    P_SWEEP_RATE,
    R_U_LO,
    R_W_DAMPER,
    R_W_MOTOR,
    R_W_SLIDE,
    R_W_SPRING,
)
from springleg._kernels.state import ClockStance

# stance state: the layout the model indexes too (``_kernels/state.py``)
R = int(ClockStance.R)
RDOT = int(ClockStance.RDOT)
W_MOTOR = int(ClockStance.MOTOR_WORK)
W_DAMPER = int(ClockStance.DAMPER_LOSS)
W_SPRING = int(ClockStance.SPRING_WORK)
W_SLIDE = int(ClockStance.SLIDE_WORK)
N_DYNAMIC = 2

__all__ = ["liftoff_end"]  # shared with the conservative family


@njit(inline=True)
def n_dynamic(law):
    """Leading state components the flow reads (the rest are quadratures)."""
    return N_DYNAMIC


@njit(inline=True)
def rolls(P):
    """Whether the foot rolls (FOOT_ROLL) rather than slides."""
    return int(P[P_FOOT_MOTION]) == FOOT_ROLL


@njit(inline=True)
def sweep(law, P, phi_td, t):
    """Leg angle phi, its rate, the foot's speed and its travel since touchdown, at time t of
    a stance.  Sliding foot: phi = phi_td + C1 t, eq. (4), and the foot at v_s.  Rolling foot
    (module docstring): phi = phi_td + C1 t / 2 and the foot at r_l C1 while the leg rolls,
    then (c-leg-toe, from t_k = -2 phi_td / C1 on) phi = C1 (t - t_k) on a fixed toe; the
    engine never evaluates a step's stage across t_k."""
    w = P[P_SWEEP_RATE]
    if not rolls(P):
        vs = P[P_ROLL_SPEED]
        return phi_td + w * t, w, vs, vs * t
    vc = P[P_RADIUS] * w  # eq. (5)'s rolling: r_l per radian of leg rotation
    if laws.has_toe(law, P) and w > 0.0:  # rolls to its toe, then stands on it
        t_k = -2.0 * phi_td / w
        if t >= t_k:
            return w * (t - t_k), w, 0.0, vc * t_k
    return phi_td + 0.5 * w * t, 0.5 * w, vc, vc * t


@njit
def toe_impulse(P, r):
    """Energy the motor gives the body where the rolling chord reaches the toe and its rate
    doubles: the body's velocity along e_phi goes from r_l C1 + r C1 / 2 to r C1."""
    w = P[P_SWEEP_RATE]
    before = P[P_RADIUS] * w + 0.5 * r * w
    after = r * w
    return 0.5 * P[P_MASS] * (after * after - before * before)


@njit(inline=True)
def flow(law, P, T, phi_td, t, W, iy, io):
    """Eq. (4) with the optional centripetal term; motor, damper, spring, slide work: the
    derivative of the state in row ``iy`` of ``W`` into row ``io``."""
    m = P[P_MASS]
    g = P[P_GRAVITY]
    b = P[P_DAMPING]
    roll = rolls(P)
    if roll:
        phi, w, vf, _ = sweep(law, P, phi_td, t)  # the rolling chord
    else:
        w = P[P_SWEEP_RATE]
        phi = phi_td + w * t  # eq. (4): phi' = C1
        vf = P[P_ROLL_SPEED]
    s = math.sin(phi)
    c = math.cos(phi)
    r = W[iy, R]
    rd = W[iy, RDOT]
    fs = laws.force(law, P, r, phi)  # eq. (6)
    fd_r = -b * rd  # eq. (3)/(4): damper along the leg
    if int(P[P_DAMPING_MODE]) == DAMP_VELOCITY:
        fd_t = -b * r * w  # eq. (3) read literally: damper opposes the whole velocity
        diss = b * (rd * rd + r * r * w * w)
    else:
        fd_t = 0.0
        diss = b * rd * rd
    rdd = -g * c + (fs + fd_r) / m  # eq. (4)
    if P[P_CENTRIPETAL] != 0.0:
        rdd += r * w * w
    f_motor = m * (2.0 * rd * w - g * s) - fd_t  # holds phi'' = 0
    contact = vf * ((fs + fd_r) * s + (f_motor + fd_t) * c)  # leg force's power through the foot
    W[io, R] = rd
    W[io, RDOT] = rdd
    W[io, W_DAMPER] = diss
    W[io, W_SPRING] = fs * rd
    if roll:
        W[io, W_MOTOR] = f_motor * r * w + contact
        W[io, W_SLIDE] = 0.0
    else:
        W[io, W_MOTOR] = f_motor * r * w
        W[io, W_SLIDE] = contact


@njit(inline=True)
def polar(law, P, T, phi_td, t, y):
    """(r, r', phi, phi')."""
    phi, w, _, _ = sweep(law, P, phi_td, t)
    return y[R], y[RDOT], phi, w


@njit(inline=True)
def guards(law, P, T, phi_td, t, W, iy, jf, ig, jg):
    """Liftoff (r - l0(phi), or minus the axial leg force), ground (clearance - height), sweep
    (phi - limit), and their time derivatives along the flow; each fires on - to +.  The
    state is row ``iy`` of ``W`` and its derivative row ``jf``; the guards go to row ``ig``,
    their rates to row ``jg``."""
    phi, phid, _, _ = sweep(law, P, phi_td, t)
    r = W[iy, R]
    rd = W[iy, RDOT]
    if int(P[P_LIFTOFF_RULE]) == LIFTOFF_ZERO_FORCE:
        b = P[P_DAMPING]
        fs, dfdr, dfdphi = laws.force_slopes(law, P, r, phi)
        W[ig, G_LIFTOFF] = -(fs - b * rd)
        W[jg, G_LIFTOFF] = -(dfdr * rd + dfdphi * phid - b * W[jf, RDOT])
    else:
        l0, dl0 = laws.rest_length(law, P, phi)
        W[ig, G_LIFTOFF] = r - l0
        W[jg, G_LIFTOFF] = rd - dl0 * phid
    c = math.cos(phi)
    W[ig, G_GROUND] = P[P_GROUND_CLEARANCE] - r * c
    W[jg, G_GROUND] = -(rd * c - r * phid * math.sin(phi))
    W[ig, G_SWEEP] = phi - P[P_SWEEP_LIMIT]
    W[jg, G_SWEEP] = phid


@njit
def touchdown(law, P, T, angle, x_td, y_td, vx, vy, ys):
    """The reset flight -> stance: the foot placed at rest length, ``angle`` ahead of the hip;
    the radial rate relative to the foot is kept and the motor sets the tangential rate to
    l0 phi' (an impulsive change of energy).  Returns (phi_td, foot, foot, energy after)."""
    m = P[P_MASS]
    g = P[P_GRAVITY]
    phi_td = -angle
    L, _ = laws.rest_length(law, P, phi_td)
    foot = x_td + L * math.sin(angle)
    _, w0, vf0, _ = sweep(law, P, phi_td, 0.0)
    s = math.sin(phi_td)
    c = math.cos(phi_td)
    rd0 = (vx - vf0) * s + vy * c  # radial rate kept; tangential rate set to L phi'
    ys[R] = L
    ys[RDOT] = rd0
    ys[W_MOTOR] = 0.0
    ys[W_DAMPER] = 0.0
    ys[W_SPRING] = 0.0
    ys[W_SLIDE] = 0.0
    vxp = vf0 + rd0 * s + L * w0 * c
    vyp = rd0 * c - L * w0 * s
    return phi_td, foot, foot, 0.5 * m * (vxp * vxp + vyp * vyp) + m * g * y_td


@njit
def to_ground(law, P, T, phi_td, t, y, foot0):
    """Body position and velocity in the ground frame at stance time t, and the foot's place."""
    phi, w, vf, travel = sweep(law, P, phi_td, t)
    foot = foot0 + travel
    s = math.sin(phi)
    c = math.cos(phi)
    r = y[R]
    rd = y[RDOT]
    return foot + r * s, r * c, vf + rd * s + r * w * c, rd * c - r * w * s, foot


@njit(inline=True)
def compression(law, P, T, phi_td, t, W, iy):
    """(l0 - r, its rate, True) at the state in row ``iy`` of ``W``: the leg's compression,
    never out of range."""
    phi, phid, _, _ = sweep(law, P, phi_td, t)
    l0, dl0 = laws.rest_length(law, P, phi)
    return l0 - W[iy, R], dl0 * phid - W[iy, RDOT], True


@njit
def kink_time(law, P, phi_td):
    """Time after touchdown where the leg reaches its toe at phi = 0 (the law kinks); -1 if
    the law has no toe or does not get there."""
    w = P[P_SWEEP_RATE]
    if laws.has_toe(law, P) and w > 0.0 and phi_td < 0.0:
        if rolls(P):
            return -2.0 * phi_td / w  # the leg turns at C1, its chord at C1 / 2
        return -phi_td / w
    return -1.0


@njit(inline=True)
def next_break(law, P, phi_td, t, t_kink):
    """The first time after t at which no step may straddle: the kink, or a knot of the law
    (``laws.knot_after``) before it, which phi(t) known in advance puts at a known time."""
    if not t < t_kink:
        return t_kink
    w = P[P_SWEEP_RATE] * (0.5 if rolls(P) else 1.0)  # the chord's rate while rolling
    knot = laws.knot_after(law, P, phi_td + w * t)
    if knot < math.inf:
        tk = (knot - phi_td) / w
        if t < tk < t_kink:
            return tk
    return t_kink


@njit
def jumps_at_kink(law, P):
    """A rolling leg's flow jumps where it reaches its toe (its chord's rate doubles)."""
    return rolls(P)


@njit
def at_kink(law, P, T, phi_td, t, y):
    """On the toe from here: the motor's impulse (module docstring)."""
    y[W_MOTOR] += toe_impulse(P, y[R])


@njit
def records(law, P, T, phi_td, t, y, row):
    """The stance's work and the energy left in the leg at liftoff into the stride's row."""
    phi, _, _, _ = sweep(law, P, phi_td, t)
    row[R_W_MOTOR] = y[W_MOTOR]
    row[R_W_DAMPER] = y[W_DAMPER]
    row[R_W_SPRING] = y[W_SPRING]
    row[R_W_SLIDE] = y[W_SLIDE]
    row[R_U_LO] = laws.energy(law, P, y[R], phi)
