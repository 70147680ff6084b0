"""The engine's door to the compiled kernels: which specialisation serves a model, and a note
on stderr while one is compiled (the first use of a model family, leg law and method on a
machine; numba caches it on disk for every later process)."""

from __future__ import annotations

import sys
import threading

from springleg._kernels import _jit, tags
from springleg._kernels import layout as L
from springleg._kernels.batch import apex_map
from springleg._kernels.stride import run_strides

__all__ = ["apex_map", "run_strides", "specialisation"]

_FAMILY_NAMES = {tags.Conservative: "conservative", tags.Clock: "clock-driven"}
_FAMILY_NAMES[tags.Elastica] = "clock-driven elastica"
_LAW_NAMES = {tags.Spring: "spring leg", tags.Prbm: "PRBM leg", tags.ElasticaTable: "table"}
_METHOD_NAMES = {tags.DP5: "Dormand-Prince 5(4)", tags.DOP853: "Dormand-Prince 8(5,3)"}


def specialisation(model, S):
    """The (family, law, method) tags of the compiled run that serves ``model`` with the
    settings vector ``S``."""
    return tags.entry(model.FAMILY, model.leg.law_kind, int(S[L.S_METHOD]))


def _describe(args) -> str:
    names = []
    for a in args[:3]:
        cls = getattr(a, "instance_class", None)
        for table in (_FAMILY_NAMES, _LAW_NAMES, _METHOD_NAMES):
            if cls in table:
                names.append(table[cls])
    return ", ".join(names)


if not _jit.DISABLED:
    from numba.core import event

    class _CompileNote(event.Listener):
        """Writes one line to stderr when an entry kernel starts compiling, and one when done."""

        def __init__(self) -> None:
            self._depth = threading.local()

        def on_start(self, ev) -> None:
            disp = ev.data.get("dispatcher")
            if disp is run_strides or disp is apex_map:
                sys.stderr.write(
                    f"springleg: compiling the engine for {_describe(ev.data['args'])} "
                    "(first use on this machine; cached for later runs) ...\n"
                )
                sys.stderr.flush()

        def on_end(self, ev) -> None:
            disp = ev.data.get("dispatcher")
            if disp is run_strides or disp is apex_map:
                sys.stderr.write("springleg: compiled.\n")
                sys.stderr.flush()

    event.register("numba:compile", _CompileNote())
