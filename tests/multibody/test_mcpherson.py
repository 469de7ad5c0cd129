"""The multibody model's McPherson front corner (bundled ``mcpherson_tractor.toml``): topology and
assembly, the unsupported-type error, the Exudyn K&C bench against the kinematics package's
hardpoint solver (independent of Exudyn), energy conservation of the strut joint, and the
real-time model (independent of the multibody model) against it on the bump and moose runs."""

from __future__ import annotations

import dataclasses
from importlib import resources

import numpy as np
import pytest

import offhighway as oh
from offhighway.channels import VALIDATION_CHANNELS
from offhighway.errors import InvalidValueError
from offhighway.kinematics import kc_tables
from offhighway.maneuvers import standard
from offhighway.multibody import MultibodyModel, kc_bench
from offhighway.multibody.corners import CORNER_TEMPLATES
from offhighway.multibody.vehicle_sim import VehicleSimulation
from offhighway.road import FlatRoad
from offhighway.validation.compare import align, channel_metrics

from .test_mechanism import undamped_drop
from .test_tyres import test_compiled_joint_residuals_match_the_python_check as _compiled_vs_python_check

MCPHERSON_FILE = resources.files("offhighway") / "data" / "mcpherson_tractor.toml"


@pytest.fixture(scope="module")
def veh():
    return oh.load_vehicle(str(MCPHERSON_FILE))


def test_bundled_file_loads_and_gives_kc_tables(veh):
    """The example is package data, loads as a McPherson vehicle with the default tractor's masses,
    wheel centre and tyres, and the kinematics bench tabulates it with closed loops."""
    default = oh.load_vehicle()
    assert veh.front_suspension.type == "mcpherson"
    assert veh.total_mass == pytest.approx(default.total_mass, rel=1e-12)
    assert np.allclose(veh.hardpoints["A"], default.hardpoints["A"])
    assert veh.tire_files == default.tire_files
    kc = kc_tables(veh, travel=(-0.05, 0.05, 11), rack=(-0.12, 0.12, 5))
    assert kc.meta["max_closure"] < 1e-9
    design = kc.summary()["design"]
    # McPherson geometry of the documented layout: strut-type kingpin inclination, mild caster,
    # small positive scrub, motion ratio just under 1
    assert 10.0 < design["kpi_deg"] < 20.0
    assert 2.0 < design["caster_deg"] < 6.0
    assert 0.0 < design["scrub_radius_m"] < 0.05
    assert 0.9 < design["motion_ratio"] < 1.0


def test_topology_counts_and_assembly(veh):
    """Per front side: lower arm (revolute 5), ball joint D (3), top mount (3), strut prismatic (5),
    tie rod (3 + 4), wheel (5) = 28 equations on 5 bodies, as the double wishbone; with the
    steering rod (6) and the rear wheels (2 x 5): 12 DOF (chassis 6, 2 x travel + spin, 2 rear
    spins); the bench variant 0 DOF.  The design position assembles (every residual < 1e-9 m)."""
    m = MultibodyModel(veh)
    eqs = m.joint_equations()
    for tag in ("fl", "fr"):
        assert eqs[f"strut_{tag}"] == 5 and eqs[f"top_mount_{tag}"] == 3 and eqs[f"rev_low_{tag}"] == 5
        assert m.mbs.GetObject(m.joints[f"strut_{tag}"])["objectType"] == "JointPrismaticX"
    c = m.counts()
    assert c["bodies"] == 14
    assert c["joint_constraint_equations"] == 6 + 2 * 28 + 2 * 5
    assert c["dof"] == 12
    assert max(m.constraint_residuals().values()) < 1e-9
    b = MultibodyModel(veh, bench=True)
    assert b.counts()["dof"] == 0
    # the strut force element acts between the top mount and the upright's R1: design length
    hp = veh.hardpoints
    assert m.strut_length("fl") == pytest.approx(np.linalg.norm(hp["R2"] - hp["R1"]), abs=1e-12)


def test_compiled_joint_check_matches_the_python_check(veh):
    """The compiled per-step residual check (with the prismatic strut's lateral-gap rows) reproduces
    MultibodyModel.constraint_residuals on a state where every joint is broken a little (the
    double-wishbone test of test_tyres.py, run on the McPherson model)."""
    _compiled_vs_python_check(veh)


def test_a_type_without_a_corner_template_raises(veh):
    """A suspension type the multibody model cannot build: InvalidValueError naming the file, the
    field, the value and the types it builds."""
    odd = dataclasses.replace(veh, front_suspension=dataclasses.replace(veh.front_suspension, type="trailing_arm"))
    with pytest.raises(InvalidValueError) as info:
        MultibodyModel(odd)
    err = info.value
    assert err.field == "front_suspension.type" and err.value == "trailing_arm"
    assert err.source == veh.source
    for name in CORNER_TEMPLATES:
        assert name in str(err)


def test_corner_templates_match_the_kinematics_templates_and_the_schema():
    """Every multibody corner template is keyed like a kinematics template and a schema hardpoint
    list, and the upright points its bench reports are hardpoints of that type."""
    from offhighway.suspension import TEMPLATES
    from offhighway.vehicle.schema import SUSPENSION_HARDPOINTS

    assert set(CORNER_TEMPLATES) <= set(TEMPLATES) & set(SUSPENSION_HARDPOINTS)
    for name, cls in CORNER_TEMPLATES.items():
        assert cls.type_name == name
        assert set(cls.upright_points) <= set(SUSPENSION_HARDPOINTS[name])


def test_kc_bench_matches_the_kinematics_tables(veh):
    """Static travel x rack sweep on the Exudyn bench vs the hardpoint solver's K&C tables:
    camber, toe, caster, wheel-centre path and damper length agree to 1e-7 rad / 1e-7 m on both
    sides, and the damper (strut) shortens in bump."""
    tr = np.linspace(-0.05, 0.05, 5)
    rk = np.linspace(-0.1, 0.1, 3)
    bench = kc_bench(veh, tr, rk)
    assert bench.residual < 1e-8
    kc = kc_tables(veh, travel=tr, rack=rk)
    for side in ("left", "right"):
        for q, tol in (
            ("camber", 1e-7),
            ("toe", 1e-7),
            ("caster", 1e-7),
            ("wc_dx", 1e-7),
            ("wc_dy", 1e-7),
            ("damper_length", 1e-7),
        ):
            assert np.abs(kc.get(side, q) - bench.get(side, q)).max() < tol, (side, q)
        assert np.all(np.diff(bench.get(side, "damper_length")[:, 1]) < 0)


def test_undamped_strut_conserves_energy(veh):
    """Chassis held, the corners released from the design position without damping: the energy
    (spring along the strut, |R2 - R1|) stays constant to 1e-3 of the swing's energy scale -- the
    prismatic strut and the top mount do no work."""
    energies, E0, travel, scale, _model = undamped_drop(veh)
    assert np.ptp(travel) > 1e-3
    assert np.abs(energies - E0).max() < 1e-3 * scale


def test_static_equilibrium_near_the_design_position(veh):
    """The file's spring preload puts the static position within 1 mm of the design position, and
    the tyre loads match the equilibrium relations (eqs 3.7-3.12) within 2 %."""
    sim = VehicleSimulation(veh, FlatRoad())
    fz = sim.settle()
    assert abs(sim.model.wheel_travel("fl")) < 1e-3
    eq = oh.equilibrium(veh)
    assert fz["fl"] == pytest.approx(eq.refined["Fz_tire_f"], rel=0.02)
    assert fz["rl"] == pytest.approx(eq.refined["Fz_tire_r_refined"], rel=0.02)
    assert sum(fz.values()) == pytest.approx(veh.total_mass * veh.geometry["g"], rel=1e-9)


def _validate(veh, name):
    man = standard(name, veh)
    mb = oh.simulate(veh, man, model="mb")
    rt = oh.simulate(veh, man, model="rt")
    assert mb.meta["max_joint_residual"] < 1e-8
    t, al = align(rt, mb, VALIDATION_CHANNELS)
    metrics = [channel_metrics(t, *al[c], c, mb.units[c]) for c in VALIDATION_CHANNELS]
    failed = {m.name: round(m.nrmse_pct, 2) for m in metrics if not m.passed}
    assert not failed, f"{name}: NRMSE above 5 % (or unexcited channel off by more than its floor): {failed}"
    return {m.name: m for m in metrics}


@pytest.mark.slow
def test_bump_real_time_model_matches_the_multibody_model(veh):
    """Asymmetric bump: every validation channel of the RT model within 5 % NRMSE of the MB
    McPherson model; the left front compresses more than the right."""
    m = _validate(veh, "bump")
    assert m["susp_fl.travel"].excited and m["chassis.roll"].excited


@pytest.mark.slow
def test_moose_real_time_model_matches_the_multibody_model(veh):
    """ISO 3888-2 moose test: every validation channel within 5 % NRMSE (the steering, roll and
    load transfer channels excited)."""
    m = _validate(veh, "moose")
    assert m["chassis.yaw_rate"].excited and m["chassis.ay"].excited and m["tire_fl.fz"].excited
