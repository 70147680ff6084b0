"""The elastica C-leg in rolling contact: its mechanics, its table and its stance."""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest

from springleg.engine import InitialState
from springleg.engine.simulate import simulate
from springleg.io.config import leg_from_keys, load_config
from springleg.legs import ElasticaLeg
from springleg.legs.elastica import solve_elastica
from springleg.legs.elastica_cleg import (
    chord_forces,
    chord_frame,
    rigid_contact,
    rigid_hip,
    solve_contact,
    solve_displaced,
    stiffness_matrices,
)
from springleg.legs.elastica_table import COLUMNS, D_R, D_T, PSI, load_table
from springleg.models import ClockDrivenSLIP, ConservativeSLIP

EXAMPLE = "examples/edubot-elastica.toml"


@pytest.mark.parametrize(
    "psi, d_r, d_t, clamp",
    [
        (-0.7, -0.2, 0.0, 0.0),
        (-0.3, -0.1, 0.05, 0.0),
        (0.3, -0.2, -0.05, 0.0),
        (-0.5, -0.1, 0.0, 1.0),
    ],
)
def test_loaded_segment_is_a_clamped_free_elastica(psi, d_r, d_t, clamp):
    """The contact force applied to the segment clamp -> contact of the independent
    clamped-free solver (DOP853 shooting) puts its tip on the contact point."""
    s = solve_displaced(np.array([psi]), np.array([d_r]), np.array([d_t]), clamp=clamp)
    assert s.converged[0]
    length = s.s_c[0] - clamp
    th_clamp = math.pi - psi + clamp  # the clamp's tangent angle, through the rigid part
    x_clamp = s.hip[0][0] + math.sin(th_clamp) - math.sin(th_clamp - clamp)
    y_clamp = s.hip[1][0] - math.cos(th_clamp) + math.cos(th_clamp - clamp)
    c, sn = math.cos(th_clamp), math.sin(th_clamp)
    fx, fy = s.fx[0], s.fy[0]
    # the same end force can hold the segment in more than one equilibrium (under a dead load
    # the one reached from zero load may be another): the solver starts from the contact
    # solution's moment at the clamp, and must land its tip on the contact point on its own
    hx, hy = s.hip[0][0], s.hip[1][0]
    m_clamp = s.m0[0] - ((x_clamp - hx) * fy - (y_clamp - hy) * fx)
    e = solve_elastica(
        length,
        (c * fx + sn * fy) * length**2,
        (-sn * fx + c * fy) * length**2,
        guess=m_clamp * length,
    )
    tx, ty = e.tip[0] * length, e.tip[1] * length
    assert x_clamp + c * tx - sn * ty == pytest.approx(s.s_c[0], abs=1e-8)
    assert y_clamp + sn * tx + c * ty == pytest.approx(0.0, abs=1e-8)
    tip = e.tip_angle + th_clamp
    assert tip == pytest.approx(2 * math.pi - s.toe_angle[0], abs=1e-8)


def test_zero_load_rolls_like_a_rigid_half_circle():
    """With the hip where the rigid leg puts it, the solver finds zero force and the rigid
    contact; the contact advances r_l per radian of leg rotation and the chord, of length
    2 r_l cos(psi / 2), turns at half the leg's rate."""
    psi = np.linspace(-1.2, -0.05, 12)
    hx, hy = rigid_hip(psi)
    s = solve_contact(psi, hx, hy)
    assert np.all(s.converged)
    assert np.max(np.abs(np.hypot(s.fx, s.fy))) < 1e-9
    assert np.allclose(np.diff(s.s_c) / np.diff(psi), 1.0, atol=1e-9)
    chord = np.hypot(hx - s.s_c, hy)
    assert np.allclose(chord, 2 * np.cos(psi / 2), atol=1e-12)
    angle = np.arctan2(hx - s.s_c, hy)
    assert np.allclose(angle, psi / 2, atol=1e-12)
    assert np.allclose(rigid_contact(psi), s.s_c, atol=1e-9)


@pytest.mark.parametrize(
    "psi, d_r, clamp", [(-0.8, 0.0, 0.0), (-0.3, -0.15, 0.0), (0.2, -0.1, 0.0), (0.0, 0.0, 1.5)]
)
def test_stiffness_is_symmetric(psi, d_r, clamp):
    """Maxwell-Betti: the leg is conservative, so its tangent stiffness is symmetric."""
    K = stiffness_matrices(psi, d_r, 0.0, clamp)
    assert K[0, 1] == pytest.approx(K[1, 0], rel=1e-4, abs=1e-6)
    assert np.all(np.linalg.eigvalsh(0.5 * (K + K.T)) > 0)


def test_force_and_torque_are_gradients_of_the_energy():
    """F = -dU/dH (the rolling contact does no work) and m(0) = dU/dpsi."""
    psi, h = -0.5, 1e-5
    (erx, ery), (etx, ety) = chord_frame(np.array([psi]))
    x0, y0 = rigid_hip(np.array([psi]))
    hx = x0[0] - 0.12 * erx[0] + 0.03 * etx[0]
    hy = y0[0] - 0.12 * ery[0] + 0.03 * ety[0]
    p = np.array([psi, psi, psi, psi, psi + h, psi - h, psi])
    xs = np.array([hx + h, hx - h, hx, hx, hx, hx, hx])
    ys = np.array([hy, hy, hy + h, hy - h, hy, hy, hy])
    s = solve_contact(p, xs, ys)
    u = s.energy
    assert -(u[0] - u[1]) / (2 * h) == pytest.approx(s.fx[6], rel=1e-5)
    assert -(u[2] - u[3]) / (2 * h) == pytest.approx(s.fy[6], rel=1e-5)
    assert (u[4] - u[5]) / (2 * h) == pytest.approx(s.m0[6], rel=1e-5)


def test_shipped_table_matches_the_solver():
    tab = load_table()
    rng = np.random.default_rng(7)
    idx = [tuple(rng.integers(0, n) for n in (PSI.size, D_R.size, D_T.size)) for _ in range(8)]
    nodes = np.array([tab[i] for i in idx])
    s = solve_displaced(nodes[:, 0], nodes[:, 1], nodes[:, 2])
    f_r, f_t = chord_forces(s)
    assert np.allclose(f_r, nodes[:, COLUMNS.index("f_r")], atol=1e-9)
    assert np.allclose(f_t, nodes[:, COLUMNS.index("f_t")], atol=1e-9)
    assert np.allclose(s.energy, nodes[:, COLUMNS.index("energy")], atol=1e-9)


def _model(**kw):
    cfg = load_config(EXAMPLE)
    return dataclasses.replace(cfg.model, **kw), cfg.initial


def test_interpolated_leg_agrees_with_the_elastica():
    """The compiled table interpolation is exact at nodes and within 1e-3 of the elastica's
    force between them (forces of order 1 in E I / r_l^2)."""
    from springleg._kernels.elastic import interpolate

    model, _ = _model()
    P = model.pack()
    T = model.leg.kernel_table()
    val = np.zeros(5)
    tab = load_table()
    node = tab[10, 5, 7]
    interpolate(P, T, node[0], node[1], node[2], val)
    assert val[0] == pytest.approx(node[3], abs=1e-12)
    rng = np.random.default_rng(3)
    ps, dr, dt = rng.uniform(-1.2, 0.6, 40), rng.uniform(-0.4, 0, 40), rng.uniform(-0.2, 0.2, 40)
    s = solve_displaced(ps, dr, dt)
    f_r, f_t = chord_forces(s)
    for i in range(40):
        assert interpolate(P, T, ps[i], dr[i], dt[i], val)
        assert val[0] == pytest.approx(f_r[i], abs=1e-3)
        assert val[1] == pytest.approx(f_t[i], abs=1e-3)
    assert not interpolate(P, T, 0.0, -0.6, 0.0, val)


@pytest.mark.parametrize("damping", [0.0, 10.0])
def test_stance_energy_balance(damping):
    """Body energy gained in stance = motor work - damper loss - elastic energy left in the
    leg at liftoff; the residual measures the table's consistency (F = -dU/dH, m0 = dU/dpsi)."""
    model, initial = _model(damping=damping)
    r = simulate(model, initial, strides=3)
    st = r.strides
    assert len(st) >= 1
    gain = st["liftoff_energy"] - st["energy_after_touchdown"]
    balance = st["motor_work"] - st["damper_loss"] + st["spring_work"]
    scale = np.abs(st["motor_work"]) + np.abs(st["spring_work"])
    assert np.all(np.abs(balance - gain) < 2e-3 * scale)
    assert np.all(st["liftoff_event"] == "zero-force")
    assert np.all(st["touchdown_work"] == 0.0)


def test_example_gait_is_periodic_and_overload_is_an_outcome():
    from springleg.analysis.fixedpoints import find_fixed_point

    model, initial = _model()
    fp = find_fixed_point(model, [0.1215, 0.65])
    assert fp.converged and fp.jacobian_method == "finite-difference"
    # the gait maps to itself through the simulation (default settings, not the analysis')
    again = simulate(model, InitialState(height=fp.apex_height, speed=fp.apex_speed), 3)
    np.testing.assert_allclose(again.strides["apex_height"], fp.apex_height, rtol=1e-8)
    np.testing.assert_allclose(again.strides["apex_speed"], fp.apex_speed, rtol=1e-8)
    soft = dataclasses.replace(
        model,
        sweep_rate=4.19,
        leg=dataclasses.replace(model.leg, youngs_modulus=2e9, thickness=0.005),
    )
    assert simulate(soft, initial, strides=3).outcome.label == "overloaded"


def test_bad_elastica_legs():
    base = dict(
        touchdown_angle=math.radians(20),
        radius=0.0675,
        youngs_modulus=2e10,
        width=0.02,
        thickness=0.0093,
    )
    leg = ElasticaLeg(**base)
    with pytest.raises(ValueError, match="clock-driven"):
        ConservativeSLIP(mass=2.69, leg=leg)
    with pytest.raises(ValueError, match="beyond the elastica table"):
        ElasticaLeg(**{**base, "touchdown_angle": math.radians(40)})
    with pytest.raises(ValueError, match="roll_speed"):
        ElasticaLeg(**{**base, "roll_speed": 0.1})
    with pytest.raises(ValueError, match="deflection_point"):
        leg_from_keys(
            **base,
            rest_length_law="c-leg-toe",
            stiffness_law="elastica",
            deflection_point=0.05,
        )
    with pytest.raises(ValueError, match="smaller than the radius"):
        ElasticaLeg(**{**base, "thickness": 0.07})
    with pytest.raises(ValueError, match="youngs_modulus"):
        ElasticaLeg(**{**base, "youngs_modulus": -1.0})
    model = ClockDrivenSLIP(mass=2.69, leg=leg, sweep_rate=9.0)
    with pytest.raises(ValueError, match="no exact \\(saltation\\) Jacobian"):
        model.var_state(0.0, np.zeros(6), None)


def test_cli_rejects_a_bad_elastica_config(tmp_path):
    from springleg.cli import main

    text = Path(EXAMPLE).read_text().replace("thickness = 0.0093", "thickness = 0.08")
    bad = tmp_path / "bad.toml"
    bad.write_text(text)
    assert main(["simulate", str(bad)]) == 2


def test_compiled_force_slopes_match_differences():
    """The slopes the liftoff guard uses are those of the interpolant the flow integrates."""
    from springleg._kernels.elastic import interpolate, leg_forces, leg_forces_slopes

    model, _ = _model()
    P = model.pack()
    T = model.leg.kernel_table()
    val = np.zeros(5)
    h = 1e-6
    for x in [(-0.83, -0.13, 0.04), (-0.02, -0.31, -0.11), (0.37, -0.05, 0.2)]:
        out = leg_forces_slopes(P, T, *x)
        interpolate(P, T, *x, val)
        assert leg_forces(P, T, *x) == pytest.approx(tuple(val[:3]), abs=1e-13)
        assert (out[0], out[4]) == pytest.approx(tuple(val[:2]), abs=1e-13)
        for axis in range(3):
            e = np.zeros(3)
            e[axis] = h
            up = leg_forces(P, T, *(np.array(x) + e))
            dn = leg_forces(P, T, *(np.array(x) - e))
            assert out[1 + axis] == pytest.approx((up[0] - dn[0]) / (2 * h), abs=1e-6)
            assert out[5 + axis] == pytest.approx((up[1] - dn[1]) / (2 * h), abs=1e-6)


@pytest.mark.parametrize("deg", [10.0, 20.0, 30.0])
def test_table_stiffness_matches_the_solver(deg):
    """The leg's nominal stiffness comes from its table's spline: it matches the tangent
    stiffness of the contact solver at the unloaded leg."""
    from springleg.legs.elastica_cleg import stiffness_matrix
    from springleg.legs.elastica_table import chord_stiffness

    psi = -2.0 * math.radians(deg)
    assert chord_stiffness(psi) == pytest.approx(stiffness_matrix(psi)[0, 0], rel=1e-4)
