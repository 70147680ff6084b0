"""Gaits you can see: an animation of a run (GIF, or MP4 through ffmpeg) and a strip of frames.

Each frame shows the ground, the body (a disc at the hip: the point mass), the leg drawn as
what it is (:mod:`springleg.plots._gait`: a zigzag spring, a C-leg's half circle rolling on
the ground, the PRBM's rigid arc, pivot, torsion spring and link, the elastica's deflected
shape), the foot's contact, and beside it the leg force and leg angle against time with a
cursor at the frame's time.  In flight the leg is drawn at its flight pose (rest length, at
the touchdown angle), shortened to the ground when the hip is too low for it.  The title
names the run's outcome: a run that falls is animated up to where it ended.

The frames run from the first sample to the last at ``speed`` seconds of the gait per second
of video (default 0.25: four times slower than life), or over ``duration`` seconds of video;
``duration x fps`` frames in all.  A GIF stores frame delays in whole hundredths of a
second and browsers play delays under two hundredths at 10 frames a second, so a GIF's rate
is snapped to 100 / n for a whole n >= 2 (at most 50 frames a second) and the frames are
timed at that rate; an MP4 keeps ``fps`` exactly.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import LineCollection  # noqa: E402
from matplotlib.patches import Circle  # noqa: E402

from springleg import _validate as v  # noqa: E402
from springleg.engine.results import SimulationResult  # noqa: E402
from springleg.errors import SpringlegError  # noqa: E402
from springleg.plots._gait import Gait, LegDrawing, writable, written  # noqa: E402

__all__ = [
    "FORMATS",
    "MAX_FRAMES",
    "GaitAnimation",
    "animate",
    "check_output",
    "frame_strip",
    "gif_rate",
]

FORMATS = (".gif", ".mp4")
MAX_FRAMES = 3000  # a 2 minute video at 25 fps; more is a mistake, not a request
DPI = 100
_SCENE = (0.05, 0.1, 0.52, 0.76)  # the scene's axes in the figure: left, bottom, width, height
_LEG_COLOURS = {"spring": "C0", "c-leg": "C1", "prbm": "C2", "elastica": "C3"}
_LEG_NAMES = {
    "spring": "straight spring leg",
    "c-leg": "C-leg (spring law)",
    "prbm": "PRBM C-leg",
    "elastica": "elastica C-leg",
}


def _size(size) -> tuple[int, int]:
    try:
        w, h = (int(a) for a in size)
        ok = (w, h) == tuple(size)
    except (TypeError, ValueError):
        ok = False
    if not ok:
        raise SpringlegError(f"size must be (width, height) in pixels, got {v.short(size)}")
    if not (320 <= w <= 3840 and 240 <= h <= 2160) or w % 2 or h % 2:
        raise SpringlegError(
            f"size {w}x{h} px: width 320 to 3840 and height 240 to 2160, both even (video "
            "codecs need even sizes), e.g. 960x480"
        )
    return w, h


@dataclass(frozen=True)
class _Options:
    fps: float
    speed: float
    n_frames: int
    t0: float
    size: tuple[int, int]


def _options(gait: Gait, fps, speed, duration, size, fmt) -> _Options:
    fps = v.positive("fps", fps, "frames per second")
    if fps > 100:
        raise SpringlegError(f"fps must be at most 100 frames per second, got {v.short(fps)}")
    if fmt is not None and fmt not in ("gif", "mp4"):
        raise SpringlegError(f"format must be 'gif', 'mp4' or None, got {v.short(fmt)}")
    if fmt == "gif":
        fps = gif_rate(fps)
    t0, t1 = float(gait.t[0]), float(gait.t[-1])
    span = t1 - t0
    if duration is not None:
        duration = v.positive("duration", duration, "s")
        if speed is None:
            speed = span / duration
        else:
            speed = v.positive("speed", speed, "(s of gait per s of video)")
            if speed * duration > span * (1 + 1e-9):
                raise SpringlegError(
                    f"{v.short(duration)} s of video at speed {v.short(speed)} shows "
                    f"{speed * duration:.4g} s of the gait, but the run lasted {span:.4g} s: "
                    "give a shorter duration, a lower speed or more strides"
                )
    else:
        speed = v.positive("speed", 0.25 if speed is None else speed, "(s of gait per s of video)")
        duration = span / speed
    n = int(round(duration * fps))
    if n < 1:
        raise SpringlegError(
            f"{duration:.4g} s of video at {v.short(fps)} fps is no frame: give a longer "
            "duration or a lower speed"
        )
    if n > MAX_FRAMES:
        raise SpringlegError(
            f"{n} frames ({duration:.4g} s at {v.short(fps)} fps) is more than {MAX_FRAMES}: "
            "give fewer strides, a higher speed or a shorter duration"
        )
    return _Options(fps, speed, n, t0, _size(size))


class GaitAnimation:
    """The frames of a run's animation (see the module docstring).

    Parameters
    ----------
    result : SimulationResult
        A run with dense samples (``simulate(..., dense=True)``).
    fps : float
        Frames per second of video (default 25).
    speed : float, optional
        Seconds of the gait per second of video (default 0.25, slow motion).
    duration : float, optional
        Seconds of video; with ``speed`` unset, the whole run is fitted into it.
    size : (int, int)
        Frame size in pixels (width, height), both even (default 960 x 480).
    title : str, optional
        First line of the title (the outcome follows it).
    format : {"gif", "mp4"}, optional
        The file it is for.  "gif" snaps ``fps`` to the nearest rate a GIF plays, 100 / n
        for a whole n >= 2 (at most 50; :func:`gif_rate`); "mp4" and None keep it exact
        (writing a GIF of a rate it cannot play is refused).  ``options.fps`` is the rate
        the frames are timed at and written with.
    """

    def __init__(
        self,
        result: SimulationResult,
        *,
        fps: float = 25.0,
        speed: float | None = None,
        duration: float | None = None,
        size: tuple[int, int] = (960, 480),
        title: str | None = None,
        format: str | None = None,
    ) -> None:
        self.gait = Gait(result)
        self.result = result
        self.options = _options(self.gait, fps, speed, duration, size, format)
        o = self.options
        self.times = o.t0 + o.speed * np.arange(o.n_frames) / o.fps
        self.title = _title(result, title)
        self.series = self.gait.series()
        self._fig = None
        # the scene: equal scales, its width in metres from its height and its pixels
        L = max(self.gait.flight_length, 1e-6)
        y_top = max(float(np.nanmax(self.gait.y)) + 0.25 * L, 1.4 * L)
        self._y_range = (-0.25 * L, y_top)
        w, h = self.options.size
        box_w, box_h = _SCENE[2] * w, _SCENE[3] * h
        self.metres_per_pixel = (y_top + 0.25 * L) / box_h
        self._span_x = self.metres_per_pixel * box_w
        if self.gait.kind == "elastica":
            self.gait.elastica_shapes(self.times)  # every frame's shape in one solve

    @property
    def n_frames(self) -> int:
        return self.options.n_frames

    @property
    def size(self) -> tuple[int, int]:
        return self.options.size

    def drawing(self, i: int) -> LegDrawing:
        """The leg as drawn in frame ``i``."""
        return self.gait.drawing(float(self.times[i]))

    # ------------------------------------------------------------------ the figure
    def _build(self) -> None:
        w, h = self.options.size
        fig = plt.figure(figsize=(w / DPI, h / DPI), dpi=DPI)
        gait, s = self.gait, self.series
        L = max(gait.flight_length, 1e-6)
        y_bot, y_top = self._y_range
        ax = fig.add_axes(_SCENE)
        span_x = self._span_x
        ax.set_ylim(y_bot, y_top)
        ax.set_xlim(-span_x / 2, span_x / 2)
        ax.set_aspect("equal", adjustable="box")
        # the camera follows the hip: the scene is drawn about it, so that only the moving
        # artists are redrawn from frame to frame (the ground's hatches scroll past)
        ax.set_xlabel("x - x_hip (m)", fontsize=8)
        ax.set_ylabel("y (m)", fontsize=8)
        ax.tick_params(labelsize=7)
        ax.axhspan(y_bot, 0.0, color="0.88", lw=0, zorder=0)
        ax.axhline(0.0, color="0.3", lw=1.2, zorder=1)
        self._hatch_step = L / 4
        colour = _LEG_COLOURS[gait.kind]
        anim = {"animated": True}
        self._a = {
            "outline": ax.plot(
                [], [], color=colour, lw=2.4, solid_capstyle="round", zorder=3, **anim
            )[0],
            "tail": ax.plot([], [], color=colour, lw=1.6, alpha=0.6, zorder=3, **anim)[0],
            "chord": ax.plot([], [], color="0.4", lw=0.8, ls="--", zorder=2, **anim)[0],
            "link": ax.plot([], [], color="k", lw=3.0, solid_capstyle="round", zorder=4, **anim)[0],
            "coil": ax.plot([], [], color="C4", lw=1.0, zorder=5, **anim)[0],
            "pivot": ax.plot([], [], "o", ms=5, mfc="w", mec="k", zorder=6, **anim)[0],
            "foot": ax.plot([], [], "v", ms=7, color="k", zorder=6, **anim)[0],
            "prints": ax.plot([], [], "|", ms=6, color="0.35", zorder=2, **anim)[0],
            "hip": ax.plot([], [], "o", ms=3, color="w", zorder=8, **anim)[0],
        }
        self._hatch = LineCollection([], colors="0.5", lw=0.8, zorder=1, animated=True)
        ax.add_collection(self._hatch)
        self._body = Circle((0, 0), 0.11 * L, fc="0.25", ec="k", zorder=7, animated=True)
        ax.add_patch(self._body)
        self._clock = ax.text(
            0.02,
            0.96,
            "",
            transform=ax.transAxes,
            fontsize=8,
            va="top",
            family="monospace",
            animated=True,
        )
        self._scene = ax
        # the leg force and leg angle against time, the cursor at the frame
        t = s["t"]
        axf = fig.add_axes((0.66, 0.56, 0.31, 0.3))
        axa = fig.add_axes((0.66, 0.1, 0.31, 0.3), sharex=axf)
        for st in gait.stances:
            for a in (axf, axa):
                a.axvspan(st.t_touchdown, st.t_end, color="0.92", lw=0)
        axf.plot(t, np.where(gait.phase, s["force"], np.nan), color="C0", lw=1.2)
        axf.plot(t, np.where(gait.phase, np.nan, 0.0), color="C0", lw=0.8, ls=":")
        axf.set_ylabel("leg force (N)", fontsize=8)
        axa.plot(t, np.degrees(s["phi"]), color="C1", lw=1.2, label="stance")
        axa.plot(
            t,
            np.where(gait.phase, np.nan, -math.degrees(gait.phi0)),
            color="C1",
            lw=0.8,
            ls=":",
            label="flight pose",
        )
        axa.set_ylabel("leg angle (deg)", fontsize=8)
        axa.set_xlabel("time (s)", fontsize=8)
        axa.legend(fontsize=6, loc="upper left", frameon=False)
        for a in (axf, axa):
            a.tick_params(labelsize=7)
            a.grid(alpha=0.3)
            a.set_xlim(float(t[0]), float(t[-1]))
        plt.setp(axf.get_xticklabels(), visible=False)
        self._cursors = [a.axvline(t[0], color="k", lw=0.9, animated=True) for a in (axf, axa)]
        fig.suptitle(self.title, fontsize=9)
        self._fig = fig
        fig.canvas.draw()  # everything that stays: drawn once
        self._background = fig.canvas.copy_from_bbox(fig.bbox)
        self._axes = (ax, axf, axa)
        moving = (self._hatch, *self._a.values(), self._body, self._clock)
        self._moving = sorted(moving, key=lambda a: a.get_zorder())

    def _update(self, i: int) -> None:
        d = self.drawing(i)
        t = float(self.times[i])
        cx = float(d.hip[0])  # the camera's place
        a = self._a

        def put(line, pts) -> None:
            if pts is None:
                line.set_data([], [])
            else:
                pts = np.atleast_2d(pts)
                line.set_data(pts[:, 0] - cx, pts[:, 1])

        put(a["outline"], d.outline)
        for name in ("tail", "chord", "link", "coil", "pivot"):
            put(a[name], getattr(d, name))
        put(a["foot"], d.foot if d.stance else None)
        put(a["hip"], d.hip)
        # the contacts of the stances so far: where the body has put its feet
        prints = [(st.foot, 0.0) for st in self.gait.stances if st.t_touchdown <= t]
        put(a["prints"], np.array(prints) if prints else None)
        step, half = self._hatch_step, self._span_x / 2
        xs = np.arange(math.floor((cx - half) / step) * step, cx + half + step, step) - cx
        self._hatch.set_segments([((u, 0.0), (u - 0.4 * step, -0.4 * step)) for u in xs])
        self._body.center = (0.0, float(d.hip[1]))
        phase = "stance" if d.stance else "flight"
        self._clock.set_text(f"t = {t:7.4f} s  x_hip = {cx:6.3f} m  {phase}")
        for c in self._cursors:
            c.set_xdata([t, t])

    def frame(self, i: int) -> np.ndarray:
        """Frame ``i`` as an RGB array (height, width, 3) of uint8."""
        if not 0 <= i < self.n_frames:
            raise SpringlegError(f"frame {i} is outside 0..{self.n_frames - 1}")
        if self._fig is None:
            self._build()
        self._update(i)
        canvas = self._fig.canvas
        canvas.restore_region(self._background)
        scene, axf, axa = self._axes
        # draw_artist ignores zorder: the moving artists go in the order of theirs
        for artist in self._moving:
            scene.draw_artist(artist)
        axf.draw_artist(self._cursors[0])
        axa.draw_artist(self._cursors[1])
        return np.asarray(canvas.buffer_rgba())[..., :3].copy()

    def frames(self):
        """Every frame, in order (a generator of RGB arrays)."""
        for i in range(self.n_frames):
            yield self.frame(i)

    def close(self) -> None:
        if self._fig is not None:
            plt.close(self._fig)
            self._fig = None

    # ------------------------------------------------------------------ writers
    def write(self, path: str | Path) -> Path:
        """Write the animation to ``path``: ``.gif`` (pillow) or ``.mp4`` (ffmpeg, the
        ``video`` extra: imageio-ffmpeg)."""
        out = check_output(path)
        try:
            if out.suffix.lower() == ".gif":
                _write_gif(out, self.frames(), self.options.fps)
            else:
                _write_mp4(out, self.frames(), self.options.fps)
        finally:
            self.close()
        return out


def _title(result: SimulationResult, title: str | None) -> str:
    from springleg.plots._gait import leg_kind

    kind = _LEG_NAMES[leg_kind(result.model.leg)]
    n = result.n_strides
    strides = f"{n} stride" + ("" if n == 1 else "s")
    head = f"{title}: {kind}" if title else kind
    if result.outcome.ok:
        return f"{head}\n{strides}, {result.outcome.label}"
    return f"{head}\n{result.outcome.label} after {strides}: {result.outcome.message}"


def check_output(path) -> Path:
    """``path`` as an animation file: refuse a suffix other than .gif or .mp4 or .mp4
    without ffmpeg (before any frame is drawn or folder made); make its folder."""
    out = Path(path)
    suffix = out.suffix.lower()
    if suffix not in FORMATS:
        raise SpringlegError(
            f"cannot write an animation as {suffix or 'a file without a suffix'!r} ({out.name}): "
            "give a .gif or .mp4 file"
        )
    if suffix == ".mp4":
        _ffmpeg()
    writable(out)
    return out


def _ffmpeg() -> str:
    """The ffmpeg that imageio-ffmpeg provides, or a one-line error saying how to get it."""
    try:
        import imageio_ffmpeg

        return str(imageio_ffmpeg.get_ffmpeg_exe())
    except (ImportError, RuntimeError):
        raise SpringlegError(
            "writing .mp4 needs ffmpeg: pip install 'springleg[video]' "
            "(imageio-ffmpeg), or write a .gif"
        ) from None


def gif_rate(fps: float) -> float:
    """The frame rate a GIF can play nearest ``fps``: 100 / n frames a second for a whole
    n >= 2 (a GIF's frame delay is a whole number of hundredths of a second, and browsers
    play delays under 2 hundredths at 10 frames a second), so at most 50."""
    return 100.0 / max(2, round(100.0 / fps))


def _write_gif(out: Path, frames, fps: float) -> None:
    from PIL import Image

    cs = round(100.0 / fps)  # the delay in hundredths of a second
    if cs < 2 or abs(100.0 / cs - fps) > 1e-9 * fps:
        raise SpringlegError(
            f"a GIF cannot play {fps:.4g} frames a second: give 100 / n for a whole n >= 2 "
            f"(e.g. {gif_rate(fps):.4g}), or write an .mp4"
        )
    images = [
        Image.fromarray(f).quantize(colors=64, method=Image.Quantize.FASTOCTREE) for f in frames
    ]
    with written(out) as tmp:
        images[0].save(
            tmp,
            format="GIF",
            save_all=True,
            append_images=images[1:],
            duration=10 * cs,
            loop=0,
            optimize=False,
            disposal=1,
        )


def _write_mp4(out: Path, frames, fps: float) -> None:
    import imageio_ffmpeg

    with written(out) as tmp:
        writer = None
        try:
            for f in frames:
                if writer is None:
                    h, w = f.shape[:2]
                    writer = imageio_ffmpeg.write_frames(
                        str(tmp),
                        (w, h),
                        fps=fps,
                        codec="libx264",
                        quality=7,
                        macro_block_size=1,
                        ffmpeg_log_level="error",
                    )
                    writer.send(None)  # start ffmpeg
                writer.send(np.ascontiguousarray(f))
        finally:
            if writer is not None:
                writer.close()  # waits for ffmpeg and closes its pipes


def animate(
    result: SimulationResult,
    path: str | Path,
    *,
    fps: float = 25.0,
    speed: float | None = None,
    duration: float | None = None,
    size: tuple[int, int] = (960, 480),
    title: str | None = None,
) -> Path:
    """Write an animation of ``result`` to ``path`` (``.gif``, or ``.mp4`` with ffmpeg).

    Parameters
    ----------
    result : SimulationResult
        A run with dense samples (``springleg.simulate(..., dense=True)``).
    path : str or Path
        ``.gif`` or ``.mp4``; its folder is made if absent.
    fps : float
        Frames per second of video (default 25, at most 100).  A GIF is written at the
        nearest rate it plays, 100 / n frames a second for a whole n >= 2 (60 gives 50, 30
        gives 33.3, at most 50); an MP4 at ``fps`` exactly.
    speed : float, optional
        Seconds of the gait per second of video (default 0.25: four times slower than life).
    duration : float, optional
        Seconds of video.  Alone, it fits the whole run into that time; with ``speed``, the
        first ``speed x duration`` seconds of the run.
    size : (int, int)
        Frame size in pixels, both even (default (960, 480)).
    title : str, optional
        First line of the title; the leg and the run's outcome follow it.

    Returns
    -------
    Path
        The file written: ``round(duration x fps)`` frames, ``fps`` the rate written (for
        a GIF, the rate it plays: :func:`gif_rate`).

    Raises
    ------
    SpringlegError
        A suffix other than .gif or .mp4, .mp4 without ffmpeg, fps or duration not positive,
        a result without dense samples, more than ``MAX_FRAMES`` frames.

    Examples
    --------
    >>> import springleg as sl
    >>> cfg = sl.load_config("examples/edubot-tripod.toml")      # doctest: +SKIP
    >>> res = sl.simulate(cfg.model, cfg.initial, 3, dense=True)  # doctest: +SKIP
    >>> sl.animate(res, "gait.gif", duration=3.0)                 # doctest: +SKIP
    """
    out = check_output(path)
    anim = GaitAnimation(
        result,
        fps=fps,
        speed=speed,
        duration=duration,
        size=size,
        title=title,
        format=out.suffix.lower()[1:],
    )
    return anim.write(out)


def frame_strip(
    result: SimulationResult,
    path: str | Path,
    *,
    frames: int = 6,
    size: tuple[int, int] = (960, 480),
    columns: int | None = None,
    title: str | None = None,
) -> Path:
    """A PNG of frames of the animation, evenly spread over the run, in a grid: the
    animation for a Markdown report.

    Parameters
    ----------
    result : SimulationResult
        A run with dense samples (``springleg.simulate(..., dense=True)``).
    path : str or Path
        A .png file; its folder is made if absent.
    frames : int
        Frames in the strip, 1 to 48 (default 6), at times t0 + k T / frames of the run's
        span T.
    size : (int, int)
        Pixels (width, height) each frame is drawn at (default (960, 480)); the strip holds
        each at half that size.
    columns : int, optional
        Frames per row (default 3, or ``frames`` when fewer).
    title : str, optional
        First line of each frame's title; the leg and the run's outcome follow it.

    Returns
    -------
    Path
        The file written.

    Raises
    ------
    SpringlegError
        A suffix other than .png, a result without dense samples, ``frames`` out of range.
    """
    n = v.whole("frames", frames, 1, 48, "(frames in the strip)")
    cols = n if n < 3 else 3 if columns is None else v.whole("columns", columns, 1, 12)
    out = Path(path)
    if out.suffix.lower() != ".png":
        raise SpringlegError(f"a frame strip is a .png file, got {out.name!r}")
    gait = Gait(result)
    writable(out)
    span = float(gait.t[-1] - gait.t[0])
    # n frames spread over the run: the animation at one frame per n-th of it
    anim = GaitAnimation(result, fps=1.0, speed=span / n, size=size, title=title)
    from PIL import Image

    w, h = anim.size
    tw, th = w // 2, h // 2
    rows = math.ceil(n / cols)
    sheet = Image.new("RGB", (cols * tw, rows * th), "white")
    try:
        for i in range(min(n, anim.n_frames)):
            img = Image.fromarray(anim.frame(i)).resize((tw, th), Image.Resampling.LANCZOS)
            sheet.paste(img, ((i % cols) * tw, (i // cols) * th))
    finally:
        anim.close()
    with written(out) as tmp:
        sheet.save(tmp, format="PNG")
    return out
