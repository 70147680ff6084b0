"""Benchmarks of issues 11 and 12 side by side: ``make bench`` (python benchmarks/run.py).

    python benchmarks/run.py [--quick] [--sections 1,4] [--atlas-million]

``--quick`` runs every section with smaller counts (a sanity run; its verdicts are only
indicative); ``--sections`` runs the listed sections only.  Every measured row prints the
issue's target beside it and PASS or short.

1. One stride of two models: the clock-driven C-leg (eq. 4 with the C-leg rest length, eq. 5,
   and the cosine stiffness, eq. 11, C2 = 1; apex 0.15 m, 0.5 m/s) and the human-scale
   conservative runner (``examples/human.toml``: 80 kg, l0 = 1 m, k = 20 kN/m, 22 degrees;
   apex 1 m, 5 m/s).  For each, a scipy ``solve_ivp`` RK45 rtol = atol = 1e-9 script written
   the way a user would (benchmarks/scipy_user.py), timed on apex states of the long run below
   (before and after springleg's timings, the faster kept); the same strides compiled with
   numba the way a user would (benchmarks/numba_user.py: DOP853, the end of stance on its
   dense output, flight in closed form), the neighbourhood of this machine's limit for one
   stride, at the loosest tolerance of the sweep meeting the per-stride error bound;
   strides per second per stride inside one long ``simulate()`` run, of ``simulate()`` of one
   stride per call, and of the batched kernel (``apex_map_batch`` over many apex states, as a
   map row needs, on all the cores it uses); each with its ratio to the scipy script and its
   error against a tight reference (springleg's scipy reference path, DOP853 at
   rtol = atol = 1e-13; a long run is judged on its first stride's apex, a batch on a few of
   its states).  Then a tolerance sweep (atol = rtol): strides per second, steps per stance,
   errors and, where the engine reports them, its method and per-stance stats.  The rows
   judged against the targets include the loosest tolerance of the sweep that meets the
   target's error bound.
2. Start-up: import, config, first stride in a fresh process, with a cold and with a warm
   numba cache; what the cold run prints on stderr.
3. A 100 x 100 stability map of the human-scale conservative SLIP over touchdown angle x
   stiffness at the energy of 5 m/s at a 1 m apex: fixed points per second over all cores,
   beside a plain scipy script (solve_ivp RK45 at rtol 1e-10, mesh search and brentq) timed on
   a subset of the grid.
4. The PRBM and elastica C-legs against the cosine law, per stride and per integration step.
5. The user's path: ``springleg simulate examples/human.toml --json --strides N`` beside
   ``simulate()`` alone, at 10^4 and 10^5 strides: marginal strides per second of each.
6. The hexapod anchor in MuJoCo (issue 12: at least 100 x real time on one core): physics
   steps per second and seconds of motion per second, per leg type (the spring leg of
   examples/edubot-tripod.toml, the C-leg laws of examples/edubot-rolling.toml read at the
   measured and at the clock's angle, the PRBM C-leg of examples/edubot-prbm.toml), on
   processor time (one core's work, which other jobs on a shared machine do not inflate)
   and on the wall clock; best of three runs.
7. The design atlas (issue 14) of the clock-driven C-leg of section 1 over touchdown angle x
   stiffness x sweep rate, 10^4 points in chunks of 1000, as a user runs it: ``springleg atlas
   run SPEC --executor processes --workers N`` in a fresh process for 1 and 2 workers
   (three times each, in the order 1 2 2 1 1 2, the faster of each kept), its
   time in parts (the start-up in the command: kernels loaded, pool started; the computing;
   the rest: the process's start, the imports, the store opened and finished) and its rates
   (over the whole command, while every worker computed, per processor-second).  The scaling
   ratio is judged on the computing phase of the same spec (every chunk, the last tasks'
   imbalance included), printed beside the rate while every worker computes
   (``RunStats.steady``) and the whole command's ratio; the 10^6-point wall time is
   extrapolated from the computing rate plus the measured start-up.  A dask LocalCluster of 2
   workers (through the library; its start printed apart) judges the scheduler's overhead
   against the 5 % target
   (``RunStats.scheduling``: 1 - the tasks' compute time over the workers' spans from the
   start of their first task to the end of their last, i.e. the share of a working worker's
   time spent waiting for its next task), with the idle share beside it
   (``RunStats.overhead``: 1 - compute / (workers x wall), which adds the end's imbalance
   and is not judged), in tasks of 1000 and of 200 points.  Beside the scaling, the
   machine's ceiling measured in the same run: two copies of a workload started together in
   fresh processes against one alone (a plain-Python loop, springleg's one-thread strides,
   and the atlas's own work: every chunk of the spec computed in turn, with no executor);
   the atlas's ratio is also printed over the last.  ``--atlas-million`` also runs
   the 10^6-point atlas itself (``atlas run``, processes x 2, chunks of 2000).
"""

from __future__ import annotations

import argparse
import contextlib
import io
import math
import os
import re
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

import springleg as sl
from springleg.engine.batch import apex_map_batch
from springleg.engine.outcomes import Outcome
from springleg.engine.reference import simulate_reference
from springleg.errors import SpringlegError as SpringlegErrorType

sys.path.insert(0, str(Path(__file__).parent))
from scipy_user import (  # noqa: E402
    conservative_fixed_points,
    make_conservative_stride,
    make_stride,
)

ROOT = Path(__file__).resolve().parents[1]

# the clock-driven C-leg (Edubot's tripod gait, examples/edubot-tripod.toml, on a C-leg)
M, G, B, W, K0, C2, RL, PHI0 = 2.69, 9.8, 10.0, 4.19, 4200.0, 1.0, 0.0675, math.radians(20)
H0, V0 = 0.15, 0.5
# examples/human.toml written out for the scipy script (which knows nothing of springleg);
# the benchmark stops if its stride no longer agrees with the config's
HUMAN = {"M": 80.0, "g": 9.81, "k": 20000.0, "l0": 1.0, "theta0": math.radians(22.0)}

# issue 11, section 1 ("Speed targets")
TARGET_RATIO, TARGET_ERROR = 2000.0, 1e-9  # per stride inside simulate(), vs the scipy script
TARGET_BATCH, TARGET_BATCH_ERROR = 1.5e6, 1e-8  # batched strides/s on the machine's cores
TARGET_FIXED_POINTS = 2500.0  # fixed points/s, 100 x 100 stability map
TARGET_COLD, TARGET_WARM = 5.0, 0.3  # s, first stride in a fresh process (wall)
TARGET_LAW = 1.5  # PRBM and elastica cost per stride over the cosine law's

SCIPY_TOL = 1e-9  # the user script's rtol = atol
REF_TOL = 1e-13  # the reference path's rtol = atol
SWEEP = (1e-6, 1e-8, 1e-9, 1e-10, 1e-11, 1e-12)  # rtol = atol
SPREAD = 0.05  # batched apex heights: the case's height +- 5 %
# per-stance stats the engine may record (issue 11: accepted and rejected steps, event
# iterations): columns whose names hold one of these are printed when the table has them
STATS = ("accepted", "rejected", "event_iter")


@dataclass(frozen=True)
class Spec:
    """The counts of one run: ``FULL`` (the default) and ``QUICK`` (a sanity run)."""

    name: str
    long_strides: int  # strides of the long simulate() run
    batch_states: int  # apex states per apex_map_batch call
    ref_states: int  # states of a batch checked against the reference
    scipy_states: int  # apex states of the long run the scipy script is timed on
    min_time: float  # s, each of the three repeats of a timing
    law_batch: int
    map_n: int
    map_subset: int
    cli_strides: tuple[int, int]
    warm_runs: int  # fresh processes with a warm cache (best is reported)
    anchor_seconds: float = 10.0  # s of motion per anchor run


FULL = Spec("full", 20_000, 20_000, 5, 8, 0.5, 2000, 100, 8, (10_000, 100_000), 3)
QUICK = Spec("quick", 2_000, 4_000, 3, 3, 0.1, 500, 20, 2, (1_000, 10_000), 1, anchor_seconds=2.0)
TARGET_ANCHOR = 100.0  # issue 12: seconds of motion per second, one core


def verdict(ok: bool) -> str:
    return "PASS" if ok else "short"


def tol(x: float) -> str:
    """A tolerance as written in the issue: 1e-9, not 1e-09."""
    return f"{x:.0e}".replace("e-0", "e-")


def model():
    leg = sl.SpringLeg(
        touchdown_angle=PHI0,
        rest_length=sl.CLegRestLength(radius=RL),
        stiffness=sl.CosineStiffness(stiffness=K0, decay=C2),
    )
    return sl.ClockDrivenSLIP(mass=M, gravity=G, damping=B, sweep_rate=W, leg=leg)


def timed(fn: Callable, min_time: float = 1.0) -> tuple[float, object]:
    """Best-of-3 time per call (s), each repeat running for about ``min_time``, and the
    value of the first call (which also warms up: compiles or loads the kernels)."""
    value = fn()
    n = 1
    while True:
        t = time.perf_counter()
        for _ in range(n):
            fn()
        dt = time.perf_counter() - t
        if dt > 0.2:
            break
        n *= 2
    reps = max(1, int(n * min_time / dt))
    best = math.inf
    for _ in range(3):
        t = time.perf_counter()
        for _ in range(reps):
            fn()
        best = min(best, (time.perf_counter() - t) / reps)
    return best, value


# ---------------------------------------------------------------------------- 1. strides


@dataclass(frozen=True)
class Case:
    """A stride of the benchmark: the springleg model and apex, and the user's scipy stride."""

    title: str
    short: str
    model: object
    initial: sl.InitialState
    user: Callable[[float, float], tuple[float, float]]
    # the compiled user script (benchmarks/numba_user.py) at a tolerance: run(height, speed, n)
    compiled: Callable[[float], Callable]


def cases() -> tuple[Case, ...]:
    # numba and scipy's DOP853 table load only for section 1
    from numba_user import make_numba_clock_run, make_numba_conservative_run

    human = sl.load_config(str(ROOT / "examples" / "human.toml"))
    return (
        Case(
            f"clock-driven C-leg (c-leg rest length, cosine stiffness C2 = 1), "
            f"apex {H0} m, {V0} m/s",
            "C-leg",
            model(),
            sl.InitialState(height=H0, speed=V0),
            make_stride(M, G, B, W, K0, C2, RL, PHI0, rtol=SCIPY_TOL, atol=SCIPY_TOL),
            lambda r: make_numba_clock_run(M, G, B, W, K0, C2, RL, PHI0, rtol=r, atol=r),
        ),
        Case(
            f"human-scale conservative runner (examples/human.toml), "
            f"apex {human.initial.height:g} m, {human.initial.speed:g} m/s",
            "human",
            human.model,
            human.initial,
            make_conservative_stride(**HUMAN, rtol=SCIPY_TOL, atol=SCIPY_TOL),
            lambda r: make_numba_conservative_run(**HUMAN, rtol=r, atol=r),
        ),
    )


def reference_apex(model, height: float, speed: float) -> np.ndarray:
    """Apex (height, speed) after one stride of springleg's scipy reference path."""
    ref = simulate_reference(
        model, sl.InitialState(height=height, speed=speed), 1, rtol=REF_TOL, atol=REF_TOL
    )
    if ref.outcome is not Outcome.STRIDE_LIMIT:
        raise SystemExit(f"the reference stride from ({height}, {speed}) ended {ref.outcome}")
    return np.array([ref.strides[0]["apex_height"], ref.strides[0]["apex_speed"]])


def apex_error(got, exact: np.ndarray) -> float:
    """Max |difference| of apex height (m) and apex speed (m/s)."""
    return float(np.max(np.abs(np.asarray(got, dtype=float) - exact)))


def settings_for(rtol: float | None) -> sl.SolverSettings:
    return sl.SolverSettings() if rtol is None else sl.SolverSettings(rtol=rtol, atol=rtol)


def settings_label(rtol: float | None) -> str:
    if rtol is None:
        d = sl.SolverSettings()
        return f"default ({tol(d.rtol)}, {tol(d.atol)})"
    return f"rtol = atol = {tol(rtol)}"


def engine_method(settings, result) -> str:
    """The method the engine ran, if the settings or the result say (issue 11: "auto" picks
    by tolerance); "-" for an engine with one method."""
    for obj, name in (
        (settings, "resolved_method"),
        (result, "method"),
        (getattr(result, "settings", None), "resolved_method"),
        (settings, "method"),
    ):
        value = getattr(obj, name, None)
        if isinstance(value, str) and value != "auto":
            return value
    return "-"


@dataclass(frozen=True)
class Measure:
    """One settings of one case: the long run and the batch."""

    rtol: float | None
    method: str
    long_time: float  # s per stride inside the long simulate() run
    long_done: int
    long_outcome: str
    long_error: float
    steps: float  # mean steps per stance over the long run
    stats: dict
    batch_time: float  # s per stride in apex_map_batch
    batch_error: float
    batch_failed: int


def measure(case: Case, rtol: float | None, spec: Spec, states, idx, refs, exact) -> Measure:
    st = settings_for(rtol)
    m, ini, n = case.model, case.initial, spec.long_strides
    t_long, res = timed(lambda: sl.simulate(m, ini, n, settings=st), spec.min_time)
    s = res.strides
    t_batch, (out, codes) = timed(lambda: apex_map_batch(m, states, settings=st), spec.min_time)
    batch_error = max(apex_error(out[i], ref) for i, ref in zip(idx, refs, strict=True))
    return Measure(
        rtol=rtol,
        method=engine_method(st, res),
        long_time=t_long / max(1, res.n_strides),
        long_done=res.n_strides,
        long_outcome=res.outcome.label,
        long_error=apex_error([s["apex_height"][0], s["apex_speed"][0]], exact),
        steps=float(np.mean(s["steps"])),
        stats={k: float(np.mean(s[k])) for k in stat_columns(s)},
        batch_time=t_batch / states.shape[0],
        batch_error=batch_error,
        batch_failed=int(np.count_nonzero(codes != Outcome.STRIDE_LIMIT.code)),
    )


def stat_columns(table) -> list[str]:
    """The stride table's per-stance stats columns (none for an engine that records none)."""
    return [k for k in table.names if k != "steps" and any(w in k for w in STATS)]


def loosest_meeting(errors: dict[float, float], bound: float) -> float | None:
    """The loosest tolerance whose error, and that of every tighter one, is within ``bound``
    (so that a loose tolerance whose error is small by chance is not picked)."""
    best = None
    for rtol in sorted(errors):
        if not errors[rtol] <= bound:
            break
        best = rtol
    return best


def stride_case(case: Case, spec: Spec) -> dict:
    m, ini = case.model, case.initial
    h0, v0 = ini.height, ini.speed
    exact = reference_apex(m, h0, v0)
    n = spec.batch_states
    h = h0 * (1.0 + SPREAD * np.linspace(-1.0, 1.0, n))
    states = np.column_stack([h, np.full(n, v0)])
    idx = np.linspace(0, n - 1, spec.ref_states).round().astype(int)
    refs = [reference_apex(m, *states[i]) for i in idx]

    # the scipy script, timed on apex states of the long run (a run's strides can cost the
    # user's solve_ivp more or less than its first one: the C-leg settles on a higher apex),
    # before and after springleg's timings, and the faster kept: a load spike on the shared
    # machine during one of them must not inflate the ratios
    res = sl.simulate(m, ini, spec.long_strides)
    s = res.strides
    picks = np.linspace(0, res.n_strides - 2, spec.scipy_states - 1).round().astype(int)
    sample = [(h0, v0)] + [(s["apex_height"][i], s["apex_speed"][i]) for i in picks]

    def time_user():
        t, _ = timed(lambda: [case.user(a, b) for a, b in sample], spec.min_time)
        return t / len(sample)

    t_user = time_user()
    runs = {r: measure(case, r, spec, states, idx, refs, exact) for r in (*SWEEP, None)}
    e_user = apex_error(case.user(h0, v0), exact)
    if e_user > 1e-6:
        raise SystemExit(
            f"the scipy script's {case.short} stride is {e_user:.1e} from springleg's: "
            "do benchmarks/run.py's constants still match the example?"
        )

    calls = {}
    for r in (SCIPY_TOL, None):
        st = settings_for(r)
        t, one = timed(lambda st=st: sl.simulate(m, ini, 1, settings=st), spec.min_time)
        calls[r] = (
            t,
            apex_error([one.strides["apex_height"][0], one.strides["apex_speed"][0]], exact),
        )

    # the compiled user script over the sweep: its first stride's error, and its time per
    # stride over a run of the long run's length from the same apex
    compiled = {}
    for r in SWEEP:
        run = case.compiled(r)
        first, _ = run(h0, v0, 1)
        t, (out, steps) = timed(lambda run=run: run(h0, v0, spec.long_strides), spec.min_time)
        done = max(1, out.shape[0])
        err = apex_error(first[0], exact) if first.shape[0] else math.inf  # it fell at once
        compiled[r] = (t / done, err, steps / done, out.shape[0])
    pick_compiled = loosest_meeting({r: c[1] for r, c in compiled.items()}, TARGET_ERROR)

    t_user = min(t_user, time_user())

    pick_long = loosest_meeting({r: runs[r].long_error for r in SWEEP}, TARGET_ERROR)
    pick_batch = loosest_meeting({r: runs[r].batch_error for r in SWEEP}, TARGET_BATCH_ERROR)

    print(f"\n   {case.title}")
    head = f"   {'path':31s} {'settings':27s} {'strides/s':>11s} {'ratio':>8s} {'error':>9s}"
    print(f"{head}  target")
    line = "   {:31s} {:27s} {:11.0f} {:8.1f} {:9.1e}  {}"
    print(
        line.format(
            "scipy user script, RK45",
            settings_label(SCIPY_TOL),
            1 / t_user,
            1.0,
            e_user,
            f"(on {len(sample)} apex states of the long run, best of two times)",
        )
    )

    if pick_compiled is not None:
        tc, ec, sc, nc = compiled[pick_compiled]
        print(
            line.format(
                "numba user script, DOP853",
                settings_label(pick_compiled) + " *",
                1 / tc,
                t_user / tc,
                ec,
                f"(benchmarks/numba_user.py: {nc} strides, {sc:.1f} attempted steps a stance)",
            )
        )

    def mark(r, pick):
        return settings_label(r) + (" *" if r is not None and r == pick else "")

    def rows(pick, *others):
        # the judged tolerance (if one met the bound) beside the others; None is the default
        keys = ([] if pick is None else [pick]) + list(others)
        return sorted(dict.fromkeys(keys), key=lambda r: math.inf if r is None else -r)

    for r in rows(pick_long, SCIPY_TOL, None):
        mm = runs[r]
        ratio = t_user / mm.long_time
        ok = ratio >= TARGET_RATIO and mm.long_error <= TARGET_ERROR
        print(
            line.format(
                f"simulate(), {mm.long_done} strides",
                mark(r, pick_long),
                1 / mm.long_time,
                ratio,
                mm.long_error,
                f">= {TARGET_RATIO:.0f}x, <= {tol(TARGET_ERROR)}: {verdict(ok)}",
            )
        )
    for r, (t, e) in calls.items():
        print(
            line.format(
                "simulate(), 1 stride per call",
                settings_label(r),
                1 / t,
                t_user / t,
                e,
                "(no target)",
            )
        )
    for r in rows(pick_batch, SCIPY_TOL, None):
        mm = runs[r]
        ok = 1 / mm.batch_time >= TARGET_BATCH and mm.batch_error <= TARGET_BATCH_ERROR
        failed = f" ({mm.batch_failed} states did not complete)" if mm.batch_failed else ""
        print(
            line.format(
                f"apex_map_batch, {n} states",
                mark(r, pick_batch),
                1 / mm.batch_time,
                t_user / mm.batch_time,
                mm.batch_error,
                f">= {TARGET_BATCH / 1e6:g} M/s, <= {tol(TARGET_BATCH_ERROR)}: "
                f"{verdict(ok)}{failed}",
            )
        )
    if pick_compiled is not None and pick_long is not None:
        tc = compiled[pick_compiled][0]
        need = TARGET_RATIO / t_user
        print(
            f"   simulate() per stride runs at {tc / runs[pick_long].long_time:.0%} of the "
            f"compiled user script's rate (each at its loosest tolerance meeting "
            f"{tol(TARGET_ERROR)}); {TARGET_RATIO:.0f}x the scipy script is {need:,.0f} "
            f"strides/s, {need * tc:.2f}x the compiled script's"
        )
    if pick_long is None or pick_batch is None:
        print("   (no tolerance of the sweep meets an error bound: its row is left out)")
    print(
        "   * the loosest tolerance of the sweep whose error, and every tighter one's, meets "
        "the target's bound"
    )
    for r, (_, _, _, nc) in compiled.items():
        if nc < spec.long_strides:
            print(
                f"   note: the compiled user script's run at {settings_label(r)} fell after "
                f"{nc} strides"
            )
    for r in (*SWEEP, None):
        if runs[r].long_outcome != Outcome.STRIDE_LIMIT.label:
            print(
                f"   note: the long run at {settings_label(r)} ended {runs[r].long_outcome} "
                f"after {runs[r].long_done} strides"
            )

    stats = list(dict.fromkeys(k for r in runs for k in runs[r].stats))
    print(
        f"\n   tolerance sweep, {case.short}: simulate() per stride inside "
        f"{spec.long_strides} strides, apex_map_batch over {n} states; steps: mean accepted "
        "steps per stance in the long run"
    )
    print(
        f"   {'settings':27s} {'method':>8s} {'simulate/s':>11s} {'batch/s':>11s} "
        f"{'steps':>7s} "
        + "".join(f" {k:>16s}" for k in stats)
        + f" {'err simulate':>13s} {'err batch':>10s}"
    )
    for r in (*SWEEP, None):
        mm = runs[r]
        print(
            f"   {settings_label(r):27s} {mm.method:>8s} {1 / mm.long_time:11.0f} "
            f"{1 / mm.batch_time:11.0f} {mm.steps:7.1f} "
            + "".join(f" {mm.stats.get(k, math.nan):16.2f}" for k in stats)
            + f" {mm.long_error:13.1e} {mm.batch_error:10.1e}"
        )
    print(
        f"\n   the compiled user script, {case.short}: strides/s over a run, steps "
        "(attempted, a stance) and the first stride's error"
    )
    for r, (tc, ec, sc, _) in compiled.items():
        print(f"   {settings_label(r):27s} {1 / tc:11.0f} {sc:7.1f} {ec:10.1e}")
    return {
        "compiled": compiled,
        "pick_compiled": pick_compiled,
        "scipy": (t_user, e_user),
        "runs": runs,
        "calls": calls,
        "pick_long": pick_long,
        "pick_batch": pick_batch,
    }


def stride_benchmark(spec: Spec):
    print(
        "\n1. one stride: springleg against a scipy solve_ivp RK45 rtol = atol = 1e-9 user "
        "script (benchmarks/scipy_user.py), beside the same strides compiled with numba by "
        "hand (benchmarks/numba_user.py)"
    )
    print(
        f"   error: max |apex height (m), apex speed (m/s)| against springleg's scipy "
        f"reference (DOP853, rtol = atol = {REF_TOL:g}); a long run on its first stride, a "
        f"batch on {spec.ref_states} of its states"
    )
    print(
        f"   batch: apex heights h0 +- {SPREAD:.0%} at the case's speed; os.cpu_count() = "
        f"{os.cpu_count()}, {len(os.sched_getaffinity(0))} usable by this process; "
        "ratio: the scipy script's time per stride over springleg's"
    )
    return {case.short: stride_case(case, spec) for case in cases()}


# ---------------------------------------------------------------------------- 2. start-up

_STARTUP = (
    "import time; t0 = time.perf_counter(); import springleg as sl; t1 = time.perf_counter(); "
    "c = sl.load_config('examples/edubot-tripod.toml'); sl.simulate(c.model, c.initial, 1); "
    "import sys; print(t1 - t0, time.perf_counter() - t1, int('numba' in sys.modules))"
)


def startup_benchmark(spec: Spec):
    out = []
    with tempfile.TemporaryDirectory() as cache:
        env = dict(os.environ, NUMBA_CACHE_DIR=cache)
        for label in ("cold cache",) + ("warm cache",) * spec.warm_runs:
            t = time.perf_counter()
            res = subprocess.run(
                [sys.executable, "-c", _STARTUP],
                cwd=ROOT,
                env=env,
                capture_output=True,
                text=True,
                check=True,
            )
            wall = time.perf_counter() - t
            t_import, t_stride, numba_loaded = (float(x) for x in res.stdout.split())
            out.append((label, wall, t_import, t_stride, res.stderr, bool(numba_loaded)))
        # floors: a fresh process that imports numpy (what a plain first stride needs), or
        # numba (what any compiled stride needs), and exits
        floors = {}
        for module in ("numpy", "numba"):
            floors[module] = math.inf
            for _ in range(spec.warm_runs):
                t = time.perf_counter()
                subprocess.run([sys.executable, "-c", f"import {module}"], env=env, check=True)
                floors[module] = min(floors[module], time.perf_counter() - t)
    cold, warm = out[0], min(out[1:], key=lambda row: row[1])
    print(
        "\n2. start-up: a fresh process imports springleg, loads examples/edubot-tripod.toml, "
        "simulates one stride"
    )
    print(
        f"   {'':12s} {'wall':>8s} {'import':>8s} {'config + stride':>16s} "
        f"{'rest (start, exit)':>19s}  target"
    )
    # the target is the first stride's time: a cold process has its stride from the plain
    # copy while the kernel compiles, then waits at exit for the compile (``rest``); a warm
    # one must also be out within the target, so it is judged on its wall
    for (label, wall, t_import, t_stride, _, loaded), target, judged, value in (
        (cold, TARGET_COLD, "first stride", cold[2] + cold[3]),
        (warm, TARGET_WARM, "wall", warm[1]),
    ):
        rest = wall - t_import - t_stride
        print(
            f"   {label:12s} {wall:7.2f}s {t_import:7.2f}s {t_stride:15.2f}s {rest:18.2f}s  "
            f"{judged} {value:.2f} s <= {target:g} s: {verdict(value <= target)}  "
            f"(numba {'imported' if loaded else 'not imported'})"
        )
    for module, floor in floors.items():
        print(f"   {'floor':12s} {floor:7.2f}s  (a fresh process that imports {module} and exits)")
    if spec.warm_runs > 1:
        print(
            f"   (warm: best of {spec.warm_runs} runs, walls "
            + ", ".join(f"{row[1]:.2f}" for row in out[1:])
            + " s)"
        )
    for label, text in (("cold", cold[4]), ("warm", "".join(row[4] for row in out[1:]))):
        lines = text.strip().splitlines()
        print(
            f"   stderr of the {label} run{'s' if label == 'warm' else ''}: "
            + ("(nothing)" if not lines else f"{len(lines)} line(s)")
        )
        for text_line in lines[:8]:
            print(f"     | {text_line[:110]}")
        if len(lines) > 8:
            print(f"     | ... ({len(lines) - 8} more)")
    return out


# ---------------------------------------------------------------------------- 3. map


def map_benchmark(spec: Spec):
    from springleg.sweeps import Axis, stability_map

    n, subset = spec.map_n, spec.map_subset
    leg = sl.SpringLeg(
        touchdown_angle=math.radians(22.0),
        rest_length=sl.ConstantRestLength(length=1.0),
        stiffness=sl.ConstantStiffness(stiffness=20000.0),
    )
    model = sl.ConservativeSLIP(mass=80.0, gravity=9.81, leg=leg)
    x = Axis("touchdown_angle_deg", 10.0, 40.0, n)
    y = Axis("stiffness", 5e3, 5e4, n)
    t = time.perf_counter()
    ds = stability_map(model, (1.0, 5.0), x, y, executor="processes")
    wall = time.perf_counter() - t
    found = int(ds["fixed_points"].values.sum())
    energy = float(ds.attrs["energy"])
    # scipy on a subset: points along the grid's diagonal
    idx = np.linspace(0, n - 1, subset).astype(int)
    t = time.perf_counter()
    scipy_found, err = 0, 0.0
    for i in idx:
        ang, k = math.radians(x.values[i]), y.values[i]
        pts = conservative_fixed_points(80.0, 9.81, k, 1.0, ang, energy)
        scipy_found += len(pts)
        if pts:
            best = min(pts, key=lambda p: abs(p[1]))
            err = max(err, abs(best[0] - float(ds["apex_height"].values[i, i])))
    t_scipy = (time.perf_counter() - t) / subset
    per_point = wall / (n * n)
    rate = found / wall
    print(
        f"\n3. stability map {n} x {n}, conservative SLIP at 5 m/s / 1 m apex "
        f"(executor 'processes', {os.cpu_count()} cores)"
    )
    print(
        f"   springleg: {wall:7.1f} s wall, {n * n / wall:8.1f} grid points/s, "
        f"{rate:8.1f} fixed points/s ({found} fixed points)  "
        f"target >= {TARGET_FIXED_POINTS:,.0f} fixed points/s: "
        f"{verdict(rate >= TARGET_FIXED_POINTS)}"
    )
    if n != 100:
        print("   (a smaller grid than the target's 100 x 100: the start of the pool weighs more)")
    print(
        f"   scipy script on {subset} points: {t_scipy * 1e3:8.1f} ms per point "
        f"({scipy_found} fixed points), est. {t_scipy * n * n:7.0f} s for the grid on one core"
    )
    print(
        f"   ratio per grid point: {t_scipy / per_point:7.1f} (springleg over all cores), "
        f"max apex-height difference on the subset {err:.1e} m"
    )
    return wall, rate


# ---------------------------------------------------------------------------- 4. laws


def law_benchmark(spec: Spec):
    """Cost of a stance with the PRBM and elastica C-legs against the cosine law."""
    batch = spec.law_batch
    common = {"touchdown_angle": PHI0, "radius": RL}
    cosine = sl.SpringLeg(
        touchdown_angle=PHI0,
        rest_length=sl.CLegToeRestLength(radius=RL),
        stiffness=sl.CosineStiffness(stiffness=2269.0, decay=1.0),
    )
    prbm = sl.PRBMLeg(
        **common,
        youngs_modulus=2.0e9,
        width=0.02,
        thickness=0.004,
        deflection_point=0.07,
    )
    elastica = sl.ElasticaLeg(
        **common,
        youngs_modulus=2.0e10,
        width=0.02,
        thickness=0.0093,
    )
    times, steps = {}, {}
    # the elastica leg at its own gait (examples/edubot-elastica.toml): compare per step
    cases = (("cosine", cosine, W, H0, V0), ("prbm", prbm, W, H0, V0))
    cases += (("elastica", elastica, 9.0, 0.1215, 0.65),)
    for name, leg, rate, h0, v0 in cases:
        m = sl.ClockDrivenSLIP(mass=M, gravity=G, damping=B, sweep_rate=rate, leg=leg)
        states = np.tile([h0, v0], (batch, 1))
        t, _ = timed(lambda m=m, states=states: apex_map_batch(m, states), spec.min_time)
        times[name] = t / batch
        steps[name] = float(
            sl.simulate(m, sl.InitialState(height=h0, speed=v0), 1).strides["steps"][0]
        )
    print(
        f"\n4. one stride, C-leg-toe rest length, batched kernel ({batch} states), "
        "default tolerance"
    )
    for name, t in times.items():
        print(
            f"   {name:7s} stiffness law: {1 / t:10.1f} strides/s, {steps[name]:.0f} steps "
            f"in the stance, {t / steps[name] * 1e9:.0f} ns per step"
        )
    ratios = {}
    for law in ("prbm", "elastica"):
        ratios[law] = times[law] / times["cosine"]
        per_step = (times[law] / steps[law]) / (times["cosine"] / steps["cosine"])
        print(
            f"   {law} / cosine cost: {ratios[law]:.2f} per stride, "
            f"{per_step:.2f} per integration step  "
            f"target <= {TARGET_LAW:g} per stride: {verdict(ratios[law] <= TARGET_LAW)}"
        )
    return times, ratios


# ---------------------------------------------------------------------------- 5. CLI


def cli_benchmark(spec: Spec):
    from springleg.cli import main

    n1, n2 = spec.cli_strides
    example = str(ROOT / "examples" / "human.toml")
    cfg = sl.load_config(example)
    sl.simulate(cfg.model, cfg.initial, 10)
    api, cli = {}, {}
    for n in (n1, n2):
        api[n], cli[n] = math.inf, math.inf
        for _ in range(2):
            t = time.perf_counter()
            sl.simulate(cfg.model, cfg.initial, n, settings=cfg.settings)
            api[n] = min(api[n], time.perf_counter() - t)
            sink = io.StringIO()
            t = time.perf_counter()
            with contextlib.redirect_stdout(sink):
                code = main(["simulate", example, "--json", "--strides", str(n)])
            cli[n] = min(cli[n], time.perf_counter() - t)
            assert code == 0
    rate_api = (n2 - n1) / (api[n2] - api[n1])
    rate_cli = (n2 - n1) / (cli[n2] - cli[n1])
    print(
        f"\n5. the user's path, examples/human.toml, {n1} and {n2} strides (no target in issue 11)"
    )
    print(f"   {'path':44s} {f't({n1})':>10s} {f't({n2})':>10s} {'marginal/s':>12s}")
    print(f"   {'simulate()':44s} {api[n1]:9.2f}s {api[n2]:9.2f}s {rate_api:12.0f}")
    print(
        f"   {'springleg simulate --json (in-process)':44s} {cli[n1]:9.2f}s {cli[n2]:9.2f}s "
        f"{rate_cli:12.0f}"
    )
    print(f"   simulate() / command line, marginal strides per second: {rate_api / rate_cli:.2f}")
    return rate_api, rate_cli


# ---------------------------------------------------------------------------- 6. anchor


def anchor_benchmark(spec: Spec):
    try:
        from springleg.anchor import AnchorParams, simulate_anchor
    except ImportError:  # pragma: no cover - the anchor extra
        print("\n6. the anchor: mujoco is not installed (pip install 'springleg[anchor]')")
        return {}
    cases = (
        ("spring leg (MuJoCo-native)", "edubot-tripod", {"share": "tripod"}),
        ("spring leg, timestep 0.5 ms", "edubot-tripod", {"share": "tripod", "timestep": 5e-4}),
        ("C-leg laws, measured angle (Python)", "edubot-rolling", {}),
        ("C-leg laws, clock's angle (native)", "edubot-rolling", {"law_angle": "clock"}),
        ("PRBM C-leg (capsules, torsion spring)", "edubot-prbm", {}),
    )
    print(
        f"\n6. the anchor, {spec.anchor_seconds:g} s of motion per run, best of 3 "
        f"(target {TARGET_ANCHOR:g}x real time on one core)"
    )
    print(
        f"   {'legs':40s} {'steps/s':>9s} {'x real (cpu)':>13s} {'x real (wall)':>14s} "
        f"{'strides':>8s}"
    )
    out = {}
    for label, name, kw in cases:
        cfg = sl.load_config(ROOT / "examples" / f"{name}.toml")
        params = AnchorParams(**kw)
        simulate_anchor(cfg.model, cfg.initial, params, seconds=0.2)  # warm up
        best = None
        for _ in range(3):
            r = simulate_anchor(cfg.model, cfg.initial, params, seconds=spec.anchor_seconds)
            if best is None or r.cpu_time < best.cpu_time:
                best = r
        rtf = best.cpu_real_time_factor
        print(
            f"   {label:40s} {best.steps / best.cpu_time:9.0f} {rtf:12.0f}x "
            f"{best.real_time_factor:13.0f}x {best.n_strides:8d}  {verdict(rtf >= TARGET_ANCHOR)}"
        )
        out[label] = rtf
    return out


# ---------------------------------------------------------------------------- main


# ---------------------------------------------------------------------------- 7. atlas

TARGET_SCALING = 1.8  # issue 14: 2 workers against 1 on the same spec
TARGET_OVERHEAD = 0.05  # the scheduler's share of the workers' time
TARGET_MILLION = 15 * 60.0  # s, the 10^6-point atlas of the clock-driven C-leg on 2 cores


def atlas_spec(n_angle: int, n_stiff: int, n_rate: int, chunk: tuple[int, int, int]):
    """The clock-driven C-leg of section 1 over touchdown angle x stiffness (log) x sweep
    rate, the last fastest."""
    from springleg.sweeps.atlas import AtlasSpec, linear_axis, log_axis

    axes = (
        linear_axis("touchdown_angle_deg", 14.0, 26.0, n_angle),
        log_axis("stiffness", 2000.0, 8000.0, n_stiff),
        linear_axis("sweep_rate", 3.5, 5.5, n_rate),
    )
    return AtlasSpec(model=model(), guess=(H0, V0), axes=axes, chunk=chunk, text="benchmark")


def atlas_run(spec, executor: str, workers: int):
    """One atlas run into a fresh store through the library (chunks written as they
    arrive): the dask rows, which judge the scheduler's overhead."""
    from springleg.io.atlas import open_store
    from springleg.sweeps.atlas import run_atlas

    with tempfile.TemporaryDirectory() as tmp:
        store = open_store(Path(tmp) / "atlas.zarr", spec)
        t = time.perf_counter()
        stats = run_atlas(spec, store.write, executor=executor, workers=workers)
        info = store.finish()
        wall = time.perf_counter() - t
    return wall, stats, info


ATLAS_AXES = (  # atlas_spec's axes as a spec file writes them
    ("touchdown_angle_deg", '"14:26:{}"'),
    ("stiffness", '{{ log = "2000:8000:{}" }}'),
    ("sweep_rate", '"3.5:5.5:{}"'),
)
# the timing line of `springleg atlas run` (src/springleg/cli.py, _atlas_timing)
_TIMING = re.compile(
    r"computed (?P<points>[\d,]+) points in (?P<wall>[\d.]+) s \((?P<rate>[\d,]+) points/s"
    r"(?:, (?P<steady>[\d,]+) points/s while every worker computed)?; (?P<cpu>[\d.]+) "
    r"processor-s, (?P<tasks>[\d,]+) tasks? .*start-up of (?P<startup>[\d.]+) s"
)


@dataclass(frozen=True)
class AtlasCommand:
    """One ``springleg atlas run`` in a fresh process, as a user runs it."""

    total: float  # s, the command's wall time from the process's start to its exit
    wall: float  # s, computing: first task submitted to last chunk stored
    startup: float  # s, in the command: kernels loaded, workers started
    cpu: float  # processor-s of the tasks
    steady: float  # points/s while every worker computed
    tasks: int
    points: int
    summary: str

    @property
    def outside(self) -> float:
        """The process's start, the imports, the spec and store opened, the store finished:
        the rest of the command's time."""
        return self.total - self.wall - self.startup


def atlas_files(folder: Path, dims, chunk) -> Path:
    """The benchmark's atlas as a spec file over a base config file (atlas_spec's model and
    axes: checked)."""
    from springleg.io.atlas import read_spec
    from springleg.io.config import dump_config

    (folder / "base.toml").write_text(
        dump_config(model(), sl.InitialState(height=H0, speed=V0)), encoding="utf-8"
    )
    axes = "".join(f"{n} = {fmt.format(k)}\n" for (n, fmt), k in zip(ATLAS_AXES, dims, strict=True))
    sizes = ", ".join(f"{n} = {c}" for (n, _), c in zip(ATLAS_AXES, chunk, strict=True))
    path = folder / "spec.toml"
    path.write_text(
        f'config = "base.toml"\n[axes]\n{axes}[search]\nchunk = {{ {sizes} }}\n',
        encoding="utf-8",
    )
    got, want = read_spec(path), atlas_spec(*dims, chunk)
    for name in ("model", "axes", "guess", "chunk", "settings", "mesh_2d", "jacobian"):
        if getattr(got, name) != getattr(want, name):
            raise SystemExit(f"benchmark: the spec file's {name} is not atlas_spec's")
    return path


def atlas_command(spec_path: Path, workers: int) -> AtlasCommand:
    """``springleg atlas run SPEC --out STORE --executor processes --workers N`` in a fresh
    process (the user's path: the interpreter's start, the imports, the kernels loaded from
    the cache, the pool, the store written chunk by chunk), timed from outside."""
    with tempfile.TemporaryDirectory() as tmp:
        cmd = [sys.executable, "-m", "springleg", "atlas", "run", str(spec_path), "--out"]
        cmd += [str(Path(tmp) / "atlas.zarr"), "--executor", "processes"]
        cmd += ["--workers", str(workers)]
        env = {**os.environ, "SPRINGLEG_COMPILE_NOTE": "0"}
        t = time.perf_counter()
        res = subprocess.run(cmd, capture_output=True, text=True, env=env, check=False)
        total = time.perf_counter() - t
    if res.returncode != 0:
        raise SystemExit(f"benchmark: atlas run failed: {res.stderr.strip()[-500:]}")
    m = _TIMING.search(res.stdout)
    if m is None:
        raise SystemExit(f"benchmark: no timing line in the output of atlas run: {res.stdout}")

    def num(key):
        return float(m[key].replace(",", "")) if m[key] else float("nan")

    return AtlasCommand(
        total=total,
        wall=num("wall"),
        startup=num("startup"),
        cpu=num("cpu"),
        steady=num("steady"),
        tasks=int(num("tasks")),
        points=int(num("points")),
        summary=res.stdout.splitlines()[0],
    )


# one copy of a workload, timed in a fresh process once every copy is ready (each says so,
# then waits for a line on stdin): a plain-Python loop (integer and branch work, little
# floating point), springleg's compiled strides on one thread (the tripod C-leg's
# one-stride maps at the default settings), or the atlas's own work (section 7's chunks,
# one after another, with no executor, pool or store)
SPIN = {
    "loop": """
import sys, time
print("ready", flush=True)
sys.stdin.readline()
t = time.perf_counter()
x = 0.0
for i in range({n}):
    x += i * 0.5
print(time.perf_counter() - t)
""",
    "strides": """
import sys, time, numpy as np, springleg as sl
from springleg.engine.batch import apex_map_batch, load_kernels, set_threads
set_threads(1)
cfg = sl.load_config({config!r})
states = np.tile([[cfg.initial.height, cfg.initial.speed]], ({n}, 1))
load_kernels(cfg.model, entries=("apex_map",))
print("ready", flush=True)
sys.stdin.readline()
t = time.perf_counter()
apex_map_batch(cfg.model, states)
print(time.perf_counter() - t)
""",
    # the atlas's own work without an executor: every chunk of section 7's spec, in turn
    "atlas": """
import sys, time
sys.path.insert(0, {bench!r})
import run
from springleg.engine.batch import set_threads
from springleg.sweeps.atlas import compute_chunk, warm
set_threads(1)
spec = run.atlas_spec(*{dims!r}, {chunk!r})
warm(spec)
print("ready", flush=True)
sys.stdin.readline()
t = time.perf_counter()
for cid in range(spec.n_chunks):
    compute_chunk(spec, cid)
print(time.perf_counter() - t)
""",
}


@dataclass(frozen=True)
class Ceiling:
    """What two busy cores give over one on this machine, for one workload: a copy alone in
    a fresh process, then two copies in two fresh processes at once.  A shared machine's
    cores need not be equal, nor stay as fast with the other busy (two hyperthreads of one
    physical core share its floating-point units)."""

    alone: float  # s, one copy alone (the faster of the repeats)
    pair: tuple[float, float]  # s, each copy of the pair that ran at once (the best pair)

    @property
    def steady(self) -> float:
        """Both copies' rates while both run, over one copy's alone."""
        return self.alone * (1.0 / self.pair[0] + 1.0 / self.pair[1])

    @property
    def to_end(self) -> float:
        """Two copies' work over the slower one's time, over one copy's rate alone."""
        return 2.0 * self.alone / max(self.pair)


def machine_ceiling(
    kind: str = "loop",
    n: int = 8_000_000,
    repeats: int = 2,
    dims: tuple[int, int, int] = (25, 20, 20),
    chunk: tuple[int, int, int] = (5, 10, 20),
) -> Ceiling:
    """:class:`Ceiling` of this machine for ``SPIN[kind]``, measured now (``n`` loop turns
    or strides a copy; for ``"atlas"``, the atlas ``atlas_spec(*dims, chunk)``)."""
    config = str(ROOT / "examples" / "edubot-tripod.toml")
    text = SPIN[kind].format(
        n=int(n), config=config, bench=str(ROOT / "benchmarks"), dims=dims, chunk=chunk
    )
    cmd = [sys.executable, "-c", text]
    env = {**os.environ, "SPRINGLEG_COMPILE_NOTE": "0"}

    def times(k: int) -> list[float]:
        pipes = {"stdin": subprocess.PIPE, "stdout": subprocess.PIPE, "stderr": subprocess.PIPE}
        procs = [subprocess.Popen(cmd, env=env, text=True, **pipes) for _ in range(k)]
        try:
            for p in procs:  # every copy set up before any starts its clock
                if p.stdout.readline().strip() != "ready":
                    raise RuntimeError(f"a copy of {kind!r} failed: {p.communicate()[1]}")
            for p in procs:
                p.stdin.write("go\n")
                p.stdin.flush()
            out = [p.communicate() for p in procs]
        finally:
            for p in procs:
                if p.poll() is None:
                    p.kill()
        bad = [err for p, (_, err) in zip(procs, out, strict=True) if p.returncode != 0]
        if bad:
            raise RuntimeError(f"a copy of {kind!r} failed: {bad[0]}")
        return [float(text) for text, _ in out]

    alone, pair = math.inf, None
    for _ in range(repeats):
        alone = min(alone, times(1)[0])
        two = tuple(times(2))
        if pair is None or max(two) < max(pair):
            pair = two
    assert pair is not None
    return Ceiling(alone, pair)


def atlas_benchmark(spec: Spec, million: bool = False):
    small = spec.name == "quick"
    # 10^4 points (quick: 10^3), chunks of 1000 points (quick: 100): 10 tasks over 2 workers
    dims, chunk = ((25, 20, 20), (5, 10, 20)) if not small else ((10, 10, 10), (5, 2, 10))
    s = atlas_spec(*dims, chunk)
    print(
        f"\n7. atlas of the clock-driven C-leg, {s.size:,} points (touchdown angle x "
        f"stiffness x sweep rate), chunks of {int(np.prod(chunk))} points ({s.n_chunks} chunks)"
    )
    print("   springleg atlas run SPEC --executor processes --workers N, each in a fresh process:")
    cmds = {}
    with tempfile.TemporaryDirectory() as tmp:
        spec_path = atlas_files(Path(tmp), dims, chunk)
        # 1 and 2 workers interleaved, three times each (quick: once), the faster computing of
        # each kept: a shared machine's speed drifts by tens of per cent over minutes, a drift
        # between two single runs would read as scaling, and three runs each make it likelier
        # that both counts catch a quiet spell
        for workers in (1, 2) if small else (1, 2, 2, 1, 1, 2):
            load = os.getloadavg()[0]
            c = atlas_command(spec_path, workers)
            if workers not in cmds or c.wall < cmds[workers].wall:
                cmds[workers] = c
            print(
                f"   {workers} worker{'s' if workers > 1 else ' '}: {c.total:5.1f} s in all = "
                f"start-up {c.startup:4.2f} s (kernels, pool) + computing {c.wall:5.1f} s + "
                f"{c.outside:4.2f} s (process start, imports, store); {c.points / c.total:6.1f} "
                f"points/s in all, {c.steady:6.1f} while every worker computed, "
                f"{c.points / c.cpu:6.1f} per processor-second; {c.tasks} tasks, load {load:.1f}"
            )
        print(f"   ({cmds[2].summary.split(': ', 1)[1]})")
    rows = {}
    runs = (("dask LocalCluster, 2", "dask", 2, s),)
    # the same points in tasks of a fifth of the size: the scheduler's share against it
    small_tasks = atlas_spec(*dims, (chunk[0], 1, chunk[2]))
    runs += (("dask, 2, tasks / 5   ", "dask", 2, small_tasks),)
    print("   dask.distributed, through the library (the scheduler's overhead):")
    for label, executor, workers, sp in runs:
        load = os.getloadavg()[0]
        try:
            wall, stats, info = atlas_run(sp, executor, workers)
        except SpringlegErrorType as exc:  # dask.distributed not installed
            print(f"   {label}: {exc}")
            continue
        rows[label] = (wall, stats, info)
        per_cpu = sp.size / stats.cpu if stats.cpu else float("nan")
        print(
            f"   {label}: {wall:6.1f} s, start-up {stats.startup:4.1f} s (cluster), computing "
            f"{stats.wall:5.1f} s, {sp.size / stats.wall:6.1f} points/s, "
            f"{per_cpu:6.1f} per processor-second, {stats.tasks} tasks, waits "
            f"{stats.scheduling:5.1%}, idle {stats.overhead:5.1%}, load {load:.1f}"
        )
    print(
        "   (waits: workers' time between their first and last task not computing, the "
        "scheduler's share; idle: 1 - compute time / (workers x computing wall), the end's "
        "imbalance too; load: the 1-min load average before the run, 2 cores)"
    )
    one, two = cmds[1], cmds[2]
    # judged on the computing phase of the same spec (every chunk, the last tasks' imbalance
    # included); the process's start, imports and store, the same for any worker count, and
    # the steady rate while both workers compute are printed beside it
    ratio = one.wall / two.wall
    print(
        f"   scaling 2 workers / 1, computing the same {s.size:,} points: "
        f"{ratio:.2f}x  target >= {TARGET_SCALING}x: {verdict(ratio >= TARGET_SCALING)}"
    )
    print(
        f"      ({two.steady / one.steady:.2f}x while every worker computes; "
        f"{one.total / two.total:.2f}x over the whole command, whose start-up of "
        f"{two.startup + two.outside:.1f} s weighs on a short run, not on a long one)"
    )
    # where the 2 workers' time went: while both computed, their rate against what their
    # tasks' processor time gives (the rest: the parent gathering and storing the results on
    # the same cores, the machine's other load; the processor time per point is that of all
    # tasks, the end's parts too, which cost a little more per point than the whole chunks
    # of the steady window: the share reads a little high); over the whole computing,
    # against that steady rate (the rest: the run's start and its end, where the last tasks
    # leave a worker idle)
    cores = two.steady / (2 * two.points / two.cpu)
    ends = (two.points / two.wall) / two.steady
    print(
        f"      (2 workers: while both computed, {cores:.1%} of the rate their tasks' "
        f"processor time gives; over the whole computing, {ends:.1%} of that steady rate)"
    )
    print("   this machine's ceiling, measured now: two copies at once in fresh processes")
    ceilings = {}
    for kind, what, n in (
        ("loop", "a plain-Python loop", 8_000_000),
        ("strides", "springleg's strides, one thread", 300_000),
        ("atlas", "the atlas's points, no executor", 0),
    ):
        c = ceilings[kind] = machine_ceiling(kind, n=n // 4 if small else n, dims=dims, chunk=chunk)
        print(
            f"      {what:33s}: {c.steady:.2f}x one alone while both run, {c.to_end:.2f}x "
            f"to the slower's end (alone {c.alone:.2f} s, the pair {c.pair[0]:.2f} and "
            f"{c.pair[1]:.2f} s)"
        )
    own = ceilings["atlas"].to_end
    print(
        f"   the atlas's scaling over the ceiling of its own work (two copies of every chunk, "
        f"to the slower's end): {ratio:.2f} / {own:.2f} = {ratio / own:.0%}"
    )
    rate = two.points / two.wall
    extra = two.startup + two.outside + 1e6 / rate
    print(
        f"   10^6 points extrapolated at {rate:.0f} points/s computing with 2 workers, plus the "
        f"start-up: {extra / 60:.1f} min  target < {TARGET_MILLION / 60:.0f} min: "
        f"{verdict(extra < TARGET_MILLION)}"
    )
    cpu_rate = two.points / two.cpu
    print(
        f"   on 2 free cores ({cpu_rate:.0f} points per processor-second each): "
        f"{1e6 / (2 * cpu_rate) / 60:.1f} min"
    )
    for label in ("dask LocalCluster, 2", "dask, 2, tasks / 5   "):
        if label in rows:
            ov = rows[label][1].scheduling
            size = int(np.prod((small_tasks if "/ 5" in label else s).chunk))
            print(
                f"   dask scheduler's overhead (waits: 1 - compute / workers' spans), tasks "
                f"of {size} points: {ov:.1%}  "
                f"target < {TARGET_OVERHEAD:.0%}: {verdict(ov < TARGET_OVERHEAD)}"
            )
    if million:
        mdims, mchunk = (100, 100, 100), (2, 10, 100)
        with tempfile.TemporaryDirectory() as tmp:
            c = atlas_command(atlas_files(Path(tmp), mdims, mchunk), 2)
        print(
            f"   10^6 points, atlas run --executor processes --workers 2: {c.total / 60:.1f} min "
            f"in all ({c.points / c.total:.0f} points/s; start-up {c.startup:.1f} s, "
            f"{c.tasks} tasks); {c.summary.split(': ', 1)[1]}  "
            f"target < {TARGET_MILLION / 60:.0f} min: {verdict(c.total < TARGET_MILLION)}"
        )
    return cmds, rows


SECTIONS = {
    1: stride_benchmark,
    2: startup_benchmark,
    3: map_benchmark,
    4: law_benchmark,
    5: cli_benchmark,
    6: anchor_benchmark,
    7: atlas_benchmark,
}
# the map's process pool runs last, after the timings that a loaded machine would disturb
ORDER = (1, 2, 4, 5, 6, 3, 7)


def parse_sections(text: str) -> tuple[int, ...]:
    try:
        chosen = {int(part) for part in text.split(",") if part.strip()}
    except ValueError:
        chosen = set()
    if not chosen or not chosen <= set(SECTIONS):
        raise argparse.ArgumentTypeError(
            f"sections must be a comma-separated list of 1 to 7, got {text!r}"
        )
    return tuple(s for s in ORDER if s in chosen)


def _commit() -> str:
    try:
        res = subprocess.run(
            ["git", "-C", str(ROOT), "describe", "--always", "--dirty"],
            capture_output=True,
            text=True,
            check=True,
        )
    except (OSError, subprocess.CalledProcessError):
        return "unknown commit"
    return res.stdout.strip()


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description="springleg's benchmarks (issue 11 targets)")
    parser.add_argument("--quick", action="store_true", help="smaller counts: a sanity run")
    parser.add_argument(
        "--sections",
        type=parse_sections,
        default=ORDER,
        help="comma-separated sections to run, e.g. 1,4 (default: all)",
    )
    parser.add_argument(
        "--atlas-million",
        action="store_true",
        help="section 7 also runs the 10^6-point atlas (about 15-40 min on 2 cores)",
    )
    args = parser.parse_args(argv)
    spec = QUICK if args.quick else FULL
    import numba

    t0 = time.perf_counter()
    print(
        f"springleg {sl.__version__} ({_commit()}) benchmarks, {spec.name} run, "
        f"python {sys.version.split()[0]}, numba {numba.__version__}, "
        f"{os.cpu_count()} cores, load average {os.getloadavg()[0]:.2f}"
    )
    for section in args.sections:
        if section == 7:
            atlas_benchmark(spec, million=args.atlas_million)
        else:
            SECTIONS[section](spec)
    print(f"\n{time.perf_counter() - t0:.0f} s in all, load average now {os.getloadavg()[0]:.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
