"""The design atlas (springleg atlas run): spec, store, resume, executors, and agreement with
the stability map and with `springleg fixed-point`."""

from __future__ import annotations

import contextlib
import io
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

xr = pytest.importorskip("xarray")
pytest.importorskip("zarr")

from springleg.cli import main  # noqa: E402
from springleg.engine.initial import InitialState  # noqa: E402
from springleg.engine.outcomes import Outcome  # noqa: E402
from springleg.errors import SpringlegError  # noqa: E402
from springleg.io.atlas import open_store, parse_spec, read_spec  # noqa: E402
from springleg.io.config import dump_config  # noqa: E402
from springleg.sweeps import atlas as atlas_mod  # noqa: E402
from springleg.sweeps.atlas import GAIT_CLASSES, OUTCOMES, SEEDS, run_atlas  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
TRIPOD = ROOT / "examples" / "edubot-tripod.toml"

# three axes over the tripod gait; the slowest axis holds a leg that cannot hold a gait
SPEC = f"""
config = "{TRIPOD.as_posix()}"
[axes]
touchdown_angle_deg = "16:24:3"
damping = [5.0, 10.0]
sweep_rate = {{ log = "3.5:5:4" }}
[search]
chunk = {{ touchdown_angle_deg = 1, damping = 1 }}
"""


def _write(tmp_path: Path, text: str = SPEC, name: str = "spec.toml") -> Path:
    p = tmp_path / name
    p.write_text(text, encoding="utf-8")
    return p


def _build(spec, path: Path, **kw) -> Path:
    store = open_store(path, spec)
    run_atlas(spec, store.write, done=store.done(), **kw)
    store.finish()
    return path


def _load(path: Path):
    # the flags as stored, int8 codes (xarray would mask their fill value, not_computed)
    with xr.open_zarr(path, mask_and_scale=False) as ds:
        return ds.load()


def test_store_follows_the_schema(tmp_path):
    spec = read_spec(_write(tmp_path))
    ds = _load(_build(spec, tmp_path / "a.zarr"))
    assert ds["found"].dims == ("touchdown_angle_deg", "damping", "sweep_rate")
    assert ds["apex_state"].dims[-1] == "state" and list(ds["state"].values) == ["y", "x_dot"]
    assert ds["multiplier_real"].dims[-1] == "multiplier" and ds.sizes["multiplier"] == 2
    assert ds["touchdown_angle_deg"].attrs["units"] == "deg"
    assert ds["sweep_rate"].attrs["units"] == "rad/s"
    np.testing.assert_allclose(ds["sweep_rate"].values, np.geomspace(3.5, 5.0, 4))
    for name, units in (("mean_speed", "m/s"), ("stance_time", "s"), ("duty_factor", "1")):
        assert ds[name].attrs["units"] == units and ds[name].attrs["long_name"]
    for name, meanings in (("outcome", OUTCOMES), ("gait_class", GAIT_CLASSES), ("seed", SEEDS)):
        assert ds[name].attrs["flag_meanings"].split() == list(meanings)
        assert list(ds[name].attrs["flag_values"]) == list(range(len(meanings)))
    assert ds.attrs["format"] == atlas_mod.FORMAT and "sweep_rate" in ds.attrs["spec"]
    assert "[model]" in ds.attrs["base_config"]
    found = ds["found"].values
    assert np.array_equal(found, ds["outcome"].values == OUTCOMES.index("periodic"))
    assert np.all(np.isnan(ds["mean_speed"].values[~found]))
    assert np.all(np.isfinite(ds["mean_speed"].values[found]))
    # a gait is periodic: its duty factor is stance over stride time, in (0, 1)
    df = ds["duty_factor"].values[found]
    np.testing.assert_allclose(df, (ds["stance_time"] / ds["stride_time"]).values[found])
    assert np.all((df > 0) & (df < 1))
    shares = ds.attrs["seed_neighbour_share"] + ds.attrs["seed_mesh_share"]
    assert found.any() and shares == pytest.approx(1.0)
    # each line of 4 sweep rates: its first point has no neighbour
    assert ds.attrs["seed_mesh_share"] >= 6 / found.sum() - 1e-12
    assert ds["chunk_done"].values.tolist() == [1] * spec.n_chunks


def test_point_equals_fixed_point_on_its_config(tmp_path):
    spec = read_spec(_write(tmp_path))
    ds = _load(_build(spec, tmp_path / "a.zarr"))
    idx = np.argwhere(ds["found"].values)[-1]
    model, _ = spec.point(idx)
    here = ds.isel(dict(zip(spec.dims, idx, strict=True)))
    h, v = (float(x) for x in here["apex_state"].values)
    cfg = tmp_path / "point.toml"
    cfg.write_text(dump_config(model, InitialState(height=h, speed=v)), encoding="utf-8")
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        code = main(["fixed-point", str(cfg), "--json", "--jacobian", "fd"])
    assert code == 0
    doc = json.loads(out.getvalue())
    assert doc["apex_height"] == pytest.approx(h, rel=1e-9)
    assert doc["apex_speed"] == pytest.approx(v, rel=1e-9)
    assert doc["spectral_radius"] == pytest.approx(float(here["spectral_radius"]), abs=1e-6)
    for key in ("mean_speed", "cost_of_transport", "duty_factor", "stance_time", "stride_time"):
        assert doc["metrics"][key] == pytest.approx(float(here[key]), rel=1e-7), key


def test_two_axes_equal_the_stability_map(tmp_path):
    from springleg.sweeps.grid import Axis
    from springleg.sweeps.stability import stability_map

    text = f"""
config = "{TRIPOD.as_posix()}"
[axes]
touchdown_angle_deg = "10:30:5"
sweep_rate = "3:6:8"
[search]
chunk = {{ touchdown_angle_deg = 5, sweep_rate = 8 }}
"""
    spec = read_spec(_write(tmp_path, text))
    ds = _load(_build(spec, tmp_path / "a.zarr"))
    x, y = Axis("touchdown_angle_deg", 10, 30, 5), Axis("sweep_rate", 3, 6, 8)
    ref = stability_map(spec.model, spec.guess, x, y, executor="serial", settings=spec.settings)
    classes = ds["gait_class"].values
    assert set(np.unique(classes)) >= {GAIT_CLASSES.index("stable"), GAIT_CLASSES.index("none")}
    np.testing.assert_array_equal(classes, ref["class"].values)
    found = ds["found"].values
    np.testing.assert_allclose(
        ds["apex_height"].values[found], ref["apex_height"].values[found], rtol=1e-8
    )
    np.testing.assert_allclose(
        ds["apex_speed"].values[found], ref["apex_speed"].values[found], rtol=1e-8
    )
    np.testing.assert_allclose(
        ds["spectral_radius"].values[found], ref["spectral_radius"].values[found], atol=1e-6
    )


def test_executors_write_the_same_store(tmp_path, monkeypatch):
    pytest.importorskip("distributed")
    spec = read_spec(_write(tmp_path))
    serial = _load(_build(spec, tmp_path / "serial.zarr", executor="serial", workers=1))
    procs = _load(_build(spec, tmp_path / "procs.zarr", executor="processes", workers=2))
    # a LocalCluster of 2 workers in this process: quick to start, the same scheduler
    monkeypatch.setitem(atlas_mod.LOCAL_CLUSTER, "processes", False)
    dask = _load(_build(spec, tmp_path / "dask.zarr", executor="dask", workers=2))
    xr.testing.assert_identical(serial, procs)
    xr.testing.assert_identical(serial, dask)


def _scheduler_address(info: Path, proc: subprocess.Popen, log: Path) -> str:
    """The address a ``dask scheduler --scheduler-file`` wrote (the file may be seen before
    its JSON is complete)."""
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline:
        assert proc.poll() is None, f"the scheduler ended: {log.read_text()[-2000:]}"
        try:
            return json.loads(info.read_text())["address"]
        except (OSError, ValueError, KeyError):
            time.sleep(0.1)
    raise AssertionError(f"no scheduler file after 120 s: {log.read_text()[-2000:]}")


@pytest.mark.slow
def test_a_scheduler_and_workers_started_by_hand_write_the_same_store(tmp_path):
    """docs/atlas.md's commands for a cluster by hand, on this machine: a ``dask scheduler``
    and a ``dask worker`` of two processes, and ``atlas run --scheduler ADDRESS`` once both
    have joined (nothing shared with the atlas process but the network): the store is the
    serial one."""
    pytest.importorskip("distributed")
    from distributed import Client

    spec_path = _write(tmp_path)
    serial = _load(_build(read_spec(spec_path), tmp_path / "serial.zarr", executor="serial"))
    env = {**os.environ, "SPRINGLEG_COMPILE_NOTE": "0"}
    env["PYTHONPATH"] = str(ROOT / "src") + os.pathsep + env.get("PYTHONPATH", "")
    info = tmp_path / "scheduler.json"
    dask = [sys.executable, "-m", "dask"]
    logs = [tmp_path / "scheduler.log", tmp_path / "worker.log"]
    procs = []

    def start(args, log):
        with open(log, "w") as out:  # the child keeps its own handle
            # a session of its own: the worker's nanny and its processes end together
            procs.append(subprocess.Popen(dask + args, env=env, stdout=out, stderr=out,
                                          start_new_session=True))  # fmt: skip

    try:
        start(["scheduler", "--port", "0", "--no-dashboard", "--scheduler-file", str(info)],
              logs[0])  # fmt: skip
        address = _scheduler_address(info, procs[0], logs[0])
        start(["worker", address, "--nthreads", "1", "--nworkers", "2", "--no-dashboard"],
              logs[1])  # fmt: skip
        with Client(address, timeout="60s") as client:
            client.wait_for_workers(2, timeout=120)
        store = tmp_path / "cluster.zarr"
        cmd = [sys.executable, "-m", "springleg", "atlas", "run", str(spec_path), "--out",
               str(store), "--executor", "dask", "--scheduler", address]  # fmt: skip
        res = subprocess.run(cmd, env=env, capture_output=True, text=True, timeout=600)
        assert res.returncode == 0, res.stderr
        assert "on 2 workers" in res.stdout, res.stdout  # both took part
        xr.testing.assert_identical(_load(store), serial)
    finally:
        for proc in reversed(procs):
            with contextlib.suppress(ProcessLookupError):
                os.killpg(proc.pid, signal.SIGTERM)
        for proc in procs:
            try:
                proc.wait(timeout=30)
            except subprocess.TimeoutExpired:
                with contextlib.suppress(ProcessLookupError):
                    os.killpg(proc.pid, signal.SIGKILL)
                proc.wait()


def test_a_scheduler_without_workers_is_waited_for_with_a_note(tmp_path, capsys):
    """A scheduler whose workers have not joined yet (batch jobs still queued): the atlas says
    so on stderr and waits; the workers that join then compute the serial store."""
    pytest.importorskip("distributed")
    import threading

    from distributed import LocalCluster

    spec = read_spec(_write(tmp_path))
    serial = _load(_build(spec, tmp_path / "serial.zarr", executor="serial"))
    kw = {"n_workers": 0, "processes": False, "dashboard_address": None}
    with LocalCluster(threads_per_worker=1, **kw) as cluster:
        address = cluster.scheduler_address
        store = open_store(tmp_path / "late.zarr", spec)
        done: list = []

        def run():
            try:
                done.append(run_atlas(spec, store.write, executor="dask", scheduler=address))
            except BaseException as exc:  # noqa: BLE001 - shown by the assertion below
                done.append(exc)

        worker = threading.Thread(target=run, daemon=True)
        worker.start()
        deadline = time.monotonic() + 60
        err = ""
        while "has no workers yet" not in err and time.monotonic() < deadline:
            time.sleep(0.1)
            err += capsys.readouterr().err
        assert f"the dask scheduler at {address} has no workers yet" in err
        assert worker.is_alive()  # waiting, not failed
        cluster.scale(2)
        worker.join(300)
        assert done and not isinstance(done[0], BaseException), done
        store.finish()
    xr.testing.assert_identical(_load(tmp_path / "late.zarr"), serial)


def _chunks_stored(store: Path) -> int:
    folder = store / "chunk_done"
    if not folder.is_dir():
        return 0
    return sum(1 for p in folder.iterdir() if not p.name.startswith("."))


@pytest.mark.slow
def test_resume_after_sigkill_equals_an_uninterrupted_run(tmp_path):
    text = SPEC.replace('"16:24:3"', '"14:26:5"').replace("[5.0, 10.0]", "[5.0, 7.5, 10.0]")
    spec_path = _write(tmp_path, text)
    spec = read_spec(spec_path)
    assert spec.n_chunks == 15
    store = tmp_path / "killed.zarr"
    cmd = [sys.executable, "-m", "springleg", "atlas", "run", str(spec_path), "--out", str(store)]
    env = {**os.environ, "SPRINGLEG_COMPILE_NOTE": "0"}
    proc = subprocess.Popen(cmd + ["--workers", "1"], env=env, stderr=subprocess.DEVNULL)
    deadline = time.monotonic() + 120
    while _chunks_stored(store) < 3 and proc.poll() is None and time.monotonic() < deadline:
        time.sleep(0.02)
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    stored = _chunks_stored(store)
    assert 3 <= stored < spec.n_chunks, "the kill must land in the middle of the run"
    res = subprocess.run(cmd, env=env, capture_output=True, text=True, timeout=300)
    assert res.returncode == 0, res.stderr
    assert f"resuming {store}" in res.stderr
    whole = _load(_build(spec, tmp_path / "whole.zarr"))
    xr.testing.assert_identical(_load(store), whole)


def test_resume_refuses_another_spec(tmp_path, capsys):
    spec_path = _write(tmp_path)
    store = tmp_path / "a.zarr"
    open_store(store, read_spec(spec_path))
    _write(tmp_path, SPEC.replace("[5.0, 10.0]", "[5.0, 9.0]"))
    code = main(["atlas", "run", str(spec_path), "--out", str(store)])
    err = capsys.readouterr().err
    assert code == 2 and len(err.strip().splitlines()) == 1
    assert "holds an atlas of another spec" in err and "--force" in err


@pytest.mark.parametrize(
    ("change", "message"),
    [
        (("touchdown_angle_deg", "stifness"), "unknown parameter 'stifness'"),
        (('"16:24:3"', '"24:16:3"'), "reversed or empty"),
        (('"16:24:3"', '"16:24"'), "START:STOP:NUM"),
        (('log = "3.5:5:4"', 'log = "0:5:4"'), "log range needs ends > 0"),
        (("[5.0, 10.0]", "[5.0, 5.0]"), "values repeat"),
        (("damping = 1", "rate = 1"), "chunk names 'rate', not an axis"),
        (("[search]", "[serch]"), "unknown key or table 'serch'"),
        (("[5.0, 10.0]", "[-5.0, 10.0]"), "axis damping: "),
        (('config = "', 'config = "nope/'), "no such file"),
    ],
)
def test_spec_errors_are_one_line(tmp_path, change, message):
    text = SPEC.replace(*change)
    assert text != SPEC
    with pytest.raises(SpringlegError, match=message):
        parse_spec(text, "spec.toml")


def test_leg_axis_and_its_tables(tmp_path):
    legs = """
[legs.straight]
touchdown_angle_deg = 20.0
stiffness = 4200.0
rest_length = 0.135
[legs.c-leg]
touchdown_angle_deg = 20.0
stiffness = 4200.0
rest_length_law = "c-leg"
radius = 0.0675
"""
    text = f'config = "{TRIPOD.as_posix()}"\n[axes]\nleg = ["straight", "c-leg"]\n'
    text += 'sweep_rate = "3.5:5:3"\n' + legs
    spec = parse_spec(text)
    ds = _load(_build(spec, tmp_path / "legs.zarr"))
    assert list(ds["leg"].values) == ["straight", "c-leg"]
    assert ds["found"].values.any()
    with pytest.raises(SpringlegError, match=r"no \[legs.tripod\] table"):
        parse_spec(text.replace('"c-leg"]', '"tripod"]'))
    with pytest.raises(SpringlegError, match="no axis 'leg'"):
        parse_spec(text.replace('leg = ["straight", "c-leg"]\n', ""))
    with pytest.raises(SpringlegError, match="axis radius"):
        parse_spec(text.replace("sweep_rate =", 'radius = "0.05:0.07:2"\nsweep_rate ='))


def test_cli_errors_exit_2_with_one_line(tmp_path, capsys):
    spec_path = _write(tmp_path, SPEC.replace("damping = [5.0, 10.0]", "damping = []"))
    code = main(["atlas", "run", str(spec_path), "--out", str(tmp_path / "x.zarr")])
    err = capsys.readouterr().err
    assert code == 2 and len(err.strip().splitlines()) == 1 and "axis damping" in err
    good = _write(tmp_path, SPEC, "good.toml")
    code = main(["atlas", "run", str(good), "--out", str(tmp_path / "y.zarr"), "--chunk", "x"])
    assert code == 2
    code = main(
        ["atlas", "run", str(good), "--out", str(tmp_path / "y.zarr"), "--scheduler", "local"]
    )
    err = capsys.readouterr().err
    assert code == 2 and "--executor dask" in err


def test_inline_config_reads_as_the_file():
    import tomllib

    tables = tomllib.loads(TRIPOD.read_text())
    inline = "[axes]\nsweep_rate = [4.0, 4.5]\n" + "".join(
        f"[config.{name}]\n" + "".join(f"{k} = {json.dumps(v)}\n" for k, v in t.items())
        for name, t in tables.items()
        if t
    )
    by_path = parse_spec(f'config = "{TRIPOD.as_posix()}"\n[axes]\nsweep_rate = [4.0, 4.5]\n')
    spec = parse_spec(inline)
    assert spec.model == by_path.model and spec.guess == by_path.guess
    assert "[model]" in spec.base_config


def test_conservative_atlas_finds_the_stability_maps_gaits(tmp_path):
    from springleg.sweeps.grid import Axis
    from springleg.sweeps.stability import stability_map

    conservative = ROOT / "examples" / "edubot-conservative.toml"
    text = f"""
config = "{conservative.as_posix()}"
[axes]
touchdown_angle_deg = "18:26:3"
level_speed = "0.6:1.0:4"
"""
    spec = read_spec(_write(tmp_path, text))
    assert spec.multipliers == 1
    ds = _load(_build(spec, tmp_path / "c.zarr"))
    x, y = Axis("touchdown_angle_deg", 18, 26, 3), Axis("level_speed", 0.6, 1.0, 4)
    ref = stability_map(spec.model, spec.guess, x, y, executor="serial", settings=spec.settings)
    found = ds["found"].values
    assert found.any()
    np.testing.assert_array_equal(found, ref["fixed_points"].values > 0)
    # one gait on each of these levels: the branch continued is the map's most stable one
    assert np.all(ref["fixed_points"].values[found] == 1)
    np.testing.assert_array_equal(ds["gait_class"].values, ref["class"].values)
    np.testing.assert_allclose(
        ds["apex_height"].values[found], ref["apex_height"].values[found], rtol=1e-9
    )
    # on the energy level: E = M g h + M v^2 / 2 at each gait's apex
    m = spec.model
    h, v = ds["apex_height"].values[found], ds["apex_speed"].values[found]
    e = m.mass * m.gravity * h + 0.5 * m.mass * v**2
    l0 = m.leg.rest_length_at(-m.leg.touchdown_angle)
    speeds = np.broadcast_to(ds["level_speed"].values, found.shape)[found]
    np.testing.assert_allclose(e, m.mass * m.gravity * l0 + 0.5 * m.mass * speeds**2, rtol=1e-9)


def test_a_base_config_key_without_effect_is_a_warning(tmp_path, capsys):
    base = tmp_path / "base.toml"
    base.write_text(TRIPOD.read_text().replace("[leg]\n", "[leg]\nradius = 0.08\n", 1))
    spec = _write(tmp_path, SPEC.replace(TRIPOD.as_posix(), base.as_posix()))
    code = main(["atlas", "run", str(spec), "--out", str(tmp_path / "w.zarr")])
    err = capsys.readouterr().err
    assert code == 0 and "warning: " in err and "radius has no effect" in err


def test_a_killed_runs_unwritten_points_are_not_computed(tmp_path, capsys):
    # a run killed after one chunk, and midway through a second (its arrays written, not
    # its flag): the store as SIGKILL leaves it
    spec_path = _write(tmp_path)
    spec = read_spec(spec_path)
    path = tmp_path / "killed.zarr"
    store = open_store(path, spec)
    store.write(0, atlas_mod.compute_chunk(spec, 0))
    region = spec.chunk_slices(1)
    for name, arr in atlas_mod.compute_chunk(spec, 1).items():
        store._group[name][region] = arr
    # what the writer left on disk: fills that mean "not computed", never a stable gait
    raw = _load(path)
    rest = np.ones(spec.shape, dtype=bool)
    rest[spec.chunk_slices(0)] = rest[region] = False
    assert np.all(raw["outcome"].values[rest] == OUTCOMES.index("not_computed"))
    assert np.all(raw["gait_class"].values[rest] == GAIT_CLASSES.index("not_computed"))
    assert np.all(np.isnan(raw["mean_speed"].values[rest]))
    # what a reader sees: only chunk 0, the one flagged done
    from springleg.io.atlas import open_atlas

    ds = open_atlas(path)
    cls = ds["gait_class"].values
    computed = np.zeros(spec.shape, dtype=bool)
    computed[spec.chunk_slices(0)] = True
    assert np.all(cls[~computed] == GAIT_CLASSES.index("not_computed"))
    assert not ds["found"].values[~computed].any()
    assert np.all(np.isnan(ds["spectral_radius"].values[~computed]))
    stable0 = int((cls[computed] == GAIT_CLASSES.index("stable")).sum())
    found0 = int(ds["found"].values.sum())
    for cond, want in (("stable", stable0), ("outcome == 'periodic'", found0)):
        assert main(["atlas", "query", str(path), "--where", cond, "--json"]) == 0
        out, err = capsys.readouterr()
        assert len(json.loads(out)["points"]) == want, cond
        assert err.count(f"1 of {spec.n_chunks} chunks done") == 1


def test_results_held_stay_bounded_by_the_chunks_in_flight(tmp_path):
    # memory is bounded by the chunks in flight, not by the grid: at each chunk handed over,
    # the futures still holding a chunk's arrays are at most IN_FLIGHT x workers
    import concurrent.futures as cf
    import gc

    spec = read_spec(_write(tmp_path))
    assert spec.n_chunks > 2 * atlas_mod.IN_FLIGHT
    held = []

    def on_chunk(cid, arrays):
        gc.collect()
        alive = [f for f in gc.get_objects() if isinstance(f, cf.Future) and f.done() and f._result]
        held.append(len(alive))

    run_atlas(spec, on_chunk, executor="processes", workers=1)
    assert len(held) == spec.n_chunks
    assert max(held) <= atlas_mod.IN_FLIGHT


def test_the_scheduler_overhead_is_the_waits_and_idle_adds_the_end():
    # two workers over 10 s of wall: each busy 4 s within a span of 5 s
    stats = atlas_mod.RunStats(chunks=4, wall=10.0, busy=8.0, workers=2, cpu=8.0, spans=10.0)
    assert stats.scheduling == pytest.approx(1 - 8 / 10)
    assert stats.overhead == pytest.approx(1 - 8 / 20)
    assert stats.overhead >= stats.scheduling  # idle counts the waits and the end's imbalance


def test_a_stiff_point_ends_with_a_named_outcome_on_the_compiled_kernels(tmp_path, monkeypatch):
    # mass 1e-9 kg on k = 4200 N/m: 10^5 steps a stance.  The serial run used to start on
    # the plain-Python stand-in of the kernels (its calls are small) and ran for hours;
    # it loads the compiled kernels first, and the point ends within the engine's step
    # limit with the outcome chatter
    warmed = []
    real = atlas_mod.warm
    monkeypatch.setattr(atlas_mod, "warm", lambda spec: (warmed.append(1), real(spec)))
    text = f'config = "{TRIPOD.as_posix()}"\n[axes]\nmass = [1e-9]\n'
    spec = read_spec(_write(tmp_path, text))
    ds = _load(_build(spec, tmp_path / "m.zarr"))
    assert warmed
    code = int(ds["outcome"].values.item())
    assert OUTCOMES[code] == "chatter"
    assert not bool(ds["found"].values.item())


def test_skipped_points_are_no_fall_and_stay_out_of_the_shares(tmp_path, monkeypatch):
    # the two highest sweep rates impossible together with the largest angle (as a C-leg
    # radius beyond its length is): those points are skipped, not fallen
    spec = read_spec(_write(tmp_path))
    real = atlas_mod._point_model
    top = spec.axes[0].values[-1]

    def point_model(model, level, pairs):
        out = real(model, level, pairs)
        angle = np.degrees(out[0].leg.touchdown_angle)
        if np.isclose(angle, top) and any(n == "sweep_rate" and x > 4.2 for n, x in pairs):
            raise SpringlegError("impossible together")
        return out

    monkeypatch.setattr(atlas_mod, "_point_model", point_model)
    ds = _load(_build(spec, tmp_path / "s.zarr"))
    skipped = ds["outcome"].values == OUTCOMES.index("skipped")
    assert skipped.sum() == 2 * 2  # two sweep rates x two dampings
    assert np.all(ds["gait_class"].values[skipped] == GAIT_CLASSES.index("none"))
    possible = spec.size - int(skipped.sum())
    assert ds.attrs["skipped_points"] == 4 and ds.attrs["possible_points"] == possible
    cls = ds["gait_class"].values[~skipped]
    for name in ("stable", "unstable", "none", "fell"):
        share = (cls == GAIT_CLASSES.index(name)).sum() / possible
        assert ds.attrs[f"{name}_share"] == pytest.approx(share)
    assert ds.attrs["found_share"] == pytest.approx(ds["found"].values.sum() / possible)


def test_a_base_config_that_is_not_toml_is_one_line(tmp_path, capsys):
    (tmp_path / "base.toml").write_text("[model\nx=1\n", encoding="utf-8")
    spec = _write(tmp_path, 'config = "base.toml"\n[axes]\ndamping = [1.0]\n')
    code = main(["atlas", "run", str(spec), "--out", str(tmp_path / "a.zarr")])
    err = capsys.readouterr().err
    assert code == 2 and len(err.strip().splitlines()) == 1
    assert "base.toml: not valid TOML" in err


def test_the_chunk_rule_is_one_and_the_example_says_it():
    import re

    example = ROOT / "examples" / "atlas.toml"
    spec = read_spec(example)
    n, size = map(int, re.search(r"(\d+) chunks of (\d+)", example.read_text()).groups())
    assert (spec.n_chunks, int(np.prod(spec.chunk))) == (n, size)
    # an axis named in chunk, the others by the default rule: as AtlasSpec fills them
    names, shape = tuple(spec.dims), spec.shape
    for given in ((0, 0, 0), (0, 1, 0), (1, 0, 0), (0, 0, 2)):
        want = atlas_mod.default_chunk(names, shape, given)
        assert atlas_mod.default_chunk(names, shape, want) == want
        got = parse_spec(
            example.read_text().replace(
                "chunk = { touchdown_angle_deg = 1, damping = 1 }",
                "chunk = {"
                + ", ".join(f"{a} = {c}" for a, c in zip(names, given, strict=True) if c)
                + "}",
            ),
            base_dir=example.parent,
        ).chunk
        assert got == want
        if not any(given):
            assert (
                got == atlas_mod.AtlasSpec(model=spec.model, guess=spec.guess, axes=spec.axes).chunk
            )


# a grid of the tripod gait with every way a point ends: gaits continued from the neighbour,
# gaits of the mesh search, points without a gait, and one continuation that fails
MIXED = f"""
config = "{TRIPOD.as_posix()}"
[axes]
touchdown_angle_deg = "10:30:5"
sweep_rate = "3:6:8"
"""


def _one_point_search(spec, model, seed):
    """The atlas's search at one point, one map at a time and written out plainly: Newton
    from the neighbour's gait, else from the guess and from the centre of every cell of the
    mesh whose corners bracket a fixed point, the most stable kept.  Returns (gait or None,
    how it was found, the outcome code of a stride from the guess)."""
    from springleg.analysis.fixedpoints import find_fixed_point_batch
    from springleg.analysis.returnmap import MapSet, ReturnMap
    from springleg.sweeps.stability import _best

    rmap = ReturnMap(model, settings=spec.settings)
    kw = dict(
        jacobian="fd",
        settle_strides=0,
        max_iter=atlas_mod.MAX_ITER,
        max_halvings=atlas_mod.MAX_HALVINGS,
    )
    if seed is not None:
        fp = find_fixed_point_batch(MapSet((rmap,)), [seed], **kw)[0]
        if fp.converged:
            return fp, "neighbour", None
    n = spec.mesh_2d
    g = np.linspace(0.0, 1.0, n)
    heights = model.touchdown_height + 1e-6 + g * model.leg.rest_length_at(0.0)
    speeds = g * (2.0 * spec.guess[1] + 0.5)
    X = np.array([[[h, s] for s in speeds] for h in heights])
    F = np.array([[rmap((h, s))[0] - (h, s) for s in speeds] for h in heights])
    seeds = [np.array(spec.guess)]
    for i in range(n - 1):
        for j in range(n - 1):
            c = [F[i, j], F[i + 1, j], F[i, j + 1], F[i + 1, j + 1]]
            if not all(np.all(np.isfinite(f)) for f in c):
                continue
            lo, hi = np.min(c, axis=0), np.max(c, axis=0)
            if np.all((lo <= 0) & (hi >= 0)):
                seeds.append(0.25 * (X[i, j] + X[i + 1, j] + X[i, j + 1] + X[i + 1, j + 1]))
    found = []
    for s in seeds:
        fp = find_fixed_point_batch(MapSet((rmap,)), [s], **kw)[0]
        if fp.converged:
            found.append(fp)
    code = int(rmap.batch(np.array([spec.guess]))[1][0])
    return (_best(found) if found else None), "mesh", code


def test_the_chunk_search_is_the_one_point_search(tmp_path):
    # the chunk's search batches every line's points together, runs the continuation and
    # the mesh searches in one Newton batch and maps no state twice; point by point, one
    # map at a time, the plain search must find the same gaits, to the bit
    from springleg.analysis.metrics import gait_metrics

    spec = read_spec(_write(tmp_path, MIXED))
    ds = _load(_build(spec, tmp_path / "a.zarr"))
    seeds = ds["seed"].values
    assert {SEEDS[s] for s in np.unique(seeds)} == {"neighbour", "mesh", "none"}
    for i in range(spec.shape[0]):
        seed = None
        for j in range(spec.shape[1]):
            model, _ = spec.point((i, j))
            fp, how, code = _one_point_search(spec, model, seed)
            here = ds.isel(touchdown_angle_deg=i, sweep_rate=j)
            assert bool(here["found"]) == (fp is not None), (i, j)
            if fp is None:
                assert SEEDS[int(here["seed"])] == "none"
                assert OUTCOMES[int(here["outcome"])] == Outcome.from_code(code).label
                seed = None
                continue
            assert SEEDS[int(here["seed"])] == how, (i, j)
            np.testing.assert_array_equal(
                here["apex_state"].values, [fp.apex_height, fp.apex_speed]
            )
            assert float(here["spectral_radius"]) == fp.spectral_radius
            mu = np.array(fp.multipliers, dtype=complex)
            np.testing.assert_array_equal(here["multiplier_real"].values[: mu.size], mu.real)
            met = gait_metrics(model, fp, settings=spec.settings)
            assert float(here["cost_of_transport"]) == met.cost_of_transport
            seed = (fp.apex_height, fp.apex_speed)


def test_a_chunk_cut_into_lines_is_the_chunk(tmp_path):
    # the lines of a chunk are searched independently: any cut of them into tasks gives
    # the chunk's arrays, and the tasks of a run cover every line of every chunk once
    spec = read_spec(_write(tmp_path, MIXED.replace('"3:6:8"', '"3:6:4"')))
    assert spec.n_chunks == 1 and atlas_mod._chunk_lines(spec, 0) == 5
    whole = atlas_mod.compute_chunk(spec, 0)
    parts = [atlas_mod.compute_lines(spec, 0, a, b) for a, b in ((0, 2), (2, 3), (3, 5))]
    for name, arr in whole.items():
        np.testing.assert_array_equal(np.concatenate([p[name] for p in parts]), arr)
    tasks = atlas_mod.plan_tasks(spec, [0], 2)
    assert len(tasks) == atlas_mod.MIN_TASKS * 2
    assert sorted(b - a for _, a, b in tasks) == [1, 1, 1, 2]
    assert [a for _, a, _ in tasks] == sorted(a for _, a, _ in tasks)
    assert tasks[0][1] == 0 and tasks[-1][2] == 5
    assert all(t[2] == u[1] for t, u in zip(tasks[:-1], tasks[1:], strict=True))
    # a run over 2 processes cuts the one chunk and stores what the serial run stores
    serial = _load(_build(spec, tmp_path / "serial.zarr", executor="serial"))
    procs = _load(_build(spec, tmp_path / "procs.zarr", executor="processes", workers=2))
    xr.testing.assert_identical(serial, procs)
    with pytest.raises(SpringlegError, match="lines 3:9 of chunk 0"):
        atlas_mod.compute_lines(spec, 0, 3, 9)


def test_the_run_ends_in_small_tasks_that_cover_every_line_once(tmp_path):
    # 15 chunks on 2 workers: the first 13 whole, the last chunk per worker in parts, so
    # that a worker done early takes a part instead of waiting for a whole chunk
    text = SPEC.replace('"16:24:3"', '"14:26:5"').replace("[5.0, 10.0]", "[5.0, 7.5, 10.0]")
    spec = read_spec(_write(tmp_path, text))
    assert spec.n_chunks == 15
    tasks = atlas_mod.plan_tasks(spec, range(spec.n_chunks), 2)
    order = list(dict.fromkeys(cid for cid, _, _ in tasks))
    whole, cut = order[:13], order[13:]
    lines = {cid: atlas_mod._chunk_lines(spec, cid) for cid in order}
    for cid in order:
        mine = [(a, b) for c, a, b in tasks if c == cid]
        want = 1 if cid in whole else min(atlas_mod.TAIL_PARTS, lines[cid])
        assert len(mine) == want, (cid, mine)
        assert mine[0][0] == 0 and mine[-1][1] == lines[cid]
        assert all(p[1] == q[0] for p, q in zip(mine[:-1], mine[1:], strict=True))
    assert len(cut) == atlas_mod.TAIL_CHUNKS * 2
    # one worker: every chunk whole
    assert [(a, b) for _, a, b in atlas_mod.plan_tasks(spec, range(15), 1)] == [
        (0, lines[c]) for c in sorted(lines, key=lambda c: -atlas_mod._chunk_size(spec, c))
    ]


def test_the_steady_rate_counts_the_window_where_all_workers_compute():
    # worker a computes 0-4 s and 4-6 s, b starts late (1 s) and computes to 5 s; every
    # worker computes from 1 s to 5 s: a's tasks give 3/4 of 100 and 1/2 of 100 points
    # there, b's 1 of 80
    records = [("a", 0.0, 4.0, 100), ("a", 4.0, 6.0, 100), ("b", 1.0, 5.0, 80)]
    assert atlas_mod._steady(records, 2) == pytest.approx((75 + 50 + 80) / 4.0)
    assert np.isnan(atlas_mod._steady(records, 3))  # a third worker never computed
    assert atlas_mod._steady(records[:2], 1) == pytest.approx(200 / 6.0)


def test_a_chunk_whose_write_fails_is_not_flagged_done(tmp_path):
    """A chunk's arrays are written together: one that cannot be written raises once the
    others have ended, and the chunk is not flagged done (a resume computes it again); the
    arrays written read back as given."""
    spec = read_spec(_write(tmp_path))
    store = open_store(tmp_path / "a.zarr", spec)
    arrays = atlas_mod.compute_chunk(spec, 1)
    bad = dict(arrays, mean_speed=arrays["mean_speed"][..., :-1])  # one point short
    with pytest.raises(ValueError):
        store.write(1, bad)
    assert store.done() == set()
    store.write(1, arrays)
    assert store.done() == {1}
    ds = _load(tmp_path / "a.zarr")
    region = spec.chunk_slices(1)
    for name in ("apex_state", "spectral_radius", "outcome"):
        np.testing.assert_array_equal(ds[name].values[region], arrays[name])
