"""The one module that imports numba.

``SPRINGLEG_DISABLE_JIT=1`` runs every kernel as plain Python (coverage, debugging); compiled
code is cached on disk (``cache=True``) so that a second process does not recompile.

The cache lives in a folder named by a digest of every kernel source (``cache_folder``):
numba checks a cached function against its own file only, so a kernel whose callee changed
(an edit, an upgrade) would otherwise load stale code.  The folder is under
``$NUMBA_CACHE_DIR`` if set, else under ``$XDG_CACHE_HOME`` (``~/.cache``).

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


if not DISABLED:
    import numba
    from numba.core import config as _config
    from numba.extending import overload

    if numba.config.DISABLE_JIT:
        DISABLED = True
    _CACHE = str(cache_folder())
    # numba's inliner checks its own IR pedantically and warns about variables it renamed
    # while inlining (an internal check, not an error in the compiled code)
    warnings.filterwarnings("ignore", category=numba.core.errors.NumbaIRAssumptionWarning)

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
        # numba fixes a function's cache folder when it is decorated: point it at ours for
        # that moment only, so other libraries' caches stay where they are
        saved = _config.CACHE_DIR
        _config.CACHE_DIR = _CACHE
        try:
            return numba.njit(**opts)(func)
        finally:
            _config.CACHE_DIR = saved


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
