"""Grid axes: a parameter name and an increasing range of values."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from springleg import _validate as v
from springleg.analysis.parameters import canonical
from springleg.errors import SpringlegError
from springleg.limits import MAX_AXIS_POINTS


@dataclass(frozen=True)
class Axis:
    """``num`` values of parameter ``name`` from ``start`` to ``stop`` (inclusive);
    2 <= ``num`` <= ``MAX_AXIS_POINTS`` (10^4).

    Parameters
    ----------
    name : str
        A parameter of ``springleg.analysis.PARAMETERS``, or its ``_deg`` form for an angle
        in degrees (``touchdown_angle_deg``).
    start, stop : float
        The first and last values, start < stop, in the parameter's unit (SI, or degrees).
    num : int
        The number of values, 2 to ``MAX_AXIS_POINTS``.

    Raises
    ------
    SpringlegError
        An unknown name, non-finite or reversed ends, or a count out of range.
    """

    name: str
    start: float
    stop: float
    num: int

    def __post_init__(self) -> None:
        v.instance("axis name", self.name, str, "a parameter name such as 'stiffness'")
        canonical(self.name)
        for end in (self.start, self.stop):
            if not (v.is_number(end) and math.isfinite(float(end))):
                raise SpringlegError(
                    f"axis {self.name}: values must be finite numbers, got {v.short(end)}"
                )
        if not self.start < self.stop:
            raise SpringlegError(
                f"axis {self.name}: range {self.start:g}:{self.stop:g} is reversed or empty; "
                "give START < STOP"
            )
        if not v.is_whole(self.num) or self.num < 2:
            raise SpringlegError(
                f"axis {self.name}: needs at least 2 points (a whole number), got "
                f"{v.short(self.num)}"
            )
        v.whole(
            f"axis {self.name}: num",
            self.num,
            2,
            MAX_AXIS_POINTS,
            "(springleg.limits.MAX_AXIS_POINTS)",
        )

    @property
    def values(self) -> np.ndarray:
        return np.linspace(self.start, self.stop, self.num)


def parse_axis(text: str) -> Axis:
    """``NAME=START:STOP:NUM`` -> :class:`Axis` (one-line error otherwise).

    Parameters
    ----------
    text : str
        The axis as the command line takes it, e.g. ``touchdown_angle_deg=20:50:31``.

    Returns
    -------
    Axis

    Raises
    ------
    SpringlegError
        Text that does not read NAME=START:STOP:NUM, or an axis :class:`Axis` refuses.
    """
    v.instance("axis", text, str, "text NAME=START:STOP:NUM")
    name, sep, rest = text.partition("=")
    parts = rest.split(":")
    if not sep or len(parts) != 3:
        raise SpringlegError(
            f"axis {v.short(text)} must read NAME=START:STOP:NUM, e.g. stiffness=1e3:5e3:21"
        )
    try:
        start, stop = float(parts[0]), float(parts[1])
        num = int(parts[2])
    except ValueError:
        raise SpringlegError(
            f"axis {v.short(text)}: START and STOP must be numbers and NUM a whole number"
        ) from None
    return Axis(name.strip(), start, stop, num)
