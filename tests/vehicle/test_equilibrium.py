"""Static equilibrium (the study's eqs 3.1-3.12, our additions A1-A4) checked against hand calculations."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import offhighway as oh
from offhighway.vehicle.equilibrium import combine, steiner

from .helpers import simple_vehicle_toml

TIR = """[UNITS]
LENGTH = 'meter'
FORCE = 'newton'
ANGLE = 'radians'
MASS = 'kg'
TIME = 'second'
[MODEL]
PROPERTY_FILE_FORMAT = 'PAC2002'
[DIMENSION]
UNLOADED_RADIUS = {r}
[VERTICAL]
VERTICAL_STIFFNESS = {k}
FNOMIN = 3000
"""


@pytest.fixture
def simple_vehicle(tmp_path):
    """Round numbers: g = 10, w = 2, w_f = 1, front tyre R = 0.5 m / k = 2e5 N/m, rear 0.6 m / 2.5e5 N/m."""
    (tmp_path / "f.tir").write_text(TIR.format(r=0.5, k=200000))
    (tmp_path / "r.tir").write_text(TIR.format(r=0.6, k=250000))

    def make(**override):
        p = tmp_path / "simple.toml"
        p.write_text(simple_vehicle_toml(tmp_path / "f.tir", tmp_path / "r.tir", **override))
        return oh.load_vehicle(p)

    return make


def test_simple_vehicle_hand_values(simple_vehicle):
    eq = oh.equilibrium(simple_vehicle())
    s, r = eq.simple, eq.refined
    # eqs 3.1-3.6 by hand: axle loads (w - w_f)/w m_sp g = 1/2*1000*10, tyres half of it + hub masses
    assert s["Fz_susp_f"] == pytest.approx(5000.0)  # 3.1, axle
    assert s["Fz_susp_r"] == pytest.approx(5000.0)  # 3.2, axle
    assert s["Fz_tire_f"] == pytest.approx(2500.0 + (20 + 10) * 10)  # 3.3: 2800, one tyre
    assert s["Fz_tire_r"] == pytest.approx(2500.0 + (30 + 20) * 10)  # 3.4: 3000
    assert s["R_w_load_f"] == pytest.approx(0.5 - 2800 / 200000)  # 3.5: 0.486
    assert s["R_w_load_r"] == pytest.approx(0.6 - 3000 / 250000)  # 3.6: 0.588
    assert s["Fz_susp_f_corner"] == pytest.approx(2500.0) and s["Fz_susp_r_corner"] == pytest.approx(2500.0)
    # eqs 3.7-3.12: m_lump = 100 + 2*0.5*(5+10+5) = 120 (3.7) + the 10 kg cylinder rod (A1) = 130
    # at x_axle_CoG = 0 (the front axle); m_s = 1130 (3.8)
    assert eq.lumping["m_lump_study"] == pytest.approx(120.0) and eq.lumping["m_lump"] == pytest.approx(130.0)
    assert eq.sprung_mass == pytest.approx(1130.0)
    assert r["Fz_susp_f"] == pytest.approx((1000 * (2 - 1) + 130 * (2 - 0)) * 10 / 2)  # 3.10: 6300, axle
    assert r["Fz_susp_r"] == pytest.approx((1000 * 1 + 130 * 0) * 10 / 2)  # 3.11: 5000, axle
    assert r["Fz_susp_f_corner"] == pytest.approx(3150.0) and r["Fz_susp_r_corner"] == pytest.approx(2500.0)
    # unsprung front: 20 + 10 + 0.5*20 = 40 kg (3.9)
    assert eq.unsprung_mass_f == pytest.approx(40.0)
    assert r["Fz_tire_f"] == pytest.approx(6300.0 / 2 + 400.0)  # 3.12
    assert r["Fz_tire_r_refined"] == pytest.approx(5000.0 / 2 + 500.0)  # A3
    assert r["R_w_load_f"] == pytest.approx(0.5 - 3550 / 200000)
    assert r["R_w_load_r"] == pytest.approx(0.6 - 3000 / 250000)
    assert "Fz_tire_r" not in r  # the refined rear tyre load is ours: A3's own name


def test_renamed_refined_rear_tyre_key_still_reads_with_a_warning(simple_vehicle):
    r = oh.equilibrium(simple_vehicle()).refined
    with pytest.warns(DeprecationWarning, match="Fz_tire_r_refined"):
        assert r["Fz_tire_r"] == r["Fz_tire_r_refined"]
    with pytest.raises(KeyError):
        r["no such load"]


@pytest.mark.parametrize("perc", [0.0, 0.3, 1.0])
def test_refined_form_conserves_weight(simple_vehicle, perc):
    veh = simple_vehicle(perc_sprung=perc, x_axle_cog=0.1, w_f=1.2)
    eq = oh.equilibrium(veh)
    total = 2 * (eq.refined["Fz_tire_f"] + eq.refined["Fz_tire_r_refined"])
    assert total == pytest.approx(veh.total_mass * 10.0, rel=1e-12)
    # moment balance about the rear axle for the sprung mass: Fz_susp_f w = m_s g (w - w_f_s)
    assert eq.refined["Fz_susp_f"] * 2.0 == pytest.approx(eq.sprung_mass * 10 * (2.0 + eq.sprung_cog[0]))
    assert eq.lumping["w_f_s"] == pytest.approx(-eq.sprung_cog[0])  # A4
    # the file's x_axle_cog = +0.1 (ahead): the study's x_axle_CoG = -0.1 (behind +)
    assert eq.inputs["x_axle_CoG"] == pytest.approx(-0.1)


def test_perc_sprung_moves_link_mass(simple_vehicle):
    lo, hi = oh.equilibrium(simple_vehicle(perc_sprung=0.0)), oh.equilibrium(simple_vehicle(perc_sprung=1.0))
    assert hi.sprung_mass - lo.sprung_mass == pytest.approx(2 * (5 + 10 + 5))
    assert lo.unsprung_mass_f - hi.unsprung_mass_f == pytest.approx(5 + 10 + 5)
    # the front tyre carries the same total either way when the lump sits at the axle (x_axle_CoG = 0)
    assert lo.refined["Fz_tire_f"] == pytest.approx(hi.refined["Fz_tire_f"])


def test_default_tractor_hand_values():
    """The study's eqs 3.1-3.12 by hand for the bundled tractor (inputs typed from the file)."""
    veh = oh.load_vehicle()
    eq = oh.equilibrium(veh)
    g = 9.81
    # inputs straight from default_tractor.toml and the bundled .tir files
    m_sp, w, w_f = 4490.0, 2.70, 1.775
    x_axle_CoG = 0.05  # file x_axle_cog = -0.05 (chassis x): 50 mm behind the axle line
    m_wheel_f, m_strut_f, m_wheel_r, m_strut_r = 185.0, 140.0, 330.0, 260.0
    m_axle, m_wu, m_wl, m_sl, m_cyl, p = 380.0, 30.0, 55.0, 9.0, 14.0, 0.65
    Rf, Rr, kf, kr = 0.685, 0.925, 380000.0, 480000.0
    assert eq.inputs["x_axle_CoG"] == pytest.approx(x_axle_CoG)
    # simple form
    Fz_susp_f = (w - w_f) / w * m_sp * g  # 3.1
    Fz_susp_r = w_f / w * m_sp * g  # 3.2
    Fz_tire_f = Fz_susp_f / 2 + (m_wheel_f + m_strut_f) * g  # 3.3
    Fz_tire_r = Fz_susp_r / 2 + (m_wheel_r + m_strut_r) * g  # 3.4
    assert Fz_susp_f == pytest.approx(15090.14, abs=0.01)  # the axle: twice the old per-wheel 7545.07
    assert eq.simple["Fz_susp_f"] == pytest.approx(Fz_susp_f)
    assert eq.simple["Fz_susp_r"] == pytest.approx(Fz_susp_r)
    assert eq.simple["Fz_tire_f"] == pytest.approx(Fz_tire_f)
    assert eq.simple["Fz_tire_r"] == pytest.approx(Fz_tire_r)
    assert eq.simple["R_w_load_f"] == pytest.approx(Rf - Fz_tire_f / kf)  # 3.5
    assert eq.simple["R_w_load_r"] == pytest.approx(Rr - Fz_tire_r / kr)  # 3.6
    assert eq.simple["Fz_susp_f_corner"] == pytest.approx(7545.07, abs=0.01)  # A2
    # refined form
    links = m_wu + m_wl + m_sl
    m_lump = m_axle + 2 * p * links  # 3.7 -> 502.2 kg
    assert eq.lumping["m_lump_study"] == pytest.approx(m_lump) and m_lump == pytest.approx(502.2)
    m_lump += m_cyl  # A1 -> 516.2 kg
    m_s = m_sp + m_lump  # 3.8 -> 5006.2 kg
    m_us_f = m_wheel_f + m_strut_f + (1 - p) * links  # 3.9 -> 357.9 kg
    assert eq.lumping["m_lump"] == pytest.approx(516.2) and eq.sprung_mass == pytest.approx(m_s)
    assert eq.unsprung_mass_f == pytest.approx(m_us_f) and m_us_f == pytest.approx(357.9)
    Fz_susp_f = (m_sp * (w - w_f) + m_lump * (w - x_axle_CoG)) * g / w  # 3.10
    Fz_susp_r = (m_sp * w_f + m_lump * x_axle_CoG) * g / w  # 3.11
    Fz_tire_f = Fz_susp_f / 2 + m_us_f * g  # 3.12
    assert Fz_susp_f == pytest.approx(20060.29, abs=0.01)
    assert eq.refined["Fz_susp_f"] == pytest.approx(Fz_susp_f)
    assert eq.refined["Fz_susp_r"] == pytest.approx(Fz_susp_r)
    assert eq.refined["Fz_tire_f"] == pytest.approx(Fz_tire_f)
    # ours: per corner (A2, = the old per-wheel 10030.14 N), the refined rear tyre (A3), w_f_s (A4)
    assert eq.refined["Fz_susp_f_corner"] == pytest.approx(10030.14, abs=0.01)
    assert eq.refined["Fz_susp_r_corner"] == pytest.approx(Fz_susp_r / 2)
    Fz_tire_r_refined = Fz_susp_r / 2 + (m_wheel_r + m_strut_r) * g
    assert eq.refined["Fz_tire_r_refined"] == pytest.approx(Fz_tire_r_refined)
    w_f_s = (m_sp * w_f + m_lump * x_axle_CoG) / m_s
    assert w_f_s == pytest.approx(1.597133, abs=1e-5) and eq.lumping["w_f_s"] == pytest.approx(w_f_s)
    assert eq.refined["R_w_load_f"] == pytest.approx(Rf - Fz_tire_f / kf)
    assert eq.refined["R_w_load_r"] == pytest.approx(Rr - Fz_tire_r_refined / kr)
    # the brief: 6-7.5 t, about 40/60 static split
    assert 6000 < veh.total_mass < 7500
    share = 2 * Fz_tire_f / (veh.total_mass * g)
    assert 0.37 < share < 0.43
    # the design hardpoints sit at the static ride height (within 10 mm)
    assert eq.notes == []


def test_round_number_vehicle_from_the_default_dict():
    """The study's equations by hand for a round-number vehicle built from the bundled file's dict."""
    import copy
    from offhighway.vehicle.loader import vehicle_from_dict

    base = oh.load_vehicle()
    raw = copy.deepcopy(base.raw)
    raw["masses"].update(
        m_sp=5000.0,
        m_wheel_f=200.0,
        m_strut_f=100.0,
        m_wheel_r=300.0,
        m_strut_r=200.0,
        m_axle=400.0,
        m_wishbone_up=30.0,
        m_wishbone_low=50.0,
        m_steer_link=20.0,
        m_steer_cyl=10.0,
        perc_sprung=0.5,
    )
    raw["geometry"].update(w=2.5, w_f=1.5, x_axle_cog=-0.1, g=10.0)
    veh = vehicle_from_dict(raw, source="round", base_dir=Path(base.source).parent)
    eq = oh.equilibrium(veh)
    g, m_sp, w, w_f, x_axle_CoG = 10.0, 5000.0, 2.5, 1.5, 0.1
    # simple: 3.1 (2.5-1.5)/2.5*5000*10 = 20000; 3.2 1.5/2.5*50000 = 30000
    assert eq.simple["Fz_susp_f"] == pytest.approx((w - w_f) / w * m_sp * g) == 20000.0
    assert eq.simple["Fz_susp_r"] == pytest.approx(w_f / w * m_sp * g) == 30000.0
    assert eq.simple["Fz_tire_f"] == pytest.approx(20000.0 / 2 + (200 + 100) * g)  # 3.3: 13000
    assert eq.simple["Fz_tire_r"] == pytest.approx(30000.0 / 2 + (300 + 200) * g)  # 3.4: 20000
    assert eq.simple["Fz_susp_f_corner"] == pytest.approx(10000.0)
    # refined: 3.7 m_lump = 400 + 2*0.5*100 = 500, + rod 10 (A1) = 510; 3.8 m_s = 5510; 3.9 m_us_f = 350
    m_lump, m_s, m_us_f = 510.0, 5510.0, 350.0
    assert eq.lumping["m_lump_study"] == pytest.approx(500.0)
    assert eq.lumping["m_lump"] == pytest.approx(m_lump) and eq.sprung_mass == pytest.approx(m_s)
    assert eq.unsprung_mass_f == pytest.approx(m_us_f)
    fzf = (m_sp * (w - w_f) + m_lump * (w - x_axle_CoG)) * g / w  # 3.10: (5000 + 1224)*10/2.5 = 24896
    fzr = (m_sp * w_f + m_lump * x_axle_CoG) * g / w  # 3.11: (7500 + 51)*10/2.5 = 30204
    assert fzf == pytest.approx(24896.0) and fzr == pytest.approx(30204.0)
    assert eq.refined["Fz_susp_f"] == pytest.approx(fzf)
    assert eq.refined["Fz_susp_r"] == pytest.approx(fzr)
    assert eq.refined["Fz_tire_f"] == pytest.approx(fzf / 2 + m_us_f * g)  # 3.12: 15948
    assert eq.refined["Fz_tire_r_refined"] == pytest.approx(fzr / 2 + 500 * g)  # A3: 20102
    assert eq.refined["Fz_susp_f_corner"] == pytest.approx(fzf / 2)
    assert eq.lumping["w_f_s"] == pytest.approx((m_sp * w_f + m_lump * x_axle_CoG) / m_s)  # A4
    # weight: 2 (15948 + 20102) = 72100 = (5510 + 2*350 + 2*500 - 0 ...) g, every body counted once
    assert 2 * (eq.refined["Fz_tire_f"] + eq.refined["Fz_tire_r_refined"]) == pytest.approx(eq.total_mass * g)


def test_steiner_two_point_masses():
    # two 1 kg particles at x = +-1: combined CoG at 0, Iyy = Izz = 2, Ixx = 0
    m, c, I = combine([(1.0, np.array([1.0, 0, 0]), np.zeros((3, 3))), (1.0, np.array([-1.0, 0, 0]), np.zeros((3, 3)))])
    assert m == 2 and np.allclose(c, 0)
    assert np.allclose(I, np.diag([0.0, 2.0, 2.0]))
    # product of inertia sign: particle at (1, 1, 0) -> I_xy = -m x y
    assert steiner(1.0, np.array([1.0, 1.0, 0.0]))[0, 1] == pytest.approx(-1.0)


def test_static_equivalent_split_by_hand():
    """Wishbone CoGs at the centroid of their three joints: 1/3 of the arm -> 2/3 sprung; the tie
    rod's CoG at its middle -> 1/2; mass-weighted over 30 + 55 + 9 kg."""
    from offhighway.vehicle.equilibrium import static_equivalent_perc_sprung

    s = static_equivalent_perc_sprung(oh.load_vehicle())
    assert s["wishbone_up"] == pytest.approx(2 / 3) and s["wishbone_low"] == pytest.approx(2 / 3)
    assert s["steer_link"] == pytest.approx(0.5)
    assert s["mass_weighted"] == pytest.approx((85 * 2 / 3 + 9 * 0.5) / 94)


def test_default_sprung_inertia_parallel_axis_consistency():
    """Inertia about the chassis origin is the same whether summed directly or via the combined CoG."""
    veh = oh.load_vehicle()
    eq = oh.equilibrium(veh)
    b = veh.bodies
    p = veh.masses["perc_sprung"]
    links = 2 * p * (veh.masses["m_wishbone_up"] + veh.masses["m_wishbone_low"] + veh.masses["m_steer_link"])
    direct = (
        b["sprung"].inertia
        + steiner(b["sprung"].mass, b["sprung"].cog)
        + b["axle"].inertia
        + steiner(b["axle"].mass, b["axle"].cog)
        + b["steer_cyl"].inertia
        + steiner(b["steer_cyl"].mass, b["axle"].cog)
        + steiner(links, b["axle"].cog)
    )
    via_cog = eq.sprung_inertia + steiner(eq.sprung_mass, eq.sprung_cog)
    assert np.allclose(direct, via_cog, rtol=1e-12, atol=1e-9)
    # symmetric vehicle: no Ixy / Iyz products, CoG on the centre plane
    assert eq.sprung_cog[1] == pytest.approx(0.0, abs=1e-12)
    assert eq.total_inertia[0, 1] == pytest.approx(0.0, abs=1e-9)
    assert eq.total_mass == pytest.approx(veh.total_mass)
