"""The command line as a person uses it: --set, warnings for keys that do nothing, help that
names defaults and units, progress with the time left, plurals and an 80-column table."""

from __future__ import annotations

import argparse
import io
import json
import os
import re
import subprocess
import sys

import numpy as np
import pytest
from rich.console import Console

import springleg as sl
from conftest import EXAMPLES
from springleg.analysis.parameters import PARAMETERS
from springleg.cli import TABLE_ROWS, TABLE_WIDTH, ProgressBars, build_parser, main, stride_table
from springleg.io.config import NO_EFFECT, load_config, parse_config

TRIPOD = EXAMPLES / "edubot-tripod.toml"
ROLLING = EXAMPLES / "edubot-rolling.toml"
ELASTICA = EXAMPLES / "edubot-elastica.toml"
CONSERVATIVE_CLEG = """
[model]
type = "conservative"
mass = 2.69
gravity = 9.8
[leg]
touchdown_angle_deg = 20.0
stiffness = 1400.0
radius = 0.0675
rest_length_law = "c-leg"
foot_motion = "slide"
[initial]
section = "apex"
height = 0.2
speed = 0.5
"""


def _run(capsys, *argv):
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return code, out, err


def _warned(cfg) -> set[tuple[str, str]]:
    """(section, key) of each no-effect warning of a config."""
    found = set()
    for note in cfg.warnings:
        m = re.search(r"\[(\w+)\] (\w+)(?: \(from --set\))? has no effect: ", note)
        assert m, note
        found.add((m.group(1), m.group(2)))
    return found


# ---------------------------------------------------------------- --set
def test_set_gives_what_the_file_would(capsys, tmp_path):
    edited = tmp_path / "stiffer.toml"
    edited.write_text(TRIPOD.read_text().replace("stiffness = 4200.0", "stiffness = 5000.0"))
    code, by_set, _ = _run(
        capsys, "simulate", TRIPOD, "--strides", 5, "--json", "--set", "leg.stiffness=5000"
    )
    assert code == 0
    code, by_file, _ = _run(capsys, "simulate", edited, "--strides", 5, "--json")
    assert code == 0
    a, b = json.loads(by_set), json.loads(by_file)
    assert a["strides"] == b["strides"]
    # and it changed the gait: 4200 N/m runs otherwise
    _, plain, _ = _run(capsys, "simulate", TRIPOD, "--strides", 5, "--json")
    assert json.loads(plain)["strides"] != a["strides"]


def test_set_is_repeatable_and_takes_bare_words():
    cfg = load_config(
        TRIPOD, overrides=["model.damping_mode=velocity", "leg.touchdown_angle_deg=22", "x.y=1"][:2]
    )
    assert cfg.model.damping_mode == "velocity"
    assert cfg.model.leg.touchdown_angle == pytest.approx(np.radians(22.0))
    later = load_config(TRIPOD, overrides=["model.damping=3", "model.damping=4"])
    assert later.model.damping == 4.0  # in order: the last wins


@pytest.mark.parametrize(
    ("item", "expected"),
    [
        ("lge.radius=0.08", "unknown table [lge] (did you mean 'leg'?); tables are model, leg,"),
        ("leg.radiu=0.08", "unknown key 'radiu' in [leg] (did you mean 'radius'?); [leg] keys"),
        ("leg.radius", "must read SECTION.KEY=VALUE"),
        ("radius=0.08", "must read SECTION.KEY=VALUE"),
        ("leg.radius=abc", "[leg] radius (from --set) must be a number, got 'abc'"),
        ("leg.stiffness=[1, 2]", "[leg] stiffness (from --set) must be a number"),
        ("leg.stiffness=-5", "[leg] stiffness must be > 0"),
        ("run.strides=1.5", "[run] strides (from --set) must be a whole number"),
        ('leg.radius="0.08', "VALUE must be a TOML value"),
    ],
)
def test_set_refused_in_one_line_exit_2(capsys, item, expected):
    code, out, err = _run(capsys, "simulate", TRIPOD, "--set", item)
    assert code == 2 and out == "" and err.count("\n") == 1 and expected in err
    assert "Traceback" not in err


def test_set_unknown_key_names_every_valid_one(capsys):
    code, _, err = _run(capsys, "fixed-point", TRIPOD, "--set", "solver.tolerance=1")
    assert code == 2
    listed = err.split("[solver] keys are ")[1].strip().split(", ")
    from springleg.io.config import SCHEMA

    assert listed == list(SCHEMA["solver"])


@pytest.mark.parametrize(
    "argv",
    [
        ["simulate", TRIPOD],
        ["fixed-point", TRIPOD],
        ["fixed-points", TRIPOD],
        ["continue", TRIPOD, "--param", "stiffness", "--from", 1, "--to", 2],
        ["stability-map", TRIPOD, "--x", "stiffness=1:2:2", "--y", "damping=1:2:2", "--out", "o"],
        ["leg-stiffness", TRIPOD, "--out", "o"],
        ["animate", TRIPOD, "--out", "o.gif"],
        ["gait-plots", TRIPOD, "--out", "o"],
        ["crosscheck", TRIPOD, "--out", "o", "--no-sweeps"],
    ],
)
def test_every_config_command_takes_set(capsys, argv, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    code, _, err = _run(capsys, *argv, "--set", "leg.nope=1")
    assert code == 2 and "unknown key 'nope' in [leg]" in err


def test_a_run_folder_is_named_by_its_overrides(capsys, tmp_path):
    out = tmp_path / "run"
    assert _run(capsys, "simulate", TRIPOD, "--strides", 2, "--out", out)[0] == 0
    code, _, err = _run(
        capsys, "simulate", TRIPOD, "--strides", 2, "--out", out, "--set", "leg.stiffness=5000"
    )
    assert code == 2 and "with another overrides" in err
    # the same run again is no different run
    assert _run(capsys, "simulate", TRIPOD, "--strides", 2, "--out", out)[0] == 0


# ---------------------------------------------------------------- keys with no effect
# each rule of io.config.NO_EFFECT, as a config that has it: (file, overrides, warned key)
CASES = [
    (TRIPOD, ["leg.radius=0.0675"], ("leg", "radius")),
    (ROLLING, ["leg.rest_length=0.135"], ("leg", "rest_length")),
    (TRIPOD, ["leg.stiffness_decay=0"], ("leg", "stiffness_decay")),
    (ELASTICA, ["leg.foot_motion=roll"], ("leg", "foot_motion")),
    (TRIPOD, ["leg.foot_motion=slide"], ("leg", "foot_motion")),
    (CONSERVATIVE_CLEG, [], ("leg", "foot_motion")),
    (ELASTICA, ["leg.roll_speed=0"], ("leg", "roll_speed")),
    (ROLLING, ["leg.roll_speed=0"], ("leg", "roll_speed")),
    (TRIPOD, ["model.damping=0", "model.damping_mode=velocity"], ("model", "damping_mode")),
    (ELASTICA, ["model.damping_mode=radial"], ("model", "damping_mode")),
    (TRIPOD, ["model.sweep_rate=0"], ("model", "centripetal")),
    (TRIPOD, ["model.damping=0", "rules.liftoff=zero-force"], ("rules", "liftoff")),
    (TRIPOD, ["solver.fixed_step=1e-4", "solver.atol=1e-9"], ("solver", "atol")),
    (
        TRIPOD,
        ["solver.fixed_step=1e-4", "solver.method=dp5", "solver.rtol=1e-8"],
        ("solver", "rtol"),
    ),
    (TRIPOD, ["solver.fixed_step=1e-4", "solver.max_step=1e-3"], ("solver", "max_step")),
]
# the same keys where they do act: no warning
CONTRASTS = [
    (ROLLING, [], ("leg", "radius")),
    (ROLLING, [], ("leg", "stiffness_decay")),
    (ROLLING, [], ("leg", "foot_motion")),
    (TRIPOD, ["leg.roll_speed=0.1"], ("leg", "roll_speed")),
    (TRIPOD, ["model.damping_mode=velocity"], ("model", "damping_mode")),
    (TRIPOD, [], ("model", "centripetal")),
    (TRIPOD, ["rules.liftoff=zero-force"], ("rules", "liftoff")),
    (TRIPOD, ["solver.atol=1e-9"], ("solver", "atol")),
    (TRIPOD, ["solver.fixed_step=1e-4", "solver.rtol=1e-8"], ("solver", "rtol")),
]


def _config(source, overrides):
    if isinstance(source, str):
        return parse_config(source, "inline.toml", overrides=overrides)
    return load_config(source, overrides=overrides)


@pytest.mark.parametrize(("source", "overrides", "key"), CASES)
def test_a_key_without_effect_is_named(source, overrides, key):
    cfg = _config(source, overrides)
    assert key in _warned(cfg)
    note = next(n for n in cfg.warnings if f"[{key[0]}] {key[1]}" in n)
    from_set = any(item.startswith(f"{key[0]}.{key[1]}=") for item in overrides)
    assert ("(from --set)" in note) == from_set


@pytest.mark.parametrize(("source", "overrides", "key"), CONTRASTS)
def test_a_key_that_acts_is_not_named(source, overrides, key):
    assert key not in _warned(_config(source, overrides))


def test_every_rule_has_a_case():
    fired = set()
    for source, overrides, _ in CASES:
        fired.update(_config(source, overrides).warnings)
    for rule in NO_EFFECT:
        assert any(rule.reason in note for note in fired), (rule.section, rule.key)


def _apexes(source, overrides, strides=6):
    cfg = _config(source, overrides)
    res = sl.simulate(cfg.model, cfg.initial, strides, settings=cfg.settings)
    return res.outcome, res.strides["apex_height"], res.strides["apex_speed"]


@pytest.mark.parametrize(
    ("source", "one", "other", "exact"),
    [
        (TRIPOD, ["leg.radius=0.0675"], ["leg.radius=0.09"], True),
        (
            TRIPOD,
            ["model.damping=0", "model.damping_mode=radial"],
            ["model.damping=0", "model.damping_mode=velocity"],
            True,
        ),
        (
            TRIPOD,
            ["model.sweep_rate=0", "model.centripetal=true"],
            ["model.sweep_rate=0", "model.centripetal=false"],
            True,
        ),
        (
            TRIPOD,
            ["solver.fixed_step=1e-4", "solver.atol=1e-12", "solver.max_step=1e-3"],
            ["solver.fixed_step=1e-4", "solver.atol=1e-6", "solver.max_step=1e-2"],
            True,
        ),
        (
            TRIPOD,
            ["solver.fixed_step=1e-4", "solver.method=dp5", "solver.rtol=1e-10"],
            ["solver.fixed_step=1e-4", "solver.method=dp5", "solver.rtol=1e-4"],
            True,
        ),
        # the two liftoff rules locate different guards: equal to the event tolerance
        (
            TRIPOD,
            ["model.damping=0", "rules.liftoff=rest-length"],
            ["model.damping=0", "rules.liftoff=zero-force"],
            False,
        ),
        (
            EXAMPLES / "human.toml",
            ["rules.liftoff=rest-length"],
            ["rules.liftoff=zero-force"],
            False,
        ),
    ],
)
def test_a_key_named_without_effect_truly_has_none(source, one, other, exact):
    """Two values of the key the warning names give the same run."""
    a, b = _apexes(source, one), _apexes(source, other)
    assert a[0] == b[0] and a[1].size == b[1].size
    if exact:
        np.testing.assert_array_equal(a[1], b[1])
        np.testing.assert_array_equal(a[2], b[2])
    else:
        np.testing.assert_allclose(a[1], b[1], rtol=1e-9)
        np.testing.assert_allclose(a[2], b[2], rtol=1e-9)


def test_and_a_key_that_acts_changes_the_run():
    a = _apexes(TRIPOD, ["rules.liftoff=rest-length"])
    b = _apexes(TRIPOD, ["rules.liftoff=zero-force"])
    assert not np.allclose(a[1], b[1], rtol=1e-6)  # the damper makes the two rules differ


def test_warning_is_one_line_on_stderr_not_an_error(capsys):
    radius = ("--set", "leg.radius=0.08")
    code, out, err = _run(capsys, "simulate", TRIPOD, "--strides", 1, "--json", *radius)
    assert code == 0 and json.loads(out)["strides_completed"] == 1
    assert err.splitlines() == [
        f"springleg: warning: {TRIPOD}: [leg] radius (from --set) has no effect: rest_length "
        "sets the straight leg's length (radius is read by rest_length_law 'c-leg' or "
        "'c-leg-toe' and the beam legs)"
    ]


@pytest.mark.parametrize("example", sorted(EXAMPLES.glob("*.toml")), ids=lambda p: p.name)
def test_the_examples_have_no_key_without_effect(example):
    """A warning on every command of an example would teach users to ignore warnings."""
    if "[anchor]" in example.read_text():  # the anchor command's config
        from springleg.io.anchor import load_anchor_config

        assert load_anchor_config(example).config.warnings == ()
    elif "[axes]" in example.read_text():  # an atlas spec: its base config and legs
        from springleg.io.atlas import read_spec

        assert read_spec(example).warnings == ()
    elif "[objectives]" in example.read_text():  # a design spec: unknown keys are errors
        from springleg.design import load_design_spec

        assert load_design_spec(example).objectives
    else:
        assert load_config(example).warnings == ()


def test_bad_input_stays_one_line_with_a_warned_config(capsys):
    code, _, err = _run(capsys, "fixed-points", TRIPOD, "--set", "leg.radius=0.08", "--box", "x:y")
    assert code == 2 and err.count("\n") == 1 and err.startswith("springleg: error: ")


# ---------------------------------------------------------------- help
def test_python_dash_m_springleg():
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join(p for p in sys.path if p)
    proc = subprocess.run(
        [sys.executable, "-m", "springleg", "--help"],
        capture_output=True,
        text=True,
        env=env,
        timeout=120,
    )
    assert proc.returncode == 0 and proc.stderr == ""
    assert proc.stdout.startswith("usage: springleg")
    for command in ("simulate", "fixed-point", "stability-map", "leg-stiffness", "reproduce"):
        assert command in proc.stdout


def _options(parser=None, prefix=""):
    """(command, option) of every command, the actions of a command's own commands too
    (``atlas query``)."""
    parser = parser or build_parser()
    sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    for command, p in sub.choices.items():
        if any(isinstance(a, argparse._SubParsersAction) for a in p._actions):
            yield from _options(p, f"{prefix}{command} ")
        for action in p._actions:
            if isinstance(action, argparse._HelpAction) or not action.option_strings:
                continue
            yield prefix + command, action


UNIT = re.compile(r"\b(m|m/s|rad/s|deg|N/m|Pa|kg|J)\b|dimensionless|parameter's unit")


def test_every_option_has_help_with_its_default_and_unit():
    options = list(_options())
    assert len(options) > 40
    for command, action in options:
        where = f"{command} {action.option_strings[0]}"
        assert action.help, where
        flag = isinstance(action, (argparse._StoreTrueAction, argparse._StoreFalseAction))
        if not action.required and not flag:
            assert "default" in action.help, where
            d = action.default
            if isinstance(d, (int, float, str)) and not isinstance(d, bool):
                spelt = {str(d)} | ({f"{d:g}", f"{d:,}"} if not isinstance(d, str) else set())
                assert any(re.search(rf"default:? {re.escape(t)}\b", action.help) for t in spelt), (
                    where
                )
        if action.type is float:  # a quantity
            assert UNIT.search(action.help), where


def test_stability_map_help_lists_the_parameters(capsys):
    with pytest.raises(SystemExit):
        main(["stability-map", "--help"])
    out = capsys.readouterr().out
    listed = re.findall(r"^  (\w+) +([^,\n]+)", out.split("parameters (name, unit")[1], re.M)
    names = {name for name, _ in listed}
    assert set(PARAMETERS) | {"touchdown_angle_deg"} <= names
    for name, unit in listed:
        if name in PARAMETERS:
            assert unit.split(" (")[0].strip() == PARAMETERS[name]


# ---------------------------------------------------------------- progress
class Clock:
    def __init__(self):
        self.now = 100.0

    def __call__(self):
        return self.now


def _left(text: str) -> int:
    h, m, sec = re.search(r"(\d+):(\d\d):(\d\d) left", text).groups()
    return 3600 * int(h) + 60 * int(m) + int(sec)


def test_progress_bars_show_percentage_and_time_left():
    clock = Clock()
    bars = ProgressBars(enabled=True, console=Console(file=io.StringIO()), get_time=clock)
    bars("mesh search", 0, 40)
    for done in range(1, 11):
        clock.now += 1.0
        bars("mesh search", done, 40)
    text = bars.text()
    # 10 of 40 at one a second: 25 %, about 30 s left
    assert "mesh search" in text and "25%" in text and "10/40" in text
    assert 29 <= _left(text) <= 31
    clock.now += 10.0
    bars("mesh search", 30, 40)
    text = bars.text()
    # 20 more in 10 s: 10 left at between one and two a second
    assert "75%" in text and 5 <= _left(text) <= 10
    # a new stage completes the one before
    bars("refine candidates", 0, 1)
    text = bars.text()
    assert "100%" in text and "40/40" in text and "refine candidates" in text


def test_progress_of_unknown_length_shows_no_percentage():
    bars = ProgressBars(enabled=True, console=Console(file=io.StringIO()))
    bars.say("figure 4")
    assert "figure 4" in bars.text() and "%" not in bars.text()


def test_progress_off_draws_nothing():
    bars = ProgressBars(enabled=False)
    with bars:
        bars("stage", 1, 2)
    assert "stage" not in bars.text()
    # tests have no terminal: the default is off
    assert ProgressBars().enabled is False


def test_analyses_report_through_the_protocol():
    from springleg.analysis.continuation import continue_branch
    from springleg.analysis.fixedpoints import find_fixed_points

    cfg = load_config(EXAMPLES / "human.toml")
    guess = cfg.initial.apex(cfg.model)
    calls = []
    find_fixed_points(
        cfg.model,
        [(0.9, 1.5), (3.0, 6.0)],
        mesh=30,
        settings=cfg.analysis_settings(),
        progress=lambda *c: calls.append(c),
    )
    mesh = [c for c in calls if c[0] == "mesh search"]
    assert mesh[0] == ("mesh search", 0, 900) and mesh[-1] == ("mesh search", 900, 900)
    assert [d for _, d, _ in mesh] == sorted(d for _, d, _ in mesh)
    assert calls[-1] == ("refine candidates", 1, 1)
    calls.clear()
    continue_branch(
        cfg.model,
        guess,
        "level_speed",
        5.0,
        4.5,
        max_points=50,
        settings=cfg.analysis_settings(),
        progress=lambda *c: calls.append(c),
    )
    done = [d for _, d, _ in calls]
    assert {s for s, _, _ in calls} == {"continuation"} and {t for _, _, t in calls} == {1000}
    assert done == sorted(done) and done[-1] == 1000 and len(done) > 2


def test_elastica_solve_counts_its_iterations():
    from springleg.legs.elastica_cleg import leg_rotation, solve_displaced

    calls = []
    sol = solve_displaced(
        leg_rotation(np.array([0.1])),
        np.array([-0.02]),
        np.array([0.0]),
        progress=lambda *c: calls.append(c),
    )
    assert np.all(np.isfinite(sol.fx))
    total = calls[0][2]
    assert calls[0] == ("elastica contact", 0, total) and calls[-1] == (
        "elastica contact",
        total,
        total,
    )
    done = [d for _, d, _ in calls]
    assert done == sorted(done)


# ---------------------------------------------------------------- table and plurals
def test_one_stride_is_singular(capsys):
    code, out, _ = _run(capsys, "simulate", TRIPOD, "--strides", 1)
    lines = [line.strip() for line in out.splitlines()]
    assert code == 0 and "clock-driven SLIP, 1 stride" in lines and "1 strides" not in out


def test_stride_table_fits_80_columns_with_units():
    cfg = load_config(TRIPOD)
    res = sl.simulate(cfg.model, cfg.initial, 3, settings=cfg.settings)
    con = Console(width=TABLE_WIDTH, record=True, file=io.StringIO())
    con.print(stride_table(res))
    text = con.export_text()
    lines = text.splitlines()
    assert max(len(line) for line in lines) <= 80
    assert "…" not in text
    for unit in ("(m)", "(m/s)", "(J)", "(ms)"):
        assert unit in text
    rows = [line.split() for line in lines if line.split() and line.split()[0].isdigit()]
    assert [int(r[0]) for r in rows] == [1, 2, 3]
    s = res.strides
    for r, i in zip(rows, range(3), strict=True):
        assert float(r[1]) == pytest.approx(s["apex_height"][i], abs=5e-5)
        assert float(r[2]) == pytest.approx(s["apex_speed"][i], abs=5e-5)
        assert float(r[3]) == pytest.approx(s["energy"][i], abs=5e-5)
        assert float(r[4]) == pytest.approx(s["stance_time"][i] * 1e3, abs=0.05)
        assert float(r[5]) == pytest.approx(s["flight_time"][i] * 1e3, abs=0.05)
        assert r[6] == s.row(i)["liftoff_event"]


def test_one_stride_not_shown_is_singular(capsys):
    n = TABLE_ROWS + 1
    code, out, _ = _run(capsys, "simulate", EXAMPLES / "human.toml", "--strides", n)
    assert code == 0 and "(1 stride) not shown" in out


def test_progress_asked_for_writes_plain_lines_to_a_log(capsys):
    # stderr is not a terminal here: --progress writes each tenth of a stage as a line
    argv = ("fixed-points", TRIPOD, "--box", "0.14:0.2,0.3:0.8", "--mesh", 40)
    code, out, err = _run(capsys, *argv, "--progress")
    assert code == 0 and "in the box" in out
    lines = [x for x in err.splitlines() if x and not x.startswith("springleg: warning")]
    # the 40 x 40 mesh in blocks of 400 points
    assert lines[0] == "mesh search: 0% (0/1600)"
    assert all(
        re.fullmatch(r"mesh search: \d+% \(\d+/1600\)(, \d:\d\d:\d\d left)?", x) for x in lines[1:5]
    )
    assert [int(x.split("(")[1].split("/")[0]) for x in lines[1:5]] == [400, 800, 1200, 1600]
    assert lines[-1].startswith("refine candidates: 100% (1/1)")
    # and without it, nothing but the config's warning (no terminal)
    code, _, err = _run(capsys, *argv)
    assert code == 0 and all(x.startswith("springleg: warning") for x in err.splitlines())


def test_simulate_reports_strides_and_its_result_does_not_depend_on_it():
    cfg = load_config(EXAMPLES / "human.toml")
    calls = []
    a = sl.simulate(cfg.model, cfg.initial, 300, progress=lambda *c: calls.append(c))
    b = sl.simulate(cfg.model, cfg.initial, 300)
    assert calls[0] == ("strides", 0, 300) and calls[-1] == ("strides", 300, 300)
    assert len(calls) > 2  # chunks of 64, 128, ... strides
    np.testing.assert_array_equal(a.strides["apex_height"], b.strides["apex_height"])


def test_bars_on_a_terminal_only_and_never_in_json_mode_unless_asked():
    from springleg.cli import _bars

    terminal = Console(file=io.StringIO(), force_terminal=True)
    assert ProgressBars(console=terminal).enabled is True
    assert ProgressBars(console=Console(file=io.StringIO())).enabled is False
    assert _bars(argparse.Namespace(json=True, progress=False)).enabled is False
    assert _bars(argparse.Namespace(json=True, progress=True)).enabled is True
    assert _bars(argparse.Namespace(json=False, progress=True)).enabled is True


# ---------------------------------------------------------------- [run] strides and --strides
def _strides_of(argv) -> tuple[int | None, list[str]]:
    """The strides a command runs (None: it runs no number of them) and its warnings, as the
    command's config is loaded (no work done)."""
    from springleg import cli

    args = build_parser().parse_args([str(a) for a in argv])
    cli._WARNINGS.clear()
    cli._load(args)
    notes = list(cli._WARNINGS)
    cli._WARNINGS.clear()
    return getattr(args, "strides", None) if args.command in cli.STRIDE_DEFAULTS else None, notes


@pytest.mark.parametrize(
    ("command", "default"),
    [("simulate", 50), ("animate", 3), ("gait-plots", 20), ("crosscheck", 3)],
)
def test_run_strides_is_the_default_of_strides(command, default, tmp_path):
    out = ["--out", tmp_path / "x.gif" if command == "animate" else tmp_path]
    # the config gives no [run] strides: the command's own default, no warning
    assert _strides_of([command, TRIPOD, *out]) == (default, [])
    # the config's value, when --strides is not given
    assert _strides_of([command, TRIPOD, *out, "--set", "run.strides=1"]) == (1, [])
    # --strides given: it wins, and the config's key is named as having no effect
    n, notes = _strides_of([command, TRIPOD, *out, "--set", "run.strides=5", "--strides", 2])
    assert n == 2
    assert notes == [f"{TRIPOD}: [run] strides (from --set) has no effect: --strides 2 is given"]


@pytest.mark.parametrize(
    "argv",
    [
        ["fixed-point", TRIPOD],
        ["fixed-points", TRIPOD],
        ["continue", TRIPOD, "--param", "stiffness", "--from", "4000", "--to", "4200"],
        [
            "stability-map",
            TRIPOD,
            "--x",
            "stiffness=4000:4200:2",
            "--y",
            "damping=9:10:2",
            "--out",
            "never",
        ],
        ["identify", EXAMPLES / "tripod-strides.csv", "--config", TRIPOD, "--fit", "stiffness"],
    ],
    ids=lambda argv: argv[0],
)
def test_run_strides_on_a_command_that_runs_no_number_of_strides_is_named(argv):
    _, notes = _strides_of([*argv, "--set", "run.strides=5"])
    assert notes == [
        f"{TRIPOD}: [run] strides (from --set) has no effect: {argv[0]} runs no number of "
        "strides (simulate, animate, gait-plots and crosscheck do)"
    ]
    assert _strides_of(argv)[1] == []


def test_the_run_the_warning_names_is_the_run_made(capsys):
    """simulate --set run.strides=5 --strides 2 runs 2 strides, and says the key did nothing."""
    code, out, err = _run(
        capsys, "simulate", TRIPOD, "--json", "--set", "run.strides=5", "--strides", 2
    )
    assert code == 0 and json.loads(out)["strides_completed"] == 2
    assert err == (
        f"springleg: warning: {TRIPOD}: [run] strides (from --set) has no effect: "
        "--strides 2 is given\n"
    )
    code, out, err = _run(capsys, "simulate", TRIPOD, "--json", "--set", "run.strides=1")
    assert code == 0 and json.loads(out)["strides_completed"] == 1 and err == ""


def test_run_strides_beyond_what_a_dense_run_keeps_is_refused(capsys, tmp_path):
    from springleg.limits import MAX_DENSE_STRIDES

    n = MAX_DENSE_STRIDES + 1
    code, out, err = _run(
        capsys, "gait-plots", TRIPOD, "--out", tmp_path / "g", "--set", f"run.strides={n}"
    )
    assert code == 2 and out == "" and err.count("\n") == 1
    assert f"[run] strides = {n:,} is more than gait-plots runs" in err and "--strides" in err
    assert not (tmp_path / "g").exists()
    code, _, err = _run(
        capsys, "crosscheck", TRIPOD, "--out", tmp_path / "c", "--set", "run.strides=1001"
    )
    assert code == 2 and "[run] strides = 1,001 is more than crosscheck runs (at most 1,000)" in err


def test_each_strides_help_names_its_default_and_the_config_key():
    for command, default in (
        ("simulate", 50),
        ("animate", 3),
        ("gait-plots", 20),
        ("crosscheck", 3),
    ):
        sub = _subparser(command)
        text = " ".join(next(a for a in sub._actions if a.dest == "strides").help.split())
        assert f"(default: the config's [run] strides, else {default})" in text, command


def _subparser(command: str):
    parser = build_parser()
    choices = next(a for a in parser._actions if hasattr(a, "choices") and a.choices).choices
    return choices[command]


def test_progress_help_mentions_json_only_where_the_command_has_it():
    parser = build_parser()
    choices = next(a for a in parser._actions if hasattr(a, "choices") and a.choices).choices
    with_progress = 0
    for command, sub in choices.items():
        dests = {a.dest: a for a in sub._actions}
        if "progress" not in dests:
            continue
        with_progress += 1
        says_json = "--json" in dests["progress"].help
        assert says_json == ("json" in dests), command
    assert with_progress == 9  # design is the ninth


def test_the_reproduce_closing_lines_say_apex_height_and_fragile_with_reasons(tmp_path):
    from springleg.cli import _study_lines
    from springleg.reproduce import FRAGILE

    leg = {"mean_speed": 0.63, "max_height": 0.1215, "stable": True}
    summary = {
        "legs": {
            "1-linear": {**leg, "flags": ["optimum_at_bound"]},
            "6-elastica": {**leg, "flags": ["basin_share_zero", "short_stance"]},
            "3-falling-stiffness": {**leg, "stable": False, "flags": []},
        },
        "rankings": {
            "mean_speed": {"order": ["1-linear"], "apart": {}},
            "robustness": {
                "order": ["2-growing-length", "4-both", "1-linear"],
                "groups": [["2-growing-length", "4-both"], ["1-linear"]],
                "apart": {},
            },
        },
    }
    lines = _study_lines(summary, tmp_path)
    assert "  best robustness: 2 = 4 > 1" in lines  # a tie shares its place
    assert lines[0] == (
        "  leg 1-linear: mean speed 0.6300 m/s, apex height 0.1215 m, stable "
        "(flags: optimum_at_bound)"
    )
    reasons = f"{FRAGILE['basin_share_zero']}, {FRAGILE['short_stance']}"
    assert lines[1].endswith(f"apex height 0.1215 m, stable, fragile ({reasons})")
    assert lines[2].endswith("unstable")
    assert not any("max height" in line for line in lines)
    assert lines[-1] == f"report (HTML, self-contained): {tmp_path / 'report.html'}"


def test_run_strides_on_anchor_is_named(capsys, tmp_path, monkeypatch):
    """anchor runs --seconds of motion: a [run] strides is named before the run starts (the
    run is stopped at its start here, as by Ctrl-C)."""
    import springleg.anchor

    def stop(*args, **kwargs):
        raise KeyboardInterrupt

    monkeypatch.setattr(springleg.anchor, "simulate_anchor", stop)
    argv = ("anchor", TRIPOD, "--out", tmp_path / "a", "--video", "none")
    code, _, err = _run(capsys, *argv, "--set", "run.strides=5")
    assert code == 130
    assert err.splitlines()[0] == (
        f"springleg: warning: {TRIPOD}: [run] strides (from --set) has no effect: anchor runs "
        "no number of strides (simulate, animate, gait-plots and crosscheck do)"
    )
    code, _, err = _run(capsys, *argv, "--force")
    assert code == 130 and "warning" not in err


@pytest.mark.parametrize(
    "exc, says, advice",
    [
        (TimeoutError("No valid workers found"), "TimeoutError: No valid workers found", False),
        (ConnectionRefusedError(111, "Connection refused"), "ConnectionRefusedError", False),
        (PermissionError(13, "Permission denied", "/out/x.csv"), "/out/x.csv", True),
        (OSError(28, "No space left on device", "big.nc"), "big.nc: No space", True),
    ],
)
def test_a_system_error_is_one_line_that_says_what_failed(monkeypatch, capsys, exc, says, advice):
    """The last net for the system's errors: one line and exit code 2; a file's error names
    the file and asks for a path that can be written, another (a network's, a timeout) says
    what it is and gives no advice about paths."""
    import springleg.cli as cli

    def fail(args):
        raise exc

    monkeypatch.setitem(cli.COMMANDS, "simulate", fail)
    code = main(["simulate", str(EXAMPLES / "human.toml")])
    err = capsys.readouterr().err
    assert code == 2 and len(err.strip().splitlines()) == 1
    assert err.startswith("springleg: error: ") and says in err
    assert ("give a path you can write" in err) is advice
