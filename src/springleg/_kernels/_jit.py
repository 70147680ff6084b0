"""The one module that imports numba, and only when compiled code is first wanted.

``SPRINGLEG_DISABLE_JIT=1`` runs every kernel as plain Python (coverage, debugging); compiled
code is cached on disk (``cache=True``) so that a second process does not recompile.

Deferred compilation.  Importing numba takes a quarter of a second or more, as long as the
rest of a first stride, so ``import springleg`` does not: ``njit`` and ``dispatch`` record
each kernel and hand back its plain Python function, and the kernels run as plain Python
until :func:`activate` imports numba, makes the compiled dispatchers and binds them in place
of the plain functions in every kernel module (``compiled(f)`` is the dispatcher of ``f``).
Both run the same source and agree to the last bit (``tests/test_engine_v2.py``); the engine
(``springleg.engine.kernels``) decides when a call is worth the compiled code.

The cache lives in a folder named by a digest of every kernel source (``cache_folder``),
with that digest as its freshness stamp (``_KernelLocator``): numba on its own checks a cached
function against its own file's modification time only, so a kernel whose callee changed (an
edit, an upgrade) would load stale code, and a fresh clone of unchanged sources would
recompile.  The folder is under ``$NUMBA_CACHE_DIR`` if set, else ``$XDG_CACHE_HOME``
(``~/.cache``).

Static dispatch.  A model family, a leg-force kind and an integration method are each named
by a *tag*: an instance of a small named tuple whose class is the choice (``tags.py``).  A
generic kernel made by :func:`dispatch` takes a tag as its first argument and calls the
implementation registered for the tag's class.  Compiled, the choice is made while typing
(a numba ``overload`` keyed on the tag's type), so each (family, law, method) compiles only
the code it uses, its calls go straight to the implementation, and the specialisation is
cached like any other; as plain Python it is a dictionary lookup.
"""

from __future__ import annotations

import hashlib
import os
import sys
import threading
import warnings
from pathlib import Path


def _switch(name: str) -> bool:
    return os.environ.get(name, "0").strip().lower() not in ("", "0", "false", "no")


# numba's own switch is read here from the environment, without importing numba
DISABLED = _switch("SPRINGLEG_DISABLE_JIT") or _switch("NUMBA_DISABLE_JIT")

OPTIONS = {"cache": True, "nogil": True, "error_model": "numpy"}


def source_digest(root: Path | None = None) -> str:
    """A digest of every kernel source file (names and contents) under ``root`` (default:
    this package)."""
    h = hashlib.sha256()
    root = Path(__file__).parent if root is None else Path(root)
    for path in sorted(root.rglob("*.py")):
        h.update(str(path.relative_to(root)).encode())
        h.update(path.read_bytes())
    return h.hexdigest()[:16]


_DIGEST: list = []  # this package's digest, once computed


def cache_folder() -> Path:
    """Where the compiled kernels of these sources are cached."""
    if not _DIGEST:
        _DIGEST.append(source_digest())
    base = os.environ.get("NUMBA_CACHE_DIR") or os.path.join(
        os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache"),
        "springleg",
    )
    return Path(base) / f"kernels-{_DIGEST[0]}"


PRUNE_DAYS = 30.0  # a cache folder of other sources unused this long is removed


def prune_cache(folder: Path | None = None, days: float = PRUNE_DAYS) -> list[Path]:
    """Mark ``folder`` (default: ``cache_folder()``) used now, and remove the folders of
    other kernel sources beside it (``kernels-<digest>``: an edit or an upgrade leaves one
    behind, 25-300 MB each) unused for ``days``.  A folder's modification time is its last
    use: each process that loads compiled kernels stamps its own.  Returns the removed
    folders; a folder that cannot be read or removed is left alone."""
    import re
    import shutil
    import time

    folder = cache_folder() if folder is None else Path(folder)
    removed = []
    try:
        if folder.is_dir():
            os.utime(folder)
        limit = time.time() - days * 86400.0
        for other in folder.parent.iterdir():
            if other == folder or not re.fullmatch(r"kernels-[0-9a-f]{16}", other.name):
                continue
            if other.is_dir() and other.stat().st_mtime < limit:
                shutil.rmtree(other, ignore_errors=True)
                if not other.exists():
                    removed.append(other)
    except OSError:
        pass
    return removed


_ROOT = Path(__file__).resolve().parent
_PACKAGE = __name__.rpartition(".")[0]

LOCK = threading.RLock()  # held while modules of the package are swapped or rebound
ACTIVE = False  # numba imported and the compiled dispatchers bound
_KERNELS: dict = {}  # plain function -> its njit options
_GENERICS: list = []  # (generic, arity, impls, inline) of every dispatch()
_COMPILED: dict = {}  # plain function -> its dispatcher, once active


def njit(func=None, *, inline=False, borrows=False):
    """Mark ``func`` a kernel: compiled in nopython mode once :func:`activate` runs, cached on
    disk (in ``cache_folder()``), plain Python before; ``inline=True`` inlines it into its
    callers (the hot path's small pieces, whose calls would cost more than they do).

    ``borrows=True``: the kernel allocates no array and keeps none; it only works on arrays
    its caller holds.  It is compiled without reference counting (numba's ``_nrt=False``):
    every array that enters one of its inlined pieces would otherwise be counted with an
    atomic instruction on the way in and out, a tenth of a stance's time.  A kernel marked so
    that allocates fails to compile, so the mark cannot hide a leak or a dangling array.
    Returns ``func`` itself, or its dispatcher once active."""
    if func is None:
        return lambda f: njit(f, inline=inline, borrows=borrows)
    if DISABLED:
        return func
    opts = dict(OPTIONS, inline="always") if inline else dict(OPTIONS)
    if borrows:
        opts["_nrt"] = False
    with LOCK:
        _KERNELS[func] = opts
        if ACTIVE:
            return _compile(func)
    return func


def compiled(func):
    """The compiled dispatcher of the kernel ``func`` (activating numba first); ``func``
    itself when compilation is off."""
    if DISABLED:
        return func
    activate()
    return _COMPILED.get(func, func)


def plain(func):
    """The plain Python function of a kernel or of its dispatcher."""
    return getattr(func, "py_func", func)


def _compile(func):
    disp = _numba.njit(**_KERNELS[func])(func)
    _COMPILED[func] = disp
    return disp


def activate() -> bool:
    """Import numba and bind the compiled kernels in place of the plain ones (once; a no-op
    when compilation is off).  Returns whether compiled code is in use."""
    global ACTIVE, DISABLED
    if ACTIVE or DISABLED:
        return ACTIVE
    with LOCK:
        if ACTIVE or DISABLED:
            return ACTIVE
        import numba

        if numba.config.DISABLE_JIT:
            DISABLED = True
            return False
        _setup_numba(numba)
        for func in list(_KERNELS):
            _compile(func)
        for generic, arity, impls, inline in _GENERICS:
            _overload(generic, arity, impls, inline)
        # every kernel module's globals (``from x import f`` included) now name dispatchers,
        # which is what numba reads while it compiles a caller
        for name, module in list(sys.modules.items()):
            if module is None or not (name == _PACKAGE or name.startswith(_PACKAGE + ".")):
                continue
            space = vars(module)
            for key, value in list(space.items()):
                try:
                    disp = _COMPILED.get(value)
                except TypeError:  # unhashable
                    continue
                if disp is not None:
                    space[key] = disp
        ACTIVE = True
        return True


_numba = None


def _setup_numba(numba) -> None:
    global _numba
    import numba.core.caching as _caching

    _numba = numba
    cache = cache_folder()
    digest = cache.name
    # numba's inliner checks its own IR pedantically and warns about variables it renamed
    # while inlining (an internal check, not an error in the compiled code)
    warnings.filterwarnings("ignore", category=numba.core.errors.NumbaIRAssumptionWarning)

    class _KernelLocator(_caching._CacheLocator):
        """Where numba caches a kernel of this package, and how it knows the cache is fresh:
        in ``cache_folder()`` (named by the digest of every kernel source), stamped with that
        digest instead of the file's modification time, so a fresh clone or checkout of the
        same sources finds the cache, and an edit anywhere in the kernels misses it."""

        def __init__(self, py_func, py_file) -> None:
            rel = Path(py_file).resolve().relative_to(_ROOT).with_suffix("")
            self._path = str(cache / ".".join(rel.parts))
            self._line = py_func.__code__.co_firstlineno

        def get_cache_path(self):
            return self._path

        def get_source_stamp(self):
            return digest

        def get_disambiguator(self):
            return str(self._line)

        @classmethod
        def from_function(cls, py_func, py_file):
            try:
                Path(py_file).resolve().relative_to(_ROOT)
            except (ValueError, OSError):
                return None  # not a kernel of this package: numba's own locators
            locator = cls(py_func, py_file)
            try:
                locator.ensure_cache_path()
            except OSError:
                return None  # an unusable folder (read-only home, a file in the way): numba's
            return locator

    locators = _caching.CompileResultCacheImpl._locator_classes
    for old in [c for c in locators if c.__name__ == "_KernelLocator"]:
        locators.remove(old)
    locators.insert(0, _KernelLocator)
    prune_cache(cache)


def cached(module: str, name: str) -> bool:
    """Whether the disk cache holds compiled code of the kernel ``name`` of ``module`` (a
    module of this package, e.g. ``"stride"``), for some argument types: read without
    importing numba, from the cache's file names."""
    folder = cache_folder() / module
    try:
        return any(folder.glob(f"*.{name}-*.nbi"))
    except OSError:
        return False


def dispatch(name: str, arity: int, impls: dict, *, inline: bool = False):
    """A generic kernel ``name(tag, a1, ..., a_arity)`` that calls ``impls[type(tag)]``.

    ``impls`` maps a tag class to a kernel taking the remaining ``arity`` arguments.
    ``inline=True`` inlines the call into its callers (the flows and leg laws, evaluated many
    times a step, where a call would cost more than the work; inlining costs compile time).
    Compiled, the choice is made while typing (a numba ``overload``, registered by
    :func:`activate`); as plain Python it is a dictionary lookup.
    """

    def generic(tag, *rest):
        return impls[type(tag)](*rest)

    generic.__name__ = generic.__qualname__ = name
    generic.__doc__ = f"``{name}`` of the family, law or method named by ``tag``."
    if DISABLED:
        return generic
    with LOCK:
        _GENERICS.append((generic, arity, impls, inline))
        if ACTIVE:
            _overload(generic, arity, impls, inline)
    return generic


def generics(table: dict, arity: dict, inline: tuple = ()) -> dict:
    """The generic kernels of a dispatch table: ``{name: name(tag, ...)}`` for each
    ``name`` of ``arity`` (its argument count after the tag), served for each tag class of
    ``table`` by that row's kernel ``name`` (a row is a module, or a dict of kernels);
    the names in ``inline`` are inlined into their callers."""

    def pick(row, name):
        return row[name] if isinstance(row, dict) else getattr(row, name)

    return {
        name: dispatch(name, n, {tag: pick(row, name) for tag, row in table.items()},
                       inline=name in inline)
        for name, n in arity.items()
    }  # fmt: skip


def _overload(generic, arity: int, impls: dict, inline: bool) -> None:
    from numba.extending import overload

    args = ", ".join(f"a{i}" for i in range(arity))

    def typer(tag, *rest):
        impl = impls.get(getattr(tag, "instance_class", None))
        if impl is None:
            return None
        scope = {"impl": _COMPILED.get(impl, impl)}
        exec(f"def call(tag, {args}):\n    return impl({args})\n", scope)  # noqa: S102
        return scope["call"]

    # overload wants the typing function's signature to match the generic's
    scope = {"typer": typer}
    exec(f"def typing(tag, {args}):\n    return typer(tag, {args})\n", scope)  # noqa: S102
    # the implementation is compiled into its callers, whose cache holds it
    inline_options = {k: val for k, val in OPTIONS.items() if k != "cache"}
    overload(
        generic,
        jit_options=inline_options,
        prefer_literal=False,
        inline="always" if inline else "never",
    )(scope["typing"])
