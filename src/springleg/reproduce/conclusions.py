"""The study's conclusions, derived from its result.

Per objective (mean speed, cost of transport, stability margin, robustness) the legs are
ranked; legs without a stable gait, or with a fragile one (``springleg.reproduce.flags``), are
set apart with the reason.  Each statement is built from the numbers it states: the margin
between the first and the second, the mechanics that produce it (stride length and time for
the speed, actuator work and stride length for the cost, the gait quantity that orders the
margins), whether the order holds under each of the study's open readings, and, for the study's
2 x 2 design of legs 1-4, what each feature (a growing rest length, a falling stiffness) does
to each objective.  Nothing here is a fixed sentence about the legs: a different result gives
different conclusions (tested).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass

from springleg.reproduce.compute import LEG_LABELS, STUDY_LEGS, StudyResult
from springleg.reproduce.flags import fragile

CLOSE = 0.01  # a lead under 1% of the value is not a clear lead on one reading


@dataclass(frozen=True)
class Objective:
    """One objective: its name, unit, the value of a leg, and whether more is better.

    ``reading`` reads the same value from a row of the readings study for a leg (None: the
    readings study does not record it).
    """

    key: str
    name: str
    unit: str
    higher_is_better: bool
    value: Callable
    reading: Callable | None


def _robustness_key(leg) -> tuple[float, float, float]:
    rob = leg.robustness
    return (rob["basin_share"], rob["step_up"], rob["step_down"])


OBJECTIVES = (
    Objective(
        "mean_speed",
        "mean speed",
        "m/s",
        True,
        lambda leg: leg.metrics.mean_speed,
        lambda row, n: row[f"{n} mean_speed"],
    ),
    Objective(
        "cost_of_transport",
        "cost of transport",
        "1",
        False,
        lambda leg: leg.metrics.cost_of_transport,
        lambda row, n: row.get(f"{n} cost_of_transport", math.nan),
    ),
    Objective(
        "stability_margin",
        "stability margin 1 - spectral radius",
        "1",
        True,
        lambda leg: 1.0 - leg.metrics.spectral_radius,
        lambda row, n: 1.0 - row.get(f"{n} spectral_radius", math.nan),
    ),
    Objective(
        "robustness",
        "robustness (basin share, then steps survived)",
        "1",
        True,
        lambda leg: leg.robustness["basin_share"],
        lambda row, n: row[f"{n} basin"],
    ),
)


@dataclass(frozen=True)
class Ranking:
    """The legs ranked on one objective.

    ``order`` the compared legs, best first; ``values`` their values; ``apart`` the legs set
    apart, each with why; ``statements`` the sentences of the report, each derived from
    these numbers; ``readings_held`` and ``readings_compared`` how many of the open readings
    keep the order of legs 1-4 (of those where all of them have stable gaits).
    """

    objective: Objective
    order: tuple[str, ...]
    values: Mapping[str, float]
    apart: Mapping[str, str]
    statements: tuple[str, ...]
    readings_held: int = 0
    readings_compared: int = 0


@dataclass(frozen=True)
class Conclusions:
    """The rankings per objective and the answer to the study's question."""

    rankings: tuple[Ranking, ...]
    answer: tuple[str, ...]

    def ranking(self, key: str) -> Ranking:
        for r in self.rankings:
            if r.objective.key == key:
                return r
        raise KeyError(key)


NOISE = 1e-9  # J, m/s, 1: below this a value is rounding (the linear leg's law work, 1e-13 J)


def _num(v: float) -> str:
    return "0" if abs(v) < NOISE else f"{v:.3g}"


def _share(v: float) -> str:
    """A share as a percentage, one decimal (a basin grid of 15 x 15 steps by 0.44%)."""
    return f"{v:.1%}"


def _cap(s: str) -> str:
    return s[:1].upper() + s[1:]


def _leg(name: str) -> str:
    return f"leg {name.split('-')[0]} ({LEG_LABELS.get(name, name)})"


def _short(name: str) -> str:
    return name.split("-")[0]


def _pct(a: float, b: float) -> float:
    return (a - b) / abs(b) if b else math.inf


def _excluded(leg) -> str | None:
    """Why ``leg`` is set apart from the rankings, or None."""
    if leg.metrics is None:
        return "no periodic gait found"
    if not leg.metrics.stable:
        return f"unstable gait (spectral radius {_num(leg.metrics.spectral_radius)})"
    why = fragile(leg.flags)
    if why:
        return "fragile gait: " + ", ".join(why)
    if leg.robustness is None:
        return "no robustness measured"
    return None


def _sort(names, value, higher: bool):
    return sorted(names, key=lambda n: value(n), reverse=higher)


def _holds(base_order, values: Mapping[str, float], higher: bool) -> bool:
    """True when no pair ordered strictly at base is strictly reversed in ``values``."""
    for i, a in enumerate(base_order):
        for b in base_order[i + 1 :]:
            if (values[b] > values[a]) if higher else (values[b] < values[a]):
                return False
    return True


def _spearman(x, y) -> float:
    def ranks(v):
        order = sorted(range(len(v)), key=lambda i: v[i])
        r = [0.0] * len(v)
        i = 0
        while i < len(v):
            j = i
            while j + 1 < len(v) and v[order[j + 1]] == v[order[i]]:
                j += 1
            for k in range(i, j + 1):
                r[order[k]] = (i + j) / 2.0
            i = j + 1
        return r

    rx, ry = ranks(x), ranks(y)
    mx, my = sum(rx) / len(rx), sum(ry) / len(ry)
    sxy = sum((a - mx) * (b - my) for a, b in zip(rx, ry, strict=True))
    sxx = sum((a - mx) ** 2 for a in rx)
    syy = sum((b - my) ** 2 for b in ry)
    return sxy / math.sqrt(sxx * syy) if sxx > 0 and syy > 0 else math.nan


GAIT_QUANTITIES = {
    "duty factor": lambda m: m.duty_factor,
    "stance time": lambda m: m.stance_time,
    "flight time": lambda m: m.flight_time,
    "apex height": lambda m: m.max_height,
    "damper loss per stride": lambda m: m.damper_loss,
    "energy put in by the leg's laws per stride": lambda m: m.law_work,
}


def _association(legs, values: Mapping[str, float], what: str) -> str | None:
    """The gait quantity whose order across ``legs`` best follows ``values``."""
    if len(legs) < 3:
        return None
    best = None
    for q, f in GAIT_QUANTITIES.items():
        rho = _spearman([f(leg.metrics) for leg in legs], [values[leg.name] for leg in legs])
        if math.isfinite(rho) and (best is None or abs(rho) > abs(best[1])):
            best = (q, rho)
    if best is None:
        return None
    q, rho = best
    n = len(legs)
    if abs(rho) < 0.7:
        return (
            f"No one quantity of the gait orders the {what} of the {n} compared legs: the "
            f"closest, {q}, has a rank correlation of {rho:+.2f}."
        )
    return (
        f"Across the {n} compared legs the {what} {'rises' if rho > 0 else 'falls'} with the "
        f"{q} (rank correlation {rho:+.2f}; an association over {n} legs, not a proof)."
    )


def _speed_reason(a, b) -> str:
    ma, mb = a.metrics, b.metrics
    c_len = math.log(ma.stride_length / mb.stride_length)
    c_time = -math.log(ma.stride_time / mb.stride_time)
    source = (
        ("its longer stride" if c_len > 0 else "its shorter stride")
        if abs(c_len) >= abs(c_time)
        else ("its shorter stride time" if c_time > 0 else "its longer stride time")
    )
    return (
        f"Mean speed is stride length over stride time: {_leg(a.name)} covers "
        f"{_num(ma.stride_length)} m in {_num(ma.stride_time)} s per stride, "
        f"{_leg(b.name)} {_num(mb.stride_length)} m in {_num(mb.stride_time)} s; "
        f"the difference comes mostly from {source} (stance {_num(ma.stance_time)} s against "
        f"{_num(mb.stance_time)} s, flight {_num(ma.flight_time)} s against "
        f"{_num(mb.flight_time)} s)."
    )


def _cost_reason(a, b) -> str:
    ma, mb = a.metrics, b.metrics

    def parts(m):
        return (
            f"{_num(m.actuator_work)} J per stride (motor {_num(m.motor_work)} J, the leg's laws "
            f"{_num(m.law_work)} J) over {_num(m.stride_length)} m"
        )

    c_work = math.log(ma.actuator_work / mb.actuator_work) if mb.actuator_work > 0 else 0.0
    c_len = -math.log(ma.stride_length / mb.stride_length)
    source = (
        ("less work per stride" if c_work < 0 else "more work per stride")
        if abs(c_work) >= abs(c_len)
        else ("a longer stride" if c_len < 0 else "a shorter stride")
    )
    return (
        f"Cost of transport is actuator work over M g times the stride length: "
        f"{_leg(a.name)} spends {parts(ma)}, {_leg(b.name)} {parts(mb)}; the difference comes "
        f"mostly from {source}."
    )


def _robust_reason(a, b) -> str:
    ra, rb = a.robustness, b.robustness

    def steps(r):
        def one(d):
            v = f"{_num(r[f'step_{d}'])} m"
            return f">= {v} (search bound)" if r[f"step_{d}_at_bound"] else v

        return f"down {one('down')}, up {one('up')}"

    if ra["basin_share"] != rb["basin_share"]:
        decided = "the basin share decides"
    elif ra["step_up"] != rb["step_up"]:
        decided = "the basin shares tie; the step up decides"
        if ra["step_up_at_bound"] and rb["step_up_at_bound"]:
            decided += " (both at their search bounds: the order of the two is not settled)"
    else:
        decided = "they tie on basin share and step up"
    return (
        f"{_cap(_leg(a.name))}: {_share(ra['basin_share'])} of the starts settle on its gait, "
        f"steps {steps(ra)}; {_leg(b.name)}: {_share(rb['basin_share'])}, steps "
        f"{steps(rb)}; {decided}."
    )


def _readings_statement(obj: Objective, order, result: StudyResult):
    """(sentence, held, compared) for the order of legs 1-4 under each open reading."""
    study = [n for n in order if n in STUDY_LEGS]
    if len(study) < 2 or obj.reading is None or not result.reading_rows:
        return None, 0, 0
    held, compared, broken, no_gait, first_kept = 0, 0, [], [], 0
    for row in result.reading_rows[1:]:
        if not all(row[f"{n} stable"] for n in study):
            no_gait.append(row["reading"])
            continue
        vals = {n: obj.reading(row, n) for n in study}
        if not all(math.isfinite(v) for v in vals.values()):
            continue
        compared += 1
        if _holds(study, vals, obj.higher_is_better):
            held += 1
        else:
            there = _sort(study, vals.get, obj.higher_is_better)
            broken.append(f"{row['reading']}: {' > '.join(map(_short, there))}")
        there_first = _sort(study, vals.get, obj.higher_is_better)[0]
        first_kept += there_first == study[0]
    if not compared:
        return "None of the open readings gives stable gaits to all of these legs.", 0, 0
    others = [n for n in order if n not in STUDY_LEGS]
    s = (
        f"Under the open readings (legs {', '.join(map(_short, study))}, each reading alone"
        + (
            f"; leg{'s' if len(others) > 1 else ''} {', '.join(map(_short, others))} "
            "not run under them"
            if others
            else ""
        )
        + "): "
        f"the order {' > '.join(map(_short, study))} holds under {held} of {compared} "
        f"readings with stable gaits for all of them, and leg {_short(study[0])} stays first "
        f"under {first_kept} of {compared}"
    )
    if broken:
        s += "; it changes under " + "; ".join(broken)
    if no_gait:
        s += f"; no stable gait for all of them under {', '.join(no_gait)}"
    return s + ".", held, compared


def rank(obj: Objective, result: StudyResult) -> Ranking:
    """The legs of ``result`` ranked on ``obj``, with the statements that explain it."""
    apart = {}
    compared = []
    for leg in result.legs:
        why = _excluded(leg)
        if why is None:
            compared.append(leg)
        else:
            apart[leg.name] = why
    values = {leg.name: obj.value(leg) for leg in compared}
    if obj.key == "robustness":
        keys = {leg.name: _robustness_key(leg) for leg in compared}
        order = sorted(values, key=lambda n: keys[n], reverse=True)
    else:
        order = _sort(values, values.get, obj.higher_is_better)
    by_name = {leg.name: leg for leg in compared}
    unit = "" if obj.unit == "1" else f" {obj.unit}"
    statements = []
    if not order:
        statements.append("No leg has a stable gait of equal standing to rank.")
        return Ranking(obj, (), values, apart, tuple(statements))
    fmt = _share if obj.key == "robustness" else _num
    statements.append(
        "Ranked, best first: " + ", ".join(f"{_leg(n)} {fmt(values[n])}{unit}" for n in order) + "."
    )
    if len(order) >= 2:
        a, b = order[0], order[1]
        d = values[a] - values[b]
        rel = _pct(values[a], values[b])
        if obj.key == "robustness":
            statements.append(
                f"{_cap(_leg(a))} ties with {_leg(b)} on basin share ({_share(values[a])})."
                if d == 0
                else f"{_cap(_leg(a))} leads {_leg(b)} by {d * 100:.3g} percentage points of "
                "basin share."
            )
        else:
            close = abs(rel) < CLOSE
            statements.append(
                f"{_cap(_leg(a))} leads {_leg(b)} by {_num(abs(d))}{unit}"
                + (f" ({abs(rel):.1%})" if math.isfinite(rel) else "")
                + (": under 1%, not a clear lead." if close else ".")
            )
        if obj.key == "mean_speed":
            statements.append(_speed_reason(by_name[a], by_name[b]))
        elif obj.key == "cost_of_transport":
            statements.append(_cost_reason(by_name[a], by_name[b]))
        elif obj.key == "robustness":
            statements.append(_robust_reason(by_name[a], by_name[b]))
        if obj.key in ("stability_margin", "robustness"):
            assoc = _association(compared, values, obj.name.split(" (")[0])
            if assoc:
                statements.append(assoc)
    readings, held, n_compared = _readings_statement(obj, order, result)
    if readings:
        statements.append(readings)
    for n, why in apart.items():
        statements.append(f"Set apart: {_leg(n)}, {why}.")
    return Ranking(obj, tuple(order), values, apart, tuple(statements), held, n_compared)


def _feature_effects(result: StudyResult) -> tuple[list[str], list[str]]:
    """(plain verdicts, detailed effects) of a growing rest length and a falling stiffness,
    from the 2 x 2 design of legs 1-4 (each feature's mean over the two legs that have it
    against the two that do not)."""
    legs = {leg.name: leg for leg in result.legs}
    missing = [n for n in STUDY_LEGS if legs[n].metrics is None or not legs[n].metrics.stable]
    if missing:
        return [
            "The 2 x 2 comparison of legs 1-4 needs a stable gait for each; "
            + ", ".join(_leg(n) for n in missing)
            + (" has" if len(missing) == 1 else " have")
            + " none, so the effect of each feature is not measured."
        ], []
    m = {n: legs[n].metrics for n in STUDY_LEGS}
    r = {n: legs[n].robustness for n in STUDY_LEGS}
    one, two, three, four = STUDY_LEGS
    features = (
        ("a growing rest length", "legs 2 and 4 against 1 and 3", (two, four), (one, three)),
        ("a falling stiffness", "legs 3 and 4 against 1 and 2", (three, four), (one, two)),
    )
    # a basin share counts starts of a grid: a difference under one start is none
    resolution = 1.0 / result.spec.robustness_grid**2
    verdicts, details = [], []
    for label, which, with_, without in features:

        def eff(f, w=with_, wo=without):
            return sum(f(n) for n in w) / 2, sum(f(n) for n in wo) / 2

        law = eff(lambda n: m[n].law_work)
        height = eff(lambda n: m[n].max_height)
        speed = eff(lambda n: m[n].mean_speed)
        cost = eff(lambda n: m[n].cost_of_transport)
        margin = eff(lambda n: 1 - m[n].spectral_radius)
        stance = eff(lambda n: m[n].stance_time)
        flight = eff(lambda n: m[n].flight_time)
        basin = eff(lambda n: r[n]["basin_share"] if r[n] else math.nan)

        def change(pair, unit, pct=True):
            a, b = pair
            if a == b:
                return f"unchanged at {_num(a)}{unit}"
            rel = f", {_pct(a, b):+.0%}" if pct and b and math.isfinite(_pct(a, b)) else ""
            return f"{_num(b)} -> {_num(a)}{unit} ({a - b:+.3g}{rel})"

        effects = []
        for key, pair, higher, unit, pct in (
            ("mean speed", speed, True, " m/s", True),
            ("cost of transport", cost, False, "", True),
            ("stability margin", margin, True, "", False),
            ("basin share", basin, True, "", False),
        ):
            d = pair[0] - pair[1]
            if key == "basin share" and abs(d) < resolution:
                d = 0.0  # less than one start of the grid: no difference the grid can tell
            if math.isfinite(d):
                effects.append(
                    (key, d, (d > 0) == higher if d != 0 else None, change(pair, unit, pct))
                )
        good = [e for e in effects if e[2] is True]
        bad = [e for e in effects if e[2] is False]
        verb = "helps" if len(good) > len(bad) else "hurts" if len(bad) > len(good) else "trades"
        text = f"{_cap(label)} {verb} ({which})"
        if good:
            text += ": better " + ", ".join(f"{k} {c}" for k, _, _, c in good)
        if bad:
            text += ("; but worse " if good else ": worse ") + ", ".join(
                f"{k} {c}" for k, _, _, c in bad
            )
        verdicts.append(text + ".")
        detail = (
            f"Mechanics of {label} ({which}): the net work of the leg's laws is "
            f"{_num(law[0])} J per stride (without: {_num(law[1])} J); apex height "
            f"{change(height, ' m')}; stance {change(stance, ' s')}; flight "
            f"{change(flight, ' s')}."
        )
        more_energy = law[0] - law[1] > 0.05 * abs(m[one].actuator_work)
        if more_energy and height[0] > height[1] and flight[0] > flight[1]:
            detail += (
                f"  The energy it puts in ({law[0] - law[1]:+.3g} J per stride) lifts the "
                "body into a higher, longer flight"
                + (
                    " instead of speeding it up, and is paid for by the hip (the cost of "
                    "transport rises)"
                    if speed[0] <= speed[1] and cost[0] > cost[1]
                    else ""
                )
                + "."
            )
        details.append(detail)
    return verdicts, details


def _optima_statement(result: StudyResult) -> str | None:
    """What the per-leg optimisation says about speed: the fastest gaits, and whether the
    box bounds them."""
    rows = []
    for leg in result.legs:
        o = leg.optima.get("mean_speed")
        if o is not None and not fragile(leg.flags):
            rows.append((leg.name, o))
    if not rows:
        return None
    rows.sort(key=lambda r: r[1].metrics.mean_speed, reverse=True)
    at_top = [n for n, o in rows if o.at_bound.get("sweep_rate") == "high"]
    hi = result.spec.opt_sweep_rate[1]
    best, o = rows[0]
    s = (
        f"With the robot's controls free (touchdown angle "
        f"{result.spec.opt_touchdown_angle_deg[0]:g}-{result.spec.opt_touchdown_angle_deg[1]:g}"
        f" deg, sweep rate {result.spec.opt_sweep_rate[0]:g}-{hi:g} rad/s), the fastest gait "
        f"found is {_leg(best)}'s: {_num(o.metrics.mean_speed)} m/s at "
        f"{o.controls['touchdown_angle_deg']:.1f} deg and {o.controls['sweep_rate']:.2f} rad/s"
    )
    if at_top:
        s += (
            f"; the fastest gait of {len(at_top)} of the {len(rows)} legs lies at the top of "
            f"the sweep-rate range ({hi:g} rad/s): there the motor's rate, not the leg, bounds "
            "the speed (flag optimum_at_bound)"
        )
    unsettled = [n for n, o in rows if getattr(o, "settled", None) is False]
    if unsettled:
        s += "; not settled by the search for " + ", ".join(map(_leg, unsettled))
    return s + "."


def conclude(result: StudyResult) -> Conclusions:
    """The conclusions of ``result``: a ranking per objective and the study's answer."""
    rankings = tuple(rank(obj, result) for obj in OBJECTIVES)
    answer = []
    firsts = []
    for r in rankings:
        if r.order:
            v = r.values[r.order[0]]
            v_s = _share(v) if r.objective.key == "robustness" else _num(v)
            unit = "" if r.objective.unit == "1" else f" {r.objective.unit}"
            firsts.append(f"{r.objective.name.split(' (')[0]}: {_leg(r.order[0])}, {v_s}{unit}")
    if firsts:
        answer.append("Best leg per objective, " + "; ".join(firsts) + ".")
    verdicts, details = _feature_effects(result)
    answer.extend(verdicts)
    answer.extend(details)
    opt = _optima_statement(result)
    if opt:
        answer.append(opt)
    apart = sorted({n for r in rankings for n in r.apart})
    if apart:
        answer.append(
            "Not compared: " + "; ".join(f"{_leg(n)} ({rankings[0].apart[n]})" for n in apart) + "."
        )
    return Conclusions(rankings, tuple(answer))
