"""Numerical settings of the engine: arguments, never constants inside a model."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from springleg import _validate as v
from springleg._kernels import layout as L
from springleg.errors import SpringlegError

METHODS = {"auto": None, "dp5": L.METHOD_DP5, "dop853": L.METHOD_DOP853}
DOP853_BELOW = 1e-6  # "auto": DOP853 for rtol below this, DP5 at and above
# the default largest step: the natural period over this many steps, per method
STEPS_PER_PERIOD = {L.METHOD_DP5: 20.0, L.METHOD_DOP853: 6.0}


@dataclass(frozen=True, kw_only=True)
class SolverSettings:
    """Tolerances and limits of the hybrid engine.

    Parameters
    ----------
    rtol, atol : float
        Relative and absolute error tolerances of the adaptive stance integrator (flight is
        closed form).  The default rtol = 1e-11 keeps the conservative
        model's energy within 1e-9 relative over 200 strides (docs/engine.md; 1e-10 drifted
        3.4e-9 for the human-scale runner and 5.9e-9 for Edubot's conservative gait).
    method : {"auto", "dp5", "dop853"}
        The stance integrator: Dormand-Prince 5(4) (``"dp5"``) or 8(5,3) (``"dop853"``,
        events located on its 7th-order dense output).  ``"auto"`` (default) picks by
        tolerance: DOP853 for rtol below ``DOP853_BELOW`` (1e-6), where its higher order
        takes fewer, longer steps; DP5 above.  ``resolved_method`` says which.
    max_step : float or None
        Largest stance step (s). None: the leg's natural period 2 pi sqrt(M/k) divided by
        ``STEPS_PER_PERIOD`` of the method (20 for DP5, 6 for DOP853).
    fixed_step : float or None
        If set, stance uses this fixed step (s) and no error control (for order studies).
    event_tol : float
        Events are located to ``event_tol * max(tau, 1 s)`` in time, tau the time since
        touchdown (each stance runs on its own clock).
    max_steps_per_stride : int
        Integration step attempts allowed in one stance before the outcome ``chatter``.
    max_stance_time : float
        A stance longer than this (s) ends the run with ``no_liftoff``.
    sample_dt : float
        Flight sampling interval of dense output (s); stance is sampled at every step.
    max_event_iterations : int
        Root-finding iterations allowed per event.
    """

    rtol: float = 1e-11
    atol: float = 1e-12
    method: str = "auto"
    max_step: float | None = None
    fixed_step: float | None = None
    event_tol: float = 1e-12
    max_steps_per_stride: int = 100_000
    max_stance_time: float = 10.0
    sample_dt: float = 1e-3
    max_event_iterations: int = 100

    def __post_init__(self) -> None:
        v.choice("method", self.method, METHODS)
        for name in ("rtol", "atol", "event_tol", "max_stance_time", "sample_dt"):
            v.positive(name, getattr(self, name))
        if self.rtol < 1e-14:
            raise SpringlegError(f"rtol must be >= 1e-14 (float64 limit), got {v.short(self.rtol)}")
        for name in ("max_step", "fixed_step"):
            if getattr(self, name) is not None:
                v.positive(name, getattr(self, name), "s")
        for name in ("max_steps_per_stride", "max_event_iterations"):
            v.whole(name, getattr(self, name))

    @property
    def resolved_method(self) -> str:
        """The integrator these settings run: ``"dp5"`` or ``"dop853"``."""
        if self.method != "auto":
            return self.method
        return "dop853" if self.rtol < DOP853_BELOW else "dp5"

    def pack(self) -> np.ndarray:
        """The settings vector of the kernels (layout in ``_kernels.layout``).

        It holds the settings only, whatever the model: the default largest step, the
        model's natural period (``P_NATURAL_PERIOD``, validated with the model) over
        ``STEPS_PER_PERIOD``, is formed in the kernel, so that the models of one leg law share
        a compiled call however their mass and stiffness vary.
        """
        S = np.zeros(L.N_S)
        S[L.S_RTOL] = self.rtol
        S[L.S_ATOL] = self.atol
        method = METHODS[self.resolved_method]
        assert method is not None  # resolved_method is never "auto"
        S[L.S_METHOD] = method
        S[L.S_MAX_STEP] = self.max_step if self.max_step is not None else 0.0
        S[L.S_STEPS_PER_PERIOD] = STEPS_PER_PERIOD[method]
        S[L.S_FIXED_STEP] = self.fixed_step if self.fixed_step is not None else 0.0
        S[L.S_EVENT_TOL] = self.event_tol
        S[L.S_MAX_STEPS] = self.max_steps_per_stride
        S[L.S_MAX_STANCE_TIME] = self.max_stance_time
        S[L.S_SAMPLE_DT] = self.sample_dt
        S[L.S_MAX_EVENT_ITER] = self.max_event_iterations
        return S
