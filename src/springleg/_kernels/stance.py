"""Stance flows and guards of the two model families, in the frame of the foot.

The foot slides at the constant speed ``v_s`` (Fig. 5), so the foot frame is inertial and the
stance equations keep their form there; velocities are converted at touchdown and liftoff.

Rolling contact (``P[P_FOOT_MOTION] = FOOT_ROLL``, clock-driven family, C-leg rest lengths):
the hip motor turns the leg, a rigid half circle, at psi' = C1 (as it turns the elastica leg).
While the leg rolls, its chord (the virtual leg from the contact to the hip) turns at C1 / 2
(the inscribed angle) and the contact advances r_l per radian of leg rotation, at r_l C1: the
foot frame is inertial between touchdown and the toe.  On the toe (phi >= 0, c-leg-toe law)
the chord turns with the leg at C1 about a fixed foot.  ``sweep`` gives phi(t) piecewise.
Where the chord's rate doubles at the toe the motor, holding the leg's angle, changes the
body's velocity along e_phi by -C1 (2 r_l - r) / 2 (zero for an unloaded leg): its energy is
counted as motor work.  The leg force's work through the moving contact is the motor's too
(the ground does no work on a rolling contact), so there is no slide work.

Conservative SLIP, eq. (2), state ``[dx, y, u, v, W_spring, W_slide]`` (dx = x - x_foot,
u = vx - v_s)::

    x'' = (k/M)(l0 - r) sin(theta),   y'' = -g + (k/M)(l0 - r) cos(theta)

Clock-driven SLIP, eq. (4), state ``[r, r', W_motor, W_damper, W_spring, W_slide]`` with
phi = phi_td + C1 t held by the hip motor::

    r'' = [r phi'^2] - g cos(phi) + (k/M)(l0 - r) - (b/M) r'

The bracketed centripetal term is absent from eq. (4) as printed; ``P[P_CENTRIPETAL]`` chooses.
g here is the magnitude (the study folds the sign into g = -9.8).

The motor supplies the tangential force that holds phi' constant,
``F_motor = M (2 r' phi' - g sin(phi)) - F_damper,t``, with torque ``r F_motor`` and power
``r F_motor phi'``.  The quadratures satisfy, over any part of a stance with the centripetal
term on, ``dE_body = W_motor + W_spring - W_damper + W_slide`` exactly.
"""

from __future__ import annotations

import math

from springleg._kernels._jit import njit
from springleg._kernels.elastic import elastic_guards, elastic_polar, elastic_rhs
from springleg._kernels.laws import rest_length, spring_force, spring_force_value
from springleg._kernels.layout import (
    DAMP_VELOCITY,
    FAMILY_CLOCK,
    FOOT_ROLL,
    LAW_ELASTICA,
    LAW_SPRING,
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
)

N_GUARDS = 3
G_LIFTOFF = 0  # spring back at rest length (or leg force zero): stance ends normally
G_GROUND = 1  # body reaches the ground
G_SWEEP = 2  # leg angle reaches the sweep limit


@njit
def conservative_rhs(law, P, y, out):
    """Eq. (2) in the foot frame, with the spring and slide work as quadratures."""
    m = P[P_MASS]
    g = P[P_GRAVITY]
    dx = y[0]
    yy = y[1]
    u = y[2]
    v = y[3]
    r = math.sqrt(dx * dx + yy * yy)
    theta = math.atan2(dx, yy)
    f = spring_force_value(law, P, r, theta)  # eq. (6): force along the leg, pushing when positive
    s = dx / r
    c = yy / r
    rd = s * u + c * v
    out[0] = u
    out[1] = v
    out[2] = f / m * s  # eq. (2)
    out[3] = -g + f / m * c  # eq. (2)
    out[4] = f * rd
    out[5] = P[P_ROLL_SPEED] * f * s


@njit(inline=True)
def rolls(P):
    """Whether the foot rolls (FOOT_ROLL) rather than slides."""
    return int(P[P_FOOT_MOTION]) == FOOT_ROLL


@njit(inline=True)
def sweep(law, P, phi_td, t):
    """Leg angle phi, its rate, the foot's speed and its travel since touchdown, at time t of
    a clock-driven stance.  Sliding foot: phi = phi_td + C1 t, eq. (4), and the foot at v_s.
    Rolling foot (module docstring): phi = phi_td + C1 t / 2 and the foot at r_l C1 while the
    leg rolls, then (c-leg-toe, from t_k = -2 phi_td / C1 on) phi = C1 (t - t_k) on a fixed
    toe; the engine never evaluates a step's stage across t_k."""
    w = P[P_SWEEP_RATE]
    if not rolls(P):
        vs = P[P_ROLL_SPEED]
        return phi_td + w * t, w, vs, vs * t
    vc = P[P_RADIUS] * w  # eq. (5)'s rolling: r_l per radian of leg rotation
    if law != LAW_SPRING and w > 0.0:  # rolls to its toe, then stands on it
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
def clock_rhs(law, P, phi_td, t, y, out):
    """Eq. (4) with the optional centripetal term; motor, damper, spring, slide work."""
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
    r = y[0]
    rd = y[1]
    fs = spring_force_value(law, P, r, phi)  # eq. (6)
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
    f_r = fs + fd_r
    f_t = f_motor + fd_t
    contact = vf * (f_r * s + f_t * c)  # the leg force's power through the moving foot
    out[0] = rd
    out[1] = rdd
    out[3] = diss
    out[4] = fs * rd
    if roll:
        out[2] = f_motor * r * w + contact
        out[5] = 0.0
    else:
        out[2] = f_motor * r * w
        out[5] = contact


@njit
def n_dynamic(family, law):
    """Number of leading state components that the flow reads (the rest are quadratures)."""
    if law == LAW_ELASTICA:
        return 4
    return 2 if family == FAMILY_CLOCK else 4


@njit(inline=True)
def rhs(family, law, P, T, phi_td, t, y, out):
    """Stance flow of ``family`` (a compile-time constant in compiled code)."""
    if law == LAW_ELASTICA:
        elastic_rhs(P, T, phi_td, t, y, out)
    elif family == FAMILY_CLOCK:
        clock_rhs(law, P, phi_td, t, y, out)
    else:
        conservative_rhs(law, P, y, out)


@njit
def polar(family, law, P, T, phi_td, t, y):
    """Leg length, its rate, leg angle and its rate: (r, r', phi, phi').

    For the elastica C-leg: of the hip relative to the contact point, whose rate is taken as
    the unloaded leg's (rates only for records)."""
    if law == LAW_ELASTICA:
        return elastic_polar(P, T, phi_td, t, y)
    if family == FAMILY_CLOCK:
        phi, w, _, _ = sweep(law, P, phi_td, t)
        return y[0], y[1], phi, w
    dx = y[0]
    yy = y[1]
    r2 = dx * dx + yy * yy
    r = math.sqrt(r2)
    rd = (dx * y[2] + yy * y[3]) / r
    return r, rd, math.atan2(dx, yy), (y[2] * yy - dx * y[3]) / r2


@njit
def leg_force(family, law, P, r, rd, phi):
    """Axial leg force (spring plus radial damper), pushing when positive."""
    f = spring_force_value(law, P, r, phi)
    if family == FAMILY_CLOCK:
        f -= P[P_DAMPING] * rd
    return f


@njit
def guards(family, law, P, T, phi_td, t, y, f, gv, dgv):
    """All stance guards and their time derivatives along the flow; each fires on - to +.

    liftoff: r - l0(phi) (or minus the axial leg force, with the zero-force rule);
    ground: clearance - body height; sweep: phi - sweep limit.
    The elastica C-leg has its own (``elastic_guards``): liftoff when the normal force is zero.
    """
    if law == LAW_ELASTICA:
        elastic_guards(P, T, phi_td, t, y, f, gv, dgv)
        return
    r, rd, phi, phid = polar(family, law, P, T, phi_td, t, y)
    l0, dl0 = rest_length(law, P, phi)
    if family == FAMILY_CLOCK:
        rdd = f[1]
        height = r * math.cos(phi)
        dheight = rd * math.cos(phi) - r * phid * math.sin(phi)
        b = P[P_DAMPING]
    else:
        # r'' from the Cartesian acceleration: r'' = (a . e_r) + r phi'^2
        rdd = (y[0] * f[2] + y[1] * f[3]) / r + r * phid * phid
        height = y[1]
        dheight = y[3]
        b = 0.0
    if int(P[P_LIFTOFF_RULE]) == LIFTOFF_ZERO_FORCE:
        fs, dfdr, dfdphi = spring_force(law, P, r, phi)
        gv[G_LIFTOFF] = -(fs - b * rd)
        dgv[G_LIFTOFF] = -(dfdr * rd + dfdphi * phid - b * rdd)
    else:
        gv[G_LIFTOFF] = r - l0
        dgv[G_LIFTOFF] = rd - dl0 * phid
    gv[G_GROUND] = P[P_GROUND_CLEARANCE] - height
    dgv[G_GROUND] = -dheight
    gv[G_SWEEP] = phi - P[P_SWEEP_LIMIT]
    dgv[G_SWEEP] = phid
