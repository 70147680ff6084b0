"""Periodic gaits as fixed points of a return map, and their stability.

``find_fixed_point`` refines one guess by damped Newton iteration on F(x) = P(x) - x with a
finite-difference Jacobian (each iteration one batched call of the compiled engine); if
Newton fails from the guess, the map is iterated (a stable gait attracts) and Newton retried.
``find_fixed_points`` is the study's method: a mesh over a box of section states brackets
candidates (sign changes of F), each refined to a residual <= tol.  Multipliers come from the
exact (saltation) Jacobian where it applies, else from finite differences; for the
conservative model on an energy level they are those of the reduced map (the unit multiplier
of the energy direction is excluded).

``find_fixed_points_batch`` and ``find_fixed_point_batch`` do the same for the maps of a
:class:`~springleg.analysis.returnmap.MapSet` (the points of a grid) at once: each step of
the search (the mesh, a refinement or Newton iteration, a line-search halving, the Jacobians)
is one batched call of the compiled maps over every map still searching, and each map keeps
its own stop rule.  The brackets are refined by Chandrupatla's method (vectorised in scipy)
instead of Brent's; the one-map ``find_fixed_points`` is the batched search of one map.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np
from scipy.optimize import elementwise

from springleg import _validate as v
from springleg._progress import Progress, report
from springleg._solvers import CONVERGED, ResidualTest
from springleg.analysis.jacobian import fd_jacobian, fd_jacobians, saltation_jacobian
from springleg.analysis.returnmap import MapSet, ReturnMap
from springleg.engine.outcomes import Outcome
from springleg.errors import SpringlegError
from springleg.limits import MAX_MESH_POINTS

JACOBIANS = ("exact", "fd")  # saltation matrices where they apply, or finite differences
TOL = 1e-10  # the searches' default residual max|P(x) - x| of a gait (m, m/s)


def _check_common(model, jacobian, settings, tol) -> None:
    v.model(model)
    v.choice("jacobian", jacobian, JACOBIANS)
    v.settings(settings)
    v.positive("tol", tol)


# a gait whose flight from apex to touchdown is shorter than this (s) grazes the ground
GRAZING_TIME = 1e-3

# a Newton iteration that stagnates with max|P(x) - x| within this multiple of the tolerance
# has reached the rounding floor of the map and counts as converged
ACCEPT_FLOOR = 100.0
# states a line-search call maps at most when it tries several halvings of each step at once
# (where few states still search): a call's fixed cost is that of some tens of strides
LINE_BATCH = 48


def multiplier_pairs(multipliers) -> list[list[float]]:
    """Multipliers as ``[re, im]`` pairs: the one form every JSON and CSV file uses, whether
    the multipliers are real or complex (``np.array(pairs) @ (1, 1j)`` reads them back).

    Parameters
    ----------
    multipliers : iterable of complex
        Eigenvalues of a return map's Jacobian (1).

    Returns
    -------
    list of [float, float]
        ``[re, im]`` per multiplier.
    """
    return [[float(complex(m).real), float(complex(m).imag)] for m in multipliers]


@dataclass(frozen=True)
class FixedPoint:
    """A periodic gait (or the failed attempt at one), read by name.

    Made by :func:`find_fixed_point` and :func:`find_fixed_points`; ``stable``,
    ``spectral_radius`` and ``flags`` are derived from the fields.

    Parameters
    ----------
    converged : bool
        Whether the residual reached the search's tolerance.
    section : {"apex", "touchdown"}
        The section the map was taken on.
    state : tuple of float
        The fixed point in the section's coordinates.
    apex_height : float
        Apex height of the gait (m).
    apex_speed : float
        Horizontal speed at the apex (m/s).
    energy : float
        Mechanical energy at the apex (J).
    residual : float
        max|P(x) - x| at ``state`` (the section's units).
    multipliers : tuple of complex
        Eigenvalues of the map's Jacobian at the gait (1); stable when all are inside the
        unit circle.
    jacobian : tuple of tuple of float
        That Jacobian.
    jacobian_method : {"exact", "fd"}
        How it was formed: saltation matrices and variational equations, or finite
        differences.
    iterations : int
        Newton iterations taken.
    message : str
        How the search ended, in words.
    descent_time : float
        Time from apex to touchdown (s), sqrt(2 (h - y_td) / g); a gait under
        ``GRAZING_TIME`` is flagged ``grazing``.
    """

    converged: bool
    section: str
    state: tuple[float, ...]
    apex_height: float
    apex_speed: float
    energy: float
    residual: float
    multipliers: tuple[complex, ...]
    jacobian: tuple[tuple[float, ...], ...]
    jacobian_method: str
    iterations: int
    message: str
    descent_time: float = float("nan")  # s, apex to touchdown: sqrt(2 (h - y_td) / g)

    @property
    def flags(self) -> tuple[str, ...]:
        """Why the gait, though found, should not stand with the others: ``"grazing"`` (the
        flight from apex to touchdown is shorter than ``GRAZING_TIME``: the map's slope grows
        like 1/sqrt(h - y_td) there, so the multipliers are unreliable), ``"no_multipliers"``
        (the Jacobian could not be formed)."""
        out = []
        if self.converged and self.descent_time < GRAZING_TIME:
            out.append("grazing")
        if self.converged and not self.multipliers:
            out.append("no_multipliers")
        return tuple(out)

    @property
    def spectral_radius(self) -> float:
        return max((abs(m) for m in self.multipliers), default=float("nan"))

    @property
    def stable(self) -> bool:
        """All non-trivial multipliers strictly inside the unit circle."""
        return self.converged and bool(self.multipliers) and self.spectral_radius < 1.0

    def to_dict(self) -> dict:
        """JSON-ready: multipliers as ``[re, im]`` pairs (:func:`multiplier_pairs`)."""
        return {
            "converged": bool(self.converged),
            "section": self.section,
            "apex_height": self.apex_height,
            "apex_speed": self.apex_speed,
            "energy": self.energy,
            "multipliers": multiplier_pairs(self.multipliers),
            "spectral_radius": self.spectral_radius,
            "stable": bool(self.stable),
            "residual": self.residual,
            "jacobian_method": self.jacobian_method,
            "iterations": self.iterations,
            "message": self.message,
            "descent_time": self.descent_time,
            "flags": list(self.flags),
        }


def _multipliers(J: np.ndarray) -> tuple[complex, ...]:
    if J.shape == (1, 1):  # the reduced map of an energy level: the multiplier is J itself
        return (complex(float(J[0, 0]), 0.0),)
    ev = np.linalg.eigvals(J)
    ev = sorted(ev, key=lambda z: (-abs(z), -z.real, -z.imag))
    return tuple(complex(z.real, 0.0) if abs(z.imag) < 1e-14 else complex(z) for z in ev)


def _stability(rmap: ReturnMap, x: np.ndarray, method: str) -> tuple[np.ndarray, str]:
    if method in ("exact", "saltation"):
        try:
            return saltation_jacobian(rmap, x), "saltation"
        except SpringlegError:
            pass
    return fd_jacobian(rmap, x), "finite-difference"


def _result(rmap, x, converged, iterations, message, jacobian) -> FixedPoint:
    x = np.asarray(x, dtype=float).ravel()
    px, outcome = rmap(x)
    J = np.full((rmap.dim, rmap.dim), np.nan)
    method = "none"
    if converged:
        J, method = _stability(rmap, x, jacobian)
    return _assemble(rmap, x, px, outcome, converged, iterations, message, J, method)


def _assemble(
    rmap, x, px, outcome, converged, iterations, message, J, method, apex=None
) -> FixedPoint:
    """The :class:`FixedPoint` of state ``x`` of ``rmap``, from its image ``px`` (and the
    ``outcome`` of that stride) and its Jacobian ``J`` found by ``method``; ``apex`` is
    ``rmap.to_apex(x)[0]`` where the caller has it."""
    res = float(np.max(np.abs(px - x))) if np.all(np.isfinite(px)) else float("inf")
    apex = rmap.to_apex(x)[0] if apex is None else apex
    mults: tuple[complex, ...] = ()
    if converged and np.all(np.isfinite(J)):
        mults = _multipliers(J)
    energy = rmap.energy if rmap.energy is not None else rmap.energy_of(apex[0], apex[1])
    drop = float(apex[0]) - rmap.model.touchdown_height
    descent = math.sqrt(2.0 * drop / rmap.model.gravity) if drop >= 0.0 else float("nan")
    return FixedPoint(
        converged=converged,
        section=rmap.section,
        state=tuple(float(v) for v in x),
        apex_height=float(apex[0]),
        apex_speed=float(apex[1]),
        energy=float(energy),
        residual=res,
        multipliers=mults,
        jacobian=tuple(tuple(float(v) for v in row) for row in J),
        jacobian_method=method,
        iterations=iterations,
        message=message if converged else f"{message} (last outcome: {outcome.label})",
        descent_time=descent,
    )


def _newton(rmap: ReturnMap, x0: np.ndarray, tol: float, max_iter: int):
    """Damped Newton on F(x) = P(x) - x.

    Stops on max|F| <= tol (in the section's SI units), or where the iteration stagnates at
    the rounding floor of the map (the line search finds no decrease, or no halving of the
    residual in a few iterations) with max|F| within ``ACCEPT_FLOOR`` x tol: the map is
    computed by an adaptive integrator whose last bits depend on the processor, so a
    criterion tighter than its noise could never be met everywhere.
    """
    x = np.asarray(x0, dtype=float).ravel()
    n = x.size
    px, _ = rmap(x)
    F = px - x
    if not np.all(np.isfinite(F)):
        return x, False, 0, "the map is undefined at the guess"
    test = ResidualTest(scale=1.0, rtol=tol, accept=ACCEPT_FLOOR)
    for it in range(1, max_iter + 1):
        state = test.update(np.max(np.abs(F)))
        if state == CONVERGED:
            return x, True, it - 1, "converged"
        # far from the gait a damped Newton may creep for a while: only the line search
        # and the iteration limit end it there
        J = fd_jacobian(rmap, x) - np.eye(n)
        if not np.all(np.isfinite(J)):
            return x, False, it, "the map is undefined next to the iterate"
        try:
            dx = np.linalg.solve(J, -F)
        except np.linalg.LinAlgError:
            return x, False, it, "singular Jacobian (a fold?)"
        lam = 1.0
        norm = np.max(np.abs(F))
        for _ in range(30):
            xt = x + lam * dx
            pt, _ = rmap(xt)
            Ft = pt - xt
            if np.all(np.isfinite(Ft)) and np.max(np.abs(Ft)) < norm:
                break
            lam *= 0.5
        else:
            if test.acceptable(norm):
                return x, True, it, "converged (at the rounding floor of the map)"
            return x, False, it, "Newton made no progress"
        x, F = xt, Ft
    ok = test.update(np.max(np.abs(F))) == CONVERGED or test.acceptable(np.max(np.abs(F)))
    return x, ok, max_iter, "converged" if ok else "no convergence within the iteration limit"


def _solve_all(J: np.ndarray, F: np.ndarray):
    """The Newton steps ``solve(J[r], -F[r])`` of every row at once (one stacked LAPACK
    call: the same routine on the same numbers as one call per row); where a matrix is
    singular, row by row, that row marked unsolved.  Returns ``(dx, solved)``."""
    m, n = F.shape
    try:
        return np.linalg.solve(J, -F[:, :, None])[:, :, 0], np.ones(m, dtype=bool)
    except np.linalg.LinAlgError:
        pass
    dx = np.empty((m, n))
    solved = np.ones(m, dtype=bool)
    for r in range(m):
        try:
            dx[r] = np.linalg.solve(J[r], -F[r])
        except np.linalg.LinAlgError:
            solved[r] = False
    return dx, solved


def _newton_batch(
    maps: MapSet,
    which,
    X0,
    tol: float,
    max_iter: int,
    max_halvings: int = 30,
    *,
    start=None,
    images: bool = False,
):
    """:func:`_newton` from each row of ``X0`` on the map ``which[i]``, all at once: every
    finite-difference Jacobian of an iteration in one batched call, and the line search's
    halvings batched over the states still searching (one halving of each a call while many
    search; several of each in one call of at most ``LINE_BATCH`` states once few do, each
    state taking the first that lowers its residual).  Each state keeps its own stop
    rule (a :class:`ResidualTest` on max|F| in SI units), so it stops where, and with the
    message that, :func:`_newton` would (with the default ``max_halvings``, the halvings of
    the step that the line search tries before it gives up).

    ``start``: the images and outcome codes of ``X0`` (``maps.batch(which, X0)``) when the
    caller has computed them already (with other states in one call).  Each iterate's image
    is kept, so that the Jacobian at it maps only the states beside it.

    Returns ``(X, ok, iterations, messages)``, and (``images``) the images and outcome codes
    of the final ``X`` too.
    """
    which = np.asarray(which, dtype=np.int64).ravel()
    X = np.array(X0, dtype=float).reshape(which.size, maps.dim)
    m, n = X.shape
    ok = np.zeros(m, dtype=bool)
    its = np.zeros(m, dtype=np.int64)
    msgs = ["no convergence within the iteration limit"] * m
    if m == 0:
        empty = (np.empty((0, n)), np.empty(0, dtype=np.int64))
        return (X, ok, its, msgs, *empty) if images else (X, ok, its, msgs)
    px, codes = maps.batch(which, X) if start is None else start
    PX = np.array(px, dtype=float).reshape(m, n)
    C = np.array(codes, dtype=np.int64).reshape(m)
    F = PX - X
    tests = [ResidualTest(scale=1.0, rtol=tol, accept=ACCEPT_FLOOR) for _ in range(m)]
    active = np.all(np.isfinite(F), axis=1)
    for i in np.flatnonzero(~active):
        msgs[i] = "the map is undefined at the guess"
    for it in range(1, max_iter + 1):
        res = np.max(np.abs(F), axis=1)  # max|F| of every state (exact: a max)
        for i in np.flatnonzero(active):
            if tests[i].update(float(res[i])) == CONVERGED:
                ok[i], its[i], msgs[i], active[i] = True, it - 1, "converged", False
        idx = np.flatnonzero(active)
        if idx.size == 0:
            break
        J, _, _ = fd_jacobians(maps, which[idx], X[idx], centre=(PX[idx], C[idx]))
        J -= np.eye(n)
        good = np.all(np.isfinite(J), axis=(1, 2))
        for i in idx[~good]:
            its[i], msgs[i], active[i] = it, "the map is undefined next to the iterate", False
        idx, J = idx[good], J[good]
        dx, solved = _solve_all(J, F[idx])
        for i in idx[~solved]:
            its[i], msgs[i], active[i] = it, "singular Jacobian (a fold?)", False
        idx, dx = idx[solved], dx[solved]
        norm = np.max(np.abs(F[idx]), axis=1)
        Xt = np.empty((idx.size, n))
        Ft = np.empty((idx.size, n))
        Pt = np.empty((idx.size, n))
        Ct = np.empty(idx.size, dtype=np.int64)
        searching = np.ones(idx.size, dtype=bool)
        tried = 0
        while tried < max_halvings:
            s = np.flatnonzero(searching)
            if s.size == 0:
                break
            # the full step first; then, where few states still search, several of the next
            # halvings of each at once: the first that lowers the residual is taken, as one
            # halving a call would take it (a state's image does not depend on the states
            # batched with it), in fewer calls.  Every state still searching has tried the
            # same halvings: its next step lengths are 2^-tried, 2^-(tried + 1), ... (exact)
            k = 1 if tried == 0 else max(1, min(max_halvings - tried, LINE_BATCH // s.size))
            lams = np.ldexp(1.0, -(tried + np.arange(k)))
            xt = X[idx[s]][:, None, :] + lams[None, :, None] * dx[s][:, None, :]
            pt, ct = maps.batch(np.repeat(which[idx[s]], k), xt.reshape(-1, n))
            ft = pt - xt.reshape(-1, n)
            with np.errstate(invalid="ignore"):
                lower = np.max(np.abs(ft), axis=1) < np.repeat(norm[s], k)
                better = (np.all(np.isfinite(ft), axis=1) & lower).reshape(s.size, k)
            found = better.any(axis=1)
            pick = np.where(found, better.argmax(axis=1), k - 1)
            at = np.arange(s.size) * k + pick
            Xt[s], Ft[s] = xt.reshape(-1, n)[at], ft[at]
            Pt[s], Ct[s] = pt[at], ct[at]
            searching[s[found]] = False
            tried += k
        for r in np.flatnonzero(searching):
            i = idx[r]
            its[i], active[i] = it, False
            if tests[i].acceptable(norm[r]):
                ok[i], msgs[i] = True, "converged (at the rounding floor of the map)"
            else:
                msgs[i] = "Newton made no progress"
        moved = idx[~searching]
        X[moved], F[moved] = Xt[~searching], Ft[~searching]
        PX[moved], C[moved] = Pt[~searching], Ct[~searching]
    for i in np.flatnonzero(active):
        r = np.max(np.abs(F[i]))
        ok[i] = tests[i].update(r) == CONVERGED or tests[i].acceptable(r)
        its[i] = max_iter
        msgs[i] = "converged" if ok[i] else "no convergence within the iteration limit"
    return (X, ok, its, msgs, PX, C) if images else (X, ok, its, msgs)


def find_fixed_point_batch(
    maps: MapSet,
    seeds,
    *,
    tol: float = TOL,
    max_iter: int = 40,
    settle_strides: int = 200,
    jacobian: str = "exact",
    max_halvings: int = 30,
) -> list[FixedPoint]:
    """:func:`find_fixed_point` from ``seeds[i]`` (section states) on the map ``i`` of
    ``maps``, for every map at once: the Newton iterations, the settling strides and the
    Jacobians of all maps batched together.  Returns, per map, what
    ``find_fixed_point(map.model, apex of seeds[i], ...)`` returns (with the default
    ``max_halvings``: the halvings of a Newton step its line search tries, batched over
    the maps; a search over many seeds far from any gait may stop them sooner)."""
    if not isinstance(maps, MapSet):
        raise SpringlegError(f"maps must be a MapSet, got {type(maps).__name__}")
    v.choice("jacobian", jacobian, JACOBIANS)
    v.positive("tol", tol)
    max_iter = v.whole("max_iter", max_iter, 1)
    settle_strides = v.whole("settle_strides", settle_strides, 0)
    n = len(maps)
    which = np.arange(n)
    X0 = np.array(seeds, dtype=float).reshape(n, maps.dim)
    max_halvings = v.whole("max_halvings", max_halvings, 1, 60, "(halvings of a Newton step)")
    X, ok, its, msgs, PX, C = _newton_batch(
        maps, which, X0, tol, max_iter, max_halvings, images=True
    )
    if settle_strides > 0 and not np.all(ok):
        # a stable gait attracts: iterate the map, then polish with Newton
        Y = X0.copy()
        going = ~ok
        for _ in range(settle_strides):
            g = np.flatnonzero(going)
            if g.size == 0:
                break
            py, codes = maps.batch(g, Y[g])
            ran = (codes == Outcome.STRIDE_LIMIT.code) & np.all(np.isfinite(py), axis=1)
            going[g[~ran]] = False
            g, py = g[ran], py[ran]
            near = np.max(np.abs(py - Y[g]), axis=1) < 1e-7
            Y[g] = py
            going[g[near]] = False
        retry = np.flatnonzero(~ok & np.all(np.isfinite(Y), axis=1))
        X2, ok2, its2, msgs2, PX2, C2 = _newton_batch(
            maps, retry, Y[retry], tol, max_iter, max_halvings, images=True
        )
        for r, i in enumerate(retry):
            if ok2[r]:
                X[i], ok[i], its[i], msgs[i] = X2[r], True, its[i] + its2[r], msgs2[r]
                PX[i], C[i] = PX2[r], C2[r]
    return _results(maps, which, X, ok, its, msgs, jacobian, images=(PX, C))


def newton_fixed_points(
    maps: MapSet,
    which,
    seeds,
    *,
    tol: float = TOL,
    max_iter: int = 40,
    max_halvings: int = 30,
    jacobian: str = "exact",
    start=None,
) -> list[FixedPoint | None]:
    """Damped Newton from each ``seeds[i]`` (a section state) on the map ``which[i]`` of
    ``maps``, all at once, and the multipliers of each gait it converges to: the step of a
    continuation, where a neighbour's gait is the seed and a failure falls back on another
    search (no settling strides, unlike :func:`find_fixed_point_batch`).

    Parameters
    ----------
    maps : MapSet
        The return maps (their section, energy levels and settings).
    which : array of int (n,)
        The index into ``maps`` of each seed's map (several seeds may share a map).
    seeds : array (n, maps.dim)
        Section states to start from, in the section's SI units (apex: height m and speed
        m/s; touchdown: speed and vertical speed m/s; one coordinate on an energy level).
    tol, max_iter, max_halvings, jacobian
        As for :func:`find_fixed_point_batch`.
    start : (images, codes), optional
        ``maps.batch(which, seeds)`` when the caller has it already (computed with other
        states in one call): the seeds are then not mapped again.

    Returns
    -------
    list of FixedPoint or None
        Per seed, the converged gait, or None where Newton did not converge.

    Raises
    ------
    SpringlegError
        ``maps`` not a MapSet, a map index out of range, seeds or ``start`` of the wrong
        shape, a bad tolerance or iteration count.
    """
    if not isinstance(maps, MapSet):
        raise SpringlegError(f"maps must be a MapSet, got {type(maps).__name__}")
    v.choice("jacobian", jacobian, JACOBIANS)
    v.positive("tol", tol)
    max_iter = v.whole("max_iter", max_iter, 1)
    max_halvings = v.whole("max_halvings", max_halvings, 1, 60, "(halvings of a Newton step)")
    try:
        which = np.asarray(which, dtype=np.int64).ravel()
        seeds = np.asarray(seeds, dtype=float).reshape(which.size, maps.dim)
    except (TypeError, ValueError):
        raise SpringlegError(
            f"seeds must be one state of {maps.dim} numbers per map index "
            f"({np.size(which)} indices), got {v.short(seeds)}"
        ) from None
    if which.size and not (0 <= which.min() and which.max() < len(maps)):
        raise SpringlegError(f"map indices must lie in 0..{len(maps) - 1}, got {v.short(which)}")
    if start is not None:
        px, codes = start
        if np.shape(px) != seeds.shape or np.shape(codes) != (which.size,):
            raise SpringlegError(
                f"start must be maps.batch(which, seeds): images of shape {seeds.shape} and "
                f"{which.size} outcome codes"
            )
    X, ok, its, msgs, PX, C = _newton_batch(
        maps, which, seeds, tol, max_iter, max_halvings, start=start, images=True
    )
    out: list[FixedPoint | None] = [None] * which.size
    good = np.flatnonzero(ok)
    if good.size:
        found = _results(
            maps,
            which[good],
            X[good],
            ok[good],
            its[good],
            [msgs[i] for i in good],
            jacobian,
            images=(PX[good], C[good]),
        )
        for i, fp in zip(good, found, strict=True):
            out[i] = fp
    return out


def _results(
    maps: MapSet, which, X, ok, its, msgs, jacobian: str, *, images=None
) -> list[FixedPoint]:
    """:func:`_result` of each state ``X[i]`` of the map ``which[i]`` (batched map and
    finite-difference Jacobians).  ``images``: the images and outcome codes of ``X`` where
    the search has them (its last iterates'); then only the converged states' neighbours
    are mapped, for their finite-difference Jacobians."""
    which = np.asarray(which, dtype=np.int64).ravel()
    ok = np.asarray(ok, dtype=bool)
    if images is None:
        J, px, codes = fd_jacobians(maps, which, X)
    else:
        px, codes = images
        J = np.full((which.size, maps.dim, maps.dim), np.nan)
        if jacobian != "exact" and np.any(ok):
            # the exact method forms its own; a failed search has no multipliers
            J[ok], _, _ = fd_jacobians(maps, which[ok], X[ok], centre=(px[ok], codes[ok]))
    apex = maps.to_apex(which, X)
    out = []
    for i, k in enumerate(which):
        rmap = maps.maps[k]
        Ji, method = J[i], "finite-difference"
        if not ok[i]:
            Ji, method = np.full((maps.dim, maps.dim), np.nan), "none"
        elif jacobian == "exact":
            Ji, method = _stability(rmap, X[i], jacobian)
        outcome = Outcome.from_code(int(codes[i]))
        out.append(
            _assemble(
                rmap, X[i], px[i], outcome, bool(ok[i]), int(its[i]), msgs[i], Ji, method, apex[i]
            )
        )
    return out


def find_fixed_point(
    model,
    guess,
    *,
    section: str = "apex",
    energy: float | None = None,
    tol: float = TOL,
    max_iter: int = 40,
    settle_strides: int = 200,
    jacobian: str = "exact",
    settings=None,
) -> FixedPoint:
    """The periodic gait nearest ``guess`` = (apex height, apex speed).

    For the conservative model the search runs on the energy level of ``guess`` (or
    ``energy``).  Returns a :class:`FixedPoint` whose ``converged`` says whether the residual
    max|P(x) - x| reached ``tol``; a failed search is a result, not an exception.
    ``jacobian`` is ``"exact"`` (saltation matrices, finite differences where they do not
    apply) or ``"fd"``; ``settings`` the engine settings of the map (default
    ``returnmap.analysis_settings()``).  Bad input (wrong types, a guess that is not two
    finite numbers) raises ``SpringlegError``.

    Parameters
    ----------
    model : ConservativeSLIP or ClockDrivenSLIP
        The model.
    guess : (float, float)
        Apex height (m) and apex speed (m/s) to start from.
    section : {"apex", "touchdown"}
        The section of the return map.
    energy : float, optional
        The conservative model's energy level (J); default that of ``guess``.
    tol : float
        Residual max|P(x) - x| at which the search stops (the section's units).
    max_iter : int
        Newton iterations at most.
    settle_strides : int
        Strides of the map iterated from ``guess`` when Newton fails (a stable gait
        attracts), before Newton polishes; 0 for none.
    jacobian : {"exact", "fd"}
        How the multipliers are formed.
    settings : SolverSettings, optional
        Engine settings of the map.

    Returns
    -------
    FixedPoint

    Raises
    ------
    SpringlegError
        Bad input.
    """
    _check_common(model, jacobian, settings, tol)
    guess = v.vector("guess", guess, 2, "(apex height m, apex speed m/s)")
    max_iter = v.whole("max_iter", max_iter, 1)
    settle_strides = v.whole("settle_strides", settle_strides, 0)
    if model.section.energy_level and energy is None:
        energy = v.derived(
            "the energy level", model.energy(0.0, guess[0], guess[1], 0.0), "the guess"
        )
    kw = {"settings": settings} if settings is not None else {}
    rmap = ReturnMap(model, section=section, energy=energy, **kw)
    x0 = rmap.from_apex(guess)[0]
    x, ok, it, msg = _newton(rmap, x0, tol, max_iter)
    if not ok and settle_strides > 0:
        # a stable gait attracts: iterate the map, then polish with Newton
        y = x0.copy()
        for _ in range(settle_strides):
            py, outcome = rmap(y)
            if outcome is not Outcome.STRIDE_LIMIT or not np.all(np.isfinite(py)):
                break
            if np.max(np.abs(py - y)) < 1e-7:
                y = py
                break
            y = py
        if np.all(np.isfinite(y)):
            x2, ok2, it2, msg2 = _newton(rmap, y, tol, max_iter)
            if ok2:
                x, ok, it, msg = x2, ok2, it + it2, msg2
    return _result(rmap, x, ok, it, msg, jacobian)


# A bracket of the mesh search is refined until |F| <= REFINE_FTOL * tol (F = P(x) - x in the
# section's SI units, m for apex heights; the map's own noise at the analysis settings is
# about 1e-13) or until it is a few ulps wide: far inside the tolerance that a fixed point
# must meet, so that the root moves by less than REFINE_FTOL * tol / |1 - mu| (mu the
# multiplier) when the stop rule changes.
REFINE_FTOL = 1e-2


def _refine(maps: MapSet, which, a, b, fa, fb, tol: float) -> np.ndarray:
    """Roots of F = P(x) - x in the brackets [a_i, b_i] of the maps ``which_i`` (F(a) and
    F(b) of opposite signs), all at once: one batched call of the compiled maps per
    iteration of Chandrupatla's method (``scipy.optimize.elementwise.find_root``).  NaN
    where the map is undefined somewhere the refinement looked (the bracket spans a region
    where it fails)."""
    which = np.asarray(which, dtype=np.int64)
    if which.size == 0:
        return np.empty(0)
    known = [(a, fa), (b, fb)]  # the mesh has computed F at the ends already

    def F(x, w):
        while known:
            xs, fs = known.pop(0)
            if x.shape == xs.shape and np.array_equal(x, xs):
                return np.array(fs, dtype=float)
        px, _ = maps.batch(w.astype(np.int64), x.reshape(-1, 1))
        return px[:, 0] - x

    res = elementwise.find_root(
        F,
        (np.asarray(a, dtype=float), np.asarray(b, dtype=float)),
        args=(which.astype(float),),
        tolerances={"fatol": REFINE_FTOL * tol},
        maxiter=200,
    )
    return np.where(res.status == 0, res.x, np.nan)


# The mesh's signs come first from a pass at a looser tolerance, SCAN_RTOL (same method),
# where the analysis settings are tighter: a stride there costs about two thirds.  A sign is
# taken from that pass only where |F| >= SCAN_MARGIN max(1, |x|) (section units: m for apex
# heights, m/s for touchdown speeds); over the 100 x 100 grid of the stability-map benchmark
# the two passes' maps differ by at most 3.4e-7 m, 300 times less.  A cell whose two ends
# both fail in that pass, with the same outcome, is taken as failing.  Every other mesh point
# at the end of a cell that may change sign, or that borders where the map runs or fails
# otherwise, is mapped again at the analysis settings, so each bracket and every value the
# refinement starts from are the analysis settings' own.  The search then finds what one pass
# at the analysis settings finds, to the bit, wherever the looser pass's sure signs and its
# failures inside a failing region are the tighter pass's (so on every grid tested: apex and
# touchdown sections, a mesh point a hair from a gait).
SCAN_RTOL = 1e-8
SCAN_MARGIN = 1e-4


def _mesh_residuals(maps: MapSet, xs: np.ndarray, scan_rtol: float | None):
    """F = P(x) - x at the mesh ``xs`` (n maps, mesh points): signs far from zero from the
    looser pass at ``scan_rtol`` (None: none), the values of every cell that may hold a root
    at the maps' own settings."""
    n, mesh = xs.shape
    which = np.repeat(np.arange(n), mesh)
    settings = maps.maps[0].settings
    if scan_rtol is None or settings.rtol >= scan_rtol or settings.fixed_step is not None:
        px, _ = maps.batch(which, xs.reshape(-1, 1))
        return px[:, 0].reshape(n, mesh) - xs
    looser = replace(
        settings,
        rtol=scan_rtol,
        atol=min(settings.atol * scan_rtol / settings.rtol, scan_rtol),
        method=settings.resolved_method,  # the same compiled kernel
    )
    px, codes = maps.with_settings(looser).batch(which, xs.reshape(-1, 1))
    F = px[:, 0].reshape(n, mesh) - xs
    codes = codes.reshape(n, mesh)
    finite = np.isfinite(F)
    with np.errstate(invalid="ignore"):
        sure = finite & (np.abs(F) >= SCAN_MARGIN * np.maximum(1.0, np.abs(xs)))
    a, b = F[:, :-1], F[:, 1:]
    # a cell is settled by the looser pass if both its ends are sure and of one sign, or
    # the map fails at both, the same way
    both_fail = ~finite[:, :-1] & ~finite[:, 1:] & (codes[:, :-1] == codes[:, 1:])
    settled = (sure[:, :-1] & sure[:, 1:] & (np.sign(a) == np.sign(b))) | both_fail
    again = np.zeros_like(finite)
    again[:, :-1] |= ~settled
    again[:, 1:] |= ~settled
    k, i = np.nonzero(again)
    if k.size:
        px, _ = maps.batch(k, xs[k, i][:, None])
        F[k, i] = px[:, 0] - xs[k, i]
    return F


def _search_1d(
    maps: MapSet,
    boxes: np.ndarray,
    mesh: int,
    tol: float,
    jacobian: str,
    scan_rtol: float | None,
):
    """The mesh search of :func:`find_fixed_points` on one-coordinate maps, for every map of
    ``maps`` at once (box ``boxes[k]`` for map ``k``)."""
    n = len(maps)
    xs = np.linspace(boxes[:, 0], boxes[:, 1], mesh, axis=1)  # (n, mesh)
    F = _mesh_residuals(maps, xs, scan_rtol)
    a, b = F[:, :-1], F[:, 1:]
    ok = np.isfinite(a) & np.isfinite(b) & (a * b <= 0)
    exact = ok & (a == 0)  # the mesh point is the root
    skip = ok & (a != 0) & (b == 0)  # the next cell starts at this root
    bracket = ok & ~exact & ~skip
    roots = [[] for _ in range(n)]
    k, i = np.nonzero(exact)
    for kk, ii in zip(k, i, strict=True):
        roots[kk].append((ii, xs[kk, ii]))
    k, i = np.nonzero(bracket)
    r = _refine(maps, k, xs[k, i], xs[k, i + 1], a[k, i], b[k, i], tol)
    for kk, ii, rr in zip(k, i, r, strict=True):
        if np.isfinite(rr):
            roots[kk].append((ii, rr))
    # in mesh order, as the one-map search finds them
    owner = [kk for kk in range(n) for _ in sorted(roots[kk], key=lambda t: t[0])]
    xr = np.array(
        [rr for kk in range(n) for _, rr in sorted(roots[kk], key=lambda t: t[0])], dtype=float
    )
    return _fixed_points(maps, np.array(owner, dtype=np.int64), xr[:, None], tol, jacobian)


def _fixed_points(maps: MapSet, owner, X, tol: float, jacobian: str) -> list[list[FixedPoint]]:
    """Converged states ``X[i]`` of the maps ``owner[i]`` as the distinct fixed points of
    each map of ``maps``, with their multipliers (finite differences in one batched call)."""
    n = len(maps)
    out: list[list[FixedPoint]] = [[] for _ in range(n)]
    if owner.size == 0:
        return out
    J, px, codes = fd_jacobians(maps, owner, X)
    apex = maps.to_apex(owner, X)
    points: list[list[FixedPoint]] = [[] for _ in range(n)]
    for i, k in enumerate(owner):
        rmap = maps.maps[k]
        Ji, method = J[i], "finite-difference"
        if jacobian == "exact":
            Ji, method = _stability(rmap, X[i], jacobian)
        outcome = Outcome.from_code(int(codes[i]))
        points[k].append(
            _assemble(rmap, X[i], px[i], outcome, True, 0, "converged", Ji, method, apex[i])
        )
    for k in range(n):
        out[k] = _distinct(points[k], tol)
    return out


def _distinct(points: list[FixedPoint], tol: float) -> list[FixedPoint]:
    distinct: list[FixedPoint] = []
    for p in sorted(points, key=lambda q: q.state):
        if p.residual > ACCEPT_FLOOR * tol:
            continue
        if not any(np.allclose(p.state, q.state, rtol=1e-7, atol=1e-9) for q in distinct):
            distinct.append(p)
    return distinct


def find_fixed_points_batch(
    maps: MapSet,
    boxes,
    *,
    mesh: int = 40,
    tol: float = TOL,
    jacobian: str = "exact",
    scan_rtol: float | None = SCAN_RTOL,
) -> list[list[FixedPoint]]:
    """:func:`find_fixed_points` for every map of ``maps`` (one-coordinate maps: the
    conservative model on an energy level), the mesh search and the refinement of all maps
    batched together.

    ``boxes`` is one (low, high) range per map.  Returns, per map, what
    ``find_fixed_points(map.model, box, mesh=mesh, section=..., energy=..., tol=tol,
    jacobian=jacobian, settings=...)`` returns.  ``scan_rtol``: the tolerance of the mesh's
    first pass (``SCAN_RTOL``, where the maps' settings are tighter; None: one pass at the
    maps' settings), which gives the same gaits at about two thirds of the cost.
    """
    if not isinstance(maps, MapSet):
        raise SpringlegError(f"maps must be a MapSet, got {type(maps).__name__}")
    if maps.dim != 1:
        raise SpringlegError("find_fixed_points_batch searches one-coordinate maps only")
    v.choice("jacobian", jacobian, JACOBIANS)
    v.positive("tol", tol)
    if scan_rtol is not None:
        v.positive("scan_rtol", scan_rtol)
    mesh = v.whole("mesh", mesh, 3, MAX_MESH_POINTS, "(springleg.limits.MAX_MESH_POINTS)")
    try:
        boxes = np.asarray(boxes, dtype=float).reshape(len(maps), 2)
    except (TypeError, ValueError):
        raise SpringlegError(
            f"boxes must be one (low, high) pair of numbers per map ({len(maps)} maps), got "
            f"{v.short(boxes)}"
        ) from None
    y_td = maps.touchdown_heights
    bad = ~(np.all(np.isfinite(boxes), axis=1) & (boxes[:, 0] < boxes[:, 1]))
    if maps.maps[0].section == "apex":
        bad |= boxes[:, 1] <= y_td
    else:
        bad |= boxes[:, 0] >= 0
    if np.any(bad):
        k = int(np.flatnonzero(bad)[0])
        _check_box(maps.maps[k], boxes[k])  # the one-map check says what is wrong
        raise SpringlegError(f"box {k} {boxes[k].tolist()} is not a valid range")
    return _search_1d(maps, boxes, mesh, tol, jacobian, scan_rtol)


def _check_box(rmap: ReturnMap, box) -> np.ndarray:
    what = "(low, high)" + (", one range per coordinate" if rmap.dim > 1 else "")
    box = v.vector("box", box, 2 * rmap.dim, what).reshape(rmap.dim, 2)
    for (lo, hi), name in zip(box, rmap.names, strict=True):
        if not (np.isfinite(lo) and np.isfinite(hi)) or not lo < hi:
            raise SpringlegError(f"box for {name} must be an increasing range, got {lo}:{hi}")
    y_td = rmap.model.touchdown_height
    if rmap.section == "apex" and box[0, 1] <= y_td:
        raise SpringlegError(
            f"apex heights {box[0, 0]}:{box[0, 1]} m lie at or below the touchdown height "
            f"{y_td:.6g} m: raise the range"
        )
    if rmap.section == "apex" and rmap.dim == 2 and box[1, 1] < 0:
        raise SpringlegError(f"speeds {box[1, 0]}:{box[1, 1]} m/s are all negative")
    if rmap.section == "touchdown" and box[-1, 0] >= 0:
        raise SpringlegError(f"touchdown vy {box[-1, 0]}:{box[-1, 1]} m/s must include < 0")
    return box


def find_fixed_points(
    model,
    box,
    *,
    mesh: int = 40,
    section: str = "apex",
    energy: float | None = None,
    tol: float = TOL,
    jacobian: str = "exact",
    settings=None,
    progress: Progress | None = None,
) -> list[FixedPoint]:
    """Every fixed point found in ``box`` by a mesh search (the study's method).

    ``box`` is one (low, high) range per section coordinate: for the conservative model on an
    energy level, apex heights (section "apex") or touchdown vy (section "touchdown"); else
    (height, speed) or (vx, vy).  Returns the distinct converged fixed points, sorted.
    ``mesh`` points per coordinate, at most ``MAX_MESH_POINTS`` (10^6) in all.

    Parameters
    ----------
    model : ConservativeSLIP or ClockDrivenSLIP
        The model.
    box : sequence of (float, float)
        One (low, high) range per section coordinate (m, m/s).
    mesh : int
        Mesh points per coordinate (>= 3).
    section : {"apex", "touchdown"}
        The section of the return map.
    energy : float, optional
        The conservative model's energy level (J).
    tol : float
        Residual at which each refinement stops.
    jacobian : {"exact", "fd"}
        How the multipliers are formed.
    settings : SolverSettings, optional
        Engine settings of the map.
    progress : callable, optional
        ``progress(stage, done, total)`` (``springleg._progress``): the mesh points mapped
        (stage ``"mesh search"``, in blocks of rows of the mesh), then the candidates refined
        (``"refine candidates"``).

    Returns
    -------
    list of FixedPoint
        The distinct converged fixed points, sorted.

    Raises
    ------
    SpringlegError
        Bad input: an empty or non-finite box, a mesh over the limit.
    """
    _check_common(model, jacobian, settings, tol)
    kw = {"settings": settings} if settings is not None else {}
    rmap = ReturnMap(model, section=section, energy=energy, **kw)
    box = _check_box(rmap, box)
    v.whole("mesh", mesh, 3)
    v.whole(
        f"mesh**{rmap.dim} (points of the {rmap.dim}-D mesh)" if rmap.dim > 1 else "mesh",
        int(mesh) ** rmap.dim,
        3,
        MAX_MESH_POINTS,
        "(springleg.limits.MAX_MESH_POINTS)",
    )
    mesh = int(mesh)
    say = report(progress)
    if rmap.dim == 1:
        say(MESH_STAGE, 0, 1)
        found = _search_1d(MapSet((rmap,)), box.reshape(1, 2), mesh, tol, jacobian, SCAN_RTOL)[0]
        say(MESH_STAGE, 1, 1)
        return found
    g0 = np.linspace(box[0, 0], box[0, 1], mesh)
    g1 = np.linspace(box[1, 0], box[1, 1], mesh)
    X0, X1 = np.meshgrid(g0, g1, indexing="ij")
    pts = np.column_stack([X0.ravel(), X1.ravel()])
    # the mesh mapped in blocks of rows (each point's map depends on that point only), so
    # that progress can count them
    block = max(1, MESH_BLOCK_POINTS // mesh) * mesh
    parts = []
    say(MESH_STAGE, 0, len(pts))
    for lo in range(0, len(pts), block):
        parts.append(rmap.batch(pts[lo : lo + block])[0])
        say(MESH_STAGE, min(lo + block, len(pts)), len(pts))
    px = np.concatenate(parts)
    F = (px - pts).reshape(mesh, mesh, 2)
    # the cells whose corners bracket zero in both coordinates (all corners defined)
    corners = np.stack([F[:-1, :-1], F[1:, :-1], F[:-1, 1:], F[1:, 1:]])
    cand = np.all(np.isfinite(corners), axis=(0, 3))
    cand &= np.all((corners.min(axis=0) <= 0) & (corners.max(axis=0) >= 0), axis=-1)
    i, j = np.nonzero(cand)
    centres = np.column_stack([0.5 * (g0[i] + g0[i + 1]), 0.5 * (g1[j] + g1[j + 1])])
    # Newton from every candidate at once, each with its own stop rule
    maps = MapSet((rmap,))
    say(REFINE_STAGE, 0, 1)
    X, ok, _, _ = _newton_batch(maps, np.zeros(len(i), dtype=np.int64), centres, tol, 40)
    found = _fixed_points(maps, np.zeros(int(ok.sum()), dtype=np.int64), X[ok], tol, jacobian)
    say(REFINE_STAGE, 1, 1)
    return found[0]


MESH_STAGE = "mesh search"  # the stages find_fixed_points reports its progress under
REFINE_STAGE = "refine candidates"
MESH_BLOCK_POINTS = 400  # mesh points per batched call: a progress step of the 2-D search
