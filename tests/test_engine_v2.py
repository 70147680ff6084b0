"""The engine's structure: static dispatch tables, methods by tolerance, per-stance statistics,
the plain stand-in while a kernel compiles, and the compile cache's invalidation."""

from __future__ import annotations

import math
import os
import shutil
import subprocess
import sys

import numpy as np
import pytest

import springleg as sl
from conftest import ROOT, clock_model
from springleg._kernels import _jit, _plain, families, laws, methods, stride, tags
from springleg._kernels import layout as L
from springleg.engine import kernels
from springleg.engine.kernels import specialisation
from springleg.errors import SpringlegError

CONFIGS = ["human", "edubot-tripod", "edubot-prbm", "edubot-rolling", "edubot-elastica"]


def test_every_family_law_and_method_has_every_function():
    """A family, leg-force kind or method is a module with the same functions: a missing one
    would only fail when a user first compiled that combination."""
    for module in families.FAMILIES.values():
        for name in families._ARITY:
            assert callable(getattr(module, name)), (module.__name__, name)
    for row in laws.KINDS.values():
        assert set(row) == {"rest_length", "force", "force_slopes", "energy", "knot_after",
                            "has_toe", "angle_free"}  # fmt: skip
    for module in methods.METHODS.values():
        for name in methods._ARITY:
            assert callable(getattr(module, name)), (module.__name__, name)
    for fam, law in tags.ENTRIES.values():
        assert type(fam) in families.FAMILIES and type(law) in laws.KINDS


def test_method_is_picked_by_tolerance_and_can_be_named():
    assert sl.SolverSettings(rtol=1e-9).resolved_method == "dop853"
    assert sl.SolverSettings(rtol=1e-5, atol=1e-6).resolved_method == "dp5"
    assert sl.SolverSettings(rtol=1e-12, method="dp5").resolved_method == "dp5"
    with pytest.raises(SpringlegError, match="method"):
        sl.SolverSettings(method="rk4")
    model = clock_model()
    for method, tag in (("dp5", tags.DP5), ("dop853", tags.DOP853)):
        S = sl.SolverSettings(method=method).pack()
        assert isinstance(specialisation(model, S)[2], tag)


@pytest.mark.parametrize("method", ["dp5", "dop853"])
def test_both_methods_conserve_energy_and_agree(human, method):
    """The conservative SLIP keeps its energy with either method, and the two methods give the
    same strides to their tolerance."""
    ini = sl.InitialState(height=1.0, speed=5.0)
    res = sl.simulate(human, ini, 20, settings=sl.SolverSettings(method=method))
    e = res.strides["energy"]
    assert np.max(np.abs(e - e[0])) / e[0] < 1e-9
    other = sl.simulate(
        human, ini, 20, settings=sl.SolverSettings(method="dp5" if method == "dop853" else "dop853")
    )
    np.testing.assert_allclose(res.strides["apex_height"], other.strides["apex_height"], rtol=1e-9)


def test_per_stance_statistics(human):
    """Accepted and rejected steps and event iterations are counted per stance: a fixed step
    rejects none, a tighter tolerance takes more steps, every stance locates its liftoff."""
    ini = sl.InitialState(height=1.0, speed=5.0)
    fixed = sl.simulate(human, ini, 3, settings=sl.SolverSettings(fixed_step=2e-3)).strides
    assert np.all(fixed["rejected_steps"] == 0) and np.all(fixed["steps"] > 0)
    loose = sl.simulate(human, ini, 3, settings=sl.SolverSettings(rtol=1e-6, atol=1e-8)).strides
    tight = sl.simulate(human, ini, 3, settings=sl.SolverSettings(rtol=1e-12)).strides
    assert np.all(tight["steps"] > loose["steps"])
    for s in (fixed, loose, tight):
        assert np.all(s["event_iterations"] >= 1)
        for name in ("steps", "rejected_steps", "event_iterations"):
            assert np.all(s[name] == np.round(s[name])) and np.all(s[name] >= 0)


@pytest.mark.skipif(_jit.DISABLED, reason="the kernels run uncompiled: nothing to compare")
@pytest.mark.parametrize("name", CONFIGS)
def test_plain_stand_in_agrees_with_the_compiled_kernel_to_the_last_bit(name):
    """While a kernel compiles, small calls run on the same source as plain Python: both give
    the same strides, bit for bit."""
    cfg = sl.load_config(ROOT / "examples" / f"{name}.toml")
    m = cfg.model
    P, T = m.pack(), m.leg.kernel_table()
    S = cfg.settings.pack()
    fam, law, method = specialisation(m, S)
    z0 = cfg.initial.vector(m)
    out = []
    for run, tagged in (
        (_plain.load()["stride"].run_strides, [_plain.plain_tag(t) for t in (fam, law, method)]),
        (_jit.compiled(_jit.plain(stride.run_strides)), [fam, law, method]),
    ):
        rec, final = np.empty((3, L.N_REC)), np.empty(L.N_FINAL)
        with np.errstate(all="ignore"):
            code, n, _ = run(*tagged, P, T, S, cfg.initial.section_code, z0.copy(), 3, rec,
                             np.empty((0, L.N_DENSE)), final, 0.0)  # fmt: skip
        out.append((code, n, rec[:n].copy(), final.copy()))
    assert out[0][:2] == out[1][:2]
    np.testing.assert_array_equal(out[0][2], out[1][2])
    np.testing.assert_array_equal(out[0][3], out[1][3])


def test_cache_folder_follows_every_kernel_source(tmp_path):
    """A cached kernel is checked by numba against its own file only: the cache folder is named
    by a digest of all kernel sources, so an edit to any callee moves it."""
    copy = tmp_path / "_kernels"
    shutil.copytree(ROOT / "src" / "springleg" / "_kernels", copy)
    before = _jit.source_digest(copy)
    assert before == _jit.source_digest(ROOT / "src" / "springleg" / "_kernels")
    laws_file = copy / "laws" / "spring.py"
    laws_file.write_text(laws_file.read_text() + "\n# an edit\n")
    assert _jit.source_digest(copy) != before
    assert _jit.cache_folder().name == f"kernels-{_jit.source_digest()}"


SCRIPT = """
import time, springleg as sl
t = time.perf_counter()
cfg = sl.load_config("examples/edubot-tripod.toml")
res = sl.simulate(cfg.model, cfg.initial, 1)
print(res.outcome.label, repr(float(res.strides["apex_height"][0])), time.perf_counter() - t,
      flush=True)
"""


@pytest.mark.slow
@pytest.mark.skipif(_jit.DISABLED, reason="the kernels run uncompiled")
def test_first_stride_of_a_fresh_cache_needs_no_compile(tmp_path):
    """With an empty compile cache the first stride comes from the plain stand-in while the
    kernel compiles in the background, with a note on stderr; the next process loads the
    compiled kernel from the cache, silently, and gives the same stride."""
    env = dict(os.environ, NUMBA_CACHE_DIR=str(tmp_path), SPRINGLEG_COMPILE_NOTE="1")
    env["SPRINGLEG_PLAIN_STANDIN"] = "1"
    env["PYTHONPATH"] = str(ROOT / "src") + os.pathsep + env.get("PYTHONPATH", "")
    runs = []
    for _ in range(2):
        done = subprocess.run([sys.executable, "-c", SCRIPT], cwd=ROOT, env=env, check=True,
                              capture_output=True, text=True, timeout=900)  # fmt: skip
        runs.append(done)
    first, second = runs
    assert "springleg: compiling the engine for clock-driven, spring leg" in first.stderr
    assert "springleg: compiled." in first.stderr
    assert second.stderr == ""
    label, apex, _ = first.stdout.split()
    assert label == "stride_limit" and second.stdout.split()[:2] == [label, apex]
    assert math.isfinite(float(apex))


FIRST_SMALL_CALLS = """
import json, sys, springleg as sl
from springleg.engine import kernels
cfg = sl.load_config("examples/edubot-tripod.toml")
runs = [sl.simulate(cfg.model, cfg.initial, n) for n in (1, kernels.PLAIN_STRIDES)]
plain = "numba" in sys.modules
over = kernels.PLAIN_BUDGET // kernels.PLAIN_STRIDES
runs += [sl.simulate(cfg.model, cfg.initial, kernels.PLAIN_STRIDES) for _ in range(over)]
print(json.dumps({"numba_before": plain, "numba_after": "numba" in sys.modules,
                  "apex": [r.strides["apex_height"].tolist() for r in runs]}))
"""


@pytest.mark.skipif(_jit.DISABLED, reason="the kernels run uncompiled")
def test_first_small_calls_run_without_numba_and_give_the_compiled_bits():
    """With a warm cache the first few small calls of a process run as plain Python without
    importing numba; once they pass the budget numba loads; every call gives the compiled
    kernel's strides to the last bit, whichever ran it."""
    import json

    cfg = sl.load_config(ROOT / "examples" / "edubot-tripod.toml")
    compiled = sl.simulate(cfg.model, cfg.initial, 16).strides["apex_height"]  # warms the cache
    env = dict(os.environ, SPRINGLEG_PLAIN_STANDIN="1", SPRINGLEG_COMPILE_NOTE="1")
    env["PYTHONPATH"] = str(ROOT / "src") + os.pathsep + env.get("PYTHONPATH", "")
    done = subprocess.run([sys.executable, "-c", FIRST_SMALL_CALLS], cwd=ROOT, env=env,
                          check=True, capture_output=True, text=True, timeout=600)  # fmt: skip
    doc = json.loads(done.stdout)
    assert doc["numba_before"] is False and doc["numba_after"] is True
    assert done.stderr == ""  # loaded from the cache: no compile note
    for apex in doc["apex"]:
        np.testing.assert_array_equal(apex, compiled[: len(apex)])


LOADING_CALLS = """
import json, sys, numpy as np, springleg as sl
from springleg._kernels import _plain
from springleg.engine import kernels
from springleg.engine.batch import apex_map_batch, load_kernels
# however busy the machine, the load ends before the deadline (but at once: it cannot)
kernels.LOAD_WAIT = 1e-9 if sys.argv[1] == "deadline" else 600.0
# the plain work allowed while the kernel loads: all, none, or that of the first call
kernels.LOAD_STANDIN = {"stand-in": 600.0, "share": 1e-9}.get(sys.argv[1], 0.0)
if sys.argv[1] == "compiling":
    kernels._COMPILING.set()  # as numba's compile event sets it: a compile, not a load
cfg = sl.load_config("examples/human.toml")
batch = _plain.load()["batch"]
calls = []
real = batch.apex_map
batch.apex_map = lambda *a: calls.append(len(a[6])) or real(*a)
apex = [cfg.initial.height, cfg.initial.speed]
if sys.argv[1] == "load":
    load_kernels(cfg.model)  # loaded and waited for: no call stands in after it
    states = np.tile([apex], (4, 1))
else:
    # past the budget of plain calls before numba loads, and small enough to stand in
    states = np.tile([apex], (kernels.PLAIN_STRIDES + 1, 1))
    assert states.shape[0] <= kernels.INTERPRET_STRIDES
out, _ = apex_map_batch(cfg.model, states)
kernels._COMPILING.clear()  # (no note at exit of a compile to finish)
if sys.argv[1] == "share":  # the share is spent: the second call waits for the load
    out = np.concatenate([out, apex_map_batch(cfg.model, states)[0]])
print(json.dumps({"plain": calls, "out": out.tolist()}))
"""


@pytest.mark.skipif(_jit.DISABLED, reason="the kernels run uncompiled")
@pytest.mark.parametrize(
    "how", ["load", "first-call", "stand-in", "share", "deadline", "compiling"]
)
def test_a_kernel_loading_from_the_cache_is_waited_for_once_its_plain_share_is_spent(how):
    """With a warm cache a small call made while its kernel loads runs as plain Python only
    within ``LOAD_STANDIN`` of plain work, and after that waits for the compiled code (a
    plain call runs a hundred times slower and slows the load), unless the wait passes
    ``LOAD_WAIT`` or numba reports a compile; ``load_kernels`` loads both entries up front.
    Whichever ran, the answer is the compiled kernel's, to the bit."""
    import json

    from springleg.engine.batch import apex_map_batch, load_kernels

    cfg = sl.load_config(ROOT / "examples" / "human.toml")
    load_kernels(cfg.model)  # both entries in the disk cache
    apex = [cfg.initial.height, cfg.initial.speed]
    compiled, _ = apex_map_batch(cfg.model, np.array([apex]))
    env = dict(os.environ, SPRINGLEG_PLAIN_STANDIN="1", SPRINGLEG_COMPILE_NOTE="1")
    env["PYTHONPATH"] = str(ROOT / "src") + os.pathsep + env.get("PYTHONPATH", "")
    done = subprocess.run([sys.executable, "-c", LOADING_CALLS, how], cwd=ROOT, env=env,
                          check=True, capture_output=True, text=True, timeout=600)  # fmt: skip
    doc = json.loads(done.stdout)
    first = kernels.PLAIN_STRIDES + 1  # the first call's states, after the plain budget
    stood_in = ("stand-in", "share", "deadline", "compiling")
    assert doc["plain"] == ([first] if how in stood_in else [])
    assert done.stderr == ""  # loaded from the cache: no compile note
    np.testing.assert_array_equal(np.array(doc["out"]), np.tile(compiled, (len(doc["out"]), 1)))


@pytest.mark.parametrize("name", ["edubot-elastica", "edubot-rolling", "edubot-prbm"])
def test_reference_path_runs_every_leg_on_the_same_equations(name):
    """The scipy reference path integrates the family kernels' right-hand sides with its own
    solver, events and stride loop: it runs the elastica and rolling legs too, and agrees with
    the compiled engine to well within both tolerances."""
    from springleg.engine.reference import simulate_reference

    cfg = sl.load_config(ROOT / "examples" / f"{name}.toml")
    assert cfg.model.has_reference_path
    res = sl.simulate(cfg.model, cfg.initial, 2)
    ref = simulate_reference(cfg.model, cfg.initial, 2, rtol=1e-12, atol=1e-12)
    assert res.outcome is ref.outcome
    assert res.n_strides == len(ref.strides) >= 1
    for name_ in ("apex_height", "apex_speed", "stance_time", "motor_work", "spring_energy_lost"):
        np.testing.assert_allclose(
            res.strides[name_], [s[name_] for s in ref.strides], rtol=1e-7, atol=1e-9
        )


def test_prune_cache_removes_only_old_folders_of_other_sources(tmp_path):
    """Folders of other kernel sources unused for the given days go; this one, recent ones
    and anything not named like a kernel cache stay."""
    import time

    ours, recent, old = (tmp_path / f"kernels-{c * 16}" for c in "abc")
    other = tmp_path / "kernels-not-a-digest"
    for folder in (ours, recent, old, other):
        (folder / "stride").mkdir(parents=True)
    past = time.time() - 40 * 86400.0
    for folder in (ours, old, other):
        os.utime(folder, (past, past))
    removed = _jit.prune_cache(ours, days=30.0)
    assert removed == [old] and not old.exists()
    assert ours.exists() and recent.exists() and other.exists()
    assert ours.stat().st_mtime > past + 86400.0  # marked used


def test_models_of_one_law_share_a_compiled_call_and_keep_their_own_step():
    """The settings vector holds the settings only: maps of one leg law whose mass and
    stiffness differ form one group of a MapSet (one compiled call), and each state still
    takes its own model's default largest step (a share of its natural period), so that the
    shared call maps every state to the bit as its model alone does, and a model with a
    largest step of its own changes the result."""
    import dataclasses

    from springleg.analysis.returnmap import MapSet, ReturnMap
    from springleg.engine.batch import apex_map_batch

    cfg = sl.load_config(ROOT / "examples" / "human.toml")
    # loose enough that the default largest step (a twentieth of the period for DP5) binds
    st = dataclasses.replace(cfg.settings, rtol=1e-5, atol=1e-5)
    leg = cfg.model.leg
    models = [
        dataclasses.replace(
            cfg.model,
            mass=mass,
            leg=dataclasses.replace(leg, stiffness=dataclasses.replace(leg.stiffness, stiffness=k)),
        )
        for mass, k in ((80.0, 14000.0), (80.0, 20000.0), (70.0, 26000.0))
    ]
    assert len({m.natural_period for m in models}) == 3
    maps = MapSet(tuple(ReturnMap(m, settings=st) for m in models))
    assert len(maps._calls) == 1  # one compiled call for all three
    x = np.array([[1.0, 5.0]] * 3)
    mapped, codes = maps.batch(np.arange(3), x)
    for i, m in enumerate(models):
        alone, c = apex_map_batch(m, x[:1], settings=st)
        assert c[0] == codes[i] == sl.Outcome.STRIDE_LIMIT.code
        assert np.array_equal(alone[0], mapped[i])  # its own step, to the bit
    rows = np.stack([m.pack() for m in models])
    shared, _ = apex_map_batch(models[0], x, params=rows, settings=st)
    assert np.array_equal(shared, mapped)
    # the default step is a real limit here: a far larger one gives other (close) apexes
    big = dataclasses.replace(st, max_step=10.0)
    other, _ = apex_map_batch(models[0], x, params=rows, settings=big)
    for i in range(3):
        assert not np.array_equal(other[i], mapped[i])
        assert np.abs(other[i] - mapped[i]).max() < 1e-3


@pytest.mark.parametrize("name", ["human", "edubot-tripod"])
def test_default_largest_step_is_the_natural_period_over_the_methods_share(name):
    """The kernel's default largest step is ``model.natural_period / STEPS_PER_PERIOD`` of
    the method: the same run, to the bit, as that step given by hand, for the single-run
    loop and the batched maps, at a loose tolerance (where the cap binds, DP5) and a tight
    one (DOP853); a row of parameters without its natural period is refused."""
    import dataclasses

    from springleg.engine.batch import apex_map_batch
    from springleg.engine.settings import METHODS, STEPS_PER_PERIOD

    cfg = sl.load_config(ROOT / "examples" / f"{name}.toml")
    m = cfg.model
    x = np.array([[cfg.initial.height, cfg.initial.speed]])
    for rtol in (1e-5, 1e-10):
        st = dataclasses.replace(cfg.settings, rtol=rtol, atol=rtol)
        share = STEPS_PER_PERIOD[METHODS[st.resolved_method]]
        hand = dataclasses.replace(st, max_step=m.natural_period / share)
        a = sl.simulate(m, cfg.initial, 3, settings=st).strides
        b = sl.simulate(m, cfg.initial, 3, settings=hand).strides
        for k in ("apex_height", "apex_speed", "steps"):
            assert np.array_equal(np.asarray(a[k]), np.asarray(b[k])), (rtol, k)
        assert np.array_equal(
            apex_map_batch(m, x, settings=st)[0], apex_map_batch(m, x, settings=hand)[0]
        )
    rows = m.pack()[None, :].copy()
    rows[0, L.P_NATURAL_PERIOD] = 0.0
    with pytest.raises(SpringlegError, match="natural period"):
        apex_map_batch(m, x, params=rows)
