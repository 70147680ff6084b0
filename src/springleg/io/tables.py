"""Files for analyses: branch CSV, stability-map netCDF."""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np
import xarray as xr


def write_branch_csv(branch, path: str | Path) -> Path:
    """One row per branch point: parameter, state, apex, multipliers, stable, fold/flip marks.

    Parameters
    ----------
    branch : Branch
        A branch of :func:`springleg.analysis.continue_branch`.
    path : str or os.PathLike
        The CSV file to write.

    Returns
    -------
    pathlib.Path
        The file written.
    """
    p = Path(path)
    n_mu = branch.multipliers.shape[1] if len(branch) else 0
    # a reduced apex state is the apex height itself: write each quantity once
    state_cols = [
        k for k, n in enumerate(branch.state_names) if n not in ("apex_height", "apex_speed")
    ]
    head = [branch.name, *[branch.state_names[k] for k in state_cols], "apex_height", "apex_speed"]
    for k in range(n_mu):
        head += [f"multiplier_{k + 1}_real", f"multiplier_{k + 1}_imag"]
    head += ["stable", "mark"]
    with p.open("w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(head)
        for i in range(len(branch)):
            mark = "fold" if i in branch.folds else "flip" if i in branch.flips else ""
            row = [
                repr(float(branch.parameter[i])),
                *[repr(float(branch.state[i, k])) for k in state_cols],
                repr(float(branch.apex_height[i])),
                repr(float(branch.apex_speed[i])),
            ]
            for k in range(n_mu):
                mu = branch.multipliers[i, k]
                row += [repr(float(mu.real)), repr(float(mu.imag))]
            row += [str(bool(branch.stable[i])).lower(), mark]
            w.writerow(row)
    return p


def write_netcdf(ds: xr.Dataset, path: str | Path) -> Path:
    """netCDF through xarray: netCDF4 when the netCDF4 package is installed, else scipy's
    netCDF3 writer (no extra dependency).

    Parameters
    ----------
    ds : xarray.Dataset
        A labelled result, e.g. of :func:`springleg.sweeps.stability_map`.
    path : str or os.PathLike
        The ``.nc`` file to write.

    Returns
    -------
    pathlib.Path
        The file written.
    """
    p = Path(path)
    try:
        import netCDF4  # noqa: F401

        engine = "netcdf4"
    except ImportError:
        engine = "scipy"
    clean = ds.copy()
    for name in clean.data_vars:
        if clean[name].dtype == np.int8 and engine == "scipy":
            clean[name] = clean[name].astype(np.int16)
    clean.to_netcdf(p, engine=engine)
    return p
