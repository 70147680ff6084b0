"""Periodic gaits as fixed points of a return map, and their stability.

``find_fixed_point`` refines one guess by damped Newton iteration on F(x) = P(x) - x with a
finite-difference Jacobian (each iteration one batched call of the compiled engine); if
Newton fails from the guess, the map is iterated (a stable gait attracts) and Newton retried.
``find_fixed_points`` is the study's method: a mesh over a box of section states brackets
candidates (sign changes of F), each refined to a residual <= tol.  Multipliers come from the
exact (saltation) Jacobian where it applies, else from finite differences; for the
conservative model on an energy level they are those of the reduced map (the unit multiplier
of the energy direction is excluded).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from springleg import _validate as v
from springleg._solvers import CONVERGED, ResidualTest
from springleg.analysis.jacobian import fd_jacobian, saltation_jacobian
from springleg.analysis.returnmap import ReturnMap
from springleg.engine.outcomes import Outcome
from springleg.errors import SpringlegError
from springleg.limits import MAX_MESH_POINTS

JACOBIANS = ("exact", "fd")  # saltation matrices where they apply, or finite differences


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


def multiplier_pairs(multipliers) -> list[list[float]]:
    """Multipliers as ``[re, im]`` pairs: the one form every JSON and CSV file uses, whether
    the multipliers are real or complex (``np.array(pairs) @ (1, 1j)`` reads them back)."""
    return [[float(complex(m).real), float(complex(m).imag)] for m in multipliers]


@dataclass(frozen=True)
class FixedPoint:
    """A periodic gait (or the failed attempt at one), read by name."""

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
    res = float(np.max(np.abs(px - x))) if np.all(np.isfinite(px)) else float("inf")
    apex = rmap.to_apex(x)[0]
    mults: tuple[complex, ...] = ()
    J = np.full((rmap.dim, rmap.dim), np.nan)
    method = "none"
    if converged:
        J, method = _stability(rmap, x, jacobian)
        if np.all(np.isfinite(J)):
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


def find_fixed_point(
    model,
    guess,
    *,
    section: str = "apex",
    energy: float | None = None,
    tol: float = 1e-10,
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


class _Undefined(Exception):
    pass


def _bracketed_root(f, a: float, b: float) -> float | None:
    """Brent's method on [a, b]; None if the map is undefined somewhere it looks."""

    def g(v):
        r = f(v)
        if not np.isfinite(r):
            raise _Undefined
        return r

    try:
        return brentq(g, a, b, xtol=1e-15, rtol=1e-15)
    except _Undefined:
        return None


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
    tol: float = 1e-10,
    jacobian: str = "exact",
    settings=None,
) -> list[FixedPoint]:
    """Every fixed point found in ``box`` by a mesh search (the study's method).

    ``box`` is one (low, high) range per section coordinate: for the conservative model on an
    energy level, apex heights (section "apex") or touchdown vy (section "touchdown"); else
    (height, speed) or (vx, vy).  Returns the distinct converged fixed points, sorted.
    ``mesh`` points per coordinate, at most ``MAX_MESH_POINTS`` (10^6) in all.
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
    found: list[np.ndarray] = []
    if rmap.dim == 1:
        xs = np.linspace(box[0, 0], box[0, 1], mesh)
        px, _ = rmap.batch(xs[:, None])
        F = px[:, 0] - xs

        def f(v):
            p, _ = rmap(np.array([v]))
            return float(p[0] - v)

        for i in range(mesh - 1):
            a, b = F[i], F[i + 1]
            if np.isfinite(a) and np.isfinite(b) and a * b <= 0:
                if a == 0:
                    root = xs[i]
                elif b == 0:
                    continue
                else:
                    root = _bracketed_root(f, xs[i], xs[i + 1])
                    if root is None:
                        continue  # the sign change spans a region where the map fails
                found.append(np.array([root]))
        points = [_result(rmap, x, True, 0, "converged", jacobian) for x in found]
    else:
        g0 = np.linspace(box[0, 0], box[0, 1], mesh)
        g1 = np.linspace(box[1, 0], box[1, 1], mesh)
        X0, X1 = np.meshgrid(g0, g1, indexing="ij")
        pts = np.column_stack([X0.ravel(), X1.ravel()])
        px, _ = rmap.batch(pts)
        F = (px - pts).reshape(mesh, mesh, 2)
        for i in range(mesh - 1):
            for j in range(mesh - 1):
                c = F[i : i + 2, j : j + 2].reshape(4, 2)
                if not np.all(np.isfinite(c)):
                    continue
                if (c[:, 0].min() <= 0 <= c[:, 0].max()) and (c[:, 1].min() <= 0 <= c[:, 1].max()):
                    centre = np.array([0.5 * (g0[i] + g0[i + 1]), 0.5 * (g1[j] + g1[j + 1])])
                    x, ok, _, _ = _newton(rmap, centre, tol, 40)
                    if ok:
                        found.append(x)
        points = [_result(rmap, x, True, 0, "converged", jacobian) for x in found]
    distinct: list[FixedPoint] = []
    for p in sorted(points, key=lambda q: q.state):
        if p.residual > ACCEPT_FLOOR * tol:
            continue
        if not any(np.allclose(p.state, q.state, rtol=1e-7, atol=1e-9) for q in distinct):
            distinct.append(p)
    return distinct
