"""Periodic gaits: fixed points, Jacobians, multipliers."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest

import springleg as sl
from conftest import clock_model, straight_leg, vertical_hopper
from springleg.analysis.fixedpoints import find_fixed_point, find_fixed_points
from springleg.analysis.jacobian import apex_jacobian_saltation, fd_jacobian, saltation_jacobian
from springleg.analysis.returnmap import ReturnMap
from springleg.io.config import leg_from_keys


@pytest.fixture(scope="module")
def human_fp():
    leg = straight_leg(math.radians(22.0), 20000.0, 1.0)
    model = sl.ConservativeSLIP(mass=80.0, gravity=9.81, leg=leg)
    return model, find_fixed_point(model, (1.0, 5.0))


def test_fixed_point_maps_to_itself_through_simulate(human_fp, tripod_config):
    for model, fp in (
        human_fp,
        (tripod_config.model, find_fixed_point(tripod_config.model, (0.14, 0.5))),
    ):
        assert fp.converged and fp.residual <= 1e-10
        res = sl.simulate(model, sl.InitialState(height=fp.apex_height, speed=fp.apex_speed), 3)
        np.testing.assert_allclose(res.strides["apex_height"], fp.apex_height, rtol=1e-9)
        np.testing.assert_allclose(res.strides["apex_speed"], fp.apex_speed, rtol=1e-9)


def test_human_gait_is_self_stable(human_fp):
    """Seyfarth, Geyer, Guenther and Blickhan (2002), "A movement criterion for running",
    J. Biomech. 35: 649-655: an 80 kg, 1 m, 20 kN/m spring-mass runner at 5 m/s is
    self-stable for angles of attack near 68 degrees from the ground (22 from the vertical)."""
    _, fp = human_fp
    assert fp.stable and len(fp.multipliers) == 1
    assert abs(fp.multipliers[0]) < 1


def test_unit_multiplier_on_the_full_conservative_map(human_fp):
    model, fp = human_fp
    full = ReturnMap(model)
    x = np.array([fp.apex_height, fp.apex_speed])
    ev = np.sort(np.linalg.eigvals(saltation_jacobian(full, x)).real)
    assert ev[1] == pytest.approx(1.0, abs=1e-8)  # the energy direction
    assert ev[0] == pytest.approx(fp.multipliers[0].real, abs=1e-8)  # the reduced multiplier


def test_multipliers_do_not_depend_on_the_section(human_fp, tripod_config):
    model, fp = human_fp
    td = find_fixed_point(model, (fp.apex_height, fp.apex_speed), section="touchdown")
    assert td.converged
    assert td.multipliers[0].real == pytest.approx(fp.multipliers[0].real, abs=1e-8)
    a = find_fixed_point(tripod_config.model, (0.14, 0.5))
    b = find_fixed_point(tripod_config.model, (0.14, 0.5), section="touchdown")
    assert b.apex_height == pytest.approx(a.apex_height, rel=1e-9)
    np.testing.assert_allclose(
        sorted(np.abs(a.multipliers)), sorted(np.abs(b.multipliers)), atol=1e-8
    )


CASES = list(
    itertools.product(
        ["constant", "c-leg"], ["constant", "cosine"], [0.0, 0.04], ["rest-length", "zero-force"]
    )
)


@pytest.mark.parametrize(("rest", "stiff", "roll", "rule"), CASES)
@pytest.mark.parametrize("section", ["apex", "touchdown"])
def test_saltation_and_finite_difference_jacobians_agree_clock(rest, stiff, roll, rule, section):
    model = clock_model(
        rest_length_law=rest,
        stiffness_law=stiff,
        stiffness_decay=1.0,
        roll_speed=roll,
        rules=sl.GaitRules(liftoff=rule),
    )
    rmap = ReturnMap(model, section=section)
    x = rmap.from_apex([[0.15, 0.5]])[0]
    Js, Jf = saltation_jacobian(rmap, x), fd_jacobian(rmap, x)
    assert np.linalg.norm(Js - Jf) <= 1e-6 * np.linalg.norm(Js)


@pytest.mark.parametrize(("rest", "stiff", "roll", "rule"), CASES)
def test_saltation_and_finite_difference_jacobians_agree_conservative(rest, stiff, roll, rule):
    leg = leg_from_keys(
        touchdown_angle=math.radians(20),
        stiffness=4200.0,
        radius=0.0675,
        rest_length_law=rest,
        stiffness_law=stiff,
        stiffness_decay=0.5 if stiff == "cosine" else 0.0,
        roll_speed=roll,
    )
    model = sl.ConservativeSLIP(mass=2.69, gravity=9.8, leg=leg, rules=sl.GaitRules(liftoff=rule))
    rmap = ReturnMap(model)
    x = np.array([0.135, 0.7])
    Js, Jf = saltation_jacobian(rmap, x), fd_jacobian(rmap, x)
    assert np.linalg.norm(Js - Jf) <= 1e-6 * np.linalg.norm(Js)


def test_saltation_jacobian_with_sweep_limit_and_damper_readings():
    for kw in (
        {"rules": sl.GaitRules(sweep_limit=math.radians(8))},
        {"damping_mode": "velocity"},
        {"centripetal": False},
    ):
        model = clock_model(**kw)
        rmap = ReturnMap(model)
        x = np.array([0.15, 0.5])
        _, ended = apex_jacobian_saltation(model, *x)
        Js, Jf = saltation_jacobian(rmap, x), fd_jacobian(rmap, x)
        assert np.linalg.norm(Js - Jf) <= 1e-6 * np.linalg.norm(Js), (kw, ended)


def test_damped_hopper_map_derivative_closed_form():
    """d h'/d h of a damped vertical hopper (phi' = 0 at phi = 0), derived in closed form.

    Stance: z = y - (l0 - d), d = M g / k, z'' + 2 zeta wn z' + wn^2 z = 0, z(0) = d,
    z'(0) = -v0, v0 = sqrt(2 g (h - l0)).  Liftoff at z = d rising, time T(v0); the
    implicit-function theorem gives dT/dv0 = -(dz/dv0) / z'(T), and the liftoff speed
    u = z'(T) has du/dv0 = dz'/dv0 + z''(T) dT/dv0; h' = l0 + u^2 / (2 g).
    """
    from scipy.optimize import brentq

    m, k, b, g, l0, h = 2.69, 4200.0, 3.0, 9.8, 0.135, 0.15
    model = vertical_hopper(m, k, b, g, l0)
    zeta = b / (2 * math.sqrt(k * m))
    wn = math.sqrt(k / m)
    wd = wn * math.sqrt(1 - zeta**2)
    d = m * g / k
    v0 = math.sqrt(2 * g * (h - l0))
    c2 = (-v0 + zeta * wn * d) / wd

    def z(t):
        return math.exp(-zeta * wn * t) * (d * math.cos(wd * t) + c2 * math.sin(wd * t))

    def zd(t):
        e = math.exp(-zeta * wn * t)
        return e * (
            -zeta * wn * (d * math.cos(wd * t) + c2 * math.sin(wd * t))
            + wd * (-d * math.sin(wd * t) + c2 * math.cos(wd * t))
        )

    T = brentq(lambda t: z(t) - d, 0.5 * math.pi / wd, 1.5 * math.pi / wd, xtol=1e-15)
    e = math.exp(-zeta * wn * T)
    dz_dv0 = -e * math.sin(wd * T) / wd
    dzd_dv0 = -e * (-zeta * wn * math.sin(wd * T) + wd * math.cos(wd * T)) / wd
    zdd = -2 * zeta * wn * zd(T) - wn**2 * z(T)
    dT = -dz_dv0 / zd(T)
    u = zd(T)
    du = dzd_dv0 + zdd * dT
    expected = (u / g) * du * (g / v0)
    J, ended = apex_jacobian_saltation(model, h, 0.0)
    assert ended == "liftoff"
    assert J[0, 0] == pytest.approx(expected, rel=1e-9)
    assert 0 < expected < 1  # the damper contracts the hop height


def test_mesh_search_finds_both_gaits_of_the_human_runner(human_fp):
    model, fp = human_fp
    e = fp.energy
    top = e / (model.mass * model.gravity)
    fps = find_fixed_points(model, [(model.touchdown_height + 1e-6, top - 1e-6)], energy=e)
    assert len(fps) == 2
    assert [p.stable for p in fps] == [True, False]
    assert fps[0].apex_height == pytest.approx(fp.apex_height, rel=1e-9)
    assert all(p.residual <= 1e-10 for p in fps)


def test_mesh_search_clock_driven_box(tripod_config):
    y_td = tripod_config.model.touchdown_height
    fps = find_fixed_points(tripod_config.model, [(y_td + 1e-3, 0.3), (0.2, 1.2)], mesh=12)
    assert len(fps) >= 1
    # a second method: the gait a long run from the config's initial state settles on
    res = sl.simulate(tripod_config.model, tripod_config.initial, 150)
    settled = res.strides["apex_height"][-1]
    assert any(p.stable and p.apex_height == pytest.approx(settled, abs=1e-9) for p in fps)


def test_no_fixed_point_is_a_result(edubot_config):
    fp = find_fixed_point(edubot_config.model, (0.14, 0.5))
    assert not fp.converged and not fp.stable and fp.multipliers == ()
    assert fp.to_dict()["converged"] is False


@pytest.mark.parametrize(
    ("box", "match"),
    [
        ([(0.05, 0.1), (0.2, 1.0)], "at or below the touchdown height"),
        ([(0.3, 0.2), (0.2, 1.0)], "increasing range"),
        ([(0.15, 0.3), (-2.0, -1.0)], "negative"),
    ],
)
def test_bad_boxes(tripod_config, box, match):
    with pytest.raises(ValueError, match=match):
        find_fixed_points(tripod_config.model, box)


def _edubot_conservative(angle_deg):
    leg = straight_leg(math.radians(angle_deg), 1400.0, 0.135)
    return sl.ConservativeSLIP(mass=2.69, gravity=9.8, leg=leg)


def _level_points(model, speed, mesh=80):
    from springleg.analysis.parameters import level_energy

    e = level_energy(model, "level_speed", speed)
    top = e / (model.mass * model.gravity)
    return e, find_fixed_points(
        model, [(model.touchdown_height + 1e-9, top - 1e-9)], energy=e, mesh=mesh
    )


@pytest.mark.parametrize("angle", [20, 30, 40, 50])
def test_study_search_no_stable_gait_at_the_robots_speed(angle):
    """The study (sec. 4) found no stable fixed point of the conservative model."""
    _, fps = _level_points(_edubot_conservative(angle), 0.5)
    assert not any(p.stable for p in fps)


def test_study_search_stable_gait_beyond_the_robots_speed():
    model = _edubot_conservative(45)
    e, fps = _level_points(model, 1.8, mesh=120)
    stable = [p for p in fps if p.stable]
    assert len(fps) == 2 and len(stable) == 1
    fp = stable[0]
    assert 0 < fp.multipliers[0].real < 0.2
    h = fp.apex_height + 0.002
    v = math.sqrt(2 * (e / model.mass - model.gravity * h))
    res = sl.simulate(model, sl.InitialState(height=h, speed=v), 30)
    assert res.strides["apex_height"][-1] == pytest.approx(fp.apex_height, abs=1e-9)


def test_clock_driven_has_an_exactly_zero_multiplier(tripod_config):
    """Derived: the touchdown reset keeps only r' (the motor imposes phi' and r = l0), so every
    apex (h, v) maps through the one number r'(touchdown); the apex map has rank one and one
    multiplier is exactly 0.  The other is then the trace of J, and also the derivative of
    the 1-D map r'_td -> r'_td' of the next touchdown."""
    model = tripod_config.model
    fp = find_fixed_point(model, (0.14, 0.5))
    assert fp.converged and abs(fp.multipliers[1]) < 1e-12
    J = np.array(fp.jacobian)
    assert fp.multipliers[0].real == pytest.approx(np.trace(J), rel=1e-12)
    phi = -model.leg.touchdown_angle
    g, y_td = model.gravity, model.touchdown_height

    def rd_td(h, v):
        return v * math.sin(phi) - math.sqrt(2 * g * (h - y_td)) * math.cos(phi)

    # walk along r'_td: perturb h, map one stride, compare the change in r'_td
    rmap = ReturnMap(model)
    d = 1e-6
    a0 = np.array([fp.apex_height + d, fp.apex_speed])
    a1, _ = rmap(a0)
    ratio = (rd_td(*a1) - rd_td(fp.apex_height, fp.apex_speed)) / (
        rd_td(*a0) - rd_td(fp.apex_height, fp.apex_speed)
    )
    assert ratio == pytest.approx(fp.multipliers[0].real, rel=1e-4)


def test_grazing_gait_is_flagged_and_its_map_cell_is_well_defined():
    """Edubot's conservative leg at 37 degrees, level speed 1.5 m/s, has a gait whose apex
    lies 0.5 um above the touchdown height (0.3 ms of flight): the finite-difference step
    crosses the touchdown height, so its Jacobian is one-sided there, and the map's slope
    grows like 1/sqrt(h - y_td): the gait is flagged "grazing".  The stability map's cell
    reports the other gait, with finite multipliers, whichever Jacobian it uses."""
    from springleg.analysis.parameters import level_energy, with_parameter
    from springleg.sweeps.stability import _conservative_point

    cfg = sl.load_config("examples/edubot-conservative.toml")
    m = with_parameter(cfg.model, "touchdown_angle_deg", 37.0)
    e = level_energy(m, "level_speed", 1.5)
    y_td, top = m.touchdown_height, e / (m.mass * m.gravity)
    box = [(y_td + 1e-9, top - 1e-9 * top)]
    by_method = {}
    for jac in ("fd", "exact"):
        fps = find_fixed_points(m, box, mesh=24, energy=e, jacobian=jac)
        graze = [p for p in fps if "grazing" in p.flags]
        assert len(fps) == 2 and len(graze) == 1
        g = graze[0]
        assert g.descent_time == pytest.approx(math.sqrt(2 * (g.apex_height - y_td) / 9.8))
        assert g.multipliers and g.multipliers[0].real < -10  # finite, strongly unstable
        best, count, _ = _conservative_point(m, e, 24, jac, None)
        assert count == 2 and not best.flags and np.isfinite(best.spectral_radius)
        by_method[jac] = best
    assert by_method["fd"].apex_height == pytest.approx(by_method["exact"].apex_height, abs=1e-9)
    assert by_method["fd"].multipliers[0].real == pytest.approx(
        by_method["exact"].multipliers[0].real, rel=1e-6
    )
