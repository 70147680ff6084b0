"""Conservative SLIP: a point mass on a massless spring leg with a free pivot at the foot.

Reference: the study's sec. 4, eqs. (1)-(2).

| code name | study | unit |
|---|---|---|
| ``mass`` | M (2.69 kg for Edubot) | kg |
| ``gravity`` | -g (the study writes g = -9.8 m/s^2; here g is the magnitude) | m/s^2 |
| ``leg.touchdown_angle`` | theta0 | rad |
| ``leg.stiffness`` | k | N/m |
| ``leg.rest_length`` | l0 | m |

Stance state (foot frame; the foot slides at ``leg.roll_speed``, zero by default):
``STANCE_LAYOUT = (dx, y, u, vy, spring_work, slide_work)`` with dx = x - x_foot and
u = vx - roll_speed.  With constant leg laws and no foot slide the model conserves energy.
With a variable rest length or stiffness, eq. (2) still applies the force along the leg, and
energy changes by the spring work (reported).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from springleg._kernels import layout as L
from springleg.errors import SpringlegError
from springleg.legs import LegParameters
from springleg.models.base import GaitRules, Guard, ModelBase, StanceContext


@dataclass(frozen=True, kw_only=True)
class ConservativeSLIP(ModelBase):
    """The conservative SLIP of eqs. (1)-(2).

    Parameters
    ----------
    mass : float
        M, kg (> 0).
    gravity : float
        Magnitude of the gravitational acceleration, m/s^2 (> 0).
    leg : LegParameters
    rules : GaitRules

    Examples
    --------
    >>> import math
    >>> from springleg import LegParameters
    >>> m = ConservativeSLIP(mass=80.0, gravity=9.81,
    ...     leg=LegParameters(touchdown_angle=math.radians(22), stiffness=2e4, rest_length=1.0))
    >>> round(m.touchdown_height, 4)
    0.9272
    """

    FAMILY = L.FAMILY_CONSERVATIVE
    STANCE_LAYOUT = ("dx", "y", "u", "vy", "spring_work", "slide_work")
    type_name = "conservative"

    mass: float
    gravity: float = 9.81
    leg: LegParameters
    rules: GaitRules = field(default_factory=GaitRules)

    def __post_init__(self) -> None:
        self._check_common()
        if self.leg.foot_motion == "roll" and self.leg.stiffness_law != "elastica":
            raise SpringlegError(
                "foot_motion 'roll' needs the clock-driven model (the rolling leg is turned by "
                "the hip motor): use foot_motion 'slide' here"
            )
        if self.leg.stiffness_law == "elastica":
            raise SpringlegError(
                "the elastica leg is clamped to a driven hip: use the clock-driven model "
                "(a free pivot would let the clamped leg turn freely)"
            )

    # ------------------------------------------------------------------ protocol
    def stance_flow(self, t: float, z: np.ndarray, ctx: StanceContext) -> np.ndarray:
        """Eq. (2) with the spring and slide work as quadratures."""
        dx, y, u, vy = z[0], z[1], z[2], z[3]
        r = math.hypot(dx, y)
        theta = math.atan2(dx, y)
        force = self._spring_force(r, theta)  # eq. (6)
        ax = force / self.mass * math.sin(theta)  # eq. (2)
        ay = -self.gravity + force / self.mass * math.cos(theta)  # eq. (2)
        rdot = (dx * u + y * vy) / r
        return np.array(
            [u, vy, ax, ay, force * rdot, self.leg.roll_speed * force * math.sin(theta)]
        )

    def polar(self, t: float, z: np.ndarray, ctx: StanceContext) -> tuple[float, float, float]:
        """(r, r', theta) of a stance state."""
        r = math.hypot(z[0], z[1])
        return r, (z[0] * z[2] + z[1] * z[3]) / r, math.atan2(z[0], z[1])

    def stance_guards(self, ctx: StanceContext) -> tuple[Guard, ...]:
        def liftoff(t: float, z: np.ndarray) -> float:
            r, rd, theta = self.polar(t, z, ctx)
            if self.rules.liftoff == "zero-force":
                return -self._spring_force(r, theta)
            return r - self._rest_length(theta)

        def ground(t: float, z: np.ndarray) -> float:
            return self.rules.ground_clearance - z[1]

        def sweep(t: float, z: np.ndarray) -> float:
            return math.atan2(z[0], z[1]) - self.sweep_limit

        return (Guard("liftoff", liftoff), Guard("ground", ground), Guard("sweep", sweep))

    def touchdown(
        self, t: float, flight: np.ndarray, angle: float
    ) -> tuple[np.ndarray, StanceContext]:
        x, y, vx, vy = flight
        length = self._rest_length(-angle)
        foot = x + length * math.sin(angle)
        z = np.array([x - foot, y, vx - self.leg.roll_speed, vy, 0.0, 0.0])
        return z, StanceContext(t_touchdown=t, foot_x=foot, phi_touchdown=-angle)

    def liftoff(self, t: float, z: np.ndarray, ctx: StanceContext) -> np.ndarray:
        vs = self.leg.roll_speed
        foot = ctx.foot_x + vs * (t - ctx.t_touchdown)
        return np.array([foot + z[0], z[1], z[2] + vs, z[3]])

    def stance_work(self, z: np.ndarray) -> dict[str, float]:
        return {"motor": 0.0, "damper": 0.0, "spring": float(z[4]), "slide": float(z[5])}

    # ------------------------------------------------------------------ linearisation
    # dynamic stance state w = (dx, y, u, vy); flight state q = (y, vx, vy) (x drops out)
    def var_state(self, t: float, z: np.ndarray, ctx: StanceContext) -> np.ndarray:
        return np.array(z[:4], dtype=float)

    def var_flow(self, w: np.ndarray, ctx: StanceContext) -> np.ndarray:
        return self.stance_flow(0.0, np.concatenate([w, [0.0, 0.0]]), ctx)[:4]

    def _geometry(self, w: np.ndarray):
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
