"""The anchor: a sagittal-plane hexapod of the RHex family in MuJoCo, built from a template.

Reference: Full and Koditschek, "Templates and anchors: neuromechanical hypotheses of legged
locomotion on land", J. Exp. Biol. 202, 1999; Saranli, Buehler and Koditschek, "RHex: a
simple and highly mobile hexapod robot", Int. J. Robotics Research 20(7), 2001.  The readings
and their sources are in docs/anchor.md.

Public API:

- ``AnchorParams``: the readings the template does not have (body, clock, servo, contact).
- ``BuehlerClock``: the hip angle of a tripod against time (closed form).
- ``build_mjcf``, ``compile_model``, ``leg_geometry``, ``LegGeometry``: the MJCF.
- ``simulate_anchor``, ``AnchorResult``, ``AnchorSamples``, ``AnchorOutcome``,
  ``steady_gait``, ``clocks_for``: a run and its strides.
- ``contact_variation``: the gait under a table of contact parameters.
- ``flex_cantilever``: the C-leg as a MuJoCo elastic rod on the static cantilever (the check
  against ``springleg elastica``).

MuJoCo (``pip install 'springleg[anchor]'``) is imported on use.
"""

from springleg.anchor.clock import BuehlerClock
from springleg.anchor.model import LegGeometry, build_mjcf, compile_model, leg_geometry
from springleg.anchor.params import AnchorParams
from springleg.anchor.rod import flex_cantilever
from springleg.anchor.run import (
    AnchorOutcome,
    AnchorResult,
    AnchorSamples,
    clocks_for,
    simulate_anchor,
    steady_gait,
)
from springleg.anchor.variation import contact_variation

__all__ = [
    "AnchorOutcome",
    "AnchorParams",
    "AnchorResult",
    "AnchorSamples",
    "BuehlerClock",
    "LegGeometry",
    "build_mjcf",
    "clocks_for",
    "compile_model",
    "contact_variation",
    "flex_cantilever",
    "leg_geometry",
    "simulate_anchor",
    "steady_gait",
]
