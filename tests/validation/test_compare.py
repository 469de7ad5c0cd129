"""Metric functions against closed-form values."""

from __future__ import annotations

import math

import numpy as np
import pytest

from offhighway.errors import InvalidValueError
from offhighway.validation import compare as C
from offhighway.validation.frf import h1


def _t(n_periods=10, f=1.0, n=20000):
    return np.linspace(0.0, n_periods / f, n, endpoint=False)


@pytest.mark.parametrize("phi", [0.05, 0.3, 1.0, math.pi])
def test_nrmse_of_a_phase_shifted_sine(phi):
    # e = sin(wt + phi) - sin(wt) = 2 sin(phi/2) cos(wt + phi/2): RMS = sqrt(2) |sin(phi/2)|; range(mb) = 2
    t = _t()
    mb, rt = np.sin(2 * np.pi * t), np.sin(2 * np.pi * t + phi)
    assert C.nrmse_pct(rt, mb) == pytest.approx(100 * abs(math.sin(phi / 2)) / math.sqrt(2), rel=1e-6)
    assert C.peak_err_pct(rt, mb) == pytest.approx(0.0, abs=1e-3)  # same amplitude
    m = C.channel_metrics(t, rt, mb, "x", "m", threshold=5.0)
    assert m.max_abs_err == pytest.approx(2 * abs(math.sin(phi / 2)), rel=1e-6)
    assert m.passed == (100 * abs(math.sin(phi / 2)) / math.sqrt(2) <= 5.0)


def test_constant_offset():
    A, c = 0.02, 0.001
    t = _t()
    mb = A * np.sin(2 * np.pi * t)
    rt = mb + c
    m = C.channel_metrics(t, rt, mb, "susp_fl.travel", "m", threshold=5.0)
    assert m.nrmse_pct == pytest.approx(100 * c / (2 * A), rel=1e-9)  # 2.5 %
    assert m.peak_err_pct == pytest.approx(100 * c / A, rel=1e-6)  # (A + c - A) / A = 5 %
    assert m.max_abs_err == pytest.approx(c, rel=1e-12)
    assert m.unit == "m" and m.passed and m.excited
    assert "constant offset" in C.diagnose(t, rt, mb)


def test_scaled_signal_peak_error():
    t = _t()
    mb = 3.0 * np.sin(2 * np.pi * t) + 10.0
    rt = 1.1 * mb
    # peak of mb = 13, of rt = 14.3
    assert C.peak_err_pct(rt, mb) == pytest.approx(10.0, rel=1e-6)
    # e = 0.1 mb: RMS = 0.1 sqrt(10^2 + 3^2 / 2); range = 6
    assert C.nrmse_pct(rt, mb) == pytest.approx(100 * 0.1 * math.sqrt(100 + 4.5) / 6, rel=1e-6)


def test_threshold_and_gate():
    t = _t()
    mb = np.sin(2 * np.pi * t)
    rt = 1.08 * mb  # NRMSE = 100 * 0.08 / sqrt(2) / 2 = 2.83 %, peak 8 %
    assert C.nrmse_pct(rt, mb) == pytest.approx(800 / math.sqrt(2) / 200, rel=1e-6)
    assert C.channel_metrics(t, rt, mb, unit="m", threshold=5.0).passed
    assert not C.channel_metrics(t, rt, mb, unit="m", threshold=5.0, gate="nrmse+peak").passed
    assert not C.channel_metrics(t, rt, mb, unit="m", threshold=2.0).passed
    with pytest.raises(InvalidValueError):
        C.channel_metrics(t, rt, mb, gate="peak-only")


def test_not_excited_channel_is_judged_on_its_floor():
    t = _t()
    mb = 1e-6 * np.sin(2 * np.pi * t)  # a yaw of a micro-radian: below the 1 mrad floor
    rt = -mb
    m = C.channel_metrics(t, rt, mb, "chassis.yaw", "rad", threshold=5.0)
    assert not m.excited and m.nrmse_pct == pytest.approx(100 * math.sqrt(2) * 1e-6 / 2e-6, rel=1e-6)
    assert m.passed  # |e| <= 2e-6 rad << 1e-3 rad
    m2 = C.channel_metrics(t, mb + 0.01, mb, "chassis.yaw", "rad", threshold=5.0)
    assert not m2.passed  # 10 mrad apart: fails
    m3 = C.channel_metrics(t, rt, mb, "chassis.yaw", "rad", threshold=5.0, floors={})
    assert m3.excited and not m3.passed  # without floors: the bare NRMSE (70 %)


def test_constant_reference():
    assert C.nrmse_pct(np.ones(5), np.ones(5)) == 0.0
    assert C.nrmse_pct(np.ones(5) * 2, np.ones(5)) == math.inf
    d = C.channel_metrics(np.arange(5.0), np.ones(5) * 2, np.ones(5), unit="furlong").to_dict()
    assert d["nrmse_pct"] is None and d["pass"] is False  # JSON-safe, and no silent pass


def test_scalar_metrics():
    m = C.scalar_metrics(0.52, 0.50, "iso2631.seat.aw_z", "m/s^2", threshold=5.0)
    assert m.nrmse_pct == pytest.approx(4.0) and m.peak_err_pct == pytest.approx(4.0)
    assert m.max_abs_err == pytest.approx(0.02) and m.passed
    assert not C.scalar_metrics(0.56, 0.50, unit="m/s^2").passed
    tiny = C.scalar_metrics(2e-12, 1e-13, unit="m/s^2")  # a lateral value of numerical noise
    assert not tiny.excited and tiny.passed


def test_common_time_base_and_align():
    from offhighway.result import Result

    ta = np.arange(0.0, 2.0 + 1e-12, 0.001)
    tb = np.arange(0.5, 3.0 + 1e-12, 0.002)
    t = C.common_time_base(ta, tb)
    assert t[0] == pytest.approx(0.5) and t[-1] == pytest.approx(2.0)
    assert np.allclose(np.diff(t), 0.002)
    a = Result(ta, {"x": 3 * ta + 1}, {"x": "m"})
    b = Result(tb, {"x": 3 * tb + 1}, {"x": "m"})
    tt, al = C.align(a, b, ["x"])
    assert np.allclose(al["x"][0], 3 * tt + 1) and np.allclose(al["x"][1], 3 * tt + 1)  # linear: exact
    with pytest.raises(InvalidValueError):
        C.common_time_base([0, 1], [2, 3])


def test_resample_removes_what_the_coarse_base_cannot_hold():
    """2 ms samples onto a 10 ms base (Nyquist 50 Hz): a 12 Hz sine passes (the filter's gain at
        12/40 of its cut-off is 1 - 1e-6 after the two passes); a 130 Hz sine, which plain sampling
        aliases to |130 - 100| = 30 Hz at full amplitude, is removed; a ramp plus a level passes as
        it is; a source already at the base's step is left unchanged at its samples.  (The filter's
    start-up transient at the ends is a few 1e-3 of the amplitude within 0.2 s.)"""
    ts = np.arange(0.0, 4.0 + 1e-12, 0.002)
    t = np.arange(0.0, 4.0 + 1e-12, 0.01)
    low = np.sin(2 * np.pi * 12.0 * ts)
    err = np.abs(C.resample(ts, low, t) - np.sin(2 * np.pi * 12.0 * t))
    assert err[20:-20].max() < 1e-6 and err.max() < 5e-3  # inside; the ends' transients
    high = np.sin(2 * np.pi * 130.0 * ts)
    aliased = np.interp(t, ts, high)
    assert np.sqrt(np.mean(aliased**2)) > 0.5  # without the filter: a 30 Hz ghost
    assert np.sqrt(np.mean(C.resample(ts, high, t) ** 2)) < 1e-3  # with it: gone
    ramp = 7.0 + 3.0 * ts
    assert np.allclose(C.resample(ts, ramp, t), 7.0 + 3.0 * t, rtol=0, atol=1e-9)
    same = np.cos(2 * np.pi * 130.0 * t)
    assert np.array_equal(C.resample(t, same, t), same)


def test_diagnose_time_lag():
    t = np.arange(0.0, 10.0, 0.002)
    mb = np.sin(2 * np.pi * 0.7 * t)
    rt = np.sin(2 * np.pi * 0.7 * (t - 0.05))
    cause = C.diagnose(t, rt, mb)
    assert "time lag" in cause and "lags by 50 ms" in cause


def test_diagnose_concentrated_at_events():
    t = np.arange(0.0, 10.0, 0.002)
    mb = np.sin(2 * np.pi * 0.3 * t)
    ev = (t > 4.0) & (t < 4.5)
    rt = mb + np.where(ev, 0.3 * np.sin(2 * np.pi * 6 * t), 0.0)
    assert "contact events" in C.diagnose(t, rt, mb, ev)
    assert C.diagnose(t, rt, mb) is None  # no events given: no cause claimed


def test_diagnose_drift_and_nothing():
    t = np.arange(0.0, 10.0, 0.002)
    mb = np.sin(2 * np.pi * 0.5 * t)
    assert "drift" in C.diagnose(t, mb + 0.01 * t, mb)
    rng = np.random.default_rng(1)
    assert C.diagnose(t, mb + 0.05 * rng.standard_normal(t.size), mb) is None


def test_h1_of_a_known_filter():
    from scipy import signal

    fs = 500.0
    rng = np.random.default_rng(3)
    u = rng.standard_normal(200_000)
    b, a = signal.butter(2, 8.0, fs=fs)  # 2nd-order low pass at 8 Hz
    y = signal.lfilter(b, a, u)
    f, H, coh = h1(u, y, fs, nperseg=4096)
    _, Hx = signal.freqz(b, a, worN=f, fs=fs)
    sel = (f > 0.5) & (f < 20.0)
    assert np.allclose(np.abs(H[sel]), np.abs(Hx[sel]), rtol=0.03, atol=1e-3)
    assert np.all(coh[sel] > 0.98)
