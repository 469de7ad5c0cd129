"""The ``offhighway`` command: its own layer, above every physics package (none imports it).

One module per verb group, listed in :data:`VERB_MODULES`; each defines
``register(subparsers)``, which adds its parsers and sets ``func`` on them (``func(args) -> int``
exit status).  Every verb is a thin layer over one library call.  The conventions every verb
keeps (the library's defaults, ``--json [OUT]``, ``wrote PATH`` on stderr, the exit statuses) are
``docs/cli.md``'s and ``tests/test_cli_conventions.py`` checks them over every verb.
"""

from __future__ import annotations

import argparse
import importlib
import sys

from .. import __version__
from ..errors import OffhighwayError, SimulationError

#: the verb modules, in help order; a verb group is one line here
VERB_MODULES = (
    "offhighway.cli.vehicle",
    "offhighway.cli.tire",
    "offhighway.cli.road",
    "offhighway.cli.maneuver",
    "offhighway.cli.kc",
    "offhighway.cli.simulate",
    "offhighway.cli.strut",
    "offhighway.cli.surrogate",
    "offhighway.cli.stability",
    "offhighway.cli.stability_angle",
    "offhighway.cli.validate",
    "offhighway.cli.compare",
    "offhighway.cli.study",
    "offhighway.cli.fmu",
)

#: exit statuses (docs/cli.md): done, a check that did not pass, bad input, a model that failed at run time
EXIT_OK, EXIT_FAIL, EXIT_BAD_INPUT, EXIT_RUN_FAILED = 0, 1, 2, 3


class _Parser(argparse.ArgumentParser):
    """argparse with one-line errors: ``offhighway kc: error: argument --travel: ...`` and a
    pointer to ``--help`` instead of the whole usage block."""

    def error(self, message: str):
        self.exit(2, f"{self.prog}: error: {message} (see {self.prog} --help)\n")


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(
        prog="offhighway", description="Off-highway vehicle dynamics: multibody reference, real-time model, validation."
    )
    parser.add_argument("--version", action="version", version=f"offhighway {__version__}")
    parser.add_argument(
        "--dry-run",
        action="store_true",
        help="check the command's arguments and output paths, then stop without running it",
    )
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for name in VERB_MODULES:
        importlib.import_module(name).register(sub)
    _add_dry_run(sub)
    return parser


def _add_dry_run(subparsers) -> None:
    """``--dry-run`` after the command too (``offhighway validate ... --dry-run``)."""
    for p in set(subparsers.choices.values()):
        p.add_argument(
            "--dry-run",
            action="store_true",
            default=argparse.SUPPRESS,
            help="check the arguments and output paths, then stop without running",
        )
        p.set_defaults(command_prog=p.prog)
        for action in p._actions:
            if isinstance(action, argparse._SubParsersAction):
                _add_dry_run(action)


def _exit_on_sigterm(signum, frame):
    """SIGTERM (a scheduler's or a user's kill): leave through SystemExit, so that every output
    being written removes its temporary file."""
    raise SystemExit(128 + signum)


def _one_line(exc: BaseException) -> str:
    """An error's message on one line (a solver's line breaks folded)."""
    return " ".join(part.strip() for part in str(exc).splitlines() if part.strip())


def main(argv: list[str] | None = None) -> int:
    line = sys.argv[1:] if argv is None else list(argv)
    if line == ["--version"]:  # answered before the verbs' modules are imported
        print(f"offhighway {__version__}")
        return 0
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:  # a rejected argument (status 2), --help, --version (0)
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
    except ValueError:  # not the main thread (main() called from a thread)
        previous = None
    try:
        return int(args.func(args) or 0)
    except SimulationError as exc:  # the model failed at run time (a divergence, off the road ...)
        print(f"offhighway: error: {_one_line(exc)}", file=sys.stderr)
        return EXIT_RUN_FAILED
    except OffhighwayError as exc:  # bad input: an argument, a file
        print(f"offhighway: error: {_one_line(exc)}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except BrokenPipeError:  # output piped into `head` & co.: stop quietly
        import os

        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        return 0
    finally:
        if previous is not None:  # main() embedded in a process: give its handler back
            signal.signal(signal.SIGTERM, previous)


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
