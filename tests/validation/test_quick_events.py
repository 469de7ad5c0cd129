"""The quick validation runs each maneuver through its event (from the maneuver's geometry and
speed, not a constant), and a run that ends before its event is reported as an advisory smoke
test.  The real-time model is its own reference here (fast)."""

from __future__ import annotations

import pytest

import offhighway as oh
from offhighway.maneuvers import standard
from offhighway.validation import validate
from offhighway.validation.coverage import QUICK_ON_TRACK_S, QUICK_SETTLE_S, quick_duration
from offhighway.validation.run import format_table

KMH = 1 / 3.6


@pytest.fixture(scope="module")
def veh():
    return oh.load_vehicle()


def test_quick_moose_runs_through_the_lane_change(veh):
    # the rear axle leaves the second transition 79 m + w after the start, at 25 km/h
    w, v = veh.geometry["w"], 25 * KMH
    q = quick_duration("moose", veh)
    assert q == pytest.approx((79.0 + w) / v + QUICK_SETTLE_S)
    assert q < standard("moose", veh).duration


def test_quick_track_has_both_axles_on_it(veh):
    w, v = veh.geometry["w"], 5 * KMH
    assert quick_duration("iso5008-rough", veh) == pytest.approx((10.0 + w) / v + QUICK_ON_TRACK_S)


def test_quick_never_exceeds_the_full_maneuver(veh):
    for name in ("bump", "iso5008-smooth", "iso5008-rough", "moose", "dlc", "slope-bump", "step-steer"):
        assert 0 < quick_duration(name, veh) <= standard(name, veh).duration


@pytest.fixture(scope="module")
def quick_moose(veh):
    return validate(
        veh, "moose", None, quick=True, reference_model="rt", kc=False, stability=False, progress=False, write=False
    )


def test_quick_moose_excites_roll_and_yaw(quick_moose):
    m = quick_moose.summary["maneuvers"]["moose"]
    assert m["event"]["reached"] and not m["advisory"]
    for ch in ("chassis.roll", "chassis.yaw_rate", "chassis.ay"):
        assert m["channels"][ch]["excited"], ch
    assert quick_moose.summary["advisory"] == []


def test_a_run_short_of_its_event_is_advisory(veh):
    lines = []
    val = validate(
        veh,
        "moose",
        None,
        duration=3.0,
        reference_model="rt",
        kc=False,
        stability=False,
        progress=lines.append,
        write=False,
    )
    m = val.summary["maneuvers"]["moose"]
    assert m["advisory"] and not m["event"]["reached"]
    assert val.summary["advisory"] == ["moose"]
    assert any("ADVISORY" in ln and "smoke test" in ln for ln in lines)
    table = format_table(val.summary)
    assert "ADVISORY: moose ended before its event" in table.splitlines()[-1]
