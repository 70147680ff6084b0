"""Command line of the analyses: fixed-point, fixed-points, continue, stability-map."""

from __future__ import annotations

import csv
import json

import numpy as np
import pytest

from conftest import EXAMPLES
from springleg.cli import main

HUMAN = str(EXAMPLES / "human.toml")
TRIPOD = str(EXAMPLES / "edubot-tripod.toml")


def _run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_fixed_point_json(capsys, tripod_config):
    import springleg as sl

    code, out, _ = _run(capsys, "fixed-point", TRIPOD, "--json")
    doc = json.loads(out)
    assert code == 0 and doc["converged"] is True and doc["stable"] is True
    assert doc["residual"] <= 1e-10
    # a second method: the stable gait attracts, so a long run from the config's initial state
    # settles on it (the multipliers' modulus is below 0.8: 150 strides shrink an error 1e14x)
    res = sl.simulate(tripod_config.model, tripod_config.initial, 150)
    assert res.strides["apex_height"][-1] == pytest.approx(doc["apex_height"], abs=1e-9)
    assert res.strides["apex_speed"][-1] == pytest.approx(doc["apex_speed"], abs=1e-9)
    assert len(doc["multipliers"]) == 2
    # the clock-driven touchdown reset keeps only the radial rate: the map has rank one, so
    # one multiplier is exactly 0 (docs/periodic-gaits.md); both written as [re, im]
    mu = np.array(doc["multipliers"]) @ np.array([1.0, 1.0j])
    assert min(abs(mu)) < 1e-8 and doc["spectral_radius"] == pytest.approx(max(abs(mu)))


def _pairs(doc):
    assert all(isinstance(m, list) and len(m) == 2 for m in doc["multipliers"])
    assert all(isinstance(v, float) for m in doc["multipliers"] for v in m)
    return np.array(doc["multipliers"]) @ np.array([1.0, 1.0j])


def test_fixed_point_real_multipliers_as_pairs(capsys):
    code, out, _ = _run(capsys, "fixed-point", HUMAN, "--json", "--section", "touchdown")
    doc = json.loads(out)
    assert code == 0 and doc["converged"] and len(doc["multipliers"]) == 1
    (mu,) = _pairs(doc)
    # the reduced map of a conservative model is 1-D: its multiplier is real
    assert mu.imag == 0.0 and abs(mu) == pytest.approx(doc["spectral_radius"])


def test_fixed_point_complex_multipliers_as_pairs(capsys):
    """The elastica leg (two degrees of freedom in stance) has a complex pair; it is written in
    the same [re, im] form as every other leg's multipliers."""
    code, out, _ = _run(capsys, "fixed-point", str(EXAMPLES / "edubot-elastica.toml"), "--json")
    doc = json.loads(out)
    assert code == 0 and doc["converged"]
    mu = _pairs(doc)
    assert mu.size == 2 and abs(mu[0].imag) > 0.1  # a genuinely complex pair
    assert mu[1] == pytest.approx(np.conj(mu[0]), abs=1e-12)  # a real map's pair is conjugate
    assert abs(mu[0]) == pytest.approx(doc["spectral_radius"], rel=1e-12)


def test_fixed_point_json_gives_the_gait_metrics(capsys, tripod_config):
    """mean speed, cost of transport, duty factor, stance and flight time of the gait, checked
    against a simulation from its apex (stride length over stride time, stance over stride)."""
    import springleg as sl

    code, out, _ = _run(capsys, "fixed-point", TRIPOD, "--json")
    doc = json.loads(out)
    met = doc["metrics"]
    res = sl.simulate(
        tripod_config.model, sl.InitialState(height=doc["apex_height"], speed=doc["apex_speed"]), 1
    )
    s = res.strides
    stride_time = s["apex_time"][0] - s["start_time"][0]
    length = s["apex_x"][0] - tripod_config.initial.x
    assert met["mean_speed"] == pytest.approx(length / stride_time, rel=1e-8)
    assert met["stance_time"] == pytest.approx(s["stance_time"][0], rel=1e-8)
    assert met["flight_time"] == pytest.approx(s["flight_time"][0], rel=1e-8)
    assert met["stance_time"] + met["flight_time"] == pytest.approx(stride_time, rel=1e-8)
    assert met["duty_factor"] == pytest.approx(met["stance_time"] / stride_time, rel=1e-8)
    assert met["apex_speed"] == pytest.approx(doc["apex_speed"], rel=1e-8)
    assert met["mean_speed"] < met["apex_speed"]  # stance brakes the body below its apex speed
    assert met["cost_of_transport"] > 0  # the damper takes energy that the motor puts back


def test_fixed_point_none_found_exits_1_with_json(capsys):
    code, out, err = _run(capsys, "fixed-point", str(EXAMPLES / "edubot.toml"), "--json")
    doc = json.loads(out)
    assert code == 1 and doc["converged"] is False
    # no error on stderr: only the file's keys that have no effect, each named once
    assert all(line.startswith("springleg: warning: ") for line in err.splitlines())


def test_fixed_points_table_and_json(capsys):
    code, out, _ = _run(capsys, "fixed-points", HUMAN)
    assert code == 0 and "2 fixed points in the box" in out
    code, out, _ = _run(
        capsys, "fixed-points", HUMAN, "--json", "--box", "0.93:1.2", "--mesh", "20"
    )
    doc = json.loads(out)
    assert code == 0 and len(doc["fixed_points"]) == 1 and doc["fixed_points"][0]["stable"]


def test_continue_writes_csv_and_png(capsys, tmp_path):
    code, out, _ = _run(
        capsys,
        "continue",
        HUMAN,
        "--param",
        "level_speed",
        "--from",
        "5",
        "--to",
        "3",
        "--out",
        str(tmp_path),
        "--json",
    )
    doc = json.loads(out)
    assert code == 0 and len(doc["folds"]) == 1 and doc["points"] > 5
    with (tmp_path / "branch.csv").open() as fh:
        rows = list(csv.reader(fh))
    head = rows[0]
    assert len(head) == len(set(head)), head  # no column written twice
    assert head[:3] == ["level_speed", "apex_height", "apex_speed"]
    assert sum(r[head.index("mark")] == "fold" for r in rows[1:]) == 1
    # the branch turns at the fold: the speed falls to it and rises after it
    speed = np.array([float(r[0]) for r in rows[1:]])
    k = [r[head.index("mark")] for r in rows[1:]].index("fold")
    assert speed[k] == speed.min() and speed[k] == pytest.approx(doc["folds"][0])
    # the message says where the branch turned, not that it reached the range's end (3 m/s)
    assert "fold" in doc["message"] and f"{doc['folds'][0]:.6g}" in doc["message"]
    assert "reached the end" not in doc["message"]
    assert (tmp_path / "branch.png").read_bytes()[:4] == b"\x89PNG"


def test_stability_map_writes_netcdf_and_png(capsys, tmp_path):
    code, out, _ = _run(
        capsys,
        "stability-map",
        HUMAN,
        "--x",
        "touchdown_angle_deg=20:24:3",
        "--y",
        "stiffness=1.8e4:2.2e4:3",
        "--out",
        str(tmp_path),
        "--executor",
        "serial",
        "--mesh",
        "20",
    )
    assert code == 0 and "stable" in out
    assert (tmp_path / "map.nc").stat().st_size > 0
    assert (tmp_path / "map.png").read_bytes()[:4] == b"\x89PNG"


@pytest.mark.parametrize(
    ("argv", "expected"),
    [
        (
            ["continue", HUMAN, "--param", "stifness", "--from", "1", "--to", "2"],
            "unknown parameter",
        ),
        (["continue", HUMAN, "--param", "level_speed", "--from", "2", "--to", "2"], "empty"),
        (["continue", HUMAN, "--param", "level_speed", "--from", "nan", "--to", "2"], "finite"),
        (["continue", HUMAN, "--param", "damping", "--from", "1", "--to", "2"], "clock-driven"),
        (
            ["stability-map", HUMAN, "--x", "stiffness=3:1:4", "--y", "mass=1:2:3", "--out", "o"],
            "reversed or empty",
        ),
        (
            ["stability-map", HUMAN, "--x", "stiffness=1:3:1", "--y", "mass=1:2:3", "--out", "o"],
            "at least 2",
        ),
        (
            ["stability-map", HUMAN, "--x", "stiffness", "--y", "mass=1:2:3", "--out", "o"],
            "NAME=START:STOP:NUM",
        ),
        (
            [
                "stability-map",
                HUMAN,
                "--x",
                "stiffness=1e4:2e4:3",
                "--y",
                "stiffness=1:2:3",
                "--out",
                "o",
            ],
            "same parameter",
        ),
        (["fixed-points", HUMAN, "--box", "0.5:0.9"], "at or below the touchdown height"),
        (["fixed-points", HUMAN, "--box", "1.2:1.0"], "increasing range"),
        (["fixed-points", HUMAN, "--box", "1:2,3:4"], "needs 1 range"),
        (["fixed-points", TRIPOD, "--box", "x:y,1:2"], "LO:HI"),
        (["fixed-point", "missing.toml"], "no such file"),
    ],
)
def test_bad_analysis_input(capsys, argv, expected, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    code, out, err = _run(capsys, *argv)
    assert code == 2 and err.count("\n") == 1 and expected in err and "Traceback" not in err
