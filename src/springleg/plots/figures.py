"""The study's figures, drawn from results."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from springleg.engine.results import SimulationResult  # noqa: E402


def _shade_stance(ax, result: SimulationResult) -> None:
    s = result.strides
    for t0, t1 in zip(s["touchdown_time"], s["liftoff_time"], strict=True):
        ax.axvspan(t0, t1, color="0.9", lw=0)


def figure4(result: SimulationResult, path: str | Path, title: str | None = None) -> Path:
    """Fig. 4 of the study: horizontal (left) and vertical (right) position against time.

    Stance phases are shaded; the outcome of the run is written under the title.
    """
    if result.samples is None:
        raise ValueError("figure4 needs dense samples: simulate with dense=True")
    sm = result.samples
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(10, 3.8), constrained_layout=True)
    for ax in (ax1, ax2):
        _shade_stance(ax, result)
        ax.set_xlabel("time (s)")
        ax.grid(alpha=0.3)
    ax1.plot(sm.t, sm.x, color="C0")
    ax1.set_ylabel("horizontal position x (m)")
    ax2.plot(sm.t, sm.y, color="C1")
    ax2.axhline(result.model.touchdown_height, color="k", ls=":", lw=0.8, label="touchdown height")
    ax2.set_ylabel("vertical position y (m)")
    ax2.legend(loc="lower right", fontsize=8)
    note = f"{result.outcome.label}: {result.outcome.message} ({result.n_strides} strides)"
    fig.suptitle((title + "\n" if title else "") + note, fontsize=10)
    p = Path(path)
    fig.savefig(p, dpi=120)
    plt.close(fig)
    return p


def apex_series(result: SimulationResult, path: str | Path, title: str | None = None) -> Path:
    """Apex height and horizontal speed stride by stride (convergence to a steady gait)."""
    s = result.strides
    n = np.arange(1, result.n_strides + 1)
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(10, 3.5), constrained_layout=True)
    ax1.plot(n, s["apex_height"], "o-", ms=3)
    ax1.set_xlabel("stride")
    ax1.set_ylabel("apex height (m)")
    ax2.plot(n, s["apex_speed"], "o-", ms=3, color="C1")
    ax2.set_xlabel("stride")
    ax2.set_ylabel("apex speed (m/s)")
    for ax in (ax1, ax2):
        ax.grid(alpha=0.3)
    if title:
        fig.suptitle(title, fontsize=10)
    p = Path(path)
    fig.savefig(p, dpi=120)
    plt.close(fig)
    return p
