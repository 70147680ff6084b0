"""The PRBM C-leg in MuJoCo, loaded statically, against springleg's PRBM force law.

The pseudo-rigid-body model of the study (eqs. 6-10, 12-20; ``springleg.legs.cleg``) holds
the C-leg's arc fixed from the hip to its characteristic pivot (arc d + p) and lets the rest
of the half circle turn about that pivot as one rigid link, against a torsional spring k_t
(eq. 10).  Here that mechanism is built in MuJoCo: the fixed arc as capsules on the world, the
link as capsules on a body with a hinge at the pivot whose joint stiffness is k_t, with joint
damping so that it settles.  A force F is applied at the loading point (arc S, eq. 17) along
the chord towards the hip, following it as it turns (the ground reaction of the virtual
spring, eq. 6), and MuJoCo's equilibrium gives the chord length r: force against deflection.

Three curves are compared:

- MuJoCo's equilibrium (:func:`prbm_statics`);
- the mechanism's exact equilibrium in closed form (:func:`exact_force`):
  k_t alpha = F times the moment arm of the chord about the pivot, at the turned link;
- springleg's law, F_r = k_t alpha / (n cos(beta)) (``legs.cleg.radial_force``), whose
  eq. (8) takes the moment arm of the undeflected link (the study's approximation).

The first two agree to MuJoCo's settling tolerance; springleg's law agrees with them in the
limit of small compression (the stiffness of ``springleg leg-stiffness``) and departs from them
as the link turns, by the approximation of eq. (8).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from springleg import _validate as v
from springleg.errors import SpringlegError
from springleg.legs import PRBMLeg
from springleg.legs.cleg import geometry, radial_force, rest_length

__all__ = ["PRBMStatics", "exact_force", "prbm_statics", "statics_stiffness"]

_SEGMENTS = 8  # capsules per arc


def _arc_point(rl: float, s: float) -> np.ndarray:
    """Point at arc length s from the hip, the C bulging towards +x, in the x-z plane."""
    a = s / rl
    return np.array([rl * math.sin(a), 0.0, -rl * (1.0 - math.cos(a))])


def _parts(leg: PRBMLeg, phi: float) -> dict[str, Any]:
    rl, ei, d = leg.radius, leg.bending_stiffness, leg.deflection_point
    l0 = rest_length(rl, phi)
    g = geometry(rl, ei, d, l0, phi)
    s_pivot = d + g["p"]
    pivot = _arc_point(rl, s_pivot)
    load = _arc_point(rl, g["S"])
    return {"g": g, "l0": l0, "s_pivot": s_pivot, "pivot": pivot, "load": load}


def _turned(parts, alpha: float) -> np.ndarray:
    """The loading point after the link turns by alpha about the pivot (y axis)."""
    c, s = math.cos(alpha), math.sin(alpha)
    rel = parts["load"] - parts["pivot"]
    # rotation about +y: x' = x cos + z sin, z' = -x sin + z cos (MuJoCo's hinge convention)
    return parts["pivot"] + np.array([rel[0] * c + rel[2] * s, 0.0, -rel[0] * s + rel[2] * c])


def _closing_sign(parts) -> float:
    """The sense of the hinge angle that shortens the chord."""
    r0 = float(np.linalg.norm(parts["load"]))
    return 1.0 if float(np.linalg.norm(_turned(parts, 1e-6))) < r0 else -1.0


def exact_force(leg: PRBMLeg, alpha, phi: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    """The pseudo-rigid mechanism's exact equilibrium at link turns ``alpha`` (rad, >= 0).

    Parameters
    ----------
    leg : PRBMLeg
        The leg (radius, E I, point of deflection).
    alpha : array_like
        Turn of the link about the pivot, closing the C (rad).
    phi : float
        Leg angle (rad; default 0, the loading point at the toe).

    Returns
    -------
    force : numpy.ndarray
        F (N) along the chord that holds the link there: k_t alpha over the chord's moment
        arm about the pivot.
    length : numpy.ndarray
        The chord length r (m).
    """
    parts = _parts(leg, phi)
    kt = parts["g"]["k_t"]
    sign = _closing_sign(parts)
    f, r = [], []
    for a in np.atleast_1d(np.asarray(alpha, dtype=float)):
        p = _turned(parts, sign * a)
        u = -p / np.linalg.norm(p)  # towards the hip (the origin)
        rel = p - parts["pivot"]
        arm = abs(rel[2] * u[0] - rel[0] * u[2])
        f.append(kt * a / arm)
        r.append(float(np.linalg.norm(p)))
    return np.array(f), np.array(r)


def _mjcf(leg: PRBMLeg, parts, timestep: float) -> str:
    rl = leg.radius
    rad = 0.02 * rl
    kt = parts["g"]["k_t"]
    link_mass = 1e-3  # kg: only the settling time depends on it
    inertia = link_mass * rl * rl
    damping = 2.0 * math.sqrt(kt * inertia)  # critical on the link's own inertia
    pivot = parts["pivot"]
    px, pz = float(pivot[0]), float(pivot[2])
    kt = float(kt)

    def capsules(s0: float, s1: float, origin: np.ndarray, mass: float) -> str:
        out = []
        pts = [_arc_point(rl, s) - origin for s in np.linspace(s0, s1, _SEGMENTS + 1)]
        for a, b in zip(pts[:-1], pts[1:], strict=True):
            frm = " ".join(repr(float(x)) for x in (a[0], 0.0, a[2], b[0], 0.0, b[2]))
            out.append(
                f'<geom type="capsule" size="{rad!r}" fromto="{frm}" mass="{mass!r}" '
                'contype="0" conaffinity="0"/>'
            )
        return "\n".join(out)

    fixed = capsules(0.0, parts["s_pivot"], np.zeros(3), 0.0)
    link = capsules(parts["s_pivot"], math.pi * rl, pivot, link_mass / _SEGMENTS)
    return f"""<mujoco model="springleg-prbm-statics">
  <option timestep="{timestep!r}" gravity="0 0 0" integrator="implicitfast"/>
  <worldbody>
    {fixed}
    <body name="link" pos="{px!r} 0 {pz!r}">
      <joint name="pivot" type="hinge" axis="0 1 0" stiffness="{kt!r}" damping="{damping!r}"/>
      <inertial pos="0 0 0" mass="{link_mass!r}"
                diaginertia="{inertia!r} {inertia!r} {inertia!r}"/>
      {link}
    </body>
  </worldbody>
</mujoco>
"""


@dataclass(frozen=True)
class PRBMStatics:
    """Force against deflection of the PRBM C-leg from MuJoCo and from the two laws.

    Parameters
    ----------
    force : numpy.ndarray
        The applied force along the chord (N).
    length : numpy.ndarray
        MuJoCo's chord length at equilibrium (m).
    compression : numpy.ndarray
        l0 - r (m).
    alpha : numpy.ndarray
        The link's turn at equilibrium (rad).
    exact : numpy.ndarray
        The exact mechanism's force at MuJoCo's turn (N, :func:`exact_force`).
    law : numpy.ndarray
        springleg's PRBM law at MuJoCo's chord length (N, ``legs.cleg.radial_force``).
    rest_length : float
        l0 (m).
    stiffness : float
        springleg's effective stiffness at this leg angle (N/m, eq. 9, as
        ``springleg leg-stiffness`` reports it).
    settle_steps : int
        MuJoCo steps taken to settle, over all loads.
    """

    force: np.ndarray
    length: np.ndarray
    compression: np.ndarray
    alpha: np.ndarray
    exact: np.ndarray
    law: np.ndarray
    rest_length: float
    stiffness: float
    settle_steps: int


def prbm_statics(
    leg: PRBMLeg,
    forces,
    phi: float = 0.0,
    *,
    timestep: float = 2e-4,
    tolerance: float = 1e-12,
    max_steps: int = 200_000,
) -> PRBMStatics:
    """Load the MuJoCo PRBM C-leg along its chord and let it settle at each force.

    Parameters
    ----------
    leg : PRBMLeg
        The leg (``[leg]`` with ``stiffness_law = "prbm"``).
    forces : array_like
        Forces along the chord (N, > 0), applied in turn (each from the last equilibrium).
    phi : float
        Leg angle (rad; default 0, loaded at the toe, as on a force plate).
    timestep : float
        MuJoCo's step (s, default 2e-4).
    tolerance : float
        Settled when the link's angular speed times the settling time scale is below this
        (rad; default 1e-12).
    max_steps : int
        Steps allowed per force.

    Returns
    -------
    PRBMStatics

    Raises
    ------
    SpringlegError
        A leg that is not a PRBM leg, a force that is not finite and > 0, or a load that
        does not settle within ``max_steps``.
    """
    import mujoco

    if not isinstance(leg, PRBMLeg):
        raise SpringlegError("prbm_statics needs a PRBMLeg ([leg] stiffness_law = 'prbm')")
    f = np.atleast_1d(np.asarray(forces, dtype=float))
    if f.size < 1 or not np.all(np.isfinite(f)) or np.any(f <= 0):
        raise SpringlegError("forces must be finite and > 0 N")
    v.positive("timestep", timestep, "s")
    parts = _parts(leg, float(phi))
    m = mujoco.MjModel.from_xml_string(_mjcf(leg, parts, timestep))
    d = mujoco.MjData(m)
    link = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, "link")
    local = parts["load"] - parts["pivot"]
    kt = parts["g"]["k_t"]
    scale = math.sqrt(m.body_inertia[link][1] / kt)
    sign = _closing_sign(parts)
    lengths, alphas, steps = [], [], 0
    for F in f:
        for i in range(max_steps):
            mujoco.mj_kinematics(m, d)
            p = d.xpos[link] + d.xmat[link].reshape(3, 3) @ local
            u = -p / np.linalg.norm(p)
            d.qfrc_applied[:] = 0.0
            mujoco.mj_applyFT(m, d, F * u, np.zeros(3), p, link, d.qfrc_applied)
            mujoco.mj_step(m, d)
            steps += 1
            if i > 10 and abs(d.qvel[0]) * scale < tolerance:
                break
        else:
            raise SpringlegError(f"the MuJoCo PRBM leg did not settle at {F:.4g} N")
        mujoco.mj_kinematics(m, d)
        p = d.xpos[link] + d.xmat[link].reshape(3, 3) @ local
        lengths.append(float(np.linalg.norm(p)))
        alphas.append(sign * float(d.qpos[0]))
    r = np.array(lengths)
    a = np.array(alphas)
    exact, _ = exact_force(leg, a, phi)
    rl, ei, dd = leg.radius, leg.bending_stiffness, leg.deflection_point
    law = np.array([radial_force(rl, ei, dd, float(x), phi) for x in r])
    from springleg.legs.cleg import effective_stiffness

    return PRBMStatics(
        force=f,
        length=r,
        compression=parts["l0"] - r,
        alpha=a,
        exact=exact,
        law=law,
        rest_length=float(parts["l0"]),
        stiffness=float(effective_stiffness(rl, ei, dd, phi)),
        settle_steps=steps,
    )


def statics_stiffness(leg: PRBMLeg, deflection_points, phi: float = 0.0, load: float = 1e-5):
    """MuJoCo's small-load stiffness F / (l0 - r) of the PRBM leg at each point of
    deflection (the slider curve of the study's Figure 8, ``springleg leg-stiffness``).

    Parameters
    ----------
    leg : PRBMLeg
        The leg; its ``deflection_point`` is replaced by each of ``deflection_points``.
    deflection_points : array_like
        Arc lengths from the hip (m), inside ``analysis.legstiffness.deflection_range``.
    phi : float
        Leg angle (rad; default 0).
    load : float
        The force as a share of k r_l (1; default 1e-5: a compression of about 1e-5 r_l,
        where the law's own curvature is below 1e-5 of k).

    Returns
    -------
    numpy.ndarray
        k (N/m) at each point.
    """
    from dataclasses import replace

    from springleg.legs.cleg import effective_stiffness

    out = []
    for x in np.atleast_1d(np.asarray(deflection_points, dtype=float)):
        lg = replace(leg, deflection_point=float(x))
        k = effective_stiffness(lg.radius, lg.bending_stiffness, lg.deflection_point, phi)
        res = prbm_statics(lg, [load * k * lg.radius], phi)
        out.append(float(res.force[0] / res.compression[0]))
    return np.array(out)
