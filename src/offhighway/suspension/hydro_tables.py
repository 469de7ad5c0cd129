"""The hydro-pneumatic strut's tables: its states, every parameter with its unit, meaning and
physical range, the packed parameter slots the compiled law reads, its extra outputs and the
levelling valve's modes (the law itself: :mod:`offhighway.suspension.hydropneumatic`)."""

from __future__ import annotations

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
    "thermal_time_constant": (
        "s",
        "gas-to-wall heat transfer time constant",
        "1-10 s without foam (Pourmovahed and Otis 1990), longer with elastomeric foam",
    ),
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
    "end_stop_rate": (
        "N/m",
        "stiffness of the bump and rebound stops beyond the strokes (elastic buffer)",
        "1-5e6 N/m (polyurethane buffer)",
    ),
    "levelling": ("-", "ride-height control on", "true"),
    "levelling_dead_band": ("m", "strut compression error that starts the levelling", "5-15 mm"),
    "levelling_hysteresis_band": ("m", "error below which the levelling stops", "2-5 mm"),
    "levelling_delay": ("s", "how long the error must persist before the valve opens", "0.5-3 s"),
    "pump_flow": ("m^3/s", "levelling fill flow into the cylinder", "0.5-2 l/min"),
    "drain_flow": ("m^3/s", "levelling drain flow out of the cylinder", "0.5-2 l/min"),
    "piston_orifice": (
        "table",
        "orifice block piston side: bump_area, rebound_area [m^2], bump_/rebound_valve_area "
        "[m^2], bump_/rebound_cracking_pressure [Pa]",
        "areas 2-8e-5 m^2, cracking 15-40 bar",
    ),
    "annulus_orifice": ("table", "orifice block annulus side (same keys)", "areas 3-10e-5 m^2"),
}

# ---- packed parameter slots (the compiled kernel's view) ---------------------------------
_SLOTS = (
    "A_P",
    "A_A",
    "DOUBLE",
    "GAMMA",
    "TAU",
    "T_WALL",
    "MR_P",
    "VG_P",
    "MR_A",
    "VG_A",  # m R and design gas volume, each side
    "RHO",
    "CD",
    "DPT",
    "P_AB",
    "P_AR",
    "P_CVB_P",
    "P_CVB_A",
    "P_CVR_P",
    "P_CVR_A",  # piston orifice block
    "A_AB",
    "A_AR",
    "A_CVB_P",
    "A_CVB_A",
    "A_CVR_P",
    "A_CVR_A",  # annulus orifice block
    "CV_W",
    "DIR_DP",
    "F_C",
    "F_S",
    "V_ST",
    "C_V",
    "V_EPS",
    "X_BUMP",
    "X_REB",
    "K_STOP",
)
S = {name: i for i, name in enumerate(_SLOTS)}
N_PARAMS = len(_SLOTS)
#: the slots as integer constants for the compiled kernels
(
    I_A_P,
    I_A_A,
    I_DOUBLE,
    I_GAMMA,
    I_TAU,
    I_T_WALL,
    I_MR_P,
    I_VG_P,
    I_MR_A,
    I_VG_A,
    I_RHO,
    I_CD,
    I_DPT,
    I_P_AB,
    I_P_AR,
    I_P_CVB_P,
    I_P_CVB_A,
    I_P_CVR_P,
    I_P_CVR_A,
    I_A_AB,
    I_A_AR,
    I_A_CVB_P,
    I_A_CVB_A,
    I_A_CVR_P,
    I_A_CVR_A,
    I_CV_W,
    I_DIR_DP,
    I_F_C,
    I_F_S,
    I_V_ST,
    I_C_V,
    I_V_EPS,
    I_X_BUMP,
    I_X_REB,
    I_K_STOP,
) = range(N_PARAMS)
#: the kernel's extra outputs (:func:`strut_eval`), in order
OUTPUTS = ("p_cyl", "p_gas_p", "V_gas_p", "p_ann", "p_gas_a", "V_gas_a", "friction", "Q_p", "Q_a", "end_stop")
N_OUT = len(OUTPUTS)


#: physical range (low, high) [SI, inclusive] of each numeric parameter, far wider than any vehicle
#: strut's: the bounds keep the design arithmetic and the kernel finite for absurd input (a 1e154 m
#: piston squares to an overflow, a 1e-300 K precharge divides to one).  Listed in the vehicle-file
#: reference (docs/vehicle-file.md); ``gamma`` has its own check (1 .. 1.7)
PARAMETER_RANGES: dict[str, tuple[float, float]] = {
    "piston_diameter": (1e-3, 1.0),
    "rod_diameter": (0.0, 1.0),
    "precharge_pressure": (1e3, 1e9),
    "precharge_temperature": (100.0, 2000.0),
    "accumulator_volume": (1e-7, 1.0),
    "annulus_precharge_pressure": (0.0, 1e9),
    "annulus_accumulator_volume": (0.0, 1.0),
    "annulus_design_pressure": (0.0, 1e9),
    "gamma": (1.0, 1.7),
    "thermal_time_constant": (1e-4, 1e8),
    "wall_temperature": (100.0, 2000.0),
    "oil_density": (100.0, 5000.0),
    "discharge_coefficient": (0.01, 1.0),
    "transition_pressure": (1.0, 1e8),
    "valve_opening_width": (1.0, 1e9),
    "direction_blend_pressure": (1.0, 1e8),
    "bulk_modulus": (1e6, 1e11),
    "cylinder_oil_volume": (1e-8, 1.0),
    "coulomb_friction": (0.0, 1e6),
    "breakaway_friction": (0.0, 1e6),
    "stribeck_velocity": (1e-6, 10.0),
    "viscous_friction": (0.0, 1e7),
    "friction_smoothing_velocity": (1e-7, 1.0),
    "bump_stroke": (1e-4, 10.0),
    "rebound_stroke": (1e-4, 10.0),
    "end_stop_rate": (1e2, 1e10),
    "levelling_dead_band": (0.0, 1.0),
    "levelling_hysteresis_band": (0.0, 1.0),
    "levelling_delay": (0.0, 1e5),
    "pump_flow": (0.0, 1.0),
    "drain_flow": (0.0, 1.0),
    "static_force": (0.0, 1e8),
}
#: the same for an orifice block's parameters (areas [m^2], pressures [Pa])
ORIFICE_RANGES: dict[str, tuple[float, float]] = {
    "bump_area": (1e-10, 1.0),
    "rebound_area": (1e-10, 1.0),
    "bump_valve_area": (0.0, 1.0),
    "rebound_valve_area": (0.0, 1.0),
    "bump_cracking_pressure": (0.0, 1e9),
    "rebound_cracking_pressure": (0.0, 1e9),
}

#: levelling valve modes
LEVEL_OFF, LEVEL_FILL, LEVEL_DRAIN = 0.0, 1.0, -1.0
