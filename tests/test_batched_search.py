"""Batched maps and fixed-point searches: the same answers as one map at a time.

The batched search refines the mesh brackets of many maps together (Chandrupatla's method)
and steps the Newton iterations of many maps together; here each is checked against an
independent one-map method (Brent's method on the one-point map, the one-point Newton
search), against the definition of a fixed point (a simulated stride returns to it), and the
batched maps against one-map calls, whatever the number of threads.
"""

from __future__ import annotations

import math
import os
import signal
import threading
import time
from dataclasses import replace

import numpy as np
import pytest
from scipy.optimize import brentq

import springleg as sl
import springleg.analysis.fixedpoints as fpm
import springleg.engine.batch as eb
from conftest import straight_leg
from springleg.analysis.fixedpoints import (
    find_fixed_point,
    find_fixed_point_batch,
    find_fixed_points,
    find_fixed_points_batch,
    newton_fixed_points,
)
from springleg.analysis.jacobian import fd_jacobian, saltation_jacobian
from springleg.analysis.parameters import with_parameter
from springleg.analysis.returnmap import MapSet, ReturnMap, analysis_settings
from springleg.errors import SpringlegError

# the batched refinement stops at |P(x) - x| <= 1e-12 m, where the root lies within
# 1e-12 / |1 - mu| of Brent's root: 1e-9 m holds for every |1 - mu| > 1e-3
HEIGHT_TOL = 1e-9


def _human(angle_deg=22.0, stiffness=20000.0):
    leg = straight_leg(math.radians(angle_deg), stiffness, 1.0)
    return sl.ConservativeSLIP(mass=80.0, gravity=9.81, leg=leg)


def _level_maps(points):
    maps, boxes = [], []
    for angle, k in points:
        m = _human(angle, k)
        e = m.energy(0.0, 1.0, 5.0, 0.0)
        y_td = m.touchdown_height
        top = e / (m.mass * m.gravity)
        maps.append(ReturnMap(m, energy=e, settings=analysis_settings()))
        boxes.append((y_td + 1e-9, top - 1e-9 * top))
    return MapSet(tuple(maps)), boxes


def _brent_roots(rmap, box, mesh):
    """The study's mesh search, refined one root at a time by scipy's brentq."""
    xs = np.linspace(box[0], box[1], mesh)
    F = rmap.batch(xs[:, None])[0][:, 0] - xs
    roots = []
    for a, b, fa, fb in zip(xs[:-1], xs[1:], F[:-1], F[1:], strict=True):
        if np.isfinite(fa) and np.isfinite(fb) and fa * fb < 0:
            try:
                roots.append(
                    brentq(
                        lambda h: float(rmap(np.array([h]))[0][0] - h),
                        a,
                        b,
                        xtol=1e-15,
                        rtol=1e-15,
                    )
                )
            except ValueError:  # NaN inside the bracket
                continue
    return roots


POINTS = [(18.0, 16000.0), (22.0, 20000.0), (26.0, 24000.0), (30.0, 35000.0), (12.0, 8000.0)]


def test_batched_mesh_search_finds_brents_fixed_points():
    maps, boxes = _level_maps(POINTS)
    found = find_fixed_points_batch(maps, boxes, mesh=24, jacobian="fd")
    total = 0
    for rmap, box, fps in zip(maps.maps, boxes, found, strict=True):
        ref = _brent_roots(rmap, box, 24)
        assert len(fps) == len(ref)
        total += len(fps)
        for p, h in zip(fps, sorted(ref), strict=True):
            assert p.apex_height == pytest.approx(h, abs=HEIGHT_TOL)
            assert p.residual <= 1e-10
            # the multiplier by finite differences agrees with the exact saltation Jacobian
            exact = saltation_jacobian(rmap, np.array([p.apex_height]))[0, 0]
            assert p.multipliers[0].real == pytest.approx(exact, rel=1e-6, abs=1e-8)
    assert total >= 4  # the grid has gaits to compare (stable and unstable)


def test_batched_fixed_point_maps_to_itself_in_a_simulation():
    maps, boxes = _level_maps(POINTS[:3])
    for rmap, fps in zip(maps.maps, find_fixed_points_batch(maps, boxes, mesh=24), strict=True):
        for p in fps:
            run = sl.simulate(
                rmap.model, sl.InitialState(height=p.apex_height, speed=p.apex_speed), 1
            )
            assert run.outcome is sl.Outcome.STRIDE_LIMIT
            assert run.strides["apex_height"][0] == pytest.approx(p.apex_height, abs=1e-8)


def test_one_map_search_is_the_batched_search():
    maps, boxes = _level_maps(POINTS[1:2])
    rmap = maps.maps[0]
    one = find_fixed_points(rmap.model, [boxes[0]], mesh=24, energy=rmap.energy, jacobian="fd")
    [many] = find_fixed_points_batch(maps, boxes, mesh=24, jacobian="fd")
    assert [p.state for p in one] == [p.state for p in many]


def test_mapset_is_each_map_whatever_the_threads():
    maps, _ = _level_maps(POINTS)
    rng = np.random.default_rng(3)
    which = rng.integers(0, len(maps), 400)
    heights = rng.uniform(0.95, 1.2, 400)
    with eb.thread_limit(2):
        a, ca = maps.batch(which, heights[:, None])
    with eb.thread_limit(1):
        b, cb = maps.batch(which, heights[:, None])
    np.testing.assert_array_equal(a, b)
    np.testing.assert_array_equal(ca, cb)
    for k, rmap in enumerate(maps.maps):
        sel = which == k
        ref, codes = rmap.batch(heights[sel, None])
        np.testing.assert_array_equal(a[sel], ref)
        np.testing.assert_array_equal(ca[sel], codes)


def test_batched_newton_is_the_one_point_newton(tripod_config):
    base = tripod_config.model
    models = [with_parameter(base, "damping", d) for d in (4.0, 8.0, 12.0, 16.0)]
    maps = MapSet(tuple(ReturnMap(m, settings=analysis_settings()) for m in models))
    seeds = np.array([[0.14, 0.5], [0.13, 0.45], [0.145, 0.55], [0.14, 0.5]])
    batched = find_fixed_point_batch(maps, seeds, jacobian="fd")
    for m, seed, p in zip(models, seeds, batched, strict=True):
        one = find_fixed_point(m, seed, jacobian="fd", settings=analysis_settings())
        assert p.converged and one.converged
        assert p.iterations == one.iterations
        np.testing.assert_allclose(p.state, one.state, rtol=0, atol=1e-12)
        np.testing.assert_allclose(p.multipliers, one.multipliers, rtol=1e-9, atol=1e-12)
        # a second method for the multipliers: the central differences of the one-point map
        rmap = ReturnMap(m, settings=analysis_settings())
        J = fd_jacobian(rmap, np.array(p.state))
        ev = sorted(np.linalg.eigvals(J), key=lambda z: -abs(z))
        assert abs(ev[0]) == pytest.approx(p.spectral_radius, rel=1e-9)


def test_newton_from_many_seeds_finds_the_batched_searchs_gaits(tripod_config):
    """Newton from seeds beside known gaits, several on one map (a continuation's step):
    each converges to the gait the batched search found, which a simulated stride repeats;
    a seed in the ground (no stride) gives None."""
    base = tripod_config.model
    models = [with_parameter(base, "damping", d) for d in (4.0, 12.0)]
    maps = MapSet(tuple(ReturnMap(m, settings=analysis_settings()) for m in models))
    ref = find_fixed_point_batch(maps, [[0.14, 0.5], [0.145, 0.55]], jacobian="fd")
    assert all(p.converged for p in ref)
    a, b = (np.array(p.state) for p in ref)
    which = np.array([0, 1, 1, 0])
    seeds = np.array([a + 1e-3, b - 1e-3, b + [2e-3, 0.0], [1e-4, 0.5]])
    got = newton_fixed_points(maps, which, seeds, jacobian="fd")
    assert got[3] is None
    for p, k in zip(got[:3], which[:3], strict=True):
        assert p is not None and p.converged and p.residual <= 1e-10
        np.testing.assert_allclose(p.state, ref[k].state, rtol=0, atol=1e-9)
        np.testing.assert_allclose(p.multipliers, ref[k].multipliers, rtol=1e-6, atol=1e-9)
        start = sl.InitialState(height=p.apex_height, speed=p.apex_speed)
        run = sl.simulate(models[k], start, 1, settings=analysis_settings())
        assert run.strides["apex_height"][0] == pytest.approx(p.apex_height, abs=1e-9)
    with pytest.raises(SpringlegError, match="MapSet"):
        newton_fixed_points(list(maps.maps), which, seeds)
    with pytest.raises(SpringlegError, match="map indices must lie in 0..1"):
        newton_fixed_points(maps, [0, 2], seeds[:2])
    with pytest.raises(SpringlegError, match="one state of 2 numbers per map index"):
        newton_fixed_points(maps, which, seeds[:3])
    with pytest.raises(SpringlegError, match="start must be maps.batch"):
        newton_fixed_points(maps, which, seeds, start=(seeds[:2], which[:2]))


def test_two_coordinate_mesh_search_agrees_with_newton_from_the_guess(tripod_config):
    m = tripod_config.model
    one = find_fixed_point(m, (0.14, 0.5), jacobian="fd")
    assert one.converged
    y_td = m.touchdown_height
    fps = find_fixed_points(m, [(y_td + 1e-3, 0.3), (0.2, 1.2)], mesh=12, jacobian="fd")
    near = [p for p in fps if abs(p.apex_height - one.apex_height) < 1e-6]
    assert len(near) == 1
    assert near[0].apex_speed == pytest.approx(one.apex_speed, abs=1e-9)
    assert near[0].residual <= 1e-8


def test_batched_search_refuses_a_bad_box():
    maps, boxes = _level_maps(POINTS[:2])
    boxes[1] = (0.5, 0.6)  # below the touchdown height
    with pytest.raises(ValueError, match="at or below the touchdown height"):
        find_fixed_points_batch(maps, boxes)
    with pytest.raises(ValueError, match="MapSet"):
        find_fixed_points_batch(list(maps.maps), boxes)


def test_set_threads_refuses_nonsense():
    with pytest.raises(ValueError, match="whole number >= 1"):
        eb.set_threads(0)


def test_ctrl_c_stops_a_threaded_batch_between_blocks():
    """A SIGINT while the pool runs is raised in the waiting thread; blocks not started are
    cancelled, so a large batch stops after its running blocks."""
    started = []

    def slow_block(*args):
        started.append(1)
        time.sleep(0.05)  # releases the GIL, as the compiled kernels do

    calls = [(slow_block, (i,)) for i in range(400)]
    timer = threading.Timer(0.1, os.kill, (os.getpid(), signal.SIGINT))
    with eb.thread_limit(2):
        timer.start()
        try:
            with pytest.raises(KeyboardInterrupt):
                eb._run_all(calls)
        finally:
            timer.cancel()
    assert 0 < len(started) < len(calls)


def test_clock_map_is_the_one_point_search_row_by_row(tripod_config):
    """Each cell of the batched map is what the one-point Newton search gives from the
    fixed point of the previous cell of its row (or the guess), the map's documented seed,
    including the cells where it fails ("none": strides run, "fell": they do not)."""
    from springleg.sweeps import CLASSES, Axis, stability_map

    base = tripod_config.model
    x, y = Axis("damping", 0.5, 80.0, 3), Axis("sweep_rate", 1.0, 14.0, 4)
    ds = stability_map(base, (0.14, 0.5), x, y)
    st = analysis_settings()
    seen = set()
    for i, d in enumerate(x.values):
        seed = np.array([0.14, 0.5])
        for j, w in enumerate(y.values):
            m = with_parameter(with_parameter(base, "damping", d), "sweep_rate", w)
            fp = find_fixed_point(m, seed, jacobian="fd", settings=st)
            if fp.converged:
                cls = "stable" if fp.stable else "unstable"
                assert float(ds["apex_height"][i, j]) == pytest.approx(fp.apex_height, abs=1e-12)
                assert float(ds["spectral_radius"][i, j]) == pytest.approx(
                    fp.spectral_radius, rel=1e-9
                )
                seed = np.array([fp.apex_height, fp.apex_speed])
            else:
                _, outcome = ReturnMap(m, settings=st)(seed)
                cls = "none" if outcome is sl.Outcome.STRIDE_LIMIT else "fell"
                assert np.isnan(float(ds["apex_height"][i, j]))
                seed = np.array([0.14, 0.5])
            assert CLASSES[int(ds["class"][i, j])] == cls
            seen.add(cls)
    assert {"stable", "none", "fell"} <= seen


def test_no_batch_thread_runs_when_process_workers_fork():
    """A fork of a process with threads running can deadlock the child: the process pool of
    the stability map ends the batch threads first."""
    from springleg.sweeps.stability import _pool

    maps, _ = _level_maps(POINTS)
    with eb.thread_limit(2):
        maps.batch(np.zeros(200, dtype=np.int64), np.full((200, 1), 1.0))

    def batch_threads():
        return [t for t in threading.enumerate() if t.name.startswith("springleg-batch")]

    assert batch_threads()
    pool = _pool(1)
    pool.shutdown()
    assert not batch_threads()


def test_batched_search_refuses_boxes_of_the_wrong_shape():
    maps, _ = _level_maps(POINTS[:2])
    with pytest.raises(ValueError, match=r"one \(low, high\) pair of numbers per map"):
        find_fixed_points_batch(maps, [(1.0, 1.1)])


def test_apex_mapset_is_each_map_in_this_thread_and_over_threads(tripod_config):
    # maps of several stiffnesses (one compiled call each) at two-coordinate apex states,
    # some impossible: small batches run in this thread with the constants the map set
    # prepared, large ones over the threads by apex_map_groups; both are each map's own
    base = tripod_config.model
    models = [with_parameter(base, "stiffness", k) for k in (3000.0, 4200.0, 6000.0)]
    maps = MapSet(tuple(ReturnMap(m, settings=analysis_settings()) for m in models))
    rng = np.random.default_rng(5)
    which = rng.integers(0, len(maps), 200)
    X = np.column_stack([rng.uniform(0.1, 0.2, 200), rng.uniform(0.2, 0.8, 200)])
    X[7] = (np.nan, 0.5)  # not a state: no touchdown, NaN
    with eb.thread_limit(2):
        a, ca = maps.batch(which, X)  # 200 states over 2 threads
    with eb.thread_limit(1):
        b, cb = maps.batch(which, X)  # in this thread
    small = [maps.batch(which[i : i + 5], X[i : i + 5]) for i in range(0, 200, 5)]
    np.testing.assert_array_equal(a, b)
    np.testing.assert_array_equal(ca, cb)
    np.testing.assert_array_equal(np.concatenate([s[0] for s in small]), a)
    np.testing.assert_array_equal(np.concatenate([s[1] for s in small]), ca)
    assert np.isnan(a[7]).all() and ca[7] == sl.Outcome.NO_TOUCHDOWN.code
    assert (ca == sl.Outcome.STRIDE_LIMIT.code).sum() > 100  # most states run a stride
    for k, rmap in enumerate(maps.maps):
        sel = (which == k) & np.isfinite(X[:, 0])
        ref, codes = rmap.batch(X[sel])
        np.testing.assert_array_equal(a[sel], ref)
        np.testing.assert_array_equal(ca[sel], codes)


def _touchdown_maps(points):
    """The maps of ``_level_maps`` at the touchdown section (the state: vy < 0, m/s)."""
    maps, boxes = [], []
    for angle, k in points:
        m = _human(angle, k)
        e = m.energy(0.0, 1.0, 5.0, 0.0)
        top = e / (m.mass * m.gravity)
        fall = math.sqrt(2.0 * m.gravity * (top - m.touchdown_height))
        maps.append(ReturnMap(m, section="touchdown", energy=e, settings=analysis_settings()))
        boxes.append((-fall * (1.0 - 1e-9), -1e-9))
    return MapSet(tuple(maps)), boxes


GRID = [(a, k) for a in np.linspace(10.0, 40.0, 7) for k in np.linspace(5e3, 5e4, 6)]


@pytest.mark.parametrize("level_maps", [_level_maps, _touchdown_maps], ids=["apex", "touchdown"])
def test_mesh_signs_from_a_looser_pass_change_no_gait(monkeypatch, level_maps):
    """The mesh takes its signs far from zero from a pass at ``SCAN_RTOL`` and maps every cell
    that may hold a root again at the analysis settings: over a grid with stable and unstable
    gaits, levels without any and maps that fail on part of their box, on either section, it
    finds the gaits that one pass at the analysis settings finds, to the bit."""
    maps, boxes = level_maps(GRID)
    passes = []
    real = MapSet.with_settings
    monkeypatch.setattr(
        MapSet, "with_settings", lambda self, s: passes.append(s.rtol) or real(self, s)
    )
    two = find_fixed_points_batch(maps, boxes, mesh=24, jacobian="fd")
    assert passes == [fpm.SCAN_RTOL]  # the looser pass ran
    one = find_fixed_points_batch(maps, boxes, mesh=24, jacobian="fd", scan_rtol=None)
    assert len(passes) == 1  # no looser pass this time
    assert sum(len(f) for f in one) >= 15
    assert any(not f for f in one)  # levels without a gait
    mesh = np.linspace(np.array(boxes)[:, 0], np.array(boxes)[:, 1], 24, axis=1)
    px, _ = maps.batch(np.repeat(np.arange(len(GRID)), 24), mesh.reshape(-1, 1))
    ran = np.isfinite(px[:, 0]).reshape(len(GRID), 24)
    assert np.any(ran.any(axis=1) & ~ran.all(axis=1))  # maps that fail on part of the box
    for a, b in zip(two, one, strict=True):
        assert [p.state for p in a] == [p.state for p in b]
        assert [p.multipliers for p in a] == [p.multipliers for p in b]


def test_a_mesh_point_a_hair_from_a_gait_is_mapped_again():
    """Boxes whose sixth mesh point lies a hair (1e-12 to 1e-7 m) from a gait, where the
    looser pass's sign is noise: the cell is mapped again at the analysis settings, so the
    signs, the bracket's end values and the gaits are those of one pass at the analysis
    settings."""
    maps, boxes = _level_maps(GRID)
    one = find_fixed_points_batch(maps, boxes, mesh=24, jacobian="fd", scan_rtol=None)
    near, tight_boxes = [], []
    gaits = [(k, p.apex_height) for k, f in enumerate(one) for p in f]
    for (k, h), eps in zip(gaits, np.geomspace(1e-12, 1e-7, len(gaits)), strict=True):
        low, high = boxes[k]
        start = (23.0 * (h + eps) - 5.0 * high) / 18.0
        if start > low:  # inside the level's box
            near.append((k, h))
            tight_boxes.append((start, high))
    assert len(near) >= 10
    close = MapSet(tuple(maps.maps[k] for k, _ in near))
    xs = np.linspace(np.array(tight_boxes)[:, 0], np.array(tight_boxes)[:, 1], 24, axis=1)
    F_one = fpm._mesh_residuals(close, xs, scan_rtol=None)
    F_two = fpm._mesh_residuals(close, xs, fpm.SCAN_RTOL)
    # the looser pass alone gets the sign of that point wrong somewhere (else this tests
    # nothing)
    looser = close.with_settings(
        replace(analysis_settings(), rtol=fpm.SCAN_RTOL, atol=fpm.SCAN_RTOL * 1e-2)
    )
    px, _ = looser.batch(np.arange(len(near)), xs[:, 5:6])
    assert np.any(np.sign(px[:, 0] - xs[:, 5]) != np.sign(F_one[:, 5]))
    # the same signs everywhere, and each cell that brackets a root holds the analysis
    # settings' own values at both ends (the refinement starts from them)
    np.testing.assert_array_equal(np.sign(F_two), np.sign(F_one))
    cells = F_one[:, :-1] * F_one[:, 1:] <= 0
    assert cells.sum() >= len(near)
    np.testing.assert_array_equal(F_two[:, :-1][cells], F_one[:, :-1][cells])
    np.testing.assert_array_equal(F_two[:, 1:][cells], F_one[:, 1:][cells])
    ref = find_fixed_points_batch(close, tight_boxes, mesh=24, jacobian="fd", scan_rtol=None)
    found = find_fixed_points_batch(close, tight_boxes, mesh=24, jacobian="fd")
    for (_, h), fps, refs in zip(near, found, ref, strict=True):
        assert any(abs(p.apex_height - h) < 1e-9 for p in fps)
        assert [p.state for p in fps] == [p.state for p in refs]


def test_line_search_trying_several_halvings_at_once_takes_the_same_steps(
    monkeypatch, tripod_config
):
    """Where few states still search, the line search maps several halvings of each step
    in one call: each state takes the first halving that lowers its residual, the one that
    a halving a call takes, so every iterate, count and message is the same to the bit, in
    fewer calls."""
    base = tripod_config.model
    models = [with_parameter(base, "damping", d) for d in (4.0, 8.0, 12.0, 16.0)]
    maps = MapSet(tuple(ReturnMap(m, settings=analysis_settings()) for m in models))
    y_td = base.touchdown_height
    # seeds over the box, far from the gaits too: steps that overshoot need halvings
    hs, vs = np.meshgrid(np.linspace(y_td + 5e-3, 0.3, 5), np.linspace(0.2, 1.4, 5))
    seeds = np.column_stack([hs.ravel(), vs.ravel()])
    which = np.arange(seeds.shape[0]) % len(models)
    calls = []
    batch = MapSet.batch

    def counted(self, w, x):
        calls.append(np.asarray(w).size)
        return batch(self, w, x)

    monkeypatch.setattr(MapSet, "batch", counted)
    runs = {}
    for label, size in (("one halving a call", 1), ("several", fpm.LINE_BATCH)):
        monkeypatch.setattr(fpm, "LINE_BATCH", size)
        calls.clear()
        runs[label] = (fpm._newton_batch(maps, which, seeds, 1e-10, 10, 12), len(calls))
    (X1, ok1, it1, msg1), n1 = runs["one halving a call"]
    (X2, ok2, it2, msg2), n2 = runs["several"]
    assert np.array_equal(X1, X2, equal_nan=True)
    assert np.array_equal(ok1, ok2) and np.array_equal(it1, it2) and msg1 == msg2
    assert ok1.any() and not ok1.all()  # gaits found, and seeds where Newton gives up
    assert n2 < n1
