"""``springleg reproduce``: the study's comparison of leg designs, redone on periodic gaits.

Legs (the study's sec. 7-8, Figure 10), all on the damped clock-driven model:
1 linear spring; 2 growing rest length (C-leg law, eq. 5); 3 falling stiffness (cosine law,
eq. 11); 4 both; and 5, a C-leg of given material and section under the study's PRBM law
(eqs. 6-10, 12-20; ``springleg.legs.cleg``); and 6, the same kind of leg as an elastica in
rolling contact, compliant along and across its chord (``springleg.legs.elastica_cleg``;
its readings in ``ELASTICA_LEG``).  The base gait is the study's (M = 2.69 kg,
phi0 = 20 deg, C1 = 4.19 rad/s, r_l = 0.0675 m) with the readings that let it run:
k = 4200 N/m (a tripod of three 1400 N/m legs), b = 10 N s/m, C2 = 1 (all three are readings;
the study gives the 1400 N/m of one leg and no b or C2).

Outputs (in ``--out``): ``report.md``; figures ``figure4.png`` (the base gait and the literal
one), ``figure10.png``, ``readings_map.png``, ``trends.png``; tables ``legs.csv``,
``trends.csv``, ``optimisation.csv``, ``robustness.csv``; ``readings_map.nc``;
``summary.json``; and ``legs/NAME.toml``, each leg's periodic gait as a config that
``springleg fixed-point`` reads.

A result not of equal standing carries flags where it appears (the report's tables and text,
the CSV files, a ``flags`` list per leg in ``summary.json``): a degenerate stable gait
(``basin_share_zero``, ``short_stance``) and a value at a search's bound
(``step_down_at_bound``, ``step_up_at_bound``, ``optimum_at_bound``).  No value is one thing
everywhere: an empty CSV field, null in JSON, ``-`` in the report; CSV booleans are
``true``/``false``.

Every file is written atomically.  Given a ``checkpoint`` (the run folder of
``springleg.io.runs``), each unit of work is recorded as it completes: each leg's gait, each
point of the trends grid, each row of the two readings maps, each reading, each leg's
optimisation and robustness; an interrupted run resumes from them and writes the same files.
"""

from __future__ import annotations

import csv
import dataclasses
import json
import math
from collections.abc import Callable
from pathlib import Path

import numpy as np

from springleg.analysis.fixedpoints import find_fixed_point
from springleg.analysis.metrics import gait_metrics
from springleg.analysis.optimize import OBJECTIVES, optimise_gaits
from springleg.analysis.parameters import with_parameter
from springleg.analysis.robustness import basin_share, step_tolerance
from springleg.engine.initial import InitialState
from springleg.engine.simulate import simulate
from springleg.io.config import dump_config
from springleg.io.runs import put, write_text
from springleg.io.tables import write_netcdf
from springleg.legs import (
    CLegRestLength,
    ConstantRestLength,
    ConstantStiffness,
    CosineStiffness,
    ElasticaLeg,
    PRBMLeg,
    SpringLeg,
)
from springleg.models import ClockDrivenSLIP
from springleg.plots import figures
from springleg.sweeps import Axis, stability_map

LEG_NAMES = (
    "1-linear",
    "2-growing-length",
    "3-falling-stiffness",
    "4-both",
    "5-prbm",
    "6-elastica",
)
# leg 5: a C-leg of given material and section (readings: E = 2 GPa, a 20 x 5 mm section,
# the point of deflection 0.07 m down the arc), the study's PRBM law
PRBM_LEG = {"youngs_modulus": 2.0e9, "width": 0.02, "thickness": 0.005, "deflection_point": 0.07}
# leg 6: the whole half circle as an elastica in rolling contact (beyond the study).  With leg
# 5's section no gait runs (the leg is soft across its chord, and compression pushes the body
# backwards); readings: a glass-fibre composite (E = 20 GPa), a 20 x 9.3 mm section, the motor
# at 9 rad/s (examples/edubot-elastica.toml)
ELASTICA_LEG = {"youngs_modulus": 2.0e10, "width": 0.02, "thickness": 0.0093}
ELASTICA_SWEEP_RATE = 9.0
SEEDS = {"6-elastica": (0.1215, 0.65)}
BASE = {"mass": 2.69, "gravity": 9.8, "damping": 10.0, "sweep_rate": 4.19}
LEG_BASE = {"touchdown_angle": math.radians(20.0), "stiffness": 4200.0, "radius": 0.0675}
DECAY = 1.0
START = (0.14, 0.5)
# layout of the checkpointed objects (gaits, metrics, optima): raise it when one changes, so
# that a resumed run never unpickles chunks of another layout
CHECKPOINT_FORMAT = 5
LEG_LABELS = {
    "1-linear": "linear",
    "2-growing-length": "growing rest length",
    "3-falling-stiffness": "falling stiffness",
    "4-both": "both",
    "5-prbm": "PRBM C-leg",
    "6-elastica": "elastica C-leg",
}
# a stance that sweeps less than this share of the leg's range [-phi0, sweep limit] is short:
# the study's gaits sweep half of it or more (legs 1-5 here: 0.5-0.7); a gait that touches
# the ground for a fraction of that is a hop on the spot of the leg, not the gait compared
SHORT_STANCE = 0.25
# the flags that make a stable gait degenerate (the other flags mark a value at a search bound)
DEGENERATE = {"basin_share_zero": "basin share 0", "short_stance": "short stance"}
# the elastica leg ends stance by its own guard (the ground's normal force falls to zero,
# _kernels.elastic.elastic_guards): [rules] liftoff is not read for it
ELASTICA_LIFTOFF = (
    "stance of the elastica leg ends when the ground's normal force falls to zero (its own\n"
    "guard); [rules] liftoff is not read for this leg"
)


def leg_models(
    damping: float = BASE["damping"], decay: float = DECAY, *, physical: bool = True
) -> dict[str, ClockDrivenSLIP]:
    """The legs of Figure 10 at damping b and decay C2, and (``physical``) the PRBM and
    elastica C-legs."""
    r_l, k = LEG_BASE["radius"], LEG_BASE["stiffness"]
    straight = ConstantRestLength(length=2.0 * r_l)
    chord = CLegRestLength(radius=r_l)
    constant = ConstantStiffness(stiffness=k)
    cosine = CosineStiffness(stiffness=k, decay=decay)
    laws = {
        "1-linear": (straight, constant),
        "2-growing-length": (chord, constant),
        "3-falling-stiffness": (straight, cosine),
        "4-both": (chord, cosine),
    }
    out = {}
    angle = LEG_BASE["touchdown_angle"]
    for name, (rest, stiff) in laws.items():
        leg = SpringLeg(touchdown_angle=angle, rest_length=rest, stiffness=stiff)
        out[name] = ClockDrivenSLIP(leg=leg, **{**BASE, "damping": damping})
    if physical:
        kw = {"touchdown_angle": angle, "radius": r_l}
        leg = PRBMLeg(**kw, **PRBM_LEG)
        out["5-prbm"] = ClockDrivenSLIP(leg=leg, **{**BASE, "damping": damping})
        leg = ElasticaLeg(**kw, **ELASTICA_LEG)
        out["6-elastica"] = ClockDrivenSLIP(
            leg=leg, **{**BASE, "damping": damping, "sweep_rate": ELASTICA_SWEEP_RATE}
        )
    return out


def _with(model, **kw):
    return dataclasses.replace(model, **kw)


def _with_leg(model, **kw):
    return dataclasses.replace(model, leg=dataclasses.replace(model.leg, **kw))


def _constant_length(model) -> bool:
    return model.leg.radius is None  # a straight leg: no C-leg radius


# the study's open readings, one at a time from the base: (label, how a leg model changes, or
# None where the reading does not apply to that leg)
READINGS = (
    ("base readings", lambda m: m),
    ("k of one leg (1400 N/m)", lambda m: with_parameter(m, "stiffness", 1400.0)),
    (
        "eq. (4) as printed (no centripetal term)",
        lambda m: dataclasses.replace(m, centripetal=False),
    ),
    (
        "damper on the whole velocity (eq. 3)",
        lambda m: dataclasses.replace(m, damping_mode="velocity"),
    ),
    (
        "stance ends at zero leg force",
        lambda m: _with(m, rules=dataclasses.replace(m.rules, liftoff="zero-force")),
    ),
    ("foot slides at 0.1 m/s", lambda m: _with_leg(m, roll_speed=0.1)),
    ("foot slides at 0.25 m/s", lambda m: _with_leg(m, roll_speed=0.25)),
    (
        "straight leg l0 = 0.12 m",
        lambda m: with_parameter(m, "rest_length", 0.12) if _constant_length(m) else None,
    ),
    (
        "straight leg l0 = 0.15 m",
        lambda m: with_parameter(m, "rest_length", 0.15) if _constant_length(m) else None,
    ),
    (
        "C-leg rolls exactly (foot_motion roll, C1 the leg's rate)",
        lambda m: None if _constant_length(m) else _with_leg(m, foot_motion="roll"),
    ),
)


def _reading_gait(model, grid: int, strides: int):
    """(stable, mean speed, height, basin share, metrics or None) of ``model``'s gait."""
    fp, met = _gait(model)
    if met is None:  # a second start: just above the touchdown height
        fp, met = _gait(model, (model.touchdown_height + 0.02, START[1]))
    if met is None:
        return False, float("nan"), float("nan"), float("nan"), None
    share, _ = basin_share(
        model,
        fp,
        np.linspace(model.touchdown_height + 0.002, 0.3, grid),
        np.linspace(0.1, 1.5, grid),
        strides=strides,
    )
    return bool(met.stable), met.mean_speed, met.max_height, share, met


def readings_study(legs: dict, grid: int, strides: int, *, checkpoint=None) -> list[dict]:
    """Each open reading changed alone: per leg of Figure 10 its periodic gait (from the base
    start), whether it is stable, and the share of a grid of initial apex states (height x
    speed) that settles on it; and whether the study's trends hold.  With a ``checkpoint``,
    each reading's row is recorded as it completes and not computed again."""
    rows = []
    memo: dict[int, tuple] = {}  # a leg the reading leaves as at base: computed once
    for k, (label, change) in enumerate(READINGS):
        chunk = f"reading-{k:02d}"
        if checkpoint is not None and checkpoint.has_object(chunk):
            rows.append(checkpoint.load_object(chunk))
            continue
        row: dict = {"reading": label}
        ms = {}
        for name in ("1-linear", "2-growing-length", "3-falling-stiffness", "4-both"):
            model = change(legs[name])
            if model is None:
                model = legs[name]  # the reading does not apply: the leg as at base
            if id(model) not in memo:  # the model is kept with its entry, so its id stays
                memo[id(model)] = (model, _reading_gait(model, grid, strides))
            stable, speed, height, share, met = memo[id(model)][1]
            row[f"{name} stable"] = stable
            row[f"{name} mean_speed"] = speed
            row[f"{name} height"] = height
            row[f"{name} basin"] = share
            if stable:
                ms[name] = met
        row["all stable"] = len(ms) == 4
        checks = _trend_checks(ms) if len(ms) == 4 else {}
        for key in TRENDS:
            row[key] = checks.get(key, "")
        rows.append(row)
        if checkpoint is not None:
            checkpoint.save_object(chunk, row)
    return rows


def _config_comment(model, comment: str) -> str:
    if model.leg.contact_stance:
        return comment + "\n" + ELASTICA_LIFTOFF
    return comment


def _stance_share(model, met) -> float:
    """Share of the leg's range [-phi0, sweep limit] that its stance sweeps."""
    return model.sweep_rate * met.stance_time / (model.leg.touchdown_angle + model.sweep_limit)


def _gait_flags(model, met, rob: dict, optimum_at_bound: bool) -> list[str]:
    """Names of the conditions that keep a leg's results from equal standing: its gait is
    degenerate (no start of the basin grid settles on it; a short stance) or a value is a
    search's bound rather than the leg's (a step survived at the top of its range, an optimum
    at an edge of its box)."""
    flags = []
    if rob["basin_share"] == 0:
        flags.append("basin_share_zero")
    if _stance_share(model, met) < SHORT_STANCE:
        flags.append("short_stance")
    if rob["step_down_at_bound"]:
        flags.append("step_down_at_bound")
    if rob["step_up_at_bound"]:
        flags.append("step_up_at_bound")
    if optimum_at_bound:
        flags.append("optimum_at_bound")
    return flags


def _reading_flags(row: dict) -> dict:
    """A readings row with each leg's flags (``basin_share_zero``) after its basin share."""
    out = {}
    for k, v in row.items():
        out[k] = v
        if k.endswith(" basin"):
            out[k.removesuffix(" basin") + " flags"] = "basin_share_zero" if v == 0 else ""
    return out


def _gait(model, seed=START):
    fp = find_fixed_point(model, seed)
    return fp, (gait_metrics(model, fp) if fp.converged else None)


def _write_csv(path: Path, rows: list[dict]) -> None:
    if not rows:
        write_text(path, "")
        return
    put(path, lambda tmp: _write_csv_to(tmp, rows))


def _write_csv_to(path: Path, rows: list[dict]) -> None:
    keys = list(dict.fromkeys(k for r in rows for k in r))  # a row may lack later columns
    with path.open("w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=keys, restval="")
        w.writeheader()
        for r in rows:
            w.writerow({k: _csv_field(v) for k, v in r.items()})


def _no_value(v) -> bool:
    """No value: None, an empty string, or a float that is not finite (no gait, no share)."""
    if v is None or (isinstance(v, str) and v == ""):
        return True
    return isinstance(v, (float, np.floating)) and not math.isfinite(v)


def _json_ready(v):
    """``v`` with every missing or non-finite number as None and numpy scalars as Python's."""
    if isinstance(v, dict):
        return {k: _json_ready(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [_json_ready(x) for x in v]
    if isinstance(v, (bool, np.bool_)):
        return bool(v)
    if isinstance(v, (float, np.floating)):
        return float(v) if math.isfinite(v) else None
    if isinstance(v, np.integer):
        return int(v)
    return v


def _csv_field(v):
    """One CSV field: empty for no value, ``true``/``false``, JSON for lists."""
    if isinstance(v, (list, tuple, dict)):
        return json.dumps(_json_ready(v), allow_nan=False)
    if _no_value(v):
        return ""
    if isinstance(v, (bool, np.bool_)):
        return "true" if v else "false"
    if isinstance(v, np.floating):
        return float(v)
    return v


def _flag_field(flags) -> str:
    return "; ".join(flags)


TRENDS = ("2 slows and raises", "3 speeds up and lowers", "4 raises at about the same speed")


def _trend_checks(m: dict) -> dict[str, bool]:
    """The study's trends, leg k against leg 1: speed and maximum height."""
    s1, h1 = m["1-linear"].mean_speed, m["1-linear"].max_height
    return {
        "2 slows and raises": m["2-growing-length"].mean_speed < s1
        and m["2-growing-length"].max_height > h1,
        "3 speeds up and lowers": m["3-falling-stiffness"].mean_speed > s1
        and m["3-falling-stiffness"].max_height < h1,
        "4 raises at about the same speed": m["4-both"].max_height > h1
        and abs(m["4-both"].mean_speed - s1) <= 0.05 * s1,
    }


def _step(checkpoint, name: str, compute: Callable[[], object]):
    """``compute()``, or its value recorded by an interrupted run (chunk ``name``)."""
    if checkpoint is not None and checkpoint.has_object(name):
        return checkpoint.load_object(name)
    value = compute()
    if checkpoint is not None:
        checkpoint.save_object(name, value)
    return value


def _map(checkpoint, name: str, *args, **kw):
    """A stability map whose rows are chunks ``NAME-row-I``."""
    done, on_row = {}, None
    if checkpoint is not None:
        for chunk in checkpoint.chunk_names(f"{name}-row-"):
            row = checkpoint.load_arrays(chunk.removesuffix(".npz"))
            if row is not None:
                done[int(chunk.removesuffix(".npz").rpartition("-")[2])] = row

        def on_row(i, row):
            checkpoint.save_arrays(f"{name}-row-{i:05d}", row)

    return stability_map(*args, **kw, done=done, on_row=on_row)


def _figure(draw, *args, **kw) -> None:
    """Draw a figure to its path (the second argument) atomically."""
    *head, path = args[:2]
    put(path, lambda tmp: draw(*head, tmp, *args[2:], **kw))


def run(
    out: Path,
    *,
    quick: bool = False,
    progress: Callable[[str], None] | None = None,
    checkpoint=None,
) -> dict:
    """Run the whole study into ``out``; returns the summary.

    ``checkpoint``: a run folder (``springleg.io.runs.RunFolder``) of ``out`` that records
    each completed unit of work and hands it back to a rerun.
    """
    say = progress or (lambda msg: None)
    out.mkdir(parents=True, exist_ok=True)
    (out / "legs").mkdir(exist_ok=True)
    legs = leg_models()

    # ---- Figure 4: the base gait settles; the literal one does not run
    say("figure 4")
    base = legs["1-linear"]
    res = simulate(base, InitialState(height=START[0], speed=START[1]), 30, dense=True)
    _figure(figures.figure4, res, out / "figure4.png", title="leg 1, k = 4200 N/m, b = 10 N s/m")
    literal = dataclasses.replace(with_parameter(base, "stiffness", 1400.0), damping=5.0)
    lit = simulate(literal, InitialState(height=START[0], speed=START[1]), 30, dense=True)
    _figure(
        figures.figure4,
        lit,
        out / "figure4-literal.png",
        title="the study's gait as given (k = 1400)",
    )

    # ---- Figure 10 on periodic gaits
    say("figure 10: periodic gaits of the four legs")
    metrics, rows, summary_legs, gaits = {}, [], {}, {}
    for name, model in legs.items():
        seed = SEEDS.get(name, START)
        fp, met = _step(checkpoint, f"gait-{name}", lambda m=model, s=seed: _gait(m, s))
        gaits[name] = (fp, met)
        if met is None:
            rows.append({"leg": name, "converged": False})
            continue
        metrics[name] = met
        rows.append({"leg": name, "converged": True, **met.to_dict()})
        summary_legs[name] = {
            "mean_speed": met.mean_speed,
            "apex_speed": met.apex_speed,
            "max_height": met.max_height,
            "multipliers": met.to_dict()["multipliers"],
            "stable": bool(met.stable),
            "cost_of_transport": float(met.cost_of_transport),
            "duty_factor": met.duty_factor,
            "stance_time": met.stance_time,
        }
        write_text(
            out / "legs" / f"{name}.toml",
            dump_config(
                model,
                InitialState(height=fp.apex_height, speed=fp.apex_speed),
                comment=_config_comment(
                    model, f"leg {name}: its periodic gait (springleg reproduce)"
                ),
            ),
        )

    # ---- trends across the plausible region of b and C2
    say("trends across damping and C2")
    bs = np.linspace(4.0, 20.0, 3 if quick else 7)
    c2s = np.linspace(0.25, 1.5, 3 if quick else 6)
    trend_rows = []

    def trend_point(b, c2):
        ms = {}
        for name, model in leg_models(float(b), float(c2), physical=False).items():
            _, met = _gait(model)
            if met is not None and met.stable:
                ms[name] = met
        row = {"damping": float(b), "stiffness_decay": float(c2), "stable_legs": len(ms)}
        if len(ms) == 4:
            row.update(_trend_checks(ms))
        return row

    for i, b in enumerate(bs):
        for j, c2 in enumerate(c2s):
            trend_rows.append(
                _step(checkpoint, f"trend-{i:02d}-{j:02d}", lambda b=b, c2=c2: trend_point(b, c2))
            )
    _write_csv(out / "trends.csv", trend_rows)
    complete = [r for r in trend_rows if r["stable_legs"] == 4]
    trend_share = {
        k: (sum(r[k] for r in complete) / len(complete) if complete else float("nan"))
        for k in TRENDS
    }
    _figure(figures.trend_maps, trend_rows, out / "trends.png")

    # ---- which readings make Figure 4 true: a stable gait over damping x stiffness
    say("readings map: damping x stiffness")
    n = 5 if quick else 12
    ds = _map(
        checkpoint,
        "readings_map",
        base,
        START,
        Axis("damping", 1.0, 20.0, n),
        Axis("stiffness", 1000.0, 6000.0, n),
        executor="serial" if quick else "processes",
    )
    put(out / "readings_map.nc", lambda tmp: write_netcdf(ds, tmp))
    _figure(
        figures.stability_map_figure,
        ds,
        out / "readings_map.png",
        title="leg 1: periodic gait over damping and stiffness",
    )
    stable_share = float((ds["class"].values == 0).mean())
    say("readings map: foot slide x straight-leg rest length")
    foot = _map(
        checkpoint,
        "readings_map_foot",
        base,
        START,
        Axis("roll_speed", 0.0, 0.3, 4 if quick else 10),
        Axis("rest_length", 0.11, 0.16, 4 if quick else 10),
        executor="serial" if quick else "processes",
    )
    put(out / "readings_map_foot.nc", lambda tmp: write_netcdf(foot, tmp))
    _figure(
        figures.stability_map_figure,
        foot,
        out / "readings_map_foot.png",
        title="leg 1: periodic gait over foot slide speed and rest length",
    )
    foot_share = float((foot["class"].values == 0).mean())
    say("readings one at a time, with basins of initial states")
    reading_rows = readings_study(
        legs, 5 if quick else 10, 50 if quick else 100, checkpoint=checkpoint
    )
    _write_csv(out / "readings.csv", [_reading_flags(r) for r in reading_rows])

    # ---- per-leg optimisation of what the robot controls
    say("optimisation of touchdown angle and sweep rate")
    bounds = {"touchdown_angle_deg": (10.0, 35.0), "sweep_rate": (2.0, 10.0)}
    opt_rows, optimum_at_bound = [], {}
    for name, model in legs.items():
        common = {
            "grid": 4 if quick else 8,
            "maxiter": 10 if quick else 40,
            "starts": 2 if quick else 3,
        }
        seed = SEEDS.get(name, START)

        def optimise(model=model, seed=seed, common=common):
            optima = optimise_gaits(
                model, seed, ("mean_speed", "cost_of_transport"), bounds, **common
            )
            # stability optima are narrow (deadbeat gaits between grid points): a global search
            optima.update(
                optimise_gaits(
                    model,
                    seed,
                    ("stability",),
                    bounds,
                    **{**common, "maxiter": 30 if quick else 40},
                    search="global",
                    restarts=0 if quick else 2,
                    generations=15,
                )
            )
            return optima

        optima = _step(checkpoint, f"optimisation-{name}", optimise)
        for objective in OBJECTIVES:
            o = optima[objective]
            if o is None:
                opt_rows.append({"leg": name, "objective": objective, "found": False, "flags": []})
                continue
            opt_rows.append(
                {
                    "leg": name,
                    "objective": objective,
                    "found": True,
                    **o.controls,
                    "mean_speed": o.metrics.mean_speed,
                    "cost_of_transport": o.metrics.cost_of_transport,
                    "spectral_radius": o.metrics.spectral_radius,
                    "max_height": o.metrics.max_height,
                    "stable": o.metrics.stable,
                    # a control at an edge of the box: the box's optimum, not the leg's
                    "at_bound": "; ".join(f"{k}={v}" for k, v in o.at_bound.items()),
                    "flags": ["optimum_at_bound"] if o.at_bound else [],
                }
            )
            optimum_at_bound[name] = optimum_at_bound.get(name, False) or bool(o.at_bound)
            write_text(
                out / "legs" / f"{name}-best-{objective}.toml",
                dump_config(
                    o.model,
                    InitialState(height=o.fixed_point.apex_height, speed=o.fixed_point.apex_speed),
                    comment=_config_comment(
                        o.model, f"leg {name} at its optimum for {objective} (springleg reproduce)"
                    ),
                ),
            )

    # ---- robustness at each leg's gait
    say("robustness: steps and basins")
    rob_rows = []
    g = 6 if quick else 15
    for name, model in legs.items():
        fp, met = gaits[name]
        if met is None:
            continue

        def robustness(model=model, fp=fp, name=name):
            share, _ = basin_share(
                model,
                fp,
                np.linspace(model.touchdown_height + 0.002, 0.3, g),
                np.linspace(0.1, 1.5, g),
                strides=60 if quick else 100,
            )
            down, up = step_tolerance(model, fp, "down"), step_tolerance(model, fp, "up")
            return {
                "leg": name,
                "step_down": down.height,
                "step_down_bound": down.bound,
                "step_down_at_bound": down.at_bound,
                "step_up": up.height,
                "step_up_bound": up.bound,
                "step_up_at_bound": up.at_bound,
                "basin_share": share,
            }

        rob = dict(_step(checkpoint, f"robustness-{name}", robustness))
        rob["flags"] = _gait_flags(model, met, rob, optimum_at_bound.get(name, False))
        rob_rows.append(rob)
        summary_legs[name].update(
            {
                k: rob[k]
                for k in (
                    "step_down",
                    "step_down_at_bound",
                    "step_up",
                    "step_up_at_bound",
                    "basin_share",
                    "flags",
                )
            }
        )
        rows[list(legs).index(name)]["flags"] = rob["flags"]
    _write_csv(out / "robustness.csv", [{**r, "flags": _flag_field(r["flags"])} for r in rob_rows])
    _write_csv(out / "legs.csv", [{**r, "flags": _flag_field(r.get("flags", []))} for r in rows])
    _write_csv(
        out / "optimisation.csv", [{**r, "flags": _flag_field(r["flags"])} for r in opt_rows]
    )
    degenerate = {r["leg"] for r in rob_rows if set(r["flags"]) & set(DEGENERATE)}
    _figure(figures.figure10, metrics, out / "figure10.png", labels=LEG_LABELS, hatched=degenerate)

    summary = {
        "legs": summary_legs,
        "trend_share": trend_share,
        "readings_stable_share": stable_share,
        "foot_map_stable_share": foot_share,
        "readings_all_stable": {r["reading"]: bool(r["all stable"]) for r in reading_rows},
        "optimisation": opt_rows,
        "quick": quick,
        "readings": {"stiffness": 4200.0, "damping": 10.0, "stiffness_decay": DECAY},
    }
    # no value is null, never NaN (allow_nan=False refuses one that slipped through)
    summary = _json_ready(summary)
    write_text(out / "summary.json", json.dumps(summary, indent=2, allow_nan=False))
    _report(
        out,
        rows,
        trend_share,
        complete,
        trend_rows,
        opt_rows,
        rob_rows,
        stable_share,
        quick,
        reading_rows=reading_rows,
        foot_share=foot_share,
        stance_share={n: _stance_share(legs[n], m) for n, m in metrics.items()},
    )
    return summary


def _table(rows: list[dict], keys: list[str], fmt: str = "{:.4g}") -> str:
    head = "| " + " | ".join(keys) + " |\n|" + "---|" * len(keys) + "\n"
    body = ""
    for r in rows:
        cells = []
        for k in keys:
            cells.append(_md_cell(r.get(k), fmt))
        body += "| " + " | ".join(cells) + " |\n"
    return head + body


def _md_cell(v, fmt: str = "{:.4g}") -> str:
    """One markdown cell: ``-`` for no value, yes/no, flag names, numbers in ``fmt``."""
    if isinstance(v, (list, tuple)):
        v = ", ".join(map(str, v))
    if _no_value(v):
        return "-"
    if isinstance(v, (bool, np.bool_)):
        return "yes" if v else "no"
    if isinstance(v, (float, np.floating)):
        return fmt.format(v)
    return str(v)


def _stable_cell(stable, flags) -> str:
    """yes/no, and for a stable gait that is degenerate, why."""
    if _no_value(stable):
        return "-"
    why = [DEGENERATE[f] for f in flags if f in DEGENERATE]
    if stable and why:
        return f"yes ({', '.join(why)}: degenerate)"
    return _md_cell(bool(stable))


FIG10_COLUMNS = [
    "leg",
    "mean_speed",
    "max_height",
    "spectral_radius",
    "stable",
    "cost_of_transport",
    "duty_factor",
    "stance_time",
    "flags",
]
OPT_COLUMNS = [
    "leg",
    "objective",
    "touchdown_angle_deg",
    "sweep_rate",
    "mean_speed",
    "cost_of_transport",
    "spectral_radius",
    "at_bound",
    "flags",
]


def _step_cell(height: float, at_bound: bool) -> str:
    return f">= {height:.4g} (search bound)" if at_bound else f"{height:.4g}"


def _report(
    out,
    rows,
    share,
    complete,
    trend_rows,
    opt_rows,
    rob_rows,
    stable_share,
    quick,
    *,
    reading_rows,
    foot_share,
    stance_share,
):
    legs4 = ("1-linear", "2-growing-length", "3-falling-stiffness", "4-both")
    search_text = (
        "A grid and Nelder-Mead from its best points"
        if quick
        else "A grid and Nelder-Mead from its best points (for stability: differential "
        "evolution seeded from the grid first)"
    )
    readings_table = _table(
        [
            {
                "reading": r["reading"],
                **{
                    f"{n[0]} stable": _stable_cell(
                        r[f"{n} stable"], ["basin_share_zero"] if r[f"{n} basin"] == 0 else []
                    )
                    for n in legs4
                },
                **{f"{n[0]} basin": r[f"{n} basin"] for n in legs4},
                "trends 2/3/4": "/".join(
                    "-" if r[k] == "" else ("yes" if r[k] else "no") for k in TRENDS
                ),
            }
            for r in reading_rows
        ],
        ["reading"]
        + [f"{n[0]} stable" for n in legs4]
        + [f"{n[0]} basin" for n in legs4]
        + ["trends 2/3/4"],
        "{:.2f}",
    )
    rob_table = [
        {
            **r,
            "step_down": _step_cell(r["step_down"], r["step_down_at_bound"]),
            "step_up": _step_cell(r["step_up"], r["step_up_at_bound"]),
        }
        for r in rob_rows
    ]
    flags = {r["leg"]: r["flags"] for r in rob_rows}
    fig10_table = [
        {**r, "stable": _stable_cell(r.get("stable"), flags.get(r["leg"], []))} for r in rows
    ]
    lines = []
    for r in rob_rows:
        why = [DEGENERATE[f] for f in r["flags"] if f in DEGENERATE]
        if not why:
            continue
        found = [o for o in opt_rows if o["leg"] == r["leg"] and o["found"]]
        optima = (
            "; every optimum found lies at an edge of the box"
            if found and all(o["flags"] for o in found)
            else ""
        )
        lines.append(
            f"- {r['leg']}: stable but degenerate ({', '.join(why)}): basin share "
            f"{_md_cell(r['basin_share'])}, the stance sweeps {stance_share[r['leg']]:.0%} of "
            f"the leg's range, step down {_md_cell(r['step_down'])} m{optima}; not compared "
            "on equal terms with the other legs"
        )
    flagged = "Degenerate stable gaits:\n\n" + "\n".join(lines) if lines else ""
    text = f"""# The effect of leg design on running gaits, redone

Generated by `springleg reproduce{" --quick" if quick else ""}`.  Base gait: M = 2.69 kg,
phi0 = 20 deg, C1 = 4.19 rad/s, r_l = 0.0675 m; readings k = 4200 N/m (three legs of
1400 N/m in parallel), b = 10 N s/m, C2 = 1 (the study gives none of b and C2, and k of one leg).
Leg 5 is the PRBM C-leg (E = 2 GPa, 20 x 5 mm, d = 0.07 m); leg 6 the elastica C-leg, clamped
at the hip and compliant along and across its chord: with leg 5's section it runs no gait
(soft across the chord, and a compression pushes the body backwards), so its readings are
E = 20 GPa, a 20 x 9.3 mm section and the motor at C1 = 9 rad/s.

## Figure 4
![figure 4](figure4.png)

The study's gait as given (k = 1400 N/m, b = 5 N s/m) does not run:

![figure 4 literal](figure4-literal.png)

## Figure 10 at the periodic gaits
![figure 10](figure10.png)

{_table(fig10_table, FIG10_COLUMNS)}
{flagged or "No leg's gait is degenerate."}

`flags` (also in `legs.csv`, `robustness.csv`, `optimisation.csv` and per leg in
`summary.json`) names what keeps a result from equal standing: `basin_share_zero`, no start
of the robustness grid of apex states settles on the gait; `short_stance`, the stance sweeps
less than {SHORT_STANCE:.0%} of the leg's range (-phi0 to the sweep limit; the study's gaits
sweep half of it); `step_down_at_bound` and `step_up_at_bound`, the gait survives the top of
the step search (the value is a lower bound); `optimum_at_bound`, an optimum of the leg lies at
an edge of its box.  A stable gait with either of the first two is marked degenerate.
Throughout, `-` marks no value (an empty field in the CSV files, null in `summary.json`).

mean_speed is the mean forward speed over a stride (stride length over stride time; the
apex speed is in `legs.csv`); max height the apex of the periodic gait;
cost of transport the actuator work per stride (the hip motor's, plus the work of the leg's
rest-length and stiffness laws, which the turning hip also supplies) over M g times the stride
length.

## The study's trends across damping b and decay C2
Share of the grid points with stable gaits for all four legs ({len(complete)} of
{len(trend_rows)}) where each trend holds:

{_table([{"trend": k, "share": v} for k, v in share.items()], ["trend", "share"])}
![trends](trends.png)

## Which readings give a stable gait (leg 1, damping x stiffness)
Stable at {stable_share:.0%} of the grid.

![readings](readings_map.png)

Leg 1 over the foot's slide speed (Fig. 5) and the straight leg's rest length: stable at
{foot_share:.0%} of the grid.

![foot readings](readings_map_foot.png)

## The open readings one at a time
Each reading changed alone from the base: whether each leg of Figure 10 has a stable periodic
gait, the share of a grid of initial apex states (height from touchdown height to 0.3 m x speed
0.1-1.5 m/s) that settles on it (a stable gait with a share of 0 is marked degenerate), and
whether the study's trends hold (- where not all four legs are stable, or no gait).  Rest
lengths apply to the straight legs 1 and 3, rolling to the C-legs 2 and 4; the other legs
keep the base there.  All of it in `readings.csv`.

{readings_table}

## Per-leg optimisation (touchdown angle 10-35 deg, sweep rate 2-10 rad/s)
{search_text}: the best gait found, not a proven optimum.  `at_bound` names a control
that ends at an edge of its range (`low` or `high`): the optimum there is the box's (flag
`optimum_at_bound`); `-` in every column: no stable gait found in the box.

{_table(opt_rows, OPT_COLUMNS)}
## Robustness at each leg's gait
Largest step down / up survived over 30 strides (m; ">= ... (search bound)" where the gait
survives the top of the search range: ten touchdown heights down, the apex height above the
touchdown height up; `step_down_at_bound` and `step_up_at_bound` in `robustness.csv`), and
the share of a grid of apex states (height x speed) that converges to the gait.

{_table(rob_table, ["leg", "step_down", "step_up", "basin_share", "flags"])}
"""
    write_text(out / "report.md", text)
