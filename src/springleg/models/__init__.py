"""Hybrid models of running: parameters, state layouts, phases, flows, guards and resets.

Public API:

| name | what |
|---|---|
| ``ConservativeSLIP`` | the conservative SLIP (eqs. 1-2) |
| ``ClockDrivenSLIP`` | the damped clock-driven SLIP (eqs. 3-4) |
| ``GaitRules`` | what ends stance, the sweep limit, a low apex |
| ``HybridModel``, ``Guard`` | the protocol every model follows |
| ``Linearisable`` | what the exact Jacobian reads of a model |
| ``PoincareSection`` | the section a model's return map is taken on (``model.section``) |
| ``Flight``, ``ConservativeStance``, ``ClockStance``, ``ElasticaStance`` | state layouts |
| ``FLIGHT``, ``STANCE`` | phase names |
"""

from springleg._kernels.state import ClockStance, ConservativeStance, ElasticaStance, Flight
from springleg.models.base import (
    FLIGHT,
    STANCE,
    GaitRules,
    Guard,
    HybridModel,
    Linearisable,
    PoincareSection,
)
from springleg.models.clock import ClockDrivenSLIP
from springleg.models.conservative import ConservativeSLIP

__all__ = [
    "FLIGHT",
    "STANCE",
    "ClockDrivenSLIP",
    "ClockStance",
    "ConservativeSLIP",
    "ConservativeStance",
    "ElasticaStance",
    "Flight",
    "GaitRules",
    "Guard",
    "HybridModel",
    "Linearisable",
    "PoincareSection",
]
