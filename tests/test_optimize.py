"""The optimisation's search: its answer against known optima, from different grids, and
whether it says when independent starts disagree."""

from __future__ import annotations

import pytest

from springleg.analysis.optimize import (
    AGREE_TOL,
    PENALTY,
    UNSETTLED_FLAG,
    Optimum,
    optimise_gaits,
    search_box,
)
from springleg.errors import SpringlegError

BOX = {"x": (0.0, 1.0), "y": (0.0, 3.0)}


def _near(c, point, box=BOX, share=AGREE_TOL):
    """Whether candidate ``c`` lies within ``share`` of each control's width of ``point``."""
    return all(
        abs(c.controls[n] - p) <= share * (b - a)
        for (n, (a, b)), p in zip(box.items(), point, strict=True)
    )


def _bowl(u):
    # a tilted, anisotropic bowl whose minimum (0.37, 1.23) lies on no grid point used here
    x, y = u
    dx, dy = x - 0.37, y - 1.23
    return 1.0 + dx**2 + 3.0 * dy**2 + 0.8 * dx * dy


@pytest.mark.parametrize("search", ["local", "global"])
def test_a_known_optimum_is_found_from_two_different_grids(search):
    found = [search_box(_bowl, BOX, grid=g, search=search, restarts=1) for g in (4, 7)]
    for f in found:
        assert f.settled and not f.alternatives
        # Nelder-Mead stops at STOP_TOL of each width; the ends agree to AGREE_TOL
        assert _near(f.best, (0.37, 1.23)), f.best.controls
        assert f.best.value == pytest.approx(1.0, abs=1e-4)
        assert not f.best.at_bound
    a, b = (f.best for f in found)
    assert all(abs(a.controls[n] - b.controls[n]) <= found[0].control_tol[n] for n in BOX)
    # the tolerances are stated in the controls' units
    assert found[0].control_tol == {"x": pytest.approx(0.01), "y": pytest.approx(0.03)}
    assert found[0].stop_tol == {"x": pytest.approx(0.001), "y": pytest.approx(0.003)}
    assert (found[0].seed == 0) == (search == "global")


def _two_wells(u):
    # two equally deep minima (value 0) at (0.2, 0.6) and (0.8, 2.1), one basin each
    x, y = u
    return min((x - 0.2) ** 2 + ((y - 0.6) / 3) ** 2, (x - 0.8) ** 2 + ((y - 2.1) / 3) ** 2)


@pytest.mark.parametrize("search", ["local", "global"])
def test_two_equal_basins_are_reported_unsettled_with_both(search):
    f = search_box(_two_wells, BOX, grid=5, starts=3, search=search)
    assert not f.settled
    ends = [f.best, *f.alternatives]
    assert any(_near(c, (0.2, 0.6)) for c in ends) and any(_near(c, (0.8, 2.1)) for c in ends)
    assert all(c.value < 1e-4 for c in ends[:2])
    # each optimum once among the alternatives, none of them the reported one
    assert not any(_near(c, tuple(f.best.controls.values())) for c in f.alternatives)


def test_a_deeper_basin_found_by_two_starts_settles_the_optimum():
    def wells(u):
        x, y = u
        deep = (x - 0.3) ** 2 + ((y - 1.0) / 3) ** 2 - 0.5
        shallow = 20 * ((x - 0.9) ** 2 + ((y - 2.7) / 3) ** 2)
        return min(deep, shallow)

    f = search_box(wells, BOX, grid=5, starts=3)
    assert f.settled and _near(f.best, (0.3, 1.0))
    assert f.best.value == pytest.approx(-0.5, abs=1e-4)


def test_one_start_alone_does_not_settle_the_optimum():
    # the same bowl as above: found, but from one grid start only (its restart not counted)
    f = search_box(_bowl, BOX, grid=4, starts=1)
    assert _near(f.best, (0.37, 1.23)) and not f.settled
    assert [c.start for c in f.candidates][-1] == "restart at the best"


def test_an_optimum_on_an_edge_of_the_box_is_named_at_its_bound():
    # falls towards low x and high y; the minimum is the box's corner (0, 3)
    f = search_box(lambda u: u[0] - 0.5 * u[1], BOX, grid=4)
    assert f.best.at_bound == {"x": "low", "y": "high"}
    assert f.best.value == pytest.approx(-1.5, abs=1e-6)
    # an edge in one control only: x inside at 0.4, y at its low edge
    g = search_box(lambda u: (u[0] - 0.4) ** 2 + u[1], BOX, grid=4)
    assert g.best.at_bound == {"y": "low"} and _near(g.best, (0.4, 0.0))


def test_infeasible_points_are_never_the_answer():
    # feasible only inside a disc; inside it the function falls towards the disc's rim
    def disc(u):
        x, y = u
        r2 = (x - 0.5) ** 2 + ((y - 1.5) / 3) ** 2
        return PENALTY if r2 > 0.09 else -x

    f = search_box(disc, BOX, grid=6, search="global", restarts=1)
    for c in (f.best, *f.candidates):
        assert disc([c.controls["x"], c.controls["y"]]) < PENALTY
    assert f.best.controls["x"] == pytest.approx(0.8, abs=0.01)
    assert search_box(lambda u: PENALTY, BOX, grid=3) is None


def test_a_fixed_seed_gives_the_same_search():
    a = search_box(_two_wells, BOX, grid=4, search="global", seed=3, restarts=2)
    b = search_box(_two_wells, BOX, grid=4, search="global", seed=3, restarts=2)
    assert a.seed == 3 and a.candidates == b.candidates
    assert [c.start for c in a.candidates[:2]] == [
        "differential evolution (seed 3)",
        "differential evolution (seed 4)",
    ]


@pytest.mark.parametrize(
    ("kw", "match"),
    [
        ({"search": "best"}, "search must be"),
        ({"grid": 1}, "grid must be at least 2"),
        ({"starts": 0}, "starts must be at least 1"),
        ({"objective_tol": 0.0}, "objective_tol must be positive"),
        ({"control_tol": {"z": 0.1}}, "control_tol names z"),
        ({"control_tol": {"x": -1.0}}, "control_tol of x must be positive"),
    ],
)
def test_bad_search_settings_are_refused(kw, match):
    with pytest.raises(SpringlegError, match=match):
        search_box(_bowl, BOX, **kw)


def test_a_reversed_range_is_refused():
    with pytest.raises(SpringlegError, match="low < high"):
        search_box(_bowl, {"x": (1.0, 0.0)})


@pytest.mark.slow
def test_leg1_stability_optimum_agrees_from_the_quick_and_full_grids_or_says_unsettled():
    """Leg 1 of the study: its stability optimum from the study's quick and full grids.  Its
    dominant Floquet multiplier changes sign along a curve in the box (a line of deadbeat
    gaits beside a period-doubling boundary): both searches must reach a spectral radius
    near 0, and either agree or say that they could not settle the controls."""
    from springleg.reproduce import FULL, QUICK, leg_models

    model = leg_models(QUICK)["1-linear"]
    box = QUICK.bounds
    assert box == FULL.bounds == {"touchdown_angle_deg": (10.0, 35.0), "sweep_rate": (2.0, 10.0)}
    quick, full = (
        optimise_gaits(
            model,
            spec.start,
            ("stability",),
            box,
            grid=spec.opt_grid,
            starts=spec.opt_starts,
            maxiter=spec.stability_maxiter,
            search=spec.stability_search,
            restarts=spec.stability_restarts,
            generations=spec.stability_generations,
        )["stability"]
        for spec in (QUICK, FULL)
    )
    for o in (quick, full):
        assert o.metrics.stable and o.metrics.spectral_radius < 0.01
        assert not o.at_bound
        assert (UNSETTLED_FLAG in o.flags) == (not o.settled)
        for c in o.alternatives:
            assert c.metrics is not None and c.value == pytest.approx(c.metrics.spectral_radius)
    agree = all(abs(quick.controls[n] - full.controls[n]) <= full.control_tol[n] for n in box)
    assert agree or not (quick.settled and full.settled)
    # the degenerate corner (the slowest sweep rate, where the gait barely moves) is never
    # the answer; a search that met it lists it, at its bound
    for o in (quick, full):
        corner = [c for c in o.candidates if c.at_bound.get("sweep_rate") == "low"]
        assert all(c.value > o.metrics.spectral_radius + 0.1 for c in corner)


@pytest.mark.parametrize(
    ("at_bound", "settled", "flags"),
    [
        ({}, True, []),
        ({"x": "low"}, True, ["optimum_at_bound"]),
        ({}, False, ["optimum_unsettled"]),
        ({"y": "high"}, False, ["optimum_at_bound", "optimum_unsettled"]),
    ],
)
def test_an_optimum_names_its_flags_for_the_report(at_bound, settled, flags):
    o = Optimum("stability", {"x": 0.0, "y": 3.0}, None, None, None, 1, at_bound, settled)
    assert o.flags == flags
