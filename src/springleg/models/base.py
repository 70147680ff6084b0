"""The hybrid-model protocol shared by every model.

A running model has two phases.  Flight (eq. 1) is common to all: state ``[x, y, vx, vy]``
(m, m/s), x forward, y up, gravity ``-g`` along y (named by :class:`Flight`).  Stance has a
state layout of the model's own, an ``IntEnum`` (``stance_layout``; the enums live in
``springleg._kernels.state`` so that the kernels index the same names).  A model supplies

- ``stance_flow(t, z, ctx)``: the stance vector field (t is time since touchdown);
- ``stance_guards(ctx)``: the named guards that end stance, each firing when it rises through 0;
- ``touchdown(t, flight_state, angle)``: the reset flight -> stance, returning the stance state
  and a :class:`StanceContext`;
- ``liftoff(t, z, ctx)``: the reset stance -> flight;
- ``pack()``: the float vector the compiled kernels read;

and states what it can do, so that analyses, sweeps and the CLI ask instead of comparing
names: ``section`` and ``section_dimension`` (the Poincare section: its coordinates, and
whether the map lives on an energy level, as the conservative family's does),
``conserves_energy`` (the apex energy stays as it is, for this model and leg),
``has_reference_path``, ``has_saltation_jacobian``, ``stance_layout``.

The return map, fixed-point search and the reference simulator are written once over this
protocol (``springleg.engine.reference``).
"""

from __future__ import annotations

import dataclasses
import functools
import math
from collections.abc import Callable
from dataclasses import dataclass
from enum import IntEnum
from typing import Any, ClassVar, Protocol, runtime_checkable

import numpy as np

from springleg import _validate as v
from springleg._kernels import families, tags
from springleg._kernels import layout as L
from springleg._kernels.state import Flight
from springleg.errors import SpringlegError
from springleg.legs import LegLaw

FLIGHT = "flight"
STANCE = "stance"
FLIGHT_LAYOUT = tuple(m.name.lower() for m in Flight)

LIFTOFF_RULES = {"rest-length": L.LIFTOFF_REST_LENGTH, "zero-force": L.LIFTOFF_ZERO_FORCE}
AT_SWEEP_LIMIT = {"liftoff": L.AT_LIMIT_LIFTOFF, "fail": L.AT_LIMIT_FAIL}
LIFTOFF_NAMES = {L.END_REST_LENGTH: "rest-length", L.END_ZERO_FORCE: "zero-force"}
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
    """A named stance guard: ``function(t, z)`` fires when it rises through zero.

    Parameters
    ----------
    name : str
        The guard's name (``"liftoff"``, ``"ground"``, ``"sweep"``, ...).
    function : callable
        ``function(t, z) -> float`` of the time (s) and the stance state.
    """

    name: str
    function: Callable[[float, np.ndarray], float]


@dataclass(frozen=True)
class StanceContext:
    """What a stance needs besides its state: when and where it started."""

    t_touchdown: float
    foot_x: float
    phi_touchdown: float
    on_toe: bool = False  # a rolling C-leg past its toe (``stance_segment``)


@dataclass(frozen=True)
class PoincareSection:
    """The section a model's return map is taken on, and its coordinates there.

    ``coordinates`` name the map's state at an apex (``apex_height`` m, ``apex_speed`` m/s);
    ``energy_level``: the map lives on one energy level (the speed follows from the height),
    so its dimension is one less than the apex state's.

    Parameters
    ----------
    name : {"apex", "touchdown"}
        Where the map is taken.
    coordinates : tuple of str
        The names of the map's coordinates.
    energy_level : bool
        True when the map lives on one energy level (the conservative model).
    """

    name: str
    coordinates: tuple[str, ...]
    energy_level: bool

    @property
    def dimension(self) -> int:
        return len(self.coordinates)


ENERGY_LEVEL_SECTION = PoincareSection("apex", ("apex_height",), energy_level=True)
APEX_SECTION = PoincareSection("apex", ("apex_height", "apex_speed"), energy_level=False)


@runtime_checkable
class HybridModel(Protocol):
    """Protocol of a running model (see the module docstring).

    Capabilities (read them instead of the model's name): ``conserves_energy``,
    ``section`` (a :class:`PoincareSection`), ``section_dimension``, ``has_reference_path``,
    ``has_saltation_jacobian``, ``stance_layout``; ``type_name`` names the family in files
    and tables.
    """

    FAMILY: ClassVar[int]
    type_name: ClassVar[str]
    section: ClassVar[PoincareSection]

    @property
    def mass(self) -> float: ...

    @property
    def gravity(self) -> float: ...

    @property
    def leg(self) -> LegLaw: ...

    @property
    def rules(self) -> GaitRules: ...

    @property
    def conserves_energy(self) -> bool: ...

    @property
    def section_dimension(self) -> int: ...

    @property
    def stance_layout(self) -> type[IntEnum]: ...

    @property
    def has_reference_path(self) -> bool: ...

    @property
    def has_saltation_jacobian(self) -> bool: ...

    @property
    def natural_period(self) -> float: ...

    @property
    def sweep_limit(self) -> float: ...

    @property
    def touchdown_height(self) -> float: ...

    def energy(self, x: float, y: float, vx: float, vy: float) -> float: ...

    def pack(self) -> np.ndarray: ...

    def stance_flow(self, t: float, z: np.ndarray, ctx: StanceContext) -> np.ndarray: ...

    def stance_guards(self, ctx: StanceContext) -> tuple[Guard, ...]: ...

    def touchdown(
        self, t: float, flight: np.ndarray, angle: float
    ) -> tuple[np.ndarray, StanceContext]: ...

    def liftoff(self, t: float, z: np.ndarray, ctx: StanceContext) -> np.ndarray: ...

    def stance_breaks(self, ctx: StanceContext) -> tuple[float, ...]: ...

    def stance_records(self, t: float, z: np.ndarray, ctx: StanceContext) -> dict[str, float]: ...

    def stance_segment(
        self, t: float, z: np.ndarray, ctx: StanceContext
    ) -> tuple[np.ndarray, StanceContext]: ...

    def polar(self, t: float, z: np.ndarray, ctx: StanceContext) -> tuple[float, float, float]: ...


class Linearisable(HybridModel, Protocol):
    """What the exact (saltation-matrix) Jacobian reads of a model whose
    ``has_saltation_jacobian`` is True (``springleg.analysis.jacobian``): a dynamic stance
    state ``w``, its flow and that flow's Jacobian, the resets' Jacobians and the guards'
    gradients, all analytic; the flight state at the section is q = (y, vx, vy)."""

    def var_state(self, t: float, z: np.ndarray, ctx: StanceContext) -> np.ndarray: ...

    def var_flow(self, w: np.ndarray, ctx: StanceContext) -> np.ndarray: ...

    def var_matrix(self, w: np.ndarray, ctx: StanceContext) -> np.ndarray: ...

    def var_touchdown(self, q: np.ndarray, angle: float) -> np.ndarray: ...

    def var_liftoff(self, w: np.ndarray, ctx: StanceContext) -> tuple[np.ndarray, np.ndarray]: ...

    def var_guard_gradient(self, name: str, w: np.ndarray, ctx: StanceContext) -> np.ndarray: ...


def flight_flow(gravity: float, z: np.ndarray) -> np.ndarray:
    """Eq. (1): x'' = 0, y'' = -g."""
    return np.array([z[Flight.VX], z[Flight.VY], 0.0, -gravity])


class ModelBase:
    """Shared validation, packing and bookkeeping of the two SLIP families."""

    FAMILY: ClassVar[int] = -1
    type_name: ClassVar[str] = ""
    section: ClassVar[PoincareSection] = APEX_SECTION
    mass: float
    gravity: float
    leg: LegLaw
    rules: GaitRules

    @property
    def conserves_energy(self) -> bool:
        """The body's mechanical energy is the same at every apex (no motor, damper or
        work done by a law that changes with the leg angle)."""
        return False

    @property
    def section_dimension(self) -> int:
        """Dimension of the return map on ``section``."""
        return self.section.dimension

    @property
    def has_reference_path(self) -> bool:
        """The scipy reference path (``engine.reference``) can run this model: every model
        can, its phases being the compiled engine's kernels."""
        return True

    @property
    def liftoff_rule(self) -> str:
        """How a liftoff guard ends stance here: "rest-length" or "zero-force" (the elastica
        leg's contact always ends where its normal force falls to zero)."""
        fam, law, P, _ = self._kernel
        return LIFTOFF_NAMES[families.liftoff_end(fam, law, P)]

    @property
    def has_saltation_jacobian(self) -> bool:
        """The exact (saltation-matrix) Jacobian of the return map is available."""
        return self.leg.has_reference

    def _check_leg(self) -> None:
        """Refuse a leg this family cannot carry (before any number of the leg is read)."""

    def _check_common(self) -> None:
        v.positive("mass", self.mass, "kg")
        v.positive("gravity", self.gravity, "m/s^2")
        if not v.conforms(self.leg, LegLaw):
            raise SpringlegError(
                "leg must be a leg law (SpringLeg, PRBMLeg or ElasticaLeg), got "
                f"{type(self.leg).__name__}"
            )
        if not isinstance(self.rules, GaitRules):
            raise SpringlegError(f"rules must be a GaitRules, got {type(self.rules).__name__}")
        self._check_leg()
        # the engine's time scale (its first step, its default largest step)
        v.derived(
            "the natural period 2 pi sqrt(M/k)",
            self.natural_period,
            f"mass {v.short(self.mass)} kg and the leg stiffness",
        )
        self.leg.check_sweep_limit(self.sweep_limit)

    @property
    def natural_period(self) -> float:
        """2 pi sqrt(M/k) (s) of the leg's nominal stiffness: the engine's time scale (its
        default largest step is this over ``STEPS_PER_PERIOD`` of the method)."""
        return 2.0 * math.pi * math.sqrt(float(self.mass) / float(self.leg.nominal_stiffness))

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
        P[L.P_NATURAL_PERIOD] = self.natural_period
        self._pack_family(P)
        return P

    def _pack_family(self, P: np.ndarray) -> None:
        pass

    # -------- the phases, from the compiled engine's own kernels (one source per equation:
    # ``springleg._kernels.families``); the reference path integrates them with scipy
    @functools.cached_property
    def _kernel(self) -> tuple:
        """(family tag, law tag, P, T): what the family's kernels read."""
        P = self.pack()
        fam, law = tags.ENTRIES[(self.FAMILY, self.leg.law_kind)]
        return fam, law, P, self.leg.kernel_table()

    def _call(self, name: str, ctx: StanceContext, t: float, *rest: object) -> Any:
        fam, law, P, T = self._kernel
        tau = float(t) - ctx.t_touchdown
        return getattr(families, name)(fam, law, P, T, ctx.phi_touchdown, tau, *rest)

    def stance_flow(self, t: float, z: np.ndarray, ctx: StanceContext) -> np.ndarray:
        """The family's stance vector field and work quadratures (t since the run began)."""
        W = np.empty((2, L.N_STANCE))  # the kernels' rows: state, its flow
        W[0] = z
        self._call("flow", ctx, t, W, 0, 1)
        return W[1]

    def _guard_values(self, t: float, z: np.ndarray, ctx: StanceContext) -> np.ndarray:
        W = np.empty((4, L.N_STANCE))  # the kernels' rows: state, flow, guards, their rates
        W[0] = z
        self._call("flow", ctx, t, W, 0, 1)
        self._call("guards", ctx, t, W, 0, 1, 2, 3)
        return W[2, : L.N_GUARDS].copy()

    def stance_guards(self, ctx: StanceContext) -> tuple[Guard, ...]:
        """Liftoff, ground and sweep, each firing as it rises through zero."""

        def guard(i: int) -> Callable[[float, np.ndarray], float]:
            return lambda t, z: float(self._guard_values(t, z, ctx)[i])

        names = {L.G_LIFTOFF: "liftoff", L.G_GROUND: "ground", L.G_SWEEP: "sweep"}
        return tuple(Guard(names[i], guard(i)) for i in range(L.N_GUARDS))

    def touchdown(
        self, t: float, flight: np.ndarray, angle: float
    ) -> tuple[np.ndarray, StanceContext]:
        """The reset flight -> stance with the leg touching down ``angle`` ahead of the hip."""
        fam, law, P, T = self._kernel
        x, y, vx, vy = (float(q) for q in flight)
        z = np.zeros(L.N_STANCE)
        phi_td, foot, _, _ = families.touchdown(fam, law, P, T, float(angle), x, y, vx, vy, z)
        return z, StanceContext(t_touchdown=float(t), foot_x=foot, phi_touchdown=phi_td)

    def liftoff(self, t: float, z: np.ndarray, ctx: StanceContext) -> np.ndarray:
        """The reset stance -> flight: the body's state in the ground frame."""
        x, y, vx, vy, _ = self._call(
            "to_ground", ctx, t, np.ascontiguousarray(z, dtype=float), ctx.foot_x
        )
        q = np.zeros(len(Flight))
        q[Flight.X], q[Flight.Y], q[Flight.VX], q[Flight.VY] = x, y, vx, vy
        return q

    def polar(self, t: float, z: np.ndarray, ctx: StanceContext) -> tuple[float, float, float]:
        """(r, r', phi) of the virtual leg."""
        r, rd, phi, _ = self._call("polar", ctx, t, np.ascontiguousarray(z, dtype=float))
        return r, rd, phi

    def stance_breaks(self, ctx: StanceContext) -> tuple[float, ...]:
        """Times in stance where the flow has a kink (the leg law at its toe): an integrator
        stops there and goes on from ``stance_segment``."""
        fam, law, P, _ = self._kernel
        t_kink = families.kink_time(fam, law, P, ctx.phi_touchdown)
        return (ctx.t_touchdown + t_kink,) if t_kink > 0.0 and not ctx.on_toe else ()

    def stance_segment(
        self, t: float, z: np.ndarray, ctx: StanceContext
    ) -> tuple[np.ndarray, StanceContext]:
        """State and context to go on with past the kink at ``t`` (a rolling leg's jump)."""
        fam, law, P, _ = self._kernel
        z = np.array(z, dtype=float)
        if families.jumps_at_kink(fam, law, P):
            self._call("at_kink", ctx, t, z)
        return z, dataclasses.replace(ctx, on_toe=True)

    def stance_records(self, t: float, z: np.ndarray, ctx: StanceContext) -> dict[str, float]:
        """The stance's work (J) and the energy left in the leg at liftoff, by name."""
        row = np.full(L.N_REC, np.nan)
        self._call("records", ctx, t, np.ascontiguousarray(z, dtype=float), row)
        return {
            "motor_work": float(row[L.R_W_MOTOR]),
            "damper_loss": float(row[L.R_W_DAMPER]),
            "spring_work": float(row[L.R_W_SPRING]),
            "slide_work": float(row[L.R_W_SLIDE]),
            "spring_energy_lost": float(row[L.R_U_LO]),
        }

    def energy(self, x: float, y: float, vx: float, vy: float) -> float:
        """Body mechanical energy (J), potential energy measured from the ground; inf where
        the state is too large for float64 (callers refuse it)."""
        with np.errstate(over="ignore"):
            return 0.5 * self.mass * (vx * vx + vy * vy) + self.mass * self.gravity * y

    # -------- the leg's laws, for the exact Jacobian (the leg evaluates them with the kernels)
    def _rest_length(self, phi: float) -> float:
        return self.leg.rest_length_at(phi)

    def _rest_length_slope(self, phi: float) -> float:
        return self.leg.rest_length_slope(phi)

    def _spring_force(self, r: float, phi: float) -> float:
        """Force along the virtual spring (N, pushing when positive), eq. (6) or the PRBM."""
        return self.leg.force(r, phi)

    def _spring_force_slopes(self, r: float, phi: float) -> tuple[float, float]:
        """(dF/dr, dF/dphi), analytic (eq. 6, or the PRBM geometry differentiated)."""
        return self.leg.force_slopes(r, phi)
