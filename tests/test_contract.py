"""The input contract, fuzzed (hypothesis) and case by case.

Contract: every command ends with exit code 0 (a result), 1 (no periodic gait found) or 2 (bad
input); on 2 exactly one line on stderr, no traceback, of bounded length, without a doubled
prefix; on 0 the JSON result holds no NaN, inf or null number; no RuntimeWarning escapes; the
Python API raises only ``SpringlegError`` (a ``ValueError``) for bad input.

Each fuzz class is one test, so that its number of generated cases (``max_examples``) is
known.  The profile is derandomized, so CI runs the same cases every time.
"""

from __future__ import annotations

import contextlib
import dataclasses
import importlib
import io
import json
import math
import os
import re
import warnings
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, event, given, note, settings
from hypothesis import strategies as st
from hypothesis.errors import InvalidArgument

import springleg as sl
from springleg import limits
from springleg.analysis.continuation import continue_branch
from springleg.analysis.fixedpoints import find_fixed_point, find_fixed_points
from springleg.analysis.returnmap import ReturnMap
from springleg.cli import main
from springleg.io.config import SCHEMA
from springleg.sweeps.grid import Axis
from springleg.sweeps.stability import stability_map

ROOT = Path(__file__).resolve().parents[1]
# the module (``springleg.engine.simulate`` the attribute is the function)
engine_simulate = importlib.import_module("springleg.engine.simulate")

# SPRINGLEG_FUZZ=N explores N times as many cases, at random (derandomized otherwise)
EXPLORE = int(os.environ.get("SPRINGLEG_FUZZ", "0") or 0)
settings.register_profile(
    "contract",
    derandomize=not EXPLORE,
    deadline=None,
    database=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much],
)
CONTRACT = settings.get_profile("contract")

# generated cases per fuzz class (the suite's report quotes these)
CASES = {
    "config_simulate": 400,
    "config_fixed_point": 80,
    "argv_simulate": 200,
    "argv_fixed_point": 60,
    "api_types": 300,
    "numpy_scalars": 40,
    "extreme_values": 150,
}
if EXPLORE:
    CASES = {k: n * EXPLORE for k, n in CASES.items()}

MAX_ERROR_LINE = 400  # characters: one readable line, never an echo of a huge value

CONSERVATIVE = {
    "model": {"type": "conservative", "mass": 80.0, "gravity": 9.81},
    "leg": {"touchdown_angle_deg": 22.0, "stiffness": 20000.0, "rest_length": 1.0},
    "initial": {"section": "apex", "height": 1.0, "speed": 5.0},
}
CONSERVATIVE_TOUCHDOWN = {
    "model": {"type": "conservative", "mass": 80.0},
    "leg": {"touchdown_angle_deg": 22.0, "stiffness": 20000.0, "rest_length": 1.0},
    "initial": {"section": "touchdown", "vertical_speed": -0.5, "speed": 5.0},
}
CLOCK = {
    "model": {
        "type": "clock-driven",
        "mass": 2.69,
        "gravity": 9.8,
        "damping": 10.0,
        "sweep_rate": 4.19,
    },
    "leg": {"touchdown_angle_deg": 20.0, "stiffness": 4200.0, "radius": 0.0675},
    "initial": {"section": "apex", "height": 0.14, "speed": 0.5},
}


# ------------------------------------------------------------------ TOML text
class Raw(str):
    """TOML text inserted as it is (deeply nested arrays)."""


def toml_value(x) -> str:
    if isinstance(x, Raw):
        return str(x)
    if isinstance(x, bool):
        return "true" if x else "false"
    if isinstance(x, int):
        return str(x)
    if isinstance(x, float):
        if math.isnan(x):
            return "nan"
        if math.isinf(x):
            return "inf" if x > 0 else "-inf"
        return repr(x)
    if isinstance(x, str):
        return json.dumps(x)
    if isinstance(x, list):
        return "[" + ", ".join(toml_value(e) for e in x) + "]"
    if isinstance(x, dict):
        return "{" + ", ".join(f"{json.dumps(k)} = {toml_value(e)}" for k, e in x.items()) + "}"
    raise TypeError(x)


def toml_text(doc: dict) -> str:
    lines = []
    for table, keys in doc.items():
        lines.append(f"[{json.dumps(table) if not table.isidentifier() else table}]")
        for key, value in keys.items():
            lines.append(f"{json.dumps(key)} = {toml_value(value)}")
    return "\n".join(lines) + "\n"


# ------------------------------------------------------------------ strategies
KEYS = [(t, k) for t, keys in SCHEMA.items() for k in keys]

wrong_type = st.one_of(
    st.text(max_size=12),
    st.booleans(),
    st.lists(st.integers(-5, 5), max_size=3),
    st.dictionaries(st.sampled_from(["a", "b"]), st.integers(0, 3), max_size=2),
)
out_of_range = st.one_of(
    st.sampled_from([0, -1, -0.0, 0.0, -1e-9, 90.0, 91.0, 180.0, 360.0, -90.0, 1e-12]),
    st.floats(-1e3, 1e3, allow_nan=False),
    st.integers(-10, 10),
)
non_finite = st.sampled_from([math.inf, -math.inf, math.nan])
huge = st.sampled_from(
    [1e308, -1e308, 1e300, 1e200, 1e150, 5e-324, 1e-300, 10**30, 10**400, -(10**30), 2**63]
)
nested = st.integers(1, 3000).map(lambda d: Raw("[" * d + "]" * d))
long_text = st.integers(100, 100_000).map(lambda n: "x" * n)


@st.composite
def mutated_config(draw):
    """A valid config, then up to three mutations of one class each (or none)."""
    base = draw(st.sampled_from([CONSERVATIVE, CLOCK, CONSERVATIVE_TOUCHDOWN]))
    doc = {t: dict(keys) for t, keys in base.items()}
    if draw(st.booleans()):
        doc["run"] = {"strides": draw(st.integers(1, 4))}
    for _ in range(draw(st.integers(0, 3))):
        kind = draw(
            st.sampled_from(
                [
                    "wrong_type",
                    "out_of_range",
                    "non_finite",
                    "huge",
                    "unknown_key",
                    "unknown_table",
                    "nested",
                    "long_value",
                    "missing",
                    "solver",
                ]
            )
        )
        table, key = draw(st.sampled_from(KEYS))
        doc.setdefault(table, {})
        if kind == "wrong_type":
            doc[table][key] = draw(wrong_type)
        elif kind == "out_of_range":
            doc[table][key] = draw(out_of_range)
        elif kind == "non_finite":
            doc[table][key] = draw(non_finite)
        elif kind == "huge":
            doc[table][key] = draw(huge)
        elif kind == "unknown_key":
            doc[table][
                draw(st.one_of(st.from_regex(r"[a-z_]{1,12}", fullmatch=True), long_text))
            ] = 1
        elif kind == "unknown_table":
            doc[draw(st.from_regex(r"[a-z]{1,10}", fullmatch=True))] = {"a": 1}
        elif kind == "nested":
            doc[table][key] = draw(nested)
        elif kind == "long_value":
            doc[table][key] = draw(long_text)
        elif kind == "missing":
            t = draw(st.sampled_from(sorted(doc)))
            if doc[t]:
                doc[t].pop(draw(st.sampled_from(sorted(doc[t]))))
        else:  # a [solver] table, valid or not
            doc["solver"] = {
                k: draw(st.one_of(st.sampled_from([1e-8, 1e-3, 1e-16, 0.5, 2]), huge, non_finite))
                for k in draw(st.lists(st.sampled_from(sorted(SCHEMA["solver"])), max_size=3))
            }
    return toml_text({t: keys for t, keys in doc.items() if keys or t not in SCHEMA})


# ------------------------------------------------------------------ the contract
def run(argv) -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            code = main([str(a) for a in argv])
    leaked = [w for w in caught if issubclass(w.category, RuntimeWarning)]
    assert not leaked, f"RuntimeWarning leaked: {leaked[0].message} ({leaked[0].filename})"
    return code, out.getvalue(), err.getvalue()


def numbers_finite(obj, where="result") -> None:
    """No NaN, inf or null among the JSON's values."""
    if obj is None:
        raise AssertionError(f"null at {where}")
    if isinstance(obj, float):
        assert math.isfinite(obj), f"{obj} at {where}"
    elif isinstance(obj, dict):
        for k, v in obj.items():
            numbers_finite(v, f"{where}.{k}")
    elif isinstance(obj, list):
        for i, v in enumerate(obj):
            numbers_finite(v, f"{where}[{i}]")


def check_contract(code: int, out: str, err: str, json_out: bool) -> None:
    assert code in (0, 1, 2), code
    with contextlib.suppress(InvalidArgument):  # outside a hypothesis test
        event(f"exit {code}")
    assert "Traceback" not in err and "Traceback" not in out
    if code == 2:
        assert err.endswith("\n") and err.count("\n") == 1, err
        assert err.startswith("springleg: error: "), err
        assert len(err) <= MAX_ERROR_LINE, f"{len(err)} characters: {err[:200]}"
        body = err[len("springleg: error: ") :]
        assert not body.startswith(("springleg", "error:")), err
        assert not re.search(r"(\[\w+\]) \1", err), f"doubled prefix: {err}"
        assert out.strip() == ""  # a transient progress bar may leave a newline
    elif code == 0 and json_out:
        numbers_finite(json.loads(out))


@pytest.fixture(scope="module")
def folder(tmp_path_factory):
    return tmp_path_factory.mktemp("contract")


def write(folder, text: str):
    path = folder / "fuzz.toml"
    path.write_text(text, encoding="utf-8")
    return path


# ------------------------------------------------------------------ fuzz classes
@settings(CONTRACT, max_examples=CASES["config_simulate"])
@given(text=mutated_config(), strides=st.integers(1, 4))
def test_fuzz_configs_simulate(folder, text, strides):
    note(text[:2000])
    code, out, err = run(["simulate", write(folder, text), "--json", "--strides", strides])
    check_contract(code, out, err, json_out=True)


@settings(CONTRACT, max_examples=CASES["config_fixed_point"])
@given(text=mutated_config())
def test_fuzz_configs_fixed_point(folder, text):
    note(text[:2000])
    code, out, err = run(["fixed-point", write(folder, text), "--json", "--jacobian", "fd"])
    check_contract(code, out, err, json_out=True)
    if code == 1:
        assert json.loads(out)["converged"] is False


arg_text = st.one_of(
    st.sampled_from(["0", "-1", "1e6", "1.5", "", " ", "nan", "inf", "10000000000", "5"]),
    st.text(max_size=8),
    st.integers(-5, 10**12).map(str),
    long_text,
)


@st.composite
def simulate_argv(draw, folder_path):
    config = draw(
        st.sampled_from(
            [
                str(folder_path / "valid.toml"),
                str(folder_path / "missing.toml"),
                str(folder_path),
                draw(long_text),
            ]
        )
    )
    argv = ["simulate", config]
    for option in draw(st.lists(st.sampled_from(["--strides", "--json", "--bogus", "-x"]))):
        argv.append(option)
        if option in ("--strides", "--bogus"):
            argv.append(draw(arg_text))
    return argv


@pytest.fixture(scope="module")
def valid_folder(tmp_path_factory):
    path = tmp_path_factory.mktemp("argv")
    (path / "valid.toml").write_text(toml_text(CONSERVATIVE) + "[run]\nstrides = 3\n")
    return path


@settings(CONTRACT, max_examples=CASES["argv_simulate"])
@given(data=st.data())
def test_fuzz_command_lines_simulate(valid_folder, data):
    argv = data.draw(simulate_argv(valid_folder))
    for i, arg in enumerate(argv[:-1]):
        try:
            n = int(argv[i + 1])
        except ValueError:
            continue
        if arg == "--strides" and 200 < n <= limits.MAX_STRIDES:
            # a valid large count is a long run, not a contract case: keep the suite fast
            argv[i + 1] = "3"
    code, out, err = run(argv)
    check_contract(code, out, err, json_out="--json" in argv)


@settings(CONTRACT, max_examples=CASES["argv_fixed_point"])
@given(
    section=st.one_of(st.sampled_from(["apex", "touchdown"]), st.text(max_size=6)),
    jacobian=st.one_of(st.sampled_from(["exact", "fd", "bogus"]), st.text(max_size=6)),
    extra=st.lists(st.sampled_from(["--json", "--mesh", "--strides", "--section"]), max_size=2),
)
def test_fuzz_command_lines_fixed_point(valid_folder, section, jacobian, extra):
    argv = ["fixed-point", valid_folder / "valid.toml", "--section", section, "--jacobian"]
    argv += [jacobian, *extra]
    code, out, err = run(argv)
    check_contract(code, out, err, json_out="--json" in argv)


def human():
    cfg = sl.parse_config(toml_text(CONSERVATIVE))
    return cfg.model, cfg.initial


wrong = st.one_of(
    st.none(),
    st.text(max_size=6),
    st.booleans(),
    st.integers(-3, 3),
    st.floats(allow_nan=True, allow_infinity=True),
    st.tuples(st.floats(0, 2), st.floats(0, 6)),
    st.lists(st.floats(0, 2), max_size=4),
    st.just(object()),
    st.just(np.zeros((2, 2))),
    st.dictionaries(st.text(max_size=3), st.integers(), max_size=2),
)


@settings(CONTRACT, max_examples=CASES["api_types"])
@given(
    target=st.sampled_from(
        [
            "simulate",
            "find_fixed_point",
            "find_fixed_points",
            "continue_branch",
            "stability_map",
            "ReturnMap",
        ]
    ),
    slot=st.integers(0, 3),
    value=wrong,
)
def test_fuzz_api_types(target, slot, value):
    """A wrong argument in any slot: a result, or SpringlegError; never another exception."""
    model, initial = human()
    guess = (1.0, 5.0)
    args = {
        "simulate": [model, initial, 2, None],
        "find_fixed_point": [model, guess, "fd", None],
        "find_fixed_points": [model, [(0.95, 1.2)], 5, None],  # on the guess's energy
        "continue_branch": [model, guess, "stiffness", 3],
        "stability_map": [model, guess, Axis("stiffness", 1e4, 2e4, 2), None],
        "ReturnMap": [model, "apex", None, None],
    }[target]
    args[slot] = value
    note(f"{target} slot {slot} = {value!r}")
    try:
        if target == "simulate":
            sl.simulate(args[0], args[1], args[2], settings=args[3])
        elif target == "find_fixed_point":
            find_fixed_point(args[0], args[1], jacobian=args[2], settings=args[3], max_iter=3)
        elif target == "find_fixed_points":
            energy = 0.5 * 80.0 * 5.0**2 + 80.0 * 9.81 * 1.0
            find_fixed_points(
                args[0], args[1], mesh=args[2], settings=args[3], jacobian="fd", energy=energy
            )
        elif target == "continue_branch":
            continue_branch(args[0], args[1], args[2], 2e4, 2.1e4, max_points=args[3])
        elif target == "stability_map":
            y = args[3] if args[3] is not None else Axis("touchdown_angle_deg", 20, 22, 2)
            stability_map(args[0], args[1], args[2], y, mesh=3, executor="serial")
        else:
            rm = ReturnMap(
                args[0],
                section=args[1],
                energy=args[2],
                **({"settings": args[3]} if args[3] is not None else {}),
            )
            rm(np.array([1.0]) if rm.dim == 1 else np.array([1.0, 5.0]))
    except sl.SpringlegError as exc:
        assert "\n" not in str(exc) and len(str(exc)) < MAX_ERROR_LINE


@settings(CONTRACT, max_examples=CASES["numpy_scalars"])
@given(
    kind=st.sampled_from([np.float16, np.float32, np.float64, np.int32, np.int64]),
    field=st.sampled_from(["mass", "stiffness", "height", "speed", "strides", "rtol"]),
)
def test_fuzz_numpy_scalars(kind, field):
    """A numpy scalar of any width is accepted wherever a Python number is, with the same
    result as that number as a Python float or int."""
    values = {"mass": 80, "stiffness": 20000, "height": 1, "speed": 5, "strides": 3, "rtol": 1e-9}
    if field == "rtol" and kind in (np.int32, np.int64, np.float16):
        return  # no whole-number rtol; 1e-9 underflows float16
    given_value = kind(values[field])
    if field == "strides" and not np.issubdtype(kind, np.integer):
        with pytest.raises(sl.SpringlegError, match="whole number"):
            sl.simulate(*human(), given_value)
        return
    plain = int(given_value) if field == "strides" else float(given_value)

    def run_with(x):
        p = dict(values, **{field: x})
        leg = sl.LegParameters(
            touchdown_angle=math.radians(22), stiffness=p["stiffness"], rest_length=1.0
        )
        model = sl.ConservativeSLIP(mass=p["mass"], gravity=9.81, leg=leg)
        res = sl.simulate(
            model,
            sl.InitialState(height=p["height"], speed=p["speed"]),
            p["strides"],
            settings=sl.SolverSettings(rtol=p["rtol"]),
        )
        return res.strides.records

    np.testing.assert_array_equal(run_with(given_value), run_with(plain))


@settings(CONTRACT, max_examples=CASES["extreme_values"])
@given(
    field=st.sampled_from(
        ["mass", "gravity", "stiffness", "height", "speed", "rest_length", "vertical_speed"]
    ),
    value=st.one_of(huge.filter(lambda x: x > 0), st.floats(1e-300, 1e300)),
    base=st.sampled_from([CONSERVATIVE, CLOCK, CONSERVATIVE_TOUCHDOWN]),
)
def test_fuzz_extreme_values(field, value, base):
    """Valid but extreme magnitudes: a named outcome; every recorded number finite."""
    doc = {t: dict(keys) for t, keys in base.items()}
    table = {"mass": "model", "gravity": "model"}
    if field == "vertical_speed":
        if "vertical_speed" not in doc["initial"]:
            return
        value = -value  # descending
    table.update(height="initial", speed="initial", vertical_speed="initial")
    doc[table.get(field, "leg")][field] = value
    try:
        cfg = sl.parse_config(toml_text(doc))
    except sl.SpringlegError:
        return
    with warnings.catch_warnings():
        warnings.simplefilter("error", RuntimeWarning)
        res = sl.simulate(cfg.model, cfg.initial, 3, settings=cfg.settings)
    assert isinstance(res.outcome, sl.Outcome)
    assert np.all(np.isfinite(res.strides.records))
    final = dataclasses.asdict(res.final)
    assert all(math.isfinite(v) for v in final.values() if isinstance(v, float)), final


# ------------------------------------------------------------------ case by case
def config_text(base: dict, **tables) -> str:
    doc = {t: dict(keys) for t, keys in base.items()}
    for table, keys in tables.items():
        doc.setdefault(table, {}).update(keys)
    return toml_text(doc)


PRBM_LEG = {
    "touchdown_angle_deg": 20.0,
    "radius": 0.0675,
    "rest_length_law": "c-leg-toe",
    "stiffness_law": "prbm",
    "youngs_modulus": 2.0e9,
    "width": 0.02,
    "thickness": 0.005,
    "deflection_point": 0.07,
}


@pytest.mark.parametrize(
    ("leg", "named"),
    [
        ({"youngs_modulus": 5e-324}, "youngs_modulus 5e-324"),
        ({"thickness": 1e-110}, "thickness 1e-110"),
        ({"width": 1e-320}, "width 1e-320"),
        ({"youngs_modulus": 1e308, "width": 1e300}, "youngs_modulus 1e+308"),
    ],
)
def test_beam_that_underflows_the_stiffness_is_refused(folder, leg, named):
    """Each value is valid alone; together they overflow or underflow E I (a
    ZeroDivisionError in the settings once): refused where E I is formed, naming the inputs."""
    clock = {t: dict(k) for t, k in CLOCK.items()}
    clock["leg"] = dict(PRBM_LEG, **leg)
    path = write(folder, toml_text(clock))
    code, out, err = run(["simulate", path])
    check_contract(code, out, err, json_out=False)
    assert code == 2 and "[leg]" in err and named in err and "not a finite number > 0" in err
    cfg = dict(PRBM_LEG, **leg)
    angle = math.radians(cfg.pop("touchdown_angle_deg"))
    with pytest.raises(sl.SpringlegError, match="not a finite number > 0"):
        sl.LegParameters(touchdown_angle=angle, **cfg)


def test_natural_period_that_underflows_is_refused():
    leg = sl.LegParameters(touchdown_angle=0.3, stiffness=1e300, rest_length=1.0)
    with pytest.raises(sl.SpringlegError, match=r"natural period .* mass 1e-300"):
        sl.ConservativeSLIP(mass=1e-300, leg=leg)


def test_stride_limits_are_checked_before_allocation(folder):
    model, initial = human()
    over = limits.MAX_STRIDES + 1
    # asking for 10^12 strides would need 256 TB of records: refused, not a MemoryError
    for n in (over, 10**12):
        with pytest.raises(sl.SpringlegError, match=f"limit {limits.MAX_STRIDES:,}"):
            sl.simulate(model, initial, n)
    with pytest.raises(sl.SpringlegError, match=f"dense output.*{limits.MAX_DENSE_STRIDES:,}"):
        sl.simulate(model, initial, limits.MAX_DENSE_STRIDES + 1, dense=True)
    path = write(folder, config_text(CONSERVATIVE))
    code, out, err = run(["simulate", path, "--strides", 10**10])
    check_contract(code, out, err, json_out=False)
    assert code == 2 and f"{limits.MAX_STRIDES:,}" in err and "--strides" in err
    path = write(folder, config_text(CONSERVATIVE, run={"strides": 10**10}))
    code, out, err = run(["simulate", path])
    assert code == 2 and "[run] strides" in err and f"{limits.MAX_STRIDES:,}" in err


def test_deeply_nested_toml_is_one_line(folder):
    path = write(folder, config_text(CONSERVATIVE) + "[run]\nx = " + "[" * 5000 + "]" * 5000)
    code, out, err = run(["simulate", path])
    check_contract(code, out, err, json_out=False)
    assert code == 2 and "nested too deeply" in err


def test_elastica_load_limit_checked_up_front_and_documented():
    from springleg import cli
    from springleg.legs.elastica import MAX_LOAD_INDEX

    code, out, err = run(["elastica", "--curvature", "1", "--load-index", "1e6"])
    check_contract(code, out, err, json_out=False)
    assert code == 2 and f"limit {MAX_LOAD_INDEX:g}" in err
    help_text = cli.build_parser()._subparsers._group_actions[0].choices["elastica"].format_help()
    assert f"at most {MAX_LOAD_INDEX:g}" in help_text


@pytest.mark.parametrize(
    ("argv", "limit"),
    [
        (["prbm", "--table", "0:1:1000000000000"], limits.MAX_TABLE_POINTS),
        (["fixed-points", "CFG", "--mesh", "10000000"], limits.MAX_MESH_POINTS),
        (
            [
                "continue",
                "CFG",
                "--param",
                "stiffness",
                "--from",
                "1e4",
                "--to",
                "2e4",
                "--max-points",
                "1000000",
            ],
            limits.MAX_BRANCH_POINTS,
        ),
        (
            [
                "stability-map",
                "CFG",
                "--x",
                "stiffness=1e4:2e4:1000000000000",
                "--y",
                "touchdown_angle_deg=20:30:3",
                "--out",
                "OUT",
            ],
            limits.MAX_AXIS_POINTS,
        ),
        (
            [
                "stability-map",
                "CFG",
                "--x",
                "stiffness=1e4:2e4:5000",
                "--y",
                "touchdown_angle_deg=20:30:5000",
                "--out",
                "OUT",
            ],
            limits.MAX_GRID_POINTS,
        ),
    ],
)
def test_grid_and_table_limits(folder, argv, limit):
    path = write(folder, config_text(CONSERVATIVE))
    argv = [str(path) if a == "CFG" else str(folder / "map") if a == "OUT" else a for a in argv]
    code, out, err = run(argv)
    check_contract(code, out, err, json_out=False)
    assert code == 2 and f"{limit:,}" in err


def test_mesh_limit_in_the_api_counts_every_point():
    model, _ = human()
    with pytest.raises(sl.SpringlegError, match=r"mesh\*\*2 .* limit 1,000,000"):
        find_fixed_points(model, [(0.95, 1.2), (4.0, 6.0)], mesh=1001)
    with pytest.raises(sl.SpringlegError, match="max_points must be a whole number >= 1"):
        continue_branch(model, (1.0, 5.0), "stiffness", 2e4, 2.1e4, max_points=0)


def test_chunked_run_is_the_run_in_one_call(monkeypatch):
    """The kernel runs in chunks of strides so that Ctrl-C lands between them; each chunk
    goes on from the state and step size where the last ended, so the records, the final
    state and the dense samples (joined at the apexes) are bitwise those of one call: the
    agreement is exact, not to a tolerance."""
    for path, n in (("examples/edubot-tripod.toml", 40), ("examples/human.toml", 200)):
        cfg = sl.load_config(ROOT / path)
        monkeypatch.setattr(engine_simulate, "_FIRST_CHUNK", 10**6)
        one = sl.simulate(cfg.model, cfg.initial, n, settings=cfg.settings, dense=True)
        monkeypatch.setattr(engine_simulate, "_FIRST_CHUNK", 7)
        monkeypatch.setattr(engine_simulate, "_CHUNK_SECONDS", 0.0)  # chunks stay at 7
        chunked = sl.simulate(cfg.model, cfg.initial, n, settings=cfg.settings, dense=True)
        assert one.outcome is chunked.outcome is sl.Outcome.STRIDE_LIMIT
        np.testing.assert_array_equal(one.strides.records, chunked.strides.records)
        assert one.final == chunked.final
        for name in ("t", "x", "y", "vx", "vy", "phase", "foot_x"):
            np.testing.assert_array_equal(
                getattr(one.samples, name), getattr(chunked.samples, name)
            )
        s = chunked.strides
        # the columns run on across the joins: each stride starts where the last ended
        np.testing.assert_array_equal(s["start_time"][1:], s["apex_time"][:-1])
        assert np.all(np.diff(chunked.samples.t) >= 0)  # in time order across the joins


def test_keyboard_interrupt_lands_between_chunks(monkeypatch):
    """Ctrl-C during a long compiled run stops it after the current chunk."""
    import _thread
    import threading

    cfg = sl.load_config(ROOT / "examples/human.toml")
    sl.simulate(cfg.model, cfg.initial, 2)  # compiled before the clock starts
    kernel = engine_simulate.run_strides
    ran = []

    def run_chunk(*args):
        out = kernel(*args)
        ran.append(out[1])
        return out

    monkeypatch.setattr(engine_simulate, "run_strides", run_chunk)
    timer = threading.Timer(0.3, _thread.interrupt_main)
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            sl.simulate(cfg.model, cfg.initial, limits.MAX_STRIDES)
    finally:
        timer.cancel()
    assert ran and sum(ran) < limits.MAX_STRIDES


def test_solver_table_reaches_every_analysis(folder):
    """A [solver] on which no stance can end (max_stance_time far below a stance) must not
    give a gait anywhere: simulate ends no_liftoff, and the analyses find nothing."""
    text = config_text(CONSERVATIVE, solver={"max_stance_time": 1e-4})
    path = write(folder, text)
    cfg = sl.parse_config(text)
    assert sl.simulate(cfg.model, cfg.initial, 3, settings=cfg.settings).outcome is (
        sl.Outcome.NO_LIFTOFF
    )
    # the analyses' defaults, with the config's keys taking the config's values
    combined = cfg.analysis_settings()
    assert combined.max_stance_time == 1e-4 and combined.rtol == 1e-12 and combined.atol == 1e-14
    code, out, err = run(["fixed-point", path, "--json"])
    assert code == 1 and json.loads(out)["converged"] is False
    code, out, err = run(["fixed-points", path, "--json", "--mesh", "8"])
    assert code == 0 and json.loads(out)["fixed_points"] == []
    code, out, err = run(
        ["continue", path, "--param", "stiffness", "--from", "2e4", "--to", "2.1e4", "--json"]
    )
    assert code == 1 and json.loads(out)["points"] == 0
    # and the same config without the [solver] table has the gait
    code, out, err = run(["fixed-point", write(folder, config_text(CONSERVATIVE)), "--json"])
    assert code == 0 and json.loads(out)["converged"] is True


def test_solver_table_reaches_the_stability_map(folder):
    text = config_text(CONSERVATIVE, solver={"max_stance_time": 1e-4})
    cfg = sl.parse_config(text)
    ds = stability_map(
        cfg.model,
        (1.0, 5.0),
        Axis("stiffness", 1.9e4, 2.1e4, 2),
        Axis("touchdown_angle_deg", 21, 23, 2),
        mesh=5,
        executor="serial",
        settings=cfg.analysis_settings(),
    )
    assert int(ds["fixed_points"].sum()) == 0
    fell = list(ds["class"].attrs["flag_meanings"].split()).index("fell")
    assert np.all(ds["class"].values == fell)


def test_two_axes_setting_the_energy_level_are_refused():
    model, _ = human()
    with pytest.raises(sl.SpringlegError, match="both set the energy level"):
        stability_map(
            model,
            (1.0, 5.0),
            Axis("energy", 1500, 2000, 2),
            Axis("level_speed", 4, 5, 2),
            executor="serial",
        )
    with pytest.raises(sl.SpringlegError, match="both set the energy level"):
        stability_map(
            model,
            (1.0, 5.0),
            Axis("level_speed", 4, 5, 2),
            Axis("stiffness", 1e4, 2e4, 2),
            energy=1800.0,
            executor="serial",
        )


def test_unknown_jacobian_is_refused():
    model, _ = human()
    for call in (
        lambda: find_fixed_point(model, (1.0, 5.0), jacobian="bogus"),
        lambda: find_fixed_points(model, [(0.95, 1.2)], energy=1784.8, jacobian="bogus"),
    ):
        with pytest.raises(sl.SpringlegError, match="jacobian must be one of 'exact', 'fd'"):
            call()


@pytest.mark.parametrize(
    ("config", "strides"),
    [
        (config_text(CONSERVATIVE, model={"gravity": 1e-300}), 1),  # the second apex: inf
        (config_text(CONSERVATIVE, initial={"height": 1e308}), 0),  # the first fall: inf
        (config_text(CONSERVATIVE, model={"gravity": 5e-324}), 0),
    ],
)
def test_non_finite_values_end_the_run_with_a_named_outcome(folder, config, strides):
    cfg = sl.parse_config(config)
    res = sl.simulate(cfg.model, cfg.initial, 5, settings=cfg.settings)
    assert res.outcome is sl.Outcome.NON_FINITE and res.n_strides == strides
    assert np.all(np.isfinite(res.strides.records))
    assert all(math.isfinite(getattr(res.final, k)) for k in ("t", "x", "y", "vx", "vy"))
    code, out, err = run(["simulate", write(folder, config), "--json"])
    assert code == 0
    doc = json.loads(out)
    numbers_finite(doc)
    assert doc["outcome"] == "non_finite" and doc["strides_completed"] == strides


@pytest.mark.parametrize(
    ("call", "match"),
    [
        (lambda m, i: sl.simulate(m, (1.0, 5.0), 3), "initial must be a springleg.InitialState"),
        (lambda m, i: sl.simulate(None, i, 3), "model must be a ConservativeSLIP or"),
        (lambda m, i: sl.simulate(m, i, 3, settings="fast"), "settings must be a"),
        (lambda m, i: find_fixed_point(m, (1.0, 5.0, 0.0)), r"guess must be 2 numbers .*got 3"),
        (lambda m, i: find_fixed_point(None, (1.0, 5.0)), "model must be"),
        (lambda m, i: find_fixed_point(m, (1.0, 5.0), settings="x"), "settings must be"),
        (lambda m, i: find_fixed_points(None, [(1, 2)]), "model must be"),
        (lambda m, i: continue_branch(m, (1.0,), "stiffness", 1, 2), "guess must be 2"),
        (lambda m, i: continue_branch(m, (1.0, 5.0), 7, 1, 2), "name must be"),
        (
            lambda m, i: stability_map(
                m, "guess", Axis("stiffness", 1, 2, 2), Axis("mass", 1, 2, 2)
            ),
            "guess must be 2",
        ),
        (
            lambda m, i: stability_map(m, (1, 5), "stiffness=1:2:2", Axis("mass", 1, 2, 2)),
            "x must be a springleg.sweeps.grid.Axis",
        ),
        (lambda m, i: ReturnMap(None), "model must be"),
        (lambda m, i: ReturnMap(m, settings="x"), "settings must be"),
        (lambda m, i: ReturnMap(m)(np.array([1.0, 5.0, 3.0])), "2 coordinate"),
        (lambda m, i: sl.load_config(None), "config path must be"),
    ],
)
def test_api_wrong_types_raise_springleg_error_with_the_fix(call, match):
    model, initial = human()
    with pytest.raises(sl.SpringlegError, match=match):
        call(model, initial)


def test_numpy_scalars_in_fixed_point_search():
    model, _ = human()
    a = find_fixed_point(model, (np.float32(1.0), np.int64(5)), tol=np.float32(1e-8))
    b = find_fixed_point(model, (1.0, 5.0), tol=float(np.float32(1e-8)))
    assert a.converged and a.state == b.state
    ax = Axis("stiffness", np.float32(1e4), np.int64(20000), np.int64(2))
    assert ax.values.tolist() == [1e4, 2e4]


def test_messages_have_one_prefix_and_bounded_echo(folder):
    cases = [
        config_text(CLOCK, model={"sweep_rate": 1.0}).replace('"sweep_rate" = 1.0\n', ""),
        config_text(CONSERVATIVE, model={"x" * 100_000: 1}),
        config_text(CONSERVATIVE, model={"type": "y" * 100_000}),
        config_text(CONSERVATIVE, leg={"stiffness": "k" * 100_000}),
    ]
    for text in cases:
        code, out, err = run(["simulate", write(folder, text)])
        check_contract(code, out, err, json_out=False)
        assert code == 2 and len(err) < 300, err
    code, out, err = run(["simulate", "z" * 5000])
    check_contract(code, out, err, json_out=False)


def test_exit_codes_documented_and_kept(folder):
    from springleg.cli import build_parser

    text = build_parser().format_help()
    for line in ("0    a result", "1    no periodic gait found", "2    bad input", "130"):
        assert line in text
    readme = (ROOT / "README.md").read_text()
    assert "## Exit codes" in readme and "## Limits" in readme
    for value in (limits.MAX_STRIDES, limits.MAX_DENSE_STRIDES, limits.MAX_GRID_POINTS):
        assert f"{value:,}" in readme
    good = write(folder, config_text(CONSERVATIVE))
    assert run(["simulate", good, "--strides", "2"])[0] == 0
    assert run(["fixed-point", good])[0] == 0
    no_gait = config_text(CONSERVATIVE, solver={"max_stance_time": 1e-4})
    assert run(["fixed-point", write(folder, no_gait)])[0] == 1
    assert run(["simulate", folder / "none.toml"])[0] == 2
