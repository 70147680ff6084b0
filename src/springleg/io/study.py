"""Files of a study (``springleg reproduce``): CSV tables, JSON, TOML configs, netCDF maps.

One spelling of "no value" everywhere: an empty CSV field, null in JSON (never NaN:
``allow_nan=False`` refuses one that slipped through), ``-`` in the report.  CSV booleans are
``true``/``false``; lists (multipliers) are JSON inside their field.  Every file is written
atomically (``springleg.io.runs``).
"""

from __future__ import annotations

import csv
import json
import math
from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np

from springleg.io.config import dump_config
from springleg.io.runs import put, write_text
from springleg.io.tables import write_netcdf


def no_value(v) -> bool:
    """No value: None, an empty string, or a float that is not finite (no gait, no share)."""
    if v is None or (isinstance(v, str) and v == ""):
        return True
    return isinstance(v, (float, np.floating)) and not math.isfinite(v)


def json_ready(v):
    """``v`` with every missing or non-finite number as None and numpy scalars as Python's."""
    if isinstance(v, Mapping):
        return {k: json_ready(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [json_ready(x) for x in v]
    if isinstance(v, (bool, np.bool_)):
        return bool(v)
    if isinstance(v, (float, np.floating)):
        return float(v) if math.isfinite(v) else None
    if isinstance(v, np.integer):
        return int(v)
    return v


def csv_field(v):
    """One CSV field: empty for no value, ``true``/``false``, JSON for lists."""
    if isinstance(v, (list, tuple, dict)):
        return json.dumps(json_ready(v), allow_nan=False)
    if no_value(v):
        return ""
    if isinstance(v, (bool, np.bool_)):
        return "true" if v else "false"
    if isinstance(v, np.floating):
        return float(v)
    return v


def write_csv(path: str | Path, rows: Sequence[Mapping]) -> Path:
    """Rows of a table as CSV, columns in the order they first appear (a row may lack later
    columns: an empty field)."""
    if not rows:
        return write_text(path, "")

    def write(tmp: Path) -> None:
        keys = list(dict.fromkeys(k for r in rows for k in r))
        with tmp.open("w", newline="") as fh:
            w = csv.DictWriter(fh, fieldnames=keys, restval="")
            w.writeheader()
            for r in rows:
                w.writerow({k: csv_field(v) for k, v in r.items()})

    return put(path, write)


def write_json(path: str | Path, doc) -> Path:
    """``doc`` as indented JSON, no value as null."""
    return write_text(path, json.dumps(json_ready(doc), indent=2, allow_nan=False))


def write_gait_config(path: str | Path, model, initial, comment: str) -> Path:
    """A leg's gait as a config that ``springleg fixed-point`` reads."""
    return write_text(path, dump_config(model, initial, comment=comment))


def write_map(path: str | Path, ds) -> Path:
    """A labelled stability map as netCDF."""
    return put(path, lambda tmp: write_netcdf(ds, tmp))
