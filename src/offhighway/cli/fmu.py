"""``offhighway fmu export [--vehicle F] [--maneuver-road NAME | --road SPEC] [--step S] [--outputs a,b]
[--native auto|yes|no] [--fmi-version 2|3] --out X.fmu``:
one call of :func:`offhighway.fmu.export`."""

from __future__ import annotations


def register(sub) -> None:
    from . import args as ca
    from ..maneuvers.standard import time_history_names as maneuver_names
    from ..realtime.integrators import DEFAULT_METHOD, DEFAULT_STEP, INTEGRATORS
    from ..fmu.road import DEFAULT_LENGTH, LENGTH_BOUNDS
    from .output import json_option

    p = sub.add_parser("fmu", help="export the real-time model as an FMI 2.0 or 3.0 co-simulation FMU")
    fs = p.add_subparsers(dest="fmu_command", metavar="ACTION")
    ex = fs.add_parser("export", help="write an FMU of a vehicle on a road (docs/fmu.md)")
    ca.vehicle_option(ex)
    where = ex.add_mutually_exclusive_group()
    where.add_argument(
        "--maneuver-road",
        metavar="NAME",
        choices=maneuver_names(),
        default=None,
        help=f"a standard maneuver's road, corridor, start and initial speed (default moose): "
        f"{', '.join(maneuver_names())}",
    )
    where.add_argument(
        "--road",
        metavar="SPEC",
        type=ca.road_spec,
        default=None,
        help="a road spec or .crg/.rdf file (embedded), driven along +x from the origin, from rest",
    )
    ex.add_argument(
        "--road-length",
        metavar="M",
        type=ca.real(*LENGTH_BOUNDS, unit="m"),
        default=None,
        help=f"corridor length along +x with --road [m] (default {DEFAULT_LENGTH:g})",
    )
    ex.add_argument(
        "--step",
        type=ca.step,
        default=None,
        help=f"model step [s] (default {DEFAULT_STEP:g}); the host's step must be a multiple of it",
    )
    ex.add_argument(
        "--method",
        default=None,
        choices=tuple(INTEGRATORS),
        help=f"integration method: {', '.join(INTEGRATORS)} (default {DEFAULT_METHOD})",
    )
    ex.add_argument(
        "--outputs",
        metavar="a,b,...",
        type=ca.names(_channel_names, allow_all=False),
        default=None,
        help="output channels (default: every standard channel of the vehicle)",
    )
    ex.add_argument(
        "--native",
        choices=("auto", "yes", "no"),
        default="auto",
        help="the native shim that steps without Python (needs a C compiler, 64-bit Linux); "
        "auto: where one is found (default)",
    )
    ex.add_argument(
        "--fmi-version",
        type=int,
        choices=(2, 3),
        default=2,
        help="FMI 2.0 (default) or 3.0 co-simulation (3.0: the native shim, 64-bit Linux only)",
    )
    ex.add_argument(
        "--out", metavar="FMU", required=True, type=ca.output_file(("fmu",)), help="the FMU file (written atomically)"
    )
    json_option(ex, "the FMU's summary")
    ex.set_defaults(func=_export)
    p.set_defaults(func=lambda args: (p.print_help(), 2)[1])


def _channel_names() -> list[str]:
    from ..channels import standard_channels

    return [n for n in standard_channels(strut=True) if n != "driver.speed_target"]


def _export(args) -> int:
    import json
    import zipfile

    from ..fmu import export
    from ..fmu.contents import CONFIG_NAME, DATA_DIR

    path = export(
        args.vehicle,
        maneuver_road=args.maneuver_road,
        road=args.road,
        road_length=args.road_length,
        step=args.step,
        method=args.method,
        outputs=args.outputs,
        native={"auto": None, "yes": True, "no": False}[args.native],
        fmi_version=args.fmi_version,
        out=args.out,
    )
    from ..fmu.native import IMPL_SUFFIX
    from .output import emit_json, wrote

    with zipfile.ZipFile(path) as z:
        cfg = json.loads(z.read(f"resources/{DATA_DIR}/{CONFIG_NAME}"))
        # the shim's steps, not the shim alone (it also fronts native=False FMUs, for their statuses)
        native = any(n.endswith(f"{IMPL_SUFFIX}.so") for n in z.namelist()) and bool(cfg.get("native_steps", True))
    kind = "native shim" if native else "pythonfmu"
    wrote(path)
    doc = {
        "fmu": str(path),
        "fmi_version": f"{args.fmi_version}.0",
        "native": native,
        "vehicle": cfg["vehicle_name"],
        "step_s": cfg["step"],
        "method": cfg["method"],
        "inputs": len(cfg["inputs"]),
        "parameters": len(cfg["parameters"]),
        "outputs": len(cfg["outputs"]),
    }
    if args.json is not None:
        emit_json(doc, args.json)
        return 0
    print(
        f"{path}: FMI {args.fmi_version}.0 co-simulation ({kind}), {cfg['vehicle_name']}, step {cfg['step']:g} s ({cfg['method']}), "
        f"{len(cfg['inputs'])} inputs, {len(cfg['parameters'])} parameters, {len(cfg['outputs'])} outputs"
    )
    return 0
