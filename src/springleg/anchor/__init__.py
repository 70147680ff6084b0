"""Springleg's models checked by MuJoCo (PyPI ``mujoco``, the ``anchor`` extra).

The one-leg cross-check (:mod:`springleg.anchor.oneleg`): ``OneLegSettings`` (foot mass,
contact, time step, hip drive), ``build_oneleg`` (the MJCF), ``simulate_oneleg`` (strides
in MuJoCo, an ``OneLegResult``), ``compare_strides`` (against the template's strides, an
``OneLegComparison``), ``convergence`` (the difference as one setting goes to its limit, a
``Convergence``; its standard sweeps ``default_sweep``, the order by ``fit_order``).

The PRBM C-leg's statics (:mod:`springleg.anchor.statics`): ``prbm_statics`` (MuJoCo's
force against deflection, a ``PRBMStatics``), ``exact_force`` (the mechanism's equilibrium
in closed form), ``statics_stiffness`` (the slider curve of ``springleg leg-stiffness``).
"""

from springleg.anchor.oneleg import (
    Convergence,
    OneLegComparison,
    OneLegResult,
    OneLegSettings,
    build_oneleg,
    compare_strides,
    convergence,
    default_sweep,
    fit_order,
    simulate_oneleg,
)
from springleg.anchor.statics import PRBMStatics, exact_force, prbm_statics, statics_stiffness

__all__ = [
    "Convergence",
    "OneLegComparison",
    "OneLegResult",
    "OneLegSettings",
    "PRBMStatics",
    "build_oneleg",
    "compare_strides",
    "convergence",
    "default_sweep",
    "exact_force",
    "fit_order",
    "prbm_statics",
    "simulate_oneleg",
    "statics_stiffness",
]
