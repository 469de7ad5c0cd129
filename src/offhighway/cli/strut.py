"""``offhighway strut show|test``: the hydro-pneumatic strut of a vehicle file on its own.

* ``show [--vehicle F] [--json [OUT]]`` -- the strut levelled under the vehicle's own static load
  (pressures, gas volumes, temperature, static force, stiffness isothermal/adiabatic, the oil
  column's, the wheel rates the models run, the front corner's ride frequency with the tyre in
  series);
* ``test [--vehicle F] --stroke-amplitude A --frequencies f1,f2,... [--json OUT] [--plot fig.png]``
  -- the strut rig's sine test (:func:`offhighway.suspension.strut_rig.sine_test`).

The vehicle defaults to the bundled default tractor, as on every verb; it has no strut, so a
run without ``--vehicle`` says so in one line (``--vehicle hydro``: the bundled strut tractor).
"""

from __future__ import annotations


def register(sub) -> None:
    from . import args as ca
    from .output import json_option

    p = sub.add_parser("strut", help="the hydro-pneumatic strut alone: design state, sine test rig")
    ssub = p.add_subparsers(dest="strut_command", metavar="ACTION")
    show = ssub.add_parser(
        "show", help="the strut levelled under the vehicle's static load: pressures, rates, ride frequency"
    )
    ca.vehicle_option(show)
    json_option(show, "the strut's design state")
    show.set_defaults(func=_show)
    test = ssub.add_parser("test", help="displacement-driven sine test: dynamic stiffness, loss angle, loops")
    ca.vehicle_option(test)
    test.add_argument(
        "--stroke-amplitude",
        type=ca.real(0.0, 1.0, unit="m", low_open=True),
        required=True,
        metavar="A",
        help="sine amplitude [m], in (0, 1]",
    )
    test.add_argument(
        "--frequencies",
        required=True,
        metavar="F1,F2,...",
        type=ca.real_list(0.0, 100.0, unit="Hz", low_open=True, max_items=50),
        help="frequencies [Hz], comma-separated, each in (0, 100], at most 50",
    )
    json_option(test, "the test's results")
    test.add_argument(
        "--plot",
        metavar="PNG",
        default=None,
        type=ca.output_file(("png",)),
        help="force-displacement and force-velocity loops (PNG)",
    )
    test.set_defaults(func=_test)
    p.set_defaults(func=lambda args: (p.print_help(), 2)[1])


def strut_of(vehicle_file):
    """(vehicle, its strut); a typed error if the file has no hydro-pneumatic strut."""
    from ..errors import InvalidValueError
    from ..vehicle import load_vehicle

    veh = load_vehicle(vehicle_file)
    if veh.front_suspension.strut is None:
        raise InvalidValueError(
            veh.source,
            "front_suspension.strut",
            None,
            f"{veh.name} has no hydro-pneumatic front strut (no [front_suspension.strut] "
            "table); give --vehicle hydro or a vehicle file with one",
        )
    return veh, veh.front_suspension.strut


def design_report(vehicle) -> dict:
    """The vehicle's strut at rest, levelled under the vehicle's own static load
    (:func:`~offhighway.vehicle.strut_load.static_strut_load`: the equilibrium's front-corner load,
    added masses included, over the motion ratio): the strut's
    :func:`~offhighway.suspension.hydropneumatic.static_report` there; the wheel rate the models
    run (:func:`~offhighway.suspension.hydropneumatic.corner_rate`, with the motion ratio and its
    travel derivative from the real-time model's K&C tables, the lookup its right-hand side makes);
    the front tyre's vertical rate at its static load; and the front corner's ride frequency with
    the tyre in series, uncoupled (:func:`~offhighway.suspension.hydropneumatic.ride_frequency`,
    the sprung corner mass ``Fz_susp_f_corner / g``, the adiabatic wheel rate).  Keys documented
    in ``docs/hydropneumatic.md``."""
    from ..realtime.params import default_kc
    from ..suspension.hydropneumatic import ride_frequency, static_report
    from ..vehicle.equilibrium import equilibrium
    from ..vehicle.strut_load import static_strut_load

    eq = equilibrium(vehicle)
    load = static_strut_load(vehicle, eq)
    rate, slope, _ = default_kc(vehicle).evaluate("left", "damper_rate", 0.0, 0.0)
    mr, mr_slope = -float(rate), -float(slope)
    rep = static_report(vehicle.front_suspension.strut, mr, force=load.force, motion_ratio_slope=mr_slope)
    g = vehicle.geometry["g"]
    mass = load.corner_load / g
    k_tire = _tire_rate(vehicle, eq.refined["Fz_tire_f"])
    k_ride, f_ride = ride_frequency(rep["wheel_rate_adiabatic_n_per_m"], k_tire, mass)
    return {
        "motion_ratio": mr,
        "motion_ratio_slope_per_m": mr_slope,
        "front_corner_load_n": load.corner_load,
        **rep,
        "sprung_corner_mass_kg": mass,
        "tire_rate_n_per_m": k_tire,
        "ride_rate_n_per_m": k_ride,
        "ride_frequency_hz": f_ride,
    }


def _tire_rate(vehicle, load: float) -> float:
    """The front tyre's vertical rate [N/m] at its static load ``load`` [N]: the slope of the
    vertical model the models use (its load curve's tangent; the stiffness for a linear tyre)."""
    vert = vehicle.tire("front").vertical
    rho = float(vert.static_deflection(load))
    h = 1e-5
    return float((vert.spring_force(rho + h) - vert.spring_force(rho - h)) / (2 * h))


def _show(args) -> int:
    from .output import emit_json

    veh, _strut = strut_of(args.vehicle)
    rep = design_report(veh)
    if args.json is not None:
        emit_json({"vehicle": veh.source, "strut": rep}, args.json)
        return 0
    print(
        f"{veh.name}: hydro-pneumatic front strut levelled under the vehicle's static load "
        f"(design position, at rest, {rep['gas_temperature_k']:.1f} K)"
    )
    print(
        f"  static force {rep['static_force_n']:.0f} N (front corner load {rep['front_corner_load_n']:.0f} N "
        f"over the motion ratio {rep['motion_ratio']:.3f}); piston side {rep['piston_pressure_pa'] / 1e5:.2f} bar, "
        f"gas {rep['piston_gas_volume_m3'] * 1e3:.3f} l"
    )
    if rep["annulus_pressure_pa"] is not None:
        print(f"  annulus {rep['annulus_pressure_pa'] / 1e5:.2f} bar, gas {rep['annulus_gas_volume_m3'] * 1e3:.3f} l")
    print(
        f"  linear stand-in spring: {rep['design_force_n']:.0f} N at the design length, the strut's design-state "
        f"reference (not its load); the levelling has added {rep['oil_added_m3'] * 1e3:.3f} l of oil to it"
    )
    print(
        f"  gas spring: isothermal {rep['stiffness_isothermal_n_per_m'] / 1e3:.1f} kN/m, adiabatic "
        f"{rep['stiffness_adiabatic_n_per_m'] / 1e3:.1f} kN/m (as the models run it; with the oil column's "
        f"{rep['oil_column_stiffness_n_per_m'] / 1e6:.1f} MN/m in series, which they leave out: "
        f"{rep['stiffness_adiabatic_with_oil_n_per_m'] / 1e3:.1f} kN/m adiabatic)"
    )
    print(
        f"  wheel rate, as the models run it (MR^2 k + F dMR/ds, MR {rep['motion_ratio']:.3f}, dMR/ds "
        f"{rep['motion_ratio_slope_per_m']:.3f} 1/m): adiabatic {rep['wheel_rate_adiabatic_n_per_m'] / 1e3:.1f} kN/m, "
        f"isothermal {rep['wheel_rate_isothermal_n_per_m'] / 1e3:.1f} kN/m "
        f"(geometric term {rep['geometric_wheel_rate_n_per_m'] / 1e3:.2f} kN/m)"
    )
    print(
        f"  front corner ride frequency, tyre in series, uncoupled: {rep['ride_frequency_hz']:.2f} Hz "
        f"(sprung corner mass {rep['sprung_corner_mass_kg']:.0f} kg; adiabatic wheel rate with the tyre's "
        f"{rep['tire_rate_n_per_m'] / 1e3:.0f} kN/m in series: {rep['ride_rate_n_per_m'] / 1e3:.1f} kN/m)"
    )
    return 0


def _test(args) -> int:
    from ..fileio import atomic_write_bytes
    from ..htmlpage import loops_png
    from ..suspension.strut_rig import sine_test
    from .output import emit_json, wrote

    veh, strut = strut_of(args.vehicle)
    freqs = args.frequencies
    res = sine_test(strut, args.stroke_amplitude, freqs)
    if args.plot:
        atomic_write_bytes(args.plot, loops_png([("", res, "-")], f"{veh.name}: hydro-pneumatic strut, sine test"))
        wrote(args.plot)
    if args.json is not None:
        emit_json({"vehicle": veh.source, "results": [r.to_dict() for r in res]}, args.json)
        return 0
    print(f"{veh.name}: strut sine test, amplitude {args.stroke_amplitude * 1e3:g} mm")
    print("  f [Hz]   |K*| [kN/m]   loss angle [deg]   c_eq [kN s/m]   peak p_cyl [bar]   T gas [K]")
    for r in res:
        lo, hi = r.gas_temperature_range
        print(
            f"  {r.frequency:6.2f}   {r.dynamic_stiffness / 1e3:11.1f}   {r.loss_angle * 57.29578:16.2f}"
            f"   {r.equivalent_damping / 1e3:13.2f}   {r.peak_cylinder_pressure / 1e5:16.1f}   {lo:.1f}-{hi:.1f}"
        )
    return 0
