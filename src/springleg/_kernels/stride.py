"""Apex-to-apex strides: closed-form flight (eq. 1), integrated stance, exact events."""

from __future__ import annotations

import math

import numpy as np

from springleg._kernels._jit import literally, njit
from springleg._kernels.elastic import compression, contact_and_energy
from springleg._kernels.laws import angle_for_height, rest_length, spring_energy, touchdown_height
from springleg._kernels.layout import (
    AT_LIMIT_FAIL,
    D_FOOT_X,
    D_PHASE,
    D_T,
    D_VX,
    D_VY,
    D_X,
    D_Y,
    END_NOT_LOADED,
    END_REST_LENGTH,
    END_SWEEP_LIMIT,
    END_ZERO_FORCE,
    F_PHASE,
    F_STEP,
    F_T,
    F_VX,
    F_VY,
    F_X,
    F_Y,
    FAMILY_CLOCK,
    FAMILY_CONSERVATIVE,
    LAW_ELASTICA,
    LAW_PRBM,
    LAW_SPRING,
    LAW_SPRING_TOE,
    LIFTOFF_ZERO_FORCE,
    LOW_APEX_FAIL,
    N_REC,
    N_STANCE,
    OUT_BACKWARDS,
    OUT_CHATTER,
    OUT_FELL,
    OUT_NO_FLIGHT,
    OUT_NO_LIFTOFF,
    OUT_NO_TOUCHDOWN,
    OUT_NON_FINITE,
    OUT_OVER_ROTATED,
    OUT_OVERLOADED,
    OUT_SOLVER_FAILURE,
    OUT_STRIDE_LIMIT,
    P_AT_LIMIT,
    P_GRAVITY,
    P_GROUND_CLEARANCE,
    P_LIFTOFF_RULE,
    P_LOW_APEX,
    P_MASS,
    P_PHI_KNOT,
    P_PHI_START,
    P_PHI_STEP,
    P_RADIUS,
    P_ROLL_SPEED,
    P_STIFFNESS,
    P_SWEEP_RATE,
    P_TD_ANGLE,
    PHASE_FLIGHT,
    PHASE_STANCE,
    R_E_APEX,
    R_E_LO,
    R_E_TD_MINUS,
    R_E_TD_PLUS,
    R_END_EVENT,
    R_FOOT_X,
    R_MAX_COMPRESSION,
    R_PHI_LO,
    R_PHI_TD,
    R_R_LO,
    R_STEPS,
    R_T_APEX,
    R_T_LO,
    R_T_START,
    R_T_TD,
    R_U_LO,
    R_VX_APEX,
    R_VX_LO,
    R_VX_TD,
    R_VY_LO,
    R_VY_TD,
    R_W_DAMPER,
    R_W_MOTOR,
    R_W_SLIDE,
    R_W_SPRING,
    R_X_APEX,
    R_X_FOOT_LO,
    R_X_LO,
    R_X_TD,
    R_Y_APEX,
    R_Y_LO,
    R_Y_TD,
    S_ATOL,
    S_EVENT_TOL,
    S_FIXED_STEP,
    S_MAX_EVENT_ITER,
    S_MAX_STANCE_TIME,
    S_MAX_STEP,
    S_MAX_STEPS,
    S_RTOL,
    S_SAMPLE_DT,
    SECTION_APEX,
)
from springleg._kernels.rk import crossing_fraction, dp5_step, error_norm, hermite_root
from springleg._kernels.stance import (
    G_GROUND,
    G_LIFTOFF,
    G_SWEEP,
    N_GUARDS,
    guards,
    n_dynamic,
    polar,
    rhs,
    rolls,
    sweep,
    toe_impulse,
)

# rows of the work array
_Y, _F, _YN, _FN, _YE, _YT, _FT, _K0 = 0, 1, 2, 3, 4, 5, 6, 7
N_WORK = _K0 + 6


@njit
def to_ground(family, law, P, T, phi_td, t, y, foot0):
    """Body position and velocity in the ground frame from the stance state at time t, and
    the foot's (contact point's) place."""
    if law == LAW_ELASTICA:
        xc, _, _, _ = contact_and_energy(P, T, phi_td, t, y)
        return foot0 + y[0], y[1], y[2], y[3], foot0 + xc
    if family == FAMILY_CLOCK:
        phi, w, vf, travel = sweep(law, P, phi_td, t)
        foot = foot0 + travel
        s = math.sin(phi)
        c = math.cos(phi)
        r = y[0]
        rd = y[1]
        return foot + r * s, r * c, vf + rd * s + r * w * c, rd * c - r * w * s, foot
    vs = P[P_ROLL_SPEED]
    foot = foot0 + vs * t
    return foot + y[0], y[1], vs + y[2], y[3], foot


@njit
def _dense_row(dense, nd, t, x, yb, vx, vy, phase, foot):
    if nd < dense.shape[0]:
        row = dense[nd]
        row[D_T] = t
        row[D_X] = x
        row[D_Y] = yb
        row[D_VX] = vx
        row[D_VY] = vy
        row[D_PHASE] = phase
        row[D_FOOT_X] = foot
    return nd + 1


@njit
def _dense_flight(dense, nd, g, t0, x0, y0, vx, vy0, t1, dt):
    """Closed-form flight samples on [t0, t1) every dt (eq. 1)."""
    if dense.shape[0] == 0 or dt <= 0.0:
        return nd
    n = int(math.floor((t1 - t0) / dt))
    for j in range(n + 1):
        s = j * dt
        if t0 + s >= t1:
            break
        nd = _dense_row(
            dense,
            nd,
            t0 + s,
            x0 + vx * s,
            y0 + vy0 * s - 0.5 * g * s * s,
            vx,
            vy0 - g * s,
            PHASE_FLIGHT,
            math.nan,
        )
    return nd


@njit
def _locate(family, law, P, T, S, phi_td, t_abs0, t, W, i, ga, hb, h_guess, gt, dgt):
    """Root of guard ``i`` in a step from (t, y): safeguarded Newton on real sub-steps.

    Each trial time is reached by a Dormand-Prince step of that length from the step start, so
    the located state lies on the integrator's own solution; the guard's time derivative along
    the flow gives the Newton step, and the bracket [0, hb] (guard < 0 at 0, >= 0 at hb) keeps
    every iterate inside.  The first trial is ``h_guess``, the root of the guard's cubic
    interpolant.  Returns the sub-step length of the event, to the event tolerance, or -1 if
    the interpolant's hint of a crossing was a false alarm.
    """
    y = W[_Y]
    f = W[_F]
    yt = W[_YT]
    ft = W[_FT]
    K = W[_K0 : _K0 + 6]
    ye = W[_YE]
    dp5_step(family, law, P, T, phi_td, t, y, f, hb, K, yt, ft, ye)
    guards(family, law, P, T, phi_td, t + hb, yt, ft, gt, dgt)
    gb = gt[i]
    if not gb >= 0.0:
        return -1.0
    ha = 0.0
    tol = S[S_EVENT_TOL] * max(abs(t_abs0 + t + hb), 1.0)
    h = h_guess if 0.0 < h_guess < hb else 0.5 * hb
    for _ in range(int(S[S_MAX_EVENT_ITER])):
        dp5_step(family, law, P, T, phi_td, t, y, f, h, K, yt, ft, ye)
        guards(family, law, P, T, phi_td, t + h, yt, ft, gt, dgt)
        g = gt[i]
        if g >= 0.0:
            hb = h
            gb = g
        else:
            ha = h
            ga = g
        dg = dgt[i]
        hn = h - g / dg if dg > 0.0 else -1.0
        if not (ha < hn < hb):
            hn = hb - gb * (hb - ha) / (gb - ga)  # regula falsi inside the bracket
            if not (ha < hn < hb):
                hn = 0.5 * (ha + hb)
        if abs(hn - h) <= tol or hb - ha <= tol:
            return hn
        h = hn
    return hb


@njit
def kink_time(family, law, P, phi_td):
    """Time after touchdown where the leg law has a kink (the C-leg reaches its toe at
    phi = 0), for the clock-driven family whose phi(t) is known; -1 if none."""
    if family == FAMILY_CLOCK and law != LAW_SPRING:
        w = P[P_SWEEP_RATE]
        if w > 0.0 and phi_td < 0.0:
            if law == LAW_ELASTICA or rolls(P):
                return -2.0 * phi_td / w  # the leg turns at C1, its chord at C1 / 2
            return -phi_td / w
    return -1.0


@njit
def next_break(family, law, P, phi_td, t, t_kink):
    """The first time after t at which no step may straddle: the kink, and for the PRBM law
    of the clock-driven family the knots of its curvature table's spline (its third
    derivative jumps there, which would cost the error control a rejected step each)."""
    if law == LAW_PRBM and family == FAMILY_CLOCK and t < t_kink:
        w = P[P_SWEEP_RATE] * (0.5 if rolls(P) else 1.0)  # the chord's rate while rolling
        x0 = P[P_PHI_START]
        span = P[P_PHI_STEP] * P[P_PHI_KNOT]
        phi = phi_td + w * t
        k = math.floor((phi - x0) / span + 1e-9) + 1.0
        tk = (x0 + k * span - phi_td) / w
        if t < tk < t_kink:
            return tk
    return t_kink


@njit
def integrate_stance(family, law, P, T, S, phi_td, t_abs0, foot0, W, G, h, dense, nd):
    """Integrate one stance from the state in ``W[0]`` until a guard fires.

    Returns (status, end_event, t, steps, h, max_compression, nd): ``status`` is
    OUT_STRIDE_LIMIT when stance ended normally (``end_event`` says how), or the failure
    outcome.  The final stance state is left in ``W[0]``.
    """
    y = W[_Y]
    f = W[_F]
    yn = W[_YN]
    fn = W[_FN]
    ye = W[_YE]
    K = W[_K0 : _K0 + 6]
    g0 = G[0]
    d0 = G[1]
    g1 = G[2]
    d1 = G[3]
    gt = G[4]
    dgt = G[5]
    n = y.shape[0]
    n_err = n_dynamic(family, law)
    rtol = S[S_RTOL]
    atol = S[S_ATOL]
    max_step = S[S_MAX_STEP]
    fixed = S[S_FIXED_STEP]
    t_max = S[S_MAX_STANCE_TIME]
    max_steps = int(S[S_MAX_STEPS])
    t = 0.0
    steps = 0
    attempts = 0
    maxcomp = 0.0
    t_kink = kink_time(family, law, P, phi_td)
    roll = family == FAMILY_CLOCK and rolls(P)
    rhs(family, law, P, T, phi_td, t, y, f)
    guards(family, law, P, T, phi_td, t, y, f, g0, d0)
    if g0[G_LIFTOFF] >= 0.0 and d0[G_LIFTOFF] > 0.0:
        return OUT_STRIDE_LIMIT, END_NOT_LOADED, t, steps, h, maxcomp, nd
    while True:
        attempts += 1
        if attempts > max_steps:
            return OUT_CHATTER, -1, t, steps, h, maxcomp, nd
        hh = fixed if fixed > 0.0 else min(h, max_step)
        last = False
        t_break = next_break(family, law, P, phi_td, t, t_kink)
        to_toe = False
        if t < t_break < t + hh:
            hh = t_break - t  # no step straddles a kink of the leg law
            if roll and t_break == t_kink:
                # the flow jumps at the toe: this step's stages stay short of it
                while t + hh >= t_kink:
                    hh = np.nextafter(hh, 0.0)
                to_toe = True
        if t + hh >= t_max:
            hh = t_max - t
            last = True
        dp5_step(family, law, P, T, phi_td, t, y, f, hh, K, yn, fn, ye)
        finite = True
        for j in range(n):
            if not math.isfinite(yn[j]):
                finite = False
        if fixed > 0.0:
            if not finite:
                return OUT_SOLVER_FAILURE, -1, t, steps, h, maxcomp, nd
        else:
            err = error_norm(y, yn, ye, n_err, rtol, atol) if finite else 1e10
            if err > 1.0:
                h = hh * max(0.2, 0.9 * err**-0.2)
                if h < 1e-15 * max(1.0, abs(t_abs0 + t)):
                    return OUT_SOLVER_FAILURE, -1, t, steps, h, maxcomp, nd
                continue
            h = hh * (5.0 if err == 0.0 else min(5.0, max(0.2, 0.9 * err**-0.2)))
        guards(family, law, P, T, phi_td, t + hh, yn, fn, g1, d1)
        best = math.inf
        which = -1
        for i in range(N_GUARDS):
            s = crossing_fraction(g0[i], d0[i], g1[i], d1[i], hh)
            if s > 0.0:
                guess = hermite_root(g0[i], d0[i], g1[i], d1[i], hh, s) * hh
                he = _locate(
                    family, law, P, T, S, phi_td, t_abs0, t, W, i, g0[i], s * hh, guess, gt, dgt
                )
                if he >= 0.0 and he < best:
                    best = he
                    which = i
        if which >= 0:
            dp5_step(family, law, P, T, phi_td, t, y, f, best, K, yn, fn, ye)
            hh = best
        if law == LAW_ELASTICA:
            comp, inside = compression(P, phi_td, t + hh, yn)
            if not inside:
                return OUT_OVERLOADED, -1, t, steps, h, maxcomp, nd
            maxcomp = max(maxcomp, comp)
        else:
            r, rd, phi, _ = polar(family, law, P, T, phi_td, t + hh, yn)
            l0, _ = rest_length(law, P, phi)
            maxcomp = max(maxcomp, l0 - r)
        t += hh
        for j in range(n):
            y[j] = yn[j]
            f[j] = fn[j]
        for j in range(N_GUARDS):
            g0[j] = g1[j]
            d0[j] = d1[j]
        steps += 1
        if to_toe and which < 0:
            # on the toe from here: the motor's impulse, and the flow's new piece
            t = np.nextafter(t_kink, math.inf)
            y[2] += toe_impulse(P, y[0])
            rhs(family, law, P, T, phi_td, t, y, f)
            guards(family, law, P, T, phi_td, t, y, f, g0, d0)
        if dense.shape[0] > 0:
            xg, yg, vxg, vyg, foot = to_ground(family, law, P, T, phi_td, t, y, foot0)
            nd = _dense_row(dense, nd, t_abs0 + t, xg, yg, vxg, vyg, PHASE_STANCE, foot)
        if which == G_LIFTOFF:
            zero_force = law == LAW_ELASTICA or int(P[P_LIFTOFF_RULE]) == LIFTOFF_ZERO_FORCE
            end = END_ZERO_FORCE if zero_force else END_REST_LENGTH
            return OUT_STRIDE_LIMIT, end, t, steps, h, maxcomp, nd
        if which == G_GROUND:
            return OUT_FELL, -1, t, steps, h, maxcomp, nd
        if which == G_SWEEP:
            if int(P[P_AT_LIMIT]) == AT_LIMIT_FAIL:
                return OUT_OVER_ROTATED, -1, t, steps, h, maxcomp, nd
            return OUT_STRIDE_LIMIT, END_SWEEP_LIMIT, t, steps, h, maxcomp, nd
        if last:
            return OUT_NO_LIFTOFF, -1, t, steps, h, maxcomp, nd


@njit
def _set_final(final, t, x, yb, vx, vy, phase):
    final[F_T] = t
    final[F_X] = x
    final[F_Y] = yb
    final[F_VX] = vx
    final[F_VY] = vy
    final[F_PHASE] = phase


@njit
def _all_finite(a):
    for j in range(a.shape[0]):
        if not math.isfinite(a[j]):
            return False
    return True


@njit
def _end(code, n_done, nd, final, h, t0, x0, y0, vx0, vy0):
    """Return from :func:`run_strides`, never with a non-finite final state: if the state
    where the run ended overflowed (extreme parameters), the run ends with OUT_NON_FINITE at
    the start of the stride (t0, ... : the last finite state, an apex or the initial state)."""
    final[F_STEP] = h
    if not _all_finite(final[:F_PHASE]):
        _set_final(final, t0, x0, y0, vx0, vy0, PHASE_FLIGHT)
        return OUT_NON_FINITE, n_done, nd
    return code, n_done, nd


@njit
def run_strides(family, law, P, T, S, section, z0, n_strides, rec, dense, final, h0):
    """Simulate up to ``n_strides`` strides from ``z0 = [t, x, y, vx, vy]``.

    ``family`` is the model family (``FAMILY_*``) and ``law`` the kind of leg force
    (``LAW_*``), both compiled as constants: one specialisation per pair.
    ``section`` is SECTION_APEX (z0 is an apex, vy = 0) or SECTION_TOUCHDOWN (z0 is the state
    at touchdown height, descending).  Fills ``rec`` (one row per completed stride), ``dense``
    (samples, when it has rows) and ``final`` (the state where the run ended, and in
    ``F_STEP`` the stance step size reached).  ``h0`` > 0 is the first stance step size to try
    (a run continued from ``final`` of an earlier call with its ``F_STEP`` goes on exactly as
    one call would); 0 picks it from the leg's natural period.  A stride whose record holds a
    non-finite value is not counted: the run ends with OUT_NON_FINITE at the stride's start.
    Returns (outcome, strides_completed, dense_rows_needed).
    """
    literally(family)
    literally(law)
    m = P[P_MASS]
    g = P[P_GRAVITY]
    vs = P[P_ROLL_SPEED]
    phi0 = P[P_TD_ANGLE]
    clock = family == FAMILY_CLOCK
    W = np.empty((N_WORK, N_STANCE))
    G = np.empty((6, N_GUARDS))
    nd = 0
    sample_dt = S[S_SAMPLE_DT]
    h = h0 if h0 > 0.0 else 0.01 * math.sqrt(m / P[P_STIFFNESS])
    t = z0[0]
    x = z0[1]
    yb = z0[2]
    vx = z0[3]
    vy = z0[4]
    at_apex = section == SECTION_APEX
    y_td_nom = touchdown_height(law, P, phi0)
    n_done = 0
    for i in range(n_strides):
        row = rec[i]
        row[:] = math.nan
        row[R_T_START] = t
        # the last finite state: where a run that overflows in this stride ends
        t0, x0, y0, vx0, vy0 = t, x, yb, vx, vy
        if at_apex:
            if yb <= P[P_GROUND_CLEARANCE]:
                _set_final(final, t, x, yb, vx, 0.0, PHASE_FLIGHT)
                return _end(OUT_FELL, n_done, nd, final, h, t0, x0, y0, vx0, vy0)
            if yb <= y_td_nom:
                if int(P[P_LOW_APEX]) == LOW_APEX_FAIL:
                    _set_final(final, t, x, yb, vx, 0.0, PHASE_FLIGHT)
                    return _end(OUT_NO_TOUCHDOWN, n_done, nd, final, h, t0, x0, y0, vx0, vy0)
                ang = angle_for_height(law, P, yb, phi0)
                dt = 0.0
                y_td = yb
            else:
                ang = phi0
                y_td = y_td_nom
                dt = math.sqrt(2.0 * (yb - y_td) / g)
            vy_td = -g * dt
            nd = _dense_flight(dense, nd, g, t, x, yb, vx, 0.0, t + dt, sample_dt)
            t_td = t + dt
            x_td = x + vx * dt
        else:
            ang = phi0
            y_td = yb
            vy_td = vy
            t_td = t
            x_td = x
        # ---- touchdown reset: foot placed at angle ang ahead of the hip
        L, _ = rest_length(law, P, -ang)
        phi_td = -ang
        foot = x_td + L * math.sin(ang)
        e_minus = 0.5 * m * (vx * vx + vy_td * vy_td) + m * g * y_td
        ys = W[_Y]
        u = vx - vs
        if law == LAW_ELASTICA:
            # no reset: the leg is compliant in both directions; O is the rolling origin
            foot = foot - P[P_RADIUS] * (math.pi + 2.0 * phi_td)
            ys[0] = x_td - foot
            ys[1] = y_td
            ys[2] = vx
            ys[3] = vy_td
            e_plus = e_minus
        elif clock:
            _, w0, vf0, _ = sweep(law, P, phi_td, 0.0)
            u = vx - vf0
            s = math.sin(phi_td)
            c = math.cos(phi_td)
            rd0 = u * s + vy_td * c  # radial rate kept; tangential rate set to L phi'
            ys[0] = L
            ys[1] = rd0
            vxp = vf0 + rd0 * s + L * w0 * c
            vyp = rd0 * c - L * w0 * s
            e_plus = 0.5 * m * (vxp * vxp + vyp * vyp) + m * g * y_td
        else:
            ys[0] = x_td - foot
            ys[1] = y_td
            ys[2] = u
            ys[3] = vy_td
            e_plus = e_minus
        ys[N_STANCE - 2] = 0.0
        ys[N_STANCE - 1] = 0.0
        if clock and law != LAW_ELASTICA:
            ys[2] = 0.0
            ys[3] = 0.0
        row[R_T_TD] = t_td
        row[R_X_TD] = x_td
        row[R_Y_TD] = y_td
        row[R_VX_TD] = vx
        row[R_VY_TD] = vy_td
        row[R_FOOT_X] = foot + (
            P[P_RADIUS] * (math.pi + 2.0 * phi_td) if law == LAW_ELASTICA else 0.0
        )
        row[R_PHI_TD] = phi_td
        row[R_E_TD_MINUS] = e_minus
        row[R_E_TD_PLUS] = e_plus
        status, end, ts, steps, h, maxcomp, nd = integrate_stance(
            family, law, P, T, S, phi_td, t_td, foot, W, G, h, dense, nd
        )
        xl, yl, vxl, vyl, foot_lo = to_ground(family, law, P, T, phi_td, ts, ys, foot)
        if status != OUT_STRIDE_LIMIT:
            _set_final(final, t_td + ts, xl, yl, vxl, vyl, PHASE_STANCE)
            return _end(status, n_done, nd, final, h, t0, x0, y0, vx0, vy0)
        r, _, phi_lo, _ = polar(family, law, P, T, phi_td, ts, ys)
        t_lo = t_td + ts
        row[R_T_LO] = t_lo
        row[R_X_LO] = xl
        row[R_Y_LO] = yl
        row[R_VX_LO] = vxl
        row[R_VY_LO] = vyl
        row[R_PHI_LO] = phi_lo
        row[R_R_LO] = r
        row[R_X_FOOT_LO] = foot_lo
        if law == LAW_ELASTICA:
            _, u_lo, _, _ = contact_and_energy(P, T, phi_td, ts, ys)
            row[R_W_MOTOR] = ys[4]
            row[R_W_DAMPER] = ys[5]
            row[R_W_SPRING] = -u_lo  # the leg's net work on the body beside the motor's
            row[R_W_SLIDE] = 0.0
            row[R_U_LO] = u_lo
        else:
            if clock:
                row[R_W_MOTOR] = ys[2]
                row[R_W_DAMPER] = ys[3]
            else:
                row[R_W_MOTOR] = 0.0
                row[R_W_DAMPER] = 0.0
            row[R_W_SPRING] = ys[N_STANCE - 2]
            row[R_W_SLIDE] = ys[N_STANCE - 1]
            row[R_U_LO] = spring_energy(law, P, r, phi_lo)
        row[R_E_LO] = 0.5 * m * (vxl * vxl + vyl * vyl) + m * g * yl
        row[R_MAX_COMPRESSION] = maxcomp
        row[R_END_EVENT] = end
        row[R_STEPS] = steps
        if vxl < 0.0:
            _set_final(final, t_lo, xl, yl, vxl, vyl, PHASE_FLIGHT)
            return _end(OUT_BACKWARDS, n_done, nd, final, h, t0, x0, y0, vx0, vy0)
        if not vyl > 0.0:
            _set_final(final, t_lo, xl, yl, vxl, vyl, PHASE_FLIGHT)
            return _end(OUT_NO_FLIGHT, n_done, nd, final, h, t0, x0, y0, vx0, vy0)
        # ---- closed-form flight to the apex, eq. (1)
        ta = vyl / g
        nd = _dense_flight(dense, nd, g, t_lo, xl, yl, vxl, vyl, t_lo + ta, sample_dt)
        t = t_lo + ta
        x = xl + vxl * ta
        yb = yl + vyl * vyl / (2.0 * g)
        vx = vxl
        vy = 0.0
        row[R_T_APEX] = t
        row[R_X_APEX] = x
        row[R_Y_APEX] = yb
        row[R_VX_APEX] = vx
        row[R_E_APEX] = 0.5 * m * vx * vx + m * g * yb
        if not _all_finite(row[:N_REC]):
            # an overflow (extreme stiffness, speed or gravity) is an outcome, not a record
            row[:] = math.nan
            _set_final(final, t0, x0, y0, vx0, vy0, PHASE_FLIGHT)
            return _end(OUT_NON_FINITE, n_done, nd, final, h, t0, x0, y0, vx0, vy0)
        n_done += 1
        at_apex = True
    if dense.shape[0] > 0:
        nd = _dense_row(dense, nd, t, x, yb, vx, vy, PHASE_FLIGHT, math.nan)
    _set_final(final, t, x, yb, vx, vy, PHASE_FLIGHT)
    return _end(OUT_STRIDE_LIMIT, n_done, nd, final, h, t, x, yb, vx, vy)


@njit
def run_conservative(P, T, S, section, z0, n_strides, rec, dense, final, h0):
    """:func:`run_strides` compiled for the conservative family with a spring law."""
    return run_strides(
        FAMILY_CONSERVATIVE, LAW_SPRING, P, T, S, section, z0, n_strides, rec, dense, final, h0
    )


@njit
def run_clock(P, T, S, section, z0, n_strides, rec, dense, final, h0):
    """:func:`run_strides` compiled for the clock-driven family with a spring law."""
    return run_strides(
        FAMILY_CLOCK, LAW_SPRING, P, T, S, section, z0, n_strides, rec, dense, final, h0
    )


@njit
def run_conservative_prbm(P, T, S, section, z0, n_strides, rec, dense, final, h0):
    """:func:`run_strides` compiled for the conservative family with the PRBM C-leg."""
    return run_strides(
        FAMILY_CONSERVATIVE, LAW_PRBM, P, T, S, section, z0, n_strides, rec, dense, final, h0
    )


@njit
def run_clock_prbm(P, T, S, section, z0, n_strides, rec, dense, final, h0):
    """:func:`run_strides` compiled for the clock-driven family with the PRBM C-leg."""
    return run_strides(
        FAMILY_CLOCK, LAW_PRBM, P, T, S, section, z0, n_strides, rec, dense, final, h0
    )


@njit
def run_conservative_toe(P, T, S, section, z0, n_strides, rec, dense, final, h0):
    """:func:`run_strides`: conservative family, spring law, c-leg-toe rest length."""
    return run_strides(
        FAMILY_CONSERVATIVE, LAW_SPRING_TOE, P, T, S, section, z0, n_strides, rec, dense, final, h0
    )


@njit
def run_clock_toe(P, T, S, section, z0, n_strides, rec, dense, final, h0):
    """:func:`run_strides`: clock-driven family, spring law, c-leg-toe rest length."""
    return run_strides(
        FAMILY_CLOCK, LAW_SPRING_TOE, P, T, S, section, z0, n_strides, rec, dense, final, h0
    )


@njit
def run_clock_elastica(P, T, S, section, z0, n_strides, rec, dense, final, h0):
    """:func:`run_strides`: clock-driven family, the elastica C-leg."""
    return run_strides(
        FAMILY_CLOCK, LAW_ELASTICA, P, T, S, section, z0, n_strides, rec, dense, final, h0
    )


ENTRY_POINTS = {
    (FAMILY_CLOCK, LAW_ELASTICA): run_clock_elastica,
    (FAMILY_CONSERVATIVE, LAW_SPRING_TOE): run_conservative_toe,
    (FAMILY_CLOCK, LAW_SPRING_TOE): run_clock_toe,
    (FAMILY_CONSERVATIVE, LAW_SPRING): run_conservative,
    (FAMILY_CLOCK, LAW_SPRING): run_clock,
    (FAMILY_CONSERVATIVE, LAW_PRBM): run_conservative_prbm,
    (FAMILY_CLOCK, LAW_PRBM): run_clock_prbm,
}
