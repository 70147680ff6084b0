"""Pseudo-rigid-body model (PRBM) of an initially curved cantilever, fitted to the elastica.

Howell's method (L. L. Howell, Compliant Mechanisms, Wiley 2001, ch. 5; Howell and Midha,
ASME J. Mech. Des. 118, 1996): the beam is replaced by a rigid link from a characteristic pivot
to the tip, held by a torsional spring.  Here the pivot lies on the undeformed beam at arc
length (1 - rho) L from the clamp (the study's eq. 16, p = (1 - rho)(S - d)); the link is the
chord from the pivot to the tip.  For an end force perpendicular to the beam at the clamp, the
load is swept from zero with the elastica (``springleg.legs.elastica``):

- ``rho`` (the characteristic radius factor; gamma for a straight beam) is the value for which
  the elastica tip stays within ``error_tol`` (0.5 %, Howell's criterion: the distance between
  the tip and the link's circle over the tip deflection) of the pseudo-rigid link's circle over
  the largest range of pseudo-rigid-body angle Theta;
- ``k_theta`` (the stiffness coefficient) is the least-squares slope through the origin of
  P_t = F_t L^2 / EI against Theta over that range (uniform in Theta), F_t the force
  component perpendicular to the link (the average of P_t / Theta is ``k_theta_mean``), so
  that the torsional spring is
  k_t = rho K_Theta E I / L (the study's eq. 10 with L = h).

Signs: the beam curves towards +y; the force is (0, ``direction`` * P).  For a half circle
(curvature pi) a force perpendicular to the clamp acts along the chord, as the ground reaction
does on a C-leg; ``direction = -1`` then closes the C.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from springleg import _validate as v
from springleg.errors import SpringlegError
from springleg.legs.elastica import solve_elastica, undeformed_point


@dataclass(frozen=True)
class PRBMFit:
    """Fitted PRBM parameters of a unit beam of initial curvature ``curvature`` = L / R.

    Parameters
    ----------
    curvature : float
        Initial curvature L / R (1).
    rho : float
        Characteristic radius factor (1): the pivot sits at (1 - rho) L from the clamp.
    k_theta : float
        Stiffness coefficient K_Theta (1) of k_t = rho K_Theta E I / L, eq. (10).
    theta_max : float
        The fit holds to ``error_tol`` for 0 <= Theta <= theta_max (rad).
    load_max : float
        The load index F L^2 / EI reached at ``theta_max`` (1).
    error_tol : float
        The relative tip error the fit is held to (1).
    max_error : float
        The largest relative tip error over the valid range (1).
    k_theta_mean : float
        The average of P_t / Theta over the range (1).
    direction : {1, -1}
        Sign of the end force (1: towards the side the beam curves to).
    """

    curvature: float
    rho: float
    k_theta: float
    theta_max: float  # rad: the fit holds to error_tol for 0 <= Theta <= theta_max
    load_max: float  # load index F L^2 / EI reached at theta_max
    error_tol: float
    max_error: float  # largest relative tip error over the valid range
    k_theta_mean: float = float("nan")  # average of P_t / Theta over the range
    direction: int = 1

    def to_dict(self) -> dict:
        return {
            "curvature": self.curvature,
            "rho": self.rho,
            "k_theta": self.k_theta,
            "theta_max": self.theta_max,
            "theta_max_deg": math.degrees(self.theta_max),
            "load_max": self.load_max,
            "error_tol": self.error_tol,
            "max_error": self.max_error,
            "k_theta_mean": self.k_theta_mean,
            "direction": self.direction,
        }


def load_sweep(curvature: float, load_max: float, n: int, direction: int = 1):
    """Elastica tips for end forces (0, direction P) perpendicular to the clamp, P from
    1e-3 ``load_max`` to ``load_max`` in geometric steps (curved beams' fits hold at small
    loads only)."""
    loads = np.geomspace(1e-3 * load_max, load_max, n)
    tips = np.empty((n, 2))
    m0 = None
    for i, p in enumerate(loads):
        f = direction * float(p)
        sol = (
            solve_elastica(curvature, 0.0, f, guess=m0)
            if m0 is not None
            else solve_elastica(curvature, 0.0, f)
        )
        m0 = sol.root_moment
        tips[i] = sol.tip
    return loads, tips


def _range_for(rho, curvature, tips, tol):
    c = np.array(undeformed_point(curvature, 1.0 - rho))
    tip0 = np.array(undeformed_point(curvature, 1.0))
    link0 = tip0 - c
    n0 = math.hypot(*link0)
    rel = tips - c
    dist = np.hypot(rel[:, 0], rel[:, 1])
    defl = np.hypot(tips[:, 0] - tip0[0], tips[:, 1] - tip0[1])
    err = np.abs(dist - n0) / defl
    ang = np.arctan2(rel[:, 1], rel[:, 0]) - math.atan2(link0[1], link0[0])
    ok = err <= tol
    last = int(np.argmin(ok)) - 1 if not ok.all() else len(ok) - 1
    return last, ang, err, rel / dist[:, None]


def fit_prbm(
    curvature: float,
    *,
    error_tol: float = 0.005,
    load_max: float | None = None,
    loads: int = 80,
    direction: int = 1,
) -> PRBMFit:
    """Fit rho and K_Theta for the curvature ratio ``curvature`` = L / R (>= 0).

    The load index is swept over (0, ``load_max``] (default 12, past Howell's range for the
    straight beam) in ``loads`` steps; the fit's validity range is where the tip error stays
    within ``error_tol``.

    Parameters
    ----------
    curvature : float
        L / R of the unit beam, in [0, 2 pi].
    error_tol : float
        Relative tip error allowed, in (0, 1) (default 0.005, Howell's 0.5 %).
    load_max : float, optional
        Largest load index F L^2 / EI of the sweep (default 12).
    loads : int
        Load steps of the sweep (2 to 10,000).
    direction : {1, -1}
        Sign of the end force (1: towards the side the beam curves to).

    Returns
    -------
    PRBMFit

    Raises
    ------
    SpringlegError
        A value out of its range.
    """
    if direction not in (1, -1):
        raise SpringlegError(f"direction must be 1 or -1, got {direction!r}")
    k0 = v.finite("curvature", curvature)
    if k0 < 0 or k0 > 2 * math.pi:
        raise SpringlegError(f"curvature must lie in [0, 2 pi] (L / R), got {curvature!r}")
    if not 0.0 < v.finite("error_tol", error_tol) < 1.0:
        raise SpringlegError(
            f"error_tol is a relative tip error, in (0, 1) (0.005 is Howell's 0.5 %), got "
            f"{v.short(error_tol)}"
        )
    pmax = load_max if load_max is not None else 12.0
    v.positive("load_max", pmax)
    v.whole("loads", loads, 2, 10_000, "(load steps of the sweep)")
    p_loads, tips = load_sweep(k0, pmax, loads, direction)
    rhos = np.linspace(0.3, 1.0, 1401)
    best = None
    for rho in rhos:
        last, ang, err, _ = _range_for(rho, k0, tips, error_tol)
        if last < 1:
            continue
        key = (abs(ang[last]), -err[: last + 1].max())
        if best is None or key > best[0]:
            best = (key, rho)
    if best is None:
        raise SpringlegError("PRBM fit failed: no pivot keeps the tip error within tolerance")
    rho = float(best[1])
    last, ang, err, unit = _range_for(rho, k0, tips, error_tol)
    th = ang[: last + 1]
    # force (0, direction P): its component perpendicular to the link direction u is P u_x
    pt = direction * p_loads[: last + 1] * unit[: last + 1, 0]
    # least-squares slope of P_t against Theta through the origin, weighted uniformly in Theta
    # over [0, theta_max] (the loads are spaced geometrically, so plain sums would favour
    # small angles)
    ath, apt = np.abs(th), np.abs(pt)
    k_fit = float(np.trapezoid(apt * ath, ath) / np.trapezoid(ath * ath, ath))
    return PRBMFit(
        curvature=k0,
        rho=rho,
        k_theta=k_fit,
        theta_max=float(abs(th[-1])),
        load_max=float(p_loads[last]),
        error_tol=error_tol,
        max_error=float(err[: last + 1].max()),
        k_theta_mean=float(np.trapezoid(apt / ath, ath) / (ath[-1] - ath[0])),
        direction=direction,
    )
