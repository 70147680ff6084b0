"""Stability maps: over a 2-D parameter grid, the periodic gait at each point and its class.

At each grid point the fixed point is sought (conservative model on an energy level: every
fixed point in the box of apex heights by the mesh search, the most stable one reported;
clock-driven model: Newton from the fixed point of the neighbouring point in the row, else from
the guess, then iteration of the map).  Classes: ``stable`` (a fixed point with every
non-trivial multiplier inside the unit circle), ``unstable`` (fixed points, none stable),
``none`` (strides run but no fixed point), ``fell`` (the run from the seed ends in a failure
outcome and no fixed point is found).

Rows of the grid are the unit of work: computed in this process (the points of a few rows
searched together, each batched call of the compiled maps over both cores by threads), over a
pool of processes, or by dask (a local scheduler, or a cluster through a ``distributed``
client), with a progress bar.  Each worker returns only its row's arrays, so a grid of 10^4
points needs the memory of its results, not 10^4 simulations.
"""

from __future__ import annotations

import contextlib
import multiprocessing
import os
import signal
import sys
from collections.abc import Callable, Mapping
from concurrent.futures import ProcessPoolExecutor, as_completed

import numpy as np
import xarray as xr

from springleg import _validate
from springleg._progress import Progress, report
from springleg.analysis.fixedpoints import (
    find_fixed_point,
    find_fixed_point_batch,
    find_fixed_points_batch,
)
from springleg.analysis.parameters import (
    LEVEL_FIELDS,
    PARAMETERS,
    canonical,
    check_applies,
    level_energy,
    with_parameter,
)
from springleg.analysis.returnmap import MapSet, ReturnMap, analysis_settings
from springleg.engine.batch import load_kernels, release_threads, set_threads, thread_limit
from springleg.engine.outcomes import Outcome
from springleg.errors import SpringlegError
from springleg.limits import MAX_GRID_POINTS, MAX_MESH_POINTS
from springleg.sweeps.grid import Axis

CLASSES = ("stable", "unstable", "none", "fell")
STAGE = "stability map rows"  # the stage this module reports its progress under
EXECUTORS = ("threads", "serial", "processes", "dask")
# grid points searched together by the in-process executors: enough states per batched call to
# keep both threads busy, few enough that progress is reported every few rows
CHUNK_POINTS = 1000


def _point_model(model, level, axes_values):
    energy = level
    for name, value in axes_values:
        base, _ = canonical(name)
        if base in ("energy", "level_speed"):
            energy = level_energy(model, base, value)
        else:
            model = with_parameter(model, name, value)
    return model, energy


def _row_models(model, level, x_axis: Axis, i: int, y_axis: Axis):
    """(model, energy) at each point of row ``i``, None where the parameters are impossible:
    the row's x value is applied once, then each y value (the order of ``_point_model``)."""
    try:
        mx, ex = _point_model(model, level, [(x_axis.name, float(x_axis.values[i]))])
    except SpringlegError:
        return [None] * y_axis.num
    out = []
    for yv in y_axis.values:
        try:
            out.append(_point_model(mx, ex, [(y_axis.name, float(yv))]))
        except SpringlegError:
            out.append(None)
    return out


def _level_box(model, energy):
    """The box of apex heights searched on the energy level, or None where the level lies
    at or below the touchdown height (the body cannot fly)."""
    y_td = model.touchdown_height
    top = energy / (model.mass * model.gravity)
    if not top > y_td:
        return None
    return y_td + 1e-9 * max(1.0, y_td), top - 1e-9 * top


def _best(fps):
    """The most stable gait with known multipliers (a NaN radius would make min() pick by
    order), a gait that grazes the ground only where there is no other."""
    finite = [p for p in fps if np.isfinite(p.spectral_radius)]
    known = [p for p in finite if not p.flags] or finite or fps
    return min(known, key=lambda p: p.spectral_radius)


def _conservative_points(points, mesh, jacobian, settings):
    """Fixed point, count and class of the conservative model at many grid points at once
    (``points``: (model, energy) pairs): every mesh search, refinement and Jacobian of the
    points in one batched call each."""
    settings = settings if settings is not None else analysis_settings()
    results: list = [(None, 0, CLASSES.index("fell"))] * len(points)
    live, maps, boxes = [], [], []
    for j, (m, energy) in enumerate(points):
        box = _level_box(m, energy)
        if box is not None:
            live.append(j)
            maps.append(ReturnMap(m, energy=energy, settings=settings))
            boxes.append(box)
    if not live:
        return results
    mset = MapSet(tuple(maps))
    found = find_fixed_points_batch(mset, boxes, mesh=mesh, jacobian=jacobian)
    empty = [k for k, fps in enumerate(found) if not fps]
    if empty:
        # does the map run at all on these levels?
        xs = np.stack([np.linspace(*boxes[k], 8)[1:-1] for k in empty])
        _, codes = mset.batch(np.repeat(empty, xs.shape[1]), xs.reshape(-1, 1))
        ran = np.any(codes.reshape(len(empty), -1) == Outcome.STRIDE_LIMIT.code, axis=1)
        for k, r in zip(empty, ran, strict=True):
            results[live[k]] = (None, 0, CLASSES.index("none" if r else "fell"))
    for k, fps in enumerate(found):
        if fps:
            best = _best(fps)
            cls = CLASSES.index("stable" if best.stable else "unstable")
            results[live[k]] = (best, len(fps), cls)
    return results


def _conservative_point(model, energy, mesh, jacobian, settings):
    """:func:`_conservative_points` at one grid point."""
    return _conservative_points([(model, energy)], mesh, jacobian, settings)[0]


def _clock_points(models, seeds, jacobian, settings):
    """:func:`_clock_point` at many grid points at once (batched Newton iterations)."""
    settings = settings if settings is not None else analysis_settings()
    mset = MapSet(tuple(ReturnMap(m, settings=settings) for m in models))
    seeds = np.array(seeds, dtype=float).reshape(len(models), 2)
    fps = find_fixed_point_batch(mset, seeds, jacobian=jacobian)
    failed = [k for k, fp in enumerate(fps) if not fp.converged]
    codes = mset.batch(failed, seeds[failed])[1] if failed else []
    out = [None] * len(models)
    for k, fp in enumerate(fps):
        if fp.converged:
            out[k] = (fp, 1, CLASSES.index("stable" if fp.stable else "unstable"))
    for k, c in zip(failed, codes, strict=True):
        ran = c == Outcome.STRIDE_LIMIT.code
        out[k] = (None, 0, CLASSES.index("none" if ran else "fell"))
    return out


def _clock_point(model, seed, jacobian, settings):
    fp = find_fixed_point(model, seed, jacobian=jacobian, settings=settings)
    if fp.converged:
        return fp, 1, CLASSES.index("stable" if fp.stable else "unstable")
    rmap = ReturnMap(model, settings=settings)
    _, outcome = rmap(np.asarray(seed, dtype=float))
    return None, 0, CLASSES.index("none" if outcome is Outcome.STRIDE_LIMIT else "fell")


def _empty_row(n, dim):
    return {
        "apex_height": np.full(n, np.nan),
        "apex_speed": np.full(n, np.nan),
        "residual": np.full(n, np.nan),
        "spectral_radius": np.full(n, np.nan),
        "fixed_points": np.zeros(n, dtype=np.int16),
        "class": np.zeros(n, dtype=np.int8),
        "multipliers": np.full((n, dim), np.nan, dtype=complex),
    }


def _record(out, j, fp, count, cls):
    out["class"][j] = cls
    out["fixed_points"][j] = count
    if fp is not None:
        out["apex_height"][j] = fp.apex_height
        out["apex_speed"][j] = fp.apex_speed
        out["residual"][j] = fp.residual
        out["spectral_radius"][j] = fp.spectral_radius
        mu = np.array(fp.multipliers, dtype=complex)
        out["multipliers"][j, : mu.size] = mu


def compute_rows(
    model, guess, level, x_axis: Axis, rows, y_axis: Axis, mesh: int, jacobian, settings=None
):
    """Rows ``rows`` of the map (fixed x values): ``[(i, arrays over the y axis), ...]``.

    The conservative model's points of all the rows are searched together (one batched call
    of the compiled maps per step of the search); the clock-driven model's points follow
    their row, each seeded by its neighbour's fixed point.
    """
    settings = settings if settings is not None else analysis_settings()
    n = y_axis.num
    conservative = model.section.energy_level  # the map on an energy level: batched points
    dim = model.section_dimension
    outs = {int(i): _empty_row(n, dim) for i in rows}
    if conservative:
        points, where = [], []
        for i in outs:
            for j, point in enumerate(_row_models(model, level, x_axis, i, y_axis)):
                if point is None:
                    outs[i]["class"][j] = CLASSES.index("fell")
                    continue
                points.append(point)
                where.append((i, j))
        for (i, j), res in zip(
            where, _conservative_points(points, mesh, jacobian, settings), strict=True
        ):
            _record(outs[i], j, *res)
        return list(outs.items())
    # the clock-driven model: column by column, the points of all the rows at once, each
    # seeded by the fixed point of its row's previous point (or the guess)
    seeds = {i: np.asarray(guess, dtype=float) for i in outs}
    models = {i: _row_models(model, level, x_axis, i, y_axis) for i in outs}
    for j in range(n):
        points, where = [], []
        for i in outs:
            if models[i][j] is None:
                outs[i]["class"][j] = CLASSES.index("fell")
                continue
            points.append(models[i][j][0])
            where.append(i)
        if not points:
            continue
        found = _clock_points(points, [seeds[i] for i in where], jacobian, settings)
        for i, (fp, count, cls) in zip(where, found, strict=True):
            _record(outs[i], j, fp, count, cls)
            if fp is not None:
                seeds[i] = np.array([fp.apex_height, fp.apex_speed])
            else:
                seeds[i] = np.asarray(guess, dtype=float)
    return list(outs.items())


def compute_row(
    model, guess, level, x_axis: Axis, i: int, y_axis: Axis, mesh: int, jacobian, settings=None
):
    """One row of the map (fixed x value): arrays over the y axis."""
    return compute_rows(model, guess, level, x_axis, [i], y_axis, mesh, jacobian, settings)[0]


def _row_task(args):
    return compute_row(*args)


def _worker_init(parent: int) -> None:
    """Workers leave SIGINT to the parent (a Ctrl-C reaches the whole process group: the
    parent stops them) and die of SIGTERM without a traceback; on Linux they also die with
    the parent, so that even a ``kill -9`` of the parent leaves no orphan computing on."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    set_threads(1)  # the pool's processes take the cores already
    if sys.platform.startswith("linux"):
        try:
            import ctypes

            libc = ctypes.CDLL(None, use_errno=True)
            libc.prctl(1, signal.SIGTERM)  # PR_SET_PDEATHSIG
            if os.getppid() != parent:  # the parent died before prctl took effect
                os._exit(1)
        except (OSError, AttributeError):
            pass


def _stop_pool(pool: ProcessPoolExecutor) -> None:
    """Terminate the pool's workers now (shutdown() alone waits for the running rows)."""
    procs = list((getattr(pool, "_processes", None) or {}).values())
    for proc in procs:
        with contextlib.suppress(Exception):
            proc.terminate()
    for proc in procs:
        with contextlib.suppress(Exception):
            proc.join(5.0)
            if proc.is_alive():
                proc.kill()
                proc.join(1.0)
    manager = getattr(pool, "_executor_manager_thread", None)
    with contextlib.suppress(Exception):
        pool.shutdown(wait=False, cancel_futures=True)
    # let the pool's own thread see its dead workers and close its pipes now: left to the
    # interpreter's exit, its clean-up races with that thread and can print a traceback
    if manager is not None:
        manager.join(5.0)


def _pool(workers: int | None, tasks: int | None = None) -> ProcessPoolExecutor:
    """A process pool of ``workers`` (None: the machine's cores), never more than ``tasks``
    (a worker without a task would only cost its start)."""
    release_threads()  # no thread of the batched maps running when the workers fork
    methods = multiprocessing.get_all_start_methods()
    ctx = multiprocessing.get_context("fork" if "fork" in methods else "spawn")
    n = workers or os.cpu_count() or 1
    if tasks is not None:
        n = max(1, min(n, tasks))
    return ProcessPoolExecutor(
        max_workers=n,
        mp_context=ctx,
        initializer=_worker_init,
        initargs=(os.getpid(),),
    )


def _run_rows(tasks, executor: str, workers: int | None, on_row: Callable[[int, dict], None]):
    if not tasks:  # every row done already: no pool to start
        return
    if executor == "serial":
        # row by row in this thread only
        with thread_limit(1):
            for t in tasks:
                on_row(*_row_task(t))
        return
    if executor == "threads":
        # in this process, rows in chunks of about CHUNK_POINTS grid points searched
        # together, each batched call of the compiled maps spread over the cores
        model, guess, level, x, _, y, mesh, jacobian, settings = tasks[0]
        per = max(1, -(-CHUNK_POINTS // y.num))
        rows = [t[4] for t in tasks]
        with thread_limit(workers):
            for c in range(0, len(rows), per):
                for i, row in compute_rows(
                    model, guess, level, x, rows[c : c + per], y, mesh, jacobian, settings
                ):
                    on_row(i, row)
        return
    if executor == "dask":
        try:
            import dask
            from dask.callbacks import Callback
        except ImportError:
            raise SpringlegError(
                "executor 'dask' needs dask: pip install 'springleg[dask]'"
            ) from None

        def posttask(key, result, dsk, state, worker_id):
            # called in this process as each row arrives: rows are recorded as they finish
            if isinstance(key, str) and key.startswith("stability-row-"):
                on_row(*result)

        delayed = [
            dask.delayed(_row_task, pure=False)(t, dask_key_name=f"stability-row-{t[4]}")
            for t in tasks
        ]
        pool = _pool(workers, len(tasks))
        try:
            with Callback(posttask=posttask):
                dask.compute(*delayed, scheduler="processes", pool=pool)
        except BaseException:
            _stop_pool(pool)
            raise
        pool.shutdown(wait=True)
        return
    pool = _pool(workers, len(tasks))
    try:
        futures = [pool.submit(_row_task, t) for t in tasks]
        for fut in as_completed(futures):
            on_row(*fut.result())
    except BaseException:
        # Ctrl-C, SIGTERM or a failed row: no worker outlives the parent's decision
        _stop_pool(pool)
        raise
    pool.shutdown(wait=True)


def check_map(
    model,
    guess,
    x: Axis,
    y: Axis,
    *,
    energy: float | None = None,
    mesh: int = 24,
    jacobian: str = "fd",
    executor: str = "threads",
    workers: int | None = None,
    progress: Progress | None = None,
    settings=None,
):
    """Check the arguments of :func:`stability_map` before any work (a caller that is about
    to replace an old result calls it first); returns (guess array, energy level, settings).

    Raises
    ------
    SpringlegError
        For any argument :func:`stability_map` would refuse, with the fix.
    """
    _validate.model(model)
    _validate.instance("x", x, Axis, "a springleg.sweeps.grid.Axis")
    _validate.instance("y", y, Axis, "a springleg.sweeps.grid.Axis")
    _validate.choice("executor", executor, EXECUTORS)
    _validate.choice("jacobian", jacobian, ("fd", "exact"))
    settings = _validate.settings(settings) or analysis_settings()
    _validate.whole("mesh", mesh, 3, MAX_MESH_POINTS, "(springleg.limits.MAX_MESH_POINTS)")
    if workers is not None:
        _validate.whole("workers", workers, 1)
    if progress is not None and not callable(progress):
        raise SpringlegError(f"progress must be callable or None, got {_validate.short(progress)}")
    _validate.whole(
        f"the grid's points {x.num} x {y.num}",
        x.num * y.num,
        4,
        MAX_GRID_POINTS,
        "(springleg.limits.MAX_GRID_POINTS)",
    )
    if canonical(x.name)[0] == canonical(y.name)[0]:
        raise SpringlegError(f"the two axes name the same parameter {_validate.short(x.name)}")
    levels = [a.name for a in (x, y) if canonical(a.name)[0] in LEVEL_FIELDS]
    if len(levels) == 2:
        raise SpringlegError(
            f"the axes {levels[0]!r} and {levels[1]!r} both set the energy level: keep one, "
            "and sweep a model parameter on the other"
        )
    if levels and energy is not None:
        raise SpringlegError(
            f"energy={_validate.short(energy)} and the axis {levels[0]!r} both set the "
            "energy "
            "level: drop one"
        )
    guess_arr = _validate.vector("guess", guess, 2, "(apex height m, apex speed m/s)")
    for ax in (x, y):
        check_applies(model, ax.name)
        # the ends of each axis must make a valid model (one-line error, before any work)
        for v in (ax.start, ax.stop):
            _point_model(model, None, [(ax.name, v)])
    guess = guess_arr
    level = energy
    if model.section.energy_level and level is None:
        level = _validate.derived(
            "the energy level", model.energy(0.0, guess[0], guess[1], 0.0), "the guess"
        )
    return guess, level, settings


def stability_map(
    model,
    guess,
    x: Axis,
    y: Axis,
    *,
    energy: float | None = None,
    mesh: int = 24,
    jacobian: str = "fd",
    executor: str = "threads",
    workers: int | None = None,
    progress: Progress | None = None,
    settings=None,
    done: Mapping[int, Mapping[str, np.ndarray]] | None = None,
    on_row: Callable[[int, dict], None] | None = None,
) -> xr.Dataset:
    """Fixed point, multipliers and class at every point of the grid ``x`` by ``y``.

    Parameters
    ----------
    model : ConservativeSLIP or ClockDrivenSLIP
    guess : (apex height, apex speed)
        Seed of the search; for the conservative model, also its energy level unless an axis
        is ``energy`` or ``level_speed`` or ``energy`` is given.
    x, y : Axis
        The grid's axes: a parameter name (``springleg.analysis.PARAMETERS``) and its values.
    energy : float, optional
        The conservative model's energy level (J), where no axis sets it.
    mesh : int
        Apex heights in the mesh search of the conservative model (two fixed points closer
        than the mesh spacing, near a fold, can be missed).
    jacobian : {"fd", "exact"}
        Multipliers by finite differences of the compiled map (default: fast, agreeing with the
        exact saltation Jacobian to about 1e-8) or by saltation matrices.
    executor : {"threads", "processes", "serial", "dask"}
        ``"threads"`` (default): in this process, rows in chunks whose points are searched
        together, each batched call of the compiled maps spread over a thread pool (the
        kernels release the GIL); ``"serial"``: row by row in this thread only;
        ``"processes"``, ``"dask"``: one row per task over a pool of processes (or dask),
        one thread each.
    workers : int, optional
        Threads or processes (default: all cores).
    progress : callable, optional
        ``progress("stability map rows", done, x.num)`` (the protocol of
        ``springleg._progress``) at the start, counting rows recorded in ``done``, and once
        per finished row.
    settings : SolverSettings, optional
        Engine settings of the maps (default ``returnmap.analysis_settings()``).
    done : mapping, optional
        Rows already computed (row index -> the arrays ``on_row`` was given for it), from an
        interrupted run: they are not computed again.
    on_row : callable, optional
        ``on_row(i, arrays)`` in this process as each row finishes (any executor), e.g. to
        record it; rows arrive in any order.

    Returns
    -------
    xarray.Dataset
        Dimensions (x name, y name); variables ``apex_height``, ``apex_speed``, ``residual``,
        ``spectral_radius``, ``fixed_points``, ``class`` (codes into ``CLASSES``), and
        ``multiplier_K_real`` / ``_imag``.
    """
    guess, level, settings = check_map(
        model,
        guess,
        x,
        y,
        energy=energy,
        mesh=mesh,
        jacobian=jacobian,
        executor=executor,
        workers=workers,
        progress=progress,
        settings=settings,
    )
    # compile (or load) the batched maps here, so that forked workers start warm
    load_kernels(model, settings, entries=("apex_map",))
    rows = {int(i): dict(row) for i, row in (done or {}).items() if 0 <= int(i) < x.num}
    tasks = [
        (model, guess, level, x, i, y, mesh, jacobian, settings)
        for i in range(x.num)
        if i not in rows
    ]

    say = report(progress)
    say(STAGE, len(rows), x.num)

    def finished(i, row):
        rows[i] = row
        if on_row is not None:
            on_row(i, row)
        say(STAGE, len(rows), x.num)

    _run_rows(tasks, executor, workers, finished)

    def stack(key):
        return np.stack([rows[i][key] for i in range(x.num)])

    mult = stack("multipliers")
    coords = {x.name: x.values, y.name: y.values}
    dims = (x.name, y.name)
    data = {
        "apex_height": (dims, stack("apex_height"), {"units": "m"}),
        "apex_speed": (dims, stack("apex_speed"), {"units": "m/s"}),
        "residual": (dims, stack("residual"), {"units": "SI"}),
        "spectral_radius": (dims, stack("spectral_radius"), {"units": "1"}),
        "fixed_points": (dims, stack("fixed_points"), {"long_name": "fixed points found"}),
        "class": (
            dims,
            stack("class"),
            {
                "flag_values": np.arange(len(CLASSES), dtype=np.int8),
                "flag_meanings": " ".join(CLASSES),
            },
        ),
    }
    for k in range(mult.shape[-1]):
        data[f"multiplier_{k + 1}_real"] = (dims, mult[..., k].real, {"units": "1"})
        data[f"multiplier_{k + 1}_imag"] = (dims, mult[..., k].imag, {"units": "1"})
    attrs = {
        "model": model.type_name,
        "section": "apex",
        "guess_apex_height": float(guess[0]),
        "guess_apex_speed": float(guess[1]),
        "x_unit": PARAMETERS.get(canonical(x.name)[0], "")
        if not x.name.endswith("_deg")
        else "deg",
        "y_unit": PARAMETERS.get(canonical(y.name)[0], "")
        if not y.name.endswith("_deg")
        else "deg",
    }
    if level is not None:
        attrs["energy"] = float(level)
    return xr.Dataset(data, coords=coords, attrs=attrs)
