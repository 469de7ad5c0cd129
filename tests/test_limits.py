"""The bounded readers (offhighway.fileio): every reader of a user's file refuses a FIFO or a
device without opening it, refuses text nested deeper than MAX_NESTING before its parser
recurses, and refuses an .npz array by its declared header before decompressing it -- each
with a one-line typed error naming the file, the field and the value."""

from __future__ import annotations

import io
import json
import os
import struct
import threading
import tracemalloc
import zipfile
from pathlib import Path

import numpy as np
import pytest

from offhighway.errors import FileFormatError, InvalidValueError
from offhighway.fileio import MAX_NESTING, nesting_depth, parse_json, parse_toml, read_npz


def _within(fn, limit_s=60.0):
    """``fn()``'s outcome (value or exception) from a daemon thread: a reader that blocks on a
    FIFO fails the test instead of hanging the suite (a hang guard, not a timing check)."""
    box = {}

    def run():
        try:
            box["value"] = fn()
        except BaseException as exc:  # noqa: BLE001 - handed to the test
            box["error"] = exc

    th = threading.Thread(target=run, daemon=True)
    th.start()
    th.join(limit_s)
    assert not th.is_alive(), "the reader blocked"
    if "error" in box:
        raise box["error"]
    return box.get("value")


def _one_line_error(exc: BaseException, *words):
    text = str(exc)
    assert "\n" not in text, text
    for w in words:
        assert w in text, (w, text)


def _readers():
    """(suffix, reader) of every reader of a user's input file."""
    import offhighway as oh
    from offhighway.road.crg import read_crg
    from offhighway.road.rdf import read_rdf
    from offhighway.study.spec import load_spec
    from offhighway.suspension.surrogate_weights import load_weights
    from offhighway.tire.tir import read_tir
    from offhighway.validation.measurement import load_channel_map, read_measurement

    return [
        (".toml", oh.load_vehicle),
        (".toml", load_spec),
        (".tir", read_tir),
        (".crg", read_crg),
        (".rdf", read_rdf),
        (".csv", read_measurement),
        (".mf4", read_measurement),
        (".toml", load_channel_map),
        (".npz", load_weights),
    ]


READER_IDS = ["vehicle", "study", "tir", "crg", "rdf", "csv", "mdf", "channel-map", "weights"]


@pytest.mark.parametrize("index", range(9), ids=READER_IDS)
def test_a_fifo_is_refused_without_being_opened(tmp_path, index):
    suffix, reader = _readers()[index]
    fifo = tmp_path / f"pipe{suffix}"
    os.mkfifo(fifo)
    with pytest.raises(FileFormatError) as err:
        _within(lambda: reader(fifo))
    _one_line_error(err.value, str(fifo), "not a regular file")


@pytest.mark.parametrize("index", range(9), ids=READER_IDS)
def test_a_device_is_refused(tmp_path, index):
    """/dev/zero never ends: read whole it would exhaust the memory."""
    suffix, reader = _readers()[index]
    link = tmp_path / f"zero{suffix}"
    link.symlink_to("/dev/zero")
    with pytest.raises(FileFormatError) as err:
        _within(lambda: reader(link))
    _one_line_error(err.value, "not a regular file")


def test_nesting_depth_by_hand():
    assert nesting_depth(1) == 0
    assert nesting_depth([]) == 1
    assert nesting_depth({"a": [1, {"b": [2]}]}) == 4
    deep = x = []
    for _ in range(5000):  # deeper than Python's recursion limit
        x.append([])
        x = x[0]
    assert nesting_depth(deep) == 5001


@pytest.mark.parametrize("depth", [MAX_NESTING + 1, 100, 100_000])
def test_deep_json_and_toml_are_refused_typed(depth):
    text = "[" * depth + "]" * depth
    with pytest.raises(FileFormatError) as err:
        parse_json(text, "f.json", "meta")
    _one_line_error(err.value, "f.json", "meta", "nested too deeply")
    with pytest.raises(FileFormatError) as err:
        parse_toml("a = " + text, "f.toml")
    _one_line_error(err.value, "f.toml", "nested too deeply")


def test_nesting_within_the_bound_and_brackets_in_strings_are_read():
    text = "[" * MAX_NESTING + "]" * MAX_NESTING
    assert nesting_depth(parse_json(text, "f", "x")) == MAX_NESTING
    assert parse_json('{"a": "[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[["}', "f") == {"a": "[" * 42}
    assert parse_toml('a = "' + "[" * 80 + '" # ' + "{" * 80 + "\nb = '" + "[" * 80 + "'", "f") == {
        "a": "[" * 80,
        "b": "[" * 80,
    }
    with pytest.raises(json.JSONDecodeError):  # a syntax error stays the parser's own
        parse_json("[1,", "f")


def test_deep_text_in_each_reader_is_refused_typed(tmp_path):
    import offhighway as oh
    from offhighway.result import Result
    from offhighway.study.spec import load_spec
    from offhighway.validation.measurement import load_channel_map

    deep = "[" * 5000 + "]" * 5000
    for name, reader in (("vehicle.toml", oh.load_vehicle), ("study.toml", load_spec), ("map.toml", load_channel_map)):
        p = tmp_path / name
        p.write_text(f"x = {deep}\n")
        with pytest.raises(FileFormatError) as err:
            reader(p)
        _one_line_error(err.value, str(p), "nested too deeply")
    csv = tmp_path / "run.csv"
    csv.write_text(f"# meta: {deep}\nt [s],x [m]\n0,1\n1,2\n")
    with pytest.raises(FileFormatError) as err:
        Result.from_csv(csv)
    _one_line_error(err.value, str(csv), "line 1", "nested too deeply")


def test_deep_meta_attachment_of_an_mdf_file_is_refused(tmp_path):
    from offhighway.mdf import MdfFile, attach_meta, saved_bytes
    from asammdf import MDF, Signal

    meta = x = {}
    for _ in range(100):
        x["a"] = {}
        x = x["a"]
    mdf = MDF(version="4.10")
    t = np.arange(4) * 0.1
    mdf.append([Signal(np.zeros(4), t, name="x", unit="m")])
    attach_meta(mdf, meta, "deep")
    p = tmp_path / "deep.mf4"
    p.write_bytes(saved_bytes(mdf))
    mdf.close()
    with MdfFile(p) as f, pytest.raises(FileFormatError) as err:
        f.meta  # noqa: B018  (reading the property parses the attachment)
    _one_line_error(err.value, str(p), "offhighway-meta.json", "nested too deeply")


# ------------------------------------------------------------------------------- .npz


def _npy_header(shape, descr="<f8") -> bytes:
    """A version 1.0 .npy header declaring ``shape`` (the format's published layout: magic,
    version, little-endian header length, a padded dict literal ending in a newline)."""
    d = repr({"descr": descr, "fortran_order": False, "shape": tuple(shape)}).encode("latin1")
    pad = 64 - (10 + len(d) + 1) % 64
    d = d + b" " * pad + b"\n"
    return b"\x93NUMPY\x01\x00" + struct.pack("<H", len(d)) + d


def _zip(members: dict) -> bytes:
    buf = io.BytesIO()
    with zipfile.ZipFile(buf, "w", compression=zipfile.ZIP_DEFLATED) as z:
        for name, data in members.items():
            z.writestr(name, data)
    return buf.getvalue()


def test_an_array_declared_huge_is_refused_before_it_is_allocated(tmp_path):
    """A weights file of a few hundred bytes whose member declares a 1 GiB float64 array: the
    declared size is refused by the header alone, nothing near it is allocated."""
    from offhighway.suspension.surrogate_weights import load_weights

    gib = 1024**3
    data = _zip(
        {
            "header.npy": _npy_header((), "<U2") + "{}".encode("utf-32-le"),
            "W0.npy": _npy_header((gib // 8,)) + b"\0" * 64,
        }
    )
    assert len(data) < 1 << 20
    p = tmp_path / "bomb.npz"
    p.write_bytes(data)
    tracemalloc.start()
    try:
        with pytest.raises(InvalidValueError) as err:
            load_weights(p)
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    _one_line_error(err.value, str(p), "W0", f"declares {gib} bytes")
    assert peak < 64 * 1024**2


def test_a_member_that_decompresses_past_its_header_is_read_no_further():
    """A member whose deflated data runs on for 64 MiB past its small declared array: only the
    declared bytes are inflated (a zip bomb behind a truthful header costs nothing)."""
    buf = io.BytesIO()
    with zipfile.ZipFile(buf, "w", compression=zipfile.ZIP_DEFLATED) as z:
        with z.open("a.npy", "w", force_zip64=True) as fh:
            fh.write(_npy_header((4,)) + np.arange(4.0).tobytes())
            zeros = b"\0" * (1 << 20)
            for _ in range(64):
                fh.write(zeros)
    tracemalloc.start()
    try:
        arrays = read_npz(buf.getvalue(), "f.npz", "test file", max_array_bytes=1024, max_total_bytes=1024)
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert arrays["a"].tolist() == [0.0, 1.0, 2.0, 3.0]
    assert peak < 16 * 1024**2


class _Trap:
    """Unpickling it would create the file ``path``."""

    def __init__(self, path):
        self.path = path

    def __reduce__(self):
        return (Path.touch, (Path(self.path),))


def test_an_object_array_is_refused_never_unpickled(tmp_path):
    from offhighway.suspension.surrogate_weights import load_weights

    sprung = tmp_path / "unpickled"
    p = tmp_path / "w.npz"
    np.savez(p, header=np.array("{}"), W0=np.array([_Trap(str(sprung))], dtype=object))
    with pytest.raises(InvalidValueError) as err:
        load_weights(p)
    _one_line_error(err.value, str(p), "W0", "object")
    assert not sprung.exists()


@pytest.mark.parametrize("payload", ["npy", "pickle", "text"])
def test_a_file_that_is_no_npz_is_refused_without_numpys_pickle_advice(tmp_path, payload):
    import pickle
    from offhighway.suspension.surrogate_weights import load_weights

    sprung = tmp_path / "unpickled"
    p = tmp_path / "w.npz"
    if payload == "npy":
        np.save(p.with_suffix(".npy"), np.array([_Trap(str(sprung))], dtype=object))
        p.write_bytes(p.with_suffix(".npy").read_bytes())
    elif payload == "pickle":
        p.write_bytes(pickle.dumps(_Trap(str(sprung))))
    else:
        p.write_text("not an archive")
    with pytest.raises(FileFormatError) as err:
        load_weights(p)
    _one_line_error(err.value, str(p), "not an .npz archive")
    assert "pickle" not in str(err.value)
    assert not sprung.exists()


def test_npz_round_trip_and_member_count():
    buf = io.BytesIO()
    a, b = np.arange(6.0).reshape(2, 3), np.asfortranarray(np.arange(6, dtype=np.int32).reshape(3, 2))
    np.savez(buf, a=a, b=b, s=np.array("text"))
    out = read_npz(buf.getvalue(), "f", "test file", max_array_bytes=1024, max_total_bytes=4096)
    assert np.array_equal(out["a"], a) and np.array_equal(out["b"], b) and str(out["s"][()]) == "text"
    with pytest.raises(FileFormatError, match="at most 2 arrays"):
        read_npz(buf.getvalue(), "f", "test file", max_array_bytes=1024, max_total_bytes=4096, max_members=2)
    with pytest.raises(InvalidValueError, match="hold at most 50 bytes"):
        read_npz(buf.getvalue(), "f", "test file", max_array_bytes=1024, max_total_bytes=50)
