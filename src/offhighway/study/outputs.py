"""What a study gives back: the HTML report with ``trials.csv``, and the chosen design as a
vehicle file.

The report re-runs the baseline and the chosen designs (the knee point of the feasible Pareto
front and the best design of each objective, at most ``n_best``) on every load case and
scenario to show their time histories and ISO 2631 seat values.
"""
from __future__ import annotations

from pathlib import Path

from ..errors import InvalidValueError
from ..fileio import atomic_write_text
from ..maneuvers.standard import is_static_test
from .design import design_changes, design_file_data
from .engine import baseline_row, feasible_pareto, mask_url, open_study, trial_rows
from .evaluate import context
from .spec import StudySpec

#: channels overlaid in the report's time histories
HISTORY_CHANNELS = ["seat.az", "chassis.roll", "tire_fl.fz", "susp_fl.travel"]


def _best_rows(rows, spec: StudySpec, n_best: int):
    front = feasible_pareto(rows, spec)
    chosen = front[:1]
    for i, o in enumerate(spec.objectives):
        if not front:
            break
        sign = 1 if o.direction == "minimize" else -1
        best = min(front, key=lambda r: sign * r.values[o.name])
        if best not in chosen:
            chosen.append(best)
    return chosen[:n_best]


def _histories(spec: StudySpec, ctx, rows_by_label: dict):
    from ..comfort.metrics import evaluate as seat_eval
    histories, seats = {}, {}
    for label, params in rows_by_label.items():
        changes = design_changes(ctx.base, spec.variables, params, source=spec.source)
        histories[label], seats[label] = {}, {}
        for lc in spec.load_cases:
            for sc in spec.scenarios:
                if is_static_test(sc.maneuver):                     # no time history to show
                    continue
                key = f"{lc.name}/{sc.name}"
                try:
                    res = ctx.run(changes, lc, sc)
                except Exception:         # a failed run is already in the trial's record
                    continue
                histories[label][key] = res
                fs = 1.0 / float(res.t[1] - res.t[0])
                seats[label][key] = seat_eval(res["seat.ax"], res["seat.ay"], res["seat.az"], fs)
    return histories, seats


def report_data(spec: StudySpec, storage: str | None = None, n_best: int = 3):
    """The :class:`~offhighway.study.report.ReportData` of a stored study."""
    import optuna
    from .report import ReportData
    study = open_study(spec, storage, create=False)
    ctx = context(spec)
    rows = trial_rows(study, spec)
    baseline = baseline_row(study, spec, ctx.base)
    importances = {}
    complete = [r for r in rows if r.state == "COMPLETE"]
    if len(complete) >= 4:
        import warnings
        for i, o in enumerate(spec.objectives):
            sign = 1.0 if o.direction == "minimize" else -1.0     # PED-ANOVA ranks towards low targets
            try:
                with warnings.catch_warnings():
                    warnings.simplefilter("ignore")
                    importances[o.name] = dict(optuna.importance.get_param_importances(
                        study, target=lambda t, i=i, sign=sign: sign * t.values[i],
                        evaluator=optuna.importance.PedAnovaImportanceEvaluator()))
            except (ValueError, RuntimeError, ImportError):
                pass
    chosen = {"baseline": {}}
    for r in _best_rows(rows, spec, n_best):
        chosen[f"trial {r.number}"] = r.params
    histories, seats = _histories(spec, ctx, chosen)
    notes = [f"Sampler {spec.sampler}; {spec.startup_trials} start-up trials ({spec.startup}); seed {spec.seed}.",
             "Objectives and constraints are from the real-time model; validate a chosen design against the "
             "multibody model with `offhighway validate --vehicle best.toml`.",
             "Load cases add point masses to the sprung body; each scenario's maneuver is built for the load case's "
             "vehicle."]
    from .metrics import parse_metric
    objectives = [{"name": o.name, "direction": o.direction, "unit": o.metric.unit, "doc": _doc(o, spec)}
                  for o in spec.objectives]
    constraints = [{"name": c.name, "unit": c.metric.unit, "doc": _doc(c, spec),
                    "bound": c.upper if c.upper is not None else c.lower,
                    "sense": "<=" if c.upper is not None else ">="} for c in spec.constraints]
    del parse_metric
    variables = [{"name": v.name, "low": v.low, "high": v.high, "log": v.log,
                  "choices": list(v.choices) if v.choices is not None else None} for v in spec.variables]
    return ReportData(title=f"Design study {spec.name}", study_name=spec.name,
                      storage=mask_url(storage or spec.default_storage()), variables=variables, objectives=objectives,
                      constraints=constraints, trials=rows, baseline=baseline, importances=importances,
                      histories=histories, history_channels=list(HISTORY_CHANNELS), seat_values=seats, notes=notes)


def _doc(crit, spec: StudySpec) -> str:
    where = ", ".join(f"{lc.name}/{sc.name}" for lc, sc in spec.pairs(crit))
    bounds = ""
    if getattr(crit, "upper", None) is not None or getattr(crit, "lower", None) is not None:
        bounds = " within " + " and ".join(s for s in (
            f">= {crit.lower:g}" if crit.lower is not None else "", f"<= {crit.upper:g}" if crit.upper is not None else "")
            if s)
    t0 = getattr(crit.metric, "t_start", 0.0) or 0.0
    window = f" after t = {t0:g} s" if t0 else ""
    return f"{crit.aggregate} of {crit.metric.name}{window} over {where}{bounds}: {crit.metric.doc}"


def write_report(spec: StudySpec, out: str | Path, storage: str | None = None) -> Path:
    """Write ``report.html`` and ``trials.csv`` into ``out``; returns the report's path."""
    from .report import write_report as write
    return write(report_data(spec, storage), out)


def choose(spec: StudySpec, storage: str | None = None, trial: int | None = None):
    """The chosen trial's row: ``trial`` by number, else the knee point of the feasible
    Pareto front (the single objective's best for one objective)."""
    study = open_study(spec, storage, create=False)
    rows = trial_rows(study, spec)
    if trial is not None:
        match = [r for r in rows if r.number == trial]
        if not match:
            raise InvalidValueError("<argument>", "trial", trial, f"no such trial in study {spec.name!r}")
        if match[0].state != "COMPLETE":
            raise InvalidValueError("<argument>", "trial", trial, f"trial {trial} is {match[0].state}, not COMPLETE")
        return match[0]
    front = feasible_pareto(rows, spec)
    if not front:
        raise InvalidValueError("<argument>", "trial", None, f"study {spec.name!r} has no feasible complete trial yet")
    return front[0]


def _comment(text: str) -> str:
    """``text`` fit for one TOML comment line: control characters (a line break would end the
    comment and start a key) written as escapes."""
    return "".join(c if c.isprintable() else ascii(c)[1:-1] for c in str(text))


def write_best(spec: StudySpec, out: str | Path, storage: str | None = None, trial: int | None = None) -> Path:
    """Write the chosen design (:func:`choose`) as a vehicle file ``validate`` accepts.  The text
    is checked before anything is written: it must parse back to exactly the design's data and
    load as a vehicle (relative to ``out``'s folder), so a failure leaves an older file as it was;
    the file is then written atomically."""
    import tomllib

    import tomli_w
    from ..errors import FileFormatError
    from ..vehicle.loader import vehicle_from_dict
    row = choose(spec, storage, trial)
    ctx = context(spec)
    changes = design_changes(ctx.base, spec.variables, row.params, source=spec.source)
    data = design_file_data(ctx.base, changes)
    header = [f"# Design of trial {row.number} of study {spec.name!r} ({mask_url(storage or spec.default_storage())}).",
              f"# Base vehicle: {ctx.base.source}",
              "# Design variables: " + ", ".join(f"{k} = {v:.6g}" if isinstance(v, float) else f"{k} = {v}"
                                                for k, v in row.params.items()),
              "# Objectives: " + ", ".join(f"{k} = {v:.6g}" for k, v in row.values.items()),
              "# The load cases' masses are not in this file (it is the vehicle as built)."]
    text = "\n".join("# " + _comment(line[2:]) for line in header) + "\n\n" + tomli_w.dumps(data)
    target = Path(out)
    try:
        back = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise FileFormatError(str(target), "TOML", None, f"the design's text does not parse back ({exc})") from None
    if back != tomllib.loads(tomli_w.dumps(data)):
        raise FileFormatError(str(target), "TOML", None, "the design's text reads back as other data")
    vehicle_from_dict(back, source=str(target), base_dir=target.parent)     # what is written must load
    return atomic_write_text(target, text)
