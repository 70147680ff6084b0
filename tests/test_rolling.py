"""Exact rolling contact of the rigid half circle (foot_motion = "roll")."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

import springleg as sl
from springleg._kernels import elastic, tags
from springleg._kernels.families import clock
from springleg.cli import main
from springleg.engine.reference import simulate_reference
from springleg.errors import SpringlegError

R_L = 0.0675


def rolling_model(rest="c-leg-toe", law="cosine", **kw):
    leg = sl.LegParameters(
        touchdown_angle=math.radians(25),
        stiffness=2269.0,
        radius=R_L,
        rest_length_law=rest,
        stiffness_law=law,
        stiffness_decay=0.5 if law == "cosine" else 0.0,
        foot_motion="roll",
    )
    base = {"mass": 2.69, "gravity": 9.8, "damping": 10.0, "sweep_rate": 8.0, "leg": leg}
    base.update(kw)
    return sl.ClockDrivenSLIP(**base)


def test_rigid_rolling_matches_the_elastica_legs_unloaded_kinematics():
    """At zero load the rolling chord (angle, foot travel, eq. 5's length) puts the hip where
    the elastica leg's rigid rolling puts it, with the same velocity, on either side of the
    toe: two derivations of the same kinematics."""
    m = rolling_model()
    P = m.pack()
    law = tags.law(m.leg.law_kind)
    phi_td = -m.leg.touchdown_angle
    w = m.sweep_rate
    foot0 = 0.3
    origin = foot0 - R_L * (math.pi + 2 * phi_td)  # the rolling origin of the elastica leg
    t_toe = -2 * phi_td / w
    for t in np.linspace(0.0, 1.6 * t_toe, 17):
        phi, phid, vf, travel = clock.sweep(law, P, phi_td, t)
        l0, dl0 = m.leg.rest_length_at(phi), None
        hip = np.array([foot0 + travel + l0 * math.sin(phi), l0 * math.cos(phi)])
        dl0 = (m.leg.rest_length_at(phi + 1e-7) - m.leg.rest_length_at(phi - 1e-7)) / 2e-7
        vel = np.array(
            [
                vf + dl0 * phid * math.sin(phi) + l0 * phid * math.cos(phi),
                dl0 * phid * math.cos(phi) - l0 * phid * math.sin(phi),
            ]
        )
        k = elastic.kinematics(P, phi_td, t)
        assert k[0] == pytest.approx(2 * phi_td + w * t, abs=1e-12)  # psi, the leg's rotation
        hx, hy, hx1, hy1 = k[6], k[7], k[8], k[9]
        np.testing.assert_allclose(hip, [origin + R_L * hx, R_L * hy], atol=1e-12)
        np.testing.assert_allclose(vel, [R_L * hx1 * w, R_L * hy1 * w], atol=1e-7)
        if t < t_toe:  # the contact advances r_l per radian of leg rotation
            assert travel == pytest.approx(R_L * w * t, rel=1e-12)
            assert phid == pytest.approx(0.5 * w)
        else:
            assert travel == pytest.approx(R_L * w * t_toe, rel=1e-12)
            assert phid == pytest.approx(w)


@pytest.mark.parametrize(("rest", "law"), [("c-leg-toe", "cosine"), ("c-leg", "constant")])
def test_compiled_rolling_agrees_with_scipy(rest, law):
    m = rolling_model(rest, law)
    ini = sl.InitialState(height=0.16, speed=0.7)
    res = sl.simulate(m, ini, 3)
    ref = simulate_reference(m, ini, 3)
    assert res.outcome is ref.outcome
    n = min(res.n_strides, len(ref.strides))
    assert n >= 1
    for key in ("apex_height", "apex_speed", "motor_work", "liftoff_x"):
        np.testing.assert_allclose(
            res.strides[key][:n], [s[key] for s in ref.strides[:n]], rtol=0, atol=1e-8
        )


def test_rolling_energy_balance_and_no_slide_work():
    """Body energy gained in stance = motor work (the toe impulse and the contact's power
    included) + spring work - damper loss; the ground does no work on a rolling contact."""
    m = rolling_model()
    r = sl.simulate(m, sl.InitialState(height=0.16, speed=0.7), 4)
    s = r.strides
    assert r.n_strides >= 2
    gain = s["liftoff_energy"] - s["energy_after_touchdown"]
    budget = s["motor_work"] + s["spring_work"] - s["damper_loss"]
    np.testing.assert_allclose(budget, gain, rtol=0, atol=1e-9 * float(np.max(s["energy"])))
    assert np.all(s["slide_work"] == 0.0)


def test_unloaded_leg_feels_no_impulse_at_the_toe():
    """The toe impulse is -C1 delta / 2 along e_phi: zero for an uncompressed leg, and its
    energy matches the velocity jump."""
    m = rolling_model()
    P = m.pack()
    assert clock.toe_impulse(P, 2 * R_L) == pytest.approx(0.0, abs=1e-15)
    r = 2 * R_L - 0.01
    before, after = R_L * 8.0 + r * 4.0, r * 8.0
    assert clock.toe_impulse(P, r) == pytest.approx(0.5 * 2.69 * (after**2 - before**2))


def test_rolling_gait_is_the_fixed_point_the_simulation_settles_on():
    """Newton on the return map and 60 simulated strides find the same stable gait."""
    from springleg.analysis.fixedpoints import find_fixed_point

    m = rolling_model(sweep_rate=5.0)
    r = sl.simulate(m, sl.InitialState(height=0.16, speed=0.6), 60)
    assert r.n_strides == 60
    settled = [r.strides["apex_height"][-1], r.strides["apex_speed"][-1]]
    fp = find_fixed_point(m, [0.2, 0.55])
    assert fp.converged and fp.stable and fp.jacobian_method == "finite-difference"
    np.testing.assert_allclose([fp.apex_height, fp.apex_speed], settled, atol=1e-8)


def test_bad_rolling_legs(tmp_path):
    with pytest.raises(SpringlegError, match="needs a C-leg"):
        sl.LegParameters(touchdown_angle=0.3, stiffness=1e3, rest_length=0.1, foot_motion="roll")
    with pytest.raises(SpringlegError, match="remove roll_speed"):
        dataclasses.replace(rolling_model().leg, roll_speed=0.1)
    with pytest.raises(SpringlegError, match="foot_motion"):
        dataclasses.replace(rolling_model().leg, foot_motion="skid")
    with pytest.raises(SpringlegError, match="clock-driven"):
        sl.ConservativeSLIP(mass=1.0, leg=rolling_model().leg)
    cfg = tmp_path / "bad.toml"
    cfg.write_text(
        "[model]\ntype = 'clock-driven'\nmass = 2.69\nsweep_rate = 8.0\n"
        "[leg]\ntouchdown_angle_deg = 25\nstiffness = 2269\nradius = 0.0675\n"
        "rest_length_law = 'c-leg-toe'\nfoot_motion = 'rol'\n"
        "[initial]\nheight = 0.16\nspeed = 0.7\n"
    )
    assert main(["simulate", str(cfg), "--strides", "2"]) == 2


def test_parameter_slots_do_not_collide():
    """Each named slot of the kernel parameter vector is its own, but for the PRBM's
    leg-angle grid, which shares the elastica table's grid slots (a leg has one law)."""
    from springleg._kernels import layout as L

    slots = {k: v for k, v in vars(L).items() if k.startswith("P_") and isinstance(v, int)}
    grid = range(L.P_EL_GRID, L.P_EL_GRID + 9)
    seen: dict[int, str] = {}
    for name, i in slots.items():
        assert 0 <= i < L.N_P, name
        if name.startswith("P_PHI_"):
            assert i in grid, name
            continue
        width = {"P_EL_GRID": 9, "P_EL_INV": 4}.get(name, 1)
        for j in range(i, i + width):
            assert j not in seen, f"{name} and {seen.get(j)} share slot {j}"
            seen[j] = name
