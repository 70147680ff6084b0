from __future__ import annotations

import math
import os
from pathlib import Path

import pytest
from hypothesis import settings

import springleg as sl

# property tests draw the same cases on every machine (a failure is reproducible and CI is
# deterministic); HYPOTHESIS_PROFILE=explore draws new cases on each run
settings.register_profile("default", derandomize=True, deadline=None)
settings.register_profile("explore", derandomize=False, deadline=None)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "default"))

# the engine's notes while it compiles (stderr) would change what the command-line tests read
# on stderr depending on which test first needs a kernel; test_engine_v2 checks the notes
os.environ["SPRINGLEG_COMPILE_NOTE"] = "0"

ROOT = Path(__file__).resolve().parents[1]
EXAMPLES = ROOT / "examples"


@pytest.fixture
def edubot_config():
    return sl.load_config(EXAMPLES / "edubot.toml")


@pytest.fixture
def tripod_config():
    return sl.load_config(EXAMPLES / "edubot-tripod.toml")


@pytest.fixture(scope="session")
def human():
    """Human-scale conservative SLIP (80 kg, l0 = 1 m, k = 20 kN/m, 22 degrees)."""
    leg = sl.LegParameters(touchdown_angle=math.radians(22.0), stiffness=20000.0, rest_length=1.0)
    return sl.ConservativeSLIP(mass=80.0, gravity=9.81, leg=leg)


def clock_model(**kw):
    """Edubot-like clock-driven model (tripod stiffness) with keyword overrides."""
    leg_kw = {
        "touchdown_angle": math.radians(20.0),
        "stiffness": 4200.0,
        "radius": 0.0675,
    }
    for key in list(kw):
        if key in (
            "touchdown_angle",
            "stiffness",
            "rest_length",
            "radius",
            "rest_length_law",
            "stiffness_law",
            "stiffness_decay",
            "roll_speed",
        ):
            leg_kw[key] = kw.pop(key)
    model_kw = {"mass": 2.69, "gravity": 9.8, "damping": 10.0, "sweep_rate": 4.19}
    model_kw.update(kw)
    return sl.ClockDrivenSLIP(leg=sl.LegParameters(**leg_kw), **model_kw)


def vertical_hopper(m, k, b, g, l0):
    """Clock-driven model that neither sweeps nor leans: a damped vertical hopper."""
    return clock_model(
        touchdown_angle=0.0,
        stiffness=k,
        rest_length=l0,
        radius=None,
        damping=b,
        sweep_rate=0.0,
        mass=m,
        gravity=g,
    )
