"""Command line: ``swimrs demo`` (the main job), ``swimrs simulate CONFIG.toml``,
``swimrs scan CONFIG.toml`` (Monte Carlo rank scan), ``swimrs animate CONFIG.toml``,
``swimrs optimize CONFIG.toml`` (optimal gait), ``swimrs plan CONFIG.toml`` (point-to-point
motion) and ``swimrs paper-report``.

Each configuration command has one declarative schema in :data:`SCHEMAS` (see
:mod:`swimrs._schema`); a configuration is validated against it before any work, and the readers
take the validated table, every default filled in. The package: the schemas
(:mod:`.schemas`, shared with :mod:`swimrs.testing`), the builders from a configuration to a
model (:mod:`.build`), the runners (:mod:`.run`) and their output (:mod:`.output`), the demo
(:mod:`.demo_job`); here, the argument parser and :func:`main`.

Example
-------
>>> from swimrs import cli
>>> sorted(cli.SCHEMAS)
['animate', 'optimize', 'plan', 'scan', 'simulate']
>>> cli.main(["simulate", "no-such-file.toml"])  # one line on standard error, exit status 2
2
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence

from .. import __version__
from .._core import SwimrsError
from . import output
from .demo_job import DEMO_CONFIG, demo
from .run import run_animate, run_config, run_optimize, run_paper_report, run_plan, run_scan
from .schemas import (
    GAIT,
    MAX_OUTPUT_TIMES,
    MAX_SCAN_STATES,
    MODEL,
    OPTIMIZE,
    PLAN,
    SCHEMAS,
    SIMULATION,
    SWIMMER,
)

__all__ = [
    "DEMO_CONFIG",
    "EXIT_STATUS",
    "GAIT",
    "MAX_OUTPUT_TIMES",
    "MAX_SCAN_STATES",
    "MODEL",
    "OPTIMIZE",
    "PLAN",
    "SCHEMAS",
    "SIMULATION",
    "SWIMMER",
    "demo",
    "main",
    "run_animate",
    "run_config",
    "run_optimize",
    "run_paper_report",
    "run_plan",
    "run_scan",
]

EXIT_STATUS = """exit status:
  0    success
  2    a bad command line or configuration, or an error swimrs raised during the run: one
       line "swimrs: error: ..." on standard error, and no output file or folder is left
  130  interrupted (Ctrl-C); what the run had written is removed
A traceback (any other status) is a bug in swimrs: please report it."""


def _one_line(e: BaseException) -> str:
    return " ".join(str(e).split()) or type(e).__name__


def _given(out: str | None) -> str | None:
    """``--out`` checked (an empty string is refused, not read as "not given")."""
    return None if out is None else str(output.out_path(out, ""))


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``swimrs`` command (exit status: see ``EXIT_STATUS``)."""
    raw = argparse.RawDescriptionHelpFormatter
    parser = argparse.ArgumentParser(
        prog="swimrs", description=__doc__.split("\n\n")[0], epilog=EXIT_STATUS, formatter_class=raw
    )
    parser.add_argument("--version", action="version", version=f"swimrs {__version__}")
    sub = parser.add_subparsers(dest="command", required=True)
    d = sub.add_parser("demo", help="the Mason-Burdick swimmer: matrices, strokes, figures")
    d.add_argument("--out", default="swimrs-demo", help="folder for the figures")
    for name, what, out_help in (
        ("simulate", "simulate the swimmer of a TOML configuration", "output folder"),
        ("scan", "Monte Carlo Lie-bracket rank scan of a TOML configuration", "output .npz"),
        ("animate", "animate the swimmer of a TOML configuration", "output .gif or .mp4"),
        ("optimize", "the optimal gait of a TOML configuration", "output folder"),
        ("plan", "plan a point-to-point motion of a TOML configuration", "output folder"),
    ):
        schema = SCHEMAS[name]
        c = sub.add_parser(
            name,
            help=what,
            description=f"{what} ({schema.help}).",
            epilog=f"configuration keys:\n{schema.describe()}\n\n{EXIT_STATUS}",
            formatter_class=raw,
        )
        c.add_argument("config")
        c.add_argument("--out", default=None, help=f"{out_help} (default: the config's)")
    r = sub.add_parser("paper-report", help="check the paper's controllability claims")
    r.add_argument("--out", default="report.md", help="Markdown file to write")
    r.add_argument("--quick", action="store_true", help="fewer sampled states (a smoke run)")
    args = parser.parse_args(argv)
    try:
        if args.command == "demo":
            return demo(str(output.out_path(args.out, "swimrs-demo")))
        if args.command == "simulate":
            run_config(args.config, _given(args.out))
        elif args.command == "scan":
            run_scan(args.config, _given(args.out))
        elif args.command == "animate":
            run_animate(args.config, _given(args.out))
        elif args.command == "optimize":
            run_optimize(args.config, _given(args.out))
        elif args.command == "plan":
            run_plan(args.config, _given(args.out))
        elif args.command == "paper-report":
            run_paper_report(str(output.out_path(args.out, "report.md")), args.quick)
    except SwimrsError as e:
        print(f"swimrs: error: {_one_line(e)}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("swimrs: interrupted", file=sys.stderr)
        return 130
    return 0
