"""Atlas specs (TOML) and atlas stores (zarr, through xarray).

A spec::

    config = "edubot-tripod.toml"     # the base config, relative to the spec (or a [config]
                                      # table holding the config's tables inline)
    [axes]                            # in order; the last varies fastest
    touchdown_angle_deg = "14:26:7"   # linear START:STOP:NUM
    sweep_rate = { log = "3:6:5" }    # or { linear = "..." }, or { values = [...] }
    damping = [5.0, 10.0]             # explicit values
    leg = ["straight", "c-leg"]       # categorical: the [legs.NAME] tables below

    [legs.straight]                   # each replaces the base config's [leg] table
    touchdown_angle_deg = 20.0
    ...

    [search]                          # optional
    mesh = 24                         # conservative model: apex heights of the mesh search
    mesh_2d = 6                       # clock-driven model: points per coordinate
    jacobian = "fd"                   # or "exact"
    chunk = { sweep_rate = 5 }        # values per chunk along an axis (default: about 2048
                                      # points a chunk, the last axis first)

The store (``ATLAS.zarr``) is an xarray Dataset in zarr format 2, written by zarr-python 3
(format 2 holds the string coordinate of a ``leg`` axis and consolidated metadata within
its specification, so ``xr.open_zarr(path)`` reads it without a warning).  Its schema
(``docs/atlas.md``): one dimension per axis, ``state`` and ``multiplier``;
``chunk_done`` (one flag per chunk) is the writer's bookkeeping.  The grid is created lazily
(metadata only), each chunk is written into its region as it arrives, then flagged done:
a run killed at any instant leaves whole chunks flagged, and a rerun computes the others.

Read back by :func:`open_atlas` (lazily: a variable is read when it is asked for), which
refuses in one line a path that is missing, that is not a zarr store, or that holds
something other than an atlas; :func:`unfinished` says how many chunks a run left.
"""

from __future__ import annotations

import json
import math
import shutil
import tomllib
import warnings
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from springleg import _validate as v
from springleg._version import __version__
from springleg.errors import SpringlegError
from springleg.io.config import parse_config, read_config_text
from springleg.sweeps.atlas import (
    FLOATS,
    FORMAT,
    GAIT_CLASSES,
    LEG_AXIS,
    NOT_COMPUTED,
    OUTCOMES,
    SEEDS,
    STATE,
    AtlasAxis,
    AtlasSpec,
    linear_axis,
    log_axis,
)

if TYPE_CHECKING:
    import xarray as xr

SPEC_KEYS = ("config", "axes", "legs", "search")
SEARCH_KEYS = ("mesh", "mesh_2d", "jacobian", "chunk")
ZARR_FORMAT = 2


def _toml_value(x) -> str:
    if isinstance(x, bool):
        return "true" if x else "false"
    if isinstance(x, str):
        return json.dumps(x)
    if isinstance(x, int):
        return str(x)
    if isinstance(x, float):
        return repr(x)
    raise SpringlegError(f"a config key takes a number, string or bool, got {v.short(x)}")


def tables_to_toml(doc: dict) -> str:
    """TOML text of a config given as tables of scalar keys (``{"model": {...}, ...}``).

    Parameters
    ----------
    doc : dict
        Table name -> {key: number, string or bool}.

    Returns
    -------
    str
        The text, which ``springleg.io.config.parse_config`` reads back into the same keys.

    Raises
    ------
    SpringlegError
        A table that is not a table of scalar keys.
    """
    lines = []
    for name, table in doc.items():
        if not isinstance(table, dict):
            raise SpringlegError(f"[config] {name} must be a table, got {v.short(table)}")
        lines.append(f"[{name}]")
        lines += [f"{key} = {_toml_value(value)}" for key, value in table.items()]
        lines.append("")
    return "\n".join(lines)


def _axis(name: str, given, where: str) -> AtlasAxis:
    def ranged(text, log: bool):
        parts = str(text).split(":") if isinstance(text, str) else []
        try:
            start, stop, num = float(parts[0]), float(parts[1]), int(parts[2])
        except (IndexError, ValueError):
            raise SpringlegError(
                f'{where}: {v.short(text)} must read START:STOP:NUM, e.g. "1e3:5e3:9"'
            ) from None
        if len(parts) != 3:
            raise SpringlegError(f"{where}: {v.short(text)} must read START:STOP:NUM")
        return (log_axis if log else linear_axis)(name, start, stop, num)

    if isinstance(given, str):
        return ranged(given, log=False)
    if isinstance(given, list):
        return AtlasAxis(name, tuple(given), "list")
    if isinstance(given, dict) and len(given) == 1:
        ((kind, value),) = given.items()
        if kind in ("linear", "log"):
            return ranged(value, log=kind == "log")
        if kind == "values" and isinstance(value, list):
            return AtlasAxis(name, tuple(value), "list")
    raise SpringlegError(
        f'{where} must be "START:STOP:NUM", a list of values, or one of {{ linear = '
        f'"A:B:N" }}, {{ log = "A:B:N" }}, {{ values = [...] }}; got {v.short(given)}'
    )


def parse_spec(text: str, source: str = "<spec>", *, base_dir: Path | None = None) -> AtlasSpec:
    """Build an :class:`~springleg.sweeps.atlas.AtlasSpec` from a spec's TOML text.

    Parameters
    ----------
    text : str
        The spec (the module docstring shows its form).
    source : str
        Its name in messages.
    base_dir : Path, optional
        The folder a ``config`` path is relative to (default: the current folder).

    Returns
    -------
    AtlasSpec

    Raises
    ------
    SpringlegError
        Not TOML, an unknown table or key, a bad axis, a base config or leg table that
        ``parse_config`` refuses, or what ``AtlasSpec`` refuses; one line naming the spec.
    """
    label = v.path(source)
    try:
        return _parse_spec(text, base_dir)
    except SpringlegError as exc:
        raise SpringlegError(f"{label}: {exc}") from None


def _parse_spec(text: str, base_dir: Path | None) -> AtlasSpec:
    if not isinstance(text, str):
        raise SpringlegError(f"the spec must be TOML text, got {type(text).__name__}")
    try:
        doc = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise SpringlegError(f"not valid TOML: {v.name(str(exc), 200)}") from None
    for key in doc:
        if key not in SPEC_KEYS:
            raise SpringlegError(
                f"unknown key or table {v.name(key)!r}; a spec has " + ", ".join(SPEC_KEYS)
            )
    if "config" not in doc:
        raise SpringlegError(
            'no base config: give config = "PATH.toml" (relative to the spec) or a [config] table'
        )
    given = doc["config"]
    if isinstance(given, str):
        path = Path(given)
        if not path.is_absolute():
            path = (base_dir or Path(".")) / path
        base_text, base_source = read_config_text(path)
        base_doc = None  # read once parse_config has checked it is a config
    elif isinstance(given, dict):
        base_doc = given
        base_text, base_source = tables_to_toml(given), "[config]"
    else:
        raise SpringlegError(f"config must be a path or a table, got {v.short(given)}")
    cfg = parse_config(base_text, base_source)  # a base config that is not TOML: one line
    if base_doc is None:
        base_doc = tomllib.loads(base_text)
    axes_doc = doc.get("axes")
    if not isinstance(axes_doc, dict) or not axes_doc:
        raise SpringlegError(
            'no [axes] table: give at least one axis, e.g. stiffness = "1e3:5e3:9"'
        )
    axes = tuple(_axis(name, value, f"[axes] {name}") for name, value in axes_doc.items())
    legs_doc = doc.get("legs", {})
    if not isinstance(legs_doc, dict):
        raise SpringlegError(f"[legs] must hold [legs.NAME] tables, got {v.short(legs_doc)}")
    legs = {}
    notes = list(cfg.warnings)
    for name, table in legs_doc.items():
        if not isinstance(table, dict):
            raise SpringlegError(f"[legs.{v.name(name)}] must be a table of [leg] keys")
        leg_text = tables_to_toml({**base_doc, "leg": table})
        leg_cfg = parse_config(leg_text, f"[legs.{name}]")
        legs[name] = leg_cfg.model
        notes += [n for n in leg_cfg.warnings if n.startswith(f"[legs.{name}]: [leg]")]
    search = doc.get("search", {})
    if not isinstance(search, dict):
        raise SpringlegError(f"[search] must be a table, got {v.short(search)}")
    for key in search:
        if key not in SEARCH_KEYS:
            raise SpringlegError(
                f"unknown key {v.name(key)!r} in [search]; its keys are " + ", ".join(SEARCH_KEYS)
            )
    chunk = _chunk(search.get("chunk"), axes)
    kw = {k: search[k] for k in ("mesh", "mesh_2d", "jacobian") if k in search}
    try:
        return AtlasSpec(
            model=cfg.model,
            guess=tuple(cfg.initial.apex(cfg.model)),
            axes=axes,
            legs=legs,
            settings=cfg.analysis_settings(),
            chunk=chunk,
            text=text,
            base_config=base_text,
            warnings=tuple(notes),
            **kw,
        )
    except SpringlegError:
        raise
    except TypeError as exc:  # a wrong type in [search]
        raise SpringlegError(f"[search] {exc}") from None


def _chunk(given, axes) -> tuple[int, ...] | None:
    """``{axis: values per chunk}`` -> one size per axis (the default for the others)."""
    if given is None:
        return None
    if not isinstance(given, dict):
        raise SpringlegError(f"[search] chunk must be a table {{ AXIS = N }}, got {v.short(given)}")
    names = [a.name for a in axes]
    for key in given:
        if key not in names:
            raise SpringlegError(
                f"[search] chunk names {v.name(key)!r}, not an axis; the axes are "
                + ", ".join(names)
            )
    for a in axes:
        if a.name in given:
            v.whole(
                f"chunk of axis {a.name}", given[a.name], 1, len(a), f"(it has {len(a)} values)"
            )
    # the others: 0, for AtlasSpec to fill by the atlas's one rule (default_chunk)
    return tuple(int(given[a.name]) if a.name in given else 0 for a in axes)


def read_spec(path, *, chunk: dict | None = None) -> AtlasSpec:
    """Read an atlas spec file (:func:`parse_spec`), a ``config`` path relative to it.

    Parameters
    ----------
    path : str or os.PathLike
        The spec file.
    chunk : dict, optional
        Values per chunk along named axes, over the spec's ``[search] chunk``.

    Returns
    -------
    AtlasSpec

    Raises
    ------
    SpringlegError
        A missing file, or what :func:`parse_spec` refuses.
    """
    text, source = read_config_text(path)
    spec = parse_spec(text, source, base_dir=Path(path).parent)
    if chunk:
        doc = tomllib.loads(text)
        merged = {**doc.get("search", {}).get("chunk", {}), **chunk}
        try:
            sizes = _chunk(merged, spec.axes)
        except SpringlegError as exc:
            raise SpringlegError(f"--chunk: {exc}".replace("[search] chunk", "it")) from None
        spec = _replace_chunk(spec, sizes)
    return spec


def _replace_chunk(spec: AtlasSpec, sizes) -> AtlasSpec:
    import dataclasses

    return dataclasses.replace(spec, chunk=sizes)


# ---------------------------------------------------------------------------- the store


def _flags(names) -> dict:
    return {"flag_values": np.arange(len(names), dtype=np.int8), "flag_meanings": " ".join(names)}


def _template(spec: AtlasSpec):
    """The store's Dataset, lazy (dask arrays of fill values), written as metadata only:
    where no chunk is written zarr reads its fill value, ``not_computed`` for the flags, NaN
    for the floats (each variable's ``_FillValue``), False for the booleans."""
    import dask.array as da
    import xarray as xr

    dims = spec.dims
    shape = spec.shape
    chunks = spec.chunk

    def lazy(dtype, fill, extra=()):
        return da.full(
            (*shape, *extra), fill, dtype=dtype, chunks=(*chunks, *extra) if extra else chunks
        )

    data = {
        "found": (dims, lazy(bool, False), {"long_name": "a periodic gait was found"}),
        "outcome": (
            dims,
            lazy(np.int8, OUTCOMES.index(NOT_COMPUTED)),
            {"long_name": "how the search ended", **_flags(OUTCOMES)},
        ),
        "gait_class": (
            dims,
            lazy(np.int8, GAIT_CLASSES.index(NOT_COMPUTED)),
            {"long_name": "class of the gait", **_flags(GAIT_CLASSES)},
        ),
        "seed": (
            dims,
            lazy(np.int8, SEEDS.index(NOT_COMPUTED)),
            {"long_name": "where the search that found the gait started", **_flags(SEEDS)},
        ),
        "grazing": (
            dims,
            lazy(bool, False),
            {"long_name": "the gait grazes the ground (multipliers unreliable)"},
        ),
    }
    for name, (units, long_name) in FLOATS.items():
        data[name] = (dims, lazy(float, np.nan), {"units": units, "long_name": long_name})
    data["apex_state"] = (
        (*dims, "state"),
        lazy(float, np.nan, (len(STATE),)),
        {"units": "m, m/s", "long_name": "apex state of the gait (height, horizontal speed)"},
    )
    for part in ("real", "imag"):
        data[f"multiplier_{part}"] = (
            (*dims, "multiplier"),
            lazy(float, np.nan, (spec.multipliers,)),
            {"units": "1", "long_name": f"{part} part of the gait's multipliers"},
        )
    data["chunk_done"] = (
        ("chunk",),
        da.zeros(spec.n_chunks, dtype=np.int8, chunks=1),
        {"long_name": "the writer's bookkeeping: 1 where the chunk is stored"},
    )
    coords = {}
    for a in spec.axes:
        attrs = {"long_name": a.name, "axis_kind": a.kind}
        if a.name == LEG_AXIS:
            coords[a.name] = (a.name, np.array(a.values, dtype=str), attrs)
        else:
            coords[a.name] = (a.name, np.array(a.values), {**attrs, "units": a.units})
    coords["state"] = ("state", np.array(STATE, dtype=str), {"units": "m, m/s"})
    coords["multiplier"] = ("multiplier", np.arange(spec.multipliers))
    attrs = {
        "spec": spec.text,
        "base_config": spec.base_config,
        "springleg_version": __version__,
        "format": FORMAT,
        "model": spec.model.type_name,
        "chunk_shape": list(spec.chunk),
        "guess_apex_height": spec.guess[0],
        "guess_apex_speed": spec.guess[1],
        "complete": 0,
    }
    return xr.Dataset(data, coords=coords, attrs=attrs)


class AtlasStore:
    """An atlas store being written: chunks in, flags of the chunks done, attrs at the end.

    Parameters
    ----------
    path : Path
        The store (a folder ``*.zarr``).
    spec : AtlasSpec
        The atlas it holds.

    Notes
    -----
    Use :func:`open_store`, which creates the store or checks that it holds this spec.
    """

    def __init__(self, path: Path, spec: AtlasSpec) -> None:
        import zarr

        self.path = Path(path)
        self.spec = spec
        self._group = zarr.open_group(str(self.path), mode="r+", zarr_format=ZARR_FORMAT)

    @property
    def complete(self) -> bool:
        """Whether :meth:`finish` has run on the store."""
        return bool(self._group.attrs.get("complete", 0))

    def done(self) -> set[int]:
        """The chunks stored."""
        flags = np.asarray(self._group["chunk_done"][:])
        return {int(c) for c in np.flatnonzero(flags == 1)}

    def write(self, cid: int, arrays: dict) -> None:
        """Store chunk ``cid``'s arrays in their region, then flag it done (the flag only
        once every array is written: a run killed in between computes the chunk again)."""
        region = self.spec.chunk_slices(cid)
        g = self._group
        _write_all([(g[name], region, arr) for name, arr in arrays.items()])
        g["chunk_done"][cid : cid + 1] = np.ones(1, dtype=np.int8)

    def finish(self) -> dict:
        """Shares over the whole store as attrs, ``complete`` 1, metadata consolidated;
        returns the attrs added.  Reads the store chunk by chunk (each flag array's region
        of one chunk at a time, in one pass), not whole."""
        import zarr

        g = self._group
        n = self.spec.size
        skip_code = OUTCOMES.index("skipped")
        found = skipped = grazing = 0
        counts = dict.fromkeys(GAIT_CLASSES, 0)
        by_seed = {"neighbour": 0, "mesh": 0}
        for cid in range(self.spec.n_chunks):
            region = self.spec.chunk_slices(cid)
            got = np.asarray(g["found"][region]).astype(bool)
            cls = np.asarray(g["gait_class"][region])
            seed = np.asarray(g["seed"][region])
            # the shares are over the possible points: a skipped point (impossible
            # parameters) has no gait and did not fall, and counts in none of them
            skip = np.asarray(g["outcome"][region]) == skip_code
            found += int(got.sum())
            skipped += int(skip.sum())
            grazing += int(np.asarray(g["grazing"][region]).astype(bool).sum())
            for k, name in enumerate(GAIT_CLASSES):
                counts[name] += int(((cls == k) & ~skip).sum())
            for name in by_seed:
                by_seed[name] += int(((seed == SEEDS.index(name)) & got).sum())
        m = n - skipped
        share = (lambda k: k / m) if m else (lambda k: 0.0)
        extra = {
            "points": n,
            "possible_points": m,
            "found_share": share(found),
            "stable_share": share(counts["stable"]),
            "unstable_share": share(counts["unstable"]),
            "none_share": share(counts["none"]),
            "fell_share": share(counts["fell"]),
            "skipped_points": skipped,
            "grazing_points": grazing,
            "seed_neighbour_share": by_seed["neighbour"] / found if found else 0.0,
            "seed_mesh_share": by_seed["mesh"] / found if found else 0.0,
            "complete": 1,
        }
        self._group.attrs.update(extra)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            zarr.consolidate_metadata(str(self.path), zarr_format=ZARR_FORMAT)
        return extra


def _write_all(writes) -> None:
    """``array[region] = values`` for each ``(array, region, values)``, all at once: one
    call into zarr's event loop for the chunk's arrays instead of one each, which cuts the
    processor time a chunk's store costs (about 20 ms instead of 35) in the process that
    gathers the results (it shares the cores with the workers).  Every write has ended when
    it returns, or raises the first write's error once the others have ended."""
    import asyncio

    from zarr.core.sync import sync

    async def every():
        return await asyncio.gather(
            *(_async(array).setitem(region, values) for array, region, values in writes),
            return_exceptions=True,
        )

    for outcome in sync(every()):
        if isinstance(outcome, BaseException):
            raise outcome


def _async(array):
    """The zarr array's asynchronous array (``async_array``, public in the newer zarr 3
    releases; ``_async_array`` from 3.0)."""
    return array.async_array if hasattr(array, "async_array") else array._async_array


def _identity(spec: AtlasSpec) -> dict:
    return {
        "spec": spec.text,
        "base_config": spec.base_config,
        "chunk_shape": list(spec.chunk),
        "format": FORMAT,
    }


def open_store(path, spec: AtlasSpec, *, force: bool = False) -> AtlasStore:
    """The store at ``path`` for ``spec``: created (metadata only) where there is none,
    else checked to hold the same spec, base config and chunks (a resume).

    Parameters
    ----------
    path : str or os.PathLike
        The store's folder.
    spec : AtlasSpec
        The atlas.
    force : bool
        Replace a store of another spec (removed first).

    Returns
    -------
    AtlasStore

    Raises
    ------
    SpringlegError
        A store of another spec (without ``force``), a path that is not a store.
    """
    import zarr

    p = Path(path)
    label = v.path(p)
    if p.exists():
        try:
            group = zarr.open_group(str(p), mode="r", zarr_format=ZARR_FORMAT)
            attrs = dict(group.attrs)
        except Exception:  # noqa: BLE001 - any unreadable folder is refused the same way
            attrs = None
        if attrs is None or "spec" not in attrs:
            if not (p.is_dir() and not any(p.iterdir())):  # an empty folder is taken
                raise SpringlegError(
                    f"{label} exists and is not an atlas store: give another --out"
                )
        else:
            have = {k: attrs.get(k) for k in _identity(spec)}
            want = _identity(spec)
            if have != want and not force:
                what = next(k for k in want if have[k] != want[k])
                names = {
                    "spec": "spec",
                    "base_config": "base config",
                    "chunk_shape": "chunk shape",
                    "format": "store format",
                }
                raise SpringlegError(
                    f"{label} holds an atlas of another {names[what]}: it cannot resume; "
                    "give another --out, or --force to replace it"
                )
            if have == want:
                return AtlasStore(p, spec)
        if p.is_dir():
            shutil.rmtree(p)  # a store replaced (--force), or an empty folder
        else:
            p.unlink()
    # made beside its place and renamed into it: a run killed while the metadata is written
    # leaves no half store behind
    tmp = p.with_name(p.name + ".creating")
    if tmp.exists():
        shutil.rmtree(tmp)
    ds = _template(spec)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", category=RuntimeWarning)
        # metadata only: an unwritten chunk reads as the fill values, not_computed and NaN
        encoding = {
            name: {"_FillValue": fill}
            for name, fill in (
                *((n, np.nan) for n, var in ds.data_vars.items() if var.dtype.kind == "f"),
                ("outcome", OUTCOMES.index(NOT_COMPUTED)),
                ("gait_class", GAIT_CLASSES.index(NOT_COMPUTED)),
                ("seed", SEEDS.index(NOT_COMPUTED)),
            )
        }
        ds.to_zarr(
            str(tmp),
            mode="w",
            compute=False,
            zarr_format=ZARR_FORMAT,
            consolidated=True,
            encoding=encoding,
        )
    tmp.rename(p)
    return AtlasStore(p, spec)


# ---------------------------------------------------------------------------- reading


def open_atlas(path: str | Path) -> xr.Dataset:
    """The atlas stored at ``path`` (a zarr store), opened lazily.

    Parameters
    ----------
    path : str or os.PathLike
        The store (a folder, ``ATLAS.zarr``).

    Returns
    -------
    xarray.Dataset
        Its variables are read when asked for.

    Raises
    ------
    SpringlegError
        A missing path, a file, a folder that is not a zarr store, or a store that is not an
        atlas (no ``found`` and ``gait_class`` variables, no ``format`` attribute); one line.
    """
    if not isinstance(path, (str, Path)) or not str(path).strip():
        raise SpringlegError(f"the atlas path must be a folder name, got {v.short(path)}")
    p = Path(path)
    label = v.path(p)
    if not p.exists():
        raise SpringlegError(
            f"{label}: no such atlas: check the path ('springleg atlas run SPEC --out "
            "ATLAS.zarr' writes one)"
        )
    if not p.is_dir():
        raise SpringlegError(f"{label}: is a file, not an atlas (a zarr store is a folder)")
    if not ((p / "zarr.json").is_file() or (p / ".zgroup").is_file()):
        raise SpringlegError(f"{label}: not a zarr store (no zarr.json): give an atlas's folder")
    try:
        import zarr  # noqa: F401
    except ImportError:
        raise SpringlegError(
            "reading an atlas needs the zarr package: pip install 'springleg[atlas]'"
        ) from None
    try:
        ds = _open(p)
    except (OSError, ValueError, KeyError, TypeError) as exc:
        raise SpringlegError(
            f"{label}: cannot read the store ({type(exc).__name__}: "
            f"{v.name(str(exc), 120)}): is it a springleg atlas?"
        ) from None
    missing = [n for n in ("found", "gait_class") if n not in ds.data_vars]
    if missing or "format" not in ds.attrs:
        what = f"no variable {missing[0]!r}" if missing else "no 'format' attribute"
        raise SpringlegError(
            f"{label}: a zarr store but not a springleg atlas ({what}): give the store that "
            "'springleg atlas run' wrote"
        )
    return _mask_unfinished(ds)


def _computed(ds: xr.Dataset) -> np.ndarray | None:
    """Over the axes: True where the point's chunk is flagged in ``chunk_done``; None when
    every chunk is (or the store keeps no record of them)."""
    if "chunk_done" not in ds.data_vars or "chunk_shape" not in ds.attrs:
        return None
    done = np.asarray(ds["chunk_done"].values).astype(bool)
    if done.all():
        return None
    dims = ds["found"].dims
    shape = tuple(ds.sizes[d] for d in dims)
    chunk = [int(c) for c in ds.attrs["chunk_shape"]]
    grid = tuple(-(-n // c) for n, c in zip(shape, chunk, strict=True))
    if len(chunk) != len(shape) or math.prod(grid) != done.size:
        return None  # not this writer's bookkeeping: nothing to mask by
    mask = done.reshape(grid)
    for axis, c in enumerate(chunk):
        mask = np.repeat(mask, c, axis=axis)
    return mask[tuple(slice(0, n) for n in shape)]


def _mask_unfinished(ds: xr.Dataset) -> xr.Dataset:
    """Every point of a chunk not flagged done reads ``not_computed`` (NaN, False): the
    values there are fills or the part of a chunk a killed run wrote before its flag."""
    import xarray as xr

    mask = _computed(ds)
    if mask is None:
        return ds
    dims = ds["found"].dims
    keep = xr.DataArray(mask, dims=dims)
    out = {}
    for name, var in ds.data_vars.items():
        if name == "chunk_done" or not set(dims) <= set(var.dims):
            continue
        attrs = dict(var.attrs)
        words = str(attrs.get("flag_meanings", "")).split()
        if words:
            if NOT_COMPUTED not in words:
                words.append(NOT_COMPUTED)
                attrs["flag_meanings"] = " ".join(words)
                attrs["flag_values"] = np.arange(len(words), dtype=np.int8)
            fill = words.index(NOT_COMPUTED)
        elif var.dtype == bool:
            fill = False
        else:
            fill = np.nan
        new = var.where(keep, fill)
        if words or var.dtype == bool:
            new = new.astype(var.dtype)
        new.attrs = attrs
        out[name] = new
    return ds.assign(out)


def _open(p: Path) -> xr.Dataset:
    """The store, with or without consolidated metadata (chunks=None: no dask needed)."""
    import xarray as xr

    # the flags keep their int8 codes: the fill value (not_computed) is a code, not a mask
    kw = {"chunks": None, "mask_and_scale": False}
    try:
        return xr.open_zarr(p, consolidated=True, **kw)
    except (KeyError, ValueError, FileNotFoundError):
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # zarr's notes on a format 3 store's metadata
            return xr.open_zarr(p, consolidated=False, **kw)


def unfinished(ds: xr.Dataset) -> tuple[int, int] | None:
    """(chunks done, chunks) of a store whose run has not finished, or None when it has (or
    keeps no record of its chunks).

    Parameters
    ----------
    ds : xarray.Dataset
        An atlas (:func:`open_atlas`).
    """
    if "chunk_done" not in ds.data_vars:
        return None
    done = np.asarray(ds["chunk_done"].values).astype(bool)
    return None if done.all() else (int(done.sum()), int(done.size))


__all__ = [
    "AtlasStore",
    "open_atlas",
    "open_store",
    "parse_spec",
    "read_spec",
    "tables_to_toml",
    "unfinished",
]
