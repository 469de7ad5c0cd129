"""Multibody mechanism: counts, assembly, static equilibrium, K&C bench, energy conservation."""

from __future__ import annotations

import dataclasses

import exudyn as exu
import numpy as np
import pytest

import offhighway as oh
from offhighway.errors import GeometryError
from offhighway.multibody import MultibodyModel, StrutLaw, kc_bench
from offhighway.road import FlatRoad
from offhighway.multibody.euler_parameters import angular_velocity, g_matrices, rotation_matrices, rotation_matrix
from offhighway.multibody.vehicle_sim import VehicleSimulation


@pytest.fixture(scope="module")
def veh():
    return oh.load_vehicle()


def test_counts_match_the_topology(veh):
    """14 bodies; 6 (chassis) + 2x2 (front travel, spin) + 2 (rear spin) = 12 DOF; the joint
    equations counted by hand: rod 6, per front side 2x5 + 3x3 + 4 + 5 = 28, rear 2x5."""
    c = MultibodyModel(veh).counts()
    assert c["bodies"] == 14
    assert c["joint_constraint_equations"] == 6 + 2 * 28 + 2 * 5
    assert c["dof"] == 12
    assert MultibodyModel(veh, bench=True).counts()["dof"] == 0


def test_chassis_merging_is_exact(veh):
    """Merged chassis mass = sprung + axle + 2 rear hubs; the total vehicle mass is kept."""
    m = MultibodyModel(veh)
    b = veh.bodies
    assert m.chassis.mass == pytest.approx(b["sprung"].mass + b["axle"].mass + 2 * b["strut_r"].mass)
    total = sum(x.mass for x in m.bodies.values())
    assert total == pytest.approx(veh.total_mass, rel=1e-12)


def test_hardpoints_that_do_not_assemble_raise(veh):
    """A travel the linkage cannot reach (the lower arm is 0.53 m long) -> GeometryError naming it."""
    with pytest.raises(GeometryError, match="travel"):
        kc_bench(veh, travel=np.array([0.0, 0.8]), rack=np.array([0.0]))


def test_static_equilibrium_tyre_loads(veh):
    """Tyre loads within 2 % of the refined equilibrium relations (eqs 3.7-3.12), total = weight."""
    sim = VehicleSimulation(veh, FlatRoad())
    fz = sim.settle()
    eq = oh.equilibrium(veh)
    for tag in ("fl", "fr"):
        assert fz[tag] == pytest.approx(eq.refined["Fz_tire_f"], rel=0.02)
    for tag in ("rl", "rr"):
        assert fz[tag] == pytest.approx(eq.refined["Fz_tire_r_refined"], rel=0.02)
    assert sum(fz.values()) == pytest.approx(veh.total_mass * veh.geometry["g"], rel=1e-9)
    assert fz["fl"] == pytest.approx(fz["fr"], rel=1e-9)
    name, r = sim.model.max_residual()
    assert r < 1e-8


def test_kc_bench_matches_the_kinematics_solver(veh):
    """Upright points and rotation from the Exudyn bench vs the analytic solver: < 0.1 um and
    1e-5 deg (a thousandth of the 0.1 mm, 0.01 deg of the K&C cross-check), damper length < 1e-7 m."""
    from offhighway.suspension.geometry import rodrigues
    from offhighway.kinematics.solver import solve
    from offhighway.suspension import template_for

    tr = np.linspace(-0.05, 0.05, 5)
    rk = np.linspace(-0.1, 0.1, 3)
    b = kc_bench(veh, tr, rk)
    assert b.residual < 1e-8
    T, Rk = np.meshgrid(tr, rk, indexing="ij")
    for side in ("left", "right"):
        tpl = template_for(veh, side)
        sol = solve(tpl, T.ravel(), Rk.ravel())
        R = rodrigues(sol.q[:, -3:])
        xD = tpl.lower_ball_joint(sol.q)
        for pn in ("A", "W", "K", "M"):
            P = tpl.point(R, xD, pn).reshape(5, 3, 3)
            assert np.abs(P - b.get(side, "points")[pn]).max() < 1e-4 * 1e-3  # 0.1 um
        ang = np.abs(R.reshape(5, 3, 3, 3) - b.get(side, "R")).max()
        assert ang < np.radians(0.01) * 1e-3
        # damper length: same hardpoint geometry
        L = tpl.damper_length(sol.q).reshape(5, 3)
        assert np.abs(L - b.get(side, "damper_length")).max() < 1e-7
    # mirror symmetry of the default tractor (mirrored hardpoints, symmetric rack grid):
    # the right side at rack r is the mirror image of the left side at rack -r
    assert np.allclose(b.get("left", "camber"), b.get("right", "camber")[:, ::-1], atol=1e-12)
    assert np.allclose(b.get("left", "steer"), -b.get("right", "steer")[:, ::-1], atol=1e-12)


def test_kc_tables_cross_check(veh):
    """The kinematics package's KCTables vs the Exudyn bench (0.01 deg, 0.1 mm), when available."""
    kin = pytest.importorskip("offhighway.kinematics")
    if not hasattr(kin, "kc_tables"):
        pytest.skip("offhighway.kinematics.kc_tables not available yet")
    tr = np.linspace(-0.05, 0.05, 5)
    rk = np.linspace(-0.1, 0.1, 3)
    kc = kin.kc_tables(veh, travel=tr, rack=rk)
    b = kc_bench(veh, tr, rk)
    for side in ("left", "right"):
        for q, tol in (
            ("toe", np.radians(0.01)),
            ("camber", np.radians(0.01)),
            ("caster", np.radians(0.01)),
            ("wc_dx", 1e-4),
            ("wc_dy", 1e-4),
            ("damper_length", 1e-4),
        ):
            assert np.abs(np.asarray(kc.get(side, q)) - b.get(side, q)).max() < tol, (side, q)


def _energy(model, k_spring, F0, L0):
    mbs = model.mbs
    OV = exu.OutputVariableType
    E = 0.0
    for b in model.bodies.values():
        p = np.asarray(mbs.GetNodeOutput(b.node, OV.Position))
        v = np.asarray(mbs.GetNodeOutput(b.node, OV.Velocity))
        w = np.asarray(mbs.GetNodeOutput(b.node, OV.AngularVelocity))
        R = np.asarray(mbs.GetNodeOutput(b.node, OV.RotationMatrix)).reshape(3, 3)
        I = R @ b.inertia @ R.T
        E += 0.5 * b.mass * v @ v + 0.5 * w @ I @ w + b.mass * model.g * p[2]
    for tag in ("fl", "fr"):
        L = model.strut_length(tag)
        E += F0 * (L0 - L) + 0.5 * k_spring * (L0 - L) ** 2
    return E


def undamped_drop(veh):
    """Chassis held, suspension released from the design position with the damper removed: the
    energy (kinetic + gravity + spring) at each of 1000 steps of 1 ms (trapezoidal rule, spectral
    radius 1), its value at release, the fl travel history, the energy scale of the swing (spring
    energy at the double wishbone's squared motion ratio, 0.4 -- a lower bound for a McPherson
    strut's, ~0.95 -- plus the unsprung weight over the swing) and the model."""
    # the end stops out of reach: the swing from the design position without a tyre goes past them
    fs = dataclasses.replace(
        veh.front_suspension,
        end_stops=dataclasses.replace(veh.front_suspension.end_stops, bump_travel=1.0, rebound_travel=-1.0),
    )
    veh = dataclasses.replace(veh, front_suspension=fs)
    sp = veh.front_suspension.spring
    zero_damper = dataclasses.replace(veh.front_suspension.damper, coefficient=0.0)
    model = MultibodyModel(veh, strut=StrutLaw(sp, zero_damper), fix_chassis=True)
    E0 = _energy(model, sp.rate, sp.force_at_design, sp.design_length)
    ss = exu.SimulationSettings()
    ti = ss.timeIntegration
    ti.numberOfSteps, ti.endTime = 1000, 1.0
    ti.generalizedAlpha.spectralRadius = 1.0
    ti.newton.relativeTolerance = 1e-12
    ti.verboseMode = 0
    ss.solution.file.write = False
    ss.show.statistics = False
    energies, travel = [], []

    def post(mbs, t):
        energies.append(_energy(model, sp.rate, sp.force_at_design, sp.design_length))
        travel.append(model.wheel_travel("fl"))
        return True

    model.mbs.SetPostStepUserFunction(post)
    assert model.mbs.SolveDynamic(ss)
    swing = np.ptp(travel)
    scale = 0.5 * sp.rate * 0.4 * swing**2 + 300 * veh.geometry["g"] * swing
    return np.array(energies), E0, np.array(travel), scale, model


def test_undamped_drop_conserves_energy(veh):
    """The wheels and links swing on the springs under gravity; the energy stays constant to 1e-3
    of the swing's energy scale."""
    energies, E0, travel, scale, model = undamped_drop(veh)
    assert np.ptp(travel) > 1e-3  # it really moved
    assert np.abs(energies - E0).max() < 1e-3 * scale
    assert model.max_residual()[1] < 1e-8


def test_euler_parameter_kinematics_agree_with_exudyn():
    """The Euler-parameter rotation and G (vectorised for the channels, compiled for the tyres and
    joint checks) reproduce Exudyn's node outputs."""
    SC = exu.SystemContainer()
    mbs = SC.AddSystem()
    from exudyn.utilities import RigidBodyInertia

    b = mbs.CreateRigidBody(
        referencePosition=[0, 0, 0],
        inertia=RigidBodyInertia(1.0, np.diag([1, 2, 3.0])),
        initialAngularVelocity=[0.3, -1.2, 2.0],
        returnDict=True,
    )
    mbs.Assemble()
    ss = exu.SimulationSettings()
    ss.timeIntegration.numberOfSteps, ss.timeIntegration.endTime = 100, 0.7
    ss.timeIntegration.verboseMode = 0
    ss.solution.file.write = False
    mbs.SolveDynamic(ss)
    n = b["nodeNumber"]
    i = mbs.GetNodeODE2Index(n)
    q = np.asarray(mbs.systemData.GetODE2Coordinates())[i + 3 : i + 7] + [1, 0, 0, 0]
    qt = np.asarray(mbs.systemData.GetODE2Coordinates_t())[i + 3 : i + 7]
    R = np.asarray(mbs.GetNodeOutput(n, exu.OutputVariableType.RotationMatrix)).reshape(3, 3)
    w = np.asarray(mbs.GetNodeOutput(n, exu.OutputVariableType.AngularVelocity))
    assert np.allclose(rotation_matrices(q[None])[0], R, atol=1e-12)
    assert np.allclose(2 * g_matrices(q[None])[0] @ qt, w, atol=1e-10)
    assert np.allclose(rotation_matrix(3.0 * q, 0), R, atol=1e-12)  # normalises its input
    assert np.allclose(angular_velocity(q, qt, 0), w, atol=1e-10)
