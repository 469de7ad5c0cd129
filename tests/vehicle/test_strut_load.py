"""The hydro-pneumatic strut levelled under the vehicle's own static load: the static pressure of
a ballasted tractor against the lever rule, the wheel rate and the front corner's ride frequency
(tyre in series) against hand calculations, the precharge check on the real static pressure, and
the strut table's unit strings."""

import copy
import math
import re

import numpy as np
import pytest

import offhighway as oh
from offhighway.errors import InvalidValueError, UnitError
from offhighway.kinematics.bench import HardpointSolver
from offhighway.cli.strut import design_report
from offhighway.vehicle.loader import default_vehicle_path, vehicle_from_dict

from .helpers import DATA

#: 800 kg of front weights 1.2 m ahead of the front axle, 0.8 m up (chassis frame)
BALLAST = {"name": "front weights", "mass": 800.0, "position": [1.2, 0.0, 0.8]}


@pytest.fixture(scope="module")
def hydro():
    return oh.load_vehicle("hydro")


def _load(data):
    return vehicle_from_dict(data, source="hydro-variant.toml", base_dir=default_vehicle_path().parent)


def _motion_ratio_fd(veh, h=1e-4):
    """Strut compression per wheel travel at design and its travel slope, by central differences
    of the hardpoint solver's damper length (not the bench's own rate)."""
    p = HardpointSolver().poses(veh, "left", np.array([-2 * h, -h, 0.0, h, 2 * h]), np.zeros(5))
    L = np.asarray(p.damper_length, dtype=float)
    mr = -(L[3] - L[1]) / (2 * h)
    mr_slope = -(L[4] - 2 * L[2] + L[0]) / (2 * h) ** 2
    return mr, mr_slope


def _front_corner_load(raw, added):
    """One front corner's suspension load [N] by the lever rule about the rear axle, from the
    file's numbers: the bare sprung mass at w_f behind the front axle, the added masses at their
    x (ahead +), and the axle housing, steering-cylinder rod and the links' sprung share at the
    axle CoG (the study's lumping, eqs 3.7-3.10)."""
    m, g = raw["masses"], raw["geometry"]
    w, grav = g["w"], g.get("g", 9.81)
    lump = (
        m["m_axle"]
        + m["m_steer_cyl"]
        + 2 * m["perc_sprung"] * (m["m_wishbone_up"] + m["m_wishbone_low"] + m["m_steer_link"])
    )
    moment = m["m_sp"] * (w - g["w_f"]) + lump * (w + g["x_axle_cog"])
    moment += sum(a["mass"] * (w + a["position"][0]) for a in added)
    return moment * grav / w / 2


def test_levelled_static_pressure_of_a_ballasted_tractor_is_the_lever_rule_load_over_the_piston(hydro):
    veh = hydro.with_masses([BALLAST])
    raw = hydro.raw
    mr, _ = _motion_ratio_fd(veh)
    force = _front_corner_load(raw, [BALLAST]) / mr
    st = raw["front_suspension"]["strut"]
    a_p = math.pi * st["piston_diameter"] ** 2 / 4
    a_a = math.pi * (st["piston_diameter"] ** 2 - st["rod_diameter"] ** 2) / 4
    p_s = (force + st["annulus_design_pressure"] * a_a) / a_p
    rep = design_report(veh)
    assert rep["static_force_n"] == pytest.approx(force, rel=1e-6)
    assert rep["piston_pressure_pa"] == pytest.approx(p_s, rel=1e-6)
    # 62 bar, not the stand-in spring's 44 bar, which stays the design-state reference
    assert rep["piston_pressure_pa"] > 1.35 * design_report(hydro)["piston_pressure_pa"]
    assert rep["design_force_n"] == pytest.approx(16000.0)
    # the gas law: the oil the levelling adds is the design gas volume less the levelled one
    gas = st["precharge_pressure"] * st["accumulator_volume"] * st["wall_temperature"] / st["precharge_temperature"]
    assert rep["piston_gas_volume_m3"] == pytest.approx(gas / p_s, rel=1e-6)
    assert rep["oil_added_m3"] == pytest.approx(gas / (16000.0 + 2e6 * a_a) * a_p - gas / p_s, rel=1e-6)


def test_wheel_rate_and_ride_frequency_with_the_tyre_in_series_by_hand(hydro):
    for veh in (hydro, hydro.with_masses([BALLAST])):
        rep = design_report(veh)
        mr, mr_slope = _motion_ratio_fd(veh)
        force = rep["static_force_n"]
        # wheel rate: the adiabatic gas spring through the motion ratio squared plus the force
        # times the motion ratio's travel slope (the bench's table, to its interpolation error)
        k_w = rep["stiffness_adiabatic_n_per_m"] * mr**2 + force * mr_slope
        assert rep["wheel_rate_adiabatic_n_per_m"] == pytest.approx(k_w, rel=2e-4)
        assert rep["geometric_wheel_rate_n_per_m"] == pytest.approx(force * mr_slope, rel=2e-3)
        # the front tyre file's vertical stiffness, in series; the sprung corner mass from the load
        tir = (DATA / "tires" / "front_540_65R28.tir").read_text()
        k_t = float(re.search(r"^VERTICAL_STIFFNESS\s*=\s*([0-9.eE+]+)", tir, re.M).group(1))
        assert rep["tire_rate_n_per_m"] == pytest.approx(k_t, rel=1e-6)
        mass = _front_corner_load(veh.raw, list(veh.raw.get("added_masses", []))) / 9.81
        k = k_w * k_t / (k_w + k_t)
        assert rep["ride_rate_n_per_m"] == pytest.approx(k, rel=2e-4)
        assert rep["ride_frequency_hz"] == pytest.approx(math.sqrt(k / mass) / (2 * math.pi), rel=2e-4)
    # the bundled tractor: 100.0 kN/m at the wheel, a 1.40 Hz corner, below the 1.5 Hz it was meant for
    rep = design_report(hydro)
    assert rep["wheel_rate_adiabatic_n_per_m"] == pytest.approx(100.0e3, abs=100.0)
    assert rep["ride_frequency_hz"] < 1.5


def test_hydro_tractor_notes_state_what_strut_show_computes(hydro):
    text = (DATA / "hydro_tractor.md").read_text()
    rep = design_report(hydro)
    assert f"**{rep['wheel_rate_adiabatic_n_per_m'] / 1e3:.1f} kN/m**" in text
    assert f"**{rep['ride_frequency_hz']:.2f} Hz**" in text
    assert f"{rep['geometric_wheel_rate_n_per_m'] / 1e3:.2f} kN/m" in text
    assert f"{rep['stiffness_adiabatic_n_per_m'] / 1e3:.0f} kN/m" in text
    ballast = design_report(hydro.with_masses([BALLAST]))
    assert f"{ballast['piston_pressure_pa'] / 1e5:.1f} bar" in text


def _with(hydro, precharge, added=()):
    data = copy.deepcopy(dict(hydro.raw))
    data["front_suspension"]["strut"]["precharge_pressure"] = precharge
    if added:
        data["added_masses"] = [copy.deepcopy(a) for a in added]
    return data


def test_precharge_check_is_on_the_vehicles_own_static_pressure(hydro):
    # 50 bar: above the stand-in's 44 bar, below the ballasted tractor's 62 bar
    with pytest.raises(InvalidValueError, match=r"front_suspension\.strut\.precharge_pressure.*44\.03 bar.*bottom"):
        _load(_with(hydro, 5.0e6))
    ballasted = _load(_with(hydro, 5.0e6, [BALLAST]))
    assert ballasted.front_suspension.strut.precharge_pressure == 5.0e6
    # 40 bar: below the stand-in's 44 bar, above the static pressure once a rear ballast unloads
    # the front axle (1500 kg 1.0 m behind the rear axle): the hand-calculated pressure is named
    rear = {"name": "rear weights", "mass": 1500.0, "position": [-3.7, 0.0, 1.0]}
    _load(_with(hydro, 4.0e6))
    st = hydro.raw["front_suspension"]["strut"]
    a_p = math.pi * st["piston_diameter"] ** 2 / 4
    a_a = math.pi * (st["piston_diameter"] ** 2 - st["rod_diameter"] ** 2) / 4
    p_s = (_front_corner_load(hydro.raw, [rear]) / _motion_ratio_fd(hydro)[0] + 2e6 * a_a) / a_p
    assert p_s < 4.0e6
    with pytest.raises(InvalidValueError) as info:
        _load(_with(hydro, 4.0e6, [rear]))
    msg = str(info.value)
    assert "front_suspension.strut.precharge_pressure" in msg and f"{p_s / 1e5:.2f} bar" in msg
    assert "\n" not in msg


def test_strut_table_takes_unit_strings(hydro):
    data = copy.deepcopy(dict(hydro.raw))
    st = data["front_suspension"]["strut"]
    st.update(
        precharge_pressure="25 bar",
        accumulator_volume="1.4 l",
        piston_diameter="80 mm",
        annulus_accumulator_volume="1000 cm^3",
        precharge_temperature="293.15 K",
        pump_flow="0.9 l/min",
        viscous_friction="0.5 N*s/mm",
    )
    st["piston_orifice"] = dict(st["piston_orifice"], bump_area="45 mm^2")
    strut = _load(data).front_suspension.strut
    ref = hydro.front_suspension.strut
    for name, value in (
        ("precharge_pressure", 2.5e6),
        ("accumulator_volume", 1.4e-3),
        ("piston_diameter", 0.08),
        ("annulus_accumulator_volume", 1.0e-3),
        ("precharge_temperature", 293.15),
        ("pump_flow", 0.9e-3 / 60),
        ("viscous_friction", 500.0),
    ):
        assert getattr(strut, name) == pytest.approx(value, rel=1e-12), name
    assert strut.piston_orifice.bump_area == pytest.approx(4.5e-5, rel=1e-12)
    assert strut.piston_orifice.rebound_area == ref.piston_orifice.rebound_area


@pytest.mark.parametrize(
    "key, value",
    [
        ("precharge_pressure", "30 kg"),
        ("accumulator_volume", "1.4 m"),
        ("precharge_temperature", "20 degC"),
        ("piston_orifice.bump_area", "45 mm"),
    ],
)
def test_a_unit_that_does_not_fit_the_field_is_a_one_line_unit_error(hydro, key, value):
    data = copy.deepcopy(dict(hydro.raw))
    node = data["front_suspension"]["strut"]
    *path, last = key.split(".")
    for k in path:
        node = node[k]
    node[last] = value
    with pytest.raises(UnitError) as info:
        _load(data)
    msg = str(info.value)
    assert f"front_suspension.strut.{key}" in msg and repr(value) in msg and "\n" not in msg


@pytest.mark.slow
def test_real_time_model_levels_to_the_same_static_pressure(hydro):
    """An independent check of the static load: the real-time model's own static solve (full pose,
    K&C tables, tyres) levels the strut within 0.2 % of the equilibrium's corner load over the
    motion ratio."""
    from offhighway.realtime.outputs import COLUMN
    from offhighway.realtime.run import RealtimeRun

    veh = hydro.with_masses([BALLAST])
    row = RealtimeRun(veh, oh.maneuvers.standard("bump")).outputs_row()
    rep = design_report(veh)
    assert row[COLUMN["strut_fl.pressure"]] == pytest.approx(rep["piston_pressure_pa"], rel=2e-3)
    assert row[COLUMN["strut_fl.oil_volume"]] == pytest.approx(rep["oil_added_m3"], rel=5e-3)
