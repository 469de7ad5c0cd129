"""``offhighway road show F|iso8608:C|iso5008:smooth|bump [--json [OUT]]``: one library call."""

from __future__ import annotations

from . import args as ca
from .output import emit_json


def register(sub) -> None:
    p = sub.add_parser("road", help="inspect a road (file or generated)")
    rs = p.add_subparsers(dest="road_command", metavar="ACTION")
    show = rs.add_parser("show", help="extent, metadata and statistics of a road")
    from ..road.spec import SPEC_SYNTAX

    show.add_argument("road", metavar="SPEC", help=SPEC_SYNTAX.replace("%", "%%"))
    show.add_argument(
        "--json",
        metavar="OUT",
        nargs="?",
        const="-",
        default=None,
        type=ca.json_target,
        help="print JSON (or write it to OUT)",
    )
    show.set_defaults(func=_road_show)
    p.set_defaults(func=lambda args: (p.print_help(), 2)[1])


def road_summary(spec: str) -> dict:
    """Summary of the road named by ``spec`` (file path or generator spec, grammar:
    :mod:`offhighway.road.spec`)."""
    from ..road import from_spec

    road = from_spec(spec)
    doc = road.describe()
    if hasattr(road, "statistics"):
        doc["statistics"] = road.statistics()
    elif hasattr(road, "z"):
        import numpy as np

        z = road.z
        doc["statistics"] = {
            "z_min": float(np.min(z)),
            "z_max": float(np.max(z)),
            "z_mean": float(np.mean(z)),
            "z_rms": float(np.sqrt(np.mean((z - z.mean()) ** 2))),
        }
    return doc


def _road_show(args) -> int:
    doc = road_summary(args.road)
    if args.json is not None:
        emit_json(doc, args.json)
        return 0
    print(f"{doc['name']} ({doc['type']})")
    print(
        f"  extent x [{doc['extent'][0]}, {doc['extent'][1]}], y [{doc['extent'][2]}, {doc['extent'][3]}] m; "
        f"outside: {doc['extension']}; mu {doc['mu']}"
    )
    for k, v in doc["metadata"].items():
        if k != "statistics":
            print(f"  {k}: {v}")
    for k, v in doc.get("statistics", {}).items():
        print(f"  {k}: {v}")
    return 0
