"""What a study gives back: the HTML report with ``trials.csv``, and the chosen design as a
vehicle file.

The report re-runs the baseline and the chosen designs (the knee point of the feasible Pareto
front and the best design of each objective, at most ``n_best``) on every load case and
scenario to show their time histories, spectra and ISO 2631 seat values.

What the report and the frames show of a design (:func:`design_space`): each variable with the
unit its values are in (:func:`variable_unit`: the vehicle file's, SI for the strut's table and
the tyre coefficients), each constraint as the **physical value** of its quantity (the metric
aggregated as the constraint aggregates it: :func:`constraint_quantities`) beside its bound, and
its margin to the bound (positive inside) -- never the solver's constraint function alone.

:data:`REPORT_SECTIONS` is where another module adds a section to the study report (a callable
``(spec, ctx, chosen) -> dict | None``, see :class:`~offhighway.study.rows.ReportData`'s
``sections``).
"""

from __future__ import annotations

import math
import re
from pathlib import Path
from typing import Callable

from ..errors import InvalidValueError
from ..fileio import atomic_write_text
from ..maneuvers.standard import is_static_test
from .design import design_changes, design_file_data
from .engine import baseline_row, feasible_pareto, mask_url, open_study, trial_rows
from .evaluate import COMPLETES, aggregate, context
from .spec import StudySpec, metric_label

#: channels overlaid in the report's time histories
HISTORY_CHANNELS = ["seat.az", "chassis.roll", "tire_fl.fz", "susp_fl.travel"]


def _best_rows(rows, spec: StudySpec, n_best: int):
    front = feasible_pareto(rows, spec)
    chosen = front[:1]
    for _i, o in enumerate(spec.objectives):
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
                if is_static_test(sc.maneuver):  # no time history to show
                    continue
                key = f"{lc.name}/{sc.name}"
                try:
                    res = ctx.run(changes, lc, sc)
                except Exception:  # a failed run is already in the trial's record
                    continue
                histories[label][key] = res
                fs = 1.0 / float(res.t[1] - res.t[0])
                seats[label][key] = seat_eval(res["seat.ax"], res["seat.ay"], res["seat.az"], fs)
    return histories, seats


def report_data(spec: StudySpec, storage: str | None = None, n_best: int = 3):
    """The :class:`~offhighway.study.rows.ReportData` of a stored study."""
    import optuna
    from .rows import ReportData

    study = open_study(spec, storage, create=False)
    ctx = context(spec)
    rows = trial_rows(study, spec)
    baseline = baseline_row(study, spec, ctx.base)
    importances = {}
    complete = [r for r in rows if r.state == "COMPLETE"]
    if len(complete) >= 4:
        import warnings

        for i, o in enumerate(spec.objectives):
            sign = 1.0 if o.direction == "minimize" else -1.0  # PED-ANOVA ranks towards low targets
            try:
                with warnings.catch_warnings():
                    warnings.simplefilter("ignore")
                    importances[o.name] = dict(
                        optuna.importance.get_param_importances(
                            study,
                            target=lambda t, i=i, sign=sign: sign * t.values[i],
                            evaluator=optuna.importance.PedAnovaImportanceEvaluator(),
                        )
                    )
            except (ValueError, RuntimeError, ImportError):
                pass
    chosen = {"baseline": {}}
    for r in _best_rows(rows, spec, n_best):
        chosen[f"trial {r.number}"] = r.params
    histories, seats = _histories(spec, ctx, chosen)
    notes = [
        f"Sampler {spec.sampler}; {spec.startup_trials} start-up trials ({spec.startup}); seed {spec.seed}.",
        "Objectives and constraints are from the real-time model; validate a chosen design against the "
        "multibody model with `offhighway validate --vehicle best.toml`.",
        "Load cases add point masses to the sprung body; each scenario's maneuver is built for the load case's "
        "vehicle.",
    ]
    variables, objectives, constraints = design_space(spec, ctx.base, rows + [baseline])
    constraint_quantities(spec, rows + ([baseline] if baseline is not None else []))
    sections = []
    for hook in REPORT_SECTIONS:
        section = hook(spec, ctx, chosen)
        if section:
            sections.append(section)
    return ReportData(
        title=f"Design study {spec.name}",
        study_name=spec.name,
        storage=mask_url(storage or spec.default_storage()),
        variables=variables,
        objectives=objectives,
        constraints=constraints,
        trials=rows,
        baseline=baseline,
        importances=importances,
        histories=histories,
        history_channels=list(HISTORY_CHANNELS),
        seat_values=seats,
        notes=notes,
        sections=sections,
    )


#: extra sections of the study report: callables ``(spec, ctx, chosen) -> dict | None`` called by
#: :func:`report_data` in order (``chosen``: label -> design parameters of the baseline and the
#: re-run designs); a dict ``{"anchor", "title", "html"}`` becomes a section after the Pareto
#: designs' table (see :attr:`ReportData.sections <offhighway.study.rows.ReportData>`)
REPORT_SECTIONS: list[Callable] = []


def variable_unit(vehicle, variable) -> str:
    """The unit a design variable's values are in (its ``low``, ``high`` and the trials' values):
    the vehicle-file key's unit in the file's ``[units]`` (SI where the file names none), SI for the
    hydro-pneumatic strut's table (:data:`~offhighway.suspension.hydropneumatic.PARAMETER_DOCS`,
    orifice areas m^2 and pressures Pa) and ``-`` for a Magic Formula coefficient; ``""`` where
    the key has no known unit."""
    from ..vehicle.changes import is_tire_coefficient
    from ..vehicle.schema import SCHEMA, SI_UNIT_NAMES, Field

    key = variable.key
    if is_tire_coefficient(key):
        return "-"
    parts = key.split(".")
    node = SCHEMA
    expr = None
    for i, part in enumerate(parts):
        if isinstance(node, str) and node.startswith("HARDPOINTS"):
            expr = "length"  # every hardpoint is a point in the chassis frame
            break
        if isinstance(node, str) and node.startswith("STRUT"):
            return _strut_unit(parts[i:])
        if not isinstance(node, dict) or part not in node:
            return ""
        node = node[part]
    else:
        if isinstance(node, str) and node.startswith("HARDPOINTS"):
            return ""
        if not isinstance(node, Field) or node.kind not in ("number", "vector3", "array"):
            return ""
        expr = node.unit
    if not expr:
        return "-"
    file_units = vehicle.raw.get("units", {}) if isinstance(getattr(vehicle, "raw", None), dict) else {}
    return re.sub(r"[a-z]+", lambda m: str(file_units.get(m.group(0), SI_UNIT_NAMES.get(m.group(0), m.group(0)))), expr)


def _strut_unit(parts: list[str]) -> str:
    """The SI unit of a key inside the strut's table (``precharge_pressure``,
    ``piston_orifice.bump_area`` ...)."""
    from ..suspension.hydropneumatic import ORIFICE_RANGES, PARAMETER_DOCS

    if len(parts) == 1:
        unit = PARAMETER_DOCS.get(parts[0], ("",))[0]
        return "" if unit == "table" else unit
    if len(parts) == 2 and parts[0].endswith("_orifice") and parts[1] in ORIFICE_RANGES:
        return "m^2" if parts[1].endswith("_area") else "Pa"
    return ""


def design_space(spec: StudySpec, base_vehicle, rows=None) -> tuple[list[dict], list[dict], list[dict]]:
    """The report's description of the study: ``(variables, objectives, constraints)`` as
    :class:`~offhighway.study.rows.ReportData` takes them, each with its unit; the constraints
    end with :data:`~offhighway.study.evaluate.COMPLETES`, which every design carries (left out
    where none of ``rows`` has it: a study stored before it existed)."""
    variables = [
        {
            "name": v.name,
            "low": v.low,
            "high": v.high,
            "log": v.log,
            "unit": variable_unit(base_vehicle, v),
            "choices": list(v.choices) if v.choices is not None else None,
        }
        for v in spec.variables
    ]
    objectives = [
        {"name": o.name, "direction": o.direction, "unit": o.metric.unit, "doc": _doc(o, spec)} for o in spec.objectives
    ]
    constraints = [
        {
            "name": c.name,
            "unit": c.metric.unit,
            "doc": _doc(c, spec),
            "lower": c.lower,
            "upper": c.upper,
            "bound": c.upper if c.upper is not None else c.lower,
            "sense": "<=" if c.upper is not None else ">=",
        }
        for c in spec.constraints
    ]
    if rows is not None and not any(COMPLETES in r.constraints for r in rows if r is not None):
        return variables, objectives, constraints
    constraints.append(
        {
            "name": COMPLETES,
            "unit": "-",
            "lower": None,
            "upper": 0.0,
            "bound": 0.0,
            "sense": "<=",
            "doc": "the largest share of a run's duration the design did not get through because the "
            "tractor reached a physical limit (overturned, off the course, no stance); 0: every "
            "run to its end",
        }
    )
    return variables, objectives, constraints


def constraint_quantities(spec: StudySpec, rows) -> None:
    """Fill each row's ``quantities``: per constraint the physical value of its quantity, the
    metric aggregated over the constraint's load cases and scenarios as the constraint
    aggregates it (from the row's stored per-run metrics; NaN where a run's metric is missing),
    and :data:`~offhighway.study.evaluate.COMPLETES`'s share itself."""
    for row in rows:
        q = {}
        for c in spec.constraints:
            pairs = spec.pairs(c)
            keys = [f"{lc.name}/{sc.name}/{metric_label(c.metric)}" for lc, sc in pairs]
            if keys and all(k in row.metrics for k in keys):
                q[c.name] = aggregate(
                    c, [float(row.metrics[k]) for k in keys], [lc.weight * sc.weight for lc, sc in pairs]
                )
            else:
                q[c.name] = math.nan
        if COMPLETES in row.constraints:
            q[COMPLETES] = float(row.constraints[COMPLETES])
        row.quantities = q


def _doc(crit, spec: StudySpec) -> str:
    # the bounds are not repeated here: the report shows the requirement beside it, in its own units
    where = ", ".join(f"{lc.name}/{sc.name}" for lc, sc in spec.pairs(crit))
    t0 = getattr(crit.metric, "t_start", 0.0) or 0.0
    window = f" after t = {t0:g} s" if t0 else ""
    return f"{crit.aggregate} of {crit.metric.name}{window} over {where}: {crit.metric.doc}"


def write_report(spec: StudySpec, out: str | Path, storage: str | None = None, display_units=None) -> Path:
    """Write ``report.html`` and ``trials.csv`` into ``out``; returns the report's path.
    ``display_units``: the units the page shows (:data:`~offhighway.study.report.DISPLAY_UNITS`
    by default; ``{}``: as stored); ``trials.csv`` stays in the stored units."""
    from .report import write_report as write

    return write(report_data(spec, storage), out, display_units=display_units)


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
    header = [
        f"# Design of trial {row.number} of study {spec.name!r} ({mask_url(storage or spec.default_storage())}).",
        f"# Base vehicle: {ctx.base.source}",
        "# Design variables: "
        + ", ".join(f"{k} = {v:.6g}" if isinstance(v, float) else f"{k} = {v}" for k, v in row.params.items()),
        "# Objectives: " + ", ".join(f"{k} = {v:.6g}" for k, v in row.values.items()),
        "# The load cases' masses are not in this file (it is the vehicle as built).",
    ]
    text = "\n".join("# " + _comment(line[2:]) for line in header) + "\n\n" + tomli_w.dumps(data)
    target = Path(out)
    try:
        back = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise FileFormatError(str(target), "TOML", None, f"the design's text does not parse back ({exc})") from None
    if back != tomllib.loads(tomli_w.dumps(data)):
        raise FileFormatError(str(target), "TOML", None, "the design's text reads back as other data")
    vehicle_from_dict(back, source=str(target), base_dir=target.parent)  # what is written must load
    return atomic_write_text(target, text)


def _frame_data(spec: StudySpec, storage: str | None):
    from .rows import ReportData

    study = open_study(spec, storage, create=False)
    ctx = context(spec)
    rows = trial_rows(study, spec)
    constraint_quantities(spec, rows)
    variables, objectives, constraints = design_space(spec, ctx.base, rows)
    return ReportData(
        title="",
        study_name=spec.name,
        storage="",
        variables=variables,
        objectives=objectives,
        constraints=constraints,
        trials=rows,
        baseline=None,
        importances={},
        histories={},
        history_channels=[],
        seat_values={},
        notes=[],
    )


def trials_frame(spec: StudySpec, storage: str | None = None):
    """Every trial as a :class:`pandas.DataFrame` indexed by the trial number, the columns of
    ``trials.csv`` (:func:`~offhighway.study.report.trials_table`): state, the variables
    ``name [unit]``, the objectives, each constraint's physical quantity and its margin,
    feasible, failure, duration [s]; ``df.attrs["units"]``: column -> unit."""
    from .report import trials_frame as frame

    return frame(_frame_data(spec, storage))


def pareto_frame(spec: StudySpec, storage: str | None = None):
    """The feasible Pareto designs (:func:`~offhighway.study.engine.feasible_pareto`, the knee
    point first) as :func:`trials_frame` rows, with a boolean column ``knee``."""
    from .report import trials_frame as frame

    data = _frame_data(spec, storage)
    front = feasible_pareto(data.trials, spec)
    df = frame(data, front)
    df.insert(1, "knee", [i == 0 for i in range(len(front))])
    return df
