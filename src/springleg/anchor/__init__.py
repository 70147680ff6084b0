"""Springleg's models checked by MuJoCo (PyPI ``mujoco``, the ``anchor`` extra)."""

from springleg.anchor.oneleg import (
    Convergence,
    OneLegComparison,
    OneLegResult,
    OneLegSettings,
    build_oneleg,
    compare_strides,
    convergence,
    simulate_oneleg,
)

__all__ = [
    "Convergence",
    "OneLegComparison",
    "OneLegResult",
    "OneLegSettings",
    "build_oneleg",
    "compare_strides",
    "convergence",
    "simulate_oneleg",
]
