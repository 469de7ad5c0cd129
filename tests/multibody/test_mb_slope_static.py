"""The multibody model at rest on a sloped road: the held static equilibrium (VehicleSimulation.settle
with held=True, multibody/statics.py) against the real-time model's (realtime/statics.py, the same
compatible solution), a run started from it, the three-wheel stance and the typed limits."""

import math

import numpy as np
import pytest

import offhighway as oh
from offhighway.errors import NoEquilibriumError, SlidingError, TippingError
from offhighway.maneuvers.standard import Maneuver
from offhighway.multibody import HeldStatics, mb_static_loads
from offhighway.realtime.run import prepare
from offhighway.realtime.statics import held_static_state

WHEELS = ("fl", "fr", "rl", "rr")


def standing(grade=0.0, cross=0.0, duration=1.0, road=None):
    road = oh.road.plane(grade, cross) if road is None else road
    return Maneuver(
        "slope",
        "standing on a plane",
        road,
        0.0,
        duration,
        ("tire_fl.fz",),
        initial_speed=0.0,
        driver_options=dict(parking_brake=True, brake_hold=True),
    )


def rt_loads(veh, grade, cross):
    return held_static_state(prepare(veh, standing(grade, cross)), 0.0, 0.0, 0.0, float(veh.drive.max_brake_torque)).fz


@pytest.fixture(scope="module")
def veh():
    return oh.load_vehicle()


@pytest.fixture(scope="module")
def held(veh):
    return HeldStatics(veh)


def check_within(mb, rt, rel):
    for w in WHEELS:
        assert mb[w] == pytest.approx(rt[w], rel=rel), (w, mb, rt)


def test_cross_slope_matches_rt(veh, held):
    fz, st = mb_static_loads(veh, oh.road.plane(0.0, 10.0), model=held)
    check_within(fz, rt_loads(veh, 0.0, 10.0), 0.01)  # measured: 0.12 % at most
    beta = math.radians(10.0)
    W = veh.total_mass * float(veh.geometry["g"])
    assert sum(fz.values()) == pytest.approx(W * math.cos(beta), rel=2e-3)
    assert sum(st.fy.values()) == pytest.approx(W * math.sin(beta), rel=1e-2)
    assert not st.lifted
    sim, calls = held.sim, held.calls
    st12 = held.solve(oh.road.plane(0.0, 12.0))  # the built model reused
    assert held.sim is sim and held.calls == calls + 1
    assert sum(st12.fz.values()) == pytest.approx(W * math.cos(math.radians(12.0)), rel=2e-3)


@pytest.mark.slow
@pytest.mark.parametrize("grade, cross", [(0.0, 2.0), (0.0, 20.0), (5.0, 0.0), (15.0, 0.0), (5.0, 5.0)])
def test_held_loads_match_rt(veh, held, grade, cross):
    check_within(held.solve(oh.road.plane(grade, cross)).fz, rt_loads(veh, grade, cross), 0.01)


@pytest.mark.slow
def test_hydro_struts_level_and_match_rt():
    hyd = oh.load_vehicle("hydro")
    st = HeldStatics(hyd).solve(oh.road.plane(0.0, 10.0))
    check_within(st.fz, rt_loads(hyd, 0.0, 10.0), 0.01)  # measured: 0.08 %
    assert st.strut["fr"]["damper_length"] == pytest.approx(st.strut["fl"]["damper_length"], abs=2e-6)
    assert st.strut["fr"]["oil_volume"] > st.strut["fl"]["oil_volume"]


def test_run_started_held_stays_at_rest(veh):
    res = oh.simulate(veh, standing(5.0, 10.0, duration=1.0), model="mb")
    assert res.meta["static"]["held"]
    n = int(round(0.2 / (res.t[1] - res.t[0]))) + 1
    for a in ("chassis.ax", "chassis.ay", "chassis.az"):
        assert np.abs(res[a][:n]).max() < 0.02
        assert np.abs(res[a]).max() < 0.02
    for k in ("chassis.x", "chassis.y", "chassis.z"):
        assert abs(res[k][-1] - res[k][0]) < 1e-5
    for w in WHEELS:
        assert res[f"tire_{w}.fz"][-1] == pytest.approx(res[f"tire_{w}.fz"][0], rel=1e-4)
        assert res[f"tire_{w}.fz"][0] == pytest.approx(res.meta["static"]["fz"][w], rel=1e-6)


def test_three_wheel_stance_on_a_steep_cross_slope(veh, held):
    st = held.solve(oh.road.plane(0.0, 36.0))
    assert st.lifted == ("rl",) and st.fz["rl"] == 0.0
    assert min(st.fz["fl"], st.fz["fr"], st.fz["rr"]) > 3000.0
    W = veh.total_mass * float(veh.geometry["g"])
    assert sum(st.fz.values()) == pytest.approx(W * math.cos(math.radians(36.0)), rel=3e-3)
    assert all(np.isfinite(v) for v in st.fz.values())


def test_limits_are_typed(veh, held):
    with pytest.raises(SlidingError, match="tyres slide"):  # 38 deg: beyond the tyres' friction
        held.solve(oh.road.plane(0.0, 38.0))
    with pytest.raises(SlidingError, match="brake of wheel"):
        held.solve(oh.road.plane(20.0, 0.0), brake_torque=5000.0)
    with pytest.raises(TippingError, match="tips"):  # a grippy road: it overturns first
        held.solve(oh.road.sloped(oh.road.flat(mu=1.6), cross_deg=43.0))
    # the model is reused after errors
    assert held.solve(oh.road.plane(0.0, 10.0)).fz["rr"] > 20000.0
    with pytest.raises(oh.errors.InvalidValueError):
        held.sim.settle(held=True, brake_torque=-1.0)
    assert issubclass(SlidingError, NoEquilibriumError)


def test_level_road_is_the_plain_settle(veh, held):
    st = held.solve(oh.road.flat())
    assert all(abs(v) < 1e-6 for v in st.fy.values())
    assert st.fz["fl"] == pytest.approx(st.fz["fr"], rel=1e-6)
    assert sum(st.fz.values()) == pytest.approx(veh.total_mass * float(veh.geometry["g"]), rel=1e-3)
