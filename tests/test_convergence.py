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


@pytest.mark.parametrize("case", ["conservative", "clock-driven c-leg"])
def test_fixed_step_error_falls_at_fifth_order(human, case):
    if case == "conservative":
        model, initial = human, sl.InitialState(height=1.0, speed=5.0)
    else:
        model = clock_model(rest_length_law="c-leg", stiffness_law="cosine", stiffness_decay=1.0)
        initial = sl.InitialState(height=0.15, speed=0.5)
    ref = simulate_reference(model, initial, 1, rtol=1e-13, atol=1e-13).strides[0]
    steps = np.array([8e-3, 4e-3, 2e-3, 1e-3])
    errors = np.array(
        [_apex_error(model, initial, ref, sl.SolverSettings(fixed_step=h)) for h in steps]
    )
    slope = np.polyfit(np.log(steps), np.log(errors), 1)[0]
    assert 4.5 < slope < 5.6, (slope, errors)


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
