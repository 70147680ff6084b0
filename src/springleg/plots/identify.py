"""The observed apex-to-apex map beside the identified template's prediction."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def identification_figure(fit, path: str | Path, title: str | None = None) -> Path:
    """Observed and predicted next apex against the observed apex: height and speed.

    Parameters
    ----------
    fit : Identification
        A result of :func:`springleg.analysis.identify.fit_template`.
    path : str or os.PathLike
        The PNG file to write.
    title : str, optional
        A title above the panels.

    Returns
    -------
    pathlib.Path
        The file written.
    """
    obs = fit.observed
    fig, axes = plt.subplots(1, 2, figsize=(10, 4), constrained_layout=True)
    labels = (("apex height (m)", 0), ("apex speed (m/s)", 1))
    fp = fit.fixed_point
    for ax, (label, k) in zip(axes, labels, strict=True):
        x = obs.before[:, k]
        lo, hi = float(np.min([x, obs.after[:, k]])), float(np.max([x, obs.after[:, k]]))
        pad = 0.05 * (hi - lo or abs(hi) or 1.0)
        ax.plot([lo - pad, hi + pad], [lo - pad, hi + pad], color="0.6", lw=0.8, ls=":")
        ax.plot(x, obs.after[:, k], "o", ms=5, mfc="none", color="C0", label="observed")
        ok = np.isfinite(fit.predicted[:, k])
        ax.plot(x[ok], fit.predicted[ok, k], "x", ms=5, color="C3", label="template")
        if fp is not None and fp.converged:
            v = (fp.apex_height, fp.apex_speed)[k]
            ax.plot([v], [v], "s", ms=7, mfc="none", color="k", label="template's gait")
        ax.set_xlabel(f"{label}, stride i")
        ax.set_ylabel(f"{label}, stride i + 1")
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=8, loc="best")
    est = ", ".join(
        f"{n} {e:.4g}" + (f" +- {s:.2g}" if np.isfinite(s) else " (free)")
        for n, e, s in zip(fit.names, fit.estimates, fit.standard_errors, strict=True)
    )
    note = f"{fit.outcome.label}: {est}"
    if title:
        note = title + "\n" + note
    fig.suptitle(note, fontsize=9)
    out = Path(path)
    fig.savefig(out, dpi=120)
    plt.close(fig)
    return out
