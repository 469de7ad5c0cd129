"""The real-time model at rest on a sloped road: the held static equilibrium (realtime/statics.py).

Checks: the left-right load transfer on a cross slope against the hand moment balance of
``test_tilt_table.py``; the front-rear transfer on a grade against the hand balance
``dF_front = -m g (h sin(g) + b (1 - cos(g))) / w`` (``h`` the CoG height from the vehicle file's bodies,
``b`` the level front load's lever); a run started from it stays at rest on the brakes' hold law;
the hydro tractor's struts level to their design length at unequal loads; beyond the tipping and
sliding points the solve raises typed errors."""

import math

import numpy as np
import pytest

import offhighway as oh
from offhighway.errors import SlidingError, TippingError
from offhighway.maneuvers.standard import Maneuver
from offhighway.realtime.run import prepare
from offhighway.realtime.statics import held_static_state
from offhighway.road.base import Road

from .test_tilt_table import PER_SIDE, hand_transfer

WHEELS = ("fl", "fr", "rl", "rr")


class PlaneRoad(Road):
    """The plane z = x tan(grade) + y tan(cross): grade > 0 nose up, cross > 0 left side up."""

    name = "plane"

    def __init__(self, grade: float = 0.0, cross: float = 0.0):
        super().__init__()
        self.gx, self.gy = math.tan(grade), math.tan(cross)

    def _height(self, x, y):
        x, y = np.broadcast_arrays(np.asarray(x, dtype=float), np.asarray(y, dtype=float))
        return x * self.gx + y * self.gy

    def normal(self, x, y, h: float = 1e-3):
        shape = np.broadcast(np.asarray(x), np.asarray(y)).shape
        n = np.zeros(shape + (3,))
        n[..., 0], n[..., 1], n[..., 2] = -self.gx, -self.gy, 1.0
        return n / np.linalg.norm(n, axis=-1, keepdims=True)


def standing(grade_deg=0.0, cross_deg=0.0, duration=3.0):
    """Standing on the plane, parking brake on with the static hold law."""
    return Maneuver(
        "slope",
        "standing on a plane",
        PlaneRoad(math.radians(grade_deg), math.radians(cross_deg)),
        0.0,
        duration,
        ("tire_fl.fz",),
        initial_speed=0.0,
        driver_options=dict(parking_brake=True, brake_hold=True),
    )


def solve(veh, grade=0.0, cross=0.0):
    setup = prepare(veh, standing(grade, cross))
    return held_static_state(setup, 0.0, 0.0, 0.0, float(veh.drive.max_brake_torque))


@pytest.fixture(scope="module")
def veh():
    return oh.load_vehicle()


@pytest.mark.parametrize("cross, tol", [(2.0, 0.02), (10.0, 0.03), (20.0, 0.05)])
def test_cross_slope_transfer_matches_hand_balance(veh, cross, tol):
    st = solve(veh, cross=cross)
    total = st.fz["fr"] - st.fz["fl"] + st.fz["rr"] - st.fz["rl"]
    assert total == pytest.approx(hand_transfer(veh, math.radians(cross))[0], rel=tol)
    g = float(veh.geometry["g"])
    beta = math.radians(cross)
    # the tyres carry the weight: normal and lateral components (road frame)
    assert sum(st.fz.values()) == pytest.approx(veh.total_mass * g * math.cos(beta), rel=2e-3)
    assert sum(st.fy.values()) == pytest.approx(veh.total_mass * g * math.sin(beta), rel=1e-2)


@pytest.mark.parametrize("grade", [5.0, 15.0])
def test_grade_transfer_matches_hand_balance(veh, grade):
    g_ = float(veh.geometry["g"])
    S = sum((2 if n in PER_SIDE else 1) * b.mass * float(b.cog[2]) for n, b in veh.bodies.items())
    h = S / veh.total_mass
    level = solve(veh)
    st = solve(veh, grade=grade)
    gr = math.radians(grade)
    front0 = level.fz["fl"] + level.fz["fr"]
    hand = front0 * math.cos(gr) - veh.total_mass * g_ * h * math.sin(gr) / float(veh.geometry["w"])
    assert st.fz["fl"] + st.fz["fr"] == pytest.approx(hand, rel=0.02)
    assert sum(st.fx.values()) == pytest.approx(veh.total_mass * g_ * math.sin(gr), rel=1e-2)


@pytest.mark.parametrize("grade, cross", [(0.0, 20.0), (15.0, 0.0), (8.0, 8.0)])
def test_run_started_from_it_stays_at_rest(veh, grade, cross):
    res = oh.simulate(veh, standing(grade, cross, duration=3.0), model="rt")
    n = int(round(0.2 / (res.t[1] - res.t[0]))) + 1
    for a in ("chassis.ax", "chassis.ay", "chassis.az"):
        assert np.abs(res[a][:n]).max() < 0.02
        assert np.abs(res[a]).max() < 0.02
    assert abs(res["chassis.x"][-1] - res["chassis.x"][0]) < 1e-4
    assert abs(res["chassis.y"][-1] - res["chassis.y"][0]) < 1e-4
    for w in WHEELS:
        assert res[f"tire_{w}.fz"][-1] == pytest.approx(res[f"tire_{w}.fz"][0], rel=1e-4)


def test_hydro_struts_level_at_unequal_loads():
    hyd = oh.load_vehicle("hydro")
    st = solve(hyd, cross=10.0)
    l0 = st.strut["fl"]["damper_length"]
    assert st.strut["fr"]["damper_length"] == pytest.approx(l0, abs=1e-6)  # both at the design length
    assert st.fz["fr"] > st.fz["fl"] + 3000  # downhill side loaded more
    assert st.strut["fr"]["oil_volume"] > st.strut["fl"]["oil_volume"]  # ... with more oil
    res = oh.simulate(hyd, standing(0.0, 10.0, duration=2.0), model="rt")
    n = int(round(0.2 / (res.t[1] - res.t[0]))) + 1
    assert np.abs(res["chassis.ay"][:n]).max() < 0.02 and np.abs(res["chassis.az"][:n]).max() < 0.02
    assert abs(res["chassis.y"][-1] - res["chassis.y"][0]) < 1e-3


def test_beyond_the_limits_is_typed(veh):
    # on a plane with the grip of a tilt table's stop bar: the tractor tips (rigid: 45.1 deg)
    setup = prepare(
        veh,
        Maneuver(
            "tilt",
            "standing",
            oh.road.tilt_plane(45.0, 0.0, mu=3.0),
            0.0,
            1.0,
            ("tire_fl.fz",),
            driver_options=dict(parking_brake=True, brake_hold=True),
        ),
    )
    with pytest.raises(TippingError, match="tips over"):
        held_static_state(setup, 0.0, 0.0, 0.0, 1e7)
    with pytest.raises(SlidingError, match="slide"):  # on grip 1 it slides first
        solve(veh, cross=45.0)
    with pytest.raises(SlidingError, match="slide"):
        solve(veh, grade=45.0)
