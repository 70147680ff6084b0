"""Metrics, robustness, optimisation and the reproduce report."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

import springleg as sl
from conftest import straight_leg, vertical_hopper
from springleg.analysis.fixedpoints import find_fixed_point
from springleg.analysis.metrics import gait_metrics
from springleg.analysis.optimize import optimise_gait
from springleg.analysis.robustness import basin_share, step_tolerance
from springleg.cli import main
from springleg.reproduce import leg_models


def test_cost_of_transport_of_the_conservative_model_is_zero(human):
    fp = find_fixed_point(human, (1.0, 5.0))
    m = gait_metrics(human, fp)
    assert m.motor_work == 0.0
    assert abs(m.cost_of_transport) < 1e-12  # the spring's work cancels to rounding
    assert m.law_work == pytest.approx(0.0, abs=1e-9 * fp.energy)


def test_duty_factor_of_the_vertical_bounce_closed_form():
    """Conservative vertical bounce: stance (2 pi - 2 psi)/w, flight 2 sqrt(2 (h - l0) / g)."""
    m, k, g, l0, h = 80.0, 20000.0, 9.81, 1.0, 1.2
    leg = straight_leg(0.0, k, l0)
    model = sl.ConservativeSLIP(mass=m, gravity=g, leg=leg)
    res = sl.simulate(model, sl.InitialState(height=h, speed=0.0), 1)
    from springleg.analysis.metrics import stride_metrics

    met = stride_metrics(model, res)
    v0 = math.sqrt(2 * g * (h - l0))
    w, d = math.sqrt(k / m), m * g / k
    stance = (2 * math.pi - 2 * math.atan2(v0, w * d)) / w
    flight = 2 * math.sqrt(2 * (h - l0) / g)
    assert met.duty_factor == pytest.approx(stance / (stance + flight), rel=1e-9)


@pytest.mark.parametrize("name", ["1-linear", "2-growing-length", "3-falling-stiffness", "4-both"])
def test_actuator_work_closes_the_energy_balance_of_a_periodic_gait(name):
    model = leg_models()[name]
    fp = find_fixed_point(model, (0.14, 0.5))
    m = gait_metrics(model, fp)
    res = sl.simulate(model, sl.InitialState(height=fp.apex_height, speed=fp.apex_speed), 1)
    s = res.strides
    expected = s["damper_loss"][0] + s["spring_energy_lost"][0] - s["slide_work"][0]
    assert m.actuator_work == pytest.approx(expected, rel=1e-7)
    assert m.cost_of_transport > 0


def test_damped_hopper_does_not_survive_as_a_gait():
    model = vertical_hopper(2.69, 4200.0, 3.0, 9.8, 0.135)
    fp = find_fixed_point(model, (0.15, 0.0))
    assert not fp.converged


def test_steps_and_basin(tripod_config):
    model = tripod_config.model
    fp = find_fixed_point(model, (0.14, 0.5))
    tol_up = step_tolerance(model, fp, "up")
    up = tol_up.height
    assert tol_up.bound == pytest.approx(fp.apex_height - model.touchdown_height)
    assert 0 < up < tol_up.bound and not tol_up.at_bound
    # just above the tolerance the run fails, just below it survives
    from springleg.analysis.returnmap import ReturnMap

    rmap = ReturnMap(model, strides=30)
    _, codes = rmap.batch(
        np.array(
            [
                [fp.apex_height - up + 1e-4, fp.apex_speed],
                [fp.apex_height - up - 1e-4, fp.apex_speed],
            ]
        )
    )
    assert codes[0] == sl.Outcome.STRIDE_LIMIT.code and codes[1] != sl.Outcome.STRIDE_LIMIT.code
    share, mask = basin_share(
        model, fp, np.linspace(0.13, 0.3, 5), np.linspace(0.2, 1.2, 5), strides=60
    )
    assert 0 < share <= 1 and mask.shape == (5, 5)


def test_optimum_is_stable_and_confirmed_by_the_cli(tmp_path, capsys, tripod_config):
    from springleg.io.config import dump_config

    o = optimise_gait(
        tripod_config.model,
        (0.18, 0.59),
        "stability",
        {"touchdown_angle_deg": (15.0, 30.0), "sweep_rate": (3.0, 8.0)},
        grid=3,
        maxiter=15,
    )
    assert o is not None and o.metrics.stable
    path = tmp_path / "best.toml"
    path.write_text(
        dump_config(
            o.model,
            sl.InitialState(height=o.fixed_point.apex_height, speed=o.fixed_point.apex_speed),
        )
    )
    assert main(["fixed-point", str(path), "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["stable"] and doc["apex_height"] == pytest.approx(
        o.fixed_point.apex_height, rel=1e-8
    )


@pytest.fixture(scope="module")
def quick_report(tmp_path_factory):
    """One ``springleg reproduce --quick`` for the tests that read its files."""
    out = tmp_path_factory.mktemp("reproduce") / "rep"
    assert main(["reproduce", "--quick", "--out", str(out)]) == 0
    return out


@pytest.mark.slow
def test_reproduce_quick_report_matches_the_commands(quick_report, capsys):
    out = quick_report
    capsys.readouterr()
    summary = json.loads((out / "summary.json").read_text())
    assert set(summary["legs"]) == {
        "1-linear",
        "2-growing-length",
        "3-falling-stiffness",
        "4-both",
        "5-prbm",
        "6-elastica",
    }
    for f in (
        "report.md",
        "figure4.png",
        "figure10.png",
        "legs.csv",
        "trends.csv",
        "optimisation.csv",
        "robustness.csv",
        "readings_map.nc",
    ):
        assert (out / f).exists(), f
    for name, leg in summary["legs"].items():
        for key in (
            "mean_speed",
            "apex_speed",
            "max_height",
            "multipliers",
            "stable",
            "cost_of_transport",
            "step_down_at_bound",
        ):
            assert key in leg
        assert "speed" not in leg  # one meaning per name: mean_speed or apex_speed
        assert main(["fixed-point", str(out / "legs" / f"{name}.toml"), "--json"]) == 0
        doc = json.loads(capsys.readouterr().out)
        assert doc["apex_height"] == pytest.approx(leg["max_height"], rel=1e-9)
        assert doc["stable"] == leg["stable"]
        mu_cli = np.array(doc["multipliers"]) @ np.array([1.0, 1.0j])
        mu_rep = np.array(leg["multipliers"]) @ np.array([1.0, 1.0j])
        np.testing.assert_allclose(np.abs(mu_cli), np.abs(mu_rep), atol=1e-8)
        assert doc["metrics"]["mean_speed"] == pytest.approx(leg["mean_speed"], rel=1e-8)


def test_readings_that_cannot_change_the_gait_do_not():
    """Two readings with a known effect, through the readings study's own models: the damper
    on the whole velocity only loads the motor (phi is held), so the gait is the base gait;
    a foot sliding at v_s leaves the foot frame inertial, so the gait is the base gait moved
    by v_s (Galilean invariance of the stance in the foot frame)."""
    from springleg.reproduce import READINGS

    base = leg_models(physical=False)["4-both"]
    change = dict(READINGS)
    fp0 = find_fixed_point(base, (0.14, 0.5))
    fp_v = find_fixed_point(change["damper on the whole velocity (eq. 3)"](base), (0.14, 0.5))
    fp_s = find_fixed_point(change["foot slides at 0.25 m/s"](base), (0.14, 0.75))
    assert fp0.converged and fp_v.converged and fp_s.converged
    assert fp_v.apex_height == pytest.approx(fp0.apex_height, abs=1e-10)
    assert fp_v.apex_speed == pytest.approx(fp0.apex_speed, abs=1e-10)
    assert fp_s.apex_height == pytest.approx(fp0.apex_height, abs=1e-8)
    assert fp_s.apex_speed == pytest.approx(fp0.apex_speed + 0.25, abs=1e-8)
    m0 = gait_metrics(base, fp0)
    m_v = gait_metrics(change["damper on the whole velocity (eq. 3)"](base), fp_v)
    assert m_v.damper_loss > m0.damper_loss  # the tangential damper dissipates too


def test_a_step_down_beyond_the_search_range_is_flagged(tripod_config):
    """With a search bound of 1 mm the gait survives the bound: the result says "at least"."""
    model = tripod_config.model
    fp = find_fixed_point(model, (0.14, 0.5))
    t = step_tolerance(model, fp, "down", max_down=1e-3)
    assert t.at_bound and t.height == t.bound == 1e-3
    assert t.to_dict()["at_bound"] is True
    with pytest.raises(ValueError, match="direction"):
        step_tolerance(model, fp, "sideways")


def test_an_optimum_at_the_edge_of_its_box_is_flagged(tripod_config):
    """The mean speed grows with the sweep rate (the motor drives the body) over a narrow box:
    its optimum sits on the box's upper sweep rate, and says so."""
    o = optimise_gait(
        tripod_config.model,
        (0.18, 0.59),
        "mean_speed",
        {"sweep_rate": (4.0, 4.4)},
        grid=3,
        maxiter=10,
    )
    assert o is not None and o.at_bound == {"sweep_rate": "high"}
    assert o.controls["sweep_rate"] == pytest.approx(4.4, abs=1e-4 * 0.4)


def _csv_rows(path):
    import csv

    with path.open(newline="") as fh:
        return list(csv.DictReader(fh))


def _md_tables(text: str) -> list[list[dict]]:
    """The markdown tables of ``text``, each as rows of {header: cell}."""
    tables, lines = [], text.splitlines()
    for i, line in enumerate(lines):
        if line.startswith("| ") and i + 1 < len(lines) and lines[i + 1].startswith("|---"):
            head = [c.strip() for c in line.strip("|").split("|")]
            rows = []
            for body in lines[i + 2 :]:
                if not body.startswith("|"):
                    break
                rows.append(
                    dict(zip(head, [c.strip() for c in body.strip("|").split("|")], strict=True))
                )
            tables.append(rows)
    return tables


NOT_A_VALUE = {"nan", "-nan", "+nan", "inf", "-inf", "+inf", "infinity", "-infinity", "none"}


def _no_constant(name):
    raise AssertionError(f"{name} in JSON: no value is null")


@pytest.mark.slow
def test_reproduce_outputs_spell_no_value_one_way_and_never_nan(quick_report):
    """No NaN or inf in any CSV, the JSON or the report; no value is an empty CSV field, null
    in JSON and - in the report; booleans in the CSV files are true/false."""
    import re

    empty = 0
    for path in sorted(quick_report.rglob("*.csv")):
        for row in _csv_rows(path):
            for key, field in row.items():
                assert field.strip().lower() not in NOT_A_VALUE | {"null"}, (path.name, key)
                assert field not in ("True", "False"), (path.name, key, field)
                empty += field == ""
                if field.startswith("["):  # a list (the multipliers): JSON, null for no value
                    json.loads(field, parse_constant=_no_constant)
                    continue
                try:
                    x = float(field)
                except ValueError:
                    continue
                assert math.isfinite(x), (path.name, key, field)
    assert empty  # the quick run has values that do not exist (a reading without a gait)
    json.loads((quick_report / "summary.json").read_text(), parse_constant=_no_constant)
    text = (quick_report / "report.md").read_text()
    assert not re.search(r"(?i)(?<![\w-])[+-]?(nan|inf|infinity)(?![\w-])", text)
    tables = _md_tables(text)
    assert len(tables) >= 5
    for table in tables:
        for row in table:
            for key, cell in row.items():
                assert cell and cell.lower() not in NOT_A_VALUE | {"null", "true", "false"}, (
                    key,
                    row,
                )
    # a reading without a gait: empty fields in readings.csv, - in the report, the same rows
    readings = {r["reading"]: r for r in _csv_rows(quick_report / "readings.csv")}
    table = next(t for t in tables if t and "1 basin share (1)" in t[0])
    for row in table:
        csv_row = readings[row["reading"]]
        for n in ("1-linear", "2-growing-length", "3-falling-stiffness", "4-both"):
            assert (csv_row[f"{n} basin"] == "") == (row[f"{n[0]} basin share (1)"] == "-")
    assert any(r["1-linear basin"] == "" for r in readings.values())


def _at_edge(x: float, lo: float, hi: float) -> bool:
    tol = 1e-4 * (hi - lo)  # the optimiser's bound tolerance, of the range's width
    return x <= lo + tol or x >= hi - tol


@pytest.mark.slow
def test_reproduce_flags_stand_exactly_where_their_condition_holds(quick_report):
    """Each flag, per leg, in robustness.csv, legs.csv, optimisation.csv, summary.json and the
    report, against its condition computed from the numbers in the files."""
    import statistics
    import tomllib

    from springleg.io.config import load_config
    from springleg.reproduce import QUICK

    out = quick_report
    legs = {r["leg"]: r for r in _csv_rows(out / "legs.csv")}
    rob = {r["leg"]: r for r in _csv_rows(out / "robustness.csv")}
    opt = _csv_rows(out / "optimisation.csv")
    summary = json.loads((out / "summary.json").read_text())
    from springleg.reproduce import FRAGILE

    fig10 = {
        r["leg"]: r
        for r in next(
            t
            for t in _md_tables((out / "report.md").read_text())
            if t and "duty factor (1)" in t[0]
        )
    }
    box = {"touchdown_angle_deg": (10.0, 35.0), "sweep_rate": (2.0, 10.0)}  # the report's box
    seen = set()
    stance = {n: float(r["stance_time"]) for n, r in legs.items() if r["stance_time"]}
    for name, r in rob.items():
        cfg = tomllib.loads((out / "legs" / f"{name}.toml").read_text())
        assert "sweep_limit_deg" not in cfg["rules"]  # the range is [-phi0, phi0]
        sweep = cfg["model"]["sweep_rate"] * float(legs[name]["stance_time"])
        optima = [o for o in opt if o["leg"] == name and o["found"] == "true"]
        at_edge = [o for o in optima if any(_at_edge(float(o[k]), *lim) for k, lim in box.items())]
        share = float(r["basin_share"])
        others = statistics.median(v for n, v in stance.items() if n != name)
        steps = [
            float(r[f"step_{d}"])
            for d in ("down", "up")
            if float(r[f"step_{d}"]) != float(r[f"step_{d}_bound"])
        ]
        expected = {
            "basin_share_zero": share == 0.0,
            "basin_share_small": 0.0 < share <= QUICK.small_basin,
            "short_stance": sweep / (2 * math.radians(cfg["leg"]["touchdown_angle_deg"]))
            < QUICK.short_stance,
            "stance_shorter_than_others": stance[name] < QUICK.relative_stance * others,
            "step_of_millimetres": bool(steps) and min(steps) < QUICK.small_step,
            "step_down_at_bound": float(r["step_down"]) == float(r["step_down_bound"]),
            "step_up_at_bound": float(r["step_up"]) == float(r["step_up_bound"]),
            "optimum_at_bound": bool(at_edge),
        }
        # the gait's flight clearance, from its config's touchdown height
        base_model = load_config(out / "legs" / f"{name}.toml").model
        expected["grazing_flight"] = (
            float(legs[name]["max_height"]) - base_model.touchdown_height < QUICK.small_step
        )
        # each optimum: barely stable, grazing or tall, from its own written config
        for o in optima:
            m = load_config(out / "legs" / f"{name}-best-{o['objective']}.toml").model
            clearance = float(o["max_height"]) - m.touchdown_height
            marks = {
                "optimum_marginal": float(o["spectral_radius"]) >= QUICK.marginal_radius,
                "optimum_grazing": clearance < QUICK.small_step,
                "optimum_tall_flight": clearance >= QUICK.small_step
                and clearance > QUICK.tall_flight * m.touchdown_height,
            }
            for k, v in marks.items():
                assert (k in o["flags"]) == v, (name, o["objective"], k)
                expected[k] = expected.get(k, False) or v
        want = {k for k, v in expected.items() if v}
        # the optimiser's own verdict, where it gives one (Optimum.settled)
        unsettled = any(o.get("settled") == "false" for o in optima)
        if unsettled:
            want.add("optimum_unsettled")
        seen |= {(k, v) for k, v in expected.items()}
        assert set(filter(None, r["flags"].split("; "))) == want, name
        assert set(filter(None, legs[name]["flags"].split("; "))) == want, name
        assert set(summary["legs"][name]["flags"]) == want, name
        assert set(filter(None, fig10[name]["flags"].split(", "))) - {"-"} == want, name
        fragile = want & set(FRAGILE)
        assert ("fragile" in fig10[name]["stable"]) == bool(fragile), name
        for o in optima:
            assert ("optimum_at_bound" in o["flags"]) == (o in at_edge), (name, o["objective"])
    # both sides of the degenerate conditions occur in the quick run (leg 6 against 1-5)
    assert {("basin_share_zero", True), ("basin_share_zero", False)} <= seen
    assert {("short_stance", True), ("short_stance", False)} <= seen
    for row in _csv_rows(out / "readings.csv"):
        for n in ("1-linear", "2-growing-length", "3-falling-stiffness", "4-both"):
            zero = row[f"{n} basin"] != "" and float(row[f"{n} basin"]) == 0.0
            assert (row[f"{n} flags"] == "basin_share_zero") == zero
            small = row[f"{n} basin"] != "" and 0 < float(row[f"{n} basin"]) <= QUICK.small_basin
            assert (row[f"{n} flags"] == "basin_share_small") == small


@pytest.mark.slow
def test_reproduce_elastica_configs_say_how_its_stance_ends(quick_report):
    """The elastica leg's stance ends by its own guard (zero normal force): its configs say
    so, and the strides of the written gait end zero-force."""
    from springleg.io.config import load_config

    for path in sorted((quick_report / "legs").glob("*.toml")):
        text = path.read_text()
        elastica = 'stiffness_law = "elastica"' in text
        assert ("[rules] liftoff is not read" in text) == elastica, path.name
        if elastica:
            cfg = load_config(path)
            res = sl.simulate(cfg.model, cfg.initial, 3)
            assert res.outcome.ok and set(res.strides["liftoff_event"]) == {"zero-force"}


def test_the_elastica_leg_ends_stance_by_its_own_guard_under_either_liftoff_rule():
    """[rules] liftoff is not read for the elastica leg: both rules run the same strides,
    each ending where the normal force falls to zero."""
    import dataclasses

    model = leg_models()["6-elastica"]
    start = sl.InitialState(height=0.1215, speed=0.65)
    runs = []
    for rule in ("rest-length", "zero-force"):
        m = dataclasses.replace(model, rules=dataclasses.replace(model.rules, liftoff=rule))
        runs.append(sl.simulate(m, start, 4))
    assert runs[0].outcome.ok and runs[0].n_strides == 4
    assert set(runs[0].strides["liftoff_event"]) == {"zero-force"}
    np.testing.assert_array_equal(runs[0].strides.records, runs[1].strides.records)
