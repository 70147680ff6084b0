"""Run the compiled engine on a model from an initial state."""

from __future__ import annotations

import time

import numpy as np

from springleg import _validate as v
from springleg._kernels import layout as L
from springleg._progress import Progress, report
from springleg.engine.initial import InitialState
from springleg.engine.kernels import run_strides, specialisation
from springleg.engine.outcomes import Outcome
from springleg.engine.results import FinalState, Samples, SimulationResult, StrideTable
from springleg.engine.settings import SolverSettings
from springleg.errors import SpringlegError
from springleg.limits import MAX_DENSE_STRIDES, MAX_STRIDES

_PHASES = {L.PHASE_FLIGHT: "flight", L.PHASE_STANCE: "stance"}


# strides per compiled call: the first chunk, the largest, and the time a chunk may take
# before it stops growing (a Ctrl-C waits at most about this long)
_FIRST_CHUNK = 64
_MAX_CHUNK = 65_536
_CHUNK_SECONDS = 0.1
STAGE = "strides"  # the stage simulate reports its progress under


def simulate(
    model,
    initial: InitialState,
    strides: int = 50,
    *,
    settings: SolverSettings | None = None,
    dense: bool = False,
    progress: Progress | None = None,
) -> SimulationResult:
    """Simulate ``strides`` apex-to-apex strides of ``model`` from ``initial``.

    Parameters
    ----------
    model : ConservativeSLIP or ClockDrivenSLIP
    initial : InitialState
    strides : int
        Strides to run, 1 to ``MAX_STRIDES`` (10^6; with ``dense``, ``MAX_DENSE_STRIDES``,
        10^4); the normal outcome is ``Outcome.STRIDE_LIMIT``.
    settings : SolverSettings, optional
    dense : bool
        Also return dense samples (every stance step, flight every ``sample_dt``).
    progress : callable, optional
        ``progress("strides", done, strides)`` (``springleg._progress``) at the start and
        after each chunk of strides the kernel runs.

    Returns
    -------
    SimulationResult
        A fall, stall or chatter is an outcome of the result, not an exception.

    Raises
    ------
    SpringlegError
        If an argument has the wrong type, ``strides`` is not a whole number within the
        limits, or ``initial`` is impossible for the model.

    Notes
    -----
    The compiled kernel runs the strides in chunks (from 64 strides, growing while a chunk
    takes under 0.1 s), each going on exactly from the state and step size where the last
    ended, so a KeyboardInterrupt (Ctrl-C) stops a long run between chunks and the result
    does not depend on the chunking.

    Examples
    --------
    >>> import math, springleg as sl
    >>> leg = sl.SpringLeg(touchdown_angle=math.radians(22),
    ...     rest_length=sl.ConstantRestLength(length=1.0),
    ...     stiffness=sl.ConstantStiffness(stiffness=2e4))
    >>> model = sl.ConservativeSLIP(mass=80.0, gravity=9.81, leg=leg)
    >>> res = sl.simulate(model, sl.InitialState(height=1.0, speed=5.0), strides=3)
    >>> res.outcome.label, res.n_strides
    ('stride_limit', 3)
    """
    v.model(model)
    v.instance("initial", initial, InitialState, "a springleg.InitialState")
    settings = v.settings(settings) or SolverSettings()
    n = v.whole("strides", strides, 1, MAX_STRIDES, "(springleg.limits.MAX_STRIDES)")
    if dense:
        v.whole(
            "strides with dense output",
            n,
            1,
            MAX_DENSE_STRIDES,
            "(springleg.limits.MAX_DENSE_STRIDES; dense output keeps ~400 samples a stride)",
        )
    initial.check_against(model)
    P = model.pack()
    T = model.leg.kernel_table()
    S = settings.pack()
    z0 = initial.vector(model)
    if not np.all(np.isfinite(z0)):
        raise SpringlegError(
            f"the initial state {v.short(z0.tolist())} is not finite: check [initial]"
        )
    rec = np.empty((n, L.N_REC))
    final = np.zeros(L.N_FINAL)
    fam, law, method = specialisation(model, S)
    pieces = []
    section, done, h, chunk = initial.section_code, 0, 0.0, _FIRST_CHUNK
    code = L.OUT_STRIDE_LIMIT
    say = report(progress)
    say(STAGE, 0, n)
    while done < n:
        # the kernel runs a chunk of strides at a time, so that Ctrl-C (KeyboardInterrupt,
        # raised when control returns to Python) lands between chunks; each chunk goes on
        # from where the last ended (its state and step size), so the strides are the same
        # as those of one call
        k = min(chunk, n - done)
        buf = np.empty((k * 400 + 16 if dense else 0, L.N_DENSE))
        t_start = time.perf_counter()
        # an overflow ends the run as Outcome.NON_FINITE; numpy's warnings (raised when the
        # kernels run as plain Python) would only repeat it on stderr
        with np.errstate(all="ignore"):
            code, k_done, nd = run_strides(
                fam, law, method, P, T, S, section, z0, k, rec[done:], buf, final, h
            )
            if dense and nd > buf.shape[0]:
                buf = np.empty((nd + 1, L.N_DENSE))
                code, k_done, nd = run_strides(
                    fam, law, method, P, T, S, section, z0, k, rec[done:], buf, final, h
                )
        done += k_done
        say(STAGE, done, n)
        if dense:
            # a chunk that ran to its end closes with the apex, where the next one starts
            last = code != L.OUT_STRIDE_LIMIT or done >= n
            pieces.append(buf[: nd if last else nd - 1].copy())  # frees the spare rows
        if code != L.OUT_STRIDE_LIMIT:
            break
        z0 = final[: L.F_PHASE].copy()
        section, h = L.SECTION_APEX, float(final[L.F_STEP])
        if time.perf_counter() - t_start < _CHUNK_SECONDS:
            chunk = min(2 * chunk, _MAX_CHUNK)
    samples = None
    if dense:
        d = np.concatenate(pieces) if pieces else np.empty((0, L.N_DENSE))
        samples = Samples(
            t=d[:, L.D_T],
            x=d[:, L.D_X],
            y=d[:, L.D_Y],
            vx=d[:, L.D_VX],
            vy=d[:, L.D_VY],
            phase=d[:, L.D_PHASE].astype(np.int8),
            foot_x=d[:, L.D_FOOT_X],
        )
    return SimulationResult(
        outcome=Outcome.from_code(int(code)),
        strides=StrideTable.from_records(rec[:done]),
        final=FinalState(
            t=float(final[L.F_T]),
            x=float(final[L.F_X]),
            y=float(final[L.F_Y]),
            vx=float(final[L.F_VX]),
            vy=float(final[L.F_VY]),
            phase=_PHASES[int(final[L.F_PHASE])],
        ),
        model=model,
        initial=initial,
        settings=settings,
        samples=samples,
    )
