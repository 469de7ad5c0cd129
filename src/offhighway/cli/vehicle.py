"""``offhighway vehicle show [--vehicle F] [--json [OUT]]``, ``offhighway vehicle schema``,
``offhighway vehicle derive BASE [--set KEY=VALUE ...] [--add-mass NAME,m,x,y,z[,Ixx,Iyy,Izz] ...]
--out F``."""

from __future__ import annotations

import sys

import numpy as np

from . import args as ca
from .output import emit_json, json_option, wrote


def register(sub) -> None:
    p = sub.add_parser("vehicle", help="inspect a vehicle file")
    vsub = p.add_subparsers(dest="vehicle_command", metavar="ACTION")
    show = vsub.add_parser(
        "show",
        help="validated parameters and static equilibrium (the reference study's eqs 3.1-3.12, docs/equilibrium.md)",
    )
    ca.vehicle_option(show)
    json_option(show, "the parameters and the equilibrium")
    show.set_defaults(func=_show)
    derive = vsub.add_parser(
        "derive",
        help="write a variant of a vehicle: changed keys, added masses",
        description="Write BASE with dotted vehicle-file keys changed (--set) and masses "
        "added to its [[added_masses]] (--add-mass) as a new vehicle file: "
        "Vehicle.with_changes(...).with_masses(...).save(OUT).",
    )
    derive.add_argument(
        "base", metavar="BASE", type=ca.vehicle, help="vehicle file or bundled name (default, hydro, mcpherson)"
    )
    derive.add_argument(
        "--set",
        metavar="KEY=VALUE",
        dest="changes",
        action="append",
        default=[],
        type=ca.key_value,
        help="a dotted vehicle-file key and its value (a number, or a string such as '250 N/mm'); repeatable",
    )
    derive.add_argument(
        "--add-mass",
        metavar="NAME,m,x,y,z[,Ixx,Iyy,Izz]",
        dest="masses",
        action="append",
        default=[],
        type=ca.added_mass,
        help="a mass [kg] at (x, y = 0, z) [m, chassis frame], its principal inertia about its "
        "own CoG [kg m^2] optional; repeatable",
    )
    derive.add_argument(
        "--out", metavar="F", required=True, type=ca.output_file(("toml",)), help="the vehicle file to write (.toml)"
    )
    json_option(derive, "the variant's summary")
    derive.set_defaults(func=_derive)
    schema = vsub.add_parser("schema", help="print the vehicle-file reference (Markdown)")
    schema.set_defaults(func=_schema)
    p.set_defaults(func=lambda args: (p.print_help(), 2)[1])


def _schema(args) -> int:
    from ..vehicle.schema import describe_markdown

    sys.stdout.write(describe_markdown())
    return 0


def _derive(args) -> int:
    from ..vehicle.loader import load_vehicle

    base = load_vehicle(args.base)
    veh = base.with_changes(dict(args.changes)) if args.changes else base
    if args.masses:
        veh = veh.with_masses(args.masses)
    path = veh.save(args.out)
    wrote(path)
    doc = {
        "vehicle": {"name": veh.name, "source": str(path), "total_mass_kg": float(veh.total_mass)},
        "base": base.source,
        "changes": dict(args.changes),
        "added_masses": [m["name"] for m in args.masses],
    }
    if args.json is not None:
        emit_json(doc, args.json)
        return 0
    print(
        f"{path}: {veh.name}, derived from {base.source}: {len(args.changes)} change(s), "
        f"{len(args.masses)} added mass(es); total mass {veh.total_mass:.1f} kg"
    )
    return 0


#: the equilibrium's whole-vehicle block, key -> unit suffix of its JSON key
_VEHICLE_UNITS = {"mass": "kg", "cog": "m", "inertia": "kg_m2", "front_load_share": None}


def _with_units(block: dict, units: dict) -> dict:
    """``block`` with each key of ``units`` renamed ``key_unit`` (None: a ratio, kept as named)."""
    return {(f"{k}_{units[k]}" if units.get(k) else k): v for k, v in block.items()}


def _masses_doc(veh) -> dict:
    """The file's added masses and the bare and combined sprung bodies (SI)."""

    def body(b):
        return {
            "mass_kg": float(b.mass),
            "cog_m": [float(x) for x in b.cog],
            "inertia_kg_m2": np.asarray(b.inertia).tolist(),
        }

    return {
        "added": [m.to_dict() for m in veh.added_masses],
        "bare_sprung": body(veh.bare_sprung if veh.bare_sprung is not None else veh.bodies["sprung"]),
        "combined_sprung": body(veh.bodies["sprung"]),
    }


def _show(args) -> int:
    from ..vehicle.equilibrium import equilibrium
    from ..vehicle.loader import load_vehicle

    veh = load_vehicle(args.vehicle)
    eq = equilibrium(veh)
    doc = eq.to_dict()
    doc["vehicle"] = {
        "name": veh.name,
        "source": veh.source,
        "total_mass_kg": float(veh.total_mass),
        **_with_units(doc["vehicle"], _VEHICLE_UNITS),
    }
    doc["added_masses"] = _masses_doc(veh)
    if veh.front_suspension.strut is not None:
        from .strut import design_report

        doc["strut"] = design_report(veh)
    if args.json is not None:
        emit_json(doc, args.json)
        return 0
    print(f"{veh.name}\n  file: {veh.source}\n  total mass: {veh.total_mass:.1f} kg")
    if veh.added_masses:
        md = _masses_doc(veh)
        print("  added masses (on the sprung body; chassis frame, inertia about their own CoG)")
        for m in veh.added_masses:
            x, y, z = m.position
            print(
                f"    {m.name:<24} {m.mass:10.1f} kg at [{x:.4f}, {y:.4f}, {z:.4f}] m, "
                f"inertia [{m.inertia[0]:g}, {m.inertia[1]:g}, {m.inertia[2]:g}] kg m^2"
            )
        for label, key in (("bare sprung body (file)", "bare_sprung"), ("combined sprung body", "combined_sprung")):
            b = md[key]
            c, inertia = b["cog_m"], b["inertia_kg_m2"]
            print(
                f"    {label:<24} {b['mass_kg']:10.1f} kg at [{c[0]:.4f}, {c[1]:.4f}, {c[2]:.4f}] m, "
                f"inertia diag [{inertia[0][0]:.1f}, {inertia[1][1]:.1f}, {inertia[2][2]:.1f}] "
                f"Ixz {inertia[0][2]:.1f} kg m^2"
            )
    from ..vehicle.equilibrium import EQUATION_TABLE

    print("  equilibrium (the reference study's names; axle = both sides, tyre = one tyre, A* = ours)")
    print(f"    {'name':<18}      {'refined':>12} {'eq':<11} {'simple':>12} {'eq':<4}  what")
    for key, (eq_s, eq_r, what) in EQUATION_TABLE.items():
        unit, fmt = ("m", "12.4f") if key.startswith("R_w") else ("N", "12.1f")
        ref = f"{eq.refined[key]:{fmt}}" if eq_r is not None else f"{'-':>12}"
        sim = f"{eq.simple[key]:{fmt}}" if eq_s is not None else f"{'-':>12}"
        what = what.rsplit(" [", 1)[0]
        print(f"    {key:<18} [{unit}] {ref} {eq_r or '':<11} {sim} {eq_s or '':<4}  {what}")
    lp = eq.lumping
    print(
        f"  lumping: m_lump {lp['m_lump']:.1f} kg (eq 3.7 {lp['m_lump_study']:.1f} + steering-cylinder rod "
        f"{lp['m_steer_cyl']:.1f}, A1), m_s {lp['m_s']:.1f} kg (3.8), m_us_f {lp['m_us_f']:.1f} kg per "
        f"corner (3.9), w_f_s {lp['w_f_s']:.4f} m (A4); x_axle_CoG {eq.inputs['x_axle_CoG']:.4f} m "
        f"behind the front axle"
    )
    c = eq.sprung_cog
    print(f"  sprung mass (lumped) {eq.sprung_mass:.1f} kg, CoG [{c[0]:.4f}, {c[1]:.4f}, {c[2]:.4f}] m")
    d = eq.to_dict()["vehicle"]
    print(f"  front static load share {d['front_load_share']:.3f}")
    for note in eq.notes:
        print(f"  note: {note}")
    if "strut" in doc:
        s = doc["strut"]
        print(
            f"  hydro-pneumatic strut levelled under the static load {s['static_force_n']:.0f} N: "
            f"{s['piston_pressure_pa'] / 1e5:.2f} bar piston side, wheel rate (as the models run it) "
            f"{s['wheel_rate_adiabatic_n_per_m'] / 1e3:.1f} kN/m adiabatic "
            f"({s['wheel_rate_isothermal_n_per_m'] / 1e3:.1f} isothermal); front corner ride frequency, tyre in "
            f"series, uncoupled: {s['ride_frequency_hz']:.2f} Hz; the linear stand-in spring's "
            f"{s['design_force_n']:.0f} N at the design length is the strut's design-state reference, not its "
            "load; `offhighway strut show` for more"
        )
    return 0
