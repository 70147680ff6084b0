"""Result files: per-stride CSV and dense trajectory CSV."""

from __future__ import annotations

import csv
from pathlib import Path

from springleg.engine.results import STRIDE_COLUMNS, SimulationResult

STRIDE_CSV_COLUMNS = ("stride", *STRIDE_COLUMNS)
"""The columns of ``strides.csv``: the stride's number, then :data:`STRIDE_COLUMNS`."""


def write_strides_csv(result: SimulationResult, path: str | Path) -> Path:
    """One row per completed stride (SI units; angles in rad).

    Parameters
    ----------
    result : SimulationResult
        The run whose strides are written (columns ``STRIDE_CSV_COLUMNS``).
    path : str or os.PathLike
        The CSV file to write.

    Returns
    -------
    pathlib.Path
        The file written.
    """
    p = Path(path)
    with p.open("w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(STRIDE_CSV_COLUMNS)
        # column by column (each formed once): linear in the number of strides
        cols = []
        for c in STRIDE_CSV_COLUMNS:
            if c == "stride":
                cols.append([str(i) for i in range(1, result.n_strides + 1)])
                continue
            values = result.strides[c].tolist()
            if c == "steps":
                values = [str(int(v)) for v in values]
            elif c != "liftoff_event":
                values = [repr(v) for v in values]  # shortest text that reads back exactly
            cols.append(values)
        w.writerows(zip(*cols, strict=True))
    return p


def write_trajectory_csv(result: SimulationResult, path: str | Path) -> Path:
    """Dense samples: t (s), x, y (m), vx, vy (m/s), phase, foot_x (m, stance only).

    Parameters
    ----------
    result : SimulationResult
        A run simulated with ``dense=True``.
    path : str or os.PathLike
        The CSV file to write.

    Returns
    -------
    pathlib.Path
        The file written.

    Raises
    ------
    ValueError
        The result has no dense samples.
    """
    if result.samples is None:
        raise ValueError("the result has no dense samples: simulate with dense=True")
    s = result.samples
    p = Path(path)
    with p.open("w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(("t", "x", "y", "vx", "vy", "phase", "foot_x"))
        names = ("flight", "stance")
        phase = s.phase.tolist()
        cols = [[repr(v) for v in a.tolist()] for a in (s.t, s.x, s.y, s.vx, s.vy)]
        cols.append([names[k] for k in phase])
        cols.append(
            ["" if k == 0 else repr(v) for k, v in zip(phase, s.foot_x.tolist(), strict=True)]
        )
        w.writerows(zip(*cols, strict=True))
    return p
