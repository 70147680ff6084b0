"""The stance integrator converges at its order (Dormand-Prince 5)."""

from __future__ import annotations

import numpy as np
import pytest

import springleg as sl
from conftest import clock_model
from springleg.engine.reference import simulate_reference


def _apex_error(model, initial, ref, settings):
    s = sl.simulate(model, initial, 1, settings=settings).strides
    return max(
        abs(s["apex_height"][0] - ref["apex_height"]), abs(s["apex_speed"][0] - ref["apex_speed"])
    )


# each method's order, the fixed steps (per case) where its error lies well above rounding,
# and the window its fitted slope must fall in (DOP853's errors change sign along the steps,
# which scatters single ratios: its window is wider, and still excludes DP5's 5 and the
# dense output's 7 - 1)
ORDERS = {
    "dp5": (5.0, (-0.5, 0.6), {"conservative": [8e-3, 4e-3, 2e-3, 1e-3]}),
    "dop853": (
        8.0,
        (-1.0, 1.3),
        {
            "conservative": [3.2e-2, 2.4e-2, 1.6e-2, 1.2e-2],
            "clock-driven": [4e-2, 3.2e-2, 2.4e-2, 1.6e-2],
        },
    ),
}


@pytest.mark.parametrize("method", sorted(ORDERS))
@pytest.mark.parametrize("case", ["conservative", "clock-driven c-leg"])
def test_fixed_step_error_falls_at_the_methods_order(human, case, method):
    """The apex error of a fixed-step stride falls as h^p: p = 5 for Dormand-Prince 5(4), 8
    for DOP853 (events included: they are located to the method's accuracy)."""
    if case == "conservative":
        model, initial = human, sl.InitialState(height=1.0, speed=5.0)
    else:
        model = clock_model(rest_length_law="c-leg", stiffness_law="cosine", stiffness_decay=1.0)
        initial = sl.InitialState(height=0.15, speed=0.5)
    ref = simulate_reference(model, initial, 1, rtol=1e-13, atol=1e-13).strides[0]
    order, (low, high), per_case = ORDERS[method]
    steps = np.array(per_case.get(case.split()[0], per_case["conservative"]))
    errors = np.array(
        [
            _apex_error(model, initial, ref, sl.SolverSettings(fixed_step=h, method=method))
            for h in steps
        ]
    )
    slope = np.polyfit(np.log(steps), np.log(errors), 1)[0]
    assert order + low < slope < order + high, (slope, errors)


def test_error_falls_with_tolerance(human):
    initial = sl.InitialState(height=1.0, speed=5.0)
    ref = simulate_reference(human, initial, 1, rtol=1e-13, atol=1e-13).strides[0]
    tols = np.array([1e-5, 1e-7, 1e-9, 1e-11])
    errors = np.array(
        [_apex_error(human, initial, ref, sl.SolverSettings(rtol=t, atol=t * 1e-2)) for t in tols]
    )
    assert np.all(np.diff(errors) < 0), errors
    assert np.all(errors < 10 * tols), errors
    slope = np.polyfit(np.log(tols), np.log(errors), 1)[0]
    assert 0.7 < slope < 1.3, (slope, errors)
