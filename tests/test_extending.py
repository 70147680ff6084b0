"""The worked example of docs/extending.md, run end to end and checked against physics.

The page's Python blocks run in one namespace (as tests/test_docs.py runs them); the checks
here go beyond the page's own: the law at zero gain against the compiled constant law (two
integrators), the compiled engine against the reference path on the new law, energy
conserved when the law does not depend on the leg angle, the exact Jacobian's check able to
fail, and the config row.
"""

from __future__ import annotations

import math
import re

import numpy as np
import pytest

import springleg as sl
from conftest import ROOT
from springleg.analysis.jacobian import apex_jacobian_saltation
from springleg.engine.reference import simulate_reference
from springleg.io import config

PAGE = ROOT / "docs" / "extending.md"
START = sl.InitialState(height=1.0, speed=5.0)


@pytest.fixture(scope="module")
def page():
    """The namespace the page's Python blocks leave (they assert as they go)."""
    blocks = re.findall(r"^```python\s*\n(.*?)^```", PAGE.read_text(), re.S | re.M)
    assert len(blocks) >= 3
    ns: dict = {"__name__": "extending"}
    for code in blocks:
        exec(compile(code, str(PAGE), "exec", dont_inherit=True), ns)  # noqa: S102
    return ns


def _runner(law):
    leg = sl.SpringLeg(
        touchdown_angle=math.radians(22),
        rest_length=sl.ConstantRestLength(length=1.0),
        stiffness=law,
    )
    return sl.ConservativeSLIP(mass=80.0, leg=leg)


def test_the_law_at_zero_gain_is_the_compiled_constant_law(page):
    """Reference path (scipy, the new class) against the compiled engine (the built-in law):
    the same runner to 1e-9 m over three strides."""
    law = page["LinearStiffness"](stiffness=2.0e4, gain=0.0)
    ref = simulate_reference(_runner(law), START, 3)
    res = sl.simulate(_runner(sl.ConstantStiffness(stiffness=2.0e4)), START, 3)
    assert res.n_strides == len(ref.strides) == 3
    for name in ("apex_height", "apex_speed", "stance_time"):
        b = np.array([s[name] for s in ref.strides])
        np.testing.assert_allclose(res.strides[name], b, rtol=0, atol=1e-9)


def test_energy_is_conserved_when_the_law_does_not_depend_on_the_angle(page):
    Law = page["LinearStiffness"]
    still, stiffening = _runner(Law(stiffness=2.0e4)), _runner(Law(stiffness=2.0e4, gain=0.5))
    assert still.conserves_energy and not stiffening.conserves_energy
    e0 = START.energy(still)
    energies = [s["energy"] for s in simulate_reference(still, START, 3).strides]
    np.testing.assert_allclose(energies, e0, rtol=1e-10)
    gained = [s["energy"] for s in simulate_reference(stiffening, START, 3).strides]
    assert np.all(np.diff([e0, *gained]) > 1.0)  # J per stride: the law does work


def test_the_exact_jacobian_reads_the_laws_slope(page):
    """The page's exact Jacobian agrees with finite differences of the reference map; without
    the law's angle dependence (gain 0, same k at touchdown) it is a different matrix, so the
    agreement is not an accident of a slope that does not matter."""
    J = apex_jacobian_saltation(page["runner"], 1.0, 5.0)[0]
    assert np.linalg.norm(J - page["J_fd"]) < 1e-6 * np.linalg.norm(J)
    flat = page["LinearStiffness"](stiffness=2.0e4, gain=0.0)
    J_flat = apex_jacobian_saltation(_runner(flat), 1.0, 5.0)[0]
    assert np.linalg.norm(J_flat - page["J_fd"]) > 1e-2 * np.linalg.norm(J)


def test_the_compiled_engine_and_the_reference_path_agree_on_the_new_law(page):
    """Two integrators (the compiled DOP853 engine, scipy's) over the kernel's equation."""
    ref = simulate_reference(page["runner"], START, 3)
    res = sl.simulate(page["runner"], START, 3)
    assert res.n_strides == len(ref.strides) == 3
    for name in ("apex_height", "apex_speed", "stance_time", "spring_work"):
        np.testing.assert_allclose(
            res.strides[name], [s[name] for s in ref.strides], rtol=1e-8, atol=1e-9
        )


def test_the_law_is_refused_where_it_would_reach_zero_stiffness(page):
    law = page["LinearStiffness"](stiffness=2.0e4, gain=-0.8)
    with pytest.raises(sl.SpringlegError, match="stiffness_gain -0.8 makes k reach zero"):
        _runner(law)  # the conservative leg may sweep to 90 degrees
    with pytest.raises(sl.SpringlegError, match="stiffness must be > 0"):
        page["LinearStiffness"](stiffness=0.0)


def test_one_config_row_names_the_law(page, monkeypatch):
    Law = page["LinearStiffness"]
    row = (Law, {"stiffness": "stiffness", "stiffness_gain": "gain"})
    monkeypatch.setitem(config.STIFFNESS_LAWS, "linear", row)
    monkeypatch.setitem(config.SCHEMA["leg"], "stiffness_gain", config.NUMBER)  # the row's key
    text = (ROOT / "examples" / "human.toml").read_text()
    text = text.replace("[leg]", '[leg]\nstiffness_law = "linear"\nstiffness_gain = 0.5', 1)
    cfg = config.parse_config(text)
    assert cfg.model.leg.stiffness == Law(stiffness=cfg.model.leg.stiffness.stiffness, gain=0.5)
    assert config.parse_config(config.dump_config(cfg.model, cfg.initial)).model == cfg.model
    with pytest.raises(sl.ConfigError, match="stiffness_gain applies to stiffness_law 'linear'"):
        config.parse_config(text.replace('stiffness_law = "linear"', ""))
