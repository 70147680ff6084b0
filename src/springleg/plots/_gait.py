"""A run's gait read back from its dense samples: stances, leg length, angle and force, and
the leg's drawn shape at any time (what :mod:`springleg.plots.animation` and
:mod:`springleg.plots.phase` draw).

The engine records the body's state and the foot's place at every stance step and every
``sample_dt`` of flight (``SimulationResult.samples``), and each completed stride's touchdown
(time, leg angle, foot).  Everything else here is computed from the model:

- leg length r and leg angle phi: the hip-to-foot line (the virtual leg, or the elastica's
  hip-contact chord), phi from the vertical, negative while the foot is ahead;
- leg force: the force on the body along that line (N, pushing > 0), the spring's law
  ``leg.force(r, phi)`` less the radial damper ``b r'`` of the clock-driven model; for the
  elastica leg, whose contact force is two-dimensional, the chord-wise component of
  ``M (a + g)`` from the model's stance flow;
- a stance that did not end (the run fell in it) has no stride record: its touchdown is found
  from the flight sample before it (the ballistic flight to the touchdown height);
- the samples hold no state at a touchdown: each touchdown is put into them (the recorded
  state, through the model's touchdown reset, and the flight's end), so that every stance's
  traces start at its touchdown;
- in flight the leg is drawn at rest length at the touchdown angle, shortened about the hip
  to the ground when the hip is too low for it (never under the ground);
- the leg's shape: a zigzag spring for a straight leg; the half circle of a C-leg (its chord
  scaled to the current leg length, tangent to the ground at the contact); the PRBM's rigid
  arc, pivot, link and torsion spring (the study's eqs. 12-20 at the current r, phi); the
  elastica's deflected shape solved at the hip's place (``legs.elastica_cleg.solve_contact``).
"""

from __future__ import annotations

import contextlib
import math
import os
import tempfile
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from springleg.engine.results import SimulationResult
from springleg.errors import SpringlegError
from springleg.legs import ElasticaLeg, PRBMLeg, SpringLeg
from springleg.models import Flight

KINDS = ("spring", "c-leg", "prbm", "elastica")


def writable(out) -> None:
    """Make the folder of the file ``out`` (and its parents) if it is absent, and refuse,
    before any work, a path that is a folder or in a folder that cannot be written."""
    if out.is_dir():
        raise SpringlegError(f"cannot write {str(out)!r}: it is a folder; give a file name")
    try:
        out.parent.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise SpringlegError(
            f"cannot make the folder {str(out.parent)!r} for {out.name}: {exc.strerror}"
        ) from None
    try:  # a real file: os.access says yes to root everywhere
        fd, name = tempfile.mkstemp(prefix=".springleg-probe-", dir=out.parent)
        os.close(fd)
        os.unlink(name)
    except OSError as exc:
        raise SpringlegError(
            f"cannot write {str(out)!r}: {exc.strerror or exc}; give a path in a folder "
            "you can write"
        ) from None


@contextlib.contextmanager
def written(out: Path) -> Iterator[Path]:
    """A temporary ``out.part`` to write, moved to ``out`` at the end; removed whatever
    happens.  A write that fails (``out`` a folder, a full disc, no permission) raises
    SpringlegError naming ``out``."""
    tmp = out.with_name(out.stem + ".part" + out.suffix)  # writers read the format from it
    try:
        yield tmp
        tmp.replace(out)
    except OSError as exc:
        raise SpringlegError(
            f"cannot write {str(out)!r}: {exc.strerror or exc}; give a file path in a "
            "folder you can write"
        ) from None
    finally:
        with contextlib.suppress(OSError):
            tmp.unlink()


def leg_kind(leg) -> str:
    """How a leg is drawn: "spring", "c-leg", "prbm" or "elastica"."""
    if isinstance(leg, ElasticaLeg):
        return "elastica"
    if isinstance(leg, PRBMLeg):
        return "prbm"
    if isinstance(leg, SpringLeg) and leg.radius is not None:
        return "c-leg"
    return "spring"


@dataclass(frozen=True)
class Stance:
    """One stance: touchdown time (s), its end (s), leg angle at touchdown (rad), the foot at
    touchdown (m; the contact, for the elastica), the rolling origin O of the elastica (m),
    and whether it ended (a stride record) or the run ended in it."""

    t_touchdown: float
    t_end: float
    phi_touchdown: float
    foot: float
    origin: float
    complete: bool


@dataclass(frozen=True)
class LegDrawing:
    """The leg drawn at time ``t`` (every point in m, ground frame, y up).

    ``outline``: the leg's body as a polyline from the hip (a zigzag spring, an arc, the
    elastica's shape); ``chord``: the virtual leg hip -> foot where it is not the outline
    (C-legs); ``link``, ``pivot``, ``coil``: the PRBM's rigid link, its pivot and torsion spring;
    ``tail``: the unloaded part of a C-leg beyond the contact.
    """

    t: float
    kind: str
    stance: bool
    hip: np.ndarray
    foot: np.ndarray
    outline: np.ndarray
    chord: np.ndarray | None = None
    link: np.ndarray | None = None
    pivot: np.ndarray | None = None
    coil: np.ndarray | None = None
    tail: np.ndarray | None = None

    @property
    def leg_length(self) -> float:
        """Drawn hip-to-foot distance (m)."""
        return float(np.hypot(*(self.hip - self.foot)))


def _require_samples(result: SimulationResult) -> None:
    if not isinstance(result, SimulationResult):
        raise SpringlegError(f"expected a springleg.SimulationResult, got {type(result).__name__}")
    if result.samples is None or len(result.samples.t) < 2:
        raise SpringlegError(
            "the result has no dense samples: simulate with dense=True "
            "(springleg.simulate(model, initial, strides, dense=True))"
        )


def _low_apex_angle(leg, height: float, phi0: float) -> float:
    """Touchdown angle whose touchdown height l0(-a) cos(a) is ``height`` (the rule
    ``low_apex = "touchdown-at-apex"``)."""
    from scipy.optimize import brentq

    def f(a: float) -> float:
        return leg.rest_length_at(-a) * math.cos(a) - height

    return float(brentq(f, phi0, 0.5 * math.pi - 1e-9, xtol=1e-14))


class Gait:
    """The run's gait at any time: a thin reading of ``result`` (see the module docstring)."""

    def __init__(self, result: SimulationResult) -> None:
        _require_samples(result)
        self.result = result
        self.model = result.model
        self.leg = result.model.leg
        self.kind = leg_kind(self.leg)
        sm = result.samples
        self.t = np.asarray(sm.t)
        self.x = np.asarray(sm.x)
        self.y = np.asarray(sm.y)
        self.vx = np.asarray(sm.vx)
        self.vy = np.asarray(sm.vy)
        self.phase = np.asarray(sm.phase).astype(bool)
        self.foot_x = np.asarray(sm.foot_x)
        self.phi0 = float(self.leg.touchdown_angle)
        self.flight_length = float(self.leg.rest_length_at(-self.phi0))
        self.stances = self._find_stances()
        self._add_touchdowns()
        self._flight_idx = np.flatnonzero(~self.phase)
        self._stance_idx: dict[float, np.ndarray] = {}
        self._shape_cache: dict[float, tuple] = {}

    # ------------------------------------------------------------------ stances
    def _origin(self, foot: float, phi_td: float) -> float:
        if self.kind != "elastica":
            return foot
        return foot - float(self.leg.radius) * (math.pi + 2.0 * phi_td)

    def _find_stances(self) -> list[Stance]:
        s = self.result.strides
        out = []
        for i in range(len(s)):
            foot, phi = float(s["foot_x"][i]), float(s["touchdown_leg_angle"][i])
            out.append(
                Stance(
                    float(s["touchdown_time"][i]),
                    float(s["liftoff_time"][i]),
                    phi,
                    foot,
                    self._origin(foot, phi),
                    True,
                )
            )
        t_done = out[-1].t_end if out else -math.inf
        later = np.flatnonzero(self.phase & (self.t > t_done))
        if later.size:
            out.append(self._open_stance(int(later[0])))
        return out

    def _add_touchdowns(self) -> None:
        """Put each stance's touchdown into the samples: the dense samples hold none (the
        last flight sample and the first stance sample lie either side of it), so that every
        stance series starts at its touchdown and every flight series ends there.  Two
        samples at the touchdown time: the flight's end (ballistic from its last flight
        sample) and the stance's start (the stride's recorded touchdown state; for the stance
        the run ended in, the found touchdown, the flight's end, at its foot).  Liftoffs are
        sampled by the engine (a stance and a flight sample at the liftoff time).  The stance
        sample holds the state after the touchdown reset (the record holds it before)."""
        s, g = self.result.strides, float(self.model.gravity)
        rows = []  # (insert before raw index, flight row, stance row)
        for k, st in enumerate(self.stances):
            t_td = st.t_touchdown
            i = int(np.searchsorted(self.t, t_td, side="left"))
            if i < len(self.t) and self.t[i] == t_td and self.phase[i]:
                continue  # sampled already (a run that starts at touchdown)
            j = i - 1
            while j >= 0 and self.phase[j]:
                j -= 1
            if j < 0:
                continue
            dt = t_td - float(self.t[j])
            vy = float(self.vy[j]) - g * dt
            fl = (
                t_td,
                float(self.x[j]) + float(self.vx[j]) * dt,
                float(self.y[j]) + float(self.vy[j]) * dt - 0.5 * g * dt * dt,
                float(self.vx[j]),
                vy,
                False,
                math.nan,
            )
            if st.complete:  # the recorded state: the body's just before the touchdown reset
                before = [float(s[f"touchdown_{q}"][k]) for q in ("x", "y", "vx", "vy")]
            else:
                before = list(fl[1:5])
            sx, sy, svx, svy = self._after_touchdown(t_td, before, st.phi_touchdown)
            rows.append((i, fl, (t_td, sx, sy, svx, svy, True, st.foot)))
        if not rows:
            return
        at = [r[0] for r in rows for _ in range(2)]
        new = [row for r in rows for row in r[1:]]
        cols = list(zip(*new, strict=True))
        self.t = np.insert(self.t, at, cols[0])
        self.x = np.insert(self.x, at, cols[1])
        self.y = np.insert(self.y, at, cols[2])
        self.vx = np.insert(self.vx, at, cols[3])
        self.vy = np.insert(self.vy, at, cols[4])
        self.phase = np.insert(self.phase, at, cols[5])
        self.foot_x = np.insert(self.foot_x, at, cols[6])

    def _after_touchdown(self, t: float, before, phi_td: float) -> tuple[float, ...]:
        """The body's state (ground frame) just after the model's touchdown reset (the
        clock-driven leg's motor sets the tangential rate: an impulsive change of velocity)."""
        z, ctx = self.model.touchdown(t, np.array(before, dtype=float), -phi_td)
        q = self.model.liftoff(t, z, ctx)
        return tuple(float(q[i]) for i in (Flight.X, Flight.Y, Flight.VX, Flight.VY))

    def _open_stance(self, first: int) -> Stance:
        """The stance the run ended in: its touchdown from the flight sample before it
        (``first``: the stance's first sample in ``result.samples``; called before the
        touchdowns are put into the samples)."""
        g, model = self.model.gravity, self.model
        sm = self.result.samples
        y_td = model.touchdown_height
        angle = self.phi0
        if first == 0:  # the run started at touchdown
            t_td, x_td = float(sm.t[0]), float(sm.x[0])
        else:
            j = first - 1
            t0, x0, y0, vx, vy0 = (float(a[j]) for a in (sm.t, sm.x, sm.y, sm.vx, sm.vy))
            apex = y0 + vy0 * vy0 / (2.0 * g) if vy0 > 0 else y0
            if apex <= y_td:  # touchdown at the apex, at the angle that reaches the ground
                dt = max(vy0, 0.0) / g
                angle = _low_apex_angle(self.leg, apex, self.phi0)
            else:  # the descending root of y0 + vy0 dt - g dt^2 / 2 = y_td
                dt = (vy0 + math.sqrt(max(vy0 * vy0 + 2.0 * g * (y0 - y_td), 0.0))) / g
            dt = min(dt, float(sm.t[first]) - t0)
            t_td, x_td = t0 + dt, x0 + vx * dt
        foot = x_td + self.leg.rest_length_at(-angle) * math.sin(angle)
        return Stance(t_td, self.result.final.t, -angle, foot, self._origin(foot, -angle), False)

    def stance_at(self, t: float) -> Stance | None:
        """The stance that holds time ``t`` (touchdown <= t <= its end), or None in flight."""
        for st in self.stances:
            if st.t_touchdown <= t <= st.t_end:
                return st
        return None

    # ------------------------------------------------------------------ state at any time
    def state(self, t: float) -> tuple[float, float, float, float, float]:
        """(x, y, vx, vy, foot x) at time ``t``, from the samples of its phase: cubic Hermite
        between two samples (positions with their velocities), linear from a phase's last
        sample across a touchdown or liftoff; the foot linear (NaN in flight).  At a liftoff,
        sampled twice (stance and flight), the stance's sample."""
        t = min(max(float(t), float(self.t[0])), float(self.t[-1]))
        st = self.stance_at(t)
        if st is None:
            sel = self._flight_idx
        else:
            sel = self._stance_idx.setdefault(
                st.t_touchdown,
                np.flatnonzero(self.phase & (self.t >= st.t_touchdown) & (self.t <= st.t_end)),
            )
            if sel.size == 0:  # a stance that ended within its first step
                sel = np.flatnonzero(self.t <= t)[-1:]
        ts = self.t[sel]
        j = int(np.searchsorted(ts, t, side="right")) - 1
        if j >= 0 and ts[j] == t:
            k = int(sel[j])
            return self._sample(k, k, 0.0, st is not None)
        if 0 <= j < len(sel) - 1 and sel[j + 1] == sel[j] + 1:
            a, b, hermite = int(sel[j]), int(sel[j + 1]), True
        elif j < 0:  # before the phase's first sample: from the sample before it
            a, b, hermite = max(int(sel[0]) - 1, 0), int(sel[0]), False
        else:  # after a sample whose next one is of the other phase
            a = int(sel[j])
            b, hermite = min(a + 1, len(self.t) - 1), False
        h = float(self.t[b] - self.t[a])
        u = 0.0 if h <= 0 else (t - float(self.t[a])) / h
        x, y, vx, vy, foot = self._sample(a, b, u, st is not None)
        if hermite:
            h00, h10 = 2 * u**3 - 3 * u**2 + 1, u**3 - 2 * u**2 + u
            h01, h11 = -2 * u**3 + 3 * u**2, u**3 - u**2
            X, Y, VX, VY = self.x, self.y, self.vx, self.vy
            x = float(h00 * X[a] + h10 * h * VX[a] + h01 * X[b] + h11 * h * VX[b])
            y = float(h00 * Y[a] + h10 * h * VY[a] + h01 * Y[b] + h11 * h * VY[b])
        return x, y, vx, vy, foot

    def _sample(self, a: int, b: int, u: float, stance: bool):
        """Linear between samples a and b; the foot from the stance's own samples."""

        def lin(arr: np.ndarray) -> float:
            return float((1.0 - u) * arr[a] + u * arr[b])

        foot = math.nan
        if stance:
            fa, fb = self.foot_x[a], self.foot_x[b]
            if not self.phase[a]:
                fa = fb
            if not self.phase[b]:
                fb = fa
            foot = float((1.0 - u) * fa + u * fb)
        return lin(self.x), lin(self.y), lin(self.vx), lin(self.vy), foot

    # ------------------------------------------------------------------ leg series
    def _foot_speed(self, phi: float) -> float:
        leg = self.leg
        if not leg.rolls:
            return float(leg.roll_speed)
        if leg.has_toe and phi >= 0.0:
            return 0.0
        return float(leg.radius) * float(getattr(self.model, "sweep_rate", 0.0))

    def leg_force(self, t: float, x: float, y: float, vx: float, vy: float, foot: float) -> float:
        """Force on the body along the hip-foot line (N, pushing > 0) at a stance state."""
        dx, r = x - foot, math.hypot(x - foot, y)
        phi = math.atan2(dx, y)
        if self.kind == "elastica":
            from springleg.models.base import StanceContext

            st = self.stance_at(t)
            if st is None:
                return 0.0
            ctx = StanceContext(
                t_touchdown=st.t_touchdown, foot_x=st.origin, phi_touchdown=st.phi_touchdown
            )
            z = np.array([x - st.origin, y, vx, vy, 0.0, 0.0])
            f = self.model.stance_flow(t, z, ctx)
            m, g = self.model.mass, self.model.gravity
            fx, fy = m * f[2], m * (f[3] + g)
            return float((fx * dx + fy * y) / r)
        force = float(self.leg.force(r, phi))
        b = float(getattr(self.model, "damping", 0.0))
        if b:
            rdot = (dx * (vx - self._foot_speed(phi)) + y * vy) / r
            force -= b * rdot
        return force

    def series(self) -> dict[str, np.ndarray]:
        """Per sample: time, leg length r (m), its rate (m/s), leg angle (rad) and leg force
        (N); NaN in flight."""
        n = len(self.t)
        r = np.full(n, np.nan)
        rdot = np.full(n, np.nan)
        phi = np.full(n, np.nan)
        force = np.full(n, np.nan)
        for i in np.flatnonzero(self.phase):
            dx, y = self.x[i] - self.foot_x[i], self.y[i]
            r[i] = math.hypot(dx, y)
            phi[i] = math.atan2(dx, y)
            rdot[i] = (dx * (self.vx[i] - self._foot_speed(phi[i])) + y * self.vy[i]) / r[i]
            force[i] = self.leg_force(
                float(self.t[i]), self.x[i], y, self.vx[i], self.vy[i], self.foot_x[i]
            )
        return {"t": self.t, "r": r, "rdot": rdot, "phi": phi, "force": force}

    # ------------------------------------------------------------------ the drawn leg
    def drawing(self, t: float) -> LegDrawing:
        """The leg as drawn at time ``t``."""
        x, y, vx, vy, foot = self.state(t)
        st = self.stance_at(t)
        hip = np.array([x, y])
        if st is None or not math.isfinite(foot):
            return self._flight(t, hip)
        F = np.array([foot, 0.0])
        if self.kind == "spring":
            return LegDrawing(t, self.kind, True, hip, F, zigzag(hip, F, self.flight_length))
        if self.kind == "c-leg":
            return self._cleg(t, hip, F)
        if self.kind == "prbm":
            return self._prbm(t, hip, F)
        return self._elastica(t, hip, st)

    def _flight(self, t: float, hip: np.ndarray) -> LegDrawing:
        """The leg at its flight pose: at rest length, at the touchdown angle, foot ahead;
        never under the ground.  Below the touchdown height (after a liftoff lower than the
        touchdown, or a run that falls) the pose would reach under the ground: it is then
        drawn shortened about the hip, at the same angle, until its lowest point is on the
        ground (the hip stays on the body)."""
        a = self.phi0
        if self.kind == "spring":
            rel = self.flight_length * np.array([[0.0, 0.0], [math.sin(a), -math.cos(a)]])
        else:
            arc, contact, _ = self._unloaded(-a)
            rel = np.vstack([arc - arc[0], contact - arc[0]])
        low = -float(np.min(rel[:, 1]))
        scale = 1.0 if low <= float(hip[1]) else max(float(hip[1]), 0.0) / low
        if self.kind == "spring":
            end = hip + scale * rel[1]
            return LegDrawing(t, self.kind, False, hip, end, zigzag(hip, end, self.flight_length))
        outline = hip + scale * rel[:-1]
        foot = hip + scale * rel[-1]
        pivot = None
        if self.kind == "prbm":
            g = self._prbm_geometry(self.flight_length, -a)
            piv = _circle_point(self._psi(-a), g["kappa"]) * self.leg.radius - arc[0]
            pivot = hip + scale * piv
        return LegDrawing(t, self.kind, False, hip, foot, outline, pivot=pivot)

    def _psi(self, phi: float) -> float:
        """Leg rotation of the unloaded C whose hip-contact chord has the angle ``phi``."""
        return phi if (self.leg.has_toe and phi >= 0.0) else 2.0 * phi

    def _unloaded(self, phi: float, n: int = 60) -> tuple[np.ndarray, np.ndarray, float]:
        """Points of the unloaded half circle (m, about its centre) from the hip to the toe,
        its contact with the ground, and the contact's arc length from the hip."""
        rl = float(self.leg.radius)
        psi = self._psi(phi)
        s_c = math.pi if psi >= 0.0 and self.leg.has_toe else math.pi + psi
        # the contact is a vertex of the polyline: the drawn leg meets the ground there
        s = np.union1d(np.linspace(0.0, max(math.pi, s_c), n), [s_c])
        arc = rl * _circle_points(psi, s)
        return arc, rl * _circle_point(psi, s_c), s_c

    def _cleg(self, t: float, hip: np.ndarray, F: np.ndarray) -> LegDrawing:
        phi = math.atan2(hip[0] - F[0], hip[1])
        arc, contact, _ = self._unloaded(phi)
        outline = _similar(arc, arc[0], contact, hip, F)
        return LegDrawing(t, self.kind, True, hip, F, outline, chord=np.array([hip, F]))

    def _prbm_geometry(self, r: float, phi: float) -> dict:
        from springleg.legs.cleg import geometry

        leg = self.leg
        return geometry(leg.radius, leg.bending_stiffness, leg.deflection_point, r, phi)

    def _prbm(self, t: float, hip: np.ndarray, F: np.ndarray) -> LegDrawing:
        rl = float(self.leg.radius)
        r = float(np.hypot(*(hip - F)))
        phi = math.atan2(hip[0] - F[0], hip[1])
        g = self._prbm_geometry(r, phi)
        psi = self._psi(phi)
        k_piv = g["kappa"]  # arc angle hip -> pivot, (d + p) / r_l
        s_c = g["S"] / rl
        hip_u = rl * _circle_point(psi, 0.0)
        piv_u = rl * _circle_point(psi, k_piv)
        con_u = rl * _circle_point(psi, s_c)
        pivot = _triangle_apex(hip, F, g["j"], g["n"], hip_u, con_u, piv_u)
        part = rl * _circle_points(psi, np.linspace(0.0, k_piv, 30))
        outline = _rigid(part, hip_u, piv_u, hip, pivot)
        tail = None
        if s_c < math.pi - 1e-9:
            rest = rl * _circle_points(psi, np.linspace(s_c, math.pi, 20))
            tail = _rigid(rest, piv_u, con_u, pivot, F)
        link = np.array([pivot, F])
        coil = _coil(pivot, 0.12 * g["n"], math.atan2(*(F - pivot)[::-1]), g["alpha"])
        return LegDrawing(
            t, self.kind, True, hip, F, outline, link=link, pivot=pivot, coil=coil, tail=tail
        )

    def elastica_shape(self, t: float) -> tuple[np.ndarray, np.ndarray | None, np.ndarray]:
        """(loaded segment contact -> hip, unloaded tail or None, the contact) of the elastica
        leg at stance time ``t`` (m, ground frame), solved at the hip's place (cached)."""
        key = float(t)
        if key not in self._shape_cache:
            self.elastica_shapes([key])
        return self._shape_cache[key]

    def elastica_shapes(self, times) -> None:
        """Solve the elastica at every stance time of ``times`` at once (vectorised Newton)
        into the cache."""
        from springleg.legs.elastica_cleg import shape, solve_contact

        rl = float(self.leg.radius)
        todo = [float(t) for t in times if float(t) not in self._shape_cache]
        rows = []
        for t in todo:
            st = self.stance_at(t)
            if st is None:
                continue
            x, y, _, _, _ = self.state(t)
            psi = 2.0 * st.phi_touchdown + self.model.sweep_rate * (t - st.t_touchdown)
            rows.append((t, psi, (x - st.origin) / rl, y / rl, st.origin))
        if not rows:
            return
        arr = np.array([r[1:4] for r in rows])
        sol = solve_contact(arr[:, 0], arr[:, 1], arr[:, 2])
        if not np.all(sol.converged):
            bad = [rows[i][0] for i in np.flatnonzero(~sol.converged)]
            raise SpringlegError(
                f"the elastica shape did not converge at t = {bad[0]:.6g} s: the leg is "
                "loaded beyond its table"
            )
        for i, (t, _, _, _, origin) in enumerate(rows):
            s_c, q = float(sol.s_c[i]), float(sol.s_c[i] + sol.toe_angle[i])
            pts = shape(float(sol.fx[i]), float(sol.fy[i]), q, n=120)
            loaded = pts * rl + np.array([origin, 0.0])
            tail = None
            if s_c < math.pi - 1e-9:
                u = np.linspace(0.0, math.pi - s_c, 20)
                tail = np.column_stack([s_c + np.sin(u), 1.0 - np.cos(u)]) * rl
                tail += np.array([origin, 0.0])
            self._shape_cache[t] = (loaded, tail, loaded[0].copy())

    def _elastica(self, t: float, hip: np.ndarray, st: Stance) -> LegDrawing:
        loaded, tail, contact = self.elastica_shape(t)
        return LegDrawing(t, self.kind, True, hip, contact, loaded[::-1].copy(), tail=tail)


# ---------------------------------------------------------------------- geometry helpers
def _circle_point(psi: float, s: float) -> np.ndarray:
    """Point at arc angle ``s`` from the hip of a unit half circle whose hip sits at the
    angle ``psi`` (clockwise from the top) about its centre; the arc turns counter-clockwise,
    behind and under the hip, so its lowest point is at s = pi + psi."""
    a = psi - s
    return np.array([math.sin(a), math.cos(a)])


def _circle_points(psi: float, s: np.ndarray) -> np.ndarray:
    a = psi - np.asarray(s, dtype=float)
    return np.column_stack([np.sin(a), np.cos(a)])


def _similar(pts, a0, b0, a1, b1) -> np.ndarray:
    """Points mapped by the similarity (rotation, scale, shift) taking a0 -> a1, b0 -> b1."""
    z0 = complex(*(b0 - a0))
    z1 = complex(*(b1 - a1))
    w = z1 / z0
    p = (pts[:, 0] - a0[0]) + 1j * (pts[:, 1] - a0[1])
    q = p * w + complex(*a1)
    return np.column_stack([q.real, q.imag])


def _rigid(pts, a0, b0, a1, b1) -> np.ndarray:
    """Points moved by the rotation and shift taking a0 -> a1 and the direction a0 -> b0 to
    a1 -> b1 (a rigid body: no scaling)."""
    z0 = complex(*(b0 - a0))
    z1 = complex(*(b1 - a1))
    w = z1 / z0
    w /= abs(w)
    p = (pts[:, 0] - a0[0]) + 1j * (pts[:, 1] - a0[1])
    q = p * w + complex(*a1)
    return np.column_stack([q.real, q.imag])


def _triangle_apex(A, B, da, db, a_ref, b_ref, c_ref) -> np.ndarray:
    """The point at distance ``da`` from A and ``db`` from B on the side of AB on which
    c_ref lies relative to a_ref -> b_ref (the PRBM pivot: hip, contact, unloaded pivot)."""
    d = float(np.hypot(*(B - A)))
    a = (da * da - db * db + d * d) / (2.0 * d)
    h = math.sqrt(max(da * da - a * a, 0.0))
    e = (B - A) / d
    n = np.array([-e[1], e[0]])
    ref = b_ref - a_ref
    side = ref[0] * (c_ref - a_ref)[1] - ref[1] * (c_ref - a_ref)[0]
    return A + a * e + (h if side > 0 else -h) * n


def _coil(center, radius, start, alpha, turns: float = 1.5, n: int = 40) -> np.ndarray:
    """A spiral at the PRBM pivot (its torsion spring) that winds on by the link's
    deflection ``alpha``."""
    a = np.linspace(0.0, 2.0 * math.pi * turns + alpha, n)
    rr = radius * np.linspace(0.25, 1.0, n)
    return np.column_stack([center[0] + rr * np.cos(start + a), center[1] + rr * np.sin(start + a)])


def zigzag(hip: np.ndarray, foot: np.ndarray, rest: float, coils: int = 7) -> np.ndarray:
    """A coil spring from ``hip`` to ``foot``: straight ends, ``coils`` zigzags between whose
    width is a fixed share of the rest length (so a compressed spring's pitch shortens)."""
    d = foot - hip
    r = float(np.hypot(*d))
    if r == 0.0:
        return np.array([hip, foot])
    e = d / r
    n = np.array([-e[1], e[0]])
    width = 0.07 * rest
    lead = 0.15 * r
    k = 2 * coils
    s = lead + (r - 2 * lead) * (np.arange(k + 1) / k)
    side = np.where(np.arange(k + 1) % 2 == 0, 0.0, np.where(np.arange(k + 1) % 4 == 1, 1, -1))
    mid = hip + s[:, None] * e + (width * side)[:, None] * n
    return np.vstack([hip, mid, foot])
