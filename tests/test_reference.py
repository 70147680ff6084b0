"""The compiled engine against the independent scipy reference path."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest

import springleg as sl
from conftest import clock_model
from springleg.engine.reference import simulate_reference
from springleg.io.config import leg_from_keys

FIELDS = (
    "apex_height",
    "apex_speed",
    "touchdown_time",
    "liftoff_time",
    "energy",
    "motor_work",
    "damper_loss",
    "spring_work",
    "slide_work",
    "touchdown_leg_angle",
    "liftoff_leg_angle",
)

LAWS = list(itertools.product(["constant", "c-leg"], ["constant", "cosine"], [0.0, 0.04]))


def _compare(model, initial, strides, tol=1e-9):
    res = sl.simulate(model, initial, strides)
    ref = simulate_reference(model, initial, strides)
    assert res.outcome is ref.outcome
    assert res.n_strides == len(ref.strides) > 0
    energy = float(np.max(res.strides["energy"]))
    for name in FIELDS:
        a = res.strides[name]
        b = np.array([r[name] for r in ref.strides])
        # works and energies against the energy scale, the rest against max(1, |value|)
        joules = name == "energy" or name.endswith("_work") or name == "damper_loss"
        scale = energy if joules else max(1.0, float(np.max(np.abs(b))))
        assert np.max(np.abs(a - b)) <= tol * scale, name
    assert list(res.strides["liftoff_event"]) == [r["liftoff_event"] for r in ref.strides]


@pytest.mark.parametrize(("rest_law", "stiff_law", "roll"), LAWS)
@pytest.mark.parametrize("centripetal", [True, False])
def test_clock_driven_against_scipy(rest_law, stiff_law, roll, centripetal):
    model = clock_model(
        rest_length_law=rest_law,
        stiffness_law=stiff_law,
        stiffness_decay=1.0,
        roll_speed=roll,
        centripetal=centripetal,
    )
    _compare(model, sl.InitialState(height=0.15, speed=0.5), 4)


@pytest.mark.parametrize(("rest_law", "stiff_law", "roll"), LAWS)
def test_conservative_against_scipy(rest_law, stiff_law, roll):
    leg = leg_from_keys(
        touchdown_angle=math.radians(20),
        stiffness=4200.0,
        radius=0.0675,
        rest_length_law=rest_law,
        stiffness_law=stiff_law,
        stiffness_decay=0.5 if stiff_law == "cosine" else 0.0,
        roll_speed=roll,
    )
    model = sl.ConservativeSLIP(mass=2.69, gravity=9.8, leg=leg)
    _compare(model, sl.InitialState(height=0.135, speed=0.7), 2)


def test_human_conservative_against_scipy(human):
    _compare(human, sl.InitialState(height=1.0, speed=5.0), 5)


@pytest.mark.parametrize(
    "rules",
    [
        sl.GaitRules(liftoff="zero-force"),
        sl.GaitRules(sweep_limit=math.radians(10)),
        sl.GaitRules(low_apex="touchdown-at-apex"),
    ],
)
def test_rules_against_scipy(rules):
    model = clock_model(rules=rules, damping_mode="velocity")
    _compare(model, sl.InitialState(height=0.15, speed=0.5), 4)


def test_touchdown_section_against_scipy():
    model = clock_model()
    initial = sl.InitialState(section="touchdown", speed=0.5, vertical_speed=-0.3)
    _compare(model, initial, 3)
