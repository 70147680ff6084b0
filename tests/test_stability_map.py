"""Stability maps: classes, executors agree, netCDF round trip."""

from __future__ import annotations

import math

import numpy as np
import pytest
import xarray as xr

import springleg as sl
from conftest import straight_leg
from springleg.io.tables import write_netcdf
from springleg.sweeps import CLASSES, Axis, parse_axis, stability_map


@pytest.fixture(scope="module")
def human():
    leg = straight_leg(math.radians(22.0), 20000.0, 1.0)
    return sl.ConservativeSLIP(mass=80.0, gravity=9.81, leg=leg)


def test_map_classes_and_executors_agree(human, tmp_path):
    x, y = Axis("touchdown_angle_deg", 18.0, 26.0, 5), Axis("stiffness", 16000.0, 24000.0, 3)
    calls = []
    a = stability_map(
        human,
        (1.0, 5.0),
        x,
        y,
        executor="serial",
        mesh=30,
        progress=lambda *call: calls.append(call),
    )
    b = stability_map(human, (1.0, 5.0), x, y, executor="processes", workers=2, mesh=30)
    c = stability_map(human, (1.0, 5.0), x, y, executor="dask", workers=2, mesh=30)
    d = stability_map(human, (1.0, 5.0), x, y, executor="threads", workers=2, mesh=30)
    # the progress protocol: rows 0 .. x.num of the one stage, each counted once
    assert calls == [("stability map rows", i, x.num) for i in range(x.num + 1)]
    for other in (b, c, d):
        xr.testing.assert_identical(a, other)
    cls = a["class"].values
    names = set(np.array(CLASSES)[cls.ravel()])
    assert {"stable", "unstable"} <= names
    # the point of the known self-stable gait (22 degrees, 20 kN/m; Seyfarth et al. 2002) is
    # a grid point, and it is stable
    here = a.sel(touchdown_angle_deg=22.0, stiffness=20000.0)
    assert CLASSES[int(here["class"])] == "stable"
    # checked by simulation, a second method: a run started 1 mm above the reported gait on
    # the same energy level returns to it
    h = float(here["apex_height"])
    energy = human.energy(0.0, 1.0, 5.0, 0.0)
    v = math.sqrt(2 * (energy / human.mass - human.gravity * (h + 1e-3)))
    run = sl.simulate(human, sl.InitialState(height=h + 1e-3, speed=v), 60)
    assert run.outcome is sl.Outcome.STRIDE_LIMIT
    assert run.strides["apex_height"][-1] == pytest.approx(h, abs=1e-7)
    stable = cls == CLASSES.index("stable")
    assert np.all(a["spectral_radius"].values[stable] < 1)
    assert np.all(a["spectral_radius"].values[cls == CLASSES.index("unstable")] >= 1)
    path = write_netcdf(a, tmp_path / "map.nc")
    back = xr.open_dataset(path)
    np.testing.assert_array_equal(back["class"].values, cls)
    np.testing.assert_allclose(back["apex_height"].values, a["apex_height"].values)
    back.close()


def test_clock_driven_map(tripod_config):
    x, y = Axis("damping", 5.0, 15.0, 3), Axis("sweep_rate", 3.5, 5.0, 3)
    ds = stability_map(tripod_config.model, (0.14, 0.5), x, y, executor="serial")
    assert ds["class"].dims == ("damping", "sweep_rate")
    assert np.all(ds["class"].values == CLASSES.index("stable"))
    assert "multiplier_2_real" in ds


@pytest.mark.parametrize(
    ("text", "match"),
    [
        ("stiffness=5:1:3", "reversed or empty"),
        ("stiffness=1:5:1", "at least 2"),
        ("stiffness:1:5:3", "NAME=START:STOP:NUM"),
        ("stifness=1:5:3", "unknown parameter"),
        ("stiffness=a:5:3", "must be numbers"),
    ],
)
def test_bad_axes(text, match):
    with pytest.raises(ValueError, match=match):
        parse_axis(text)


def test_axis_outside_the_physical_region(human):
    with pytest.raises(ValueError, match="mass must be > 0"):
        stability_map(human, (1.0, 5.0), Axis("mass", -1.0, 1.0, 3), Axis("stiffness", 1e4, 2e4, 3))
