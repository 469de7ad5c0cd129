"""``offhighway stability-angle [--vehicle F] [--model rt|mb|both] [--headings DEG,...] [--out DIR] [--json [OUT]]``."""

from __future__ import annotations


def register(sub) -> None:
    from . import args as ca
    from ..simulate import DEFAULT_MODEL, MODELS
    from .output import json_option
    from ..maneuvers.tilt_table import DEFAULT_HEADINGS, DEFAULT_RESOLUTION_DEG, DEFAULT_STEP_DEG, PLATFORM_MU

    p = sub.add_parser(
        "stability-angle",
        help="tilt-table test: the static stability angle per heading, the models against the "
        "rigid ISO 16231-2 style calculation",
    )
    ca.vehicle_option(p)
    p.add_argument(
        "--model",
        choices=(*MODELS, "both"),
        default=DEFAULT_MODEL,
        help=f"the model(s) to tilt (default {DEFAULT_MODEL}; both: the multibody sweep starts from the "
        "real-time model's limits)",
    )
    p.add_argument(
        "--headings",
        type=ca.real_list(0.0, 360.0, unit="deg"),
        metavar="DEG,...",
        default=list(DEFAULT_HEADINGS),
        help="headings on the platform in [0, 360) deg: 0 left side up, 90 nose up, 180 right side "
        f"up, 270 nose down (default {','.join(f'{h:g}' for h in DEFAULT_HEADINGS)})",
    )
    p.add_argument(
        "--step",
        type=ca.real(0.1, 10.0, unit="deg"),
        default=DEFAULT_STEP_DEG,
        help=f"tilt step [deg] before the bisection (default {DEFAULT_STEP_DEG:g})",
    )
    p.add_argument(
        "--resolution",
        type=ca.real(1e-3, 1.0, unit="deg"),
        default=DEFAULT_RESOLUTION_DEG,
        help=f"resolution of the angles [deg] (default {DEFAULT_RESOLUTION_DEG:g})",
    )
    p.add_argument(
        "--mu",
        type=ca.real(0.1, 10.0),
        default=PLATFORM_MU,
        help=f"the platform's grip scaling (default {PLATFORM_MU:g}: a stop bar holds the downhill "
        "wheels; 1: the tyres' own grip, where the tractor may slide first)",
    )
    p.add_argument(
        "--out", metavar="DIR", type=ca.output_dir, default=None, help="write report.html and summary.json there"
    )
    json_option(p, "the summary")
    p.set_defaults(func=_run)


def _run(args) -> int:
    import sys
    from .output import announce_files, emit_json, heartbeat
    from ..maneuvers import standard
    from ..vehicle import load_vehicle
    from ..tilt import tilt_table

    veh = load_vehicle(args.vehicle)
    table = standard("tilt-table", veh, headings=args.headings, step=args.step, resolution=args.resolution, mu=args.mu)
    models = ("rt", "mb") if args.model == "both" else (args.model,)
    res = tilt_table(veh, table, models=models, progress=sys.stderr.isatty() or args.model != "rt")
    if args.out is not None:
        from ..tilt.report import write_report

        with heartbeat("stability-angle: writing report.html"):
            write_report(res, args.out)
        announce_files(args.out, ("report.html", "summary.json"))
    if args.json is not None:
        emit_json(res.to_dict(), args.json)
        return 0
    _print(res)
    return 0


def _print(res) -> None:
    def d(v):
        return "  n/a" if v is None else f"{v:5.2f}"

    models = list(res.sweeps)
    print(
        f"tilt table, {res.vehicle}: static stability angle "
        + ", ".join(f"{m} {res.stability_angle(m):.2f} deg" for m in models)
        + f", rigid {res.rigid_angle():.2f} deg"
    )
    head = "heading  rigid  " + "  ".join(f"{m}-lift {m}-tip  limit     " for m in models)
    print(head)
    for i, h in enumerate(res.table.headings):
        line = f"{h:7g}  {res.rigid[i].angle_deg:5.2f}  "
        for m in models:
            s = res.sweeps[m][i]
            line += f"{d(s.beta_lift)}   {d(s.beta_tip)}  {s.limit:<10} "
        print(line)
