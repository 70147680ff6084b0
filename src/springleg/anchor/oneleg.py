"""A one-leg SLIP in MuJoCo, stride by stride against the template's strides.

The template (eqs. 1-4) is a point mass on a massless spring leg whose foot is pinned where
it lands.  Here the same leg is built from MuJoCo parts: a body of mass M on two slide joints
(x forward, z up; no pitch), a hinge at the hip holding the leg angle, and a foot of small mass
m_f at the end of a radial prismatic joint carrying the leg's spring (joint stiffness k,
spring reference at the rest length l0) and, for the clock-driven model, its damper (joint
damping b, eq. 3 acting on r' as in eq. 4).  The foot is a sphere of small radius that meets a
ground plane through MuJoCo's soft contact.  The differences between the two engines have
three causes, each a parameter of :class:`OneLegSettings` with a limit in which the MuJoCo
model becomes the template: the foot's mass (-> 0), the contact's softness (solref time
constant -> 0 with solimp's impedance near 1) and the time step (-> 0); and a fourth where
a velocity servo drives the hip, its rate (-> infinity).  MuJoCo's soft constraints hold a
load like a spring whose stiffness scales with the mass they act on, so the foot's mass and
the contact's time constant go to their limits together (docs/crosscheck.md).

| code name | study | unit |
|---|---|---|
| ``model.mass`` | M | kg |
| ``model.leg.stiffness.stiffness`` | k | N/m |
| ``model.leg.rest_length.length`` | l0 | m |
| ``model.leg.touchdown_angle`` | theta0 (eq. 2), phi0 (eq. 4) | rad |
| ``model.damping`` | b (eq. 3) | N s/m |
| ``model.sweep_rate`` | C1 (eq. 4) | rad/s |
| ``foot_mass_ratio`` | m_f / M (the template has m_f = 0) | 1 |

Phases, as the template sequences them:

- flight (eq. 1): the leg is held at its touchdown pose (leg angle -phi0, spring at rest
  length, no relative velocity); from liftoff to the apex the foot's contact is off, so
  that a leg swung forward at liftoff cannot meet the ground while the body is still low.
  Setting the leg's own coordinates changes the kinetic energy of the foot only, never the
  body's (its velocity is left as it is).
- touchdown: when the foot's lowest point reaches the ground (the contact takes over);
- stance: conservative model (eq. 2): the hinge is free, so the leg force acts along the
  leg; clock-driven model (eq. 4): the hinge is tied by a joint equality constraint to a
  clock, a hinge of huge inertia turning freely at C1 from the touchdown angle, so that
  phi = -phi0 + C1 tau as the template's ideal motor holds it (as soft as the contact: the
  same solref and solimp).  Or (``drive = "servo"``) a velocity servo on the hinge, torque
  kv (C1 - phi'), the ideal motor in the limit kv -> infinity.  MuJoCo's exact dynamics
  keep the centripetal term, so compare with ``centripetal=True``;
- liftoff: when the spring is back at its rest length (the template's "rest-length" rule),
  or, for the clock-driven model, when the leg reaches its sweep limit (the rule
  ``at_sweep_limit = "liftoff"``; the spring's energy is then lost in both engines).

The leg laws covered are the constant ones (``ConstantRestLength``, ``ConstantStiffness``):
joint stiffness and damping are MuJoCo's own, and the study's laws of the leg angle
(eqs. 5 and 11) are outside this check.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from springleg import _validate as v
from springleg.engine import InitialState, Outcome, simulate
from springleg.errors import SpringlegError
from springleg.legs import ConstantRestLength, ConstantStiffness, SpringLeg
from springleg.models import ClockDrivenSLIP, ConservativeSLIP

__all__ = [
    "COMPARED",
    "PARAMETERS",
    "Convergence",
    "OneLegComparison",
    "OneLegResult",
    "OneLegSettings",
    "build_oneleg",
    "compare_strides",
    "convergence",
    "default_sweep",
    "fit_order",
    "simulate_oneleg",
]

# the columns of a one-leg stride that are compared with the template's
COMPARED = ("apex_height", "apex_speed", "stance_time")


@dataclass(frozen=True, kw_only=True)
class OneLegSettings:
    """The MuJoCo side of the cross-check: what separates it from the template.

    Parameters
    ----------
    foot_mass_ratio : float
        m_f / M, the foot's mass over the body's (the template's leg is massless), in
        (0, 0.5]; default 1e-3.
    timestep : float
        MuJoCo's time step (s), default 2e-5.  It must be at most half of
        ``contact_timeconst`` (MuJoCo's rule for a stable soft contact).
    contact_timeconst : float
        solref[0], the contact's time constant (s), default 2e-4: the time in which a
        penetration is undone.  MuJoCo's own default is 0.02 s.
    contact_dampratio : float
        solref[1], the contact's damping ratio (1), default 1 (critical: no bounce).
    contact_impedance : float
        solimp's dmin = dmax (1), in (0, 1), default 0.99: the share of the constraint
        force the soft contact keeps (MuJoCo's default is 0.9 to 0.95).
    foot : {"pin", "contact"}
        How the foot holds the ground in stance.  "pin" (default, the template's foot): from
        the contact that ends flight on, a MuJoCo ``connect`` constraint holds the foot's
        centre where it landed (as soft as the contact, with the same solref and solimp),
        until liftoff.  "contact": MuJoCo's frictional contact alone (elliptic cone), so
        the foot slides while its normal load is still small (see docs/crosscheck.md).
    friction : float
        Sliding friction coefficient of the foot on the ground (1), default 2 (read by
        ``foot = "contact"``).
    foot_radius_ratio : float
        Radius of the foot's sphere over l0 (1), default 1e-4.  The sphere's centre is at
        the leg's end (l0 from the hip at rest) and the ground plane one radius below z = 0,
        so that the leg touches down at the template's height l0 cos(phi0) and the pinned
        foot turns about the template's point; a frictional foot rolls, moving the contact
        by its radius per radian of leg rotation.
    drive : {"clock", "servo"}
        How the clock-driven model's hip holds phi' = C1 in stance: "clock" (default), a
        joint equality constraint to a free-running clock; "servo", a velocity servo.
    servo_rate : float
        kv / (M l0^2) of the velocity servo (``drive = "servo"``; 1/s), default 500 1/s:
        the rate at which the leg's angular velocity is brought to C1 with the body's
        inertia about the foot, M l0^2.  MuJoCo's integrator is implicitfast (the joint
        damping and the servo taken implicitly).
    max_stance_time : float
        A stance longer than this (s) ends the run with ``no_liftoff``; default 10 s.
    """

    foot_mass_ratio: float = 1e-3
    foot: str = "pin"
    timestep: float = 2e-5
    contact_timeconst: float = 2e-4
    contact_dampratio: float = 1.0
    contact_impedance: float = 0.99
    friction: float = 2.0
    foot_radius_ratio: float = 1e-4
    drive: str = "clock"
    servo_rate: float = 500.0
    max_stance_time: float = 10.0

    def __post_init__(self) -> None:
        r = v.positive("foot_mass_ratio", self.foot_mass_ratio)
        if r > 0.5:
            raise SpringlegError(
                f"foot_mass_ratio is m_f / M of a light leg, at most 0.5, got {v.short(r)}"
            )
        h = v.positive("timestep", self.timestep, "s")
        tc = v.positive("contact_timeconst", self.contact_timeconst, "s")
        if h > 0.5 * tc:
            raise SpringlegError(
                f"timestep {v.short(h)} s is more than half of contact_timeconst {v.short(tc)} s"
                " (MuJoCo's soft contact needs timeconst >= 2 timestep): lower timestep"
            )
        v.positive("contact_dampratio", self.contact_dampratio)
        d = v.finite("contact_impedance", self.contact_impedance)
        if not 0.0 < d < 1.0:
            raise SpringlegError(f"contact_impedance must lie in (0, 1), got {v.short(d)}")
        v.choice("foot", self.foot, ("pin", "contact"))
        v.positive("friction", self.friction)
        rho = v.positive("foot_radius_ratio", self.foot_radius_ratio)
        if rho > 0.1:
            raise SpringlegError(
                f"foot_radius_ratio is the foot's radius over l0, at most 0.1, got {v.short(rho)}"
            )
        v.choice("drive", self.drive, ("clock", "servo"))
        v.positive("servo_rate", self.servo_rate, "1/s")
        v.positive("max_stance_time", self.max_stance_time, "s")


def _leg_constants(model) -> tuple[float, float, float]:
    """(k, l0, phi0) of a constant spring leg; refuse any other leg."""
    leg = model.leg
    if not (
        isinstance(leg, SpringLeg)
        and isinstance(leg.rest_length, ConstantRestLength)
        and isinstance(leg.stiffness, ConstantStiffness)
        and leg.roll_speed == 0.0
    ):
        raise SpringlegError(
            "the one-leg MuJoCo check takes a straight spring leg (constant rest length and "
            "stiffness, no foot slide): set rest_length and stiffness in [leg] and no laws"
        )
    return leg.stiffness.stiffness, leg.rest_length.length, leg.touchdown_angle


def _check_model(model) -> None:
    if isinstance(model, ClockDrivenSLIP):
        if not model.centripetal:
            raise SpringlegError(
                "MuJoCo's dynamics keep the centripetal term: compare with centripetal = true"
            )
        if model.damping_mode != "radial":
            raise SpringlegError(
                "the one-leg MuJoCo check damps the radial rate (joint damping): use "
                "damping_mode 'radial'"
            )
    elif not isinstance(model, ConservativeSLIP):
        raise SpringlegError(
            f"model must be a ConservativeSLIP or ClockDrivenSLIP, got {type(model).__name__}"
        )
    rules = model.rules
    if rules.liftoff != "rest-length" or rules.at_sweep_limit != "liftoff":
        raise SpringlegError(
            "the one-leg MuJoCo check follows the rules liftoff = 'rest-length' and "
            "at_sweep_limit = 'liftoff': set them in [rules]"
        )
    if rules.low_apex != "fail":
        raise SpringlegError("the one-leg MuJoCo check follows low_apex = 'fail'")
    _leg_constants(model)


def build_oneleg(model, settings: OneLegSettings | None = None) -> str:
    """The MJCF text of the one-leg model of ``model`` (see the module docstring).

    Parameters
    ----------
    model : ConservativeSLIP or ClockDrivenSLIP
        The template, with a straight spring leg of constant laws.
    settings : OneLegSettings, optional
        Foot mass, contact, time step and servo.

    Returns
    -------
    str
        The model as MJCF (``mujoco.MjModel.from_xml_string`` reads it).  Joints, in
        ``qpos`` order: ``x``, ``z`` (the body, m), ``hip`` (the leg angle phi, rad, negative
        with the foot ahead), ``spring`` (the compression l0 - r, m).

    Raises
    ------
    SpringlegError
        A model or leg this check does not cover.
    """
    s = settings if settings is not None else OneLegSettings()
    _check_model(model)
    k, l0, _ = _leg_constants(model)
    m = model.mass
    mf = s.foot_mass_ratio * m
    rho = s.foot_radius_ratio * l0
    b = model.damping if isinstance(model, ClockDrivenSLIP) else 0.0
    # the hinge's own link carries a mass far below the foot's; MuJoCo needs one on a body
    # with a joint, and it sits at the hip, where it adds no inertia about the hip
    eps = 1e-6 * mf
    tiny = eps * l0 * l0
    # the foot turns with the leg: its own inertia only adds to the hinge's, so it is set
    # small (a sphere of 1e-3 l0) rather than from the tiny contact sphere (below MuJoCo's
    # smallest inertia for the smallest feet)
    foot_inertia = 0.4 * mf * (1e-3 * l0) ** 2
    # the body has no pitch: its inertia is never used, but must be positive
    body_inertia = m * l0 * l0
    solref = f"{s.contact_timeconst!r} {s.contact_dampratio!r}"
    d = s.contact_impedance
    solimp = f"{d!r} {d!r} 0.001 0.5 2"
    servo = clock = tie = ""
    if isinstance(model, ClockDrivenSLIP) and s.drive == "clock":
        # the clock: a hinge whose inertia is 1e9 times the body's about the foot, so that
        # the constraint's reaction changes its rate by a part in 1e9 or less
        big = 1e9 * m * l0 * l0
        clock = (
            '<body name="clock"><joint name="clock" type="hinge" axis="0 1 0" '
            f'armature="{big!r}"/><inertial pos="0 0 0" mass="{eps!r}" '
            f'diaginertia="{tiny!r} {tiny!r} {tiny!r}"/></body>'
        )
        tie = (
            '<joint name="drive" joint1="hip" joint2="clock" polycoef="0 1 0 0 0" '
            f'active="false" solref="{solref}" solimp="{solimp}"/>'
        )
    if isinstance(model, ClockDrivenSLIP) and s.drive == "servo":
        kv = m * l0 * l0 * s.servo_rate
        # torque = kv ctrl - kv phi' with ctrl = C1
        servo = (
            "<actuator>"
            f'<general name="servo" joint="hip" gainprm="{kv!r}" biastype="affine" '
            f'biasprm="0 0 {-kv!r}"/>'
            "</actuator>"
        )
    return f"""<mujoco model="springleg-oneleg">
  <compiler angle="radian"/>
  <option timestep="{s.timestep!r}" gravity="0 0 {-model.gravity!r}" cone="elliptic"
          integrator="implicitfast"/>
  <worldbody>
    <geom name="ground" type="plane" pos="0 0 {-rho!r}" size="0 0 1"
          friction="{s.friction!r} 0 0"
          condim="3" solref="{solref}" solimp="{solimp}"/>
    <body name="body">
      <joint name="x" type="slide" axis="1 0 0"/>
      <joint name="z" type="slide" axis="0 0 1"/>
      <inertial pos="0 0 0" mass="{m!r}"
                diaginertia="{body_inertia!r} {body_inertia!r} {body_inertia!r}"/>
      <body name="leg">
        <joint name="hip" type="hinge" axis="0 1 0"/>
        <inertial pos="0 0 0" mass="{eps!r}" diaginertia="{tiny!r} {tiny!r} {tiny!r}"/>
        <body name="foot" pos="0 0 {-l0!r}">
          <joint name="spring" type="slide" axis="0 0 1" stiffness="{k!r}" springref="0"
                 damping="{b!r}"/>
          <inertial pos="0 0 0" mass="{mf!r}"
                    diaginertia="{foot_inertia!r} {foot_inertia!r} {foot_inertia!r}"/>
          <geom name="foot" type="sphere" size="{rho!r}" mass="0" condim="3"
                friction="{s.friction!r} 0 0" solref="{solref}" solimp="{solimp}"/>
        </body>
      </body>
    </body>
    {clock}
  </worldbody>
  <equality>
    <connect name="pin" body1="foot" body2="world" anchor="0 0 0" active="false"
             solref="{solref}" solimp="{solimp}"/>
    {tie}
  </equality>
  {servo}
</mujoco>
"""


@dataclass(frozen=True)
class OneLegResult:
    """Strides of the one-leg MuJoCo model, read by name like the template's.

    Parameters
    ----------
    outcome : Outcome
        How the run ended (``stride_limit`` when every stride asked for was run).
    strides : dict of str to numpy.ndarray
        One entry per completed stride: ``touchdown_time``, ``liftoff_time``,
        ``apex_time`` (s), ``stance_time`` (s), ``liftoff_y`` (m), ``liftoff_vx``,
        ``liftoff_vy`` (m/s), ``apex_height`` (m), ``apex_speed`` (m/s),
        ``max_penetration`` (m, the foot's deepest point below the ground),
        ``foot_slip`` (m, how far the foot's centre moved along the ground in stance),
        ``sweep_limit`` (1.0 where stance ended at the sweep limit, else 0.0).
    settings : OneLegSettings
        The settings of the run.
    steps : int
        MuJoCo steps taken.
    """

    outcome: Outcome
    strides: dict[str, np.ndarray]
    settings: OneLegSettings
    steps: int

    @property
    def n_strides(self) -> int:
        return len(self.strides["apex_height"])


_COLUMNS = (
    "touchdown_time",
    "liftoff_time",
    "apex_time",
    "stance_time",
    "liftoff_y",
    "liftoff_vx",
    "liftoff_vy",
    "apex_height",
    "apex_speed",
    "max_penetration",
    "foot_slip",
    "sweep_limit",
)


class _Runner:
    """The stride loop on one MuJoCo model (plain Python around ``mj_step``)."""

    def __init__(self, model, settings: OneLegSettings) -> None:
        import mujoco

        self.mj = mujoco
        self.model = model
        self.s = settings
        self.m = mujoco.MjModel.from_xml_string(build_oneleg(model, settings))
        self.d = mujoco.MjData(self.m)
        self.foot = mujoco.mj_name2id(self.m, mujoco.mjtObj.mjOBJ_GEOM, "foot")
        self.pinned = settings.foot == "pin"
        self.k, self.l0, self.phi0 = _leg_constants(model)
        self.rho = settings.foot_radius_ratio * self.l0
        self.g = model.gravity
        self.clock = isinstance(model, ClockDrivenSLIP)
        self.c1 = model.sweep_rate if self.clock else 0.0
        self.servo = self.clock and settings.drive == "servo"
        self.tied = self.clock and settings.drive == "clock"
        if self.servo:
            self.gains = (self.m.actuator_gainprm[0].copy(), self.m.actuator_biasprm[0].copy())
        self.sweep_limit = model.sweep_limit
        self.steps = 0

    def _contact(self, on: bool) -> None:
        self.m.geom_contype[self.foot] = 1 if on else 0
        self.m.geom_conaffinity[self.foot] = 1 if on else 0

    def _pin(self, on: bool) -> None:
        """Hold the foot's centre where it is now, on the ground (or let it go)."""
        if on:
            self.m.eq_data[0, 0:3] = 0.0
            self.m.eq_data[0, 3:6] = (self._foot_x(), 0.0, 0.0)
        self.d.eq_active[0] = 1 if on else 0

    def _servo(self, on: bool) -> None:
        """The hip servo acts in stance only: in flight the leg is held by ``_hold_leg``, and
        a servo as stiff as stance needs would be unstable on the light leg alone."""
        if self.servo:
            self.m.actuator_gainprm[0] = self.gains[0] if on else 0.0
            self.m.actuator_biasprm[0] = self.gains[1] if on else 0.0
        if self.tied:
            if on:  # the clock starts at the leg's angle, turning at C1
                self.d.qpos[4], self.d.qvel[4] = self.d.qpos[2], self.c1
            self.d.eq_active[1] = 1 if on else 0

    def _hold_leg(self) -> None:
        """Leg at its touchdown pose, no relative motion (the body's velocity untouched)."""
        d = self.d
        d.qpos[2], d.qpos[3] = -self.phi0, 0.0
        d.qvel[2], d.qvel[3] = 0.0, 0.0
        if self.servo:
            d.ctrl[0] = self.c1

    def _foot_height(self) -> float:
        """Height of the foot's lowest point above the ground plane (at z = -rho), that is
        of the foot's centre above z = 0."""
        q = self.d.qpos
        return q[1] - (self.l0 - q[3]) * math.cos(q[2])

    def _foot_x(self) -> float:
        q = self.d.qpos
        return q[0] - (self.l0 - q[3]) * math.sin(q[2])

    def start(self, height: float, speed: float, x: float = 0.0) -> None:
        d = self.d
        self.mj.mj_resetData(self.m, d)
        d.qpos[0], d.qpos[1] = x, height
        d.qvel[0], d.qvel[1] = speed, 0.0
        self._hold_leg()
        self._contact(True)
        self._pin(False)
        self._servo(False)

    def stride(self) -> tuple[Outcome, dict[str, float] | None]:
        """From an apex (leg held, contact on) to the next apex."""
        mj, m, d, s = self.mj, self.m, self.d, self.s
        h = m.opt.timestep
        if d.qpos[1] <= self.l0 * math.cos(self.phi0):
            return Outcome.NO_TOUCHDOWN, None
        # descent: flight until the foot's lowest point reaches the ground
        hf_prev, t_prev = self._foot_height(), d.time
        while True:
            mj.mj_step(m, d)
            self.steps += 1
            if d.time < t_prev:  # MuJoCo resets the data when its accelerations blow up
                return Outcome.SOLVER_FAILURE, None
            hf = self._foot_height()
            if hf <= 0.0:
                break
            if d.qpos[1] <= 0.0:
                return Outcome.FELL, None
            hf_prev, t_prev = hf, d.time
        t_td = t_prev + h * hf_prev / (hf_prev - hf)
        foot_x0 = self._foot_x()
        if self.pinned:
            self._contact(False)
            self._pin(True)
        self._servo(True)
        # stance
        pen, q_max, limit = -hf, 0.0, 0.0
        q_prev, phi_prev, t_prev = d.qpos[3], d.qpos[2], d.time
        y_prev, vx_prev, vy_prev = d.qpos[1], d.qvel[0], d.qvel[1]
        while True:
            mj.mj_step(m, d)
            self.steps += 1
            if d.time < t_prev:
                return Outcome.SOLVER_FAILURE, None
            q, phi = d.qpos[3], d.qpos[2]
            pen = max(pen, -self._foot_height())
            q_max = max(q_max, q)
            if q <= 0.0 and q_max > 1e-9 * self.l0:
                w = q_prev / (q_prev - q)
                break
            if phi >= self.sweep_limit:
                w, limit = (self.sweep_limit - phi_prev) / (phi - phi_prev), 1.0
                break
            if d.qpos[1] <= 0.0:
                return Outcome.FELL, None
            if d.time - t_td > s.max_stance_time:
                return Outcome.NO_LIFTOFF, None
            q_prev, phi_prev, t_prev = q, phi, d.time
            y_prev, vx_prev, vy_prev = d.qpos[1], d.qvel[0], d.qvel[1]
        t_lo = t_prev + w * h
        y_lo = y_prev + w * (d.qpos[1] - y_prev)
        vx_lo = vx_prev + w * (d.qvel[0] - vx_prev)
        vy_lo = vy_prev + w * (d.qvel[1] - vy_prev)
        slip = self._foot_x() - foot_x0
        if vx_lo < 0.0:
            return Outcome.BACKWARDS, None
        if vy_lo <= 0.0:
            return Outcome.NO_FLIGHT, None
        # ascent: the leg back at its touchdown pose, contact off until the apex
        self._hold_leg()
        self._contact(False)
        self._pin(False)
        self._servo(False)
        while True:
            z, vz, vx, t = d.qpos[1], d.qvel[1], d.qvel[0], d.time
            mj.mj_step(m, d)
            self.steps += 1
            if d.time < t:
                return Outcome.SOLVER_FAILURE, None
            if d.qvel[1] <= 0.0:
                break
        # the apex of the ballistic arc through the last rising state
        apex_t = t + vz / self.g
        apex_y = z + vz * vz / (2.0 * self.g)
        self._contact(True)
        return Outcome.STRIDE_LIMIT, {
            "touchdown_time": t_td,
            "liftoff_time": t_lo,
            "apex_time": apex_t,
            "stance_time": t_lo - t_td,
            "liftoff_y": y_lo,
            "liftoff_vx": vx_lo,
            "liftoff_vy": vy_lo,
            "apex_height": apex_y,
            "apex_speed": vx,
            "max_penetration": pen,
            "foot_slip": slip,
            "sweep_limit": limit,
        }


def simulate_oneleg(
    model, initial: InitialState, strides: int = 1, settings: OneLegSettings | None = None
) -> OneLegResult:
    """Run the one-leg MuJoCo model of ``model`` for ``strides`` apex-to-apex strides.

    Parameters
    ----------
    model : ConservativeSLIP or ClockDrivenSLIP
        The template (a straight spring leg of constant laws; see the module docstring).
    initial : InitialState
        An apex state (``section = "apex"``).
    strides : int
        Strides to run (1 to 10,000).
    settings : OneLegSettings, optional
        Foot mass, contact, time step, servo (defaults: :class:`OneLegSettings`).

    Returns
    -------
    OneLegResult
        Its ``outcome`` says how the run ended (a fall is an outcome, not an error).

    Raises
    ------
    SpringlegError
        A model, leg or initial state this check does not cover.

    Examples
    --------
    >>> import springleg as sl                                            # doctest: +SKIP
    >>> cfg = sl.load_config("examples/human.toml")                       # doctest: +SKIP
    >>> res = simulate_oneleg(cfg.model, cfg.initial, strides=3)          # doctest: +SKIP
    >>> res.strides["apex_height"]                                        # doctest: +SKIP
    """
    s = settings if settings is not None else OneLegSettings()
    v.instance("settings", s, OneLegSettings, "a springleg.anchor.OneLegSettings")
    v.instance("initial", initial, InitialState, "a springleg.InitialState")
    n = v.whole("strides", strides, 1, 10_000, "(strides of the one-leg MuJoCo model)")
    if initial.section != "apex":
        raise SpringlegError("the one-leg MuJoCo check starts at an apex: use section 'apex'")
    initial.check_against(model)
    run = _Runner(model, s)
    h0, v0 = initial.apex(model)
    run.start(h0, v0, initial.x)
    rows: list[dict[str, float]] = []
    outcome = Outcome.STRIDE_LIMIT
    for _ in range(n):
        outcome, row = run.stride()
        if row is None:
            break
        rows.append(row)
    cols = {c: np.array([r[c] for r in rows], dtype=float) for c in _COLUMNS}
    for c in cols.values():
        c.setflags(write=False)
    return OneLegResult(outcome=outcome, strides=cols, settings=s, steps=run.steps)


@dataclass(frozen=True)
class OneLegComparison:
    """The template's strides against the one-leg MuJoCo model's.

    Parameters
    ----------
    template : dict of str to numpy.ndarray
        The template's ``apex_height`` (m), ``apex_speed`` (m/s), ``stance_time`` (s) of
        each compared stride (as many as MuJoCo completed).
    mujoco : dict of str to numpy.ndarray
        The same columns from MuJoCo, each stride started at the template's apex before it
        (the one-stride map of each engine from the same state); fewer than asked when a
        MuJoCo stride did not complete (``outcome`` names why).
    difference : dict of str to numpy.ndarray
        ``mujoco - template`` for each column.
    error : dict of str to float
        The largest relative difference over the strides for each column (inf when no
        MuJoCo stride completed):
        |difference| over the template's value (apex speed: over the larger of the speed
        and sqrt(g l0), so that a vertical hop has a scale).
    outcome : Outcome
        The outcome of the first MuJoCo stride that did not complete (``stride_limit`` if
        all ran).
    extra : dict of str to numpy.ndarray
        MuJoCo's ``max_penetration`` and ``foot_slip`` (m) of each stride.
    settings : OneLegSettings
        The MuJoCo settings compared.
    free_running : dict of str to numpy.ndarray
        ``mujoco - template`` of the same columns with MuJoCo running its strides one after
        the other from the first apex (differences compound; for as many strides as MuJoCo
        completed).
    """

    template: dict[str, np.ndarray]
    mujoco: dict[str, np.ndarray]
    difference: dict[str, np.ndarray]
    error: dict[str, float]
    outcome: Outcome
    extra: dict[str, np.ndarray] = field(default_factory=dict)
    settings: OneLegSettings = field(default_factory=OneLegSettings)
    free_running: dict[str, np.ndarray] = field(default_factory=dict)

    @property
    def worst(self) -> float:
        """The largest of the relative errors (1)."""
        return max(self.error.values())


def compare_strides(
    model,
    initial: InitialState,
    strides: int = 3,
    settings: OneLegSettings | None = None,
) -> OneLegComparison:
    """One-stride maps of the two engines from the template's own apexes.

    The template runs ``strides`` strides from ``initial``; from ``initial`` and from each
    of its apexes but the last, MuJoCo runs one stride, and the two strides are compared.
    Starting each MuJoCo stride at the template's apex measures each stride's own
    difference (it does not compound as in free running, where a gait that is unstable
    in the template would drift apart for reasons of its own).

    Parameters
    ----------
    model : ConservativeSLIP or ClockDrivenSLIP
        The template (see :func:`simulate_oneleg` for what it may be).
    initial : InitialState
        The state the template starts from (MuJoCo starts at the apex it passes through).
    strides : int
        Strides compared (1 to 1000).
    settings : OneLegSettings, optional
        The MuJoCo settings.

    Returns
    -------
    OneLegComparison

    Raises
    ------
    SpringlegError
        A model this check does not cover, or a template run that does not complete
        ``strides`` strides.
    """
    s = settings if settings is not None else OneLegSettings()
    n = v.whole("strides", strides, 1, 1000, "(strides compared)")
    _check_model(model)
    ref = simulate(model, initial, strides=n)
    if len(ref.strides) < n:
        raise SpringlegError(
            f"the template ran {len(ref.strides)} of {n} strides ({ref.outcome.label}): "
            "compare fewer strides or start from another apex"
        )
    h_start, v_start = initial.apex(model)
    heights = np.concatenate([[h_start], ref.strides["apex_height"][: n - 1]])
    speeds = np.concatenate([[v_start], ref.strides["apex_speed"][: n - 1]])
    rows: dict[str, list[float]] = {c: [] for c in (*COMPARED, "max_penetration", "foot_slip")}
    outcome = Outcome.STRIDE_LIMIT
    for h0, v0 in zip(heights, speeds, strict=True):
        res = simulate_oneleg(model, InitialState(height=float(h0), speed=float(v0)), 1, s)
        if not res.outcome.ok:
            outcome = res.outcome
            break
        for c in rows:
            rows[c].append(res.strides[c][0])
    # the strides MuJoCo completed (all n unless its outcome says otherwise)
    done = len(rows["apex_height"])
    l0 = _leg_constants(model)[1]
    tpl = {c: np.array(ref.strides[c][:done]) for c in COMPARED}
    mjc = {c: np.array(rows[c]) for c in COMPARED}
    diff = {c: mjc[c] - tpl[c] for c in COMPARED}
    scale = {
        "apex_height": tpl["apex_height"],
        "apex_speed": np.maximum(np.abs(tpl["apex_speed"]), math.sqrt(model.gravity * l0)),
        "stance_time": tpl["stance_time"],
    }
    err = {c: float(np.max(np.abs(diff[c]) / scale[c])) if done else math.inf for c in COMPARED}
    extra = {c: np.array(rows[c]) for c in ("max_penetration", "foot_slip")}
    # free running: MuJoCo's own strides one after the other from the same first apex
    run = simulate_oneleg(model, InitialState(height=h_start, speed=v_start), n, s)
    k = run.n_strides
    free = {c: run.strides[c] - ref.strides[c][:k] for c in COMPARED}
    return OneLegComparison(tpl, mjc, diff, err, outcome, extra, s, free)


# ---------------------------------------------------------------- convergence to the template
PARAMETERS = {
    "foot_mass_ratio": "m_f / M (1)",
    "contact_timeconst": "solref time constant (s)",
    "timestep": "time step, with the contact's time constant 4 steps (s)",
    "servo_rate": "hip servo rate kv / (M l0^2) (1/s; the order is fitted in its inverse)",
}


def fit_order(values, errors) -> float:
    """The least-squares slope of log(error) against log(value): the order p of
    error ~ C value^p.

    Parameters
    ----------
    values : array_like
        The parameter's values (> 0), at least two.
    errors : array_like
        The error at each (> 0).

    Returns
    -------
    float
        The fitted order p (1).

    Raises
    ------
    SpringlegError
        Fewer than two points, or a value or error that is not finite and > 0.
    """
    x = np.asarray(values, dtype=float)
    y = np.asarray(errors, dtype=float)
    if x.size < 2 or x.shape != y.shape:
        raise SpringlegError("fit_order needs at least two (value, error) pairs of equal length")
    if not (np.all(np.isfinite(x)) and np.all(x > 0) and np.all(np.isfinite(y)) and np.all(y > 0)):
        raise SpringlegError("fit_order needs finite values and errors > 0 (a log-log fit)")
    return float(np.polyfit(np.log(x), np.log(y), 1)[0])


@dataclass(frozen=True)
class Convergence:
    """The one-stride difference between the engines as one setting goes to its limit.

    Parameters
    ----------
    parameter : str
        The setting swept (a key of ``PARAMETERS``).
    values : numpy.ndarray
        Its values, from far from the limit to near it.
    difference : dict of str to numpy.ndarray
        For ``apex_height`` (m), ``apex_speed`` (m/s), ``stance_time`` (s): the largest
        |MuJoCo - template| over the compared strides, at each value.
    error : dict of str to numpy.ndarray
        The same as relative differences (see :class:`OneLegComparison`).
    order : dict of str to float
        The fitted order of each column's difference (:func:`fit_order`).
    settings : tuple of OneLegSettings
        The settings of each point.
    """

    parameter: str
    values: np.ndarray
    difference: dict[str, np.ndarray]
    error: dict[str, np.ndarray]
    order: dict[str, float]
    settings: tuple[OneLegSettings, ...]


def default_sweep(parameter: str) -> tuple[np.ndarray, OneLegSettings]:
    """The values and the fixed settings of the standard sweep of ``parameter``.

    - ``foot_mass_ratio``: 1e-1 to 3e-4 with the frictional foot (``foot = "contact"``,
      time constant 1e-4 s, step 1e-5 s): the foot's mass matters through the slip while
      its normal load builds (with the pinned foot it does not show above the contact's
      own difference);
    - ``contact_timeconst``: 6e-3 to 2e-4 s with the pinned foot, m_f / M = 1e-3, step 1e-5 s;
    - ``timestep``: 1e-3 to 1.25e-5 s with the contact's time constant four steps (MuJoCo's
      soft contact cannot be stiffer than its step allows), the pinned foot, m_f / M = 1e-3;
    - ``servo_rate`` (clock-driven model): 100 to 400 1/s, pinned foot, m_f / M = 1e-3,
      time constant 1e-4 s, step 1e-5 s (at 800 1/s and above the servo on the soft pin
      oscillates at this step).

    Parameters
    ----------
    parameter : str
        A key of ``PARAMETERS``.

    Returns
    -------
    values : numpy.ndarray
    base : OneLegSettings

    Raises
    ------
    SpringlegError
        An unknown parameter.
    """
    v.choice("parameter", parameter, PARAMETERS)
    if parameter == "servo_rate":
        base = OneLegSettings(timestep=1e-5, contact_timeconst=1e-4, drive="servo")
        return np.array([100.0, 200.0, 400.0]), base
    if parameter == "foot_mass_ratio":
        base = OneLegSettings(foot="contact", contact_timeconst=1e-4, timestep=1e-5)
        return np.array([1e-1, 3e-2, 1e-2, 3e-3, 1e-3, 3e-4]), base
    if parameter == "contact_timeconst":
        base = OneLegSettings(timestep=1e-5)
        return np.array([6e-3, 2e-3, 6e-4, 2e-4]), base
    base = OneLegSettings()
    return np.array([1e-3, 2.5e-4, 1e-4, 5e-5, 2.5e-5, 1.25e-5]), base


def _at(base: OneLegSettings, parameter: str, value: float) -> OneLegSettings:
    from dataclasses import replace

    if parameter == "timestep":
        return replace(base, timestep=value, contact_timeconst=4.0 * value)
    if parameter == "contact_timeconst":
        return replace(base, contact_timeconst=value, timestep=min(base.timestep, 0.5 * value))
    if parameter == "servo_rate":
        return replace(base, servo_rate=value)
    return replace(base, foot_mass_ratio=value)


def convergence(
    model,
    initial: InitialState,
    parameter: str,
    values=None,
    base: OneLegSettings | None = None,
    strides: int = 1,
) -> Convergence:
    """Sweep one setting of the MuJoCo model towards its limit and fit the order.

    Parameters
    ----------
    model : ConservativeSLIP or ClockDrivenSLIP
        The template.
    initial : InitialState
        The apex the comparison starts from.
    parameter : str
        ``"foot_mass_ratio"``, ``"contact_timeconst"``, ``"timestep"`` (the time step
        with the contact's time constant at four steps) or ``"servo_rate"`` (clock-driven
        model; the order is fitted in 1 / rate).
    values : array_like, optional
        The values (default: :func:`default_sweep`).
    base : OneLegSettings, optional
        The other settings (default: :func:`default_sweep`).
    strides : int
        Strides compared at each value (default 1).

    Returns
    -------
    Convergence

    Raises
    ------
    SpringlegError
        An unknown parameter, a value the settings refuse, or a point at which MuJoCo's
        stride did not complete (its outcome is named).
    """
    dv, db = default_sweep(parameter)
    vals = dv if values is None else np.asarray(values, dtype=float)
    b = db if base is None else base
    diffs: dict[str, list[float]] = {c: [] for c in COMPARED}
    errs: dict[str, list[float]] = {c: [] for c in COMPARED}
    sets = []
    for x in vals:
        s = _at(b, parameter, float(x))
        cmp = compare_strides(model, initial, strides, s)
        if not cmp.outcome.ok:
            raise SpringlegError(
                f"at {parameter} = {float(x):.3g} the MuJoCo stride ended {cmp.outcome.label}: "
                "start the sweep nearer the limit"
            )
        for c in COMPARED:
            diffs[c].append(float(np.max(np.abs(cmp.difference[c]))))
            errs[c].append(cmp.error[c])
        sets.append(s)
    diff = {c: np.array(diffs[c]) for c in COMPARED}
    # the servo's limit is infinite rate: fit in its inverse, the servo's time constant
    x = 1.0 / vals if parameter == "servo_rate" else vals
    order = {c: fit_order(x, np.maximum(diff[c], 1e-300)) for c in COMPARED}
    return Convergence(
        parameter,
        np.array(vals),
        diff,
        {c: np.array(errs[c]) for c in COMPARED},
        order,
        tuple(sets),
    )
