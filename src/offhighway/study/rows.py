"""A study's trials as rows, and the selections made from them: the row of one trial
(:class:`TrialRow`, what the engine reads back from storage), everything the report shows
(:class:`ReportData`), a constraint's bounds, quantity and margin, feasibility, the Pareto set of
distinct designs and its knee.  Shared by the engine, the outputs and the report."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from .pareto import knee_point, pareto_mask

if TYPE_CHECKING:  # pragma: no cover
    from ..result import Result

#: the label of the base vehicle in :attr:`ReportData.histories` and :attr:`ReportData.seat_values`
BASELINE_LABEL = "baseline"
#: trial states in the order the summary lists them (others follow alphabetically)
STATES = ("COMPLETE", "PRUNED", "FAIL", "RUNNING", "WAITING")

#: the Pareto front's spread in an objective, relative to the baseline's value, below which the
#: report says the front does not move that objective beyond the noise of the design
SIGNIFICANCE = 0.01


@dataclass
class TrialRow:
    number: int
    state: str  # "COMPLETE", "FAIL", "RUNNING", "PRUNED"
    params: dict[str, float | str]  # design variable -> value
    values: dict[str, float]  # objective name -> value (empty unless COMPLETE)
    constraints: dict[str, float]  # constraint name -> value, feasible when <= 0
    metrics: dict[str, float]  # every computed metric "loadcase/scenario/metric" -> value
    failure: str = ""  # reason for FAIL
    duration_s: float = float("nan")
    #: constraint name -> the physical value of its quantity (the aggregated metric), in the
    #: constraint's unit; where absent it is recovered from the constraint value and its one bound
    quantities: dict[str, float] = field(default_factory=dict)


@dataclass
class ReportData:
    title: str
    study_name: str
    storage: str  # URL shown in the report (password already masked)
    variables: list[dict]  # {"name", "low", "high", "log", "choices", "unit"} (choices None unless
    # categorical; unit optional: the unit of the values)
    objectives: list[dict]  # {"name", "direction", "unit", "doc"}
    constraints: list[dict]  # {"name", "unit", "doc", "bound", "sense"} (sense "<=" or ">="), or with
    # "lower" and/or "upper" (both: feasible within them)
    trials: list[TrialRow]
    baseline: TrialRow | None  # the base vehicle's design evaluated the same way (number = -1)
    importances: dict[str, dict[str, float]]  # objective -> {variable: importance}, may be empty
    histories: dict[str, dict[str, Result]]  # label ("baseline", "trial 12") -> {"loadcase/scenario": Result}
    history_channels: list[str]  # channels to overlay, e.g. ["seat.az", "tire_fl.fz", "chassis.roll"]
    seat_values: dict[str, dict[str, dict]]  # label -> {"loadcase/scenario": comfort.evaluate(...) dict}
    notes: list[str]
    #: extra sections after the Pareto designs' table: {"anchor", "title", "html"} (the html as
    #: given, e.g. the Pareto designs' kinematics of another module)
    sections: list[dict] = field(default_factory=list)
    #: the relative spread below which an objective's front is reported as not significant
    significance: float = SIGNIFICANCE


def as_float(v) -> float:
    """A finite float, or NaN for anything else (None, strings, inf)."""
    try:
        f = float(v)
    except (TypeError, ValueError):
        return math.nan
    return f if math.isfinite(f) else math.nan


def unit_header(name: str, unit) -> str:
    """``name [unit]``, or the name alone without a unit."""
    return f"{name} [{unit}]" if unit else str(name)


def label_with_unit(d: dict) -> str:
    """:func:`unit_header` of a variable, objective or constraint dict (``name``, ``unit``)."""
    return unit_header(d["name"], d.get("unit"))


def constraint_names_of(data: ReportData) -> list[str]:
    """The constraints' names, in the study's order."""
    return [c["name"] for c in data.constraints]


def objective_names_of(data: ReportData) -> list[str]:
    """The objectives' names, in the study's order."""
    return [o["name"] for o in data.objectives]


def directions_of(data: ReportData) -> list[str]:
    """The objectives' directions, ``"minimize"`` or ``"maximize"``."""
    return [
        str(getattr(o.get("direction", "minimize"), "name", o.get("direction", "minimize"))).lower()
        for o in data.objectives
    ]


def bounds(con: dict) -> tuple[float | None, float | None]:
    """``(lower, upper)`` of a constraint (``None`` where it has none)."""
    if "lower" in con or "upper" in con:
        lo, hi = con.get("lower"), con.get("upper")
    elif con.get("sense", "<=") == ">=":
        lo, hi = con.get("bound"), None
    else:
        lo, hi = None, con.get("bound")
    lo = None if lo is None or not math.isfinite(as_float(lo)) else float(lo)
    hi = None if hi is None or not math.isfinite(as_float(hi)) else float(hi)
    return lo, hi


def requirement(con: dict, fmt: str = ".4g", unit: bool = False) -> str:
    """The requirement on the quantity as text: ``>= 0.3``, ``<= 200``, ``0.1 .. 0.5``."""
    lo, hi = bounds(con)
    u = f" {con['unit']}" if unit and con.get("unit") not in (None, "", "-") else ""
    if lo is not None and hi is not None:
        return f"{format(lo, fmt)} .. {format(hi, fmt)}{u}"
    if lo is not None:
        return f">= {format(lo, fmt)}{u}"
    if hi is not None:
        return f"<= {format(hi, fmt)}{u}"
    return ""


def quantity(row: TrialRow, con: dict) -> float:
    """The physical value of the constrained quantity of ``row`` (its ``quantities``; else, for a
    constraint with one bound, recovered from the constraint value g: ``upper + g`` or
    ``lower - g``); NaN where unknown."""
    q = as_float(row.quantities.get(con["name"])) if row.quantities else math.nan
    if math.isfinite(q):
        return q
    g = as_float(row.constraints.get(con["name"]))
    lo, hi = bounds(con)
    if not math.isfinite(g) or (lo is None) == (hi is None):
        return math.nan
    return hi + g if hi is not None else lo - g


def margin(row: TrialRow, con: dict) -> float:
    """The distance of the quantity inside its bound(s), in the quantity's unit: ``-g`` (positive:
    satisfied, negative: violated by that much); NaN where unknown."""
    g = as_float(row.constraints.get(con["name"]))
    if math.isfinite(g):
        return -g + 0.0  # + 0.0: a margin of exactly 0 reads 0, not -0
    q = quantity(row, con)
    lo, hi = bounds(con)
    parts = ([q - lo] if lo is not None else []) + ([hi - q] if hi is not None else [])
    return min(parts) if parts and math.isfinite(q) else math.nan


def is_feasible(row: TrialRow, constraint_names) -> bool:
    """Every named constraint value is present, finite and <= 0 (no constraints: always feasible)."""
    for c in constraint_names:
        g = as_float(row.constraints.get(c))
        if not (g <= 0.0):
            return False
    return True


def complete_trials(data: ReportData) -> list[TrialRow]:
    """The trials in state COMPLETE."""
    return [t for t in data.trials if t.state == "COMPLETE"]


def objective_matrix(rows: list[TrialRow], names: list[str]) -> np.ndarray:
    """The objective values of ``rows`` (a row each, a column per name; NaN where missing)."""
    return np.array([[as_float(r.values.get(n)) for n in names] for r in rows], dtype=float).reshape(
        len(rows), len(names)
    )


def pareto_trials(data: ReportData) -> list[TrialRow]:
    """The Pareto set: non-dominated among the complete, feasible trials with finite objective values,
    each design once, sorted by the first objective (then by number)."""
    names = objective_names_of(data)
    if not names:
        return []
    cons = constraint_names_of(data)
    pool = [t for t in complete_trials(data) if is_feasible(t, cons)]
    if not pool:
        return []
    v = objective_matrix(pool, names)
    mask = pareto_mask(v, directions_of(data))
    front = [t for t, keep in zip(pool, mask) if keep]
    return sorted(distinct_designs(front), key=lambda t: (as_float(t.values.get(names[0])), t.number))


def distinct_designs(rows: list[TrialRow]) -> list[TrialRow]:
    """``rows`` without the trials that repeat an earlier trial's design (a sampler may draw a
    design again; the engine copies its outcome instead of running it twice): the first kept."""
    seen, out = set(), []
    for t in sorted(rows, key=lambda t: t.number):
        key = tuple(sorted(t.params.items(), key=lambda kv: kv[0]))
        if key not in seen:
            seen.add(key)
            out.append(t)
    return out


def knee_trial(data: ReportData, front: list[TrialRow] | None = None) -> TrialRow | None:
    """The knee of the Pareto set (see :func:`~offhighway.study.pareto.knee_point`), or None."""
    front = pareto_trials(data) if front is None else front
    if not front:
        return None
    return front[knee_point(objective_matrix(front, objective_names_of(data)), directions_of(data))]
