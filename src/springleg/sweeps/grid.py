"""Grid axes: a parameter name and an increasing range of values."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from springleg.analysis.parameters import canonical
from springleg.errors import SpringlegError


@dataclass(frozen=True)
class Axis:
    """``num`` values of parameter ``name`` from ``start`` to ``stop`` (inclusive)."""

    name: str
    start: float
    stop: float
    num: int

    def __post_init__(self) -> None:
        canonical(self.name)
        for v in (self.start, self.stop):
            if not math.isfinite(v):
                raise SpringlegError(f"axis {self.name}: values must be finite, got {v!r}")
        if not self.start < self.stop:
            raise SpringlegError(
                f"axis {self.name}: range {self.start:g}:{self.stop:g} is reversed or empty; "
                "give START < STOP"
            )
        if isinstance(self.num, bool) or not isinstance(self.num, int) or self.num < 2:
            raise SpringlegError(f"axis {self.name}: needs at least 2 points, got {self.num!r}")

    @property
    def values(self) -> np.ndarray:
        return np.linspace(self.start, self.stop, self.num)


def parse_axis(text: str) -> Axis:
    """``NAME=START:STOP:NUM`` -> :class:`Axis` (one-line error otherwise)."""
    name, sep, rest = text.partition("=")
    parts = rest.split(":")
    if not sep or len(parts) != 3:
        raise SpringlegError(
            f"axis {text!r} must read NAME=START:STOP:NUM, e.g. stiffness=1e3:5e3:21"
        )
    try:
        start, stop = float(parts[0]), float(parts[1])
        num = int(parts[2])
    except ValueError:
        raise SpringlegError(
            f"axis {text!r}: START and STOP must be numbers and NUM a whole number"
        ) from None
    return Axis(name.strip(), start, stop, num)
