"""The bump and rebound stops: the element against its closed form, both models on a spring too
soft for the bump, the static solve that names a vehicle resting on a stop, the K&C range guard."""

import copy
from pathlib import Path

import numpy as np
import pytest

import offhighway as oh
from offhighway.errors import InvalidValueError, KinematicRangeError, NoEquilibriumError
from offhighway.maneuvers.standard import standard
from offhighway.suspension.end_stops import EndStops
from offhighway.vehicle.loader import vehicle_from_dict


@pytest.fixture(scope="module")
def tractor():
    return oh.load_vehicle()


@pytest.fixture(scope="module")
def short_travel(tractor):
    """The tractor with travel limits of +-20 mm (so stops at +-20 mm): the standard bump drives
    the left wheel into both stops."""
    return tractor.with_changes({"front_suspension.travel_min": -0.02, "front_suspension.travel_max": 0.02})


@pytest.fixture(scope="module")
def soft(tractor):
    """The tractor with its spring rate a hundredth (same preload)."""
    return tractor.with_changes({"front_suspension.spring.rate": 0.01 * tractor.front_suspension.spring.rate})


def test_the_element_against_its_closed_form():
    st = EndStops(0.05, -0.04, stiffness=2e6, damping=1e4, damping_ramp=0.005)
    assert st.force(0.0) == st.force(0.049, 1.0) == st.force(-0.039, -1.0) == 0.0
    # elastic, pushing the wheel back: bump down (-), rebound up (+)
    assert st.force(0.06) == pytest.approx(-2e6 * 0.01)
    assert st.force(-0.05) == pytest.approx(2e6 * 0.01)
    # the damping fades in over the ramp: at 1 mm of penetration a fifth of it
    assert st.force(0.051, 0.5) == pytest.approx(-(2e6 * 0.001 + 1e4 * 0.5 * 0.2))
    assert st.force(0.07, 0.5) == pytest.approx(-(2e6 * 0.02 + 1e4 * 0.5))
    # it never pulls: leaving the stop fast, the damping cannot outweigh the spring into a tension
    assert st.force(0.051, -10.0) == 0.0 and st.force(-0.041, 10.0) == 0.0


def test_the_vehicle_file_reads_the_stops_with_defaults_and_typed_errors(tractor):
    st = tractor.front_suspension.end_stops
    assert (st.bump_travel, st.rebound_travel) == (
        tractor.front_suspension.travel_max,
        tractor.front_suspension.travel_min,
    )
    data = copy.deepcopy(dict(tractor.raw))
    data["front_suspension"]["end_stops"] = {"bump_clearance": 0.01, "stiffness": 3e6}
    v = vehicle_from_dict(data, source=tractor.source, base_dir=Path(tractor.source).parent)
    assert v.front_suspension.end_stops.bump_travel == pytest.approx(tractor.front_suspension.travel_max + 0.01)
    assert v.front_suspension.end_stops.stiffness == 3e6
    data["front_suspension"]["end_stops"] = {"stiffness": -1.0}
    with pytest.raises(InvalidValueError, match=r"front_suspension\.end_stops\.stiffness"):
        vehicle_from_dict(data, source=tractor.source, base_dir=Path(tractor.source).parent)


def test_both_models_stop_the_wheel_on_the_bump_alike(short_travel):
    man = standard("bump", short_travel)
    rt, mb = (oh.simulate(short_travel, man, model=m) for m in ("rt", "mb"))
    stop = short_travel.front_suspension.end_stops
    for r in (rt, mb):
        # the left wheel goes past both stops (the tractor's own travel on this bump is +-26 mm),
        # a few millimetres into the buffers
        s = r["susp_fl.travel"]
        assert s.max() > stop.bump_travel and s.min() < stop.rebound_travel
        assert s.max() < stop.bump_travel + 0.01 and s.min() > stop.rebound_travel - 0.01
        # each stop's peak force is at least its spring's k d (the damping comes on top)
        f = r["susp_fl.stop_force"]
        assert -f.min() >= stop.stiffness * (s.max() - stop.bump_travel) * 0.99
        assert f.max() >= stop.stiffness * (stop.rebound_travel - s.min()) * 0.99
    for fn in (np.max, np.min):
        assert fn(rt["susp_fl.travel"]) == pytest.approx(fn(mb["susp_fl.travel"]), abs=5e-4)
        assert fn(rt["susp_fl.stop_force"]) == pytest.approx(fn(mb["susp_fl.stop_force"]), rel=0.15)


def test_a_vehicle_resting_on_its_bump_stop_is_named_with_the_numbers(tractor):
    fs = tractor.front_suspension
    weak = tractor.with_changes(
        {
            "front_suspension.spring.rate": 0.01 * fs.spring.rate,
            "front_suspension.spring.force_at_design": 0.01 * fs.spring.force_at_design,
        }
    )
    with pytest.raises(
        NoEquilibriumError,
        match=r"fl wheel would sit at \+0\.0\d+ m, beyond its bump stop at "
        r"\+0\.050 m, the stop carrying \d+ N",
    ):
        oh.simulate(weak, standard("bump", weak, duration=0.5), model="rt")


def test_a_travel_beyond_the_tables_is_a_typed_error_or_recorded_when_opted_in(soft):
    data = copy.deepcopy(dict(soft.raw))
    data["front_suspension"]["end_stops"] = {"stiffness": 1e2, "damping": 0.0}  # a stop that does not stop
    data["front_suspension"]["travel_min"], data["front_suspension"]["travel_max"] = -0.02, 0.02  # tables +-50 mm
    v = vehicle_from_dict(data, source="soft tractor", base_dir=Path(oh.load_vehicle().source).parent)
    man = standard("bump", v, duration=4.0)
    with pytest.raises(
        KinematicRangeError,
        match=r"front-(left|right) wheel's travel -0\.\d+ m left the K&C "
        r"tables' range \[-0\.050, \+0\.050\] m at t = \d",
    ):
        oh.simulate(v, man, model="rt")
    res = oh.simulate(v, man, model="rt", kc_extrapolation=True)
    ex = res.meta["kc_extrapolated"]
    assert max(ex.values()) > 0.0
    for tag in ("fl", "fr"):
        s = res.states[:, 12 + (tag == "fr")]
        assert ex[tag] == pytest.approx(max(0.0, -0.05 - s.min(), s.max() - 0.05), abs=1e-12)
