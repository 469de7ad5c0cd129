"""The hydro-pneumatic front strut on the multibody model (bundled ``hydro_tractor.toml``): the
levelled static state, a bump run's strut channels against the adiabatic closed form, the
levelling's answer to a front ballast, and the default vehicle's channels unchanged."""

from __future__ import annotations

import numpy as np
import pytest

import offhighway as oh
from offhighway.channels import STRUT_CHANNELS, standard_channels
from offhighway.maneuvers import standard
from offhighway.multibody import MultibodyModel, VehicleSimulation
from offhighway.multibody.simulate import simulate_mb
from offhighway.road import FlatRoad
from offhighway.suspension.hydropneumatic import N_OUT, S, strut_eval, strut_step


@pytest.fixture(scope="module")
def hydro():
    return oh.load_vehicle("hydro")


@pytest.fixture(scope="module")
def settled(hydro):
    sim = VehicleSimulation(hydro, FlatRoad(), step=2e-3)
    fz = sim.settle()
    return sim, fz


def compression(res, tag):
    """Strut compression [m] from the recorded damper length (design length = the settled one)."""
    L = res.channels[f"susp_{tag}.damper_length"]
    return L[0] - L


def test_settles_levelled_at_the_design_position(hydro, settled):
    sim, fz = settled
    strut = hydro.front_suspension.strut
    st = sim.strut_settle
    assert 1 <= st["passes"] <= 6
    for tag in ("fl", "fr"):
        x, v = sim.model.strut_motion(tag)
        assert abs(x) < 1e-5 and abs(st["x"][tag]) < 1e-6
        F = st["force"][tag]
        assert F == pytest.approx(strut.static_force, rel=0.01)
        # the oil the levelling added holds this force at the design position, gases at the wall
        oil = st["oil_volume"][tag]
        assert oil == pytest.approx(strut.levelled_oil(F), rel=1e-2, abs=1e-9)
        i = sim.hydro.index[tag]
        assert sim.hydro.state0[i, 0] == pytest.approx(strut.wall_temperature)
        # at rest the kernel's force at the committed state is the one the strut carries
        assert sim.hydro.static_force(tag, x) == pytest.approx(F, rel=1e-9)
    # conservation: the tyres carry the whole weight
    m = sum(b.mass for b in sim.model.bodies.values())
    assert sum(fz.values()) == pytest.approx(m * hydro.geometry["g"], rel=1e-6)
    assert fz["fl"] == pytest.approx(fz["fr"], rel=1e-9)


def test_bench_and_custom_law_keep_the_linear_stand_in(hydro):
    assert MultibodyModel(hydro, bench=True).hydro is None
    m = MultibodyModel(hydro)
    assert m.hydro is not None and m.strut_impl == "hydro"
    with pytest.raises(ValueError, match="hydro"):
        MultibodyModel(hydro, strut_impl="native")


@pytest.fixture(scope="module")
def bump_run(hydro):
    return simulate_mb(hydro, standard("bump", hydro, duration=2.0, x_bump=2.0))


def test_bump_run_strut_channels_and_adiabatic_gas(hydro, bump_run):
    res = bump_run
    strut = hydro.front_suspension.strut
    assert list(res.channels) == list(standard_channels(strut=True))
    for tag in ("fl", "fr"):
        for name, unit in STRUT_CHANNELS:
            c = res.channels[f"strut_{tag}.{name}"]
            assert np.all(np.isfinite(c)) and res.units[f"strut_{tag}.{name}"] == unit
    # the recorded compression is the force element's: its rate is minus the damper velocity
    x = compression(res, "fl")
    assert np.ptp(x) > 0.02  # the bump moves the strut by centimetres
    T = res.channels["strut_fl.gas_temperature"]
    oil = res.channels["strut_fl.oil_volume"]
    Tw = strut.wall_temperature
    i = int(np.argmax(np.abs(T - Tw)))
    assert abs(T[i] - Tw) > 3.0  # a fast stroke heats / cools the gas by kelvins
    # adiabatic closed form from the gas volume change: T / T0 = (V0 / V)^(gamma - 1); the heat
    # transfer (tau = 2 s) over the ~0.2 s stroke only pulls it back toward the wall a little
    sp = strut.packed()
    V = sp[S["VG_P"]] - sp[S["A_P"]] * x - oil
    dT_ad = Tw * ((V[0] / V[i]) ** (strut.gamma - 1.0) - 1.0)
    assert (T[i] - Tw) == pytest.approx(dT_ad, rel=0.2)
    # the force channel is the piston pressure's push minus the annulus and friction, about it
    F = res.channels["strut_fl.force"]
    p = res.channels["strut_fl.pressure"]
    assert np.all(F < p * strut.piston_area)
    assert res.meta["strut"]["settle_passes"] >= 1
    assert res.meta["max_joint_residual"] < 1e-8


def test_bump_run_states_replay_from_the_recorded_motion(hydro, bump_run):
    """The committed states are the trapezoidal rule at the converged motion: replaying the
    kernel over the recorded compression and rate (output every step, no levelling flow in 2 s)
    gives the recorded gas temperature and force."""
    res = bump_run
    strut = hydro.front_suspension.strut
    assert res.meta["step"] == pytest.approx(np.diff(res.t).mean())
    hp = hydro.hardpoints_side("left")
    x = float(np.linalg.norm(np.asarray(hp["R2"]) - np.asarray(hp["R1"]))) - res.channels["susp_fl.damper_length"]
    v = -res.channels["susp_fl.damper_velocity"]
    oil = res.channels["strut_fl.oil_volume"]
    assert np.ptp(oil) == 0.0
    sp = strut.packed()
    s = strut.initial_state()
    s[2] = oil[0]
    ds, s1, ds1, out = np.zeros(3), np.zeros(3), np.zeros(3), np.zeros(N_OUT)
    F = [strut_eval(sp, x[0], v[0], s, 0.0, ds, out)]
    T = [s[0]]
    for k in range(1, len(x)):
        F.append(strut_step(sp, x[k], v[k], s, ds, 0.0, res.meta["step"], s1, ds1, out))
        s, ds = s1.copy(), ds1.copy()
        T.append(s[0])
    np.testing.assert_allclose(T, res.channels["strut_fl.gas_temperature"], rtol=0, atol=1e-9)
    np.testing.assert_allclose(F, res.channels["strut_fl.force"], rtol=0, atol=1e-4)


def test_load_step_levelling_restores_the_height(hydro):
    strut = hydro.front_suspension.strut
    man = standard("load-step", hydro, duration=16.0, t_off=30.0)
    res = simulate_mb(hydro, man, output_period=0.01)
    t = res.t
    for tag in ("fl", "fr"):
        x = compression(res, tag)
        oil = res.channels[f"strut_{tag}.oil_volume"]
        before = t < 2.0
        assert np.max(np.abs(x[before])) < 1e-5
        # the ballast compresses the strut beyond the dead band ...
        assert x.max() > 2 * strut.levelling_dead_band
        i_max = int(np.argmax(x))
        # ... the levelling fills oil and brings it back inside the band within the run
        back = np.nonzero((t > t[i_max]) & (np.abs(x) < strut.levelling_dead_band))[0]
        assert back.size and t[back[0]] < 14.0
        assert abs(x[-1]) < strut.levelling_dead_band
        assert oil[-1] - oil[0] > 1e-4
        # the flow is the pump's: oil added at most pump_flow x time since the load went on
        assert oil[-1] - oil[0] <= strut.pump_flow * (t[-1] - 2.0) + 1e-12
    assert res.meta["load"]["mass_kg"] == 600.0


def test_default_vehicle_channels_unchanged():
    veh = oh.load_vehicle()
    res = simulate_mb(veh, standard("bump", veh, duration=0.1))
    assert list(res.channels) == list(standard_channels())
    assert "strut" not in res.meta
