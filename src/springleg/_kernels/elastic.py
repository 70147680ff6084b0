"""The elastica C-leg's table and kinematics (its stance is ``families/elastica.py``).

The leg's force comes from the precomputed table of the elastica in rolling contact (see
``springleg.legs.elastica_cleg``), interpolated by a triquadratic B-spline through the nodes:
C1, exact at the nodes, third-order accurate, 27 coefficients a point (a tricubic stencil
reads 64), and never across psi = 0 where the unloaded leg's kinematics kink.  ``T`` holds
the spline's coefficients (``springleg.legs.elastica_table.kernel_table``), shape
(n_psi + 5, n_r + 2, n_t + 2, 5), for the fields f_r, f_t, m0, energy, s_c of a leg of unit
radius and bending stiffness; the grid (start, step, count of psi, d_r, d_t) of the nodes is in
``P[P_EL_GRID:]``.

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

from springleg._kernels._jit import njit
from springleg._kernels.layout import (
    P_BENDING,
    P_EL_GRID,
    P_EL_INV,
    P_RADIUS,
    P_SWEEP_RATE,
)

EL_FR = 0
EL_FT = 1
EL_M0 = 2
EL_ENERGY = 3
EL_SC = 4
N_EL = 5
PI = math.pi


@njit(inline=True)
def _node(x0, inv_dx, lo, hi, x):
    """Nearest node k in lo..hi of a regular axis to ``x``: (k, t, inside), t = (x - x_k) / dx
    in [-1/2, 1/2] (beyond the end nodes the end piece is extended)."""
    u_abs = (x - x0) * inv_dx
    inside = lo - 1e-9 <= u_abs <= hi + 1e-9
    k = int(math.floor(u_abs + 0.5))
    if k < lo:
        k = lo
    if k > hi:
        k = hi
    return k, u_abs - k, inside


@njit(inline=True)
def _weights(t):
    """Quadratic B-spline weights of the coefficients k-1, k, k+1 at t in [-1/2, 1/2]."""
    a = 0.5 - t
    b = 0.5 + t
    return 0.5 * a * a, 0.75 - t * t, 0.5 * b * b


@njit
def _slopes(t, inv_dx):
    """d/dx of the quadratic B-spline weights."""
    return (t - 0.5) * inv_dx, -2.0 * t * inv_dx, (t + 0.5) * inv_dx


@njit(inline=True)
def stencil(P, psi, dr, dt):
    """Where (psi, d_r, d_t) falls among the spline coefficients: the first of the three
    coefficients on each axis, the in-cell coordinates, and whether the point is inside the
    table's nodes.

    The psi < 0 and psi >= 0 blocks (both holding the node psi = 0) have coefficients of
    their own, one beyond the nodes on either side; the d_r and d_t axes have one more on
    either side (``springleg.legs.elastica_table.kernel_table``)."""
    g = P_EL_GRID
    v = P_EL_INV
    n_psi = int(P[g + 2])
    i_zero = int(P[v + 3])  # psi = 0 is a node
    if psi < 0.0:
        k, ta, in_a = _node(P[g], P[v], 0, i_zero, psi)
        ia = k  # coefficient j of the first block sits at j + 1
    else:
        k, ta, in_a = _node(P[g], P[v], i_zero, n_psi - 1, psi)
        ia = k + 3  # coefficient j >= i_zero - 1 of the second block sits at j + 4
    j, tb, in_b = _node(P[g + 3], P[v + 1], 0, int(P[g + 5]) - 1, dr)
    i, tc, in_c = _node(P[g + 6], P[v + 2], 0, int(P[g + 8]) - 1, dt)
    return ia, j, i, ta, tb, tc, in_a and in_b and in_c


@njit(inline=True)
def leg_forces(P, T, psi, dr, dt):
    """(f_r, f_t, m0) of the table at (psi, d_r, d_t), for a leg of unit radius and E I."""
    ia, ib, ic, ta, tb, tc, _ = stencil(P, psi, dr, dt)
    wa = _weights(ta)
    wb = _weights(tb)
    c0, c1, c2 = _weights(tc)
    fr = 0.0
    ft = 0.0
    m0 = 0.0
    for a in range(3):
        for b in range(3):
            w = wa[a] * wb[b]
            i = ia + a
            j = ib + b  # T[i, j, k, field]: no view of T[i, j] (its reference count)
            fr += w * (
                c0 * T[i, j, ic, EL_FR] + c1 * T[i, j, ic + 1, EL_FR] + c2 * T[i, j, ic + 2, EL_FR]
            )
            ft += w * (
                c0 * T[i, j, ic, EL_FT] + c1 * T[i, j, ic + 1, EL_FT] + c2 * T[i, j, ic + 2, EL_FT]
            )
            m0 += w * (
                c0 * T[i, j, ic, EL_M0] + c1 * T[i, j, ic + 1, EL_M0] + c2 * T[i, j, ic + 2, EL_M0]
            )
    return fr, ft, m0


@njit
def leg_forces_slopes(P, T, psi, dr, dt):
    """f_r, f_t and their slopes along psi, d_r, d_t: (f_r, f_r_psi, f_r_r, f_r_t, f_t, ...)."""
    ia, ib, ic, ta, tb, tc, _ = stencil(P, psi, dr, dt)
    v = P_EL_INV
    wa = _weights(ta)
    wb = _weights(tb)
    c0, c1, c2 = _weights(tc)
    da = _slopes(ta, P[v])
    db = _slopes(tb, P[v + 1])
    e0, e1, e2 = _slopes(tc, P[v + 2])
    fr = 0.0
    fr_a = 0.0
    fr_b = 0.0
    fr_c = 0.0
    ft = 0.0
    ft_a = 0.0
    ft_b = 0.0
    ft_c = 0.0
    for a in range(3):
        for b in range(3):
            wab = wa[a] * wb[b]
            dab = da[a] * wb[b]
            adb = wa[a] * db[b]
            i = ia + a
            j = ib + b
            r0 = T[i, j, ic, EL_FR]
            r1 = T[i, j, ic + 1, EL_FR]
            r2 = T[i, j, ic + 2, EL_FR]
            q0 = T[i, j, ic, EL_FT]
            q1 = T[i, j, ic + 1, EL_FT]
            q2 = T[i, j, ic + 2, EL_FT]
            sr = c0 * r0 + c1 * r1 + c2 * r2
            st = c0 * q0 + c1 * q1 + c2 * q2
            fr += wab * sr
            fr_a += dab * sr
            fr_b += adb * sr
            fr_c += wab * (e0 * r0 + e1 * r1 + e2 * r2)
            ft += wab * st
            ft_a += dab * st
            ft_b += adb * st
            ft_c += wab * (e0 * q0 + e1 * q1 + e2 * q2)
    return fr, fr_a, fr_b, fr_c, ft, ft_a, ft_b, ft_c


@njit
def _sum(T, ia, ib, ic, wa, wb, wc, field):
    """One field of the spline from its 27 coefficients."""
    out = 0.0
    for a in range(3):
        for b in range(3):
            wab = wa[a] * wb[b]
            for c in range(3):
                out += wab * wc[c] * T[ia + a, ib + b, ic + c, field]
    return out


@njit
def interpolate(P, T, psi, dr, dt, val):
    """All fields of the table at (psi, d_r, d_t) into ``val`` (N_EL,); returns False outside
    the table's nodes (the leg overloaded)."""
    ia, ib, ic, ta, tb, tc, inside = stencil(P, psi, dr, dt)
    wa = _weights(ta)
    wb = _weights(tb)
    wc = _weights(tc)
    for f in range(N_EL):
        val[f] = _sum(T, ia, ib, ic, wa, wb, wc, f)
    return inside


@njit
def contact_and_energy(P, T, phi_td, t, y):
    """(contact x relative to O, elastic energy U, chord-wise compression, inside the table)
    at the state; outside the table the leg is overloaded."""
    rl = P[P_RADIUS]
    ei = P[P_BENDING]
    psi, _, _, _, _, _, dr, dt, _, _, _, _ = frame(P, phi_td, t, y[0], y[1])
    ia, ib, ic, ta, tb, tc, inside = stencil(P, psi, dr, dt)
    wa = _weights(ta)
    wb = _weights(tb)
    wc = _weights(tc)
    sc = _sum(T, ia, ib, ic, wa, wb, wc, EL_SC)
    u = _sum(T, ia, ib, ic, wa, wb, wc, EL_ENERGY)
    return rl * sc, ei / rl * u, -dr * rl, inside


@njit
def compression(P, phi_td, t, x, y):
    """(chord-wise compression in m, inside the table) at the body's place (x, y) relative
    to the contact origin: the per-step record, no lookup."""
    psi, _, _, _, _, _, dr, dt, _, _, _, _ = frame(P, phi_td, t, x, y)
    _, _, _, _, _, _, inside = stencil(P, psi, dr, dt)
    return -dr * P[P_RADIUS], inside


@njit(inline=True)
def kinematics(P, phi_td, t):
    """Leg rotation psi and its rate, the unloaded chord's angle a and rate, sin a, cos a, the
    unloaded hip (r_l = 1) and its first and second psi-derivatives."""
    w = P[P_SWEEP_RATE]
    psi = 2.0 * phi_td + w * t
    if psi < 0.0:
        a = 0.5 * psi
        da = 0.5 * w
        sa = math.sin(a)
        ca = math.cos(a)
        s = 2.0 * sa * ca  # sin(psi)
        c = 1.0 - 2.0 * sa * sa  # cos(psi)
        hx = PI + psi + s
        hy = 1.0 + c
        hx1 = 1.0 + c
        hy1 = -s
        hx2 = -s
        hy2 = -c
    else:
        a = psi
        da = w
        sa = math.sin(a)
        ca = math.cos(a)
        hx = PI + 2.0 * sa
        hy = 2.0 * ca
        hx1 = 2.0 * ca
        hy1 = -2.0 * sa
        hx2 = -2.0 * sa
        hy2 = -2.0 * ca
    return psi, w, a, da, sa, ca, hx, hy, hx1, hy1, hx2, hy2


@njit(inline=True)
def frame(P, phi_td, t, x, y):
    """Kinematics with the body at (x, y) relative to the contact origin: (psi, psi', a, a',
    sin a, cos a, d_r, d_t, and the unloaded hip's first and second psi-derivatives hx1, hy1,
    hx2, hy2)."""
    rl = P[P_RADIUS]
    psi, w, a, da, sa, ca, hx, hy, hx1, hy1, hx2, hy2 = kinematics(P, phi_td, t)
    ex = x / rl - hx
    ey = y / rl - hy
    return psi, w, a, da, sa, ca, ex * sa + ey * ca, ex * ca - ey * sa, hx1, hy1, hx2, hy2
