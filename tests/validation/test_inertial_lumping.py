"""The real-time model's unsprung inertia from the linkage's kinetic energy (not the static
perc_sprung split) -- the travel's own inertia and its coupling with the chassis -- brings its
comfort-bench frequency response onto the multibody model's, whose links are bodies: within
0.5 dB over 1-12 Hz, braked and free-rolling."""

import pytest

import offhighway as oh
from offhighway.maneuvers.standard import standard
from offhighway.realtime import prepare, simulate_rt
from offhighway.realtime.layout import P_M_US, P_M_US_CPL, P_M_US_DYN, P_US_H
from offhighway.validation.compare import align
from offhighway.validation.frf import bench_responses, frf_summary

BAND = (1.0, 12.0)


def _lumping(setup, label):
    p = setup.p
    if label == "static":  # one particle of the static unsprung mass on the path
        p[P_M_US_DYN : P_M_US_DYN + 2] = p[P_M_US]
        p[P_M_US_CPL : P_M_US_CPL + 2] = p[P_M_US]
        p[P_US_H : P_US_H + 6] = 0.0
    elif label == "no coupling":  # the travel's inertia right, its coupling = the same particle
        p[P_M_US_CPL : P_M_US_CPL + 2] = p[P_M_US_DYN : P_M_US_DYN + 2]
        p[P_US_H : P_US_H + 6] = 0.0


@pytest.mark.slow
@pytest.mark.parametrize("parking_brake", [True, False], ids=["braked", "free-rolling"])
def test_inertial_lumping_brings_the_bench_frf_onto_the_multibody_models(parking_brake):
    veh = oh.load_vehicle()
    man = standard("comfort-bench", veh, parking_brake=parking_brake)
    mb = oh.simulate(veh, man, model="mb")
    gaps = {}
    for label in ("static", "no coupling", "linkage"):
        setup = prepare(veh, man)
        _lumping(setup, label)
        rt = simulate_rt(veh, man, setup=setup)
        t, _al = align(rt, mb, ["chassis.az", "seat.az"])
        s = frf_summary(bench_responses(t, rt, man, band=BAND), bench_responses(t, mb, man, band=BAND))
        assert set(s) == {"chassis.az", "seat.az"}
        gaps[label] = max(v["max_abs_diff_db"] for v in s.values())
    # measured 2026-12-18, max |dB| over 1-12 Hz (coherent bins), braked / free-rolling:
    # static 0.92 / 0.96, no coupling 0.62 / 0.66, linkage 0.06 / 0.21
    assert gaps["linkage"] < 0.5
    assert gaps["static"] > gaps["linkage"] + 0.5
    assert gaps["no coupling"] > gaps["linkage"] + 0.3
