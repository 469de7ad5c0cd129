"""The measured validation's inputs at their limits: a channel map's scale that makes the samples
infinite, a CSV whose time column is not in seconds, and the library's own bounds on the
threshold and the offset search (shared with the CLI) -- each refused as one typed line before
any model runs, or read correctly."""

from __future__ import annotations

import numpy as np
import pytest

from offhighway.cli import main
from offhighway.errors import FileFormatError, InvalidValueError
from offhighway.result import Result
from offhighway.validation import estimate_offset, read_measurement, validate_measured
from offhighway.validation.measured import MAX_OFFSET_LIMIT_S, MAX_THRESHOLD_PCT
from offhighway.validation.measurement import MAX_ABS_SCALE, load_channel_map


def _csv(path, time_header="t [s]", t=(0.0, 0.01, 0.02, 0.03), roll=(0.0, 1.0, 2.0, 3.0), unit="deg"):
    lines = [f"{time_header},IMU_Roll [{unit}]"] + [f"{a!r},{b!r}" for a, b in zip(t, roll)]
    path.write_text("\n".join(lines) + "\n")
    return path


def _map(path, entry):
    path.write_text(f'[channels]\n"chassis.roll" = {entry}\n')
    return path


def _one_line(exc, *words):
    text = str(exc)
    assert "\n" not in text, text
    for w in words:
        assert w in text, (w, text)


@pytest.mark.parametrize("value", ["1e308", "-1e308", "1e10"])
def test_a_scale_or_offset_beyond_the_bound_is_refused(tmp_path, value):
    for key in ("scale", "offset"):
        m = _map(tmp_path / f"{key}.toml", f'{{ name = "IMU_Roll", {key} = {value} }}')
        with pytest.raises(InvalidValueError) as err:
            load_channel_map(m)
        _one_line(err.value, str(m), f'channels."chassis.roll".{key}', f"{MAX_ABS_SCALE:g}")


def test_a_conversion_that_overflows_is_refused_not_read_as_inf(tmp_path):
    """Within the bound, a huge sample times the scale still overflows: 1e300 deg x 1e9 is
    beyond the largest float (1.8e308), so the converted sample would be inf."""
    p = _csv(tmp_path / "run.csv", roll=(0.0, 1e300, 0.0, 0.0))
    m = _map(tmp_path / "map.toml", '{ name = "IMU_Roll", scale = 1e9 }')
    with pytest.raises(InvalidValueError) as err:
        read_measurement(p, m)
    _one_line(err.value, str(m), 'channels."chassis.roll".scale', "sample 1", "must be finite")


def test_a_scale_within_bounds_converts_by_hand(tmp_path):
    p = _csv(tmp_path / "run.csv", roll=(0.0, 1.0, 2.0, 3.0))
    m = _map(tmp_path / "map.toml", '{ name = "IMU_Roll", scale = 2.0, offset = 0.5 }')
    res = read_measurement(p, m)
    np.testing.assert_allclose(res["chassis.roll"], np.radians(2.0 * np.array([0.0, 1.0, 2.0, 3.0]) + 0.5))


@pytest.mark.parametrize("header, factor", [("t [s]", 1.0), ("t [ms]", 1e-3), ("t [min]", 60.0)])
def test_the_time_columns_unit_is_honoured(tmp_path, header, factor):
    raw_t = (0.0, 10.0, 20.0, 30.0)
    p = _csv(tmp_path / "run.csv", time_header=header, t=raw_t)
    m = _map(tmp_path / "map.toml", '"IMU_Roll"')
    res = read_measurement(p, m)
    np.testing.assert_allclose(res.t, np.array(raw_t) * factor)
    np.testing.assert_allclose(Result.from_csv(p).t, np.array(raw_t) * factor)


@pytest.mark.parametrize("header", ["t [m]", "t [-]", "t []", "t [furlong]"])
def test_a_time_column_not_in_a_time_unit_is_refused(tmp_path, header):
    p = _csv(tmp_path / "run.csv", time_header=header)
    with pytest.raises(FileFormatError) as err:
        Result.from_csv(p)
    _one_line(err.value, str(p), "header column 1", header, "must be a time")


def test_a_deeply_nested_csv_meta_line_or_map_is_refused_typed(tmp_path):
    deep = "[" * 100_000 + "]" * 100_000
    p = tmp_path / "run.csv"
    p.write_text(f"# source: {deep}\nt [s],IMU_Roll [deg]\n0,0\n0.01,1\n")
    with pytest.raises(FileFormatError) as err:
        read_measurement(p, {"channels": {"chassis.roll": "IMU_Roll"}})
    _one_line(err.value, str(p), "nested too deeply")
    m = tmp_path / "map.toml"
    m.write_text(f'description = "x"\n[channels]\n"chassis.roll" = {{ name = "IMU_Roll", group = {deep} }}\n')
    with pytest.raises(FileFormatError) as err:
        load_channel_map(m)
    _one_line(err.value, str(m), "nested too deeply")


@pytest.mark.parametrize(
    "kw, fld",
    [
        ({"threshold": 1e308}, "threshold"),
        ({"threshold": 0.0}, "threshold"),
        ({"threshold": float("nan")}, "threshold"),
        ({"threshold": MAX_THRESHOLD_PCT * 1.01}, "threshold"),
        ({"max_offset": 1e6}, "max_offset"),
        ({"max_offset": MAX_OFFSET_LIMIT_S * 1.01}, "max_offset"),
        ({"max_offset": 0.0}, "max_offset"),
        ({"duration": 1e308}, "duration"),
        ({"offset": 1e308}, "offset"),
    ],
)
def test_the_library_has_the_clis_bounds(tmp_path, kw, fld):
    """Refused before the measurement is read (it does not exist) or a model runs."""
    with pytest.raises(InvalidValueError) as err:
        validate_measured(None, "bump", tmp_path / "missing.csv", tmp_path / "out", progress=False, **kw)
    _one_line(err.value, fld)
    assert not (tmp_path / "out").exists()


def test_an_output_folder_that_cannot_be_written_is_refused_first(tmp_path):
    """As the validation against the multibody model: a file where the folder would be is refused
    before the measurement is read (it does not exist) or a model runs."""
    a_file = tmp_path / "plain.txt"
    a_file.write_text("x")
    for where in (a_file, a_file / "sub"):
        with pytest.raises(InvalidValueError) as err:
            validate_measured(None, "bump", tmp_path / "missing.csv", where, progress=False)
        _one_line(err.value, "out_dir", "cannot be written")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["plain.txt"]


def test_estimate_offset_bounds_its_window():
    t = np.arange(200) * 0.01
    r = Result(t, {"chassis.roll": np.sin(t)}, {"chassis.roll": "rad"})
    with pytest.raises(InvalidValueError) as err:
        estimate_offset(r, r, max_offset=1e6)
    _one_line(err.value, "max_offset", f"{MAX_OFFSET_LIMIT_S:g}")


def test_the_cli_shares_the_offset_bound(tmp_path, capsys):
    p = _csv(tmp_path / "run.csv")
    rc = main(
        [
            "validate",
            "--reference",
            str(p),
            "--maneuver",
            "bump",
            "--max-offset",
            str(MAX_OFFSET_LIMIT_S * 2),
            "--out",
            str(tmp_path / "v"),
        ]
    )
    err = capsys.readouterr().err
    assert rc == 2 and len(err.strip().splitlines()) == 1 and "--max-offset" in err, err


def test_a_bad_scale_is_one_line_exit_2_from_the_cli(tmp_path, capsys):
    p = _csv(tmp_path / "run.csv")
    m = _map(tmp_path / "map.toml", '{ name = "IMU_Roll", scale = 1e308 }')
    rc = main(
        ["validate", "--reference", str(p), "--channel-map", str(m), "--maneuver", "bump", "--out", str(tmp_path / "v")]
    )
    err = capsys.readouterr().err
    assert rc == 2 and len(err.strip().splitlines()) == 1 and "scale" in err and "1e+308" in err, err
