"""The table of PRBM parameters over curvature ratio that C-leg laws interpolate.

``python -m springleg.legs.prbm_table`` regenerates ``data/prbm_table.csv`` from the elastica
(about a minute); the tests recompute rows of it.  Columns: curvature (L / R), rho, k_theta,
theta_max (rad, the validity range at 0.5 % tip error), load_max.  The fits use an end force
that closes the curve (direction -1), as the ground reaction does on a C-leg.
"""

from __future__ import annotations

import csv
import math
from functools import lru_cache
from importlib import resources

import numpy as np

from springleg.legs.prbm import fit_prbm

CURVATURES = np.round(np.linspace(0.05, 2 * math.pi - 0.05, 41), 6)
COLUMNS = ("curvature", "rho", "k_theta", "theta_max", "load_max")
DIRECTION = -1


def compute_row(curvature: float) -> dict:
    fit = fit_prbm(float(curvature), direction=DIRECTION)
    return {
        "curvature": float(curvature),
        "rho": fit.rho,
        "k_theta": fit.k_theta,
        "theta_max": fit.theta_max,
        "load_max": fit.load_max,
    }


@lru_cache(maxsize=1)
def load_table() -> np.ndarray:
    """The shipped table as an array (n, 5) in the order of ``COLUMNS``."""
    text = resources.files("springleg.legs").joinpath("data/prbm_table.csv").read_text()
    rows = list(csv.DictReader(text.splitlines()))
    return np.array([[float(r[c]) for c in COLUMNS] for r in rows])


def main() -> None:
    from pathlib import Path

    out = Path(__file__).parent / "data" / "prbm_table.csv"
    with out.open("w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(COLUMNS)
        for k in CURVATURES:
            row = compute_row(k)
            w.writerow([repr(row[c]) for c in COLUMNS])
            print(f"curvature {k:.4f}: rho {row['rho']:.4f}, K_Theta {row['k_theta']:.4f}")


if __name__ == "__main__":
    main()
