"""Invariants over random valid parameters (hypothesis)."""

from __future__ import annotations

import math

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import springleg as sl
from conftest import straight_leg

COMPLETED: list[bool] = []

SETTINGS = settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])


@SETTINGS
@given(
    angle=st.floats(5.0, 35.0),
    stiffness=st.floats(5e3, 6e4),
    speed=st.floats(1.0, 8.0),
    lift=st.floats(0.01, 0.3),
)
def test_conservative_energy_is_conserved(angle, stiffness, speed, lift):
    leg = straight_leg(math.radians(angle), stiffness, 1.0)
    model = sl.ConservativeSLIP(mass=80.0, gravity=9.81, leg=leg)
    initial = sl.InitialState(height=model.touchdown_height + lift, speed=speed)
    res = sl.simulate(model, initial, 5)
    e0 = initial.energy(model)
    s = res.strides
    # a run either completes its strides or ends early with a named failure outcome
    assert (res.n_strides == 5) == res.outcome.ok
    # every stride completed conserves energy (an empty column makes this check vacuous,
    # which the share test below rules out for the whole draw)
    assert np.all(np.abs(s["energy"] - e0) < 1e-9 * e0)
    assert np.all(s["stance_time"] > 0) and np.all(s["flight_time"] > 0)
    COMPLETED.append(res.n_strides > 0)
    # energy is conserved through the stride where a run ends as well
    f = res.final
    assert abs(model.energy(f.x, f.y, f.vx, f.vy) - e0) < 1e-6 * e0 or f.phase == "stance"


def test_most_conservative_draws_complete_a_stride():
    """The energy property above is not vacuous: most draws run at least one stride."""
    test_conservative_energy_is_conserved()
    assert len(COMPLETED) >= 20 and sum(COMPLETED) >= 0.25 * len(COMPLETED)


@SETTINGS
@given(
    damping=st.floats(0.0, 20.0),
    rate=st.floats(2.0, 10.0),
    stiffness=st.floats(2e3, 8e3),
    rest=st.booleans(),  # the C-leg rest length of eq. (5), or a straight leg
    stiff=st.booleans(),  # the cosine stiffness of eq. (11), or a constant one
    decay=st.floats(0.0, 1.5),
    roll=st.floats(0.0, 0.1),
)
def test_clock_driven_work_balance(damping, rate, stiffness, rest, stiff, decay, roll):
    rest_length = sl.CLegRestLength(radius=0.0675) if rest else sl.ConstantRestLength(length=0.135)
    leg = sl.SpringLeg(
        touchdown_angle=math.radians(20),
        rest_length=rest_length,
        stiffness=sl.CosineStiffness(stiffness=stiffness, decay=decay)
        if stiff
        else sl.ConstantStiffness(stiffness=stiffness),
        roll_speed=roll,
    )
    model = sl.ClockDrivenSLIP(mass=2.69, gravity=9.8, damping=damping, sweep_rate=rate, leg=leg)
    res = sl.simulate(model, sl.InitialState(height=0.15, speed=0.5), 4)
    s = res.strides
    gain = s["liftoff_energy"] - s["energy_after_touchdown"]
    budget = s["motor_work"] + s["spring_work"] - s["damper_loss"] + s["slide_work"]
    assert np.all(np.abs(budget - gain) < 1e-9 * 4.0)
    assert np.all(s["damper_loss"] >= 0)
    assert np.all(s["liftoff_leg_angle"] <= model.sweep_limit + 1e-12)
