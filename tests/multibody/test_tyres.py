"""The multibody model's tyre coupling: compiled chain vs the independent Python chain, the
relaxation step, the compiled joint-residual check."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

import offhighway as oh
from offhighway.multibody.tires import COL, MODE_DYNAMIC, MODE_VERTICAL, N_OUT, ramp_weights
from tests.multibody.reference_chain import WheelTire, wheel_forces
from offhighway.multibody.euler_parameters import g_matrices as _ep_G
from offhighway.multibody.vehicle_sim import VehicleSimulation
from offhighway.road import FlatRoad


@pytest.fixture(scope="module")
def veh():
    return oh.load_vehicle()


@pytest.fixture(scope="module")
def settled(veh):
    sim = VehicleSimulation(veh, FlatRoad(), step=2e-3)
    sim.settle()
    return sim


def _state_with_slip(sim, v=5.0, spin_factor=(1.03, 0.98, 1.02, 0.97), yaw_rate=0.05, vy=0.3):
    """Settled coordinates with every body moving at (v, vy) and the wheels spinning at
    spin_factor * v / Re about their axes, plus a chassis-like yaw rate on the wheels."""
    import exudyn as exu

    mbs = sim.mbs
    q = np.asarray(mbs.systemData.GetODE2Coordinates(configuration=exu.ConfigurationType.Initial)) + sim.qref
    qt = np.zeros_like(q)
    out = np.zeros((4, N_OUT))
    sim.evaluate(q, qt, out, mode=MODE_VERTICAL)
    for b in sim.model.bodies.values():
        qt[b.ode2] = v
        qt[b.ode2 + 1] = vy
    for k, tag in enumerate(sim.tags):
        i = sim.model.corners[tag].wheel.ode2
        e = q[i + 3 : i + 7]
        om = out[k, 6:9] * spin_factor[k] * v / out[k, COL["r_eff"]] + np.array([0.0, 0.0, yaw_rate])
        qt[i + 3 : i + 7] = 0.5 * _ep_G(e[None])[0].T @ om / (e @ e)
    return q, qt


def test_compiled_chain_matches_the_python_reference(settled):
    """At steady state (transient slips = steady-state slips) the compiled per-step chain
    (shared tire_on_grid on the road grid) gives the wrench of the independent Python chain
    (Tire.contact point model, Tire.vertical_force, wheel.geometry slips, MF kernel) on the same
    wheel states: forces within 0.5 % of the vertical load, slips within 1e-6 (the lateral
    state is tan(alpha), 7e-5 above alpha = 0.06 rad: inside the force tolerance)."""
    sim = settled
    q, qt = _state_with_slip(sim)
    out = np.zeros((4, N_OUT))
    sim.evaluate(q, qt, out, mode=MODE_VERTICAL)  # inputs u and decay rates at this state
    lam_k, lam_a = out[:, COL["rate_kappa"]], out[:, COL["rate_alpha"]]
    sim.st0[:, 0] = out[:, COL["u_kappa"]] / lam_k
    sim.st0[:, 1] = out[:, COL["u_alpha"]] / lam_a
    sim.st0[:, 2:4] = out[:, [COL["u_kappa"], COL["u_alpha"]]]
    sim.st0[:, 4], sim.st0[:, 5] = lam_k, lam_a
    sim.evaluate(q, qt, out, mode=MODE_DYNAMIC)
    sim.st0[:] = 0.0
    road = FlatRoad()
    for k, tag in enumerate(sim.tags):
        c = sim.model.corners[tag]
        wt = WheelTire(sim.tires.tires[k], c.side, contact_model="point")
        center = out[k, 26:29]
        axis = out[k, 6:9]
        i = c.wheel.ode2
        e = q[i + 3 : i + 7]
        om = 2 * _ep_G(e[None])[0] @ qt[i + 3 : i + 7]
        R_loc = center - q[i : i + 3]
        vc = qt[i : i + 3] + np.cross(om, R_loc)
        ref = wheel_forces(wt, road, center, axis, vc, float(om @ axis))
        assert out[k, COL["kappa"]] == pytest.approx(ref.kappa, abs=1e-6), tag
        # the relaxation state's steady state is V_cy/|V_cx| = tan(alpha) (the shared chain's definition)
        assert out[k, COL["alpha"]] == pytest.approx(math.tan(ref.alpha), abs=1e-6), tag
        assert abs(ref.kappa) > 0.01 and abs(ref.alpha) > 0.01  # really slipping
        scale = ref.fz
        assert out[k, COL["fz"]] == pytest.approx(ref.fz, rel=2e-3), tag
        assert np.abs(out[k, 0:3] - ref.force).max() < 5e-3 * scale, tag
        assert np.abs(out[k, 3:6] - ref.moment).max() < 5e-3 * scale * 0.9, tag


@pytest.mark.parametrize("lam", [0.0, 3.0, 80.0, 5000.0])
def test_relaxation_step_is_exact_for_a_linear_input(lam):
    """x' = u(t) - lam x with u linear over the step: the ramp-invariant step equals the exact
    solution (scipy, rtol 1e-11) for any lam h, including lam = 0 (pure integration) and lam h >> 1."""
    h, x0, u0, u1 = 2e-3, 0.03, -4.0, 7.0
    ez, w0, w1 = ramp_weights(lam * h, h)
    x1 = ez * x0 + w0 * u0 + w1 * u1
    sol = solve_ivp(
        lambda t, x: [u0 + (u1 - u0) * t / h - lam * x[0]],
        (0, h),
        [x0],
        rtol=1e-11,
        atol=1e-14,
        method="Radau" if lam * h > 1 else "RK45",
    )
    assert x1 == pytest.approx(sol.y[0, -1], rel=1e-8, abs=1e-13)


def test_relaxation_follows_the_first_order_lag(settled):
    """The carcass-deflection states of the compiled step, over many steps at a frozen wheel
    state, approach the steady-state deflection as exp(-t |Vx| / sigma) (the relaxation length of
    the tyre package), and the transient slip is the deflection over sigma."""
    from offhighway.tire.kernel import relaxation_lengths

    sim = settled
    q, qt = _state_with_slip(sim, v=3.0)
    out = np.zeros((4, N_OUT))
    sim.st0[:] = 0.0
    sim.evaluate(q, qt, out, mode=MODE_VERTICAL)
    sim.st0[:, 2:4] = out[:, [COL["u_kappa"], COL["u_alpha"]]]
    sim.st0[:, 4:6] = out[:, [COL["rate_kappa"], COL["rate_alpha"]]]
    u_ss = out[:, COL["u_kappa"]] / out[:, COL["rate_kappa"]]  # steady deflection [m]
    n = 10
    for _ in range(n):
        sim.evaluate(q, qt, out, mode=MODE_DYNAMIC)
        sim.st0[:, 0], sim.st0[:, 1] = out[:, COL["defl_x"]], out[:, COL["defl_y"]]
        sim.st0[:, 2:4] = out[:, [COL["u_kappa"], COL["u_alpha"]]]
        sim.st0[:, 4:6] = out[:, [COL["rate_kappa"], COL["rate_alpha"]]]
    for k in range(4):
        sk, _sa = relaxation_lengths(sim.tires.tp[k], out[k, COL["fz"]], out[k, COL["gamma"]])
        vx = abs(qt[sim.model.corners[sim.tags[k]].wheel.ode2])
        expect = u_ss[k] * (1 - math.exp(-n * sim.h * vx / sk))
        assert out[k, COL["defl_x"]] == pytest.approx(expect, rel=1e-3)
        assert out[k, COL["kappa"]] == pytest.approx(out[k, COL["defl_x"]] / sk, rel=1e-9)
    sim.st0[:] = 0.0


def test_compiled_joint_residuals_match_the_python_check(veh):
    """The per-step compiled residual check reproduces MultibodyModel.constraint_residuals
    on a state where every joint is broken a little (random coordinates, unit Euler parameters)."""
    import exudyn as exu
    from offhighway.multibody import MultibodyModel
    from offhighway.multibody.model import joint_residuals

    m = MultibodyModel(veh)
    mbs = m.mbs
    q = np.asarray(mbs.systemData.GetODE2Coordinates()).copy()
    rng = np.random.default_rng(1)
    q += rng.normal(scale=1e-4, size=q.size)  # break every joint a little
    qref = np.asarray(mbs.systemData.GetODE2Coordinates(configuration=exu.ConfigurationType.Reference))
    for b in m.bodies.values():  # unit Euler parameters (as the solver keeps them)
        e = (q + qref)[b.ode2 + 3 : b.ode2 + 7]
        q[b.ode2 + 3 : b.ode2 + 7] = e / np.linalg.norm(e) - qref[b.ode2 + 3 : b.ode2 + 7]
    mbs.systemData.SetODE2Coordinates(q.tolist(), configuration=exu.ConfigurationType.Current)
    ref = m.constraint_residuals()
    names, tab, (ich, irod, d0, axis) = m.residual_table()
    res = np.zeros(len(names))
    joint_residuals(q + qref, tab, len(names) - 1, ich, irod, d0, axis, res)
    assert set(names) == set(ref)
    for j, name in enumerate(names):
        assert res[j] == pytest.approx(ref[name], rel=1e-9, abs=1e-15), name


def test_the_former_attribute_name_still_answers_with_a_warning(settled):
    """``sim.tyres`` (the name before identifiers took one spelling) is the same set as
    ``sim.tires``, with a DeprecationWarning."""
    with pytest.warns(DeprecationWarning, match="use VehicleSimulation.tires"):
        assert settled.tyres is settled.tires
