"""Immutable results of a run, read by name."""

from __future__ import annotations

from dataclasses import dataclass
from types import MappingProxyType
from typing import Any

import numpy as np

from springleg._kernels import layout as L
from springleg.engine.outcomes import END_EVENTS, Outcome

# column name -> record index; the names are the public vocabulary of a stride
STRIDE_COLUMNS = (
    "apex_height",
    "apex_speed",
    "energy",
    "touchdown_time",
    "liftoff_time",
    "apex_time",
    "stance_time",
    "flight_time",
    "liftoff_event",
    "touchdown_leg_angle",
    "liftoff_leg_angle",
    "touchdown_vy",
    "liftoff_vx",
    "liftoff_vy",
    "max_compression",
    "touchdown_work",
    "motor_work",
    "damper_loss",
    "spring_work",
    "slide_work",
    "spring_energy_lost",
    "steps",
)
"""The per-stride quantities a run reports, in the order of ``strides.csv`` (the engine's
strides and the anchor's alike; SI units, angles in rad)."""

_COLUMNS = {
    "start_time": L.R_T_START,
    "touchdown_time": L.R_T_TD,
    "touchdown_x": L.R_X_TD,
    "touchdown_y": L.R_Y_TD,
    "touchdown_vx": L.R_VX_TD,
    "touchdown_vy": L.R_VY_TD,
    "touchdown_leg_angle": L.R_PHI_TD,
    "foot_x": L.R_FOOT_X,
    "liftoff_time": L.R_T_LO,
    "liftoff_x": L.R_X_LO,
    "liftoff_y": L.R_Y_LO,
    "liftoff_vx": L.R_VX_LO,
    "liftoff_vy": L.R_VY_LO,
    "liftoff_leg_angle": L.R_PHI_LO,
    "liftoff_length": L.R_R_LO,
    "liftoff_foot_x": L.R_X_FOOT_LO,
    "apex_time": L.R_T_APEX,
    "apex_x": L.R_X_APEX,
    "apex_height": L.R_Y_APEX,
    "apex_speed": L.R_VX_APEX,
    "energy_before_touchdown": L.R_E_TD_MINUS,
    "energy_after_touchdown": L.R_E_TD_PLUS,
    "liftoff_energy": L.R_E_LO,
    "energy": L.R_E_APEX,
    "motor_work": L.R_W_MOTOR,
    "damper_loss": L.R_W_DAMPER,
    "spring_work": L.R_W_SPRING,
    "slide_work": L.R_W_SLIDE,
    "spring_energy_lost": L.R_U_LO,
    "max_compression": L.R_MAX_COMPRESSION,
    "steps": L.R_STEPS,
    "rejected_steps": L.R_REJECTED,
    "event_iterations": L.R_EVENT_ITER,
}

UNITS = {
    "stride": "",
    "start_time": "s",
    "touchdown_time": "s",
    "liftoff_time": "s",
    "apex_time": "s",
    "stance_time": "s",
    "flight_time": "s",
    "touchdown_leg_angle": "rad",
    "liftoff_leg_angle": "rad",
    "apex_height": "m",
    "apex_speed": "m/s",
    "energy": "J",
}


_DERIVED = ("stance_time", "flight_time", "touchdown_work", "liftoff_event")


@dataclass(frozen=True)
class StrideTable:
    """Per-stride records as read-only columns (one entry per completed stride).

    Columns (``names``): touchdown, liftoff and apex times and states, ``stance_time``,
    ``flight_time``, ``touchdown_leg_angle`` and ``liftoff_leg_angle``, energies (J) and works (J:
    ``motor_work``, ``touchdown_work``, ``damper_loss``, ``spring_work``, ``slide_work``,
    ``spring_energy_lost``), ``max_compression`` (m), ``liftoff_event`` (how stance ended),
    and the stance integrator's statistics: ``steps`` (accepted), ``rejected_steps``,
    ``event_iterations`` (of the event locator).
    Columns are formed when first read.

    Angles (rad) follow one convention, the program's leg angle phi: the angle of the leg
    (hip to foot) from the vertical, negative while the foot is ahead of the hip; the columns
    say so in their names, ``*_leg_angle``, apart from the leg parameter ``touchdown_angle``
    (phi0, the magnitude of the angle of attack).  A leg that touches down at phi0 has
    ``touchdown_leg_angle`` = -phi0; a leg swept to the limit lifts off at
    ``liftoff_leg_angle`` = +sweep limit.  ``apex_speed`` is the
    horizontal speed at the apex (the mean speed of a gait is a metric of
    :mod:`springleg.analysis.metrics`, ``mean_speed``).

    Parameters
    ----------
    records : numpy.ndarray
        The engine's read-only record array, one row per stride in the kernel's record
        layout (built by the engine through :meth:`from_records`, not by hand).
    """

    records: np.ndarray

    @classmethod
    def from_records(cls, rec: np.ndarray) -> StrideTable:
        rec = np.array(rec, dtype=float, copy=True)
        rec.setflags(write=False)
        return cls(rec)

    def _column(self, name: str) -> np.ndarray:
        rec = self.records
        if name in _COLUMNS:
            return rec[:, _COLUMNS[name]]
        if name == "stance_time":
            col = rec[:, L.R_T_LO] - rec[:, L.R_T_TD]
        elif name == "flight_time":
            col = (rec[:, L.R_T_TD] - rec[:, L.R_T_START]) + (rec[:, L.R_T_APEX] - rec[:, L.R_T_LO])
        elif name == "touchdown_work":
            col = rec[:, L.R_E_TD_PLUS] - rec[:, L.R_E_TD_MINUS]
        elif name == "liftoff_event":
            col = np.array(
                [END_EVENTS.get(int(c), "none") for c in rec[:, L.R_END_EVENT]], dtype=object
            )
        else:
            raise KeyError(
                f"no stride column {name!r}; columns are: {', '.join(sorted(self.names))}"
            )
        col.setflags(write=False)
        return col

    def __getitem__(self, name: str) -> np.ndarray:
        return self._column(name)

    def __len__(self) -> int:
        return self.records.shape[0]

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(_COLUMNS) + _DERIVED

    @property
    def columns(self) -> MappingProxyType:
        return MappingProxyType({name: self._column(name) for name in self.names})

    def rows(self, names: tuple[str, ...] | None = None) -> list[dict[str, Any]]:
        """Every stride as a dict of plain Python values, ``names`` (default: all) in order.

        Each column is formed once and converted to Python values in one call, so the cost
        is linear in the number of strides.
        """
        names = self.names if names is None else tuple(names)
        lists = [self._column(name).tolist() for name in names]
        if "steps" in names:
            k = names.index("steps")
            lists[k] = [int(v) for v in lists[k]]
        return [dict(zip(names, values, strict=True)) for values in zip(*lists, strict=True)]

    def row(self, i: int) -> dict[str, Any]:
        """Stride ``i`` as a dict of plain Python values (formed from that stride alone)."""
        n = len(self)
        if isinstance(i, bool) or not isinstance(i, (int, np.integer)) or not -n <= i < n:
            raise IndexError(f"stride index {i!r} out of range for {n} strides")
        i = int(i) % n
        return StrideTable(self.records[i : i + 1]).rows()[0]


@dataclass(frozen=True)
class EventRecord:
    """All occurrences of one named event: times and body states (ground frame).

    Parameters
    ----------
    name : {"touchdown", "liftoff", "apex"}
        The event.
    time : numpy.ndarray
        Its times (s), one per completed stride.
    x, y : numpy.ndarray
        Body position there (m); ``y`` the height above the ground.
    vx, vy : numpy.ndarray
        Body velocity there (m/s).
    """

    name: str
    time: np.ndarray
    x: np.ndarray
    y: np.ndarray
    vx: np.ndarray
    vy: np.ndarray


@dataclass(frozen=True)
class Samples:
    """Dense samples for plots: time, position, velocity, phase (0 flight, 1 stance).

    Parameters
    ----------
    t : numpy.ndarray
        Sample times (s), every ``SolverSettings.sample_dt`` and at each event.
    x, y : numpy.ndarray
        Body position (m).
    vx, vy : numpy.ndarray
        Body velocity (m/s).
    phase : numpy.ndarray
        0 in flight, 1 in stance.
    foot_x : numpy.ndarray
        The foot's horizontal position (m; NaN in flight).
    """

    t: np.ndarray
    x: np.ndarray
    y: np.ndarray
    vx: np.ndarray
    vy: np.ndarray
    phase: np.ndarray
    foot_x: np.ndarray


@dataclass(frozen=True)
class FinalState:
    """Where the run ended: time, body state, and phase name.

    Parameters
    ----------
    t : float
        Time (s).
    x, y : float
        Body position (m).
    vx, vy : float
        Body velocity (m/s).
    phase : {"flight", "stance"}
        The phase the run ended in.
    """

    t: float
    x: float
    y: float
    vx: float
    vy: float
    phase: str


@dataclass(frozen=True)
class SimulationResult:
    """Outcome, stride records, final state and (optionally) dense samples of one run.

    Parameters
    ----------
    outcome : Outcome
        How the run ended (``Outcome.STRIDE_LIMIT`` is the normal end).
    strides : StrideTable
        One record per completed stride, read by column name.
    final : FinalState
        Where the run ended.
    model, initial, settings
        The model, initial state and engine settings the run used.
    samples : Samples, optional
        Dense samples (``simulate(..., dense=True)``), else None.
    """

    outcome: Outcome
    strides: StrideTable
    final: FinalState
    model: Any
    initial: Any
    settings: Any
    samples: Samples | None = None

    @property
    def n_strides(self) -> int:
        return len(self.strides)

    def event(self, name: str) -> EventRecord:
        """Occurrences of ``"touchdown"``, ``"liftoff"`` or ``"apex"`` in completed strides."""
        s = self.strides
        if name == "touchdown":
            return EventRecord(
                name,
                s["touchdown_time"],
                s["touchdown_x"],
                s["touchdown_y"],
                s["touchdown_vx"],
                s["touchdown_vy"],
            )
        if name == "liftoff":
            return EventRecord(
                name,
                s["liftoff_time"],
                s["liftoff_x"],
                s["liftoff_y"],
                s["liftoff_vx"],
                s["liftoff_vy"],
            )
        if name == "apex":
            zero = np.zeros(len(s))
            return EventRecord(
                name, s["apex_time"], s["apex_x"], s["apex_height"], s["apex_speed"], zero
            )
        raise KeyError(f"no event {name!r}; events are 'touchdown', 'liftoff', 'apex'")

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready summary: outcome, message, strides (one dict each), final state."""
        strides = self.strides.rows()
        for i, row in enumerate(strides, start=1):
            row["stride"] = i
        return {
            "outcome": self.outcome.label,
            "message": self.outcome.message,
            "strides_completed": self.n_strides,
            "strides": strides,
            "final": {
                "t": self.final.t,
                "x": self.final.x,
                "y": self.final.y,
                "vx": self.final.vx,
                "vy": self.final.vy,
                "phase": self.final.phase,
            },
        }
