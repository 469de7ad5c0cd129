"""``offhighway compare --vehicle V [--variant SPEC] ... --maneuver NAME[:KEY=VALUE...] ... [--model rt|mb|both]
[--out DIR] [--json [OUT]]``.

A thin layer over :func:`offhighway.compare.compare`.  Vehicles, variants and maneuvers are
checked while the line is parsed (a variant's keys and a maneuver's options too, by building them
once), so ``--dry-run`` refuses what the run would.  Prints the KPI table (or ``--json`` it), a
progress bar on stderr, ``wrote PATH`` on stderr for every file; exit 0, 2 for bad input, 3 when a
model failed at run time (the other runs and the files are still done).
"""

from __future__ import annotations

import argparse
import re
import sys

from ..errors import InvalidValueError

#: a variant's parts are split at each ``+`` that starts ``KEY=``
_SPLIT = re.compile(r"\+(?=\s*[A-Za-z_][A-Za-z0-9_.-]*\s*=)")


def parse_variant(text: str):
    """An inline variant ``"[LABEL=]BASE+KEY=VALUE+...+mass=NAME,m,x,y,z[,Ixx,Iyy,Izz]"``.

    The parts are split at each ``+`` that starts ``KEY=`` (so ``3e+6`` stays a number); values
    as ``offhighway vehicle derive --set`` and ``--add-mass`` read them.  Raises
    :class:`~offhighway.errors.InvalidValueError` (``<variant>``) for a part that is neither.
    Returns a :class:`~offhighway.compare.runs.VariantSpec`."""
    from . import args as ca
    from ..compare.runs import VariantSpec

    raw = str(text)
    parts = [p.strip() for p in _SPLIT.split(raw)]
    head = parts[0]
    label, sep, base = head.partition("=")
    if not sep:
        label, base = None, head
    label = label.strip() if label else None
    base = base.strip()
    if not base:
        raise InvalidValueError(
            "<variant>",
            "base",
            raw,
            "expected [LABEL=]BASE+KEY=VALUE+..., BASE a bundled vehicle name or a vehicle file",
        )
    changes, masses = [], []
    for part in parts[1:]:
        key, _, value = part.partition("=")
        try:
            if key.strip() == "mass":
                masses.append(ca.added_mass(value))
            else:
                changes.append(ca.key_value(part))
        except argparse.ArgumentTypeError as exc:
            raise InvalidValueError("<variant>", key.strip() or "part", part, str(exc)) from None
    if not changes and not masses:
        raise InvalidValueError("<variant>", "changes", raw, "a variant needs +KEY=VALUE or +mass=NAME,m,x,y,z")
    return VariantSpec(base, tuple(changes), tuple(masses), label, raw)


def _checked(parse, what: str):
    """``parse`` with an offhighway input error as an argument error (one line, exit 2)."""
    from ..errors import InputError

    def check(text: str):
        try:
            return parse(text)
        except InputError as exc:
            raise argparse.ArgumentTypeError(f"{text!r}: {exc.reason}") from None

    check.__name__ = what
    return check


def _vehicle_arg(text: str):
    from . import args as ca

    return ca.vehicle(text)


def _variant_arg(text: str):
    spec = parse_variant(text)
    from . import args as ca

    try:
        ca.vehicle(spec.base)
    except argparse.ArgumentTypeError as exc:
        raise argparse.ArgumentTypeError(f"{text!r}: base {exc}") from None
    spec.build()  # the keys and masses checked now, not after minutes of runs
    return spec


def _maneuver_arg(text: str):
    from ..maneuvers import standard
    from ..compare.runs import parse_maneuver

    spec = parse_maneuver(text)
    from . import args as ca

    if "duration" in dict(spec.options):  # the command line's bound on a simulated time
        ca.duration(str(dict(spec.options)["duration"]))
    if spec.options:
        standard(spec.name, None, **dict(spec.options))  # an unknown option or a bad value, now
    return spec


def _kpi_arg(text: str):
    from ..compare.kpis import kpi

    return kpi(text.strip(), source="<argument>", field="--kpi").name


def register(sub) -> None:
    from . import args as ca
    from ..maneuvers.standard import time_history_names
    from ..realtime.integrators import DEFAULT_METHOD, INTEGRATORS
    from ..vehicle.loader import BUNDLED
    from ..compare.kpis import KPIS

    p = sub.add_parser(
        "compare",
        help="vehicles x maneuvers x models: a KPI table, overlays, one MDF4, an HTML report",
        description="Run every vehicle on every maneuver in each model; print the KPI table; with --out write "
        "kpis.csv, kpis.json, runs.mf4 (a channel group per run) and report.html. "
        "Library: offhighway.compare.compare; docs/compare.md.",
    )
    p.add_argument(
        "--vehicle",
        dest="vehicles",
        action="append",
        metavar="V",
        type=_vehicle_arg,
        help=f"a bundled vehicle ({', '.join(BUNDLED)}) or a vehicle file; repeat for several",
    )
    p.add_argument(
        "--variant",
        dest="vehicles",
        action="append",
        metavar="SPEC",
        type=_checked(_variant_arg, "variant"),
        help="an inline variant [LABEL=]BASE+KEY=VALUE+...+mass=NAME,m,x,y,z[,Ixx,Iyy,Izz]: BASE a "
        "bundled name or file, KEY a dotted vehicle-file key (as vehicle derive --set), mass in kg "
        "at x, y, z in m (as vehicle derive --add-mass); repeat for several",
    )
    p.add_argument(
        "--maneuver",
        dest="maneuvers",
        action="append",
        metavar="NAME[:KEY=VALUE...]",
        type=_checked(_maneuver_arg, "maneuver"),
        help=f"a standard maneuver ({', '.join(time_history_names())}) with options of "
        "oh.maneuvers.standard, SI (moose:speed=8.5); repeat for several",
    )
    p.add_argument(
        "--model",
        choices=("rt", "mb", "both"),
        default="rt",
        help="the model(s): rt (real-time, the default as in the Python API), mb (multibody) or both",
    )
    p.add_argument(
        "--kpi",
        dest="kpis",
        action="append",
        metavar="NAME",
        type=_checked(_kpi_arg, "KPI"),
        help=f"a KPI for every maneuver instead of each maneuver's own set ({', '.join(KPIS)}, or any "
        "metric of the study library, channel:<channel>:<reducer> included); repeat for several",
    )
    p.add_argument(
        "--t-start",
        metavar="S",
        type=ca.real(0.0, ca.MAX_DURATION_S, unit="s"),
        default=None,
        help="start of every KPI window [s] (default: the ride tracks skip min(2 s, duration/4), the rest none)",
    )
    p.add_argument(
        "--duration", metavar="S", type=ca.duration, default=None, help="shorten every maneuver to S seconds"
    )
    p.add_argument(
        "--rt-method",
        default=None,
        choices=tuple(INTEGRATORS),
        help=f"integration method of the real-time model (default {DEFAULT_METHOD})",
    )
    p.add_argument("--rt-step", type=ca.step, default=None, metavar="S", help="step of the real-time model [s]")
    p.add_argument("--mb-step", type=ca.step, default=None, metavar="S", help="step of the multibody model [s]")
    p.add_argument(
        "--out",
        metavar="DIR",
        type=ca.output_dir,
        default=None,
        help="write kpis.csv, kpis.json, runs.mf4 and report.html there (default: nothing written)",
    )
    p.add_argument(
        "--json",
        metavar="OUT",
        nargs="?",
        const="-",
        default=None,
        type=ca.json_target,
        help="print the KPI table as JSON (or write it to OUT) instead of the text table",
    )
    p.add_argument("--no-progress", action="store_true", help="no progress bar on stderr")
    p.set_defaults(func=_run)
    _require(p)


def _require(p) -> None:
    """At least one vehicle and one maneuver, checked while the line is parsed (``--dry-run``
    refuses a line without them too)."""
    parse = p.parse_known_args

    def checked(args=None, namespace=None):
        ns, rest = parse(args, namespace)
        if not getattr(ns, "vehicles", None):
            p.error("give at least one --vehicle or --variant")
        if not getattr(ns, "maneuvers", None):
            p.error("give at least one --maneuver")
        return ns, rest

    p.parse_known_args = checked


def _run(args) -> int:
    from ..compare.comparison import compare
    from .output import emit_json, wrote

    rt_opts = {k: v for k, v in (("method", args.rt_method), ("step", args.rt_step)) if v is not None}
    mb_opts = {"step": args.mb_step} if args.mb_step is not None else {}
    comp = compare(
        args.vehicles,
        args.maneuvers,
        models=args.model,
        kpis=args.kpis,
        t_start=args.t_start,
        duration=args.duration,
        rt_options=rt_opts,
        mb_options=mb_opts,
        progress=not args.no_progress,
    )
    if args.out is not None:
        print("writing the report (figures of every run) ...", file=sys.stderr, flush=True)
        comp.write(args.out, announce=lambda line: wrote(line.removeprefix("wrote ")))
    if args.json is not None:
        emit_json(comp.to_json(), args.json)
    else:
        print(comp.format_table())
    for r in comp.failed:
        print(f"offhighway compare: run failed: {r.label}: {r.error}", file=sys.stderr)
    return comp.exit_status
