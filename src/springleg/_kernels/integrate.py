"""One stance, integrated until a guard fires: family- and method-agnostic.

The pieces, each its own function: ``step_size`` (the controller's proposal cut at the leg
law's breaks, the stance time limit and, where the flow jumps, short of the jump),
``try_step`` (a step and its acceptance), ``first_event`` (the guards' crossings inside an
accepted step and the earliest located root), ``stance_end`` (what a fired guard means) and
``integrate_stance``, which sequences them and keeps the per-stance statistics (accepted and
rejected steps, event-locator iterations).
"""

from __future__ import annotations

import math

import numpy as np

from springleg._kernels import control, families, methods, work
from springleg._kernels._jit import njit
from springleg._kernels.events import crossing_fraction, hermite_max, hermite_root
from springleg._kernels.layout import (
    AT_LIMIT_FAIL,
    END_NOT_LOADED,
    END_SWEEP_LIMIT,
    G_GROUND,
    G_LIFTOFF,
    G_SWEEP,
    N_GUARDS,
    OUT_CHATTER,
    OUT_FELL,
    OUT_NO_LIFTOFF,
    OUT_OVER_ROTATED,
    OUT_OVERLOADED,
    OUT_SOLVER_FAILURE,
    OUT_STRIDE_LIMIT,
    P_AT_LIMIT,
    P_NATURAL_PERIOD,
    PHASE_STANCE,
    S_ATOL,
    S_EVENT_TOL,
    S_FIXED_STEP,
    S_MAX_EVENT_ITER,
    S_MAX_STANCE_TIME,
    S_MAX_STEP,
    S_MAX_STEPS,
    S_RTOL,
    S_STEPS_PER_PERIOD,
)
from springleg._kernels.records import dense_row

TINY = 1e-300  # a guard at zero that is falling counts as just below it


@njit(inline=True)
def largest_step(P, S):
    """The stance's largest step (s): the settings' ``max_step``, else the model's natural
    period over the method's share."""
    cap = S[S_MAX_STEP]
    if cap > 0.0:
        return cap
    return P[P_NATURAL_PERIOD] / S[S_STEPS_PER_PERIOD]


@njit(inline=True)
def step_size(family, law, P, S, phi_td, t, h, t_kink, jumps, cap):
    """The step to try from t, at most ``cap`` (:func:`largest_step`): (size, whether it
    stops short of a jump of the flow at the kink, whether it reaches the stance time
    limit)."""
    fixed = S[S_FIXED_STEP]
    hh = fixed if fixed > 0.0 else min(h, cap)
    to_kink = False
    t_break = families.next_break(family, law, P, phi_td, t, t_kink)
    if t < t_break < t + hh:
        hh = t_break - t  # no step straddles a kink of the leg law
        if jumps and t_break == t_kink:
            # the flow jumps there: this step's stages stay short of it
            while t + hh >= t_kink:
                hh = np.nextafter(hh, 0.0)
            to_kink = True
    last = False
    t_max = S[S_MAX_STANCE_TIME]
    if t + hh >= t_max:
        hh = t_max - t
        last = True
        to_kink = False  # the limit comes first: no jump
    return hh, to_kink, last


@njit(inline=True)
def try_step(method, family, law, P, T, S, phi_td, t, W, hh, n_err, ctl):
    """One step of size hh from W[Y] into W[YN]: (accepted, the step to go on with, failed).
    The stance runs on its own clock (t from touchdown), so the smallest step is measured
    against it, not against the run's time."""
    methods.step(method, family, law, P, T, phi_td, t, W, hh, work.YN, work.FN)
    finite = True
    for j in range(W.shape[1]):
        if not math.isfinite(W[work.YN, j]):
            finite = False
    if S[S_FIXED_STEP] > 0.0:
        return finite, hh, not finite
    if finite:
        err = methods.error(method, W, n_err, S[S_RTOL], S[S_ATOL], hh)
    else:
        err = 1e10
    if err > 1.0:
        h = control.after_rejected(ctl, hh, err)
        return False, h, h < control.MIN_STEP * max(1.0, t)
    return True, control.after_accepted(ctl, hh, err), False


@njit(inline=True)
def first_event(method, family, law, P, T, S, phi_td, t, W, hh):
    """The earliest guard crossing inside the accepted step of size hh (the guards at its
    ends in rows GUARD0, RATE0, GUARD1, RATE1 of W): (guard index or -1, its sub-step,
    locator iterations)."""
    best = math.inf
    which = -1
    iters = 0
    prepared = False
    tol = S[S_EVENT_TOL] * max(t + hh, 1.0)  # stance time: the stance's own clock
    max_iter = int(S[S_MAX_EVENT_ITER])
    for i in range(N_GUARDS):
        g0 = W[work.GUARD0, i]
        d0 = W[work.RATE0, i]
        g1 = W[work.GUARD1, i]
        d1 = W[work.RATE1, i]
        s = crossing_fraction(g0, d0, g1, d1, hh)
        if s > 0.0:
            if not prepared:
                methods.prepare_dense(method, family, law, P, T, phi_td, t, W, hh)
                prepared = True
            guess = hermite_root(g0, d0, g1, d1, hh, s) * hh
            he, k = methods.locate(
                method, family, law, P, T, phi_td, t, W, i, g0, s * hh, guess,
                tol, max_iter, hh,
            )  # fmt: skip
            iters += k
            if he >= 0.0 and he < best:
                best = he
                which = i
    return which, best, iters


@njit(inline=True)
def stance_end(family, law, P, which):
    """(outcome, END_* code) of a fired guard; (-1, -1) for none."""
    if which == G_LIFTOFF:
        return OUT_STRIDE_LIMIT, families.liftoff_end(family, law, P)
    if which == G_GROUND:
        return OUT_FELL, -1
    if which == G_SWEEP:
        if int(P[P_AT_LIMIT]) == AT_LIMIT_FAIL:
            return OUT_OVER_ROTATED, -1
        return OUT_STRIDE_LIMIT, END_SWEEP_LIMIT
    return -1, -1


@njit(borrows=True)
def integrate_stance(method, family, law, P, T, S, phi_td, t_abs0, foot0, W, h, dense, nd, stats):
    """Integrate one stance from the state in ``W[Y]`` until a guard fires.

    Returns (status, end_event, t, h, max_compression, nd): ``status`` is OUT_STRIDE_LIMIT
    when stance ended normally (``end_event`` says how), or the failure outcome.  The final
    stance state is left in ``W[Y]``; ``stats`` gets (accepted, rejected, event iterations).
    """
    Y = work.Y
    F = work.F
    YN = work.YN
    FN = work.FN
    G0 = work.GUARD0
    D0 = work.RATE0
    n = W.shape[1]
    n_err = families.n_dynamic(family, law)
    ctl = methods.controller(method)
    max_steps = int(S[S_MAX_STEPS])
    cap = largest_step(P, S)
    t = 0.0
    stats[0] = 0
    stats[1] = 0
    stats[2] = 0
    attempts = 0
    maxcomp = 0.0
    t_kink = families.kink_time(family, law, P, phi_td)
    jumps = families.jumps_at_kink(family, law, P)
    families.flow(family, law, P, T, phi_td, t, W, Y, F)
    families.guards(family, law, P, T, phi_td, t, W, Y, F, G0, D0)
    if W[G0, G_LIFTOFF] >= 0.0 and W[D0, G_LIFTOFF] > 0.0:
        return OUT_STRIDE_LIMIT, END_NOT_LOADED, t, h, maxcomp, nd
    if W[G0, G_LIFTOFF] >= 0.0:
        # the liftoff guard starts at zero (rest length) and falls: armed from the start, so
        # that a stance ending inside its first step is found (a guard must start below zero)
        W[G0, G_LIFTOFF] = -TINY
    c0, dc0, _ = families.compression(family, law, P, T, phi_td, t, W, Y)
    while True:
        attempts += 1
        if attempts > max_steps:
            return OUT_CHATTER, -1, t, h, maxcomp, nd
        hh, to_kink, last = step_size(family, law, P, S, phi_td, t, h, t_kink, jumps, cap)
        ok, h, failed = try_step(method, family, law, P, T, S, phi_td, t, W, hh, n_err, ctl)
        if failed:
            return OUT_SOLVER_FAILURE, -1, t, h, maxcomp, nd
        if not ok:
            stats[1] += 1
            continue
        families.guards(family, law, P, T, phi_td, t + hh, W, YN, FN, work.GUARD1, work.RATE1)
        which, he, iters = first_event(method, family, law, P, T, S, phi_td, t, W, hh)
        stats[2] += iters
        if which >= 0:
            methods.advance_to(method, family, law, P, T, phi_td, t, W, he, hh)
            hh = he
        c1, dc1, inside = families.compression(family, law, P, T, phi_td, t + hh, W, YN)
        if not inside:
            return OUT_OVERLOADED, -1, t, h, maxcomp, nd
        # the deepest compression: the cubic through the step's ends, values and rates
        maxcomp = max(maxcomp, hermite_max(c0, dc0, c1, dc1, hh))
        c0 = c1
        dc0 = dc1
        t += hh
        for j in range(n):
            W[Y, j] = W[YN, j]
            W[F, j] = W[FN, j]
        for j in range(N_GUARDS):
            W[G0, j] = W[work.GUARD1, j]
            W[D0, j] = W[work.RATE1, j]
        stats[0] += 1
        if to_kink and which < 0:
            # past the kink from here: the state's jump, and the flow's new piece
            t = np.nextafter(t_kink, math.inf)
            families.at_kink(family, law, P, T, phi_td, t, W[Y])
            families.flow(family, law, P, T, phi_td, t, W, Y, F)
            families.guards(family, law, P, T, phi_td, t, W, Y, F, G0, D0)
            c0, dc0, _ = families.compression(family, law, P, T, phi_td, t, W, Y)
        if dense.shape[0] > 0:
            xg, yg, vxg, vyg, foot = families.to_ground(family, law, P, T, phi_td, t, W[Y], foot0)
            nd = dense_row(dense, nd, t_abs0 + t, xg, yg, vxg, vyg, PHASE_STANCE, foot)
        status, end = stance_end(family, law, P, which)
        if status >= 0:
            return status, end, t, h, maxcomp, nd
        if last:
            return OUT_NO_LIFTOFF, -1, t, h, maxcomp, nd
