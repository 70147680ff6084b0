from __future__ import annotations

import math
import os
import signal
from pathlib import Path

import pytest
from hypothesis import settings

import springleg as sl
from springleg.io.config import leg_from_keys

# property tests draw the same cases on every machine (a failure is reproducible and CI is
# deterministic); HYPOTHESIS_PROFILE=explore draws new cases on each run
settings.register_profile("default", derandomize=True, deadline=None)
settings.register_profile("explore", derandomize=False, deadline=None)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "default"))

# a suite started with SIGINT ignored (a background job of a non-interactive shell) could not
# test Ctrl-C: give it Python's own handler back (its subprocesses then get the default)
if signal.getsignal(signal.SIGINT) is signal.SIG_IGN:
    signal.signal(signal.SIGINT, signal.default_int_handler)

# the engine's notes while it compiles (stderr) would change what the command-line tests read
# on stderr depending on which test first needs a kernel; test_engine_v2 checks the notes
os.environ["SPRINGLEG_COMPILE_NOTE"] = "0"
# every call runs compiled, so that which code computed a result never depends on timing (the
# plain stand-in is tested on its own, in test_engine_v2)
os.environ["SPRINGLEG_PLAIN_STANDIN"] = "0"

ROOT = Path(__file__).resolve().parents[1]
EXAMPLES = ROOT / "examples"


@pytest.fixture
def edubot_config():
    return sl.load_config(EXAMPLES / "edubot.toml")


@pytest.fixture
def tripod_config():
    return sl.load_config(EXAMPLES / "edubot-tripod.toml")


def straight_leg(touchdown_angle, stiffness, rest_length, **kw):
    """A straight spring leg: constant rest length (m) and stiffness (N/m)."""
    return sl.SpringLeg(
        touchdown_angle=touchdown_angle,
        rest_length=sl.ConstantRestLength(length=rest_length),
        stiffness=sl.ConstantStiffness(stiffness=stiffness),
        **kw,
    )


@pytest.fixture(scope="session")
def human():
    """Human-scale conservative SLIP (80 kg, l0 = 1 m, k = 20 kN/m, 22 degrees)."""
    leg = straight_leg(math.radians(22.0), 20000.0, 1.0)
    return sl.ConservativeSLIP(mass=80.0, gravity=9.81, leg=leg)


def clock_model(**kw):
    """Edubot-like clock-driven model (tripod stiffness) with keyword overrides; the leg's
    keys as a config's [leg] table names them (laws by name, through the config's table)."""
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
            "foot_motion",
        ):
            leg_kw[key] = kw.pop(key)
    model_kw = {"mass": 2.69, "gravity": 9.8, "damping": 10.0, "sweep_rate": 4.19}
    model_kw.update(kw)
    if leg_kw.get("radius") is None:
        leg_kw.pop("radius", None)
    if leg_kw.get("stiffness_law") != "cosine":  # C2 is a parameter of the cosine law only
        leg_kw.pop("stiffness_decay", None)
    return sl.ClockDrivenSLIP(leg=leg_from_keys(**leg_kw), **model_kw)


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
