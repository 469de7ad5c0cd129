"""Generated roads: ISO 8608 classes, bumps, ISO 5008 stand-in, extension policies."""

import math

import numpy as np
import pytest

from offhighway.errors import InvalidValueError
from offhighway.road import (
    FlatRoad,
    RoadExtentError,
    TrackRoad,
    bump,
    class_limits,
    estimate_psd,
    fit_gd_n0,
    iso5008,
    iso8608,
)


@pytest.mark.parametrize("cls", ["A", "C", "E", "H"])
def test_iso8608_psd_in_class_band(cls):
    road = iso8608(cls, length=400.0, dx=0.05, seed=3)
    lo, mean, hi = class_limits(cls)
    for z in (road.z_left, road.z_right):
        n, g = estimate_psd(z, 0.05)
        band = (n >= 0.05) & (n <= 2.0)
        # fitted level within the class limits (ISO 8608: Gd(n0) between half and twice the mean)
        gfit = fit_gd_n0(n, g)
        assert lo < gfit < hi
        assert gfit == pytest.approx(mean, rel=0.2)
        # and the slope is w = 2: log-log fit of the estimate
        w = -np.polyfit(np.log(n[band]), np.log(g[band]), 1)[0]
        assert w == pytest.approx(2.0, abs=0.15)


def test_iso8608_variance_matches_integral_and_seed():
    # sigma^2 = int Gd(n) dn = Gd0 n0^2 (1/n_min - 1/n_max) for w = 2 (analytic)
    road = iso8608("D", length=1000.0, dx=0.05, seed=11, n_min=0.05, n_max=5.0)
    expect = 1024e-6 * 0.01 * (1 / 0.05 - 1 / 5.0)
    assert np.var(road.z_left) == pytest.approx(expect, rel=0.15)
    again = iso8608("D", length=1000.0, dx=0.05, seed=11, n_min=0.05, n_max=5.0)
    np.testing.assert_array_equal(road.z_left, again.z_left)
    other = iso8608("D", length=1000.0, dx=0.05, seed=12, n_min=0.05, n_max=5.0)
    assert not np.allclose(road.z_left, other.z_left)


def test_iso8608_coherence():
    from scipy.signal import coherence

    road = iso8608("C", length=2000.0, dx=0.1, seed=2, track=1.9, n_min=0.01, n_max=4.0)
    n, c = coherence(road.z_left, road.z_right, fs=10.0, nperseg=2048)
    for nq in (0.02, 0.06):
        i = np.argmin(abs(n - nq))
        sel = slice(max(i - 3, 1), i + 4)
        assert np.mean(c[sel]) == pytest.approx(np.exp(-2 * np.pi * nq * 1.9) ** 2, abs=0.1)
    hi = (n > 1.0) & (n < 3.0)
    assert np.mean(c[hi]) < 0.2  # short waves uncorrelated (estimator bias ~ 1/segments)
    same = iso8608("C", length=200.0, seed=2, coherence=1.0)
    np.testing.assert_allclose(same.z_left, same.z_right, atol=1e-12)
    with pytest.raises(InvalidValueError, match="road_class"):
        iso8608("Z")


@pytest.mark.parametrize("shape", ["half-sine", "trapezoid", "cleat"])
def test_bump_shapes_one_sided(shape):
    r = bump(side="right", shape=shape, height=0.1, length=0.6, width=0.5, x0=2.0, track=1.9, ramp=0.15)
    yr, yl = -0.95, 0.95
    assert r.height(2.3, yr) == pytest.approx(0.1)  # middle of the obstacle, right track
    assert r.height(2.3, yl) == 0.0  # left track untouched
    assert r.height(1.9, yr) == 0.0 and r.height(2.7, yr) == 0.0
    assert r.height(2.3, yr + 0.3) == 0.0  # beyond its width
    q = r.height(2.15, yr)
    expect = {"half-sine": 0.1 * math.sin(math.pi * 0.15 / 0.6), "trapezoid": 0.1, "cleat": 0.1}[shape]
    assert q == pytest.approx(expect)
    if shape == "trapezoid":
        assert r.height(2.075, yr) == pytest.approx(0.05)
    with pytest.raises(InvalidValueError, match="side"):
        bump(side="middle")


def test_iso5008_synthetic_is_labelled(tmp_path):
    for kind, L in (("smooth", 100.0), ("rough", 35.0)):
        r = iso5008(kind, track_width=1.88)
        assert "SYNTHETIC" in r.name and r.metadata["synthetic"] is True
        assert r.x[-1] - r.x[0] == pytest.approx(L)
        assert r.track == 1.88
    f = tmp_path / "t.csv"
    f.write_text("x [m], z_left [mm], z_right [mm]\n0,0,0\n1,10,20\n2,0,0\n")
    u = iso5008("rough", ordinates=f)
    assert u.metadata["synthetic"] is False and "SYNTHETIC" not in u.name
    assert u.height(1.0, 5.0) == pytest.approx(0.01) and u.height(1.0, -5.0) == pytest.approx(0.02)


def test_extension_policies_on_track_road():
    x = np.array([0.0, 1.0, 2.0])
    err = TrackRoad(x, [0.1, 0.2, 0.3], track=1.0)
    with pytest.raises(RoadExtentError) as ei:
        err.height([0.5, 2.5], 0.0)
    assert ei.value.value == (2.5, 0.0) and "[0.0, 2.0]" in str(ei.value)
    hold = TrackRoad(x, [0.1, 0.2, 0.3], track=1.0, extension="hold")
    assert hold.height(5.0, 0.0) == pytest.approx(0.3)
    flat = TrackRoad(x, [0.1, 0.2, 0.3], track=1.0, extension="flat")
    assert flat.height(5.0, 0.0) == pytest.approx(0.2)  # mean of the track ends
    assert flat.height(1.0, 0.0) == pytest.approx(0.2)
    np.testing.assert_allclose(flat.normal(5.0, 0.0), [0, 0, 1])
    n = err.normal(1.0, 0.0)
    np.testing.assert_allclose(n, np.array([-0.1, 0, 1]) / math.sqrt(1.01))
    np.testing.assert_allclose(FlatRoad().normal([1, 2], 0), [[0, 0, 1], [0, 0, 1]])
