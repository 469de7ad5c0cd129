"""Maneuvers as data, ISO 3888 lanes, the driver on simple plants."""

import math

import numpy as np
import pytest

import offhighway as oh
from offhighway.errors import InvalidValueError
from offhighway.maneuvers import (
    Driver,
    UnknownManeuverError,
    driver_step,
    driver_step_compiled,
    iso3888_2_lanes,
    lane_change_path,
    names,
    standard,
)


@pytest.fixture(scope="module")
def veh():
    return oh.load_vehicle()


def test_all_standard_maneuvers_build(veh):
    from offhighway.maneuvers.standard import time_history_names

    assert set(names()) - set(time_history_names()) == {"tilt-table"}
    assert standard("tilt-table", veh).to_dict()["name"] == "tilt-table"
    for n in time_history_names():
        m = standard(n, veh)
        assert m.duration > 0 and m.channels and hasattr(m.road, "height")
        assert m.to_dict()["name"] == n
    assert standard("iso5008-smooth", veh).speed == pytest.approx(12 / 3.6)
    assert standard("iso5008-rough", veh).speed == pytest.approx(5 / 3.6)
    assert any("SYNTHETIC" in s for s in standard("iso5008-rough", veh).notes)


def test_bad_names_and_values(veh):
    with pytest.raises(UnknownManeuverError, match="moose") as ei:
        standard("mose", veh)
    assert ei.value.value == "mose"
    with pytest.raises(InvalidValueError, match="speed"):
        standard("bump", veh, speed=-1.0)
    with pytest.raises(InvalidValueError, match="stroke"):
        standard("step-steer", veh, amplitude=1.0)
    with pytest.raises(InvalidValueError, match="band"):
        standard("comfort-bench", veh, f_start=10.0, f_end=2.0)


def test_iso3888_2_path_through_lane_centres(veh):
    w = veh.geometry["overall_width"]
    lanes = iso3888_2_lanes(w)
    # independent geometry: widths 1.1w+0.25, w+1, 3; side lane 1 m beyond the entry lane's left edge,
    # exit lane's right edge in line with the entry lane's right edge
    b1, b3 = 1.1 * w + 0.25, w + 1
    centres = {"entry": 0.0, "side lane": b1 / 2 + 1 + b3 / 2, "exit": -b1 / 2 + 1.5}
    lengths = [12, 13.5, 11, 12.5, 12]
    assert [l.x_end - l.x_start for l in lanes] == pytest.approx(lengths)
    path = lane_change_path(lanes)
    for lane in lanes:
        if lane.width is None:
            continue
        assert lane.center == pytest.approx(centres[lane.name])
        xs = np.linspace(lane.x_start, lane.x_end, 20)
        np.testing.assert_allclose(path.lateral(xs), centres[lane.name], atol=1e-9)
    m = standard("moose", veh)
    assert m.path.lateral(lanes[2].x_start + 5.5) == pytest.approx(centres["side lane"])


def _driver(veh, **kw):
    return Driver.for_vehicle(veh, **kw)


def test_speed_step_on_point_mass_no_overshoot(veh):
    # point mass m, wheel radius r: m dv/dt = (drive - brake) / r ; speed step 0 -> 5 m/s
    d = _driver(veh, speed=5.0, steering=lambda t: 0.0)
    m, r = veh.total_mass, veh.rear_wheel_center_z
    dt, v, vmax = 0.01, 0.0, 0.0
    hist = []
    for k in range(3000):
        t = k * dt
        _, drive, brake = d.command(t, (0.0, 0.0, 0.0, v))
        assert drive <= veh.drive.max_wheel_torque + 1e-9 and brake <= veh.drive.max_brake_torque + 1e-9
        v += dt * (drive - brake) / r / m
        vmax = max(vmax, v)
        hist.append(v)
    assert vmax <= 5.0 * 1.02  # stated bound: overshoot <= 2 %
    assert hist[-1] == pytest.approx(5.0, abs=0.01)
    assert hist[int(15 / dt)] == pytest.approx(5.0, abs=0.1)  # settled within 15 s
    # a step down brakes, and the brake saturation does not wind up the integrator
    d.speed = 1.0
    for k in range(3000, 6000):
        _, drive, brake = d.command(k * dt, (0.0, 0.0, 0.0, v))
        v += dt * (drive - brake) / r / m
        vmax = max(vmax, v)
    assert v == pytest.approx(1.0, abs=0.02) and min(hist) >= 0


def test_path_follower_lane_change_on_kinematic_bicycle(veh):
    man = standard("moose", veh, speed=15 / 3.6)
    d = Driver.for_vehicle(veh, man)
    stroke, L = veh.steering.stroke, veh.geometry["w"]
    gain = d.p[12]
    x, y, yaw, v = man.start[0] - L, 0.0, 0.0, man.speed  # rear axle
    dt = 0.01
    err = []
    while x < man.lanes[-1].x_end:
        rack, _, _ = d.command(0.0, {"x": x + L * math.cos(yaw), "y": y + L * math.sin(yaw), "yaw": yaw, "v": v})
        assert abs(rack) <= stroke + 1e-12
        delta = rack / gain
        # kinematic bicycle about the rear axle
        x += dt * v * math.cos(yaw)
        y += dt * v * math.sin(yaw)
        yaw += dt * v * math.tan(delta) / L
        # front axle (reference point) position vs lane centres
        for xa, ya in ((x, y), (x + L * math.cos(yaw), y + L * math.sin(yaw))):
            for lane in man.lanes:
                if lane.width is not None and lane.x_start <= xa <= lane.x_end:
                    err.append(abs(ya - lane.center) - (lane.width - veh.geometry["overall_width"]) / 2)
    # the vehicle body (width w) stays inside the cone lanes (allow a 0.1 m cone strike margin)
    assert max(err) < 0.1  # both axles (body width w) inside the cone lanes within 0.1 m


def test_compiled_step_matches_python(veh):
    d = _driver(veh, speed=4.0, path=lane_change_path(iso3888_2_lanes(2.55)))
    p = d.params()
    s1, s2 = np.zeros(7), np.zeros(7)
    f = driver_step_compiled  # what the real-time loop runs
    for k in range(50):
        args = (k * 0.01, -30 + 0.04 * k, 0.01 * k, 0.002 * k, 3.0 + 0.01 * k, 4.0, *d.path_arrays, 0.0)
        a = driver_step(p, s1, *args)
        b = f(p, s2, *args)
        assert a == pytest.approx(b)
    d.reset()
    assert not d.state.any()


def test_the_steering_law_sees_the_heading_error_whatever_turns_the_yaw_has_made(veh):
    """The yaw state is not wrapped (a circle run winds it up): the pure-pursuit angle, and so the
    rack command, is the same at yaw + 2 pi k, for headings on both sides of the path."""
    d = _driver(veh, speed=4.0, path=lane_change_path(iso3888_2_lanes(2.55)))
    p = d.params()
    for yaw in (-3.1, -0.4, 0.0, 0.3, 3.05):
        racks = []
        for k in (-3, -1, 0, 1, 4):
            st = np.zeros(7)
            args = (0.0, -30.0, 0.2, yaw + 2.0 * np.pi * k, 3.0, 4.0, *d.path_arrays, 0.0)
            racks.append(driver_step_compiled(p, st, *args)[0])
        assert np.allclose(racks, racks[2], rtol=0.0, atol=1e-12), (yaw, racks)


def test_comfort_bench_posts(veh):
    m = standard("comfort-bench", veh, amplitude=0.005, f_start=1.0, f_end=8.0, duration=30.0)
    p = m.posts
    assert p.frequency(0.0) == pytest.approx(1.0) and p.frequency(30.0) == pytest.approx(8.0)
    t = np.linspace(2, 28, 20001)
    z = p.displacement(t, "fl")
    assert np.max(np.abs(z)) == pytest.approx(0.005, rel=1e-3)
    assert not np.any(p.displacement(t, "rl"))
    assert m.speed == 0.0
