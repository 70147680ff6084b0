"""How a run ended: every outcome is a named result, never an exception."""

from __future__ import annotations

import enum

from springleg._kernels import layout as L


class Outcome(enum.Enum):
    """Outcome of a simulation; ``.message`` says what happened, ``.ok`` if it is normal."""

    STRIDE_LIMIT = (L.OUT_STRIDE_LIMIT, "completed the requested number of strides")
    FELL = (L.OUT_FELL, "the body reached the ground")
    OVER_ROTATED = (L.OUT_OVER_ROTATED, "the leg swept past its limit while still loaded")
    NO_LIFTOFF = (L.OUT_NO_LIFTOFF, "no liftoff within the stance time limit (stalled)")
    BACKWARDS = (L.OUT_BACKWARDS, "the body lifted off running backwards")
    NO_FLIGHT = (L.OUT_NO_FLIGHT, "liftoff without upward velocity: no flight, no apex")
    NO_TOUCHDOWN = (
        L.OUT_NO_TOUCHDOWN,
        "apex at or below the touchdown height: the next leg cannot touch down",
    )
    CHATTER = (L.OUT_CHATTER, "too many integration steps or events in one stride (chatter)")
    SOLVER_FAILURE = (L.OUT_SOLVER_FAILURE, "the integrator failed (step underflow or NaN)")
    OVERLOADED = (
        L.OUT_OVERLOADED,
        "the elastica leg was deflected past its precomputed table (a stiffer leg, or a "
        "larger table)",
    )
    NON_FINITE = (
        L.OUT_NON_FINITE,
        "a value of the next stride overflowed to inf or NaN (extreme parameters or speed): "
        "the run ended at the last finite state",
    )

    def __init__(self, code: int, message: str) -> None:
        self.code = code
        self.message = message

    @property
    def ok(self) -> bool:
        return self is Outcome.STRIDE_LIMIT

    @property
    def label(self) -> str:
        """Lower-case name used in files and JSON, e.g. ``"no_touchdown"``."""
        return self.name.lower()

    @classmethod
    def from_code(cls, code: int) -> Outcome:
        for member in cls:
            if member.code == code:
                return member
        raise KeyError(code)


END_EVENTS = {
    L.END_REST_LENGTH: "rest-length",
    L.END_ZERO_FORCE: "zero-force",
    L.END_SWEEP_LIMIT: "sweep-limit",
    L.END_NOT_LOADED: "not-loaded",
}
