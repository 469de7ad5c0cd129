"""The hydro-pneumatic strut's component laws, each against a hand value or a closed form: the
levelling controller's dead band, hysteresis band and delay on a hand-built sequence of ride-height
errors; the rebound check valve's direction (orifice equation, the strut's force asymmetry); the
seal friction's sign and its work over a sine stroke (4 F_c X + pi c omega X^2); the elastic end
stops beyond both strokes on top of the isothermal gas law."""

import copy
import dataclasses
import math

import numpy as np
import pytest

import offhighway as oh
from offhighway.suspension.hydropneumatic import (
    LEVEL_DRAIN,
    LEVEL_FILL,
    LEVEL_OFF,
    N_OUT,
    OrificeBlock,
    S,
    friction_force,
    levelling_params,
    levelling_step,
    orifice_flow,
    orifice_flow_slope,
    orifice_pressure_drop,
    strut_eval,
    strut_from_dict,
)
from offhighway.suspension.strut_rig import sine_test

HYDRO = oh.load_vehicle("hydro")
STRUT = HYDRO.front_suspension.strut
TABLE = copy.deepcopy(dict(HYDRO.raw["front_suspension"]["strut"]))


def _force(strut, x, v, state=None, q=0.0):
    """Push-apart force [N] and the kernel's outputs of ``strut`` at compression ``x``, rate ``v``."""
    out = np.zeros(N_OUT)
    st = strut.initial_state() if state is None else np.asarray(state, dtype=float)
    F = strut_eval(strut.packed(), float(x), float(v), st, q, np.zeros(3), out)
    return F, out


def _drop(k, dpt, q):
    """Pressure drop [Pa] of a fixed orifice of conductance k = C_d A sqrt(2/rho) passing q: the
    root of (q/k)^4 (dp^2 + dp_t^2) = dp^4 (the documented laminar-turbulent law solved for dp)."""
    r4 = (q / k) ** 4
    return math.copysign(math.sqrt(0.5 * (r4 + math.sqrt(r4 * r4 + 4.0 * r4 * dpt * dpt))), q)


# ---------------------------------------------------------------------------------- levelling
def test_the_vehicle_file_documents_the_levelling_bands_used_below():
    # docs/vehicle-file.md and hydro_tractor.toml: 10 mm dead band, 4 mm hysteresis band, 1 s delay
    assert STRUT.levelling_dead_band == 0.010
    assert STRUT.levelling_hysteresis_band == 0.004
    assert STRUT.levelling_delay == 1.0


def test_levelling_opens_outside_the_dead_band_after_the_delay_and_closes_inside_the_hysteresis_band():
    """A hand-built error sequence sampled every 0.125 s (exact in binary: eight samples are the
    1 s delay).  The valve opens only after the error has stayed beyond the 10 mm dead band for
    the whole delay (an error between the 4 mm and 10 mm bands never opens it), a return inside
    the dead band restarts the count, and an open valve stays open down to the 4 mm band."""
    strut = dataclasses.replace(STRUT, pump_flow=2.0e-5, drain_flow=1.0e-5)  # distinct, to tell them apart
    lv = levelling_params(strut)
    band, stop = strut.levelling_dead_band, strut.levelling_hysteresis_band
    dt = 0.125
    n_delay = round(strut.levelling_delay / dt)  # 8 samples
    mem = np.zeros(2)
    seq = []  # (error [m], expected mode after the sample)
    seq += [(0.7 * band, LEVEL_OFF)] * (3 * n_delay)  # between the bands: never opens
    seq += [(1.2 * band, LEVEL_OFF)] * (n_delay - 1)  # beyond the dead band, delay not yet over
    seq += [(0.9 * band, LEVEL_OFF)]  # back inside: the count restarts
    seq += [(1.2 * band, LEVEL_OFF)] * (n_delay - 1)
    seq += [(1.2 * band, LEVEL_FILL)]  # the delay's last sample: fill
    seq += [(0.9 * band, LEVEL_FILL), (0.5 * band, LEVEL_FILL), (1.1 * stop, LEVEL_FILL)]  # above 4 mm: filling
    seq += [(0.9 * stop, LEVEL_OFF)]  # inside the hysteresis band: closed
    seq += [(0.9 * band, LEVEL_OFF)] * (2 * n_delay)  # closed again, needs the dead band to reopen
    seq += [(-1.2 * band, LEVEL_OFF)] * (n_delay - 1) + [(-1.2 * band, LEVEL_DRAIN)]  # too high: drain
    seq += [(-0.5 * band, LEVEL_DRAIN), (-1.1 * stop, LEVEL_DRAIN)]
    seq += [(1.5 * stop, LEVEL_OFF)]  # the error changed sign: closed
    seq += [(1.2 * band, LEVEL_OFF)] * (n_delay - 1) + [(1.2 * band, LEVEL_FILL)]
    seq += [(-1.5 * stop, LEVEL_OFF)]  # overshoot while filling: closed
    flows = {LEVEL_OFF: 0.0, LEVEL_FILL: strut.pump_flow, LEVEL_DRAIN: -strut.drain_flow}
    for k, (error, mode) in enumerate(seq):
        q = levelling_step(lv, mem, error, dt)
        assert mem[0] == mode, (k, error)
        assert q == flows[mode], (k, error)


def test_levelling_switched_off_never_opens():
    lv = levelling_params(dataclasses.replace(STRUT, levelling=False))
    mem = np.zeros(2)
    assert all(levelling_step(lv, mem, 0.05, 0.5) == 0.0 for _ in range(20))


# ------------------------------------------------------------------------ rebound check valve
def _valve_strut(**orifice):
    """The bundled strut read from its vehicle-file table with a rebound check valve added to the
    piston orifice block (no strut in the bundled data has one) and no seal friction."""
    table = copy.deepcopy(TABLE)
    table["piston_orifice"].update(orifice)
    table.update(coulomb_friction=0.0, breakaway_friction=0.0, viscous_friction=0.0)
    return strut_from_dict(table, STRUT.static_force, source="valve.toml")


A_V, P_CR = 2.0e-5, 5.0e5  # rebound valve area [m^2], cracking pressure [Pa]


def test_rebound_check_valve_opens_on_rebound_flow_only():
    """The documented sign: dp = chamber - accumulator, positive flow chamber -> accumulator
    (bump).  The rebound valve adds its area when -dp exceeds its cracking pressure (fully open
    one opening width later): the orifice equation Q = C_d A sqrt(2 |dp| / rho) with A the
    rebound area plus the valve's; bump flow never sees it."""
    s = _valve_strut(rebound_valve_area=A_V, rebound_cracking_pressure=P_CR)
    sp, i = s.packed(), S["P_AB"]
    ob = s.piston_orifice
    rho, cd, w = s.oil_density, s.discharge_coefficient, s.valve_opening_width

    def turbulent(area, dp):
        return math.copysign(cd * area * math.sqrt(2 * abs(dp) / rho), dp)

    dp_open = P_CR + w + 0.8e6  # beyond the fully open point
    assert orifice_flow(sp, i, -dp_open) == pytest.approx(turbulent(ob.rebound_area + A_V, -dp_open), rel=1e-4)
    # the same pressure the other way: the bump area alone (its own valve cracks at 20 bar)
    assert dp_open < ob.bump_cracking_pressure
    assert orifice_flow(sp, i, dp_open) == pytest.approx(turbulent(ob.bump_area, dp_open), rel=1e-4)
    # below the cracking pressure the valve is shut; half-way up its opening ramp, half open
    assert orifice_flow(sp, i, -0.8 * P_CR) == pytest.approx(turbulent(ob.rebound_area, -0.8 * P_CR), rel=1e-3)
    assert orifice_flow(sp, i, -(P_CR + 0.5 * w)) == pytest.approx(
        turbulent(ob.rebound_area + 0.5 * A_V, -(P_CR + 0.5 * w)), rel=1e-3
    )
    # the analytic slope is the flow law's derivative through the valve's ramp (central difference)
    for dp in (-(P_CR + 0.2 * w), -(P_CR + 0.7 * w), -3e6, 2.5e6):
        h = 1.0
        fd = (orifice_flow(sp, i, dp + h) - orifice_flow(sp, i, dp - h)) / (2 * h)
        assert orifice_flow_slope(sp, i, dp)[1] == pytest.approx(fd, rel=1e-6), dp
    # and the pressure drop inverts the law through the rebound valve
    for dp in (-(P_CR + 0.3 * w), -2.0e6, -6.0e6):
        assert orifice_pressure_drop(sp, i, orifice_flow(sp, i, dp)) == pytest.approx(dp, rel=1e-8)


def test_rebound_check_valve_softens_only_the_rebound_force():
    """At the design position (gases at their design pressures, no friction) the force at rate v
    is F = (p_p + dp_p) A_p - (p_a + dp_a) A_a with Q_p = A_p v, Q_a = -A_a v through each block:
    extending fast (v < 0) the piston block passes rebound flow, so its valve (fully open here)
    adds its area and the force falls less below the static force; compressing, nothing changes."""
    plain = _valve_strut()
    valve = _valve_strut(rebound_valve_area=A_V, rebound_cracking_pressure=P_CR)
    k = valve.discharge_coefficient * math.sqrt(2 / valve.oil_density)
    dpt = valve.transition_pressure
    A_p, A_a = valve.piston_area, valve.annulus_area
    d = valve.design()
    v = -0.4  # m/s, extension
    dp_p = _drop(k * (valve.piston_orifice.rebound_area + A_V), dpt, A_p * v)
    assert -dp_p > P_CR + valve.valve_opening_width  # the valve is fully open: the closed form holds
    dp_a = _drop(k * valve.annulus_orifice.bump_area, dpt, -A_a * v)
    F_valve, out = _force(valve, 0.0, v)
    assert out[0] == pytest.approx(d["p_gas_p"] + dp_p, rel=1e-6)
    assert F_valve == pytest.approx((d["p_gas_p"] + dp_p) * A_p - (d["p_gas_a"] + dp_a) * A_a, rel=1e-6)
    F_plain, _ = _force(plain, 0.0, v)
    dp_plain = _drop(k * plain.piston_orifice.rebound_area, dpt, A_p * v)
    assert F_plain == pytest.approx((d["p_gas_p"] + dp_plain) * A_p - (d["p_gas_a"] + dp_a) * A_a, rel=1e-6)
    # the direction: on rebound the valve strut pulls less below the static force ...
    static = valve.static_force
    assert F_plain < F_valve < static
    assert F_valve - F_plain == pytest.approx((dp_p - dp_plain) * A_p, rel=1e-6)
    # ... and on bump both struts push the same
    assert _force(valve, 0.0, 0.4)[0] == _force(plain, 0.0, 0.4)[0]


# ---------------------------------------------------------------------------- seal friction
def test_seal_friction_opposes_the_motion():
    """The friction the strut pushes with has the sign of the compression rate (it resists the
    motion, so it adds to the push-apart force in bump); far above the Stribeck and smoothing
    velocities it is F_c + c_v v, just above rest (v_eps << v << v_s) the breakaway F_s."""
    s = dataclasses.replace(STRUT, friction_smoothing_velocity=1e-4)
    sp = s.packed()
    assert friction_force(sp, 0.0) == 0.0
    for v in (1e-3, 0.02, 0.3, 1.5):
        f = friction_force(sp, v)
        assert f > 0.0 and friction_force(sp, -v) == -f, v
    assert friction_force(sp, 1.0) == pytest.approx(s.coulomb_friction + s.viscous_friction * 1.0, rel=1e-12)
    assert friction_force(sp, 1e-3) == pytest.approx(s.breakaway_friction, rel=0.02)
    # in the strut: the difference the friction makes at a compression rate has the friction's sign
    lossy = dataclasses.replace(s, coulomb_friction=300.0, breakaway_friction=300.0)
    for v in (0.05, -0.05):
        F1, out1 = _force(lossy, 0.0, v)
        F0, _ = _force(
            dataclasses.replace(lossy, coulomb_friction=0.0, breakaway_friction=0.0, viscous_friction=0.0), 0.0, v
        )
        assert F1 - F0 == pytest.approx(math.copysign(300.0, v) + s.viscous_friction * v, rel=1e-9)
        assert out1[6] == pytest.approx(F1 - F0, rel=1e-9)


def _loop_work(r):
    """Work done on the strut over the rig's last cycle [J]: the closed loop's integral of F dx."""
    x = np.append(r.loop_x, r.loop_x[0])
    f = np.append(r.loop_force, r.loop_force[0])
    return float(np.sum(0.5 * (f[1:] + f[:-1]) * np.diff(x)))


def test_seal_friction_cycle_work_is_4_fc_x_plus_pi_c_omega_x2():
    """On the rig, a sine stroke of amplitude X at omega through a strut whose only losses are
    the seal friction (adiabatic gas: tau >> period; orifices so large that their laminar
    dissipation pi c_lam omega X^2 is a rounding error, kept in the sum): Coulomb friction does
    4 F_c X per cycle, viscous friction pi c_v omega X^2 (closed forms; the tanh smoothing at
    1 mm/s against a 0.28 m/s peak rate changes it by under 1e-5)."""
    fc, cv = 200.0, 600.0
    big = OrificeBlock(0.5, 0.5)
    s = dataclasses.replace(
        STRUT,
        piston_orifice=big,
        annulus_orifice=big,
        thermal_time_constant=1e6,
        coulomb_friction=fc,
        breakaway_friction=fc,
        viscous_friction=cv,
        friction_smoothing_velocity=1e-3,
    )
    amp, f = 0.03, 1.5
    w = 2 * math.pi * f
    r = sine_test(s, amp, [f], cycles=3, steps_per_cycle=1500)[0]
    k = s.discharge_coefficient * 0.5 * math.sqrt(2 / s.oil_density)
    c_lam = (s.piston_area**2 + s.annulus_area**2) * math.sqrt(s.transition_pressure) / k
    coulomb, viscous = 4 * fc * amp, math.pi * (cv + c_lam) * w * amp**2
    assert coulomb > 0.2 * viscous and viscous > 0.2 * coulomb  # both laws weigh in
    assert _loop_work(r) == pytest.approx(coulomb + viscous, rel=2e-3)


def test_seal_friction_work_of_the_smooth_law_over_a_sine_stroke():
    """The kernel's law alone, integrated over one cycle of x = X sin(w t): the work of
    F(v) = (F_c + (F_s - F_c) exp(-(v/v_s)^2)) tanh(v/v_eps) + c_v v is 4 F_c X + pi c_v w X^2
    plus the Stribeck peak's 2 (F_s - F_c) v_s^2 / (X w^2) (near each reversal v = X w^2 t, and
    the integral of exp(-(v/v_s)^2) |v| dt there is v_s^2 / (X w^2)); v_eps << v_s."""
    s = dataclasses.replace(STRUT, friction_smoothing_velocity=1e-5, stribeck_velocity=0.02)
    sp = s.packed()
    amp, f = 0.03, 1.0
    w = 2 * math.pi * f
    t = np.linspace(0.0, 1.0 / f, 400001)
    v = amp * w * np.cos(w * t)
    F = np.array([friction_force(sp, vi) for vi in v])
    work = float(np.trapezoid(F * v, t))
    fc, fs, vs, cv = s.coulomb_friction, s.breakaway_friction, s.stribeck_velocity, s.viscous_friction
    stribeck = 2 * (fs - fc) * vs**2 / (amp * w**2)
    assert stribeck > 1e-3 * work  # the term is resolved by the check below
    assert work == pytest.approx(4 * fc * amp + math.pi * cv * w * amp**2 + stribeck, rel=2e-4)


# ------------------------------------------------------------------------------- end stops
@pytest.mark.parametrize("side", ["bump", "rebound"])
def test_end_stops_beyond_both_strokes(side):
    """At rest (no flow, no friction), gases at the wall temperature: the force is the isothermal
    gas law F = p_p A_p - p_a A_a with p = m R T_w / V, V_p = V_p0 - A_p x, V_a = V_a0 + A_a x
    (hand, from the precharge), plus the elastic stop end_stop_rate * (x - stroke) beyond the bump
    stroke (x + stroke beyond the rebound stroke: negative, pulling the strut back in), nothing
    inside the strokes."""
    s = STRUT
    A_p, A_a = s.piston_area, s.annulus_area
    mr_p = s.precharge_pressure * s.accumulator_volume / s.precharge_temperature
    mr_a = s.annulus_precharge_pressure * s.annulus_accumulator_volume / s.precharge_temperature
    p_p0 = (s.static_force + s.annulus_design_pressure * A_a) / A_p
    V_p0 = mr_p * s.wall_temperature / p_p0
    V_a0 = mr_a * s.wall_temperature / s.annulus_design_pressure

    def gas(x):
        return mr_p * s.wall_temperature / (V_p0 - A_p * x) * A_p - mr_a * s.wall_temperature / (V_a0 + A_a * x) * A_a

    sign, stroke = (1.0, s.bump_stroke) if side == "bump" else (-1.0, s.rebound_stroke)
    for beyond in (-0.005, 0.0, 0.002, 0.01):
        x = sign * (stroke + beyond)
        F, out = _force(s, x, 0.0)
        stop = sign * s.end_stop_rate * max(beyond, 0.0)
        assert out[9] == pytest.approx(stop, abs=1e-6), beyond
        assert F == pytest.approx(gas(x) + stop, rel=1e-9), beyond
    # 1 cm beyond the stroke the stop is 20 kN of push (or pull): more than the whole static force
    assert abs(_force(s, sign * (stroke + 0.01), 0.0)[1][9]) == pytest.approx(2.0e4, rel=1e-9)
