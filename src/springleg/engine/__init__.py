"""Hybrid simulation: settings, outcomes, event location, results."""

from springleg.engine.initial import InitialState
from springleg.engine.outcomes import Outcome
from springleg.engine.results import EventRecord, Samples, SimulationResult, StrideTable
from springleg.engine.settings import SolverSettings
from springleg.engine.simulate import simulate

__all__ = [
    "EventRecord",
    "InitialState",
    "Outcome",
    "Samples",
    "SimulationResult",
    "SolverSettings",
    "StrideTable",
    "simulate",
]
