"""Stop rules of the iterative solvers: a residual with a stated scale, and stagnation at the
rounding floor, so that another processor's last bits cannot turn a pass into a failure."""

from __future__ import annotations

import numpy as np
import pytest

from springleg._solvers import CONVERGED, ITERATE, STAGNATED, ResidualTest
from springleg.legs import elastica
from springleg.legs.elastica import cantilever_closed_form, solve_elastica


def test_converges_on_the_scaled_tolerance():
    test = ResidualTest(scale=1e3, rtol=1e-10)
    assert test.update(1e-6) == ITERATE
    assert test.update(0.9e-7) == CONVERGED  # 1e-7 = rtol x scale


def test_stagnation_at_the_floor_is_convergence_and_above_it_is_failure():
    near = ResidualTest(scale=1.0, rtol=1e-12, accept=100.0, patience=3)
    states = [near.update(r) for r in (1e-3, 1e-7, 3e-11, 2.9e-11, 3.1e-11, 2.95e-11)]
    assert states[-1] == CONVERGED and STAGNATED not in states
    far = ResidualTest(scale=1.0, rtol=1e-12, accept=100.0, patience=3)
    states = [far.update(r) for r in (1e-3, 1e-5, 0.9e-5, 0.8e-5, 0.85e-5)]
    assert states[-1] == STAGNATED
    assert ResidualTest(scale=1.0).update(float("nan")) == STAGNATED
    # near the floor once, then diverging: the current iterate is not an answer
    away = ResidualTest(scale=1.0, rtol=1e-12, accept=100.0, patience=3)
    states = [away.update(r) for r in (1e-3, 5e-11, 1e-5, 1e-4, 1e-3)]
    assert CONVERGED not in states and states[-1] == STAGNATED
    assert not away.acceptable(1e-3) and away.acceptable(5e-11)


def test_elastica_newton_survives_noise_in_the_last_bits(monkeypatch):
    """Version 0.1 asked Newton's step to fall below 1e-14 relative; with the residual's last
    bits perturbed as another processor would (noise of 1e-13 of the moment), that test
    cannot be met, while the residual test reaches the same answer to the noise level."""
    rng = np.random.default_rng(7)
    shoot = elastica._shoot

    def noisy(curvature, fx, fy, m0, dense=False):
        sol = shoot(curvature, fx, fy, m0, dense)
        sol.y[3, -1] += 1e-13 * max(1.0, abs(fy)) * rng.standard_normal()
        return sol

    monkeypatch.setattr(elastica, "_shoot", noisy)
    for load in (2.0, 10.0, 30.0):
        sol = solve_elastica(0.0, 0.0, load)
        x, y, theta = cantilever_closed_form(load)
        assert sol.tip_angle == pytest.approx(theta, abs=1e-10)
        assert sol.tip[0] == pytest.approx(x, abs=1e-10)


def test_fixed_point_newton_accepts_the_map_noise_floor(monkeypatch, tripod_config):
    """A return map whose last bits are noise of 3x the tolerance: Newton cannot push the
    residual under the tolerance, stagnates there, and reports the gait (within the accepted
    floor) instead of a failure; a floor above the accepted multiple is still a failure."""
    from springleg.analysis import fixedpoints
    from springleg.analysis.returnmap import ReturnMap

    model = tripod_config.model
    clean = fixedpoints.find_fixed_point(model, (0.14, 0.5))
    batch = ReturnMap.batch

    def noisy(level):
        rng = np.random.default_rng(3)

        def run(self, x, params=None):
            out, codes = batch(self, x, params)
            return out + level * rng.uniform(-1.0, 1.0, out.shape), codes

        return run

    monkeypatch.setattr(ReturnMap, "batch", noisy(3e-10))
    fp = fixedpoints.find_fixed_point(model, (0.14, 0.5), tol=1e-10)
    assert fp.converged
    assert fp.residual <= fixedpoints.ACCEPT_FLOOR * 1e-10
    assert fp.apex_height == pytest.approx(clean.apex_height, abs=1e-8)
    monkeypatch.setattr(ReturnMap, "batch", noisy(1e3 * fixedpoints.ACCEPT_FLOOR * 1e-10))
    assert not fixedpoints.find_fixed_point(model, (0.14, 0.5), tol=1e-10).converged
