"""The progress protocol that long work reports through, and the no-op default.

A long computation (a study, a map, a leg-stiffness figure, an atlas) takes an optional
``progress`` argument: a callable ``progress(stage, done, total)`` that it calls with the name
of the stage it is in, the units of work done in that stage and the stage's total (``total``
0 when unknown).  It returns nothing and must be cheap: the computation calls it once per
unit, never in a kernel.  The command line turns these calls into a bar with a percentage and
the time left (``springleg.cli``); the Python API passes nothing and pays nothing.

This module sits outside the layers (like ``errors`` and ``limits``) and imports none of them.
"""

from __future__ import annotations

from collections.abc import Callable

Progress = Callable[[str, int, int], None]
"""``progress(stage, done, total)``: ``done`` of ``total`` units of ``stage`` are finished."""


def silent(stage: str, done: int, total: int) -> None:
    """The default progress: report nothing."""


def report(progress: Progress | None) -> Progress:
    """``progress``, or :func:`silent` where it is None."""
    return silent if progress is None else progress
