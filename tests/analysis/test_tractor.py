"""Closing the loop on the default tractor: linearise a straight run, predict the largest step, run around it."""

import numpy as np
import pytest

import offhighway as oh
from offhighway.analysis.along import explain_divergence, limits_along, linearize_run, sensitivities
from offhighway.analysis.jacobian import rt_jacobian
from offhighway.realtime import StepDivergedError
from offhighway.realtime.layout import N_STATES, X_KAP


@pytest.fixture(scope="module")
def straight():
    veh = oh.load_vehicle()
    man = oh.maneuvers.standard("step-steer", veh, amplitude=0.0, duration=3.0)  # straight, flat, 15 km/h
    lins = linearize_run(veh, man, 3)
    return veh, man, lins, limits_along(lins, ("euler", "rk4", "semi-implicit"))


def test_jacobian_methods_agree(straight):
    lin = straight[2][1]
    J1 = rt_jacobian(lin.t, lin.x, lin.p, "central")
    J2 = rt_jacobian(lin.t, lin.x, lin.p, "richardson")
    assert np.max(np.abs(J1 - J2)) <= 1e-6 * np.max(np.abs(J2))


def test_modes_named_and_neutral_reported(straight):
    lin = straight[2][0]
    kinds = {m.kind for m in lin.modes}
    assert "neutral" in kinds  # position X, Y (and heading) on a flat road
    lim = straight[3]["rk4"]
    assert "tyre longitudinal relaxation" in lim.mode.name
    assert 0 < lim.mode.zeta < 1


def _late_ptp(res, name="tire_fl.kappa"):
    k = res[name]
    return float(np.ptp(k[-len(k) // 4 :]))


def test_rk4_below_bounded_above_unstable(straight):
    veh, man, _lins, lim = straight
    h = lim["rk4"].h
    below = oh.simulate(veh, man, method="rk4", step=0.9 * h)
    above = oh.simulate(veh, man, method="rk4", step=1.1 * h)
    assert np.all(np.isfinite(below["tire_fl.kappa"]))
    assert _late_ptp(below) < 0.01  # the slip oscillation has decayed
    assert _late_ptp(above) > 20 * _late_ptp(below)  # ... and grows into a limit cycle above the limit


def test_euler_below_bounded_above_unstable(straight):
    """Explicit Euler's limit is set by a lightly damped mode (with the tyres' carcass damping, the
    chassis heave): run long enough for |1 + h lambda| per step to show, on that mode's channel."""
    veh, _man, _lins, lim = straight
    h = lim["euler"].h
    channel = "chassis.z" if "heave" in lim["euler"].mode.name else "tire_fl.kappa"
    man = oh.maneuvers.standard("step-steer", veh, amplitude=0.0, duration=20.0)
    below = oh.simulate(veh, man, method="euler", step=0.8 * h)
    above = oh.simulate(veh, man, method="euler", step=1.2 * h)
    k_a = above[channel]
    n = len(k_a)
    assert np.ptp(k_a[-n // 4 :]) > 3 * np.ptp(k_a[n // 4 : n // 2])  # growing above
    assert _late_ptp(below, channel) < _late_ptp(above, channel) / 10


@pytest.mark.xfail(
    strict=True,
    reason="just above RK4's limit (1.1x) the unstable slip/spin mode saturates in the "
    "tyre into a bounded limit cycle with ~100 deg phase per step during this 3 s "
    "run: neither the bounds nor the step-rate oscillation detector (alternating "
    "increments) see it; see test_well_above_raises_step_diverged",
)
def test_just_above_raises_step_diverged(straight):
    veh, man, _lins, lim = straight
    with pytest.raises(StepDivergedError):
        oh.simulate(veh, man, method="rk4", step=1.1 * lim["rk4"].h)


def test_well_above_raises_step_diverged(straight):
    """Well above the limit (1.9x) the stepper raises, naming a state of a mode the analysis finds
    unstable at that step (its largest stable step, eigenvalue by eigenvalue, below 1.9x).  Which
    unstable mode grows first is a race: at 90 ms the stepper holds the front tyres' lag (decay per
    step ~1, see realtime/integrators.py), and the wheel-hop or the slip/spin mode wins.  (Between
    1.1x and ~1.7x the tyre's saturation holds the mode in an irregular bounded oscillation, which
    the tractor survives for seconds.)"""
    from offhighway.analysis.modes import mode_of
    from offhighway.analysis.stability import max_stable_step

    veh, man, lins, lim = straight
    h = 1.9 * lim["rk4"].h
    with pytest.raises(StepDivergedError) as info:
        oh.simulate(veh, man, method="rk4", step=h)
    unstable_states = set()
    for lin in lins:
        per = max_stable_step(lin.eigenvalues, "rk4").per_mode
        for i in np.flatnonzero(per < h):
            m = mode_of(lin.modes, int(i))
            if m is not None:
                unstable_states |= {name for name, share in m.contributions if share > 0.1}
    assert info.value.state in unstable_states
    # the mode either oscillates at the step rate held by the tyre's saturation, or grows past
    # the state bounds: either way the error names the time, the step and the state
    assert "oscillates at the step rate" in str(info.value) or "is out of bounds" in str(info.value)


def test_divergence_names_the_suspect_mode(straight):
    _veh, _man, lins, lim = straight
    x = lins[1].x.copy()
    x[X_KAP] = 1e6  # the state the error would report
    err = StepDivergedError(1.0, 0.06, "rk4", x)
    assert err.state == "front-left tyre longitudinal relaxation"
    text = explain_divergence(err, lins)
    assert "tyre longitudinal relaxation" in text and "Hz" in text
    assert len(lins[0].x) == N_STATES


def test_sensitivity_relaxation_and_spin_inertia(straight):
    # the limiting mode is the tyre's longitudinal spring C/sigma against the wheels' spin inertia I:
    # omega^2 ~ C R^2 / (sigma I), sigma proportional to LSGKP -> RK4's h_max ~ 1/omega ~ (LSGKP * I)^(1/2).
    # The front and rear axles' modes limit RK4 within 0.1 % of each other: the parameters are the
    # limiting axle's
    veh, man, _lins, lim = straight
    crit = lim["rk4"]
    axle = "front" if "front-" in crit.mode.name else "rear"
    parameters = [f"{axle} tyre LSGKP (longitudinal relaxation scaling)", f"inertias.I_wheel_{axle[0]} (incl. spin)"]
    sens = {s.parameter: s for s in sensitivities(veh, man, crit.t, crit.mode, "rk4", parameters=parameters)}
    assert set(sens) == set(parameters)
    for s in sens.values():
        assert s.d_h_rel == pytest.approx(0.5, abs=0.15)
