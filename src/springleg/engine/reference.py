"""Reference simulator: the hybrid-model protocol integrated with scipy's ``solve_ivp``.

Independent of the compiled path in everything but the equations: the model's phases are
the compiled engine's own kernels (``springleg._kernels.families``, through the model's
protocol methods), while the integrator, the event location (scipy's), the flight
(integrated, not closed form) and the stride logic are separate code.  It is slow; it exists
to test the compiled engine's solver against, for every model family and leg law.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.integrate import solve_ivp

from springleg.engine.initial import InitialState
from springleg.engine.outcomes import Outcome
from springleg.models.base import flight_flow


@dataclass(frozen=True)
class ReferenceResult:
    """What the independent scipy path returns: the outcome and the stride records.

    Parameters
    ----------
    outcome : Outcome
        How the run ended.
    strides : tuple of dict
        One dict per completed stride, keyed as the columns of ``StrideTable``.
    """

    outcome: Outcome
    strides: tuple[dict, ...]


def _event(fn, direction: float):
    def ev(t, z):
        return fn(t, z)

    ev.terminal = True
    ev.direction = direction
    return ev


def armed_event(fn, state_slice=slice(None)):
    """A terminal event on ``fn`` rising through zero, armed only once ``fn`` was < 0.

    This gives scipy's events the engine's rule: a guard that is zero at the start of a phase
    (or stays zero) does not fire.
    """
    armed = [False]

    def ev(t, z):
        g = fn(t, z[state_slice])
        if g < 0.0:
            armed[0] = True
        return g if armed[0] else -1.0

    ev.terminal = True
    ev.direction = 1.0
    return ev


def solve_piecewise(fun, t0, t1, y0, events, breaks, **opts):
    """solve_ivp over [t0, t1] restarted at each time in ``breaks`` (kinks of the flow), so
    that no step straddles one; stops at the first terminal event."""
    cuts = [t0] + sorted(b for b in breaks if t0 < b < t1) + [t1]
    y = np.asarray(y0, dtype=float)
    for a, b in zip(cuts[:-1], cuts[1:], strict=True):
        sol = solve_ivp(fun, (a, b), y, events=events, **opts)
        if any(te.size for te in sol.t_events) or sol.status != 0:
            return sol
        y = sol.y[:, -1]
    return sol


def _stance(model, ctx, t0, z0, max_time, opts):
    """One stance, segment by segment: the flow restarts at each of the model's breaks with
    the state and context ``stance_segment`` gives (a rolling leg reaching its toe)."""
    t1 = t0 + max_time
    z = np.asarray(z0, dtype=float)
    a = t0
    while True:
        guards = model.stance_guards(ctx)
        events = [armed_event(gd.function) for gd in guards]
        breaks = sorted(b for b in model.stance_breaks(ctx) if a < b < t1)
        b = breaks[0] if breaks else t1
        sol = solve_piecewise(
            lambda tt, zz, ctx=ctx: model.stance_flow(tt, zz, ctx),
            a,
            b,
            z,
            events,
            breaks[1:],
            **opts,
        )
        if any(te.size for te in sol.t_events) or sol.status != 0 or b == t1:
            return sol, ctx, guards
        z, ctx = model.stance_segment(b, sol.y[:, -1], ctx)
        a = b


def _flight(model, t0, z0, event_fn, direction, opts):
    ev = _event(event_fn, direction)
    sol = solve_ivp(
        lambda t, z: flight_flow(model.gravity, z), (t0, t0 + 100.0), z0, events=ev, **opts
    )
    if sol.t_events[0].size == 0:
        return None, None
    return float(sol.t_events[0][0]), np.asarray(sol.y_events[0][0], dtype=float)


def _low_apex_angle(model, height: float) -> float:
    lo, hi = model.leg.touchdown_angle, 0.5 * math.pi
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if model._rest_length(-mid) * math.cos(mid) > height:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


def simulate_reference(
    model,
    initial: InitialState,
    strides: int,
    *,
    method: str = "DOP853",
    rtol: float = 1e-12,
    atol: float = 1e-12,
    max_stance_time: float = 10.0,
) -> ReferenceResult:
    """Simulate with ``solve_ivp``; returns the outcome and a dict per completed stride.

    The same right-hand sides and guards as the compiled engine (the family's kernels),
    integrated by scipy: the independent check of :func:`springleg.simulate`.

    Parameters
    ----------
    model : ConservativeSLIP or ClockDrivenSLIP
        The model.
    initial : InitialState
        Where the run starts.
    strides : int
        Strides to run (>= 1).
    method : str
        The ``solve_ivp`` method (default ``"DOP853"``).
    rtol, atol : float
        Its relative and absolute tolerances (default 1e-12).
    max_stance_time : float
        Longest stance (s) before the run ends as ``no_liftoff``.

    Returns
    -------
    ReferenceResult
    """
    opts = {"method": method, "rtol": rtol, "atol": atol}
    y_td = model.touchdown_height
    t, x = initial.t, initial.x
    if initial.section == "apex":
        state = np.array([x, initial.height, initial.speed, 0.0])
        at_apex = True
    else:
        state = np.array([x, y_td, initial.speed, initial.vertical_speed])
        at_apex = False
    records: list[dict] = []
    for _ in range(strides):
        rec: dict = {"start_time": t}
        angle = model.leg.touchdown_angle
        if at_apex:
            if state[1] <= y_td:
                if model.rules.low_apex == "fail":
                    return ReferenceResult(Outcome.NO_TOUCHDOWN, tuple(records))
                angle = _low_apex_angle(model, state[1])
                t_td, z_td = t, state.copy()
            else:
                t_td, z_td = _flight(model, t, state, lambda t_, z: z[1] - y_td, -1.0, opts)
        else:
            t_td, z_td = t, state.copy()
        rec.update(touchdown_time=t_td, touchdown_vy=z_td[3], touchdown_leg_angle=-angle)
        rec["energy_before_touchdown"] = model.energy(*z_td)
        zs, ctx = model.touchdown(t_td, z_td, angle)
        rec["energy_after_touchdown"] = model.energy(*model.liftoff(t_td, zs, ctx))
        sol, ctx, guards = _stance(model, ctx, t_td, zs, max_stance_time, opts)
        fired = [(float(te[0]), i) for i, te in enumerate(sol.t_events) if te.size]
        if not fired:
            return ReferenceResult(Outcome.NO_LIFTOFF, tuple(records))
        t_lo, which = min(fired)
        z_lo = np.asarray(sol.y_events[which][0], dtype=float)
        name = guards[which].name
        if name == "ground":
            return ReferenceResult(Outcome.FELL, tuple(records))
        if name == "sweep" and model.rules.at_sweep_limit == "fail":
            return ReferenceResult(Outcome.OVER_ROTATED, tuple(records))
        lo = model.liftoff(t_lo, z_lo, ctx)
        r, _, phi = model.polar(t_lo, z_lo, ctx)
        rec.update(
            liftoff_time=t_lo,
            liftoff_x=lo[0],
            liftoff_y=lo[1],
            liftoff_vx=lo[2],
            liftoff_vy=lo[3],
            liftoff_leg_angle=phi,
            liftoff_energy=model.energy(*lo),
            liftoff_event={"liftoff": model.liftoff_rule, "sweep": "sweep-limit"}[name],
        )
        rec.update(model.stance_records(t_lo, z_lo, ctx))
        if not lo[3] > 0.0:
            return ReferenceResult(Outcome.NO_FLIGHT, tuple(records))
        if lo[2] < 0.0:
            return ReferenceResult(Outcome.BACKWARDS, tuple(records))
        t_ap, z_ap = _flight(model, t_lo, lo, lambda t_, z: z[3], -1.0, opts)
        rec.update(
            apex_time=t_ap,
            apex_x=z_ap[0],
            apex_height=z_ap[1],
            apex_speed=z_ap[2],
            energy=model.energy(z_ap[0], z_ap[1], z_ap[2], 0.0),
            stance_time=t_lo - t_td,
            flight_time=(t_td - t) + (t_ap - t_lo),
        )
        if not all(math.isfinite(x) for x in rec.values() if isinstance(x, float)):
            # the engine's rule: an overflow ends the run, it is never recorded
            return ReferenceResult(Outcome.NON_FINITE, tuple(records))
        records.append(rec)
        t, state, at_apex = t_ap, np.array([z_ap[0], z_ap[1], z_ap[2], 0.0]), True
    return ReferenceResult(Outcome.STRIDE_LIMIT, tuple(records))
