"""Observed strides from files: the ``strides.csv`` that ``springleg simulate --out`` writes."""

from __future__ import annotations

import csv
from pathlib import Path

from springleg._validate import path as _path
from springleg.analysis.identify import OPTIONAL_COLUMNS, REQUIRED_COLUMNS, ObservedStrides
from springleg.errors import SpringlegError


def read_strides_csv(*paths: str | Path) -> ObservedStrides:
    """The pairs of consecutive strides of one or more ``strides.csv`` files (one run each).

    Parameters
    ----------
    *paths : str or os.PathLike
        CSV files with a header row and the columns ``apex_height`` (m), ``apex_speed``
        (m/s), and optionally ``stride``, ``apex_time`` and ``stance_time`` (s), as
        ``springleg simulate --out`` writes them; other columns are ignored.

    Returns
    -------
    ObservedStrides
        The pairs of every file, in order (a file of n strides gives n - 1 pairs).

    Raises
    ------
    SpringlegError
        A missing or unreadable file, a missing column, a value that is not a number.
    """
    if not paths:
        raise SpringlegError("give at least one strides.csv")
    parts = []
    for p in paths:
        p = Path(p)
        name = _path(str(p))
        try:
            with p.open(newline="") as fh:
                rows = list(csv.reader(fh))
        except OSError as exc:
            raise SpringlegError(f"cannot read {name}: {exc.strerror or exc}") from None
        except UnicodeDecodeError:
            raise SpringlegError(f"{name} is not a text CSV file") from None
        if not rows:
            raise SpringlegError(f"{name} is empty: give a strides.csv with a header row")
        head = [h.strip() for h in rows[0]]
        wanted = {c: head.index(c) for c in REQUIRED_COLUMNS + OPTIONAL_COLUMNS if c in head}
        columns = {}
        for c, k in wanted.items():
            values = []
            for line, row in enumerate(rows[1:], start=2):
                text = row[k].strip() if k < len(row) else ""
                try:
                    values.append(float(text) if text else float("nan"))
                except ValueError:
                    raise SpringlegError(
                        f"{name} line {line}: column {c} holds {text[:40]!r}, not a number"
                    ) from None
            columns[c] = values
        parts.append(ObservedStrides.from_columns(columns, source=name))
    return ObservedStrides.concatenate(parts)
