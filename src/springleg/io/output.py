"""Result files: per-stride CSV and dense trajectory CSV."""

from __future__ import annotations

import csv
from pathlib import Path

from springleg.engine.results import SimulationResult

STRIDE_CSV_COLUMNS = (
    "stride",
    "apex_height",
    "apex_speed",
    "energy",
    "touchdown_time",
    "liftoff_time",
    "apex_time",
    "stance_time",
    "flight_time",
    "liftoff_event",
    "touchdown_angle",
    "liftoff_angle",
    "touchdown_vy",
    "liftoff_vx",
    "liftoff_vy",
    "max_compression",
    "touchdown_work",
    "motor_work",
    "damper_loss",
    "spring_work",
    "slide_work",
    "spring_energy_lost",
    "steps",
)


def write_strides_csv(result: SimulationResult, path: str | Path) -> Path:
    """One row per completed stride (SI units; angles in rad)."""
    p = Path(path)
    with p.open("w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(STRIDE_CSV_COLUMNS)
        for i in range(result.n_strides):
            row = result.strides.row(i)
            row["stride"] = i + 1
            w.writerow(
                [row[c] if isinstance(row[c], str) else repr(row[c]) for c in STRIDE_CSV_COLUMNS]
            )
    return p


def write_trajectory_csv(result: SimulationResult, path: str | Path) -> Path:
    """Dense samples: t (s), x, y (m), vx, vy (m/s), phase, foot_x (m, stance only)."""
    if result.samples is None:
        raise ValueError("the result has no dense samples: simulate with dense=True")
    s = result.samples
    p = Path(path)
    with p.open("w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(("t", "x", "y", "vx", "vy", "phase", "foot_x"))
        names = ("flight", "stance")
        for i in range(len(s.t)):
            foot = "" if s.phase[i] == 0 else repr(float(s.foot_x[i]))
            w.writerow(
                (
                    repr(float(s.t[i])),
                    repr(float(s.x[i])),
                    repr(float(s.y[i])),
                    repr(float(s.vx[i])),
                    repr(float(s.vy[i])),
                    names[s.phase[i]],
                    foot,
                )
            )
    return p
