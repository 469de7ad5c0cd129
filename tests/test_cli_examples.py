"""Every documented command-line example runs as written.

The examples are the ``$ offhighway ...`` lines of the ``console`` blocks of README.md and
docs/*.md.  Each runs from a scratch folder that links the repository's ``src`` and ``examples``
(so relative paths resolve and outputs land in the scratch folder).  Those in :data:`CHECKED_ONLY`
take minutes (full validations, studies) and are run with ``--dry-run``: their arguments and
output paths are checked, nothing is computed.
"""

from __future__ import annotations

import re
import shlex
from pathlib import Path

import pytest

from offhighway.cli import build_parser, main

ROOT = Path(__file__).resolve().parents[1]
DOCS = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
#: examples (by their first words) that take minutes: checked with --dry-run only
CHECKED_ONLY = ("offhighway validate", "offhighway study")
#: examples that run for real but take more than a few seconds
SLOW = ("offhighway simulate --model mb", "offhighway stability", "offhighway kc")


def documented_examples() -> list[tuple[str, str]]:
    """(file name, command line) of every ``$ offhighway`` line in a ``console`` block."""
    out = []
    for doc in DOCS:
        for block in re.findall(r"```console\n(.*?)```", doc.read_text(encoding="utf-8"), re.S):
            for line in block.splitlines():
                if line.startswith("$ offhighway"):
                    out.append((doc.name, line[2:].strip()))
    return out


EXAMPLES = documented_examples()


def _params():
    for doc, line in EXAMPLES:
        marks = [pytest.mark.slow] if line.startswith(SLOW) and not line.startswith(CHECKED_ONLY) else []
        yield pytest.param(line, marks=marks, id=f"{doc}: {line[11:60]}")


@pytest.fixture
def scratch(tmp_path, monkeypatch):
    for name in ("src", "examples"):
        (tmp_path / name).symlink_to(ROOT / name)
    monkeypatch.chdir(tmp_path)
    return tmp_path


@pytest.mark.parametrize("line", list(_params()))
def test_documented_example_runs(line, scratch, capsys):
    argv = shlex.split(line)[1:]
    if line.startswith(CHECKED_ONLY):
        argv.append("--dry-run")
    assert main(argv) == 0, capsys.readouterr().err
    # every output the example names exists afterwards (unless only checked)
    if "--dry-run" not in argv:
        for opt in ("--out", "--json", "--plot"):
            if opt in argv and argv.index(opt) + 1 < len(argv) and not argv[argv.index(opt) + 1].startswith("-"):
                assert (scratch / argv[argv.index(opt) + 1]).exists(), opt


def _commands(parser, prefix=""):
    """Every runnable command path, e.g. ``tire curves``, ``validate``."""
    for action in parser._actions:
        if action.__class__.__name__ == "_SubParsersAction":
            for name, sub in action.choices.items():
                nested = list(_commands(sub, f"{prefix}{name} "))
                yield from nested or [f"{prefix}{name}"]


def test_every_command_has_a_documented_example():
    lines = [line for _doc, line in EXAMPLES]
    missing = [c for c in _commands(build_parser()) if not any(l.startswith(f"offhighway {c}") for l in lines)]
    assert not missing, f"commands without an example in docs/cli.md: {missing}"


def test_the_example_collector_finds_the_cli_page():
    assert sum(doc == "cli.md" for doc, _ in EXAMPLES) >= 15
