"""The elastica C-leg in rolling contact, clock-driven: a hip-foot vector with two compliant
directions (the physics, table and kinematics are in ``springleg._kernels.elastic``).

Stance state ``[X, Y, VX, VY, W_motor, W_damper]``: the hip relative to the rolling origin O
(the touchdown contact minus its arc length from the hip), in the ground frame.  There is no
touchdown reset (the leg is compliant in both directions) and liftoff is where the normal
force falls to zero.  ``W_motor - W_damper - U(liftoff) = E_body(lo) - E_body(td)``.
"""

from __future__ import annotations

import math

from springleg._kernels import laws
from springleg._kernels._jit import njit
from springleg._kernels.elastic import (
    compression as _compression,
)
from springleg._kernels.elastic import (
    contact_and_energy,
    frame,
    kinematics,
    leg_forces,
    leg_forces_slopes,
)
from springleg._kernels.layout import (
    END_ZERO_FORCE,
    G_GROUND,
    G_LIFTOFF,
    G_SWEEP,
    P_BENDING,
    P_DAMPING,
    P_GRAVITY,
    P_GROUND_CLEARANCE,
    P_MASS,
    P_RADIUS,
    P_SWEEP_LIMIT,
    P_SWEEP_RATE,
    R_U_LO,
    R_W_DAMPER,
    R_W_MOTOR,
    R_W_SLIDE,
    R_W_SPRING,
)
from springleg._kernels.state import ElasticaStance

# stance state: the layout the model indexes too (``_kernels/state.py``)
X = int(ElasticaStance.X)
Y = int(ElasticaStance.Y)
VX = int(ElasticaStance.VX)
VY = int(ElasticaStance.VY)
W_MOTOR = int(ElasticaStance.MOTOR_WORK)
W_DAMPER = int(ElasticaStance.DAMPER_LOSS)
N_DYNAMIC = 4


@njit(inline=True)
def n_dynamic(law):
    """Leading state components the flow reads (the rest are quadratures)."""
    return N_DYNAMIC


@njit(inline=True)
def flow(law, P, T, phi_td, t, W, iy, io):
    """Stance flow of the elastica C-leg (module docstring): the derivative of the state in
    row ``iy`` of ``W`` into row ``io``."""
    m = P[P_MASS]
    g = P[P_GRAVITY]
    b = P[P_DAMPING]
    rl = P[P_RADIUS]
    ei = P[P_BENDING]
    psi, w, a, da, sa, ca, dr, dt, hx1, hy1, hx2, hy2 = frame(P, phi_td, t, W[iy, X], W[iy, Y])
    vfr, vft, vm0 = leg_forces(P, T, psi, dr, dt)
    fscale = ei / (rl * rl)
    fr = fscale * vfr
    ft = fscale * vft
    vrx = rl * hx1 * w  # velocity of the hip on the unloaded leg
    vry = rl * hy1 * w
    ddr = (W[iy, VX] - vrx) * sa + (W[iy, VY] - vry) * ca  # chord-wise deflection rate
    fd = -b * ddr
    fx = (fr + fd) * sa + ft * ca
    fy = (fr + fd) * ca - ft * sa
    W[io, X] = W[iy, VX]
    W[io, Y] = W[iy, VY]
    W[io, VX] = fx / m
    W[io, VY] = fy / m - g
    W[io, W_MOTOR] = ei / rl * vm0 * w - b * ddr * (vrx * sa + vry * ca)
    W[io, W_DAMPER] = b * ddr * ddr


@njit(inline=True)
def guards(law, P, T, phi_td, t, W, iy, jf, ig, jg):
    """Liftoff (normal force falls to zero), ground, sweep limit, and their rates: the state
    in row ``iy`` of ``W`` and its derivative in row ``jf``; the guards to row ``ig``, their
    rates to row ``jg``."""
    b = P[P_DAMPING]
    rl = P[P_RADIUS]
    ei = P[P_BENDING]
    psi, w, a, da, sa, ca, dr, dt, hx1, hy1, hx2, hy2 = frame(P, phi_td, t, W[iy, X], W[iy, Y])
    # rates of the table coordinates; e_r' = a' e_t, e_t' = -a' e_r
    dex = W[iy, VX] / rl - hx1 * w
    dey = W[iy, VY] / rl - hy1 * w
    ddr_ = dex * sa + dey * ca + da * dt
    ddt_ = dex * ca - dey * sa - da * dr
    vfr, fr_a, fr_b, fr_c, vft, ft_a, ft_b, ft_c = leg_forces_slopes(P, T, psi, dr, dt)
    fscale = ei / (rl * rl)
    fr = fscale * vfr
    ft = fscale * vft
    dfr = fscale * (fr_a * w + fr_b * ddr_ + fr_c * ddt_)
    dft = fscale * (ft_a * w + ft_b * ddr_ + ft_c * ddt_)
    # damper: fd = -b q with q = (V - v_rigid) . e_r
    vrx = rl * hx1 * w
    vry = rl * hy1 * w
    q = (W[iy, VX] - vrx) * sa + (W[iy, VY] - vry) * ca
    ax = W[jf, VX]
    ay = W[jf, VY]
    arx = rl * hx2 * w * w
    ary = rl * hy2 * w * w
    dq = (ax - arx) * sa + (ay - ary) * ca + da * ((W[iy, VX] - vrx) * ca - (W[iy, VY] - vry) * sa)
    fa = fr - b * q
    dfa = dfr - b * dq
    # normal force F_y = fa cos(a) - ft sin(a)
    fy = fa * ca - ft * sa
    dfy = dfa * ca - fa * sa * da - dft * sa - ft * ca * da
    W[ig, G_LIFTOFF] = -fy
    W[jg, G_LIFTOFF] = -dfy
    W[ig, G_GROUND] = P[P_GROUND_CLEARANCE] - W[iy, Y]
    W[jg, G_GROUND] = -W[iy, VY]
    W[ig, G_SWEEP] = a - P[P_SWEEP_LIMIT]
    W[jg, G_SWEEP] = da


@njit
def polar(law, P, T, phi_td, t, y):
    """(r, r', phi, phi') of the hip relative to the contact point; the contact's velocity is
    taken as the unloaded leg's (r_l psi' while rolling, 0 on the toe)."""
    xc, _, _, _ = contact_and_energy(P, T, phi_td, t, y)
    psi, w, _, _, _, _, _, _, _, _, _, _ = kinematics(P, phi_td, t)
    vc = P[P_RADIUS] * w if psi < 0.0 else 0.0
    dx = y[X] - xc
    yy = y[Y]
    r2 = dx * dx + yy * yy
    r = math.sqrt(r2)
    u = y[VX] - vc
    return r, (dx * u + yy * y[VY]) / r, math.atan2(dx, yy), (u * yy - dx * y[VY]) / r2


@njit
def touchdown(law, P, T, angle, x_td, y_td, vx, vy, ys):
    """No reset: the state is the hip relative to O, the touchdown contact (the unloaded leg's
    lowest point, ``angle`` ahead of the hip) minus its arc length r_l (pi + 2 phi_td).
    Returns (phi_td, O, the contact as recorded, energy after = before)."""
    phi_td = -angle
    L, _ = laws.rest_length(law, P, phi_td)
    contact = x_td + L * math.sin(angle)
    origin = contact - P[P_RADIUS] * (math.pi + 2.0 * phi_td)
    ys[X] = x_td - origin
    ys[Y] = y_td
    ys[VX] = vx
    ys[VY] = vy
    ys[W_MOTOR] = 0.0
    ys[W_DAMPER] = 0.0
    m = P[P_MASS]
    return phi_td, origin, contact, 0.5 * m * (vx * vx + vy * vy) + m * P[P_GRAVITY] * y_td


@njit
def to_ground(law, P, T, phi_td, t, y, foot0):
    """Body position and velocity in the ground frame, and the contact point's place."""
    xc, _, _, _ = contact_and_energy(P, T, phi_td, t, y)
    return foot0 + y[X], y[Y], y[VX], y[VY], foot0 + xc


@njit(inline=True)
def compression(law, P, T, phi_td, t, W, iy):
    """(chord-wise compression in m, 0 for its rate (the record takes step points), inside
    the table) at the state in row ``iy`` of ``W``: outside, the leg is overloaded."""
    comp, inside = _compression(P, phi_td, t, W[iy, X], W[iy, Y])
    return comp, 0.0, inside


@njit
def kink_time(law, P, phi_td):
    """Time after touchdown where the unloaded leg reaches its toe (psi = 0), where its
    kinematics kink; -1 if it does not get there."""
    w = P[P_SWEEP_RATE]
    if w > 0.0 and phi_td < 0.0:
        return -2.0 * phi_td / w
    return -1.0


@njit(inline=True)
def next_break(law, P, phi_td, t, t_kink):
    """No breaks but the kink."""
    return t_kink


@njit
def jumps_at_kink(law, P):
    """The flow is continuous at the kink (its table has a block on either side of it)."""
    return False


@njit
def at_kink(law, P, T, phi_td, t, y):
    """Nothing happens at the kink."""
    return None


@njit
def liftoff_end(law, P):
    """Liftoff is where the normal force falls to zero."""
    return END_ZERO_FORCE


@njit
def records(law, P, T, phi_td, t, y, row):
    """The stance's work and the energy left in the leg at liftoff into the stride's row."""
    _, u_lo, _, _ = contact_and_energy(P, T, phi_td, t, y)
    row[R_W_MOTOR] = y[W_MOTOR]
    row[R_W_DAMPER] = y[W_DAMPER]
    row[R_W_SPRING] = -u_lo  # the leg's net work on the body beside the motor's
    row[R_W_SLIDE] = 0.0
    row[R_U_LO] = u_lo
