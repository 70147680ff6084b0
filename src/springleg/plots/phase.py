"""Phase portraits and the apex return map of a gait.

- :func:`phase_portraits`: the body's height against its vertical speed, and the leg's length
  against its rate in stance (:mod:`springleg.plots._gait`), over every stride of a run;
- :func:`return_map_figure`: the apex return map h_{n+1}(h_n) (and, for a map of height and
  speed, v_{n+1}(v_n)) through the fixed point, with the diagonal, the run's own strides as a
  staircase, the fixed point of the search (``analysis.fixedpoints.find_fixed_point``) and its
  multipliers.  A map of two coordinates is drawn as its two slices through the fixed point
  (the other coordinate held at the fixed point's).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from springleg import _validate as v  # noqa: E402
from springleg.engine.results import SimulationResult  # noqa: E402
from springleg.errors import SpringlegError  # noqa: E402
from springleg.plots._gait import Gait, writable, written  # noqa: E402

__all__ = ["ReturnMapFigure", "format_multipliers", "phase_portraits", "return_map_figure"]


def _png(path) -> Path:
    out = Path(path)
    if out.suffix.lower() != ".png":
        raise SpringlegError(f"the figure is a .png file, got {out.name!r}")
    writable(out)
    return out


def _save(fig, out: Path, title: str | None) -> Path:
    if title:
        fig.suptitle(title, fontsize=10)
    try:
        with written(out) as tmp:
            fig.savefig(tmp, dpi=120, format="png")
    finally:
        plt.close(fig)
    return out


def phase_portraits(result: SimulationResult, path: str | Path, *, title: str | None = None):
    """Two phase portraits of a run, one curve per stride, written to ``path`` (.png).

    Left: height y (m) against vertical speed vy (m/s), flight dotted, stance solid.  Right:
    leg length r (m) against its rate r' (m/s) in stance (the hip-to-foot line).

    Parameters
    ----------
    result : SimulationResult
        A run with dense samples (``springleg.simulate(..., dense=True)``).
    path : str or Path
        A .png file; its folder is made if absent.
    title : str, optional
        First line of the title; the run's outcome follows it.

    Returns
    -------
    Path
        The file written.
    """
    out = _png(path)
    gait = Gait(result)
    s = gait.series()
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(10, 4.2), constrained_layout=True)
    stance = gait.phase
    cmap = plt.get_cmap("viridis")
    n = max(len(gait.stances), 1)
    for k, st in enumerate(gait.stances):
        c = cmap(k / max(n - 1, 1))
        m = stance & (gait.t >= st.t_touchdown) & (gait.t <= st.t_end)
        ax1.plot(gait.vy[m], gait.y[m], color=c, lw=1.4)
        ax2.plot(s["rdot"][m], s["r"][m], color=c, lw=1.4, label=f"stance {k + 1}")
    ax1.plot(
        np.where(stance, np.nan, gait.vy),
        np.where(stance, np.nan, gait.y),
        ":",
        color="0.4",
        lw=1.0,
        label="flight",
    )
    ax1.axhline(result.model.touchdown_height, color="k", ls="--", lw=0.8, label="touchdown height")
    ax1.set_xlabel("vertical speed vy (m/s)")
    ax1.set_ylabel("height y (m)")
    ax1.legend(fontsize=7, loc="best")
    ax2.set_xlabel("leg length rate r' (m/s)")
    ax2.set_ylabel("leg length r (m)")
    if len(gait.stances) <= 8:
        ax2.legend(fontsize=7, loc="best")
    for ax in (ax1, ax2):
        ax.grid(alpha=0.3)
    note = f"{result.outcome.label}, {result.n_strides} stride" + (
        "" if result.n_strides == 1 else "s"
    )
    return _save(fig, out, (title + "\n" if title else "") + note)


def format_multipliers(mults) -> str:
    """Multipliers as the figure writes them: 6 significant digits, complex as a+bj."""
    return (
        ", ".join(f"{m.real:.6g}" if m.imag == 0 else f"{m.real:.6g}{m.imag:+.6g}j" for m in mults)
        or "none"
    )


@dataclass(frozen=True)
class ReturnMapFigure:
    """What :func:`return_map_figure` drew: the file, the fixed point of the search (None if
    the search did not converge), the marked point(s) as plotted (one (x, y) per panel), and
    the multipliers' annotation."""

    path: Path
    fixed_point: object | None
    marked: tuple[tuple[float, float], ...]
    annotation: str


def return_map_figure(
    model,
    path: str | Path,
    *,
    guess=None,
    result: SimulationResult | None = None,
    points: int = 41,
    width: float = 0.3,
    settings=None,
    title: str | None = None,
) -> ReturnMapFigure:
    """The apex return map of ``model`` near its periodic gait, written to ``path`` (.png).

    Parameters
    ----------
    model : ConservativeSLIP or ClockDrivenSLIP
    path : str or Path
        A .png file; its folder is made if absent.
    guess : (float, float), optional
        Apex (height m, speed m/s) to start the fixed-point search from; default the first
        apex of ``result``, which is then required.
    result : SimulationResult, optional
        A run whose apexes are drawn on the map as a staircase (h_n, h_{n+1}).
    points : int
        Points of each slice of the map (default 41).
    width : float
        Half-width of the slices, as a share of the fixed point's coordinate (default 0.3,
        kept above the touchdown height).
    settings : SolverSettings, optional
        Settings of the map and the search (default ``analysis_settings()``).
    title : str, optional
        First line of the title; the fixed point and its multipliers follow it.

    Returns
    -------
    ReturnMapFigure
        The fixed point is drawn on the diagonal, with its multipliers annotated; a search that
        does not converge is said in the title and the map drawn about the guess.
    """
    from springleg.analysis.fixedpoints import find_fixed_point
    from springleg.analysis.returnmap import ReturnMap

    out = _png(path)
    points = v.whole("points", points, 5, 1001, "(points of a slice of the map)")
    width = v.positive("width", width)
    if guess is None:
        if result is None:
            raise SpringlegError("give guess=(apex height, apex speed) or a result to start from")
        guess = result.initial.apex(model)
    kw = {} if settings is None else {"settings": settings}
    fp = find_fixed_point(model, guess, **kw)
    centre = (fp.apex_height, fp.apex_speed) if fp.converged else tuple(float(g) for g in guess)
    energy = fp.energy if model.section.energy_level else None
    if energy is not None and not fp.converged:
        energy = model.energy(0.0, centre[0], centre[1], 0.0)
    rmap = ReturnMap(model, section="apex", energy=energy, **kw)
    y_td = model.touchdown_height
    h_lo = max(centre[0] * (1 - width), y_td + 1e-6 * max(y_td, 1e-3))
    h = np.linspace(h_lo, centre[0] * (1 + width), points)
    panels = [("apex height h (m)", h, 0)]
    if rmap.dim == 2:
        panels.append(
            (
                "apex speed v (m/s)",
                np.linspace(centre[1] * (1 - width), centre[1] * (1 + width), points),
                1,
            )
        )
    fig, axes = plt.subplots(
        1, len(panels), figsize=(5.2 * len(panels), 4.6), constrained_layout=True
    )
    axes = np.atleast_1d(axes)
    marked = []
    annotation = (
        f"multipliers: {format_multipliers(fp.multipliers)} ({fp.jacobian_method})"
        if fp.converged
        else "no fixed point found"
    )
    for ax, (label, grid, j) in zip(axes, panels, strict=True):
        X = np.tile(np.array(centre[: rmap.dim]), (points, 1))
        X[:, j] = grid
        Y, codes = rmap.batch(X)
        ok = codes == 0
        y = np.where(ok, Y[:, j], np.nan)
        ax.plot(grid, y, color="C0", lw=1.6, label="return map")
        lo, hi = float(grid[0]), float(grid[-1])
        ax.plot([lo, hi], [lo, hi], color="0.4", ls="--", lw=0.9, label="diagonal")
        if result is not None and result.n_strides >= 1:
            name = ("apex_height", "apex_speed")[j]
            start = result.initial.apex(model)[j]
            seq = np.concatenate([[start], np.asarray(result.strides[name])])
            stair_x = np.repeat(seq[:-1], 2)
            stair_y = np.empty_like(stair_x)
            stair_y[0::2] = seq[1:]
            stair_y[1::2] = seq[1:]
            stair_x[1::2] = seq[1:]
            ax.plot(stair_x, stair_y, color="C1", lw=0.8, alpha=0.8, label="the run's strides")
        if fp.converged:
            c = (fp.apex_height, fp.apex_speed)[j]
            pt = ax.plot([c], [c], "o", ms=7, mfc="C3", mec="k", zorder=5, label="fixed point")[0]
            xs, ys = pt.get_data()
            marked.append((float(xs[0]), float(ys[0])))
            ax.annotate(
                f"{c:.6g}\n{annotation}" if j == 0 else f"{c:.6g}",
                (c, c),
                xytext=(10, -28),
                textcoords="offset points",
                fontsize=7,
            )
        ax.set_xlabel(f"{label}, stride n")
        ax.set_ylabel(f"{label.split(' (')[0]}, stride n + 1 ({label.split('(')[1]}")
        ax.set_xlim(lo, hi)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, loc="upper left")
    held = ""
    if rmap.dim == 2:
        held = " (each slice holds the other coordinate at the fixed point's)"
    if energy is not None:
        held = f" (on the energy level {energy:.6g} J)"
    head = f"{title}\n" if title else ""
    status = f"fixed point h = {fp.apex_height:.6g} m, v = {fp.apex_speed:.6g} m/s; {annotation}"
    if not fp.converged:
        status = f"no fixed point found near {tuple(round(g, 6) for g in centre)}: {fp.message}"
    _save(fig, out, f"{head}apex return map{held}\n{status}")
    return ReturnMapFigure(out, fp if fp.converged else None, tuple(marked), annotation)
