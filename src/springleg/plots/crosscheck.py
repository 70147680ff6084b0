"""Figures of the MuJoCo cross-check: convergence of the one-leg model, PRBM statics."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.ticker import NullFormatter  # noqa: E402

from springleg.anchor.oneleg import COMPARED, PARAMETERS, Convergence  # noqa: E402
from springleg.anchor.statics import PRBMStatics  # noqa: E402

_UNITS = {"apex_height": "m", "apex_speed": "m/s", "stance_time": "s"}
_AXES = {
    "foot_mass_ratio": "foot mass m_f / M (1), frictional foot",
    "contact_timeconst": "solref time constant (s)",
    "timestep": "time step (s), time constant 4 steps",
    "servo_rate": "1 / servo rate (s)",
}


def convergence_figure(
    studies: Sequence[Convergence], path: str | Path, title: str | None = None
) -> Path:
    """The one-stride difference MuJoCo - template against each swept setting (log-log).

    Parameters
    ----------
    studies : sequence of Convergence
        One panel per study (``springleg.anchor.convergence``).
    path : str or Path
        The PNG to write.
    title : str, optional
        A title over the panels.

    Returns
    -------
    Path
        ``path``.
    """
    n = len(studies)
    fig, axes = plt.subplots(1, n, figsize=(4.2 * n, 3.8), constrained_layout=True, squeeze=False)
    for ax, st in zip(axes[0], studies, strict=True):
        x = 1.0 / st.values if st.parameter == "servo_rate" else st.values
        for c in COMPARED:
            ax.loglog(
                x,
                np.maximum(st.difference[c], 1e-300),
                "o-",
                label=f"{c} ({_UNITS[c]}), order {st.order[c]:.2f}",
            )
        ax.set_xlabel(_AXES.get(st.parameter, PARAMETERS[st.parameter]))
        ax.xaxis.set_minor_formatter(NullFormatter())
        ax.set_ylabel("|MuJoCo - template|, one stride")
        ax.grid(True, which="both", lw=0.3)
        ax.legend(fontsize=7)
    if title:
        fig.suptitle(title, fontsize=10)
    out = Path(path)
    fig.savefig(out, dpi=120)
    plt.close(fig)
    return out


def statics_figure(result: PRBMStatics, path: str | Path, title: str | None = None) -> Path:
    """Force against compression of the PRBM C-leg: MuJoCo, the exact mechanism, springleg's
    law (eqs. 6-10) and the linear stiffness of ``springleg leg-stiffness``.

    Parameters
    ----------
    result : PRBMStatics
        From ``springleg.anchor.statics.prbm_statics``.
    path : str or Path
        The PNG to write.
    title : str, optional
        A title over the panels.

    Returns
    -------
    Path
        ``path``.
    """
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(9.5, 3.8), constrained_layout=True)
    c = result.compression * 1e3
    a1.plot(c, result.force, "o", label="MuJoCo (capsules + torsion spring)")
    a1.plot(c, result.exact, "-", lw=1, label="exact PRBM mechanism")
    a1.plot(c, result.law, "--", label="springleg PRBM law, eqs. (6)-(10)")
    a1.plot(c, result.stiffness * result.compression, ":", label="leg-stiffness k (l0 - r)")
    a1.set_xlabel("compression l0 - r (mm)")
    a1.set_ylabel("force along the chord (N)")
    a1.legend(fontsize=7)
    a2.plot(c, result.law / result.force - 1.0, "o-", label="law / MuJoCo - 1")
    a2.plot(c, result.exact / result.force - 1.0, "s-", label="exact / MuJoCo - 1")
    a2.set_xlabel("compression l0 - r (mm)")
    a2.set_ylabel("relative difference")
    a2.legend(fontsize=7)
    for ax in (a1, a2):
        ax.grid(True, lw=0.3)
    if title:
        fig.suptitle(title, fontsize=10)
    out = Path(path)
    fig.savefig(out, dpi=120)
    plt.close(fig)
    return out
