"""The C-leg's radial force from the pseudo-rigid-body model (the study's eqs. 6-10, 12-20).

Reference: the study's sec. 6.2 and Appendix A.  A half-circle leg of radius r_l is clamped (by
the slider of a variable-stiffness leg) at arc length d from the hip, the point of deflection;
the segment from there to the loading point, of arc length h = S - d, is replaced by a rigid
link from its characteristic pivot to the loading point, held by a torsional spring.

| code name | study | unit |
|---|---|---|
| ``radius`` | r_l | m |
| ``bending_stiffness`` | E I | N m^2 |
| ``deflection_point`` | d | m |
| ``gamma`` | the study's phi: the chord's angle while the leg rolls (see below) | rad |
| ``S`` | arc length hip -> loading point, eq. (17): r_l (pi - 2 gamma) | m |
| ``rho``, ``k_theta`` | rho, K_Theta, interpolated in the PRBM table at h / r_l | 1 |

Eqs. (6)-(9): F_r = k (l0 - r), F_t n = k_t alpha, F_t = F_r cos(beta), so
F_r = k_t alpha / (n cos(beta)); eq. (10): k_t = rho K_Theta E I / h.  Geometry (12)-(20):
alpha = pi/2 + gamma - sigma, r^2 = j^2 + n^2 - 2 j n cos(sigma), j = 2 r_l sin(kappa/2),
kappa = (d + p) / r_l, p = (1 - rho)(S - d), n = 2 r_l sin(mu), mu = (S - p - d)/(2 r_l),
beta = mu + gamma (= pi/2 - kappa/2, the inscribed angle at the loading point).

Leg angle.  A rigid half circle standing on its outside touches the ground at S = r_l (pi - 2
gamma) with the hip-contact chord 2 r_l cos(gamma) at the angle gamma from the vertical, for
gamma >= 0 only: at gamma = 0 the chord is the diameter and the contact is the toe (S = pi r_l).
With this program's leg angle phi (negative while the foot is ahead), a leg that touches down
at -phi0 rolls towards its toe until phi = 0 (gamma = -phi) and then stands on its toe
(gamma = 0, rest length 2 r_l) for phi > 0: the rest-length law ``"c-leg-toe"``.  The study
writes eq. (17) with its phi; on phi > 0 it would put the contact past the toe.
"""

from __future__ import annotations

import math

from springleg.errors import SpringlegError
from springleg.legs.prbm_table import load_table, splines


def prbm_parameters(curvature: float) -> tuple[float, float]:
    """(rho, K_Theta) at the curvature ratio h / r_l: natural cubic splines of the table.

    Parameters
    ----------
    curvature : float
        The curvature ratio h / r_l of the loaded segment (1), inside the table's range.

    Returns
    -------
    rho, K_Theta : float
        Howell's characteristic radius factor and stiffness coefficient (1), eq. (10).

    Raises
    ------
    SpringlegError
        A curvature ratio outside the table.
    """
    tab = load_table()
    k = tab[:, 0]
    if not k[0] - 1e-12 <= curvature <= k[-1] + 1e-12:
        raise SpringlegError(
            f"curvature ratio h / r_l = {curvature:.4g} is outside the PRBM table "
            f"[{k[0]:.3g}, {k[-1]:.3g}]: move the point of deflection further down the leg"
        )
    c = min(max(curvature, k[0]), k[-1])
    rho, kth = splines()
    return float(rho(c)), float(kth(c))


def contact_angle(phi: float) -> float:
    """gamma: the chord's angle while rolling (-phi for phi < 0), 0 on the toe."""
    return -phi if phi < 0.0 else 0.0


def geometry(
    radius: float, bending_stiffness: float, deflection_point: float, r: float, phi: float
) -> dict[str, float]:
    """Every quantity of eqs. (10), (12)-(20) at leg length r and leg angle phi."""
    rl, d = radius, deflection_point
    gam = contact_angle(phi)
    S = rl * (math.pi - 2.0 * gam)  # eq. (17)
    h = S - d
    if not h > 0.0:
        raise SpringlegError(
            f"the loading point (arc {S:.4g} m) is not beyond the point of deflection ({d:.4g} m)"
        )
    rho, k_theta = prbm_parameters(h / rl)
    p = (1.0 - rho) * h  # eq. (16)
    kappa = (d + p) / rl  # eq. (15)
    j = 2.0 * rl * math.sin(kappa / 2.0)  # eq. (14)
    mu = (S - p - d) / (2.0 * rl)  # eq. (19)
    n = 2.0 * rl * math.sin(mu)  # eq. (18)
    cos_sigma = (j * j + n * n - r * r) / (2.0 * j * n)  # eq. (13)
    sigma = math.acos(max(-1.0, min(1.0, cos_sigma)))
    alpha = math.pi / 2.0 + gam - sigma  # eq. (12)
    beta = mu + gam  # eq. (20)
    k_t = rho * k_theta * bending_stiffness / h  # eq. (10)
    return {
        "gamma": gam,
        "S": S,
        "h": h,
        "rho": rho,
        "k_theta": k_theta,
        "p": p,
        "kappa": kappa,
        "j": j,
        "mu": mu,
        "n": n,
        "sigma": sigma,
        "alpha": alpha,
        "beta": beta,
        "k_t": k_t,
    }


def radial_force_slopes(radius, bending_stiffness, deflection_point, r, phi):
    """(F_r, dF_r/dr, dF_r/dphi), differentiating eqs. (10), (12)-(20) analytically.

    Only alpha depends on r: d sigma / dr = r / (j n sin(sigma)).  Everything depends on phi
    through gamma (= -phi while rolling, so d/dphi = -d/dgamma; 0 on the toe), with rho and
    K_Theta differentiated along their splines.
    """
    g = geometry(radius, bending_stiffness, deflection_point, r, phi)
    rl, ei = radius, bending_stiffness
    j, n, sig, al, be, kt, h = g["j"], g["n"], g["sigma"], g["alpha"], g["beta"], g["k_t"], g["h"]
    cb = math.cos(be)
    force = kt * al / (n * cb)
    ssig = math.sin(sig)
    dforce_dr = -kt * r / (j * n * n * ssig * cb)
    if phi >= 0.0:
        return force, dforce_dr, 0.0
    rho_s, kth_s = splines()
    kap0 = h / rl
    drho, dkth = float(rho_s(kap0, 1)), float(kth_s(kap0, 1))
    rho, kth = g["rho"], g["k_theta"]
    # derivatives with respect to gamma
    dS = -2.0 * rl
    dh = dS
    dk0 = dh / rl
    dp = -drho * dk0 * h + (1.0 - rho) * dh
    dkap = dp / rl
    dj = rl * math.cos(0.5 * g["kappa"]) * dkap
    dmu = (dS - dp) / (2.0 * rl)
    dn = 2.0 * rl * math.cos(g["mu"]) * dmu
    num = j * j + n * n - r * r
    den = 2.0 * j * n
    dc = ((2 * j * dj + 2 * n * dn) * den - num * (2 * dj * n + 2 * j * dn)) / (den * den)
    dsig = -dc / ssig
    dal = 1.0 - dsig
    dbe = dmu + 1.0
    dkt = ei * (drho * kth + rho * dkth) * dk0 / h - rho * kth * ei * dh / (h * h)
    dF = (dkt * al + kt * dal) / (n * cb) - force * dn / n + force * math.tan(be) * dbe
    return force, dforce_dr, -dF


def radial_force(radius, bending_stiffness, deflection_point, r, phi) -> float:
    """F_r (N), pushing when positive: k_t alpha / (n cos(beta)), eqs. (6)-(8)."""
    g = geometry(radius, bending_stiffness, deflection_point, r, phi)
    return g["k_t"] * g["alpha"] / (g["n"] * math.cos(g["beta"]))


def torsion_energy(radius, bending_stiffness, deflection_point, r, phi) -> float:
    """Energy in the torsional spring, k_t alpha^2 / 2 (J)."""
    g = geometry(radius, bending_stiffness, deflection_point, r, phi)
    return 0.5 * g["k_t"] * g["alpha"] ** 2


def rest_length(radius: float, phi: float) -> float:
    """2 r_l cos(gamma): rolling towards the toe, then on it (law ``"c-leg-toe"``)."""
    return 2.0 * radius * math.cos(contact_angle(phi))


def effective_stiffness(
    radius, bending_stiffness, deflection_point, phi, compression: float = 1e-7
) -> float:
    """Radial stiffness k = F_r / (l0 - r) at a small compression (N/m), eq. (9).

    Eq. (9): k = k_t alpha / (n (l0 - r) cos(beta)), with k_t from eq. (10) and the
    geometry of eqs. (12)-(20).

    Parameters
    ----------
    radius : float
        C-leg radius r_l (m).
    bending_stiffness : float
        E I of the leg (N m^2).
    deflection_point : float
        d, arc length from the hip to the point of deflection (m).
    phi : float
        Leg angle from the vertical (rad).
    compression : float
        The compression l0 - r at which F_r is taken, relative to r_l (1).

    Returns
    -------
    float
        k (N/m).
    """
    l0 = rest_length(radius, phi)
    c = compression * radius
    return radial_force(radius, bending_stiffness, deflection_point, l0 - c, phi) / c
