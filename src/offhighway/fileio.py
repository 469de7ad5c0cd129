"""Atomic output and bounded input.

Output: write to a temporary file beside the target, then rename.  A crash or an error
half-way leaves either the old file or the new one, never a truncated mix.

Input: every reader of a user's file goes through the bounded readers here, which refuse
before they allocate: :func:`read_input_bytes` (a regular file only -- a FIFO or a device
is never opened --, its size capped before reading), :func:`parse_toml` /
:func:`parse_json` (nesting depth capped: :data:`MAX_NESTING`), :func:`read_npz` (every
member's declared shape and dtype checked against the caller's limits before its data is
decompressed; never unpickled) and :func:`npz_json_header` (an ``.npz`` file's embedded JSON
header: an object of the expected ``format`` and ``version``).  Each refusal is a one-line
:class:`~offhighway.errors.FileFormatError` / :class:`~offhighway.errors.InvalidValueError`
naming the file, the field and the value.
"""

from __future__ import annotations

import hashlib
import json
import os
import re
import socket
import tempfile
from pathlib import Path
from typing import Any

#: this host, as it appears in temporary names (a kill -9 leaves a temporary file behind; the next
#: write into the same folder removes it when its writer -- same host, that pid -- is gone)
_HOST = hashlib.blake2b(socket.gethostname().encode(), digest_size=3).hexdigest()
_TEMP = re.compile(r"^\.(?P<name>.+)\.(?P<host>[0-9a-f]{6})-(?P<pid>\d+)\.[^.]+\.tmp$")
#: longest target name kept whole in a temporary's name (the rest: host, pid, random part, suffix)
_NAME_KEPT = 200
#: a temporary is only swept once it has not been written for this long [s]: a writer in another
#: PID namespace or on another machine of the same name looks dead from here but is not idle
STALE_AFTER_S = 600.0


def _pid_alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:  # alive, another user's
        return True
    return True


def sweep_stale_temporaries(folder: str | os.PathLike[str]) -> list[Path]:
    """Remove the temporary files that writers on this host left in ``folder`` when they were
    killed: their process is gone and the file has not been written for :data:`STALE_AFTER_S`.
    Returns the paths removed."""
    import time

    removed: list[Path] = []
    try:
        entries = list(os.scandir(os.fspath(folder)))
    except OSError:
        return removed
    now = time.time()
    for e in entries:
        m = _TEMP.match(e.name)
        if m is None or m["host"] != _HOST or int(m["pid"]) == os.getpid() or _pid_alive(int(m["pid"])):
            continue
        try:
            if now - e.stat(follow_symlinks=False).st_mtime < STALE_AFTER_S:
                continue
            os.unlink(e.path)
            removed.append(Path(e.path))
        except OSError:
            pass
    return removed


def _temporary_prefix(name: str) -> str:
    """``.NAME.HOST-PID.`` -- the start of a temporary file's name for target ``name`` (a long
    name is cut and tagged with its digest, so the temporary's name stays within the file
    system's 255 bytes whenever the target's does)."""
    if len(name.encode()) > _NAME_KEPT:
        name = (
            name.encode()[: _NAME_KEPT - 9].decode(errors="ignore")
            + "~"
            + hashlib.blake2b(name.encode(), digest_size=4).hexdigest()
        )
    return f".{name}.{_HOST}-{os.getpid()}."


def _write_temporary(target: Path, data: bytes) -> str:
    """``data`` written and synced to a temporary file beside ``target``; returns its path."""
    target.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=_temporary_prefix(target.name), suffix=".tmp", dir=target.parent)
    try:
        with os.fdopen(fd, "wb") as fh:
            fh.write(data)
            fh.flush()
            os.fsync(fh.fileno())
        # mkstemp creates 0600; give the file the permissions a plain open() would (umask applied)
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)
    except BaseException:
        _unlink_quietly(tmp)
        raise
    return tmp


def _unlink_quietly(path: str) -> None:
    try:
        os.unlink(path)
    except OSError:
        pass


def atomic_write_bytes(path: str | os.PathLike[str], data: bytes) -> Path:
    """Write ``data`` to ``path`` atomically (parent folders are created)."""
    target = Path(path)
    tmp = _write_temporary(target, data)
    try:
        os.replace(tmp, target)
    except BaseException:
        _unlink_quietly(tmp)
        raise
    sweep_stale_temporaries(target.parent)
    return target


def atomic_write_group(folder: str | os.PathLike[str], files: dict[str, bytes]) -> list[Path]:
    """Write the files ``{name: data}`` of one ``folder`` as a group.

    Every file is written and synced under a temporary name before the first one is renamed into
    place, so an error or a kill while writing (the part that takes time) leaves the previous set
    as it was.  The renames then follow in the order given -- put last the file that says the set
    is complete and names the others (e.g. by their digests).  Returns the paths written.
    """
    d = Path(folder)
    temps: list[tuple[str, Path]] = []
    try:
        for name, data in files.items():
            temps.append((_write_temporary(d / name, data), d / name))
        for tmp, target in temps:
            os.replace(tmp, target)
    except BaseException:
        for tmp, _target in temps:
            _unlink_quietly(tmp)
        raise
    sweep_stale_temporaries(d)
    return [t for _tmp, t in temps]


def why_not_writable(folder: str | os.PathLike[str]) -> str | None:
    """None when files can be created in ``folder`` (or in the folders it would be created in),
    else why not.  Probes with a real temporary file: permission bits do not tell for root or a
    read-only mount."""
    probe = Path(folder)
    while not probe.exists():
        if probe.parent == probe:
            return "no existing parent folder"
        probe = probe.parent
    if not probe.is_dir():
        return f"{str(probe)!r} is not a folder"
    try:
        fd, name = tempfile.mkstemp(prefix=_temporary_prefix("offhighway-probe"), suffix=".tmp", dir=probe)
    except OSError as exc:
        return f"cannot write in {str(probe)!r} ({exc.strerror or exc})"
    os.close(fd)
    os.unlink(name)
    return None


def read_input_bytes(path: str | os.PathLike[str], what: str, max_bytes: int) -> bytes:
    """The bytes of the input file ``path`` (a ``what``: "tyre property file", ...), or a
    :class:`~offhighway.errors.FileFormatError` naming the path as given: missing, unreadable, a
    name too long or with a NUL, a folder, not a regular file (a FIFO or a device would block or
    never end: it is never opened), or larger than ``max_bytes`` (checked before reading)."""
    import stat as stat_mod
    from .errors import FileFormatError

    shown = os.fsdecode(path) if isinstance(path, bytes) else str(path)

    def cannot(reason: str) -> FileFormatError:
        return FileFormatError(shown, "file", shown, f"cannot read {what} ({reason})")

    try:
        st = os.stat(path)
    except OSError as exc:
        raise cannot(exc.strerror or type(exc).__name__) from None
    except ValueError as exc:  # an embedded NUL character in the path
        raise cannot(str(exc)) from None
    if stat_mod.S_ISDIR(st.st_mode):
        raise cannot("it is a directory")
    if not stat_mod.S_ISREG(st.st_mode):
        raise cannot("not a regular file")
    if st.st_size > max_bytes:
        raise FileFormatError(
            shown, "file", f"{st.st_size} bytes", f"too large for a {what} (at most {max_bytes} bytes)"
        )
    try:
        with open(path, "rb") as fh:
            data = fh.read(max_bytes + 1)
    except OSError as exc:
        raise cannot(exc.strerror or type(exc).__name__) from None
    if len(data) > max_bytes:  # grew while being read
        raise FileFormatError(shown, "file", f"more than {max_bytes} bytes", f"too large for a {what}")
    return data


#: deepest nesting of arrays, tables and objects read from a TOML or JSON input (the package's
#: files need at most a handful of levels; deeper text is refused before a parser recurses
#: to Python's recursion limit)
MAX_NESTING = 32


def nesting_depth(obj: Any) -> int:
    """Levels of dicts and lists in ``obj`` (a scalar: 0), counted without recursion."""
    depth, stack = 0, [(obj, 1)]
    while stack:
        node, level = stack.pop()
        children: Any
        if isinstance(node, dict):
            children = node.values()
        elif isinstance(node, (list, tuple)):
            children = node
        else:
            continue
        depth = max(depth, level)
        stack.extend((c, level + 1) for c in children)
    return depth


def _too_deep(source: Any, fld: str, max_depth: int, depth: Any = None) -> Exception:
    from .errors import FileFormatError

    return FileFormatError(
        source,
        fld,
        depth if depth is not None else f"more than {max_depth} levels",
        f"arrays or tables nested too deeply (at most {max_depth} levels)",
    )


def _bracket_depth(text: str) -> int:
    """Deepest nesting of ``[`` / ``{`` in ``text``, brackets inside quoted strings skipped
    (JSON and TOML quoting: ``"..."`` with backslash escapes, TOML ``'...'`` literal strings);
    an upper bound of the parsed depth, found in one pass without recursion."""
    depth = deepest = 0
    i, n = 0, len(text)
    while i < n:
        c = text[i]
        if c in "\"'":
            j = i + 1
            while j < n and text[j] != c and text[j] != "\n":
                j += 2 if c == '"' and text[j] == "\\" else 1
            i = j + 1
            continue
        if c == "#":  # a TOML comment (JSON has none; '#' is only in strings there)
            j = text.find("\n", i)
            i = n if j < 0 else j + 1
            continue
        if c in "[{":
            depth += 1
            deepest = max(deepest, depth)
        elif c in "]}":
            depth = max(0, depth - 1)
        i += 1
    return deepest


def parse_toml(text: str, source: Any, fld: str = "TOML", max_depth: int = MAX_NESTING) -> dict[str, Any]:
    """``tomllib.loads(text)`` with its nesting bounded (``max_depth`` levels of arrays and
    tables; deeper is a :class:`~offhighway.errors.FileFormatError` naming ``source`` and
    ``fld``); a syntax error is TOML's own ``TOMLDecodeError``, left to the caller."""
    import tomllib

    # dotted keys and [a.b.c] headers nest too, without brackets: the parsed depth is checked after
    data: dict[str, Any] = _bounded_loads(tomllib.loads, text, source, fld, max_depth, max_depth + 2)
    return data


def parse_json(text: str | bytes, source: Any, fld: str = "JSON", max_depth: int = MAX_NESTING) -> Any:
    """``json.loads(text)`` with its nesting bounded like :func:`parse_toml`; a syntax error is
    json's own ``JSONDecodeError`` (a ``ValueError``), left to the caller."""
    if isinstance(text, (bytes, bytearray)):
        text = bytes(text).decode("utf-8")
    return _bounded_loads(json.loads, text, source, fld, max_depth, max_depth)


def _bounded_loads(loads: Any, text: str, source: Any, fld: str, max_depth: int, max_brackets: int) -> Any:
    """``loads(text)`` refused before parsing when its brackets nest beyond ``max_brackets``, and
    after when the parsed data nests beyond ``max_depth`` (or the parser recursed too deeply)."""
    if _bracket_depth(text) > max_brackets:
        raise _too_deep(source, fld, max_depth)
    try:
        data = loads(text)
    except RecursionError:
        raise _too_deep(source, fld, max_depth) from None
    depth = nesting_depth(data)
    if depth > max_depth:
        raise _too_deep(source, fld, max_depth, depth)
    return data


def read_npz(
    data: bytes,
    source: Any,
    what: str,
    *,
    max_array_bytes: int,
    max_total_bytes: int,
    max_members: int = 64,
    kinds: str = "biufU",
) -> dict[str, Any]:
    """The arrays ``{name: ndarray}`` of the ``.npz`` archive ``data`` (a ``what``: "weights
    file", ...), read without ``numpy.load``: each member's ``.npy`` header is read first
    (``numpy.lib.format.read_array_header_*``) and its declared dtype (kind in ``kinds``; never
    an object array, so nothing is unpickled) and size (at most ``max_array_bytes``, all of them
    together at most ``max_total_bytes``) checked before its data is decompressed -- a small
    file that declares a huge array is refused without allocating it.  Errors are one-line
    :class:`~offhighway.errors.FileFormatError` / :class:`~offhighway.errors.InvalidValueError`
    naming ``source``, the member and the value."""
    import io
    import zipfile

    import numpy as np
    from numpy.lib import format as npy_format

    from .errors import FileFormatError, InvalidValueError

    try:
        archive = zipfile.ZipFile(io.BytesIO(data))
    except (zipfile.BadZipFile, OSError, ValueError, EOFError):
        raise FileFormatError(
            source, "file", f"{len(data)} bytes", f"not a {what}: not an .npz archive (a zip file of .npy arrays)"
        ) from None
    with archive:
        infos = archive.infolist()
        if len(infos) > max_members:
            raise FileFormatError(source, "file", f"{len(infos)} members", f"a {what} has at most {max_members} arrays")
        out: dict[str, Any] = {}
        total = 0
        for info in infos:
            member = info.filename
            if not member.endswith(".npy") or member[:-4] in out:
                raise FileFormatError(source, "member", member, f"not a {what}: expected distinct NAME.npy arrays")
            name = member[:-4]
            try:
                with archive.open(info) as fh:
                    version = npy_format.read_magic(fh)
                    if version == (1, 0):
                        shape, fortran, dtype = npy_format.read_array_header_1_0(fh)
                    elif version in ((2, 0), (3, 0)):
                        shape, fortran, dtype = npy_format.read_array_header_2_0(fh)
                    else:
                        raise ValueError(f"unknown .npy format version {version}")
                    if dtype.hasobject or dtype.kind not in kinds or dtype.fields is not None:
                        raise InvalidValueError(
                            source,
                            name,
                            str(dtype),
                            f"a {what} holds plain arrays of kinds {kinds!r} only (object arrays are never unpickled)",
                        )
                    count = 1
                    for n in shape:
                        count *= int(n)
                    nbytes = count * dtype.itemsize
                    if nbytes > max_array_bytes:
                        raise InvalidValueError(
                            source,
                            name,
                            f"shape {tuple(shape)} of {dtype}",
                            f"declares {nbytes} bytes; a {what}'s array has at most {max_array_bytes}",
                        )
                    total += nbytes
                    if total > max_total_bytes:
                        raise InvalidValueError(
                            source,
                            name,
                            f"{total} bytes so far",
                            f"the arrays of a {what} hold at most {max_total_bytes} bytes",
                        )
                    raw = fh.read(nbytes)
            except (
                zipfile.BadZipFile,
                OSError,
                EOFError,
                ValueError,
                NotImplementedError,
                zipfile.LargeZipFile,
            ) as exc:
                if isinstance(exc, InvalidValueError):
                    raise
                text = str(exc).strip().splitlines()[0][:160] if str(exc).strip() else type(exc).__name__
                raise FileFormatError(source, name, None, f"not a readable .npy array ({text})") from None
            if len(raw) != nbytes:
                raise FileFormatError(source, name, f"{len(raw)} of {nbytes} bytes", "truncated array data")
            out[name] = np.frombuffer(raw, dtype=dtype).reshape(shape, order="F" if fortran else "C").copy()
    return out


def npz_json_header(
    text: str | bytes, source: Any, *, file_format: str, version: int, fld: str = "header"
) -> dict[str, Any]:
    """The JSON object an ``.npz`` file embeds as its header array ``fld`` (its text: UTF-8 bytes
    or a string, as the file's reader decodes its array), checked once for every such file: valid
    JSON with its nesting bounded (:func:`parse_json`), an object, its ``format`` equal to
    ``file_format`` and its ``version`` to ``version``.  Anything else is a one-line
    :class:`~offhighway.errors.FileFormatError` naming ``source``, the field (``header``,
    ``header.format``, ``header.version``) and the value."""
    from .errors import FileFormatError, InputError

    try:
        head = parse_json(text, source, fld)
    except InputError:  # nested too deeply: already names the file
        raise
    except ValueError as exc:  # JSONDecodeError, UnicodeDecodeError
        line = str(exc).strip().splitlines()[0][:160] if str(exc).strip() else type(exc).__name__
        raise FileFormatError(source, fld, None, f"not valid JSON ({line})") from None
    if not isinstance(head, dict):
        raise FileFormatError(source, fld, type(head).__name__, "expected a JSON object")
    if head.get("format") != file_format:
        raise FileFormatError(source, f"{fld}.format", head.get("format"), f"expected {file_format!r}")
    if head.get("version") != version:
        raise FileFormatError(source, f"{fld}.version", head.get("version"), f"this reader knows version {version}")
    return head


def sha256_hex(data: bytes) -> str:
    """SHA-256 of ``data`` as hex (what an output names another output by)."""
    return hashlib.sha256(data).hexdigest()


def atomic_write_text(path: str | os.PathLike[str], text: str) -> Path:
    """Write ``text`` (UTF-8) to ``path`` atomically."""
    return atomic_write_bytes(path, text.encode("utf-8"))


def atomic_write_json(path: str | os.PathLike[str], obj: Any) -> Path:
    """Write ``obj`` as indented JSON to ``path`` atomically."""
    return atomic_write_text(path, json.dumps(obj, indent=2, sort_keys=False) + "\n")


def emit_json(obj: Any, target: str) -> None:
    """The CLIs' ``--json [OUT]``: print ``obj`` as JSON for ``"-"``, else write it to ``target`` atomically."""
    if target == "-":
        import sys

        json.dump(obj, sys.stdout, indent=2)
        sys.stdout.write("\n")
    else:
        atomic_write_json(target, obj)
