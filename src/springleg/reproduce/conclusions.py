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
from springleg.reproduce.flags import FRAGILE_OPTIMUM, fragile, optimum_flags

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

    ``order`` the compared legs, best first; ``groups`` the same legs in groups that tie
    (legs the measurements cannot tell apart share a group; best group first); ``values``
    their values; ``apart`` the legs set apart, each with why; ``statements`` the sentences
    of the report, each derived from these numbers; ``readings_held`` and
    ``readings_compared`` how many of the open readings keep the order of legs 1-4 (of those
    where all of them have stable gaits and the order can be told).
    """

    objective: Objective
    order: tuple[str, ...]
    values: Mapping[str, float]
    apart: Mapping[str, str]
    statements: tuple[str, ...]
    readings_held: int = 0
    readings_compared: int = 0
    groups: tuple[tuple[str, ...], ...] = ()

    @property
    def first(self) -> tuple[str, ...]:
        """The leg ranked first, or the legs that tie for first."""
        return self.groups[0] if self.groups else self.order[:1]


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


def _holds(groups, values: Mapping[str, float], higher: bool) -> str:
    """Whether the base order (``groups``, best first; legs in one group tie) holds in
    ``values``: ``"broken"`` where a pair ordered at base is strictly reversed, ``"tied"``
    where none is but some pair ordered at base ties (the reading cannot tell that pair
    apart: not a test of the order), else ``"held"``."""
    tied = False
    for i, ga in enumerate(groups):
        for gb in groups[i + 1 :]:
            for a in ga:
                for b in gb:
                    if (values[b] > values[a]) if higher else (values[b] < values[a]):
                        return "broken"
                    tied |= values[b] == values[a]
    return "tied" if tied else "held"


def _groups_of(order, values: Mapping[str, float]) -> tuple[tuple[str, ...], ...]:
    """``order`` split where the value changes: legs of equal value share a group."""
    groups: list[list[str]] = []
    for n in order:
        if groups and values[groups[-1][0]] == values[n]:
            groups[-1].append(n)
        else:
            groups.append([n])
    return tuple(tuple(g) for g in groups)


def _legs_text(names) -> str:
    names = list(names)
    if len(names) == 1:
        return _leg(names[0])
    return "legs " + ", ".join(map(_short, names[:-1])) + " and " + _short(names[-1])


def _robustness_groups(legs, resolution: float) -> tuple[tuple[str, ...], ...]:
    """The legs grouped by robustness, best first: by basin share (shares that differ by
    less than one start of the grid, ``resolution``, tie), then, within a tie, by the step
    up and then the step down survived, where both are measured (a step at its search bound
    is a lower bound: it orders nothing, and the legs stay tied)."""
    by_share = sorted(legs, key=lambda leg: leg.robustness["basin_share"], reverse=True)
    share_groups: list[list] = []
    for leg in by_share:
        last = share_groups[-1][-1] if share_groups else None
        if (
            last is not None
            and last.robustness["basin_share"] - leg.robustness["basin_share"] < resolution / 2
        ):
            share_groups[-1].append(leg)
        else:
            share_groups.append([leg])
    groups: list[tuple[str, ...]] = []
    for g in share_groups:
        if len(g) == 1:
            groups.append((g[0].name,))
            continue
        for step in ("step_up", "step_down"):
            if all(not leg.robustness[f"{step}_at_bound"] for leg in g):
                values = {leg.name: leg.robustness[step] for leg in g}
                order = sorted(values, key=values.get, reverse=True)
                groups.extend(_groups_of(order, values))
                break
        else:
            groups.append(tuple(leg.name for leg in g))
    return tuple(groups)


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
    if len(legs) < 3 or len({values[leg.name] for leg in legs}) < 3:
        return None  # two values (a tie and one other) order nothing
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

    both_positive = ma.actuator_work > 0 and mb.actuator_work > 0
    c_work = math.log(ma.actuator_work / mb.actuator_work) if both_positive else 0.0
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


def _readings_statement(obj: Objective, order, groups, result: StudyResult):
    """(sentence, held, compared) for the order of legs 1-4 under each open reading."""
    study = [n for n in order if n in STUDY_LEGS]
    if len(study) < 2 or obj.reading is None or not result.reading_rows:
        return None, 0, 0
    study_groups = [tuple(n for n in g if n in STUDY_LEGS) for g in groups]
    study_groups = [g for g in study_groups if g]
    if len(study_groups) < 2:
        return (
            f"Legs {', '.join(map(_short, study))} tie at the base readings: the open "
            "readings cannot test an order.",
            0,
            0,
        )
    # "stays first" is asked of a leg that is first alone at base
    sole_first = study_groups[0][0] if len(study_groups[0]) == 1 else None
    held, compared, broken, no_gait, first_kept, tied = 0, 0, [], [], 0, []
    for row in result.reading_rows[1:]:
        if not all(row[f"{n} stable"] for n in study):
            no_gait.append(row["reading"])
            continue
        vals = {n: obj.reading(row, n) for n in study}
        if not all(math.isfinite(v) for v in vals.values()):
            continue
        verdict = _holds(study_groups, vals, obj.higher_is_better)
        if verdict == "tied":
            tied.append(row["reading"])
            continue
        compared += 1
        there = _sort(study, vals.get, obj.higher_is_better)
        if verdict == "held":
            held += 1
        else:
            text = " > ".join(" = ".join(map(_short, g)) for g in _groups_of(there, vals))
            broken.append(f"{row['reading']}: {text}")
        best = max(vals.values()) if obj.higher_is_better else min(vals.values())
        firsts = [n for n in study if vals[n] == best]
        first_kept += firsts == [sole_first]
    if not compared:
        s = "None of the open readings gives stable gaits to all of these legs"
        if tied:
            s += " and tells them apart (ties under " + ", ".join(tied) + ")"
        return s + ".", 0, 0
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
        f"the order {' > '.join(' = '.join(map(_short, g)) for g in study_groups)} holds "
        f"under {held} of {compared} readings with stable gaits for all of them"
        + (
            f", and leg {_short(sole_first)} stays first under {first_kept} of {compared}"
            if sole_first
            else ""
        )
    )
    if tied:
        s += (
            "; a pair ordered at base ties under "
            + ", ".join(tied)
            + " (not counted: the reading cannot tell them apart)"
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
        resolution = 1.0 / result.spec.robustness_grid**2
        groups = _robustness_groups(compared, resolution)
        order = [n for g in groups for n in g]
    else:
        order = _sort(values, values.get, obj.higher_is_better)
        groups = _groups_of(order, values)
    by_name = {leg.name: leg for leg in compared}
    unit = "" if obj.unit == "1" else f" {obj.unit}"
    statements = []
    if not order:
        statements.append("No leg has a stable gait of equal standing to rank.")
        return Ranking(obj, (), values, apart, tuple(statements))
    fmt = _share if obj.key == "robustness" else _num

    def group_text(g) -> str:
        if len(g) == 1:
            return f"{_leg(g[0])} {fmt(values[g[0]])}{unit}"
        shown = sorted({fmt(values[n]) for n in g})
        return f"{_legs_text(g)} tied at {' and '.join(shown)}{unit}"

    statements.append("Ranked, best first: " + "; ".join(map(group_text, groups)) + ".")
    if len(order) >= 2:
        a, b = order[0], order[1]
        d = values[a] - values[b]
        rel = _pct(values[a], values[b])
        if obj.key == "robustness":
            top = groups[0]
            if len(top) > 1:
                statements.append(
                    f"No leg leads: {_legs_text(top)} tie (basin shares within one start of "
                    "the grid, and the steps survived either tie or sit at their search "
                    "bounds, which order nothing)."
                )
            else:
                statements.append(
                    f"{_cap(_leg(a))} leads {_leg(b)} by {d * 100:.3g} percentage points of "
                    "basin share."
                    if d != 0
                    else f"{_cap(_leg(a))} ties with {_leg(b)} on basin share "
                    f"({_share(values[a])}) and leads on the steps survived."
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
        elif obj.key == "robustness" and len(groups[0]) == 1:
            statements.append(_robust_reason(by_name[a], by_name[b]))
        if obj.key in ("stability_margin", "robustness"):
            assoc = _association(compared, values, obj.name.split(" (")[0])
            if assoc:
                statements.append(assoc)
    readings, held, n_compared = _readings_statement(obj, order, groups, result)
    if readings:
        statements.append(readings)
    for n, why in apart.items():
        statements.append(f"Set apart: {_leg(n)}, {why}.")
    return Ranking(
        obj, tuple(order), values, apart, tuple(statements), held, n_compared, tuple(groups)
    )


def _feature_effects(result: StudyResult) -> tuple[list[str], list[str]]:
    """(plain verdicts, detailed effects) of a growing rest length and a falling stiffness,
    from the 2 x 2 design of legs 1-4 (each feature's mean over the two legs that have it
    against the two that do not)."""
    legs = {leg.name: leg for leg in result.legs}
    missing = {n: _excluded(legs[n]) for n in STUDY_LEGS}
    missing = {n: why for n, why in missing.items() if why is not None}
    if missing:
        return [
            "The 2 x 2 comparison of legs 1-4 needs a stable gait of equal standing for each; "
            + "; ".join(f"{_leg(n)} is set apart ({why})" for n, why in missing.items())
            + ", so the effect of each feature is not measured."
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
            if pct and pair[1] and abs(d / pair[1]) < CLOSE:
                d = 0.0  # under 1%: as in the rankings, not a clear difference
            if math.isfinite(d):
                effects.append(
                    (key, d, (d > 0) == higher if d != 0 else None, change(pair, unit, pct))
                )
        good = [e for e in effects if e[2] is True]
        bad = [e for e in effects if e[2] is False]
        same = [e for e in effects if e[2] is None]
        verb = "helps" if len(good) > len(bad) else "hurts" if len(bad) > len(good) else "trades"
        text = f"{_cap(label)} {verb} ({which})"
        if good:
            text += ": better " + ", ".join(f"{k} {c}" for k, _, _, c in good)
        if bad:
            text += ("; but worse " if good else ": worse ") + ", ".join(
                f"{k} {c}" for k, _, _, c in bad
            )
        if same:
            text += ("; about the same " if good or bad else ": about the same ") + ", ".join(
                f"{k} {c}" for k, _, _, c in same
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
    rows, grazing = [], []
    for leg in result.legs:
        o = leg.optima.get("mean_speed")
        if o is None or fragile(leg.flags):
            continue
        if set(optimum_flags(o, result.spec)) & set(FRAGILE_OPTIMUM):
            grazing.append(leg.name)
        else:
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
    if "optimum_tall_flight" in optimum_flags(o, result.spec):
        clearance = o.metrics.max_height - o.model.touchdown_height
        s += (
            f" (its apex {_num(clearance)} m above its touchdown height, "
            f"{clearance / o.model.touchdown_height:.2g} times that height: far from the "
            "study's regime; flag optimum_tall_flight)"
        )
    unsettled = [n for n, o in rows if getattr(o, "settled", None) is False]
    if unsettled:
        s += "; not settled by the search for " + ", ".join(map(_leg, unsettled))
    if grazing:
        s += (
            "; left out: the fastest gait of "
            + ", ".join(map(_leg, grazing))
            + " barely leaves the ground (flag optimum_grazing)"
        )
    return s + "."


def conclude(result: StudyResult) -> Conclusions:
    """The conclusions of ``result``: a ranking per objective and the study's answer."""
    rankings = tuple(rank(obj, result) for obj in OBJECTIVES)
    answer = []
    firsts = []
    for r in rankings:
        if r.order:
            top = r.first
            v = r.values[top[0]]
            v_s = _share(v) if r.objective.key == "robustness" else _num(v)
            unit = "" if r.objective.unit == "1" else f" {r.objective.unit}"
            who = _leg(top[0]) if len(top) == 1 else f"{_legs_text(top)} (tied)"
            firsts.append(f"{r.objective.name.split(' (')[0]}: {who}, {v_s}{unit}")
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
