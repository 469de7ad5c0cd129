"""The hydro-pneumatic strut: one lumped force element, compiled, for any model that moves it.

Per strut (one side), SI units, compression ``x`` [m] positive in bump from the design position
(``x = L_design - L`` of the strut length), compression rate ``v`` [m/s]:

* **cylinder**: piston diameter ``d_p`` (area ``A_p``) and, for a double-acting strut, rod
  diameter ``d_r`` (annulus area ``A_a = pi (d_p^2 - d_r^2) / 4``).  The push-apart force is
  ``F = p_cyl A_p - p_ann A_a + F_friction(v)``;
* **gas accumulators** (piston side; annulus side when double-acting): nitrogen precharged to
  ``p_0`` at ``T_0`` in the accumulator volume ``V_0``, ideal gas (``p V = m R T`` with
  ``m R = p_0 V_0 / T_0``; no real-gas correction: below ~200 bar nitrogen's compressibility
  factor is within ~5 % of 1).  The gas temperature is a **state** relaxing to the wall
  temperature with the thermal time constant ``tau`` (Pourmovahed and Otis' model):
  ``dT/dt = (T_w - T) / tau - (gamma - 1) T (dV/dt) / V`` -- isothermal well below
  ``1 / (2 pi tau)``, adiabatic (``p V^gamma``) well above;
* **oil incompressible**: the gas volumes follow the strut kinematically,
  ``V_gp = V_gp,design - A_p x - V_oil`` and ``V_ga = V_ga,design + A_a x`` (``V_oil`` [m^3]
  the oil the levelling has added since the design state, a **state**).  The oil column's own
  stiffness ``beta A_p^2 / V_oil,cyl`` (effective bulk modulus with the hoses) is an order of
  magnitude above the gas spring's: its mode lies above ~40 Hz, beyond a 10 ms real-time step,
  so it enters only :func:`static_report` (the series stiffness), not the dynamics;
* **damping**: between each cylinder chamber and its accumulator an orifice block: a fixed
  orifice with different bump and rebound areas (blended smoothly through zero flow) and a
  check valve per direction opening (C1 ramp) above its cracking pressure.  Each orifice obeys
  the smooth laminar-turbulent law ``Q = C_d A sqrt(2/rho) dp / (dp^2 + dp_t^2)^(1/4)``:
  ``Q = C_d A sqrt(2 |dp| / rho)`` when turbulent, linear in ``dp`` below the transition
  pressure ``dp_t``.  The flow is fixed by the kinematics (``Q_p = A_p v + Q_level``,
  ``Q_a = -A_a v``); the pressure drop is the law's inverse (Newton, monotonic);
* **seal friction**, Stribeck-type and smooth:
  ``F_f = (F_c + (F_s - F_c) exp(-(v/v_s)^2)) tanh(v / v_eps) + c_v v``;
* **end stops**: beyond the bump (rebound) stroke an elastic stop of ``end_stop_rate`` [N/m]
  pushes back (a rubber buffer; linear, so the real-time step still resolves it);
* **levelling**: a digital ride-height controller (sampled with the driver, see
  :func:`levelling_step`) fills oil at ``Q_pump`` or drains at ``Q_drain`` when the
  compression error leaves the dead band for longer than a delay, and stops inside the
  (smaller) hysteresis band.

States per strut: ``(T_gp, T_ga, V_oil)`` (:data:`STATE_NAMES`).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field, fields

import numpy as np

from .._numba import njit
from ..errors import GeometryError, InvalidValueError, UnitError
from ..units import parse_unit, quantity_si, split_quantity
from .surrogate_kernel import state_mlp_eval

#: states of one strut, in order, with their units
STATE_NAMES = ("gas temperature (piston side)", "gas temperature (annulus side)", "oil volume added")
STATE_UNITS = ("K", "K", "m^3")
N_STATES = 3

#: every strut parameter of the vehicle file: (unit, meaning, typical range and source)
PARAMETER_DOCS: dict[str, tuple[str, str, str]] = {
    "piston_diameter": ("m", "cylinder bore", "0.06-0.10 m on 5-8 t tractors' front struts"),
    "rod_diameter": ("m", "piston rod (double-acting: sets the annulus area)", "0.04-0.06 m"),
    "double_acting": ("-", "annulus side with its own accumulator (preload / stiffness trick)", "true on most axles"),
    "precharge_pressure": ("Pa", "piston-side accumulator's nitrogen precharge", "20-60 % of the static pressure"),
    "precharge_temperature": ("K", "temperature of the precharge", "293 K (workshop)"),
    "accumulator_volume": ("m^3", "piston-side accumulator's volume (gas at precharge)", "0.7-2 l"),
    "annulus_precharge_pressure": ("Pa", "annulus accumulator's precharge", "10-30 bar"),
    "annulus_accumulator_volume": ("m^3", "annulus accumulator's volume", "0.5-1.4 l"),
    "annulus_design_pressure": ("Pa", "annulus pressure set at the design position (preload)", "15-40 bar"),
    "gamma": ("-", "nitrogen's adiabatic exponent", "1.4 (ideal diatomic gas)"),
    "thermal_time_constant": ("s", "gas-to-wall heat transfer time constant", "1-10 s without foam "
                              "(Pourmovahed and Otis 1990), longer with elastomeric foam"),
    "wall_temperature": ("K", "accumulator wall (and oil) temperature", "293-353 K"),
    "oil_density": ("kg/m^3", "hydraulic oil density", "850-880 (mineral HLP)"),
    "discharge_coefficient": ("-", "orifice discharge coefficient", "0.6-0.8 (sharp-edged)"),
    "transition_pressure": ("Pa", "laminar-turbulent transition of the orifice law", "1e4-1e5 Pa"),
    "valve_opening_width": ("Pa", "pressure over which a check valve opens fully", "2e5-1e6 Pa"),
    "direction_blend_pressure": ("Pa", "pressure over which the bump/rebound areas blend", "~1e4 Pa (numerical)"),
    "bulk_modulus": ("Pa", "effective bulk modulus of oil with hoses (series stiffness)", "0.7-1.5e9 Pa"),
    "cylinder_oil_volume": ("m^3", "oil between piston and accumulator", "0.5-2 l"),
    "coulomb_friction": ("N", "seal friction when sliding", "100-300 N"),
    "breakaway_friction": ("N", "seal friction at breakaway (Stribeck peak)", "1.2-2x Coulomb"),
    "stribeck_velocity": ("m/s", "Stribeck velocity", "0.005-0.02 m/s"),
    "viscous_friction": ("N*s/m", "viscous seal friction", "200-1000 N s/m"),
    "friction_smoothing_velocity": ("m/s", "velocity of the friction's smooth sign", "~1e-3 m/s (numerical)"),
    "bump_stroke": ("m", "strut compression from design to the bump stop", "0.04-0.08 m"),
    "rebound_stroke": ("m", "strut extension from design to the rebound stop", "0.04-0.08 m"),
    "end_stop_rate": ("N/m", "stiffness of the bump and rebound stops beyond the strokes (elastic buffer)",
                      "1-5e6 N/m (polyurethane buffer)"),
    "levelling": ("-", "ride-height control on", "true"),
    "levelling_dead_band": ("m", "strut compression error that starts the levelling", "5-15 mm"),
    "levelling_hysteresis_band": ("m", "error below which the levelling stops", "2-5 mm"),
    "levelling_delay": ("s", "how long the error must persist before the valve opens", "0.5-3 s"),
    "pump_flow": ("m^3/s", "levelling fill flow into the cylinder", "0.5-2 l/min"),
    "drain_flow": ("m^3/s", "levelling drain flow out of the cylinder", "0.5-2 l/min"),
    "piston_orifice": ("table", "orifice block piston side: bump_area, rebound_area [m^2], bump_/rebound_valve_area "
                       "[m^2], bump_/rebound_cracking_pressure [Pa]", "areas 2-8e-5 m^2, cracking 15-40 bar"),
    "annulus_orifice": ("table", "orifice block annulus side (same keys)", "areas 3-10e-5 m^2"),
}

# ---- packed parameter slots (the compiled kernel's view) ---------------------------------
_SLOTS = ("A_P", "A_A", "DOUBLE", "GAMMA", "TAU", "T_WALL",
          "MR_P", "VG_P", "MR_A", "VG_A",                         # m R and design gas volume, each side
          "RHO", "CD", "DPT",
          "P_AB", "P_AR", "P_CVB_P", "P_CVB_A", "P_CVR_P", "P_CVR_A",   # piston orifice block
          "A_AB", "A_AR", "A_CVB_P", "A_CVB_A", "A_CVR_P", "A_CVR_A",   # annulus orifice block
          "CV_W", "DIR_DP",
          "F_C", "F_S", "V_ST", "C_V", "V_EPS",
          "X_BUMP", "X_REB", "K_STOP")
S = {name: i for i, name in enumerate(_SLOTS)}
N_PARAMS = len(_SLOTS)
#: the slots as integer constants for the compiled kernels
(I_A_P, I_A_A, I_DOUBLE, I_GAMMA, I_TAU, I_T_WALL, I_MR_P, I_VG_P, I_MR_A, I_VG_A, I_RHO, I_CD,
 I_DPT, I_P_AB, I_P_AR, I_P_CVB_P, I_P_CVB_A, I_P_CVR_P, I_P_CVR_A, I_A_AB, I_A_AR, I_A_CVB_P,
 I_A_CVB_A, I_A_CVR_P, I_A_CVR_A, I_CV_W, I_DIR_DP, I_F_C, I_F_S, I_V_ST, I_C_V, I_V_EPS, I_X_BUMP, I_X_REB,
 I_K_STOP) = range(N_PARAMS)
#: the kernel's extra outputs (:func:`strut_eval`), in order
OUTPUTS = ("p_cyl", "p_gas_p", "V_gas_p", "p_ann", "p_gas_a", "V_gas_a", "friction", "Q_p", "Q_a", "end_stop")
N_OUT = len(OUTPUTS)


@dataclass(frozen=True)
class OrificeBlock:
    """The valves between one cylinder chamber and its accumulator (areas [m^2], pressures [Pa])."""

    bump_area: float
    rebound_area: float
    bump_valve_area: float = 0.0
    bump_cracking_pressure: float = 1e7
    rebound_valve_area: float = 0.0
    rebound_cracking_pressure: float = 1e7


#: physical range (low, high) [SI, inclusive] of each numeric parameter, far wider than any vehicle
#: strut's: the bounds keep the design arithmetic and the kernel finite for absurd input (a 1e154 m
#: piston squares to an overflow, a 1e-300 K precharge divides to one).  Listed in the vehicle-file
#: reference (docs/vehicle-file.md); ``gamma`` has its own check (1 .. 1.7)
PARAMETER_RANGES: dict[str, tuple[float, float]] = {
    "piston_diameter": (1e-3, 1.0), "rod_diameter": (0.0, 1.0),
    "precharge_pressure": (1e3, 1e9), "precharge_temperature": (100.0, 2000.0),
    "accumulator_volume": (1e-7, 1.0), "annulus_precharge_pressure": (0.0, 1e9),
    "annulus_accumulator_volume": (0.0, 1.0), "annulus_design_pressure": (0.0, 1e9),
    "gamma": (1.0, 1.7), "thermal_time_constant": (1e-4, 1e8), "wall_temperature": (100.0, 2000.0),
    "oil_density": (100.0, 5000.0), "discharge_coefficient": (0.01, 1.0),
    "transition_pressure": (1.0, 1e8), "valve_opening_width": (1.0, 1e9), "direction_blend_pressure": (1.0, 1e8),
    "bulk_modulus": (1e6, 1e11), "cylinder_oil_volume": (1e-8, 1.0),
    "coulomb_friction": (0.0, 1e6), "breakaway_friction": (0.0, 1e6), "stribeck_velocity": (1e-6, 10.0),
    "viscous_friction": (0.0, 1e7), "friction_smoothing_velocity": (1e-7, 1.0),
    "bump_stroke": (1e-4, 10.0), "rebound_stroke": (1e-4, 10.0), "end_stop_rate": (1e2, 1e10),
    "levelling_dead_band": (0.0, 1.0), "levelling_hysteresis_band": (0.0, 1.0), "levelling_delay": (0.0, 1e5),
    "pump_flow": (0.0, 1.0), "drain_flow": (0.0, 1.0), "static_force": (0.0, 1e8),
}
#: the same for an orifice block's parameters (areas [m^2], pressures [Pa])
ORIFICE_RANGES: dict[str, tuple[float, float]] = {
    "bump_area": (1e-10, 1.0), "rebound_area": (1e-10, 1.0), "bump_valve_area": (0.0, 1.0),
    "rebound_valve_area": (0.0, 1.0), "bump_cracking_pressure": (0.0, 1e9), "rebound_cracking_pressure": (0.0, 1e9),
}


@dataclass(frozen=True)
class HydroStrut:
    """Parameters of one hydro-pneumatic strut (SI); see the module docstring and
    ``docs/hydropneumatic.md``.  ``static_force`` [N] is the force of the **design state**, the
    reference the kernel's gas volumes and the oil state are measured from: in a vehicle, the
    linear stand-in spring's force at the design length (``front_suspension.spring``), not the
    vehicle's static load, which the models level to by adding oil (:meth:`levelled`);
    ``annulus_design_pressure`` [Pa] the annulus pressure set at the design position (the preload
    of a double-acting strut)."""

    piston_diameter: float
    rod_diameter: float
    double_acting: bool
    precharge_pressure: float
    precharge_temperature: float
    accumulator_volume: float
    static_force: float
    piston_orifice: OrificeBlock
    annulus_precharge_pressure: float = 0.0
    annulus_accumulator_volume: float = 0.0
    annulus_design_pressure: float = 0.0
    annulus_orifice: OrificeBlock | None = None
    gamma: float = 1.4
    thermal_time_constant: float = 1.5
    wall_temperature: float = 293.15
    oil_density: float = 870.0
    discharge_coefficient: float = 0.7
    transition_pressure: float = 2e4
    valve_opening_width: float = 5e5
    direction_blend_pressure: float = 1e4
    bulk_modulus: float = 1.2e9
    cylinder_oil_volume: float = 1.0e-3
    coulomb_friction: float = 150.0
    breakaway_friction: float = 250.0
    stribeck_velocity: float = 0.01
    viscous_friction: float = 500.0
    friction_smoothing_velocity: float = 1e-3
    bump_stroke: float = 0.08
    rebound_stroke: float = 0.08
    end_stop_rate: float = 2e6
    levelling: bool = True
    levelling_dead_band: float = 0.010
    levelling_hysteresis_band: float = 0.004
    levelling_delay: float = 1.0
    pump_flow: float = 1.5e-5
    drain_flow: float = 1.5e-5
    source: str = field(default="<strut>", compare=False)
    field_prefix: str = field(default="front_suspension.strut", compare=False)
    #: whether :meth:`validate` checks that the strut can hold :attr:`static_force` (precharge and
    #: bump-stroke gas, :meth:`check_load`); a vehicle's loader turns it off and checks the
    #: vehicle's own static strut load instead (the stand-in spring's force is not the load)
    check_design_load: bool = field(default=True, compare=False, repr=False)

    def __post_init__(self):
        self.validate()

    # ------------------------------------------------------------------ checks
    def _bad(self, name, value, what):
        raise InvalidValueError(self.source, f"{self.field_prefix}.{name}", value, what)

    def _number(self, name, value, strict, what=None):
        """``value`` (of field ``name``) must be a finite real number, > 0 when ``strict`` else >= 0."""
        ok = (isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)
              and (value > 0 if strict else value >= 0))
        if not ok:
            self._bad(name, value, what or f"must be a finite number {'>' if strict else '>='} 0 (SI)")

    def validate(self) -> None:
        """Typed errors naming the field and the value for every parameter out of range, and for
        designs that cannot hold the static load within the stroke."""
        positive = ("piston_diameter", "precharge_pressure", "precharge_temperature", "accumulator_volume",
                    "thermal_time_constant", "wall_temperature", "oil_density", "discharge_coefficient",
                    "transition_pressure", "valve_opening_width", "direction_blend_pressure", "bulk_modulus",
                    "cylinder_oil_volume", "stribeck_velocity", "friction_smoothing_velocity", "bump_stroke",
                    "rebound_stroke", "end_stop_rate", "static_force")
        for name in positive + ("gamma",):
            self._number(name, getattr(self, name), strict=True)
        for name in ("coulomb_friction", "breakaway_friction", "viscous_friction", "levelling_dead_band",
                     "levelling_hysteresis_band", "levelling_delay", "pump_flow", "drain_flow", "rod_diameter",
                     "annulus_precharge_pressure", "annulus_accumulator_volume", "annulus_design_pressure"):
            self._number(name, getattr(self, name), strict=False)
        for name, (low, high) in PARAMETER_RANGES.items():
            v = getattr(self, name)
            unit = PARAMETER_DOCS.get(name, ("N",))[0]
            if v > high:
                self._bad(name, v, f"implausibly large for a vehicle strut (at most {high:g} {unit})")
            if v < low:
                self._bad(name, v, f"implausibly small for a vehicle strut (at least {low:g} {unit})")
        if not 1.0 <= self.gamma <= 1.7:
            self._bad("gamma", self.gamma, "the gas's adiabatic exponent: 1 (isothermal) .. 1.67 (monatomic)")
        if self.discharge_coefficient > 1.0:
            self._bad("discharge_coefficient", self.discharge_coefficient, "a discharge coefficient is <= 1")
        if self.breakaway_friction < self.coulomb_friction:
            self._bad("breakaway_friction", self.breakaway_friction,
                      f"the breakaway (static) friction must be >= the Coulomb friction {self.coulomb_friction} N")
        if self.levelling_hysteresis_band > self.levelling_dead_band:
            self._bad("levelling_hysteresis_band", self.levelling_hysteresis_band,
                      f"must be <= the dead band {self.levelling_dead_band} m (the valve stops inside it)")
        self._check_orifice(self.piston_orifice, "piston_orifice")
        if self.double_acting:
            if not 0.0 < self.rod_diameter < self.piston_diameter:
                self._bad("rod_diameter", self.rod_diameter,
                          f"a double-acting strut needs 0 < rod diameter < piston diameter {self.piston_diameter} m")
            for name in ("annulus_precharge_pressure", "annulus_accumulator_volume", "annulus_design_pressure"):
                self._number(name, getattr(self, name), strict=True,
                             what="a double-acting strut needs a finite value > 0 (SI)")
            if self.annulus_orifice is None:
                self._bad("annulus_orifice", None, "a double-acting strut needs its annulus orifice block")
            self._check_orifice(self.annulus_orifice, "annulus_orifice")
        elif self.rod_diameter >= self.piston_diameter:
            self._bad("rod_diameter", self.rod_diameter,
                      f"must be smaller than the piston diameter {self.piston_diameter} m")
        if self.check_design_load:
            self.check_load(self.static_force)
        d = self.design()
        if self.double_acting:
            if d["p_gas_a"] <= self.annulus_precharge_pressure:
                self._bad("annulus_precharge_pressure", self.annulus_precharge_pressure,
                          f"at or above the annulus design pressure {self.annulus_design_pressure / 1e5:.2f} bar: "
                          "the annulus accumulator would bottom")
            if d["V_gas_a"] - self.annulus_area * self.rebound_stroke <= 0.05 * d["V_gas_a"]:
                self._bad("annulus_accumulator_volume", self.annulus_accumulator_volume,
                          "the rebound stroke would exhaust the annulus accumulator's gas")

    def _check_orifice(self, ob, name):
        for f in fields(OrificeBlock):
            v = getattr(ob, f.name)
            self._number(f"{name}.{f.name}", v, strict=f.name in ("bump_area", "rebound_area"))
            low, high = ORIFICE_RANGES[f.name]
            if not low <= v <= high:
                self._bad(f"{name}.{f.name}", v, f"outside the physical range {low:g} .. {high:g} (SI: m^2, Pa)")

    # ------------------------------------------------------------------ geometry and design state
    @property
    def piston_area(self) -> float:
        return math.pi * self.piston_diameter ** 2 / 4.0

    @property
    def annulus_area(self) -> float:
        return math.pi * (self.piston_diameter ** 2 - self.rod_diameter ** 2) / 4.0 if self.double_acting else 0.0

    def design(self) -> dict:
        """The levelled design state at the wall temperature (isothermal): annulus and piston-side
        gas pressures [Pa] and volumes [m^3] that hold :attr:`static_force` with no flow."""
        A_p, A_a = self.piston_area, self.annulus_area
        p_a = self.annulus_design_pressure if self.double_acting else 0.0
        p_p = (self.static_force + p_a * A_a) / A_p
        mr_p = self.precharge_pressure * self.accumulator_volume / self.precharge_temperature
        V_p = mr_p * self.wall_temperature / p_p
        if self.double_acting:
            mr_a = self.annulus_precharge_pressure * self.annulus_accumulator_volume / self.precharge_temperature
            V_a = mr_a * self.wall_temperature / p_a
        else:
            mr_a, V_a = 0.0, 1.0
        return {"p_gas_p": p_p, "V_gas_p": V_p, "mR_p": mr_p, "p_gas_a": p_a, "V_gas_a": V_a, "mR_a": mr_a}

    def levelled(self, force: float | None = None) -> dict:
        """The strut at rest at its design position holding ``force`` [N] (push-apart +; default
        :attr:`static_force`), levelled, both gases at the wall temperature ``T_w``: the annulus
        side as in the design state (its gas follows the strut only), the piston side at
        ``p_s = (F + p_a A_a) / A_p`` with the gas volume ``V_s = m R T_w / p_s``
        (``m R = p_0 V_0 / T_0``; the levelling is slow, so the gas reaches ``p_s`` isothermally)
        and the oil added since the design state ``V_design - V_s`` [m^3] (negative: drained).
        Keys as :meth:`design` plus ``oil`` and ``force``; no check (:meth:`check_load`)."""
        d = self.design()
        force = self.static_force if force is None else float(force)
        p_s = (force + d["p_gas_a"] * self.annulus_area) / self.piston_area
        V_s = d["mR_p"] * self.wall_temperature / p_s if p_s > 0.0 else math.inf
        return {**d, "p_gas_p": p_s, "V_gas_p": V_s, "oil": d["V_gas_p"] - V_s, "force": force}

    def check_load(self, force: float, what: str = "") -> None:
        """Typed errors (naming ``precharge_pressure`` or ``accumulator_volume``) unless the strut,
        levelled to hold ``force`` [N] at its design position (:meth:`levelled`), has its
        piston-side pressure above the precharge (else the accumulator's membrane bottoms: the gas
        cannot be compressed to carry the load) and keeps at least 5 % of its gas at the bump
        stroke.  ``what`` says where the load comes from, for the message."""
        lv = self.levelled(force)
        held = f"{force:.0f} N{f' ({what})' if what else ''}"
        if not lv["p_gas_p"] > self.precharge_pressure:
            self._bad("precharge_pressure", self.precharge_pressure,
                      f"above the static piston-side pressure {lv['p_gas_p'] / 1e5:.2f} bar needed to hold "
                      f"{held}: the accumulator's membrane would bottom (lower the precharge)")
        if not self._gas_left_at_bump(lv):
            self._bad("accumulator_volume", self.accumulator_volume,
                      f"the bump stroke {self.bump_stroke} m displaces "
                      f"{self.piston_area * self.bump_stroke * 1e3:.3f} l of the {lv['V_gas_p'] * 1e3:.3f} l of gas "
                      f"levelled to hold {held}: the gas would be exhausted")

    def _gas_left_at_bump(self, lv: dict) -> bool:
        """Whether the levelled state ``lv`` keeps more than 5 % of its piston-side gas when the
        strut is compressed by the bump stroke (the one rule of :meth:`check_load` and
        :meth:`levelled_oil`)."""
        return lv["V_gas_p"] - self.piston_area * self.bump_stroke > 0.05 * lv["V_gas_p"]

    def stiffness(self, exponent: float, force: float | None = None) -> float:
        """Gas-spring stiffness [N/m] at the design position, levelled to hold ``force`` [N]
        (default :attr:`static_force`; :meth:`levelled`), for the polytropic exponent ``n`` (1:
        isothermal, slow; :attr:`gamma`: adiabatic, ride frequencies):
        ``n p_p A_p^2 / V_p + n p_a A_a^2 / V_a``.  With ``V_p = p_0 V_0 T_w / (T_0 p_p)`` the piston
        side is ``n A_p^2 p_p^2 T_0 / (p_0 V_0 T_w)``: at a given load a higher precharge (more gas)
        is a softer strut.  The gas spring alone, as the models run it (no oil compliance)."""
        d = self.levelled(force)
        k = exponent * d["p_gas_p"] * self.piston_area ** 2 / d["V_gas_p"]
        if self.double_acting:
            k += exponent * d["p_gas_a"] * self.annulus_area ** 2 / d["V_gas_a"]
        return k

    def annotate_result(self, result, vehicle, strut_states=None) -> None:
        """What this law adds to a finished run's meta (:mod:`.strut_types`): nothing."""

    def files(self) -> dict:
        """The files this strut's table names, key -> resolved path (:mod:`.strut_types`): none."""
        return {}

    def packed(self) -> np.ndarray:
        """The compiled kernel's parameter array (slots :data:`S`)."""
        d = self.design()
        p = np.zeros(N_PARAMS)
        p[S["A_P"]], p[S["A_A"]], p[S["DOUBLE"]] = self.piston_area, self.annulus_area, float(self.double_acting)
        p[S["GAMMA"]], p[S["TAU"]], p[S["T_WALL"]] = self.gamma, self.thermal_time_constant, self.wall_temperature
        p[S["MR_P"]], p[S["VG_P"]], p[S["MR_A"]], p[S["VG_A"]] = d["mR_p"], d["V_gas_p"], d["mR_a"], d["V_gas_a"]
        p[S["RHO"]], p[S["CD"]], p[S["DPT"]] = self.oil_density, self.discharge_coefficient, self.transition_pressure
        for prefix, ob in (("P_", self.piston_orifice), ("A_", self.annulus_orifice or self.piston_orifice)):
            p[S[prefix + "AB"]], p[S[prefix + "AR"]] = ob.bump_area, ob.rebound_area
            p[S[prefix + "CVB_P"]], p[S[prefix + "CVB_A"]] = ob.bump_cracking_pressure, ob.bump_valve_area
            p[S[prefix + "CVR_P"]], p[S[prefix + "CVR_A"]] = ob.rebound_cracking_pressure, ob.rebound_valve_area
        p[S["CV_W"]], p[S["DIR_DP"]] = self.valve_opening_width, self.direction_blend_pressure
        p[S["F_C"]], p[S["F_S"]], p[S["V_ST"]] = self.coulomb_friction, self.breakaway_friction, self.stribeck_velocity
        p[S["C_V"]], p[S["V_EPS"]] = self.viscous_friction, self.friction_smoothing_velocity
        p[S["X_BUMP"]], p[S["X_REB"]], p[S["K_STOP"]] = self.bump_stroke, self.rebound_stroke, self.end_stop_rate
        return p

    def initial_state(self, force: float | None = None) -> np.ndarray:
        """The levelled state at rest at the design position: both gases at the wall temperature
        and the oil the levelling has added (:meth:`levelled_oil`) to hold ``force`` [N] there
        (default :attr:`static_force`: no oil added)."""
        oil = 0.0 if force is None else self.levelled_oil(force)
        return np.array([self.wall_temperature, self.wall_temperature, oil])

    def levelled_oil(self, force: float) -> float:
        """The oil volume [m^3] (added since the design state; negative: drained) with which the
        strut holds ``force`` [N] at rest at the design position, gases at the wall temperature:
        the piston-side gas must reach ``p = (F + p_a A_a) / A_p``.  A typed error when the
        load would need more oil than the accumulator has gas, or pull the strut apart."""
        lv = self.levelled(force)
        p_p = lv["p_gas_p"]
        if not (math.isfinite(p_p) and p_p > self.precharge_pressure):
            raise GeometryError(self.source, self.field_prefix, force,
                                f"a static strut force of {force:.0f} N needs a piston-side pressure of "
                                f"{p_p / 1e5:.2f} bar, not above the precharge {self.precharge_pressure / 1e5:.2f} "
                                "bar: the accumulator would bottom (the levelling cannot hold this load)")
        if not self._gas_left_at_bump(lv):
            raise GeometryError(self.source, self.field_prefix, force,
                                f"levelled to hold {force:.0f} N the piston-side gas would be exhausted by the "
                                "bump stroke (a larger accumulator or a lower precharge is needed)")
        return float(lv["oil"])


# ---------------------------------------------------------------------- compiled kernels
@njit(cache=True)
def _ramp(u):
    """C1 ramp: 0 below 0, 3u^2 - 2u^3 on [0, 1], 1 above."""
    if u <= 0.0:
        return 0.0
    if u >= 1.0:
        return 1.0
    return u * u * (3.0 - 2.0 * u)


@njit(cache=True)
def orifice_flow(sp, i_block, dp):
    """Flow [m^3/s] through an orifice block (``i_block`` = slot of its bump area) at the pressure
    drop ``dp`` [Pa] (chamber minus accumulator; positive flow: chamber -> accumulator, bump)."""
    a_b, a_r = sp[i_block], sp[i_block + 1]
    s = 0.5 * (1.0 + math.tanh(dp / sp[I_DIR_DP]))
    area = a_r + (a_b - a_r) * s
    w = sp[I_CV_W]
    area += sp[i_block + 3] * _ramp((dp - sp[i_block + 2]) / w)          # bump check valve
    area += sp[i_block + 5] * _ramp((-dp - sp[i_block + 4]) / w)         # rebound check valve
    dpt = sp[I_DPT]
    return sp[I_CD] * area * math.sqrt(2.0 / sp[I_RHO]) * dp / math.sqrt(math.sqrt(dp * dp + dpt * dpt))


@njit(cache=True)
def _single_area_drop(k, dpt, q):
    """Pressure drop [Pa] of one fixed orifice of conductance ``k = C_d A sqrt(2/rho)`` passing
    ``q`` [m^3/s] (closed form: ``(q/k)^4 (dp^2 + dp_t^2) = dp^4``)."""
    r2 = (q / k) * (q / k)
    r4 = r2 * r2
    dp = math.sqrt(0.5 * (r4 + math.sqrt(r4 * r4 + 4.0 * r4 * dpt * dpt)))
    return dp if q > 0.0 else -dp


@njit(cache=True)
def _ramp_slope(u):
    """d/du of :func:`_ramp`."""
    if u <= 0.0 or u >= 1.0:
        return 0.0
    return 6.0 * u * (1.0 - u)


@njit(cache=True)
def orifice_flow_slope(sp, i_block, dp):
    """:func:`orifice_flow` and its derivative d Q / d dp [m^3/(s Pa)], analytic."""
    a_b, a_r = sp[i_block], sp[i_block + 1]
    th = math.tanh(dp / sp[I_DIR_DP])
    area = a_r + (a_b - a_r) * 0.5 * (1.0 + th)
    darea = (a_b - a_r) * 0.5 * (1.0 - th * th) / sp[I_DIR_DP]
    w = sp[I_CV_W]
    ub = (dp - sp[i_block + 2]) / w
    ur = (-dp - sp[i_block + 4]) / w
    area += sp[i_block + 3] * _ramp(ub) + sp[i_block + 5] * _ramp(ur)
    darea += (sp[i_block + 3] * _ramp_slope(ub) - sp[i_block + 5] * _ramp_slope(ur)) / w
    dpt = sp[I_DPT]
    r2 = dp * dp + dpt * dpt
    q4 = math.sqrt(math.sqrt(r2))
    g = dp / q4
    dg = (0.5 * dp * dp + dpt * dpt) / (r2 * q4)
    k = sp[I_CD] * math.sqrt(2.0 / sp[I_RHO])
    return k * area * g, k * (darea * g + area * dg)


@njit(cache=True)
def orifice_pressure_drop(sp, i_block, q):
    """The inverse of :func:`orifice_flow`: the pressure drop [Pa] that passes the flow ``q``
    [m^3/s].  The flow law is monotonic in ``dp``: Newton (analytic slope) inside a bracket (0 and
    the drop of the smallest of the block's areas), from the closed-form drop of the fixed area
    of the flow's direction, bisecting whenever a step would leave the bracket."""
    if q == 0.0:
        return 0.0
    root = math.sqrt(2.0 / sp[I_RHO])
    dpt = sp[I_DPT]
    a_min = min(sp[i_block], sp[i_block + 1])
    a_dir = sp[i_block] if q > 0.0 else sp[i_block + 1]
    lo, hi = 0.0, _single_area_drop(sp[I_CD] * a_min * root, dpt, q)
    if q < 0.0:
        lo, hi = hi, 0.0
    dp = hi if q > 0.0 else lo
    if a_dir != a_min:
        dp = _single_area_drop(sp[I_CD] * a_dir * root, dpt, q)
    if not (lo <= dp <= hi):
        dp = 0.5 * (lo + hi)
    for _ in range(100):
        f, df = orifice_flow_slope(sp, i_block, dp)
        f -= q
        if f == 0.0:
            return dp
        if f > 0.0:
            hi = dp
        else:
            lo = dp
        nxt = dp - f / df if df > 0.0 else 0.5 * (lo + hi)
        if not (lo <= nxt <= hi):
            nxt = 0.5 * (lo + hi)
        if abs(nxt - dp) <= 1e-13 * (abs(dp) + dpt):
            return nxt
        dp = nxt
    return dp


@njit(cache=True)
def friction_force(sp, v):
    """Seal friction [N] opposing the compression rate ``v`` [m/s] (Stribeck, smooth)."""
    fc, fs = sp[I_F_C], sp[I_F_S]
    vs = sp[I_V_ST]
    return (fc + (fs - fc) * math.exp(-(v / vs) ** 2)) * math.tanh(v / sp[I_V_EPS]) + sp[I_C_V] * v


@njit(cache=True)
def strut_eval(sp, x, v, state, q_level, dstate, out):
    """The strut at compression ``x`` [m] (from design, bump +) and rate ``v`` [m/s] with states
    ``state`` = (T_gp, T_ga, V_oil) and the levelling flow ``q_level`` [m^3/s] (into the cylinder):
    writes the state derivatives into ``dstate`` and :data:`OUTPUTS` into ``out``; returns the
    push-apart force [N] (compression +).

    A packed vector longer than :data:`N_PARAMS` carries a neural surrogate of the hydraulics
    after the physics slots (:mod:`.surrogate_kernel`): the network gives the gas springs' and
    orifices' force, the cylinder pressure and the gas temperatures' rates; the seal friction (a
    near-discontinuity at zero rate that a small network smears) and the end stops stay this
    module's closed-form laws."""
    if sp.shape[0] > N_PARAMS:
        force = state_mlp_eval(sp, N_PARAMS, x, v, state, q_level, sp[I_TAU], sp[I_T_WALL], dstate, out)
        ff = friction_force(sp, v)
        stop = end_stop_force(sp, x)
        out[6] = ff
        out[9] = stop
        return force + ff + stop
    A_p, A_a = sp[I_A_P], sp[I_A_A]
    gm1 = sp[I_GAMMA] - 1.0
    tau, tw = sp[I_TAU], sp[I_T_WALL]
    # piston side: gas volume follows the strut and the added oil
    Vp = sp[I_VG_P] - A_p * x - state[2]
    dVp = -A_p * v - q_level
    Tp = state[0]
    pgp = sp[I_MR_P] * Tp / Vp
    dstate[0] = (tw - Tp) / tau - gm1 * Tp * dVp / Vp
    qp = A_p * v + q_level
    pcyl = pgp + orifice_pressure_drop(sp, I_P_AB, qp)
    force = pcyl * A_p
    pann = 0.0
    pga = 0.0
    Va = 0.0
    qa = 0.0
    if sp[I_DOUBLE] != 0.0:
        Va = sp[I_VG_A] + A_a * x
        dVa = A_a * v
        Ta = state[1]
        pga = sp[I_MR_A] * Ta / Va
        dstate[1] = (tw - Ta) / tau - gm1 * Ta * dVa / Va
        qa = -A_a * v
        pann = pga + orifice_pressure_drop(sp, I_A_AB, qa)
        force -= pann * A_a
    else:
        dstate[1] = (tw - state[1]) / tau
    dstate[2] = q_level
    ff = friction_force(sp, v)
    stop = end_stop_force(sp, x)
    force += ff + stop
    out[0], out[1], out[2] = pcyl, pgp, Vp
    out[3], out[4], out[5] = pann, pga, Va
    out[6], out[7], out[8] = ff, qp, qa
    out[9] = stop
    return force


@njit(cache=True)
def end_stop_force(sp, x):
    """Force [N] of the elastic bump (rebound) stop at compression ``x`` [m] beyond the bump
    stroke (below minus the rebound stroke), compression +."""
    if x > sp[I_X_BUMP]:
        return sp[I_K_STOP] * (x - sp[I_X_BUMP])
    if x < -sp[I_X_REB]:
        return sp[I_K_STOP] * (x + sp[I_X_REB])
    return 0.0


@njit(cache=True)
def strut_step(sp, x, v, state0, dstate0, q_level, h, state1, dstate1, out):
    """The strut at the end of a step of ``h`` [s] that ends at compression ``x`` [m] and rate
    ``v`` [m/s]: its states advanced from ``state0`` (derivative ``dstate0`` at the step's start)
    by the trapezoidal rule, ``state1 = state0 + h/2 (dstate0 + f(state1))``, solved by fixed-point
    iteration (it contracts by ``h/2 (1/tau + (gamma-1)|dV/dt|/V)``, far below 1 at an implicit
    solver's millisecond step), into ``state1`` with their derivative in ``dstate1``.  Returns
    the push-apart force [N] at the step's end; ``out`` as :func:`strut_eval`.  For models whose
    own implicit integrator advances the strut's ends (the multibody model)."""
    n = state0.shape[0]
    for j in range(n):
        state1[j] = state0[j] + h * dstate0[j]
    for _ in range(50):
        strut_eval(sp, x, v, state1, q_level, dstate1, out)
        change = 0.0
        for j in range(n):
            nxt = state0[j] + 0.5 * h * (dstate0[j] + dstate1[j])
            scale = abs(nxt) + (1.0 if j < 2 else 1e-6)
            change = max(change, abs(nxt - state1[j]) / scale)
            state1[j] = nxt
        if change < 1e-14:
            break
    return strut_eval(sp, x, v, state1, q_level, dstate1, out)


# ---------------------------------------------------------------------- levelling controller
#: levelling valve modes
LEVEL_OFF, LEVEL_FILL, LEVEL_DRAIN = 0.0, 1.0, -1.0


def levelling_params(strut: HydroStrut) -> np.ndarray:
    """The controller's parameters: (enabled, dead band [m], hysteresis band [m], delay [s], pump
    flow, drain flow [m^3/s])."""
    return np.array([float(strut.levelling), strut.levelling_dead_band, strut.levelling_hysteresis_band,
                     strut.levelling_delay, strut.pump_flow, strut.drain_flow])


@njit(cache=True)
def levelling_step(lv, mem, error, dt):
    """One sample of the ride-height controller (digital, sampled with the driver): ``error`` [m]
    the compression above the design (positive: sitting too low), ``dt`` [s] since the last
    sample, ``mem`` = (valve mode, time the error has been outside the dead band [s]), updated.
    The valve opens to fill (drain) once the error has stayed above (below) the dead band for the
    delay and closes inside the hysteresis band (or if the error changes sign).  Returns the
    levelling flow [m^3/s] into the cylinder, held until the next sample."""
    if lv[0] == 0.0:
        return 0.0
    band, stop, delay = lv[1], lv[2], lv[3]
    if mem[0] == LEVEL_OFF:
        if abs(error) > band:
            mem[1] += dt
        else:
            mem[1] = 0.0
        if mem[1] >= delay:
            mem[0] = LEVEL_FILL if error > 0.0 else LEVEL_DRAIN
            mem[1] = 0.0
    elif abs(error) < stop or (mem[0] == LEVEL_FILL and error < 0.0) or (mem[0] == LEVEL_DRAIN and error > 0.0):
        mem[0] = LEVEL_OFF
    if mem[0] == LEVEL_FILL:
        return lv[4]
    if mem[0] == LEVEL_DRAIN:
        return -lv[5]
    return 0.0


def corner_rate(strut_rate: float, force: float, motion_ratio: float, motion_ratio_slope: float) -> float:
    """The strut's rate at the wheel [N/m] as the vehicle models run it.  The strut force ``F``
    [N] (push-apart +) acts on the wheel travel ``s`` [m] (bump +) through the strut length's
    travel derivative ``dL/ds = -MR`` (``motion_ratio``, strut compression per wheel travel), so
    the travel's generalised force is ``-F MR`` and its stiffness
    ``d(F MR)/ds = k MR^2 + F dMR/ds``: the strut rate ``k`` [N/m] through the motion ratio
    squared plus the geometric term of the force turning with the linkage
    (``motion_ratio_slope`` = ``dMR/ds`` [1/m])."""
    return strut_rate * motion_ratio ** 2 + force * motion_ratio_slope


def ride_frequency(wheel_rate: float, tire_rate: float, mass: float) -> tuple[float, float]:
    """(series rate [N/m], frequency [Hz]) of a mass ``mass`` [kg] on the wheel rate ``wheel_rate``
    and the tyre's vertical rate ``tire_rate`` [N/m] in series, ``k = k_w k_t / (k_w + k_t)``,
    ``f = sqrt(k / m) / (2 pi)``: one corner, uncoupled (no pitch or heave coupling with the
    other axle, the unsprung mass neglected: its own mode is an order of magnitude higher)."""
    k = wheel_rate * tire_rate / (wheel_rate + tire_rate)
    return k, math.sqrt(k / mass) / (2.0 * math.pi)


def static_report(strut: HydroStrut, motion_ratio: float | None = None, *, force: float | None = None,
                  motion_ratio_slope: float = 0.0) -> dict:
    """The strut at rest at its design position, levelled to hold ``force`` [N] (default its
    design-state force :attr:`~HydroStrut.static_force`; in a vehicle, its own static strut load),
    isothermal: pressures [Pa], gas volumes [m^3], gas temperature [K], the force held and the
    design-state force [N], the oil added since the design state [m^3], the gas-spring stiffness
    isothermal and adiabatic [N/m] (what the models run), the oil column's stiffness and the
    adiabatic stiffness with it in series [N/m] (the real strut's; the models leave the oil out)
    and, given the motion ratio (strut compression per wheel travel) and its travel derivative
    ``motion_ratio_slope`` [1/m], the wheel rates (:func:`corner_rate`) [N/m].  Keys documented in
    ``docs/hydropneumatic.md``."""
    lv = strut.levelled(force)
    F = lv["force"]
    k_iso, k_ad = strut.stiffness(1.0, F), strut.stiffness(strut.gamma, F)
    k_oil = strut.bulk_modulus * strut.piston_area ** 2 / strut.cylinder_oil_volume
    out = {"piston_pressure_pa": lv["p_gas_p"], "piston_gas_volume_m3": lv["V_gas_p"],
           "annulus_pressure_pa": lv["p_gas_a"] if strut.double_acting else None,
           "annulus_gas_volume_m3": lv["V_gas_a"] if strut.double_acting else None,
           "gas_temperature_k": strut.wall_temperature, "static_force_n": F,
           "design_force_n": strut.static_force, "oil_added_m3": lv["oil"],
           "stiffness_isothermal_n_per_m": k_iso, "stiffness_adiabatic_n_per_m": k_ad,
           "oil_column_stiffness_n_per_m": k_oil,
           "stiffness_adiabatic_with_oil_n_per_m": k_ad * k_oil / (k_ad + k_oil)}
    if motion_ratio is not None:
        out["geometric_wheel_rate_n_per_m"] = F * motion_ratio_slope
        out["wheel_rate_isothermal_n_per_m"] = corner_rate(k_iso, F, motion_ratio, motion_ratio_slope)
        out["wheel_rate_adiabatic_n_per_m"] = corner_rate(k_ad, F, motion_ratio, motion_ratio_slope)
    return out


def _as_float(value, source: str, dotted: str) -> float:
    """``float(value)``; an integer beyond the float range (a 400-digit TOML integer) is a typed error."""
    try:
        return float(value)
    except OverflowError:
        raise InvalidValueError(source, dotted, f"<an integer of about {int(value.bit_length() * 0.30103) + 1} digits>",
                                "too large a number (SI)") from None


#: the SI unit of each orifice-block parameter
ORIFICE_UNITS = {"bump_area": "m^2", "rebound_area": "m^2", "bump_valve_area": "m^2", "rebound_valve_area": "m^2",
                 "bump_cracking_pressure": "Pa", "rebound_cracking_pressure": "Pa"}


def _value(value, si_unit: str, source: str, dotted: str) -> float:
    """A strut-table value in SI: a number (SI) or a string with its unit (``"30 bar"``,
    ``"1.4 l"``, ``"45 mm^2"``; a temperature in ``K``).  A unit of another dimension than the
    field's SI unit, an unknown one or text that is not a number is a typed one-line error."""
    if isinstance(value, bool) or not isinstance(value, (int, float, str)):
        raise InvalidValueError(source, dotted, value, f"a number (SI: {si_unit}) or a string with a unit")
    if not isinstance(value, str):
        return _as_float(value, source, dotted)
    shown = value if len(value) <= 60 else value[:57] + "..."
    try:
        number, unit = split_quantity(value)
    except ValueError:
        raise InvalidValueError(source, dotted, shown, f"expected a number, optionally with a unit: '1.5 {si_unit}'") \
            from None
    if si_unit == "K":                  # the unit parser has no temperature dimension: kelvin only
        if unit not in ("", "K"):
            raise UnitError(source, dotted, shown, "a temperature: a number in K, e.g. '293.15 K'")
        return number
    try:
        return quantity_si(value, parse_unit(si_unit).dim, si_unit)
    except ValueError as exc:
        raise UnitError(source, dotted, shown, str(exc)) from None


def strut_from_dict(data: dict, static_force: float, source: str = "<strut>",
                    prefix: str = "front_suspension.strut", check_load: bool = True) -> HydroStrut:
    """A :class:`HydroStrut` from a vehicle file's ``[front_suspension.strut]`` table
    (``piston_orifice`` and ``annulus_orifice`` sub-tables) with its design state at
    ``static_force`` [N].  Each value is a number in SI or a string with its unit (``"30 bar"``,
    ``"1.4 l"``, ``"45 mm^2"``, ``"0.9 l/min"``).  ``check_load=False`` leaves out the check that
    the strut holds ``static_force`` (:meth:`HydroStrut.check_load`): the vehicle loader checks
    the vehicle's own static strut load instead."""
    known = {f.name for f in fields(HydroStrut)} - {"source", "field_prefix", "static_force", "check_design_load"}
    kw = {}
    for key, value in data.items():
        if key == "type":
            continue
        if key not in known:
            raise InvalidValueError(source, f"{prefix}.{key}", value, f"not a strut parameter; known: {sorted(known)}")
        if key in ("piston_orifice", "annulus_orifice"):
            if not isinstance(value, dict):
                raise InvalidValueError(source, f"{prefix}.{key}", value, "expected a table of orifice parameters")
            okeys = {f.name for f in fields(OrificeBlock)}
            for k in value:
                if k not in okeys:
                    raise InvalidValueError(source, f"{prefix}.{key}.{k}", value[k],
                                            f"not an orifice parameter; known: {sorted(okeys)}")
            missing = [k for k in ("bump_area", "rebound_area") if k not in value]
            if missing:
                raise InvalidValueError(source, f"{prefix}.{key}.{missing[0]}", None, "required (m^2)")
            value = OrificeBlock(**{k: _value(v, ORIFICE_UNITS[k], source, f"{prefix}.{key}.{k}")
                                    for k, v in value.items()})
        elif key in ("double_acting", "levelling"):
            if not isinstance(value, bool):
                raise InvalidValueError(source, f"{prefix}.{key}", value, "true or false")
        else:
            value = _value(value, PARAMETER_DOCS[key][0], source, f"{prefix}.{key}")
        kw[key] = value
    for req in ("piston_diameter", "double_acting", "precharge_pressure", "precharge_temperature",
                "accumulator_volume", "piston_orifice"):
        if req not in kw:
            raise InvalidValueError(source, f"{prefix}.{req}", None, "required for a hydro-pneumatic strut")
    kw.setdefault("rod_diameter", 0.0)
    if static_force <= 0:
        raise GeometryError(source, prefix, static_force, "the strut must carry a compressive static load")
    return HydroStrut(static_force=float(static_force), source=source, field_prefix=prefix,
                      check_design_load=check_load, **kw)


def _from_table(data: dict, static_force: float, base_dir, source: str, prefix: str, check_load: bool = True):
    return strut_from_dict(data, static_force, source=source, prefix=prefix, check_load=check_load)


from .strut_types import register as _register  # noqa: E402  (the registry sits beside this module)

_register("hydropneumatic", _from_table, "the physics strut: gas springs, orifices, levelling, seal friction, "
                                         "end stops (this module)")
