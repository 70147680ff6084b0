"""Command line: ``springleg simulate CONFIG.toml [--strides N] [--json] [--out DIR]``.

A thin layer: it parses, calls the library, and maps errors to exit codes (0 success, 2 bad
input, with one line on stderr).  A run that falls is a result (exit 0), reported by outcome.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

from springleg import __version__
from springleg.errors import SpringlegError


class _Parser(argparse.ArgumentParser):
    def error(self, message: str):  # one line, exit code 2
        raise _UsageError(message)


class _UsageError(Exception):
    pass


def _positive_int(text: str) -> int:
    try:
        n = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be a whole number, got {text!r}") from None
    if n < 1:
        raise argparse.ArgumentTypeError(f"must be >= 1, got {n}")
    return n


def build_parser() -> argparse.ArgumentParser:
    p = _Parser(prog="springleg", description="Spring-mass models of running robot legs.")
    p.add_argument("--version", action="version", version=f"springleg {__version__}")
    sub = p.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    s = sub.add_parser("simulate", help="run strides from a config's initial state")
    s.add_argument("config", help="TOML config file")
    s.add_argument(
        "--strides",
        type=_positive_int,
        default=None,
        help="strides to run (default: [run] strides, or 50)",
    )
    s.add_argument("--json", action="store_true", help="print one JSON object on stdout")
    s.add_argument(
        "--out",
        type=Path,
        default=None,
        help="folder for strides.csv, trajectory.csv and figure4.png",
    )
    return p


def _finite(obj):
    """Replace non-finite floats by None so that the JSON is standard."""
    if isinstance(obj, float):
        return obj if math.isfinite(obj) else None
    if isinstance(obj, dict):
        return {k: _finite(v) for k, v in obj.items()}
    if isinstance(obj, list):
        return [_finite(v) for v in obj]
    return obj


def _table(result) -> None:
    from rich.console import Console
    from rich.table import Table

    t = Table(title=f"{result.model.type_name} SLIP, {result.n_strides} strides")
    for col in (
        "stride",
        "apex height (m)",
        "apex speed (m/s)",
        "energy (J)",
        "stance (s)",
        "flight (s)",
        "stance ended by",
    ):
        t.add_column(col, justify="right")
    s = result.strides
    for i in range(result.n_strides):
        t.add_row(
            str(i + 1),
            f"{s['apex_height'][i]:.6f}",
            f"{s['apex_speed'][i]:.6f}",
            f"{s['energy'][i]:.6f}",
            f"{s['stance_time'][i]:.5f}",
            f"{s['flight_time'][i]:.5f}",
            s["liftoff_event"][i],
        )
    con = Console()
    con.print(t)
    con.print(f"outcome: [bold]{result.outcome.label}[/bold] ({result.outcome.message})")


def _simulate(args) -> int:
    from springleg.engine.simulate import simulate
    from springleg.io.config import load_config

    cfg = load_config(args.config)
    n = args.strides or cfg.strides
    result = simulate(cfg.model, cfg.initial, n, settings=cfg.settings, dense=args.out is not None)
    if args.out is not None:
        from springleg.io.output import write_strides_csv, write_trajectory_csv
        from springleg.plots.figures import apex_series, figure4

        try:
            args.out.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise SpringlegError(
                f"cannot create output folder {args.out}: {exc.strerror}"
            ) from None
        write_strides_csv(result, args.out / "strides.csv")
        write_trajectory_csv(result, args.out / "trajectory.csv")
        figure4(result, args.out / "figure4.png", title=Path(args.config).name)
        if result.n_strides:
            apex_series(result, args.out / "apex.png", title=Path(args.config).name)
    if args.json:
        print(json.dumps(_finite(result.to_dict())))
    else:
        _table(result)
        if args.out is not None:
            print(f"wrote {args.out}/strides.csv, trajectory.csv, figure4.png")
    return 0


def main(argv: list[str] | None = None) -> int:
    """Entry point; returns the exit code."""
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
        if args.command is None:
            parser.print_help()
            return 2
        if args.command == "simulate":
            return _simulate(args)
    except _UsageError as exc:
        print(f"springleg: error: {exc} (see 'springleg --help')", file=sys.stderr)
        return 2
    except SpringlegError as exc:
        print(f"springleg: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("springleg: interrupted", file=sys.stderr)
        return 130
    return 2


if __name__ == "__main__":
    raise SystemExit(main())
