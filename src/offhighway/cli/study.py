"""``offhighway study run|report|best``: design studies from a study file (or its storage).

* ``study run STUDY.toml [--storage URL] [--trials N] [--workers N | --scheduler ADDR] [--json [OUT]]``
* ``study report STUDY.toml|--storage URL [--study NAME] [--display-units SPEC] --out DIR [--json [OUT]]``
* ``study best STUDY.toml|--storage URL [--study NAME] [--trial N] --out best.toml [--json [OUT]]``

Without ``--storage`` (and no ``storage`` in the study file) the study lives in
``<name>.db`` in the working directory (:meth:`~offhighway.study.spec.StudySpec.default_storage`,
the library's rule as well): the command line writes only where it is told or where it runs, never
beside a study file inside the package or a repository.
"""

from __future__ import annotations


def register(sub) -> None:
    from . import args as ca
    from .output import json_option

    p = sub.add_parser("study", help="suspension design studies (Optuna + Dask): run, report, best")
    ssub = p.add_subparsers(dest="study_command", metavar="ACTION")

    r = ssub.add_parser("run", help="run or resume a study until --trials trials are finished")
    r.add_argument("file", metavar="STUDY.toml", type=ca.input_file("study file"))
    r.add_argument(
        "--storage",
        metavar="URL",
        default=None,
        help="Optuna storage URL (default: the study file's storage, else sqlite:///<name>.db in the working "
        "directory; postgresql://... for many workers)",
    )
    r.add_argument(
        "--trials",
        type=ca.integer(1, 10**6),
        default=None,
        metavar="N",
        help="finished trials to reach, 1 to 10^6 (default: the file's)",
    )
    g = r.add_mutually_exclusive_group()
    g.add_argument(
        "--workers",
        type=ca.integer(0, 1024),
        default=None,
        metavar="N",
        help="local Dask worker processes (default: one per core; 0: in this process, no Dask)",
    )
    g.add_argument("--scheduler", default=None, metavar="ADDR", help="a Dask scheduler address (tcp://host:8786)")
    r.add_argument("--no-progress", action="store_true", help="no progress bar")
    json_option(r, "the run's summary")
    r.set_defaults(func=_run)

    for name, helptext in (
        ("report", "write report.html and trials.csv"),
        ("best", "write the chosen design as a vehicle file"),
    ):
        q = ssub.add_parser(name, help=helptext)
        q.add_argument("file", metavar="STUDY.toml", nargs="?", default=None, type=ca.input_file("study file"))
        q.add_argument(
            "--storage",
            metavar="URL",
            default=None,
            help="the study's storage (alone: the stored definition; default as for study run)",
        )
        q.add_argument("--study", metavar="NAME", default=None, help="study name when the storage holds several")
        q.add_argument(
            "--out",
            required=True,
            metavar="DIR" if name == "report" else "FILE",
            type=ca.output_dir if name == "report" else ca.output_file(("toml",)),
        )
        if name == "report":
            q.add_argument(
                "--display-units", metavar="SPEC", type=display_units, default=None, help=display_units_help()
            )
        if name == "best":
            q.add_argument(
                "--trial",
                type=ca.integer(0, 10**9),
                default=None,
                metavar="N",
                help="this trial (default: the knee point)",
            )
        json_option(q, "what was written")
        q.set_defaults(func=_report if name == "report" else _best)
    p.set_defaults(func=lambda args: (p.print_help(), 2)[1])


def _study(args):
    from ..errors import MissingFieldError
    from ..study import from_storage, load

    if args.file:
        return load(args.file, args.storage)
    if args.storage:
        return from_storage(args.storage, getattr(args, "study", None))
    raise MissingFieldError("<argument>", "STUDY.toml", None, "give a study file or --storage URL")


#: the quantity name of each stored unit of the report's display table, for ``--display-units``
QUANTITY_NAMES = {
    "Pa": "pressure",
    "m^3": "volume",
    "m^2": "area",
    "m": "length",
    "rad": "angle",
    "rad/s": "angular-velocity",
}


def _display_table() -> dict[str, str]:
    from ..study.report import DISPLAY_UNITS

    return dict(DISPLAY_UNITS)


def display_units_help() -> str:
    """``--display-units``'s help, from the report's own table (:data:`offhighway.study.report.DISPLAY_UNITS`)."""
    table = ", ".join(f"{QUANTITY_NAMES.get(k, k)} {k} -> {v}" for k, v in _display_table().items())
    return (
        "the units report.html shows (trials.csv stays SI): si (as stored), or QUANTITY=UNIT,... over the "
        f"default ({table}); a quantity by its name or a unit of it, e.g. pressure=MPa, si,length=mm"
    )


def display_units_markdown() -> str:
    """The table of ``--display-units``'s default in ``docs/cli.md`` (the same table as the help)."""
    rows = [f"| `{QUANTITY_NAMES.get(k, k)}` | `{k}` | `{v}` |" for k, v in _display_table().items()]
    return "\n".join(["| quantity | stored (SI) | shown by default |", "| --- | --- | --- |", *rows])


def display_units(text: str) -> dict[str, str]:
    """``--display-units SPEC`` as the report's ``display_units`` (stored unit -> shown unit,
    ``{}``: the stored units; without the option the report's default applies).  SPEC is comma-separated:
    ``si`` (start from the stored units instead of the default table), ``default``, and
    ``QUANTITY=UNIT`` (a quantity by its name in :data:`QUANTITY_NAMES` or by any unit of it;
    it replaces the table's entry of that dimension).  Checked while the line is parsed."""
    import argparse

    from ..units import dim_name, parse_unit

    names = {v: k for k, v in QUANTITY_NAMES.items()}
    table: dict[str, str] | None = None  # None: not started (from the default table)
    for item in (i.strip() for i in str(text).split(",")):
        if item.lower() in ("si", "default"):
            table = {} if item.lower() == "si" else _display_table()
            continue
        key, sep, shown = item.partition("=")
        key, shown = key.strip(), shown.strip()
        if not sep or not key or not shown:
            raise argparse.ArgumentTypeError(
                f"{text!r}: {item!r} is not si, default or QUANTITY=UNIT (quantities: {', '.join(names)})"
            )
        stored = names.get(key.lower(), key)
        try:
            a = parse_unit(stored)
        except (KeyError, ValueError):
            raise argparse.ArgumentTypeError(
                f"{text!r}: {key!r} is neither a quantity ({', '.join(names)}) nor a unit"
            ) from None
        try:
            b = parse_unit(shown)
        except (KeyError, ValueError):
            raise argparse.ArgumentTypeError(f"{text!r}: {shown!r} is not a unit") from None
        if a.dim != b.dim:
            raise argparse.ArgumentTypeError(f"{text!r}: {key} is {dim_name(a.dim)}, {shown!r} is {dim_name(b.dim)}")
        if table is None:
            table = _display_table()
        table = {k: v for k, v in table.items() if parse_unit(k).dim != a.dim}
        table[stored] = shown
    return _display_table() if table is None else table


def _run(args) -> int:
    from .output import emit_json

    st = _study(args)
    summary = st.run(trials=args.trials, workers=args.workers, scheduler=args.scheduler, progress=not args.no_progress)
    if args.json is not None:
        emit_json(summary, args.json)
        return 0
    print(f"study {st.spec.name}: storage {_masked(st.storage)}")
    for key, value in summary.items():
        if not isinstance(value, (dict, list)):
            print(f"  {key}: {value}")
    return 0


def _masked(url: str) -> str:
    from ..study.engine import mask_url

    return mask_url(url)


def _report(args) -> int:
    from .output import announce_files, emit_json, heartbeat

    st = _study(args)
    with heartbeat(f"study report {st.spec.name}: re-simulating the chosen designs, writing report.html"):
        path = st.report(args.out, display_units=args.display_units)
    announce_files(path.parent, ("report.html", "trials.csv"))
    if args.json is not None:
        emit_json(
            {"study": st.spec.name, "report": str(path), "trials_csv": str(path.parent / "trials.csv")}, args.json
        )
    return 0


def _best(args) -> int:
    from .output import emit_json, wrote

    st = _study(args)
    path = st.best(args.out, trial=args.trial)
    wrote(path)
    if args.json is not None:
        emit_json({"study": st.spec.name, "vehicle_file": str(path)}, args.json)
    return 0
