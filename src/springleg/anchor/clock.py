"""The Buehler clock: the hip angle of a RHex-type leg as a function of time.

Reference: Saranli, Buehler and Koditschek, "RHex: a simple and highly mobile hexapod robot",
Int. J. Robotics Research 20(7), 2001, sec. 4 (the clock that drives each tripod).  Within a
period T the hip turns slowly through the sweep 2 phi_s (the stance sweep, a fraction ``duty``
of the period) and fast through the rest of the circle (recirculation), always forwards::

    tau = ((t - t_start) / T + phase) mod 1
    theta = offset - phi_s + 2 phi_s tau / D                          tau <  D  (slow)
    theta = offset + phi_s + (2 pi - 2 phi_s) (tau - D) / (1 - D)      tau >= D  (fast)

plus 2 pi per completed period (the angle is unwrapped, so the servo always turns forwards).
The slow rate is 2 phi_s / (D T), the study's sweep rate C1 when T = 2 phi_s / (C1 D).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from springleg import _validate as v
from springleg.errors import SpringlegError


@dataclass(frozen=True, kw_only=True)
class BuehlerClock:
    """The clock of one tripod.

    Parameters
    ----------
    period : float
        T (s).
    duty : float
        D, the slow sweep's share of the period, in (0, 1).
    sweep : float
        phi_s, half the angle swept slowly (rad), in (0, pi).
    offset : float
        Hip angle at the middle of the slow sweep (rad).
    phase : float
        Phase at ``t = t_start`` (fraction of a period): 0 starts the slow sweep.
    t_start : float
        The time at which the phase is ``phase`` (s).
    """

    period: float
    duty: float
    sweep: float
    offset: float = 0.0
    phase: float = 0.0
    t_start: float = 0.0

    def __post_init__(self) -> None:
        v.positive("period", self.period, "s")
        d = v.finite("duty", self.duty)
        if not 0.0 < d < 1.0:
            raise SpringlegError(f"duty must lie in (0, 1), got {v.short(d)}")
        s = v.finite("sweep", self.sweep)
        if not 0.0 < s < math.pi:
            raise SpringlegError(f"sweep must lie in (0, pi) rad, got {v.short(s)}")
        v.finite("offset", self.offset)
        v.finite("phase", self.phase)
        v.finite("t_start", self.t_start)

    @property
    def slow_rate(self) -> float:
        """Hip rate in the slow sweep, 2 phi_s / (D T) (rad/s)."""
        return 2.0 * self.sweep / (self.duty * self.period)

    @property
    def fast_rate(self) -> float:
        """Hip rate in recirculation, (2 pi - 2 phi_s) / ((1 - D) T) (rad/s)."""
        return (2.0 * math.pi - 2.0 * self.sweep) / ((1.0 - self.duty) * self.period)

    def _split(self, t):
        u = (np.asarray(t, dtype=float) - self.t_start) / self.period + self.phase
        turns = np.floor(u)
        return turns, u - turns

    def angle(self, t):
        """Hip angle theta(t) (rad, unwrapped), for a float or an array of times (s)."""
        turns, tau = self._split(t)
        d, s = self.duty, self.sweep
        slow = -s + 2.0 * s * tau / d
        fast = s + (2.0 * math.pi - 2.0 * s) * (tau - d) / (1.0 - d)
        out = self.offset + np.where(tau < d, slow, fast) + 2.0 * math.pi * turns
        return float(out) if np.ndim(out) == 0 else out

    def rate(self, t):
        """Hip rate theta'(t) (rad/s)."""
        _, tau = self._split(t)
        out = np.where(tau < self.duty, self.slow_rate, self.fast_rate)
        return float(out) if np.ndim(out) == 0 else out

    def angle_at(self, t: float) -> float:
        """:meth:`angle` at one time, in plain floats (the run's hot path)."""
        u = (t - self.t_start) / self.period + self.phase
        turns = math.floor(u)
        tau = u - turns
        d, s = self.duty, self.sweep
        if tau < d:
            a = -s + 2.0 * s * tau / d
        else:
            a = s + (2.0 * math.pi - 2.0 * s) * (tau - d) / (1.0 - d)
        return self.offset + a + 2.0 * math.pi * turns

    def rate_and_next(self, t: float) -> tuple[float, float]:
        """(theta'(t), the time of the next switch between the slow and the fast sweep)."""
        u = (t - self.t_start) / self.period + self.phase
        tau = u - math.floor(u)
        if tau < self.duty:
            return self.slow_rate, t + (self.duty - tau) * self.period
        return self.fast_rate, t + (1.0 - tau) * self.period

    def in_stance_sweep(self, t):
        """True where the clock is in its slow sweep."""
        _, tau = self._split(t)
        out = tau < self.duty
        return bool(out) if np.ndim(out) == 0 else out
