"""Conservative SLIP: a point mass on a massless spring leg with a free pivot at the foot.

Reference: the study's sec. 4, eqs. (1)-(2).

| code name | study | unit |
|---|---|---|
| ``mass`` | M (2.69 kg for Edubot) | kg |
| ``gravity`` | -g (the study writes g = -9.8 m/s^2; here g is the magnitude) | m/s^2 |
| ``leg.touchdown_angle`` | theta0 | rad |
| ``leg.stiffness.stiffness`` | k | N/m |
| ``leg.rest_length.length`` | l0 | m |

Stance state (foot frame; the foot slides at ``leg.roll_speed``, zero by default):
:class:`ConservativeStance` ``(DX, Y, U, VY, SPRING_WORK, SLIDE_WORK)`` with dx = x - x_foot
and u = vx - roll_speed.  With constant leg laws and no foot slide the model conserves energy.
With a variable rest length or stiffness, eq. (2) still applies the force along the leg, and
energy changes by the spring work (reported).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from enum import IntEnum
from typing import TYPE_CHECKING, ClassVar

import numpy as np

from springleg._kernels import layout as L
from springleg._kernels.state import ConservativeStance
from springleg.errors import SpringlegError
from springleg.legs import LegLaw
from springleg.models.base import (
    ENERGY_LEVEL_SECTION,
    GaitRules,
    Linearisable,
    ModelBase,
    PoincareSection,
    StanceContext,
)

__all__ = ["ConservativeSLIP", "ConservativeStance"]
Z = ConservativeStance


@dataclass(frozen=True, kw_only=True)
class ConservativeSLIP(ModelBase):
    """The conservative SLIP of eqs. (1)-(2).

    Parameters
    ----------
    mass : float
        M, kg (> 0).
    gravity : float
        Magnitude of the gravitational acceleration, m/s^2 (> 0).
    leg : LegLaw
        A :class:`springleg.SpringLeg` or :class:`springleg.PRBMLeg`.
    rules : GaitRules
        How stance ends and the next one starts (the choices the study leaves open).

    Notes
    -----
    Flight, eq. (1): x'' = 0, y'' = -g.  Stance, eq. (2), theta the leg's angle from the
    vertical and r the distance foot -> mass:
    x'' = (k/M) (l0 - r) sin(theta), y'' = -g + (k/M) (l0 - r) cos(theta).  The study folds
    the sign into g (g = -9.8 m/s^2); here ``gravity`` is the magnitude.  The leg touches
    down at the fixed angle ``leg.touchdown_angle`` and lifts off at its rest length.

    Examples
    --------
    >>> import math
    >>> from springleg import ConstantRestLength, ConstantStiffness, SpringLeg
    >>> m = ConservativeSLIP(mass=80.0, gravity=9.81,
    ...     leg=SpringLeg(touchdown_angle=math.radians(22),
    ...         rest_length=ConstantRestLength(length=1.0),
    ...         stiffness=ConstantStiffness(stiffness=2e4)))
    >>> round(m.touchdown_height, 4)
    0.9272
    """

    FAMILY: ClassVar[int] = L.FAMILY_CONSERVATIVE
    type_name: ClassVar[str] = "conservative"
    # a passive leg on a free pivot: the map lives on an energy level (dimension 1)
    section: ClassVar[PoincareSection] = ENERGY_LEVEL_SECTION

    mass: float
    gravity: float = 9.81
    leg: LegLaw
    rules: GaitRules = field(default_factory=GaitRules)

    def __post_init__(self) -> None:
        self._check_common()

    def _check_leg(self) -> None:
        if self.leg.contact_stance:
            raise SpringlegError(
                "the elastica leg is clamped to a driven hip: use the clock-driven model "
                "(a free pivot would let the clamped leg turn freely)"
            )
        if self.leg.rolls:
            raise SpringlegError(
                "foot_motion 'roll' needs the clock-driven model (the rolling leg is turned by "
                "the hip motor): use foot_motion 'slide' here"
            )

    @property
    def stance_layout(self) -> type[IntEnum]:
        return ConservativeStance

    @property
    def conserves_energy(self) -> bool:
        """A free pivot conserves energy when the leg force depends on its length alone
        (constant laws, no foot slide); a law of the leg angle does work (reported), and a
        sweep limit that lifts a loaded leg loses the energy left in its spring."""
        lifted = self.rules.sweep_limit is not None and self.rules.at_sweep_limit == "liftoff"
        return self.leg.conservative and not lifted

    # ------------------------------------------------------------------ protocol
    # the phases (flow, guards, resets, polar) are the family's kernels: ModelBase
    # ------------------------------------------------------------------ linearisation
    # dynamic stance state w = (dx, y, u, vy); flight state q = (y, vx, vy) (x drops out)
    def var_state(self, t: float, z: np.ndarray, ctx: StanceContext) -> np.ndarray:
        return np.array(z[Z.DX : Z.VY + 1], dtype=float)

    def var_flow(self, w: np.ndarray, ctx: StanceContext) -> np.ndarray:
        return self.stance_flow(0.0, np.concatenate([w, [0.0, 0.0]]), ctx)[:4]

    def _geometry(self, w: np.ndarray) -> tuple[float, float, float, float, np.ndarray, np.ndarray]:
        dx, y = w[0], w[1]
        r = math.hypot(dx, y)
        s, c = dx / r, y / r
        theta = math.atan2(dx, y)
        grad_r = np.array([s, c, 0.0, 0.0])
        grad_theta = np.array([c / r, -s / r, 0.0, 0.0])
        return r, s, c, theta, grad_r, grad_theta

    def var_matrix(self, w: np.ndarray, ctx: StanceContext) -> np.ndarray:
        """A = df/dw of eq. (2), analytic."""
        r, s, c, theta, grad_r, grad_theta = self._geometry(w)
        force = self._spring_force(r, theta)
        dfdr, dfdtheta = self._spring_force_slopes(r, theta)
        grad_f = dfdr * grad_r + dfdtheta * grad_theta
        # d(sin theta), d(cos theta) with respect to (dx, y)
        grad_s = np.array([c * c / r, -s * c / r, 0.0, 0.0])
        grad_c = np.array([-s * c / r, s * s / r, 0.0, 0.0])
        A = np.zeros((4, 4))
        A[0, 2] = 1.0
        A[1, 3] = 1.0
        A[2] = (grad_f * s + force * grad_s) / self.mass
        A[3] = (grad_f * c + force * grad_c) / self.mass
        return A

    def var_touchdown(self, q: np.ndarray, angle: float) -> np.ndarray:
        """d w / d q at touchdown (the foot is placed relative to the hip)."""
        return np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]])

    def var_liftoff(self, w: np.ndarray, ctx: StanceContext) -> tuple[np.ndarray, np.ndarray]:
        q = np.array([w[1], w[2] + self.leg.roll_speed, w[3]])
        return q, np.array([[0.0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]])

    def var_guard_gradient(self, name: str, w: np.ndarray, ctx: StanceContext) -> np.ndarray:
        r, s, c, theta, grad_r, grad_theta = self._geometry(w)
        if name == "sweep":
            return grad_theta
        if name == "ground":
            return np.array([0.0, -1.0, 0.0, 0.0])
        if self.rules.liftoff == "zero-force":
            dfdr, dfdtheta = self._spring_force_slopes(r, theta)
            return -(dfdr * grad_r + dfdtheta * grad_theta)
        return grad_r - self._rest_length_slope(theta) * grad_theta


if TYPE_CHECKING:  # the type checker holds the class to the protocol it follows

    def _follows_the_protocol(model: ConservativeSLIP) -> Linearisable:
        return model
