"""``offhighway maneuver list|show NAME [--json [OUT]]``: the standard maneuvers, each one library call."""
from __future__ import annotations

from . import args as ca
from .output import emit_json


def register(sub) -> None:
    m = sub.add_parser("maneuver", help="list or show the standard maneuvers")
    ms = m.add_subparsers(dest="maneuver_command", metavar="ACTION")
    ls = ms.add_parser("list", help="names of the standard maneuvers")
    ls.add_argument("--json", metavar="OUT", nargs="?", const="-", default=None, type=ca.json_target)
    ls.set_defaults(func=_man_list)
    sh = ms.add_parser("show", help="road, speed, duration, channels of one maneuver")
    sh.add_argument("name")
    sh.add_argument("--vehicle", metavar="F", type=ca.vehicle, default=None, help="vehicle TOML file (default: bundled tractor)")
    sh.add_argument("--json", metavar="OUT", nargs="?", const="-", default=None, type=ca.json_target)
    sh.set_defaults(func=_man_show)
    m.set_defaults(func=lambda args: (m.print_help(), 2)[1])


def _man_list(args) -> int:
    from ..maneuvers import names
    n = names()
    if args.json is not None:
        emit_json(n, args.json)
    else:
        print("\n".join(n))
    return 0


def _man_show(args) -> int:
    from ..maneuvers import describe
    from ..vehicle import load_vehicle
    doc = describe(args.name, load_vehicle(args.vehicle))
    if args.json is not None:
        emit_json(doc, args.json)
        return 0
    print(f"{doc['name']}: {doc['description']}")
    print(f"  road: {doc['road']['name']}; speed {doc['speed']} m/s; duration {doc['duration']:.1f} s")
    print(f"  channels: {', '.join(doc['channels'])}")
    for n in doc["notes"]:
        print(f"  note: {n}")
    return 0
