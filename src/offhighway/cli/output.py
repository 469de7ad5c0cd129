"""What every verb writes, one way: JSON to standard output or a file, ``wrote PATH`` on standard
error for every file written, progress on standard error (docs/cli.md, "Conventions")."""

from __future__ import annotations

import sys
import threading
import time
from contextlib import contextmanager
from pathlib import Path
from typing import Any, Callable, Iterator


def wrote(*paths) -> None:
    """Say ``wrote PATH`` on standard error, one line per file written."""
    for path in paths:
        print(f"wrote {path}", file=sys.stderr, flush=True)


def emit_json(doc: Any, target: str) -> None:
    """``--json [OUT]``: ``doc`` as JSON on standard output for ``"-"``, else written atomically
    to ``target`` (and ``wrote target`` said)."""
    from ..fileio import emit_json as emit

    emit(doc, target)
    if target != "-":
        wrote(target)


def json_option(parser, what: str = "the results") -> None:
    """The ``--json [OUT]`` option: print ``what`` as JSON, or write it to OUT (.json)."""
    from .args import json_target

    parser.add_argument(
        "--json",
        metavar="OUT",
        nargs="?",
        const="-",
        default=None,
        type=json_target,
        help=f"print {what} as JSON instead of the text (or write it to OUT, a .json file)",
    )


#: seconds between two updates of a progress line
PROGRESS_INTERVAL_S = 1.0


def time_bar(total_s: float, desc: str) -> tuple[Callable[[float], None], Callable[[], None]]:
    """A progress bar over simulated time on standard error (tqdm): ``(update(t), close())``,
    ``update`` taking the simulated time reached [s]."""
    from tqdm import tqdm

    bar = tqdm(
        total=round(float(total_s), 3),
        desc=desc,
        unit="s",
        file=sys.stderr,
        mininterval=PROGRESS_INTERVAL_S,
        bar_format="{desc}: {percentage:3.0f}%|{bar}| {n:.2f}/{total:.2f} s simulated [{elapsed}<{remaining}]",
        dynamic_ncols=True,
    )
    state = {"t": 0.0}

    def update(t: float) -> None:
        t = round(min(float(t), bar.total), 3)
        if t > state["t"]:
            bar.update(t - state["t"])
            state["t"] = t

    return update, bar.close


#: a step without its own progress shows a heartbeat once it has run this long [s]
HEARTBEAT_AFTER_S = 2.0


@contextmanager
def heartbeat(desc: str) -> Iterator[None]:
    """A line on standard error that counts the elapsed time while a step without its own
    progress runs (a report's re-simulations, writing a report): ``desc ... 00:12``, shown once
    the step has run :data:`HEARTBEAT_AFTER_S` (a quick step prints nothing)."""
    stop = threading.Event()

    def tick() -> None:
        if stop.wait(HEARTBEAT_AFTER_S):
            return
        from tqdm import tqdm

        bar = tqdm(desc=desc, file=sys.stderr, bar_format="{desc} ... {elapsed}", mininterval=PROGRESS_INTERVAL_S)
        bar.start_t -= HEARTBEAT_AFTER_S  # the step began before the line appeared
        bar.refresh()
        while not stop.wait(PROGRESS_INTERVAL_S):
            bar.refresh()
        bar.close()

    thread = threading.Thread(target=tick, daemon=True)
    thread.start()
    try:
        yield
    finally:
        stop.set()
        thread.join()


class StepProgress:
    """A library's progress lines (``progress=callable``) on standard error, each followed by a
    heartbeat until the next line: a step that says "running ..." or "writing ..." and then takes
    a minute shows its elapsed time meanwhile."""

    def __init__(self) -> None:
        self.t0 = time.perf_counter()
        self._beat = None

    def __call__(self, message: str) -> None:
        self.close()
        print(f"[{time.perf_counter() - self.t0:6.1f} s] {message}", file=sys.stderr, flush=True)
        if message.rstrip().endswith("..."):
            desc = message.rstrip().rstrip(".").rstrip()
            self._beat = heartbeat("  " + (desc if len(desc) <= 60 else desc[:57] + "..."))
            self._beat.__enter__()

    def close(self) -> None:
        if self._beat is not None:
            self._beat.__exit__(None, None, None)
            self._beat = None


def announce_files(folder, names) -> None:
    """``wrote FOLDER/NAME`` for each of ``names`` that exists in ``folder``."""
    wrote(*(Path(folder) / n for n in names if (Path(folder) / n).exists()))
