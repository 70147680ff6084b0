"""Damped clock-driven SLIP: the leg swept at a constant rate by an ideal hip motor.

Reference: the study's sec. 5, eqs. (3)-(4); the clock-driven SLIP of Altendorfer, Koditschek
and Holmes for RHex.

| code name | study | unit |
|---|---|---|
| ``mass`` | M | kg |
| ``gravity`` | -g (magnitude here) | m/s^2 |
| ``damping`` | b, eq. (3) | N s/m |
| ``sweep_rate`` | phi' = C1, eq. (4) | rad/s |
| ``leg.touchdown_angle`` | phi0; phi runs from -phi0 at touchdown | rad |

Stance (polar about the foot, which slides at ``leg.roll_speed``)::

    phi' = C1,   r'' = [r C1^2] - g cos(phi) + (k/M)(l0 - r) - (b/M) r'        eq. (4)

``centripetal=True`` (default) keeps the bracketed term, which Newton's laws give for a leg
turning at C1; ``False`` is eq. (4) as printed.  ``damping_mode="radial"`` (default, eq. 4)
damps r'; ``"velocity"`` follows eq. (3)'s words, a damper opposing the body's whole velocity
relative to the foot.  Because phi is held by the motor, the tangential part of that damper only
loads the motor: r(t) is the same in both modes, the motor work and damper loss differ.

At touchdown the radial rate is kept and the tangential rate is set to l0 C1 by the motor (an
impulsive change of energy, reported as the touchdown work).  The motor force that holds
phi'' = 0 is F = M (2 r' C1 - g sin(phi)) - F_damper,t, its torque r F, its power r F C1.

Stance state :class:`ClockStance` ``(R, RDOT, MOTOR_WORK, DAMPER_LOSS, SPRING_WORK,
SLIDE_WORK)``; with the elastica leg, the compiled engine's :class:`ElasticaStance`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from enum import IntEnum
from typing import TYPE_CHECKING, ClassVar

import numpy as np

from springleg import _validate as v
from springleg._kernels import layout as L
from springleg._kernels.families import clock as clock_kernel
from springleg._kernels.state import ClockStance, ElasticaStance
from springleg.errors import SpringlegError
from springleg.legs import LegLaw
from springleg.models.base import (
    APEX_SECTION,
    GaitRules,
    Linearisable,
    ModelBase,
    PoincareSection,
    StanceContext,
)

__all__ = ["DAMPING_MODES", "ClockDrivenSLIP", "ClockStance", "ElasticaStance"]
Z = ClockStance

DAMPING_MODES = {"radial": L.DAMP_RADIAL, "velocity": L.DAMP_VELOCITY}


@dataclass(frozen=True, kw_only=True)
class ClockDrivenSLIP(ModelBase):
    """The damped clock-driven SLIP of eqs. (3)-(4).

    Parameters
    ----------
    mass : float
        M, kg (> 0).
    gravity : float
        Magnitude of gravity, m/s^2 (> 0).
    leg : LegLaw
        A :class:`springleg.SpringLeg`, :class:`springleg.PRBMLeg` or
        :class:`springleg.ElasticaLeg`.
    damping : float
        b, N s/m (>= 0). The study gives no value.
    sweep_rate : float
        Leg angular velocity in stance, rad/s (>= 0); 4.19 rad/s in the study's gait.
    centripetal : bool
        Keep the r phi'^2 term (default True) or use eq. (4) as printed.
    damping_mode : {"radial", "velocity"}
        What the damper of eq. (3) opposes: the radial rate r' (eq. 4, default) or the
        mass's velocity (the study's text).
    rules : GaitRules
        How stance ends and the next one starts (the choices the study leaves open).

    Notes
    -----
    Stance, eq. (4), with the damper of eq. (3) in parallel with the spring:
    phi' = C1 (``sweep_rate``), r'' = r C1^2 - g cos(phi) + (k/M) (l0 - r) - (b/M) r', with
    ``gravity`` = g the magnitude (the study folds the sign into g).  The printed eq. (4) has
    no centripetal term r C1^2; ``centripetal=False`` drops it to match.
    Holding phi' = C1 from touchdown on makes the tangential velocity jump to r C1 there:
    the motor's touchdown work, besides its work in stance.
    """

    FAMILY: ClassVar[int] = L.FAMILY_CLOCK
    type_name: ClassVar[str] = "clock-driven"
    # the motor and the damper exchange energy: the map keeps apex height and speed
    section: ClassVar[PoincareSection] = APEX_SECTION

    mass: float
    gravity: float = 9.81
    leg: LegLaw
    damping: float = 0.0
    sweep_rate: float
    centripetal: bool = True
    damping_mode: str = "radial"
    rules: GaitRules = field(default_factory=GaitRules)

    def __post_init__(self) -> None:
        self._check_common()
        v.nonnegative("damping", self.damping, "N s/m")
        v.nonnegative("sweep_rate", self.sweep_rate, "rad/s")
        v.flag("centripetal", self.centripetal)
        v.choice("damping_mode", self.damping_mode, DAMPING_MODES)
        if self.leg.contact_stance and self.damping_mode != "radial":
            raise SpringlegError(
                "the elastica leg damps its chord-wise deflection rate: use damping_mode 'radial'"
            )

    @property
    def stance_layout(self) -> type[IntEnum]:
        return ElasticaStance if self.leg.contact_stance else ClockStance

    @property
    def has_saltation_jacobian(self) -> bool:
        # a rolling foot's flow jumps at the toe
        return self.leg.has_reference and not self.leg.rolls

    def _no_reference(self) -> None:
        if not self.leg.has_reference:
            raise SpringlegError(
                "the elastica leg has no exact (saltation) Jacobian: use finite-difference "
                "Jacobians"
            )

    def _default_sweep_limit(self) -> float:
        return self.leg.touchdown_angle

    def _pack_family(self, P: np.ndarray) -> None:
        P[L.P_DAMPING] = self.damping
        P[L.P_SWEEP_RATE] = self.sweep_rate
        P[L.P_CENTRIPETAL] = 1.0 if self.centripetal else 0.0
        P[L.P_DAMPING_MODE] = DAMPING_MODES[self.damping_mode]

    # ------------------------------------------------------------------ protocol
    def _rolls(self) -> bool:
        return self.leg.rolls

    def _has_toe(self) -> bool:
        return self.leg.has_toe

    def _sweep(self, t: float, ctx: StanceContext) -> tuple[float, float, float, float]:
        """(phi, phi', foot speed, foot travel since touchdown) at time t, from the family's
        kernel (``springleg._kernels.families.clock.sweep``)."""
        _, law, P, _ = self._kernel
        return clock_kernel.sweep(law, P, ctx.phi_touchdown, float(t) - ctx.t_touchdown)

    def _phi(self, t: float, ctx: StanceContext) -> float:
        return self._sweep(t, ctx)[0]

    # the phases (flow, guards, resets, polar, the toe) are the family's kernels: ModelBase

    # ------------------------------------------------------------------ linearisation
    # dynamic stance state w = (r, r', tau), tau the time since touchdown (phi = phi_td + C1 tau);
    # flight state q = (y, vx, vy) (x drops out)
    def var_state(self, t: float, z: np.ndarray, ctx: StanceContext) -> np.ndarray:
        self._no_reference()
        if self._rolls():
            raise SpringlegError(
                "no saltation Jacobian for a rolling foot (its flow jumps at the toe): use "
                "finite-difference Jacobians"
            )
        return np.array([z[Z.R], z[Z.RDOT], t - ctx.t_touchdown], dtype=float)

    def _ctx_phi(self, w: np.ndarray, ctx: StanceContext) -> float:
        return ctx.phi_touchdown + self.sweep_rate * w[2]

    def var_flow(self, w: np.ndarray, ctx: StanceContext) -> np.ndarray:
        z = np.zeros(len(Z))
        z[Z.R], z[Z.RDOT] = w[0], w[1]
        f = self.stance_flow(ctx.t_touchdown + w[2], z, ctx)
        return np.array([f[Z.R], f[Z.RDOT], 1.0])

    def var_matrix(self, w: np.ndarray, ctx: StanceContext) -> np.ndarray:
        """A = df/dw of eq. (4) with tau' = 1, analytic."""
        m, g, b, om = self.mass, self.gravity, self.damping, self.sweep_rate
        phi = self._ctx_phi(w, ctx)
        r = w[0]
        dfdr, dfdphi = self._spring_force_slopes(r, phi)
        A = np.zeros((3, 3))
        A[0, 1] = 1.0
        A[1, 0] = (om * om if self.centripetal else 0.0) + dfdr / m
        A[1, 1] = -b / m
        A[1, 2] = om * (g * math.sin(phi) + dfdphi / m)
        return A

    def var_touchdown(self, q: np.ndarray, angle: float) -> np.ndarray:
        """d w / d q at touchdown: r = l0 and tau = 0 fixed; r' = v_rel . e_r."""
        phi = -angle
        return np.array([[0.0, 0, 0], [0, math.sin(phi), math.cos(phi)], [0, 0, 0]])

    def var_liftoff(self, w: np.ndarray, ctx: StanceContext) -> tuple[np.ndarray, np.ndarray]:
        om, vs = self.sweep_rate, self.leg.roll_speed
        phi = self._ctx_phi(w, ctx)
        s, c = math.sin(phi), math.cos(phi)
        r, rd = w[0], w[1]
        q = np.array([r * c, vs + rd * s + r * om * c, rd * c - r * om * s])
        D = np.array(
            [
                [c, 0.0, -r * om * s],
                [om * c, s, om * (rd * c - r * om * s)],
                [-om * s, c, om * (-rd * s - r * om * c)],
            ]
        )
        return q, D

    def var_guard_gradient(self, name: str, w: np.ndarray, ctx: StanceContext) -> np.ndarray:
        om = self.sweep_rate
        phi = self._ctx_phi(w, ctx)
        r = w[0]
        if name == "sweep":
            return np.array([0.0, 0.0, om])
        if name == "ground":
            return np.array([-math.cos(phi), 0.0, r * om * math.sin(phi)])
        if self.rules.liftoff == "zero-force":
            dfdr, dfdphi = self._spring_force_slopes(r, phi)
            return np.array([-dfdr, self.damping, -om * dfdphi])
        return np.array([1.0, 0.0, -self._rest_length_slope(phi) * om])


if TYPE_CHECKING:  # the type checker holds the class to the protocol it follows

    def _follows_the_protocol(model: ClockDrivenSLIP) -> Linearisable:
        return model
