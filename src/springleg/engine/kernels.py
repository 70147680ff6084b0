"""The engine's door to the compiled kernels.

``run_strides`` and ``apex_map`` here take the kernels' arguments and pick what runs them:

- the compiled specialisation (model family, leg law, method), once it is ready;
- while it is still compiling (its first use on a machine; numba caches it on disk for every
  later process) or loading from that cache, a small call (a chunk of a few dozen strides, a
  handful of states) runs on the same kernels as plain Python (``springleg._kernels._plain``),
  so the first stride of a fresh process needs no compile; a larger call waits for it.

The compile runs in a background thread, with a line on stderr when it starts and ends
(``SPRINGLEG_COMPILE_NOTE=0`` silences them; ``SPRINGLEG_PLAIN_STANDIN=0`` makes every
call wait for the compiled kernel instead of running on the plain copy); a process that
ends first waits for it at exit (so that the next run starts at once; Ctrl-C skips the
wait).  Plain and compiled runs
execute the same source and agree to the last bit on this machine
(``tests/test_engine_v2.py``).
"""

from __future__ import annotations

import atexit
import os
import sys
import threading

import numpy as np

from springleg._kernels import _jit, _plain, tags
from springleg._kernels import batch as _batch
from springleg._kernels import layout as L
from springleg._kernels import stride as _stride

__all__ = ["apex_map", "run_strides", "specialisation", "wait_for_compiles"]

INTERPRET_STRIDES = 64  # the most strides a call runs uncompiled while its kernel compiles

_FAMILY_NAMES = {tags.Conservative: "conservative", tags.Clock: "clock-driven"}
_FAMILY_NAMES[tags.Elastica] = "clock-driven elastica"
_LAW_NAMES = {tags.Spring: "spring leg", tags.Prbm: "PRBM leg", tags.ElasticaTable: "table"}
_METHOD_NAMES = {tags.DP5: "Dormand-Prince 5(4)", tags.DOP853: "Dormand-Prince 8(5,3)"}


def specialisation(model, S):
    """The (family, law, method) tags of the compiled run that serves ``model`` with the
    settings vector ``S``."""
    return tags.entry(model.FAMILY, model.leg.law_kind, int(S[L.S_METHOD]))


def _standin() -> bool:
    """Whether small calls may run on the plain copy while a kernel compiles
    (``SPRINGLEG_PLAIN_STANDIN=0``: every call waits for the compiled kernel)."""
    return os.environ.get("SPRINGLEG_PLAIN_STANDIN", "1").strip() != "0"


def _note(text: str) -> None:
    if os.environ.get("SPRINGLEG_COMPILE_NOTE", "1").strip() != "0":
        sys.stderr.write(text)


def _describe(args) -> str:
    names = []
    for a in args[:3]:
        cls = getattr(a, "instance_class", None) or type(a)  # a numba type, or a tag
        for table in (_FAMILY_NAMES, _LAW_NAMES, _METHOD_NAMES):
            if cls in table:
                names.append(table[cls])
    return ", ".join(names)


class _Entry:
    """A compiled entry kernel with its plain stand-in while it compiles."""

    def __init__(self, compiled, module: str, size, probe) -> None:
        self.compiled = compiled
        self.module = module
        self.size = size  # strides a call runs
        self.probe = probe  # the smallest call with the same argument types
        self.ready: set = set()
        self.threads: dict = {}
        self.lock = threading.Lock()

    def _compile(self, key, args) -> None:
        try:
            with np.errstate(all="ignore"):
                self.compiled(*self.probe(args))
        except BaseException:  # noqa: BLE001 - the caller compiles again and sees the error
            return
        with self.lock:
            self.ready.add(key)

    def __call__(self, *args):
        if _jit.DISABLED:
            return self.compiled(*args)
        key = tuple(type(a) for a in args[:3])
        if key in self.ready:
            return self.compiled(*args)
        with self.lock:
            thread = self.threads.get(key)
            if thread is None:
                # the plain copy is imported first: its import swaps modules in sys.modules
                # for a moment, which must not overlap numba's compile or cache load
                _plain.load()
                # compiles, or loads from the disk cache (quick), while this call goes on
                thread = threading.Thread(
                    target=self._compile, args=(key, args), daemon=True, name="springleg-jit"
                )
                self.threads[key] = thread
                thread.start()
        if not thread.is_alive() or self.size(args) > INTERPRET_STRIDES or not _standin():
            thread.join()
            return self.compiled(*args)
        plain = getattr(_plain.load()[self.module], self.compiled.__name__)
        return plain(*(_plain.plain_tag(a) for a in args[:3]), *args[3:])


def _stride_probe(args):
    fam, law, method, P, T, S, section, z0 = args[:8]
    return (
        fam, law, method, P.copy(), T, S.copy(), int(section), z0.copy(), 1,
        np.empty((1, L.N_REC)), np.empty((0, L.N_DENSE)), np.empty(L.N_FINAL), 0.0,
    )  # fmt: skip


def _batch_probe(args):
    fam, law, method, Ps, T, S, states, n_strides, out, codes = args
    return (
        fam, law, method, Ps[:1].copy(), T, S.copy(), states[:1].copy(), int(n_strides),
        out[:1].copy(), codes[:1].copy(),
    )  # fmt: skip


run_strides = _Entry(_stride.run_strides, "stride", lambda a: int(a[8]), _stride_probe)
apex_map = _Entry(_batch.apex_map, "batch", lambda a: int(a[6].shape[0]) * int(a[7]), _batch_probe)
_ABANDONED = threading.Event()
_COMPILING = threading.Event()


class _CompileNote:
    """Writes a line to stderr when an entry kernel starts compiling, and when it is done."""

    def __init__(self) -> None:
        from numba.core import event

        class Listener(event.Listener):
            def on_start(self, ev) -> None:
                if ev.data.get("dispatcher") in _ENTRY_KERNELS:
                    _COMPILING.set()
                    _note(
                        f"springleg: compiling the engine for {_describe(ev.data['args'])} "
                        "(first use on this machine; cached for later runs) ...\n"
                    )

            def on_end(self, ev) -> None:
                if ev.data.get("dispatcher") in _ENTRY_KERNELS:
                    _COMPILING.clear()
                    _note("springleg: compiled.\n")

        event.register("numba:compile", Listener())


_ENTRY_KERNELS = (_stride.run_strides, _batch.apex_map)
if not _jit.DISABLED:
    _CompileNote()


def wait_for_compiles() -> None:
    """Wait for the background compiles to finish (their code then lands in the cache)."""
    threads = [t for e in (run_strides, apex_map) for t in e.threads.values() if t.is_alive()]
    if not threads or _ABANDONED.is_set():
        return
    if _COMPILING.is_set():
        _note(
            "springleg: finishing the compile so that later runs start at once (Ctrl-C skips) ...\n"
        )
    try:
        for t in threads:
            t.join()
    except KeyboardInterrupt:
        pass


def abandon_compiles() -> None:
    """Do not wait for background compiles at exit (an interrupted or terminated run)."""
    _ABANDONED.set()


def _before_fork() -> None:
    # a child forked while numba compiles in a thread would inherit numba's compiler lock held
    # by a thread it does not have, and hang on its first compile: finish the compile first
    for entry in (run_strides, apex_map):
        for thread in list(entry.threads.values()):
            if thread.is_alive():
                thread.join()


atexit.register(wait_for_compiles)
os.register_at_fork(before=_before_fork)
