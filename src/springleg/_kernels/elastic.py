"""The elastica C-leg in the compiled engine: a hip-foot vector with two compliant directions.

The leg's force comes from the precomputed table of the elastica in rolling contact (see
``springleg.legs.elastica_cleg``), interpolated by tricubic Catmull-Rom (Hermite) splines, C1
and exact at the nodes, and never across psi = 0 where the unloaded leg's kinematics kink: on
either side the stencil is completed by cubic ghost nodes.  The table ``T`` has shape
(n_psi, n_r, n_t, 5) with fields f_r, f_t, m0, energy, s_c for a leg of unit radius and bending
stiffness; the grid (start, step, count of psi, d_r, d_t) is in ``P[P_EL_GRID:]``.

Stance state ``[X, Y, VX, VY, W_motor, W_damper]``: the hip relative to the rolling origin O
(the touchdown contact minus its arc length from the hip), in the ground frame.  The hip motor
turns the leg at psi' = C1 (the sweep rate is the motor's rate) from psi_td = 2 phi_td: the
unloaded leg's chord turns at C1 / 2 while it rolls and at C1 on its toe, and the unloaded hip
moves at r_l C1 (1 + cos psi), close to the 2 r_l cos(phi) C1 of the clock-driven model's
leg on a fixed foot.  With delta = H - r_l H0(psi) the hip's displacement from its
place on the unloaded leg, in the chord frame (e_r, e_t)::

    M H'' = (E I / r_l^2) (f_r e_r + f_t e_t) - b (delta' . e_r) e_r - M g y

The damper acts on the chord-wise deflection rate.  Motor power m0 psi' (E I / r_l) plus the
damper's load on the rigid motion; ``W_motor - W_damper - U(liftoff) = E_body(lo) - E_body(td)``
exactly, which the tests check through the table's own consistency (F = -dU/dH, m0 = dU/dpsi).
"""

from __future__ import annotations

import math

import numpy as np

from springleg._kernels._jit import njit
from springleg._kernels.layout import (
    P_BENDING,
    P_DAMPING,
    P_EL_GRID,
    P_GRAVITY,
    P_GROUND_CLEARANCE,
    P_MASS,
    P_RADIUS,
    P_SWEEP_LIMIT,
    P_SWEEP_RATE,
)

EL_FR = 0
EL_FT = 1
EL_M0 = 2
EL_ENERGY = 3
EL_SC = 4
N_EL = 5
N_WORK = 50
PI = math.pi


@njit
def _axis(x0, dx, lo, hi, x, idx, w, dw):
    """Catmull-Rom stencil on nodes lo..hi of a regular axis: 4 indices, value and slope
    weights (slopes per unit of x).  Outside the nodes the end cell's cubic is extended.
    Returns False when x is outside [x0 + lo dx, x0 + hi dx]."""
    u_abs = (x - x0) / dx
    inside = lo - 1e-9 <= u_abs <= hi + 1e-9
    i = int(math.floor(u_abs))
    if i < lo:
        i = lo
    if i > hi - 1:
        i = hi - 1
    u = u_abs - i
    u2 = u * u
    u3 = u2 * u
    w0 = -0.5 * u3 + u2 - 0.5 * u
    w1 = 1.5 * u3 - 2.5 * u2 + 1.0
    w2 = -1.5 * u3 + 2.0 * u2 + 0.5 * u
    w3 = 0.5 * u3 - 0.5 * u2
    d0 = (-1.5 * u2 + 2.0 * u - 0.5) / dx
    d1 = (4.5 * u2 - 5.0 * u) / dx
    d2 = (-4.5 * u2 + 4.0 * u + 0.5) / dx
    d3 = (1.5 * u2 - u) / dx
    idx[0] = i - 1
    idx[1] = i
    idx[2] = i + 1
    idx[3] = i + 2
    if i - 1 < lo:  # ghost f[i-1] = 3 f[i] - 3 f[i+1] + f[i+2]
        idx[0] = i
        w1 += 3.0 * w0
        w2 -= 3.0 * w0
        w3 += w0
        d1 += 3.0 * d0
        d2 -= 3.0 * d0
        d3 += d0
        w0 = 0.0
        d0 = 0.0
    if i + 2 > hi:  # ghost f[i+2] = 3 f[i+1] - 3 f[i] + f[i-1]
        idx[3] = i + 1
        w2 += 3.0 * w3
        w1 -= 3.0 * w3
        w0 += w3
        d2 += 3.0 * d3
        d1 -= 3.0 * d3
        d0 += d3
        w3 = 0.0
        d3 = 0.0
    w[0] = w0
    w[1] = w1
    w[2] = w2
    w[3] = w3
    dw[0] = d0
    dw[1] = d1
    dw[2] = d2
    dw[3] = d3
    return inside


@njit
def interpolate(P, T, psi, dr, dt, nf, val, grad, work):
    """Fields 0..nf-1 of the table at (psi, d_r, d_t) into ``val``; with ``grad`` of shape
    (nf, 3) non-empty, their slopes along psi, d_r, d_t.  ``work`` is an int array (12) and a
    float array (24) packed as one (36,) float array.  Returns False outside the table."""
    g = P_EL_GRID
    n_psi = int(P[g + 2])
    # nodes on the side of the kink at psi = 0 (a node)
    i_zero = int(round(-P[g] / P[g + 1]))
    if psi < 0.0:
        lo, hi = 0, i_zero
    else:
        lo, hi = i_zero, n_psi - 1
    ia = work[0:4]
    ib = work[4:8]
    ic = work[8:12]
    wa = work[12:16]
    wb = work[16:20]
    wc = work[20:24]
    da = work[24:28]
    db = work[28:32]
    dc = work[32:36]
    ok = _axis(P[g], P[g + 1], lo, hi, psi, ia, wa, da)
    n_r = int(P[g + 5])
    ok &= _axis(P[g + 3], P[g + 4], 0, n_r - 1, dr, ib, wb, db)
    n_t = int(P[g + 8])
    ok &= _axis(P[g + 6], P[g + 7], 0, n_t - 1, dt, ic, wc, dc)
    want_grad = grad.shape[0] > 0
    for f in range(nf):
        val[f] = 0.0
        if want_grad:
            grad[f, 0] = 0.0
            grad[f, 1] = 0.0
            grad[f, 2] = 0.0
    for a in range(4):
        for b in range(4):
            wab = wa[a] * wb[b]
            for c in range(4):
                node = T[int(ia[a]), int(ib[b]), int(ic[c])]
                w = wab * wc[c]
                for f in range(nf):
                    val[f] += w * node[f]
                if want_grad:
                    g0 = da[a] * wb[b] * wc[c]
                    g1 = wa[a] * db[b] * wc[c]
                    g2 = wab * dc[c]
                    for f in range(nf):
                        grad[f, 0] += g0 * node[f]
                        grad[f, 1] += g1 * node[f]
                        grad[f, 2] += g2 * node[f]
    return ok


@njit
def kinematics(P, phi_td, t):
    """Leg rotation, its rate, the unloaded chord's angle and rate, the unloaded hip
    (r_l = 1) and its first and second psi-derivatives."""
    w = P[P_SWEEP_RATE]
    psi = 2.0 * phi_td + w * t
    if psi < 0.0:
        a = 0.5 * psi
        da = 0.5 * w
        s = math.sin(psi)
        c = math.cos(psi)
        hx = PI + psi + s
        hy = 1.0 + c
        hx1 = 1.0 + c
        hy1 = -s
        hx2 = -s
        hy2 = -c
    else:
        a = psi
        da = w
        s = math.sin(psi)
        c = math.cos(psi)
        hx = PI + 2.0 * s
        hy = 2.0 * c
        hx1 = 2.0 * c
        hy1 = -2.0 * s
        hx2 = -2.0 * s
        hy2 = -2.0 * c
    return psi, w, a, da, hx, hy, hx1, hy1, hx2, hy2


@njit
def frame(P, phi_td, t, y):
    """Kinematics at the stance state: (psi, psi', a, a', sin a, cos a, d_r, d_t, and the
    unloaded hip's first and second psi-derivatives hx1, hy1, hx2, hy2)."""
    rl = P[P_RADIUS]
    psi, w, a, da, hx, hy, hx1, hy1, hx2, hy2 = kinematics(P, phi_td, t)
    sa = math.sin(a)
    ca = math.cos(a)
    ex = y[0] / rl - hx
    ey = y[1] / rl - hy
    return psi, w, a, da, sa, ca, ex * sa + ey * ca, ex * ca - ey * sa, hx1, hy1, hx2, hy2


@njit
def elastic_rhs(P, T, phi_td, t, y, out):
    """Stance flow of the elastica C-leg (module docstring)."""
    work = np.empty(N_WORK)
    m = P[P_MASS]
    g = P[P_GRAVITY]
    b = P[P_DAMPING]
    rl = P[P_RADIUS]
    ei = P[P_BENDING]
    psi, w, a, da, sa, ca, dr, dt, hx1, hy1, hx2, hy2 = frame(P, phi_td, t, y)
    val = work[36:41]
    interpolate(P, T, psi, dr, dt, 3, val, work[41:41].reshape(0, 3), work)
    fscale = ei / (rl * rl)
    fr = fscale * val[EL_FR]
    ft = fscale * val[EL_FT]
    vrx = rl * hx1 * w  # velocity of the hip on the unloaded leg
    vry = rl * hy1 * w
    ddr = (y[2] - vrx) * sa + (y[3] - vry) * ca  # chord-wise deflection rate
    fd = -b * ddr
    fx = (fr + fd) * sa + ft * ca
    fy = (fr + fd) * ca - ft * sa
    out[0] = y[2]
    out[1] = y[3]
    out[2] = fx / m
    out[3] = fy / m - g
    out[4] = ei / rl * val[EL_M0] * w - b * ddr * (vrx * sa + vry * ca)
    out[5] = b * ddr * ddr


@njit
def elastic_guards(P, T, phi_td, t, y, f, gv, dgv):
    """Liftoff (normal force falls to zero), ground, sweep limit, and their rates."""
    work = np.empty(N_WORK)
    b = P[P_DAMPING]
    rl = P[P_RADIUS]
    ei = P[P_BENDING]
    psi, w, a, da, sa, ca, dr, dt, hx1, hy1, hx2, hy2 = frame(P, phi_td, t, y)
    # rates of the table coordinates; e_r' = a' e_t, e_t' = -a' e_r
    dex = y[2] / rl - hx1 * w
    dey = y[3] / rl - hy1 * w
    ddr_ = dex * sa + dey * ca + da * dt
    ddt_ = dex * ca - dey * sa - da * dr
    val = work[36:41]
    grad = work[41:50].reshape(3, 3)
    interpolate(P, T, psi, dr, dt, 3, val, grad, work)
    fscale = ei / (rl * rl)
    fr = fscale * val[EL_FR]
    ft = fscale * val[EL_FT]
    dfr = fscale * (grad[EL_FR, 0] * w + grad[EL_FR, 1] * ddr_ + grad[EL_FR, 2] * ddt_)
    dft = fscale * (grad[EL_FT, 0] * w + grad[EL_FT, 1] * ddr_ + grad[EL_FT, 2] * ddt_)
    # damper: fd = -b q with q = (V - v_rigid) . e_r
    vrx = rl * hx1 * w
    vry = rl * hy1 * w
    q = (y[2] - vrx) * sa + (y[3] - vry) * ca
    ax = f[2]
    ay = f[3]
    arx = rl * hx2 * w * w
    ary = rl * hy2 * w * w
    dq = (ax - arx) * sa + (ay - ary) * ca + da * ((y[2] - vrx) * ca - (y[3] - vry) * sa)
    fa = fr - b * q
    dfa = dfr - b * dq
    # normal force F_y = fa cos(a) - ft sin(a)
    fy = fa * ca - ft * sa
    dfy = dfa * ca - fa * sa * da - dft * sa - ft * ca * da
    gv[0] = -fy
    dgv[0] = -dfy
    gv[1] = P[P_GROUND_CLEARANCE] - y[1]
    dgv[1] = -y[3]
    gv[2] = a - P[P_SWEEP_LIMIT]
    dgv[2] = da


@njit
def contact_and_energy(P, T, phi_td, t, y):
    """(contact x relative to O, elastic energy U, chord-wise compression, inside the table)
    at the state; outside the table the leg is overloaded."""
    work = np.empty(N_WORK)
    rl = P[P_RADIUS]
    ei = P[P_BENDING]
    psi, _, _, _, _, _, dr, dt, _, _, _, _ = frame(P, phi_td, t, y)
    val = work[36:41]
    ok = interpolate(P, T, psi, dr, dt, N_EL, val, work[41:41].reshape(0, 3), work)
    return rl * val[EL_SC], ei / rl * val[EL_ENERGY], -dr * rl, ok


@njit
def elastic_polar(P, T, phi_td, t, y):
    """(r, r', phi, phi') of the hip relative to the contact point; the contact's velocity is
    taken as the unloaded leg's (r_l psi' while rolling, 0 on the toe)."""
    xc, _, _, _ = contact_and_energy(P, T, phi_td, t, y)
    psi, w, a, da, hx, hy, hx1, hy1, hx2, hy2 = kinematics(P, phi_td, t)
    vc = P[P_RADIUS] * w if psi < 0.0 else 0.0
    dx = y[0] - xc
    yy = y[1]
    r2 = dx * dx + yy * yy
    r = math.sqrt(r2)
    u = y[2] - vc
    return r, (dx * u + yy * y[3]) / r, math.atan2(dx, yy), (u * yy - dx * y[3]) / r2
