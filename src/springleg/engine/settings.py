"""Numerical settings of the engine: arguments, never constants inside a model."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from springleg import _validate as v
from springleg._kernels import layout as L
from springleg.errors import SpringlegError


@dataclass(frozen=True, kw_only=True)
class SolverSettings:
    """Tolerances and limits of the hybrid engine.

    Parameters
    ----------
    rtol, atol : float
        Relative and absolute error tolerances of the adaptive Dormand-Prince 5(4) stance
        integrator (flight is closed form).
    max_step : float or None
        Largest stance step (s). None: 1/20 of the leg's natural period 2 pi sqrt(M/k).
    fixed_step : float or None
        If set, stance uses this fixed step (s) and no error control (for order studies).
    event_tol : float
        Events are located to ``event_tol * max(|t|, 1 s)`` in time.
    max_steps_per_stride : int
        Integration step attempts allowed in one stance before the outcome ``chatter``.
    max_stance_time : float
        A stance longer than this (s) ends the run with ``no_liftoff``.
    sample_dt : float
        Flight sampling interval of dense output (s); stance is sampled at every step.
    max_event_iterations : int
        Root-finding iterations allowed per event.
    """

    rtol: float = 1e-10
    atol: float = 1e-12
    max_step: float | None = None
    fixed_step: float | None = None
    event_tol: float = 1e-12
    max_steps_per_stride: int = 100_000
    max_stance_time: float = 10.0
    sample_dt: float = 1e-3
    max_event_iterations: int = 100

    def __post_init__(self) -> None:
        for name in ("rtol", "atol", "event_tol", "max_stance_time", "sample_dt"):
            v.positive(name, getattr(self, name))
        if self.rtol < 1e-14:
            raise SpringlegError(f"rtol must be >= 1e-14 (float64 limit), got {v.short(self.rtol)}")
        for name in ("max_step", "fixed_step"):
            if getattr(self, name) is not None:
                v.positive(name, getattr(self, name), "s")
        for name in ("max_steps_per_stride", "max_event_iterations"):
            v.whole(name, getattr(self, name))

    def pack(self, mass: float, stiffness: float) -> np.ndarray:
        """The settings vector of the kernels, for a body of ``mass`` on a leg of ``stiffness``.

        Raises ``SpringlegError`` if the leg's natural period 2 pi sqrt(M/k), which sets the
        default step, is not a finite number > 0 (inputs that overflow or underflow it).
        """
        S = np.zeros(L.N_S)
        S[L.S_RTOL] = self.rtol
        S[L.S_ATOL] = self.atol
        k = v.derived("the leg stiffness", stiffness, "the leg's parameters")
        natural = 2.0 * math.pi * math.sqrt(float(mass) / k)
        if self.max_step is None:
            v.derived("the natural period 2 pi sqrt(M/k)", natural, "mass and the leg stiffness")
        S[L.S_MAX_STEP] = self.max_step if self.max_step is not None else natural / 20.0
        S[L.S_FIXED_STEP] = self.fixed_step if self.fixed_step is not None else 0.0
        S[L.S_EVENT_TOL] = self.event_tol
        S[L.S_MAX_STEPS] = self.max_steps_per_stride
        S[L.S_MAX_STANCE_TIME] = self.max_stance_time
        S[L.S_SAMPLE_DT] = self.sample_dt
        S[L.S_MAX_EVENT_ITER] = self.max_event_iterations
        return S
