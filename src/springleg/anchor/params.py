"""The anchor's readings: body, clock, servo, legs and contact (SI units, radians).

The study gives the mass (2.69 kg) and the C-leg radius (0.0675 m) of Edubot; every other
reading here is a documented choice (docs/anchor.md gives each one's source or reason).

| code name | meaning | unit |
|---|---|---|
| ``body_length``, ``body_height`` | the body's box, seen from the side | m |
| ``hip_x`` | hip positions front, middle, rear, from the body's centre of mass | m |
| ``pitch_inertia`` | body's moment of inertia about the pitch axis (None: the box's) | kg m^2 |
| ``leg_mass`` | mass of one leg (None: from the section for beam legs, else 0.04) | kg |
| ``duty`` | fraction of the clock period in the slow (stance) sweep | 1 |
| ``period`` | clock period (None: 2 ``sweep`` / (C1 ``duty``), the study's rate C1) | s |
| ``sweep`` | half the hip angle swept slowly (None: the touchdown angle phi0) | rad |
| ``offset`` | hip angle at the middle of the slow sweep (None: the leg's default) | rad |
| ``kp``, ``kv`` | hip servo gains | N m/rad, N m s/rad |
| ``torque_limit`` | hip torque limit | N m |
| ``armature`` | the motor's rotor inertia reflected through the gearbox, at the hip | kg m^2 |
| ``share`` | "leg": each leg is the ``[leg]`` table; "tripod": a tripod is | |
| ``timestep`` | physics step | s |
| ``sample_dt`` | interval of the recorded samples | s |
| ``control_dt`` | interval of the updates of angle-dependent spring laws | s |
| ``law_angle`` | the angle those laws read: "measured" (hip + pitch) or "clock" | |
| ``solref``, ``solimp``, ``friction`` | MuJoCo's contact softness and friction | |
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from springleg import _validate as v
from springleg.errors import SpringlegError

SHARES = ("leg", "tripod")
LAW_ANGLES = ("measured", "clock")


@dataclass(frozen=True, kw_only=True)
class AnchorParams:
    """Readings of the hexapod that the template does not have.

    Parameters
    ----------
    body_length, body_height : float
        The body's box seen from the side (m); the body's inertia if ``pitch_inertia`` is None.
    hip_x : tuple of 3 float
        Hip positions front, middle, rear along the body from its centre of mass (m).
    pitch_inertia : float or None
        Body pitch inertia (kg m^2); None: a uniform box of the body's mass.
    leg_mass : float or None
        Mass of one leg (kg); None: a beam leg's arc at ``leg_density``, a spring leg 0.04 kg.
    leg_density : float
        Density of a beam leg's material (kg/m^3), for its mass.
    foot_mass_fraction : float
        Share of a spring leg's mass in its foot (the sprung end), in (0, 1).
    duty : float
        Fraction of the clock period spent in the slow sweep, in (0, 1).
    period : float or None
        Clock period (s); None: the period that sweeps at the study's rate C1.
    sweep : float or None
        Half-width of the slow sweep of the hip angle (rad); None: the leg's default.
    offset : float or None
        Hip angle at the middle of the slow sweep (rad); None: the leg's default.
    kp, kv : float
        Hip servo stiffness (N m/rad) and damping (N m s/rad).
    torque_limit : float
        Largest hip torque (N m).
    armature : float
        The hip motor's rotor inertia reflected through its gearbox (kg m^2): MuJoCo's
        joint armature on each hip.
    share : {"leg", "tripod"}
        "leg": every leg has the ``[leg]`` table's stiffness and the model's damping;
        "tripod": each has a third of them, so a tripod is the template's virtual leg.
    timestep : float
        Physics step (s).
    sample_dt : float
        Interval between recorded samples (s), a whole number of ``control_dt`` and at least
        two timesteps.
    control_dt : float
        Interval between updates of the angle-dependent spring laws k(phi), l0(phi) (s), a
        whole number of physics steps.  The clock needs no updates: the servo's integrator
        follows it exactly and the run steps to each of its switches.
    law_angle : {"measured", "clock"}
        The angle at which angle-dependent spring laws are read: "measured", the leg's
        angle with the vertical (hip angle plus pitch), updated every ``control_dt`` from
        Python; "clock", the clock's target hip angle (the body's pitch and the servo's lag
        neglected), known in advance, so that the whole run is MuJoCo's (faster).
    solref : tuple of 2 float
        MuJoCo contact (time constant s, damping ratio).
    solimp : tuple of 3 float
        MuJoCo contact impedance (d0, dwidth, width m).
    friction : float
        Sliding friction coefficient of feet and ground.
    leg_damping : float
        Damping of the PRBM pivot (N m s/rad).
    """

    body_length: float = 0.30
    body_height: float = 0.06
    hip_x: tuple[float, float, float] = (0.12, 0.0, -0.12)
    pitch_inertia: float | None = None
    leg_mass: float | None = None
    leg_density: float = 1900.0
    foot_mass_fraction: float = 0.125
    duty: float = 0.5
    period: float | None = None
    sweep: float | None = None
    offset: float | None = None
    kp: float = 30.0
    kv: float = 0.5
    torque_limit: float = 4.0
    armature: float = 1.0e-3
    share: str = "leg"
    timestep: float = 0.001
    sample_dt: float = 0.004
    control_dt: float = 0.002
    law_angle: str = "measured"
    solref: tuple[float, float] = (0.005, 1.0)
    solimp: tuple[float, float, float] = (0.9, 0.95, 0.001)
    friction: float = 1.0
    leg_damping: float = 0.002

    def __post_init__(self) -> None:
        v.positive("body_length", self.body_length, "m")
        v.positive("body_height", self.body_height, "m")
        hips = v.vector("hip_x", self.hip_x, 3, "hip positions front, middle, rear (m)")
        if not hips[0] > hips[1] > hips[2]:
            raise SpringlegError(
                f"hip_x must run front > middle > rear, got {v.short(tuple(hips))}"
            )
        if max(abs(hips)) > self.body_length / 2:
            raise SpringlegError(
                f"hip_x {v.short(tuple(hips))} lies outside the body of length "
                f"{v.short(self.body_length)} m: move the hips or lengthen the body"
            )
        for name in ("pitch_inertia", "leg_mass", "period", "sweep"):
            val = getattr(self, name)
            if val is not None:
                v.positive(name, val)
        if self.offset is not None:
            v.finite("offset", self.offset)
        v.positive("leg_density", self.leg_density, "kg/m^3")
        for name in ("foot_mass_fraction", "duty"):
            val = v.finite(name, getattr(self, name))
            if not 0.0 < val < 1.0:
                raise SpringlegError(f"{name} must lie in (0, 1), got {v.short(val)}")
        if self.sweep is not None and self.sweep >= math.pi:
            raise SpringlegError(f"sweep must be below pi rad, got {v.short(self.sweep)}")
        v.positive("kp", self.kp, "N m/rad")
        v.nonnegative("kv", self.kv, "N m s/rad")
        v.positive("torque_limit", self.torque_limit, "N m")
        v.nonnegative("armature", self.armature, "kg m^2")
        v.choice("share", self.share, SHARES)
        v.choice("law_angle", self.law_angle, LAW_ANGLES)
        v.positive("timestep", self.timestep, "s")
        v.positive("control_dt", self.control_dt, "s")
        v.positive("sample_dt", self.sample_dt, "s")
        if self.sample_dt < 2 * self.timestep * (1 - 1e-9):
            # MuJoCo's kinetic-energy sensor is read a step late: a sample needs two steps
            raise SpringlegError(
                f"sample_dt {v.short(self.sample_dt)} s is shorter than two timesteps "
                f"({v.short(2 * self.timestep)} s): lengthen it"
            )
        if self.sample_dt < self.control_dt * (1 - 1e-9):
            raise SpringlegError(
                f"sample_dt {v.short(self.sample_dt)} s is shorter than control_dt "
                f"{v.short(self.control_dt)} s: make it a whole number of control intervals"
            )
        if self.control_dt < self.timestep * (1 - 1e-9):
            raise SpringlegError(
                f"control_dt {v.short(self.control_dt)} s is shorter than the timestep "
                f"{v.short(self.timestep)} s: make it a whole number of timesteps"
            )
        ref = v.vector("solref", self.solref, 2, "(time constant s, damping ratio)")
        if ref[0] <= 0 or ref[1] <= 0:
            raise SpringlegError(f"solref must be two positive numbers, got {v.short(self.solref)}")
        if ref[0] < 2 * self.timestep:
            raise SpringlegError(
                f"solref time constant {v.short(ref[0])} s is below two timesteps "
                f"({v.short(2 * self.timestep)} s), which MuJoCo cannot resolve: raise it or "
                "shorten the timestep"
            )
        imp = v.vector("solimp", self.solimp, 3, "(d0, dwidth, width m)")
        if not (0 < imp[0] < 1 and 0 < imp[1] < 1 and imp[2] > 0):
            raise SpringlegError(
                f"solimp must be (d0, dwidth) in (0, 1) and a width > 0, got {v.short(self.solimp)}"
            )
        v.positive("friction", self.friction)
        v.nonnegative("leg_damping", self.leg_damping, "N m s/rad")

    @property
    def steps_per_update(self) -> int:
        """Physics steps between two control updates."""
        return max(1, round(self.control_dt / self.timestep))

    @property
    def updates_per_sample(self) -> int:
        """Control updates between two samples."""
        return max(1, round(self.sample_dt / (self.steps_per_update * self.timestep)))
