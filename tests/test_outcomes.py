"""Every way a run can end is a named outcome, not an exception or a wrong number."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

import springleg as sl
from springleg.io.config import leg_from_keys


def _human(**leg):
    kw = {"touchdown_angle": math.radians(22.0), "stiffness": 20000.0, "rest_length": 1.0}
    kw.update(leg)
    return sl.ConservativeSLIP(mass=80.0, gravity=9.81, leg=leg_from_keys(**kw))


def test_normal_end_is_the_stride_limit(human):
    res = sl.simulate(human, sl.InitialState(height=1.0, speed=5.0), 7)
    assert res.outcome is sl.Outcome.STRIDE_LIMIT and res.outcome.ok and res.n_strides == 7


def test_steep_slow_leg_falls():
    res = sl.simulate(
        _human(touchdown_angle=math.radians(60)), sl.InitialState(height=1.0, speed=0.5), 5
    )
    assert res.outcome is sl.Outcome.FELL
    assert res.final.phase == "stance" and res.final.y == pytest.approx(0.0, abs=1e-11)


def test_literal_edubot_gait_cannot_touch_down_again(edubot_config):
    res = sl.simulate(edubot_config.model, edubot_config.initial, 50)
    assert res.outcome is sl.Outcome.NO_TOUCHDOWN
    assert res.final.y <= edubot_config.model.touchdown_height
    assert "cannot touch down" in res.outcome.message


def test_touchdown_at_apex_runs_on_where_fail_stops(edubot_config):
    rules = sl.GaitRules(low_apex="touchdown-at-apex")
    model = dataclasses.replace(edubot_config.model, rules=rules)
    res = sl.simulate(model, edubot_config.initial, 10)
    assert res.n_strides > sl.simulate(edubot_config.model, edubot_config.initial, 10).n_strides
    s = res.strides
    angles = s["touchdown_leg_angle"]  # signed leg angle: the foot ahead is negative
    assert angles[-1] < -model.leg.touchdown_angle  # a lower hip meets the ground wider
    # the leg lands at rest length: hip height l0 cos(angle), at the apex (no fall, vy = 0)
    low = angles < -model.leg.touchdown_angle
    assert low.sum() >= 2
    heights = model.leg.rest_length.length * np.cos(angles[low])
    np.testing.assert_allclose(s["touchdown_y"][low], heights, rtol=1e-12)
    np.testing.assert_array_equal(s["touchdown_vy"][low], 0.0)


def test_over_rotation_when_the_limit_is_a_failure(edubot_config):
    model = dataclasses.replace(edubot_config.model, rules=sl.GaitRules(at_sweep_limit="fail"))
    res = sl.simulate(model, edubot_config.initial, 5)
    assert res.outcome is sl.Outcome.OVER_ROTATED and res.n_strides == 0


def test_stance_time_limit_is_no_liftoff(human):
    res = sl.simulate(
        human,
        sl.InitialState(height=1.0, speed=5.0),
        5,
        settings=sl.SolverSettings(max_stance_time=0.05),
    )
    assert res.outcome is sl.Outcome.NO_LIFTOFF


def test_steep_slow_runner_goes_backwards():
    res = sl.simulate(
        _human(touchdown_angle=math.radians(40)), sl.InitialState(height=1.0, speed=0.5), 5
    )
    assert res.outcome is sl.Outcome.BACKWARDS and res.final.vx < 0


def test_soft_leg_lifts_off_descending_with_no_flight():
    res = sl.simulate(_human(stiffness=1500.0), sl.InitialState(height=1.0, speed=5.0), 5)
    assert res.outcome is sl.Outcome.NO_FLIGHT
    assert res.final.vy <= 0 and res.final.vx > 0 and res.final.phase == "flight"


def test_step_budget_is_chatter(human):
    res = sl.simulate(
        human,
        sl.InitialState(height=1.0, speed=5.0),
        5,
        settings=sl.SolverSettings(max_steps_per_stride=5),
    )
    assert res.outcome is sl.Outcome.CHATTER


def test_every_outcome_has_a_label_and_message():
    labels = {o.label for o in sl.Outcome}
    assert len(labels) == len(sl.Outcome)
    assert all(o.message for o in sl.Outcome)
