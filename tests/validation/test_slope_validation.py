"""The real-time model against the multibody one on shortened slope maneuvers: the validation
channels and the load transfer ratios within 5 % NRMSE, the same peak LTR."""

import numpy as np
import pytest

import offhighway as oh
from offhighway.channels import VALIDATION_CHANNELS
from offhighway.validation.compare import align, nrmse_pct

LTR = ("axle_f.ltr", "axle_r.ltr")

#: shortened versions: the slope ramps in and the speed rises (turn); the bump comes sooner (bump)
CASES = {
    "slope-turn": {"duration": 10.0},
    "slope-bump": {"ramp_start": 2.0, "ramp_length": 10.0, "x_bump": 16.0, "duration": 8.0},
}


@pytest.mark.slow
@pytest.mark.parametrize("name", sorted(CASES))
def test_rt_matches_mb_on_the_slope(name):
    veh = oh.load_vehicle()
    man = oh.maneuvers.standard(name, veh, **CASES[name])
    rt = oh.simulate(veh, man, model="rt")
    mb = oh.simulate(veh, man, model="mb")
    chans = [c for c in VALIDATION_CHANNELS + LTR if c in rt and c in mb]
    assert set(LTR) <= set(chans)
    t, al = align(rt, mb, chans)
    errors = {c: nrmse_pct(*al[c]) for c in chans}
    bad = {c: round(e, 2) for c, e in errors.items() if not e <= 5.0}
    assert not bad, f"{name}: NRMSE above 5 %: {bad}"
    for c in LTR:
        a, b = al[c]
        assert np.max(np.abs(b)) > 0.2  # the slope loads the axles
        assert abs(np.max(np.abs(a)) - np.max(np.abs(b))) < 0.05


def test_the_runner_compares_the_ltr_on_slope_maneuvers():
    from offhighway.validation.run import ManeuverValidation, compare_results

    veh = oh.load_vehicle()
    man = oh.maneuvers.standard("slope-bump", veh, duration=1.0)
    res = oh.simulate(veh, man, model="rt")
    mv = ManeuverValidation("slope-bump", maneuver=man, results={"rt": res, "mb": res})
    compare_results(mv, 5.0, "nrmse", None)
    names = [m.name for m in mv.metrics]
    assert set(LTR) <= set(names)
    moose = oh.maneuvers.standard("moose", veh, duration=0.5)
    mv2 = ManeuverValidation("moose", maneuver=moose, results={"rt": res, "mb": res})
    compare_results(mv2, 5.0, "nrmse", None)
    names2 = [m.name for m in mv2.metrics]
    assert not set(LTR) & set(names2)
