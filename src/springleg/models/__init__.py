"""Hybrid models of running: parameters, state layouts, phases, flows, guards and resets."""

from springleg.models.base import FLIGHT, STANCE, GaitRules, Guard, HybridModel
from springleg.models.clock import ClockDrivenSLIP
from springleg.models.conservative import ConservativeSLIP

__all__ = [
    "FLIGHT",
    "STANCE",
    "ClockDrivenSLIP",
    "ConservativeSLIP",
    "GaitRules",
    "Guard",
    "HybridModel",
]
