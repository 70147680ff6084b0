"""Named parameters for continuation and sweeps: one place that says what each name sets.

Names are SI and radians; a name ending in ``_deg`` is the same parameter in degrees.
``energy`` (J) and ``level_speed`` (m/s) are not model fields: they set the energy level of
the conservative model's reduced map, ``level_speed`` being the horizontal speed at an apex
of height l0 (the leg's length at touchdown) with that energy: E = M g l0 + M v^2 / 2.  It is
named apart from a gait's ``apex_speed`` and ``mean_speed``.
"""

from __future__ import annotations

import dataclasses
import math

from springleg._validate import short
from springleg.errors import SpringlegError

LEG_FIELDS = {
    "touchdown_angle": "rad",
    "stiffness": "N/m",
    "rest_length": "m",
    "radius": "m",
    "stiffness_decay": "1",
    "roll_speed": "m/s",
}
MODEL_FIELDS = {"mass": "kg", "gravity": "m/s^2", "damping": "N s/m", "sweep_rate": "rad/s"}
LEVEL_FIELDS = {"energy": "J", "level_speed": "m/s"}
PARAMETERS = {**LEG_FIELDS, **MODEL_FIELDS, **LEVEL_FIELDS}


def canonical(name: str) -> tuple[str, float]:
    """(SI name, factor from the given unit to SI) for ``name`` (``*_deg`` allowed)."""
    if name.endswith("_deg"):
        base = name[: -len("_deg")]
        if base in ("touchdown_angle",):
            return base, math.pi / 180.0
    if name in PARAMETERS:
        return name, 1.0
    if name == "speed":
        raise SpringlegError(
            "the parameter 'speed' is now 'level_speed' (the apex speed at an apex of height "
            "l0 on the energy level, apart from a gait's apex_speed and mean_speed)"
        )
    choices = ", ".join(sorted(PARAMETERS) + ["touchdown_angle_deg"])
    raise SpringlegError(f"unknown parameter {short(name)}: choose one of {choices}")


def check_applies(model, name: str) -> None:
    base, _ = canonical(name)
    if base in ("damping", "sweep_rate") and model.type_name != "clock-driven":
        raise SpringlegError(f"parameter {short(name)} applies to the clock-driven model only")
    if base in LEVEL_FIELDS and model.type_name != "conservative":
        raise SpringlegError(
            f"parameter {short(name)} sets the energy level of the conservative model only"
        )


def level_energy(model, name: str, value: float) -> float:
    """Energy (J) that an ``energy`` or ``level_speed`` parameter value stands for."""
    if name == "energy":
        return value
    l0 = model.leg.rest_length_at(-model.leg.touchdown_angle)
    return model.mass * model.gravity * l0 + 0.5 * model.mass * value * value


def with_parameter(model, name: str, value: float):
    """A copy of ``model`` with parameter ``name`` set to ``value`` (SI, or degrees for _deg).

    Level parameters (``energy``, ``level_speed``) leave the model unchanged; see
    :func:`level_energy`.  Raises ``SpringlegError`` (a ``ValueError``) with the reason when the
    value is impossible.
    """
    base, factor = canonical(name)
    check_applies(model, name)
    v = float(value) * factor
    if base in LEG_FIELDS:
        kw = {base: v}
        if base == "radius" and model.leg.rest_length_law == "constant":
            kw["rest_length"] = model.leg.rest_length
        return dataclasses.replace(model, leg=dataclasses.replace(model.leg, **kw))
    if base in MODEL_FIELDS:
        return dataclasses.replace(model, **{base: v})
    return model
