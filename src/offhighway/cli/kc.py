"""``offhighway kc [--vehicle F] --out DIR [--travel MIN:MAX:N] [--rack MIN:MAX:N] [--json [OUT]]``.

Runs the virtual K&C bench (:func:`offhighway.kinematics.kc_tables`), writes
``DIR/kc_tables.npz``, ``DIR/kc_tables.csv``, ``DIR/kc_summary.json`` and one PNG per
quantity (``kc_<quantity>.png``: pure bounce, pure roll, pure steer) plus
``kc_curves.png``.  A negative MIN needs the ``=`` form: ``--travel=-0.05:0.05:41``.
"""

from __future__ import annotations

from pathlib import Path


def register(sub) -> None:
    from . import args as ca
    from .output import json_option

    p = sub.add_parser("kc", help="virtual K&C bench: kinematic tables and plots from the hardpoints")
    ca.vehicle_option(p)
    p.add_argument("--out", metavar="DIR", required=True, type=ca.output_dir, help="output folder for tables and plots")
    p.add_argument(
        "--travel",
        metavar="MIN:MAX:N",
        default=None,
        type=ca.grid,
        help=f"wheel-travel grid [m] (default travel_min:travel_max:41; N <= {ca.MAX_GRID_POINTS}); "
        "e.g. --travel=-0.05:0.05:41",
    )
    p.add_argument(
        "--rack", metavar="MIN:MAX:N", default=None, type=ca.grid, help="rack grid [m] (default -stroke:stroke:21)"
    )
    p.add_argument("--no-plots", action="store_true", help="write the tables only")
    json_option(p, "the summary (kc_summary.json)")
    p.set_defaults(func=_kc)


#: the K&C summary's keys whose unit the command line's JSON names (docs/cli.md): the library's
#: summary keeps its names, which the tables' files store
_RENAMED = {"anti_dive": "anti_dive_ratio", "ackermann_percent_at_full_rack": "ackermann_at_full_rack_pct"}


def _unit_keys(summary: dict) -> dict:
    """``summary`` (:meth:`KCTables.summary`) with every number's unit in its key."""
    return {_RENAMED.get(k, k): _unit_keys(v) if isinstance(v, dict) else v for k, v in summary.items()}


def _kc(args) -> int:
    from ..fileio import atomic_write_json
    from ..vehicle import load_vehicle
    from ..kinematics.bench import kc_tables
    from ..kinematics.io import write_kc
    from .output import emit_json, heartbeat, wrote

    travel, rack = args.travel, args.rack
    veh = load_vehicle(args.vehicle)
    with heartbeat("kc: solving the loop over the grid"):
        kc = kc_tables(veh, travel=travel, rack=rack)
    out = Path(args.out)
    write_kc(kc, out / "kc_tables.npz")
    write_kc(kc, out / "kc_tables.csv")
    wrote(out / "kc_tables.npz", out / "kc_tables.csv")
    summary = {
        "vehicle": veh.name,
        "source": veh.source,
        "suspension_type": veh.front_suspension.type,
        "grid": {
            "travel_m": [float(kc.travel[0]), float(kc.travel[-1])],
            "travel_points": int(kc.travel.size),
            "rack_m": [float(kc.rack[0]), float(kc.rack[-1])],
            "rack_points": int(kc.rack.size),
        },
        "max_closure_m": kc.meta["max_closure"],
        **_unit_keys(kc.summary()),
    }
    atomic_write_json(out / "kc_summary.json", summary)
    wrote(out / "kc_summary.json")
    if not args.no_plots:
        from ..kinematics.plots import plot_all

        with heartbeat("kc: drawing the plots"):
            pngs = plot_all(kc, out)
        wrote(*pngs)
    if args.json is not None:
        emit_json(summary, args.json)
        return 0
    d = summary["design"]
    print(f"{veh.name} ({veh.front_suspension.type})")
    print(
        f"  grid: travel {kc.travel[0]:+.3f}..{kc.travel[-1]:+.3f} m x {kc.travel.size}, "
        f"rack {kc.rack[0]:+.3f}..{kc.rack[-1]:+.3f} m x {kc.rack.size}; max loop closure {kc.meta['max_closure']:.1e} m"
    )
    print(
        f"  design: damper length {d['damper_length_m']:.4f} m, motion ratio {d['motion_ratio']:.4f}, "
        f"caster {d['caster_deg']:.2f} deg, KPI {d['kpi_deg']:.2f} deg, scrub {d['scrub_radius_m'] * 1e3:.1f} mm, "
        f"trail {d['trail_m'] * 1e3:.1f} mm, roll centre {d['roll_centre_height_m'] * 1e3:.1f} mm, "
        f"anti-dive {d['anti_dive_ratio'] * 100:.1f} %"
    )
    print(
        f"  bounce: camber change {summary['camber_change_deg'][0]:+.3f} / {summary['camber_change_deg'][1]:+.3f} deg, "
        f"toe change {summary['toe_change_deg'][0]:+.4f} / {summary['toe_change_deg'][1]:+.4f} deg "
        f"(rebound / bump)"
    )
    return 0
