"""A channel's excitation: its range against its unit's noise floor and, for forces and pressures,
against its own mean level; a static offset over a range that is small against the level is
reported as an offset, not as a percentage of the range.  Closed forms on synthetic signals:
``mb = L + A sin(w t)`` over whole periods has the range ``2 A``, the mean ``L``, and a constant
error ``d`` has ``RMS(e) = mean(e) = d``, so the NRMSE is ``100 d / (2 A)``."""

from __future__ import annotations

import numpy as np
import pytest

from offhighway.validation import compare as C
from offhighway.validation.run import format_table


def _t(n_periods=8, n=16000):
    return np.linspace(0.0, float(n_periods), n, endpoint=False)


def _pressure(level=4.4e6, amplitude=4.0e4):
    """A strut pressure wandering 80 kPa about 4.4 MPa (the hydro tractor rolling on flat ground)."""
    t = _t()
    return t, level + amplitude * np.sin(2 * np.pi * t)


def test_a_static_offset_over_a_small_range_is_an_offset():
    t, mb = _pressure()
    m = C.channel_metrics(t, mb - 4.0e3, mb, "strut_fl.pressure", "Pa", threshold=5.0)
    # 4 kPa over an 80 kPa range: 5 % of the range -- the percentage failure of the quick run -- but
    # 0.09 % of the 4.4 MPa level, with nothing left once the offset is out
    assert m.nrmse_pct == pytest.approx(100 * 4.0e3 / 8.0e4, rel=1e-9)
    assert m.excitation == "level" and not m.excited
    assert m.offset == pytest.approx(-4.0e3, rel=1e-9) and m.level == pytest.approx(4.4e6, rel=1e-9)
    assert m.offset_pct == pytest.approx(100 * 4.0e3 / 4.4e6, rel=1e-9)
    assert m.nrmse_dyn_pct == pytest.approx(0.0, abs=1e-9)
    assert m.passed
    d = m.to_dict()
    assert d["excitation"] == "level" and d["offset"] == pytest.approx(-4.0e3) and d["pass"]


def test_an_offset_beyond_the_threshold_of_the_level_fails():
    t, mb = _pressure()
    assert not C.channel_metrics(t, mb + 0.06 * 4.4e6, mb, "p", "Pa", threshold=5.0).passed  # 6 % of the level
    assert C.channel_metrics(t, mb + 0.04 * 4.4e6, mb, "p", "Pa", threshold=5.0).passed


def test_the_response_is_still_judged_against_the_range():
    t, mb = _pressure()
    # no offset, the wiggle 30 % too large: RMS(e) = 0.3 A / sqrt(2) of the range 2 A = 10.6 %
    rt = 4.4e6 + 1.3 * 4.0e4 * np.sin(2 * np.pi * t)
    m = C.channel_metrics(t, rt, mb, "p", "Pa", threshold=5.0)
    assert m.excitation == "level" and m.offset == pytest.approx(0.0, abs=1e-6)
    assert m.nrmse_dyn_pct == pytest.approx(100 * 0.3 / np.sqrt(2) / 2, rel=1e-6)
    assert not m.passed


def test_a_range_beyond_the_level_fraction_is_dynamic():
    # the bump moves the strut pressure by 46 % of its level: the NRMSE, offset included, decides
    t, mb = _pressure(amplitude=0.2 * 4.4e6)
    m = C.channel_metrics(t, mb - 0.1 * 2 * 0.2 * 4.4e6, mb, "p", "Pa", threshold=5.0)
    assert m.excitation == "dynamic" and m.excited
    assert m.nrmse_pct == pytest.approx(10.0, rel=1e-9) and not m.passed


@pytest.mark.parametrize("unit, level", [("K", 293.15), ("m", 0.65), ("m^3", 1e-4)])
def test_a_level_means_nothing_for_other_units(unit, level):
    """A gas temperature's 293 K, a wheel centre's height: their mean is no scale of the response."""
    t = _t()
    mb = level + 0.02 * level * np.sin(2 * np.pi * t)
    floors = {unit: 1e-9}
    m = C.channel_metrics(t, mb, mb, "x", unit, floors=floors)
    assert m.excitation == "dynamic"


def test_the_noise_floor_comes_first():
    t = _t()
    mb = 1.6e4 + 10.0 * np.sin(2 * np.pi * t)  # 20 N of range: below the 50 N floor
    m = C.channel_metrics(t, mb + 30.0, mb, "strut_fl.force", "N")
    assert m.excitation == "noise" and m.passed  # |e| = 30 N <= 50 N


def test_the_table_shows_the_offset_and_why():
    t, mb = _pressure()
    m = C.channel_metrics(t, mb - 4.0e3, mb, "strut_fl.pressure", "Pa", threshold=5.0)
    summary = {
        "threshold_pct": 5.0,
        "gate": "nrmse",
        "models": {"mb": {"model": "mb"}},
        "passed": True,
        "exit_status": 0,
        "maneuvers": {"rough": {"status": "ok", "channels": {m.name: m.to_dict()}}},
    }
    text = format_table(summary)
    line = next(ln for ln in text.splitlines() if "strut_fl.pressure" in ln)
    assert "-4000" in line and "pass (not excited" in line and "offset 0.0909 % of the level" in line
