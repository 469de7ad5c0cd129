"""The multibody model's strut glue (:class:`~offhighway.multibody.hydro.HydroStruts`) called as
Exudyn calls it, without a simulation: the user function's compression and rate signs (Exudyn's
``deltaL`` is extension), against the gas law's adiabatic rate ``gamma p A^2 / V`` over a short
step and against the orifice equation's damping force; the levelling samples each side on its
own compression."""

import dataclasses
import math

import pytest

import offhighway as oh
from offhighway.multibody.hydro import HydroStruts
from offhighway.suspension.hydropneumatic import OrificeBlock

HYDRO = oh.load_vehicle("hydro")
STRUT = HYDRO.front_suspension.strut


def _step(struts, tag, x, v, h):
    """The tension Exudyn gets from the user function of ``tag`` after a step of ``h`` [s] from the
    committed state, ending at compression ``x`` [m] (deltaL = -x) and rate ``v`` [m/s]."""
    struts.h = h
    return struts.user_function(tag)(None, 0.0, 0, -x, -v, 0.0, 0.0, 0.0)


def _gas_rate(strut, n):
    """Hand value of the gas springs' rate at the design position [N/m]: n p A^2 / V per side, from
    the precharge (m R = p_0 V_0 / T_0) and the design pressures that hold the static force."""
    A_p, A_a = strut.piston_area, strut.annulus_area
    p_a = strut.annulus_design_pressure
    p_p = (strut.static_force + p_a * A_a) / A_p
    V_p = (
        strut.precharge_pressure * strut.accumulator_volume / strut.precharge_temperature * strut.wall_temperature / p_p
    )
    V_a = (
        strut.annulus_precharge_pressure
        * strut.annulus_accumulator_volume
        / strut.precharge_temperature
        * strut.wall_temperature
        / p_a
    )
    return n * (p_p * A_p**2 / V_p + p_a * A_a**2 / V_a)


def test_user_function_force_rises_under_compression_at_the_adiabatic_gas_rate():
    """A lossless strut (no friction, orifices so large that their drop vanishes) with a thermal
    time constant far above the step: moved from rest at the design position to compression dx in
    h with the rate rising linearly to v = 2 dx / h, the trapezoidal states see the adiabatic
    change, so the push-apart force (minus the tension returned) rises by gamma p A^2 / V dx.  The
    rate's sign decides the temperature's direction: reversed, the rise would be (2 - gamma) p A^2 / V dx."""
    big = OrificeBlock(1.0, 1.0)
    s = dataclasses.replace(
        STRUT,
        piston_orifice=big,
        annulus_orifice=big,
        coulomb_friction=0.0,
        breakaway_friction=0.0,
        viscous_friction=0.0,
        thermal_time_constant=1e6,
    )
    struts = HydroStruts(s)
    F0 = struts.set_state("fr", s.initial_state(), 0.0, 0.0)
    assert F0 == pytest.approx(s.static_force, rel=1e-12)
    # 20 um in 10 ms: the orifices' laminar drop (4 mm/s through 1 m^2) is 1e-4 of the gas's rise,
    # the heat exchange h / tau 1e-8 of it, the gas law's curvature (A_p dx / V) 1e-4
    h, dx = 1e-2, 2e-5
    F1 = -_step(struts, "fr", dx, 2 * dx / h, h)
    assert (F1 - F0) / dx == pytest.approx(_gas_rate(s, s.gamma), rel=1e-3)
    # extending by the same amount the force falls at the same rate
    F2 = -_step(struts, "fr", -dx, -2 * dx / h, h)
    assert (F0 - F2) / dx == pytest.approx(_gas_rate(s, s.gamma), rel=1e-3)
    # at rest (h = 0: the static equilibrium's held states) the isothermal rate p A^2 / V
    F3 = -_step(struts, "fr", dx, 0.0, 0.0)
    assert (F3 - F0) / dx == pytest.approx(_gas_rate(s, 1.0), rel=1e-3)


def test_user_function_damps_a_compression_rate_by_the_orifice_drop():
    """The bundled strut compressed at 0.1 m/s through the design position (a step of 1 us: the
    gas barely moves): the piston side passes Q_p = A_p v on bump (through the bump area, its
    valve shut at this drop), the annulus Q_a = -A_a v on rebound, each drop the root of the
    laminar-turbulent orifice law; with the seal friction F_c + c_v v the force rises by
    A_p dp_p - A_a dp_a + F_c + c_v v above the static force, and falls by as much extending."""
    s = STRUT
    struts = HydroStruts(s)
    F0 = struts.set_state("fl", s.initial_state(), 0.0, 0.0)
    k = s.discharge_coefficient * math.sqrt(2 / s.oil_density)
    dpt = s.transition_pressure

    def drop(area, q):
        r4 = (q / (k * area)) ** 4
        return math.copysign(math.sqrt(0.5 * (r4 + math.sqrt(r4 * r4 + 4.0 * r4 * dpt * dpt))), q)

    for v in (0.1, -0.1):
        po, ao = s.piston_orifice, s.annulus_orifice
        dp_p = drop(po.bump_area if v > 0 else po.rebound_area, s.piston_area * v)
        dp_a = drop(ao.rebound_area if v > 0 else ao.bump_area, -s.annulus_area * v)
        assert abs(dp_p) < po.bump_cracking_pressure
        damping = (
            s.piston_area * dp_p - s.annulus_area * dp_a + math.copysign(s.coulomb_friction, v) + s.viscous_friction * v
        )
        F = -_step(struts, "fl", 0.0, v, 1e-6)
        assert F - F0 == pytest.approx(damping, rel=1e-3), v
        assert math.copysign(1.0, F - F0) == math.copysign(1.0, v)


def test_levelling_samples_each_side_on_its_own_compression():
    """Left sitting 15 mm low, right 15 mm high, for longer than the delay: the left side fills at
    the pump flow, the right drains at the drain flow."""
    s = dataclasses.replace(STRUT, pump_flow=2.0e-5, drain_flow=1.0e-5)
    struts = HydroStruts(s)
    struts.set_state("fl", s.initial_state(), 0.015)
    struts.set_state("fr", s.initial_state(), -0.015)
    for _ in range(round(s.levelling_delay / 0.01) + 1):
        struts.level(0.01)
    assert struts.q.tolist() == [s.pump_flow, -s.drain_flow]
    # each side's start derivative carries its own flow: d(oil)/dt
    assert struts.dstate0[:, 2].tolist() == [s.pump_flow, -s.drain_flow]
    # and each side's force element integrates its own flow over a step: oil = h q (trapezoidal)
    h = 0.01
    for tag, x, q in (("fl", 0.015, s.pump_flow), ("fr", -0.015, -s.drain_flow)):
        _step(struts, tag, x, 0.0, h)
        i = struts.index[tag]
        assert struts.state1[i, 2] == pytest.approx(h * q, rel=1e-12)
        assert struts.dstate1[i, 2] == q
