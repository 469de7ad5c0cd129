"""The hydro-pneumatic strut's static report: its rate at the wheel as the models run it, the
ride frequency with the tyre in series, and the design-state summary (``offhighway strut``).
Units and the model: :mod:`offhighway.suspension.hydropneumatic`."""

from __future__ import annotations

import math

from .hydro_strut import HydroStrut


def corner_rate(strut_rate: float, force: float, motion_ratio: float, motion_ratio_slope: float) -> float:
    """The strut's rate at the wheel [N/m] as the vehicle models run it.  The strut force ``F``
    [N] (push-apart +) acts on the wheel travel ``s`` [m] (bump +) through the strut length's
    travel derivative ``dL/ds = -MR`` (``motion_ratio``, strut compression per wheel travel), so
    the travel's generalised force is ``-F MR`` and its stiffness
    ``d(F MR)/ds = k MR^2 + F dMR/ds``: the strut rate ``k`` [N/m] through the motion ratio
    squared plus the geometric term of the force turning with the linkage
    (``motion_ratio_slope`` = ``dMR/ds`` [1/m])."""
    return strut_rate * motion_ratio**2 + force * motion_ratio_slope


def ride_frequency(wheel_rate: float, tire_rate: float, mass: float) -> tuple[float, float]:
    """(series rate [N/m], frequency [Hz]) of a mass ``mass`` [kg] on the wheel rate ``wheel_rate``
    and the tyre's vertical rate ``tire_rate`` [N/m] in series, ``k = k_w k_t / (k_w + k_t)``,
    ``f = sqrt(k / m) / (2 pi)``: one corner, uncoupled (no pitch or heave coupling with the
    other axle, the unsprung mass neglected: its own mode is an order of magnitude higher)."""
    k = wheel_rate * tire_rate / (wheel_rate + tire_rate)
    return k, math.sqrt(k / mass) / (2.0 * math.pi)


def static_report(
    strut: HydroStrut, motion_ratio: float | None = None, *, force: float | None = None, motion_ratio_slope: float = 0.0
) -> dict[str, float | None]:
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
    k_oil = strut.bulk_modulus * strut.piston_area**2 / strut.cylinder_oil_volume
    out = {
        "piston_pressure_pa": lv["p_gas_p"],
        "piston_gas_volume_m3": lv["V_gas_p"],
        "annulus_pressure_pa": lv["p_gas_a"] if strut.double_acting else None,
        "annulus_gas_volume_m3": lv["V_gas_a"] if strut.double_acting else None,
        "gas_temperature_k": strut.wall_temperature,
        "static_force_n": F,
        "design_force_n": strut.static_force,
        "oil_added_m3": lv["oil"],
        "stiffness_isothermal_n_per_m": k_iso,
        "stiffness_adiabatic_n_per_m": k_ad,
        "oil_column_stiffness_n_per_m": k_oil,
        "stiffness_adiabatic_with_oil_n_per_m": k_ad * k_oil / (k_ad + k_oil),
    }
    if motion_ratio is not None:
        out["geometric_wheel_rate_n_per_m"] = F * motion_ratio_slope
        out["wheel_rate_isothermal_n_per_m"] = corner_rate(k_iso, F, motion_ratio, motion_ratio_slope)
        out["wheel_rate_adiabatic_n_per_m"] = corner_rate(k_ad, F, motion_ratio, motion_ratio_slope)
    return out
