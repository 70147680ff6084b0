"""Run the compiled engine on a model from an initial state."""

from __future__ import annotations

import numpy as np

from springleg._kernels import layout as L
from springleg._kernels.stride import ENTRY_POINTS
from springleg.engine.initial import InitialState
from springleg.engine.outcomes import Outcome
from springleg.engine.results import FinalState, Samples, SimulationResult, StrideTable
from springleg.engine.settings import SolverSettings
from springleg.errors import SpringlegError

_PHASES = {L.PHASE_FLIGHT: "flight", L.PHASE_STANCE: "stance"}


def simulate(
    model,
    initial: InitialState,
    strides: int = 50,
    *,
    settings: SolverSettings | None = None,
    dense: bool = False,
) -> SimulationResult:
    """Simulate ``strides`` apex-to-apex strides of ``model`` from ``initial``.

    Parameters
    ----------
    model : ConservativeSLIP or ClockDrivenSLIP
    initial : InitialState
    strides : int
        Strides to run (>= 1); the normal outcome is ``Outcome.STRIDE_LIMIT``.
    settings : SolverSettings, optional
    dense : bool
        Also return dense samples (every stance step, flight every ``sample_dt``).

    Returns
    -------
    SimulationResult
        A fall, stall or chatter is an outcome of the result, not an exception.

    Raises
    ------
    SpringlegError
        If ``strides`` is not a positive whole number or ``initial`` is impossible.

    Examples
    --------
    >>> import math, springleg as sl
    >>> leg = sl.LegParameters(touchdown_angle=math.radians(22), stiffness=2e4, rest_length=1)
    >>> model = sl.ConservativeSLIP(mass=80.0, gravity=9.81, leg=leg)
    >>> res = sl.simulate(model, sl.InitialState(height=1.0, speed=5.0), strides=3)
    >>> res.outcome.label, res.n_strides
    ('stride_limit', 3)
    """
    if isinstance(strides, bool) or not isinstance(strides, (int, np.integer)) or strides < 1:
        raise SpringlegError(f"strides must be a whole number >= 1, got {strides!r}")
    settings = settings or SolverSettings()
    initial.check_against(model)
    P = model.pack()
    T = model.leg.kernel_table()
    S = settings.pack(model.mass, model.leg.nominal_stiffness)
    z0 = initial.vector(model)
    rec = np.empty((int(strides), L.N_REC))
    final = np.zeros(L.N_FINAL)
    buf = np.empty((0, L.N_DENSE))
    if dense:
        buf = np.empty((int(strides) * 400 + 16, L.N_DENSE))
    run = ENTRY_POINTS[(model.FAMILY, model.leg.law_kind)]
    code, n_done, nd = run(P, T, S, initial.section_code, z0, int(strides), rec, buf, final)
    if dense and nd > buf.shape[0]:
        buf = np.empty((nd + 1, L.N_DENSE))
        code, n_done, nd = run(P, T, S, initial.section_code, z0, int(strides), rec, buf, final)
    samples = None
    if dense:
        d = buf[:nd]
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
        strides=StrideTable.from_records(rec[:n_done]),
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
