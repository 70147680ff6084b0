"""The benchmark's baseline and its choice of the row judged against a target."""

from __future__ import annotations

import importlib.util
import math
import sys

import numpy as np
import pytest

import springleg as sl
from conftest import ROOT
from springleg.engine.reference import simulate_reference


def _load(name):
    spec = importlib.util.spec_from_file_location(
        f"springleg_benchmarks_{name}", ROOT / "benchmarks" / f"{name}.py"
    )
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module  # its dataclasses look their module up
    spec.loader.exec_module(module)
    return module


def test_conservative_user_stride_is_the_examples_stride():
    """The scipy script the speed ratio divides by runs the same stride as springleg: it
    agrees with the independent reference path and keeps the apex energy."""
    run = _load("run")
    h, v = 1.0, 5.0
    stride = _load("scipy_user").make_conservative_stride(**run.HUMAN)
    height, speed = stride(h, v)
    cfg = sl.load_config(ROOT / "examples" / "human.toml")
    assert (cfg.initial.height, cfg.initial.speed) == (h, v)
    ref = simulate_reference(cfg.model, cfg.initial, 1, rtol=1e-13, atol=1e-13).strides[0]
    # RK45 at rtol = atol = 1e-9 over about 0.5 s of motion: a few 1e-9 m and m/s
    assert abs(height - ref["apex_height"]) < 1e-7
    assert abs(speed - ref["apex_speed"]) < 1e-7
    g = run.HUMAN["g"]
    energy = g * h + 0.5 * v * v
    assert math.isclose(g * height + 0.5 * speed * speed, energy, rel_tol=1e-8)


def test_loosest_tolerance_stops_at_the_first_miss():
    """A loose tolerance whose error is small by chance is not the one judged."""
    pick = _load("run").loosest_meeting
    errors = {1e-12: 1e-13, 1e-11: 1e-12, 1e-10: 2e-9, 1e-9: 5e-10, 1e-8: 1e-8}
    assert pick(errors, 1e-9) == 1e-11
    assert pick(errors, 1e-8) == 1e-8
    assert pick(errors, 1e-14) is None
    assert pick({1e-9: np.nan, 1e-10: 1e-11}, 1e-9) == 1e-10


def test_the_atlas_benchmark_reads_what_atlas_run_prints(tmp_path, capsys):
    # section 7 times `springleg atlas run` on a spec file that must be atlas_spec's
    # (atlas_files checks it), and reads the command's timing line: the two must agree
    pytest.importorskip("zarr")
    from springleg.cli import main

    run = _load("run")
    spec_path = run.atlas_files(tmp_path, (2, 2, 3), (1, 2, 3))
    assert main(["atlas", "run", str(spec_path), "--out", str(tmp_path / "a.zarr")]) == 0
    out = capsys.readouterr().out
    m = run._TIMING.search(out)
    assert m is not None, out
    assert int(m["points"].replace(",", "")) == 12 and int(m["tasks"]) == 2
    assert float(m["cpu"]) > 0 and float(m["wall"]) > 0 and m["steady"] is None  # serial


def test_the_machine_ceiling_is_two_copies_over_one():
    """The ceiling's two ratios follow from the times: a pair that each ran as fast as one
    copy alone gives 2, a pair whose slower copy took twice as long gives 1 to its end."""
    run = _load("run")
    even = run.Ceiling(alone=1.0, pair=(1.0, 1.0))
    assert even.steady == pytest.approx(2.0) and even.to_end == pytest.approx(2.0)
    uneven = run.Ceiling(alone=1.0, pair=(1.0, 2.0))
    assert uneven.steady == pytest.approx(1.5) and uneven.to_end == pytest.approx(1.0)
    # the measurement runs its copies in fresh processes and reads their times
    measured = run.machine_ceiling("loop", n=200_000, repeats=1)
    assert measured.alone > 0 and min(measured.pair) > 0
    assert math.isfinite(measured.steady) and measured.steady > 0


@pytest.mark.slow  # compiles the baseline: several seconds
def test_compiled_user_strides_agree_with_the_reference_path():
    """The compiled baseline of section 1 (benchmarks/numba_user.py) runs the same strides:
    its apexes after three strides agree with springleg's scipy reference path for both
    models, its error falls as the tolerance tightens, and a runner that cannot touch down
    ends the run."""
    run = _load("run")
    user = _load("numba_user")
    cfg = sl.load_config(ROOT / "examples" / "human.toml")
    cases = (
        (user.make_numba_conservative_run, run.HUMAN, cfg.model, cfg.initial),
        (
            user.make_numba_clock_run,
            dict(
                M=run.M, g=run.G, b=run.B, w=run.W, k0=run.K0, c2=run.C2, rl=run.RL, phi0=run.PHI0
            ),
            run.model(),
            sl.InitialState(height=run.H0, speed=run.V0),
        ),
    )
    for make, params, model, initial in cases:
        ref = simulate_reference(model, initial, 3, rtol=1e-13, atol=1e-13).strides
        exact = np.array([(row["apex_height"], row["apex_speed"]) for row in ref])
        errors = {}
        for r in (1e-6, 1e-11):
            out, steps = make(**params, rtol=r, atol=r)(initial.height, initial.speed, 3)
            assert out.shape == (3, 2) and steps >= 3
            errors[r] = np.abs(out - exact).max()
        assert errors[1e-11] < 1e-9, errors
        assert errors[1e-11] < 1e-2 * errors[1e-6], errors
        out, steps = make(**params)(0.01, initial.speed, 5)  # below the touchdown height
        assert out.shape == (0, 2) and steps == 0


def test_every_ceiling_workload_is_python_that_compiles():
    """Section 7's copies run ``SPIN[kind]`` filled in by ``machine_ceiling``: each kind's
    text formats and compiles (a typo in one would surface only in a full benchmark run)."""
    run = _load("run")
    for kind, text in run.SPIN.items():
        code = text.format(n=10, config="c.toml", bench="b", dims=(2, 2, 2), chunk=(1, 1, 2))
        compile(code, f"<SPIN[{kind!r}]>", "exec")
        assert 'print("ready", flush=True)' in code and "sys.stdin.readline()" in code
