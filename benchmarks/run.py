"""Benchmarks, measured side by side in one run: ``make bench`` (or python benchmarks/run.py).

1. One clock-driven C-leg stride (eq. 4 with the C-leg rest length, eq. 5, and the cosine
   stiffness, eq. 11, C2 = 1): the compiled engine against scipy's solve_ivp (RK45,
   rtol = atol = 1e-9) written the way a user would (benchmarks/scipy_user.py).  Strides per
   second for each, their ratio, and each one's error against a tight reference
   (springleg's scipy reference path, DOP853 at rtol = 1e-13).
2. Start-up: import plus first stride in a fresh process, with a cold and with a warm numba
   cache.
3. A 100 x 100 stability map of the human-scale conservative SLIP (80 kg, l0 = 1 m,
   g = 9.81) over touchdown angle x stiffness at the energy of 5 m/s at a 1 m apex: wall time
   and fixed points per second over all cores, beside a plain scipy script (solve_ivp RK45 at
   rtol 1e-10, mesh search and brentq, benchmarks/scipy_user.py) timed on a subset of the grid.
5. The user's path: ``springleg simulate examples/human.toml --json --strides N`` (parse,
   simulate, serialise every stride, print) beside ``simulate()`` alone, at 10^4 and 10^5
   strides: the marginal strides per second of each ((N2 - N1) / (t2 - t1)) and their ratio.
"""

from __future__ import annotations

import math
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

import springleg as sl
from springleg.engine.batch import apex_map_batch
from springleg.engine.reference import simulate_reference

sys.path.insert(0, str(Path(__file__).parent))
from scipy_user import conservative_fixed_points, make_stride  # noqa: E402

M, G, B, W, K0, C2, RL, PHI0 = 2.69, 9.8, 10.0, 4.19, 4200.0, 1.0, 0.0675, math.radians(20)
H0, V0 = 0.15, 0.5


def model():
    leg = sl.SpringLeg(
        touchdown_angle=PHI0,
        rest_length=sl.CLegRestLength(radius=RL),
        stiffness=sl.CosineStiffness(stiffness=K0, decay=C2),
    )
    return sl.ClockDrivenSLIP(mass=M, gravity=G, damping=B, sweep_rate=W, leg=leg)


def timed(fn, min_time=1.0):
    """Best-of-3 time per call (s), each repeat running for about ``min_time``."""
    fn()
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
    return best


def stride_benchmark():
    m = model()
    ini = sl.InitialState(height=H0, speed=V0)
    ref = simulate_reference(m, ini, 1, rtol=1e-13, atol=1e-13).strides[0]
    exact = np.array([ref["apex_height"], ref["apex_speed"]])

    def err(state):
        return float(np.max(np.abs(np.asarray(state) - exact)))

    user = make_stride(M, G, B, W, K0, C2, RL, PHI0)
    t_user = timed(lambda: user(H0, V0), min_time=2.0)
    e_user = err(user(H0, V0))

    rows = [("scipy solve_ivp RK45 1e-9 (user script)", t_user, e_user)]
    batch = 2000
    states = np.tile([H0, V0], (batch, 1))
    for label, st in [
        ("springleg, rtol = atol = 1e-9", sl.SolverSettings(rtol=1e-9, atol=1e-9)),
        (
            f"springleg, default (rtol {sl.SolverSettings().rtol:g}, "
            f"atol {sl.SolverSettings().atol:g})",
            sl.SolverSettings(),
        ),
    ]:
        t_call = timed(lambda st=st: sl.simulate(m, ini, 1, settings=st))
        s = sl.simulate(m, ini, 1, settings=st).strides
        e = err([s["apex_height"][0], s["apex_speed"][0]])
        t_batch = timed(lambda st=st: apex_map_batch(m, states, settings=st)) / batch
        rows.append((label + ", simulate() per call", t_call, e))
        rows.append((label + ", batched kernel", t_batch, e))
    print("\n1. one clock-driven C-leg stride (c-leg rest length, cosine stiffness C2 = 1)")
    print(f"   {'method':58s} {'strides/s':>12s} {'ratio':>8s} {'error':>10s}")
    for label, t, e in rows:
        print(f"   {label:58s} {1 / t:12.1f} {t_user / t:8.1f} {e:10.2e}")
    return rows


def startup_benchmark():
    code = (
        "import time; t = time.perf_counter(); import springleg as sl; "
        "c = sl.load_config('examples/edubot-tripod.toml'); "
        "sl.simulate(c.model, c.initial, 1); print(time.perf_counter() - t)"
    )
    root = Path(__file__).resolve().parents[1]
    out = []
    with tempfile.TemporaryDirectory() as cache:
        env = dict(os.environ, NUMBA_CACHE_DIR=cache)
        for label in ("cold cache", "warm cache"):
            t = time.perf_counter()
            res = subprocess.run(
                [sys.executable, "-c", code],
                cwd=root,
                env=env,
                capture_output=True,
                text=True,
                check=True,
            )
            wall = time.perf_counter() - t
            out.append((label, wall, float(res.stdout.strip())))
    print("\n2. start-up: import springleg, load a config, simulate one stride (fresh process)")
    for label, wall, inner in out:
        print(f"   {label:12s} {wall:7.2f} s wall ({inner:.2f} s after interpreter start)")
    return out


def map_benchmark(n=100, subset=8):
    from springleg.sweeps import Axis, stability_map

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
    print(
        f"\n3. stability map {n} x {n}, conservative SLIP at 5 m/s / 1 m apex "
        f"({os.cpu_count()} processes)"
    )
    print(
        f"   springleg: {wall:7.1f} s wall, {n * n / wall:8.1f} grid points/s, "
        f"{found / wall:8.1f} fixed points/s ({found} fixed points)"
    )
    print(
        f"   scipy script on {subset} points: {t_scipy * 1e3:8.1f} ms per point "
        f"({scipy_found} fixed points), est. {t_scipy * n * n:7.0f} s for the grid on one core"
    )
    print(
        f"   ratio per grid point: {t_scipy / per_point:7.1f} (springleg over all cores), "
        f"max apex-height difference on the subset {err:.1e} m"
    )
    return wall


def law_benchmark(batch=2000):
    """Cost of a stance with the PRBM and elastica C-legs against the cosine law."""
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
        times[name] = timed(lambda m=m, states=states: apex_map_batch(m, states)) / batch
        steps[name] = float(
            sl.simulate(m, sl.InitialState(height=h0, speed=v0), 1).strides["steps"][0]
        )
    print("\n4. one stride, C-leg-toe rest length, batched kernel, default tolerance")
    for name, t in times.items():
        print(
            f"   {name:7s} stiffness law: {1 / t:10.1f} strides/s, {steps[name]:.0f} steps "
            f"in the stance, {t / steps[name] * 1e9:.0f} ns per step"
        )
    for law in ("prbm", "elastica"):
        per_step = (times[law] / steps[law]) / (times["cosine"] / steps["cosine"])
        print(
            f"   {law} / cosine cost: {times[law] / times['cosine']:.2f} per stride, "
            f"{per_step:.2f} per integration step"
        )
    return times


def cli_benchmark(n1=10_000, n2=100_000):
    import contextlib
    import io

    from springleg.cli import main

    example = str(Path(__file__).parents[1] / "examples" / "human.toml")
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
    print(f"\n5. the user's path, examples/human.toml, {n1} and {n2} strides")
    print(f"   {'path':44s} {f't({n1})':>10s} {f't({n2})':>10s} {'marginal/s':>12s}")
    print(f"   {'simulate()':44s} {api[n1]:9.2f}s {api[n2]:9.2f}s {rate_api:12.0f}")
    print(
        f"   {'springleg simulate --json (in-process)':44s} {cli[n1]:9.2f}s {cli[n2]:9.2f}s "
        f"{rate_cli:12.0f}"
    )
    print(f"   simulate() / command line, marginal strides per second: {rate_api / rate_cli:.2f}")
    return rate_api, rate_cli


if __name__ == "__main__":
    print(
        f"springleg {sl.__version__} benchmarks, python {sys.version.split()[0]}, "
        f"{os.cpu_count()} cores"
    )
    stride_benchmark()
    startup_benchmark()
    law_benchmark()
    cli_benchmark()
    map_benchmark()
