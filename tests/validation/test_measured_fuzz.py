"""Property-based: the measured-data readers on arbitrary input.  A channel map (a table of any
keys and values, or edits of the shipped map's text) is a map or a typed InputError; a
measurement (edits of a small CSV's text, byte edits of the shipped MDF4 file) is a result in
SI -- increasing time, finite values -- or a typed InputError naming the file, never another
exception."""

import copy
import gc
import sys
import tomllib
from pathlib import Path

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from offhighway.channels import standard_channels
from offhighway.errors import InputError
from offhighway.result import Result
from offhighway.validation.measurement import (
    ENTRY_KEYS,
    ChannelMap,
    channel_map_from_dict,
    load_channel_map,
    read_measurement,
)

DATA = Path(__file__).resolve().parents[2] / "src" / "offhighway" / "data" / "measurements"
MAP_TEXT = (DATA / "synthetic_bump.map.toml").read_text(encoding="utf-8")
MAP = tomllib.loads(MAP_TEXT)
MDF = (DATA / "synthetic_bump.mf4").read_bytes()
NAMES = sorted(standard_channels(strut=True))

SCALARS = st.one_of(
    st.none(),
    st.booleans(),
    st.integers(-3, 3),
    st.floats(allow_nan=True, allow_infinity=True),
    st.text(max_size=8),
    st.sampled_from(["deg", "g", "m/s^2", "degC", "%", "kN", "rad/s", "s", ""]),
)
VALUES = st.recursive(
    SCALARS,
    lambda inner: st.one_of(
        st.lists(inner, max_size=3), st.dictionaries(st.sampled_from(ENTRY_KEYS + ("x",)), inner, max_size=4)
    ),
    max_leaves=6,
)
ALPHABET = st.sampled_from(list("[]{}=\",.#\n -+_e0123456789aznx\t'") + ["ä", "°"])
SETTINGS = settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])


def _edit(text, edits):
    for pos, length, insert in edits:
        pos = min(pos, len(text))
        text = text[:pos] + insert + text[pos + length :]
    return text


def _edits(n):
    return st.lists(
        st.tuples(st.integers(0, n), st.integers(0, 30), st.text(ALPHABET, max_size=8)), min_size=1, max_size=3
    )


def _valid(res):
    assert isinstance(res, Result)
    assert res.t.size >= 2 and np.all(np.diff(res.t) > 0)
    for name, values in res.channels.items():
        assert values.shape == res.t.shape and np.all(np.isfinite(values)), name


# ------------------------------------------------------------------------------ channel maps
@SETTINGS
@given(
    st.dictionaries(st.one_of(st.sampled_from(NAMES), st.text(max_size=10)), VALUES, max_size=4),
    st.sampled_from(["flat", "channels", "extra"]),
)
def test_any_channel_map_table_is_a_map_or_a_typed_error(table, shape):
    doc = {"flat": table, "channels": {"channels": table}, "extra": {"channels": table, "description": 1.5}}[shape]
    try:
        cmap = channel_map_from_dict(copy.deepcopy(doc), source="fuzz.map.toml")
    except InputError as exc:
        assert exc.source == "fuzz.map.toml"
    else:
        assert isinstance(cmap, ChannelMap) and set(cmap.specs) <= set(NAMES)


@SETTINGS
@given(edits=_edits(len(MAP_TEXT)))
def test_text_edits_of_the_shipped_map_read_or_are_a_typed_error(tmp_path, edits):
    path = tmp_path / "m.map.toml"
    path.write_text(_edit(MAP_TEXT, edits), encoding="utf-8")
    try:
        cmap = load_channel_map(path)
    except InputError as exc:
        assert path.name in str(exc)
    else:
        assert isinstance(cmap, ChannelMap)


# ------------------------------------------------------------------------------ measurements
def _csv_text():
    t = np.arange(0.0, 0.5, 0.01)
    res = Result(
        t,
        {"chassis.roll": 0.01 * np.sin(t), "tire_fl.fz": 1e4 + 0 * t, "susp_fl.travel": 0.001 * t},
        {"chassis.roll": "rad", "tire_fl.fz": "N", "susp_fl.travel": "m"},
        {"synthetic": True},
    )
    import io

    buf = io.StringIO()
    buf.write("# synthetic: true\n")
    buf.write(",".join(["t [s]"] + [f"{n} [{res.units[n]}]" for n in res.channels]) + "\n")
    np.savetxt(buf, np.column_stack([t] + list(res.channels.values())), delimiter=",", fmt="%.6g")
    return buf.getvalue()


CSV = _csv_text()


def test_the_unedited_inputs_read(tmp_path):
    path = tmp_path / "m.csv"
    path.write_text(CSV)
    _valid(read_measurement(path))
    mdf = tmp_path / "m.mf4"
    mdf.write_bytes(MDF)
    _valid(read_measurement(mdf, MAP))


@SETTINGS
@given(edits=_edits(len(CSV)), rate=st.one_of(st.none(), st.sampled_from([0.0, 50.0, 1e9, float("nan")])))
def test_text_edits_of_a_csv_measurement_read_or_are_a_typed_error(tmp_path, edits, rate):
    path = tmp_path / "m.csv"
    path.write_text(_edit(CSV, edits), encoding="utf-8")
    try:
        res = read_measurement(path, rate=rate)
    except InputError as exc:
        assert path.name in str(exc) or exc.source == "<argument>"
    else:
        _valid(res)


def test_byte_edits_of_the_shipped_mdf_read_or_are_a_typed_error(tmp_path, monkeypatch):
    # asammdf's reader object of a file it could not parse fails in its own __del__ (an
    # AttributeError, ignored by Python): gather those here instead of as warnings in later tests
    ignored = []
    monkeypatch.setattr(sys, "unraisablehook", ignored.append)
    _byte_edits(tmp_path)
    gc.collect()
    for u in ignored:
        assert isinstance(u.exc_value, AttributeError) and "MDF4" in repr(u.object), u


@SETTINGS
@given(
    flips=st.lists(st.tuples(st.integers(0, len(MDF) - 1), st.integers(0, 255)), min_size=1, max_size=6),
    cut=st.one_of(st.none(), st.integers(0, len(MDF))),
)
def _byte_edits(tmp_path, flips, cut):
    data = bytearray(MDF)
    for pos, byte in flips:
        data[pos] = byte
    if cut is not None:
        data = data[:cut]
    path = tmp_path / "m.mf4"
    path.write_bytes(bytes(data))
    try:
        res = read_measurement(path, MAP)
    except InputError as exc:
        assert path.name in str(exc)
    else:
        _valid(res)
