"""ASAM MDF4 results (exact round trip) and measurements read through a channel map (units, rates,
signs, typed refusals)."""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest

from offhighway.errors import FileFormatError, InvalidValueError, InputError, UnitError, UnknownFieldError
from offhighway.mdf import META_ATTACHMENT, MdfFile
from offhighway.result import Result
from offhighway.validation import channel_map_from_dict, load_channel_map, read_measurement

G = 9.80665


def result():
    t = np.arange(0, 1.0001, 0.01)
    ch = {
        "chassis.roll": 1e-3 * np.sin(7 * t) + 1e-310,  # a subnormal offset survives
        "tire_fl.fz": 1.2345678901234567e4 + t / 3,
        "tire_fl.mz": -0.0 * t,
        "tire_fl.kappa": np.full_like(t, 1 / 3),
    }
    units = {"chassis.roll": "rad", "tire_fl.fz": "N", "tire_fl.mz": "N*m", "tire_fl.kappa": "-"}
    meta = {
        "model": "rt",
        "maneuver": "bump",
        "step": 0.01,
        "cpu_s": 0.0123456789,
        "tire_limits": {"samples": 101, "applied": {"fl": False}},
        "notes": ["ä ö ü", None],
    }
    return Result(t, ch, units, meta)


def test_mdf_round_trip_is_exact(tmp_path):
    r = result()
    p = r.to_mdf(tmp_path / "run.mf4")
    back = Result.from_mdf(p)
    assert back.t.dtype == np.float64 and np.array_equal(back.t.view(np.uint64), r.t.view(np.uint64))
    assert back.names() == r.names()
    for n in r.names():
        assert np.array_equal(back[n].view(np.uint64), r[n].view(np.uint64)), n  # bit for bit (-0.0 too)
        assert back.units[n] == r.units[n]
    assert back.meta == r.meta
    with MdfFile(p) as f:  # the layout docs/validation.md promises
        assert f.meta == r.meta and f.groups_of("chassis.roll") == [0]
        assert any(str(a.file_name).endswith(META_ATTACHMENT) for a in f._mdf.attachments)
        assert "offhighway result" in f._mdf.header.comment and "rt" in f._mdf.header.comment


def test_write_and_read_dispatch_on_the_suffix(tmp_path):
    r = result()
    for name in ("a.csv", "a.mf4", "B.MF4"):
        back = Result.read(r.write(tmp_path / name))
        assert np.array_equal(back["tire_fl.fz"], r["tire_fl.fz"]) and back.meta == r.meta
    with pytest.raises(FileFormatError, match="suffix"):
        r.write(tmp_path / "a.txt")
    with pytest.raises(FileFormatError, match="suffix"):
        Result.read(tmp_path / "a")


def test_mdf_write_is_atomic(tmp_path, monkeypatch):
    p = result().to_mdf(tmp_path / "run.mf4")
    before = p.read_bytes()
    import offhighway.fileio as fileio

    def disk_full(fd):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(fileio.os, "fsync", disk_full)
    with pytest.raises(OSError):
        result().to_mdf(p)
    monkeypatch.undo()
    assert p.read_bytes() == before
    assert sorted(x.name for x in tmp_path.iterdir()) == ["run.mf4"]  # no temporary left


def test_a_file_that_is_not_mdf_is_refused(tmp_path):
    bad = tmp_path / "bad.mf4"
    bad.write_bytes(b"MDF     garbage" * 10)
    with pytest.raises(FileFormatError) as info:
        Result.from_mdf(bad)
    assert str(bad) in str(info.value) and "MDF" in str(info.value)
    with pytest.raises(FileFormatError, match="directory"):
        Result.from_mdf(tmp_path)


# ----------------------------------------------------------------------------- a logger's file
def foreign_mdf(path, *, roll=None, t_fast=None, acc_unit="g"):
    """A logger-style MDF4 (asammdf directly): group 0 'IMU' at 200 Hz (roll in deg, opposite
    sign; lateral acceleration in g), group 1 'SUSP' at 50 Hz (travel in mm, speed in km/h)."""
    from asammdf import MDF, Signal

    t_fast = np.arange(0, 2.0001, 0.005) if t_fast is None else t_fast
    t_slow = np.arange(0, 2.0001, 0.02)
    roll_deg = -np.degrees(0.02 * np.sin(2 * np.pi * t_fast)) if roll is None else roll
    mdf = MDF(version="4.10")
    mdf.append(
        [
            Signal(roll_deg, t_fast, name="IMU_Roll", unit="deg"),
            Signal((0.1 * np.cos(2 * np.pi * t_fast)).astype(np.float32), t_fast, name="IMU_AccY", unit=acc_unit),
            Signal(np.ones_like(t_fast), t_fast, name="Status", unit=""),
        ],
        comment="IMU 200 Hz",
    )
    mdf.append(
        [
            Signal(30 * np.sin(np.pi * t_slow), t_slow, name="Susp_FL", unit="mm"),
            Signal(np.full_like(t_slow, 36.0), t_slow, name="Speed", unit="km/h"),
        ],
        comment="SUSP 50 Hz",
    )
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        mdf.save(path, overwrite=True)
    mdf.close()
    return path


MAP = """
description = "test logger"
[channels]
"chassis.roll" = { name = "IMU_Roll", unit = "deg", sign = -1 }
"chassis.ay" = "IMU_AccY"
"susp_fl.travel" = { name = "Susp_FL", scale = 2.0, offset = -1.0 }
"chassis.speed" = "Speed"
"""


def test_a_foreign_mdf_is_read_through_a_channel_map(tmp_path):
    f = foreign_mdf(tmp_path / "log.mf4")
    (tmp_path / "map.toml").write_text(MAP)
    m = read_measurement(f, tmp_path / "map.toml")
    t = np.arange(0, 2.0001, 0.005)
    assert np.array_equal(m.t, t)  # the first mapped channel's base
    assert m.names() == ["chassis.roll", "chassis.ay", "susp_fl.travel", "chassis.speed"]
    assert m.units == {"chassis.roll": "rad", "chassis.ay": "m/s^2", "susp_fl.travel": "m", "chassis.speed": "m/s"}
    np.testing.assert_allclose(m["chassis.roll"], 0.02 * np.sin(2 * np.pi * t), rtol=0, atol=1e-15)
    np.testing.assert_allclose(m["chassis.ay"], G * 0.1 * np.cos(2 * np.pi * t), rtol=0, atol=1e-7)  # float32
    # 50 Hz group onto the 200 Hz base, (2 x - 1) mm: linear interpolation of a sine of amplitude A
    # errs by at most A (omega dt)^2 / 8
    bound = 60e-3 * (np.pi * 0.02) ** 2 / 8
    np.testing.assert_allclose(m["susp_fl.travel"], 1e-3 * (60 * np.sin(np.pi * t) - 1), rtol=0, atol=1.01 * bound)
    np.testing.assert_allclose(m["chassis.speed"], 10.0, rtol=1e-12)
    assert m.meta["kind"] == "measurement" and m.meta["channel_map"] == str(tmp_path / "map.toml")
    assert m.meta["channels"]["susp_fl.travel"] == {
        "name": "Susp_FL",
        "group": 1,
        "unit": "mm",
        "scale": 2.0,
        "offset": -1.0,
        "sign": 1,
        "rate_hz": pytest.approx(50.0),
    }
    # a given rate: a uniform base over the span every channel covers
    m100 = read_measurement(f, tmp_path / "map.toml", rate=100.0)
    assert m100.t.size == 201 and np.allclose(np.diff(m100.t), 0.01)
    np.testing.assert_allclose(m100["chassis.roll"], 0.02 * np.sin(2 * np.pi * m100.t), atol=1e-6)


def test_a_csv_measurement_with_name_unit_headers(tmp_path):
    t = np.arange(0, 1.0001, 0.01)
    Result(t, {"Roll": np.degrees(0.01 * t), "AccZ": 0.5 * t}, {"Roll": "deg", "AccZ": "g"}).to_csv(tmp_path / "m.csv")
    m = read_measurement(tmp_path / "m.csv", {"channels": {"chassis.roll": "Roll", "chassis.az": "AccZ"}})
    np.testing.assert_allclose(m["chassis.roll"], 0.01 * t, atol=1e-16)
    np.testing.assert_allclose(m["chassis.az"], 0.5 * G * t, atol=1e-14)
    # our own results need no map: the standard names are taken as they are
    own = result()
    assert read_measurement(own.to_mdf(tmp_path / "own.mf4")).names() == own.names()


def test_temperatures_in_kelvin_celsius_and_fahrenheit(tmp_path):
    """The strut's gas temperatures are in K: a logger's degC is 273.15 K above its number, its
    degF 5/9 of (number - 32) above 273.15 K (water freezes at 32 degF, boils at 212 degF)."""
    t = np.arange(0, 1.0001, 0.01)
    Result(
        t,
        {"T_C": np.full_like(t, 20.0), "T_F": np.full_like(t, 212.0), "T_K": np.full_like(t, 300.0)},
        {"T_C": "degC", "T_F": "degF", "T_K": "K"},
    ).to_csv(tmp_path / "temps.csv")
    m = read_measurement(
        tmp_path / "temps.csv", {"channels": {"strut_fl.gas_temperature": "T_C", "strut_fr.gas_temperature": "T_F"}}
    )
    np.testing.assert_allclose(m["strut_fl.gas_temperature"], 293.15, rtol=1e-15)
    np.testing.assert_allclose(m["strut_fr.gas_temperature"], 373.15, rtol=1e-14)
    k = read_measurement(tmp_path / "temps.csv", {"channels": {"strut_fl.gas_temperature": "T_K"}})
    np.testing.assert_allclose(k["strut_fl.gas_temperature"], 300.0, rtol=0)
    with pytest.raises(UnitError) as info:
        channel_map_from_dict({"channels": {"strut_fl.gas_temperature": {"name": "T", "unit": "bar"}}})
    assert "temperature" in str(info.value) and "bar" in str(info.value)


# ----------------------------------------------------------------------------- refusals
def _raises(exc_type, fn, *words):
    with pytest.raises(exc_type) as info:
        fn()
    msg = str(info.value)
    assert "Traceback" not in msg and len(msg.splitlines()) == 1
    for w in words:
        assert str(w) in msg, (w, msg)
    return info.value


def test_missing_channels_are_named(tmp_path):
    f = foreign_mdf(tmp_path / "log.mf4")
    mp = tmp_path / "map.toml"
    mp.write_text('[channels]\n"chassis.roll" = "IMU_Rol"\n')
    e = _raises(
        FileFormatError,
        lambda: read_measurement(f, mp),
        str(f),
        str(mp),
        'channels."chassis.roll".name',
        "IMU_Rol",
        "closest: IMU_Roll",
    )
    assert e.value == "IMU_Rol"
    # an MDF4 without the channel the validation needs (no map: no standard name in it)
    _raises(FileFormatError, lambda: read_measurement(f), str(f), "channel map")
    mp.write_text('[channels]\n"chassis.roll" = { name = "IMU_Roll", group = 1 }\n')
    _raises(FileFormatError, lambda: read_measurement(f, mp), str(mp), "group", "group(s) 0")


@pytest.mark.parametrize(
    "entry, field, value, exc",
    [
        ('{ name = "IMU_Roll", unit = "degx" }', 'channels."chassis.roll".unit', "degx", UnitError),
        ('{ name = "IMU_Roll", unit = "mm" }', 'channels."chassis.roll".unit', "mm", UnitError),
        ('{ name = "IMU_Roll", sign = 2 }', 'channels."chassis.roll".sign', "2", InvalidValueError),
        ('{ name = "IMU_Roll", scale = 0 }', 'channels."chassis.roll".scale', "0", InvalidValueError),
        ('{ name = "IMU_Roll", gain = 2 }', 'channels."chassis.roll".gain', "2", UnknownFieldError),
        ('{ unit = "deg" }', 'channels."chassis.roll".name', "None", InputError),
        ("42", 'channels."chassis.roll"', "42", InvalidValueError),
    ],
)
def test_bad_map_entries_name_the_map_the_key_and_the_value(tmp_path, entry, field, value, exc):
    mp = tmp_path / "map.toml"
    mp.write_text(f'[channels]\n"chassis.roll" = {entry}\n')
    _raises(exc, lambda: load_channel_map(mp), str(mp), field, value)


def test_malformed_and_unknown_maps(tmp_path):
    mp = tmp_path / "map.toml"
    mp.write_text('[channels]\n"chassis.roll" = { name = "IMU_Roll"\n')
    _raises(FileFormatError, lambda: load_channel_map(mp), str(mp), "TOML", "line")
    mp.write_text('[channels]\n"chassis.rol" = "IMU_Roll"\n')
    _raises(UnknownFieldError, lambda: load_channel_map(mp), str(mp), "chassis.rol", "did you mean 'chassis.roll'")
    mp.write_text('[chanels]\n"chassis.roll" = "IMU_Roll"\n')
    _raises(UnknownFieldError, lambda: load_channel_map(mp), str(mp), "chanels")
    _raises(FileFormatError, lambda: load_channel_map(tmp_path / "none.toml"), "none.toml", "cannot read")


def test_bad_units_in_the_file(tmp_path):
    f = foreign_mdf(tmp_path / "log.mf4", acc_unit="furlong")
    _raises(UnitError, lambda: read_measurement(f, {"chassis.ay": "IMU_AccY"}), str(f), "IMU_AccY", "furlong")
    f = foreign_mdf(tmp_path / "log2.mf4", acc_unit="km/h")
    _raises(UnitError, lambda: read_measurement(f, {"chassis.ay": "IMU_AccY"}), str(f), "km/h", "m/s^2")
    _raises(UnitError, lambda: read_measurement(f, {"chassis.az": "Status"}), str(f), "Status", "no unit")
    # "g" is a mass on a mass channel and the standard gravity on an acceleration only
    from offhighway.validation.measurement import measurement_unit

    assert measurement_unit("g", "m/s^2").factor == G and measurement_unit("g", "kg").factor == 1e-3


def test_non_monotonic_time_and_nans_are_refused(tmp_path):
    t = np.arange(0, 2.0001, 0.005)
    t_bad = t.copy()
    t_bad[100] = t_bad[99]
    roll = np.zeros_like(t)
    f = tmp_path / "t.mf4"
    from asammdf import MDF, Signal

    mdf = MDF(version="4.10")
    mdf.append([Signal(roll, t_bad, name="IMU_Roll", unit="deg")])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        mdf.save(f, overwrite=True)
    mdf.close()
    _raises(
        InvalidValueError,
        lambda: read_measurement(f, {"chassis.roll": "IMU_Roll"}),
        str(f),
        "IMU_Roll",
        "time",
        "sample 100",
    )
    roll_nan = roll.copy()
    roll_nan[7] = math.nan
    g = foreign_mdf(tmp_path / "nan.mf4", roll=roll_nan)
    _raises(
        InvalidValueError,
        lambda: read_measurement(g, {"chassis.roll": "IMU_Roll"}),
        str(g),
        "IMU_Roll",
        "non-finite",
        "t = 0.035",
    )
    _raises(FileFormatError, lambda: read_measurement(tmp_path / "x.txt"), "x.txt")


def test_a_map_given_as_a_dict_is_checked_alike():
    with pytest.raises(UnknownFieldError) as info:
        channel_map_from_dict({"channels": {"chassis.roll": {"name": "R", "sgn": -1}}})
    assert "<memory>" in str(info.value) and "sgn" in str(info.value)


def test_a_file_of_several_groups_is_read_one_group_at_a_time(tmp_path):
    """``Result.from_mdf`` of a logger's file: no group named is a typed error naming the groups
    (nothing dropped silently); a named group gives its channels on its own time base."""
    f = foreign_mdf(tmp_path / "log.mf4")
    with pytest.raises(FileFormatError, match="several groups") as info:
        Result.from_mdf(f)
    assert "IMU_Roll" in str(info.value) and "Susp_FL" in str(info.value)
    slow = Result.from_mdf(f, group=1)
    assert slow.names() == ["Susp_FL", "Speed"] and slow.units["Susp_FL"] == "mm"
    np.testing.assert_array_equal(slow.t, np.arange(0, 2.0001, 0.02))
    np.testing.assert_allclose(slow["Susp_FL"], 30 * np.sin(np.pi * slow.t), rtol=0, atol=1e-12)
    with pytest.raises(FileFormatError, match="no such channel group"):
        Result.from_mdf(f, group=5)
