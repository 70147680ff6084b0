"""Apex-to-apex strides: closed-form flight (eq. 1), integrated stance, exact events.

``run_strides`` is written once for every model family, leg-force kind and method: it takes
their tags (``tags.py``) and calls the family's functions (``families``), so each
(family, law, method) is compiled, on first use only, into a specialisation of its own.
"""

from __future__ import annotations

import math

import numpy as np

from springleg._kernels import families, laws, work
from springleg._kernels._jit import njit
from springleg._kernels.control import FIRST_STEP
from springleg._kernels.integrate import integrate_stance
from springleg._kernels.layout import (
    LOW_APEX_FAIL,
    N_REC,
    N_STANCE,
    OUT_BACKWARDS,
    OUT_FELL,
    OUT_NO_FLIGHT,
    OUT_NO_TOUCHDOWN,
    OUT_NON_FINITE,
    OUT_STRIDE_LIMIT,
    P_GRAVITY,
    P_GROUND_CLEARANCE,
    P_LOW_APEX,
    P_MASS,
    P_STIFFNESS,
    P_TD_ANGLE,
    PHASE_FLIGHT,
    PHASE_STANCE,
    R_E_APEX,
    R_E_LO,
    R_E_TD_MINUS,
    R_E_TD_PLUS,
    R_END_EVENT,
    R_EVENT_ITER,
    R_FOOT_X,
    R_MAX_COMPRESSION,
    R_PHI_LO,
    R_PHI_TD,
    R_R_LO,
    R_REJECTED,
    R_STEPS,
    R_T_APEX,
    R_T_LO,
    R_T_START,
    R_T_TD,
    R_VX_APEX,
    R_VX_LO,
    R_VX_TD,
    R_VY_LO,
    R_VY_TD,
    R_X_APEX,
    R_X_FOOT_LO,
    R_X_LO,
    R_X_TD,
    R_Y_APEX,
    R_Y_LO,
    R_Y_TD,
    S_SAMPLE_DT,
    SECTION_APEX,
)
from springleg._kernels.records import all_finite, dense_flight, dense_row, end, set_final


@njit
def run_strides(family, law, method, P, T, S, section, z0, n_strides, rec, dense, final, h0):
    """Simulate up to ``n_strides`` strides from ``z0 = [t, x, y, vx, vy]``.

    ``family``, ``law`` and ``method`` are tags (``tags.py``): the model family, the kind of
    leg force and the integration method, each a compile-time choice.
    ``section`` is SECTION_APEX (z0 is an apex, vy = 0) or SECTION_TOUCHDOWN (z0 is the state
    at touchdown height, descending).  Fills ``rec`` (one row per completed stride), ``dense``
    (samples, when it has rows) and ``final`` (the state where the run ended, and in
    ``F_STEP`` the stance step size reached).  ``h0`` > 0 is the first stance step size to try
    (a run continued from ``final`` of an earlier call with its ``F_STEP`` goes on exactly as
    one call would); 0 picks it from the leg's natural time scale.  A stride whose record holds
    a non-finite value is not counted: the run ends with OUT_NON_FINITE at the stride's start.
    Returns (outcome, strides_completed, dense_rows_needed).
    """
    m = P[P_MASS]
    g = P[P_GRAVITY]
    phi0 = P[P_TD_ANGLE]
    W = np.empty((work.N_WORK, N_STANCE))
    stats = np.zeros(3, dtype=np.int64)
    nd = 0
    sample_dt = S[S_SAMPLE_DT]
    h = h0 if h0 > 0.0 else FIRST_STEP * math.sqrt(m / P[P_STIFFNESS])
    t = z0[0]
    x = z0[1]
    yb = z0[2]
    vx = z0[3]
    vy = z0[4]
    at_apex = section == SECTION_APEX
    y_td_nom = laws.touchdown_height(law, P, phi0)
    n_done = 0
    ys = W[work.Y]
    for i in range(n_strides):
        row = rec[i]
        row[:] = math.nan
        row[R_T_START] = t
        # the last finite state: where a run that overflows in this stride ends
        t0, x0, y0, vx0, vy0 = t, x, yb, vx, vy
        if at_apex:
            if yb <= P[P_GROUND_CLEARANCE]:
                set_final(final, t, x, yb, vx, 0.0, PHASE_FLIGHT)
                return end(OUT_FELL, n_done, nd, final, h, t0, x0, y0, vx0, vy0)
            if yb <= y_td_nom:
                if int(P[P_LOW_APEX]) == LOW_APEX_FAIL:
                    set_final(final, t, x, yb, vx, 0.0, PHASE_FLIGHT)
                    return end(OUT_NO_TOUCHDOWN, n_done, nd, final, h, t0, x0, y0, vx0, vy0)
                ang = laws.angle_for_height(law, P, yb, phi0)
                dt = 0.0
                y_td = yb
            else:
                ang = phi0
                y_td = y_td_nom
                dt = math.sqrt(2.0 * (yb - y_td) / g)
            vy_td = -g * dt
            nd = dense_flight(dense, nd, g, t, x, yb, vx, 0.0, t + dt, sample_dt)
            t_td = t + dt
            x_td = x + vx * dt
        else:
            ang = phi0
            y_td = yb
            vy_td = vy
            t_td = t
            x_td = x
        # ---- touchdown reset: foot placed at angle ang ahead of the hip
        phi_td, foot, foot_rec, e_plus = families.touchdown(
            family, law, P, T, ang, x_td, y_td, vx, vy_td, ys
        )
        row[R_T_TD] = t_td
        row[R_X_TD] = x_td
        row[R_Y_TD] = y_td
        row[R_VX_TD] = vx
        row[R_VY_TD] = vy_td
        row[R_FOOT_X] = foot_rec
        row[R_PHI_TD] = phi_td
        row[R_E_TD_MINUS] = 0.5 * m * (vx * vx + vy_td * vy_td) + m * g * y_td
        row[R_E_TD_PLUS] = e_plus
        if not (math.isfinite(row[R_E_TD_MINUS]) and math.isfinite(e_plus)):
            # the touchdown state's energy overflowed: no stance to integrate or record
            row[:] = math.nan
            set_final(final, t0, x0, y0, vx0, vy0, PHASE_FLIGHT)
            return end(OUT_NON_FINITE, n_done, nd, final, h, t0, x0, y0, vx0, vy0)
        status, end_event, ts, h, maxcomp, nd = integrate_stance(
            method, family, law, P, T, S, phi_td, t_td, foot, W, h, dense, nd, stats
        )
        xl, yl, vxl, vyl, foot_lo = families.to_ground(family, law, P, T, phi_td, ts, ys, foot)
        if status != OUT_STRIDE_LIMIT:
            set_final(final, t_td + ts, xl, yl, vxl, vyl, PHASE_STANCE)
            return end(status, n_done, nd, final, h, t0, x0, y0, vx0, vy0)
        r, _, phi_lo, _ = families.polar(family, law, P, T, phi_td, ts, ys)
        t_lo = t_td + ts
        row[R_T_LO] = t_lo
        row[R_X_LO] = xl
        row[R_Y_LO] = yl
        row[R_VX_LO] = vxl
        row[R_VY_LO] = vyl
        row[R_PHI_LO] = phi_lo
        row[R_R_LO] = r
        row[R_X_FOOT_LO] = foot_lo
        families.records(family, law, P, T, phi_td, ts, ys, row)
        row[R_E_LO] = 0.5 * m * (vxl * vxl + vyl * vyl) + m * g * yl
        row[R_MAX_COMPRESSION] = maxcomp
        row[R_END_EVENT] = end_event
        row[R_STEPS] = stats[0]
        row[R_REJECTED] = stats[1]
        row[R_EVENT_ITER] = stats[2]
        if vxl < 0.0:
            set_final(final, t_lo, xl, yl, vxl, vyl, PHASE_FLIGHT)
            return end(OUT_BACKWARDS, n_done, nd, final, h, t0, x0, y0, vx0, vy0)
        if not vyl > 0.0:
            set_final(final, t_lo, xl, yl, vxl, vyl, PHASE_FLIGHT)
            return end(OUT_NO_FLIGHT, n_done, nd, final, h, t0, x0, y0, vx0, vy0)
        # ---- closed-form flight to the apex, eq. (1)
        ta = vyl / g
        nd = dense_flight(dense, nd, g, t_lo, xl, yl, vxl, vyl, t_lo + ta, sample_dt)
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
        if not all_finite(row[:N_REC]):
            # an overflow (extreme stiffness, speed or gravity) is an outcome, not a record
            row[:] = math.nan
            set_final(final, t0, x0, y0, vx0, vy0, PHASE_FLIGHT)
            return end(OUT_NON_FINITE, n_done, nd, final, h, t0, x0, y0, vx0, vy0)
        n_done += 1
        at_apex = True
    if dense.shape[0] > 0:
        nd = dense_row(dense, nd, t, x, yb, vx, vy, PHASE_FLIGHT, math.nan)
    set_final(final, t, x, yb, vx, vy, PHASE_FLIGHT)
    return end(OUT_STRIDE_LIMIT, n_done, nd, final, h, t, x, yb, vx, vy)
