"""The real-time model's unsprung inertia from the linkage's kinetic energy (not the static
perc_sprung split) brings its comfort-bench frequency response onto the multibody model's, whose
links are bodies."""
import pytest

import offhighway as oh
from offhighway.maneuvers.standard import standard
from offhighway.realtime import prepare, simulate_rt
from offhighway.realtime.layout import P_M_US, P_M_US_DYN
from offhighway.validation.compare import align
from offhighway.validation.frf import bench_responses, frf_summary


@pytest.mark.slow
def test_inertial_lumping_brings_the_bench_frf_onto_the_multibody_models():
    veh = oh.load_vehicle()
    man = standard("comfort-bench", veh, parking_brake=False)
    mb = oh.simulate(veh, man, model="mb")
    gaps = {}
    for label in ("static", "inertial"):
        setup = prepare(veh, man)
        if label == "static":            # the travel's inertia = the static unsprung mass
            setup.p[P_M_US_DYN:P_M_US_DYN + 2] = setup.p[P_M_US]
        rt = simulate_rt(veh, man, setup=setup)
        t, _al = align(rt, mb, ["chassis.az", "seat.az"])
        s = frf_summary(bench_responses(t, rt, man), bench_responses(t, mb, man))
        gaps[label] = max(v["max_abs_diff_db"] for v in s.values())
    # measured 2026-12-16: 1.01 dB static, 0.73 dB inertial (coherent bins, 0.5-15 Hz)
    assert gaps["inertial"] < 0.8
    assert gaps["inertial"] < gaps["static"] - 0.15
