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
    "offhighway.surrogate.cli",
    "offhighway.analysis.cli",
    "offhighway.tilt.cli",
    "offhighway.validation.cli",
    "offhighway.compare.cli",
    "offhighway.study.cli",
    "offhighway.fmu.cli",
)


class _Parser(argparse.ArgumentParser):
    """argparse with one-line errors: ``offhighway kc: error: argument --travel: ...`` and a
    pointer to ``--help`` instead of the whole usage block."""

    def error(self, message: str):
        self.exit(2, f"{self.prog}: error: {message} (see {self.prog} --help)\n")


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(
        prog="offhighway",
        description="Off-highway vehicle dynamics: multibody reference, real-time model, validation.")
    parser.add_argument("--version", action="version", version=f"offhighway {__version__}")
    parser.add_argument("--dry-run", action="store_true",
                        help="check the command's arguments and output paths, then stop without running it")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for name in COMMAND_MODULES:
        try:
            module = importlib.import_module(name)
        except ModuleNotFoundError as exc:
            if exc.name == name:   # that subpackage has no commands yet
                continue
            raise
        module.register(sub)
    _add_dry_run(sub)
    return parser


def _add_dry_run(subparsers) -> None:
    """``--dry-run`` after the command too (``offhighway validate ... --dry-run``)."""
    for p in set(subparsers.choices.values()):
        p.add_argument("--dry-run", action="store_true", default=argparse.SUPPRESS,
                       help="check the arguments and output paths, then stop without running")
        p.set_defaults(command_prog=p.prog)
        for action in p._actions:
            if isinstance(action, argparse._SubParsersAction):
                _add_dry_run(action)


def _exit_on_sigterm(signum, frame):
    """SIGTERM (a scheduler's or a user's kill): leave through SystemExit, so that every output
    being written removes its temporary file."""
    raise SystemExit(128 + signum)


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:            # a rejected argument (status 2), --help, --version (0)
        return exc.code if isinstance(exc.code, int) else 2
    if not getattr(args, "func", None):
        parser.print_help()
        return 2
    if args.dry_run:
        print(f"{getattr(args, 'command_prog', 'offhighway')}: arguments checked, nothing run (--dry-run)")
        return 0
    import signal
    try:
        previous = signal.signal(signal.SIGTERM, _exit_on_sigterm)
    except ValueError:                   # not the main thread (main() called from a thread)
        previous = None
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
    finally:
        if previous is not None:         # main() embedded in a process: give its handler back
            signal.signal(signal.SIGTERM, previous)


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
