"""Leg parameters and the evaluation of their laws."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from springleg import _validate as v
from springleg._kernels import laws as _k
from springleg._kernels import layout as L
from springleg.errors import SpringlegError

REST_LENGTH_LAWS = {"constant": L.REST_CONSTANT, "c-leg": L.REST_CLEG}
STIFFNESS_LAWS = {"constant": L.STIFF_CONSTANT, "cosine": L.STIFF_COSINE}


@dataclass(frozen=True, kw_only=True)
class LegParameters:
    """A leg: touchdown angle, and rest-length and stiffness laws (SI units, radians).

    Parameters
    ----------
    touchdown_angle : float
        Leg angle from the vertical at touchdown, rad, in [0, pi/2); the foot lands ahead of
        the hip.
    stiffness : float
        k (N/m); k0 of eq. (11) under the cosine law.
    rest_length : float, optional
        Rest length of a straight leg (m). Defaults to the C-leg's diameter 2 r_l when
        ``radius`` is given.  Not used by the C-leg law, where eq. (5) sets the length.
    radius : float, optional
        C-leg radius r_l (m). Required by the C-leg law.
    rest_length_law : {"constant", "c-leg"}
    stiffness_law : {"constant", "cosine"}
    stiffness_decay : float
        C2 of eq. (11), >= 0; the study gives no value.
    roll_speed : float
        Foot slide speed in stance (m/s, Fig. 5); the study gives no value. Default 0.

    Examples
    --------
    >>> leg = LegParameters(touchdown_angle=math.radians(20), stiffness=1400.0, radius=0.0675)
    >>> round(leg.rest_length_at(0.0), 4)
    0.135
    """

    touchdown_angle: float
    stiffness: float
    rest_length: float | None = None
    radius: float | None = None
    rest_length_law: str = "constant"
    stiffness_law: str = "constant"
    stiffness_decay: float = 0.0
    roll_speed: float = 0.0

    def __post_init__(self) -> None:
        a = v.finite("touchdown_angle", self.touchdown_angle)
        if not 0.0 <= a < math.pi / 2:
            raise SpringlegError(
                f"touchdown_angle must lie in [0, 90) degrees, got {math.degrees(a):.6g} degrees"
            )
        v.positive("stiffness", self.stiffness, "N/m")
        v.choice("rest_length_law", self.rest_length_law, REST_LENGTH_LAWS)
        v.choice("stiffness_law", self.stiffness_law, STIFFNESS_LAWS)
        v.nonnegative("stiffness_decay", self.stiffness_decay)
        v.finite("roll_speed", self.roll_speed)
        if self.radius is not None:
            v.positive("radius", self.radius, "m")
        if self.rest_length is not None:
            v.positive("rest_length", self.rest_length, "m")
        if self.rest_length_law == "c-leg":
            if self.radius is None:
                raise SpringlegError("rest_length_law 'c-leg' needs the C-leg radius: set radius")
            if self.rest_length is not None and not math.isclose(
                self.rest_length, 2.0 * self.radius, rel_tol=1e-9
            ):
                raise SpringlegError(
                    f"rest_length {self.rest_length!r} conflicts with the c-leg law, which sets "
                    f"it from radius (2 r_l = {2.0 * self.radius!r}): remove rest_length or "
                    "set it to twice the radius"
                )
        elif self.rest_length is None:
            if self.radius is None:
                raise SpringlegError(
                    "a constant-length leg needs rest_length (or radius, for 2 r_l)"
                )
            object.__setattr__(self, "rest_length", 2.0 * self.radius)

    # ------------------------------------------------------------------ evaluation
    def pack_into(self, P: np.ndarray) -> None:
        """Write the leg's fields into a kernel parameter vector."""
        P[L.P_TD_ANGLE] = self.touchdown_angle
        P[L.P_REST_LENGTH] = self.rest_length if self.rest_length is not None else 0.0
        P[L.P_STIFFNESS] = self.stiffness
        P[L.P_RADIUS] = self.radius if self.radius is not None else 0.0
        P[L.P_DECAY] = self.stiffness_decay
        P[L.P_ROLL_SPEED] = self.roll_speed
        P[L.P_REST_LAW] = REST_LENGTH_LAWS[self.rest_length_law]
        P[L.P_STIFF_LAW] = STIFFNESS_LAWS[self.stiffness_law]

    def _packed(self) -> np.ndarray:
        P = np.zeros(L.N_P)
        self.pack_into(P)
        return P

    def rest_length_at(self, phi: float) -> float:
        """Rest length (m) at leg angle ``phi`` (rad)."""
        return float(_k.rest_length(self._packed(), float(phi))[0])

    def stiffness_at(self, phi: float) -> float:
        """Radial stiffness (N/m) at leg angle ``phi`` (rad)."""
        return float(_k.stiffness(self._packed(), float(phi))[0])

    @property
    def touchdown_height(self) -> float:
        """Hip height (m) at touchdown: l0(-phi0) cos(phi0)."""
        return float(_k.touchdown_height(self._packed(), self.touchdown_angle))
