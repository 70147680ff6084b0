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
# where each leg parameter lives: (attribute of the leg holding a law, or "" for the leg
# itself; the field), tried in order; the value is set by dataclasses.replace on that object
LEG_PATHS: dict[str, tuple[tuple[str, str], ...]] = {
    "touchdown_angle": (("", "touchdown_angle"),),
    "roll_speed": (("", "roll_speed"),),
    "stiffness": (("stiffness", "stiffness"),),
    "stiffness_decay": (("stiffness", "decay"),),
    "rest_length": (("rest_length", "length"),),
    "radius": (("rest_length", "radius"), ("", "radius")),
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


def _has_field(obj, name: str) -> bool:
    return dataclasses.is_dataclass(obj) and name in {f.name for f in dataclasses.fields(obj)}


def _leg_target(leg, base: str):
    """(attribute of the leg, law object, field) that parameter ``base`` sets, or None."""
    for attr, fld in LEG_PATHS[base]:
        obj = getattr(leg, attr, None) if attr else leg
        if obj is not None and _has_field(obj, fld):
            return attr, obj, fld
    return None


def check_applies(model, name: str) -> None:
    base, _ = canonical(name)
    if base in MODEL_FIELDS and not _has_field(model, base):
        raise SpringlegError(f"parameter {short(name)} applies to the clock-driven model only")
    if base in LEG_FIELDS and _leg_target(model.leg, base) is None:
        raise SpringlegError(
            f"parameter {short(name)} does not apply to this leg ({_describe(model.leg)}): "
            "choose a parameter of its laws"
        )
    if base in LEVEL_FIELDS and not model.section.energy_level:
        raise SpringlegError(
            f"parameter {short(name)} sets the energy level of the conservative model only"
        )


def _describe(leg) -> str:
    parts = [getattr(leg, a, None) for a in ("rest_length", "stiffness")]
    laws = [type(p).__name__ for p in parts if dataclasses.is_dataclass(p)]
    return type(leg).__name__ + (f" of {' and '.join(laws)}" if laws else "")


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

    Parameters
    ----------
    model : ConservativeSLIP or ClockDrivenSLIP
        The model to copy.
    name : str
        A name of ``PARAMETERS``, or its ``_deg`` form for an angle in degrees.
    value : float
        The new value, in the name's unit.

    Returns
    -------
    ConservativeSLIP or ClockDrivenSLIP
        The copy (``dataclasses.replace``; the model itself is unchanged).

    Raises
    ------
    SpringlegError
        An unknown name, one that does not apply to the model, or an impossible value.
    """
    base, factor = canonical(name)
    check_applies(model, name)
    v = float(value) * factor
    if base in LEG_FIELDS:
        attr, obj, fld = _leg_target(model.leg, base)
        new = dataclasses.replace(obj, **{fld: v})
        leg = dataclasses.replace(model.leg, **{attr: new}) if attr else new
        return dataclasses.replace(model, leg=leg)
    if base in MODEL_FIELDS:
        return dataclasses.replace(model, **{base: v})
    return model
