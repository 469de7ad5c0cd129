"""The hydro-pneumatic strut against closed forms: the gas spring (isothermal at low, adiabatic at
high frequency, the thermal relaxation's loss-angle peak), the orifice equation and its laminar
limit, energy over a lossless cycle, the levelling after a load step, and bad input."""

import dataclasses
import math

import numpy as np
import pytest

from offhighway.errors import InvalidValueError
from offhighway.suspension.hydropneumatic import (
    N_OUT,
    S,
    HydroStrut,
    OrificeBlock,
    orifice_flow,
    orifice_pressure_drop,
    static_report,
    strut_eval,
)
from offhighway.suspension.strut_rig import load_step_test, sine_test


def _strut(**kw):
    base = dict(
        piston_diameter=0.08,
        rod_diameter=0.05,
        double_acting=True,
        precharge_pressure=2.5e6,
        precharge_temperature=293.15,
        accumulator_volume=1.4e-3,
        static_force=16000.0,
        piston_orifice=OrificeBlock(2.7e-5, 2.0e-5, 4e-5, 2e6, 0.0, 1e7),
        annulus_precharge_pressure=1.0e6,
        annulus_accumulator_volume=1.0e-3,
        annulus_design_pressure=2.0e6,
        annulus_orifice=OrificeBlock(4e-5, 4e-5),
        thermal_time_constant=2.0,
    )
    base.update(kw)
    return HydroStrut(**base)


def _lossless(**kw):
    """No friction, orifices so large that their pressure drop vanishes."""
    big = OrificeBlock(0.5, 0.5)
    return _strut(
        piston_orifice=big,
        annulus_orifice=big,
        coulomb_friction=0.0,
        breakaway_friction=0.0,
        viscous_friction=0.0,
        **kw,
    )


def test_design_state_holds_the_static_load():
    s = _strut()
    d = s.design()
    # force balance and the gas law at the wall temperature (hand calculation)
    assert d["p_gas_p"] * s.piston_area - d["p_gas_a"] * s.annulus_area == pytest.approx(16000.0)
    assert d["p_gas_p"] * d["V_gas_p"] == pytest.approx(2.5e6 * 1.4e-3)
    x_out = np.zeros(N_OUT)
    F = strut_eval(s.packed(), 0.0, 0.0, s.initial_state(), 0.0, np.zeros(3), x_out)
    assert F == pytest.approx(16000.0, rel=1e-12)


@pytest.mark.parametrize("gamma", [1.4, 1.3])
def test_gas_spring_isothermal_low_adiabatic_high_and_the_relaxation_between(gamma):
    """Linearised, the thermal model is a standard linear solid:
    K(w) = K_iso (1 + i gamma w tau) / (1 + i w tau) with K_iso = sum p A^2 / V -- isothermal at
    low frequency, adiabatic (gamma K_iso) at high, the loss angle peaking at w tau = 1/sqrt(gamma)."""
    s = _lossless(gamma=gamma)
    tau = s.thermal_time_constant
    k_iso = s.stiffness(1.0)
    assert s.stiffness(gamma) == pytest.approx(gamma * k_iso)
    freqs = np.array([0.002, 0.02, 1.0 / (2 * math.pi * tau * math.sqrt(gamma)), 0.3, 20.0])
    res = sine_test(s, 1e-4, freqs, cycles=10)
    for r, f in zip(res, freqs):
        w = 2 * math.pi * f
        K = k_iso * (1 + 1j * gamma * w * tau) / (1 + 1j * w * tau)
        assert r.dynamic_stiffness == pytest.approx(abs(K), rel=0.01), f
        assert r.loss_angle == pytest.approx(np.angle(K), abs=0.003), f
    assert res[0].dynamic_stiffness == pytest.approx(k_iso, rel=0.01)
    assert res[-1].dynamic_stiffness == pytest.approx(gamma * k_iso, rel=0.01)
    # the loss angle's peak: (gamma - 1) / (2 sqrt(gamma)) at w tau = 1/sqrt(gamma)
    assert res[2].loss_angle == pytest.approx(math.atan((gamma - 1) / (2 * math.sqrt(gamma))), rel=0.02)


def test_orifice_turbulent_and_laminar_limits():
    s = _strut()
    sp = s.packed()
    i = S["P_AB"]
    rho, cd, a_b, a_r, dpt = 870.0, 0.7, 2.7e-5, 2.0e-5, s.transition_pressure
    # turbulent: the orifice equation Q = Cd A sqrt(2 dp / rho), bump and rebound areas
    for dp, area in ((1.0e6, a_b), (-1.0e6, a_r)):
        q = orifice_flow(sp, i, dp)
        assert q == pytest.approx(math.copysign(cd * area * math.sqrt(2 * abs(dp) / rho), dp), rel=2e-4)
    # laminar limit: linear in dp with the conductance Cd A sqrt(2/rho) / sqrt(dp_t)
    q = orifice_flow(sp, i, 10.0)
    a_mid = a_r + (a_b - a_r) * 0.5 * (1 + math.tanh(10.0 / s.direction_blend_pressure))
    assert q == pytest.approx(cd * a_mid * math.sqrt(2 / rho) * 10.0 / math.sqrt(dpt), rel=1e-6)
    # the bump check valve adds its area above the cracking pressure (fully open 0.5 MPa later)
    q_open = orifice_flow(sp, i, 3.0e6)
    assert q_open == pytest.approx(cd * (a_b + 4e-5) * math.sqrt(2 * 3.0e6 / rho), rel=1e-3)
    # the pressure drop is the flow law's inverse everywhere, both directions, through the valve's ramp
    for dp in (-3e6, -2e5, -50.0, 0.3, 400.0, 2.2e6, 2.4e6, 8e6):
        assert orifice_pressure_drop(sp, i, orifice_flow(sp, i, dp)) == pytest.approx(dp, rel=1e-8)


def _loop_work(r):
    """Work done on the strut over its last cycle [J]: the closed loop's integral of F dx."""
    x = np.append(r.loop_x, r.loop_x[0])
    f = np.append(r.loop_force, r.loop_force[0])
    return float(np.sum(0.5 * (f[1:] + f[:-1]) * np.diff(x)))


def test_lossless_adiabatic_cycle_returns_the_work():
    """No friction, adiabatic gas (tau >> period), orifices so large that the flow stays laminar:
    the work done on the strut over a cycle is only the laminar orifices' dissipation,
    pi c omega A^2 with c = sum A_i^2 sqrt(dp_t) / (C_d A_orifice sqrt(2/rho)) -- under a thousandth of a
    percent (8e-6) of the loop's energy scale -- and with the real orifices it is orders larger."""
    s = _lossless(thermal_time_constant=1e6)
    amp, f = 0.03, 1.5
    r = sine_test(s, amp, [f], cycles=3, steps_per_cycle=2000)[0]
    work = _loop_work(r)
    k = s.discharge_coefficient * 0.5 * math.sqrt(2 / s.oil_density)
    c_lam = (s.piston_area**2 + s.annulus_area**2) * math.sqrt(s.transition_pressure) / k
    expected = math.pi * c_lam * 2 * math.pi * f * amp**2
    assert work == pytest.approx(expected, rel=0.05)
    assert work < 1e-5 * np.ptp(r.loop_force) * np.ptp(r.loop_x)
    r_d = sine_test(_strut(thermal_time_constant=1e6), amp, [f], cycles=3, steps_per_cycle=2000)[0]
    assert _loop_work(r_d) > 1e3 * work


def test_levelling_restores_the_height_after_a_load_step():
    s = _strut(levelling_delay=0.5)
    res = load_step_test(s, steps=((1.0, 0.3), (60.0, -0.3)), duration=120.0)
    first, second = res.recovery_times
    assert first is not None and second is not None  # back inside the dead band ...
    end_1 = res.t < 60.0
    assert abs(res.compression[end_1][-1]) < s.levelling_dead_band  # ... and staying there
    assert abs(res.compression[-1]) < s.levelling_dead_band
    # no limit cycle: the valve switches a handful of times, then rests
    switches = np.count_nonzero(np.diff(res.mode) != 0)
    assert switches <= 8
    assert np.all(res.levelling_flow[-5000:] == 0.0)
    # the fill rate bounds the recovery: the oil the load step displaced over the pump flow
    assert first > 0.5


def test_static_report_keys_and_wheel_rate():
    s = _strut()
    rep = static_report(s, motion_ratio=0.627, motion_ratio_slope=0.15)
    k_oil = s.bulk_modulus * s.piston_area**2 / s.cylinder_oil_volume
    k_ad = s.stiffness(s.gamma)
    # the gas spring as the models run it; the oil column only in the series value
    assert rep["stiffness_adiabatic_n_per_m"] == pytest.approx(k_ad)
    assert rep["stiffness_adiabatic_with_oil_n_per_m"] == pytest.approx(k_ad * k_oil / (k_ad + k_oil))
    # at the wheel: motion ratio squared plus the force times the motion ratio's travel slope
    assert rep["wheel_rate_adiabatic_n_per_m"] == pytest.approx(k_ad * 0.627**2 + 16000.0 * 0.15)
    assert rep["static_force_n"] == 16000.0 and rep["gas_temperature_k"] == pytest.approx(293.15)
    assert rep["oil_added_m3"] == 0.0 and rep["design_force_n"] == 16000.0


@pytest.mark.parametrize(
    "change, field",
    [
        (dict(precharge_pressure=-1e5), "precharge_pressure"),
        (dict(accumulator_volume=0.0), "accumulator_volume"),
        (dict(precharge_pressure=6e6), "precharge_pressure"),  # above the static pressure
        (dict(rod_diameter=0.09), "rod_diameter"),  # rod larger than the piston
        (dict(accumulator_volume=4e-4, precharge_pressure=2.0e6), "accumulator_volume"),  # gas exhausted
        (dict(annulus_precharge_pressure=3e6), "annulus_precharge_pressure"),
        (dict(piston_orifice=OrificeBlock(-1e-5, 2e-5)), "piston_orifice.bump_area"),
        (dict(gamma=2.5), "gamma"),
        (dict(levelling_hysteresis_band=0.02), "levelling_hysteresis_band"),
    ],
)
def test_bad_input_is_a_typed_error_naming_the_field(change, field):
    with pytest.raises(InvalidValueError) as info:
        _strut(**change)
    assert f"front_suspension.strut.{field}" in str(info.value)


def test_precharge_above_static_pressure_says_so_with_the_numbers():
    with pytest.raises(InvalidValueError, match=r"static piston-side pressure 44\.\d\d bar.*bottom"):
        _strut(precharge_pressure=6e6)


def test_sine_test_rejects_a_stroke_beyond_the_strut():
    with pytest.raises(InvalidValueError, match="stroke-amplitude"):
        sine_test(_strut(), 0.2, [1.0])
    with pytest.raises(InvalidValueError, match="frequencies"):
        sine_test(_strut(), 0.01, [0.0])
    assert dataclasses.replace  # the parameters are a frozen dataclass (varied by replace)


def test_every_strut_parameter_is_documented():
    from offhighway.suspension.hydropneumatic import PARAMETER_DOCS

    names = {f.name for f in dataclasses.fields(HydroStrut)} - {
        "source",
        "field_prefix",
        "static_force",
        "check_design_load",
    }
    assert names == set(PARAMETER_DOCS)
