"""The pseudo-rigid-body C-leg, eqs. (6)-(10), (12)-(20), on the c-leg-toe rest length.

The curvature table of the PRBM (rho and K_Theta against h / r_l, a natural cubic spline) and
the leg-angle interpolant of the angle-only parts are packed after ``P[N_P]`` by
``springleg.legs``; see ``prbm_force``.
"""

from __future__ import annotations

import math

from springleg._kernels._jit import njit
from springleg._kernels.laws.spring import cleg_toe
from springleg._kernels.layout import (
    N_P,
    N_PHI_ROW,
    P_BENDING,
    P_DEFLECT,
    P_PHI_KNOT,
    P_PHI_N,
    P_PHI_START,
    P_PHI_STEP,
    P_RADIUS,
    P_TABLE_N,
)


@njit
def _node(P, i, col):
    return P[N_P + 5 * i + col]


@njit
def _prbm_table(P, curvature):
    """(rho, K_Theta, rho', K_Theta') at ``curvature``: the natural cubic spline through the table
    stored in
        P as rows (curvature, rho, K_Theta, rho'', K_Theta''), so the law is twice continuously
    differentiable and the integrators keep their order."""
    n = int(P[P_TABLE_N])
    k_first = _node(P, 0, 0)
    step = (_node(P, n - 1, 0) - k_first) / (n - 1)
    pos = (curvature - k_first) / step
    if pos < 0.0:
        pos = 0.0
    if pos > n - 1:
        pos = n - 1.0
    i = min(int(pos), n - 2)
    b = pos - i
    a = 1.0 - b
    ca = (a * a * a - a) * step * step / 6.0
    cb = (b * b * b - b) * step * step / 6.0
    da = -(3.0 * a * a - 1.0) * step / 6.0
    db = (3.0 * b * b - 1.0) * step / 6.0
    # no arrays here: an allocation would bring reference counting into every caller
    r0 = _node(P, i, 1)
    r1 = _node(P, i + 1, 1)
    rm0 = _node(P, i, 3)
    rm1 = _node(P, i + 1, 3)
    k0 = _node(P, i, 2)
    k1 = _node(P, i + 1, 2)
    km0 = _node(P, i, 4)
    km1 = _node(P, i + 1, 4)
    rho = a * r0 + b * r1 + ca * rm0 + cb * rm1
    k_theta = a * k0 + b * k1 + ca * km0 + cb * km1
    drho = (r1 - r0) / step + da * rm0 + db * rm1
    dk_theta = (k1 - k0) / step + da * km0 + db * km1
    return rho, k_theta, drho, dk_theta


@njit
def prbm_force_exact(P, r, phi, slopes=True):
    """F_r of the PRBM C-leg, eqs. (6)-(10), (12)-(20), with dF/dr, dF/dphi (zero unless
    ``slopes``), k_t and alpha, from the geometry itself (``prbm_force`` reads its spline).

    gamma = -phi while the leg rolls (phi < 0), 0 on the toe (see ``springleg.legs.cleg``,
    which differentiates the same geometry).
    """
    rl = P[P_RADIUS]
    d = P[P_DEFLECT]
    ei = P[P_BENDING]
    rolling = phi < 0.0
    gam = -phi if rolling else 0.0
    S = rl * (math.pi - 2.0 * gam)  # eq. (17)
    h = S - d
    rho, k_theta, drho, dkth = _prbm_table(P, h / rl)
    p = (1.0 - rho) * h  # eq. (16)
    kappa = (d + p) / rl  # eq. (15)
    half = math.sin(0.5 * kappa)
    j = 2.0 * rl * half  # eq. (14)
    mu = (S - p - d) / (2.0 * rl)  # eq. (19)
    n = 2.0 * rl * math.sin(mu)  # eq. (18)
    num = j * j + n * n - r * r
    den = 2.0 * j * n
    cs = min(1.0, max(-1.0, num / den))  # eq. (13)
    sig = math.acos(cs)
    alpha = 0.5 * math.pi + gam - sig  # eq. (12)
    beta = mu + gam  # eq. (20), = pi/2 - kappa/2 by eqs. (15)-(19)
    k_t = rho * k_theta * ei / h  # eq. (10)
    cb = half  # cos(beta) = sin(kappa / 2)
    force = k_t * alpha / (n * cb)  # eqs. (7)-(8)
    if not slopes:
        return force, 0.0, 0.0, k_t, alpha
    ssig = math.sin(sig)
    dfdr = -k_t * r / (j * n * n * ssig * cb)
    dfdphi = 0.0
    if rolling:
        dS = -2.0 * rl
        dk0 = dS / rl
        dp = -drho * dk0 * h + (1.0 - rho) * dS
        dj = rl * math.cos(0.5 * kappa) * dp / rl
        dmu = (dS - dp) / (2.0 * rl)
        dn = 2.0 * rl * math.cos(mu) * dmu
        dc = ((2.0 * j * dj + 2.0 * n * dn) * den - num * (2.0 * dj * n + 2.0 * j * dn)) / (
            den * den
        )
        dal = 1.0 + dc / ssig
        dbe = dmu + 1.0
        dkt = ei * (drho * k_theta + rho * dkth) * dk0 / h - rho * k_theta * ei * dS / (h * h)
        dfdg = (dkt * alpha + k_t * dal) / (n * cb) - force * dn / n + force * math.tan(beta) * dbe
        dfdphi = -dfdg
    return force, dfdr, dfdphi, k_t, alpha


@njit
def prbm_coefficients(P, gam):
    """The parts of the PRBM law that depend on the leg angle alone, at gamma (= -phi while
    the leg rolls): (A, B, C, k_t) with A = j^2 + n^2 and B = 2 j n (eq. 13:
    cos(sigma) = (A - r^2) / B) and C = k_t / (n cos beta) (eqs. 7-8: F = C alpha), then their
    derivatives along gamma; exact (what ``prbm_force``'s interpolant is built from)."""
    rl = P[P_RADIUS]
    d = P[P_DEFLECT]
    ei = P[P_BENDING]
    S = rl * (math.pi - 2.0 * gam)  # eq. (17)
    dS = -2.0 * rl
    h = S - d
    rho, k_theta, drho, dkth = _prbm_table(P, h / rl)
    n_tab = int(P[P_TABLE_N])
    if not _node(P, 0, 0) <= h / rl <= _node(P, n_tab - 1, 0):
        drho = 0.0  # beyond the table its end values hold
        dkth = 0.0
    drho *= dS / rl
    dkth *= dS / rl
    p = (1.0 - rho) * h  # eq. (16)
    dp = -drho * h + (1.0 - rho) * dS
    kappa = (d + p) / rl  # eq. (15)
    half = math.sin(0.5 * kappa)  # = cos(beta), eq. (20)
    dhalf = 0.5 * math.cos(0.5 * kappa) * dp / rl
    j = 2.0 * rl * half  # eq. (14)
    dj = 2.0 * rl * dhalf
    mu = (S - p - d) / (2.0 * rl)  # eq. (19)
    n = 2.0 * rl * math.sin(mu)  # eq. (18)
    dn = math.cos(mu) * (dS - dp)
    k_t = rho * k_theta * ei / h  # eq. (10)
    dkt = ei * (drho * k_theta + rho * dkth) / h - k_t * dS / h
    C = k_t / (n * half)
    dC = dkt / (n * half) - C * (dn / n + dhalf / half)
    return (
        j * j + n * n,
        2.0 * j * n,
        C,
        k_t,
        2.0 * (j * dj + n * dn),
        2.0 * (dj * n + j * dn),
        dC,
        dkt,
    )


@njit(inline=True)
def prbm_force(P, r, phi, slopes=True):
    """F_r of the PRBM C-leg, eqs. (6)-(10), (12)-(20), with dF/dr, dF/dphi (zero unless
    ``slopes``), k_t and alpha.

    The leg-angle-only parts (``prbm_coefficients``) come from their cubic Hermite
    interpolants over the leg angle, packed with the leg: exact values and slopes at nodes
    every 0.08 degree or closer, among them every knot of the PRBM table's spline (where rho
    and K_Theta change their third derivative), so that they agree with the geometry to
    about 1e-9 relative; r enters exactly, through eq. (13).  On the toe (phi >= 0) they keep their
    value at phi = 0.  Below the first node (a leg rolled past 90 degrees, or so far that
    the loaded segment is shorter than 0.35 r_l): ``prbm_force_exact``."""
    x0 = P[P_PHI_START]
    if phi < x0:
        return prbm_force_exact(P, r, phi, slopes)
    step = P[P_PHI_STEP]
    n = int(P[P_PHI_N])
    rolling = phi < 0.0
    pos = ((phi if rolling else 0.0) - x0) / step
    i = min(int(pos), n - 2)
    t = pos - i
    u = N_P + 5 * int(P[P_TABLE_N]) + N_PHI_ROW * i  # node i's row; node i + 1's follows
    v = u + N_PHI_ROW
    t2 = t * t
    t3 = t2 * t
    h00 = 2.0 * t3 - 3.0 * t2 + 1.0
    h10 = (t3 - 2.0 * t2 + t) * step
    h01 = 3.0 * t2 - 2.0 * t3
    h11 = (t3 - t2) * step
    A = h00 * P[u] + h10 * P[u + 4]
    A += h01 * P[v] + h11 * P[v + 4]
    B = h00 * P[u + 1] + h10 * P[u + 5]
    B += h01 * P[v + 1] + h11 * P[v + 5]
    C = h00 * P[u + 2] + h10 * P[u + 6]
    C += h01 * P[v + 2] + h11 * P[v + 6]
    k_t = h00 * P[u + 3] + h10 * P[u + 7]
    k_t += h01 * P[v + 3] + h11 * P[v + 7]
    gam = -phi if rolling else 0.0
    cs = min(1.0, max(-1.0, (A - r * r) / B))  # eq. (13)
    sig = math.acos(cs)
    alpha = 0.5 * math.pi + gam - sig  # eq. (12)
    force = C * alpha  # eqs. (7)-(8)
    if not slopes:
        return force, 0.0, 0.0, k_t, alpha
    ssig = math.sin(sig)
    dfdr = -2.0 * C * r / (B * ssig)
    dfdphi = 0.0
    if rolling:
        g00 = 6.0 * (t2 - t) / step
        g10 = 3.0 * t2 - 4.0 * t + 1.0
        g11 = 3.0 * t2 - 2.0 * t
        dA = g00 * (P[u] - P[v])
        dA += g10 * P[u + 4] + g11 * P[v + 4]
        dB = g00 * (P[u + 1] - P[v + 1])
        dB += g10 * P[u + 5] + g11 * P[v + 5]
        dC = g00 * (P[u + 2] - P[v + 2])
        dC += g10 * P[u + 6] + g11 * P[v + 6]
        dcs = (dA - cs * dB) / B
        dfdphi = dC * alpha + C * (-1.0 + dcs / ssig)
    return force, dfdr, dfdphi, k_t, alpha


@njit
def rest_length(P, phi):
    """The c-leg-toe rest length (the PRBM's geometry: the leg rolls to its toe)."""
    return cleg_toe(P, phi)


@njit(inline=True)
def force(P, r, phi):
    """The leg force alone (N)."""
    f, _, _, _, _ = prbm_force(P, r, phi, False)
    return f


@njit
def force_slopes(P, r, phi):
    """(F, dF/dr, dF/dphi)."""
    f, dfdr, dfdphi, _, _ = prbm_force(P, r, phi)
    return f, dfdr, dfdphi


@njit
def energy(P, r, phi):
    """Energy stored in the leg (J): k_t alpha^2 / 2, eq. (9)."""
    _, _, _, k_t, alpha = prbm_force(P, r, phi, False)
    return 0.5 * k_t * alpha * alpha


@njit
def knot_after(P, phi):
    """The first knot of the curvature table's spline above the leg angle ``phi`` (its third
    derivative jumps there: a step that straddles one costs the error control a rejection)."""
    x0 = P[P_PHI_START]
    span = P[P_PHI_STEP] * P[P_PHI_KNOT]
    k = math.floor((phi - x0) / span + 1e-9) + 1.0
    return x0 + k * span


@njit
def has_toe(P):
    """The leg rolls to its toe at phi = 0, where the law kinks."""
    return True
