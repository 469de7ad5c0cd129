"""``offhighway maneuver list|show NAME [--json [OUT]]``: the standard maneuvers, each one library call."""

from __future__ import annotations

from . import args as ca
from .output import emit_json, json_option


def register(sub) -> None:
    m = sub.add_parser("maneuver", help="list or show the standard maneuvers")
    ms = m.add_subparsers(dest="maneuver_command", metavar="ACTION")
    ls = ms.add_parser("list", help="names of the standard maneuvers")
    json_option(ls, "the names")
    ls.set_defaults(func=_man_list)
    sh = ms.add_parser("show", help="road, speed, duration, channels of one maneuver")
    from ..maneuvers.standard import names

    sh.add_argument("name", metavar="NAME", choices=names(), help=f"one of {', '.join(names())}")
    ca.vehicle_option(sh)
    json_option(sh, "the maneuver")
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
    from ..maneuvers.standard import options
    from ..vehicle import load_vehicle

    doc = describe(args.name, load_vehicle(args.vehicle))
    doc["options"] = {k: (list(v) if isinstance(v, tuple) else v) for k, v in options(args.name).items()}
    for key, unit in (("speed", "m_s"), ("initial_speed", "m_s"), ("duration", "s"), ("event", "s")):
        if key in doc:  # the number's unit in its key, as every verb's JSON
            doc[f"{key}_{unit}"] = doc.pop(key)
    if args.json is not None:
        emit_json(doc, args.json)
        return 0
    print(f"{doc['name']}: {doc['description']}")
    if "road" in doc:
        print(f"  road: {doc['road']['name']}; speed {doc['speed_m_s']} m/s; duration {doc['duration_s']:.1f} s")
    if "channels" in doc:
        print(f"  channels: {', '.join(doc['channels'])}")
    print(
        "  options (simulate --set KEY=VALUE; default): "
        + ", ".join(f"{k}={'(the maneuver' + chr(39) + 's)' if v is None else v}" for k, v in doc["options"].items())
    )
    for n in doc.get("notes", []):
        print(f"  note: {n}")
    return 0


def options_markdown() -> str:
    """The standard maneuvers and their options (``simulate --set KEY=VALUE``, the keyword
    arguments of ``oh.maneuvers.standard``) as a markdown table, for ``docs/cli.md``."""
    from ..maneuvers.standard import names, options

    def default(v):
        return (
            "the maneuver's"
            if v is None
            else (",".join(map(str, v)) if isinstance(v, tuple) else f"{v:g}" if isinstance(v, float) else str(v))
        )

    rows = ["| maneuver | options (default) |", "| --- | --- |"]
    for name in names():
        rows.append(f"| `{name}` | " + ", ".join(f"`{k}` ({default(v)})" for k, v in options(name).items()) + " |")
    return "\n".join(rows) + "\n"
