"""The ``hooksim`` command line.

Subcommands live in ``hooksim_core.commands.<area>``: each module has ``register(subparsers)``, which adds its
parsers with ``handler=<function(args) -> int>``; the shared argument helpers are here.
A :class:`~hooksim_core.errors.HooksimError` is printed as ``hooksim: error: <message>`` with exit code 2;
anything else is a bug and keeps its traceback.
"""

from __future__ import annotations

import argparse
import importlib
import json
import math
import sys
import warnings
from collections.abc import Sequence
from importlib.metadata import entry_points
from typing import TYPE_CHECKING, TextIO

from hooksim_core import __version__
from hooksim_core.errors import HooksimError
from hooksim_core.model.description import Lift

if TYPE_CHECKING:
    from hooksim_core.case_study import VesselData

# One module per area under hooksim_core/commands/, in the order of `hooksim --help`.
COMMAND_MODULES = ("dynamics", "hydrostatics", "hydro", "seaway", "analysis")


def print_json(obj: object) -> None:
    """Print JSON (no NaN: a missing number is null)."""
    json.dump(obj, sys.stdout, indent=2, allow_nan=False)
    sys.stdout.write("\n")


def finite_float(text: str) -> float:
    """argparse type: a finite float."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"must be finite, got {text!r}")
    return value


def positive_float(text: str) -> float:
    """argparse type: a finite float > 0."""
    value = finite_float(text)
    if value <= 0:
        raise argparse.ArgumentTypeError(f"must be > 0, got {text!r}")
    return value


def add_description_args(parser: argparse.ArgumentParser) -> None:
    """--vessel and --lift, shared by every command that simulates."""
    parser.add_argument(
        "--vessel", metavar="FILE", help="vessel file (hooksim-vessel/1 TOML); default: the case-study vessel"
    )
    parser.add_argument(
        "--lift", metavar="FILE", help="lift file (hooksim-lift/1 TOML); default: the case-study lift"
    )


def load_descriptions(args: argparse.Namespace) -> tuple[VesselData, Lift]:
    """The vessel (with its hull and response) and the lift named by --vessel/--lift (default: the case
    study), checked against each other."""
    from hooksim_core.case_study import load_descriptions as load

    return load(args.vessel, args.lift)


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="hooksim",
        description=(
            "Fast sea-keeping simulation of a heavy-lift ship with a freely suspended crane load "
            "(Hatecke et al., OMAE 2014). SI units throughout; angles in degrees at this interface."
        ),
    )
    parser.add_argument("--version", action="version", version=f"hooksim {__version__}")
    parser.set_defaults(handler=None)
    sub = parser.add_subparsers(title="commands", metavar="COMMAND")
    for name in COMMAND_MODULES:
        importlib.import_module(f"hooksim_core.commands.{name}").register(sub)
    # Commands of other packages (the ROS nodes and MCAP tools of hooksim_ros) come in through entry points,
    # so that the core never imports them; their modules import rclpy only when a command runs.
    for entry in entry_points(group="hooksim.commands"):
        entry.load()(sub)
    return parser


def _show_warning(
    message: Warning | str,
    category: type[Warning],
    filename: str,
    lineno: int,
    file: TextIO | None = None,
    line: str | None = None,
) -> None:
    """Warnings as one line for the user (the source line is for developers)."""
    print(f"hooksim: warning: {message}", file=sys.stderr if file is None else file)


def main(argv: Sequence[str] | None = None) -> int:
    return run(build_parser(), argv)


def run(parser: argparse.ArgumentParser, argv: Sequence[str] | None = None) -> int:
    """Parse ``argv`` and call the chosen handler; user errors (and files that cannot be read or written)
    become one line and exit code 2."""
    warnings.showwarning = _show_warning
    args = parser.parse_args(argv)
    if args.handler is None:
        parser.print_help()
        return 0
    try:
        return int(args.handler(args) or 0)
    except HooksimError as exc:
        print(f"hooksim: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("hooksim: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:  # the reader went away (hooksim ... | head): nothing left to say
        sys.stderr.close()
        return 0
    except OSError as exc:  # a file named on the command line cannot be read or written
        where = f"{exc.filename}: " if exc.filename else ""
        print(f"hooksim: error: {where}{exc.strerror or exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
