"""MuJoCo checks springleg: the one-leg SLIP stride by stride, and the PRBM C-leg's statics.

Bounds below were measured on the default settings (``OneLegSettings()``: m_f / M = 1e-3,
pinned foot, solref time constant 2e-4 s, solimp 0.99, step 2e-5 s) and are set at two to
six times the measured value (docs/crosscheck.md has the numbers).
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

import springleg as sl
from conftest import EXAMPLES, straight_leg

mujoco = pytest.importorskip("mujoco")

from springleg.analysis import legstiffness as ls  # noqa: E402
from springleg.anchor import (  # noqa: E402
    OneLegSettings,
    compare_strides,
    convergence,
    exact_force,
    fit_order,
    prbm_statics,
    simulate_oneleg,
    statics_stiffness,
)


@pytest.fixture(scope="module")
def human_cfg():
    return sl.load_config(EXAMPLES / "human.toml")


@pytest.fixture(scope="module")
def tripod_cfg():
    return sl.load_config(EXAMPLES / "edubot-tripod.toml")


@pytest.fixture(scope="module")
def prbm_leg():
    return sl.load_config(EXAMPLES / "edubot-prbm.toml").model.leg


def _vertical(h: float = 1.2):
    m, k, g, l0 = 80.0, 20000.0, 9.81, 1.0
    return sl.ConservativeSLIP(mass=m, gravity=g, leg=straight_leg(0.0, k, l0)), h


def test_free_fall_to_touchdown():
    """Flight (eq. 1): the foot reaches the ground after sqrt(2 (h - l0) / g), to a step."""
    model, h = _vertical()
    s = OneLegSettings()
    res = simulate_oneleg(model, sl.InitialState(height=h, speed=0.0), 1, s)
    assert res.outcome is sl.Outcome.STRIDE_LIMIT
    t = math.sqrt(2.0 * (h - 1.0) / model.gravity)
    # semi-implicit Euler falls ahead by g h t / 2 in height: about one step in time
    assert res.strides["touchdown_time"][0] == pytest.approx(t, abs=2.0 * s.timestep)
    assert res.strides["apex_speed"][0] == 0.0


def test_vertical_bounce_closed_form():
    """A vertical hop on the spring: stance time (2 pi - 2 psi) / w, tan psi = v0 / (w d),
    d = M g / k (pi sqrt(M/k) without gravity); the apex returns to the start."""
    model, h = _vertical()
    m, g, k = model.mass, model.gravity, 20000.0
    w, d = math.sqrt(k / m), m * g / k
    v0 = math.sqrt(2.0 * g * (h - 1.0))
    t_stance = (2.0 * math.pi - 2.0 * math.atan2(v0, w * d)) / w
    res = simulate_oneleg(model, sl.InitialState(height=h, speed=0.0), 2)
    # measured: 8.8e-6 s of 0.26 s and 3e-6 m a stride
    np.testing.assert_allclose(res.strides["stance_time"], t_stance, atol=3e-5)
    np.testing.assert_allclose(res.strides["apex_height"][0], h, atol=1e-5)


def test_conservative_strides_agree(human_cfg):
    """Human-scale conservative SLIP (examples/human.toml), three strides."""
    cmp = compare_strides(human_cfg.model, human_cfg.initial, 3)
    assert cmp.outcome.ok
    # measured: 5.1e-6 m, 2.0e-5 m/s, 1.8e-5 s (1.1e-5 m, 2.9e-5 m/s, 1.8e-5 s over ten)
    assert np.max(np.abs(cmp.difference["apex_height"])) < 3e-5
    assert np.max(np.abs(cmp.difference["apex_speed"])) < 8e-5
    assert np.max(np.abs(cmp.difference["stance_time"])) < 5e-5


def test_clock_driven_strides_agree(tripod_cfg):
    """Edubot's tripod gait (examples/edubot-tripod.toml), clock-driven with the damper."""
    cmp = compare_strides(tripod_cfg.model, tripod_cfg.initial, 3)
    assert cmp.outcome.ok
    # measured: 1.4e-5 m, 1.3e-4 m/s, 3.1e-5 s (3.5e-5 m, 1.8e-4 m/s, 3.1e-5 s over ten)
    assert np.max(np.abs(cmp.difference["apex_height"])) < 1e-4
    assert np.max(np.abs(cmp.difference["apex_speed"])) < 5e-4
    assert np.max(np.abs(cmp.difference["stance_time"])) < 1e-4


def test_mujoco_defaults_are_far(human_cfg):
    """MuJoCo's stock contact (solref 0.02 s, 2 ms step) with a frictional foot of m_f / M =
    1e-2 is not the template: the comparison says so, by centimetres."""
    stock = OneLegSettings(
        foot_mass_ratio=1e-2,
        foot="contact",
        friction=1.0,
        timestep=2e-3,
        contact_timeconst=2e-2,
        contact_impedance=0.95,
    )
    cmp = compare_strides(human_cfg.model, human_cfg.initial, 1, stock)
    assert cmp.outcome.ok
    assert abs(cmp.difference["apex_height"][0]) > 1e-2


def test_order_fit_recovers_a_power_law():
    x = np.geomspace(1e-4, 1e-1, 5)
    assert fit_order(x, 3.0 * x**1.5) == pytest.approx(1.5, rel=1e-12)
    with pytest.raises(sl.SpringlegError, match="log-log"):
        fit_order(x, np.zeros(5))


@pytest.mark.parametrize(
    ("parameter", "values", "least_order", "bound"),
    [
        # m_f / M: the frictional foot slips while its normal load builds (order 1/2)
        ("foot_mass_ratio", [1e-1, 1e-2, 1e-3], 0.3, 5e-3),
        # the contact (and pin) time constant: order 2, measured 1.75-2.2
        ("contact_timeconst", [6e-3, 2e-3, 6e-4], 1.2, 5e-3),
        # the step with the time constant four steps: measured 1.3-1.5 down to 1.25e-5 s
        ("timestep", [1e-3, 2.5e-4, 1e-4], 1.2, 5e-3),
    ],
)
def test_convergence_conservative(human_cfg, parameter, values, least_order, bound):
    cv = convergence(human_cfg.model, human_cfg.initial, parameter, values)
    for c in ("apex_height", "apex_speed", "stance_time"):
        assert cv.order[c] > least_order, (c, cv.order[c])
        # falls at every step towards the limit
        assert np.all(np.diff(cv.difference[c]) < 0), (c, cv.difference[c])
    assert cv.difference["apex_height"][-1] < bound


def test_convergence_servo(tripod_cfg):
    """A velocity servo of rate w in place of the ideal motor: apex speed error ~ 1 / w."""
    cv = convergence(tripod_cfg.model, tripod_cfg.initial, "servo_rate")
    assert cv.order["apex_speed"] == pytest.approx(1.0, abs=0.2)
    assert cv.difference["apex_speed"][-1] < 0.03


@pytest.mark.slow
@pytest.mark.parametrize("parameter", ["contact_timeconst", "timestep"])
def test_convergence_clock_driven_full(tripod_cfg, parameter):
    cv = convergence(tripod_cfg.model, tripod_cfg.initial, parameter)
    assert cv.order["stance_time"] > 1.2
    assert cv.difference["stance_time"][-1] < 5e-4


@pytest.mark.slow
@pytest.mark.parametrize("parameter", ["foot_mass_ratio", "contact_timeconst", "timestep"])
def test_convergence_conservative_full(human_cfg, parameter):
    cv = convergence(human_cfg.model, human_cfg.initial, parameter)
    for c in ("apex_height", "apex_speed", "stance_time"):
        assert cv.order[c] > 0.3
    assert cv.difference["apex_height"][-1] < 2e-3


def test_refuses_what_it_does_not_cover(tripod_cfg, prbm_leg):
    with pytest.raises(sl.SpringlegError, match="half of contact_timeconst"):
        OneLegSettings(timestep=1e-3, contact_timeconst=1e-3)
    with pytest.raises(sl.SpringlegError, match="foot_mass_ratio"):
        OneLegSettings(foot_mass_ratio=0.9)
    prbm = dataclasses.replace(tripod_cfg.model, leg=prbm_leg)
    with pytest.raises(sl.SpringlegError, match="straight spring leg"):
        simulate_oneleg(prbm, tripod_cfg.initial)
    flat = dataclasses.replace(tripod_cfg.model, centripetal=False)
    with pytest.raises(sl.SpringlegError, match="centripetal"):
        compare_strides(flat, tripod_cfg.initial)


def test_low_apex_is_an_outcome(human_cfg):
    """A MuJoCo stride that cannot complete is a named outcome, not an exception."""
    res = simulate_oneleg(human_cfg.model, sl.InitialState(height=0.93, speed=0.5), 3)
    assert not res.outcome.ok
    assert res.n_strides < 3


# ---------------------------------------------------------------- the PRBM C-leg's statics
def test_prbm_statics_match_the_mechanism(prbm_leg):
    """MuJoCo's equilibrium is the pseudo-rigid mechanism's, in closed form."""
    res = prbm_statics(prbm_leg, np.linspace(2.0, 80.0, 6))
    np.testing.assert_allclose(res.exact, res.force, rtol=1e-6)
    f, r = exact_force(prbm_leg, res.alpha)
    np.testing.assert_allclose(r, res.length, rtol=1e-12)


def test_prbm_law_against_mujoco(prbm_leg):
    """springleg's law (eqs. 6-10) agrees at small compression and departs as the link
    turns, by the study's approximation (8): measured 0.23 % at 0.5 % of r_l, 5.6 % at 12 %."""
    res = prbm_statics(prbm_leg, [1.0, 23.6, 80.0])
    rel = res.law / res.force - 1.0
    assert abs(rel[0]) < 5e-3
    assert np.all(np.diff(np.abs(rel)) > 0)
    assert abs(rel[1]) < 0.1


@pytest.mark.parametrize("phi", [0.0, -0.2])
def test_prbm_stiffness_against_leg_stiffness(prbm_leg, phi):
    """The slider curve of `springleg leg-stiffness` (Figure 8) from MuJoCo's statics:
    measured within 7.5e-6 (phi = 0) and 1.7e-5 (phi = -0.2 rad)."""
    _, d = ls.slider_positions(prbm_leg)
    k_mj = statics_stiffness(prbm_leg, d[::3], phi)
    k_sl = ls.stiffness_vs_deflection(prbm_leg, d[::3], phi)
    np.testing.assert_allclose(k_mj, k_sl, rtol=1e-4)


# ---------------------------------------------------------------- the command
def test_cli_compares_and_writes(tmp_path, capsys):
    import json

    from springleg.cli import main

    out = tmp_path / "cc"
    argv = ["crosscheck", str(EXAMPLES / "human.toml"), "--out", str(out), "--no-sweeps"]
    assert main([*argv, "--strides", "2"]) == 0
    text = capsys.readouterr().out
    assert "apex height" in text
    summary = json.loads((out / "summary.json").read_text())
    assert summary["outcome"] == "stride_limit"
    assert summary["max_abs_difference"]["apex_height"] < 1e-4
    rows = (out / "strides.csv").read_text().splitlines()
    assert len(rows) == 3 and rows[0].startswith("stride,template_apex_height")


def test_cli_prbm_statics(tmp_path, capsys):
    import json

    from springleg.cli import main

    out = tmp_path / "st"
    assert main(["crosscheck", str(EXAMPLES / "edubot-prbm.toml"), "--out", str(out)]) == 0
    summary = json.loads((out / "summary.json").read_text())
    assert summary["exact_vs_mujoco_max"] < 1e-6
    assert summary["slider_vs_leg_stiffness_max"] < 1e-4
    assert (out / "statics.png").stat().st_size > 0


@pytest.mark.parametrize(
    ("extra", "message"),
    [
        (["--timestep", "1e-3"], "half of contact_timeconst"),
        (["--foot-mass-ratio", "2"], "foot_mass_ratio"),
    ],
)
def test_cli_bad_settings_one_line_exit_2(tmp_path, capsys, extra, message):
    from springleg.cli import main

    argv = ["crosscheck", str(EXAMPLES / "human.toml"), "--out", str(tmp_path / "x")]
    assert main([*argv, "--no-sweeps", *extra]) == 2
    err = capsys.readouterr().err
    assert message in err and len(err.strip().splitlines()) == 1


@pytest.mark.parametrize(
    ("config", "message"),
    [
        # a C-leg rest-length law: outside the one-leg check
        ("edubot-rolling.toml", "straight spring leg"),
        # the study's literal gait stops after one stride in the template itself
        ("edubot.toml", "the template ran 1 of 3 strides"),
    ],
)
def test_cli_refuses_what_it_cannot_compare(tmp_path, capsys, config, message):
    from springleg.cli import main

    argv = ["crosscheck", str(EXAMPLES / config), "--out", str(tmp_path / "x")]
    code = main([*argv, "--no-sweeps"])
    err = capsys.readouterr().err.strip().splitlines()
    # one error line, last; before it only the config's warnings (keys with no effect)
    assert code == 2 and message in err[-1] and err[-1].startswith("springleg: error:"), err
    assert all(line.startswith("springleg: warning:") for line in err[:-1]), err
    assert not (tmp_path / "x").exists()


def test_cli_rerun_rewrites_without_a_resume_note(tmp_path, capsys):
    from springleg.cli import main

    argv = ["crosscheck", str(EXAMPLES / "human.toml"), "--out", str(tmp_path / "cc")]
    assert main([*argv, "--no-sweeps", "--strides", "1"]) == 0
    first = (tmp_path / "cc" / "strides.csv").read_text()
    capsys.readouterr()
    assert main([*argv, "--no-sweeps", "--strides", "1"]) == 0
    assert "nothing to redo" not in capsys.readouterr().err
    # the same engine on the same input: the same strides, to the last digit
    assert (tmp_path / "cc" / "strides.csv").read_text() == first
