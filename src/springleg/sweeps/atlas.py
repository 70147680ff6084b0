"""The design atlas: periodic gaits over an N-D grid of parameters, computed chunk by chunk.

The atlas generalises the stability map (:mod:`springleg.sweeps.stability`) to any number of
axes, a categorical ``leg`` axis among them, and to grids too large for memory.  The grid is
cut into chunks (blocks of consecutive values along each axis); a chunk is the unit of work
and of storage: :func:`compute_chunk` returns its arrays, :func:`run_atlas` computes the
chunks still missing on an executor (this process, a pool of processes, or a dask.distributed
cluster) and hands each to a callback as it finishes, so memory is bounded by the chunks in
flight (at most ``IN_FLIGHT`` per worker, each released once handed over), not by the grid.
The store (zarr, written by :mod:`springleg.io.atlas`) is the callback's business: this
layer writes no file.

Seeds.  Within a chunk the points are taken line by line along the last (fastest) axis, all
lines of the chunk at once (each step of the search one batched call of the compiled maps):
a point whose neighbour before it on its line has a gait starts Newton from that gait
(continuation, seed ``neighbour``); a point without one, or whose Newton from it fails,
falls back to the search the stability map makes without a neighbour (seed ``mesh``): the
mesh search of the energy level for the conservative model (every fixed point, the most
stable reported); for the clock-driven model Newton from the config's initial state with
settling strides, then a coarse mesh of apex states whose bracketing cells seed Newton.
Where the continued branch and another gait coexist, the atlas follows the branch.
"""

from __future__ import annotations

import itertools
import math
import os
import sys
import time
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass, field

import numpy as np

from springleg import _validate as v
from springleg._progress import Progress, report
from springleg.analysis.fixedpoints import TOL as FIXED_POINT_TOL
from springleg.analysis.fixedpoints import find_fixed_point_batch, newton_fixed_points
from springleg.analysis.metrics import gait_metrics
from springleg.analysis.parameters import (
    LEVEL_FIELDS,
    PARAMETERS,
    canonical,
    check_applies,
)
from springleg.analysis.returnmap import MapSet, ReturnMap, analysis_settings
from springleg.engine.batch import load_kernels, release_threads, set_threads, thread_limit
from springleg.engine.outcomes import Outcome
from springleg.errors import SpringlegError
from springleg.limits import MAX_ATLAS_POINTS, MAX_AXIS_POINTS, MAX_MESH_POINTS
from springleg.sweeps.stability import (
    CLASSES,
    _best,
    _conservative_points,
    _point_model,
    _pool,
    _stop_pool,
)

FORMAT = 2  # the store's format (attrs["format"]), raised when the schema changes
EXECUTORS = ("serial", "processes", "dask")
AXIS_KINDS = ("linear", "log", "list")
LEG_AXIS = "leg"
STAGE = "atlas points"  # the stage run_atlas reports its progress under
# grid points of a default chunk: seconds of work, long next to a task's scheduling; more
# lines of the fastest axis in a chunk share each batched call of the search
CHUNK_POINTS = 2048
# Newton iterations of a search: from a neighbour or a mesh cell a gait converges in a few;
# a seed that needs more is far from any (each iteration costs a batched call)
MAX_ITER = 10
# halvings of a Newton step its line search tries (the stability map's 30 reach 1e-9 of a
# step; a seed that needs less than 1/4096 of its step is far from a gait)
MAX_HALVINGS = 12
TOL = FIXED_POINT_TOL  # the residual max|P(x) - x| of a gait: the fixed-point searches' own
STATE = ("y", "x_dot")  # the apex state's components: height (m), horizontal speed (m/s)
# the flag of a point whose chunk no run has stored yet: the last code of every flag
# variable, and its zarr fill value (a store is created as metadata only)
NOT_COMPUTED = "not_computed"
SEEDS = ("neighbour", "mesh", "none", NOT_COMPUTED)
OUTCOMES = ("periodic", *(o.label for o in Outcome), "skipped", NOT_COMPUTED)
"""``outcome`` codes: a gait, else the outcome of a stride from the config's initial state
(``stride_limit``: the strides run, no gait found), ``skipped`` for impossible parameters,
``not_computed`` where the chunk is not stored yet (an unfinished run)."""
GAIT_CLASSES = (*CLASSES, NOT_COMPUTED)
"""``gait_class`` codes of the store: the stability map's classes (``none`` also for a
skipped point, which has no gait and did not fall), ``not_computed`` as for ``outcome``."""

# name -> (unit, long name) of each float variable over the axes
FLOATS = {
    "spectral_radius": ("1", "largest multiplier modulus of the gait"),
    "mean_speed": ("m/s", "mean forward speed over the stride"),
    "apex_speed": ("m/s", "horizontal speed at the apex"),
    "apex_height": ("m", "apex height of the hip"),
    "cost_of_transport": ("1", "actuator work / (M g stride length)"),
    "duty_factor": ("1", "stance time / stride time"),
    "stance_time": ("s", "stance time"),
    "stride_time": ("s", "stride time, apex to apex"),
}


def default_chunk(names, shape, given=None) -> tuple[int, ...]:
    """Values per chunk along each axis: those ``given`` (0 or None: by the rule), the
    others by the one rule of the atlas: the last axis first, each as many values as fit in
    ``CHUNK_POINTS`` points less what the given sizes take, a ``leg`` axis one value (a
    chunk runs one leg's laws).

    Parameters
    ----------
    names : sequence of str
        The axes' names, in order.
    shape : sequence of int
        The axes' lengths.
    given : sequence of int, optional
        A size per axis, 0 where the rule chooses (default: all 0).

    Returns
    -------
    tuple of int
    """
    out = [int(c) for c in (given or (0,) * len(shape))]
    room = max(1, CHUNK_POINTS // math.prod(c for c in out if c))
    for k in range(len(shape) - 1, -1, -1):
        if out[k] == 0:
            out[k] = 1 if names[k] == LEG_AXIS else max(1, min(int(shape[k]), room))
            room = max(1, room // out[k])
    return tuple(out)


@dataclass(frozen=True)
class AtlasAxis:
    """One axis of an atlas: a parameter name and its values, in order.

    Parameters
    ----------
    name : str
        A parameter of ``springleg.analysis.PARAMETERS`` (or ``touchdown_angle_deg``), or
        ``"leg"`` for the categorical axis over the spec's leg tables.
    values : tuple of float, or tuple of str for ``leg``
        The values, in the parameter's unit (SI, or degrees), distinct.
    kind : {"linear", "log", "list"}
        How the values were given (for the record).

    Raises
    ------
    SpringlegError
        An unknown name, fewer than 1 or more than ``MAX_AXIS_POINTS`` values, values that
        are not finite numbers (names for ``leg``), repeated values.
    """

    name: str
    values: tuple
    kind: str = "list"

    def __post_init__(self) -> None:
        v.instance("axis name", self.name, str, "a parameter name such as 'stiffness'")
        v.choice(f"axis {self.name}: kind", self.kind, AXIS_KINDS)
        if self.name != LEG_AXIS:
            canonical(self.name)
        vals = tuple(self.values)
        if not 1 <= len(vals) <= MAX_AXIS_POINTS:
            raise SpringlegError(
                f"axis {self.name}: needs 1 to {MAX_AXIS_POINTS:,} values "
                f"(springleg.limits.MAX_AXIS_POINTS), got {len(vals):,}"
            )
        if self.name == LEG_AXIS:
            if not all(isinstance(x, str) and x for x in vals):
                raise SpringlegError(
                    f"axis leg: values must be names of [legs.NAME] tables, got {v.short(vals)}"
                )
        else:
            bad = [x for x in vals if not (v.is_number(x) and math.isfinite(float(x)))]
            if bad:
                raise SpringlegError(
                    f"axis {self.name}: values must be finite numbers, got {v.short(bad[0])}"
                )
            vals = tuple(float(x) for x in vals)
        if len(set(vals)) != len(vals):
            raise SpringlegError(f"axis {self.name}: values repeat; give each once")
        object.__setattr__(self, "values", vals)

    @property
    def units(self) -> str:
        """The values' unit (``""`` for ``leg``)."""
        if self.name == LEG_AXIS:
            return ""
        return "deg" if self.name.endswith("_deg") else PARAMETERS[canonical(self.name)[0]]

    def __len__(self) -> int:
        return len(self.values)


def linear_axis(name: str, start: float, stop: float, num: int) -> AtlasAxis:
    """``num`` values from ``start`` to ``stop``, evenly spaced (inclusive).

    Parameters
    ----------
    name : str
        The parameter.
    start, stop : float
        The ends, in the parameter's unit.
    num : int
        The count, >= 1 (1: ``start`` alone, which must equal ``stop``).

    Returns
    -------
    AtlasAxis
    """
    return AtlasAxis(name, tuple(_range(name, start, stop, num, log=False)), "linear")


def log_axis(name: str, start: float, stop: float, num: int) -> AtlasAxis:
    """``num`` values from ``start`` to ``stop`` evenly spaced in the logarithm (both > 0).

    Parameters
    ----------
    name : str
        The parameter.
    start, stop : float
        The ends (> 0), in the parameter's unit.
    num : int
        The count, >= 1.

    Returns
    -------
    AtlasAxis
    """
    return AtlasAxis(name, tuple(_range(name, start, stop, num, log=True)), "log")


def _range(name, start, stop, num, *, log: bool) -> np.ndarray:
    for end in (start, stop):
        if not (v.is_number(end) and math.isfinite(float(end))):
            raise SpringlegError(f"axis {name}: ends must be finite numbers, got {v.short(end)}")
    num = v.whole(f"axis {name}: num", num, 1, MAX_AXIS_POINTS, "(MAX_AXIS_POINTS)")
    if num == 1 and start != stop:
        raise SpringlegError(f"axis {name}: one value needs START = STOP, got {start}:{stop}")
    if num > 1 and not start < stop:
        raise SpringlegError(
            f"axis {name}: range {start:g}:{stop:g} is reversed or empty; give START < STOP"
        )
    if log:
        if not (start > 0 and stop > 0):
            raise SpringlegError(f"axis {name}: a log range needs ends > 0, got {start}:{stop}")
        return np.geomspace(float(start), float(stop), num)
    return np.linspace(float(start), float(stop), num)


@dataclass(frozen=True)
class AtlasSpec:
    """What an atlas computes: the models, the axes, the search and the chunks.

    Made by ``springleg.io.atlas.read_spec`` from a spec file, or directly.

    Parameters
    ----------
    model : ConservativeSLIP or ClockDrivenSLIP
        The base config's model (the grid's parameters are applied to it).
    guess : (float, float)
        Apex height (m) and speed (m/s) of the base config's initial state: the search's
        start without a neighbour, and the conservative model's energy level unless an axis
        sets it.
    axes : tuple of AtlasAxis
        The grid's axes in order, the last varying fastest.
    legs : mapping of str to model, optional
        The models of the ``leg`` axis's values (the base config with its ``[leg]`` table
        replaced), needed when an axis is ``leg``.
    settings : SolverSettings, optional
        Engine settings of the maps (default ``returnmap.analysis_settings()``).
    chunk : tuple of int, optional
        Values per chunk along each axis, 0 where :func:`default_chunk`'s rule chooses
        (default: all by the rule: the last axis whole, up to ``CHUNK_POINTS`` points,
        then the axes before it).
    mesh : int
        Apex heights of the conservative model's mesh search (>= 3).
    mesh_2d : int
        Points per coordinate of the clock-driven model's mesh of apex states (>= 2).
    jacobian : {"fd", "exact"}
        How the multipliers are formed.
    text : str
        The spec's text as given (the store keeps it).
    base_config : str
        The base config's text (the store keeps it).
    warnings : tuple of str
        Keys of the base config or a leg table that have no effect, one line each, for the
        caller to show (``springleg.io.config.Config.warnings``).

    Raises
    ------
    SpringlegError
        No axis, an axis twice, a parameter that does not apply to a model, a value that
        makes an impossible model on its own, a leg axis without its legs (or legs without
        the axis), more than ``MAX_ATLAS_POINTS`` points, a chunk shape that does not fit.
    """

    model: object
    guess: tuple
    axes: tuple
    legs: Mapping = field(default_factory=dict)
    settings: object = None
    chunk: tuple | None = None
    mesh: int = 24
    mesh_2d: int = 6
    jacobian: str = "fd"
    text: str = ""
    base_config: str = ""
    warnings: tuple = ()

    def __post_init__(self) -> None:
        v.model(self.model)
        guess = v.vector("guess", self.guess, 2, "(apex height m, apex speed m/s)")
        object.__setattr__(self, "guess", (float(guess[0]), float(guess[1])))
        axes = tuple(self.axes)
        if not axes or not all(isinstance(a, AtlasAxis) for a in axes):
            raise SpringlegError("an atlas needs at least one axis (AtlasAxis)")
        object.__setattr__(self, "axes", axes)
        bases = [LEG_AXIS if a.name == LEG_AXIS else canonical(a.name)[0] for a in axes]
        for b in bases:
            if bases.count(b) > 1:
                raise SpringlegError(f"two axes set the parameter {b!r}: keep one")
        levels = [a.name for a, b in zip(axes, bases, strict=True) if b in LEVEL_FIELDS]
        if len(levels) > 1:
            raise SpringlegError(
                f"the axes {levels[0]!r} and {levels[1]!r} both set the energy level: keep one"
            )
        settings = v.settings(self.settings) or analysis_settings()
        object.__setattr__(self, "settings", settings)
        v.choice("jacobian", self.jacobian, ("fd", "exact"))
        v.whole("mesh", self.mesh, 3, MAX_MESH_POINTS, "(springleg.limits.MAX_MESH_POINTS)")
        v.whole("mesh_2d", self.mesh_2d, 2, 1000, "(points per coordinate)")
        legs = dict(self.legs or {})
        leg_axis = next((a for a in axes if a.name == LEG_AXIS), None)
        if leg_axis is None and legs:
            raise SpringlegError(
                "the spec gives [legs] tables but no axis 'leg': add leg = [names] to [axes]"
            )
        if leg_axis is not None:
            missing = [name for name in leg_axis.values if name not in legs]
            if missing:
                raise SpringlegError(
                    f"axis leg: no [legs.{missing[0]}] table; the legs are "
                    + (", ".join(sorted(legs)) or "none")
                )
            legs = {name: legs[name] for name in leg_axis.values}
            for name, m in legs.items():
                v.model(m)
                if m.section.energy_level != self.model.section.energy_level:
                    raise SpringlegError(f"leg {name!r}: changes the model type; keep [model]")
        object.__setattr__(self, "legs", legs)
        total = math.prod(len(a) for a in axes)
        if total > MAX_ATLAS_POINTS:
            raise SpringlegError(
                f"the atlas has {total:,} points, more than {MAX_ATLAS_POINTS:,} "
                "(springleg.limits.MAX_ATLAS_POINTS): use fewer values"
            )
        for name, m in self._models():
            where = f" (leg {name!r})" if name else ""
            for a in axes:
                if a.name == LEG_AXIS:
                    continue
                try:
                    check_applies(m, a.name)
                    for x in {a.values[0], a.values[-1]}:
                        _point_model(m, None, [(a.name, x)])
                except SpringlegError as exc:
                    raise SpringlegError(f"axis {a.name}{where}: {exc}") from None
        if self.model.section.energy_level and not levels:
            v.derived("the energy level", self.model.energy(0.0, *self.guess, 0.0), "the guess")
        object.__setattr__(self, "chunk", self._chunk_shape(self.chunk))

    # ------------------------------------------------------------------ the grid
    def _models(self):
        return list(self.legs.items()) if self.legs else [("", self.model)]

    def _chunk_shape(self, chunk) -> tuple[int, ...]:
        shape = self.shape
        if chunk is None:
            chunk = (0,) * len(shape)
        chunk = tuple(chunk)
        if len(chunk) != len(shape):
            raise SpringlegError(
                f"chunk gives {len(chunk)} sizes for {len(shape)} axes: one per axis"
            )
        for a, c, n in zip(self.axes, chunk, shape, strict=True):
            if c == 0:
                continue  # by the default rule
            v.whole(f"chunk of axis {a.name}", c, 1, n, f"(the axis has {n} values)")
            if a.name == LEG_AXIS and c != 1:
                raise SpringlegError(
                    f"chunk of axis leg must be 1, got {c}: a chunk runs one leg's laws"
                )
        return default_chunk(tuple(a.name for a in self.axes), shape, chunk)

    @property
    def dims(self) -> tuple[str, ...]:
        return tuple(a.name for a in self.axes)

    @property
    def shape(self) -> tuple[int, ...]:
        return tuple(len(a) for a in self.axes)

    @property
    def size(self) -> int:
        return math.prod(self.shape)

    @property
    def chunk_grid(self) -> tuple[int, ...]:
        """Chunks along each axis."""
        return tuple(-(-n // c) for n, c in zip(self.shape, self.chunk, strict=True))

    @property
    def n_chunks(self) -> int:
        return math.prod(self.chunk_grid)

    @property
    def multipliers(self) -> int:
        """Multipliers of a gait: 1 on the conservative model's energy level, else 2."""
        return self.model.section_dimension

    def chunk_slices(self, cid: int) -> tuple[slice, ...]:
        """The index ranges of chunk ``cid`` (C order over :attr:`chunk_grid`)."""
        v.whole("chunk", cid, 0, self.n_chunks - 1, "(a chunk of the atlas)")
        idx = np.unravel_index(int(cid), self.chunk_grid)
        return tuple(
            slice(int(i) * c, min((int(i) + 1) * c, n))
            for i, c, n in zip(idx, self.chunk, self.shape, strict=True)
        )

    def line(self, index: Iterable[int], along: slice) -> list:
        """:meth:`point` at the indices ``along`` the last axis, the others at ``index``:
        the line's parameters applied once, then each value of the last axis (the order of
        :meth:`point`)."""
        index = tuple(int(i) for i in index)
        last = self.axes[-1]
        if last.name == LEG_AXIS:
            return [self.point((*index, j)) for j in range(along.start, along.stop)]
        head = self.point((*index, 0), last=False)
        if head is None:
            return [None] * (along.stop - along.start)
        model, level = head
        out = []
        for j in range(along.start, along.stop):
            try:
                out.append(_point_model(model, level, [(last.name, last.values[j])]))
            except SpringlegError:
                out.append(None)
        return out

    def point(self, index: Iterable[int], *, last: bool = True):
        """(model, energy level or None) at the grid index, or None where impossible
        (``last=False``: the last axis's parameter not applied)."""
        index = tuple(int(i) for i in index)
        model = self.model
        pairs = []
        axes = self.axes if last else self.axes[:-1]
        for a, i in zip(axes, index, strict=False):
            if a.name == LEG_AXIS:
                model = self.legs[a.values[i]]
            else:
                pairs.append((a.name, a.values[i]))
        level = None
        if model.section.energy_level:
            level = model.energy(0.0, *self.guess, 0.0)
        try:
            return _point_model(model, level, pairs)
        except SpringlegError:
            return None


# ---------------------------------------------------------------------------- one chunk


def _empty(shape, dim: int) -> dict[str, np.ndarray]:
    out = {
        "found": np.zeros(shape, dtype=bool),
        "outcome": np.full(shape, OUTCOMES.index("skipped"), dtype=np.int8),
        # a point left as it starts is skipped (impossible parameters): no gait, no fall
        "gait_class": np.full(shape, GAIT_CLASSES.index("none"), dtype=np.int8),
        "seed": np.full(shape, SEEDS.index("none"), dtype=np.int8),
        "grazing": np.zeros(shape, dtype=bool),
        "apex_state": np.full((*shape, len(STATE)), np.nan),
        "multiplier_real": np.full((*shape, dim), np.nan),
        "multiplier_imag": np.full((*shape, dim), np.nan),
    }
    for name in FLOATS:
        out[name] = np.full(shape, np.nan)
    return out


def _mesh_states(model, guess, g: np.ndarray) -> np.ndarray:
    """The clock-driven search's mesh of apex states at one point, (n n, 2): heights from the
    touchdown height up to the leg's length above it, speeds 0 to twice the guess's plus
    0.5 m/s (``g`` the n fractions 0 to 1), height-major."""
    hs = model.touchdown_height + 1e-6 + g * model.leg.rest_length_at(0.0)
    H, V = np.meshgrid(hs, g * (2.0 * guess[1] + 0.5), indexing="ij")
    return np.column_stack([H.ravel(), V.ravel()])


def _candidates(F: np.ndarray, Xg: np.ndarray):
    """The cells of each point's mesh whose corners bracket a fixed point in both
    coordinates (all four corners defined): ``(owner, centres)``, the point of each cell and
    its centre.  ``F`` = P(X) - X and ``Xg`` the mesh states, both (points, n, n, 2)."""
    corners = np.stack([F[:, :-1, :-1], F[:, 1:, :-1], F[:, :-1, 1:], F[:, 1:, 1:]])
    with np.errstate(invalid="ignore"):
        cand = np.all(np.isfinite(corners), axis=(0, 4))
        cand &= np.all((corners.min(axis=0) <= 0) & (corners.max(axis=0) >= 0), axis=-1)
    r, i, j = np.nonzero(cand)
    centres = 0.25 * (Xg[r, i, j] + Xg[r, i + 1, j] + Xg[r, i, j + 1] + Xg[r, i + 1, j + 1])
    return r, centres


class _ClockSearch:
    """The clock-driven search over the points of a chunk, on one MapSet of their maps.

    :meth:`step` searches some points from their neighbour's gait (continuation) and
    others without one at the same time: the mesh of each of the latter, its guess (the
    config's initial state) and the neighbours' gaits mapped in one batched call, the
    bracketing cells' centres in one more, then one Newton search from all of those seeds
    at once (each state keeps its own stop rule, so batching them together changes no
    state's iterates).  Without a neighbour the search is Newton from the guess and from
    the centre of every mesh cell whose corners bracket a fixed point; the most stable gait
    found is kept.  Only the converged states' Jacobians are formed, from the images Newton
    has already (no state is mapped twice)."""

    def __init__(self, spec: AtlasSpec, models) -> None:
        self.models = list(models)
        self.maps = MapSet(tuple(ReturnMap(m, settings=spec.settings) for m in self.models))
        self.guess = np.asarray(spec.guess, dtype=float)
        self.n = spec.mesh_2d
        self.g = np.linspace(0.0, 1.0, self.n)
        self.jacobian = spec.jacobian

    def step(self, cont, fresh):
        """``cont``: ``(map, seed state)`` pairs to continue; ``fresh``: maps to search
        without a neighbour.  Returns ``(gaits of cont, gaits of fresh, outcome codes of a
        stride from the guess at each fresh map)``, a FixedPoint or None per map."""
        nc, nf, nn = len(cont), len(fresh), self.n * self.n
        kc = np.array([k for k, _ in cont], dtype=np.int64)
        kf = np.array(fresh, dtype=np.int64)
        X1 = np.concatenate(
            [
                np.array([s for _, s in cont], dtype=float).reshape(nc, 2),
                np.tile(self.guess, (nf, 1)),
                *(_mesh_states(self.models[k], self.guess, self.g) for k in fresh),
            ]
        )
        px, codes = self.maps.batch(np.concatenate([kc, kf, np.repeat(kf, nn)]), X1)
        head = nc + nf
        r = np.empty(0, dtype=np.int64)
        centres = np.empty((0, 2))
        if nf:
            Xm = X1[head:]
            F = (px[head:] - Xm).reshape(nf, self.n, self.n, 2)
            r, centres = _candidates(F, Xm.reshape(nf, self.n, self.n, 2))
        which = np.concatenate([kc, kf, kf[r]])
        X0 = np.concatenate([X1[:head], centres])
        pc, cc = self.maps.batch(kf[r], centres) if r.size else (centres, r)
        start = (np.concatenate([px[:head], pc]), np.concatenate([codes[:head], cc]))
        fps = newton_fixed_points(
            self.maps,
            which,
            X0,
            tol=TOL,
            max_iter=MAX_ITER,
            max_halvings=MAX_HALVINGS,
            jacobian=self.jacobian,
            start=start,
        )
        per: dict[int, list] = {}
        owner = np.concatenate([np.arange(nf), r])
        for o, fp in zip(owner, fps[nc:], strict=True):
            if fp is not None:
                per.setdefault(int(o), []).append(fp)
        best = [_best(per[o]) if o in per else None for o in range(nf)]
        return fps[:nc], best, codes[nc:head]


def _gait_row(out, at, fp, model, settings, seed: str) -> None:
    """Record gait ``fp`` of ``model`` at index ``at`` of the chunk's arrays."""
    out["found"][at] = True
    out["outcome"][at] = OUTCOMES.index("periodic")
    out["gait_class"][at] = GAIT_CLASSES.index("stable" if fp.stable else "unstable")
    out["seed"][at] = SEEDS.index(seed)
    out["grazing"][at] = "grazing" in fp.flags
    out["apex_state"][at] = (fp.apex_height, fp.apex_speed)
    mu = np.array(fp.multipliers, dtype=complex)
    out["multiplier_real"][at][: mu.size] = mu.real
    out["multiplier_imag"][at][: mu.size] = mu.imag
    out["spectral_radius"][at] = fp.spectral_radius
    out["apex_height"][at] = fp.apex_height
    out["apex_speed"][at] = fp.apex_speed
    met = gait_metrics(model, fp, settings=settings)
    for name in ("mean_speed", "cost_of_transport", "duty_factor", "stance_time", "stride_time"):
        out[name][at] = getattr(met, name)


def _no_gait(out, at, code: int, ran: bool) -> None:
    out["outcome"][at] = OUTCOMES.index(Outcome.from_code(int(code)).label)
    out["gait_class"][at] = GAIT_CLASSES.index("none" if ran else "fell")


def _seed_state(fp, conservative: bool):
    return (fp.apex_height,) if conservative else (fp.apex_height, fp.apex_speed)


def compute_chunk(spec: AtlasSpec, cid: int) -> dict[str, np.ndarray]:
    """The arrays of chunk ``cid`` of the atlas (shapes: the chunk's, then ``state`` or
    ``multiplier`` where the variable has them): the variables of the store's schema.

    Parameters
    ----------
    spec : AtlasSpec
        The atlas.
    cid : int
        The chunk (0 to ``spec.n_chunks - 1``, C order over ``spec.chunk_grid``).

    Returns
    -------
    dict of str to numpy.ndarray
        ``found``, ``outcome``, ``gait_class``, ``seed``, ``grazing``, the floats of
        :data:`FLOATS`, ``apex_state``, ``multiplier_real``, ``multiplier_imag``.
    """
    v.instance("spec", spec, AtlasSpec, "an AtlasSpec")
    shape = tuple(s.stop - s.start for s in spec.chunk_slices(cid))
    arrays = compute_lines(spec, cid, 0, math.prod(shape[:-1]))
    return {k: a.reshape(*shape, *a.shape[2:]) for k, a in arrays.items()}


def compute_lines(spec: AtlasSpec, cid: int, start: int, stop: int) -> dict[str, np.ndarray]:
    """The arrays of lines ``start`` to ``stop`` of chunk ``cid``: a chunk's lines (its
    points along the last axis, the others fixed; numbered in C order over the chunk's
    other axes) are searched independently, so any split of them gives, line for line, the
    arrays of :func:`compute_chunk` (a task smaller than a chunk).

    Parameters
    ----------
    spec : AtlasSpec
        The atlas.
    cid : int
        The chunk.
    start, stop : int
        The lines, ``0 <= start < stop <=`` the chunk's lines.

    Returns
    -------
    dict of str to numpy.ndarray
        The variables of :func:`compute_chunk`, each of shape (lines, the chunk's length
        along the last axis, then ``state`` or ``multiplier``).
    """
    v.instance("spec", spec, AtlasSpec, "an AtlasSpec")
    slices = spec.chunk_slices(cid)
    shape = tuple(s.stop - s.start for s in slices)
    total = math.prod(shape[:-1])
    whole = all(isinstance(x, int | np.integer) and not isinstance(x, bool) for x in (start, stop))
    if not (whole and 0 <= start < stop <= total):
        raise SpringlegError(
            f"lines {start}:{stop} of chunk {cid}: the chunk has lines 0:{total}; give "
            "0 <= START < STOP <= that"
        )
    start, stop = int(start), int(stop)
    rows = range(stop - start)
    out = _empty((len(rows), shape[-1]), spec.multipliers)
    offset = tuple(s.start for s in slices)
    points = {}
    for row in rows:
        line = np.unravel_index(start + row, shape[:-1]) if shape[:-1] else ()
        index = tuple(o + int(i) for o, i in zip(offset[:-1], line, strict=True))
        for j, point in enumerate(spec.line(index, slices[-1])):
            points[(row, j)] = point
    if spec.model.section.energy_level:
        _conservative_lines(out, points, rows, shape[-1], spec)
    else:
        _clock_lines(out, points, rows, shape[-1], spec)
    return out


def _clock_lines(out, points, rows, length: int, spec: AtlasSpec) -> None:
    """The clock-driven search along the lines ``rows`` (points ``points[(row, j)]``),
    column by column, all lines at once: a point whose neighbour before it has a gait
    starts Newton from it; one without, or whose Newton from it fails, the mesh search."""
    live = [at for at, p in points.items() if p is not None]
    if not live:
        return
    search = _ClockSearch(spec, [points[at][0] for at in live])
    k_of = {at: k for k, at in enumerate(live)}
    seeds: dict = {row: None for row in rows}
    stride = Outcome.STRIDE_LIMIT.code
    for j in range(length):
        here = [((row, j), row) for row in rows if points[(row, j)] is not None]
        cont = [(at, row) for at, row in here if seeds[row] is not None]
        fresh = [(at, row) for at, row in here if seeds[row] is None]
        while cont or fresh:
            gaits, best, codes = search.step(
                [(k_of[at], seeds[row]) for at, row in cont], [k_of[at] for at, _ in fresh]
            )
            again = []
            for (at, row), fp in zip(cont, gaits, strict=True):
                if fp is not None:
                    _gait_row(out, at, fp, points[at][0], spec.settings, "neighbour")
                    seeds[row] = _seed_state(fp, False)
                else:
                    again.append((at, row))  # the mesh search, in the next step
            for (at, row), fp, c in zip(fresh, best, codes, strict=True):
                if fp is not None:
                    _gait_row(out, at, fp, points[at][0], spec.settings, "mesh")
                    seeds[row] = _seed_state(fp, False)
                else:
                    seeds[row] = None
                    _no_gait(out, at, int(c), int(c) == stride)
            cont, fresh = [], again


def _conservative_lines(out, points, rows, length: int, spec: AtlasSpec) -> None:
    """The conservative model's search along the lines ``rows``: Newton from the
    neighbour's gait on the point's energy level, else the mesh search of the level (every
    fixed point, the most stable reported)."""
    settings = spec.settings
    seeds: dict = {row: None for row in rows}
    for j in range(length):
        here = [((row, j), row) for row in rows if points[(row, j)] is not None]
        cont = [(at, row) for at, row in here if seeds[row] is not None]
        done = set()
        if cont:
            maps = MapSet(
                tuple(
                    ReturnMap(points[at][0], energy=points[at][1], settings=settings)
                    for at, _ in cont
                )
            )
            fps = find_fixed_point_batch(
                maps,
                [seeds[row] for _, row in cont],
                jacobian=spec.jacobian,
                settle_strides=0,
                max_iter=MAX_ITER,
                max_halvings=MAX_HALVINGS,
            )
            for (at, row), fp in zip(cont, fps, strict=True):
                if fp.converged:
                    _gait_row(out, at, fp, points[at][0], settings, "neighbour")
                    seeds[row] = _seed_state(fp, True)
                    done.add(at)
        rest = [(at, row) for at, row in here if at not in done]
        if rest:
            res = _conservative_points(
                [points[at] for at, _ in rest], spec.mesh, spec.jacobian, settings
            )
            missing = []
            for (at, row), (fp, _, _) in zip(rest, res, strict=True):
                if fp is not None:
                    _gait_row(out, at, fp, points[at][0], settings, "mesh")
                    seeds[row] = _seed_state(fp, True)
                else:
                    seeds[row] = None
                    missing.append(at)
            if missing:
                _outcomes(out, missing, points, spec)


def _outcomes(out, where, points, spec: AtlasSpec) -> None:
    """Outcome and class of the conservative model's points without a gait: one stride on
    the point's energy level from the middle of the box of apex heights."""
    maps, states = [], []
    for at in where:
        model, level = points[at]
        maps.append(ReturnMap(model, energy=level, settings=spec.settings))
        top = level / (model.mass * model.gravity)
        states.append((0.5 * (model.touchdown_height + top),))
    mset = MapSet(tuple(maps))
    _, codes = mset.batch(np.arange(len(maps)), np.array(states, dtype=float))
    for at, c in zip(where, codes, strict=True):
        _no_gait(out, at, int(c), int(c) == Outcome.STRIDE_LIMIT.code)


# ---------------------------------------------------------------------------- executors


@dataclass(frozen=True)
class RunStats:
    """What a :func:`run_atlas` call measured (for benchmarks and the command's summary;
    not stored).

    Parameters
    ----------
    chunks : int
        Chunks computed by this call.
    wall : float
        Wall time from the first task submitted to the last chunk stored (s): the start-up
        (:attr:`startup`) is not counted.
    busy : float
        Sum over the tasks of the time their computation took where it ran (s).
    workers : int
        Workers the executor ran.
    cpu : float
        Sum over the tasks of the processor time their computation took (s): on a shared
        machine, the work itself, which other jobs do not inflate.
    spans : float
        Sum over the workers of the time from the start of their first task to the end of
        their last (s): ``spans - busy`` is the time workers waited between tasks.
    tasks : int
        Tasks run: a chunk each, or a part of a chunk's lines where the chunks are fewer
        than ``MIN_TASKS`` per worker, and in the last ``TAIL_CHUNKS`` per worker.
    startup : float
        Time from the call to the first task submitted (s): the compiled kernels loaded,
        the pool's processes or the cluster's workers started and warmed.
    points : int
        Grid points computed by this call.
    executor : str
        The executor that ran them.
    steady : float
        Points computed per second while every worker was computing (NaN where the workers
        never all computed at once): the rate a long run keeps between its start-up and the
        end, where the last tasks leave workers idle.  Each task's points are spread evenly
        over its time; the workers' clocks are taken to agree (one machine).
    """

    chunks: int
    wall: float
    busy: float
    workers: int
    cpu: float = 0.0
    spans: float = 0.0
    tasks: int = 0
    startup: float = 0.0
    points: int = 0
    executor: str = ""
    steady: float = float("nan")

    @property
    def scheduling(self) -> float:
        """The scheduler's overhead (the one the benchmark judges against issue 14's 5 %
        target): the share of the workers' time between their first and last task spent
        waiting for the next (the scheduler's latency and the transfers), 1 - busy / spans."""
        return 1.0 - self.busy / self.spans if self.spans > 0 else float("nan")

    @property
    def overhead(self) -> float:
        """The idle share, not the scheduler's overhead (:attr:`scheduling` is): the share
        of the workers' time not spent computing tasks, 1 - busy / (workers wall), which
        adds to the scheduling the workers left idle at the end by the last tasks."""
        if self.wall <= 0 or self.workers <= 0:
            return float("nan")
        return 1.0 - self.busy / (self.workers * self.wall)


def _steady(records, workers: int) -> float:
    """Points per second in the window where every worker was computing: from the last
    worker's first task start to the first worker's last task end (``records``: (worker,
    start, end, points) per task)."""
    first: dict = {}
    last: dict = {}
    for key, start, end, _ in records:
        first[key] = min(first.get(key, start), start)
        last[key] = max(last.get(key, end), end)
    if len(first) < workers or not first:
        return float("nan")
    lo, hi = max(first.values()), min(last.values())
    if not hi > lo:
        return float("nan")
    done = 0.0
    for _, start, end, points in records:
        if end > start:
            done += points * max(0.0, min(end, hi) - max(start, lo)) / (end - start)
    return done / (hi - lo)


def _chunk_size(spec: AtlasSpec, cid: int) -> int:
    return math.prod(s.stop - s.start for s in spec.chunk_slices(cid))


def _chunk_lines(spec: AtlasSpec, cid: int) -> int:
    return math.prod(s.stop - s.start for s in spec.chunk_slices(cid)[:-1])


# tasks per worker at least: an atlas of fewer chunks than this per worker has its chunks
# cut into parts (their lines; the arrays are the same whatever the cut), so that every
# worker has work and the end's imbalance is a part, not a chunk.  Parts are searched in
# smaller batches, which costs more per point, so chunks are cut only where they are few.
MIN_TASKS = 2
# the run's end in small tasks: the last TAIL_CHUNKS chunks per worker that are submitted are
# cut into TAIL_PARTS parts each, so that a worker that finishes early takes a part instead
# of waiting for the last whole chunk of another (a chunk's cost varies with its share of
# gaits: at 10 chunks on 2 workers the end left a worker idle for a tenth of the run)
TAIL_CHUNKS = 1
TAIL_PARTS = 4


def plan_tasks(spec: AtlasSpec, todo, workers: int) -> list[tuple[int, int, int]]:
    """The tasks that compute the chunks ``todo`` on ``workers`` workers: ``(chunk, first
    line, end line)`` each, the largest chunks first (a grid whose axes do not divide by the
    chunk shape ends in smaller chunks: they go last, where they fill the gaps), each chunk
    whole or, where there are fewer than ``MIN_TASKS`` chunks per worker, cut into parts;
    the last ``TAIL_CHUNKS`` chunks per worker are cut into ``TAIL_PARTS`` parts each.

    Parameters
    ----------
    spec : AtlasSpec
        The atlas.
    todo : iterable of int
        The chunks to compute.
    workers : int
        The workers that will run the tasks (>= 1).

    Returns
    -------
    list of (int, int, int)
        The tasks in the order to submit them.
    """
    todo = sorted((int(c) for c in todo), key=lambda c: -_chunk_size(spec, c))
    workers = v.whole("workers", workers, 1)
    parts = 1 if workers == 1 or not todo else -(-MIN_TASKS * workers // len(todo))
    tail = len(todo) - TAIL_CHUNKS * workers if workers > 1 else len(todo)
    tasks = []
    for n, cid in enumerate(todo):
        lines = _chunk_lines(spec, cid)
        k = max(1, min(max(parts, TAIL_PARTS) if n >= tail else parts, lines))
        cuts = [round(i * lines / k) for i in range(k + 1)]
        tasks.extend((cid, a, b) for a, b in zip(cuts[:-1], cuts[1:], strict=True) if b > a)
    return tasks


def _task(spec: AtlasSpec, task):
    """One task in a worker (one thread of the batched maps: the workers take the cores)."""
    set_threads(1)
    return _run_task(spec, task, _worker_key())


def _run_task(spec: AtlasSpec, task, key: str):
    cid, a, b = task
    start, t, c = time.time(), time.perf_counter(), time.process_time()
    if a == 0 and b == _chunk_lines(spec, cid):
        arrays = compute_chunk(spec, cid)
    else:
        arrays = compute_lines(spec, cid, a, b)
    seconds, cpu = time.perf_counter() - t, time.process_time() - c
    return task, arrays, seconds, cpu, (key, start, start + seconds)


def _ready(pause: float) -> str:
    """A worker's first task: it has started (and waits a moment, so that each of the
    pool's first tasks goes to another worker)."""
    time.sleep(pause)
    return _worker_key()


def warm(spec: AtlasSpec) -> None:
    """Load (or compile) the compiled maps and strides of every model of ``spec`` in this
    process and wait for them: a fresh worker would otherwise run its first calls on the
    plain-Python stand-in while the kernels load (``springleg.engine.kernels``), and a pool
    forked after this starts warm.

    Parameters
    ----------
    spec : AtlasSpec
        The atlas whose models are warmed.
    """
    for _, m in spec._models():
        load_kernels(m, spec.settings)  # each waited for
    release_threads()  # no thread of the batched maps running when a pool forks


def _worker_key() -> str:
    import os
    import threading

    return f"{os.getpid()}-{threading.get_ident()}"


def check_run(executor: str, workers: int | None, scheduler: str | None) -> None:
    """Refuse an executor's arguments before any work (one line).

    Parameters
    ----------
    executor : {"serial", "processes", "dask"}
        Where the chunks run.
    workers : int or None
        Processes (or dask workers of a local cluster).
    scheduler : str or None
        ``"local"`` or a dask scheduler's address; dask only.

    Raises
    ------
    SpringlegError
        An unknown executor, a bad worker count, a scheduler without dask.
    """
    v.choice("executor", executor, EXECUTORS)
    if workers is not None:
        v.whole("workers", workers, 1)
    if scheduler is not None:
        if executor != "dask":
            raise SpringlegError("--scheduler applies to the dask executor: add --executor dask")
        v.instance("scheduler", scheduler, str, "'local' or an address such as tcp://host:8786")
    if executor == "dask":
        try:
            import distributed  # noqa: F401
        except ImportError:
            raise SpringlegError(
                "executor 'dask' needs dask.distributed: pip install 'springleg[atlas]'"
            ) from None


def run_atlas(
    spec: AtlasSpec,
    on_chunk: Callable[[int, dict], None],
    *,
    done: Iterable[int] = (),
    executor: str = "serial",
    workers: int | None = None,
    scheduler: str | None = None,
    progress: Progress | None = None,
) -> RunStats:
    """Compute the chunks of ``spec`` not in ``done``, handing each to ``on_chunk`` in this
    process as it finishes (in any order).

    Parameters
    ----------
    spec : AtlasSpec
        The atlas.
    on_chunk : callable
        ``on_chunk(cid, arrays)`` (arrays of :func:`compute_chunk`), e.g. to store them.
    done : iterable of int
        Chunks already computed (from an interrupted run): not computed again.
    executor : {"serial", "processes", "dask"}
        ``"serial"``: chunk after chunk in this process (the batched maps on ``workers``
        threads, default all cores); ``"processes"``: a pool of ``workers`` processes
        (default one per core); ``"dask"``: a dask.distributed cluster, at ``scheduler``'s
        address or (``"local"``, the default) a LocalCluster of ``workers`` processes.
    workers : int, optional
        Threads, processes or local dask workers.
    scheduler : str, optional
        ``"local"`` or the address of a running dask scheduler (dask only).
    progress : callable, optional
        ``progress("atlas points", done, total)`` at the start and per finished chunk.

    Returns
    -------
    RunStats
    """
    v.instance("spec", spec, AtlasSpec, "an AtlasSpec")
    check_run(executor, workers, scheduler)
    entered = time.perf_counter()
    done = {int(c) for c in done}
    todo = [c for c in range(spec.n_chunks) if c not in done]
    say = report(progress)
    sizes = {c: _chunk_size(spec, c) for c in todo}
    count = [spec.size - sum(sizes.values())]
    say(STAGE, count[0], spec.size)
    busy = [0.0, 0.0]
    records: list[tuple] = []
    parts: dict[int, list] = {}  # chunk -> [its arrays over lines, lines still to come]

    def finished(task, arrays, seconds, cpu, where):
        cid, a, b = task
        lines = _chunk_lines(spec, cid)
        if (a, b) != (0, lines):
            # a part of a chunk: kept until the chunk is whole, then stored as one
            entry = parts.get(cid)
            if entry is None:
                full = {
                    k: np.empty((lines, *x.shape[1:]), dtype=x.dtype) for k, x in arrays.items()
                }
                entry = parts[cid] = [full, lines]
            for k, x in arrays.items():
                entry[0][k][a:b] = x
            entry[1] -= b - a
            if entry[1] == 0:
                del parts[cid]
                shape = tuple(sl.stop - sl.start for sl in spec.chunk_slices(cid))
                on_chunk(cid, {k: x.reshape(*shape, *x.shape[2:]) for k, x in entry[0].items()})
        else:
            on_chunk(cid, arrays)
        busy[0] += seconds
        busy[1] += cpu
        key, start, end = where
        points = (b - a) * (sizes[cid] // lines)
        records.append((key, start, end, points))
        count[0] += points
        say(STAGE, count[0], spec.size)

    if not todo:
        return RunStats(0, 0.0, 0.0, 1)
    # the wall clock runs from the first task submitted: the start-up (kernels loaded, a
    # pool's or a cluster's workers started) is counted apart
    t0 = [time.perf_counter()]
    n = 1
    tasks: list = []
    if executor == "serial":
        # the compiled kernels loaded first: a chunk's calls are small enough for the
        # plain-Python stand-in, which on a stiff point (a tiny mass: 10^5 steps a stance)
        # would take hours where the compiled run takes seconds
        warm(spec)
        tasks = plan_tasks(spec, todo, 1)
        t0[0] = time.perf_counter()
        with thread_limit(workers):
            for task in tasks:
                finished(*_run_task(spec, task, "here"))
        from springleg.engine.batch import threads

        with thread_limit(workers):
            n = threads()
    elif executor == "processes":
        warm(spec)
        want = workers or os.cpu_count() or 1
        tasks = plan_tasks(spec, todo, want)
        pool = _pool(want, len(tasks))
        n = pool._max_workers
        try:
            # every worker started before the clock starts (a forked worker is warm)
            list(pool.map(_ready, [0.05] * n))
            t0[0] = time.perf_counter()
            _bounded(tasks, lambda t: pool.submit(_task, spec, t), finished, IN_FLIGHT * n)
        except BaseException:
            _stop_pool(pool)
            raise
        pool.shutdown(wait=True)
    else:
        n, tasks = _run_dask(spec, todo, workers, scheduler, finished, t0)
    spans: dict[str, list[float]] = {}
    for key, start, end, _ in records:
        span = spans.setdefault(key, [start, end])
        span[0], span[1] = min(span[0], start), max(span[1], end)
    total = sum(end - start for start, end in spans.values())
    return RunStats(
        len(todo),
        time.perf_counter() - t0[0],
        busy[0],
        n,
        busy[1],
        total,
        tasks=len(tasks),
        startup=t0[0] - entered,
        points=sum(sizes.values()),
        executor=executor,
        steady=_steady(records, n),
    )


# tasks in flight per worker: one running, one queued so that no worker waits for the
# next; memory is bounded by IN_FLIGHT x workers tasks (and the chunks they are parts
# of), whatever the grid
IN_FLIGHT = 2


def _bounded(todo, submit, finished, cap: int) -> None:
    """Run ``submit(task)`` for each task with at most ``cap`` futures alive, handing each
    result to ``finished`` as it comes and dropping the future then (its arrays with it)."""
    from concurrent.futures import FIRST_COMPLETED, wait

    queue = iter(todo)
    flying = {submit(t) for t in itertools.islice(queue, cap)}
    while flying:
        ready, flying = wait(flying, return_when=FIRST_COMPLETED)
        while ready:
            result = ready.pop().result()
            finished(*result)
            del result
            nxt = next(queue, None)
            if nxt is not None:
                flying.add(submit(nxt))


def _run_dask(spec, todo, workers, scheduler, finished, t0):
    from distributed import Client, as_completed

    cluster = None
    if scheduler in (None, "local"):
        cluster = _local_cluster(workers)
        client = Client(cluster)
    else:
        try:
            client = Client(scheduler, timeout="10s")
        except (OSError, TimeoutError) as exc:
            raise SpringlegError(
                f"cannot reach the dask scheduler at {v.short(scheduler)}: {exc}"
            ) from None
    try:
        if cluster is not None:
            client.wait_for_workers(len(cluster.workers))
        elif not client.scheduler_info().get("workers"):
            # a cluster's workers may still be queued as batch jobs: wait for the first
            sys.stderr.write(
                f"springleg: the dask scheduler at {scheduler} has no workers yet; waiting for "
                f"the first (start them with: dask worker {scheduler}; Ctrl-C stops) ...\n"
            )
            client.wait_for_workers(1)
        n = max(1, len(client.scheduler_info().get("workers", {})))
        try:
            remote = client.scatter(spec, broadcast=True)
        except TimeoutError:
            raise SpringlegError(
                f"the dask scheduler at {v.short(scheduler)} lost its workers before the atlas "
                "started: start them again (dask worker ADDRESS) and run the same command; the "
                "chunks stored are kept"
            ) from None
        client.run(warm, spec)  # every worker loads the kernels before the clock starts
        tasks = plan_tasks(spec, todo, n)
        t0[0] = time.perf_counter()
        queue = iter(tasks)
        cap = IN_FLIGHT * n
        flying = as_completed()
        try:
            for task in itertools.islice(queue, cap):
                flying.add(client.submit(_task, remote, task, pure=False))
            for fut in flying:
                result = fut.result()
                fut.release()  # the worker lets the chunk's arrays go
                del fut
                finished(*result)
                del result
                nxt = next(queue, None)
                if nxt is not None:
                    flying.add(client.submit(_task, remote, nxt, pure=False))
        except BaseException:
            client.cancel(list(flying.futures))
            raise
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
    return n, tasks


LOCAL_CLUSTER = {"processes": True}  # keyword arguments of the LocalCluster ("local")


def _local_cluster(workers):
    import os

    from distributed import LocalCluster

    kw = {
        "n_workers": workers or os.cpu_count() or 1,
        "threads_per_worker": 1,
        "dashboard_address": None,
        **LOCAL_CLUSTER,
    }
    return LocalCluster(**kw)


__all__ = [
    "CHUNK_POINTS",
    "GAIT_CLASSES",
    "NOT_COMPUTED",
    "EXECUTORS",
    "FLOATS",
    "FORMAT",
    "OUTCOMES",
    "SEEDS",
    "STATE",
    "AtlasAxis",
    "AtlasSpec",
    "RunStats",
    "compute_chunk",
    "compute_lines",
    "default_chunk",
    "linear_axis",
    "log_axis",
    "plan_tasks",
    "run_atlas",
]
