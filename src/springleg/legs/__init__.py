"""Leg designs: a virtual radial spring whose rest length and stiffness follow a law.

Reference: the study's sec. 6 (C-leg characteristics), eqs. (5) and (11).

| field | study | unit |
|---|---|---|
| ``touchdown_angle`` | theta0 / phi0, leg angle from the vertical at touchdown, foot ahead | rad |
| ``stiffness`` | k, or k0 of eq. (11) | N/m |
| ``rest_length`` | l0 of a straight leg | m |
| ``radius`` | r_l, radius of the half-circle C-leg | m |
| ``rest_length_law`` | ``"constant"`` or ``"c-leg"`` (eq. 5, l0 = 2 r_l cos phi) | |
| ``stiffness_law`` | ``"constant"`` or ``"cosine"`` (eq. 11, k = k0 cos(C2 (phi + phi0))) | |
| ``stiffness_decay`` | C2 of eq. (11) | 1 |
| ``roll_speed`` | speed of the foot end of the spring sliding forward in stance (Fig. 5) | m/s |

Under the C-leg law the rest length grows from touchdown until the leg is vertical and shrinks
after it (the chord of a half circle is longest at phi = 0); the study's word "increasing"
describes the first half of stance only.

Public API (by module; the beam solvers and fits are imported on use):

- ``laws``: ``LegParameters``, ``REST_LENGTH_LAWS``, ``STIFFNESS_LAWS``, ``FOOT_MOTIONS``.
- ``elastica``: ``ElasticaSolution``, ``solve_elastica``, ``cantilever_closed_form``.
- ``prbm``: ``PRBMFit``, ``fit_prbm``: Howell's pseudo-rigid-body fit.
- ``cleg``: ``prbm_parameters``, ``effective_stiffness``: the PRBM C-leg law (eqs. 6-20).
- ``elastica_cleg``: ``ContactSolution``, ``solve_contact``, ``stiffness_matrices``.
"""

from springleg._exports import lazy_exports
from springleg.legs.laws import FOOT_MOTIONS, REST_LENGTH_LAWS, STIFFNESS_LAWS, LegParameters

__all__ = [
    "FOOT_MOTIONS",
    "REST_LENGTH_LAWS",
    "STIFFNESS_LAWS",
    "ContactSolution",
    "ElasticaSolution",
    "LegParameters",
    "PRBMFit",
    "cantilever_closed_form",
    "effective_stiffness",
    "fit_prbm",
    "prbm_parameters",
    "solve_contact",
    "solve_elastica",
    "stiffness_matrices",
]

_MODULES = {
    "elastica": ("ElasticaSolution", "cantilever_closed_form", "solve_elastica"),
    "prbm": ("PRBMFit", "fit_prbm"),
    "cleg": ("effective_stiffness", "prbm_parameters"),
    "elastica_cleg": ("ContactSolution", "solve_contact", "stiffness_matrices"),
}
__getattr__, __dir__ = lazy_exports(
    __name__, {n: f"{__name__}.{m}" for m, ns in _MODULES.items() for n in ns}, globals()
)
