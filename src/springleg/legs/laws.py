"""Leg parameters and the evaluation of their laws."""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np

from springleg import _validate as v
from springleg._kernels import laws as _k
from springleg._kernels import layout as L
from springleg._kernels import tags as _tags
from springleg._kernels.laws import prbm as _prbm
from springleg._kernels.laws import spring as _spring
from springleg.errors import SpringlegError


def _spline_rows() -> np.ndarray:
    from springleg.legs.prbm_table import spline_rows

    return spline_rows()


REST_LENGTH_LAWS = {"constant": L.REST_CONSTANT, "c-leg": L.REST_CLEG, "c-leg-toe": L.REST_CLEG_TOE}
STIFFNESS_LAWS = {
    "constant": L.STIFF_CONSTANT,
    "cosine": L.STIFF_COSINE,
    "prbm": L.STIFF_PRBM,
    "elastica": L.STIFF_ELASTICA,
}
FOOT_MOTIONS = {"slide": L.FOOT_SLIDE, "roll": L.FOOT_ROLL}
BEAM_LAWS = ("prbm", "elastica")  # laws built from the material and section


_NO_TABLE = np.zeros((1, 1, 1, 5))
H_FIRST = 0.35  # the interpolant's first node: h / r_l of the loaded segment
PHI_SPACING = 0.0015  # rad, at most: the PRBM law's leg-angle interpolant


def _phi_nodes(radius: float, deflection_point: float) -> tuple[float, float, int, int]:
    """(first node, spacing, count, nodes per knot) of the PRBM law's leg-angle interpolant.

    The nodes run from a steep roll (the segment past the point of deflection still
    h = 0.35 r_l long, where k_t ~ 1 / h is still smooth on the nodes' scale; at most 90
    degrees; steeper rolls take the exact law) to the first node past phi = 0, the toe.
    The curvature h / r_l = pi - 2 gamma - d / r_l is linear in the roll gamma, so a spacing
    that divides half the table's curvature step puts a node on every knot of the table's
    spline (every m-th node, m the last number returned)."""
    rows = _spline_rows()
    c0, dc = float(rows[0, 0]), float(rows[-1, 0] - rows[0, 0]) / (len(rows) - 1)
    c_first = c0 + math.ceil((H_FIRST - c0) / dc - 1e-9) * dc  # a knot
    gamma_first = 0.5 * (math.pi - deflection_point / radius - c_first)
    m = math.ceil(0.5 * dc / PHI_SPACING)
    step = 0.5 * dc / m
    g0 = gamma_first - max(0, math.ceil((gamma_first - 0.5 * math.pi) / step)) * step
    n = math.floor(g0 / step) + 2  # the last node has gamma < 0
    return -g0, step, n, m


def _phi_spline(P: np.ndarray, radius: float, deflection_point: float):
    """((first node, spacing, count, nodes per knot), rows) of the cubic Hermite interpolants
    of the PRBM law's leg-angle-only parts (``_kernels.laws.prbm_coefficients``, which reads
    the leg's fields and table from ``P``): rows (A, B, C, k_t and their slopes along phi)."""
    x0, step, n, m = _phi_nodes(radius, deflection_point)
    phi = x0 + step * np.arange(n)
    rows = np.array([_prbm.prbm_coefficients(P, float(-x)) for x in phi])
    rows[:, 4:] *= -1.0  # d/dphi = -d/dgamma
    return (x0, step, n, m), rows.ravel()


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
    rest_length_law : {"constant", "c-leg", "c-leg-toe"}
        "c-leg": eq. (5) over the whole stance; "c-leg-toe": eq. (5) while the leg rolls
        towards its toe (phi < 0), then 2 r_l on the toe (``springleg.legs.cleg``).
    stiffness_law : {"constant", "cosine", "prbm", "elastica"}
        "prbm": the pseudo-rigid-body C-leg of eqs. (6)-(10), (12)-(20), from
        ``youngs_modulus``, the section and ``deflection_point``; needs "c-leg-toe".
        "elastica": the whole half circle as an elastica clamped at the hip, in rolling
        contact, compliant along and across the chord (``springleg.legs.elastica_cleg``),
        from ``youngs_modulus`` and the section; needs "c-leg-toe" and the clock-driven model.
    stiffness_decay : float
        C2 of eq. (11), >= 0; the study gives no value.
    roll_speed : float
        Foot slide speed in stance (m/s, Fig. 5); the study gives no value. Default 0.
    foot_motion : {"slide", "roll"}, optional
        "slide" (the default but for the elastica leg): the study's foot end, sliding at
        ``roll_speed``, while the hip turns the chord at the sweep rate.  "roll": the exact
        kinematics of the rigid half circle rolling without slip
        (``springleg._kernels.stance``): the hip turns the leg at the sweep rate, the chord
        turns at half of it and the contact advances r_l per radian while the leg rolls,
        then (c-leg-toe) the leg turns about its toe.  The same kinematics as the elastica
        leg at zero load (which always rolls: "roll" is its default and only value).  Needs
        a C-leg rest length and the clock-driven model, and roll_speed 0.
    youngs_modulus : float, optional
        E of the leg material (Pa), for the PRBM law.
    second_moment : float, optional
        I of the section (m^4); or give ``width`` and ``thickness`` (m) of a rectangle.
    deflection_point : float, optional
        d, arc length from the hip to the point of deflection (m), for the PRBM law.

    Examples
    --------
    >>> leg = LegParameters(touchdown_angle=math.radians(20), stiffness=1400.0, radius=0.0675)
    >>> round(leg.rest_length_at(0.0), 4)
    0.135
    """

    touchdown_angle: float
    stiffness: float | None = None
    rest_length: float | None = None
    radius: float | None = None
    rest_length_law: str = "constant"
    stiffness_law: str = "constant"
    stiffness_decay: float = 0.0
    roll_speed: float = 0.0
    foot_motion: str | None = None
    youngs_modulus: float | None = None
    second_moment: float | None = None
    width: float | None = None
    thickness: float | None = None
    deflection_point: float | None = None

    def __post_init__(self) -> None:
        a = v.finite("touchdown_angle", self.touchdown_angle)
        if not 0.0 <= a < math.pi / 2:
            hint = ""
            if 0.0 < a < 90.0:  # a value in degrees given where radians are read
                hint = (
                    f" (it is read in radians: {a:g} rad; give math.radians({a:g}), or "
                    "touchdown_angle_deg in a config or an axis)"
                )
            raise SpringlegError(
                f"touchdown_angle must lie in [0, 90) degrees, got {math.degrees(a):.6g} "
                f"degrees{hint}"
            )
        v.choice("rest_length_law", self.rest_length_law, REST_LENGTH_LAWS)
        v.choice("stiffness_law", self.stiffness_law, STIFFNESS_LAWS)
        if self.stiffness_law in BEAM_LAWS:
            self._check_prbm()
        elif self.stiffness is None:
            raise SpringlegError("the leg needs stiffness (N/m)")
        else:
            v.positive("stiffness", self.stiffness, "N/m")
        for name in ("youngs_modulus", "second_moment", "width", "thickness"):
            if self.stiffness_law not in BEAM_LAWS and getattr(self, name) is not None:
                raise SpringlegError(
                    f"{name} applies to stiffness_law 'prbm' or 'elastica' only: remove it or "
                    "set the law"
                )
        if self.stiffness_law != "prbm" and self.deflection_point is not None:
            raise SpringlegError(
                "deflection_point applies to stiffness_law 'prbm' only: remove it or set the law"
            )
        v.nonnegative("stiffness_decay", self.stiffness_decay)
        v.finite("roll_speed", self.roll_speed)
        if self.foot_motion is None:
            rolls = self.stiffness_law == "elastica"
            object.__setattr__(self, "foot_motion", "roll" if rolls else "slide")
        v.choice("foot_motion", self.foot_motion, FOOT_MOTIONS)
        if self.stiffness_law == "elastica" and self.foot_motion != "roll":
            raise SpringlegError(
                "the elastica leg always rolls: remove foot_motion or set it to 'roll'"
            )
        if self.foot_motion == "roll" and self.stiffness_law != "elastica":
            if self.rest_length_law == "constant":
                raise SpringlegError(
                    "foot_motion 'roll' needs a C-leg: set rest_length_law 'c-leg' or "
                    "'c-leg-toe' (and radius)"
                )
            if self.roll_speed != 0.0:
                raise SpringlegError(
                    "a rolling foot moves at r_l times the leg's rate: remove roll_speed (it "
                    "applies to foot_motion 'slide')"
                )
        if self.radius is not None:
            v.positive("radius", self.radius, "m")
        if self.rest_length is not None:
            v.positive("rest_length", self.rest_length, "m")
        if self.rest_length_law in ("c-leg", "c-leg-toe"):
            if self.radius is None:
                raise SpringlegError(
                    f"rest_length_law {v.short(self.rest_length_law)} needs the C-leg radius: "
                    "set radius"
                )
            if self.rest_length is not None and not math.isclose(
                self.rest_length, 2.0 * self.radius, rel_tol=1e-9
            ):
                raise SpringlegError(
                    f"rest_length {v.short(self.rest_length)} conflicts with the c-leg law, which "
                    "sets "
                    f"it from radius (2 r_l = {v.short(2.0 * self.radius)}): remove rest_length or "
                    "set it to twice the radius"
                )
        elif self.rest_length is None:
            if self.radius is None:
                raise SpringlegError(
                    "a constant-length leg needs rest_length (or radius, for 2 r_l)"
                )
            object.__setattr__(self, "rest_length", 2.0 * self.radius)

    def _check_prbm(self) -> None:
        import math as _m

        law = self.stiffness_law
        if self.stiffness is not None:
            raise SpringlegError(
                f"stiffness is set by the {'PRBM' if law == 'prbm' else law} law: remove it (give "
                "youngs_modulus and the "
                "section" + (" and deflection_point)" if law == "prbm" else ")")
            )
        if self.radius is None:
            raise SpringlegError(f"stiffness_law '{law}' needs the C-leg radius: set radius")
        r = v.positive("radius", self.radius, "m")
        if self.rest_length_law != "c-leg-toe":
            raise SpringlegError(
                f"stiffness_law '{law}' needs rest_length_law 'c-leg-toe' (its geometry: the "
                "leg rolls to its toe, then stands on it)"
            )
        if self.youngs_modulus is None:
            raise SpringlegError(f"stiffness_law '{law}' needs youngs_modulus (Pa)")
        v.positive("youngs_modulus", self.youngs_modulus, "Pa")
        if self.second_moment is not None:
            if self.width is not None or self.thickness is not None:
                raise SpringlegError("give second_moment, or width and thickness, not both")
            v.positive("second_moment", self.second_moment, "m^4")
        else:
            if self.width is None or self.thickness is None:
                raise SpringlegError("the PRBM section needs second_moment, or width and thickness")
            v.positive("width", self.width, "m")
            t = v.positive("thickness", self.thickness, "m")
            if t >= r:
                raise SpringlegError(
                    f"thickness {v.short(t)} m must be smaller than the radius {v.short(r)} m "
                    "(a thin curved beam)"
                )
        if self.second_moment is None:
            v.derived(
                "the second moment width thickness^3 / 12",
                self._section_moment(),
                f"width {v.short(self.width)} m and thickness {v.short(self.thickness)} m",
            )
        v.derived(
            "the bending stiffness E I",
            self.bending_stiffness,
            f"youngs_modulus {v.short(self.youngs_modulus)} Pa and the section",
        )
        if law == "elastica":
            self._check_elastica()
            self._check_nominal()
            return
        if self.deflection_point is None:
            raise SpringlegError("stiffness_law 'prbm' needs deflection_point (m)")
        d = v.finite("deflection_point", self.deflection_point)
        if not 0.0 <= d < _m.pi * r:
            raise SpringlegError(
                f"deflection_point {v.short(d)} m lies outside the arc [0, pi r_l) = "
                f"[0, {_m.pi * r:.6g}) m"
            )
        from springleg.legs.prbm_table import load_table

        top = load_table()[-1, 0]
        lowest = r * (_m.pi - top)  # the longest loaded segment: the leg on its toe
        if d < lowest:
            raise SpringlegError(
                f"deflection_point {v.short(d)} m leaves a loaded segment of more than "
                f"{top:.3g} r_l "
                f"on the toe, beyond the PRBM table: use deflection_point >= {lowest:.6g} m"
            )
        self._check_nominal()

    def _check_nominal(self) -> None:
        # E, I and r_l that are each valid can still overflow or underflow the stiffness
        v.derived(
            "the leg stiffness at touchdown",
            self.nominal_stiffness,
            "youngs_modulus, the section and radius",
        )

    def _check_elastica(self) -> None:
        from springleg.legs.elastica_table import PSI

        if self.roll_speed != 0.0:
            raise SpringlegError(
                "the elastica leg rolls by itself: remove roll_speed (it must be 0)"
            )
        top = -PSI[0] / 2.0
        if self.touchdown_angle > top + 1e-12:
            raise SpringlegError(
                f"touchdown_angle {math.degrees(self.touchdown_angle):.6g} degrees is beyond the "
                f"elastica table (up to {math.degrees(top):.4g} degrees): use a smaller angle"
            )

    @property
    def law_kind(self) -> int:
        """Which compiled leg kernel serves this leg (``LAW_SPRING``, ``LAW_SPRING_TOE``,
        ``LAW_PRBM``, ``LAW_ELASTICA``)."""
        if self.stiffness_law == "elastica":
            return L.LAW_ELASTICA
        if self.stiffness_law == "prbm":
            return L.LAW_PRBM
        return L.LAW_SPRING_TOE if self.rest_length_law == "c-leg-toe" else L.LAW_SPRING

    @property
    def bending_stiffness(self) -> float | None:
        """E I (N m^2) of a PRBM or elastica leg."""
        if self.stiffness_law not in BEAM_LAWS:
            return None
        inertia = self.second_moment
        if inertia is None:
            inertia = self._section_moment()
        return self.youngs_modulus * inertia

    def _section_moment(self) -> float:
        """I = w t^3 / 12 of the rectangular section; inf where it overflows (refused)."""
        try:
            return self.width * self.thickness**3 / 12.0
        except OverflowError:
            return math.inf

    @functools.cached_property
    def nominal_stiffness(self) -> float:
        """k (N/m); for the PRBM law, the effective radial stiffness at touchdown; for the
        elastica, the chord-wise stiffness of the unloaded leg at touchdown (from its table)."""
        if self.stiffness_law == "elastica":
            from springleg.legs.elastica_table import chord_stiffness

            k = chord_stiffness(-2.0 * self.touchdown_angle)
            return k * self.bending_stiffness / self.radius**3
        if self.stiffness_law != "prbm":
            return self.stiffness
        from springleg.legs.cleg import effective_stiffness

        return effective_stiffness(
            self.radius, self.bending_stiffness, self.deflection_point, -self.touchdown_angle
        )

    # ------------------------------------------------------------------ evaluation
    def table(self) -> np.ndarray:
        """The PRBM spline appended to the kernel vector (PRBM law only): rows (curvature,
        rho, K_Theta, rho'', K_Theta'') of the natural cubic spline through the table."""
        if self.stiffness_law != "prbm":
            return np.zeros(0)
        return np.ascontiguousarray(_spline_rows()).ravel()

    def pack_into(self, P: np.ndarray) -> None:
        """Write the leg's fields into a kernel parameter vector (table from P[N_P] on;
        size P with ``packed_size``)."""
        P[L.P_TD_ANGLE] = self.touchdown_angle
        P[L.P_REST_LENGTH] = self.rest_length if self.rest_length is not None else 0.0
        P[L.P_STIFFNESS] = self.nominal_stiffness
        if self.stiffness_law == "prbm":
            tab = self.table()
            P[L.P_BENDING] = self.bending_stiffness
            P[L.P_DEFLECT] = self.deflection_point
            P[L.P_TABLE_N] = tab.size // 5
            P[L.N_P : L.N_P + tab.size] = tab
        if self.stiffness_law == "elastica":
            from springleg.legs.elastica_table import grid_vector

            P[L.P_BENDING] = self.bending_stiffness
            vec = grid_vector()
            P[L.P_EL_GRID : L.P_EL_GRID + 9] = vec[:9]
            P[L.P_EL_INV : L.P_EL_INV + 4] = vec[9:]
        P[L.P_RADIUS] = self.radius if self.radius is not None else 0.0
        P[L.P_DECAY] = self.stiffness_decay
        P[L.P_ROLL_SPEED] = self.roll_speed
        P[L.P_FOOT_MOTION] = FOOT_MOTIONS[self.foot_motion]
        P[L.P_REST_LAW] = REST_LENGTH_LAWS[self.rest_length_law]
        P[L.P_STIFF_LAW] = STIFFNESS_LAWS[self.stiffness_law]
        if self.stiffness_law == "prbm":
            (x0, step, n, m), rows = self._prbm_phi_spline
            P[L.P_PHI_START] = x0
            P[L.P_PHI_STEP] = step
            P[L.P_PHI_N] = n
            P[L.P_PHI_KNOT] = m
            at = L.N_P + self.table().size
            P[at : at + rows.size] = rows

    @functools.cached_property
    def _prbm_phi_spline(self):
        """The PRBM law's leg-angle interpolants, built once per leg (every model packs it)."""
        tab = self.table()
        P = np.zeros(L.N_P + tab.size)
        P[L.P_RADIUS] = self.radius
        P[L.P_BENDING] = self.bending_stiffness
        P[L.P_DEFLECT] = self.deflection_point
        P[L.P_TABLE_N] = tab.size // 5
        P[L.N_P :] = tab
        return _phi_spline(P, self.radius, self.deflection_point)

    @property
    def packed_size(self) -> int:
        """Length of the kernel parameter vector for this leg."""
        if self.stiffness_law != "prbm":
            return L.N_P
        n_phi = _phi_nodes(self.radius, self.deflection_point)[2]
        return L.N_P + 5 * len(_spline_rows()) + L.N_PHI_ROW * n_phi

    def kernel_table(self) -> np.ndarray:
        """The array the compiled engine reads beside ``P``: the elastica table for that law,
        a one-node placeholder otherwise."""
        if self.stiffness_law == "elastica":
            from springleg.legs.elastica_table import kernel_table

            return kernel_table()
        return _NO_TABLE

    def _packed(self) -> np.ndarray:
        P = np.zeros(self.packed_size)
        self.pack_into(P)
        return P

    def rest_length_at(self, phi: float) -> float:
        """Rest length (m) at leg angle ``phi`` (rad)."""
        return float(_k.rest_length(_tags.law(self.law_kind), self._packed(), float(phi))[0])

    def stiffness_at(self, phi: float) -> float:
        """Radial stiffness (N/m) at leg angle ``phi`` (rad); effective, for the PRBM law."""
        if self.stiffness_law == "prbm":
            from springleg.legs.cleg import effective_stiffness

            return effective_stiffness(
                self.radius, self.bending_stiffness, self.deflection_point, float(phi)
            )
        return float(_spring.stiffness(self._packed(), float(phi))[0])

    @property
    def touchdown_height(self) -> float:
        """Hip height (m) at touchdown: l0(-phi0) cos(phi0)."""
        return float(
            _k.touchdown_height(_tags.law(self.law_kind), self._packed(), self.touchdown_angle)
        )
