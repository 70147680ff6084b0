"""Exact cases: ballistic flight, the vertical spring-mass bounce, the damped vertical hopper."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.optimize import brentq

import springleg as sl
from conftest import vertical_hopper
from springleg.engine.reference import simulate_reference


def test_flight_matches_closed_form(human):
    h0, v0 = 1.0, 5.0
    res = sl.simulate(human, sl.InitialState(height=h0, speed=v0), strides=3)
    s = res.strides
    g, y_td = human.gravity, human.touchdown_height
    # apex -> touchdown: y = h - g t^2 / 2 (eq. 1)
    assert s["touchdown_time"][0] == pytest.approx(math.sqrt(2 * (h0 - y_td) / g), rel=1e-13)
    assert s["touchdown_vy"][0] == pytest.approx(-math.sqrt(2 * g * (h0 - y_td)), rel=1e-13)
    assert s["touchdown_x"][0] == pytest.approx(v0 * s["touchdown_time"][0], rel=1e-13)
    # liftoff -> apex: rise time vy/g, height gain vy^2/(2g), horizontal speed unchanged
    vy = s["liftoff_vy"]
    np.testing.assert_allclose(s["apex_time"] - s["liftoff_time"], vy / g, rtol=1e-13)
    np.testing.assert_allclose(s["apex_height"] - s["liftoff_y"], vy**2 / (2 * g), rtol=1e-12)
    np.testing.assert_array_equal(s["apex_speed"], s["liftoff_vx"])
    # and the reference path, which integrates flight numerically, agrees
    ref = simulate_reference(human, sl.InitialState(height=h0, speed=v0), 1)
    assert ref.strides[0]["touchdown_time"] == pytest.approx(s["touchdown_time"][0], rel=1e-10)


def _bounce_closed_form(m, k, g, l0, v0):
    """Vertical spring-mass stance from touchdown at speed v0 (down) to liftoff.

    z = y - (l0 - m g / k) obeys z'' = -w^2 z; z(0) = d = m g / k, z'(0) = -v0.
    Liftoff at z = d rising: t = (2 pi - 2 psi) / w with tan(psi) = v0 / (w d).
    """
    w = math.sqrt(k / m)
    d = m * g / k
    psi = math.atan2(v0, w * d)
    return (2 * math.pi - 2 * psi) / w, d + math.hypot(d, v0 / w)


def test_vertical_bounce_closed_form():
    m, k, g, l0, h = 80.0, 20000.0, 9.81, 1.0, 1.2
    leg = sl.LegParameters(touchdown_angle=0.0, stiffness=k, rest_length=l0)
    model = sl.ConservativeSLIP(mass=m, gravity=g, leg=leg)
    res = sl.simulate(model, sl.InitialState(height=h, speed=0.0), strides=5)
    assert res.outcome is sl.Outcome.STRIDE_LIMIT
    s = res.strides
    # each stride against the closed form from its own starting apex
    start = np.concatenate([[h], s["apex_height"][:-1]])
    for i, h_i in enumerate(start):
        v0 = math.sqrt(2 * g * (h_i - l0))
        t_stance, max_comp = _bounce_closed_form(m, k, g, l0, v0)
        assert s["stance_time"][i] == pytest.approx(t_stance, rel=1e-9)
        assert s["liftoff_vy"][i] == pytest.approx(v0, rel=1e-9)
        assert s["apex_height"][i] == pytest.approx(h_i, rel=1e-9)
        # the cubic through each step's ends approximates the deepest compression
        assert s["max_compression"][i] == pytest.approx(max_comp, rel=1e-3)
    assert np.all(s["apex_speed"] == 0.0)


def test_damped_vertical_hopper_closed_form():
    """Clock-driven model with phi' = 0 at phi = 0: a damped oscillator with gravity."""
    m, k, b, g, l0, h = 2.69, 4200.0, 3.0, 9.8, 0.135, 0.15
    model = vertical_hopper(m, k, b, g, l0)
    res = sl.simulate(model, sl.InitialState(height=h, speed=0.0), strides=1)
    v0 = math.sqrt(2 * g * (h - l0))
    zeta = b / (2 * math.sqrt(k * m))
    wn = math.sqrt(k / m)
    wd = wn * math.sqrt(1 - zeta**2)
    d = m * g / k
    c1, c2 = d, (-v0 + zeta * wn * d) / wd

    def z(t):
        return math.exp(-zeta * wn * t) * (c1 * math.cos(wd * t) + c2 * math.sin(wd * t))

    def zdot(t):
        e = math.exp(-zeta * wn * t)
        return e * (
            (-zeta * wn) * (c1 * math.cos(wd * t) + c2 * math.sin(wd * t))
            + wd * (-c1 * math.sin(wd * t) + c2 * math.cos(wd * t))
        )

    # liftoff: y back at l0, i.e. z = d, on the way up (after the bottom, near half a period)
    t_lo = brentq(lambda t: z(t) - d, 0.5 * math.pi / wd, 1.5 * math.pi / wd, xtol=1e-15)
    assert res.strides["stance_time"][0] == pytest.approx(t_lo, rel=1e-10)
    # liftoff speed is small (0.06 m/s): compare against the touchdown speed scale
    assert res.strides["liftoff_vy"][0] == pytest.approx(zdot(t_lo), abs=1e-9 * v0)
    # the damper loss equals the energy lost: E_td - E_lo (no motor work at phi' = 0)
    s = res.strides
    assert s["motor_work"][0] == pytest.approx(0.0, abs=1e-12)
    lost = s["energy_after_touchdown"][0] - s["liftoff_energy"][0]
    assert s["damper_loss"][0] == pytest.approx(lost, abs=1e-9 * s["energy_after_touchdown"][0])
