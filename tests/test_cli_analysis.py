"""Command line of the analyses: fixed-point, fixed-points, continue, stability-map."""

from __future__ import annotations

import json

import pytest

from conftest import EXAMPLES
from springleg.cli import main

HUMAN = str(EXAMPLES / "human.toml")
TRIPOD = str(EXAMPLES / "edubot-tripod.toml")


def _run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_fixed_point_json(capsys):
    code, out, _ = _run(capsys, "fixed-point", TRIPOD, "--json")
    doc = json.loads(out)
    assert code == 0 and doc["converged"] is True and doc["stable"] is True
    assert doc["residual"] <= 1e-10
    assert doc["apex_height"] == pytest.approx(0.179513, rel=1e-5)
    assert len(doc["multipliers"]) == 2


def test_fixed_point_complex_multipliers_as_pairs(capsys):
    code, out, _ = _run(capsys, "fixed-point", HUMAN, "--json", "--section", "touchdown")
    doc = json.loads(out)
    assert code == 0 and doc["converged"] and len(doc["multipliers"]) == 1
    assert isinstance(doc["multipliers"][0], float)


def test_fixed_point_none_found_exits_1_with_json(capsys):
    code, out, err = _run(capsys, "fixed-point", str(EXAMPLES / "edubot.toml"), "--json")
    doc = json.loads(out)
    assert code == 1 and doc["converged"] is False and err == ""


def test_fixed_points_table_and_json(capsys):
    code, out, _ = _run(capsys, "fixed-points", HUMAN)
    assert code == 0 and "2 fixed point(s)" in out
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
        "speed",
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
    lines = (tmp_path / "branch.csv").read_text().splitlines()
    assert lines[0].startswith("speed,apex_height,apex_height,apex_speed")
    assert sum("fold" in ln for ln in lines[1:]) == 1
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
        (["continue", HUMAN, "--param", "speed", "--from", "2", "--to", "2"], "empty"),
        (["continue", HUMAN, "--param", "speed", "--from", "nan", "--to", "2"], "finite"),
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
