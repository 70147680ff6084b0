"""The table of PRBM parameters over curvature ratio that the PRBM C-leg law interpolates.

``python -m springleg.legs.prbm_table`` regenerates ``data/prbm_table.csv`` from the elastica
(about a minute); the tests recompute rows of it.  It covers curvature ratios 0.05 to 2.2.
Columns: curvature (h / r_l), rho, k_theta, theta_max (rad), load_max, error_tol.  Each row
is fitted at the smallest tip-error tolerance of 0.5 %, 1 %, 2 %, 5 % and 10 % for which a
pivot exists (all rows of the shipped table hold at 0.5 %): strongly curved segments
loaded across their clamp deflect mostly along the pseudo-rigid link, which a pinned link
cannot follow, so their fits hold only over small angles or looser tolerances (the column
says which).  The end force closes the curve (direction -1), as the ground reaction does on a
C-leg.
"""

from __future__ import annotations

import csv
from functools import lru_cache
from importlib import resources

import numpy as np

from springleg.errors import SpringlegError
from springleg.legs.prbm import fit_prbm

# beyond about 2.2 (a segment of more than 125 degrees loaded across its clamp) no pivot on the
# arc keeps the tip within 10 % of the link's circle: the table, and the PRBM law, stop there
CURVATURES = np.round(np.linspace(0.05, 2.2, 44), 6)
COLUMNS = ("curvature", "rho", "k_theta", "theta_max", "load_max", "error_tol")
TOLERANCES = (0.005, 0.01, 0.02, 0.05, 0.1)
DIRECTION = -1


def compute_row(curvature: float) -> dict:
    """One table row: the fit at the smallest tolerance that admits one."""
    for tol in TOLERANCES:
        try:
            fit = fit_prbm(float(curvature), direction=DIRECTION, error_tol=tol)
        except SpringlegError:
            continue
        return {
            "curvature": float(curvature),
            "rho": fit.rho,
            "k_theta": fit.k_theta,
            "theta_max": fit.theta_max,
            "load_max": fit.load_max,
            "error_tol": tol,
        }
    raise SpringlegError(f"no PRBM fit at curvature {curvature!r} within 10 % tip error")


@lru_cache(maxsize=1)
def load_table() -> np.ndarray:
    """The shipped table as an array (n, 6) in the order of ``COLUMNS``."""
    text = resources.files("springleg.legs").joinpath("data/prbm_table.csv").read_text()
    rows = list(csv.DictReader(text.splitlines()))
    return np.array([[float(r[c]) for c in COLUMNS] for r in rows])


@lru_cache(maxsize=1)
def splines():
    """Natural cubic splines of rho and K_Theta over the curvature ratio."""
    from scipy.interpolate import CubicSpline

    tab = load_table()
    return (
        CubicSpline(tab[:, 0], tab[:, 1], bc_type="natural"),
        CubicSpline(tab[:, 0], tab[:, 2], bc_type="natural"),
    )


@lru_cache(maxsize=1)
def spline_rows() -> np.ndarray:
    """Rows (curvature, rho, K_Theta, rho'', K_Theta'') for the compiled law."""
    tab = load_table()
    rho, kth = splines()
    k = tab[:, 0]
    return np.column_stack([k, tab[:, 1], tab[:, 2], rho(k, 2), kth(k, 2)])


def main() -> None:
    from pathlib import Path

    out = Path(__file__).parent / "data" / "prbm_table.csv"
    with out.open("w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(COLUMNS)
        for k in CURVATURES:
            row = compute_row(k)
            w.writerow([repr(row[c]) for c in COLUMNS])
            print(
                f"curvature {k:.4f}: rho {row['rho']:.4f}, K_Theta {row['k_theta']:.4f}, "
                f"tol {row['error_tol']}",
                flush=True,
            )


if __name__ == "__main__":
    main()
