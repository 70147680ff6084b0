"""The effect of the contact parameters on the anchor's gait: one reading varied at a time."""

from __future__ import annotations

import dataclasses
import math

from springleg.anchor.params import AnchorParams
from springleg.anchor.run import simulate_anchor, steady_gait
from springleg.errors import SpringlegError

# (reading, values): solref's time constant and damping ratio, solimp's d0, friction, the
# physics step; each around the default of AnchorParams
DEFAULT_VARIATIONS: tuple[tuple[str, tuple[float, ...]], ...] = (
    ("solref_time", (0.0025, 0.005, 0.01, 0.02)),
    ("solref_damping", (0.5, 1.0, 2.0)),
    ("solimp_d0", (0.5, 0.9, 0.99)),
    ("friction", (0.3, 0.6, 1.0, 2.0)),
    ("timestep", (0.0005, 0.001, 0.002)),
)


def _with(params: AnchorParams, name: str, value: float) -> AnchorParams:
    if name == "solref_time":
        return dataclasses.replace(params, solref=(value, params.solref[1]))
    if name == "solref_damping":
        return dataclasses.replace(params, solref=(params.solref[0], value))
    if name == "solimp_d0":
        imp = params.solimp
        return dataclasses.replace(params, solimp=(value, max(imp[1], value), imp[2]))
    if name in ("friction", "timestep"):
        return dataclasses.replace(params, **{name: value})
    raise SpringlegError(
        f"cannot vary {name!r}: use solref_time, solref_damping, solimp_d0, friction or timestep"
    )


def contact_variation(
    model,
    initial,
    params: AnchorParams | None = None,
    *,
    variations=DEFAULT_VARIATIONS,
    seconds: float = 5.0,
) -> list[dict]:
    """Run the anchor once per value of each contact reading, the others at ``params``.

    Parameters
    ----------
    model : ClockDrivenSLIP
        The template.
    initial : InitialState
        The initial state.
    params : AnchorParams, optional
        The readings varied around (default ``AnchorParams()``).
    variations : sequence of (str, sequence of float)
        Reading names (``solref_time`` s, ``solref_damping`` 1, ``solimp_d0`` 1,
        ``friction`` 1, ``timestep`` s) and their values.
    seconds : float
        Motion per run (s); the steady gait is the last half of its strides.

    Returns
    -------
    list of dict
        One row per run: ``reading``, ``value``, ``outcome`` and the steady gait's
        ``speed``, ``apex_height``, ``stride_time``, ``duty_factor``, ``pitch_amplitude``,
        ``cost_of_transport`` (NaN where the run kept fewer than two strides), and
        ``cpu_real_time_factor``.
    """
    base = AnchorParams() if params is None else params
    rows = []
    for name, values in variations:
        for value in values:
            p = _with(base, name, float(value))
            r = simulate_anchor(model, initial, p, seconds=seconds)
            gait = steady_gait(r)
            row = {"reading": name, "value": float(value), "outcome": r.outcome.label}
            for key in (
                "speed",
                "apex_height",
                "stride_time",
                "duty_factor",
                "pitch_amplitude",
                "cost_of_transport",
            ):
                row[key] = gait.get(key, math.nan)
            row["cpu_real_time_factor"] = r.cpu_real_time_factor
            rows.append(row)
    return rows
