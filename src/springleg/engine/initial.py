"""The state a run starts from, at a Poincare section."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from springleg import _validate as v
from springleg._kernels import layout as L
from springleg.errors import SpringlegError

SECTIONS = {"apex": L.SECTION_APEX, "touchdown": L.SECTION_TOUCHDOWN}


@dataclass(frozen=True, kw_only=True)
class InitialState:
    """Initial state at a section.

    Parameters
    ----------
    section : {"apex", "touchdown"}
        "apex": the run starts at an apex (vertical velocity zero) of the given ``height``;
        "touchdown": it starts at the instant of touchdown (the hip at the touchdown height),
        with the given ``vertical_speed`` (< 0, descending).
    speed : float
        Horizontal velocity, m/s.
    height : float or None
        Apex height (m), for section "apex".
    vertical_speed : float or None
        Vertical velocity at touchdown (m/s, < 0), for section "touchdown".
    x, t : float
        Horizontal position (m) and time (s) of the initial state.
    """

    section: str = "apex"
    speed: float
    height: float | None = None
    vertical_speed: float | None = None
    x: float = 0.0
    t: float = 0.0

    def __post_init__(self) -> None:
        v.choice("section", self.section, SECTIONS)
        v.finite("speed", self.speed)
        v.finite("x", self.x)
        v.finite("t", self.t)
        if self.section == "apex":
            if self.height is None:
                raise SpringlegError("an apex initial state needs height (m)")
            v.positive("height", self.height, "m")
            if self.vertical_speed is not None:
                raise SpringlegError(
                    "vertical_speed is zero at an apex: remove it, or use section 'touchdown'"
                )
        else:
            if self.vertical_speed is None:
                raise SpringlegError("a touchdown initial state needs vertical_speed (m/s, < 0)")
            vy = v.finite("vertical_speed", self.vertical_speed)
            if vy >= 0.0:
                raise SpringlegError(
                    f"vertical_speed at touchdown must be < 0 (descending), got {v.short(vy)}"
                )
            if self.height is not None:
                raise SpringlegError(
                    "height is set by the leg at touchdown: remove it, or use section 'apex'"
                )

    def check_against(self, model) -> None:
        """Raise if the state is impossible for ``model`` (apex at or below touchdown)."""
        if self.section == "apex":
            y_td = model.touchdown_height
            if self.height <= y_td and model.rules.low_apex == "fail":
                raise SpringlegError(
                    f"initial apex height {v.short(self.height)} m is at or below the touchdown "
                    "height "
                    f"{y_td:.6g} m: raise height, or set low_apex = 'touchdown-at-apex'"
                )

    def vector(self, model) -> np.ndarray:
        """``[t, x, y, vx, vy]`` for the kernels."""
        if self.section == "apex":
            return np.array([self.t, self.x, self.height, self.speed, 0.0])
        return np.array([self.t, self.x, model.touchdown_height, self.speed, self.vertical_speed])

    def apex(self, model) -> tuple[float, float]:
        """(height, speed) of the apex this state passes through (before its touchdown).

        Raises ``SpringlegError`` if the height overflows (a touchdown speed beyond float64's
        range for its square)."""
        if self.section == "apex":
            assert self.height is not None  # __post_init__ requires it
            return (float(self.height), float(self.speed))
        assert self.vertical_speed is not None  # __post_init__ requires it
        vy = float(self.vertical_speed)
        height = model.touchdown_height + vy * vy / (2.0 * model.gravity)
        v.derived("the apex height", height, f"vertical_speed {v.short(vy)} m/s")
        return (height, float(self.speed))

    @property
    def section_code(self) -> int:
        return SECTIONS[self.section]

    def energy(self, model) -> float:
        y = self.height if self.section == "apex" else model.touchdown_height
        vy = 0.0 if self.section == "apex" else self.vertical_speed
        return model.energy(self.x, y, self.speed, vy)
