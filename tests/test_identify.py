"""The template identified from strides: recovery of its own parameters, the uncertainty, the
identifiability verdict, the multipliers of observed motion, bad input and the command line."""

from __future__ import annotations

import csv
import json

import numpy as np
import pytest

import springleg as sl
from conftest import EXAMPLES
from springleg.analysis.fixedpoints import find_fixed_point
from springleg.analysis.identify import (
    FitOutcome,
    ObservedStrides,
    fit_template,
    observed_multipliers,
    parameter_value,
    set_parameters,
)
from springleg.analysis.jacobian import saltation_jacobian
from springleg.analysis.returnmap import ReturnMap, analysis_settings
from springleg.cli import main
from springleg.engine.batch import apex_map_batch
from springleg.errors import SpringlegError
from springleg.io.output import write_strides_csv
from springleg.io.strides import read_strides_csv

TRIPOD = EXAMPLES / "edubot-tripod.toml"
NAMES = ["stiffness", "damping", "touchdown_angle_deg", "sweep_rate"]
TRUTH = np.array([4200.0, 10.0, 20.0, 4.19])  # examples/edubot-tripod.toml
START = [3000.0, 5.0, 24.0, 3.5]  # 30 %, 50 %, 20 % and 16 % off
# apex states the perturbed runs start from: below, above and beside the gait (0.180 m, 0.588 m/s)
PERTURBED = [(0.16, 0.45), (0.21, 0.70), (0.19, 0.50), (0.17, 0.65)]


@pytest.fixture(scope="module")
def template():
    return sl.load_config(TRIPOD).model


@pytest.fixture(scope="module")
def runs(template):
    """Four runs of 8 strides each from perturbed apex states (the template's own strides)."""
    out = []
    for h, v in PERTURBED:
        res = sl.simulate(template, sl.InitialState(height=h, speed=v), 8)
        assert res.outcome.ok
        out.append({k: np.array(res.strides[k]) for k in res.strides.names if k != "liftoff_event"})
    return out


@pytest.fixture(scope="module")
def gait(template):
    return find_fixed_point(template, (0.18, 0.59), jacobian="exact")


def _observed(runs, noise=0.0, seed=0):
    rng = np.random.default_rng(seed)
    parts = []
    for cols in runs:
        cols = dict(cols)
        for k in ("apex_height", "apex_speed"):
            cols[k] = cols[k] + rng.normal(0.0, noise, cols[k].size) if noise else cols[k]
        parts.append(ObservedStrides.from_columns(cols))
    return ObservedStrides.concatenate(parts)


# ----------------------------------------------------------------------------- recovery
@pytest.mark.parametrize(
    "terms",
    [
        ("apex",),
        ("apex", "stride_time", "stance_time"),
        ("apex", "touchdown_vy", "liftoff_vx", "liftoff_vy"),
    ],
)
def test_recovers_the_templates_own_parameters_from_clean_strides(template, runs, terms):
    obs = _observed(runs)
    assert len(obs) == 4 * 7  # n strides of a run give n - 1 apex-to-apex pairs
    fit = fit_template(set_parameters(template, NAMES, START), obs, NAMES, terms=terms)
    assert fit.outcome is FitOutcome.CONVERGED, fit.message
    np.testing.assert_allclose(fit.estimates, TRUTH, rtol=1e-6)
    assert fit.verdicts == ("identified",) * 4
    # the template at the estimate runs the template's own gait
    assert fit.fixed_point.converged
    assert set(fit.rms) == {"apex_height", "apex_speed", *terms[1:]}
    assert all(x < 1e-9 for x in fit.rms.values()), fit.rms
    # the estimate model carries the values (read back by name, in the names' units)
    assert [parameter_value(fit.model, n) for n in NAMES] == pytest.approx(fit.estimates)


@pytest.mark.parametrize(
    ("config", "names"),
    [
        ("edubot-prbm.toml", ["youngs_modulus", "deflection_point"]),  # the PRBM C-leg
        ("edubot-rolling.toml", ["stiffness", "stiffness_decay", "damping"]),  # eq. 11's C2
        ("human.toml", ["stiffness", "touchdown_angle_deg"]),  # the conservative runner
    ],
)
def test_recovers_the_laws_parameters_of_other_legs_and_models(config, names):
    cfg = sl.load_config(EXAMPLES / config)
    h, v = cfg.initial.apex(cfg.model)
    parts = []
    for f in (0.97, 1.0, 1.03):
        res = sl.simulate(cfg.model, sl.InitialState(height=h * f, speed=v * (2 - f)), 8)
        assert res.outcome.ok
        parts.append(ObservedStrides.from_columns(res.strides.columns))
    truth = [parameter_value(cfg.model, n) for n in names]
    start = set_parameters(cfg.model, names, [1.2 * x for x in truth])
    fit = fit_template(start, ObservedStrides.concatenate(parts), names, starts=1)
    assert fit.outcome is FitOutcome.CONVERGED, fit.message
    np.testing.assert_allclose(fit.estimates, truth, rtol=1e-6)


def test_with_noise_the_truth_lies_within_three_standard_errors(template, runs):
    noise = 5e-4  # 0.5 mm and 0.5 mm/s on every observed apex, before and after a stride
    fit = fit_template(set_parameters(template, NAMES, START), _observed(runs, noise), NAMES)
    assert fit.outcome is FitOutcome.CONVERGED, fit.message
    est, se = np.array(fit.estimates), np.array(fit.standard_errors)
    assert np.all(np.abs(est - TRUTH) <= 3.0 * se), (est, se)
    # the errors are informative, not merely large: each under 20 % of the value
    assert np.all(se / TRUTH < 0.2)
    # the scaled residuals' spread is the noise over its scale (1 mm): 0.5 from the next
    # apex, more from the observed one it starts from, which is noisy too
    assert 0.4 < fit.sigma < 0.9
    corr = np.array(fit.correlation)
    np.testing.assert_allclose(np.diag(corr), 1.0)
    np.testing.assert_allclose(corr, corr.T)
    json.dumps(fit.to_dict(), allow_nan=False)  # nothing non-finite in the summary


def test_one_fixed_point_pins_down_two_parameters_not_three(template, gait):
    """A gait observed at its fixed point only gives two equations (the apex height and
    speed map to themselves): two parameters are determined, a third is not."""
    x = np.repeat([[gait.apex_height, gait.apex_speed]], 10, axis=0)
    obs = ObservedStrides(before=x, after=x)
    two = fit_template(set_parameters(template, NAMES[:2], [4000.0, 9.0]), obs, NAMES[:2])
    assert two.outcome is FitOutcome.CONVERGED
    np.testing.assert_allclose(two.estimates, TRUTH[:2], rtol=1e-6)
    names = ["stiffness", "damping", "sweep_rate"]
    three = fit_template(set_parameters(template, names, [4000.0, 9.0, 4.0]), obs, names)
    assert three.outcome is FitOutcome.NOT_IDENTIFIABLE
    assert "not identifiable" in three.verdicts
    assert len(three.null_directions) == 1 and three.singular_values[-1] < 1e-6
    assert not np.all(np.isfinite(three.standard_errors))
    # the free combination is a real trade-off: along it the fit stays exact
    assert three.rms["apex_height"] < 1e-9
    json.dumps(three.to_dict(), allow_nan=False)


def test_an_estimate_that_cannot_run_the_strides_is_no_gait(template, runs):
    # bounds that hold the leg far too soft (50-60 N/m for 2.69 kg): no stride completes
    soft = set_parameters(template, ["stiffness"], [55.0])
    bad = fit_template(
        soft, _observed(runs), ["stiffness"], bounds={"stiffness": (50, 60)}, starts=1
    )
    assert bad.outcome is FitOutcome.NO_GAIT and bad.model is None
    json.dumps(bad.to_dict(), allow_nan=False)


# ----------------------------------------------------------------------------- multipliers
def test_multipliers_of_perturbed_strides_match_the_exact_ones(template, gait):
    rng = np.random.default_rng(3)
    x0 = np.array([gait.apex_height, gait.apex_speed])
    before = x0 + rng.normal(size=(30, 2)) * [2e-3, 1e-2]
    after, codes = apex_map_batch(template, before, settings=analysis_settings())
    assert np.all(np.isfinite(after))
    exact = sorted(abs(m) for m in gait.multipliers)  # 0 and 0.764 (the map has rank one)
    J_exact = saltation_jacobian(ReturnMap(template), x0)
    # spreads of 2 mm and 1 cm/s: the map's curvature biases a linear fit by ~5e-4 and its
    # third-order part a quadratic fit by ~1e-4 (measured: 4.3e-4 and 1.0e-4 on the
    # multiplier); the linear fit's standard error covers its bias
    for order, tol_mu, tol_jac, tol_x in ((1, 1e-3, 2e-3, 5e-5), (2, 3e-4, 5e-4, 1e-6)):
        est = observed_multipliers(before, after, order=order)
        assert est.rank == 2 and est.order == order
        pairs = sorted(zip([abs(m) for m in est.multipliers], est.multiplier_std, strict=True))
        for (g, s), e in zip(pairs, exact, strict=True):
            assert abs(g - e) < tol_mu, (order, pairs, exact)
            if order == 1:
                assert abs(g - e) < 3 * s, (pairs, exact)
        np.testing.assert_allclose(est.jacobian, J_exact, atol=tol_jac)
        np.testing.assert_allclose(est.fixed_point, x0, atol=tol_x)


def test_multiplier_of_runs_on_the_rank_one_curve(template, gait):
    """Past its first stride a run's apexes lie on one curve (the map has rank one): the data
    span one direction, along which the multiplier is the map's nonzero one."""
    x0 = np.array([gait.apex_height, gait.apex_speed])
    parts = []
    for dx in ([3e-3, 0.0], [0.0, 2e-2], [-3e-3, -1e-2]):
        h, v = x0 + dx
        res = sl.simulate(template, sl.InitialState(height=h, speed=v), 10)
        parts.append(ObservedStrides.from_columns(res.strides.columns))
    est = observed_multipliers(ObservedStrides.concatenate(parts))
    assert est.rank == 1 and est.spread_ratio < 0.05
    mu = max(abs(m) for m in gait.multipliers)
    (got,) = est.multipliers
    assert abs(abs(got) - mu) < 3 * est.multiplier_std[0] + 1e-4
    assert abs(abs(got) - mu) < 2e-3


def test_noise_on_the_observed_map_is_covered_by_the_multiplier_error(template, gait):
    rng = np.random.default_rng(5)
    x0 = np.array([gait.apex_height, gait.apex_speed])
    before = x0 + rng.normal(size=(60, 2)) * [2e-3, 1e-2]
    after, _ = apex_map_batch(template, before, settings=analysis_settings())
    after = after + rng.normal(size=after.shape) * [2e-4, 2e-4]
    est = observed_multipliers(before, after)
    mu = max(abs(m) for m in gait.multipliers)
    k = int(np.argmax([abs(m) for m in est.multipliers]))
    assert abs(abs(est.multipliers[k]) - mu) <= 3 * est.multiplier_std[k]
    assert est.multiplier_std[k] < 0.1


# ----------------------------------------------------------------------------- bad input
def test_bad_input_is_refused_in_one_line(template, runs, tmp_path):
    obs = _observed(runs)
    cases = [
        (lambda: fit_template(template, obs, ["stifness"]), "unknown parameter"),
        (lambda: fit_template(template, obs, ["energy"]), "energy level"),
        (lambda: fit_template(template, obs, ["youngs_modulus"]), "PRBM and elastica"),
        (lambda: fit_template(template, obs, ["stiffness", "stiffness"]), "named twice"),
        (lambda: fit_template(template, obs, []), "at least one parameter"),
        (lambda: fit_template(template, obs, ["damping"], terms=("stride",)), "term"),
        (lambda: fit_template(template, obs, ["damping"], scales={"apex": 1.0}), "residual scale"),
        (lambda: fit_template(template, obs, ["damping"], bounds={"damping": (20, 30)}), "bounds"),
        (lambda: ObservedStrides.from_columns({"apex_height": [0.1, 0.2]}), "apex_speed"),
        (
            lambda: ObservedStrides.from_columns({"apex_height": [0.1, "x"], "apex_speed": [1, 1]}),
            "not a number",
        ),
        (lambda: observed_multipliers(obs.before[:2], obs.after[:2]), "too few"),
        (lambda: observed_multipliers(obs.before[:4], obs.after[:4], order=2), "too few"),
    ]
    two = ObservedStrides.from_columns({"apex_height": [0.17, 0.175], "apex_speed": [0.58, 0.585]})
    cases.append((lambda: fit_template(template, two, ["damping"]), "too few strides"))
    for call, words in cases:
        with pytest.raises(SpringlegError, match=words) as info:
            call()
            pytest.fail(f"accepted: {words}")
        assert "\n" not in str(info.value)
    missing = tmp_path / "strides.csv"
    missing.write_text("stride,apex_height\n1,0.17\n2,0.18\n")
    with pytest.raises(SpringlegError, match="no column apex_speed"):
        read_strides_csv(missing)
    with pytest.raises(SpringlegError, match="cannot read"):
        read_strides_csv(tmp_path / "absent.csv")


def test_a_gap_in_the_stride_numbers_breaks_the_pairs():
    cols = {
        "stride": [1, 2, 3, 5, 6],
        "apex_height": [0.1, 0.2, 0.3, 0.5, 0.6],
        "apex_speed": [1.0, 2.0, 3.0, 5.0, 6.0],
        "apex_time": [0.2, 0.4, 0.6, 1.0, 1.2],
    }
    obs = ObservedStrides.from_columns(cols)
    np.testing.assert_allclose(obs.before[:, 0], [0.1, 0.2, 0.5])
    np.testing.assert_allclose(obs.after[:, 0], [0.2, 0.3, 0.6])
    np.testing.assert_allclose(obs.stride_time, [0.2, 0.2, 0.2])
    assert np.all(np.isnan(obs.stance_time))


# ----------------------------------------------------------------------------- command line
def test_cli_fits_the_strides_csv_that_simulate_writes(capsys, tmp_path, template):
    files = []
    for i, (h, v) in enumerate(PERTURBED[:3]):
        res = sl.simulate(template, sl.InitialState(height=h, speed=v), 8)
        files.append(str(write_strides_csv(res, tmp_path / f"run{i}.csv")))
    # the literal study's config starts the fit: 1400 N/m and 5 N s/m
    argv = ["identify", *files, "--config", str(EXAMPLES / "edubot.toml")]
    argv += ["--fit", "stiffness,damping", "--out", str(tmp_path / "fit")]
    assert main(argv) == 0
    out = capsys.readouterr().out
    assert "identified" in out and "converged" in out
    doc = json.loads((tmp_path / "fit" / "fit.json").read_text())
    est = {p["name"]: p["estimate"] for p in doc["parameters"]}
    assert est["stiffness"] == pytest.approx(4200.0, rel=1e-6)
    assert est["damping"] == pytest.approx(10.0, rel=1e-6)
    assert doc["parameters"][0]["start"] == 1400.0
    with (tmp_path / "fit" / "estimates.csv").open() as fh:
        rows = list(csv.DictReader(fh))
    assert [r["name"] for r in rows] == ["stiffness", "damping"]
    assert float(rows[0]["estimate"]) == pytest.approx(4200.0, rel=1e-6)
    assert (tmp_path / "fit" / "apex-map.png").stat().st_size > 0
    assert main([*argv[:-2], "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["outcome"] == "converged"


def test_cli_bad_input_exits_2_with_one_line(capsys, tmp_path):
    bad = tmp_path / "bad.csv"
    bad.write_text("stride,apex_height\n1,0.17\n2,0.18\n3,0.19\n")
    config = str(TRIPOD)
    cases = [
        (["identify", str(bad), "--config", config, "--fit", "stiffness"], "apex_speed"),
        (["identify", str(bad), "--config", config], "--fit"),
    ]
    good = tmp_path / "good.csv"
    res = sl.simulate(sl.load_config(TRIPOD).model, sl.InitialState(height=0.17, speed=0.6), 2)
    write_strides_csv(res, good)
    cases += [
        (["identify", str(good), "--config", config, "--fit", "stiffnes"], "unknown parameter"),
        (["identify", str(good), "--config", config, "--fit", "k", "--scale", "x"], "NAME=VALUE"),
        (["identify", str(good), "--config", config, "--fit", "damping,stiffness,sweep_rate"],
         "too few strides"),
    ]  # fmt: skip
    for argv, words in cases:
        assert main(argv) == 2
        err = capsys.readouterr().err
        assert words in err and err.count("\n") == 1, err
