"""Hybrid simulation: settings, outcomes, event location, results.

Public API:

| name | what |
|---|---|
| ``simulate`` | run strides of a model from an initial state |
| ``InitialState`` | where a run starts (apex or touchdown section) |
| ``SolverSettings`` | tolerances and step limits of the engine |
| ``Outcome`` | how a run ended (``stride_limit``, ``fell``, ...) |
| ``SimulationResult``, ``StrideTable``, ``EventRecord``, ``Samples``, ``FinalState`` | results |
| ``apex_map_batch`` | the apex-to-apex map of many states in one compiled call |
| ``simulate_reference``, ``ReferenceResult`` | the independent scipy path |

``apex_map_batch``, ``simulate_reference`` and ``ReferenceResult`` are imported on first use.
"""

from springleg._exports import lazy_exports
from springleg.engine.initial import InitialState
from springleg.engine.outcomes import Outcome
from springleg.engine.results import (
    EventRecord,
    FinalState,
    Samples,
    SimulationResult,
    StrideTable,
)
from springleg.engine.settings import SolverSettings
from springleg.engine.simulate import simulate

__all__ = [
    "EventRecord",
    "FinalState",
    "InitialState",
    "Outcome",
    "ReferenceResult",
    "Samples",
    "SimulationResult",
    "SolverSettings",
    "StrideTable",
    "apex_map_batch",
    "simulate",
    "simulate_reference",
]

# the reference path imports scipy.integrate, the batch path its own kernels: on use only
__getattr__, __dir__ = lazy_exports(
    __name__,
    {
        "ReferenceResult": f"{__name__}.reference",
        "simulate_reference": f"{__name__}.reference",
        "apex_map_batch": f"{__name__}.batch",
    },
    globals(),
)
