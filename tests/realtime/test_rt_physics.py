"""Real-time model physics against independent references: equilibrium relations, a straight run,
the linear single-track (bicycle) model, and a variable-step reference solution."""

import numpy as np
import pytest

import offhighway as oh
from offhighway.realtime import simulate_rt, static_state
from offhighway.realtime.layout import X_ANG, X_S
from offhighway.realtime.model import evaluate
from offhighway.realtime.outputs import N_OUT, TYRE_FZ
from offhighway.realtime.reference import reference_rt


def nrmse(a, b):
    return 100 * np.sqrt(np.mean((a - b) ** 2)) / (b.max() - b.min())


def test_settled_state_reproduces_equilibrium_relations(tractor, bump_setup):
    man, setup = bump_setup
    x = static_state(setup, 0.0, 0.0, 0.0)
    out = np.zeros(N_OUT)
    d, status = evaluate(0.0, x, setup.p, out, True, np.zeros(8))
    fz = out[list(TYRE_FZ)]  # tire_fl.fz, fr, rl, rr
    eq = oh.equilibrium(tractor)
    # the RT model lumps exactly as eqs 3.7-3.12: loads agree to 0.1 %
    assert fz[0] == pytest.approx(eq.refined["Fz_tire_f"], rel=1e-3)
    assert fz[1] == pytest.approx(eq.refined["Fz_tire_f"], rel=1e-3)
    assert fz[2] == pytest.approx(eq.refined["Fz_tire_r_refined"], rel=1e-3)
    # conservation: the four loads carry the whole vehicle's weight
    assert fz.sum() == pytest.approx(tractor.total_mass * tractor.geometry["g"], rel=1e-6)
    # symmetric vehicle at rest: no roll, equal travels; the design position is the static one (~1 mm)
    assert abs(x[X_ANG]) < 1e-9 and x[X_S] == pytest.approx(x[X_S + 1], abs=1e-9)
    assert abs(x[X_S]) < 1e-3
    # the accelerations vanish
    assert np.max(np.abs(d[6:16])) < 1e-6


def test_straight_run_stays_straight_and_level(tractor):
    man = oh.maneuvers.standard("step-steer", tractor, amplitude=0.0, duration=20.0)
    res = simulate_rt(tractor, man, method="rk4", step=2e-3)
    v0 = man.initial_speed
    assert np.max(np.abs(res["chassis.y"])) < 1e-6
    assert np.max(np.abs(res["chassis.yaw"])) < 1e-8
    assert np.max(np.abs(res["chassis.roll"])) < 1e-8
    # level: the pitch settles once the speed controller has balanced the rolling resistance
    late = res.t > 15.0
    assert np.ptp(res["chassis.pitch"][late]) < 2e-5
    # the speed controller holds the speed
    assert np.max(np.abs(res["chassis.speed"] - v0)) < 0.05 * v0
    assert abs(res["chassis.speed"][-1] - v0) < 1e-3 * v0
    # the drive torque balances the rolling-resistance moments My of the four tyres
    my = sum(res[f"tire_{w}.my"][-1] for w in ("fl", "fr", "rl", "rr"))
    assert res["driver.drive_torque"][-1] == pytest.approx(-my, rel=0.03)
    # ... and, applied between wheels and chassis, it shifts load to the rear by -sum(My)/w
    # (moment balance of the whole vehicle about the rear contact line, hand estimate)
    dfz = res["tire_fl.fz"][0] - res["tire_fl.fz"][-1]
    assert dfz == pytest.approx(-my / (2 * tractor.geometry["w"]), rel=0.1)
    # the travelled distance is the speed times the time
    assert res["chassis.x"][-1] - res["chassis.x"][0] == pytest.approx(v0 * 20.0, rel=0.02)


def test_steady_circle_matches_linear_bicycle_model(tractor):
    """Small constant steer at 20 km/h: the yaw rate agrees within 2 % with the linear single-track
    model r = v delta / (L + K v^2), built from the tyre files' cornering stiffnesses and pneumatic
    trails at the static loads of the equilibrium relations.  The trail (aligning moment) moves each
    axle's side force rearward by t: K = m ((b + t_r)/C_f - (a - t_f)/C_r) / (L - t_f + t_r)."""
    v = 20 / 3.6
    man = oh.maneuvers.standard("step-steer", tractor, speed=v, amplitude=0.006, duration=12.0, t0=1.0)
    res = simulate_rt(tractor, man, method="rk4", step=2e-3)
    i = res.t > 10.0
    r = float(np.mean(res["chassis.yaw_rate"][i]))
    delta = float(np.mean(0.5 * (res["steer_fl.angle"][i] + res["steer_fr.angle"][i])))
    ay = float(np.mean(res["chassis.ay"][i]))
    assert abs(ay) < 1.0  # low lateral acceleration: the linear range
    assert ay == pytest.approx(v * r, rel=0.01)  # steady circle: ay = v r
    eq = oh.equilibrium(tractor)
    g, L = tractor.geometry["g"], tractor.geometry["w"]
    tf, tr = tractor.tire("front"), tractor.tire("rear")
    fzf, fzr = eq.refined["Fz_tire_f"], eq.refined["Fz_tire_r_refined"]
    cf = 2 * abs(float(tf.slip_stiffness(fzf)[1]))
    cr = 2 * abs(float(tr.slip_stiffness(fzr)[1]))
    mf, mr = 2 * fzf / g, 2 * fzr / g
    m = mf + mr
    a, b = L * mr / m, L * mf / m

    def trail(tire, fz):
        _fx, fy, _mx, _my, mz = tire.steady_state(fz, 0.0, 0.003, 0.0, vx=v, mode="pure")
        return float(-mz / fy)

    t_f, t_r = trail(tf, fzf), trail(tr, fzr)
    K = m * ((b + t_r) / cf - (a - t_f) / cr) / (L - t_f + t_r)
    r_bicycle = v * delta / (L + K * v * v)
    assert r == pytest.approx(r_bicycle, rel=0.02)
    assert np.sign(r) == np.sign(delta)


@pytest.mark.slow
def test_rk4_1ms_agrees_with_variable_step_reference_on_bump(tractor, bump_setup):
    man, setup = bump_setup
    ref = reference_rt(tractor, man, setup=setup, duration=4.0)
    res = simulate_rt(tractor, man, method="rk4", step=1e-3, duration=4.0, setup=setup)
    for name in (
        "chassis.z",
        "chassis.roll",
        "chassis.pitch",
        "chassis.az",
        "susp_fl.travel",
        "susp_fr.travel",
        "tire_fl.fz",
        "tire_fr.fz",
        "tire_rl.fz",
        "tire_rr.fz",
        "wheel_fl.center.z",
    ):
        assert nrmse(np.interp(ref.t, res.t, res[name]), ref[name]) < 0.1, name
