"""Radial stiffness of a PRBM C-leg against its point of deflection and its leg angle, and
the fit of its bending stiffness to measured (slider position, stiffness) pairs.

The study's Figure 8 plots the radial stiffness of a variable-stiffness C-leg against slider
positions 0 to 10, the slider setting the point of deflection d (larger numbers further from
the hip).  Here position i stands for d = d_first + i (d_last - d_first) / 10, an explicit
mapping (the study gives none).  The stiffness is the effective k = F_r / (l0 - r) at a small
compression and the leg angle ``phi`` (default 0, the leg vertical as on a force plate).
The PRBM stiffness is proportional to E I, so the fit to measured pairs is linear: the E I
that minimises the squared error, in closed form.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from springleg._progress import Progress
from springleg.errors import SpringlegError
from springleg.legs import PRBMLeg
from springleg.legs.cleg import effective_stiffness
from springleg.legs.prbm_table import load_table


def deflection_range(leg: PRBMLeg) -> tuple[float, float]:
    """Valid points of deflection (m): the PRBM table on the toe, and the contact arc."""
    rl = leg.radius
    top = load_table()[-1, 0]
    first = max(0.0, rl * (math.pi - top)) + 1e-9
    last = rl * (math.pi - 2.0 * leg.touchdown_angle) - 0.2 * rl
    return first, last


def slider_positions(leg: PRBMLeg, d_first=None, d_last=None, count: int = 11):
    a, b = deflection_range(leg)
    d_first = a if d_first is None else d_first
    d_last = b if d_last is None else d_last
    if not a <= d_first < d_last <= b + 1e-12:
        raise SpringlegError(
            f"slider range {d_first:.4g}:{d_last:.4g} m must lie inside {a:.4g}:{b:.4g} m"
        )
    return np.arange(count, dtype=float), np.linspace(d_first, d_last, count)


def stiffness_vs_deflection(leg: PRBMLeg, d: np.ndarray, phi: float = 0.0) -> np.ndarray:
    """Radial stiffness (N/m, eq. 9) of ``leg`` with its point of deflection at each ``d``.

    Parameters
    ----------
    leg : PRBMLeg
        The leg (its radius and E I; its own ``deflection_point`` is not used).
    d : numpy.ndarray
        Points of deflection, arc length from the hip (m), within the PRBM table's range.
    phi : float
        The leg angle (rad; default 0, the leg vertical as on a force plate).

    Returns
    -------
    numpy.ndarray
        k at each ``d`` (N/m).
    """
    return np.array(
        [effective_stiffness(leg.radius, leg.bending_stiffness, float(x), phi) for x in d]
    )


def stiffness_vs_angle(leg: PRBMLeg, phis: np.ndarray) -> np.ndarray:
    """Radial stiffness (N/m, eq. 9) of ``leg`` through stance, at each leg angle.

    Parameters
    ----------
    leg : PRBMLeg
        The leg, with its point of deflection.
    phis : numpy.ndarray
        Leg angles from the vertical (rad; negative while the foot is ahead of the hip).

    Returns
    -------
    numpy.ndarray
        k at each angle (N/m).
    """
    return np.array(
        [
            effective_stiffness(leg.radius, leg.bending_stiffness, leg.deflection_point, float(p))
            for p in phis
        ]
    )


@dataclass(frozen=True)
class StiffnessFit:
    """The bending stiffness that best fits measured stiffness (:func:`fit_bending_stiffness`).

    Parameters
    ----------
    bending_stiffness : float
        The fitted E I (N m^2).
    youngs_modulus : float
        The fitted E I over the leg's I (Pa).
    scale : float
        The fitted E I over the leg's (1).
    rms_residual : float
        RMS of measured minus fitted stiffness (N/m).
    relative_rms : float
        ``rms_residual`` over the RMS of the measured stiffness (1).
    """

    bending_stiffness: float  # fitted E I, N m^2
    youngs_modulus: float  # E I fitted over the leg's I, Pa
    scale: float  # fitted E I over the leg's E I
    rms_residual: float  # N/m
    relative_rms: float

    def to_dict(self) -> dict:
        return dataclasses.asdict(self)


def fit_bending_stiffness(
    leg: PRBMLeg, d: np.ndarray, k_measured: np.ndarray, phi: float = 0.0
) -> StiffnessFit:
    """E I of the PRBM leg that best fits measured stiffness ``k_measured`` at points ``d``.

    The PRBM stiffness is proportional to E I (eq. 10), so the least-squares fit is closed
    form: scale = (k_model . k_measured) / (k_model . k_model).

    Parameters
    ----------
    leg : PRBMLeg
        The leg whose E I is scaled.
    d : numpy.ndarray
        Points of deflection of the measurements (m).
    k_measured : numpy.ndarray
        The measured stiffness at each (N/m), finite and > 0.
    phi : float
        Leg angle of the measurements (rad; default 0, vertical).

    Returns
    -------
    StiffnessFit

    Raises
    ------
    SpringlegError
        No measurement, or one that is not finite and > 0.
    """
    k_measured = np.asarray(k_measured, dtype=float)
    if k_measured.size < 1 or not np.all(np.isfinite(k_measured)) or np.any(k_measured <= 0):
        raise SpringlegError("measured stiffness values must be finite and > 0 N/m")
    model = stiffness_vs_deflection(leg, np.asarray(d, dtype=float), phi)
    scale = float(model @ k_measured / (model @ model))
    resid = k_measured - scale * model
    rms = float(np.sqrt(np.mean(resid**2)))
    ei = scale * leg.bending_stiffness
    inertia = leg.bending_stiffness / leg.youngs_modulus
    return StiffnessFit(ei, ei / inertia, scale, rms, rms / float(np.sqrt(np.mean(k_measured**2))))


# ---------------------------------------------------------------- the elastica C-leg
def _scale(leg: PRBMLeg) -> float:
    return leg.bending_stiffness / leg.radius**3


def elastica_stiffness_vs_deflection(
    leg: PRBMLeg, d: np.ndarray, phi: float = 0.0, *, held: bool = False
) -> np.ndarray:
    """Radial stiffness (N/m) of the elastica C-leg held by the slider at arc lengths ``d``
    (m), unloaded, at the leg angle ``phi``: the elastica's curve of Figure 8.

    Default: with no force across the chord, k_rr - k_rt^2 / k_tt, the stiffness a radial
    spring on a free pivot would need (what the PRBM law models); ``held=True``: k_rr, with
    the hip held on the chord."""
    from springleg.legs.elastica_cleg import leg_rotation, stiffness_matrices

    K = stiffness_matrices(leg_rotation(phi), 0.0, 0.0, np.asarray(d, float) / leg.radius)
    if held:
        return K[..., 0, 0] * _scale(leg)
    return (K[..., 0, 0] - K[..., 0, 1] * K[..., 1, 0] / K[..., 1, 1]) * _scale(leg)


@dataclass(frozen=True)
class ElasticaStance:
    """The elastica C-leg through stance (leg angle x chord-wise load), SI units.

    ``k_rr``, ``k_tt``, ``k_rt``: radial and tangential stiffness and their coupling (N/m);
    ``k_free``: the radial stiffness with no force across the chord, k_rr - k_rt^2 / k_tt;
    ``force``: the chord-wise force at that compression (N); ``tangential_force``: the force
    across the chord that holding the hip on the chord takes (N); ``contact``: arc length hip
    -> contact (m); ``bending_peak``: arc length where the bending moment is largest (m).
    Arrays of shape (n_angles, n_compressions).
    """

    leg_angle: np.ndarray
    compression: np.ndarray
    force: np.ndarray
    tangential_force: np.ndarray
    k_rr: np.ndarray
    k_tt: np.ndarray
    k_rt: np.ndarray
    k_free: np.ndarray
    contact: np.ndarray
    bending_peak: np.ndarray


def elastica_stance(
    leg: PRBMLeg,
    phis: np.ndarray,
    compressions: np.ndarray,
    clamp: float = 0.0,
    *,
    progress: Progress | None = None,
) -> ElasticaStance:
    """Stiffness, coupling and where the bending concentrates, over leg angles ``phis``
    (rad) and chord-wise compressions (m, >= 0) of the hip, from the elastica directly.

    ``progress(stage, done, total)`` (``springleg._progress``): the Newton iterations of the
    two batched solves, stages ``"elastica contact"`` and ``"elastica stiffness"``."""
    from springleg.legs.elastica_cleg import (
        chord_forces,
        leg_rotation,
        solve_displaced,
        stiffness_matrices,
    )

    rl = leg.radius
    ph, cm = np.meshgrid(np.asarray(phis, float), np.asarray(compressions, float), indexing="ij")
    psi = leg_rotation(ph)
    d_r = -cm / rl
    sol = solve_displaced(
        psi.ravel(), d_r.ravel(), 0.0 * d_r.ravel(), clamp=clamp / rl, progress=progress
    )
    f_r, f_t = chord_forces(sol)
    K = stiffness_matrices(psi, d_r, 0.0, clamp / rl, progress=progress) * _scale(leg)
    fs = leg.bending_stiffness / rl**2
    return ElasticaStance(
        leg_angle=ph,
        compression=cm,
        force=f_r.reshape(ph.shape) * fs,
        tangential_force=f_t.reshape(ph.shape) * fs,
        k_rr=K[..., 0, 0],
        k_tt=K[..., 1, 1],
        k_rt=0.5 * (K[..., 0, 1] + K[..., 1, 0]),
        k_free=K[..., 0, 0] - K[..., 0, 1] * K[..., 1, 0] / K[..., 1, 1],
        contact=sol.s_c.reshape(ph.shape) * rl,
        bending_peak=sol.s_peak.reshape(ph.shape) * rl,
    )
