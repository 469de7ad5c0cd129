"""Maneuver runs on the multibody model: channels, residuals, errors, CLI."""

from __future__ import annotations

import numpy as np
import pytest

import offhighway as oh
from offhighway.channels import standard_channels
from offhighway.errors import SimulationError
from offhighway.maneuvers import standard
from offhighway.multibody import simulate_mb
from offhighway.result import Result


@pytest.fixture(scope="module")
def veh():
    return oh.load_vehicle()


def test_short_bump_run_fills_every_channel(veh):
    """0.3 s of the bump maneuver: every standard channel, finite, with its unit; the start is the
    static equilibrium (tyre loads = weight, travel ~ 0); joint residuals < 1e-8 m."""
    man = standard("bump", veh)
    res = simulate_mb(veh, man, duration=0.3, step=5e-3, newton_tol=1e-6)
    units = standard_channels()
    assert list(res.channels) == list(units)
    assert res.units == units
    res.check_finite()
    fz0 = sum(res[f"tire_{w}.fz"][0] for w in ("fl", "fr", "rl", "rr"))
    assert fz0 == pytest.approx(veh.total_mass * veh.geometry["g"], rel=0.01)
    assert res.meta["max_joint_residual"] < 1e-8
    assert res["chassis.vx"][0] == pytest.approx(man.initial_speed, rel=0.01)
    assert abs(res["chassis.roll"]).max() < 1e-6  # symmetric vehicle, bump not reached yet
    assert np.all(res["wheel_fl.omega"] > 0)  # rolling forward


def test_body_leaving_the_road_raises(veh):
    """A road with a finite extent (error policy) that the wheels leave -> SimulationError naming the wheel."""
    from offhighway.road.base import Road

    class Patch(Road):
        name = "patch"

        def _height(self, x, y):
            return np.zeros(np.shape(x))

    man = standard("bump", veh)
    man.road = Patch(extent=(-5.0, 0.2, -3.0, 3.0))
    with pytest.raises(SimulationError, match="left the road"):
        simulate_mb(veh, man, duration=0.5, step=5e-3, newton_tol=1e-6)


def test_cli_simulate(tmp_path, veh):
    from offhighway.cli import main

    out = tmp_path / "r.csv"
    assert (
        main(
            [
                "simulate",
                "--model",
                "mb",
                "--maneuver",
                "bump",
                "--duration",
                "0.05",
                "--step",
                "0.005",
                "--out",
                str(out),
            ]
        )
        == 0
    )
    res = Result.from_csv(out)
    assert "tire_fl.fz" in res and res.units["chassis.roll"] == "rad"


def _check_run(res, veh):
    res.check_finite()
    assert res.meta["max_joint_residual"] < 1e-8
    assert res.t[-1] == pytest.approx(res.meta["sim_time_s"], abs=1e-9)


@pytest.mark.slow
def test_bump_maneuver(veh):
    """The full asymmetric bump (80 mm under the left wheels): the left front compresses more
    than the right, the chassis rolls, and the tractor rolls on at the target speed."""
    man = standard("bump", veh)
    res = simulate_mb(veh, man)
    _check_run(res, veh)
    assert res["susp_fl.travel"].max() > res["susp_fr.travel"].max() + 0.003
    assert abs(res["chassis.roll"]).max() > 1e-3
    assert res["chassis.x"][-1] > 10.0 + veh.geometry["w"]  # both axles crossed it
    assert res["chassis.vx"][-1] == pytest.approx(man.speed, rel=0.1)


@pytest.mark.slow
@pytest.mark.parametrize("name", ["iso5008-smooth", "iso5008-rough"])
def test_iso5008_tracks(veh, name):
    """The full ISO 5008 (synthetic stand-in) tracks: both axles cross the whole track, the
    tractor stays on its straight path (lateral offset < 1.5 m), loads vary around the static ones."""
    from offhighway.road.iso5008 import TRACKS

    man = standard(name, veh)
    res = simulate_mb(veh, man)
    _check_run(res, veh)
    kind = name.split("-")[1]
    assert res["chassis.x"][-1] > 10.0 + TRACKS[kind]["length"]
    assert abs(res["chassis.y"]).max() < 1.5
    eq = oh.equilibrium(veh)
    assert res["tire_rl.fz"].mean() == pytest.approx(eq.refined["Fz_tire_r_refined"], rel=0.1)
    assert res["tire_rl.fz"].std() > 0.02 * eq.refined["Fz_tire_r_refined"]


@pytest.mark.slow
@pytest.mark.parametrize("name", ["moose", "dlc"])
def test_lane_changes(veh, name):
    """ISO 3888 lane changes at 25 km/h: the tractor follows the centre line (reaches the offset
    lane's centre within 0.6 m and comes back to y = 0 within 0.3 m), yaw rate and lateral
    acceleration of consistent sign in the first turn (left: +)."""
    man = standard(name, veh)
    res = simulate_mb(veh, man)
    _check_run(res, veh)
    path = man.path
    y_off = float(np.max(path.y))
    assert res["chassis.y"].max() == pytest.approx(y_off, abs=0.6)
    assert abs(res["chassis.y"][-1]) < 0.3
    k = int(np.argmax(res["chassis.yaw_rate"]))
    n = int(0.25 / (res.t[1] - res.t[0]))
    assert res["chassis.ay"][k - n : k + n].mean() > 0.0  # 0.5 s mean (rack steps ripple ay)
    assert res["chassis.vx"].min() > 0.8 * man.speed


@pytest.mark.slow
def test_comfort_bench_matches_the_quarter_car(veh):
    """Comfort bench (front posts, 10 mm log sweep 0.5-15 Hz, 60 s): the transmissibility from the
    post to the wheel centre and to the body above it (H1 estimate, Welch, 10 s segments) peaks
    where an analytic 2-DOF quarter car built from the same data peaks: sprung corner mass
    (equilibrium relations), unsprung mass, spring and damper through the K&C motion ratio, tyre
    tangent stiffness at the static load and tyre damping.  Body mode within 8 %, wheel-hop
    peak within 10 %, peak magnitudes within 20 %."""
    import scipy.signal as sg
    from offhighway.kinematics import kc_tables
    from offhighway.tire import load_tire

    man = standard("comfort-bench", veh, parking_brake=False)  # free rolling, as the quarter car
    res = simulate_mb(veh, man)
    _check_run(res, veh)
    t = res.t
    fs = 1.0 / (t[1] - t[0])
    zp = man.posts.displacement(t, "fl")
    zw = res["wheel_fl.center.z"] - res["wheel_fl.center.z"][0]
    zb = zw - (res["susp_fl.travel"] - res["susp_fl.travel"][0])  # chassis point above the wheel
    n = int(10 * fs)
    f, pxx = sg.welch(zp, fs, nperseg=n)
    hw = np.abs(sg.csd(zp, zw, fs, nperseg=n)[1] / pxx)
    hb = np.abs(sg.csd(zp, zb, fs, nperseg=n)[1] / pxx)
    # analytic quarter car
    g = veh.geometry["g"]
    eq = oh.equilibrium(veh)
    ms, mu = eq.refined["Fz_susp_f_corner"] / g, eq.unsprung_mass_f
    kc = kc_tables(veh, travel=np.array([-0.01, 0.0, 0.01]), rack=np.array([-0.01, 0.0, 0.01]))
    L = kc.get("left", "damper_length")[:, 1]
    mr = abs(L[2] - L[0]) / 0.02
    ks = veh.front_suspension.spring.rate * mr**2
    cs = veh.front_suspension.damper.coefficient * mr**2
    tire = load_tire(veh.tire_files["front"])
    d0 = float(tire.static_deflection(eq.refined["Fz_tire_f"]))
    kt = float(tire.vertical_force(d0 + 1e-4, 0.0) - tire.vertical_force(d0 - 1e-4, 0.0)) / 2e-4
    ct = float(tire.vertical_damping)
    fa = np.linspace(0.5, 14.0, 5000)
    hs_a, hu_a = [], []
    for s in 2j * np.pi * fa:
        A = np.array(
            [[ms * s * s + cs * s + ks, -(cs * s + ks)], [-(cs * s + ks), mu * s * s + (cs + ct) * s + ks + kt]]
        )
        x = np.linalg.solve(A, np.array([0.0, ct * s + kt]))
        hs_a.append(abs(x[0]))
        hu_a.append(abs(x[1]))
    hs_a, hu_a = np.array(hs_a), np.array(hu_a)
    band = (f > 0.6) & (f < 3.0)
    fb_mb, fb_a = f[band][np.argmax(hb[band])], fa[fa < 3.0][np.argmax(hs_a[fa < 3.0])]
    hop = (f > 3.0) & (f < 12.0)
    fw_mb, fw_a = f[hop][np.argmax(hw[hop])], fa[fa > 3.0][np.argmax(hu_a[fa > 3.0])]
    assert fb_mb == pytest.approx(fb_a, rel=0.08)
    assert fw_mb == pytest.approx(fw_a, rel=0.10)
    assert hb[band].max() == pytest.approx(hs_a.max(), rel=0.2)
    assert hw[hop].max() == pytest.approx(hu_a[fa > 3.0].max(), rel=0.2)


@pytest.mark.slow
def test_steady_turn_roll_and_load_transfer_match_the_real_time_model(veh):
    """Steady turn (rack step to 25 % stroke at 6.5 m/s, a_y ~ 2 m/s^2): the multibody model (rigid
    bodies in Exudyn: the spinning wheels' gyroscopic moments come with their inertia) and the
    real-time model (lumped, with its explicit gyroscopic term W x (I_w omega e)) settle to the
    same roll angle and the same lateral load transfer.  Without the gyroscopic term the RT model
    rolled 7 % less (427 N m of roll moment at 0.84 m/s^2 and 15 km/h)."""
    man = standard("step-steer", veh, duration=6.0, speed=6.5)
    mb = simulate_mb(veh, man)
    rt = oh.simulate(veh, man, model="rt")
    assert abs(mb["chassis.ay"][-1]) > 1.5
    assert rt["chassis.roll"][-1] == pytest.approx(mb["chassis.roll"][-1], rel=0.01)
    for axle in ("f", "r"):
        left, right = f"tire_{axle}l.fz", f"tire_{axle}r.fz"
        transfer_rt = rt[left][-1] - rt[right][-1]
        transfer_mb = mb[left][-1] - mb[right][-1]
        assert transfer_rt == pytest.approx(transfer_mb, rel=0.02), axle
