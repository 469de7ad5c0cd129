"""Atomic outputs: no partial file, no stray temporary after a kill, groups written as a set."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import textwrap

import pytest

from offhighway.errors import FileFormatError
from offhighway.fileio import atomic_write_bytes, atomic_write_group, npz_json_header, sweep_stale_temporaries


def _kill_during_write(folder, body: str) -> int:
    """Run ``body`` in a child whose ``os.replace`` kills the process (SIGKILL) instead of
    renaming: the moment a kill -9 would leave the temporary file behind.  Returns its status."""
    code = textwrap.dedent(f"""
        import os, signal
        from offhighway import fileio
        def die(*a):
            os.kill(os.getpid(), signal.SIGKILL)
        fileio.os.replace = die
        folder = {str(folder)!r}
    """) + textwrap.dedent(body)
    return subprocess.run([sys.executable, "-c", code], timeout=60).returncode


def _age(folder):
    """Make the folder's temporaries look idle for longer than the sweep waits."""
    from offhighway.fileio import STALE_AFTER_S
    import time

    old = time.time() - STALE_AFTER_S - 60
    for p in folder.iterdir():
        if p.name.endswith(".tmp"):
            os.utime(p, (old, old))


def temporaries(folder):
    return sorted(p.name for p in folder.iterdir() if p.name.endswith(".tmp"))


def test_a_kill_mid_write_keeps_the_old_file_and_the_next_write_removes_the_stray_temporary(tmp_path):
    atomic_write_bytes(tmp_path / "a.json", b"old")
    rc = _kill_during_write(tmp_path, "fileio.atomic_write_bytes(os.path.join(folder, 'a.json'), b'new')")
    assert rc == -signal.SIGKILL
    assert (tmp_path / "a.json").read_bytes() == b"old"
    assert len(temporaries(tmp_path)) == 1  # what a kill -9 leaves
    atomic_write_bytes(tmp_path / "b.json", b"x")  # a write right after: it may be a live writer's
    assert len(temporaries(tmp_path)) == 1
    _age(tmp_path)
    atomic_write_bytes(tmp_path / "b.json", b"x")  # once it has been idle long enough
    assert temporaries(tmp_path) == []
    assert (tmp_path / "a.json").read_bytes() == b"old"


def test_a_live_writers_temporary_is_left_alone(tmp_path):
    """Only temporaries of processes that are gone are removed (a concurrent writer keeps its own)."""
    from offhighway.fileio import _HOST

    mine = tmp_path / f".x.json.{_HOST}-{os.getppid()}.abc123.tmp"  # the parent: alive
    other_host = tmp_path / ".x.json.000000-1.abc123.tmp"
    not_ours = tmp_path / ".notes.tmp"
    dead_but_fresh = tmp_path / f".x.json.{_HOST}-{_dead_pid()}.abc123.tmp"
    for p in (mine, other_host, not_ours):
        p.write_bytes(b"")
    _age(tmp_path)
    dead_but_fresh.write_bytes(b"")  # another PID namespace's writer, still writing
    assert sweep_stale_temporaries(tmp_path) == []
    dead_but_fresh.unlink()
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(p.name for p in (mine, other_host, not_ours))


def _dead_pid() -> int:
    proc = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"], capture_output=True, text=True)
    return int(proc.stdout)


def test_long_names_and_their_temporaries(tmp_path):
    """A target name near the file system's limit still gets a temporary name that fits."""
    name = "a" * 250 + ".json"
    atomic_write_bytes(tmp_path / name, b"x")
    assert (tmp_path / name).read_bytes() == b"x" and temporaries(tmp_path) == []


def test_sigterm_removes_the_temporary(tmp_path):
    """The command's SIGTERM handler turns the signal into SystemExit, so the writer cleans up."""
    code = textwrap.dedent(f"""
        import os, signal, sys
        from offhighway import cli, fileio
        signal.signal(signal.SIGTERM, cli._exit_on_sigterm)
        real_fsync = os.fsync
        def fsync_then_term(fd):
            real_fsync(fd)
            os.kill(os.getpid(), signal.SIGTERM)
        fileio.os.fsync = fsync_then_term
        fileio.atomic_write_bytes({str(tmp_path / "a.bin")!r}, b'data')
    """)
    rc = subprocess.run([sys.executable, "-c", code], timeout=60).returncode
    assert rc == 128 + signal.SIGTERM
    assert list(tmp_path.iterdir()) == []


def test_a_group_is_all_new_or_all_old_when_writing_fails(tmp_path, monkeypatch):
    atomic_write_group(tmp_path, {"report.html": b"old report", "summary.json": b"old summary"})
    from offhighway import fileio

    real = fileio._write_temporary
    calls = []

    def fail_on_second(target, data):
        calls.append(target.name)
        if len(calls) == 2:
            raise OSError(28, "No space left on device")
        return real(target, data)

    monkeypatch.setattr(fileio, "_write_temporary", fail_on_second)
    with pytest.raises(OSError):
        atomic_write_group(tmp_path, {"report.html": b"new report", "summary.json": b"new summary"})
    assert (tmp_path / "report.html").read_bytes() == b"old report"
    assert (tmp_path / "summary.json").read_bytes() == b"old summary"
    assert temporaries(tmp_path) == []


def test_a_group_killed_before_its_renames_leaves_the_old_set(tmp_path):
    atomic_write_group(tmp_path, {"r.html": b"old", "s.json": b"old"})
    rc = _kill_during_write(tmp_path, "fileio.atomic_write_group(folder, {'r.html': b'new', 's.json': b'new'})")
    assert rc == -signal.SIGKILL
    assert (tmp_path / "r.html").read_bytes() == b"old" and (tmp_path / "s.json").read_bytes() == b"old"
    _age(tmp_path)
    atomic_write_group(tmp_path, {"r.html": b"new", "s.json": b"new"})
    assert temporaries(tmp_path) == []


@pytest.mark.parametrize("reader", ["tyre", "vehicle", "crg", "rdf"])
def test_every_reader_refuses_a_fifo_a_folder_and_a_missing_file_by_name(reader, tmp_path):
    """A FIFO would block a reader for ever: it is refused before it is opened."""
    from offhighway.errors import FileFormatError
    from offhighway.road import load_crg, load_rdf
    from offhighway.tire.tir import read_tir
    from offhighway.vehicle import load_vehicle

    load = {"tyre": read_tir, "vehicle": load_vehicle, "crg": load_crg, "rdf": load_rdf}[reader]
    suffix = {"tyre": ".tir", "vehicle": ".toml", "crg": ".crg", "rdf": ".rdf"}[reader]
    fifo = tmp_path / f"pipe{suffix}"
    os.mkfifo(fifo)
    folder = tmp_path / f"folder{suffix}"
    folder.mkdir()
    for path, words in ((fifo, "not a regular file"), (folder, "directory"), (tmp_path / f"none{suffix}", "No such")):
        with pytest.raises(FileFormatError) as info:
            load(path)
        assert str(path) in str(info.value) and words in str(info.value), str(info.value)


@pytest.mark.parametrize(
    "text, field, value",
    [
        ('{"format": "f", "version": 1, "x": 2}', None, None),
        (b'{"format": "f", "version": 1, "x": 2}', None, None),
        ("{nope", "header", None),
        (b"\xff{}", "header", None),
        ('["f", 1]', "header", "list"),
        ('{"version": 1}', "header.format", None),
        ('{"format": "g", "version": 1}', "header.format", "g"),
        ('{"format": "f", "version": "1"}', "header.version", "1"),
    ],
)
def test_an_npz_json_header_is_an_object_of_its_format_and_version(text, field, value):
    """One check for every .npz file's embedded JSON header: the object comes back whole, anything
    else is a one-line FileFormatError naming the file, the field and the value."""
    if field is None:
        assert npz_json_header(text, "w.npz", file_format="f", version=1) == {"format": "f", "version": 1, "x": 2}
        return
    with pytest.raises(FileFormatError) as ei:
        npz_json_header(text, "w.npz", file_format="f", version=1)
    assert (ei.value.source, ei.value.field, ei.value.value) == ("w.npz", field, value)
    assert "\n" not in str(ei.value) and "w.npz" in str(ei.value)
