"""Many one-stride runs in one compiled call: the hot path of return maps and sweeps.

The compiled maps release the GIL (``nogil=True``), so a large batch is split into blocks run
by a pool of threads, one per core: both cores work without starting processes or pickling
anything.  A small batch (fewer than ``THREAD_MIN`` states) runs in the calling thread, where
a thread hand-off would cost more than it saves.  Each state's run is independent of the
blocking, so the answers do not depend on the number of threads.
"""

from __future__ import annotations

import contextlib
import os
import threading
from concurrent.futures import FIRST_EXCEPTION, ThreadPoolExecutor, wait

import numpy as np

from springleg._kernels import layout as L
from springleg._kernels._jit import DISABLED
from springleg.engine.kernels import apex_map, run_strides, specialisation
from springleg.engine.settings import SolverSettings
from springleg.errors import SpringlegError

_BLOCK = 4096  # states per compiled call (Ctrl-C is seen between calls)
THREAD_MIN = 64  # states below which a batch runs in the calling thread
_THREAD_BLOCK_MIN = 16  # smallest block handed to a thread

_pool_lock = threading.Lock()
_pool: ThreadPoolExecutor | None = None
_pool_pid = -1
_threads: int | None = None  # None: one per core this process may use


def set_threads(n: int | None) -> None:
    """Threads of the batched maps: ``None`` one per core (the default), 1 the calling
    thread only (as in each worker of a process pool, whose cores are already taken)."""
    global _threads
    if n is not None and (isinstance(n, bool) or not isinstance(n, int) or n < 1):
        raise SpringlegError(f"threads must be a whole number >= 1 or None, got {n!r}")
    _threads = n


@contextlib.contextmanager
def thread_limit(n: int | None):
    """Within the block, the batched maps use ``n`` threads (``None``: one per core)."""
    global _threads
    previous = _threads
    set_threads(n)
    try:
        yield
    finally:
        _threads = previous


def threads() -> int:
    """Threads the batched maps use now (1 when the kernels run as plain Python)."""
    if DISABLED:
        return 1  # plain-Python kernels hold the GIL: threads would only add hand-offs
    return _threads if _threads is not None else _cores()


def release_threads() -> None:
    """End the pool's threads now (they start again on the next large batch): before a
    fork, so that the child does not inherit a process with threads running."""
    global _pool
    with _pool_lock:
        if _pool is not None and _pool_pid == os.getpid():
            _pool.shutdown(wait=True)
        _pool = None


def _cores() -> int:
    try:
        return max(1, len(os.sched_getaffinity(0)))  # the cores this process may use
    except (AttributeError, OSError):
        return max(1, os.cpu_count() or 1)


def _executor(n: int) -> ThreadPoolExecutor:
    """The module's thread pool, made again in a forked child (threads do not survive a
    fork) or when the thread count changed."""
    global _pool, _pool_pid
    with _pool_lock:
        if _pool is None or _pool_pid != os.getpid() or _pool._max_workers != n:
            if _pool is not None and _pool_pid == os.getpid():
                _pool.shutdown(wait=False)
            _pool = ThreadPoolExecutor(max_workers=n, thread_name_prefix="springleg-batch")
            _pool_pid = os.getpid()
        return _pool


def _run_all(calls, threaded: bool = True) -> None:
    """Run the compiled calls ``(run, args)``: in this thread, or (``threaded``, and more
    than one thread allowed) over the pool.

    Ctrl-C reaches this (the main) thread while it waits: the blocks not yet started are
    cancelled, the running ones (short, and not interruptible inside compiled code) finish,
    and the interrupt propagates, as it did between the blocks of the serial loop.
    """
    with np.errstate(all="ignore"):  # overflows are outcomes (plain-Python kernels warn)
        n = threads()
        if n == 1 or len(calls) == 1 or not threaded:
            for run, args in calls:
                run(*args)
            return
        pool = _executor(n)
        # many small calls (one per leg law or block of a grid) go in a few bundles of about equal
        # size, so that a thread hand-off is paid per bundle, not per call
        bundles = [[] for _ in range(min(len(calls), 4 * n))]
        loads = [0] * len(bundles)
        for call in sorted(calls, key=lambda c: -_size(c)):
            k = loads.index(min(loads))
            bundles[k].append(call)
            loads[k] += _size(call)
        stop = threading.Event()
        futures = [pool.submit(_run_bundle, b, stop) for b in bundles if b]
        try:
            done, _ = wait(futures, return_when=FIRST_EXCEPTION)
            for fut in done:
                fut.result()  # a failed block raises here
        except BaseException:
            stop.set()
            for fut in futures:
                fut.cancel()
            wait(futures)
            raise


def _size(call) -> int:
    """States of a compiled call (1 for a call other than the apex map)."""
    run, args = call
    if run is apex_map:
        return int(args[6].shape[0])
    return 1


def _run_bundle(calls, stop: threading.Event) -> None:
    with np.errstate(all="ignore"):
        for run, args in calls:
            if stop.is_set():  # interrupted: the remaining blocks are not run
                return
            run(*args)


def _blocks(n_states: int, n_threads: int) -> int:
    """States per compiled call: at most ``_BLOCK``; over threads, about four blocks per
    thread so that the threads finish together although strides differ in cost."""
    if n_threads == 1 or n_states < THREAD_MIN:
        return _BLOCK
    return int(min(_BLOCK, max(_THREAD_BLOCK_MIN, -(-n_states // (4 * n_threads)))))


def call_constants(model, settings: SolverSettings):
    """What a compiled batch call takes once for all its states: ``(tags, T, S)``, the
    (family, law, method) tags of the compiled run that serves the model, the leg's table
    and the settings vector (the settings' alone: each state's default step comes from its
    own packed natural period).  Models with equal constants (the same tags and ``T``
    object, equal ``S``) and packed parameter vectors of one size share a call
    (``params=`` one row per state), however their mass and stiffness differ."""
    S = settings.pack()
    return specialisation(model, S), model.leg.kernel_table(), S


ENTRIES = ("apex_map", "run_strides")  # the compiled entries: batched maps, stride loop


def load_kernels(
    model, settings: SolverSettings | None = None, entries: tuple[str, ...] = ENTRIES
) -> None:
    """Load the compiled kernels that serve ``model`` under ``settings`` from the disk cache
    (or compile them, on their first use on a machine), and wait for them.

    Without this the first calls of a process may run on the plain-Python stand-in while the
    kernels load (``springleg.engine.kernels``).  A sweep calls it before it forks a pool,
    so that every worker starts with the compiled code.

    Parameters
    ----------
    model : ConservativeSLIP or ClockDrivenSLIP
    settings : SolverSettings, optional
        The settings the calls will use (they pick the integration method).
    entries : tuple of str
        Which entries: ``"apex_map"`` (the batched one-stride maps of return maps, searches
        and sweeps) and ``"run_strides"`` (the stride loop of ``simulate``).

    Raises
    ------
    SpringlegError
        An unknown entry; whatever the model's parameters raise when packed.
    """
    unknown = sorted(set(entries) - set(ENTRIES))
    if unknown:
        raise SpringlegError(f"unknown kernel entries {unknown}: choose from {list(ENTRIES)}")
    apex = (1.05 * model.touchdown_height + 0.01, 1.0)  # a state to run once, of any outcome
    # the arguments of a one-state batch, as apex_map_batch prepares them
    states, Ps, S, (fam, law, method), T = _prepare(
        model, np.array([apex]), None, settings or SolverSettings()
    )
    if "apex_map" in entries:
        out, codes = np.empty((1, 2)), np.empty(1, dtype=np.int64)
        apex_map.load(fam, law, method, Ps, T, S, states, 1, out, codes)
    if "run_strides" in entries:
        run_strides.load(
            fam, law, method, Ps[0], T, S, L.SECTION_APEX, np.array([0.0, 0.0, *apex, 0.0]), 1,
            np.empty((1, L.N_REC)), np.empty((0, L.N_DENSE)), np.empty(L.N_FINAL), 0.0,
        )  # fmt: skip


def _prepare(model, states, params, settings):
    states = np.ascontiguousarray(states, dtype=float).reshape(-1, 2)
    Ps = model.pack()[None, :] if params is None else np.ascontiguousarray(params, dtype=float)
    if Ps.ndim != 2 or Ps.shape[0] not in (1, states.shape[0]):
        raise SpringlegError(f"params has {Ps.shape[0]} rows for {states.shape[0]} states")
    if params is not None:
        # rows of another family or leg law would run under this model's kernel: refuse them
        want = model.pack()
        if Ps.shape[1] != want.shape[0]:
            raise SpringlegError(
                f"params rows have {Ps.shape[1]} entries, the model packs {want.shape[0]}: "
                "give rows of model.pack() of models of the same family and leg law"
            )
        for slot, what in ((L.P_FAMILY, "model family"), (L.P_REST_LAW, "rest-length law"),
                           (L.P_STIFF_LAW, "stiffness law")):  # fmt: skip
            if not np.all(Ps[:, slot] == want[slot]):
                raise SpringlegError(
                    f"params rows hold another {what} than the model: give rows of "
                    "model.pack() of models of the same family and leg law"
                )
        period = Ps[:, L.P_NATURAL_PERIOD]
        if not np.all(np.isfinite(period) & (period > 0.0)):
            # the default largest step is a share of it: 0 would step by 0 until `chatter`
            raise SpringlegError(
                "params rows must hold the model's natural period (slot P_NATURAL_PERIOD, "
                "> 0 s): give rows of model.pack()"
            )
    tags, T, S = call_constants(model, settings)
    return states, Ps, S, tags, T


def apex_map_batch(
    model,
    states: np.ndarray,
    *,
    params: np.ndarray | None = None,
    strides: int = 1,
    settings: SolverSettings | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """Map apex states ``(height, speed)`` (shape (n, 2)) through ``strides`` strides.

    Parameters
    ----------
    model : ConservativeSLIP or ClockDrivenSLIP
        The model; its packed parameters are used for every state unless ``params`` is given.
    states : array (n, 2)
        Apex heights (m) and horizontal speeds (m/s).
    params : array (n, N_P), optional
        One packed parameter vector per state (from ``model.pack()`` of varied models).
    strides : int
    settings : SolverSettings, optional

    Returns
    -------
    mapped : array (n, 2)
        The apex after ``strides`` strides; NaN where the run ended first.
    outcomes : array (n,) of int
        Outcome codes (``Outcome.from_code``); ``Outcome.STRIDE_LIMIT.code`` where it ran.
    """
    return apex_map_groups([(model, states, params)], strides=strides, settings=settings)[0]


def apex_map_groups(
    jobs, *, strides: int = 1, settings: SolverSettings | None = None
) -> list[tuple[np.ndarray, np.ndarray]]:
    """:func:`apex_map_batch` of several ``(model, states, params)`` jobs, run together.

    Models of other families, leg laws or tables are one job each; the jobs' blocks share
    the thread pool, so that many small jobs still use every core.
    Returns one ``(mapped, outcomes)`` pair per job, as :func:`apex_map_batch` does.
    """
    settings = settings or SolverSettings()
    prepared = [_prepare(m, s, p, settings) for m, s, p in jobs]
    total = sum(st.shape[0] for st, *_ in prepared)
    step = _blocks(total, threads())
    results = []
    calls = []
    for states, Ps, S, (fam, law, method), T in prepared:
        out = np.empty_like(states)
        codes = np.empty(states.shape[0], dtype=np.int64)
        results.append((out, codes))
        one = Ps.shape[0] == 1
        for i in range(0, states.shape[0], step):
            j = min(i + step, states.shape[0])
            P = Ps if one else Ps[i:j]
            args = (fam, law, method, P, T, S, states[i:j], int(strides), out[i:j], codes[i:j])
            calls.append((apex_map, args))
    if calls:
        _run_all(calls, threaded=total >= THREAD_MIN)
    return results
