"""The C-leg as a MuJoCo elastic rod: the static cantilever, against ``springleg elastica``.

MuJoCo 4 has removed the ``cable`` elasticity plugin; its elastic rod is a one-dimensional
flex (``flexcomp dim="1"``, a discrete elastic rod: bending and torsion from Young's modulus
and the section, edge lengths held by equality constraints).  This module builds a rod of
unit length and unit bending stiffness E I, straight or with constant initial curvature
K0 = L / R (pi: a half circle), clamped at its root along +x (the first edge pinned, half a
segment behind the root, as MuJoCo's documentation advises for a cantilever), and loads its
free end by a force perpendicular to the clamp, load index P = F L^2 / (E I), ramped up and
relaxed to rest (velocities damped each step: dynamic relaxation).  The result is the tip,
in the same terms as :func:`springleg.legs.elastica.solve_elastica`.

The comparison (tests/test_anchor.py) is the condition under which the elastica C-leg could
join the anchor; docs/anchor.md gives the numbers and why the rod is not the anchor's leg.
"""

from __future__ import annotations

import math

import numpy as np

from springleg import _validate as v
from springleg.anchor.model import import_mujoco
from springleg.errors import SpringlegError

# a unit rod: length 1 m; E I = 1 N m^2 from a square section (the rod's torsion does not
# enter a planar load) of side a with E a^4 / 12 = 1
_SIDE = 0.01
_YOUNG = 12.0 / _SIDE**4


def flex_cantilever(
    curvature: float,
    load_index: float,
    *,
    vertices: int = 17,
    timestep: float = 2e-4,
    edge_timeconst: float = 5e-4,
    steps: int = 15000,
) -> tuple[float, float]:
    """Tip (x, y) of the loaded unit cantilever as a MuJoCo elastic rod.

    Parameters
    ----------
    curvature : float
        Initial curvature K0 = L / R (1), in [0, pi]; the rod curves towards +y.
    load_index : float
        P = F L^2 / (E I) (1), the end force along -y (perpendicular to the clamp), in
        [0, 20].
    vertices : int
        Vertices of the rod, 5 to 65.
    timestep : float
        MuJoCo's step (s); the rod uses the ``discrete`` integrator.
    edge_timeconst : float
        solref time constant of the edge-length constraints (s), at least two timesteps: a
        softer edge stretches under the load.
    steps : int
        Steps of the ramp (the first half) and of the relaxation, at least 1000.

    Returns
    -------
    (float, float)
        The tip in units of the length, x along the clamp, y across it.

    Raises
    ------
    SpringlegError
        A reading outside its range.
    """
    mujoco = import_mujoco()
    k0 = v.finite("curvature", curvature)
    if not 0.0 <= k0 <= math.pi:
        raise SpringlegError(f"curvature must lie in [0, pi], got {v.short(k0)}")
    p = v.finite("load_index", load_index)
    if not 0.0 <= p <= 20.0:
        raise SpringlegError(f"load_index must lie in [0, 20], got {v.short(p)}")
    n = v.whole("vertices", vertices, 5, 65)
    dt = v.positive("timestep", timestep, "s")
    tc = v.positive("edge_timeconst", edge_timeconst, "s")
    if tc < 2 * dt:
        raise SpringlegError(
            f"edge_timeconst {v.short(tc)} s is below two timesteps: raise it or shorten "
            "the timestep"
        )
    steps = v.whole("steps", steps, 1000, 10**6)
    h = 1.0 / (n - 1.5)
    s = -0.5 * h + h * np.arange(n)  # the first edge half behind the root, pinned
    if k0 == 0.0:
        pts = np.stack([s, 0 * s, 0 * s], axis=1)
    else:
        r = 1.0 / k0
        pts = np.stack([r * np.sin(s / r), 0 * s, r - r * np.cos(s / r)], axis=1)
    point = " ".join(f"{x:.12g}" for x in pts.ravel())
    element = " ".join(f"{i} {i + 1}" for i in range(n - 1))
    xml = f"""
<mujoco>
  <compiler autolimits="true"/>
  <option timestep="{dt!r}" gravity="0 0 0" integrator="discrete" solver="Newton"
          tolerance="1e-10" iterations="100"/>
  <worldbody>
    <body name="mount">
      <flexcomp name="rod" type="direct" dim="1" point="{point}" element="{element}"
                mass="0.02">
        <pin id="0 1"/>
        <edge equality="true" solref="{tc!r} 1" solimp="0.99 0.999 0.001"/>
        <elasticity young="{_YOUNG!r}" poisson="0.3" damping="0" section="box"
                    sectionsize="{_SIDE / 2!r} {_SIDE / 2!r}"/>
        <contact contype="0" conaffinity="0"/>
      </flexcomp>
    </body>
  </worldbody>
</mujoco>"""
    m = mujoco.MjModel.from_xml_string(xml)
    d = mujoco.MjData(m)
    tip = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, f"rod_{n - 1}")
    ramp = steps // 2
    for k in range(steps):
        d.xfrc_applied[tip, 2] = -p * min(1.0, k / ramp)  # F = P E I / L^2 with E I = L = 1
        d.qvel[:] *= 0.995  # dynamic relaxation towards the static state
        mujoco.mj_step(m, d)
    x, _, y = d.flexvert_xpos[n - 1]
    return float(x), float(y)
