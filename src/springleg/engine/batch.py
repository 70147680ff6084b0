"""Many one-stride runs in one compiled call: the hot path of return maps and sweeps."""

from __future__ import annotations

import numpy as np

from springleg.engine.kernels import apex_map, specialisation
from springleg.engine.settings import SolverSettings
from springleg.errors import SpringlegError

_BLOCK = 4096  # states per compiled call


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
    settings = settings or SolverSettings()
    states = np.ascontiguousarray(states, dtype=float).reshape(-1, 2)
    Ps = model.pack()[None, :] if params is None else np.ascontiguousarray(params, dtype=float)
    if Ps.shape[0] not in (1, states.shape[0]):
        raise SpringlegError(f"params has {Ps.shape[0]} rows for {states.shape[0]} states")
    S = settings.pack(model.mass, model.leg.nominal_stiffness)
    out = np.empty_like(states)
    codes = np.empty(states.shape[0], dtype=np.int64)
    fam, law, method = specialisation(model, S)
    T = model.leg.kernel_table()
    one = Ps.shape[0] == 1
    # blocks of states, so that Ctrl-C (raised when control returns to Python) stops a large
    # mesh between blocks; each state's run is independent of the blocking
    for i in range(0, states.shape[0], _BLOCK):
        j = min(i + _BLOCK, states.shape[0])
        with np.errstate(all="ignore"):  # overflows are outcomes (plain-Python kernels warn)
            apex_map(
                fam, law, method, Ps if one else Ps[i:j], T, S, states[i:j], int(strides),
                out[i:j], codes[i:j],
            )  # fmt: skip
    return out, codes
