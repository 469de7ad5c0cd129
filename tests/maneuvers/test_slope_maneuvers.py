"""The slope maneuvers as data: the contour circle, the speed ramp, the roads, the sampled grid."""

import json
import math

import numpy as np
import pytest

import offhighway as oh
from offhighway.errors import InvalidValueError
from offhighway.maneuvers import names, standard
from offhighway.maneuvers.corridor import road_grid
from offhighway.maneuvers.path import circle_path
from offhighway.maneuvers.standard import SpeedRamp


@pytest.fixture(scope="module")
def veh():
    return oh.load_vehicle()


def test_registered_and_json(veh):
    assert {"slope-turn", "slope-bump"} <= set(names())
    for n in ("slope-turn", "slope-bump"):
        m = standard(n, veh)
        d = json.loads(json.dumps(m.to_dict()))
        assert d["name"] == n and "axle_f.ltr" in d["channels"] and "axle_r.ltr" in d["channels"]
    assert standard("slope-turn", veh).to_dict()["speed"] == "2.5 -> 9"


def test_speed_ramp_by_hand():
    sp = SpeedRamp(2.0, 8.0, 0.5)
    assert sp.t1 == pytest.approx(12.0)
    assert sp(0.0) == 2.0 and sp(4.0) == pytest.approx(4.0) and sp(12.0) == 8.0 and sp(30.0) == 8.0
    # distance: 2 t + t^2 / 4 on the ramp (60 m at 12 s), then 8 m/s
    assert sp.distance(4.0) == pytest.approx(12.0) and sp.distance(14.0) == pytest.approx(76.0)
    assert sp.time_at(76.0) == pytest.approx(14.0, abs=1e-9)


def test_circle_path_radius_and_entry():
    p = circle_path(20.0, laps=0.75, lead_in=10.0, x0=-10.0, run_out=5.0)
    arc = (p.x > 1e-9) | (p.y > 1e-9)
    on = arc & (p.s <= 10.0 + 0.75 * 2 * math.pi * 20.0 + 1e-9)
    np.testing.assert_allclose(np.hypot(p.x[on], p.y[on] - 20.0), 20.0, rtol=1e-12)
    assert p.x[0] == -10.0 and p.y[0] == 0.0
    # heading +x at the entry, turning left (counter-clockwise): +90 deg a quarter lap on
    i = np.argmin(np.abs(p.s - (10.0 + 0.25 * 2 * math.pi * 20)))
    assert (p.x[i], p.y[i]) == pytest.approx((20.0, 20.0), abs=0.05)  # polyline arc length
    assert p.s[-1] == pytest.approx(10.0 + 0.75 * 2 * math.pi * 20 + 5.0, rel=1e-3)
    with pytest.raises(InvalidValueError, match="radius"):
        circle_path(0.0)


def test_slope_turn_definition(veh):
    m = standard("slope-turn", veh)
    assert m.start == (0.0, 0.0, 0.0) and m.initial_speed == 2.5
    assert m.speed(0.0) == 2.5 and m.speed(100.0) == 9.0
    # the road: level at the start, the contour z = 0, 15 deg rising to the centre (0, 20) on the full slope
    r = m.road
    assert r.height(0.0, 0.0) == 0.0 and r.height(-2.8, 0.95) == 0.0
    t15 = math.tan(math.radians(15.0))
    assert r.height(20.0 - 0.95, 20.0) == pytest.approx(0.95 * t15)
    # the run ends where the target speed's distance reaches 2 m before the ramp-out
    assert m.speed.distance(m.duration) == pytest.approx(r.metadata["full_slope_arc"][1] - 2.0, abs=1e-6)
    # the path follows the contour circle (radius 20 m about the centre)
    k = (m.path.s > 12.0) & (m.path.s < 100.0)
    np.testing.assert_allclose(np.hypot(m.path.x[k], m.path.y[k] - 20.0), 20.0, rtol=1e-12)
    # overrides
    m2 = standard("slope-turn", veh, radius=25.0, cross=10.0, speed=3.0, speed_end=7.0, accel=0.2)
    assert m2.road.radius == 25.0 and m2.road.slope == pytest.approx(math.radians(10.0)) and m2.speed(100) == 7.0
    for bad in ({"radius": -5.0}, {"accel": 0.0}, {"cross": 75.0}, {"speed": -1.0}, {"radius": 3.0}):
        with pytest.raises(InvalidValueError):
            standard("slope-turn", veh, **bad)


def test_slope_turn_grid_is_coarse_and_small(veh):
    m = standard("slope-turn", veh)
    g = road_grid(veh, m)
    assert (g.dx, g.dy) == (0.25, 0.25) and g.z.size < 200_000
    # the grid holds the contour circle with the tractor's track on both sides
    assert g.x0 <= -20.0 - 2.0 and g.y0 <= -2.0 and g.y0 + g.dy * (g.z.shape[1] - 1) >= 42.0


def test_slope_bump_definition(veh):
    m = standard("slope-bump", veh)
    t10 = math.tan(math.radians(10.0))
    r = m.road
    assert r.height(0.0, 0.95) == 0.0  # level start
    assert r.height(25.0, 0.95) == pytest.approx(0.95 * t10)  # full slope, left side up
    b = float(veh.geometry["track_f"]) / 2
    assert r.height(30.25, b) == pytest.approx(0.08 + b * t10)  # the bump's crest on the uphill track
    assert r.height(30.25, -b) == pytest.approx(-b * t10)
    assert "uphill" in m.description
    assert "downhill" in standard("slope-bump", veh, side="right").description
    with pytest.raises(InvalidValueError, match="x_bump"):
        standard("slope-bump", veh, x_bump=10.0)
    g = road_grid(veh, m)
    assert (g.dx, g.dy) == (0.01, 0.05) and g.z.size < 4_000_000
