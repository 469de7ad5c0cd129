"""The hydro-pneumatic strut's parameters as a value (:class:`HydroStrut`, its orifice blocks
:class:`OrificeBlock`): validation, the design state, levelling to a load, the packed vector of the
compiled law.  The model, units and sign conventions: :mod:`offhighway.suspension.hydropneumatic`."""

from __future__ import annotations

import math
from dataclasses import dataclass, field, fields
from typing import Any, NoReturn

import numpy as np
from numpy.typing import NDArray

from ..errors import GeometryError, InvalidValueError
from .hydro_tables import N_PARAMS, ORIFICE_RANGES, PARAMETER_DOCS, PARAMETER_RANGES, S


@dataclass(frozen=True)
class OrificeBlock:
    """The valves between one cylinder chamber and its accumulator (areas [m^2], pressures [Pa])."""

    bump_area: float
    rebound_area: float
    bump_valve_area: float = 0.0
    bump_cracking_pressure: float = 1e7
    rebound_valve_area: float = 0.0
    rebound_cracking_pressure: float = 1e7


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

    def __post_init__(self) -> None:
        self.validate()

    # ------------------------------------------------------------------ checks
    def _bad(self, name: str, value: object, what: str) -> NoReturn:
        raise InvalidValueError(self.source, f"{self.field_prefix}.{name}", value, what)

    def _number(self, name: str, value: object, strict: bool, what: str | None = None) -> None:
        """``value`` (of field ``name``) must be a finite real number, > 0 when ``strict`` else >= 0."""
        ok = (
            isinstance(value, (int, float))
            and not isinstance(value, bool)
            and math.isfinite(value)
            and (value > 0 if strict else value >= 0)
        )
        if not ok:
            self._bad(name, value, what or f"must be a finite number {'>' if strict else '>='} 0 (SI)")

    def validate(self) -> None:
        """Typed errors naming the field and the value for every parameter out of range, and for
        designs that cannot hold the static load within the stroke."""
        positive = (
            "piston_diameter",
            "precharge_pressure",
            "precharge_temperature",
            "accumulator_volume",
            "thermal_time_constant",
            "wall_temperature",
            "oil_density",
            "discharge_coefficient",
            "transition_pressure",
            "valve_opening_width",
            "direction_blend_pressure",
            "bulk_modulus",
            "cylinder_oil_volume",
            "stribeck_velocity",
            "friction_smoothing_velocity",
            "bump_stroke",
            "rebound_stroke",
            "end_stop_rate",
            "static_force",
        )
        for name in positive + ("gamma",):
            self._number(name, getattr(self, name), strict=True)
        for name in (
            "coulomb_friction",
            "breakaway_friction",
            "viscous_friction",
            "levelling_dead_band",
            "levelling_hysteresis_band",
            "levelling_delay",
            "pump_flow",
            "drain_flow",
            "rod_diameter",
            "annulus_precharge_pressure",
            "annulus_accumulator_volume",
            "annulus_design_pressure",
        ):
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
            self._bad(
                "breakaway_friction",
                self.breakaway_friction,
                f"the breakaway (static) friction must be >= the Coulomb friction {self.coulomb_friction} N",
            )
        if self.levelling_hysteresis_band > self.levelling_dead_band:
            self._bad(
                "levelling_hysteresis_band",
                self.levelling_hysteresis_band,
                f"must be <= the dead band {self.levelling_dead_band} m (the valve stops inside it)",
            )
        self._check_orifice(self.piston_orifice, "piston_orifice")
        if self.double_acting:
            if not 0.0 < self.rod_diameter < self.piston_diameter:
                self._bad(
                    "rod_diameter",
                    self.rod_diameter,
                    f"a double-acting strut needs 0 < rod diameter < piston diameter {self.piston_diameter} m",
                )
            for name in ("annulus_precharge_pressure", "annulus_accumulator_volume", "annulus_design_pressure"):
                self._number(
                    name, getattr(self, name), strict=True, what="a double-acting strut needs a finite value > 0 (SI)"
                )
            if self.annulus_orifice is None:
                self._bad("annulus_orifice", None, "a double-acting strut needs its annulus orifice block")
            self._check_orifice(self.annulus_orifice, "annulus_orifice")
        elif self.rod_diameter >= self.piston_diameter:
            self._bad(
                "rod_diameter", self.rod_diameter, f"must be smaller than the piston diameter {self.piston_diameter} m"
            )
        if self.check_design_load:
            self.check_load(self.static_force)
        d = self.design()
        if self.double_acting:
            if d["p_gas_a"] <= self.annulus_precharge_pressure:
                self._bad(
                    "annulus_precharge_pressure",
                    self.annulus_precharge_pressure,
                    f"at or above the annulus design pressure {self.annulus_design_pressure / 1e5:.2f} bar: "
                    "the annulus accumulator would bottom",
                )
            if d["V_gas_a"] - self.annulus_area * self.rebound_stroke <= 0.05 * d["V_gas_a"]:
                self._bad(
                    "annulus_accumulator_volume",
                    self.annulus_accumulator_volume,
                    "the rebound stroke would exhaust the annulus accumulator's gas",
                )

    def _check_orifice(self, ob: OrificeBlock, name: str) -> None:
        for f in fields(OrificeBlock):
            v = getattr(ob, f.name)
            self._number(f"{name}.{f.name}", v, strict=f.name in ("bump_area", "rebound_area"))
            low, high = ORIFICE_RANGES[f.name]
            if not low <= v <= high:
                self._bad(f"{name}.{f.name}", v, f"outside the physical range {low:g} .. {high:g} (SI: m^2, Pa)")

    # ------------------------------------------------------------------ geometry and design state
    @property
    def piston_area(self) -> float:
        return math.pi * self.piston_diameter**2 / 4.0

    @property
    def annulus_area(self) -> float:
        return math.pi * (self.piston_diameter**2 - self.rod_diameter**2) / 4.0 if self.double_acting else 0.0

    def design(self) -> dict[str, float]:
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

    def levelled(self, force: float | None = None) -> dict[str, float]:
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
            self._bad(
                "precharge_pressure",
                self.precharge_pressure,
                f"above the static piston-side pressure {lv['p_gas_p'] / 1e5:.2f} bar needed to hold "
                f"{held}: the accumulator's membrane would bottom (lower the precharge)",
            )
        if not self._gas_left_at_bump(lv):
            self._bad(
                "accumulator_volume",
                self.accumulator_volume,
                f"the bump stroke {self.bump_stroke} m displaces "
                f"{self.piston_area * self.bump_stroke * 1e3:.3f} l of the {lv['V_gas_p'] * 1e3:.3f} l of gas "
                f"levelled to hold {held}: the gas would be exhausted",
            )

    def _gas_left_at_bump(self, lv: dict[str, float]) -> bool:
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
        k = exponent * d["p_gas_p"] * self.piston_area**2 / d["V_gas_p"]
        if self.double_acting:
            k += exponent * d["p_gas_a"] * self.annulus_area**2 / d["V_gas_a"]
        return k

    def annotate_result(self, result: Any, vehicle: Any, strut_states: Any = None) -> None:
        """What this law adds to a finished run's meta (:mod:`.strut_types`): nothing."""

    def files(self) -> dict[str, str]:
        """The files this strut's table names, key -> resolved path (:mod:`.strut_types`): none."""
        return {}

    def packed(self) -> NDArray[np.float64]:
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

    def initial_state(self, force: float | None = None) -> NDArray[np.float64]:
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
            raise GeometryError(
                self.source,
                self.field_prefix,
                force,
                f"a static strut force of {force:.0f} N needs a piston-side pressure of "
                f"{p_p / 1e5:.2f} bar, not above the precharge {self.precharge_pressure / 1e5:.2f} "
                "bar: the accumulator would bottom (the levelling cannot hold this load)",
            )
        if not self._gas_left_at_bump(lv):
            raise GeometryError(
                self.source,
                self.field_prefix,
                force,
                f"levelled to hold {force:.0f} N the piston-side gas would be exhausted by the "
                "bump stroke (a larger accumulator or a lower precharge is needed)",
            )
        return float(lv["oil"])


# ---------------------------------------------------------------------- levelling controller
def levelling_params(strut: HydroStrut) -> NDArray[np.float64]:
    """The controller's parameters: (enabled, dead band [m], hysteresis band [m], delay [s], pump
    flow, drain flow [m^3/s])."""
    return np.array(
        [
            float(strut.levelling),
            strut.levelling_dead_band,
            strut.levelling_hysteresis_band,
            strut.levelling_delay,
            strut.pump_flow,
            strut.drain_flow,
        ]
    )
