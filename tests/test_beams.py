"""Beam mechanics: the elastica against closed forms; the PRBM against Howell's values."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from scipy.integrate import quad

from springleg.cli import main
from springleg.legs.elastica import cantilever_closed_form, solve_elastica, undeformed_point
from springleg.legs.prbm import fit_prbm


@pytest.mark.parametrize("load", [0.05, 0.5, 2.0, 5.0, 10.0, 20.0, 40.0, 100.0])
def test_straight_cantilever_against_elliptic_integrals(load):
    """Bisshopp and Drucker (1945); above a load index of about 20 the load steps of version
    0.1 jumped to an equilibrium not connected to the unloaded beam (tip angle past pi/2)."""
    sol = solve_elastica(0.0, 0.0, load)
    x, y, theta = cantilever_closed_form(load)
    assert sol.tip[0] == pytest.approx(x, abs=1e-8)
    assert sol.tip[1] == pytest.approx(y, abs=1e-8)
    assert sol.tip_angle == pytest.approx(theta, abs=1e-8)


@pytest.mark.parametrize("curvature", [0.5, 1.5, math.pi])
@pytest.mark.parametrize(("fx", "fy"), [(0.0, 1.0), (1.0, 0.0)])
def test_curved_beam_small_load_matches_castigliano(curvature, fx, fy):
    """Linear theory: with M(s) = fy (xL - x) - fx (yL - y) on the unloaded arc (EI = 1),
    Castigliano gives dx = -int M (yL - y) ds, dy = int M (xL - x) ds, rotation = int M ds."""
    xl, yl = undeformed_point(curvature, 1.0)

    def moment(s):
        x, y = undeformed_point(curvature, s)
        return fy * (xl - x) - fx * (yl - y)

    dx = -quad(lambda s: moment(s) * (yl - undeformed_point(curvature, s)[1]), 0, 1, epsabs=1e-14)[
        0
    ]
    dy = quad(lambda s: moment(s) * (xl - undeformed_point(curvature, s)[0]), 0, 1, epsabs=1e-14)[0]
    rot = quad(moment, 0, 1, epsabs=1e-14)[0]
    eps = 1e-6
    sol = solve_elastica(curvature, eps * fx, eps * fy)
    u, w = sol.displacement
    scale = max(abs(dx), abs(dy))
    assert u / eps == pytest.approx(dx, abs=1e-5 * scale)
    assert w / eps == pytest.approx(dy, abs=1e-5 * scale)
    assert sol.rotation / eps == pytest.approx(rot, abs=1e-5 * max(abs(rot), scale))


def test_half_circle_symmetry_of_opposite_small_loads():
    a = solve_elastica(math.pi, 0.0, 1e-4)
    b = solve_elastica(math.pi, 0.0, -1e-4)
    np.testing.assert_allclose(a.displacement, -np.array(b.displacement), rtol=1e-3)


def test_prbm_straight_beam_limit_is_howells():
    """Howell, Midha and Norton, ASME J. Mech. Des. 118 (1996) 126-131, and Howell,
    Compliant Mechanisms (Wiley, 2001), Table 5.1 for a vertical end force (n = 0):
    gamma = 0.8517, K_Theta = 2.67617, parametric angle limit 64.3 degrees (0.5 % error)."""
    fit = fit_prbm(0.0)
    assert fit.rho == pytest.approx(0.8517, abs=0.002)
    assert fit.k_theta == pytest.approx(2.67617, rel=0.01)
    assert math.degrees(fit.theta_max) == pytest.approx(64.3, abs=1.0)
    assert fit.max_error <= 0.005


def test_prbm_validity_range_shrinks_with_curvature():
    a, b = fit_prbm(0.25), fit_prbm(1.0)
    assert a.theta_max > b.theta_max > 0
    assert 0.5 < b.rho < 1.0 and b.k_theta > 0


def _run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_elastica_cli_json(capsys):
    code, out, _ = _run(capsys, "elastica", "--curvature", "0", "--load-index", "2", "--json")
    doc = json.loads(out)
    x, y, theta = cantilever_closed_form(2.0)
    assert code == 0
    assert doc["u"] == pytest.approx(x - 1.0, abs=1e-8)
    assert doc["w"] == pytest.approx(y, abs=1e-8)
    assert doc["tip_angle"] == pytest.approx(theta, abs=1e-8)


def test_prbm_cli(capsys):
    code, out, _ = _run(capsys, "prbm", "--curvature", "0", "--json")
    doc = json.loads(out)
    assert code == 0 and doc["rho"] == pytest.approx(0.8517, abs=0.002)
    assert {"k_theta", "theta_max", "load_max"} <= set(doc)


@pytest.mark.parametrize(
    "argv",
    [
        ["elastica", "--curvature", "nan", "--load-index", "1"],
        ["elastica", "--curvature", "-1", "--load-index", "1"],
        ["prbm", "--curvature", "9"],
        ["prbm", "--table", "1:0:3"],
        ["prbm", "--curvature", "0", "--tolerance", "-1"],
    ],
)
def test_beam_bad_input(capsys, argv):
    code, out, err = _run(capsys, *argv)
    assert code == 2 and err.count("\n") == 1 and "Traceback" not in err


def test_elastica_load_above_its_limit_is_refused_before_any_work():
    from springleg.errors import SpringlegError
    from springleg.legs.elastica import MAX_LOAD_INDEX

    with pytest.raises(SpringlegError, match="above the limit"):
        solve_elastica(0.0, 0.0, 10 * MAX_LOAD_INDEX)
