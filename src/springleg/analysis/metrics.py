"""Metrics of a periodic gait: speed, height, timing, energetics, stability.

| name | meaning | unit |
|---|---|---|
| ``mean_speed`` | mean forward speed over the stride: stride length / stride time | m/s |
| ``apex_speed`` | horizontal speed at the apex | m/s |
| ``max_height`` | apex (largest) hip height of the gait | m |
| ``stance_time``, ``flight_time``, ``stride_time`` | | s |
| ``duty_factor`` | stance time / stride time of the virtual leg (one tripod) | 1 |
| ``stride_length`` | forward travel per stride | m |
| ``motor_work`` | net work of the hip motor per stride: touchdown impulse plus stance work | J |
| ``law_work`` | work put in by the leg's rest-length and stiffness laws (see below) | J |
| ``actuator_work`` | motor_work + law_work | J |
| ``damper_loss`` | energy dissipated by the damper per stride | J |
| ``cost_of_transport`` | actuator_work / (M g stride_length): 0 for the conservative model | 1 |
| ``multipliers``, ``spectral_radius``, ``stable`` | from the fixed point | 1 |
| ``stability_margin`` | 1 - spectral radius | 1 |

``law_work`` is the spring's work on the body plus the spring energy lost at liftoff: the leg's
geometry changes because the hip turns it, so this work too comes from the hip; it is 0 for
constant laws.  On a periodic gait the body's energy returns to its value, so actuator_work equals
damper_loss + spring_energy_lost - slide_work (tested).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from springleg.analysis.fixedpoints import FixedPoint, multiplier_pairs
from springleg.analysis.returnmap import analysis_settings
from springleg.engine.initial import InitialState
from springleg.engine.simulate import simulate
from springleg.errors import SpringlegError


@dataclass(frozen=True)
class GaitMetrics:
    """Metrics of one stride of a gait (the table in :mod:`springleg.analysis.metrics`).

    Parameters
    ----------
    mean_speed : float
        Stride length over stride time (m/s).
    apex_speed : float
        Horizontal speed at the apex (m/s).
    max_height : float
        Apex hip height (m).
    stance_time, flight_time, stride_time : float
        Durations (s).
    duty_factor : float
        Stance time over stride time (1).
    stride_length : float
        Forward travel per stride (m).
    motor_work : float
        Net work of the hip motor per stride, touchdown impulse included (J).
    law_work : float
        Work of the leg's rest-length and stiffness laws (J).
    actuator_work : float
        ``motor_work + law_work`` (J).
    damper_loss : float
        Energy the damper dissipates per stride (J).
    cost_of_transport : float
        actuator_work / (M g stride_length) (1).
    multipliers : tuple of complex
        The gait's multipliers (1).
    spectral_radius : float
        The largest |multiplier| (1).
    stable : bool
        All multipliers inside the unit circle.
    """

    mean_speed: float
    apex_speed: float
    max_height: float
    stance_time: float
    flight_time: float
    stride_time: float
    duty_factor: float
    stride_length: float
    motor_work: float
    law_work: float
    actuator_work: float
    damper_loss: float
    cost_of_transport: float
    multipliers: tuple[complex, ...]
    spectral_radius: float
    stable: bool

    @property
    def stability_margin(self) -> float:
        return 1.0 - self.spectral_radius

    def to_dict(self) -> dict:
        out = {k: getattr(self, k) for k in self.__dataclass_fields__ if k != "multipliers"}
        out["multipliers"] = multiplier_pairs(self.multipliers)
        out["stability_margin"] = self.stability_margin
        out["stable"] = bool(self.stable)
        return out


def stride_metrics(model, result, multipliers=(), spectral_radius=float("nan"), stable=False):
    """Metrics of the last stride of a simulation result.

    Parameters
    ----------
    model : ConservativeSLIP or ClockDrivenSLIP
        The model the result ran (its mass and gravity give the cost of transport).
    result : SimulationResult
        A run with at least one completed stride.
    multipliers : sequence of complex
        The gait's multipliers, when the stride is a periodic gait's.
    spectral_radius : float
        Their largest modulus (NaN when not known).
    stable : bool
        Whether the gait is stable.

    Returns
    -------
    GaitMetrics

    Raises
    ------
    SpringlegError
        The result has no completed stride.
    """
    s = result.strides
    if result.n_strides == 0:
        raise SpringlegError("no completed stride to measure")
    i = result.n_strides - 1
    t0 = s["start_time"][i]
    x0 = s["apex_x"][i - 1] if i > 0 else result.initial.x
    stride_time = s["apex_time"][i] - t0
    length = s["apex_x"][i] - x0
    motor = float(s["motor_work"][i] + s["touchdown_work"][i])
    law = float(s["spring_work"][i] + s["spring_energy_lost"][i])
    actuator = motor + law
    return GaitMetrics(
        mean_speed=float(length / stride_time),
        apex_speed=float(s["apex_speed"][i]),
        max_height=float(s["apex_height"][i]),
        stance_time=float(s["stance_time"][i]),
        flight_time=float(s["flight_time"][i]),
        stride_time=float(stride_time),
        duty_factor=float(s["stance_time"][i] / stride_time),
        stride_length=float(length),
        motor_work=motor,
        law_work=law,
        actuator_work=actuator,
        damper_loss=float(s["damper_loss"][i]),
        cost_of_transport=(
            float(actuator / (model.mass * model.gravity * length)) if length > 0 else math.nan
        ),
        multipliers=tuple(multipliers),
        spectral_radius=float(spectral_radius),
        stable=bool(stable),
    )


def gait_metrics(model, fp: FixedPoint, settings=None) -> GaitMetrics:
    """Metrics of the periodic gait ``fp`` (one stride simulated from its apex, with
    ``settings``: by default the analyses' rtol = 1e-12, atol = 1e-14).

    Parameters
    ----------
    model : ConservativeSLIP or ClockDrivenSLIP
        The model whose gait ``fp`` is.
    fp : FixedPoint
        A converged fixed point.
    settings : SolverSettings, optional
        Engine settings of the stride.

    Returns
    -------
    GaitMetrics

    Raises
    ------
    SpringlegError
        ``fp`` did not converge.
    """
    if not fp.converged:
        raise SpringlegError(f"no periodic gait to measure: {fp.message}")
    res = simulate(
        model,
        InitialState(height=fp.apex_height, speed=fp.apex_speed),
        1,
        settings=analysis_settings() if settings is None else settings,
    )
    return stride_metrics(model, res, fp.multipliers, fp.spectral_radius, fp.stable)
