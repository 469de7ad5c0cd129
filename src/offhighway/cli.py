"""The ``offhighway`` command.  Each subcommand is a thin layer over one library call.

Subcommands are contributed by the subpackages: each listed module defines
``register(subparsers)`` which adds its parsers and sets ``func`` on them
(``func(args) -> int`` exit status).
"""
from __future__ import annotations

import argparse
import importlib
import sys

from . import __version__
from .errors import OffhighwayError

#: modules contributing subcommands, in help order
COMMAND_MODULES = (
    "offhighway.vehicle.cli",
    "offhighway.tire.cli",
    "offhighway.road.cli",
    "offhighway.kinematics.cli",
    "offhighway.simulate_cli",
    "offhighway.strut_cli",
    "offhighway.analysis.cli",
    "offhighway.validation.cli",
    "offhighway.study.cli",
)


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="offhighway",
        description="Off-highway vehicle dynamics: multibody reference, real-time model, validation.")
    parser.add_argument("--version", action="version", version=f"offhighway {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for name in COMMAND_MODULES:
        try:
            module = importlib.import_module(name)
        except ModuleNotFoundError as exc:
            if exc.name == name:   # that subpackage has no commands yet
                continue
            raise
        module.register(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    if not getattr(args, "func", None):
        parser.print_help()
        return 2
    try:
        return int(args.func(args) or 0)
    except OffhighwayError as exc:
        print(f"offhighway: error: {exc}", file=sys.stderr)
        return 2
    except BrokenPipeError:              # output piped into `head` & co.: stop quietly
        import os
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
