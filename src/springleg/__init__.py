"""springleg: spring-mass (SLIP-family) models for designing the legs of running robots.

Implements the study "The effect of leg design on robotic running gaits" (Kilevskaya, Clark and
Galloway, 2007): the conservative SLIP (eqs. 1-2), the damped clock-driven SLIP (eqs. 3-4),
and the C-leg rest-length (eq. 5) and stiffness (eq. 11) laws, with an exact, compiled hybrid
engine.

Examples
--------
>>> import springleg as sl
>>> cfg = sl.load_config("examples/edubot.toml")          # doctest: +SKIP
>>> res = sl.simulate(cfg.model, cfg.initial, strides=50)  # doctest: +SKIP
>>> res.outcome, res.strides["apex_height"]                # doctest: +SKIP
>>> res = sl.simulate(cfg.model, cfg.initial, 3, dense=True)  # doctest: +SKIP
>>> sl.animate(res, "gait.gif")                             # doctest: +SKIP
"""

from springleg._exports import lazy_exports
from springleg._version import __version__
from springleg.engine import (
    EventRecord,
    InitialState,
    Outcome,
    SimulationResult,
    SolverSettings,
    StrideTable,
    simulate,
)
from springleg.errors import ConfigError, SpringlegError
from springleg.io.config import Config, load_config, parse_config
from springleg.legs import (
    CLegRestLength,
    CLegToeRestLength,
    ConstantRestLength,
    ConstantStiffness,
    CosineStiffness,
    ElasticaLeg,
    LegLaw,
    PRBMLeg,
    SpringLeg,
)
from springleg.models import ClockDrivenSLIP, ConservativeSLIP, GaitRules

__all__ = [
    "CLegRestLength",
    "CLegToeRestLength",
    "ClockDrivenSLIP",
    "Config",
    "ConfigError",
    "ConservativeSLIP",
    "ConstantRestLength",
    "ConstantStiffness",
    "CosineStiffness",
    "ElasticaLeg",
    "EventRecord",
    "GaitRules",
    "InitialState",
    "LegLaw",
    "Outcome",
    "PRBMLeg",
    "SimulationResult",
    "SolverSettings",
    "SpringLeg",
    "SpringlegError",
    "StrideTable",
    "__version__",
    "animate",
    "frame_strip",
    "load_config",
    "parse_config",
    "phase_portraits",
    "return_map_figure",
    "simulate",
]

# the figures of a gait load matplotlib: imported the first time they are read
__getattr__, __dir__ = lazy_exports(
    __name__,
    {
        "animate": "springleg.plots.animation",
        "frame_strip": "springleg.plots.animation",
        "phase_portraits": "springleg.plots.phase",
        "return_map_figure": "springleg.plots.phase",
    },
    globals(),
)
