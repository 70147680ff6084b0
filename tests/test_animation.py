"""Gaits you can see: the animation draws the run it is given, the files hold what they say,
the return map's fixed point is the search's, and bad input is one line."""

from __future__ import annotations

import math
from dataclasses import replace

import imageio.v3 as iio
import numpy as np
import pytest
from PIL import Image

import springleg as sl
from conftest import EXAMPLES
from springleg.cli import main
from springleg.plots._gait import Gait
from springleg.plots.animation import GaitAnimation
from springleg.plots.phase import format_multipliers, return_map_figure
from springleg.reproduce import SEEDS, leg_models

SMALL = (320, 240)


def _models():
    ms = leg_models()
    ms["rolling"] = sl.load_config(EXAMPLES / "edubot-rolling.toml").model
    return ms


MODELS = _models()
# where each leg runs: the elastica leg from its periodic gait's neighbourhood (the study's
# start falls at once), the others from the study's start
STARTS = {name: (0.15, 0.5) for name in MODELS}
STARTS["6-elastica"] = SEEDS["6-elastica"]


def _run(name, strides=3):
    h, v = STARTS[name]
    return sl.simulate(MODELS[name], sl.InitialState(height=h, speed=v), strides, dense=True)


RUNS = {name: _run(name) for name in MODELS}


def _stance_samples(gait, every=3):
    idx = np.flatnonzero(gait.phase)
    return idx[::every]


# ---------------------------------------------------------------------- the drawn leg
@pytest.mark.parametrize("name", sorted(MODELS))
def test_drawn_leg_is_the_result_at_its_samples(name):
    """At a sample time the drawn hip is the body, the drawn foot is the result's foot, on
    the ground, and the drawn leg length is the result's hip-foot distance, within a pixel of
    the default frame (and far closer)."""
    res = RUNS[name]
    anim = GaitAnimation(res)
    px = anim.metres_per_pixel
    gait = anim.gait
    idx = _stance_samples(gait)
    assert idx.size >= 5
    for i in idx:
        t = float(gait.t[i])
        d = gait.drawing(t)
        assert d.stance
        r = math.hypot(gait.x[i] - gait.foot_x[i], gait.y[i])
        assert abs(d.leg_length - r) < 0.1 * px
        assert np.allclose(d.hip, [gait.x[i], gait.y[i]], atol=0.1 * px)
        assert d.foot[1] == 0.0
        assert abs(d.foot[0] - gait.foot_x[i]) < 0.1 * px
        # the leg reaches the foot: a point of the drawn leg (or its link) is at it
        pts = d.outline if d.link is None else np.vstack([d.outline, d.link])
        assert np.min(np.hypot(*(pts - d.foot).T)) < 0.5 * px
        # and nothing of it goes under the ground
        assert np.min(pts[:, 1]) > -0.5 * px


def _under_ground(d) -> float:
    """How far the lowest drawn point of the leg is under the ground (m; <= 0 if none)."""
    parts = [d.outline, d.foot[None, :]]
    parts += [p for p in (d.link, d.pivot, d.tail) if p is not None]
    return -float(np.min(np.vstack([np.atleast_2d(p) for p in parts])[:, 1]))


def _between_samples(gait, every=1):
    """Midpoints of consecutive distinct sample times: where the drawing interpolates."""
    t = np.unique(gait.t)
    return 0.5 * (t[:-1] + t[1:])[::every]


@pytest.mark.parametrize("name", [*sorted(MODELS), "edubot"])
def test_nothing_of_the_leg_is_under_the_ground_in_flight_or_between_samples(name):
    """At every sample and half-way between samples, in stance and in flight, no drawn point
    of the leg is under the ground (the literal EduBot gait lifts off below its touchdown
    height: its flight pose at rest length would reach 10 mm under the ground at 0.22 s)."""
    if name == "edubot":
        cfg = sl.load_config(EXAMPLES / "edubot.toml")
        res = sl.simulate(cfg.model, cfg.initial, 5, dense=True)
    else:
        res = RUNS[name]
    gait = Gait(res)
    times = np.concatenate([gait.t, _between_samples(gait, 1 if name != "6-elastica" else 7)])
    flight = 0
    for t in times:
        d = gait.drawing(float(t))
        flight += not d.stance
        assert _under_ground(d) < 1e-12, (name, t, d.stance)
    assert flight >= 10
    if name == "edubot":
        d = gait.drawing(0.22)
        assert not d.stance and d.hip[1] < gait.model.touchdown_height
        assert d.foot[1] == pytest.approx(0.0, abs=1e-12)  # shortened to the ground
        dx, dy = d.foot - d.hip
        assert math.atan2(dx, -dy) == pytest.approx(gait.phi0, rel=1e-12)  # at its angle


@pytest.mark.parametrize("name", ["1-linear", "5-prbm", "rolling", "6-elastica"])
def test_drawn_leg_between_samples_is_the_engine_state(name):
    """Between the samples of a run the drawing interpolates; the engine run again with
    steps of at most 0.5 ms (other sample times, between the first run's) gives the state
    there.  In flight the hip is also the ballistic flight from the recorded liftoff (or
    the start).  Both within a hundredth of a pixel of the default frame."""
    res = RUNS[name]
    anim = GaitAnimation(res)
    px = anim.metres_per_pixel
    gait = anim.gait
    fine = sl.simulate(
        res.model, res.initial, 3, dense=True, settings=replace(res.settings, max_step=5e-4)
    )
    assert fine.n_strides == res.n_strides
    ft = np.asarray(fine.samples.t)
    new = ~np.isin(ft, gait.t)
    stance = new & np.asarray(fine.samples.phase).astype(bool)
    checked = 0
    for i in np.flatnonzero(stance)[:: 7 if name == "6-elastica" else 2]:
        t = float(ft[i])
        if gait.stance_at(t) is None or t > gait.t[-1]:
            continue
        d = gait.drawing(t)
        sm = fine.samples
        assert d.stance
        assert np.hypot(*(d.hip - [sm.x[i], sm.y[i]])) < 0.01 * px
        assert abs(d.foot[0] - sm.foot_x[i]) < 0.01 * px
        checked += 1
    assert checked >= 10
    # flight: the ballistic flight from the last liftoff (or the start) before t
    g = res.model.gravity
    lo = res.event("liftoff")
    starts = [(float(res.samples.t[0]), res.samples.x[0], res.samples.y[0],
               res.samples.vx[0], res.samples.vy[0])]  # fmt: skip
    starts += list(zip(lo.time, lo.x, lo.y, lo.vx, lo.vy, strict=True))
    checked = 0
    for t in _between_samples(gait):
        if gait.stance_at(t) is not None:
            continue
        t0, x0, y0, vx, vy = max((s for s in starts if s[0] <= t), key=lambda s: s[0])
        if t0 == res.samples.t[0] and res.samples.phase[0]:
            continue  # a run that starts in stance
        dt = t - t0
        d = gait.drawing(float(t))
        assert not d.stance
        assert d.hip == pytest.approx([x0 + vx * dt, y0 + vy * dt - 0.5 * g * dt * dt], abs=1e-9)
        checked += 1
    assert checked >= 10


@pytest.mark.parametrize("name", [*sorted(MODELS), "tripod"])
def test_every_stance_trace_starts_at_its_touchdown(name, tripod_config):
    """The dense samples hold no state at touchdown; the traces start there all the same:
    the first point of each stance series is at the recorded touchdown time, at the
    recorded touchdown state, with the leg at its touchdown length (its rest length at the
    touchdown angle); each flight series ends there."""
    if name == "tripod":
        res = sl.simulate(tripod_config.model, tripod_config.initial, 3, dense=True)
    else:
        res = RUNS[name]
    gait = Gait(res)
    s, ser = res.strides, gait.series()
    assert res.n_strides >= 1
    for k in range(res.n_strides):
        st = gait.stances[k]
        idx = np.flatnonzero(gait.phase & (gait.t >= st.t_touchdown) & (gait.t <= st.t_end))
        i = int(idx[0])
        assert gait.t[i] == s["touchdown_time"][k]
        assert gait.x[i] == pytest.approx(s["touchdown_x"][k], abs=1e-12)
        assert gait.y[i] == pytest.approx(s["touchdown_y"][k], abs=1e-12)
        # the velocity after the touchdown reset: the energy the record holds after it
        m, g = res.model.mass, res.model.gravity
        e = 0.5 * m * (gait.vx[i] ** 2 + gait.vy[i] ** 2) + m * g * gait.y[i]
        e_after = s["energy_after_touchdown"][k]
        assert e == pytest.approx(e_after, rel=1e-9)
        r_td = math.hypot(s["touchdown_x"][k] - s["foot_x"][k], s["touchdown_y"][k])
        assert ser["r"][i] == pytest.approx(r_td, abs=1e-12)
        if gait.kind != "elastica":  # the elastica touches down at its contact's chord
            law = gait.leg.rest_length_at(float(s["touchdown_leg_angle"][k]))
            assert ser["r"][i] == pytest.approx(law, rel=1e-9)
        # the flight before it ends at the touchdown, ballistic, at the same place
        assert not gait.phase[i - 1] and gait.t[i - 1] == gait.t[i]
        assert gait.x[i - 1] == pytest.approx(gait.x[i], abs=1e-9)
        assert gait.y[i - 1] == pytest.approx(gait.y[i], abs=1e-9)
        # and the stance ends at the recorded liftoff
        j = int(idx[-1])
        assert gait.t[j] == s["liftoff_time"][k] and gait.y[j] == s["liftoff_y"][k]


def test_phase_portraits_start_each_stance_at_its_touchdown(tripod_config, tmp_path, monkeypatch):
    """What the portraits draw: each stance's curve starts at the recorded touchdown (leg
    length, height and vertical speed there)."""
    import springleg.plots.phase as phase

    figs = []
    monkeypatch.setattr(phase.plt, "close", figs.append)
    res = sl.simulate(tripod_config.model, tripod_config.initial, 3, dense=True)
    phase.phase_portraits(res, tmp_path / "p.png")
    ax1, ax2 = figs[0].axes
    s = res.strides
    legs = [ln for ln in ax2.lines if ln.get_label().startswith("stance")]
    assert len(legs) == res.n_strides
    for k, ln in enumerate(legs):
        r_td = math.hypot(s["touchdown_x"][k] - s["foot_x"][k], s["touchdown_y"][k])
        assert ln.get_ydata()[0] == pytest.approx(r_td, abs=1e-12)
        assert r_td == pytest.approx(res.model.leg.rest_length_at(s["touchdown_leg_angle"][k]))
        body = ax1.lines[k]
        assert body.get_ydata()[0] == pytest.approx(s["touchdown_y"][k], abs=1e-12)
    phase.plt.close("all")


def test_elastica_shape_runs_from_the_foot_to_the_hip():
    """The elastica's shape, solved at the hip's place, touches the ground at the contact the
    engine's table gives (an independent method: the table interpolates solutions on a grid)
    and ends at the hip."""
    res = RUNS["6-elastica"]
    assert res.n_strides >= 2
    gait = Gait(res)
    for i in _stance_samples(gait):
        loaded, tail, contact = gait.elastica_shape(float(gait.t[i]))
        assert contact[1] == 0.0
        assert abs(contact[0] - gait.foot_x[i]) < 1e-6  # m; the leg is 67.5 mm in radius
        assert np.hypot(*(loaded[-1] - [gait.x[i], gait.y[i]])) < 1e-5
        if tail is not None:  # rolling: the unloaded tail leaves the ground at the contact
            assert np.allclose(tail[0], contact)
            assert np.all(tail[1:, 1] > 0.0)


def test_flight_pose_is_the_touchdown_pose():
    """In flight the leg is drawn at rest length and at the touchdown angle, foot ahead."""
    res = RUNS["1-linear"]
    gait = Gait(res)
    i = int(np.flatnonzero(~gait.phase)[5])
    d = gait.drawing(float(gait.t[i]))
    leg = res.model.leg
    assert not d.stance
    assert d.leg_length == pytest.approx(leg.rest_length_at(-leg.touchdown_angle), rel=1e-12)
    dx, dy = d.foot - d.hip
    assert math.atan2(dx, -dy) == pytest.approx(leg.touchdown_angle, rel=1e-12)


@pytest.mark.parametrize("name", ["1-linear", "2-growing-length", "5-prbm", "rolling"])
def test_leg_force_is_the_body_acceleration_along_the_leg(name):
    """The leg force from the model's laws equals M (a + g) along the leg, a from central
    differences of the dense velocities (the motor's force is across the leg)."""
    gait = Gait(RUNS[name])
    s = gait.series()
    m, g = gait.model.mass, gait.model.gravity
    peak = np.nanmax(s["force"])
    checked = 0
    for st in gait.stances[:2]:
        idx = np.flatnonzero(gait.phase & (gait.t > st.t_touchdown) & (gait.t <= st.t_end))
        for i in idx[1:-1]:
            if gait.leg.has_toe and abs(s["phi"][i]) < 0.02:
                continue  # the rolling leg's kink at its toe
            t0, t1, t2 = gait.t[i - 1 : i + 2]
            h0, h1 = t1 - t0, t2 - t1

            def diff(v, i=i, h0=h0, h1=h1):
                return (h0 * h0 * v[i + 1] - h1 * h1 * v[i - 1] + (h1 * h1 - h0 * h0) * v[i]) / (
                    h0 * h1 * (h0 + h1)
                )

            ax, ay = diff(gait.vx), diff(gait.vy)
            dx, y = gait.x[i] - gait.foot_x[i], gait.y[i]
            axial = m * (ax * dx + (ay + g) * y) / math.hypot(dx, y)
            assert axial == pytest.approx(s["force"][i], abs=0.02 * peak)
            checked += 1
    assert checked >= 10


def test_open_stance_touchdown_agrees_with_the_records():
    """A stance the run ended in has no record: its touchdown is found from the flight
    before it.  On stances that have records, that finding gives the recorded touchdown."""
    for name in ("1-linear", "6-elastica"):
        res = RUNS[name]
        gait = Gait(res)
        s = res.strides
        raw = res.samples
        for k in range(res.n_strides):
            first = int(
                np.flatnonzero(raw.phase.astype(bool) & (raw.t > s["touchdown_time"][k]))[0]
            )
            st = gait._open_stance(first)
            assert st.t_touchdown == pytest.approx(s["touchdown_time"][k], abs=1e-12)
            assert st.foot == pytest.approx(s["foot_x"][k], abs=1e-12)
            assert st.phi_touchdown == pytest.approx(s["touchdown_leg_angle"][k], abs=1e-15)


# ---------------------------------------------------------------------- files
def test_gif_has_duration_times_fps_frames_of_the_stated_size(tmp_path):
    res = RUNS["2-growing-length"]
    anim = GaitAnimation(res, fps=10, duration=1.5, size=SMALL)
    assert anim.n_frames == 15
    path = sl.animate(res, tmp_path / "gait.gif", fps=10, duration=1.5, size=SMALL)
    frames = iio.imread(path, index=None)
    assert frames.shape[:3] == (15, 240, 320)
    with Image.open(path) as im:
        assert im.info["duration"] == 100  # ms: 10 frames a second
        assert im.info["loop"] == 0


@pytest.mark.parametrize(
    "fps, delay_ms, rate", [(60, 20, 50.0), (100, 20, 50.0), (30, 30, 100 / 3)]
)
def test_gif_rate_is_the_rate_it_plays_and_says(fps, delay_ms, rate, tmp_path):
    """A GIF's frame delay is whole hundredths of a second, and under two hundredths is
    played at a tenth of a second: the frames are timed, written and reported at 100 / n
    frames a second, n >= 2; the delay read back is the reported rate's."""
    res = RUNS["1-linear"]
    anim = GaitAnimation(res, fps=fps, duration=0.4, size=SMALL, format="gif")
    assert anim.options.fps == pytest.approx(rate, rel=1e-12)
    assert anim.n_frames == round(0.4 * rate)
    assert np.allclose(np.diff(anim.times), anim.options.speed / rate)
    path = sl.animate(res, tmp_path / "gait.gif", fps=fps, duration=0.4, size=SMALL)
    with Image.open(path) as im:
        assert im.info["duration"] == delay_ms == pytest.approx(1000 / rate)
        assert im.n_frames == anim.n_frames
    # an MP4 keeps the rate asked for; a GIF of a rate it cannot play is refused
    assert GaitAnimation(res, fps=fps, duration=0.4, format="mp4").options.fps == fps
    if fps != 30:
        exact = GaitAnimation(res, fps=fps, duration=0.4, size=SMALL)
        with pytest.raises(sl.SpringlegError, match="a GIF cannot play"):
            exact.write(tmp_path / "exact.gif")
        assert sorted(p.name for p in tmp_path.iterdir()) == ["gait.gif"]


def test_cli_animate_reports_the_gif_rate_written(capsys, tmp_path):
    out = tmp_path / "gait.gif"
    code, stdout, err = _cli(
        capsys, "animate", EXAMPLES / "edubot-tripod.toml", "--out", out, "--strides", 1,
        "--fps", 60, "--duration", 0.02, "--size", "320x240",
    )  # fmt: skip
    assert code == 0, err
    assert "1 frame, 320x240 px" in stdout and "at 50 fps" in stdout and "60 asked" in stdout
    with Image.open(out) as im:
        assert im.info["duration"] == 20 and im.n_frames == 1


def _no_debris(folder):
    return not [p for p in folder.rglob("*") if ".part" in p.name or "probe" in p.name]


def test_a_path_that_cannot_be_written_is_one_error_naming_it(tmp_path, monkeypatch):
    """An output path that is a folder is refused before any work; a write that fails
    part-way (a full disc) is an error naming the file, and leaves no temporary file."""
    res = RUNS["1-linear"]
    (tmp_path / "DIR.gif").mkdir()
    (tmp_path / "DIR.png").mkdir()
    for call in (
        lambda: sl.animate(res, tmp_path / "DIR.gif", size=SMALL),
        lambda: sl.frame_strip(res, tmp_path / "DIR.png", frames=2, size=SMALL),
        lambda: sl.phase_portraits(res, tmp_path / "DIR.png"),
    ):
        with pytest.raises(
            sl.SpringlegError, match=r"cannot write '.*DIR\.(gif|png)': it is a folder"
        ):
            call()
    from PIL import Image as PILImage

    def full(self, fp, *a, **k):
        with open(fp, "wb") as fh:
            fh.write(b"GIF89a")
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(PILImage.Image, "save", full)
    for name, call in (
        ("x.gif", lambda p: sl.animate(res, p, duration=0.1, size=SMALL)),
        ("x.png", lambda p: sl.frame_strip(res, p, frames=2, size=SMALL)),
    ):
        with pytest.raises(sl.SpringlegError, match=rf"cannot write '.*{name}': No space left"):
            call(tmp_path / name)
        assert not (tmp_path / name).exists()
    assert _no_debris(tmp_path)


@pytest.mark.parametrize("kind", ["folder", "proc"])
def test_cli_animate_bad_path_is_one_line_exit_2(kind, capsys, tmp_path):
    if kind == "proc" and not __import__("os").path.isdir("/proc/self"):
        pytest.skip("needs /proc")
    out = tmp_path / "DIR.gif" if kind == "folder" else "/proc/springleg-x.gif"
    if kind == "folder":
        out.mkdir()
    code, stdout, err = _cli(
        capsys, "animate", EXAMPLES / "edubot-tripod.toml", "--out", out, "--size", "320x240"
    )
    assert code == 2 and stdout == ""
    assert err.count("\n") == 1 and "Traceback" not in err and f"cannot write '{out}'" in err
    assert _no_debris(tmp_path)


def test_cli_gait_plots_bad_path_is_one_line_exit_2(capsys, tmp_path):
    out = tmp_path / "plots"
    (out / "return-map.png").mkdir(parents=True)
    code, stdout, err = _cli(
        capsys, "gait-plots", EXAMPLES / "edubot-tripod.toml", "--out", out, "--strides", 2
    )
    assert code == 2 and stdout == ""
    assert err.count("\n") == 1 and "return-map.png': it is a folder" in err
    assert sorted(p.name for p in out.iterdir()) == ["return-map.png"]


def test_cli_gait_plots_warns_before_its_results(tmp_path, monkeypatch):
    """The config's warnings come first, as in the other commands (here a key with no
    effect: a radius set on the straight leg)."""
    import sys

    import springleg.cli as cli

    lines = []

    def record(*a, file=None, **k):
        lines.append(("err" if file is sys.stderr else "out", " ".join(map(str, a))))

    monkeypatch.setattr(cli, "print", record, raising=False)
    argv = ["gait-plots", str(EXAMPLES / "edubot-tripod.toml"), "--out", str(tmp_path / "p"),
            "--strides", "2", "--set", "leg.radius=0.05"]  # fmt: skip
    assert main(argv) == 0
    warnings = [i for i, (f, text) in enumerate(lines) if "warning:" in text]
    results = [i for i, (f, _) in enumerate(lines) if f == "out"]
    assert warnings and results and max(warnings) < min(results)


# imageio-ffmpeg's reader leaves ffmpeg's pipes open when ffmpeg has exited before it stops
# (read_frames closes them only for a running process): not this package's files
@pytest.mark.filterwarnings("ignore::pytest.PytestUnraisableExceptionWarning")
def test_mp4_reads_back_with_its_frames(tmp_path):
    import imageio_ffmpeg

    res = RUNS["5-prbm"]
    path = sl.animate(res, tmp_path / "gait.mp4", fps=12, duration=1.0, size=SMALL)
    n, secs = imageio_ffmpeg.count_frames_and_secs(str(path))
    assert n == 12 and secs == pytest.approx(1.0)
    reader = imageio_ffmpeg.read_frames(str(path))
    meta = next(reader)
    frames = list(reader)
    assert len(frames) == 12
    assert tuple(meta["size"]) == SMALL and len(frames[0]) == 320 * 240 * 3
    assert meta["fps"] == pytest.approx(12.0)


def test_frames_cover_the_run_at_the_stated_speed():
    res = RUNS["1-linear"]
    anim = GaitAnimation(res, fps=20, speed=0.5, size=SMALL)
    span = res.samples.t[-1] - res.samples.t[0]
    assert anim.n_frames == round(span / 0.5 * 20)
    assert np.allclose(np.diff(anim.times), 0.5 / 20)
    assert anim.frame(0).shape == (240, 320, 3)
    anim.close()


def test_frame_strip_is_a_grid_of_half_size_frames(tmp_path):
    path = sl.frame_strip(RUNS["6-elastica"], tmp_path / "new" / "strip.png", frames=5, size=SMALL)
    with Image.open(path) as im:
        assert im.size == (3 * 160, 2 * 120)


# ---------------------------------------------------------------------- a run that falls
def test_a_run_that_falls_is_animated_to_its_end_and_says_so(edubot_config, tmp_path):
    res = sl.simulate(edubot_config.model, edubot_config.initial, 5, dense=True)
    assert not res.outcome.ok
    anim = GaitAnimation(res, size=SMALL)
    assert res.outcome.label in anim.title and res.outcome.message in anim.title
    assert anim.times[-1] <= res.final.t
    sl.animate(res, tmp_path / "falls.gif", size=SMALL)


def test_a_run_that_ends_in_stance_draws_its_last_stance():
    """The elastica leg from the study's start: no flight after its first stance."""
    model = MODELS["6-elastica"]
    res = sl.simulate(model, sl.InitialState(height=0.15, speed=0.5), 3, dense=True)
    gait = Gait(res)
    assert gait.stances and all(st.t_end <= res.final.t + 1e-12 for st in gait.stances)
    d = gait.drawing(float(gait.t[np.flatnonzero(gait.phase)[-1]]))
    assert d.stance and d.foot[1] == 0.0


# ---------------------------------------------------------------------- bad input
@pytest.mark.parametrize(
    "kw, match",
    [
        ({"fps": 0}, "fps must be > 0"),
        ({"fps": 500}, "fps must be at most 100"),
        ({"duration": -1.0}, "duration must be > 0"),
        ({"size": (321, 240)}, "both even"),
        ({"duration": 60.0, "speed": 1.0}, "the run lasted"),
    ],
)
def test_bad_options_are_refused(kw, match, tmp_path):
    with pytest.raises(sl.SpringlegError, match=match):
        sl.animate(RUNS["1-linear"], tmp_path / "x.gif", **kw)


def test_unknown_suffix_and_missing_samples_are_refused(tmp_path, tripod_config):
    with pytest.raises(sl.SpringlegError, match=r"'\.avi'.*give a \.gif or \.mp4"):
        sl.animate(RUNS["1-linear"], tmp_path / "x.avi")
    sparse = sl.simulate(tripod_config.model, tripod_config.initial, 2)
    with pytest.raises(sl.SpringlegError, match="dense=True"):
        sl.animate(sparse, tmp_path / "x.gif")
    with pytest.raises(sl.SpringlegError, match="a frame strip is a .png file"):
        sl.frame_strip(RUNS["1-linear"], tmp_path / "x.jpg")
    assert not list(tmp_path.iterdir())


def test_mp4_without_ffmpeg_says_how_to_get_it(tmp_path, monkeypatch):
    import imageio_ffmpeg

    def missing():
        raise RuntimeError("no ffmpeg")

    monkeypatch.setattr(imageio_ffmpeg, "get_ffmpeg_exe", missing)
    with pytest.raises(sl.SpringlegError, match=r"needs ffmpeg: pip install 'springleg\[video\]'"):
        sl.animate(RUNS["1-linear"], tmp_path / "x.mp4")
    assert not (tmp_path / "x.mp4").exists()


# ---------------------------------------------------------------------- the return map
@pytest.mark.parametrize("name", ["2-growing-length", "human"])
def test_return_map_marks_the_fixed_point_of_the_search(name, tmp_path):
    from springleg.analysis.fixedpoints import find_fixed_point
    from springleg.analysis.returnmap import analysis_settings

    if name == "human":
        cfg = sl.load_config(EXAMPLES / "human.toml")
        model, guess = cfg.model, cfg.initial.apex(cfg.model)
    else:
        model, guess = MODELS[name], (0.14, 0.5)
    tol = 1e-10  # the fixed-point search's residual tolerance (its default)
    fig = return_map_figure(model, tmp_path / "map.png", guess=guess)
    assert fig.path.exists()
    fp = find_fixed_point(model, guess, tol=tol)
    assert fp.converged and fig.fixed_point is not None
    coords = (fp.apex_height, fp.apex_speed)
    assert len(fig.marked) == model.section_dimension
    for j, (x, y) in enumerate(fig.marked):
        assert abs(x - y) <= tol  # on the diagonal
        assert x == pytest.approx(coords[j], abs=tol)
    # the marked point maps to itself: one stride of the engine from it
    start = sl.InitialState(height=fig.marked[0][0], speed=fp.apex_speed)
    res = sl.simulate(model, start, 1, settings=analysis_settings())
    assert res.strides["apex_height"][0] == pytest.approx(fp.apex_height, abs=1e-9)
    assert format_multipliers(fp.multipliers) in fig.annotation
    assert fp.jacobian_method in fig.annotation


# ---------------------------------------------------------------------- the command line
def _cli(capsys, *argv):
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return code, out, err


def test_cli_animate_writes_the_frames_it_says(capsys, tmp_path):
    out = tmp_path / "gait.gif"
    code, stdout, err = _cli(
        capsys,
        "animate",
        EXAMPLES / "edubot-tripod.toml",
        "--out",
        out,
        "--strides",
        2,
        "--fps",
        8,
        "--duration",
        1.5,
        "--size",
        "320x240",
    )
    assert code == 0, err
    assert "12 frames, 320x240 px" in stdout and "stride_limit after 2 strides" in stdout
    assert iio.imread(out, index=None).shape[:3] == (12, 240, 320)


@pytest.mark.parametrize(
    "extra, message",
    [
        (["--out", "x.avi"], "give a .gif or .mp4 file"),
        (["--out", "x.gif", "--fps", "0"], "argument --fps: must be > 0 (frames per second)"),
        (["--out", "x.gif", "--size", "big"], "argument --size: must be WIDTHxHEIGHT"),
        (["--out", "x.gif", "--size", "321x240"], "both even"),
    ],
)
def test_cli_animate_bad_input_is_one_line_exit_2(capsys, tmp_path, monkeypatch, extra, message):
    monkeypatch.chdir(tmp_path)
    code, out, err = _cli(capsys, "animate", EXAMPLES / "edubot-tripod.toml", *extra)
    assert code == 2
    assert message in err and err.count("\n") == 1 and "Traceback" not in err
    assert not list(tmp_path.iterdir())


def test_cli_help_gives_defaults_and_units(capsys):
    with pytest.raises(SystemExit):
        main(["animate", "--help"])
    text = " ".join(capsys.readouterr().out.split())
    for words in (
        "default 25",
        "default 0.25",
        "default 960x480",
        "default: the config's [run] strides, else 3",
        "pixels",
        "seconds of video",
    ):
        assert words in text


def test_cli_gait_plots_writes_both_figures(capsys, tmp_path):
    out = tmp_path / "plots"
    code, stdout, err = _cli(
        capsys, "gait-plots", EXAMPLES / "edubot-tripod.toml", "--out", out, "--strides", 4
    )
    assert code == 0, err
    for name in ("phase-portraits.png", "return-map.png"):
        with Image.open(out / name) as im:
            assert im.size[0] > 600
    assert "periodic gait: apex height" in stdout and "multipliers:" in stdout
