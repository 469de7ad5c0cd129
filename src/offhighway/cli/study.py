"""``offhighway study run|report|best``: design studies from a study file (or its storage).

* ``study run STUDY.toml [--storage URL] [--trials N] [--workers N | --scheduler ADDR]``
* ``study report STUDY.toml|--storage URL [--study NAME] --out DIR``
* ``study best STUDY.toml|--storage URL [--study NAME] [--trial N] --out best.toml``
"""
from __future__ import annotations

import json


def register(sub) -> None:
    from . import args as ca
    p = sub.add_parser("study", help="suspension design studies (Optuna + Dask): run, report, best")
    ssub = p.add_subparsers(dest="study_command", metavar="ACTION")

    r = ssub.add_parser("run", help="run or resume a study until --trials trials are finished")
    r.add_argument("file", metavar="STUDY.toml", type=ca.input_file("study file"))
    r.add_argument("--storage", metavar="URL", default=None,
                   help="Optuna storage URL (default: sqlite file beside the study file; postgresql://... for many workers)")
    r.add_argument("--trials", type=ca.integer(1, 10 ** 6), default=None, metavar="N",
                   help="finished trials to reach, 1 to 10^6 (default: the file's)")
    g = r.add_mutually_exclusive_group()
    g.add_argument("--workers", type=ca.integer(0, 1024), default=None, metavar="N",
                   help="local Dask worker processes (default: one per core; 0: in this process, no Dask)")
    g.add_argument("--scheduler", default=None, metavar="ADDR", help="a Dask scheduler address (tcp://host:8786)")
    r.add_argument("--no-progress", action="store_true", help="no progress bar")
    r.set_defaults(func=_run)

    for name, helptext in (("report", "write report.html and trials.csv"),
                           ("best", "write the chosen design as a vehicle file")):
        q = ssub.add_parser(name, help=helptext)
        q.add_argument("file", metavar="STUDY.toml", nargs="?", default=None, type=ca.input_file("study file"))
        q.add_argument("--storage", metavar="URL", default=None, help="the study's storage (alone: the stored definition)")
        q.add_argument("--study", metavar="NAME", default=None, help="study name when the storage holds several")
        q.add_argument("--out", required=True, metavar="DIR" if name == "report" else "FILE",
                       type=ca.output_dir if name == "report" else ca.output_file(("toml",)))
        if name == "best":
            q.add_argument("--trial", type=ca.integer(0, 10 ** 9), default=None, metavar="N",
                           help="this trial (default: the knee point)")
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


def _run(args) -> int:
    st = _study(args)
    summary = st.run(trials=args.trials, workers=args.workers, scheduler=args.scheduler,
                     progress=not args.no_progress)
    print(json.dumps(summary, indent=2))
    return 0


def _report(args) -> int:
    path = _study(args).report(args.out)
    print(f"report: {path.resolve()}")
    return 0


def _best(args) -> int:
    path = _study(args).best(args.out, trial=args.trial)
    print(f"vehicle file: {path.resolve()}")
    return 0
