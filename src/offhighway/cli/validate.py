"""``offhighway validate [--vehicle F] [--maneuver NAME ...] [--threshold PCT] [--duration S] [--quick] --out DIR``.

Runs :func:`offhighway.validation.validate`, prints the short table on stdout (progress on
stderr) and returns its exit status: 0 every channel within the threshold, 1 a channel above it,
3 a model run failed.  With ``--reference MEASURED.mf4|csv [--channel-map MAP.toml] [--model
rt|mb|both] --maneuver NAME`` it validates the model(s) against that measured run instead
(:func:`offhighway.validation.validate_measured`).
"""

from __future__ import annotations

import json

from ..validation.run import MANEUVERS


def register(sub) -> None:
    from . import args as ca
    from ..maneuvers.standard import time_history_names as maneuver_names
    from ..realtime.integrators import DEFAULT_METHOD, INTEGRATORS
    from ..simulate import DEFAULT_MODEL, MODELS
    from .output import json_option
    from ..validation.measured import MAX_OFFSET_LIMIT_S

    p = sub.add_parser(
        "validate", help="validate the real-time model against the multibody model (report.html, summary.json)"
    )
    ca.vehicle_option(p)
    p.add_argument(
        "--maneuver",
        metavar="NAME",
        action="extend",
        default=None,
        type=ca.names(maneuver_names),
        help=f"all (default: {', '.join(MANEUVERS)}, and load-step for a strut vehicle) or any names of "
        "`offhighway maneuver list` (repeat or comma-separate for several)",
    )
    p.add_argument(
        "--threshold",
        metavar="PCT",
        type=ca.real(0.0, 100.0, unit="%", low_open=True),
        default=5.0,
        help="pass threshold per channel [%%] (default 5)",
    )
    p.add_argument(
        "--gate",
        choices=("nrmse", "nrmse+peak"),
        default="nrmse",
        help="what must be within the threshold (default: NRMSE)",
    )
    p.add_argument(
        "--duration", metavar="S", type=ca.duration, default=None, help="shorten every maneuver to S seconds"
    )
    p.add_argument("--quick", action="store_true", help="shortened maneuvers (a few seconds each; for tests)")
    p.add_argument(
        "--rt-method",
        default=None,
        choices=tuple(INTEGRATORS),
        help=f"integration method of the real-time model (default {DEFAULT_METHOD})",
    )
    p.add_argument("--rt-step", type=ca.step, default=None, metavar="S", help="step of the real-time model [s]")
    p.add_argument("--mb-step", type=ca.step, default=None, metavar="S", help="step of the multibody model [s]")
    p.add_argument("--no-kc", action="store_true", help="skip the K&C tables vs multibody bench comparison")
    p.add_argument("--no-stability", action="store_true", help="skip the stability summary")
    json_option(p, "summary.json")
    p.add_argument(
        "--out", metavar="DIR", required=True, type=ca.output_dir, help="output folder (summary.json, report.html)"
    )
    m = p.add_argument_group("against a measurement (docs/validation.md)")
    m.add_argument(
        "--reference",
        metavar="F",
        type=ca.input_file("measurement", ("mf4", "mdf", "csv")),
        help="a measured run of --maneuver (ASAM MDF4 .mf4 or CSV with 'name [unit]' headers): "
        "validate against it instead of the multibody model",
    )
    m.add_argument(
        "--channel-map",
        metavar="MAP",
        type=ca.input_file("channel map", ("toml",)),
        help="TOML file: standard channel = measured channel (unit, scale, offset, sign)",
    )
    m.add_argument(
        "--model",
        choices=(*MODELS, "both"),
        default=None,
        help=f"the model(s) compared with the measurement (default {DEFAULT_MODEL})",
    )
    m.add_argument(
        "--max-offset",
        metavar="S",
        default=None,
        type=ca.real(0.0, MAX_OFFSET_LIMIT_S, unit="s", low_open=True),
        help="bound of the time-offset search [s] (default 2)",
    )
    p.set_defaults(func=_run)
    _refuse_mixed_modes(p)


#: options that only apply with --reference
_MEASURED_ONLY = ("channel_map", "model", "max_offset")


def _refuse_mixed_modes(p) -> None:
    """Check the options that depend on each other while the line is parsed (so ``--dry-run``
    refuses them too): ``--reference`` takes exactly one maneuver and no ``--quick``; the
    measurement options need ``--reference``.  argparse has no hook for that, so the parser's
    own parse step is wrapped."""
    parse = p.parse_known_args

    def checked(args=None, namespace=None):
        ns, rest = parse(args, namespace)
        if getattr(ns, "reference", None) is not None:
            man = ns.maneuver or []
            if len(man) != 1 or man[0] == "all":
                p.error(
                    f"argument --reference: {str(ns.reference)!r}: a measurement is one run; give exactly "
                    "one --maneuver NAME (not all)"
                )
            if ns.quick:
                p.error("argument --quick: not with --reference (the measurement sets the length; use --duration)")
            for flag, on in (("--no-kc", ns.no_kc), ("--no-stability", ns.no_stability)):
                if on:
                    p.error(
                        f"argument {flag}: not with --reference (a measured run has no K&C bench or stability summary)"
                    )
        else:
            for key in _MEASURED_ONLY:
                if getattr(ns, key, None) is not None:
                    p.error(f"argument --{key.replace('_', '-')}: only with --reference")
        return ns, rest

    p.parse_known_args = checked


def _run(args) -> int:
    from ..simulate import DEFAULT_MODEL
    from ..validation.run import format_table, validate
    from .output import StepProgress, emit_json, wrote

    progress = StepProgress()
    try:
        rt_opts = {k: v for k, v in (("method", args.rt_method), ("step", args.rt_step)) if v is not None}
        mb_opts = {"step": args.mb_step} if args.mb_step is not None else {}
        if args.reference is not None:
            from ..validation.measured import MAX_OFFSET_S, validate_measured

            # one maneuver (checked while parsing; the library refuses "all" or several as well)
            val = validate_measured(
                args.vehicle,
                ",".join(args.maneuver or ["all"]),
                args.reference,
                args.out,
                channel_map=args.channel_map,
                models=args.model or DEFAULT_MODEL,
                threshold=args.threshold,
                gate=args.gate,
                duration=args.duration,
                rt_options=rt_opts,
                mb_options=mb_opts,
                max_offset=args.max_offset or MAX_OFFSET_S,
                progress=progress,
            )
        else:
            val = validate(
                args.vehicle,
                args.maneuver or "all",
                args.out,
                args.threshold,
                duration=args.duration,
                quick=args.quick,
                gate=args.gate,
                rt_options=rt_opts,
                mb_options=mb_opts,
                kc=not args.no_kc,
                stability=not args.no_stability,
                progress=progress,
            )
    finally:
        progress.close()
    wrote(val.summary_path, val.report_path)
    if args.json is not None:
        emit_json(json.loads(val.summary_path.read_text(encoding="utf-8")), args.json)
    else:
        print(format_table(val.summary))
    return val.exit_status
