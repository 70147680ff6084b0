"""Re-exports of a subpackage's public names, each imported the first time it is read.

A subpackage lists its public API in ``__all__`` and maps each name to the module that defines
it; ``from springleg.analysis import find_fixed_point`` then imports only what it needs, so the
command line's start-up does not pay for scipy, xarray or the leg tables it does not use.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable


def lazy_exports(
    package: str, names: dict[str, str], namespace: dict
) -> tuple[Callable[[str], object], Callable[[], list[str]]]:
    """``__getattr__`` and ``__dir__`` for ``package``: ``names`` maps name -> module."""

    def __getattr__(name: str) -> object:
        module = names.get(name)
        if module is None:
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        value = getattr(importlib.import_module(module), name)
        namespace[name] = value  # later reads skip this function
        return value

    def __dir__() -> list[str]:
        return sorted(set(namespace) | set(names))

    return __getattr__, __dir__
