"""One animation and one strip of frames per leg of the study, for its report.

Each leg with a periodic gait is simulated from its fixed point (``simulate(...,
dense=True)``) and drawn by :func:`springleg.plots.animation.animate` over :data:`STRIDES`
strides (a GIF, embedded in ``report.html``) and by
:func:`springleg.plots.animation.frame_strip` over one stride (a PNG, linked from
``report.md``).  The GIFs are kept small (:data:`SIZE`, :data:`FPS`) since the HTML report
embeds all of them: a few hundred kB each.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from pathlib import Path

from springleg._progress import Progress, report
from springleg.engine.initial import InitialState
from springleg.engine.simulate import simulate
from springleg.plots.animation import animate, frame_strip
from springleg.reproduce.compute import StudyResult
from springleg.reproduce.render import LegMedia

STRIDES = 2
"""Strides of each leg's animation (from its periodic gait: every stride alike)."""
FPS = 100.0 / 7.0
"""Frames per second of the report's GIFs (14.3): a rate a GIF plays, 100 / n, its frame
delay being whole hundredths of a second (15 would be written at this rate)."""
SPEED = 0.25
"""Seconds of gait per second of the GIFs: a quarter of real time, so that a stance of a tenth
of a second spans six frames."""
SIZE = (640, 320)
"""Pixel size of the report's GIFs and of each frame of the strips."""
STRIP_FRAMES = 8
"""Frames of each leg's strip, spread over one stride (apex to apex): at least one falls in
stance wherever the duty factor exceeds 1/8."""
STAGE = "animations"


def gait_media(
    progress: Progress | None = None,
) -> Callable[[StudyResult, Path], Mapping[str, LegMedia]]:
    """The media maker for :func:`springleg.reproduce.run`'s ``media`` argument.

    Parameters
    ----------
    progress
        ``progress(stage, done, total)`` once per leg drawn (``springleg._progress``).

    Returns
    -------
    callable
        ``make(result, folder) -> {leg name: LegMedia}``, writing ``NAME.gif`` and
        ``NAME-frames.png`` into ``folder`` for each leg that has a periodic gait.
    """
    say = report(progress)

    def make(result: StudyResult, folder: Path) -> Mapping[str, LegMedia]:
        legs = [leg for leg in result.legs if leg.metrics is not None]
        out: dict[str, LegMedia] = {}
        say(STAGE, 0, len(legs))
        for i, leg in enumerate(legs):
            fp = leg.fixed_point
            start = InitialState(height=fp.apex_height, speed=fp.apex_speed)
            title = f"leg {leg.number} at its periodic gait"
            run = simulate(leg.model, start, STRIDES, dense=True)
            gif = animate(
                run, folder / f"{leg.name}.gif", fps=FPS, speed=SPEED, size=SIZE, title=title
            )
            one = simulate(leg.model, start, 1, dense=True)
            strip = frame_strip(
                one,
                folder / f"{leg.name}-frames.png",
                frames=STRIP_FRAMES,
                columns=4,
                size=SIZE,
                title=title,
            )
            out[leg.name] = LegMedia(animation=gif, strip=strip)
            say(STAGE, i + 1, len(legs))
        return out

    return make
