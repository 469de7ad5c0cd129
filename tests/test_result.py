"""Result: named channels with units, CSV round trip, and bad input."""

import numpy as np
import pytest

from offhighway.channels import standard_channels
from offhighway.errors import FileFormatError, InvalidValueError
from offhighway.result import Result


def make():
    t = np.linspace(0, 1, 11)
    return Result(
        t,
        {"chassis.roll": np.sin(t) * 1e-3, "tire_fl.fz": 1e4 + t / 3},
        {"chassis.roll": "rad", "tire_fl.fz": "N"},
        {"model": "rt", "step": 1e-3},
    )


def test_csv_round_trip_is_exact(tmp_path):
    r = make()
    p = r.to_csv(tmp_path / "r.csv")
    back = Result.from_csv(p)
    assert np.array_equal(back.t, r.t)
    for n in r.names():
        assert np.array_equal(back[n], r[n]) and back.units[n] == r.units[n]
    assert back.meta == r.meta
    assert (
        p.read_text().splitlines()[0].startswith("t [s],chassis.roll [rad],tire_fl.fz [N]")
    )  # the header first: no comment lines


def test_bad_results_and_files(tmp_path):
    with pytest.raises(InvalidValueError):
        Result([0, 1], {"a": [1, 2, 3]}, {"a": "m"})
    with pytest.raises(InvalidValueError):
        Result([0, 1], {"a": [1, 2]}, {})
    r = make()
    r.channels["chassis.roll"][3] = np.nan
    with pytest.raises(InvalidValueError) as info:
        r.check_finite()
    assert "chassis.roll" in str(info.value) and "0.3" in str(info.value)
    bad = tmp_path / "bad.csv"
    bad.write_text("t [s],x [m]\n0,1\n1,zz\n")
    with pytest.raises(FileFormatError) as info:
        Result.from_csv(bad)
    assert "line 3" in str(info.value)
    with pytest.raises(KeyError, match="no channel"):
        make()["nope"]


def test_standard_channels_have_units():
    ch = standard_channels()
    assert ch["chassis.roll"] == "rad" and ch["tire_rr.fz"] == "N" and ch["susp_fl.travel"] == "m"
    assert len(ch) == len(set(ch))
