"""Small validators shared by the parameter dataclasses; messages quote the bad value."""

from __future__ import annotations

import math
from collections.abc import Iterable

from springleg.errors import SpringlegError


def finite(name: str, value: float) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise SpringlegError(f"{name} must be a number, got {value!r}")
    v = float(value)
    if not math.isfinite(v):
        raise SpringlegError(f"{name} must be a finite number, got {value!r}")
    return v


def positive(name: str, value: float, unit: str = "") -> float:
    v = finite(name, value)
    if v <= 0.0:
        raise SpringlegError(f"{name} must be > 0{(' ' + unit) if unit else ''}, got {value!r}")
    return v


def nonnegative(name: str, value: float, unit: str = "") -> float:
    v = finite(name, value)
    if v < 0.0:
        raise SpringlegError(f"{name} must be >= 0{(' ' + unit) if unit else ''}, got {value!r}")
    return v


def choice(name: str, value: str, options: Iterable[str]) -> str:
    opts = tuple(options)
    if value not in opts:
        raise SpringlegError(
            f"{name} must be one of {', '.join(repr(o) for o in opts)}, got {value!r}"
        )
    return value


def flag(name: str, value: bool) -> bool:
    if not isinstance(value, bool):
        raise SpringlegError(f"{name} must be true or false, got {value!r}")
    return value
