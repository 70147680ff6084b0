"""Continuation: folds where gaits vanish, period doublings where a multiplier passes -1."""

from __future__ import annotations

import math

import numpy as np
import pytest

import springleg as sl
from conftest import straight_leg
from springleg.analysis.continuation import continue_branch
from springleg.analysis.fixedpoints import find_fixed_point, find_fixed_points
from springleg.analysis.parameters import level_energy, with_parameter


@pytest.fixture(scope="module")
def human():
    leg = straight_leg(math.radians(22.0), 20000.0, 1.0)
    return sl.ConservativeSLIP(mass=80.0, gravity=9.81, leg=leg)


def _count(model, speed):
    e = level_energy(model, "level_speed", speed)
    top = e / (model.mass * model.gravity)
    return len(find_fixed_points(model, [(model.touchdown_height + 1e-6, top - 1e-6)], energy=e))


def test_fold_where_the_fixed_points_disappear(human):
    br = continue_branch(human, (0.9403, 5.1159), "level_speed", 5.0, 2.0)
    assert len(br.folds) == 1
    i = br.folds[0]
    p_fold = br.parameter[i]
    assert p_fold < 5.0
    # the branch turns at the fold: two fixed points just above it, none below
    assert _count(human, p_fold + 0.05) == 2
    assert _count(human, p_fold - 0.05) == 0
    # a fixed point of a 1-D map vanishes where its multiplier passes +1
    mu = br.multipliers[:, 0].real
    assert np.any(mu[: i + 1] < 1.0) and np.any(mu[i:] > 1.0)
    assert br.stable[0] and not br.stable[-1]
    # the message says where the branch turned, and that it never reached 2 m/s
    assert f"fold at level_speed = {p_fold:.6g}" in br.message and "its start" in br.message


def test_period_doubling_on_the_stable_branch(human):
    br = continue_branch(human, (0.9403, 5.1159), "level_speed", 5.0, 8.0)
    assert len(br.flips) >= 1
    i = br.flips[0]
    mu = br.multipliers[:, 0].real
    assert (mu[i - 1] + 1.0) * (mu[i] + 1.0) < 0
    assert br.folds == ()


def test_continuation_in_a_model_parameter(tripod_config):
    br = continue_branch(tripod_config.model, (0.1795, 0.588), "damping", 10.0, 14.0)
    assert len(br) >= 3 and br.parameter[-1] >= 14.0
    assert np.all(np.diff(br.parameter) > 0)
    assert np.all(np.diff(br.apex_height) < 0)  # more damping, lower hops
    assert br.message == "reached the end of the range (damping = 14)"


@pytest.mark.parametrize(
    ("name", "a", "b", "match"),
    [
        ("stifness", 1.0, 2.0, "unknown parameter"),
        ("stiffness", 2.0, 2.0, "empty"),
        ("damping", 1.0, 2.0, "clock-driven model only"),
    ],
)
def test_bad_continuation_input(human, name, a, b, match):
    with pytest.raises(ValueError, match=match):
        continue_branch(human, (0.94, 5.1), name, a, b)


def test_branch_from_a_parameter_bound_and_past_the_valid_range(tripod_config):
    """Damping starts at its bound 0 (the parameter derivative is one-sided there) and the
    branch follows the gait continued by simulation; a range absurdly beyond the model's
    valid values ends the branch with a message, never as bad input."""
    model = tripod_config.model
    br = continue_branch(model, (0.14, 0.5), "damping", 0.0, 20.0, max_points=60)
    assert len(br) > 3 and br.parameter[0] == 0.0
    for k in (1, len(br) // 2):
        m = with_parameter(model, "damping", float(br.parameter[k]))
        fp = find_fixed_point(m, (br.apex_height[k] + 1e-3, br.apex_speed[k]))
        assert fp.apex_height == pytest.approx(br.apex_height[k], abs=1e-8)
    wild = continue_branch(model, (0.14, 0.5), "gravity", 9.81, 1e300, max_points=10)
    assert wild.message and len(wild) >= 1


def test_the_old_level_name_speed_says_what_it_is_now(human):
    """'speed' once named the energy level here and a gait's speed elsewhere."""
    from springleg.errors import SpringlegError

    with pytest.raises(SpringlegError, match="now 'level_speed'.*apex_speed and mean_speed"):
        continue_branch(human, (0.9403, 5.1159), "speed", 5.0, 4.0)
