"""Poincare return maps, written once over every model.

Sections
--------
``"apex"``: the state is (apex height, horizontal speed); the map runs one stride, apex to apex.
``"touchdown"``: the state is (vx, vy) at the instant of touchdown (the hip at the touchdown
height l0 cos(phi0)); the map runs touchdown to touchdown.  Flight is ballistic, so the
touchdown map is the apex map conjugated by the smooth change of coordinates
h = y_td + vy^2 / (2 g), v = vx: both have the same fixed points and multipliers.

The conservative model conserves energy, so its full map has a unit multiplier along the
energy direction.  ``ReturnMap(..., energy=E)`` restricts it to the level set E: the reduced
apex state is the height alone (speed sqrt(2 (E/M - g h))), the reduced touchdown state the
vertical velocity alone.  Reported multipliers are those of the reduced map.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import numpy as np

from springleg import _validate as v
from springleg.engine import kernels
from springleg.engine.batch import (
    THREAD_MIN,
    apex_map_batch,
    apex_map_groups,
    call_constants,
    threads,
)
from springleg.engine.outcomes import Outcome
from springleg.engine.settings import SolverSettings
from springleg.errors import SpringlegError
from springleg.models.base import HybridModel

SECTIONS = ("apex", "touchdown")


def analysis_settings() -> SolverSettings:
    """Tighter than the simulation default, so that maps are smooth to ~1e-13."""
    return SolverSettings(rtol=1e-12, atol=1e-14)


@dataclass(frozen=True)
class ReturnMap:
    """The Poincare map of ``model`` at ``section``, optionally on an energy level.

    Parameters
    ----------
    model : ConservativeSLIP or ClockDrivenSLIP
    section : {"apex", "touchdown"}
    energy : float, optional
        Restrict the conservative model to this energy (J); the state is then 1-D.
    settings : SolverSettings, optional
        Engine settings; default rtol = 1e-12, atol = 1e-14.
    strides : int
        Strides per application of the map (2 for period-two gaits).
    """

    model: HybridModel
    section: str = "apex"
    energy: float | None = None
    settings: SolverSettings = field(default_factory=analysis_settings)
    strides: int = 1

    def __post_init__(self) -> None:
        v.model(self.model)
        v.choice("section", self.section, SECTIONS)
        v.instance("settings", self.settings, SolverSettings, "a springleg.SolverSettings")
        v.whole("strides", self.strides, 1, 1000, "(strides per application of a map)")
        if self.energy is not None:
            if not self.model.section.energy_level:
                raise SpringlegError("an energy level applies to the conservative model only")
            e = v.finite("energy", self.energy)
            if not (math.isfinite(e) and e > 0):
                raise SpringlegError(f"energy must be > 0 J, got {v.short(self.energy)}")

    # ------------------------------------------------------------------ coordinates
    @property
    def dim(self) -> int:
        return 1 if self.energy is not None else 2

    @property
    def names(self) -> tuple[str, ...]:
        """Names of the section coordinates."""
        if self.section == "apex":
            return ("apex_height",) if self.energy is not None else ("apex_height", "apex_speed")
        return ("vy",) if self.energy is not None else ("vx", "vy")

    def to_apex_jacobian(self, x) -> np.ndarray:
        """d(apex height, speed)/d(section coordinates), shape (2, dim)."""
        a = self.to_apex(x)[0]
        g = self.model.gravity
        if self.section == "apex":
            return np.eye(2) if self.energy is None else np.array([[1.0], [-g / a[1]]])
        x = np.asarray(x, dtype=float).ravel()
        if self.energy is None:
            return np.array([[0.0, x[1] / g], [1.0, 0.0]])
        return np.array([[x[0] / g], [-x[0] / a[1]]])

    def from_apex_jacobian(self, a) -> np.ndarray:
        """d(section coordinates)/d(apex height, speed), shape (dim, 2)."""
        a = np.asarray(a, dtype=float).ravel()
        if self.section == "apex":
            return np.eye(2) if self.energy is None else np.array([[1.0, 0.0]])
        vy = self.from_apex(a)[0, -1]
        g = self.model.gravity
        if self.energy is None:
            return np.array([[0.0, 1.0], [g / vy, 0.0]])
        return np.array([[g / vy, 0.0]])

    def to_apex(self, x: np.ndarray) -> np.ndarray:
        """Section coordinates (n, dim) -> apex (height, speed) (n, 2); NaN where impossible."""
        x = np.asarray(x, dtype=float).reshape(-1, self.dim)
        m, g = self.model.mass, self.model.gravity
        y_td = self.model.touchdown_height
        if self.section == "apex":
            if self.energy is None:
                return x.copy()
            h = x[:, 0]
            with np.errstate(over="ignore", invalid="ignore"):
                v2 = 2.0 * (self.energy / m - g * h)
                return np.column_stack([h, np.where(v2 >= 0, np.sqrt(v2), np.nan)])
        # a huge touchdown speed overflows the height to inf: an impossible state, refused by
        # ``batch`` (numpy's warning is not a message to the user)
        with np.errstate(over="ignore", invalid="ignore"):
            if self.energy is None:
                vx, vy = x[:, 0], x[:, 1]
            else:
                vy = x[:, 0]
                vx2 = 2.0 * (self.energy / m - g * y_td) - vy**2
                vx = np.where(vx2 >= 0, np.sqrt(vx2), np.nan)
            h = np.where(vy < 0, y_td + vy**2 / (2.0 * g), np.nan)
        return np.column_stack([h, vx])

    def from_apex(self, a: np.ndarray) -> np.ndarray:
        """Apex (height, speed) (n, 2) -> section coordinates (n, dim)."""
        a = np.asarray(a, dtype=float).reshape(-1, 2)
        if self.section == "apex":
            return a[:, :1].copy() if self.energy is not None else a.copy()
        g, y_td = self.model.gravity, self.model.touchdown_height
        with np.errstate(invalid="ignore"):
            vy = -np.sqrt(2.0 * g * (a[:, 0] - y_td))
        vy = np.where(a[:, 0] > y_td, vy, np.nan)
        return vy[:, None] if self.energy is not None else np.column_stack([a[:, 1], vy])

    # ------------------------------------------------------------------ application
    def _states(self, x) -> np.ndarray:
        """``x`` as rows of section coordinates (n, dim); one-line error otherwise."""
        try:
            arr = np.asarray(x, dtype=float)
        except (TypeError, ValueError):
            raise SpringlegError(f"states must be numbers {self.names}, got {v.short(x)}") from None
        arr = arr.reshape(1) if arr.ndim == 0 else arr
        if arr.ndim > 2 or arr.size == 0 or arr.shape[-1] != self.dim:
            raise SpringlegError(
                f"a state of this map has {self.dim} coordinate(s) {self.names}, got shape "
                f"{arr.shape}: {v.short(x)}"
            )
        return arr.reshape(-1, self.dim)

    def batch(self, x: np.ndarray, params: np.ndarray | None = None):
        """Apply the map to each row of ``x`` (n, dim): returns (mapped (n, dim), codes (n,))."""
        apex = self.to_apex(self._states(x))
        bad = ~np.all(np.isfinite(apex), axis=1)
        safe = np.where(bad[:, None], [[1.0, 0.0]], apex)
        out, codes = apex_map_batch(
            self.model, safe, params=params, strides=self.strides, settings=self.settings
        )
        codes = np.where(bad, Outcome.NO_TOUCHDOWN.code, codes)
        mapped = self.from_apex(out)
        mapped[bad] = np.nan
        return mapped, codes

    def __call__(self, x) -> tuple[np.ndarray, Outcome]:
        """Apply the map to one state: returns (mapped state, outcome)."""
        x = self._states(x)
        if x.shape[0] != 1:
            raise SpringlegError(
                f"one state of {self.dim} coordinate(s) {self.names}, got {x.shape[0]}"
            )
        out, codes = self.batch(x)
        return out[0], Outcome.from_code(int(codes[0]))

    def residual(self, x) -> np.ndarray:
        """P(x) - x (NaN where the map is undefined)."""
        px, _ = self(x)
        return px - np.asarray(x, dtype=float)

    def energy_of(self, apex_height: float, apex_speed: float) -> float:
        return self.model.energy(0.0, apex_height, apex_speed, 0.0)


# the most states a batch runs in this thread by the direct calls of MapSet.batch (one
# compiled call per group); a larger one goes to apex_map_groups, in blocks that Ctrl-C
# can interrupt between
DIRECT_MAX = 4096


@dataclass(frozen=True)
class MapSet:
    """The return maps of many models (the points of a grid) at one section, applied in one
    batched call: each state carries the index of its map.

    Parameters
    ----------
    maps : sequence of ReturnMap
        Maps with the same section, strides and settings, all on an energy level or none
        (their states have one size).

    Notes
    -----
    A state of map ``k`` gives exactly what ``maps[k]`` gives it (the same packed parameters
    and settings reach the same compiled call), however the states are batched.

    What a compiled call takes once (the kernel's tags, the leg's table, the settings
    vector) is found once per group of maps here, not per call: a search makes thousands of
    small calls (a Newton step, a line-search halving), where preparing the call again
    would cost more than the strides.
    """

    maps: tuple[ReturnMap, ...]
    _groups: tuple = field(init=False, repr=False, compare=False)
    _calls: tuple = field(init=False, repr=False, compare=False)
    _params: tuple = field(init=False, repr=False, compare=False)
    _consts: np.ndarray = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        maps = tuple(self.maps)
        if not maps or not all(isinstance(m, ReturnMap) for m in maps):
            raise SpringlegError("maps must be a non-empty sequence of ReturnMap")
        first = maps[0]
        for m in maps[1:]:
            if (m.section, m.strides, m.settings, m.dim) != (
                first.section,
                first.strides,
                first.settings,
                first.dim,
            ):
                raise SpringlegError(
                    "the maps of a MapSet share section, strides, settings and energy levels"
                )
        object.__setattr__(self, "maps", maps)
        # states are grouped by everything a compiled call takes once (tags, table, packed
        # size; the settings vector is the maps' shared settings'): the maps of one leg law
        # share a call whatever their parameters
        keys: dict = {}
        group = np.empty(len(maps), dtype=np.int64)
        params = []
        calls: list[tuple] = []
        for k, m in enumerate(maps):
            P = m.model.pack()
            tags, T, S = call_constants(m.model, m.settings)
            # tags are named tuples: their classes are the choice (equal codes of two
            # families must not meet in one call)
            key = (tuple((type(t), t) for t in tags), id(T), P.size)  # S: the shared settings
            group[k] = keys.setdefault(key, len(keys))
            if group[k] == len(calls):
                calls.append((tags, T, S))
            params.append(P)
        object.__setattr__(self, "_calls", tuple(calls))
        reps: dict[int, int] = {}
        members: dict[int, list[int]] = {}
        pos = np.empty(len(maps), dtype=np.int64)
        for k, g in enumerate(group):
            reps.setdefault(int(g), k)
            pos[k] = len(members.setdefault(int(g), []))
            members[int(g)].append(k)
        object.__setattr__(self, "_groups", (group, tuple(reps[g] for g in range(len(keys)))))
        # each group's packed parameters as one array, row pos[k] for map k
        stacked = tuple(np.stack([params[k] for k in members[g]]) for g in range(len(keys)))
        object.__setattr__(self, "_params", (stacked, pos))
        consts = np.array(
            [
                (
                    m.model.mass,
                    m.model.gravity,
                    m.model.touchdown_height,
                    m.energy if m.energy is not None else np.nan,
                )
                for m in maps
            ]
        )
        object.__setattr__(self, "_consts", consts)

    def __len__(self) -> int:
        return len(self.maps)

    def with_settings(self, settings: SolverSettings) -> MapSet:
        """The same maps (models, section, energy levels, strides) under other solver
        settings: a search's cheaper first pass at a looser tolerance, say."""
        return MapSet(tuple(replace(m, settings=settings) for m in self.maps))

    @property
    def touchdown_heights(self) -> np.ndarray:
        """The touchdown height (m) of each map's model."""
        return self._consts[:, 2].copy()

    @property
    def dim(self) -> int:
        return self.maps[0].dim

    def to_apex(self, which: np.ndarray, x: np.ndarray) -> np.ndarray:
        """:meth:`ReturnMap.to_apex` of each row ``x[i]`` by the map ``which[i]``."""
        which = np.asarray(which, dtype=np.int64).ravel()
        x = np.asarray(x, dtype=float).reshape(-1, self.dim)
        m, g, y_td, energy = self._consts[which].T
        on_level = self.maps[0].energy is not None
        with np.errstate(over="ignore", invalid="ignore"):
            if self.maps[0].section == "apex":
                if not on_level:
                    return x.copy()
                h = x[:, 0]
                v2 = 2.0 * (energy / m - g * h)
                return np.column_stack([h, np.where(v2 >= 0, np.sqrt(v2), np.nan)])
            if on_level:
                vy = x[:, 0]
                vx2 = 2.0 * (energy / m - g * y_td) - vy**2
                vx = np.where(vx2 >= 0, np.sqrt(vx2), np.nan)
            else:
                vx, vy = x[:, 0], x[:, 1]
            h = np.where(vy < 0, y_td + vy**2 / (2.0 * g), np.nan)
        return np.column_stack([h, vx])

    def from_apex(self, which: np.ndarray, a: np.ndarray) -> np.ndarray:
        """:meth:`ReturnMap.from_apex` of each row ``a[i]`` by the map ``which[i]``."""
        which = np.asarray(which, dtype=np.int64).ravel()
        a = np.asarray(a, dtype=float).reshape(-1, 2)
        if self.maps[0].section == "apex":
            return a[:, :1].copy() if self.dim == 1 else a.copy()
        _, g, y_td, _ = self._consts[which].T
        with np.errstate(invalid="ignore"):
            vy = -np.sqrt(2.0 * g * (a[:, 0] - y_td))
        vy = np.where(a[:, 0] > y_td, vy, np.nan)
        return vy[:, None] if self.dim == 1 else np.column_stack([a[:, 1], vy])

    def batch(self, which, x) -> tuple[np.ndarray, np.ndarray]:
        """Apply map ``which[i]`` to state ``x[i]``: returns (mapped (n, dim), codes (n,))."""
        which = np.asarray(which, dtype=np.int64).ravel()
        x = np.asarray(x, dtype=float).reshape(-1, self.dim)
        if which.size != x.shape[0]:
            raise SpringlegError(f"{which.size} map indices for {x.shape[0]} states")
        # apex states are the section's own: no change of coordinates either way
        plain = self.maps[0].section == "apex" and self.dim == 2
        apex = x if plain else self.to_apex(which, x)
        bad = ~np.isfinite(apex).all(axis=1)
        anybad = bool(bad.any())
        safe = np.where(bad[:, None], [[1.0, 0.0]], apex) if anybad else apex
        group, reps = self._groups
        stacked, pos = self._params
        first = self.maps[0]
        n = x.shape[0]
        if n <= DIRECT_MAX and (n < THREAD_MIN or threads() == 1):
            out, codes = self._direct(which, safe, group, stacked, pos, int(first.strides))
        else:
            # states sorted by group: each group's states and parameters are one slice
            gw = group[which]
            order = np.argsort(gw, kind="stable")
            gs, ws, states = gw[order], which[order], safe[order]
            edges = np.flatnonzero(np.diff(gs)) + 1
            starts = np.concatenate([[0], edges]) if gs.size else np.empty(0, dtype=np.int64)
            ends = np.concatenate([edges, [gs.size]]) if gs.size else np.empty(0, dtype=np.int64)
            jobs = []
            for a, b in zip(starts, ends, strict=True):
                g = int(gs[a])
                jobs.append((self.maps[reps[g]].model, states[a:b], stacked[g][pos[ws[a:b]]]))
            done = apex_map_groups(jobs, strides=first.strides, settings=first.settings)
            out = np.empty((n, 2))
            codes = np.empty(n, dtype=np.int64)
            if done:
                out[order] = np.concatenate([o for o, _ in done])
                codes[order] = np.concatenate([c for _, c in done])
        if anybad:
            codes[bad] = Outcome.NO_TOUCHDOWN.code
        mapped = out if plain else self.from_apex(which, out)
        if anybad:
            mapped[bad] = np.nan
        return mapped, codes

    def _direct(self, which, states, group, stacked, pos, strides: int):
        """The batch in this thread: one compiled call per group of maps, made here with the
        group's constants (the arguments ``apex_map_groups`` would prepare for it)."""
        n = which.size
        out = np.empty((n, 2))
        codes = np.empty(n, dtype=np.int64)
        if n == 0:
            return out, codes
        gw = group[which]
        with np.errstate(all="ignore"):  # overflows are outcomes
            if len(self._calls) == 1 or (gw == gw[0]).all():
                (fam, law, method), T, S = self._calls[int(gw[0])]
                P = stacked[int(gw[0])][pos[which]]
                st = np.ascontiguousarray(states)
                kernels.apex_map(fam, law, method, P, T, S, st, strides, out, codes)
                return out, codes
            order = np.argsort(gw, kind="stable")
            gs, ws, st = gw[order], which[order], states[order]
            edges = np.flatnonzero(np.diff(gs)) + 1
            bounds = [0, *edges.tolist(), n]
            sout = np.empty((n, 2))
            scodes = np.empty(n, dtype=np.int64)
            for a, b in zip(bounds[:-1], bounds[1:], strict=True):
                g = int(gs[a])
                (fam, law, method), T, S = self._calls[g]
                P = stacked[g][pos[ws[a:b]]]
                kernels.apex_map(
                    fam, law, method, P, T, S, st[a:b], strides, sout[a:b], scodes[a:b]
                )
        out[order], codes[order] = sout, scodes
        return out, codes
