"""The K&C table files are read bounded: a regular file only, size-capped, an .npz's arrays
checked by their declared header before any data is decompressed, never unpickled; every bad
input is a one-line typed error naming the file."""

import io
import json
import os
import zipfile

import numpy as np
import pytest
from numpy.lib import format as npy_format

from offhighway.errors import FileFormatError, InputError, InvalidValueError
from offhighway.kinematics import KCTables, read_kc, tables


def _small():
    travel, rack = np.linspace(-0.05, 0.05, 5), np.linspace(-0.1, 0.1, 3)
    toe = np.add.outer(travel, 2.0 * rack)  # any regular values: they must come back
    return KCTables(travel, rack, {"left": {"toe": toe}}, {"roll_centre_height": 0.3 + travel}, {"vehicle": "made up"})


def _npz(members: dict[str, bytes]) -> bytes:
    buf = io.BytesIO()
    with zipfile.ZipFile(buf, "w") as z:
        for name, raw in members.items():
            z.writestr(name, raw)
    return buf.getvalue()


def _npy(a) -> bytes:
    buf = io.BytesIO()
    np.save(buf, a, allow_pickle=True)
    return buf.getvalue()


def _members_of(path) -> dict[str, bytes]:
    with zipfile.ZipFile(path) as z:
        return {n: z.read(n) for n in z.namelist()}


def _one_line_naming(err, path):
    text = str(err.value)
    assert str(path) in text and "\n" not in text, text


@pytest.mark.parametrize("suffix", [".npz", ".csv"])
def test_a_small_table_file_round_trips(tmp_path, suffix):
    kc = _small()
    back = read_kc(kc.write(tmp_path / f"kc{suffix}"))
    np.testing.assert_array_equal(back.get("left", "toe"), kc.get("left", "toe"))
    np.testing.assert_array_equal(back.travel, kc.travel)
    np.testing.assert_array_equal(back.curve("roll_centre_height"), kc.curve("roll_centre_height"))
    assert back.meta == kc.meta


@pytest.mark.skipif(not hasattr(os, "mkfifo"), reason="no FIFOs here")
@pytest.mark.parametrize("suffix", [".npz", ".csv"])
def test_a_fifo_is_never_opened(tmp_path, suffix):
    fifo = tmp_path / f"kc{suffix}"
    os.mkfifo(fifo)  # opening it would block: the reader must refuse first
    with pytest.raises(FileFormatError, match="not a regular file") as err:
        read_kc(fifo)
    _one_line_naming(err, fifo)


def test_a_missing_file_and_a_folder(tmp_path):
    for path in (tmp_path / "missing.npz", tmp_path):
        with pytest.raises(FileFormatError) as err:
            read_kc(path)
        _one_line_naming(err, path)


def test_an_oversized_file_is_refused_before_it_is_read(tmp_path, monkeypatch):
    path = _small().write(tmp_path / "kc.npz")
    monkeypatch.setattr(tables, "MAX_FILE_BYTES", path.stat().st_size - 1)
    with pytest.raises(FileFormatError, match="too large") as err:
        read_kc(path)
    _one_line_naming(err, path)


def test_an_array_declared_huge_is_refused_without_allocating_it(tmp_path):
    """A 200-byte member whose .npy header declares a 10^6 x 10^4 float64 table (80 GB)."""
    path = tmp_path / "huge.npz"
    members = _members_of(_small().write(tmp_path / "kc.npz"))
    head = io.BytesIO()
    npy_format.write_array_header_1_0(head, {"descr": "<f8", "fortran_order": False, "shape": (10**6, 10**4)})
    members["table/left/toe.npy"] = head.getvalue() + b"\0" * 64
    path.write_bytes(_npz(members))
    with pytest.raises(InvalidValueError, match="declares 80000000000 bytes") as err:
        read_kc(path)
    _one_line_naming(err, path)


def test_an_object_array_is_never_unpickled(tmp_path):
    path = tmp_path / "pickle.npz"
    members = _members_of(_small().write(tmp_path / "kc.npz"))
    members["travel.npy"] = _npy(np.array([{"a": 1}, None], dtype=object))
    path.write_bytes(_npz(members))
    with pytest.raises(InvalidValueError, match="never unpickled") as err:
        read_kc(path)
    _one_line_naming(err, path)


@pytest.mark.parametrize(
    "header, field",
    [
        (b"{not json", "header"),
        (b"[1, 2]", "header"),
        (json.dumps({"format": "offhighway-kc", "version": 1, "quantities": {"toe": "rad"}}).encode(), "header.sides"),
        (json.dumps({"format": "offhighway-kc", "version": 1, "sides": ["left"]}).encode(), "header.quantities"),
        (b"[" * 100 + b"]" * 100, "header"),
        (json.dumps({"format": "offhighway-strut-surrogate", "version": 1}).encode(), "header.format"),
        (json.dumps({"format": "offhighway-kc", "version": 2}).encode(), "header.version"),
    ],
)
def test_a_malformed_header(tmp_path, header, field):
    path = tmp_path / "head.npz"
    members = _members_of(_small().write(tmp_path / "kc.npz"))
    members["header.npy"] = _npy(np.frombuffer(header, dtype=np.uint8))
    path.write_bytes(_npz(members))
    with pytest.raises(InputError, match=field) as err:
        read_kc(path)
    _one_line_naming(err, path)


def test_a_truncated_archive(tmp_path):
    good = _small().write(tmp_path / "kc.npz").read_bytes()
    path = tmp_path / "cut.npz"
    path.write_bytes(good[: len(good) // 2])
    with pytest.raises(FileFormatError) as err:
        read_kc(path)
    _one_line_naming(err, path)


@pytest.mark.parametrize(
    "body, where",
    [
        (b"\xff\xfe not text", "UTF-8"),
        (b"# offhighway-kc-csv 1\n# curve roll_centre_height [m] vs travel: 0.1,abc\n", "line 2"),
        (b"# offhighway-kc-csv 1\n# meta: {bad\n", "line 2"),
    ],
)
def test_a_malformed_csv(tmp_path, body, where):
    path = tmp_path / "bad.csv"
    path.write_bytes(body)
    with pytest.raises(FileFormatError, match=where) as err:
        read_kc(path)
    _one_line_naming(err, path)
