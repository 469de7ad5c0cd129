"""The ramp-in of a sloped road and the conical hill: heights and normals against hand values,
C1/C2 continuity, the spec grammar, the refusals."""

import math

import numpy as np
import pytest

from offhighway.errors import InvalidValueError
from offhighway.road import HillRoad, bump, flat, from_spec, hill, plane, sloped
from offhighway.road.grid import sample_road

T10, T15 = math.tan(math.radians(10.0)), math.tan(math.radians(15.0))


def _numeric_normal(road, x, y, h=1e-6):
    gx = (road.height(x + h, y) - road.height(x - h, y)) / (2 * h)
    gy = (road.height(x, y + h) - road.height(x, y - h)) / (2 * h)
    n = np.stack([-gx, -gy, np.ones_like(gx)], axis=-1)
    return n / np.linalg.norm(n, axis=-1, keepdims=True)


def test_cross_slope_ramp_by_hand():
    r = plane(cross_deg=10.0, ramp_start=5.0, ramp_length=15.0)
    # level before the ramp, the full plane after it, half of it at the ramp's middle (w(1/2) = 1/2)
    assert r.height(4.9, 1.0) == 0.0 and r.height(-100.0, -3.0) == 0.0
    assert r.height(20.0, 1.0) == pytest.approx(T10, rel=1e-14)
    assert r.height(50.0, -2.0) == pytest.approx(-2 * T10, rel=1e-14)
    assert r.height(12.5, 1.0) == pytest.approx(0.5 * T10, rel=1e-14)
    # t = 0.2: w = 10 (0.008) - 15 (0.0016) + 6 (0.00032) = 0.05792
    assert r.height(8.0, 2.0) == pytest.approx(2 * 0.05792 * T10, rel=1e-12)
    # the contour line y = 0 stays level through the ramp
    assert np.all(r.height(np.linspace(-5, 40, 91), 0.0) == 0.0)
    # normals: vertical before, the plane's after, the analytic twist inside (dz/dx = y w' tan c)
    np.testing.assert_allclose(r.normal(0.0, 1.0), [0, 0, 1], atol=0)
    np.testing.assert_allclose(r.normal(30.0, 1.0), np.array([0, -T10, 1]) / math.hypot(1, T10), rtol=1e-14)
    # at the middle w' = 30 (1/16) / 15 = 0.125 1/m: dz/dx = 0.125 y tan c
    n = r.normal(12.5, 1.0)
    expect = np.array([-0.125 * T10, -0.5 * T10, 1.0])
    np.testing.assert_allclose(n, expect / np.linalg.norm(expect), rtol=1e-13)
    x, y = np.array([5.5, 9.0, 12.0, 19.7]), np.array([0.95, -0.95, 2.0, -1.0])
    np.testing.assert_allclose(r.normal(x, y), _numeric_normal(r, x, y), atol=1e-8)


def test_grade_ramp_is_a_smooth_vertical_curve():
    g = math.tan(math.radians(5.0))
    r = sloped(flat(), grade_deg=5.0, ramp_start=0.0, ramp_length=10.0)
    # W(x) = L (2.5 t^4 - 3 t^5 + t^6): at t = 1 L / 2; beyond, x - ramp_start - L / 2
    assert r.height(10.0, 0.0) == pytest.approx(5.0 * g, rel=1e-13)
    assert r.height(30.0, 7.0) == pytest.approx(25.0 * g, rel=1e-13)
    # C1 at both ends of the ramp: the slope is 0 at its start and tan(grade) at its end
    for x, slope in ((0.0, 0.0), (10.0, g)):
        d = (r.height(x + 1e-6, 0.0) - r.height(x - 1e-6, 0.0)) / 2e-6
        assert d == pytest.approx(slope, abs=1e-8)


def test_ramp_over_a_bump_and_the_grid():
    base = bump(side="left", height=0.08, x0=25.0, track=1.9)
    r = sloped(base, cross_deg=10.0, ramp_start=5.0, ramp_length=15.0)
    assert r.height(25.25, 0.95) == pytest.approx(0.08 + 0.95 * T10, rel=1e-12)
    grid = sample_road(r, -5.0, 40.0, -3.0, 3.0, dx=0.25, dy=0.25)
    assert grid.z[0, 0] == 0.0 and grid.z[-1, -1] == pytest.approx(3.0 * T10, abs=1e-12)


def test_spec_with_a_ramp():
    r = from_spec("flat:cross=10:ramp=15:ramp_x=5")
    assert (r.ramp_start, r.ramp_length) == (5.0, 15.0)
    assert r.height(4.0, 1.0) == 0.0 and r.height(20.0, 1.0) == pytest.approx(T10)
    assert from_spec("flat:grade=3:ramp=10").ramp_start == 0.0
    for bad, part in (
        ("flat:ramp=5", "need a grade"),
        ("flat:cross=5:ramp_x=3", "needs the ramp length"),
        ("flat:cross=5:ramp=0", "ramp"),
        ("flat:cross=5:ramp=1e9", "ramp"),
    ):
        with pytest.raises(InvalidValueError, match=part):
            from_spec(bad)


def test_ramp_refusals():
    with pytest.raises(InvalidValueError, match="ramp_length"):
        plane(cross_deg=5.0, ramp_length=0.0)
    with pytest.raises(InvalidValueError, match="ramp_start"):
        plane(cross_deg=5.0, ramp_start=math.nan, ramp_length=5.0)


def test_hill_contour_by_hand():
    r = hill(radius=20.0, slope_deg=15.0)  # centre (0, 20), start at the origin
    assert isinstance(r, HillRoad)
    # level at the start (and behind it), z = 0 on the contour everywhere
    assert r.height(0.0, -1.0) == 0.0 and r.height(-5.0, 0.5) == 0.0
    th = np.linspace(0, 2 * np.pi, 37)
    assert np.max(np.abs(r.height(20 * np.cos(th), 20 + 20 * np.sin(th)))) < 1e-12
    # on the full slope (arc 20 ... 100.7 m): z = tan(15) (R - r): 1 m inside the contour at the
    # right-most point (arc 31.4 m) is tan 15 higher, 1 m outside tan 15 lower
    assert r.height(19.0, 20.0) == pytest.approx(T15, rel=1e-13)
    assert r.height(21.0, 20.0) == pytest.approx(-T15, rel=1e-13)
    # the normal there leans outward (away from the centre): the slope rises to the centre
    n = r.normal(20.0, 20.0)
    np.testing.assert_allclose(n, np.array([T15, 0, 1]) / math.hypot(1, T15), rtol=1e-13)
    x, y = np.array([3.0, 10.0, 15.0, -8.0, -19.0, 1.0]), np.array([0.5, 1.0, 2.0, 3.0, 21.0, 19.0])
    np.testing.assert_allclose(r.normal(x, y), _numeric_normal(r, x, y), atol=1e-8)
    assert r.metadata["full_slope_arc"] == pytest.approx([20.0, 40 * math.pi - 25.0])


def test_hill_refusals():
    with pytest.raises(InvalidValueError, match="contour's length"):
        hill(radius=3.0)
    with pytest.raises(InvalidValueError, match="slope_deg"):
        hill(slope_deg=70.0)
    with pytest.raises(InvalidValueError, match="radius"):
        HillRoad(radius=-1.0)
