"""The one module that imports numba.

``SPRINGLEG_DISABLE_JIT=1`` runs every kernel as plain Python (coverage, debugging); compiled
code is cached on disk (``cache=True``) so that a second process does not recompile.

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
import warnings
from pathlib import Path

DISABLED = os.environ.get("SPRINGLEG_DISABLE_JIT", "0").strip().lower() not in (
    "",
    "0",
    "false",
    "no",
)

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


def cache_folder() -> Path:
    """Where the compiled kernels of these sources are cached."""
    base = os.environ.get("NUMBA_CACHE_DIR") or os.path.join(
        os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache"),
        "springleg",
    )
    return Path(base) / f"kernels-{source_digest()}"


_ROOT = Path(__file__).resolve().parent

if not DISABLED:
    import numba
    import numba.core.caching as _caching
    from numba.extending import overload

    if numba.config.DISABLE_JIT:
        DISABLED = True
    _CACHE = cache_folder()
    _DIGEST = _CACHE.name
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
            self._path = str(_CACHE / ".".join(rel.parts))
            self._line = py_func.__code__.co_firstlineno

        def get_cache_path(self):
            return self._path

        def get_source_stamp(self):
            return _DIGEST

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

    if _KernelLocator not in _caching.CompileResultCacheImpl._locator_classes:
        _caching.CompileResultCacheImpl._locator_classes.insert(0, _KernelLocator)

if DISABLED:

    def njit(func=None, *, inline=False):
        """Return ``func`` unchanged: kernels run as plain Python."""
        if func is None:
            return lambda f: f
        return func

else:

    def njit(func=None, *, inline=False):
        """Compile ``func`` in nopython mode, cached on disk (in ``cache_folder()``);
        ``inline=True`` inlines it into its callers (the hot path's small pieces, whose calls
        would cost more than they do)."""
        if func is None:
            return lambda f: njit(f, inline=inline)
        opts = dict(OPTIONS, inline="always") if inline else OPTIONS
        return numba.njit(**opts)(func)


def dispatch(name: str, arity: int, impls: dict, *, inline: bool = False):
    """A generic kernel ``name(tag, a1, ..., a_arity)`` that calls ``impls[type(tag)]``.

    ``impls`` maps a tag class to a kernel taking the remaining ``arity`` arguments.
    ``inline=True`` inlines the call into its callers (the flows and leg laws, evaluated many
    times a step, where a call would cost more than the work; inlining costs compile time).
    """
    args = ", ".join(f"a{i}" for i in range(arity))

    def generic(tag, *rest):
        return impls[type(tag)](*rest)

    generic.__name__ = generic.__qualname__ = name
    generic.__doc__ = f"``{name}`` of the family, law or method named by ``tag``."
    if DISABLED:
        return generic

    def typer(tag, *rest):
        impl = impls.get(getattr(tag, "instance_class", None))
        if impl is None:
            return None
        scope = {"impl": impl}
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
    return generic
