"""The RT model standing on flat ground carries the static wheel loads of the hand equilibrium.

Independent reference: ``src/offhighway/data/default_tractor.md`` states the front static tyre load
13 541 N (equilibrium relations 3.1-3.12, and the multibody model's own static solve gives the same);
the weight balance 2 (Fz_f + Fz_r) = m g with m = 6902 kg (the mass table there) gives the rear,
Fz_r = m g / 2 - Fz_f = 20 313 N.  Tolerance 0.3 % of each load after 3 s standing (the RT run starts
within 0.01 % of them).  A sign error in the unsprung masses' gravity moments (the particle terms
of ``evaluate_into``) moves about 4.8 kN from the front axle to the rear.
"""

import pytest

import offhighway as oh
from offhighway.maneuvers.standard import Maneuver
from offhighway.road.base import FlatRoad

G = 9.81


def test_standing_tractor_static_wheel_loads():
    veh = oh.load_vehicle()
    man = Maneuver("stand", "standing on flat ground", FlatRoad(), 0.0, 3.0, ("tire_fl.fz",), initial_speed=0.0)
    res = oh.simulate(veh, man, model="rt")
    fz_f, m = 13541.0, 6902.0
    fz_r = m * G / 2 - fz_f
    for w, ref in (("fl", fz_f), ("fr", fz_f), ("rl", fz_r), ("rr", fz_r)):
        assert res[f"tire_{w}.fz"][-1] == pytest.approx(ref, rel=3e-3), w
    total = sum(res[f"tire_{w}.fz"][-1] for w in ("fl", "fr", "rl", "rr"))
    assert total == pytest.approx(m * G, rel=1e-3)
    assert abs(res["chassis.roll"][-1]) < 1e-4
