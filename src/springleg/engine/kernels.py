"""The engine's door to the compiled kernels.

``run_strides`` and ``apex_map`` here take the kernels' arguments and pick what runs them:

- the compiled specialisation (model family, leg law, method), once it is ready;
- before numba is loaded at all, the process's first small calls (up to ``PLAIN_STRIDES``
  strides a call, ``PLAIN_BUDGET`` in all) when the disk cache already holds the kernel: they
  run as plain Python, so that a short run does not wait the quarter of a second that
  importing numba takes (``springleg._kernels._jit``); the next call loads the compiled code;
- while a specialisation is still compiling (its first use on a machine; numba caches it on
  disk for every later process), a small call (a chunk of a few dozen strides, a handful of
  states) runs on the same kernels as plain Python (``springleg._kernels._plain``), so the
  first stride of a fresh process needs no compile; a larger call waits for it;
- while it loads from the disk cache (half a second), small calls stand in for the first
  ``LOAD_STANDIN`` of plain work (a short command, such as one fixed point, is done by
  then); after that every call waits for the load, up to ``LOAD_WAIT`` from its start: a
  plain call runs a hundred times slower and, holding the GIL, slows the load down.  Where
  numba reports a compile instead (the cache holds the kernel for other types only), or the
  load outlasts ``LOAD_WAIT``, small calls stand in again.

The compile runs in a background thread, with a line on stderr when it starts and ends
(``SPRINGLEG_COMPILE_NOTE=0`` silences them; ``SPRINGLEG_PLAIN_STANDIN=0`` makes every
call wait for the compiled kernel instead of running as plain Python); a process that
ends first waits for it at exit (so that the next run starts at once; Ctrl-C skips the
wait).  Plain and compiled runs execute the same source and agree to the last bit on this
machine (``tests/test_engine_v2.py``), so which one ran a call does not show in its result.
"""

from __future__ import annotations

import atexit
import os
import sys
import threading
import time

import numpy as np

from springleg._kernels import _jit, _plain, tags
from springleg._kernels import batch as _batch
from springleg._kernels import layout as L
from springleg._kernels import stride as _stride

__all__ = ["apex_map", "run_strides", "specialisation", "wait_for_compiles"]

INTERPRET_STRIDES = 64  # the most strides a call runs uncompiled while its kernel compiles
PLAIN_STRIDES = 16  # the most strides a call runs as plain Python before numba is loaded
PLAIN_BUDGET = 64  # ... and the most, over all calls, before the compiled code is loaded
# processor seconds of plain calls of a kernel while it loads from the disk cache (each call
# already under way when the share runs out finishes) ...
LOAD_STANDIN = 0.2
LOAD_WAIT = 3.0  # ... after which calls wait for the load, until this long from its start
_budget_lock = threading.Lock()
_plain_spent = 0  # strides run as plain Python before numba was loaded
_plain_running = 0  # such calls under way (the compiled kernels are not bound meanwhile)
_plain_done = threading.Condition(_budget_lock)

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


def _plain_first(n: int) -> bool:
    """Whether a call of ``n`` strides runs as plain Python without loading numba (and if
    so, counts it)."""
    global _plain_spent, _plain_running
    with _budget_lock:
        if _jit.ACTIVE or n > PLAIN_STRIDES or _plain_spent + n > PLAIN_BUDGET:
            return False
        _plain_spent += n
        _plain_running += 1
        return True


def _plain_finished() -> None:
    global _plain_running
    with _budget_lock:
        _plain_running -= 1
        _plain_done.notify_all()


def _activate() -> None:
    """Load numba and bind the compiled kernels, once no plain call is under way (it would
    otherwise meet compiled callees half-way)."""
    if not _jit.ACTIVE:
        with _budget_lock:
            _plain_done.wait_for(lambda: _plain_running == 0)
            _jit.activate()
    _CompileNote.register()


class _Entry:
    """A compiled entry kernel with its plain stand-ins."""

    def __init__(self, kernel, module: str, size, probe) -> None:
        self.kernel = _jit.plain(kernel)  # the plain function (the package's own)
        self.name = self.kernel.__name__
        self.module = module
        self.size = size  # strides a call runs
        self.probe = probe  # the smallest call with the same argument types
        self.ready: set = set()
        self.threads: dict = {}
        self.started: dict = {}  # when each key's compile or load began (time.monotonic)
        self.plain_time: dict = {}  # seconds of plain calls of each key while it loaded
        self.lock = threading.Lock()
        self._in_cache = False
        self._dispatcher = None

    @property
    def compiled(self):
        """The compiled dispatcher (loading numba first)."""
        disp = self._dispatcher
        if disp is None:
            disp = self._dispatcher = _jit.compiled(self.kernel)
        return disp

    def _compile(self, key, args) -> None:
        try:
            with np.errstate(all="ignore"):
                self.compiled(*self.probe(args))
        except BaseException:  # noqa: BLE001 - the caller compiles again and sees the error
            return
        with self.lock:
            self.ready.add(key)

    def _cached(self) -> bool:
        # a kernel the disk cache does not hold yet compiles at once (in the background),
        # so that a short first run still leaves a warm cache behind
        if not self._in_cache:
            self._in_cache = _jit.cached(self.module, self.name)
        return self._in_cache

    def _start(self, key, args) -> threading.Thread:
        """The thread that compiles ``key``'s kernel, or loads it from the disk cache (started
        by the first call of those types; later calls get the same thread)."""
        with self.lock:
            thread = self.threads.get(key)
            if thread is None:
                # the plain copy is imported first: its import swaps modules in sys.modules
                # for a moment, which must not overlap numba's compile or cache load
                _plain.load()
                # compiles, or loads from the disk cache (quick), while the caller goes on
                thread = threading.Thread(
                    target=self._compile, args=(key, args), daemon=True, name="springleg-jit"
                )
                self.threads[key] = thread
                self.started[key] = time.monotonic()
                thread.start()
        return thread

    def load(self, *args) -> None:
        """Compile the kernel for the types of ``args`` now (or load it from the disk cache),
        and wait for it: the calls that follow run compiled from the first, and a process
        forked after this hands its workers the compiled code.  A compile that failed in
        the background is run again here, so that its error reaches the caller."""
        if _jit.DISABLED:
            return
        key = tuple(type(a) for a in args[:3])
        if key in self.ready:
            return
        _activate()
        self._start(key, args).join()
        if key not in self.ready:
            with np.errstate(all="ignore"):
                self.compiled(*self.probe(args))

    def _wait_for_load(self, key, thread: threading.Thread) -> bool:
        """Wait for a load from the disk cache, until ``LOAD_WAIT`` from its start or until
        numba reports a compile (the cache held other types only): whether it is done."""
        deadline = self.started[key] + LOAD_WAIT
        while thread.is_alive() and not _COMPILING.is_set():
            left = deadline - time.monotonic()
            if left <= 0.0:
                break
            thread.join(min(0.05, left))
        return not thread.is_alive()

    def __call__(self, *args):
        if _jit.DISABLED:
            return self.kernel(*args)
        key = tuple(type(a) for a in args[:3])
        if key in self.ready:
            return self.compiled(*args)
        if not _jit.ACTIVE and _standin() and self._cached() and _plain_first(self.size(args)):
            try:
                return self.kernel(*args)  # numba not loaded: the package's kernels are plain
            finally:
                _plain_finished()
        _activate()
        compiled = self.compiled
        thread = self._start(key, args)
        if not thread.is_alive() or self.size(args) > INTERPRET_STRIDES or not _standin():
            thread.join()
            return compiled(*args)
        # a load from the disk cache, unless numba reports a compile (it does on a miss only)
        loading = self._cached() and not _COMPILING.is_set()
        if loading and self.plain_time.get(key, 0.0) >= LOAD_STANDIN:
            # the load's share of plain work is spent: wait for it
            if self._wait_for_load(key, thread):
                return compiled(*args)
        plain = getattr(_plain.load()[self.module], self.name)
        t0 = time.thread_time()  # this thread's processor time: not its waits for the GIL
        try:
            return plain(*(_plain.plain_tag(a) for a in args[:3]), *args[3:])
        finally:
            if loading:
                with self.lock:
                    spent = self.plain_time.get(key, 0.0) + time.thread_time() - t0
                    self.plain_time[key] = spent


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

    _registered = False
    _lock = threading.Lock()  # the batched maps' threads may both be first

    @classmethod
    def register(cls) -> None:
        with cls._lock:
            if cls._registered or _jit.DISABLED:
                return
            cls._registered = True
            cls._listen()

    @classmethod
    def _listen(cls) -> None:
        from numba.core import event

        entries = tuple(_jit.compiled(e.kernel) for e in (run_strides, apex_map))

        depth = [0]  # apex_map compiles run_strides inside its own compile: one note

        class Listener(event.Listener):
            def on_start(self, ev) -> None:
                if ev.data.get("dispatcher") in entries:
                    depth[0] += 1
                    if depth[0] == 1:
                        _COMPILING.set()
                        _note(
                            f"springleg: compiling the engine for {_describe(ev.data['args'])} "
                            "(first use on this machine; cached for later runs) ...\n"
                        )

            def on_end(self, ev) -> None:
                if ev.data.get("dispatcher") in entries:
                    depth[0] -= 1
                    if depth[0] == 0:
                        _COMPILING.clear()
                        _note("springleg: compiled.\n")

        event.register("numba:compile", Listener())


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
