"""The strut levelled under a static load: its rate against a finite difference of the compiled
strut law (isothermal and along an adiabat) and against the closed form in the precharge, the
load check at that load, the corner rate and ride frequency formulas, and the volume units."""

import math

import numpy as np
import pytest

from offhighway.errors import GeometryError, InvalidValueError
from offhighway.suspension.hydropneumatic import (
    N_OUT,
    HydroStrut,
    OrificeBlock,
    corner_rate,
    ride_frequency,
    static_report,
    strut_eval,
)
from offhighway.units import VOLUME, FLOW, parse_unit, quantity_si

LOAD = 25000.0  # N, a ballasted tractor's strut load above the design state's 16 kN


def _strut(**kw):
    base = dict(
        piston_diameter=0.08,
        rod_diameter=0.05,
        double_acting=True,
        precharge_pressure=2.5e6,
        precharge_temperature=293.15,
        accumulator_volume=1.4e-3,
        static_force=16000.0,
        piston_orifice=OrificeBlock(2.7e-5, 2.0e-5),
        annulus_precharge_pressure=1.0e6,
        annulus_accumulator_volume=1.0e-3,
        annulus_design_pressure=2.0e6,
        annulus_orifice=OrificeBlock(4e-5, 4e-5),
        wall_temperature=313.15,
    )
    base.update(kw)
    return HydroStrut(**base)


def _force(s, x, temps, oil):
    return strut_eval(s.packed(), x, 0.0, np.array([temps[0], temps[1], oil]), 0.0, np.zeros(3), np.zeros(N_OUT))


@pytest.mark.parametrize("double_acting", [True, False])
def test_rate_at_a_levelled_load_is_the_finite_difference_of_the_strut_law(double_acting):
    s = _strut() if double_acting else _strut(double_acting=False, rod_diameter=0.0, annulus_orifice=None)
    lv = s.levelled(LOAD)
    tw, oil = s.wall_temperature, lv["oil"]
    # at rest, levelled: the strut law gives the load back
    assert _force(s, 0.0, (tw, tw), oil) == pytest.approx(LOAD, rel=1e-12)
    h = 1e-6
    # isothermal: the gas temperatures held at the wall's
    k_iso = (_force(s, h, (tw, tw), oil) - _force(s, -h, (tw, tw), oil)) / (2 * h)
    assert s.stiffness(1.0, LOAD) == pytest.approx(k_iso, rel=1e-6)

    # adiabatic: each gas temperature along its adiabat, T V^(gamma - 1) constant
    def adiabat(x):
        vp = lv["V_gas_p"] - s.piston_area * x
        va = lv["V_gas_a"] + s.annulus_area * x
        return (tw * (lv["V_gas_p"] / vp) ** (s.gamma - 1), tw * (lv["V_gas_a"] / va) ** (s.gamma - 1))

    k_ad = (_force(s, h, adiabat(h), oil) - _force(s, -h, adiabat(-h), oil)) / (2 * h)
    assert s.stiffness(s.gamma, LOAD) == pytest.approx(k_ad, rel=1e-6)


def test_rate_closed_form_a_higher_precharge_is_a_softer_strut_at_the_same_load():
    rates = []
    for p0 in (1.5e6, 2.5e6, 3.5e6):
        s = _strut(precharge_pressure=p0)
        a_p, a_a = math.pi * 0.08**2 / 4, math.pi * (0.08**2 - 0.05**2) / 4
        p_s = (LOAD + 2.0e6 * a_a) / a_p
        # k = n A^2 p_s^2 T_0 / (p_0 V_0 T_w) on the piston side; the annulus at its own design state
        v_a = 1.0e6 * 1.0e-3 * 313.15 / 293.15 / 2.0e6
        for n in (1.0, 1.4):
            hand = n * a_p**2 * p_s**2 * 293.15 / (p0 * 1.4e-3 * 313.15) + n * 2.0e6 * a_a**2 / v_a
            assert s.stiffness(n, LOAD) == pytest.approx(hand, rel=1e-12)
        assert s.levelled(LOAD)["p_gas_p"] == pytest.approx(p_s, rel=1e-12)
        rates.append(s.stiffness(1.4, LOAD))
    assert rates[0] > rates[1] > rates[2]


def test_check_load_is_on_the_levelled_pressure():
    s = _strut(precharge_pressure=5.0e6, check_design_load=False)  # 44 bar design, 5 MPa precharge
    s.check_load(LOAD)  # 62 bar: holds
    with pytest.raises(InvalidValueError, match=r"precharge_pressure.*44\.\d\d bar.*bottom"):
        s.check_load(16000.0)
    with pytest.raises(InvalidValueError, match="precharge_pressure"):
        _strut(precharge_pressure=5.0e6)  # a strut alone: at its static_force
    # the gas the bump stroke leaves, levelled: a small accumulator at a heavy load exhausts it
    small = _strut(accumulator_volume=7e-4, precharge_pressure=2.0e6, check_design_load=False)
    with pytest.raises(InvalidValueError, match="accumulator_volume"):
        small.check_load(40000.0)
    with pytest.raises(GeometryError):  # the run-time rule is the same
        small.levelled_oil(40000.0)


def test_static_report_at_a_load():
    s = _strut()
    rep = static_report(s, 0.6, force=LOAD, motion_ratio_slope=0.2)
    assert rep["static_force_n"] == LOAD and rep["design_force_n"] == 16000.0
    assert rep["oil_added_m3"] == pytest.approx(s.levelled_oil(LOAD), rel=1e-12)
    assert rep["wheel_rate_adiabatic_n_per_m"] == pytest.approx(s.stiffness(1.4, LOAD) * 0.36 + LOAD * 0.2)
    assert rep["geometric_wheel_rate_n_per_m"] == pytest.approx(LOAD * 0.2)


def test_corner_rate_is_the_derivative_of_the_travel_force():
    """k_w = d(F MR)/ds with F = F0 + k x(s) and x the strut compression: a strut on a linkage whose
    compression is x(s) = a s + b s^2 / 2 (MR = a + b s)."""
    f0, k, a, b = 20000.0, 2.5e5, 0.63, 0.15

    def travel_force(s_):
        x = a * s_ + 0.5 * b * s_**2
        return (f0 + k * x) * (a + b * s_)

    h = 1e-5
    fd = (travel_force(h) - travel_force(-h)) / (2 * h)
    assert corner_rate(k, f0, a, b) == pytest.approx(fd, rel=1e-8)


def test_ride_frequency_of_two_springs_in_series():
    k, f = ride_frequency(1.0e5, 4.0e5, 1000.0)
    assert k == pytest.approx(8.0e4)  # 1 / (1/1e5 + 1/4e5)
    assert f == pytest.approx(math.sqrt(80.0) / (2 * math.pi))


def test_volume_and_flow_units():
    assert parse_unit("l") == (pytest.approx(1e-3), VOLUME)
    assert parse_unit("L").factor == parse_unit("litre").factor == pytest.approx(1e-3)
    for u in ("ml", "mL", "cm^3"):
        assert parse_unit(u) == (pytest.approx(1e-6), VOLUME)
    assert quantity_si("0.9 l/min", FLOW) == pytest.approx(1.5e-5)
    assert quantity_si("1.4 l", VOLUME) == pytest.approx(1.4e-3)
    assert quantity_si("0.002", VOLUME) == 0.002  # bare: SI
    with pytest.raises(ValueError, match=r"unit 'kg' has dimension kg; this field needs m\^3"):
        quantity_si("2 kg", VOLUME, "m^3")
    with pytest.raises(ValueError, match="unknown unit symbol 'gallon'"):
        quantity_si("2 gallon", VOLUME)
