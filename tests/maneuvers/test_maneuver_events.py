"""Each standard maneuver's event (``Maneuver.event``) from its geometry and target speed, by hand:
the vehicle's front axle starts at the path's start (the origin, or the lane change's run-in) and
runs at the target speed, its rear axle a wheelbase ``w`` behind."""

from __future__ import annotations

import pytest

import offhighway as oh
from offhighway.maneuvers import standard

KMH = 1 / 3.6


@pytest.fixture(scope="module")
def veh():
    return oh.load_vehicle()


def test_bump_front_axle_on_to_rear_axle_off(veh):
    w, v = veh.geometry["w"], 10 * KMH
    m = standard("bump", veh)
    assert m.event == pytest.approx((10.0 / v, (10.0 + 0.5 + w) / v))
    m2 = standard("bump", veh, x_bump=20.0, length=1.0, speed=5.0)
    assert m2.event == pytest.approx((20.0 / 5.0, (21.0 + w) / 5.0))


def test_moose_first_transition_to_rear_axle_out_of_the_last(veh):
    # ISO 3888-2 sections 12 / 13.5 / 11 / 12.5 / 12 m, 30 m of run-in: the first free section starts
    # 42 m after the start, the second ends 79 m after it
    w, v = veh.geometry["w"], 25 * KMH
    assert standard("moose", veh).event == pytest.approx((42.0 / v, (79.0 + w) / v))


def test_double_lane_change(veh):
    # ISO 3888-1 sections 15 / 30 / 25 / 25 / 15 / 15 m: transitions 15-45 and 70-95 m
    w, v = veh.geometry["w"], 25 * KMH
    assert standard("dlc", veh).event == pytest.approx(((15.0 + 30.0) / v, (95.0 + 30.0 + w) / v))


@pytest.mark.parametrize("kind, length, kmh", [("smooth", 100.0, 12.0), ("rough", 35.0, 5.0)])
def test_iso5008_track(veh, kind, length, kmh):
    w, v = veh.geometry["w"], kmh * KMH
    assert standard(f"iso5008-{kind}", veh).event == pytest.approx((10.0 / v, (10.0 + length + w) / v))


def test_standing_tests(veh):
    assert standard("load-step", veh).event == pytest.approx((2.0, 41.0))  # on at 2 s, off 40-41 s
    assert standard("load-step", veh, t_off=20.0).event == pytest.approx((2.0, 21.0))
    assert standard("comfort-bench", veh, duration=8.0).event == pytest.approx((0.0, 8.0))


def test_the_event_is_in_the_summary(veh):
    assert standard("bump", veh).to_dict()["event"] == pytest.approx(list(standard("bump", veh).event))
    assert standard("step-steer", veh).to_dict()["event"] is None
