"""Conservation and work-energy balance."""

from __future__ import annotations

import math

import numpy as np
import pytest

import springleg as sl
from conftest import clock_model, straight_leg


def _max_energy_drift(model, initial, strides):
    res = sl.simulate(model, initial, strides)  # the default settings: the contract's case
    assert res.outcome is sl.Outcome.STRIDE_LIMIT and res.n_strides == strides
    s = res.strides
    e0 = model.energy(initial.x, initial.height, initial.speed, 0.0)
    seen = np.concatenate(
        [s[c] for c in ("energy_before_touchdown", "energy_after_touchdown", "liftoff_energy")]
        + [s["energy"]]
    )
    return np.max(np.abs(seen - e0)) / e0


def test_conservative_energy_conserved_200_strides_at_the_defaults(human):
    """At the default tolerances the energy stays within 1e-9 relative over 200 strides, at
    every event of every stride (docs/engine.md)."""
    assert _max_energy_drift(human, sl.InitialState(height=1.0, speed=5.0), 200) < 1e-9


def test_edubot_conservative_energy_conserved_200_strides_at_the_defaults():
    """Edubot's conservative SLIP (examples/edubot-conservative.toml) on its stable gait at 45
    degrees (docs/periodic-gaits.md): a stiffer, faster stance than the human runner's."""
    leg = straight_leg(math.radians(45.0), 1400.0, 0.135)
    model = sl.ConservativeSLIP(mass=2.69, gravity=9.8, leg=leg)
    assert _max_energy_drift(model, sl.InitialState(height=0.10449, speed=1.959), 200) < 1e-9


def test_clock_motor_work_equals_energy_change_without_damping():
    model = clock_model(damping=0.0)
    res = sl.simulate(model, sl.InitialState(height=0.15, speed=0.5), strides=10)
    s = res.strides
    assert res.n_strides == 10
    gain = s["liftoff_energy"] - s["energy_after_touchdown"]
    np.testing.assert_allclose(s["motor_work"], gain, rtol=1e-8, atol=1e-11)
    assert np.all(np.abs(s["motor_work"]) > 1e-4)  # not a vacuous case


def test_touchdown_jump_is_the_motor_setting_the_tangential_rate():
    model = clock_model()
    res = sl.simulate(model, sl.InitialState(height=0.15, speed=0.5), strides=3)
    s = res.strides
    phi = s["touchdown_leg_angle"]
    vx, vy = s["touchdown_vx"], s["touchdown_vy"]
    v_t = vx * np.cos(phi) - vy * np.sin(phi)  # tangential velocity before touchdown
    length = model.leg.rest_length.length
    expected = 0.5 * model.mass * ((length * model.sweep_rate) ** 2 - v_t**2)
    np.testing.assert_allclose(s["touchdown_work"], expected, rtol=1e-12, atol=1e-14)


@pytest.mark.parametrize("rest_law", ["constant", "c-leg"])
@pytest.mark.parametrize("stiff_law", ["constant", "cosine"])
@pytest.mark.parametrize("mode", ["radial", "velocity"])
def test_clock_work_energy_balance_every_law(rest_law, stiff_law, mode):
    """dE = W_motor + W_spring - W_damper + W_slide over each stance, exactly."""
    model = clock_model(
        rest_length_law=rest_law,
        stiffness_law=stiff_law,
        stiffness_decay=1.0,
        roll_speed=0.05,
        damping_mode=mode,
    )
    res = sl.simulate(model, sl.InitialState(height=0.15, speed=0.5), strides=8)
    s = res.strides
    assert res.n_strides >= 3
    gain = s["liftoff_energy"] - s["energy_after_touchdown"]
    budget = s["motor_work"] + s["spring_work"] - s["damper_loss"] + s["slide_work"]
    scale = float(np.max(s["energy"]))
    np.testing.assert_allclose(budget, gain, rtol=0, atol=1e-9 * scale)
    assert np.all(s["damper_loss"] > 1e-3 * scale)


def test_conservative_with_constant_laws_does_no_spring_work(human):
    res = sl.simulate(human, sl.InitialState(height=1.0, speed=5.0), strides=5)
    e = human.energy(0, 1.0, 5.0, 0)
    assert np.max(np.abs(res.strides["spring_work"])) < 1e-9 * e


def test_conservative_energy_changes_by_the_spring_work_under_a_law():
    leg = sl.SpringLeg(
        touchdown_angle=math.radians(20),
        rest_length=sl.CLegRestLength(radius=0.0675),
        stiffness=sl.ConstantStiffness(stiffness=4200.0),
        roll_speed=0.02,
    )
    model = sl.ConservativeSLIP(mass=2.69, gravity=9.8, leg=leg)
    res = sl.simulate(model, sl.InitialState(height=0.13, speed=0.6), strides=2)
    s = res.strides
    assert res.n_strides >= 1
    gain = s["liftoff_energy"] - s["energy_after_touchdown"]
    scale = float(np.max(s["energy"]))
    np.testing.assert_allclose(s["spring_work"] + s["slide_work"], gain, rtol=0, atol=1e-9 * scale)
    assert np.all(np.abs(gain) > 1e-6 * scale)
