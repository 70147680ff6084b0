"""The hybrid-model protocol shared by every model.

A running model has two phases.  Flight (eq. 1) is common to all: state ``[x, y, vx, vy]``
(m, m/s), x forward, y up, gravity ``-g`` along y.  Stance has a state layout of the model's
own, named by its ``STANCE_LAYOUT``.  A model supplies

- ``stance_flow(t, z, ctx)``: the stance vector field (t is time since touchdown);
- ``stance_guards(ctx)``: the named guards that end stance, each firing when it rises through 0;
- ``touchdown(t, flight_state, angle)``: the reset flight -> stance, returning the stance state
  and a :class:`StanceContext`;
- ``liftoff(t, z, ctx)``: the reset stance -> flight;
- ``pack()``: the float vector the compiled kernels read.

The return map, fixed-point search and the reference simulator are written once over this
protocol (``springleg.engine.reference``).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Protocol

import numpy as np

from springleg import _validate as v
from springleg._kernels import layout as L
from springleg.errors import SpringlegError
from springleg.legs import LegParameters

FLIGHT = "flight"
STANCE = "stance"
FLIGHT_LAYOUT = ("x", "y", "vx", "vy")

LIFTOFF_RULES = {"rest-length": L.LIFTOFF_REST_LENGTH, "zero-force": L.LIFTOFF_ZERO_FORCE}
AT_SWEEP_LIMIT = {"liftoff": L.AT_LIMIT_LIFTOFF, "fail": L.AT_LIMIT_FAIL}
LOW_APEX = {"fail": L.LOW_APEX_FAIL, "touchdown-at-apex": L.LOW_APEX_AT_APEX}


@dataclass(frozen=True, kw_only=True)
class GaitRules:
    """The rules the study leaves open about how stance ends and the next one starts.

    Parameters
    ----------
    liftoff : {"rest-length", "zero-force"}
        "rest-length" (the study): stance ends when the spring is back at its rest length.
        "zero-force": when the axial leg force (spring plus damper) falls to zero, so the
        ground never pulls.
    sweep_limit : float or None
        Leg angle (rad) at which a leg still in stance is ended.  None: the touchdown angle
        phi0 for the clock-driven model (the symmetric sweep [-phi0, +phi0] of the study) and
        no limit (pi/2) for the conservative model, whose leg angle is free.
    at_sweep_limit : {"liftoff", "fail"}
        What reaching the sweep limit does: "liftoff", the leg is lifted (the other tripod
        takes over) and the energy left in its spring is lost; "fail", the run ends with the
        outcome ``over_rotated``.
    low_apex : {"fail", "touchdown-at-apex"}
        When an apex is at or below the touchdown height l0 cos(phi0), the next leg cannot
        touch down at -phi0 while descending.  "fail" ends the run (outcome
        ``no_touchdown``); "touchdown-at-apex" lands the leg at once, at the apex, at the
        larger angle at which a leg at rest length just reaches the ground (a leg swung by
        the clock meets the ground earlier in its sweep when the body is lower).
    ground_clearance : float
        Body height (m) counted as reaching the ground (outcome ``fell``). Default 0.
    """

    liftoff: str = "rest-length"
    sweep_limit: float | None = None
    at_sweep_limit: str = "liftoff"
    low_apex: str = "fail"
    ground_clearance: float = 0.0

    def __post_init__(self) -> None:
        v.choice("liftoff", self.liftoff, LIFTOFF_RULES)
        v.choice("at_sweep_limit", self.at_sweep_limit, AT_SWEEP_LIMIT)
        v.choice("low_apex", self.low_apex, LOW_APEX)
        v.nonnegative("ground_clearance", self.ground_clearance, "m")
        if self.sweep_limit is not None:
            s = v.finite("sweep_limit", self.sweep_limit)
            if not 0.0 <= s <= math.pi / 2:
                raise SpringlegError(
                    f"sweep_limit must lie in [0, 90] degrees, got {math.degrees(s):.6g} degrees"
                )


@dataclass(frozen=True)
class Guard:
    """A named stance guard: ``function(t, z)`` fires when it rises through zero."""

    name: str
    function: Callable[[float, np.ndarray], float]


@dataclass(frozen=True)
class StanceContext:
    """What a stance needs besides its state: when and where it started."""

    t_touchdown: float
    foot_x: float
    phi_touchdown: float
    on_toe: bool = False  # a rolling C-leg past its toe (``stance_segment``)


class HybridModel(Protocol):
    """Protocol of a running model (see the module docstring)."""

    mass: float
    gravity: float
    leg: LegParameters
    rules: GaitRules
    STANCE_LAYOUT: tuple[str, ...]

    def pack(self) -> np.ndarray: ...

    def stance_flow(self, t: float, z: np.ndarray, ctx: StanceContext) -> np.ndarray: ...

    def stance_guards(self, ctx: StanceContext) -> tuple[Guard, ...]: ...

    def touchdown(
        self, t: float, flight: np.ndarray, angle: float
    ) -> tuple[np.ndarray, StanceContext]: ...

    def liftoff(self, t: float, z: np.ndarray, ctx: StanceContext) -> np.ndarray: ...


def flight_flow(gravity: float, z: np.ndarray) -> np.ndarray:
    """Eq. (1): x'' = 0, y'' = -g."""
    return np.array([z[2], z[3], 0.0, -gravity])


class ModelBase:
    """Shared validation, packing and bookkeeping of the two SLIP families."""

    FAMILY: int = -1
    mass: float
    gravity: float
    leg: LegParameters
    rules: GaitRules

    def _check_common(self) -> None:
        v.positive("mass", self.mass, "kg")
        v.positive("gravity", self.gravity, "m/s^2")
        if not isinstance(self.leg, LegParameters):
            raise SpringlegError(f"leg must be a LegParameters, got {type(self.leg).__name__}")
        if not isinstance(self.rules, GaitRules):
            raise SpringlegError(f"rules must be a GaitRules, got {type(self.rules).__name__}")
        # the engine's time scale (its first step, its default largest step)
        v.derived(
            "the natural period 2 pi sqrt(M/k)",
            2.0 * math.pi * math.sqrt(self.mass / self.leg.nominal_stiffness),
            f"mass {v.short(self.mass)} kg and the leg stiffness",
        )
        limit = self.sweep_limit
        if self.leg.stiffness_law == "cosine":
            span = self.leg.stiffness_decay * (limit + self.leg.touchdown_angle)
            if span >= math.pi / 2:
                raise SpringlegError(
                    f"stiffness_decay {v.short(self.leg.stiffness_decay)} makes the cosine "
                    "stiffness "
                    f"(eq. 11) reach zero before the sweep limit ({math.degrees(limit):.4g} deg): "
                    f"use stiffness_decay < {math.pi / 2 / (limit + self.leg.touchdown_angle):.4g}"
                )

    @property
    def sweep_limit(self) -> float:
        """Leg angle (rad) at which stance is ended by the sweep rule."""
        if self.rules.sweep_limit is not None:
            return self.rules.sweep_limit
        return self._default_sweep_limit()

    def _default_sweep_limit(self) -> float:
        return math.pi / 2

    @property
    def touchdown_height(self) -> float:
        """Hip height (m) at touchdown at the nominal angle."""
        return self.leg.touchdown_height

    def pack(self) -> np.ndarray:
        """Float vector read by the compiled kernels (layout in ``_kernels.layout``)."""
        P = np.zeros(self.leg.packed_size)
        P[L.P_FAMILY] = self.FAMILY
        P[L.P_MASS] = self.mass
        P[L.P_GRAVITY] = self.gravity
        self.leg.pack_into(P)
        P[L.P_LIFTOFF_RULE] = LIFTOFF_RULES[self.rules.liftoff]
        P[L.P_SWEEP_LIMIT] = self.sweep_limit
        P[L.P_AT_LIMIT] = AT_SWEEP_LIMIT[self.rules.at_sweep_limit]
        P[L.P_LOW_APEX] = LOW_APEX[self.rules.low_apex]
        P[L.P_GROUND_CLEARANCE] = self.rules.ground_clearance
        self._pack_family(P)
        return P

    def _pack_family(self, P: np.ndarray) -> None:
        pass

    def stance_breaks(self, ctx: StanceContext) -> tuple[float, ...]:
        """Times in stance where the flow has a kink (integrators stop there); none here."""
        return ()

    def stance_segment(
        self, t: float, z: np.ndarray, ctx: StanceContext
    ) -> tuple[np.ndarray, StanceContext]:
        """State and context to go on with past the break at ``t``; unchanged here."""
        return z, ctx

    def energy(self, x: float, y: float, vx: float, vy: float) -> float:
        """Body mechanical energy (J), potential energy measured from the ground; inf where
        the state is too large for float64 (callers refuse it)."""
        with np.errstate(over="ignore"):
            return 0.5 * self.mass * (vx * vx + vy * vy) + self.mass * self.gravity * y

    # -------- leg laws in plain numpy, for the reference path (independent of the kernels)
    def _rest_length(self, phi: float) -> float:
        if self.leg.rest_length_law == "c-leg":
            return 2.0 * self.leg.radius * math.cos(phi)  # eq. (5)
        if self.leg.rest_length_law == "c-leg-toe":
            return 2.0 * self.leg.radius * math.cos(min(phi, 0.0))  # eq. (5), then the toe
        return self.leg.rest_length

    def _stiffness(self, phi: float) -> float:
        if self.leg.stiffness_law == "cosine":  # eq. (11)
            return self.leg.stiffness * math.cos(
                self.leg.stiffness_decay * (phi + self.leg.touchdown_angle)
            )
        return self.leg.stiffness

    def _rest_length_slope(self, phi: float) -> float:
        if self.leg.rest_length_law == "c-leg":
            return -2.0 * self.leg.radius * math.sin(phi)
        if self.leg.rest_length_law == "c-leg-toe":
            return -2.0 * self.leg.radius * math.sin(min(phi, 0.0))
        return 0.0

    def _stiffness_slope(self, phi: float) -> float:
        if self.leg.stiffness_law == "cosine":
            c2 = self.leg.stiffness_decay
            return -self.leg.stiffness * c2 * math.sin(c2 * (phi + self.leg.touchdown_angle))
        return 0.0

    def _spring_force(self, r: float, phi: float) -> float:
        """Force along the virtual spring (N, pushing when positive), eq. (6) or the PRBM."""
        if self.leg.stiffness_law == "prbm":
            from springleg.legs import cleg

            return cleg.radial_force(
                self.leg.radius, self.leg.bending_stiffness, self.leg.deflection_point, r, phi
            )
        return self._stiffness(phi) * (self._rest_length(phi) - r)

    def _spring_force_slopes(self, r: float, phi: float) -> tuple[float, float]:
        """(dF/dr, dF/dphi), analytic (eq. 6, or the PRBM geometry differentiated)."""
        if self.leg.stiffness_law == "prbm":
            from springleg.legs import cleg

            _, dfdr, dfdphi = cleg.radial_force_slopes(
                self.leg.radius, self.leg.bending_stiffness, self.leg.deflection_point, r, phi
            )
            return dfdr, dfdphi
        l0, dl0 = self._rest_length(phi), self._rest_length_slope(phi)
        k, dk = self._stiffness(phi), self._stiffness_slope(phi)
        return -k, dk * (l0 - r) + k * dl0

    def spring_energy(self, r: float, phi: float) -> float:
        """Energy stored in the leg spring (J) at length r and angle phi."""
        if self.leg.stiffness_law == "prbm":
            from springleg.legs import cleg

            return cleg.torsion_energy(
                self.leg.radius, self.leg.bending_stiffness, self.leg.deflection_point, r, phi
            )
        return 0.5 * self._stiffness(phi) * (self._rest_length(phi) - r) ** 2
