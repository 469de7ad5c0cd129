"""``offhighway simulate --maneuver NAME [--model rt|mb] [--vehicle F] [--set KEY=VALUE ...]
[--metrics a,b,...] --out results.csv|results.mf4 [--json [OUT]]``.

A thin layer over :func:`offhighway.simulate.simulate` (the model is dispatched there; its default
model and the real-time model's default method are the library's).  Prints a short KPI summary
of the run: the metrics of the study metric library (:mod:`offhighway.study.metrics`) named by
``--metrics``, else :data:`SUMMARY_METRICS` (those the run's channels allow).
"""

from __future__ import annotations

import argparse

from ..result import FORMATS as RESULT_FORMATS

#: the KPI summary a run prints when no --metrics are given (study metric library names)
SUMMARY_METRICS = (
    "seat.a_w_z",
    "seat.a_v",
    "roll.peak",
    "ltr.peak",
    "tyre_load.min_ratio_front",
    "tyre_load.min_ratio_rear",
    "travel.max_bump",
    "travel.max_rebound",
    "airborne.time",
    "strut.peak_pressure",
)

#: units the text summary shows a metric in, SI unit -> (display unit, factor); JSON stays SI
DISPLAY_UNITS = {
    "rad": ("deg", 57.29577951308232),
    "rad/s": ("deg/s", 57.29577951308232),
    "Pa": ("bar", 1e-5),
    "m": ("mm", 1e3),
}


def _metric_list(text: str):
    """``--metrics a,b,...``: study metric library names (or ``channel:<channel>:<reducer>``),
    each checked while the line is parsed."""
    from ..errors import InvalidValueError
    from ..study.metrics import parse_metric

    out = []
    for name in (s.strip() for s in str(text).split(",")):
        if not name:
            continue
        try:
            out.append(parse_metric(name, source="<argument>", field="--metrics"))
        except InvalidValueError as exc:
            raise argparse.ArgumentTypeError(f"{name!r}: {exc.reason}") from None
    if not out:
        raise argparse.ArgumentTypeError(f"{text!r}: give at least one metric")
    return out


_metric_list.__name__ = "metric list"


def register(sub) -> None:
    from ..maneuvers.standard import time_history_names as maneuver_names
    from ..realtime.integrators import DEFAULT_METHOD, INTEGRATORS
    from ..simulate import DEFAULT_MODEL, MODELS
    from ..study.metrics import METRICS
    from . import args as ca
    from .output import json_option

    p = sub.add_parser(
        "simulate",
        help="run a standard maneuver on a vehicle model: the channels as CSV or MDF4, a KPI summary",
        description="Run a standard maneuver on the real-time (rt) or multibody (mb) model, write "
        "every channel to --out and print a KPI summary (metrics of the study metric "
        "library, SI in JSON).",
    )
    p.add_argument(
        "--model",
        default=DEFAULT_MODEL,
        choices=tuple(MODELS),
        help=f"model: rt (real-time) or mb (Exudyn multibody) (default {DEFAULT_MODEL})",
    )
    p.add_argument(
        "--maneuver",
        required=True,
        metavar="NAME",
        choices=maneuver_names(),
        help=f"standard maneuver: {', '.join(maneuver_names())}",
    )
    ca.vehicle_option(p)
    p.add_argument(
        "--out",
        metavar="FILE",
        required=True,
        type=ca.output_file(RESULT_FORMATS),
        help="output file, by its suffix: .csv (name [unit] header) or .mf4 (ASAM MDF4); written atomically",
    )
    p.add_argument(
        "--method",
        default=None,
        choices=tuple(INTEGRATORS),
        help=f"rt integration method: {', '.join(INTEGRATORS)} (default {DEFAULT_METHOD})",
    )
    p.add_argument("--step", type=ca.step, default=None, help="time step [s] (default: the model's)")
    p.add_argument("--duration", type=ca.duration, default=None, help="simulated time [s] (default: the maneuver's)")
    p.add_argument(
        "--set",
        metavar="KEY=VALUE",
        dest="options",
        action="append",
        default=[],
        type=ca.option_value,
        help="a maneuver option, the names of oh.maneuvers.standard(name, vehicle, **options): speed "
        "[m/s], duration [s], amplitude, height ... (`offhighway maneuver show NAME` lists a "
        "maneuver's); repeatable",
    )
    p.add_argument(
        "--metrics",
        metavar="a,b,...",
        type=_metric_list,
        default=None,
        help="the KPIs to print, comma-separated: "
        + ", ".join(METRICS)
        + f" (default: {', '.join(SUMMARY_METRICS)}, those the run's channels allow)",
    )
    json_option(p, "the run's summary and KPIs")
    p.set_defaults(func=_simulate)
    _check_options(p)


def _check_options(p) -> None:
    """The ``--set`` keys against the maneuver's options, while the line is parsed (so that
    ``--dry-run`` refuses them too); a bad key names the valid ones."""
    parse = p.parse_known_args

    def checked(args=None, namespace=None):
        ns, rest = parse(args, namespace)
        if getattr(ns, "options", None) and getattr(ns, "maneuver", None):
            from ..maneuvers.standard import options

            valid = options(ns.maneuver)
            seen = set()
            for key, _value in ns.options:
                if key not in valid:
                    p.error(
                        f"argument --set: {key!r}: not an option of the maneuver {ns.maneuver!r}; "
                        f"valid: {', '.join(valid)}"
                    )
                if key in seen or (key == "duration" and ns.duration is not None):
                    p.error(f"argument --set: {key!r} given twice")
                seen.add(key)
        if getattr(ns, "method", None) is not None and getattr(ns, "model", None) != "rt":
            p.error(
                f"argument --method: {ns.method!r}: the integration method applies to --model rt (the "
                "multibody model uses implicit generalized-alpha; set --step)"
            )
        return ns, rest

    p.parse_known_args = checked


def _option(value, default):
    """A ``--set`` value shaped like the option's default (a tuple default takes a comma list)."""
    if isinstance(default, tuple) and isinstance(value, str):
        return tuple(s.strip() for s in value.split(",") if s.strip())
    return value


def _simulate(args) -> int:
    from ..errors import InvalidValueError
    from ..maneuvers import standard
    from ..maneuvers.standard import options as maneuver_options
    from ..simulate import simulate
    from ..study.metrics import parse_metric
    from ..vehicle import load_vehicle
    from .output import emit_json, heartbeat, time_bar, wrote

    veh = load_vehicle(args.vehicle)
    defaults = maneuver_options(args.maneuver)
    overrides = {k: _option(v, defaults[k]) for k, v in args.options}
    man = standard(args.maneuver, veh, **overrides)
    opts = {
        k: v for k, v in (("step", args.step), ("method", args.method), ("duration", args.duration)) if v is not None
    }
    duration = float(args.duration if args.duration is not None else man.duration)
    if args.model == "mb":
        update, close = time_bar(duration, f"simulate mb {man.name}")
        try:
            res = simulate(veh, man, model=args.model, progress=update, **opts)
        finally:
            close()
    else:
        with heartbeat(f"simulate {args.model} {man.name}"):
            res = simulate(veh, man, model=args.model, **opts)
    res.write(args.out)
    from ..result import meta_path

    wrote(args.out, *([meta_path(args.out)] if meta_path(args.out).exists() and str(args.out).endswith(".csv") else []))
    names = args.metrics or [parse_metric(n, source="<argument>", field="--metrics") for n in SUMMARY_METRICS]
    kpis = []
    for m in names:
        try:
            kpis.append({"name": m.name, "value": m.value(res), "unit": m.unit_in(res), "definition": m.doc})
        except InvalidValueError as exc:
            if args.metrics:  # asked for by name: say why it cannot be had
                raise
            del exc  # a summary metric this run's channels do not allow
    doc = {
        "model": args.model,
        "method": res.meta.get("method"),
        "step_s": res.meta.get("step"),
        "maneuver": man.name,
        "options": dict(overrides),
        "vehicle": {"name": veh.name, "source": veh.source},
        "out": str(args.out),
        "samples": len(res.t),
        "channels": len(res.channels),
        "sim_time_s": float(res.t[-1]) if len(res.t) else 0.0,
        "cpu_s": res.meta.get("cpu_s"),
        "real_time_factor": res.meta.get("rtf"),
        "metrics": kpis,
    }
    if args.json is not None:
        emit_json(doc, args.json)
        return 0
    how = f", {doc['method']}" if doc["method"] else ""
    print(
        f"{args.model} {man.name} ({man.description}), {veh.name}: {doc['sim_time_s']:.2f} s simulated"
        f"{how}, step {doc['step_s']:g} s; {doc['samples']} samples x {doc['channels']} channels in {args.out}"
    )
    width = max((len(k["name"]) for k in kpis), default=10)
    for k in kpis:
        unit, factor = DISPLAY_UNITS.get(k["unit"], (k["unit"], 1.0))
        print(f"  {k['name']:<{width}}  {k['value'] * factor:12.4g} {unit}")
    return 0
