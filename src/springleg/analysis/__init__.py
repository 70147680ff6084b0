"""Analyses over the hybrid-model protocol: return maps, Jacobians, fixed points, continuation.

Public API (by module; importing a name imports only its module):

- ``returnmap``: ``ReturnMap``, ``SECTIONS``, ``analysis_settings``: the Poincare map.
- ``jacobian``: ``fd_jacobian``, ``saltation_jacobian``: its Jacobian, by finite
  differences or exactly.
- ``fixedpoints``: ``FixedPoint``, ``find_fixed_point``, ``find_fixed_points``,
  ``multiplier_pairs`` (the ``[re, im]`` form of multipliers in every file).
- ``continuation``: ``Branch``, ``continue_branch``: a branch of gaits along a parameter.
- ``parameters``: ``PARAMETERS``, ``with_parameter``: the names a sweep or branch takes.
- ``metrics``: ``GaitMetrics``, ``gait_metrics``, ``stride_metrics``.
- ``optimize``: ``OBJECTIVES``, ``Optimum``, ``optimise_gait``, ``optimise_gaits``.
- ``robustness``: ``StepTolerance``, ``step_tolerance``, ``basin_share``.
- ``identify``: ``ObservedStrides``, ``fit_template``, ``Identification``, ``FitSettings``,
  ``FitOutcome``, ``observed_multipliers``, ``ObservedMultipliers``: the template fitted to
  observed strides, and the multipliers of observed motion.
- ``legstiffness``: ``StiffnessFit``, ``fit_bending_stiffness``, ``stiffness_vs_deflection``,
  ``stiffness_vs_angle``: the C-leg's radial stiffness (Fig. 8).
"""

from springleg._exports import lazy_exports

_MODULES = {
    "returnmap": ("ReturnMap", "SECTIONS", "analysis_settings"),
    "jacobian": ("fd_jacobian", "saltation_jacobian"),
    "fixedpoints": ("FixedPoint", "find_fixed_point", "find_fixed_points", "multiplier_pairs"),
    "continuation": ("Branch", "continue_branch"),
    "parameters": ("PARAMETERS", "with_parameter"),
    "metrics": ("GaitMetrics", "gait_metrics", "stride_metrics"),
    "optimize": ("OBJECTIVES", "Optimum", "optimise_gait", "optimise_gaits"),
    "robustness": ("StepTolerance", "basin_share", "step_tolerance"),
    "identify": (
        "FitOutcome",
        "FitSettings",
        "Identification",
        "ObservedMultipliers",
        "ObservedStrides",
        "fit_template",
        "observed_multipliers",
    ),
    "legstiffness": (
        "StiffnessFit",
        "fit_bending_stiffness",
        "stiffness_vs_angle",
        "stiffness_vs_deflection",
    ),
}
_NAMES = {n: f"{__name__}.{m}" for m, names in _MODULES.items() for n in names}

__all__ = [
    "OBJECTIVES",
    "PARAMETERS",
    "SECTIONS",
    "Branch",
    "FitOutcome",
    "FitSettings",
    "FixedPoint",
    "GaitMetrics",
    "Identification",
    "ObservedMultipliers",
    "ObservedStrides",
    "Optimum",
    "ReturnMap",
    "StepTolerance",
    "StiffnessFit",
    "analysis_settings",
    "basin_share",
    "continue_branch",
    "fd_jacobian",
    "find_fixed_point",
    "find_fixed_points",
    "fit_bending_stiffness",
    "fit_template",
    "gait_metrics",
    "multiplier_pairs",
    "observed_multipliers",
    "optimise_gait",
    "optimise_gaits",
    "saltation_jacobian",
    "step_tolerance",
    "stiffness_vs_angle",
    "stiffness_vs_deflection",
    "stride_metrics",
    "with_parameter",
]

__getattr__, __dir__ = lazy_exports(__name__, _NAMES, globals())
