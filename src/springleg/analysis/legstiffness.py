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

from springleg.errors import SpringlegError
from springleg.legs import LegParameters
from springleg.legs.cleg import effective_stiffness
from springleg.legs.prbm_table import load_table


def deflection_range(leg: LegParameters) -> tuple[float, float]:
    """Valid points of deflection (m): the PRBM table on the toe, and the contact arc."""
    rl = leg.radius
    top = load_table()[-1, 0]
    first = max(0.0, rl * (math.pi - top)) + 1e-9
    last = rl * (math.pi - 2.0 * leg.touchdown_angle) - 0.2 * rl
    return first, last


def slider_positions(leg: LegParameters, d_first=None, d_last=None, count: int = 11):
    a, b = deflection_range(leg)
    d_first = a if d_first is None else d_first
    d_last = b if d_last is None else d_last
    if not a <= d_first < d_last <= b + 1e-12:
        raise SpringlegError(
            f"slider range {d_first:.4g}:{d_last:.4g} m must lie inside {a:.4g}:{b:.4g} m"
        )
    return np.arange(count, dtype=float), np.linspace(d_first, d_last, count)


def stiffness_vs_deflection(leg: LegParameters, d: np.ndarray, phi: float = 0.0) -> np.ndarray:
    return np.array(
        [effective_stiffness(leg.radius, leg.bending_stiffness, float(x), phi) for x in d]
    )


def stiffness_vs_angle(leg: LegParameters, phis: np.ndarray) -> np.ndarray:
    return np.array(
        [
            effective_stiffness(leg.radius, leg.bending_stiffness, leg.deflection_point, float(p))
            for p in phis
        ]
    )


@dataclass(frozen=True)
class StiffnessFit:
    bending_stiffness: float  # fitted E I, N m^2
    youngs_modulus: float  # E I fitted over the leg's I, Pa
    scale: float  # fitted E I over the leg's E I
    rms_residual: float  # N/m
    relative_rms: float

    def to_dict(self) -> dict:
        return dataclasses.asdict(self)


def fit_bending_stiffness(
    leg: LegParameters, d: np.ndarray, k_measured: np.ndarray, phi: float = 0.0
) -> StiffnessFit:
    """E I of the PRBM leg that best fits measured stiffness ``k_measured`` at points ``d``."""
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
