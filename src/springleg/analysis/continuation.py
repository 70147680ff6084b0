"""Continuation of a branch of periodic gaits along one parameter.

Pseudo-arclength continuation of G(x, p) = P(x; p) - x = 0 in scaled coordinates (each state
coordinate by max(|x0|, 0.1), the parameter by the range asked for): a secant-free tangent
predictor (the null vector of [G_x, G_p]), a Newton corrector on G = 0 plus the arclength
condition, and step halving on failure.  Because the tangent can turn, the branch goes round
folds: a fold is marked where the parameter component of the tangent changes sign (two fixed
points merge there and vanish beyond it; a multiplier passes through +1), a period doubling
(flip) where det(P_x + I) changes sign (a multiplier passes through -1).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np

from springleg import _validate
from springleg._progress import Progress, report
from springleg._solvers import CONVERGED, ResidualTest
from springleg.analysis.fixedpoints import ACCEPT_FLOOR, _multipliers, find_fixed_point
from springleg.analysis.jacobian import fd_jacobian
from springleg.analysis.parameters import canonical, check_applies, level_energy, with_parameter
from springleg.analysis.returnmap import ReturnMap
from springleg.errors import SpringlegError
from springleg.limits import MAX_BRANCH_POINTS

# Newton iterations of the corrector at one arclength step before the step is halved
CORRECTOR_ITERATIONS = 10


@dataclass(frozen=True)
class Branch:
    """A branch of fixed points along parameter ``name`` (in the unit the name gives).

    Made by :func:`continue_branch`; one entry per point along each array's first axis.

    Parameters
    ----------
    name : str
        The parameter continued (``springleg.analysis.PARAMETERS``, or ``*_deg``).
    parameter : numpy.ndarray
        Its value at each point (the name's unit).
    state : numpy.ndarray
        The fixed point in the section's coordinates, one row per point.
    apex_height : numpy.ndarray
        Apex height of each gait (m).
    apex_speed : numpy.ndarray
        Apex speed of each gait (m/s).
    multipliers : numpy.ndarray
        The multipliers at each point (complex, one row per point).
    folds, flips : tuple of int
        Indices of the points where the branch turns back (a multiplier crosses +1) and
        where a period doubling occurs (a multiplier crosses -1).
    message : str
        Why the branch ended.
    state_names : tuple of str
        The names of the ``state`` columns.
    """

    name: str
    parameter: np.ndarray
    state: np.ndarray
    apex_height: np.ndarray
    apex_speed: np.ndarray
    multipliers: np.ndarray
    folds: tuple[int, ...] = ()
    flips: tuple[int, ...] = ()
    message: str = ""
    state_names: tuple[str, ...] = field(default=())

    @property
    def stable(self) -> np.ndarray:
        return (
            np.max(np.abs(self.multipliers), axis=1) < 1.0 if len(self.parameter) else np.array([])
        )

    def __len__(self) -> int:
        return len(self.parameter)


class _Family:
    """P(x; p) for one parameter: model copies, or energy levels of the conservative model."""

    def __init__(self, model, name, section, level_default, settings=None):
        self.model, self.name, self.section = model, name, section
        self.base, _ = canonical(name)
        self.level = self.base in ("energy", "level_speed")
        self.level_default = level_default
        self.kw = {"settings": settings} if settings is not None else {}

    def rmap(self, p: float) -> ReturnMap:
        if self.level:
            return ReturnMap(
                self.model,
                section=self.section,
                energy=level_energy(self.model, self.base, p),
                **self.kw,
            )
        m = with_parameter(self.model, self.name, p)
        energy = self.level_default if m.section.energy_level else None
        return ReturnMap(m, section=self.section, energy=energy, **self.kw)

    def G(self, x, p):
        r = self.rmap(p)
        px, _ = r(x)
        return px - x

    def jac(self, x, p, dp_scale):
        r = self.rmap(p)
        Gx = fd_jacobian(r, x) - np.eye(x.size)
        dp = 1e-6 * max(abs(p), min(dp_scale, 1.0))
        # central differences; one-sided where a side leaves the parameter's valid range
        # (damping 0, or a range far larger than the parameter)
        try:
            lower = self.G(x, p - dp)
        except SpringlegError:
            return Gx, (self.G(x, p + dp) - self.G(x, p)) / dp
        try:
            upper = self.G(x, p + dp)
        except SpringlegError:
            return Gx, (self.G(x, p) - lower) / dp
        return Gx, (upper - lower) / (2 * dp)


def _null(Gx, Gp):
    M = np.column_stack([Gx, Gp])
    _, _, vt = np.linalg.svd(M)
    return vt[-1]


def _range_message(name, P, folds, start, stop) -> str:
    """Why a branch that left [start, stop] ended: at which end, and where it turned."""
    turns = ", ".join(f"{name} = {P[i]:.6g}" for i in folds)
    past_stop = (P[-1] - stop) * (stop - start) >= 0
    if not folds:
        return f"reached the end of the range ({name} = {stop:g})"
    where = f"its end, {name} = {stop:g}" if past_stop else f"its start, {name} = {start:g}"
    return f"turned back at a fold at {turns}, then left the range at {where}"


def _point(p, x, mu, t, ds, sx) -> dict:
    """Everything the continuation needs to go on from an accepted point (exact arrays)."""
    return {
        "parameter": np.array(p, dtype=float),
        "state": np.array(x, dtype=float),
        "multipliers": np.array(mu, dtype=complex),
        "tangent": np.array(t, dtype=float),
        "step": np.array(ds, dtype=float),
        "scale": np.array(sx, dtype=float),
    }


def _resumed(points: Sequence[dict]):
    """The loop state after the last of ``points`` (as recorded by ``_point``)."""
    last = points[-1]
    return (
        np.array(last["state"], dtype=float),
        float(last["parameter"]),
        np.array(last["tangent"], dtype=float),
        float(last["step"]),
        np.array(last["scale"], dtype=float),
        [float(r["parameter"]) for r in points],
        [np.array(r["state"], dtype=float) for r in points],
        [np.array(r["multipliers"], dtype=complex) for r in points],
    )


def check_branch(
    model,
    guess,
    name: str,
    start: float,
    stop: float,
    *,
    max_points: int = 300,
    tol: float = 1e-10,
    step: float = 0.02,
    settings=None,
):
    """Check the arguments of :func:`continue_branch` before any work (a caller about to
    replace an old result calls it first): returns (start, stop, max_points, guess array).

    Raises
    ------
    SpringlegError
        For any argument :func:`continue_branch` would refuse, including a start value at
        which the model is invalid.
    """
    _validate.model(model)
    _validate.instance("name", name, str, "a parameter name such as 'stiffness'")
    canonical(name)
    check_applies(model, name)
    start, stop = _validate.finite("start", start), _validate.finite("stop", stop)
    if start == stop:
        raise SpringlegError(f"the range {start}:{stop} is empty: give two different values")
    max_points = _validate.whole(
        "max_points",
        max_points,
        1,
        MAX_BRANCH_POINTS,
        "(springleg.limits.MAX_BRANCH_POINTS)",
    )
    _validate.positive("tol", tol)
    _validate.positive("step", step)
    _validate.settings(settings)
    guess = _validate.vector("guess", guess, 2, "(apex height m, apex speed m/s)")
    base, _ = canonical(name)
    if base not in ("energy", "level_speed"):
        with_parameter(model, name, start)  # the model must exist at the start
    return start, stop, max_points, guess


STAGE = "continuation"  # the stage continue_branch reports its progress under
PER_MILLE = 1000


def continue_branch(
    model,
    guess,
    name: str,
    start: float,
    stop: float,
    *,
    section: str = "apex",
    max_points: int = 300,
    tol: float = 1e-10,
    step: float = 0.02,
    settings=None,
    resume: Sequence[dict] | None = None,
    on_point: Callable[[int, dict], None] | None = None,
    progress: Progress | None = None,
) -> Branch:
    """Follow the fixed point near ``guess`` (apex height, speed) from ``start`` to ``stop``.

    ``name`` is a parameter of :data:`springleg.analysis.PARAMETERS` (``*_deg`` for degrees).
    For the conservative model a model parameter is continued at the energy of ``guess``;
    ``energy`` or ``level_speed`` continue across energy levels.  ``step`` is the initial arclength
    step as a fraction of the range.  The branch goes round folds; it ends when it leaves
    [start, stop], after ``max_points`` (1 to ``MAX_BRANCH_POINTS``, 10^4), or when the step
    underflows (the message says which).  ``settings`` are the engine settings of the maps
    (default ``returnmap.analysis_settings()``).  Bad input raises ``SpringlegError``.

    ``on_point(i, point)`` is called as each point ``i`` is accepted, with the whole state
    the continuation needs to go on from it (arrays: ``parameter``, ``state``,
    ``multipliers``, ``tangent``, ``step``, ``scale``); ``resume``, the points 0..n-1 so
    recorded by an interrupted run of the same call, continues from the last of them and
    gives exactly the branch of an uninterrupted run (the start's fixed point and tangent are
    found again, a cheap step, and then replaced by the record).

    Parameters
    ----------
    model : ConservativeSLIP or ClockDrivenSLIP
        The model at which the branch starts (its ``name`` parameter is replaced).
    guess : (float, float)
        Apex height (m) and apex speed (m/s) near the first gait.
    name : str
        The parameter to continue along.
    start, stop : float
        The range of the parameter, in its unit.
    section : {"apex", "touchdown"}
        The section of the return map.
    max_points : int
        Points at most (1 to ``MAX_BRANCH_POINTS``).
    tol : float
        Residual of each corrector.
    step : float
        First arclength step, as a fraction of the range.
    settings : SolverSettings, optional
        Engine settings of the maps.
    resume : sequence of dict, optional
        Points recorded by ``on_point`` in an interrupted run of the same call.
    on_point : callable, optional
        ``on_point(i, point)``, called as each point is accepted.
    progress : callable, optional
        ``progress("continuation", done, 1000)`` (``springleg._progress``) as each point is
        accepted: the share of the work done in thousandths, the larger of the share of
        [start, stop] covered (the farthest parameter reached, since the branch can turn back
        at a fold) and the share of ``max_points`` accepted; 1000 when the branch ends.

    Returns
    -------
    Branch

    Raises
    ------
    SpringlegError
        Bad input, or no gait near ``guess`` at ``start``.
    """
    start, stop, max_points, guess = check_branch(
        model,
        guess,
        name,
        start,
        stop,
        max_points=max_points,
        tol=tol,
        step=step,
        settings=settings,
    )
    base, _ = canonical(name)
    level_default = None
    if model.section.energy_level and base not in ("energy", "level_speed"):
        level_default = _validate.derived(
            "the energy level", model.energy(0.0, guess[0], guess[1], 0.0), "the guess"
        )
    fam = _Family(model, name, section, level_default, settings)
    r0 = fam.rmap(start)
    fp = find_fixed_point(
        r0.model,
        guess,
        section=section,
        energy=r0.energy,
        tol=tol,
        jacobian="fd",
        settings=r0.settings,
    )
    if not fp.converged:
        return Branch(
            name,
            np.array([]),
            np.zeros((0, r0.dim)),
            np.array([]),
            np.array([]),
            np.zeros((0, r0.dim), complex),
            message=f"no fixed point at the start: {fp.message}",
            state_names=r0.names,
        )
    x = np.array(fp.state)
    p = float(start)
    span = abs(stop - start)
    lo, hi = min(start, stop), max(start, stop)
    sx = np.maximum(np.abs(x), 0.1)
    scale = np.concatenate([sx, [span]])  # u_scaled = u / scale

    def tangent(x, p, prev=None):
        """Unit tangent of the branch at (x, p) and G_x there; None where undefined."""
        try:
            Gx, Gp = fam.jac(x, p, span)
        except SpringlegError:
            return None
        if not (np.all(np.isfinite(Gx)) and np.all(np.isfinite(Gp))):
            return None
        t = _null(Gx * sx[None, :], Gp * span)
        if prev is None:
            t = t if t[-1] * (stop - start) > 0 else -t
        elif t @ prev < 0:
            t = -t
        return t, Gx

    first = tangent(x, p)
    if first is None:
        return Branch(
            name,
            np.array([p]),
            x[None, :].copy(),
            np.array([fp.apex_height]),
            np.array([fp.apex_speed]),
            np.array([fp.multipliers], dtype=complex),
            message=f"the map is undefined next to the start: no branch leaves {name} = {p:g}",
            state_names=r0.names,
        )
    t, Gx = first
    params, states, mults = [p], [x.copy()], [_multipliers(Gx + np.eye(x.size))]
    ds = step
    ended = False
    if resume:  # an interrupted run's points: go on from the last, as that run would have
        x, p, t, ds, sx, params, states, mults = _resumed(resume)
        scale = np.concatenate([sx, [span]])
        # the uninterrupted run stopped right after this point if it left the range
        ended = len(params) > 1 and not lo - 1e-12 * span <= p <= hi + 1e-12 * span
    elif on_point is not None:
        on_point(0, _point(p, x, mults[0], t, ds, sx))
    say = report(progress)
    reach = 0.0

    def advance() -> None:
        nonlocal reach
        reach = max(reach, min(1.0, abs(p - start) / span))
        share = max(reach, len(params) / max_points)
        say(STAGE, min(PER_MILLE, round(PER_MILLE * share)), PER_MILLE)

    advance()
    message = ""  # set below once the folds are known, unless the loop says why it ended
    while not ended and len(params) < max_points:
        u = np.concatenate([x, [p]]) / scale
        up = u + ds * t
        v = up.copy()
        ok = False
        invalid = ""
        test = ResidualTest(scale=1.0, rtol=tol, accept=ACCEPT_FLOOR)
        for _ in range(CORRECTOR_ITERATIONS):
            xv, pv = v[:-1] * sx, v[-1] * span
            try:
                G = fam.G(xv, pv)
            except SpringlegError as exc:  # the step left the parameter's valid range
                invalid = str(exc)
                break
            if not np.all(np.isfinite(G)):
                break
            # max|G| <= tol, or stagnation at the map's rounding floor within ACCEPT_FLOOR tol
            if test.update(np.max(np.abs(G))) == CONVERGED:
                ok = True
                break
            try:
                Gx_v, Gp_v = fam.jac(xv, pv, span)
            except SpringlegError as exc:
                invalid = str(exc)
                break
            J = np.vstack([np.column_stack([Gx_v * sx[None, :], Gp_v * span]), t[None, :]])
            rhs = -np.concatenate([G, [t @ (v - up)]])
            try:
                v = v + np.linalg.solve(J, rhs)
            except np.linalg.LinAlgError:
                break
        nxt = tangent(v[:-1] * sx, float(v[-1] * span), prev=t) if ok else None
        if nxt is None:
            ds *= 0.5
            if ds < 1e-7:
                message = (
                    f"the branch ends where {name} leaves the range the model accepts ({invalid})"
                    if invalid
                    else "step underflow: the branch ends (the map fails beyond it)"
                )
                break
            continue
        x, p = v[:-1] * sx, float(v[-1] * span)
        t, Gx = nxt
        params.append(p)
        states.append(x.copy())
        mults.append(_multipliers(Gx + np.eye(x.size)))
        ds = min(ds * 1.3, 0.1)
        if on_point is not None:
            on_point(len(params) - 1, _point(p, x, mults[-1], t, ds, sx))
        advance()
        if not lo - 1e-12 * span <= p <= hi + 1e-12 * span:
            break
    else:
        if not ended:
            message = "reached the point limit"
    say(STAGE, PER_MILLE, PER_MILLE)
    P = np.array(params)
    X = np.array(states)
    Mu = np.array(mults, dtype=complex)
    dp = np.diff(P)
    folds = tuple(int(i) + 1 for i in range(len(dp) - 1) if dp[i] * dp[i + 1] < 0)
    detp = np.real(np.prod(Mu + 1.0, axis=1))
    flips = tuple(int(i) + 1 for i in range(len(detp) - 1) if detp[i] * detp[i + 1] < 0)
    if not message:
        message = _range_message(name, P, folds, start, stop)
    apex = np.array([fam.rmap(pp).to_apex(xx)[0] for pp, xx in zip(P, X, strict=True)])
    return Branch(name, P, X, apex[:, 0], apex[:, 1], Mu, folds, flips, message, r0.names)
