"""One meaning per name: every angle signed the same way, the columns of strides.csv once
each and equal to the API's, and the angles checked against the geometry of the leg."""

from __future__ import annotations

import csv
import math

import numpy as np
import pytest

import springleg as sl
from conftest import EXAMPLES
from springleg.cli import main
from springleg.io.output import STRIDE_CSV_COLUMNS


def _runs():
    tripod = sl.load_config(EXAMPLES / "edubot-tripod.toml")
    human = sl.load_config(EXAMPLES / "human.toml")
    return [
        pytest.param(tripod.model, tripod.initial, id="clock-driven"),
        pytest.param(human.model, human.initial, id="conservative"),
    ]


@pytest.mark.parametrize(("model", "initial"), _runs())
def test_angles_are_signed_leg_angles(model, initial):
    """Touchdown and liftoff angles are the leg angle phi (hip to foot, from the vertical,
    negative with the foot ahead): touchdown at exactly -phi0, and at both events the hip sits
    at (foot_x + r sin(phi), r cos(phi)): behind the foot while phi < 0."""
    res = sl.simulate(model, initial, 10)
    s = res.strides
    assert res.n_strides == 10
    phi0 = model.leg.touchdown_angle
    np.testing.assert_array_equal(s["touchdown_leg_angle"], -phi0)
    l0 = model.leg.rest_length_at(-phi0)
    np.testing.assert_allclose(s["touchdown_x"], s["foot_x"] + l0 * np.sin(-phi0), atol=1e-12)
    np.testing.assert_allclose(s["touchdown_y"], l0 * np.cos(phi0), rtol=1e-12)
    r, phi = s["liftoff_length"], s["liftoff_leg_angle"]
    np.testing.assert_allclose(s["liftoff_x"], s["liftoff_foot_x"] + r * np.sin(phi), atol=1e-10)
    np.testing.assert_allclose(s["liftoff_y"], r * np.cos(phi), rtol=1e-10)
    # running forwards the leg lifts off behind the hip: the same sign convention says so
    assert np.all(phi > 0) and np.all(s["touchdown_leg_angle"] < 0)


def test_sweep_limit_liftoff_angle_is_plus_phi0(edubot_config):
    """The literal Edubot gait ends its first stance at the sweep limit +phi0 (README)."""
    res = sl.simulate(edubot_config.model, edubot_config.initial, 5)
    s = res.strides
    phi0 = edubot_config.model.leg.touchdown_angle
    assert s["liftoff_event"][0] == "sweep-limit"
    assert s["liftoff_leg_angle"][0] == pytest.approx(phi0, abs=1e-12)
    assert s["touchdown_leg_angle"][0] == -phi0


def test_strides_csv_has_each_column_once_and_the_api_values(tmp_path, capsys, tripod_config):
    out = tmp_path / "o"
    assert (
        main(
            ["simulate", str(EXAMPLES / "edubot-tripod.toml"), "--strides", "4"]
            + ["--out", str(out)]
        )
        == 0
    )
    capsys.readouterr()
    with (out / "strides.csv").open() as fh:
        rows = list(csv.DictReader(fh))
    head = list(rows[0])
    assert head == list(STRIDE_CSV_COLUMNS) and len(set(head)) == len(head)
    assert "speed" not in head and "apex_speed" in head
    res = sl.simulate(tripod_config.model, tripod_config.initial, 4)
    for name in ("touchdown_leg_angle", "liftoff_leg_angle", "apex_speed", "apex_height"):
        np.testing.assert_array_equal([float(r[name]) for r in rows], res.strides[name])
    phi0 = math.radians(20.0)  # touchdown_angle_deg of the example
    assert all(float(r["touchdown_leg_angle"]) == pytest.approx(-phi0, abs=1e-15) for r in rows)
