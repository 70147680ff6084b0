"""The anchor drawn: its Figure 4 beside the template's, and a video of its run.

The video is rendered by MuJoCo's offscreen renderer where ``MUJOCO_GL`` names an
offscreen backend (``egl`` or ``osmesa``) that works; otherwise (no GL context, the usual
case on a server) each frame is a matplotlib drawing of the body, its hips and its six legs,
seen from the side, the camera following the body.  Tripod A is drawn in blue, tripod B in
orange; a loaded leg is drawn thicker.
"""

from __future__ import annotations

import math
import os
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from springleg import _validate as v  # noqa: E402
from springleg.anchor.model import HIP_OF_LEG, N_LEGS, TRIPOD_A, _arc_point  # noqa: E402
from springleg.errors import SpringlegError  # noqa: E402
from springleg.plots.animation import MAX_FRAMES, _write_gif, _write_mp4, check_output  # noqa: E402

__all__ = ["anchor_figure4", "anchor_video"]


def _stance_spans(result):
    s = result.strides
    return list(zip(s["touchdown_time"], s["liftoff_time"], strict=True))


def anchor_figure4(result, template, path: str | Path, title: str | None = None) -> Path:
    """Fig. 4 of the study for the anchor beside the template: x(t), y(t) and the body's
    pitch against time; the anchor's stances (the carrying tripod's) shaded.

    Parameters
    ----------
    result : AnchorResult
        The anchor's run.
    template : SimulationResult or None
        The template's run of the same config, with dense samples (None: the anchor only).
    path : str or os.PathLike
        The PNG to write.
    title : str, optional
        A first title line.

    Returns
    -------
    pathlib.Path
    """
    sm = result.samples
    fig, axes = plt.subplots(1, 3, figsize=(14, 3.9), constrained_layout=True)
    t_end = sm.t[-1]
    for ax in axes:
        for t0, t1 in _stance_spans(result):
            ax.axvspan(t0, t1, color="0.9", lw=0)
        ax.set_xlabel("time (s)")
        ax.grid(alpha=0.3)
    axes[0].plot(sm.t, sm.x, color="C0", label="anchor (body)")
    axes[1].plot(sm.t, sm.y, color="C0", label="anchor (body)")
    note = f"anchor: {result.outcome.label} ({result.n_strides} strides)"
    if template is not None and template.samples is not None:
        ts = template.samples
        keep = ts.t <= t_end
        axes[0].plot(ts.t[keep], ts.x[keep], color="C1", ls="--", label="template")
        axes[1].plot(ts.t[keep], ts.y[keep], color="C1", ls="--", label="template")
        note += f"; template: {template.outcome.label}"
    axes[1].axhline(
        result.model.touchdown_height, color="k", ls=":", lw=0.8, label="touchdown height"
    )
    axes[0].set_ylabel("horizontal position x (m)")
    axes[1].set_ylabel("vertical position y (m)")
    axes[2].plot(sm.t, np.degrees(sm.pitch), color="C2")
    axes[2].set_ylabel("body pitch (degrees, nose down > 0)")
    axes[0].legend(loc="upper left", fontsize=8)
    axes[1].legend(loc="lower right", fontsize=8)
    if title:
        note = title + "\n" + note
    fig.suptitle(note, fontsize=10)
    out = Path(path)
    fig.savefig(out, dpi=110)
    plt.close(fig)
    return out


def _leg_lines(result, j: int) -> list[tuple[np.ndarray, np.ndarray, int]]:
    """(xs, ys, leg) of each leg's drawing at sample j, in world coordinates."""
    s, p, geo = result.samples, result.params, result.geometry
    x, y, pitch = s.x[j], s.y[j], s.pitch[j]
    c, sn = math.cos(pitch), math.sin(pitch)
    out = []
    for i in range(N_LEGS):
        hx_b = p.hip_x[HIP_OF_LEG[i]]
        hx, hy = x + hx_b * c, y - hx_b * sn
        th = s.hip_angle[j, i] + pitch
        if geo.kind == "spring":
            r = s.leg_length[j, i]
            out.append(
                (np.array([hx, hx - r * math.sin(th)]), np.array([hy, hy - r * math.cos(th)]), i)
            )
            continue
        rl = result.model.leg.radius
        arc = np.linspace(0.0, math.pi * rl, 40)
        pts = np.array([_arc_point(rl, a) for a in arc])  # leg frame (x, z)
        sp = geo.pivot_arc
        px, pz = _arc_point(rl, sp)
        al = s.deflection[j, i]
        far = arc > sp
        dx, dz = pts[far, 0] - px, pts[far, 1] - pz
        ca, sa = math.cos(al), math.sin(al)
        pts[far, 0] = px + dx * ca + dz * sa
        pts[far, 1] = pz - dx * sa + dz * ca
        ct, st = math.cos(th), math.sin(th)
        wx = hx + pts[:, 0] * ct + pts[:, 1] * st
        wy = hy - pts[:, 0] * st + pts[:, 1] * ct
        out.append((wx, wy, i))
    return out


def _frame_indices(result, fps: float, speed: float) -> np.ndarray:
    t = result.samples.t
    n = int(min(MAX_FRAMES, max(2, math.floor((t[-1] - t[0]) / speed * fps) + 1)))
    times = t[0] + np.arange(n) * speed / fps
    return np.minimum(np.searchsorted(t, times), len(t) - 1)


def _matplotlib_frames(result, idx, size):
    w, h = size
    s, p = result.samples, result.params
    fig = plt.figure(figsize=(w / 100, h / 100), dpi=100)
    ax = fig.add_axes((0.02, 0.05, 0.96, 0.88))
    span = 0.9
    level = 0.02 * result.model.mass * result.model.gravity / 3.0
    try:
        for j in idx:
            ax.clear()
            x = s.x[j]
            ax.set_xlim(x - span / 2, x + span / 2)
            ax.set_ylim(-0.05, span * h / w - 0.05)
            ax.set_aspect("equal")
            ax.axhline(0.0, color="k", lw=1.5)
            ax.axis("off")
            c, sn = math.cos(s.pitch[j]), math.sin(s.pitch[j])
            L, H = p.body_length / 2, p.body_height / 2
            box = np.array([[-L, -H], [L, -H], [L, H], [-L, H], [-L, -H]])
            bx = s.x[j] + box[:, 0] * c + box[:, 1] * sn
            by = s.y[j] - box[:, 0] * sn + box[:, 1] * c
            ax.fill(bx, by, color="#4a6fa5", alpha=0.8, zorder=2)
            for xs, ys, i in _leg_lines(result, j):
                colour = "C0" if i in TRIPOD_A else "C1"
                loaded = s.leg_fy[j, i] > level
                ax.plot(xs, ys, color=colour, lw=3.5 if loaded else 1.8, zorder=3)
            ax.set_title(
                f"anchor ({result.geometry.kind} legs)   t = {s.t[j]:.3f} s   "
                f"x' = {s.vx[j]:.2f} m/s   pitch = {math.degrees(s.pitch[j]):.1f} deg",
                fontsize=9,
            )
            fig.canvas.draw()
            yield np.asarray(fig.canvas.buffer_rgba())[:, :, :3].copy()
    finally:
        plt.close(fig)


def _mujoco_frames(result, idx, size):
    """Frames from MuJoCo's offscreen renderer; raises where no GL context can be had."""
    import mujoco

    m = mujoco.MjModel.from_xml_string(result.mjcf)
    d = mujoco.MjData(m)
    w, h = size
    m.vis.global_.offwidth = max(m.vis.global_.offwidth, w)
    m.vis.global_.offheight = max(m.vis.global_.offheight, h)
    renderer = mujoco.Renderer(m, h, w)
    cam = mujoco.MjvCamera()
    cam.distance, cam.azimuth, cam.elevation = 0.9, 90.0, -8.0
    try:
        for j in idx:
            d.qpos[:] = result.samples.qpos[j]
            mujoco.mj_forward(m, d)
            cam.lookat[:] = (result.samples.x[j], 0.0, 0.1)
            renderer.update_scene(d, cam)
            yield renderer.render().copy()
    finally:
        renderer.close()


def anchor_video(
    result,
    path: str | Path,
    *,
    fps: float = 25.0,
    speed: float = 0.25,
    size: tuple[int, int] = (800, 400),
    renderer: str = "auto",
) -> tuple[Path, str]:
    """A video of the anchor's run: GIF, or MP4 through ffmpeg (imageio-ffmpeg).

    Parameters
    ----------
    result : AnchorResult
        The run.
    path : str or os.PathLike
        ``.gif`` or ``.mp4``.
    fps : float
        Frames per second of video, in (0, 100].
    speed : float
        Seconds of motion per second of video (0.25: four times slower than life).
    size : (int, int)
        Frame width and height in pixels (even).
    renderer : {"auto", "mujoco", "matplotlib"}
        "auto": MuJoCo's where ``MUJOCO_GL`` is ``egl`` or ``osmesa`` and it works, else
        matplotlib's drawing.

    Returns
    -------
    (pathlib.Path, str)
        The file and the renderer that drew it.

    Raises
    ------
    SpringlegError
        A bad suffix, fps, speed or renderer; "mujoco" without a GL context.
    """
    out = check_output(path)
    fps = v.positive("fps", fps, "frames per second")
    if fps > 100:
        raise SpringlegError(f"fps must be at most 100, got {v.short(fps)}")
    speed = v.positive("speed", speed, "s of motion per s of video")
    v.choice("renderer", renderer, ("auto", "mujoco", "matplotlib"))
    w, h = size
    idx = _frame_indices(result, fps, speed)
    write = _write_mp4 if out.suffix.lower() == ".mp4" else _write_gif
    use = renderer
    if renderer == "auto":
        use = "mujoco" if os.environ.get("MUJOCO_GL", "") in ("egl", "osmesa") else "matplotlib"
    if use == "mujoco":
        try:
            first = next(iter(_mujoco_frames(result, idx[:1], (w, h))))
            del first
        except Exception as exc:  # no GL context: a library error of any kind
            if renderer == "mujoco":
                raise SpringlegError(
                    f"MuJoCo's renderer has no GL context ({type(exc).__name__}): set "
                    "MUJOCO_GL=egl or osmesa where they work, or use renderer 'matplotlib'"
                ) from None
            use = "matplotlib"
    frames = (
        _mujoco_frames(result, idx, (w, h))
        if use == "mujoco"
        else _matplotlib_frames(result, idx, (w, h))
    )
    write(out, frames, fps)
    return out, use
