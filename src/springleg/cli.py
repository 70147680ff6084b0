"""Command line.

``springleg simulate CONFIG.toml [--strides N] [--set SECTION.KEY=VALUE] [--json] [--out DIR]``
``springleg fixed-point CONFIG.toml [--json] [--section apex|touchdown]``
``springleg fixed-points CONFIG.toml [--box LO:HI[,LO:HI]] [--mesh N] [--json]``
``springleg continue CONFIG.toml --param NAME --from A --to B [--out DIR] [--json]``
``springleg stability-map CONFIG.toml --x NAME=A:B:N --y NAME=A:B:N --out DIR``
``springleg animate CONFIG.toml --out gait.gif [--strides N] [--fps F] [--duration S]``
``springleg gait-plots CONFIG.toml --out DIR``
``springleg identify STRIDES.csv [...] --config CONFIG.toml --fit NAMES [--out DIR] [--json]``
``springleg anchor CONFIG.toml --out DIR [--seconds T] [--video gif|mp4|none]``
``springleg anchor-compare CONFIG.toml --out DIR [--x NAME=A:B:N] [--y NAME=A:B:N] [--identify]``
``springleg crosscheck CONFIG.toml --out DIR [--strides N] [--no-sweeps]``
``springleg atlas run SPEC.toml --out ATLAS.zarr [--executor serial|processes|dask] [--workers N]
[--scheduler ADDRESS|local] [--chunk NAME=N,...]``
``springleg atlas query ATLAS.zarr [--where COND] [--best [+|-]NAME] [--limit N] [--csv FILE |
--json] [--config-out DIR]``
``springleg atlas pareto ATLAS.zarr --objectives NAME,NAME[,...] [--out DIR] [--json]``
``springleg atlas plot ATLAS.zarr (--x AXIS --y AXIS --var NAME [--fix AXIS=VALUE ...]
[--reduce best|mean] | --parallel [--var NAME]) [--where COND] --out FILE.png``


``springleg part CONFIG.toml --material NAME --out DIR [--safety-factor S] [--torque-limit T]``
``springleg design SPEC.toml --out DIR [--budget N] [--seed S] [--progress]``

Every command that reads a config takes ``--set SECTION.KEY=VALUE`` (repeatable), applied
over the file and checked as its keys are; a key that has no effect is named on stderr (one
line, ``springleg: warning: ...``).  The long commands show their stages with a percentage
and the time left on stderr (:class:`ProgressBars`), when it is a terminal or with
``--progress``.

A thin layer: it parses, calls the library, and maps errors to exit codes (``EPILOG``: 0 a
result, 1 no periodic gait found, 2 bad input with one line on stderr, 130/143 interrupted
by SIGINT/SIGTERM).  A run that falls is a result (exit 0), reported by outcome.  ``--out``
folders are run folders (``springleg.io.runs``): atomic files, resume after an
interruption, ``--force`` to replace a different run.
"""

from __future__ import annotations

import argparse
import contextlib
import json
import math
import os
import sys
import textwrap
from pathlib import Path

from springleg import __version__
from springleg._validate import name as _cut
from springleg._validate import path as _label
from springleg._validate import short
from springleg.errors import SpringlegError
from springleg.limits import (
    MAX_AXIS_POINTS,
    MAX_BRANCH_POINTS,
    MAX_DENSE_STRIDES,
    MAX_GRID_POINTS,
    MAX_LOAD_INDEX,
    MAX_MESH_POINTS,
    MAX_STRIDES,
    MAX_TABLE_POINTS,
)

EPILOG = f"""\
exit codes:
  0    a result (a run that falls is a result, named by its outcome)
  1    no periodic gait found (fixed-point; continue when the branch has no point)
  2    bad input: one line on stderr saying what is wrong and how to fix it
  130  interrupted (Ctrl-C, SIGINT);  143  terminated (SIGTERM)

limits (checked before any work starts):
  strides {MAX_STRIDES:,} a run ({MAX_DENSE_STRIDES:,} with --out, which keeps dense samples)
  grid axis points {MAX_AXIS_POINTS:,}, map points {MAX_GRID_POINTS:,}
  mesh points {MAX_MESH_POINTS:,} (--mesh, or --mesh squared for a 2-D box)
  branch points {MAX_BRANCH_POINTS:,} (--max-points); prbm --table curvatures {MAX_TABLE_POINTS:,}
  elastica load index {MAX_LOAD_INDEX:g}
"""


class _Parser(argparse.ArgumentParser):
    def error(self, message: str):  # one line, exit code 2
        # argparse quotes the arguments it refuses: cut each to a readable length
        raise _UsageError(" ".join(_cut(word) for word in message.split()))


class _UsageError(Exception):
    pass


def _whole(maximum: int | None = None):
    """An argparse type: a whole number >= 1, and <= ``maximum`` if given."""

    def parse(text: str) -> int:
        try:
            n = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"must be a whole number, got {short(text)}") from None
        if n < 1:
            raise argparse.ArgumentTypeError(f"must be >= 1, got {n}")
        if maximum is not None and n > maximum:
            raise argparse.ArgumentTypeError(f"must be <= {maximum:,} (the limit), got {n}")
        return n

    return parse


_positive_int = _whole()


def _out_dir(text: str) -> Path:
    if not text.strip():  # Path("") is the current folder: never write there by accident
        raise argparse.ArgumentTypeError("is empty: give a folder name")
    return Path(text)


_FORCE_HELP = "replace a folder that holds a different run (its files are removed first)"
_EXIT_CODES = (
    "Exit codes: 0 result, 1 no gait found, 2 bad input, 130 interrupted by SIGINT, 143 by SIGTERM."
)
_RUN_EPILOG = (
    "Files are written atomically.  Interrupted (Ctrl-C, SIGTERM, kill -9), the same command "
    "resumes from the completed %s recorded in --out; a finished run is not redone.  A "
    "folder of a different run is refused; --force replaces it whole.  " + _EXIT_CODES
)
_OUT_EPILOG = (
    "Files in --out are written atomically; the same command rewrites the same files, a "
    "folder of a different run is refused and --force replaces it whole.  " + _EXIT_CODES
)


class ProgressBars:
    """Long work's ``progress(stage, done, total)`` calls (``springleg._progress``) as bars on
    stderr: one line per stage with its bar, percentage, count and the time left.

    A stage starts at the first call that names it (the stage before it is then complete);
    ``total`` 0 is a stage of unknown length (a pulsing bar, no percentage).  Use it as a
    context manager around the work; it draws nothing unless ``enabled``.  Where the console
    is not a terminal (a log), each tenth of a stage is one plain line instead of a live bar.

    Parameters
    ----------
    enabled : bool, optional
        Draw the bars (default: when stderr is a terminal).
    console : rich.console.Console, optional
        Where to draw (default: stderr).
    get_time : callable, optional
        The clock the rates and the time left are measured with, in s (default
        ``time.monotonic``); a test gives its own.

    Examples
    --------
    >>> with ProgressBars(enabled=False) as bars:
    ...     bars("mesh search", 0, 40)
    ...     bars("mesh search", 40, 40)
    """

    def __init__(self, *, enabled: bool | None = None, console=None, get_time=None) -> None:
        import time

        from rich.console import Console
        from rich.progress import (
            BarColumn,
            MofNCompleteColumn,
            Progress,
            TaskProgressColumn,
            TextColumn,
            TimeRemainingColumn,
        )

        self.console = Console(stderr=True) if console is None else console
        self.enabled = self.console.is_terminal if enabled is None else bool(enabled)
        self._bars = Progress(
            TextColumn("{task.description}"),
            BarColumn(bar_width=24),
            TaskProgressColumn(),
            MofNCompleteColumn(),
            TimeRemainingColumn(),
            TextColumn("left"),
            console=self.console,
            transient=True,
            get_time=time.monotonic if get_time is None else get_time,
        )
        self._tasks: dict[str, int] = {}
        self._stage: str | None = None
        self._logged: dict[str, int] = {}  # the tenths of each stage written to a log

    def __call__(self, stage: str, done: int, total: int) -> None:
        if not self.enabled:
            return
        task = self._tasks.get(stage)
        if task is None:
            if self._stage is not None:  # the stage before is over
                before = self._tasks[self._stage]
                end = self._bars.tasks[before].total or 1
                self._bars.update(before, total=end, completed=end)
            task = self._tasks[stage] = self._bars.add_task(stage, total=total or None)
        self._bars.update(task, completed=done, total=total or None)
        self._stage = stage
        if not self.console.is_terminal:
            self._log(stage)

    def _log(self, stage: str) -> None:
        task = self._bars.tasks[self._tasks[stage]]
        tenth = int(10 * task.percentage / 100) if task.total else 0
        if self._logged.get(stage, -1) >= tenth:
            return
        self._logged[stage] = tenth
        self.console.print(self.line(stage), highlight=False, soft_wrap=True)

    def line(self, stage: str) -> str:
        """One plain line for ``stage``: its percentage, count and time left."""
        task = self._bars.tasks[self._tasks[stage]]
        if not task.total:
            return f"{stage}: started"
        left = task.time_remaining
        eta = "" if left is None else f", {_clock(left)} left"
        return f"{stage}: {task.percentage:.0f}% ({task.completed:.0f}/{task.total:.0f}){eta}"

    def say(self, message: str) -> None:
        """A stage of unknown length named ``message`` (the string progress of old callers)."""
        self(message, 0, 0)

    def text(self) -> str:
        """The bars as plain text, as drawn now (for logs and tests)."""
        import io

        from rich.console import Console

        out = Console(file=io.StringIO(), width=100, color_system=None, force_terminal=False)
        out.print(self._bars.make_tasks_table(self._bars.tasks))
        return out.file.getvalue()

    def __enter__(self) -> ProgressBars:
        if self._live:
            self._bars.start()
        return self

    def __exit__(self, *exc) -> None:
        if self._live:
            self._bars.stop()

    @property
    def _live(self) -> bool:
        """Live bars on a terminal; a log gets the plain lines only."""
        return self.enabled and self.console.is_terminal


def _clock(seconds: float) -> str:
    """Seconds as H:MM:SS (rich's TimeRemainingColumn's form)."""
    m, sec = divmod(int(math.ceil(seconds)), 60)
    return f"{m // 60}:{m % 60:02d}:{sec:02d}"


def _bars(args) -> ProgressBars:
    """The progress bars of a command: asked for by --progress, else on a terminal, never
    in --json mode.  The work starts: the config's warnings are shown first."""
    _flush_warnings()
    if getattr(args, "progress", False):
        return ProgressBars(enabled=True)
    return ProgressBars(enabled=None if not getattr(args, "json", False) else False)


# the commands that run a number of strides: each one's --strides default when the config
# gives no [run] strides (simulate's is the config's own default), and the most it runs
# (animate and gait-plots keep dense samples)
STRIDE_DEFAULTS = {"simulate": 50, "animate": 3, "gait-plots": 20, "crosscheck": 3}
STRIDE_MAXIMA = {"animate": MAX_DENSE_STRIDES, "gait-plots": MAX_DENSE_STRIDES, "crosscheck": 1000}
_NO_STRIDES = (
    "%s runs no number of strides ("
    + ", ".join(list(STRIDE_DEFAULTS)[:-1])
    + f" and {list(STRIDE_DEFAULTS)[-1]} do)"
)


def _load(args):
    """The command's config with its --set overrides; each key that has no effect named on
    stderr (a warning, not an error).

    ``[run] strides`` is the default of --strides where a command has it (``args.strides``
    is set to the strides to run), and has no effect where --strides is given or the command
    runs no number of strides."""
    from springleg.io.config import load_config

    cfg = load_config(args.config, overrides=args.overrides)
    _WARNINGS.extend(cfg.warnings)
    default = STRIDE_DEFAULTS.get(args.command)
    if default is None:
        reason = _NO_STRIDES % args.command
    elif args.strides is not None:
        reason = f"--strides {args.strides} is given"
    else:
        reason = None
        given = ("run", "strides") in cfg.given
        args.strides = cfg.strides if given else default
        most = STRIDE_MAXIMA.get(args.command, MAX_STRIDES)
        if args.strides > most:
            raise SpringlegError(
                f"{_label(cfg.source)}: [run] strides = {args.strides:,} is more than "
                f"{args.command} runs (at most {most:,}): give --strides"
            )
    note = cfg.unread("run", "strides", reason) if reason else None
    if note:
        _WARNINGS.append(note)
    return cfg


# The config's warnings wait until the command's input is checked: shown when its work
# starts (or it ends), dropped when bad input stops it, whose message is then the one line.
_WARNINGS: list[str] = []


def _flush_warnings() -> None:
    for note in _WARNINGS:
        _say(f"warning: {note}")
    _WARNINGS.clear()


def _run_keys(args, keys: tuple[str, ...]) -> tuple[str, ...]:
    """The arguments that name a run: ``keys``, and the --set overrides when there are any
    (a run without them keeps the name it had before --set existed)."""
    return (*keys, "overrides") if args.overrides else keys


_SET_HELP = (
    "replace or add one key of the config before it is checked, VALUE a TOML value "
    "(--set leg.radius=0.08 --set model.damping_mode=velocity); repeatable (default: none)"
)
_PROGRESS_HELP = (
    "show the stages with a percentage and the time left on stderr even when it is not a "
    "terminal (default: only on a terminal%s)"
)
_PROGRESS_HELP_JSON = _PROGRESS_HELP % ", and never with --json"
_PROGRESS_HELP_TEXT = _PROGRESS_HELP % ""
_JSON_HELP = "print one JSON object on stdout instead of text (default: text)"


def _config_args(parser: argparse.ArgumentParser, what: str = "TOML config file") -> None:
    """The config argument and the --set overrides of it, for every command that reads one."""
    parser.add_argument("config", help=what)
    parser.add_argument(
        "--set",
        dest="overrides",
        action="append",
        default=[],
        metavar="SECTION.KEY=VALUE",
        help=_SET_HELP,
    )


def _parameter_list() -> str:
    """The parameter names a map axis or a branch takes, from the analyses' own table."""
    from springleg.analysis.parameters import LEVEL_FIELDS, PARAMETERS

    rows = [(name, unit) for name, unit in PARAMETERS.items() if name not in LEVEL_FIELDS]
    rows.insert(1, ("touchdown_angle_deg", "deg"))
    lines = [
        f"  {name:<22}{unit}" + (" (dimensionless)" if unit == "1" else "") for name, unit in rows
    ]
    lines += [
        f"  {name:<22}{unit}, the conservative model's energy level"
        if name == "energy"
        else f"  {name:<22}{unit}, apex speed at height l0 on that level"
        for name, unit in LEVEL_FIELDS.items()
    ]
    return "parameters (name, unit; a leg parameter must be one of the config's leg laws):\n" + (
        "\n".join(lines)
    )


def build_parser() -> argparse.ArgumentParser:
    p = _Parser(
        prog="springleg",
        description="Spring-mass models of running robot legs.",
        epilog=EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("--version", action="version", version=f"springleg {__version__}")
    sub = p.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    s = sub.add_parser(
        "simulate", help="run strides from a config's initial state", epilog=_OUT_EPILOG
    )
    _config_args(s)
    s.add_argument(
        "--strides",
        type=_whole(MAX_STRIDES),
        default=None,
        help=f"strides to run, at most {MAX_STRIDES:,} ({MAX_DENSE_STRIDES:,} with --out) "
        "(default: the config's [run] strides, else 50)",
    )
    s.add_argument("--json", action="store_true", help=_JSON_HELP)
    s.add_argument(
        "--out",
        type=_out_dir,
        default=None,
        help="folder for strides.csv, trajectory.csv and figure4.png (default: none, no files)",
    )
    s.add_argument("--force", action="store_true", help=_FORCE_HELP)
    s.add_argument("--progress", action="store_true", help=_PROGRESS_HELP_JSON)

    f = sub.add_parser("fixed-point", help="the periodic gait nearest the config's initial state")
    _config_args(f)
    f.add_argument("--json", action="store_true", help=_JSON_HELP)
    f.add_argument(
        "--section",
        choices=("apex", "touchdown"),
        default="apex",
        help="Poincare section of the return map (default: apex)",
    )
    f.add_argument(
        "--jacobian",
        choices=("exact", "fd"),
        default="exact",
        help="multipliers from saltation matrices (exact) or finite differences (fd) "
        "(default: exact)",
    )

    fs = sub.add_parser("fixed-points", help="every periodic gait in a box (mesh search)")
    _config_args(fs)
    fs.add_argument(
        "--box",
        default=None,
        help="apex heights LO:HI in m (conservative, at the config's energy) or "
        "LO:HI,LO:HI for (height in m, speed in m/s) (default: the physical range)",
    )
    fs.add_argument(
        "--mesh",
        type=_whole(MAX_MESH_POINTS),
        default=40,
        help=f"points per coordinate of the box, >= 3, at most {MAX_MESH_POINTS:,} points in "
        "all (default: 40)",
    )
    fs.add_argument("--json", action="store_true", help=_JSON_HELP)
    fs.add_argument("--progress", action="store_true", help=_PROGRESS_HELP_JSON)

    c = sub.add_parser(
        "continue",
        help="follow a branch of periodic gaits along a parameter",
        epilog=_parameter_list() + "\n\n" + textwrap.fill(_RUN_EPILOG % "branch points", 79),
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    _config_args(c)
    c.add_argument(
        "--param",
        required=True,
        help="the parameter to follow (names and units: the list below)",
    )
    c.add_argument(
        "--from",
        dest="start",
        type=float,
        required=True,
        help="where the branch starts, in the parameter's unit",
    )
    c.add_argument(
        "--to",
        dest="stop",
        type=float,
        required=True,
        help="where it ends, in the parameter's unit",
    )
    c.add_argument(
        "--max-points",
        type=_whole(MAX_BRANCH_POINTS),
        default=300,
        help=f"most points of the branch, at most {MAX_BRANCH_POINTS:,} (default: 300)",
    )
    c.add_argument(
        "--out",
        type=_out_dir,
        default=None,
        help="folder for branch.csv and branch.png (default: none, no files)",
    )
    c.add_argument("--force", action="store_true", help=_FORCE_HELP)
    c.add_argument("--json", action="store_true", help=_JSON_HELP)
    c.add_argument("--progress", action="store_true", help=_PROGRESS_HELP_JSON)

    m = sub.add_parser(
        "stability-map",
        help="fixed points and their class over a 2-D grid",
        epilog=_parameter_list() + "\n\n" + textwrap.fill(_RUN_EPILOG % "rows of the map", 79),
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    _config_args(m)
    m.add_argument(
        "--x",
        required=True,
        help="the first axis, NAME=START:STOP:NUM, START and STOP in the parameter's unit "
        f"(names and units: the list below), NUM at most {MAX_AXIS_POINTS:,}",
    )
    m.add_argument(
        "--y",
        required=True,
        help="the second axis, NAME=START:STOP:NUM in the parameter's unit, at most "
        f"{MAX_GRID_POINTS:,} grid points in all",
    )
    m.add_argument("--out", type=_out_dir, required=True, help="folder for map.nc and map.png")
    m.add_argument("--force", action="store_true", help=_FORCE_HELP)
    m.add_argument(
        "--mesh",
        type=_whole(MAX_MESH_POINTS),
        default=24,
        help="apex heights in each conservative mesh search, >= 3 (default: 24)",
    )
    m.add_argument(
        "--jacobian",
        choices=("fd", "exact"),
        default="fd",
        help="multipliers by finite differences (fd, fast) or saltation matrices (exact) "
        "(default: fd)",
    )
    m.add_argument(
        "--executor",
        choices=("threads", "processes", "serial", "dask"),
        default="threads",
        help="where the rows run (default: threads)",
    )
    m.add_argument(
        "--workers",
        type=_positive_int,
        default=None,
        help="threads or processes (default: all cores)",
    )
    m.add_argument("--progress", action="store_true", help=_PROGRESS_HELP_TEXT)

    e = sub.add_parser("elastica", help="large deflection of a (curved) cantilever, unit length")
    e.add_argument(
        "--curvature",
        type=float,
        required=True,
        help="K0 = length / initial radius (dimensionless, 0 to 2 pi)",
    )
    e.add_argument(
        "--load-index",
        type=float,
        required=True,
        help="P = F L^2 / (E I) (dimensionless), end force perpendicular to the clamp "
        f"direction; |P| at most {MAX_LOAD_INDEX:g}",
    )
    e.add_argument("--json", action="store_true", help=_JSON_HELP)

    r = sub.add_parser("prbm", help="pseudo-rigid-body parameters fitted to the elastica")
    g = r.add_mutually_exclusive_group(required=True)
    g.add_argument(
        "--curvature",
        type=float,
        default=None,
        help="K0 = length / initial radius (dimensionless) (default: none, give it or --table)",
    )
    g.add_argument(
        "--table",
        default=None,
        help="START:STOP:NUM curvatures (dimensionless): a table (CSV on stdout), NUM at most "
        f"{MAX_TABLE_POINTS:,} (default: none, give it or --curvature)",
    )
    r.add_argument(
        "--tolerance",
        type=float,
        default=0.005,
        help="relative tip error allowed over the validity range (dimensionless) (default: 0.005)",
    )
    r.add_argument(
        "--direction",
        type=int,
        choices=(1, -1),
        default=1,
        help="sign of the end force, 1 towards the side the beam curves to (default: 1)",
    )
    r.add_argument("--json", action="store_true", help=_JSON_HELP)

    ls = sub.add_parser(
        "leg-stiffness",
        help="PRBM C-leg stiffness: slider (Fig. 8) and stance",
        epilog=_OUT_EPILOG,
    )
    _config_args(ls, "a config whose [leg] has stiffness_law = 'prbm'")
    ls.add_argument(
        "--out",
        type=_out_dir,
        required=True,
        help="folder for slider.csv, stance.csv, elastica-stance.csv and leg-stiffness.png",
    )
    ls.add_argument("--force", action="store_true", help=_FORCE_HELP)
    ls.add_argument(
        "--measured",
        type=Path,
        default=None,
        help="CSV with columns slider (positions 0-10) and k (N/m) to fit E I to "
        "(default: none, no fit)",
    )
    ls.add_argument(
        "--angle-deg",
        type=float,
        default=0.0,
        help="leg angle of the slider curve, deg from the vertical (default: 0)",
    )
    ls.add_argument(
        "--slider-from",
        type=float,
        default=None,
        help="point of deflection d at slider position 0, m (default: the first valid d)",
    )
    ls.add_argument(
        "--slider-to",
        type=float,
        default=None,
        help="d at slider position 10, m (default: the last valid d, short of the contact arc)",
    )
    ls.add_argument("--progress", action="store_true", help=_PROGRESS_HELP_TEXT)

    cc = sub.add_parser(
        "crosscheck",
        help="MuJoCo against springleg: a one-leg SLIP's strides, or a PRBM leg's statics",
        description="A spring leg (constant laws): the one-leg MuJoCo SLIP against the "
        "template, stride by stride from the template's apexes, and the difference's "
        "convergence as foot mass, contact time constant and time step go to their limits "
        "(strides.csv, convergence.csv, convergence.png, summary.json).  A PRBM leg "
        "(stiffness_law = 'prbm'): the leg as MuJoCo capsules on a torsion spring, loaded "
        "along its chord, against springleg's PRBM law and `leg-stiffness` (statics.csv, "
        "slider.csv, statics.png, summary.json).  Needs the anchor extra (mujoco).",
        epilog=_OUT_EPILOG,
    )
    _config_args(cc)
    cc.add_argument("--out", type=_out_dir, required=True, help="folder for the results")
    cc.add_argument("--force", action="store_true", help=_FORCE_HELP)
    cc.add_argument(
        "--strides",
        type=_whole(1000),
        default=None,
        help="strides compared, at most 1,000 (default: the config's [run] strides, else 3)",
    )
    cc.add_argument(
        "--foot-mass-ratio",
        type=_positive_number("m_f / M, dimensionless"),
        default=0.001,
        help="foot mass over body mass m_f / M, dimensionless, at most 0.5 (default 0.001)",
    )
    cc.add_argument(
        "--timestep",
        type=_positive_number("s"),
        default=2e-5,
        help="MuJoCo's time step (s), at most half of --contact-timeconst (default 2e-05)",
    )
    cc.add_argument(
        "--contact-timeconst",
        type=_positive_number("s"),
        default=2e-4,
        help="the contact's solref time constant (s); MuJoCo's own default is 0.02 "
        "(default 0.0002)",
    )
    cc.add_argument(
        "--foot",
        choices=("pin", "contact"),
        default="pin",
        help="pin: the foot held where it lands (the template's); contact: frictional "
        "contact only (default pin)",
    )
    cc.add_argument(
        "--no-sweeps",
        action="store_true",
        help="compare at the given settings only, without the convergence sweeps",
    )

    q = sub.add_parser(
        "reproduce",
        help="the study's leg comparison on periodic gaits: a report",
        epilog=_RUN_EPILOG % "steps of the study",
    )
    q.add_argument(
        "--quick",
        action="store_true",
        help="coarser grids: about a minute of processor time with the anchor section "
        "(longer in wall time on a busy machine)",
    )
    q.add_argument(
        "--no-anchor",
        action="store_true",
        help="leave out the section on the MuJoCo anchor (legs 1-5 on the hexapod; computed "
        "by default where MuJoCo is installed: pip install 'springleg[anchor]')",
    )
    q.add_argument(
        "--no-animations",
        action="store_true",
        help="leave out the animation and the strip of frames of each leg's gait "
        "(default: in media/, embedded in the report)",
    )
    q.add_argument(
        "--out",
        type=_out_dir,
        default=Path("out/reproduce"),
        help="folder for the report and its files (default: out/reproduce)",
    )
    q.add_argument("--force", action="store_true", help=_FORCE_HELP)
    q.add_argument("--progress", action="store_true", help=_PROGRESS_HELP_TEXT)
    _add_gait_commands(sub)
    _add_identify_command(sub)
    _add_atlas_commands(sub)

    _add_part_command(sub)
    _add_design_command(sub)
    return p


def _positive_number(unit: str):
    """An argparse type: a finite number > 0 (``unit`` names it in the message)."""

    unit_ = f" ({unit})" if unit else ""

    def parse(text: str) -> float:
        try:
            x = float(text)
        except ValueError:
            x = math.nan
        if not math.isfinite(x):
            raise argparse.ArgumentTypeError(
                f"must be a finite number > 0{unit_}, got {short(text)}"
            )
        if x <= 0:
            raise argparse.ArgumentTypeError(f"must be > 0{unit_}, got {short(text)}")
        return x

    return parse


def _frame_size(text: str) -> tuple[int, int]:
    try:
        w, h = (int(a) for a in text.lower().split("x"))
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"must be WIDTHxHEIGHT in pixels, e.g. 960x480, got {short(text)}"
        ) from None
    return w, h


def _add_gait_commands(sub) -> None:
    """``animate`` and ``gait-plots``: a gait you can see (springleg.plots.animation, .phase)."""
    a = sub.add_parser(
        "animate",
        help="an animation of a run: the body, the leg as it is, leg force and angle",
        epilog="The run is animated up to where it ended; a run that falls says so in the "
        "title.  Frames: duration x fps.  " + _EXIT_CODES,
    )
    _config_args(a)
    a.add_argument(
        "--out", type=Path, required=True, help="the animation: a .gif, or .mp4 (needs ffmpeg)"
    )
    a.add_argument(
        "--strides",
        type=_whole(MAX_DENSE_STRIDES),
        default=None,
        help=f"strides to run and animate, at most {MAX_DENSE_STRIDES:,} "
        "(default: the config's [run] strides, else 3)",
    )
    a.add_argument(
        "--fps",
        type=_positive_number("frames per second"),
        default=25.0,
        help="frames per second of video (default 25, at most 100; a GIF plays 100/n: at "
        "most 50, the rate written is printed)",
    )
    a.add_argument(
        "--speed",
        type=_positive_number("s of gait per s of video"),
        default=None,
        help="seconds of the gait per second of video (default 0.25: 4x slower than life)",
    )
    a.add_argument(
        "--duration",
        type=_positive_number("s"),
        default=None,
        help="seconds of video (default: the whole run at --speed; alone, the whole run "
        "fitted into it)",
    )
    a.add_argument(
        "--size",
        type=_frame_size,
        default=(960, 480),
        help="frame size WIDTHxHEIGHT in pixels, both even (default 960x480)",
    )
    an = sub.add_parser(
        "anchor",
        help="the hexapod anchor in MuJoCo: body, six legs, Buehler clocks (needs mujoco)",
        description="Run the sagittal-plane hexapod built from CONFIG's template (its [model] "
        "and [leg] tables, and an optional [anchor] table of body, clock, servo and contact "
        "readings: docs/anchor.md) and write trajectory.csv (t s, x y m, pitch rad, vx vy "
        "m/s, pitch_rate rad/s), legs.csv (per leg: hip angle and target rad, torque N m, "
        "ground force N, deflection), strides.csv (the columns of simulate; a stride runs "
        "from one maximum of the body's height to the next), summary.json (the steady gait, "
        "the real-time factor), model.xml (the MJCF), figure4.png (the anchor beside the "
        "template) and a video.",
        epilog=_OUT_EPILOG,
    )
    _config_args(an, "TOML config file (clock-driven model; [anchor] keys also by --set)")
    an.add_argument("--out", type=_out_dir, required=True, help="folder for the files")
    an.add_argument(
        "--seconds",
        type=_positive_number("s"),
        default=None,
        help="seconds of motion to simulate, at most 600 (default: [anchor] seconds, or 5)",
    )
    an.add_argument(
        "--video",
        choices=("gif", "mp4", "none"),
        default="gif",
        help="the video's format: anchor.gif, anchor.mp4 (needs ffmpeg) or none (default gif)",
    )
    an.add_argument("--json", action="store_true", help=_JSON_HELP)
    an.add_argument("--force", action="store_true", help=_FORCE_HELP)
    ac = sub.add_parser(
        "anchor-compare",
        help="the template against the anchor over a grid of clock readings (needs mujoco)",
        description="At each point of the grid (two axes in stability-map syntax, applied to "
        "anchor and template alike) run the anchor to its steady gait (speed m/s, apex m, "
        "stride time s, duty factor; springleg.anchor.study.measure_gait: strides that repeat, "
        "any period up to 4) and its stability from four perturbed runs checked to return "
        "(fitted multipliers and measured decay per stride; walking and unstable points "
        "flagged); find the template's periodic gait and exact multipliers under the "
        "config's readings and, with --identify, under the readings identified from the "
        "anchor (k, b fitted to its strides from nine starts away from its gait; then the "
        "touchdown angle too) and search where that template runs as the robot does (speed "
        "near 0.5 m/s, apex up to 10 %% above the leg).  Writes compare.csv, compare.md, "
        "compare.png, summary.json and, with --identify, identification.json, "
        "identification.csv and regime.csv.  A point where a source does not run carries a "
        "named outcome (fell, tipped, irregular, no_gait_found, ...).",
        epilog=_OUT_EPILOG,
    )
    _config_args(ac, "TOML config file (clock-driven model; [anchor] keys also by --set)")
    ac.add_argument("--out", type=_out_dir, required=True, help="folder for the files")
    ac.add_argument(
        "--x",
        default="sweep_rate=3:6:4",
        metavar="NAME=A:B:N",
        help="the first axis (default sweep_rate=3:6:4, rad/s)",
    )
    ac.add_argument(
        "--y",
        default="touchdown_angle_deg=15:25:4",
        metavar="NAME=A:B:N",
        help="the second axis (default touchdown_angle_deg=15:25:4, degrees)",
    )
    ac.add_argument(
        "--identify",
        action="store_true",
        help="identify k and b from the anchor first and compare the template under them too "
        "(about 30 s more; default: the config's readings only)",
    )
    ac.add_argument(
        "--seconds",
        type=_positive_number("s"),
        default=None,
        help="seconds of motion to each point's steady gait, at least 8 (shorter is raised "
        "to 8: the steady window of 16 strides must be past the start's transient), at most "
        "600 (default: [anchor] seconds, or 5, so 8)",
    )
    ac.add_argument("--json", action="store_true", help=_JSON_HELP)
    ac.add_argument("--progress", action="store_true", help=_PROGRESS_HELP_JSON)
    ac.add_argument("--force", action="store_true", help=_FORCE_HELP)
    g = sub.add_parser(
        "gait-plots",
        help="phase portraits and the apex return map with its fixed point",
        epilog="Writes phase-portraits.png and return-map.png into --out (made if absent).  "
        + _EXIT_CODES,
    )
    _config_args(g)
    g.add_argument("--out", type=_out_dir, required=True, help="folder for the two figures")
    g.add_argument(
        "--strides",
        type=_whole(MAX_DENSE_STRIDES),
        default=None,
        help=f"strides of the run drawn in the portraits and on the map, at most "
        f"{MAX_DENSE_STRIDES:,} (default: the config's [run] strides, else 20)",
    )


def _add_identify_command(sub) -> None:
    """``identify``: template parameters fitted to strides (springleg.analysis.identify)."""
    d = sub.add_parser(
        "identify",
        help="fit template parameters to observed strides (apex-to-apex map, least squares)",
        description="Fit the named parameters of the config's template to the strides of one "
        "or more strides.csv files (one run each, the columns 'springleg simulate --out' "
        "writes): the template predicts each stride's next apex from the observed one.  "
        "Prints each estimate with its standard error and whether the data pin it down, and "
        "the multipliers of the observed motion beside the template's.",
        epilog="Writes fit.json, estimates.csv and apex-map.png into --out.  " + _OUT_EPILOG,
    )
    d.add_argument("strides", nargs="+", type=Path, help="strides.csv file(s), one run each")
    d.add_argument(
        "--config",
        required=True,
        help="TOML config of the template: its values start the fit, the rest stay fixed",
    )
    d.add_argument(
        "--set",
        dest="overrides",
        action="append",
        default=[],
        metavar="SECTION.KEY=VALUE",
        help=_SET_HELP,
    )
    d.add_argument(
        "--fit",
        required=True,
        help="comma-separated parameters, e.g. stiffness,damping,touchdown_angle_deg,sweep_rate "
        "(units: N/m, N s/m, deg, rad/s; also rest_length, radius (m), stiffness_decay, "
        "roll_speed (m/s), mass (kg), youngs_modulus (Pa), deflection_point (m))",
    )
    d.add_argument(
        "--terms",
        default="apex",
        help="residual terms: apex, optionally with stride_time, stance_time (s), touchdown_vy, "
        "liftoff_vx, liftoff_vy (m/s), comma-separated (default: apex)",
    )
    d.add_argument(
        "--scale",
        action="append",
        default=[],
        metavar="NAME=VALUE",
        help="residual scale of a term: apex_height (m), apex_speed (m/s), stride_time, "
        "stance_time (s), touchdown_vy, liftoff_vx, liftoff_vy (m/s); default 0.001 each; "
        "repeat for several",
    )
    d.add_argument(
        "--bounds",
        action="append",
        default=[],
        metavar="NAME=LO:HI",
        help="search bounds of a parameter in its unit (default: a factor 20 on stiffness, 3 on "
        "lengths, damping 0 to 20x the start, touchdown angle 1 to 80 deg); repeat for several",
    )
    d.add_argument("--starts", type=_whole(100), default=4, help="starts of the search (default 4)")
    d.add_argument("--seed", type=int, default=0, help="seed of the starts (default 0)")
    d.add_argument(
        "--map-order",
        type=int,
        choices=(1, 2),
        default=1,
        help="degree of the map fitted to the observed apexes for their multipliers: 1 linear "
        "(strides near the gait), 2 quadratic (a transient); default 1",
    )
    d.add_argument(
        "--out",
        type=_out_dir,
        default=None,
        help="folder for fit.json, estimates.csv and apex-map.png (default: none, no files)",
    )
    d.add_argument("--force", action="store_true", help=_FORCE_HELP)
    d.add_argument("--json", action="store_true", help=_JSON_HELP)


def _pairs(options: list[str], what: str, parse) -> dict:
    """``NAME=VALUE`` options as a dict (one-line error for a malformed one)."""
    out = {}
    for text in options:
        name, sep, value = text.partition("=")
        if not sep or not name.strip():
            raise SpringlegError(f"--{what} {short(text)} must read NAME=VALUE")
        if name.strip() in out:
            raise SpringlegError(
                f"--{what} {short(name.strip())} is given twice: give each name once"
            )
        try:
            out[name.strip()] = parse(value)
        except ValueError:
            raise SpringlegError(f"--{what} {short(text)}: {short(value)} is not valid") from None
    return out


def _bounds_value(text: str) -> tuple[float, float]:
    lo, sep, hi = text.partition(":")
    if not sep:
        raise ValueError(text)
    return float(lo), float(hi)


def _identify(args) -> int:
    from springleg.analysis.identify import fit_template, observed_multipliers, parameter_value
    from springleg.io.strides import read_strides_csv

    if args.out is not None:
        from springleg.io.runs import check_out

        check_out(args.out)
    cfg = _load(args)
    observed = read_strides_csv(*args.strides)
    names = [n.strip() for n in args.fit.split(",") if n.strip()]
    terms = [t.strip() for t in args.terms.split(",") if t.strip()]
    scales = _pairs(args.scale, "scale", float)
    bounds = _pairs(args.bounds, "bounds", _bounds_value)
    start = {n: parameter_value(cfg.model, n) for n in names}
    call = {
        "terms": terms,
        "scales": scales,
        "bounds": bounds,
        "starts": args.starts,
        "seed": args.seed,
        "settings": cfg.analysis_settings(),
    }
    args.fit_names, args.term_names = names, terms
    args.scale_items = sorted([k, v] for k, v in scales.items())
    args.bound_items = sorted([k, *v] for k, v in bounds.items())
    keys = ("fit_names", "term_names", "scale_items", "bound_items", "starts", "seed", "map_order")
    keys = _run_keys(args, keys)
    inputs = {"config": args.config, **{f"strides-{i}": p for i, p in enumerate(args.strides)}}
    if args.out is not None:
        _check_run(args, "identify", keys, inputs)
    fit = fit_template(cfg.model, observed, names, **call)
    _flush_warnings()  # the input was good (bad input stops the fit, whose line is then alone)
    try:
        seen = observed_multipliers(observed, order=args.map_order)
    except SpringlegError:
        seen = None  # too few or identical apex states: no estimate of the observed map
    doc = fit.to_dict()
    doc["observed_multipliers"] = None if seen is None else seen.to_dict()
    for par in doc["parameters"]:
        par["start"] = start[par["name"]]
    if args.out is not None:
        from springleg.io.runs import atomic_open, put
        from springleg.plots.identify import identification_figure

        with _out_run(args, "identify", keys, inputs) as run:
            with atomic_open(run.path("fit.json")) as fh:
                fh.write(_dumps(doc) + "\n")
            with atomic_open(run.path("estimates.csv"), newline="") as fh:
                _write_estimates(fh, doc["parameters"])
            title = f"{Path(args.config).name} fitted to {len(observed)} strides"
            put(run.path("apex-map.png"), lambda tmp: identification_figure(fit, tmp, title=title))
            run.complete()
    if args.json:
        print(_dumps(doc))
    else:
        _fit_table(fit, start, seen, observed)
        if args.out is not None:
            print(f"wrote {args.out}/fit.json, estimates.csv, apex-map.png")
    return 0


def _write_estimates(fh, rows) -> None:
    import csv as _csv

    w = _csv.writer(fh)
    head = ("name", "unit", "start", "estimate", "standard_error", "relative_error", "verdict")
    w.writerow(head)
    for r in rows:
        w.writerow(["" if r[k] is None else r[k] for k in head])


def _fit_table(fit, start: dict, seen, observed) -> None:
    from rich.console import Console
    from rich.table import Table

    n = len(fit.observed)
    t = Table(title=f"template fitted to {n} stride{'' if n == 1 else 's'}")
    for col in ("parameter", "unit", "start", "estimate", "+- standard error", "verdict"):
        t.add_column(col, justify="left" if col in ("parameter", "verdict") else "right")
    for name, unit, e, se, verdict in zip(
        fit.names, fit.units, fit.estimates, fit.standard_errors, fit.verdicts, strict=True
    ):
        t.add_row(
            name,
            unit,
            f"{start[name]:.6g}",
            f"{e:.6g}",
            f"{se:.2g}" if math.isfinite(se) else "free",
            verdict,
        )
    con = Console() if sys.stdout.isatty() else Console(width=120)
    con.print(t)
    misfit = ", ".join(f"{k} {x:.3g}" for k, x in fit.rms.items())
    con.print(f"outcome: [bold]{fit.outcome.label}[/bold] ({fit.message})")
    cond = f"{fit.condition_number:.3g}" if math.isfinite(fit.condition_number) else "infinite"
    con.print(f"rms misfit (SI): {misfit}; sigma {fit.sigma:.3g}; condition number {cond}")
    for d in fit.null_directions:
        combo = " ".join(f"{c:+.3f} {n}" for c, n in zip(d, fit.names, strict=True))
        con.print(f"the data leave free the combination (search units): {combo}")
    fp = fit.fixed_point
    if fp is not None and fp.converged:
        con.print(
            f"template at the estimate: gait apex {fp.apex_height:.6g} m, "
            f"{fp.apex_speed:.6g} m/s; multipliers {_fmt_mult(fp.multipliers)}"
        )
    if seen is not None:
        mults = ", ".join(
            f"{_fmt_mult([m])} +- {s:.2g}"
            for m, s in zip(seen.multipliers, seen.multiplier_std, strict=True)
        )
        h = observed.before[:, 0]
        kind = "linear" if seen.order == 1 else "quadratic"
        con.print(
            f"observed motion: multipliers {mults} ({kind} map over apex heights "
            f"{h.min():.4g} to {h.max():.4g} m, {seen.rank} of 2 directions spanned, "
            f"{seen.pairs} strides)"
        )


def _read_measured(path: Path):
    import csv as _csv

    try:
        rows = list(_csv.DictReader(path.read_text().splitlines()))
    except (OSError, UnicodeDecodeError):
        raise SpringlegError(f"{path}: cannot read the measured stiffness CSV") from None
    if not rows or not {"slider", "k"} <= set(rows[0]):
        raise SpringlegError(f"{path}: needs a header with columns slider,k")
    try:
        pos = [float(r["slider"]) for r in rows]
        k = [float(r["k"]) for r in rows]
    except ValueError:
        raise SpringlegError(f"{path}: slider and k must be numbers") from None
    if any(not 0 <= p <= 10 for p in pos):
        raise SpringlegError(f"{path}: slider positions must lie in 0..10")
    return pos, k


def _leg_stiffness(args) -> int:
    import numpy as np

    from springleg.analysis import legstiffness as ls
    from springleg.io.runs import check_out
    from springleg.legs import PRBMLeg

    check_out(args.out)
    cfg = _load(args)
    leg = cfg.model.leg
    if not isinstance(leg, PRBMLeg):
        raise SpringlegError(
            "leg-stiffness needs [leg] stiffness_law = 'prbm' (with "
            "youngs_modulus, the section and deflection_point)"
        )
    if not math.isfinite(args.angle_deg) or abs(args.angle_deg) >= 90:
        raise SpringlegError(f"--angle-deg must lie in (-90, 90), got {short(args.angle_deg)}")
    run_keys = _run_keys(args, ("angle_deg", "slider_from", "slider_to"))
    run_inputs = {"config": args.config, "measured": args.measured}
    _check_run(args, "leg-stiffness", run_keys, run_inputs)
    phi = math.radians(args.angle_deg)
    measured_rows = None if args.measured is None else _read_measured(args.measured)
    with _bars(args) as bars:
        curves = "stiffness curves (PRBM, elastica)"
        bars(curves, 0, 3)
        pos, d = ls.slider_positions(leg, args.slider_from, args.slider_to)
        k_slider = ls.stiffness_vs_deflection(leg, d, phi)
        phis = np.linspace(-leg.touchdown_angle, cfg.model.sweep_limit, 41)
        k_stance = ls.stiffness_vs_angle(leg, phis)
        bars(curves, 1, 3)
        # the same leg as an elastica, held by the slider at the same point (beyond the study)
        k_slider_el = ls.elastica_stiffness_vs_deflection(leg, d, phi)
        bars(curves, 2, 3)
        k_stance_el = ls.elastica_stiffness_vs_deflection(leg, leg.deflection_point, phis)
        bars(curves, 3, 3)
        fit = measured = None
        if measured_rows is not None:
            mpos, mk = measured_rows
            md = np.interp(mpos, pos, d)
            fit = ls.fit_bending_stiffness(leg, md, mk, phi)
            measured = (np.array(mpos), np.array(mk))
        el = ls.elastica_stance(
            leg,
            phis,
            np.linspace(0.0, 0.2 * leg.radius, 5),
            clamp=leg.deflection_point,
            progress=bars,
        )
    with _out_run(args, "leg-stiffness", run_keys, run_inputs) as run:
        _write_leg_stiffness(
            run, pos, d, phis, k_slider, k_slider_el, k_stance, k_stance_el, el, fit, measured
        )
        run.complete()
    print(f"wrote {args.out}/slider.csv, stance.csv, elastica-stance.csv, leg-stiffness.png")
    if fit is not None:
        print(
            f"fitted E I = {fit.bending_stiffness:.6g} N m^2 (E = {fit.youngs_modulus:.6g} Pa), "
            f"rms residual {fit.rms_residual:.4g} N/m ({fit.relative_rms:.2%})"
        )
    return 0


def _write_leg_stiffness(
    run, pos, d, phis, k_slider, k_slider_el, k_stance, k_stance_el, el, fit, measured
) -> None:
    import csv as _csv

    import numpy as np

    from springleg.io.runs import atomic_open, put, write_text
    from springleg.plots.figures import leg_stiffness_figure

    with atomic_open(run.path("slider.csv"), newline="") as fh:
        w = _csv.writer(fh)
        w.writerow(["slider", "deflection_point", "k", "k_elastica"])
        w.writerows(
            [
                [int(p), repr(float(x)), repr(float(k)), repr(float(ke))]
                for p, x, k, ke in zip(pos, d, k_slider, k_slider_el, strict=True)
            ]
        )
    with atomic_open(run.path("stance.csv"), newline="") as fh:
        w = _csv.writer(fh)
        w.writerow(["leg_angle_deg", "k", "k_elastica"])
        w.writerows(
            [
                [repr(math.degrees(p)), repr(float(k)), repr(float(ke))]
                for p, k, ke in zip(phis, k_stance, k_stance_el, strict=True)
            ]
        )
    with atomic_open(run.path("elastica-stance.csv"), newline="") as fh:
        w = _csv.writer(fh)
        cols = (
            "force",
            "tangential_force",
            "k_rr",
            "k_tt",
            "k_rt",
            "k_free",
            "contact",
            "bending_peak",
        )
        w.writerow(["leg_angle_deg", "compression", *cols])
        for i, j in np.ndindex(el.force.shape):
            w.writerow(
                [repr(math.degrees(el.leg_angle[i, j])), repr(float(el.compression[i, j]))]
                + [repr(float(getattr(el, c)[i, j])) for c in cols]
            )
    if fit is not None:
        write_text(run.path("fit.json"), json.dumps(fit.to_dict(), indent=2))
    put(
        run.path("leg-stiffness.png"),
        lambda tmp: leg_stiffness_figure(
            pos,
            k_slider,
            phis,
            k_stance,
            tmp,
            measured=measured,
            scale=None if fit is None else fit.scale,
            k_slider_elastica=k_slider_el,
            k_stance_elastica=k_stance_el,
        ),
    )


def _reproduce(args) -> int:
    import time

    from springleg import reproduce

    t0 = time.perf_counter()
    # the chunks are the study's own objects: a change of their layout is a different run
    args.checkpoint_format = reproduce.CHECKPOINT_FORMAT
    with _out_run(args, "reproduce", ("quick", "checkpoint_format", "no_anchor"), {}) as run:
        if run.finished:
            summary = run.result()
        else:
            with _bars(args) as bars:
                media = None
                if not args.no_animations:
                    from springleg.reproduce.media import gait_media

                    media = gait_media(bars)
                summary = reproduce.run(
                    args.out,
                    quick=args.quick,
                    progress=bars,
                    checkpoint=run,
                    media=media,
                    anchor=not args.no_anchor,
                )
            run.complete(result=summary)
            print(f"done in {time.perf_counter() - t0:.0f} s")
    for line in _study_lines(summary, args.out):
        print(line)
    return 0


def _study_lines(summary: dict, out: Path) -> list[str]:
    """The closing lines of ``reproduce``: each leg in the report's words (apex height; a
    stable but fragile gait says so, with the reasons), the rankings, the report's files."""
    from springleg.reproduce import FRAGILE

    lines = []
    for name, leg in summary["legs"].items():
        flags = leg.get("flags") or []
        reasons = [FRAGILE[f] for f in flags if f in FRAGILE]
        others = [f for f in flags if f not in FRAGILE]
        state = "stable" if leg["stable"] else "unstable"
        if reasons:
            state += f", fragile ({', '.join(reasons)})"
        lines.append(
            f"  leg {name}: mean speed {leg['mean_speed']:.4f} m/s, "
            f"apex height {leg['max_height']:.4f} m, {state}"
            + (f" (flags: {', '.join(others)})" if others else "")
        )
    for key, ranking in summary.get("rankings", {}).items():
        # legs that tie share a place ("2 = 4 > 1"); a summary of 0.1 has no groups
        groups = ranking.get("groups") or [[n] for n in ranking["order"]]
        order = " > ".join(" = ".join(n.split("-")[0] for n in g) for g in groups) or "-"
        lines.append(f"  best {key.replace('_', ' ')}: {order}")
    anchor = summary.get("anchor") or {}
    if anchor.get("computed"):
        for key, v in anchor.get("verdicts", {}).items():
            order = " > ".join(" = ".join(n.split("-")[0] for n in g) for g in v["anchor_groups"])
            lines.append(
                f"  on the robot, {key.replace('_', ' ')}: {order or '-'} "
                f"(the template's order: {v['verdict']})"
            )
    elif anchor.get("note"):
        lines.append(f"  on the robot: {anchor['note']}")
    lines.append(f"report: {out / 'report.md'}")
    lines.append(f"report (HTML, self-contained): {out / 'report.html'}")
    return lines


def _elastica(args) -> int:
    from springleg.legs.elastica import solve_elastica

    for name in ("curvature", "load_index"):
        if not math.isfinite(getattr(args, name)):
            raise SpringlegError(f"--{name.replace('_', '-')} must be a finite number")
    if not 0.0 <= args.curvature <= 2 * math.pi:
        raise SpringlegError(f"--curvature must lie in [0, 2 pi], got {short(args.curvature)}")
    sol = solve_elastica(args.curvature, 0.0, args.load_index)
    u, w = sol.displacement
    doc = {
        "curvature": args.curvature,
        "load_index": args.load_index,
        "u": u,
        "w": w,
        "tip_angle": sol.rotation,
        "tip_x": sol.tip[0],
        "tip_y": sol.tip[1],
    }
    if args.json:
        print(_dumps(doc))
    else:
        print(
            f"tip displacement u = {u:.12g}, w = {w:.12g} (over L); "
            f"tip rotation {sol.rotation:.12g} rad"
        )
    return 0


def _prbm(args) -> int:
    import numpy as np

    from springleg.legs.prbm import fit_prbm

    if args.table is not None:
        parts = args.table.split(":")
        try:
            lo, hi, num = float(parts[0]), float(parts[1]), int(parts[2])
        except (ValueError, IndexError):
            raise SpringlegError(f"--table {short(args.table)} must read START:STOP:NUM") from None
        if len(parts) != 3 or not lo < hi or num < 2:
            raise SpringlegError(
                f"--table {short(args.table)}: give START < STOP and NUM >= 2 (START:STOP:NUM)"
            )
        if num > MAX_TABLE_POINTS:
            raise SpringlegError(
                f"--table NUM {num} is above the limit {MAX_TABLE_POINTS:,}: give fewer points"
            )
        values = np.linspace(lo, hi, num)
    else:
        values = [args.curvature]
    rows = [
        fit_prbm(float(k), error_tol=args.tolerance, direction=args.direction).to_dict()
        for k in values
    ]
    if args.json:
        print(_dumps(rows[0] if args.curvature is not None else rows))
    elif args.table is not None:
        keys = list(rows[0])
        print(",".join(keys))
        for row in rows:
            print(",".join(repr(row[k]) for k in keys))
    else:
        row = rows[0]
        print(
            f"rho = {row['rho']:.5f}, K_Theta = {row['k_theta']:.5f}; valid to "
            f"{row['error_tol']:.2%} tip error for Theta <= {row['theta_max_deg']:.2f} deg "
            f"(load index <= {row['load_max']:.4g})"
        )
    return 0


def _dumps(doc) -> str:
    """Standard JSON text of ``doc``: orjson writes every float as the shortest text that
    reads back exactly (as ``repr`` does) about ten times faster than the json module, and
    non-finite floats as null."""
    import orjson

    return orjson.dumps(doc).decode()


# a terminal table shows at most this many strides: the first and the last half of them
TABLE_ROWS = 40
TABLE_WIDTH = 80  # the stride table fits a terminal of this many columns

# the stride table: (header with its unit, the strides column, its format); SI but times in
# ms, four decimals in m, m/s and J (0.1 mm, 0.1 mm/s, 0.1 mJ): --json gives every digit
_STRIDE_COLUMNS = (
    ("apex height\n(m)", "apex_height", "{:.4f}"),
    ("apex speed\n(m/s)", "apex_speed", "{:.4f}"),
    ("energy\n(J)", "energy", "{:.4f}"),
    ("stance\n(ms)", "stance_time", "{:.1f}"),
    ("flight\n(ms)", "flight_time", "{:.1f}"),
)
_MS = ("stance_time", "flight_time")


def _plural(n: int, word: str, words: str | None = None) -> str:
    """``n`` and the word, plural unless ``n`` is one: "1 stride", "3 strides"."""
    return f"{n:,} {word if n == 1 else (words or word + 's')}"


def stride_table(result):
    """The strides of a run as a table that fits ``TABLE_WIDTH`` (80) columns.

    Parameters
    ----------
    result : SimulationResult
        The run; at most ``TABLE_ROWS`` of its strides are shown, the first and the last
        half of them, with a row "..." between.

    Returns
    -------
    rich.table.Table
        Stride number, apex height (m), apex speed (m/s), energy (J), stance and flight
        time (ms) and the event that ended stance; units in the headers.
    """
    from rich import box
    from rich.table import Table

    n = result.n_strides
    shown = list(range(n))
    if n > TABLE_ROWS:
        shown = shown[: TABLE_ROWS // 2] + shown[-TABLE_ROWS // 2 :]
    t = Table(
        title=f"{result.model.type_name} SLIP, {_plural(n, 'stride')}",
        box=box.SIMPLE_HEAD,
        pad_edge=False,
    )
    t.add_column("stride", justify="right", no_wrap=True)
    for header, _, _ in _STRIDE_COLUMNS:
        t.add_column(header, justify="right", no_wrap=True)
    t.add_column("stance\nended by", justify="left", no_wrap=True)
    for k, i in enumerate(shown):
        if k == TABLE_ROWS // 2 and n > TABLE_ROWS:
            t.add_row("...", *[""] * (len(_STRIDE_COLUMNS) + 1))
        r = result.strides.row(i)
        cells = [
            fmt.format(r[key] * (1e3 if key in _MS else 1.0)) for _, key, fmt in _STRIDE_COLUMNS
        ]
        t.add_row(str(i + 1), *cells, r["liftoff_event"])
    return t


def _table(result) -> None:
    from rich.console import Console

    # piped or captured output has no terminal width: the table's own
    con = Console() if sys.stdout.isatty() else Console(width=TABLE_WIDTH)
    con.print(stride_table(result))
    n = result.n_strides
    if n > TABLE_ROWS:
        con.print(
            f"strides {TABLE_ROWS // 2 + 1} to {n - TABLE_ROWS // 2} "
            f"({_plural(n - TABLE_ROWS, 'stride')}) not shown: --json or --out give every stride"
        )
    con.print(f"outcome: [bold]{result.outcome.label}[/bold] ({result.outcome.message})")


def _simulate(args) -> int:
    from springleg.engine.simulate import simulate

    if args.out is not None:
        from springleg.io.runs import check_out

        check_out(args.out)
    cfg = _load(args)
    n = args.strides  # _load set it; the run is named by the strides run, however given
    if args.out is not None:
        _check_run(args, "simulate", _run_keys(args, ("strides",)), {"config": args.config})
    with _bars(args) as bars:  # the input is checked: the run starts
        result = simulate(
            cfg.model,
            cfg.initial,
            n,
            settings=cfg.settings,
            dense=args.out is not None,
            progress=bars,
        )
    if args.out is not None:
        from springleg.io.output import write_strides_csv, write_trajectory_csv
        from springleg.io.runs import put
        from springleg.plots.figures import apex_series, figure4

        title = Path(args.config).name
        keys = _run_keys(args, ("strides",))
        with _out_run(args, "simulate", keys, {"config": args.config}) as run:
            # a rerun over its own finished folder rewrites the same bytes
            put(run.path("strides.csv"), lambda tmp: write_strides_csv(result, tmp))
            put(run.path("trajectory.csv"), lambda tmp: write_trajectory_csv(result, tmp))
            put(run.path("figure4.png"), lambda tmp: figure4(result, tmp, title=title))
            if result.n_strides:
                put(run.path("apex.png"), lambda tmp: apex_series(result, tmp, title=title))
            run.complete()
    if args.json:
        print(_dumps(result.to_dict()))
    else:
        _table(result)
        if args.out is not None:
            extra = ", apex.png" if result.n_strides else ""
            print(f"wrote {args.out}/strides.csv, trajectory.csv, figure4.png{extra}")
    return 0


def _guess(cfg):
    """Apex (height, speed) of the config's initial state."""
    return cfg.initial.apex(cfg.model)


def _say(text: str) -> None:
    print(f"springleg: {text}", file=sys.stderr)


def _identity(args, command: str, keys: tuple[str, ...], inputs: dict) -> dict:
    from springleg.io.runs import run_identity

    return run_identity(command, {k: getattr(args, k) for k in keys}, inputs)


def _check_run(args, command: str, keys: tuple[str, ...], inputs: dict) -> None:
    """Refuse ``--out`` (a different run's folder, ...) before the work, touching nothing."""
    from springleg.io.runs import check_run

    check_run(args.out, _identity(args, command, keys, inputs), force=args.force)


@contextlib.contextmanager
def _out_run(args, command: str, keys: tuple[str, ...], inputs: dict):
    """Open ``args.out`` as the run folder of this command (springleg.io.runs): the run is
    named by ``keys`` of ``args`` and the content of the ``inputs`` files.  If the command
    fails or is interrupted before it records a chunk, the folder it made is removed."""
    from springleg.io.runs import open_run

    run = open_run(args.out, _identity(args, command, keys, inputs), force=args.force)
    if run.finished and command not in ("simulate", "leg-stiffness", "crosscheck", "part"):
        _say(f"{args.out} holds this run, finished: nothing to redo (--force runs it again)")
    try:
        yield run
    except BaseException:
        run.abandon()
        raise


def _fmt_at(values) -> str:
    return ", ".join(f"at {v:.6g}" for v in values) or "none"


def _fmt_flags(fp) -> str:
    """A fixed point's flags as a warning after its class (empty when it has none)."""
    notes = {
        "grazing": f"grazing: {fp.descent_time * 1e3:.2g} ms from apex to touchdown, "
        "multipliers unreliable",
        "no_multipliers": "no multipliers: the Jacobian could not be formed",
    }
    return "".join(f" ({notes[f]})" for f in fp.flags)


def _fmt_mult(mults) -> str:
    return (
        ", ".join(f"{m.real:.6g}" if m.imag == 0 else f"{m.real:.6g}{m.imag:+.6g}j" for m in mults)
        or "-"
    )


def _fixed_point(args) -> int:
    from springleg.analysis.fixedpoints import find_fixed_point

    cfg = _load(args)
    fp = find_fixed_point(
        cfg.model,
        _guess(cfg),
        section=args.section,
        jacobian=args.jacobian,
        settings=cfg.analysis_settings(),
    )
    if args.json:
        doc = fp.to_dict()
        if fp.converged:
            from springleg.analysis.metrics import gait_metrics

            # the report's metrics of the gait (mean speed, cost of transport, duty factor,
            # stance and flight time, ...); its multipliers are the fixed point's, above
            met = gait_metrics(cfg.model, fp, settings=cfg.analysis_settings()).to_dict()
            repeated = ("multipliers", "stable", "spectral_radius", "stability_margin")
            doc["metrics"] = {k: v for k, v in met.items() if k not in repeated}
        print(_dumps(doc))
    elif fp.converged:
        print(
            f"periodic gait: apex height {fp.apex_height:.9g} m, apex speed "
            f"{fp.apex_speed:.9g} m/s, residual {fp.residual:.2e}"
        )
        print(
            f"multipliers: {_fmt_mult(fp.multipliers)} ({fp.jacobian_method}); "
            f"{'stable' if fp.stable else 'unstable'}{_fmt_flags(fp)}"
        )
    else:
        print(f"no periodic gait found: {fp.message}")
    return 0 if fp.converged else 1


def _parse_box(text: str | None, model, guess):
    if text is None:
        y_td = model.touchdown_height
        if model.section.energy_level:
            top = model.energy(0, guess[0], guess[1], 0) / (model.mass * model.gravity)
            return [(y_td + 1e-9, top - 1e-9 * top)]
        length = model.leg.rest_length_at(0.0)
        return [(y_td + 1e-9, y_td + length), (0.0, 2.0 * guess[1] + 0.5)]
    box = []
    for part in text.split(","):
        lo, sep, hi = part.partition(":")
        try:
            box.append((float(lo), float(hi)))
        except ValueError:
            raise SpringlegError(f"--box {short(text)} must read LO:HI or LO:HI,LO:HI") from None
        if not sep:
            raise SpringlegError(f"--box {short(text)} must read LO:HI or LO:HI,LO:HI")
    dim = model.section_dimension
    if len(box) != dim:
        raise SpringlegError(
            f"--box needs {_plural(dim, 'range')} for the {model.type_name} model, got {len(box)}"
        )
    return box


def _fixed_points(args) -> int:
    from springleg.analysis.fixedpoints import find_fixed_points

    cfg = _load(args)
    guess = _guess(cfg)
    energy = None
    if cfg.model.section.energy_level:
        energy = cfg.model.energy(0, guess[0], guess[1], 0)
    box = _parse_box(args.box, cfg.model, guess)
    with _bars(args) as bars:
        fps = find_fixed_points(
            cfg.model,
            box,
            mesh=args.mesh,
            energy=energy,
            settings=cfg.analysis_settings(),
            progress=bars,
        )
    if args.json:
        print(_dumps({"box": box, "energy": energy, "fixed_points": [p.to_dict() for p in fps]}))
        return 0
    print(
        f"{_plural(len(fps), 'fixed point')} in the box" + (f" at {energy:.6g} J" if energy else "")
    )
    for p in fps:
        print(
            f"  apex {p.apex_height:.9g} m, {p.apex_speed:.9g} m/s; multipliers "
            f"{_fmt_mult(p.multipliers)}; {'stable' if p.stable else 'unstable'}{_fmt_flags(p)}"
        )
    return 0


def _continue(args) -> int:
    from springleg.analysis.continuation import check_branch, continue_branch

    if args.out is not None:
        from springleg.io.runs import check_out

        check_out(args.out)
    cfg = _load(args)
    for v in (args.start, args.stop):
        if not math.isfinite(v):
            raise SpringlegError(f"--from and --to must be finite numbers, got {short(v)}")
    if args.start == args.stop:
        raise SpringlegError(f"the range {args.start:g}:{args.stop:g} is empty")
    call = (cfg.model, _guess(cfg), args.param, args.start, args.stop)
    opts = {"max_points": args.max_points, "settings": cfg.analysis_settings()}
    # every argument checked before any work, and before --force empties a run folder
    check_branch(*call, **opts)
    with _bars(args) as bars:
        if args.out is None:
            doc = _branch_doc(args, continue_branch(*call, **opts, progress=bars))
        else:
            doc = _continue_into(args, call, opts, bars)
    if args.json:
        print(_dumps(doc))
    else:
        print(f"{_plural(doc['points'], 'point')} along {args.param}: {doc['message']}")
        print(f"folds: {_fmt_at(doc['folds'])}; period doublings: {_fmt_at(doc['flips'])}")
        if args.out is not None:
            print(f"wrote {args.out}/branch.csv" + (", branch.png" if doc["points"] else ""))
    return 0 if doc["points"] else 1


def _branch_doc(args, br) -> dict:
    return {
        "parameter": args.param,
        "points": len(br),
        "message": br.message,
        "folds": [float(br.parameter[i]) for i in br.folds],
        "flips": [float(br.parameter[i]) for i in br.flips],
    }


def _continue_into(args, call: tuple, opts: dict, bars: ProgressBars) -> dict:
    """``continue --out``: one chunk per branch point (the whole continuation state, exact),
    so that a resumed run follows the branch an uninterrupted one would."""
    from springleg.analysis.continuation import continue_branch
    from springleg.io.runs import put
    from springleg.io.tables import write_branch_csv
    from springleg.plots.figures import branch_figure

    keys = _run_keys(args, ("param", "start", "stop", "max_points"))
    with _out_run(args, "continue", keys, {"config": args.config}) as run:
        if run.finished:
            return run.result()
        points = []
        for name in run.chunk_names("point-"):
            point = run.load_arrays(name.removesuffix(".npz"))
            if point is None or name != f"point-{len(points):06d}.npz":
                break  # a resumed branch goes on from the last of the contiguous points
            points.append(point)
        if points:
            _say(f"resuming {args.out}: {_plural(len(points), 'branch point')} done")
        br = continue_branch(
            *call,
            **opts,
            resume=points or None,
            on_point=lambda i, point: run.save_arrays(f"point-{i:06d}", point),
            progress=bars,
        )
        put(run.path("branch.csv"), lambda tmp: write_branch_csv(br, tmp))
        if len(br):
            title = Path(args.config).name
            put(run.path("branch.png"), lambda tmp: branch_figure(br, tmp, title=title))
        doc = _branch_doc(args, br)
        run.complete(result=doc)
    return doc


def _stability_map(args) -> int:
    from springleg.io.runs import check_out, put
    from springleg.io.tables import write_netcdf
    from springleg.plots.figures import stability_map_figure
    from springleg.sweeps.grid import parse_axis
    from springleg.sweeps.stability import check_map, stability_map

    check_out(args.out)
    cfg = _load(args)
    xa, ya = parse_axis(args.x), parse_axis(args.y)
    # every argument checked before the run folder is opened (--force empties it)
    call = (cfg.model, _guess(cfg), xa, ya)
    opts = {
        "mesh": args.mesh,
        "jacobian": args.jacobian,
        "executor": args.executor,
        "workers": args.workers,
        "settings": cfg.analysis_settings(),
    }
    check_map(*call, **opts)
    # axes by value, so that 1e4 and 10000 name the same run
    args.x_axis = [xa.name, xa.start, xa.stop, xa.num]
    args.y_axis = [ya.name, ya.start, ya.stop, ya.num]
    keys = _run_keys(args, ("x_axis", "y_axis", "mesh", "jacobian"))
    with _out_run(args, "stability-map", keys, {"config": args.config}) as run:
        already = run.finished
        if already:
            counts = run.result()["counts"]
        else:
            # one chunk per row of the map, recorded as it arrives from any executor
            done = {}
            for name in run.chunk_names("row-"):
                row = run.load_arrays(name.removesuffix(".npz"))
                if row is not None:
                    done[int(name[4:-4])] = row
            if done:
                _say(f"resuming {args.out}: {len(done)} of {_plural(xa.num, 'row')} done")
            with _bars(args) as bars:
                ds = stability_map(
                    *call,
                    **opts,
                    progress=bars,
                    done=done,
                    on_row=lambda i, row: run.save_arrays(f"row-{i:05d}", row),
                )
            put(run.path("map.nc"), lambda tmp: write_netcdf(ds, tmp))
            title = Path(args.config).name
            put(run.path("map.png"), lambda tmp: stability_map_figure(ds, tmp, title=title))
            counts = {
                name: int((ds["class"].values == k).sum())
                for k, name in enumerate(ds["class"].attrs["flag_meanings"].split())
            }
            run.complete(result={"counts": counts})
    verb = "holds" if already else "wrote"
    print(
        f"{verb} {args.out}/map.nc and map.png; " + ", ".join(f"{v} {k}" for k, v in counts.items())
    )
    return 0


def _animate(args) -> int:
    from springleg.engine.simulate import simulate
    from springleg.plots.animation import GaitAnimation, check_output

    out = check_output(args.out)  # a bad suffix, path or a missing ffmpeg before the run
    cfg = _load(args)
    result = simulate(cfg.model, cfg.initial, args.strides, settings=cfg.settings, dense=True)
    anim = GaitAnimation(
        result,
        fps=args.fps,
        speed=args.speed,
        duration=args.duration,
        size=args.size,
        title=Path(args.config).name,
        format=out.suffix.lower()[1:],
    )
    _flush_warnings()  # the input is checked (the frame options too): the writing starts
    anim.write(out)
    o = anim.options
    w, h = o.size
    # the rate written: a GIF plays 100 / n frames a second only
    snapped = "" if o.fps == args.fps else f"; a GIF plays 100/n fps, {args.fps:g} asked"
    print(
        f"wrote {args.out}: {_plural(anim.n_frames, 'frame')}, {w}x{h} px, "
        f"{anim.n_frames / o.fps:.3g} s at {o.fps:.4g} fps ({o.speed:.3g} s of gait per s"
        f"{snapped}); outcome {result.outcome.label} after "
        f"{_plural(result.n_strides, 'stride')}"
    )
    return 0


def _gait_plots(args) -> int:
    from springleg.engine.simulate import simulate
    from springleg.plots._gait import writable
    from springleg.plots.phase import phase_portraits, return_map_figure

    cfg = _load(args)
    for figure in ("phase-portraits.png", "return-map.png"):
        writable(args.out / figure)  # a path that cannot be written before the run
    result = simulate(cfg.model, cfg.initial, args.strides, settings=cfg.settings, dense=True)
    _flush_warnings()  # the input is checked: the figures are drawn
    name = Path(args.config).name
    phase_portraits(result, args.out / "phase-portraits.png", title=name)
    fig = return_map_figure(
        cfg.model,
        args.out / "return-map.png",
        guess=_guess(cfg),
        result=result,
        settings=cfg.analysis_settings(),
        title=name,
    )
    print(f"wrote {args.out}/phase-portraits.png, return-map.png")
    fp = fig.fixed_point
    if fp is None:
        print("no periodic gait found near the initial state: the map is drawn without one")
    else:
        print(
            f"periodic gait: apex height {fp.apex_height:.9g} m, apex speed "
            f"{fp.apex_speed:.9g} m/s; {fig.annotation}"
        )
    return 0


def _crosscheck(args) -> int:
    import csv as _csv
    import dataclasses

    import numpy as np

    from springleg.io.runs import atomic_open, check_out, put, write_text
    from springleg.legs import PRBMLeg

    check_out(args.out)
    try:
        import mujoco  # noqa: F401
    except ImportError:
        raise SpringlegError(
            "crosscheck needs MuJoCo: pip install 'springleg[anchor]' (PyPI mujoco)"
        ) from None
    from springleg.plots.crosscheck import convergence_figure, statics_figure

    cfg = _load(args)
    keys = _run_keys(
        args, ("strides", "foot_mass_ratio", "timestep", "contact_timeconst", "foot", "no_sweeps")
    )
    inputs = {"config": args.config}
    title = Path(args.config).name
    if isinstance(cfg.model.leg, PRBMLeg):
        from springleg.analysis import legstiffness as ls
        from springleg.anchor.statics import prbm_statics, statics_stiffness

        leg = cfg.model.leg
        _check_run(args, "crosscheck", keys, inputs)
        _flush_warnings()
        k0 = ls.stiffness_vs_deflection(leg, [leg.deflection_point])[0]
        # loads up to a compression of about 0.4 r_l along the linear stiffness
        res = prbm_statics(leg, k0 * leg.radius * np.linspace(0.01, 0.4, 12))
        _, d = ls.slider_positions(leg)
        k_mj = statics_stiffness(leg, d)
        k_sl = ls.stiffness_vs_deflection(leg, d)
        summary = {
            "leg": "prbm",
            "stiffness_law": float(res.stiffness),
            "law_vs_mujoco_first": float(res.law[0] / res.force[0] - 1.0),
            "law_vs_mujoco_last": float(res.law[-1] / res.force[-1] - 1.0),
            "exact_vs_mujoco_max": float(np.max(np.abs(res.exact / res.force - 1.0))),
            "slider_vs_leg_stiffness_max": float(np.max(np.abs(k_mj / k_sl - 1.0))),
        }
        with _out_run(args, "crosscheck", keys, inputs) as run:
            with atomic_open(run.path("statics.csv"), newline="") as fh:
                w = _csv.writer(fh)
                w.writerow(["force", "length", "compression", "alpha", "exact", "law"])
                for row in zip(
                    res.force,
                    res.length,
                    res.compression,
                    res.alpha,
                    res.exact,
                    res.law,
                    strict=True,
                ):
                    w.writerow([repr(float(x)) for x in row])
            with atomic_open(run.path("slider.csv"), newline="") as fh:
                w = _csv.writer(fh)
                w.writerow(["deflection_point", "k_mujoco", "k_leg_stiffness"])
                for row in zip(d, k_mj, k_sl, strict=True):
                    w.writerow([repr(float(x)) for x in row])
            put(run.path("statics.png"), lambda tmp: statics_figure(res, tmp, title=title))
            write_text(run.path("summary.json"), json.dumps(summary, indent=2))
            run.complete()
        print(
            f"PRBM statics: law / MuJoCo - 1 from {summary['law_vs_mujoco_first']:.3g} to "
            f"{summary['law_vs_mujoco_last']:.3g} over compressions up to "
            f"{res.compression[-1] * 1e3:.3g} mm; slider stiffness within "
            f"{summary['slider_vs_leg_stiffness_max']:.2g} of leg-stiffness"
        )
        print(f"wrote {args.out}/statics.csv, slider.csv, statics.png, summary.json")
        return 0

    from springleg.anchor.oneleg import (
        COMPARED,
        OneLegSettings,
        compare_strides,
        convergence,
    )

    settings = OneLegSettings(
        foot_mass_ratio=args.foot_mass_ratio,
        timestep=args.timestep,
        contact_timeconst=args.contact_timeconst,
        foot=args.foot,
    )
    _check_run(args, "crosscheck", keys, inputs)
    _flush_warnings()
    cmp = compare_strides(cfg.model, cfg.initial, args.strides, settings)
    if not cmp.outcome.ok:
        raise SpringlegError(
            f"the MuJoCo stride ended {cmp.outcome.label} ({cmp.outcome.message}): use a "
            "smaller --timestep and --contact-timeconst"
        )
    studies = []
    if not args.no_sweeps:
        params = ["foot_mass_ratio", "contact_timeconst", "timestep"]
        if cfg.model.type_name == "clock-driven":
            params.append("servo_rate")
        studies = [convergence(cfg.model, cfg.initial, p) for p in params]
    summary = {
        "outcome": cmp.outcome.label,
        "settings": dataclasses.asdict(settings),
        "max_abs_difference": {c: float(np.max(np.abs(cmp.difference[c]))) for c in COMPARED},
        "max_rel_difference": cmp.error,
        "orders": {st.parameter: st.order for st in studies},
    }
    with _out_run(args, "crosscheck", keys, inputs) as run:
        with atomic_open(run.path("strides.csv"), newline="") as fh:
            w = _csv.writer(fh)
            w.writerow(
                ["stride"]
                + [f"{side}_{c}" for side in ("template", "mujoco", "difference") for c in COMPARED]
                + ["max_penetration", "foot_slip"]
            )
            for i in range(args.strides):
                w.writerow(
                    [i]
                    + [
                        repr(float(getattr(cmp, side)[c][i]))
                        for side in ("template", "mujoco", "difference")
                        for c in COMPARED
                    ]
                    + [repr(float(cmp.extra[c][i])) for c in ("max_penetration", "foot_slip")]
                )
        if studies:
            with atomic_open(run.path("convergence.csv"), newline="") as fh:
                w = _csv.writer(fh)
                w.writerow(["parameter", "value", *COMPARED])
                for st in studies:
                    for j, x in enumerate(st.values):
                        w.writerow(
                            [st.parameter, repr(float(x))]
                            + [repr(float(st.difference[c][j])) for c in COMPARED]
                        )
            put(
                run.path("convergence.png"),
                lambda tmp: convergence_figure(studies, tmp, title=title),
            )
        write_text(run.path("summary.json"), json.dumps(summary, indent=2))
        run.complete()
    diff = summary["max_abs_difference"]
    print(
        f"MuJoCo - template over {args.strides} strides: apex height {diff['apex_height']:.3g} m,"
        f" apex speed {diff['apex_speed']:.3g} m/s, stance time {diff['stance_time']:.3g} s"
    )
    for st in studies:
        orders = ", ".join(f"{c} {st.order[c]:.2f}" for c in COMPARED)
        print(f"order in {st.parameter}: {orders}")
    files = "strides.csv, convergence.csv, convergence.png, " if studies else "strides.csv, "
    print(f"wrote {args.out}/{files}summary.json")
    return 0


def _anchor(args) -> int:
    from springleg.io.anchor import anchor_summary, load_anchor_config, write_anchor_outputs
    from springleg.io.runs import check_out, put

    check_out(args.out)
    if args.video == "mp4":
        from springleg.plots.animation import _ffmpeg

        _ffmpeg()  # refused before the run, not after it
    acfg = load_anchor_config(args.config, overrides=args.overrides)
    _WARNINGS.extend(acfg.config.warnings)
    note = acfg.config.unread("run", "strides", _NO_STRIDES % "anchor")
    if note:
        _WARNINGS.append(note)
    seconds = args.seconds if args.seconds is not None else acfg.seconds
    args.seconds = seconds
    keys = _run_keys(args, ("seconds", "video"))
    _check_run(args, "anchor", keys, {"config": args.config})
    from springleg.anchor import simulate_anchor
    from springleg.engine.simulate import simulate
    from springleg.limits import MAX_DENSE_STRIDES
    from springleg.plots.anchor import anchor_figure4, anchor_video

    cfg = acfg.config
    _flush_warnings()
    result = simulate_anchor(cfg.model, cfg.initial, acfg.params, seconds=seconds)
    # the template over the same time: strides of at least its flight from the apex
    n_tmpl = int(min(MAX_DENSE_STRIDES, math.ceil(seconds / 0.05) + 2))
    template = simulate(cfg.model, cfg.initial, n_tmpl, settings=cfg.settings, dense=True)
    title = Path(args.config).name
    with _out_run(args, "anchor", keys, {"config": args.config}) as run:
        write_anchor_outputs(result, run.path(""))
        put(run.path("figure4.png"), lambda tmp: anchor_figure4(result, template, tmp, title))
        drawn = None
        if args.video != "none":

            def video(tmp):
                nonlocal drawn
                _, drawn = anchor_video(result, tmp)

            put(run.path(f"anchor.{args.video}"), video)
        run.complete()
    summary = anchor_summary(result)
    if args.json:
        print(_dumps(summary))
    else:
        gait = summary["steady_gait"]
        print(
            f"anchor ({result.geometry.kind} legs): {result.outcome.label} "
            f"({result.outcome.message}); {result.n_strides} strides in "
            f"{result.simulated_time:.3g} s, {result.real_time_factor:.0f}x real time"
        )
        if gait:
            print(
                f"steady gait: speed {gait['speed']:.3f} m/s, apex height "
                f"{gait['apex_height']:.4f} m, stride time {gait['stride_time']:.4f} s, "
                f"duty factor {gait['duty_factor']:.3f}, pitch amplitude "
                f"{math.degrees(gait['pitch_amplitude']):.2f} degrees"
            )
        extra = f" and anchor.{args.video} ({drawn})" if drawn else ""
        print(
            f"wrote {args.out}/trajectory.csv, legs.csv, strides.csv, summary.json, "
            f"model.xml, figure4.png{extra}"
        )
    return 0


# ---------------------------------------------------------------------------- atlas: asking
# ``springleg atlas query|pareto|plot``: the store that ``atlas run`` writes, asked
# (springleg.io.atlas_query reads it, springleg.sweeps.atlas_query answers, plots.atlas draws)
MAX_CONFIGS = 1000  # configs one query writes (--config-out), at most
QUERY_ROWS = 20  # rows of a query's table on the terminal without --limit
_ATLAS_NAMES = (
    "Names: every axis, point (the point's index), every variable of the store (found, "
    "gait_class, outcome, seed as their names: gait_class == 'stable'; spectral_radius, "
    "mean_speed, apex_speed (m/s), apex_height (m), cost_of_transport, duty_factor, "
    "stance_time, stride_time (s), basin_share when stored; apex_state_y, "
    "multiplier_1_real, ...), and stable, unstable, none, fell (the gait's class)."
)
_SENSE_HELP = (
    "NAME ranks by its default sense (smallest cost_of_transport and spectral_radius, "
    "largest mean_speed, apex_speed and basin_share); +NAME: largest best, -NAME: smallest "
    "best (write --best=-NAME: a leading minus needs the =)"
)


def _add_atlas_ask_commands(asub) -> None:
    """``atlas query``, ``atlas pareto`` and ``atlas plot`` on a store ``atlas run`` wrote."""
    aq = asub.add_parser(
        "query",
        help="the points that meet a condition, best first, with their configs",
        description="The atlas's points that meet --where, ranked by --best, as a table, CSV "
        "or JSON, each with its parameters and its gait; --config-out writes a config per "
        "point that 'springleg fixed-point' reads.  " + _ATLAS_NAMES,
        epilog="Flags: marginal (a stable gait of spectral radius >= 0.95), grazing_flight "
        "(the apex less than 5 mm above the touchdown height), grazing (the store's flag: a "
        "flight under 1 ms, multipliers unreliable), optimum_at_edge:AXIS (the "
        "best point at an edge of the atlas's box: the box's optimum, not the leg's).  Exit "
        "codes: 0 points found, 1 no point meets the condition, 2 bad input.",
    )
    aq.add_argument("atlas", help="the atlas (a zarr store, ATLAS.zarr)")
    aq.add_argument(
        "--where",
        default=None,
        metavar="COND",
        help='a condition: comparisons joined by and, or, not, e.g. "stable and mean_speed '
        '> 0.6", "leg == \'soft\'" (default: every point)',
    )
    aq.add_argument(
        "--best",
        default=None,
        metavar="[+|-]NAME",
        help=_SENSE_HELP + " (default: the atlas's order)",
    )
    aq.add_argument(
        "--limit",
        type=_positive_int,
        default=None,
        metavar="N",
        help=f"at most N points, the best (default: all; {QUERY_ROWS} shown on the terminal)",
    )
    form = aq.add_mutually_exclusive_group()
    form.add_argument(
        "--csv",
        type=Path,
        default=None,
        metavar="FILE",
        help="write the points to a CSV file, every column, a row per point (default: none, "
        "a table on stdout)",
    )
    form.add_argument("--json", action="store_true", help=_JSON_HELP)
    aq.add_argument(
        "--config-out",
        type=_out_dir,
        default=None,
        metavar="DIR",
        help=f"write DIR/point-N.toml for each point, at most {MAX_CONFIGS} (default: none)",
    )
    ap = asub.add_parser(
        "pareto",
        help="the Pareto front of the stable gaits over chosen objectives, per leg law",
        description="The stable gaits that no other stable gait beats in every objective "
        "(one front per value of a 'leg' axis): a table, and with --out front.csv and "
        "pareto.png (every stable gait in grey, each front in colour).",
        epilog=_SENSE_HELP + ".  Exit codes: 0 a result, 2 bad input.",
    )
    ap.add_argument("atlas", help="the atlas (a zarr store, ATLAS.zarr)")
    ap.add_argument(
        "--objectives",
        required=True,
        metavar="[+|-]NAME,...",
        help="two or more, comma-separated: mean_speed, cost_of_transport, spectral_radius, "
        "basin_share, or any number variable with a sign",
    )
    ap.add_argument(
        "--out",
        type=_out_dir,
        default=None,
        help="folder for front.csv and pareto.png (default: none, no files)",
    )
    ap.add_argument("--json", action="store_true", help=_JSON_HELP)
    pl = asub.add_parser(
        "plot",
        help="a slice over two axes (the others fixed or reduced), or parallel coordinates",
        description="A slice: --var over axes --x and --y, every other axis fixed (--fix) or "
        "reduced over (--reduce best: the best value by the variable's sense; mean).  "
        "--parallel: the points that meet --where (default: the stable gaits) as lines "
        "across one vertical axis per atlas axis, coloured by --var.",
        epilog=_SENSE_HELP.replace("NAME ranks", "--var NAME reduces") + ".  Exit codes: 0 "
        "a figure, 2 bad input.",
    )
    pl.add_argument("atlas", help="the atlas (a zarr store, ATLAS.zarr)")
    pl.add_argument(
        "--x",
        default=None,
        metavar="AXIS",
        help="the slice's horizontal axis (default: none; a slice needs it)",
    )
    pl.add_argument(
        "--y",
        default=None,
        metavar="AXIS",
        help="the slice's vertical axis (default: none; a slice needs it)",
    )
    pl.add_argument(
        "--var",
        default=None,
        metavar="[+|-]NAME",
        help="the variable drawn (a slice: required; gait_class when no axis is reduced) or "
        "the colour of the lines (--parallel; default none)",
    )
    pl.add_argument(
        "--fix",
        action="append",
        default=[],
        metavar="AXIS=VALUE",
        help="hold an axis at one of its values (in its unit, or a leg's name); repeatable "
        "(default: none)",
    )
    pl.add_argument(
        "--reduce",
        choices=("best", "mean"),
        default=None,
        help="how the axes neither plotted nor fixed are reduced (default: none, "
        "they must be fixed)",
    )
    pl.add_argument(
        "--where",
        default=None,
        metavar="COND",
        help="only the points that meet this condition count (a slice: default "
        "every point; --parallel: default stable)",
    )
    pl.add_argument(
        "--parallel",
        action="store_true",
        help="parallel coordinates of the points instead of a slice",
    )
    pl.add_argument(
        "--lines",
        type=_whole(100_000),
        default=2000,
        metavar="N",
        help="--parallel: the most lines drawn, evenly spread over the points (default 2000)",
    )
    pl.add_argument("--out", type=Path, required=True, help="the figure, a .png file")


def _atlas_table(args):
    """The atlas of ``args.atlas`` as a table; an unfinished run said on stderr."""
    from springleg.io.atlas import open_atlas, unfinished
    from springleg.sweeps.atlas_query import AtlasTable

    ds = open_atlas(args.atlas)
    left = unfinished(ds)
    if left is not None:
        _say(
            f"warning: {args.atlas} is an unfinished run ({left[0]:,} of {left[1]:,} chunks "
            "done): the points of the others have no gait yet; rerun 'springleg atlas run' "
            "to finish it"
        )
    return AtlasTable(ds)


def _fmt_cell(value) -> str:
    if value is None:
        return "-"
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, float):
        return f"{value:.4g}"
    return str(value)


def _points_table(title: str, rows, columns, flags) -> None:
    from rich.console import Console
    from rich.table import Table

    t = Table(title=title)
    for c in columns:
        t.add_column(c, justify="left" if c in ("leg", "gait_class") else "right")
    t.add_column("flags", overflow="fold")
    for row, fl in zip(rows, flags, strict=True):
        t.add_row(*(_fmt_cell(row[c]) for c in columns), " ".join(fl))
    con = Console() if sys.stdout.isatty() else Console(width=160)
    con.print(t)


def _short_columns(table, extra=()) -> list[str]:
    """The columns of a terminal table: point, axes, class, the gait's main numbers."""
    main = ("gait_class", "spectral_radius", "mean_speed", "cost_of_transport", "basin_share")
    cols = ["point", *table.axes]
    for n in (*main, *extra):
        if n in table.names and n not in cols:
            cols.append(n)
    return cols


def _flag_notes(flags) -> list[str]:
    from springleg.sweeps.atlas_query import FLAG_WORDS

    seen = {f.partition(":")[0] for fl in flags for f in fl}
    return [f"{name}: {FLAG_WORDS[name]}" for name in FLAG_WORDS if name in seen]


def _atlas_query(args) -> int:
    from springleg.io.atlas_query import PointConfigs, point_columns, point_rows, write_points_csv
    from springleg.io.runs import check_out, put, write_text
    from springleg.plots._gait import writable
    from springleg.sweeps.atlas_query import parse_objective, point_flags, select_points

    if args.config_out is not None:
        check_out(args.config_out)
    if args.csv is not None:
        writable(args.csv)
    table = _atlas_table(args)
    best = parse_objective(table, args.best) if args.best is not None else None
    sel = select_points(table, args.where, best, args.limit)
    points = sel.points
    if args.config_out is not None and len(points) > MAX_CONFIGS:
        raise SpringlegError(
            f"--config-out: {len(points):,} points meet the condition, more configs than "
            f"{MAX_CONFIGS:,}: give --limit N (the best N) or a narrower --where"
        )
    try:
        configs = PointConfigs(table, str(args.atlas))
    except SpringlegError:
        if args.config_out is not None:
            raise
        configs = None  # no base config: no clearance, so no grazing flag
    clearance = configs.clearance(points) if configs is not None else None
    flags = point_flags(table, points, clearance=clearance, optima=1 if best else 0)
    written: dict[int, str] = {}
    skipped = 0
    if args.config_out is not None and len(points):
        args.config_out.mkdir(parents=True, exist_ok=True)
        width = len(str(table.size - 1))
        for p in points:
            p = int(p)
            coords = table.coordinates(p)
            about = ", ".join(
                f"{a} = {x:.10g}" if isinstance(x, float) else f"{a} = {x}"
                for a, x in coords.items()
            )
            row = point_rows(table, [p], _short_columns(table))[0]
            gait = ", ".join(
                f"{c} {_fmt_cell(row[c])}" for c in _short_columns(table)[len(table.axes) + 1 :]
            )
            comment = (
                f"point {p} of atlas {Path(args.atlas).name}: {about}\nthe atlas's gait: {gait}"
            )
            try:
                text = configs.text(p, comment=comment)
            except SpringlegError:
                skipped += 1  # parameters no model can have (an atlas's skipped point)
                continue
            path = args.config_out / f"point-{p:0{width}d}.toml"
            write_text(path, text)
            written[p] = str(path)
    where = f"{sel.where!r}" if sel.where else "no condition"
    head = f"{Path(args.atlas).name}: {sel.matched:,} of {sel.total:,} points meet {where}"
    if best is not None:
        head += f"; by {best.words}"
    if sel.unranked:
        _say(
            f"{sel.unranked:,} of the points that meet the condition have no {best.name} "
            "(no gait there): left out of the ranking"
        )
    columns = point_columns(table, first=(best.name,) if best else ())
    if args.json:
        rows = point_rows(table, points, columns)
        doc = {
            "atlas": str(args.atlas),
            "where": sel.where,
            "best": None if best is None else {"name": best.name, "sense": best.sense},
            "points_total": sel.total,
            "matched": sel.matched,
            "unranked": sel.unranked,
            "points": [
                {
                    "point": row["point"],
                    "parameters": {a: row[a] for a in table.axes},
                    "values": {c: row[c] for c in columns if c not in ("point", *table.axes)},
                    "flags": list(fl),
                    "config": written.get(row["point"]),
                }
                for row, fl in zip(rows, flags, strict=True)
            ],
        }
        print(_dumps(doc))
    elif args.csv is not None:
        put(args.csv, lambda tmp: write_points_csv(tmp, table, points, columns, flags))
        print(f"{head}; wrote {len(points):,} to {args.csv}")
    else:
        shown = points if args.limit is not None else points[:QUERY_ROWS]
        cols = _short_columns(table, extra=(best.name,) if best else ())
        rows = point_rows(table, shown, cols)
        print(head)
        if len(shown):
            _points_table("", rows, cols, flags[: len(shown)])
        if len(shown) < len(points):
            print(
                f"... and {len(points) - len(shown):,} more: --limit N shows N, --csv FILE "
                "or --json gives them all"
            )
        for note in _flag_notes(flags[: len(shown)]):
            print(f"flag {note}")
    if args.config_out is not None and not args.json:
        line = f"wrote {len(written):,} configs to {args.config_out}"
        if written:
            line += f" ('springleg fixed-point {next(iter(written.values()))}' finds its gait)"
        print(line)
    if skipped:
        _say(f"{skipped:,} points have parameters no model can have: no config written for them")
    return 0 if sel.matched else 1


def _atlas_pareto(args) -> int:
    import numpy as np

    from springleg.io.atlas_query import PointConfigs, point_columns, point_rows, write_points_csv
    from springleg.io.runs import check_out, put
    from springleg.plots.atlas import pareto_figure
    from springleg.sweeps.atlas_query import pareto_front, parse_objectives, point_flags

    if args.out is not None:
        check_out(args.out)
    table = _atlas_table(args)
    objectives = parse_objectives(table, args.objectives)
    result = pareto_front(table, objectives)
    try:
        configs = PointConfigs(table, str(args.atlas))
    except SpringlegError:
        configs = None
    names = [o.name for o in objectives]
    columns = point_columns(table, first=names)
    group = result.group_axis
    out_flags, doc_fronts = [], []
    for front in result.fronts:
        clearance = configs.clearance(front.points) if configs is not None else None
        flags = point_flags(table, front.points, clearance=clearance, optima=len(front.points))
        rows = point_rows(table, front.points, columns)
        out_flags += flags
        doc_fronts.append((front, rows, flags))
    on_front = np.concatenate([f.points for f in result.fronts]).astype(int)
    words = ", ".join(o.words for o in objectives)
    if args.out is not None:
        args.out.mkdir(parents=True, exist_ok=True)
        put(
            args.out / "front.csv",
            lambda tmp: write_points_csv(tmp, table, on_front, columns, out_flags),
        )
        title = f"{Path(args.atlas).name}: Pareto fronts of the stable gaits"
        put(args.out / "pareto.png", lambda tmp: pareto_figure(table, result, tmp, title=title))
    if args.json:
        doc = {
            "atlas": str(args.atlas),
            "objectives": [{"name": o.name, "sense": o.sense} for o in objectives],
            "group_axis": group,
            "fronts": [
                {
                    "group": f.group or None,
                    "stable_gaits": f.candidates,
                    "left_out": f.missing,
                    "points": [
                        {
                            "point": row["point"],
                            "parameters": {a: row[a] for a in table.axes},
                            "values": {c: row[c] for c in columns[len(table.axes) + 1 :]},
                            "flags": list(fl),
                        }
                        for row, fl in zip(rows, flags, strict=True)
                    ],
                }
                for f, rows, flags in doc_fronts
            ],
        }
        print(_dumps(doc))
        return 0
    print(f"{Path(args.atlas).name}: Pareto front of the stable gaits over {words}")
    cols = ["point", *table.axes, *[n for n in names if n not in table.axes]]
    for front, rows, flags in doc_fronts:
        what = f"{group} {front.group}: " if group else ""
        line = (
            f"{what}{len(front.points):,} points on the front of {front.candidates:,} stable gaits"
        )
        if front.missing:
            line += f" ({front.missing:,} more left out: an objective missing)"
        print(line)
        if rows:
            _points_table("", [{c: r[c] for c in cols} for r in rows], cols, flags)
    for note in _flag_notes(out_flags):
        print(f"flag {note}")
    if args.out is not None:
        print(f"wrote {args.out}/front.csv, pareto.png")
    return 0


def _atlas_plot(args) -> int:
    import numpy as np

    from springleg.io.runs import put
    from springleg.plots._gait import writable
    from springleg.plots.atlas import parallel_figure, slice_figure
    from springleg.sweeps.atlas_query import atlas_slice, parallel_points, parse_objective

    if args.out.suffix.lower() != ".png":
        raise SpringlegError(f"--out {_label(args.out)}: give a .png file")
    writable(args.out)
    table = _atlas_table(args)
    name = Path(args.atlas).name
    if args.parallel:
        given = [
            o
            for o, v in (("--x", args.x), ("--y", args.y), ("--reduce", args.reduce))
            if v is not None
        ] + (["--fix"] if args.fix else [])
        if given:
            raise SpringlegError(
                f"--parallel draws every axis: leave out {', '.join(given)} (they make a slice)"
            )
        colour = parse_objective(table, args.var).name if args.var else None
        where = args.where if args.where is not None else "stable"
        sel = parallel_points(table, where, limit=args.lines)
        if not sel.matched:
            _say(f"{name}: no point meets {where!r}: no figure written")
            return 1
        put(
            args.out,
            lambda tmp: parallel_figure(
                table, sel.points, tmp, colour=colour, matched=sel.matched, where=where, title=name
            ),
        )
        print(
            f"wrote {args.out}: {len(sel.points):,} of the {sel.matched:,} points where "
            f"{where} in parallel coordinates"
        )
        return 0
    missing = [o for o, v in (("--x", args.x), ("--y", args.y), ("--var", args.var)) if v is None]
    if missing:
        raise SpringlegError(
            f"a slice needs {', '.join(missing)}: give --x AXIS --y AXIS --var NAME (or --parallel)"
        )
    fix = _pairs(args.fix, "fix", str)
    da = atlas_slice(table, args.x, args.y, args.var, fix=fix, reduce=args.reduce, where=args.where)
    if args.reduce is not None and not da.attrs["reduced"]:
        _say(
            f"warning: --reduce {args.reduce} ignored: every axis but --x and --y is fixed, "
            "so there is nothing to reduce"
        )
    filled = int(np.isfinite(np.asarray(da.values, dtype=float)).sum())
    if not filled:
        cond = f" where {args.where!r}" if args.where else ""
        _say(
            f"{name}: no cell of the slice of {da.name} over {args.x} and {args.y} has a "
            f"value{cond}: no figure written"
        )
        return 1
    units = {a: table.units(a) for a in table.axes}
    put(args.out, lambda tmp: slice_figure(da, tmp, title=name, units=units))
    how = ""
    if da.attrs["reduced"]:
        how = f", {da.attrs['reduce']} over {', '.join(da.attrs['reduced'])}"
    print(
        f"wrote {args.out}: {da.name} over {args.x} and {args.y}{how}; {filled} of {da.size} "
        "cells have a value"
    )
    return 0


def _add_part_command(sub) -> None:
    """``part``: the stress through stance of a C-leg of a material, and its drawing
    (springleg.design, springleg.io.part, springleg.plots.part)."""
    pt = sub.add_parser(
        "part",
        help="a C-leg as a part: stress through stance, mass, hip torque, DXF/SVG drawing",
        description="Check the config's C-leg ([leg] stiffness_law 'prbm' or 'elastica', with "
        "width and thickness) cut from a catalogued material: the peak bending stress through "
        "stance (its periodic gait's if one is found, else the stance from the config's "
        "initial state) against the material's fatigue strength over a safety factor, its mass "
        "and the hip torque; and draw the part at 1:1 in mm.  The leg takes the material's "
        "Young's modulus (said when it differs from the config's).",
        epilog="Writes stress.csv, moment.csv, moment.png, part.dxf, part.svg, leg.toml, "
        "summary.json and summary.md into --out.  " + _OUT_EPILOG,
    )
    _config_args(pt, "a config whose [leg] is a C-leg of width and thickness")
    pt.add_argument(
        "--material",
        required=True,
        help="the material's name in the catalogue (springleg.design.load_materials: fr4, "
        "cfrp, gfrp-ud, spring-steel, ti-6al-4v, delrin, nylon-pa66, al-7075-t6, polycarbonate, "
        "and those of --materials)",
    )
    pt.add_argument(
        "--materials",
        type=Path,
        default=None,
        help="a TOML file of materials merged over the shipped catalogue (default: none)",
    )
    pt.add_argument(
        "--safety-factor",
        type=_positive_number(""),
        default=2.0,
        help="allowable stress = endurance / this, >= 1 (default: 2)",
    )
    pt.add_argument(
        "--knockdown",
        type=_positive_number(""),
        default=0.25,
        help="endurance as this fraction of the static strength where the material has no "
        "fatigue value, in (0, 1] (default: 0.25)",
    )
    pt.add_argument(
        "--torque-limit",
        type=_positive_number("N m"),
        default=None,
        help="the hip motor's torque limit, N m (default: none, not checked)",
    )
    pt.add_argument(
        "--legs",
        type=_whole(1000),
        default=1,
        help="legs of the robot, for their share of its mass (default: 1)",
    )
    pt.add_argument(
        "--samples", type=_whole(10_001), default=121, help="samples of the stance (default: 121)"
    )
    pt.add_argument(
        "--holes", type=int, default=2, help="bolt holes on the hip's mounting tab (default: 2)"
    )
    pt.add_argument(
        "--hole-diameter",
        type=_positive_number("mm"),
        default=3.4,
        help="their diameter, mm (default: 3.4, the ISO 273 medium clearance of M3)",
    )
    pt.add_argument(
        "--hole-pitch",
        type=_positive_number("mm"),
        default=None,
        help="their centre distance, mm (default: 2.5 hole diameters)",
    )
    pt.add_argument("--out", type=_out_dir, required=True, help="folder for the files (see below)")
    pt.add_argument("--force", action="store_true", help=_FORCE_HELP)
    pt.add_argument("--json", action="store_true", help=_JSON_HELP)
    pt.add_argument("--progress", action="store_true", help=_PROGRESS_HELP_JSON)


def _part(args) -> int:
    import dataclasses

    from springleg.design import get_material, leg_stress, load_materials, part_outline
    from springleg.design.stress import with_material
    from springleg.engine.initial import InitialState
    from springleg.io.runs import check_out
    from springleg.legs import ElasticaLeg, PRBMLeg

    check_out(args.out)
    catalogue = load_materials(args.materials)
    material = get_material(args.material, catalogue)
    if args.safety_factor < 1.0:
        raise SpringlegError(f"--safety-factor must be >= 1, got {short(args.safety_factor)}")
    if args.knockdown > 1.0:
        raise SpringlegError(f"--knockdown must lie in (0, 1], got {short(args.knockdown)}")
    cfg = _load(args)
    leg = cfg.model.leg
    if not isinstance(leg, PRBMLeg | ElasticaLeg):
        raise SpringlegError(
            "part needs a C-leg built from its material: [leg] stiffness_law 'prbm' or "
            "'elastica' (with youngs_modulus, width and thickness)"
        )
    if leg.width is None or leg.thickness is None:
        raise SpringlegError("part needs [leg] width and thickness (not second_moment)")
    parallel = cfg.legs_in_parallel
    outline = part_outline(
        leg.radius,
        leg.thickness,
        leg.width / parallel,
        material=f"{material.name} ({material.description})",
        holes=args.holes,
        hole_diameter=args.hole_diameter * 1e-3,
        hole_pitch=None if args.hole_pitch is None else args.hole_pitch * 1e-3,
    )
    run_keys = _run_keys(
        args,
        (
            "material",
            "safety_factor",
            "knockdown",
            "torque_limit",
            "legs",
            "samples",
            "holes",
            "hole_diameter",
            "hole_pitch",
        ),
    )
    run_inputs = {"config": args.config, "materials": args.materials}
    _check_run(args, "part", run_keys, run_inputs)
    notes = []
    if parallel > 1:
        notes.append(
            f"the template's leg is {parallel} legs side by side ([leg] legs_in_parallel): "
            f"width, mass, moment and hip torque are one leg's ({leg.width / parallel * 1e3:.4g} "
            "mm wide)"
        )
    if abs(leg.youngs_modulus - material.youngs_modulus) > 1e-9 * material.youngs_modulus:
        notes.append(
            f"the leg takes {material.name}'s Young's modulus {material.youngs_modulus:.4g} Pa "
            f"(the config gives {leg.youngs_modulus:.4g} Pa)"
        )
    model = dataclasses.replace(cfg.model, leg=with_material(leg, material))
    with _bars(args) as bars:
        from springleg.analysis.fixedpoints import find_fixed_point

        bars("periodic gait", 0, 1)
        fp = find_fixed_point(model, _guess(cfg), jacobian="fd", settings=cfg.analysis_settings())
        bars("periodic gait", 1, 1)
        if fp.converged:
            initial, gait = InitialState(height=fp.apex_height, speed=fp.apex_speed), "periodic"
            notes.append(
                f"stance of the periodic gait (apex height {fp.apex_height:.6g} m, speed "
                f"{fp.apex_speed:.6g} m/s)"
            )
        else:
            initial, gait = cfg.initial, "initial"
            notes.append(f"no periodic gait found ({fp.message}): the stance from [initial]")
        res = leg_stress(
            model,
            material,
            initial,
            gait=gait,
            safety_factor=args.safety_factor,
            knockdown=args.knockdown,
            torque_limit=args.torque_limit,
            leg_count=args.legs,
            samples=args.samples,
            settings=cfg.settings,
            progress=bars,
            legs_in_parallel=parallel,
        )
    flags = _part_flags(model, res)
    doc = {**res.to_dict(), "notes": notes, "flags": flags}
    with _out_run(args, "part", run_keys, run_inputs) as run:
        written = _write_part(run, model, initial, material, outline, res, doc, parallel)
        run.complete()
    if args.json:
        print(_dumps(doc))
        return 0
    for line in notes:
        print(line)
    print(_part_line(res))
    for line in flags:
        _say(f"warning: {line}")
    print(f"wrote {args.out}/" + ", ".join(written))
    return 0


def _part_flags(model, res) -> list[str]:
    """The stress check's flags (``StressResult.flags``) in words: a degenerate stance, a
    peak at liftoff, samples whose contact problem did not converge."""
    from springleg.design.stress import SHORT_STANCE

    flags = []
    if "short_stance" in res.flags:
        flags.append(
            f"degenerate stance: {res.stance_time * 1e3:.3g} ms sweeping "
            f"{res.stance_share:.1%} of the leg's range (under {SHORT_STANCE:.0%}): a stance "
            "far from the leg's working load, its stress not a design value"
        )
    if "peak_at_liftoff" in res.flags:
        flags.append(
            "the peak stress is at liftoff: the stance ends while the leg is still loaded "
            f"(the leg turned {abs(math.degrees(res.leg_angle[-1] - res.leg_angle[0])):.3g} "
            "deg in stance)"
        )
    if "unsolved_samples" in res.flags:
        flags.append(f"{res.unsolved} samples of stance unsolved (left out of the peak)")
    return flags


def _part_line(res) -> str:
    if not math.isfinite(res.peak_stress):
        return f"{res.outcome.label}: {res.outcome.message}; leg mass {res.mass * 1e3:.4g} g"
    torque = (
        f"peak hip torque {res.peak_hip_torque:.4g} N m (motoring "
        f"{res.peak_motoring_torque:.4g}, braking {res.peak_braking_torque:.4g})"
    )
    if res.torque_limit is not None:
        torque += f" (limit {res.torque_limit:.4g})"
    return (
        f"{res.outcome.label}: peak stress {res.peak_stress / 1e6:.4g} MPa at "
        f"{res.peak_arc_length * 1e3:.4g} mm from the hip, {res.peak_time * 1e3:.4g} ms after "
        f"touchdown; allowable {res.allowable / 1e6:.4g} MPa ({res.allowable_basis}, safety "
        f"factor {res.safety_factor:g}), utilisation {res.utilisation:.3g}; leg mass "
        f"{res.mass * 1e3:.4g} g ({res.mass_share:.2%} of the robot); {torque}"
    )


def _write_part(run, model, initial, material, outline, res, doc, parallel=1) -> list[str]:
    from springleg.io import part as io_part
    from springleg.io.runs import put, write_text

    put(run.path("part.dxf"), lambda tmp: io_part.write_dxf(outline, tmp))
    write_text(run.path("part.svg"), io_part.svg_text(outline))
    write_text(
        run.path("leg.toml"),
        io_part.leg_toml_text(
            model,
            initial,
            material,
            comment="written by springleg part",
            legs_in_parallel=parallel,
        ),
    )
    write_text(run.path("summary.json"), _dumps(doc) + "\n")
    lines = ["# The leg as a part", "", _part_line(res), ""]
    lines += [f"- {n}" for n in doc["notes"]] + [f"- **{f}**" for f in doc["flags"]]
    lines += ["", "| quantity | value |", "|---|---|"]
    lines += [
        f"| {k} | {f'{v:.6g}' if isinstance(v, float) else ('-' if v is None else v)} |"
        for k, v in doc.items()
        if k not in ("notes", "flags")
    ]
    lines += ["", f"Material source: {material.source}", ""]
    write_text(run.path("summary.md"), "\n".join(lines))
    if res.time.size:
        put(run.path("stress.csv"), lambda tmp: io_part.write_stress_csv(res, tmp))
    if res.arc.size:
        from springleg.plots.part import moment_figure

        put(run.path("moment.csv"), lambda tmp: io_part.write_moment_csv(res, tmp))
        put(run.path("moment.png"), lambda tmp: moment_figure(res, tmp))
    names = ["part.dxf", "part.svg", "leg.toml", "summary.json", "summary.md"]
    if res.time.size:
        names.insert(0, "stress.csv")
    if res.arc.size:
        names[1:1] = ["moment.csv", "moment.png"]
    return names


def _add_design_command(sub) -> None:
    """``design``: the leg design search (springleg.design.search) and its report."""
    ds = sub.add_parser(
        "design",
        help="search C-leg designs (radius, section, material, controls) for a robot: the "
        "Pareto front, each chosen leg's leg.toml and drawing, a report",
        description="Search the design space of a spec (springleg.design.spec: the robot, "
        "the objectives, the constraints, the variables and their bounds) with pymoo, each "
        "design evaluated through its periodic gait, metrics and stress through stance on "
        "the template with the PRBM C-leg (or [design] leg_law).  Writes the front, and for "
        "each chosen design (the knee, the best per objective) a leg.toml that every command "
        "reads, checked by fixed-point's search, and its drawing.",
        epilog="Writes front.csv, front.png, evaluations.csv, report.md, report.html, "
        "summary.json and, per chosen design, DESIGN/leg.toml, part.dxf, part.svg, moment.png "
        "into --out.  Exit 1 when the front is empty (the files still written) or a front "
        "design's written config does not confirm it.  " + _RUN_EPILOG % "evaluations",
    )
    ds.add_argument("spec", type=Path, help="the design spec (TOML)")
    ds.add_argument("--out", type=_out_dir, required=True, help="folder for the files")
    ds.add_argument(
        "--budget",
        type=_whole(1_000_000),
        default=None,
        help="evaluations of the search (default: the spec's [search] budget, else 400)",
    )
    ds.add_argument(
        "--seed", type=int, default=None, help="the random seed (default: the spec's, else 1)"
    )
    ds.add_argument("--force", action="store_true", help=_FORCE_HELP)
    ds.add_argument("--progress", action="store_true", help=_PROGRESS_HELP_TEXT)


def _design(args) -> int:
    import time

    from springleg.design.search import run_design
    from springleg.design.spec import load_design_spec
    from springleg.io import design as io_design
    from springleg.io.runs import check_out
    from springleg.reproduce.spec import QUICK

    check_out(args.out)
    spec = load_design_spec(args.spec).with_search(budget=args.budget, seed=args.seed)
    from springleg.design import load_materials

    catalogue = load_materials(spec.materials_file)
    inputs = {"spec": args.spec}
    if spec.materials_file is not None:
        inputs["materials"] = spec.materials_file
    keys = ("budget", "seed")
    _check_run(args, "design", keys, inputs)
    t0 = time.perf_counter()
    with _out_run(args, "design", keys, inputs) as run:
        if run.finished and run.path("summary.json").is_file():
            doc = json.loads(run.path("summary.json").read_text(encoding="utf-8"))
        else:
            with _bars(args) as bars:
                result = run_design(spec, catalogue=catalogue, checkpoint=run, progress=bars)
                bars("Figure 10 legs", 0, 1)
                study = _design_study(spec)
                bars("Figure 10 legs", 1, 1)
                doc = io_design.write_design(
                    run,
                    result,
                    catalogue,
                    figures=_design_figures(),
                    study=study,
                    study_controls=(QUICK.sweep_rate, QUICK.touchdown_angle_deg),
                    progress=bars,
                )
            doc["seconds_total"] = time.perf_counter() - t0
            from springleg.io.runs import write_text

            write_text(run.path("summary.json"), _dumps(doc) + "\n")
            run.complete()
    counts = ", ".join(f"{k} {n}" for k, n in sorted(doc["outcomes"].items()))
    print(
        f"{doc['algorithm']}: {doc['evaluations']} designs evaluated (budget "
        f"{doc['spec']['budget']}, seed {doc['spec']['seed']}) in {doc['seconds']:.1f} s; "
        f"{counts}"
    )
    if not doc["front"]:
        dropped = len(doc.get("dropped", []))
        why = f", {dropped} dropped by their tolerance corners" if dropped else ""
        _say(
            f"no feasible design: the front is empty{why}; the run's files are in {args.out} "
            "(evaluations.csv says why each design failed)"
        )
        return 1
    for c in doc["chosen"]:
        m, x = c["metrics"], c["variables"]
        ok = "confirms it" if c["confirm"].get("confirmed") else "DOES NOT CONFIRM IT"
        print(
            f"{c['why']}: {x['material']}, r {x['radius'] * 1e3:.4g} mm, "
            f"w {x['width'] * 1e3:.3g} mm, t {x['thickness'] * 1e3:.3g} mm; speed "
            f"{_design_num(m['mean_speed'])} m/s, cost {_design_num(m['cost_of_transport'])}, "
            f"utilisation {_design_num(m['utilisation'])}; fixed-point on its leg.toml {ok}"
        )
    for c in doc["chosen"]:
        for f in c.get("flags", []) + c.get("corner_flags", []):
            _say(f"warning: {c['why']}: {f}")
    print(f"wrote {args.out}/front.csv, front.png, report.md, report.html, summary.json")
    unconfirmed = [i for i, ok in doc["front_confirmed"].items() if not ok]
    if unconfirmed:
        _say(
            f"warning: {len(unconfirmed)} of {len(doc['front_confirmed'])} front designs not "
            f"confirmed by their written config (evaluations {', '.join(unconfirmed)}; "
            "front.csv's confirmed column)"
        )
    bad = [c for c in doc["chosen"] if not c["confirm"].get("confirmed")]
    return 1 if bad or unconfirmed else 0


def _design_figures():
    """The design report's figures (springleg.plots), for springleg.io.design."""
    from springleg.io.design import DesignFigures
    from springleg.plots.design import front_figure
    from springleg.plots.part import moment_figure
    from springleg.plots.phase import phase_portraits

    return DesignFigures(front=front_figure, moment=moment_figure, gait=phase_portraits)


def _design_study(spec) -> dict:
    """Figure 10's legs (springleg.reproduce's template models) at the study's numbers."""
    from springleg.reproduce.compute import LEG_LABELS, STUDY_LEGS, gait, leg_models
    from springleg.reproduce.spec import QUICK

    out = {}
    legs = leg_models(QUICK, physical=False)
    for name in STUDY_LEGS:
        fp, met = gait(legs[name], QUICK.start)
        nan = math.nan
        out[LEG_LABELS[name]] = {
            "sweep_rate": float(legs[name].sweep_rate),
            "touchdown_angle_deg": math.degrees(legs[name].leg.touchdown_angle),
            "mean_speed": met.mean_speed if met else nan,
            "cost_of_transport": met.cost_of_transport if met else nan,
            "spectral_radius": met.spectral_radius if met else nan,
            "stable": bool(met.stable) if met else False,
            "apex_height": fp.apex_height if fp.converged else nan,
        }
    return out


def _design_num(x) -> str:
    return "-" if x is None or not math.isfinite(x) else f"{x:.4g}"  # None: a NaN read back


def _or_not(x: float) -> str:
    """A standard error for a line of text: ``not estimated`` in place of NaN."""
    return f"{x:.2g}" if math.isfinite(x) else "not estimated"


def _anchor_compare(args) -> int:
    from springleg.io.anchor import load_anchor_config
    from springleg.io.runs import check_out
    from springleg.sweeps.grid import parse_axis

    check_out(args.out)
    xa, ya = parse_axis(args.x), parse_axis(args.y)
    if xa.name == ya.name:
        raise SpringlegError(f"--x and --y are both {xa.name}: give two different parameters")
    if xa.num * ya.num > ANCHOR_COMPARE_POINTS:
        raise SpringlegError(
            f"a {xa.num} x {ya.num} grid is more than anchor-compare runs (at most "
            f"{ANCHOR_COMPARE_POINTS} points, about 0.2 s each): give fewer points"
        )
    acfg = load_anchor_config(args.config, overrides=args.overrides)
    cfg = acfg.config
    _WARNINGS.extend(cfg.warnings)
    note = cfg.unread("run", "strides", _NO_STRIDES % "anchor-compare")
    if note:
        _WARNINGS.append(note)
    from springleg.analysis.parameters import with_parameter
    from springleg.anchor.run import clocks_for

    clocks_for(cfg.model, acfg.params)  # the config's own clock
    for ax in (xa, ya):  # an impossible axis value (or clock) is refused before the runs
        for val in (ax.start, ax.stop):
            clocks_for(with_parameter(cfg.model, ax.name, val), acfg.params)
    seconds = args.seconds if args.seconds is not None else acfg.seconds
    args.seconds = seconds
    keys = _run_keys(args, ("x", "y", "identify", "seconds"))
    _check_run(args, "anchor-compare", keys, {"config": args.config})
    from springleg.anchor.compare import compare_grid, identify_anchor, study_regime
    from springleg.io.compare import compare_markdown, error_sentence, write_rows_csv
    from springleg.io.runs import atomic_open, put
    from springleg.plots.compare import compare_figure

    ident = regime = None
    with _bars(args) as bars:
        if args.identify:
            ident = identify_anchor(
                cfg.model,
                acfg.params,
                initial=cfg.initial,
                reference_seconds=seconds,
                extend=[["touchdown_angle_deg"]],
                progress=bars,
            )
        readings = None
        if ident is not None and ident.fit is not None and ident.fit.model is not None:
            readings = ident.readings(0)
        grid = compare_grid(
            cfg.model,
            acfg.params,
            cfg.initial,
            xa,
            ya,
            identified=readings,
            settings=cfg.analysis_settings(),
            progress=bars,
            seconds=seconds,
        )
        if readings is not None:
            regime = study_regime(ident.model(cfg.model), progress=bars)
    summary = {
        "x": xa.name,
        "y": ya.name,
        "points": len(grid.points),
        "anchor_outcomes": _counts(r["anchor_outcome"] for r in grid.rows()),
        "study_outcomes": _counts(r["study_outcome"] for r in grid.rows()),
        "errors_study": grid.errors("study"),
        "identified": readings,
        "axes_over_identified": list(grid.axes_over_identified),
        "errors_measures": "relative RMS over the points where both run; spectral_radius: "
        "the template's exact radius against the anchor's radius per stride of its apex map "
        "fitted to perturbed runs; decay: the template's exact radius against the anchor's "
        "measured shrink of a perturbation per stride",
        "anchor_flags": _counts(f for r in grid.rows() for f in r["anchor_flags"].split()),
    }
    if readings is not None:
        summary["identified_outcomes"] = _counts(r["identified_outcome"] for r in grid.rows())
        summary["errors_identified"] = grid.errors("identified")
        summary["identification_outcome"] = ident.outcome
        summary["regime"] = regime.points()[:10]
    elif ident is not None:
        summary["identification_outcome"] = ident.outcome
    title = f"{Path(args.config).name}: template against anchor"
    with _out_run(args, "anchor-compare", keys, {"config": args.config}) as run:
        write_rows_csv(grid.rows(), run.path("compare.csv"))
        with atomic_open(run.path("compare.md")) as fh:
            fh.write(compare_markdown(grid))
        put(run.path("compare.png"), lambda tmp: compare_figure(grid, tmp, title))
        if ident is not None:
            with atomic_open(run.path("identification.json")) as fh:
                fh.write(_dumps(ident.to_dict()) + "\n")
            write_rows_csv(ident.table(), run.path("identification.csv"))
        if regime is not None:
            write_rows_csv(regime.points(), run.path("regime.csv"))
        with atomic_open(run.path("summary.json")) as fh:
            fh.write(_dumps(summary) + "\n")
        run.complete()
    both = sum(
        r["anchor_outcome"] == "periodic" and r["study_outcome"] == "periodic" for r in grid.rows()
    )
    if args.json:
        print(_dumps(summary))
    else:
        print(
            f"{len(grid.points)} points: anchor {summary['anchor_outcomes']}, template "
            f"(study's readings) {summary['study_outcomes']}"
        )
        if ident is not None and ident.fit is not None:
            f = ident.fit
            parts = [
                f"{n} {e:.4g} +- {_or_not(s)} (jackknife {_or_not(j)}) {u}"
                for n, e, s, j, u in zip(
                    f.names,
                    f.estimates,
                    f.standard_errors,
                    ident.jackknife[0],
                    f.units,
                    strict=True,
                )
            ]
            print(f"identified ({ident.outcome}): " + "; ".join(parts))
        over = grid.axes_over_identified
        if over:
            print(
                f"the identified template takes the axis's value of {', '.join(over)} at each "
                "point, the identified value of the other readings"
            )
        for label in ("study", "identified") if readings is not None else ("study",):
            print(error_sentence(grid, label))
        if regime is not None:
            pts = regime.points()
            if pts:
                p = pts[0]
                print(
                    f"robot's regime ({len(pts)} points): best at touchdown "
                    f"{p['touchdown_angle_deg']:.3g} deg, sweep rate {p['sweep_rate']:.3g} rad/s: "
                    f"{p['speed']:.3f} m/s, apex {p['apex_height']:.4f} m"
                )
            else:
                print("robot's regime: no point of the search runs as the robot does")
        extra = ", identification.json, identification.csv, regime.csv" if ident else ""
        print(f"wrote {args.out}/compare.csv, compare.md, compare.png, summary.json{extra}")
    return 0 if both else 1


ANCHOR_COMPARE_POINTS = 400


def _counts(items) -> dict:
    out: dict = {}
    for x in items:
        out[x] = out.get(x, 0) + 1
    return out


# ---------------------------------------------------------------------------- atlas

_ATLAS_EPILOG = (
    "The store is written chunk by chunk as the work completes.  Interrupted (Ctrl-C, "
    "SIGTERM, kill -9), the same command computes only the chunks missing; the finished "
    "store is the one an uninterrupted run writes.  A store of another spec, base config or "
    "chunk shape is refused; --force replaces it.  " + _EXIT_CODES
)


def _chunk_sizes(text: str) -> dict[str, int]:
    """``NAME=N[,NAME=N]`` -> {axis: values per chunk} (an argparse type)."""
    out = {}
    for part in text.split(","):
        name, sep, num = part.partition("=")
        try:
            n = int(num)
        except ValueError:
            n = 0
        if not sep or not name.strip() or n < 1:
            raise argparse.ArgumentTypeError(
                f"must read NAME=N[,NAME=N] with N a whole number >= 1, got {short(text)}"
            )
        out[name.strip()] = n
    return out


def _add_atlas_commands(sub) -> None:
    a = sub.add_parser(
        "atlas",
        help="the design atlas: periodic gaits over an N-D grid, in a zarr store",
        description="Build an atlas over the axes of a spec (atlas run; docs/atlas.md), and ask "
        "it: the best points, Pareto fronts, slices (query, pareto, plot; docs/atlas-query.md).",
    )
    asub = a.add_subparsers(dest="atlas_command", metavar="ACTION", parser_class=_Parser)
    r = asub.add_parser(
        "run",
        help="compute an atlas into a zarr store (resumable)",
        epilog=_parameter_list() + "\n\n" + textwrap.fill(_ATLAS_EPILOG, 79),
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    r.add_argument("spec", help="the atlas spec (TOML: base config, [axes], [legs.NAME])")
    r.add_argument("--out", type=_out_dir, required=True, help="the store, e.g. atlas.zarr")
    r.add_argument("--force", action="store_true", help="replace a store of another spec")
    r.add_argument(
        "--executor",
        choices=("serial", "processes", "dask"),
        default="serial",
        help="where the chunks run: this process, a pool of processes, or a dask.distributed "
        "cluster (default: serial)",
    )
    r.add_argument(
        "--workers",
        type=_positive_int,
        default=None,
        help="threads (serial), processes, or workers of a local dask cluster (default: "
        "one per core)",
    )
    r.add_argument(
        "--scheduler",
        default=None,
        help="dask only: 'local' for a LocalCluster of --workers processes, or a running "
        "scheduler's address such as tcp://host:8786 (default: local)",
    )
    r.add_argument(
        "--chunk",
        type=_chunk_sizes,
        default=None,
        help="values per chunk along named axes, NAME=N[,NAME=N], over the spec's [search] "
        "chunk (default: about 2048 points a chunk, the last axis first)",
    )
    r.add_argument("--progress", action="store_true", help=_PROGRESS_HELP_TEXT)
    _add_atlas_ask_commands(asub)


def _atlas(args) -> int:
    if args.atlas_command is None:
        raise SpringlegError(
            "atlas needs an action: run, query, pareto or plot (springleg atlas ACTION --help)"
        )
    return ATLAS_COMMANDS[args.atlas_command](args)


def _atlas_run(args) -> int:
    from springleg.io.atlas import open_store, read_spec
    from springleg.sweeps.atlas import check_run, run_atlas

    spec = read_spec(args.spec, chunk=args.chunk)
    _WARNINGS.extend(spec.warnings)
    check_run(args.executor, args.workers, args.scheduler)
    cores = os.cpu_count() or 1
    if args.executor == "processes" and args.workers and args.workers > cores:
        _WARNINGS.append(
            f"--workers {args.workers} is more than this machine's {cores} cores: the "
            "processes share them (the pool is also capped at the run's task count)"
        )
    store = open_store(args.out, spec, force=args.force)
    done = store.done()
    if len(done) == spec.n_chunks and store.complete:
        _say(f"{args.out} holds this atlas, finished: nothing to redo (--force runs it again)")
    elif done:
        _say(f"resuming {args.out}: {len(done)} of {_plural(spec.n_chunks, 'chunk')} done")
    with _bars(args) as bars:
        stats = run_atlas(
            spec,
            store.write,
            done=done,
            executor=args.executor,
            workers=args.workers,
            scheduler=args.scheduler,
            progress=bars,
        )
    info = store.finish()
    print(
        f"wrote {args.out}: {info['points']:,} points, {info['found_share']:.1%} with a gait, "
        f"{info['stable_share']:.1%} stable; seeds {info['seed_neighbour_share']:.1%} "
        f"neighbour, {info['seed_mesh_share']:.1%} mesh"
        + (
            f"; {info['skipped_points']:,} impossible points skipped (not in the shares)"
            if info["skipped_points"]
            else ""
        )
    )
    if stats.chunks:
        print(_atlas_timing(stats))
    return 0


def _atlas_timing(stats) -> str:
    """The run's times on one line: the start-up, the computing and its rates."""
    points = stats.points
    rate = points / stats.wall if stats.wall > 0 else math.nan
    steady = (
        f", {stats.steady:,.0f} points/s while every worker computed"
        if math.isfinite(stats.steady) and stats.executor != "serial"
        else ""
    )
    where = (
        f"in this process on {_plural(stats.workers, 'thread')}"
        if stats.executor == "serial"
        else f"on {_plural(stats.workers, 'worker')}"
    )
    return (
        f"computed {points:,} points in {_secs(stats.wall)} s ({rate:,.0f} points/s{steady}; "
        f"{_secs(stats.cpu)} processor-s, {_plural(stats.tasks, 'task')} {where}) after a "
        f"start-up of {_secs(stats.startup)} s (kernels loaded, workers started)"
    )


def _secs(t: float) -> str:
    """Seconds to a tenth, or to two significant digits below a second (a small atlas
    computes in hundredths: "0.0" would read as no time at all)."""
    if t >= 1.0:
        return f"{t:.1f}"
    return f"{t:.2g}" if t >= 1e-3 else f"{t:.3f}"


ATLAS_COMMANDS = {
    "run": _atlas_run,
    "query": _atlas_query,
    "pareto": _atlas_pareto,
    "plot": _atlas_plot,
}


RESUMABLE = ("stability-map", "continue", "reproduce", "atlas", "design")

COMMANDS = {
    "simulate": _simulate,
    "fixed-point": _fixed_point,
    "fixed-points": _fixed_points,
    "continue": _continue,
    "stability-map": _stability_map,
    "elastica": _elastica,
    "prbm": _prbm,
    "reproduce": _reproduce,
    "leg-stiffness": _leg_stiffness,
    "animate": _animate,
    "gait-plots": _gait_plots,
    "identify": _identify,
    "anchor": _anchor,
    "anchor-compare": _anchor_compare,
    "crosscheck": _crosscheck,
    "atlas": _atlas,
    "part": _part,
    "design": _design,
}


def _one_line(exc: Exception) -> str:
    """The message on one line, without a prefix the message may already carry."""
    text = " ".join(str(exc).split())
    for prefix in ("springleg: error: ", "springleg: ", "error: "):
        if text.startswith(prefix):
            text = text[len(prefix) :]
    return text


class _Terminated(KeyboardInterrupt):
    """SIGTERM, raised like Ctrl-C so that the same clean-up runs (workers stopped, files
    whole, chunks kept)."""


def _on_sigterm(signum, frame):
    raise _Terminated


@contextlib.contextmanager
def _sigterm_raises():
    import signal
    import threading

    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = signal.signal(signal.SIGTERM, _on_sigterm)
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, previous)


def _closed_stdout() -> int:
    """stdout closed by its reader (``| head``): end quietly with 141 (128 + SIGPIPE), as a
    command killed by the pipe does; stdout goes to the null device so that the
    interpreter's last flush says nothing."""
    import os

    try:
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
    except (OSError, ValueError):
        pass
    return 141


# the system's errors that concern a file even where they name none
_FILE_ERRORS = (FileNotFoundError, FileExistsError, IsADirectoryError, NotADirectoryError,
                PermissionError)  # fmt: skip


def main(argv: list[str] | None = None) -> int:
    """Entry point; returns the exit code (0 result, 1 no gait found, 2 bad input, 130
    interrupted by SIGINT, 143 by SIGTERM, 141 stdout closed by its reader)."""
    parser = build_parser()
    args = None
    try:
        with _sigterm_raises():
            args = parser.parse_args(argv)
            if args.command is None:
                parser.print_help()
                return 2
            _WARNINGS.clear()
            code = COMMANDS[args.command](args)
            _flush_warnings()
            sys.stdout.flush()  # a closed pipe is found here, not at the interpreter's exit
            return code
    except _UsageError as exc:
        print(f"springleg: error: {_one_line(exc)} (see 'springleg --help')", file=sys.stderr)
        return 2
    except SpringlegError as exc:
        _WARNINGS.clear()
        print(f"springleg: error: {_one_line(exc)}", file=sys.stderr)
        return 2
    except OSError as exc:
        if isinstance(exc, BrokenPipeError) and exc.filename is None:
            return _closed_stdout()
        # the last net: a file that could not be written (or read) is one line naming it;
        # another failure of the system (a network's, a timeout) is one line saying what
        _flush_warnings()
        if exc.filename is None and not isinstance(exc, _FILE_ERRORS):
            print(f"springleg: error: {type(exc).__name__}: {_one_line(exc)}", file=sys.stderr)
            return 2
        where = f"{exc.filename}: " if exc.filename else ""
        print(
            f"springleg: error: cannot write or read {where}{exc.strerror or exc}; give a "
            "path you can write",
            file=sys.stderr,
        )
        return 2
    except KeyboardInterrupt as exc:
        from springleg.engine.kernels import abandon_compiles

        abandon_compiles()  # an interrupted run does not wait at exit for a compile
        # only the commands that record chunks resume; the others redo their work
        resumable = getattr(args, "out", None) is not None and args.command in RESUMABLE
        print(
            "springleg: interrupted" + ("; rerun the same command to resume" if resumable else ""),
            file=sys.stderr,
        )
        return 143 if isinstance(exc, _Terminated) else 130
    return 2


if __name__ == "__main__":
    raise SystemExit(main())
