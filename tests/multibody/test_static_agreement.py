"""The two models' levelled static states agree, and the multibody one meets the hand values.

Both models carry every body's weight where it is: the multibody model through its joints, the
real-time model by the vehicle's first moment of mass on its chassis and the linkage's momentum per
unit travel on the travel (``realtime/params.py``).  At rest on a level road the strut tractor's
struts are levelled to their design length, so the two states are the same rigid vehicle; what
is left between them is each model's levelling tolerance and the K&C tables' interpolation:

* the multibody levelling stops below 1e-6 m of strut compression (``settle(strut_tol=1e-6)``;
  it ends at 5e-8 m): times the gas spring's stiffness (~0.25 MN/m at the strut) 0.01 N, times
  the piston area 5e-9 m^3 of oil;
* the real-time model's motion ratio is the bicubic patch of the K&C tables, 1e-6 of the loop's:
  0.02 N of strut force.

The hand values are :mod:`tests.realtime.test_static_strut_load`'s (the whole vehicle's moment
balance, the corner's virtual work).  Before, the real-time model's strut force was 20 N below
the multibody model's, its front tyre loads 2.2 N above.
"""

from __future__ import annotations

import pytest

import offhighway as oh
from offhighway.maneuvers import standard
from offhighway.multibody import VehicleSimulation
from offhighway.road import FlatRoad
from tests.realtime.test_static_strut_load import hand_front_tyre_load, hand_strut_force

WHEELS = ("fl", "fr", "rl", "rr")


def _rest(name):
    veh = oh.load_vehicle(name)
    sim = VehicleSimulation(veh, FlatRoad(), step=2e-3)
    fz = sim.settle()
    rt = oh.simulate(veh, standard("load-step", veh, duration=0.05), model="rt")
    return veh, sim, fz, rt


@pytest.fixture(scope="module")
def hydro_rest():
    return _rest("hydro")


def test_levelled_strut_states_agree(hydro_rest):
    veh, sim, fz, rt = hydro_rest
    st = sim.strut_settle
    area = veh.front_suspension.strut.piston_area
    for tag in ("fl", "fr"):
        assert abs(st["x"][tag]) < 1e-6
        assert rt[f"strut_{tag}.force"][0] == pytest.approx(st["force"][tag], abs=0.05)
        assert rt[f"strut_{tag}.oil_volume"][0] == pytest.approx(st["oil_volume"][tag], abs=1e-6 * area)
        mb_p = sim.hydro.out[sim.hydro.index[tag], 0]
        assert rt[f"strut_{tag}.pressure"][0] == pytest.approx(mb_p, abs=0.05 / area)
    for w in WHEELS:
        assert rt[f"tire_{w}.fz"][0] == pytest.approx(fz[w], abs=0.01)


def test_multibody_rest_meets_the_hand_values(hydro_rest):
    veh, sim, fz, rt = hydro_rest
    # the multibody model's pitch at rest is the real-time model's within 1e-7 rad: either will do
    # for the first-order lever-arm term
    fz_hand = hand_front_tyre_load(veh, float(rt["chassis.pitch"][0]))
    for tag, side in (("fl", "left"), ("fr", "right")):
        assert fz[tag] == pytest.approx(fz_hand, abs=0.01)
        assert sim.strut_settle["force"][tag] == pytest.approx(hand_strut_force(veh, fz_hand, side), abs=0.1)


def test_spring_tractor_tyre_loads_agree():
    """The bundled tractor on its linear spring: the same weight distribution in both models."""
    veh, sim, fz, rt = _rest("default")
    for w in WHEELS:
        assert rt[f"tire_{w}.fz"][0] == pytest.approx(fz[w], abs=0.01)
