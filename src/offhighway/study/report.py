"""The study report: one self-contained HTML page (figures embedded as base64 PNG) and ``trials.csv``.

Sections: summary (trials by state, feasible count, Pareto set size, failure reasons, and a
significance note where the Pareto front moves an objective by less than :data:`SIGNIFICANCE`);
the design space (variables with their units, objectives, constraints); the Pareto front (a scatter
per objective pair, or the objective against the trial number with the best-so-far line for a
single objective) and the table of the Pareto designs with the baseline first; any extra sections
(:attr:`ReportData.sections`); parallel coordinates of variables and objectives; parameter
importances; the constraint boundaries; time histories of the best designs with the baseline's on
top, and their spectra (PSDs of the seat and the front tyre loads, and each design's
transmissibility relative to the baseline's); the ISO 2631 seat values against the baseline; every
trial (folded); notes; definitions.

A constraint is shown as the physical value of its quantity (a pressure in bar, a load ratio, a
travel in mm) beside its bound, with the margin to the bound in a column of its own (positive:
satisfied); the design variables with their units.  The page converts to engineering units
(``display_units``, :data:`DISPLAY_UNITS` by default: bar, l, mm^2, mm, deg); ``trials.csv`` keeps
the stored units (SI, or the vehicle file's for its keys).  Every figure's text is at least
:data:`FS_SMALL` pt at 80 dpi (10 px) and no figure is wider than the page (1200 px), so its
ticks read at >= 10 px in a 1400 px window; each ``<img>`` carries ``data-min-tick-px`` and
``data-min-text-px``, the smallest tick-label and text size drawn in it (px of the PNG).

No external resource is referenced; a small inline script marks
``<body data-images-total=N data-images-decoded=M>`` once the page has loaded (the browser test
reads it), as in :mod:`offhighway.validation.report`.

The data comes in as :class:`ReportData` (filled by the study runner); :func:`render_html` makes the
page, :func:`write_report` writes ``report.html`` and ``trials.csv`` atomically.
"""
from __future__ import annotations

import base64
import csv
import dataclasses
import io
import math
from collections import Counter
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Mapping

import numpy as np

from ..errors import UnitError
from ..fileio import atomic_write_group
from ..validation.report import CSS as _BASE_CSS
from ..validation.report import SCRIPT, _e, _figure, _fmt, _thin
from . import kinematics_panel
from .pareto import knee_point, pareto_mask

if TYPE_CHECKING:  # pragma: no cover
    from ..result import Result

__all__ = ["TrialRow", "ReportData", "render_html", "write_report", "trials_csv", "trials_table", "trials_frame",
           "is_feasible", "pareto_trials", "knee_trial", "quantity", "margin", "significance_notes",
           "BASELINE_LABEL", "STATES", "DISPLAY_UNITS", "SIGNIFICANCE"]

#: the label of the base vehicle in :attr:`ReportData.histories` and :attr:`ReportData.seat_values`
BASELINE_LABEL = "baseline"
#: trial states in the order the summary lists them (others follow alphabetically)
STATES = ("COMPLETE", "PRUNED", "FAIL", "RUNNING", "WAITING")

GREY = "#9a9a9a"
PARETO_COLOR = "#d62728"
BASE_STYLE = dict(marker="*", s=220, color="#1f1f1f", edgecolors="white", linewidths=0.8, zorder=6)
MAX_LABELLED = 20            # Pareto designs labelled with their number in the front plots
MAX_FAILED_LISTED = 20       # trial numbers listed per failure reason
#: the page's units by dimension (a value of any unit of that dimension is shown in these);
#: the files keep the stored units
DISPLAY_UNITS: dict[str, str] = {"Pa": "bar", "m^3": "l", "m^2": "mm^2", "m": "mm", "rad": "deg", "rad/s": "deg/s"}
#: the Pareto front's spread in an objective, relative to the baseline's value, below which the
#: report says the front does not move that objective beyond the noise of the design
SIGNIFICANCE = 0.01
#: font sizes [pt] of the figures, drawn at :data:`DPI`: tick labels and axis labels, the
#: smallest text (legends, annotations), titles
FS_TICK, FS_SMALL, FS_TITLE = 10, 9, 11
#: resolution of the embedded figures [dots per inch]; at most :data:`MAX_FIGURE_WIDTH` inches wide
DPI, MAX_FIGURE_WIDTH = 80, 15.0
#: channels whose spectra the report shows (seat and front tyre loads)
SPECTRUM_CHANNELS = ("seat.az", "tire_fl.fz", "tire_fr.fz")


# ------------------------------------------------------------------------------------ data

@dataclass
class TrialRow:
    number: int
    state: str                      # "COMPLETE", "FAIL", "RUNNING", "PRUNED"
    params: dict[str, float | str]  # design variable -> value
    values: dict[str, float]        # objective name -> value (empty unless COMPLETE)
    constraints: dict[str, float]   # constraint name -> value, feasible when <= 0
    metrics: dict[str, float]       # every computed metric "loadcase/scenario/metric" -> value
    failure: str = ""               # reason for FAIL
    duration_s: float = float("nan")
    #: constraint name -> the physical value of its quantity (the aggregated metric), in the
    #: constraint's unit; where absent it is recovered from the constraint value and its one bound
    quantities: dict[str, float] = field(default_factory=dict)


@dataclass
class ReportData:
    title: str
    study_name: str
    storage: str                    # URL shown in the report (password already masked)
    variables: list[dict]           # {"name", "low", "high", "log", "choices", "unit"} (choices None unless
                                    # categorical; unit optional: the unit of the values)
    objectives: list[dict]          # {"name", "direction", "unit", "doc"}
    constraints: list[dict]         # {"name", "unit", "doc", "bound", "sense"} (sense "<=" or ">="), or with
                                    # "lower" and/or "upper" (both: feasible within them)
    trials: list[TrialRow]
    baseline: TrialRow | None       # the base vehicle's design evaluated the same way (number = -1)
    importances: dict[str, dict[str, float]]   # objective -> {variable: importance}, may be empty
    histories: dict[str, dict[str, Result]]    # label ("baseline", "trial 12") -> {"loadcase/scenario": Result}
    history_channels: list[str]     # channels to overlay, e.g. ["seat.az", "tire_fl.fz", "chassis.roll"]
    seat_values: dict[str, dict[str, dict]]    # label -> {"loadcase/scenario": comfort.evaluate(...) dict}
    notes: list[str]
    #: extra sections after the Pareto designs' table: {"anchor", "title", "html"} (the html as
    #: given, e.g. the Pareto designs' kinematics of another module)
    sections: list[dict] = field(default_factory=list)
    #: the relative spread below which an objective's front is reported as not significant
    significance: float = SIGNIFICANCE


# ------------------------------------------------------------------------------------ helpers

def _num(v) -> float:
    """A finite float, or NaN for anything else (None, strings, inf)."""
    try:
        f = float(v)
    except (TypeError, ValueError):
        return math.nan
    return f if math.isfinite(f) else math.nan


def _unit_header(name: str, unit) -> str:
    return f"{name} [{unit}]" if unit else str(name)


def _label_with_unit(d: dict) -> str:
    return _unit_header(d["name"], d.get("unit"))


def _constraint_names(data: ReportData) -> list[str]:
    return [c["name"] for c in data.constraints]


def _objective_names(data: ReportData) -> list[str]:
    return [o["name"] for o in data.objectives]


def _directions(data: ReportData) -> list[str]:
    return [str(getattr(o.get("direction", "minimize"), "name", o.get("direction", "minimize"))).lower()
            for o in data.objectives]


def bounds(con: dict) -> tuple[float | None, float | None]:
    """``(lower, upper)`` of a constraint (``None`` where it has none)."""
    if "lower" in con or "upper" in con:
        lo, hi = con.get("lower"), con.get("upper")
    elif con.get("sense", "<=") == ">=":
        lo, hi = con.get("bound"), None
    else:
        lo, hi = None, con.get("bound")
    lo = None if lo is None or not math.isfinite(_num(lo)) else float(lo)
    hi = None if hi is None or not math.isfinite(_num(hi)) else float(hi)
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
    q = _num(row.quantities.get(con["name"])) if row.quantities else math.nan
    if math.isfinite(q):
        return q
    g = _num(row.constraints.get(con["name"]))
    lo, hi = bounds(con)
    if not math.isfinite(g) or (lo is None) == (hi is None):
        return math.nan
    return hi + g if hi is not None else lo - g


def margin(row: TrialRow, con: dict) -> float:
    """The distance of the quantity inside its bound(s), in the quantity's unit: ``-g`` (positive:
    satisfied, negative: violated by that much); NaN where unknown."""
    g = _num(row.constraints.get(con["name"]))
    if math.isfinite(g):
        return -g + 0.0                  # + 0.0: a margin of exactly 0 reads 0, not -0
    q = quantity(row, con)
    lo, hi = bounds(con)
    parts = ([q - lo] if lo is not None else []) + ([hi - q] if hi is not None else [])
    return min(parts) if parts and math.isfinite(q) else math.nan


def is_feasible(row: TrialRow, constraint_names) -> bool:
    """Every named constraint value is present, finite and <= 0 (no constraints: always feasible)."""
    for c in constraint_names:
        g = _num(row.constraints.get(c))
        if not (g <= 0.0):
            return False
    return True


def _complete(data: ReportData) -> list[TrialRow]:
    return [t for t in data.trials if t.state == "COMPLETE"]


def _objective_matrix(rows: list[TrialRow], names: list[str]) -> np.ndarray:
    return np.array([[_num(r.values.get(n)) for n in names] for r in rows], dtype=float).reshape(len(rows), len(names))


def pareto_trials(data: ReportData) -> list[TrialRow]:
    """The Pareto set: non-dominated among the complete, feasible trials with finite objective values,
    each design once, sorted by the first objective (then by number)."""
    names = _objective_names(data)
    if not names:
        return []
    cons = _constraint_names(data)
    pool = [t for t in _complete(data) if is_feasible(t, cons)]
    if not pool:
        return []
    v = _objective_matrix(pool, names)
    mask = pareto_mask(v, _directions(data))
    front = [t for t, keep in zip(pool, mask) if keep]
    return sorted(distinct_designs(front), key=lambda t: (_num(t.values.get(names[0])), t.number))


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
    return front[knee_point(_objective_matrix(front, _objective_names(data)), _directions(data))]


class _Var:
    """A design variable's numeric plot coordinate: categorical -> choice index, log -> log10."""

    def __init__(self, spec: dict):
        self.name = spec["name"]
        self.unit = spec.get("unit") or ""
        self.choices = list(spec["choices"]) if spec.get("choices") is not None else None
        self.log = bool(spec.get("log")) and self.choices is None
        self.low = _num(spec.get("low"))
        self.high = _num(spec.get("high"))
        if self.log and not (self.low > 0 and self.high > 0):
            self.log = False

    def coord(self, v) -> float:
        """Plot coordinate of a raw value (NaN when missing or not plottable)."""
        if self.choices is not None:
            for i, c in enumerate(self.choices):
                if v == c or str(v) == str(c):
                    return float(i)
            return math.nan
        f = _num(v)
        if self.log:
            return math.log10(f) if f > 0 else math.nan
        return f

    def coords(self, rows) -> np.ndarray:
        return np.array([self.coord(r.params.get(self.name)) for r in rows], dtype=float)

    @property
    def label(self) -> str:
        """The name with the unit of its values (``precharge [bar]``)."""
        return _unit_header(self.name, self.unit if self.choices is None else "")

    @property
    def axis_label(self) -> str:
        return f"{self.label} (log)" if self.log else self.label

    def bounds(self) -> tuple[float, float]:
        """Coordinate range of the design space (NaN where not declared)."""
        if self.choices is not None:
            return 0.0, float(max(len(self.choices) - 1, 0))
        if self.log:
            return math.log10(self.low), math.log10(self.high)
        return self.low, self.high

    def style_axis(self, ax, which: str = "x") -> None:
        """Categorical: one tick per choice; log-scaled: ticks labelled with the values themselves."""
        if self.log:
            from matplotlib.ticker import FuncFormatter
            (ax.xaxis if which == "x" else ax.yaxis).set_major_formatter(FuncFormatter(lambda v, _p=None: f"{10 ** v:.3g}"))
        if self.choices is not None:
            ticks = list(range(len(self.choices)))
            labels = [str(c) for c in self.choices]
            if which == "x":
                ax.set_xticks(ticks)
                ax.set_xticklabels(labels, fontsize=FS_TICK)
            else:
                ax.set_yticks(ticks)
                ax.set_yticklabels(labels, fontsize=FS_TICK)

    def fmt(self, v) -> str:
        if self.choices is not None:
            return "" if v is None else str(v)
        return _fmt(_num(v), ".4g", "")


def _fmt_param(spec_by_name: dict, name: str, v) -> str:
    var = spec_by_name.get(name)
    if var is not None:
        return var.fmt(v)
    return str(v) if isinstance(v, str) else _fmt(_num(v), ".4g", "")


def _plain(ax) -> None:
    """Tick labels at :data:`FS_TICK`, at most 6 ticks per linear axis (10 pt labels of numbers
    with many digits would run into each other), a light grid."""
    from matplotlib.ticker import AutoLocator, FuncFormatter, LogLocator, MaxNLocator, NullFormatter
    ax.tick_params(labelsize=FS_TICK)
    for axis in (ax.xaxis, ax.yaxis):
        if isinstance(axis.get_major_locator(), AutoLocator):          # not log, not fixed (categories)
            axis.set_major_locator(MaxNLocator(nbins=5, steps=[1, 2, 2.5, 5, 10]))
        elif isinstance(axis.get_major_locator(), LogLocator):         # plain text: mathtext is off
            axis.set_major_formatter(FuncFormatter(_log_label))
            axis.set_minor_formatter(NullFormatter())
    ax.grid(True, lw=0.3)


def _log_label(v, _pos=None) -> str:
    """A log axis' tick label without mathtext: ``0.3``, ``10``, ``1e-06``."""
    return f"{v:g}" if 1e-3 <= abs(v) < 1e4 else f"{v:.0e}"


class _Png(str):
    """A figure as a PNG data URI, with the smallest tick-label and text sizes drawn in it [px]."""
    tick_px: float = math.nan
    text_px: float = math.nan


def png_data_uri(fig, dpi: int = DPI) -> _Png:
    """The figure as a base64 PNG data URI that knows its smallest fonts (visible, non-empty tick
    labels of every axis, colour bars included; every visible text), in pixels of the PNG."""
    from matplotlib.text import Text
    w = fig.get_figwidth()
    if w > MAX_FIGURE_WIDTH:           # wider than the page would shrink its text in the browser
        fig.set_size_inches(MAX_FIGURE_WIDTH, fig.get_figheight() * MAX_FIGURE_WIDTH / w)
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=dpi)
    out = _Png("data:image/png;base64," + base64.b64encode(buf.getvalue()).decode("ascii"))
    ticks = [lab.get_fontsize() for ax in fig.axes for axis in (ax.xaxis, ax.yaxis)
             for lab in axis.get_ticklabels(which="both") if lab.get_visible() and lab.get_text().strip()]
    texts = [t.get_fontsize() for t in fig.findobj(Text) if t.get_visible() and t.get_text().strip()]
    out.tick_px = min(ticks) * dpi / 72.0 if ticks else math.nan
    out.text_px = min(texts) * dpi / 72.0 if texts else math.nan
    return out


def _img(uri: str, alt: str) -> str:
    """An embedded figure with its caption; ``data-min-tick-px``/``data-min-text-px`` where known."""
    attrs = ""
    for key, name in (("tick_px", "data-min-tick-px"), ("text_px", "data-min-text-px")):
        v = getattr(uri, key, math.nan)
        if math.isfinite(v):
            attrs += f' {name}="{v:.2f}"'
    return (f'<figure><img src="{uri}" alt="{_e(alt)}"{attrs}>'
            f"<figcaption>{_e(alt)}</figcaption></figure>")


class _Units:
    """The page's units: a unit of a dimension in ``display_units`` is shown in that unit."""

    def __init__(self, display_units: Mapping[str, str] | None):
        from ..units import dim_name, parse_unit
        self.by_dim: dict = {}
        for stored, shown in (display_units or {}).items():
            try:
                a, b = parse_unit(str(stored)), parse_unit(str(shown))
            except (KeyError, ValueError) as exc:
                raise UnitError("<display_units>", str(stored), shown, f"not a unit ({exc})") from None
            if a.dim != b.dim:
                raise UnitError("<display_units>", str(stored), shown,
                                f"{stored!r} is {dim_name(a.dim)}, {shown!r} is {dim_name(b.dim)}")
            self.by_dim[a.dim] = (str(shown), b.factor)

    def of(self, unit) -> tuple[str, float]:
        """``(shown unit, factor)``: a value in ``unit`` times ``factor`` is the shown value."""
        from ..units import DIMENSIONLESS, parse_unit
        if not unit or unit == "-" or not self.by_dim:
            return unit, 1.0
        try:
            u = parse_unit(str(unit))
        except (KeyError, ValueError):
            return unit, 1.0                     # a unit the table does not know is shown as it is
        hit = self.by_dim.get(u.dim)
        if hit is None or u.dim == DIMENSIONLESS:
            return unit, 1.0
        return hit[0], u.factor / hit[1]


def _scaled(d: Mapping, factors: Mapping[str, float]) -> dict:
    out = {}
    for k, v in d.items():
        f = factors.get(k, 1.0)
        out[k] = v * f if f != 1.0 and isinstance(v, (int, float, np.floating)) and not isinstance(v, bool) else v
    return out


def displayed(data: ReportData, display_units: Mapping[str, str] | None = None) -> ReportData:
    """``data`` in the page's units (:data:`DISPLAY_UNITS` when None): the variables' bounds and
    values, objectives, constraint bounds, values and quantities, and the channels of the time
    histories, each scaled to its shown unit (a unit the table does not name, or a dimensionless
    one, stays)."""
    units = _Units(DISPLAY_UNITS if display_units is None else display_units)
    if not units.by_dim:
        return data
    vf, of, cf = {}, {}, {}
    variables, objectives, constraints = [], [], []
    for v in data.variables:
        unit, f = units.of(v.get("unit")) if v.get("choices") is None else (v.get("unit"), 1.0)
        vf[v["name"]] = f
        variables.append(dict(v, unit=unit, low=_num(v.get("low")) * f if v.get("low") is not None else None,
                              high=_num(v.get("high")) * f if v.get("high") is not None else None))
    for o in data.objectives:
        unit, f = units.of(o.get("unit"))
        of[o["name"]] = f
        objectives.append(dict(o, unit=unit))
    for c in data.constraints:
        unit, f = units.of(c.get("unit"))
        cf[c["name"]] = f
        new = dict(c, unit=unit)
        for key in ("bound", "lower", "upper"):
            if c.get(key) is not None and math.isfinite(_num(c[key])):
                new[key] = _num(c[key]) * f
        constraints.append(new)

    def row(t: TrialRow | None):
        if t is None:
            return None
        return dataclasses.replace(t, params=_scaled(t.params, vf), values=_scaled(t.values, of),
                                   constraints=_scaled(t.constraints, cf), quantities=_scaled(t.quantities, cf))

    wanted = set(data.history_channels) | set(SPECTRUM_CHANNELS)
    histories = {}
    for lab, runs in data.histories.items():
        histories[lab] = {}
        for key, res in runs.items():
            from ..result import Result
            chans, cunits = {}, {}
            for ch in wanted:
                if ch in res:
                    cunits[ch], f = units.of(res.units.get(ch, ""))
                    chans[ch] = np.asarray(res[ch], dtype=float) * f
            histories[lab][key] = Result(res.t, chans, cunits, {})
    return dataclasses.replace(data, variables=variables, objectives=objectives, constraints=constraints,
                               trials=[row(t) for t in data.trials], baseline=row(data.baseline), histories=histories)


def _no_figure_note(text: str) -> str:
    return f"<p class=note>{_e(text)}</p>"


# ------------------------------------------------------------------------------------ figures

def _pair_axes(fig, npairs: int, ncol: int):
    nrow = max(1, math.ceil(npairs / ncol))
    return [fig.add_subplot(nrow, ncol, k + 1) for k in range(npairs)]


def pareto_pairs_figure(data: ReportData, front: list[TrialRow], knee: TrialRow | None) -> str:
    """A scatter for every objective pair: complete trials grey (infeasible as crosses), the Pareto set
    red and connected in the order of the x objective, the baseline as a star, the knee labelled."""
    objs = data.objectives
    names = _objective_names(data)
    cons = _constraint_names(data)
    pairs = [(i, j) for i in range(len(objs)) for j in range(i + 1, len(objs))]
    ncol = min(3, len(pairs))
    nrow = max(1, math.ceil(len(pairs) / ncol))
    fig = _figure(8.0, 5.6) if len(pairs) == 1 else _figure(4.6 * ncol + 0.6, 4.0 * nrow)
    axes = _pair_axes(fig, len(pairs), ncol)
    comp = _complete(data)
    feas = np.array([is_feasible(t, cons) for t in comp], dtype=bool)
    V = _objective_matrix(comp, names)
    F = _objective_matrix(front, names)
    pnum = {t.number for t in front}
    for ax, (i, j) in zip(axes, pairs):
        if feas.any():
            ax.scatter(V[feas, i], V[feas, j], s=14, color=GREY, alpha=0.7, label="feasible trials", zorder=2)
        if (~feas).any():
            ax.scatter(V[~feas, i], V[~feas, j], s=18, marker="x", color="#e39a3a", alpha=0.9, lw=1.0,
                       label="infeasible trials", zorder=2)
        if len(front):
            order = np.argsort(F[:, i], kind="stable")
            ax.plot(F[order, i], F[order, j], "-", color=PARETO_COLOR, lw=1.0, alpha=0.8, zorder=3)
            ax.scatter(F[:, i], F[:, j], s=34, color=PARETO_COLOR, edgecolors="k", linewidths=0.5,
                       label=f"Pareto set ({len(front)})", zorder=4)
            if len(front) <= MAX_LABELLED:
                for t, x, y in zip(front, F[:, i], F[:, j]):
                    if knee is not None and t.number == knee.number:
                        continue
                    ax.annotate(str(t.number), (x, y), xytext=(3, 3), textcoords="offset points", fontsize=FS_SMALL,
                                color="#7a1010")
        if knee is not None and knee.number in pnum:
            kx, ky = _num(knee.values.get(names[i])), _num(knee.values.get(names[j]))
            ax.scatter([kx], [ky], s=120, facecolors="none", edgecolors="#1f77b4", linewidths=2.0, zorder=5,
                       label=f"knee (trial {knee.number})")
            ax.annotate(f"knee: trial {knee.number}", (kx, ky), xytext=(8, -14), textcoords="offset points",
                        fontsize=FS_TICK, color="#1f77b4", fontweight="bold",
                        arrowprops=dict(arrowstyle="-", color="#1f77b4", lw=0.8))
        if data.baseline is not None:
            bx, by = _num(data.baseline.values.get(names[i])), _num(data.baseline.values.get(names[j]))
            if math.isfinite(bx) and math.isfinite(by):
                ax.scatter([bx], [by], label="baseline", **BASE_STYLE)
        ax.set_xlabel(f"{_label_with_unit(objs[i])} ({_directions(data)[i]})", fontsize=FS_TICK)
        ax.set_ylabel(f"{_label_with_unit(objs[j])} ({_directions(data)[j]})", fontsize=FS_TICK)
        _plain(ax)
    if axes:
        axes[0].legend(fontsize=FS_SMALL, loc="best")
    fig.suptitle("Objective pairs: the Pareto set (red, joined in x order) among the complete trials",
                 fontsize=FS_TITLE)
    fig.tight_layout(rect=(0, 0, 1, 0.95))
    return png_data_uri(fig)


def single_objective_figure(data: ReportData, front: list[TrialRow]) -> str:
    """The one objective against the trial number, with the best-so-far line over feasible trials."""
    obj = data.objectives[0]
    name = obj["name"]
    sign = -1.0 if _directions(data)[0].startswith("max") else 1.0
    cons = _constraint_names(data)
    comp = sorted(_complete(data), key=lambda t: t.number)
    num = np.array([t.number for t in comp], dtype=float)
    val = np.array([_num(t.values.get(name)) for t in comp], dtype=float)
    feas = np.array([is_feasible(t, cons) for t in comp], dtype=bool)
    fig = _figure(11, 4.2)
    ax = fig.add_subplot(1, 1, 1)
    if feas.any():
        ax.scatter(num[feas], val[feas], s=16, color=GREY, label="feasible trials", zorder=2)
    if (~feas).any():
        ax.scatter(num[~feas], val[~feas], s=20, marker="x", color="#e39a3a", label="infeasible trials", zorder=2)
    best, best_line = math.inf, []
    for v, ok in zip(val, feas):
        if ok and math.isfinite(v) and sign * v < best:
            best = sign * v
        best_line.append(sign * best if math.isfinite(best) else math.nan)
    if len(num):
        ax.step(num, best_line, where="post", color=PARETO_COLOR, lw=1.5, label="best so far (feasible)", zorder=3)
    for t in front:
        ax.scatter([t.number], [_num(t.values.get(name))], s=60, color=PARETO_COLOR, edgecolors="k", zorder=4)
        ax.annotate(f"best: trial {t.number}", (t.number, _num(t.values.get(name))), xytext=(6, 6),
                    textcoords="offset points", fontsize=FS_TICK, color="#7a1010")
    if data.baseline is not None and math.isfinite(_num(data.baseline.values.get(name))):
        ax.axhline(_num(data.baseline.values.get(name)), color="#1f1f1f", ls="--", lw=1.0, label="baseline")
    ax.set_xlabel("trial number", fontsize=FS_TICK)
    ax.set_ylabel(f"{_label_with_unit(obj)} ({_directions(data)[0]})", fontsize=FS_TICK)
    _plain(ax)
    ax.legend(fontsize=FS_SMALL, loc="best")
    ax.set_title(f"{name} over the trials", fontsize=FS_TITLE)
    fig.tight_layout()
    return png_data_uri(fig)


def parallel_figure(data: ReportData, front: list[TrialRow]) -> str:
    """Parallel coordinates of every variable and objective, each axis normalised to [0, 1]."""
    import matplotlib
    from matplotlib import cm, colors
    from matplotlib.collections import LineCollection
    vars_ = [_Var(v) for v in data.variables]
    names = _objective_names(data)
    comp = _complete(data)
    rows = comp + ([data.baseline] if data.baseline is not None else [])
    cols, labels, ranges = [], [], []
    for var in vars_:
        c = var.coords(rows)
        lo, hi = var.bounds()
        if not (math.isfinite(lo) and math.isfinite(hi) and hi > lo):
            fin = c[np.isfinite(c)]
            lo, hi = (float(fin.min()), float(fin.max())) if fin.size else (0.0, 1.0)
        cols.append(c)
        labels.append(var.axis_label)
        ranges.append((lo, hi, var))
    for o in data.objectives:
        c = np.array([_num(r.values.get(o["name"])) for r in rows], dtype=float)
        fin = c[np.isfinite(c)]
        lo, hi = (float(fin.min()), float(fin.max())) if fin.size else (0.0, 1.0)
        cols.append(c)
        labels.append(_label_with_unit(o))
        ranges.append((lo, hi, None))
    M = np.column_stack(cols) if cols else np.zeros((len(rows), 0))
    N = np.empty_like(M)
    for k, (lo, hi, _) in enumerate(ranges):
        N[:, k] = (M[:, k] - lo) / (hi - lo) if hi > lo else 0.5
    m = M.shape[1]
    x = np.arange(m, dtype=float)
    fig = _figure(min(MAX_FIGURE_WIDTH, max(8.0, 1.4 * m + 2.5)), 5.8)
    ax = fig.add_subplot(1, 1, 1)
    ncomp = len(comp)
    first = M[:ncomp, len(vars_)] if names else np.zeros(ncomp)
    fin = first[np.isfinite(first)]
    norm = colors.Normalize(vmin=float(fin.min()) if fin.size else 0.0,
                            vmax=float(fin.max()) if fin.size and fin.max() > fin.min() else
                            (float(fin.min()) + 1.0 if fin.size else 1.0))
    cmap = matplotlib.colormaps["viridis"]
    pset = {t.number for t in front}

    def segments(idx):
        segs, cl = [], []
        for r in idx:
            col = cmap(norm(first[r])) if math.isfinite(first[r]) else (0.6, 0.6, 0.6, 1.0)
            for a in range(m - 1):
                y0, y1 = N[r, a], N[r, a + 1]
                if math.isfinite(y0) and math.isfinite(y1):
                    segs.append([(x[a], y0), (x[a + 1], y1)])
                    cl.append(col)
        return segs, cl

    others = [r for r in range(ncomp) if comp[r].number not in pset]
    pareto_idx = [r for r in range(ncomp) if comp[r].number in pset]
    segs, cl = segments(others)
    if segs:
        ax.add_collection(LineCollection(segs, colors=cl, linewidths=0.8, alpha=0.35, zorder=2))
    segs, cl = segments(pareto_idx)
    if segs:
        ax.add_collection(LineCollection(segs, colors="k", linewidths=3.4, alpha=0.9, zorder=3))
        ax.add_collection(LineCollection(segs, colors=cl, linewidths=2.2, alpha=1.0, zorder=4))
    if data.baseline is not None and m > 1:
        ax.plot(x, N[-1], "--", color="#1f1f1f", lw=1.6, marker="*", ms=9, zorder=5, label="baseline")
        ax.legend(fontsize=FS_SMALL, loc="upper right")
    box = dict(boxstyle="round,pad=0.15", fc="white", ec="none", alpha=0.8)
    for k, (lo, hi, var) in enumerate(ranges):
        ax.axvline(x[k], color="#555", lw=0.8, zorder=1)
        if var is not None and var.choices is not None:
            n = max(len(var.choices) - 1, 1)
            for i, ch in enumerate(var.choices):
                ax.text(x[k] + 0.06, i / n if len(var.choices) > 1 else 0.5, str(ch), fontsize=FS_SMALL, va="center",
                        bbox=box, zorder=7)
        else:
            fmt = (lambda v: _fmt(10 ** v, ".3g")) if var is not None and var.log else (lambda v: _fmt(v, ".3g"))
            ax.text(x[k], -0.04, fmt(lo), fontsize=FS_SMALL, ha="center", va="top", bbox=box, zorder=7)
            ax.text(x[k], 1.04, fmt(hi), fontsize=FS_SMALL, ha="center", va="bottom", bbox=box, zorder=7)
    ax.set_xticks(x)
    ax.set_xticklabels(labels, fontsize=FS_TICK, rotation=20, ha="right")
    finite_n = N[np.isfinite(N)]
    ymin = min(-0.12, float(finite_n.min()) - 0.05) if finite_n.size else -0.12
    ymax = max(1.12, float(finite_n.max()) + 0.05) if finite_n.size else 1.12
    ax.set_xlim(-0.3, max(m - 1, 0) + 0.5)
    ax.set_ylim(ymin, ymax)
    ax.set_yticks([0, 0.5, 1])
    ax.set_ylabel("normalised", fontsize=FS_TICK)
    ax.tick_params(labelsize=FS_TICK)
    if names:
        sm = cm.ScalarMappable(norm=norm, cmap=cmap)
        sm.set_array([])
        cb = fig.colorbar(sm, ax=ax, fraction=0.03, pad=0.02)
        cb.set_label(_label_with_unit(data.objectives[0]), fontsize=FS_TICK)
        cb.ax.tick_params(labelsize=FS_TICK)
    ax.set_title("Parallel coordinates: every complete trial coloured by the first objective, "
                 "Pareto designs bold", fontsize=FS_TITLE)
    fig.tight_layout()
    return png_data_uri(fig)


def importance_figure(data: ReportData) -> str:
    items = [(o, imp) for o, imp in data.importances.items() if imp]
    ncol = min(3, len(items))
    nrow = math.ceil(len(items) / ncol)
    nvar = max(len(imp) for _, imp in items)
    fig = _figure(4.6 * ncol + 0.8, (0.38 * nvar + 1.5) * nrow)
    for k, (o, imp) in enumerate(items):
        ax = fig.add_subplot(nrow, ncol, k + 1)
        pairs = sorted(((str(v), _num(w)) for v, w in imp.items()), key=lambda p: -(p[1] if math.isfinite(p[1]) else -1))
        y = np.arange(len(pairs))
        ax.barh(y, [0.0 if not math.isfinite(w) else w for _, w in pairs], color="#1f77b4")
        ax.set_yticks(y)
        ax.set_yticklabels([v for v, _ in pairs], fontsize=FS_TICK)
        ax.invert_yaxis()
        ax.set_title(f"importance for {o}", fontsize=FS_TITLE)
        ax.tick_params(labelsize=FS_TICK)
        ax.grid(True, axis="x", lw=0.3)
    fig.tight_layout()
    return png_data_uri(fig)


def _top_variables(data: ReportData, n: int = 2) -> list[_Var]:
    vars_ = [_Var(v) for v in data.variables]
    if not data.importances:
        return vars_[:n]
    score = {v.name: 0.0 for v in vars_}
    for imp in data.importances.values():
        for name, w in imp.items():
            if name in score and math.isfinite(_num(w)):
                score[name] += _num(w)
    ranked = sorted(vars_, key=lambda v: -score[v.name])   # stable: declaration order breaks ties
    return ranked[:n]


def _bound_lines(ax, con: dict, values: np.ndarray, horizontal: bool = True) -> None:
    """The bound(s) of ``con`` as black lines, the violating side shaded red."""
    lo, hi = bounds(con)
    fin = values[np.isfinite(values)]
    ref = [b for b in (lo, hi) if b is not None]
    pool = [float(fin.min()), float(fin.max())] if fin.size else []
    pool += ref
    low_all, high_all = (min(pool), max(pool)) if pool else (0.0, 1.0)
    pad = 0.1 * max(high_all - low_all, 0.05 * max((abs(b) for b in ref), default=0.0), 1e-12)
    vmin, vmax = low_all - pad, high_all + pad
    line = ax.axhline if horizontal else ax.axvline
    span_fn = ax.axhspan if horizontal else ax.axvspan
    if lo is not None:
        line(lo, color="k", lw=1.2, zorder=1)
        span_fn(vmin, lo, color="#d62728", alpha=0.08, zorder=0)
    if hi is not None:
        line(hi, color="k", lw=1.2, zorder=1)
        span_fn(hi, vmax, color="#d62728", alpha=0.08, zorder=0)
    (ax.set_ylim if horizontal else ax.set_xlim)(vmin, vmax)


def constraint_figure(data: ReportData, con: dict, front: list[TrialRow]) -> str:
    """Left: the constrained quantity over the two most important variables (filled contours of
    its value, the bound as a black line, points that meet or violate it); right: the quantity
    against every objective, the bound(s) drawn and the violating side shaded."""
    from matplotlib import colors
    name = con["name"]
    cons = _constraint_names(data)
    comp = [t for t in _complete(data) if math.isfinite(quantity(t, con))]
    q = np.array([quantity(t, con) for t in comp], dtype=float)
    ok = np.array([is_feasible(t, cons) for t in comp], dtype=bool)
    own = np.array([margin(t, con) >= 0 for t in comp], dtype=bool)
    lo, hi = bounds(con)
    req = requirement(con)
    top = _top_variables(data, 2)
    objs = data.objectives
    npanel = (1 if top else 0) + len(objs)
    ncol = min(npanel, 3)
    nrow = max(1, math.ceil(npanel / ncol))
    fig = _figure(4.6 * ncol + 0.6, 4.0 * nrow)
    k = 1
    qlab = _label_with_unit(con)
    pset = {t.number for t in front}
    isp = np.array([t.number in pset for t in comp], dtype=bool)
    if top:
        ax = fig.add_subplot(nrow, ncol, k)
        k += 1
        if len(top) >= 2:
            xv, yv = top[0].coords(comp), top[1].coords(comp)
            fin = np.isfinite(xv) & np.isfinite(yv)
            drawn = False
            if fin.sum() >= 3 and np.ptp(xv[fin]) > 0 and np.ptp(yv[fin]) > 0:
                try:
                    import matplotlib.tri as mtri
                    tri = mtri.Triangulation(xv[fin], yv[fin])
                    qf = q[fin]
                    one = (lo is None) != (hi is None)
                    if one:
                        b = lo if lo is not None else hi
                        eps = max(float(np.ptp(qf)), abs(b), 1e-300) * 1e-6
                        norm = colors.TwoSlopeNorm(vcenter=b, vmin=min(b - eps, float(qf.min())),
                                                   vmax=max(b + eps, float(qf.max())))
                        cmap = "RdYlGn" if lo is not None else "RdYlGn_r"     # red where it is violated
                    else:
                        norm, cmap = colors.Normalize(float(qf.min()), float(qf.max())), "viridis"
                    cs = ax.tricontourf(tri, qf, levels=14, cmap=cmap, norm=norm, alpha=0.45, zorder=1)
                    cb = fig.colorbar(cs, ax=ax, fraction=0.046, pad=0.03)
                    cb.set_label(qlab, fontsize=FS_SMALL)
                    cb.ax.tick_params(labelsize=FS_TICK)
                    levels = [b for b in (lo, hi) if b is not None and qf.min() < b < qf.max()]
                    if levels:
                        ax.tricontour(tri, qf, levels=sorted(levels), colors="k", linewidths=1.6, zorder=3)
                    drawn = True
                except Exception:          # degenerate triangulation: the points alone show the region
                    drawn = False
            ax.scatter(xv[own], yv[own], s=16, color="#2ca02c", edgecolors="k", linewidths=0.3,
                       label=f"{req} met", zorder=4)
            ax.scatter(xv[~own], yv[~own], s=22, marker="x", color="#d62728", lw=1.1,
                       label=f"{req} violated", zorder=4)
            if isp.any():
                ax.scatter(xv[isp], yv[isp], s=70, facecolors="none", edgecolors="#1f1f1f", linewidths=1.2,
                           label="Pareto set", zorder=5)
            if data.baseline is not None:
                bx = top[0].coord(data.baseline.params.get(top[0].name))
                by = top[1].coord(data.baseline.params.get(top[1].name))
                if math.isfinite(bx) and math.isfinite(by):
                    ax.scatter([bx], [by], label="baseline", **BASE_STYLE)
            ax.set_xlabel(top[0].axis_label, fontsize=FS_TICK)
            ax.set_ylabel(top[1].axis_label, fontsize=FS_TICK)
            top[0].style_axis(ax, "x")
            top[1].style_axis(ax, "y")
            ax.set_title(f"over {top[0].name}, {top[1].name}" + ("; bound black" if drawn else ""),
                         fontsize=FS_TITLE)
        else:
            xv = top[0].coords(comp)
            _bound_lines(ax, con, q)
            ax.scatter(xv[own], q[own], s=16, color="#2ca02c", label=f"{req} met", zorder=3)
            ax.scatter(xv[~own], q[~own], s=22, marker="x", color="#d62728", label=f"{req} violated", zorder=3)
            ax.set_xlabel(top[0].axis_label, fontsize=FS_TICK)
            ax.set_ylabel(qlab, fontsize=FS_TICK)
            top[0].style_axis(ax, "x")
            ax.set_title(f"over {top[0].name}", fontsize=FS_TITLE)
        _plain(ax)
        ax.legend(fontsize=FS_SMALL, loc="best")
    for o in objs:
        ax = fig.add_subplot(nrow, ncol, k)
        k += 1
        ov = np.array([_num(t.values.get(o["name"])) for t in comp], dtype=float)
        _bound_lines(ax, con, q)
        ax.scatter(ov[ok], q[ok], s=14, color=GREY, label="feasible trials", zorder=2)
        ax.scatter(ov[~ok], q[~ok], s=18, marker="x", color="#e39a3a", label="infeasible trials", zorder=2)
        if isp.any():
            ax.scatter(ov[isp], q[isp], s=34, color=PARETO_COLOR, edgecolors="k", linewidths=0.5,
                       label="Pareto set", zorder=4)
        if data.baseline is not None:
            bx, by = _num(data.baseline.values.get(o["name"])), quantity(data.baseline, con)
            if math.isfinite(bx) and math.isfinite(by):
                ax.scatter([bx], [by], label="baseline", **BASE_STYLE)
        ax.set_xlabel(_label_with_unit(o), fontsize=FS_TICK)
        ax.set_ylabel(qlab, fontsize=FS_TICK)
        ax.set_title(f"against {o['name']}", fontsize=FS_TITLE)
        _plain(ax)
        if o is objs[0]:
            ax.legend(fontsize=FS_SMALL, loc="best")
    fig.suptitle(f"Constraint {name}: {req}{' ' + con['unit'] if con.get('unit') not in (None, '', '-') else ''} "
                 "(black line; the violating side shaded red)", fontsize=FS_TITLE + 1)
    fig.tight_layout(rect=(0, 0, 1, 0.94))
    return png_data_uri(fig)


#: design colours of the time histories and spectra (the baseline is black)
PALETTE = ["#d62728", "#1f77b4", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b", "#e377c2", "#17becf"]


def _design_order(labels: list[str]) -> list[str]:
    return [lab for lab in labels if lab != BASELINE_LABEL]


def history_figure(data: ReportData, key: str, labels: list[str], channels: list[str]) -> str:
    """Each channel of ``key``: the designs' time histories in colour (the first, the knee, above
    the others), the baseline's a thin black line on top of them all."""
    ncol = min(3, len(channels))
    nrow = max(1, math.ceil(len(channels) / ncol))
    fig = _figure(14 if ncol == 3 else 5 * ncol + 1, 2.9 * nrow + 0.7)
    others = _design_order(labels)
    for k, ch in enumerate(channels):
        ax = fig.add_subplot(nrow, ncol, k + 1)
        unit = ""
        for j, lab in enumerate(others + ([BASELINE_LABEL] if BASELINE_LABEL in labels else [])):
            res = data.histories.get(lab, {}).get(key)
            if res is None or ch not in res:
                continue
            unit = res.units.get(ch, unit)
            y = np.asarray(res[ch], dtype=float)
            t, y = _thin(np.asarray(res.t, dtype=float), np.where(np.isfinite(y), y, np.nan))
            if lab == BASELINE_LABEL:
                ax.plot(t, y, color="#111111", lw=1.0, label=lab, zorder=10)
            else:
                ax.plot(t, y, color=PALETTE[j % len(PALETTE)], lw=1.5, alpha=0.9, label=lab, zorder=8 - min(j, 7))
        ax.set_title(ch, fontsize=FS_TITLE)
        ax.set_ylabel(unit, fontsize=FS_TICK)
        _plain(ax)
        if k == 0:
            ax.legend(fontsize=FS_SMALL, loc="best")
        if k >= len(channels) - ncol:
            ax.set_xlabel("t [s]", fontsize=FS_TICK)
    fig.suptitle(f"{key}: the chosen designs (colour) and the baseline (black, on top)", fontsize=FS_TITLE + 1)
    fig.tight_layout(rect=(0, 0, 1, 0.94))
    return png_data_uri(fig)


#: fewest samples of a record whose spectrum the report draws
MIN_SPECTRUM_SAMPLES = 64
#: frequency band of the spectra [Hz] (upper end at most the Nyquist frequency)
SPECTRUM_BAND = (0.3, 30.0)


def psd(t, y, window_s: float = 8.0) -> tuple[np.ndarray, np.ndarray]:
    """``(f [Hz], PSD [unit^2/Hz])`` of ``y`` on the uniform time base ``t``: Welch, Hann windows
    of up to ``window_s`` (at least 32 samples, at most the record), half overlap, the mean
    removed."""
    from scipy.signal import welch
    t = np.asarray(t, dtype=float)
    y = np.asarray(y, dtype=float)
    fs = 1.0 / float(np.median(np.diff(t)))
    nper = int(min(len(y), max(32, 2 ** int(math.floor(math.log2(max(fs * window_s, 2.0)))))))
    return welch(y, fs=fs, window="hann", nperseg=nper, noverlap=nper // 2, detrend="constant")


def spectrum_figure(data: ReportData, key: str, labels: list[str]) -> str | None:
    """The PSDs of :data:`SPECTRUM_CHANNELS` of ``key`` for the baseline and the designs (top row,
    log scale) and each design's transmissibility relative to the baseline, sqrt(PSD design /
    PSD baseline) (bottom row; 1: as the baseline); None without a record long enough."""
    chans = []
    for ch in SPECTRUM_CHANNELS:
        for lab in labels:
            res = data.histories.get(lab, {}).get(key)
            if res is not None and ch in res and len(res.t) >= MIN_SPECTRUM_SAMPLES:
                chans.append(ch)
                break
    if not chans:
        return None
    others = _design_order(labels)
    has_base = BASELINE_LABEL in labels and data.histories.get(BASELINE_LABEL, {}).get(key) is not None
    nrow = 2 if has_base and others else 1
    ncol = len(chans)
    fig = _figure(14 if ncol == 3 else 5 * ncol + 1, 3.2 * nrow + 0.7)
    for k, ch in enumerate(chans):
        top = fig.add_subplot(nrow, ncol, k + 1)
        low = fig.add_subplot(nrow, ncol, ncol + k + 1) if nrow == 2 else None
        spectra, unit = {}, ""
        for lab in others + ([BASELINE_LABEL] if has_base else []):
            res = data.histories.get(lab, {}).get(key)
            if res is None or ch not in res or len(res.t) < MIN_SPECTRUM_SAMPLES:
                continue
            y = np.asarray(res[ch], dtype=float)
            if not np.all(np.isfinite(y)):
                continue
            unit = res.units.get(ch, unit)
            f, pxx = psd(res.t, y)
            band = (f >= SPECTRUM_BAND[0]) & (f <= min(SPECTRUM_BAND[1], f[-1]))
            spectra[lab] = (f[band], pxx[band])
        for j, lab in enumerate(others + [BASELINE_LABEL]):
            if lab not in spectra:
                continue
            f, pxx = spectra[lab]
            pos = np.where(pxx > 0, pxx, np.nan)
            if lab == BASELINE_LABEL:
                top.loglog(f, pos, color="#111111", lw=1.0, label=lab, zorder=10)
            else:
                top.loglog(f, pos, color=PALETTE[j % len(PALETTE)], lw=1.4, alpha=0.9, label=lab, zorder=8 - min(j, 7))
                if low is not None and BASELINE_LABEL in spectra:
                    fb, pb = spectra[BASELINE_LABEL]
                    if len(fb) == len(f) and np.allclose(fb, f):
                        with np.errstate(divide="ignore", invalid="ignore"):
                            ratio = np.sqrt(np.where(pb > 0, pxx / pb, np.nan))
                        low.semilogx(f, ratio, color=PALETTE[j % len(PALETTE)], lw=1.4, label=lab)
        top.set_title(f"PSD of {ch}", fontsize=FS_TITLE)
        top.set_ylabel(f"[{unit}^2/Hz]" if unit not in ("", "-") else "[1/Hz]", fontsize=FS_TICK)
        _plain(top)
        if k == 0:
            top.legend(fontsize=FS_SMALL, loc="best")
        if low is not None:
            low.axhline(1.0, color="#111111", lw=1.0)
            low.set_title(f"{ch} relative to the baseline", fontsize=FS_TITLE)
            low.set_ylabel("sqrt(PSD / PSD baseline) [-]", fontsize=FS_TICK)
            low.set_xlabel("f [Hz]", fontsize=FS_TICK)
            _plain(low)
        else:
            top.set_xlabel("f [Hz]", fontsize=FS_TICK)
    fig.suptitle(f"{key}: spectra of the seat and the front tyre loads", fontsize=FS_TITLE + 1)
    fig.tight_layout(rect=(0, 0, 1, 0.94))
    return png_data_uri(fig)


# ------------------------------------------------------------------------------------ HTML pieces

CSS = _BASE_CSS + """
tr.base td{background:#eef3fb;font-weight:600} tr.knee td{background:#fff6d6}
tr.infeasible td{color:#8a5a00} details{margin:.6em 0} summary{cursor:pointer;font-weight:600}
.better{color:#17731b} .worse{color:#b00000}
.warn{background:#fff4e5;border-left:4px solid #f0a030;padding:.3em .7em}
th small{font-weight:normal;color:#555} div.wide{overflow-x:auto;max-width:100%}
"""


#: marks each figure with the scale the browser draws it at (``data-shown-scale``: its width on the
#: page over the PNG's), so that a test reads the tick size a reader sees
SCALE_SCRIPT = """
window.addEventListener('load', function () {
  var imgs = document.images;
  for (var i = 0; i < imgs.length; i++) {
    if (imgs[i].naturalWidth > 0) {
      imgs[i].setAttribute('data-shown-scale', (imgs[i].getBoundingClientRect().width / imgs[i].naturalWidth).toFixed(4));
    }
  }
});
"""


def _summary_section(data: ReportData, front, knee) -> str:
    counts = Counter(t.state for t in data.trials)
    states = [s for s in STATES if s in counts] + sorted(s for s in counts if s not in STATES)
    cons = _constraint_names(data)
    comp = _complete(data)
    nfeas = sum(is_feasible(t, cons) for t in comp)
    rows = ["<table><tr><th class=l>trials</th><th>count</th></tr>",
            f"<tr><td class=l>all</td><td>{len(data.trials)}</td></tr>"]
    for s in states:
        rows.append(f"<tr><td class=l>{_e(s)}</td><td>{counts[s]}</td></tr>")
    rows.append(f"<tr><td class=l>complete and feasible</td><td>{nfeas}</td></tr>")
    rows.append(f"<tr><td class=l>Pareto set</td><td>{len(front)}</td></tr></table>")
    out = ["".join(rows)]
    if not comp:
        out.append("<p><b>No trial has completed yet</b>: there is no front, no Pareto set and no "
                   "objective plot to show.</p>")
    elif not front:
        out.append("<p><b>No complete trial is feasible</b> (with finite objective values): the Pareto set is "
                   "empty.</p>")
    if knee is not None:
        kind = "knee point" if len(data.objectives) > 1 else "best design"
        out.append(f"<p>The {kind} is <b>trial {knee.number}</b>: "
                   + ", ".join(f"{_e(o['name'])} = {_fmt(_num(knee.values.get(o['name'])), '.4g')}"
                               f"{' ' + _e(o.get('unit')) if o.get('unit') not in (None, '', '-') else ''}" for o in data.objectives)
                   + ".</p>")
    out.extend(f"<p class=warn>{_e(n)}</p>" for n in significance_notes(data, front))
    durs = np.array([_num(t.duration_s) for t in comp], dtype=float)
    durs = durs[np.isfinite(durs)]
    if durs.size:
        out.append(f"<p class=note>Duration of the complete trials: median {np.median(durs):.3g} s, "
                   f"max {durs.max():.3g} s, total {durs.sum():.4g} s.</p>")
    fails = [t for t in data.trials if t.state == "FAIL"]
    if fails:
        groups: dict[str, list[int]] = {}
        for t in fails:
            reason = " ".join((t.failure or "").split()) or "(no reason recorded)"
            groups.setdefault(reason, []).append(t.number)
        rows = ["<h3>Failure reasons</h3><table><tr><th class=l>reason</th><th>count</th><th class=l>trials</th></tr>"]
        for reason, nums in sorted(groups.items(), key=lambda kv: (-len(kv[1]), kv[0])):
            listed = ", ".join(str(n) for n in sorted(nums)[:MAX_FAILED_LISTED])
            if len(nums) > MAX_FAILED_LISTED:
                listed += f", ... ({len(nums) - MAX_FAILED_LISTED} more)"
            rows.append(f"<tr class=fail><td class=l>{_e(reason)}</td><td>{len(nums)}</td>"
                        f"<td class=l>{_e(listed)}</td></tr>")
        rows.append("</table>")
        out.append("".join(rows))
    return "\n".join(out)


def significance_notes(data: ReportData, front: list[TrialRow]) -> list[str]:
    """A note for each objective the Pareto front moves by less than ``data.significance`` of the
    baseline's value (its spread max - min over the front; without a baseline, relative to the
    front's mean magnitude).  With one objective, or one design on the front: the best design's
    change against the baseline."""
    notes = []
    base = data.baseline if data.baseline is not None and data.baseline.state == "COMPLETE" else None
    for o in data.objectives:
        name = o["name"]
        v = np.array([_num(t.values.get(name)) for t in front], dtype=float)
        v = v[np.isfinite(v)]
        if v.size == 0:
            continue
        b = _num(base.values.get(name)) if base is not None else math.nan
        ref = abs(b) if math.isfinite(b) and b != 0 else float(np.mean(np.abs(v)))
        if not ref > 0:
            continue
        unit = f" {o['unit']}" if o.get("unit") not in (None, "", "-") else ""
        if v.size >= 2:
            rel = float(v.max() - v.min()) / ref
            if rel < data.significance:
                notes.append(f"The Pareto front moves {name} by {100 * rel:.2g} % ({_fmt(float(v.min()), '.4g')} to "
                             f"{_fmt(float(v.max()), '.4g')}{unit}"
                             + (f" against the baseline's {_fmt(b, '.4g')}" if math.isfinite(b) else "")
                             + "): within the noise of the design, not an optimum.")
        elif math.isfinite(b):
            rel = abs(float(v[0]) - b) / ref
            if rel < data.significance:
                notes.append(f"The best design changes {name} by {100 * rel:.2g} % against the baseline "
                             f"({_fmt(float(v[0]), '.4g')} against {_fmt(b, '.4g')}{unit}): within the noise of "
                             "the design, not an optimum.")
    return notes


def _setup_section(data: ReportData) -> str:
    rows = ["<h3>Design variables</h3><table id=variables-table><tr><th class=l>variable</th><th class=l>unit</th>"
            "<th>low</th><th>high</th><th>scale</th><th class=l>choices</th><th>baseline</th></tr>"]
    for v in data.variables:
        var = _Var(v)
        base = "" if data.baseline is None else var.fmt(data.baseline.params.get(var.name))
        if var.choices is not None:
            rows.append(f"<tr><td class=l>{_e(var.name)}</td><td class=l></td><td></td><td></td><td>categorical</td>"
                        f"<td class=l>{_e(', '.join(str(c) for c in var.choices))}</td><td>{_e(base)}</td></tr>")
        else:
            rows.append(f"<tr><td class=l>{_e(var.name)}</td><td class=l>{_e(var.unit)}</td><td>{_fmt(var.low, '.4g')}</td>"
                        f"<td>{_fmt(var.high, '.4g')}</td><td>{'log' if var.log else 'linear'}</td><td></td>"
                        f"<td>{_e(base)}</td></tr>")
    rows.append("</table>")
    rows.append("<h3>Objectives</h3><table><tr><th class=l>objective</th><th class=l>direction</th>"
                "<th class=l>unit</th><th class=l>definition</th></tr>")
    for o, d in zip(data.objectives, _directions(data)):
        rows.append(f"<tr><td class=l>{_e(o['name'])}</td><td class=l>{_e(d)}</td><td class=l>{_e(o.get('unit', ''))}"
                    f"</td><td class=l>{_e(o.get('doc', ''))}</td></tr>")
    rows.append("</table>")
    if data.constraints:
        rows.append("<h3>Constraints</h3><table><tr><th class=l>constraint</th><th class=l>requirement</th>"
                    "<th class=l>unit</th><th class=l>definition</th></tr>")
        for c in data.constraints:
            req = requirement(c)
            rows.append(f"<tr><td class=l>{_e(c['name'])}</td><td class=l>{_e(req)}</td>"
                        f"<td class=l>{_e(c.get('unit', ''))}</td><td class=l>{_e(c.get('doc', ''))}</td></tr>")
        rows.append("</table>")
    else:
        rows.append("<p class=note>The study has no constraints: every complete trial is feasible.</p>")
    return "\n".join(rows)


def _pct(a: float, b: float) -> float:
    return 100.0 * (a - b) / abs(b) if math.isfinite(a) and math.isfinite(b) and b != 0 else math.nan


def _constraint_heads(data: ReportData) -> str:
    """Two header cells per constraint: its quantity with the requirement, and the margin."""
    out = ""
    for c in data.constraints:
        out += (f"<th class=quantity data-unit='{_e(c.get('unit') or '')}'>{_e(_label_with_unit(c))}"
                f"<br><small>{_e(requirement(c))}</small></th>"
                f"<th class=margin>margin{_e(' [' + c['unit'] + ']' if c.get('unit') else '')}</th>")
    return out


def _constraint_cells(data: ReportData, t: TrialRow, none: str = "n/a") -> str:
    out = ""
    for c in data.constraints:
        m = margin(t, c)
        cls = "" if not math.isfinite(m) else ("better" if m >= 0 else "worse")
        out += f"<td>{_fmt(quantity(t, c), '.4g', none)}</td><td class='{cls}'>{_fmt(m, '+.3g', none)}</td>"
    return out


def _pareto_table(data: ReportData, front, knee) -> str:
    vspec = {v["name"]: _Var(v) for v in data.variables}
    vnames = [v["name"] for v in data.variables]
    onames = _objective_names(data)
    cnames = _constraint_names(data)
    head = ("<div class=wide><table id=pareto-table><tr><th class=l>design</th>"
            + "".join(f"<th>{_e(vspec[n].label)}</th>" for n in vnames)
            + "".join(f"<th>{_e(_label_with_unit(o))}</th>" for o in data.objectives)
            + _constraint_heads(data)
            + "<th class=l>feasible</th></tr>")
    rows = [head]
    base = data.baseline

    def row(t: TrialRow, label: str, cls: str) -> str:
        cells = [f"<td class=l>{label}</td>"]
        cells += [f"<td>{_e(_fmt_param(vspec, n, t.params.get(n)))}</td>" for n in vnames]
        for n, d in zip(onames, _directions(data)):
            v = _num(t.values.get(n))
            txt = _fmt(v, ".4g")
            if base is not None and t is not base:
                p = _pct(v, _num(base.values.get(n)))
                if math.isfinite(p):
                    good = (p < 0) == d.startswith("min")
                    txt += f" <span class={'better' if good else 'worse'}>({p:+.1f} %)</span>"
            cells.append(f"<td>{txt}</td>")
        cells.append(_constraint_cells(data, t))
        cells.append(f"<td class=l>{'yes' if is_feasible(t, cnames) else 'no'}</td>")
        return f"<tr class='{cls}'>" + "".join(cells) + "</tr>"

    if base is not None:
        rows.append(row(base, "baseline" + ("" if base.state == "COMPLETE" else f" ({_e(base.state)})"), "base"))
    for t in front:
        is_knee = knee is not None and t.number == knee.number
        rows.append(row(t, f"trial {t.number}" + (" (knee)" if is_knee and len(onames) > 1 else
                                                  " (best)" if is_knee else ""), "knee" if is_knee else ""))
    rows.append("</table></div>")
    if base is not None and base.state != "COMPLETE":
        rows.append(f"<p class=fail>The baseline evaluation did not complete: {_e(base.failure or base.state)}</p>")
    cons = (" Each constraint shows the value of its quantity (its requirement under the name) and the margin "
            "to the requirement (positive: met)." if data.constraints else "")
    note = ("<p class=note>Sorted by the first objective; percentages are the change against the baseline "
            f"(green: better, red: worse).{cons}</p>" if base is not None else
            f"<p class=note>Sorted by the first objective. No baseline evaluation was given.{cons}</p>")
    return "".join(rows) + note


def _seat_section(data: ReportData) -> str:
    sv = data.seat_values
    if not sv:
        return ""
    labels = ([BASELINE_LABEL] if BASELINE_LABEL in sv else []) + [lab for lab in sv if lab != BASELINE_LABEL]
    keys: list[str] = []
    for lab in labels:
        for k in sv[lab]:
            if k not in keys:
                keys.append(k)
    quantities = (("a_w x (Wd) [m/s^2]", ("x", "rms")), ("a_w y (Wd) [m/s^2]", ("y", "rms")),
                  ("a_w z (Wk) [m/s^2]", ("z", "rms")), ("a_v [m/s^2]", ("a_v",)),
                  ("VDV total [m/s^1.75]", ("vdv_total",)))

    def get(d, path):
        for p in path:
            if not isinstance(d, dict) or p not in d:
                return math.nan
            d = d[p]
        return _num(d)

    out = []
    has_base = BASELINE_LABEL in sv
    for key in keys:
        head = "<tr><th class=l>ISO 2631-1, seat</th>"
        for lab in labels:
            head += f"<th>{_e(lab)}</th>"
            if has_base and lab != BASELINE_LABEL:
                head += "<th>change %</th>"
        rows = [f"<h3>{_e(key)}</h3><table>{head}</tr>"]
        for qlab, path in quantities:
            b = get(sv.get(BASELINE_LABEL, {}).get(key), path)
            cells = f"<tr><td class=l>{_e(qlab)}</td>"
            for lab in labels:
                v = get(sv[lab].get(key), path)
                cells += f"<td>{_fmt(v, '.4g')}</td>"
                if has_base and lab != BASELINE_LABEL:
                    p = _pct(v, b)
                    cls = "" if not math.isfinite(p) else ("better" if p < 0 else "worse")
                    cells += f"<td class='{cls}'>{_fmt(p, '+.1f')}</td>"
            rows.append(cells + "</tr>")
        rows.append("</table>")
        out.append("".join(rows))
    if not has_base:
        out.append("<p class=note>No baseline seat values were given: no changes shown.</p>")
    return "\n".join(out)


def _trials_table(data: ReportData) -> str:
    vspec = {v["name"]: _Var(v) for v in data.variables}
    vnames = [v["name"] for v in data.variables]
    onames = _objective_names(data)
    cnames = _constraint_names(data)
    rows = ["<details><summary>every trial (" + str(len(data.trials)) + ")</summary><div class=wide><table id=trials-table><tr><th>#</th>"
            "<th class=l>state</th>" + "".join(f"<th>{_e(vspec[n].label)}</th>" for n in vnames)
            + "".join(f"<th>{_e(_label_with_unit(o))}</th>" for o in data.objectives) + _constraint_heads(data)
            + "<th class=l>feasible</th><th>duration [s]</th><th class=l>failure</th></tr>"]
    for t in sorted(data.trials, key=lambda t: t.number):
        feas = "" if t.state != "COMPLETE" else ("yes" if is_feasible(t, cnames) else "no")
        cls = "fail" if t.state == "FAIL" else ("infeasible" if feas == "no" else "")
        rows.append(f"<tr class='{cls}'><td>{t.number}</td><td class=l>{_e(t.state)}</td>"
                    + "".join(f"<td>{_e(_fmt_param(vspec, n, t.params.get(n)))}</td>" for n in vnames)
                    + "".join(f"<td>{_fmt(_num(t.values.get(n)), '.4g', '')}</td>" for n in onames)
                    + _constraint_cells(data, t, "")
                    + f"<td class=l>{feas}</td><td>{_fmt(_num(t.duration_s), '.3g', '')}</td>"
                    f"<td class=l>{_e(t.failure)}</td></tr>")
    rows.append("</table></div></details>")
    return "".join(rows)


def _definitions(data: ReportData) -> str:
    k = None
    for d in data.seat_values.values():
        for ev in d.values():
            if isinstance(ev, dict) and ev.get("k") is not None:
                k = ev["k"]
                break
        if k is not None:
            break
    ktxt = ", ".join(f"{x:g}" for x in k) if k is not None else "k_x, k_y, k_z"
    return (
        "<h2 id=defs>Definitions</h2><ul>"
        "<li><b>Constraints</b> are shown as the physical value of the constrained quantity (the metric "
        "aggregated over its load cases and scenarios) with its requirement, and the <b>margin</b>: how far "
        "inside the requirement the value lies, in the quantity's unit (x - lower for a lower bound, upper - x "
        "for an upper bound, the smaller of both for a range; negative: violated by that much). The optimiser "
        "sees g = -margin (feasible when g &le; 0).</li>"
        "<li><b>Feasible</b>: every constraint met (margin &ge; 0). A complete trial with a missing or "
        "non-finite constraint value is infeasible.</li>"
        "<li><b>Dominance</b>: design a dominates design b when a is no worse than b in every objective and "
        "strictly better in at least one. The <b>Pareto set</b> is the complete, feasible trials with finite "
        "objective values that no other such trial dominates; identical designs on the front are all kept.</li>"
        "<li><b>Knee point</b>: each objective normalised to [0, 1] over the Pareto set (0 its best value), the "
        "Pareto design nearest (Euclidean) to the utopia point (0, ..., 0). With a single objective: the best "
        "feasible trial.</li>"
        "<li><b>Parallel coordinates</b>: each variable's axis spans its design range (log-scaled variables on "
        "log10, categorical ones by choice index); each objective's axis spans the values of the complete "
        "trials and the baseline.</li>"
        "<li><b>Parameter importance</b>: as supplied with the study for each objective (larger = the objective "
        "varies more with that variable). The constraint plots use the two variables with the largest summed "
        "importance (without importances: the first two variables).</li>"
        "<li><b>Baseline</b>: the base vehicle's design evaluated with the same load cases, metrics, objectives "
        "and constraints as the trials. Change % = 100 (design - baseline) / |baseline|.</li>"
        "<li><b>ISO 2631-1 seat values</b>: seat-point accelerations weighted Wd (x, y) and Wk (z); a_w the "
        "weighted r.m.s. per axis; a_v = sqrt(sum (k_i a_w,i)^2) and VDV total = (sum (k_i VDV_i)^4)^(1/4) with "
        f"k = {_e(ktxt)}.</li>"
        "<li><b>Spectra</b>: Welch power spectral densities (Hann windows of up to 8 s, half overlap, the "
        "record's mean removed) of the seat's vertical acceleration and the front tyre loads; the "
        "<b>transmissibility relative to the baseline</b> is sqrt(PSD design / PSD baseline): every design "
        "runs the same road, so it is the ratio of the two designs' transmissibilities from the road (below 1: "
        "the design passes less on at that frequency).</li>"
        "<li><b>Significance</b>: where the Pareto front's spread in an objective (max - min over the front) "
        f"is below {100 * data.significance:g} % of the baseline's value (of the front's mean without a "
        "baseline), the summary says so: such a front does not move that objective beyond the noise of the "
        "design.</li>"
        "<li><b>Units</b>: the page shows engineering units (pressures in bar, volumes in l, areas in mm^2, "
        "lengths in mm, angles in deg); <b>trials.csv</b> keeps the stored units (SI, or the vehicle file's "
        "for its keys).</li>"
        "<li><b>trials.csv</b>: one row per trial (the baseline is not a trial), headers <code>name [unit]</code>; "
        "each constraint as its quantity and its margin (<code>NAME margin to &gt;= BOUND [unit]</code>); "
        "the feasible column is filled for complete trials only.</li></ul>")


# ------------------------------------------------------------------------------------ page

def render_html(data: ReportData, display_units: Mapping[str, str] | None = None) -> str:
    """The whole page as a string, in ``display_units`` (unit -> shown unit by dimension,
    :data:`DISPLAY_UNITS` when None, ``{}``: as stored).  Figures are drawn with matplotlib's
    mathtext off: every label is the user's text as written (a ``$`` in a name is a dollar sign,
    not TeX)."""
    import matplotlib
    shown = displayed(data, display_units)
    with matplotlib.rc_context({"text.parse_math": False, "font.size": FS_TICK, "xtick.labelsize": FS_TICK,
                                "ytick.labelsize": FS_TICK, "legend.fontsize": FS_SMALL,
                                "axes.titlesize": FS_TITLE, "axes.labelsize": FS_TICK}):
        return _render_html(shown)


def _render_html(data: ReportData) -> str:
    front = pareto_trials(data)
    knee = knee_trial(data, front)
    comp = _complete(data)
    nobj = len(data.objectives)
    nav = [("summary", "summary"), ("setup", "design space"), ("front", "Pareto front"),
           ("parallel", "parallel coordinates")]
    if any(data.importances.values()):
        nav.append(("importance", "importances"))
    nav += [(sec.get("anchor", "section"), sec.get("title", "")) for sec in data.sections]
    if data.constraints:
        nav.append(("constraints", "constraints"))
    if data.histories:
        nav.append(("histories", "time histories"))
        nav.append(("spectra", "spectra"))
    if data.seat_values:
        nav.append(("seat", "seat values"))
    nav += [("trials", "all trials")] + ([("notes", "notes")] if data.notes else []) + [("defs", "definitions")]
    title = data.title or f"Design study {data.study_name}"
    parts = [f"<!DOCTYPE html><html lang=en><head><meta charset='utf-8'><title>{_e(title)}</title>"
             f"<style>{CSS}</style></head><body>",
             f"<h1>{_e(title)}</h1>",
             f"<p>Study <b>{_e(data.study_name)}</b>, storage <code>{_e(data.storage)}</code>; "
             f"{len(data.variables)} design variable(s), {nobj} objective(s), {len(data.constraints)} "
             f"constraint(s).</p>",
             "<nav>" + "".join(f"<a href='#{a}'>{_e(b)}</a>" for a, b in nav) + "</nav>",
             "<h2 id=summary>Summary</h2>", _summary_section(data, front, knee),
             "<h2 id=setup>Design space</h2>", _setup_section(data)]

    # ---- Pareto front
    parts.append("<h2 id=front>Pareto front</h2>" if nobj > 1 else "<h2 id=front>Objective history</h2>")
    if nobj == 0:
        parts.append(_no_figure_note("The study declares no objective."))
    elif not comp:
        parts.append(_no_figure_note("No complete trials: nothing to plot."))
    elif nobj == 1:
        parts.append(_img(single_objective_figure(data, front),
                          f"{data.objectives[0]['name']} against the trial number with the best-so-far line"))
    else:
        parts.append(_img(pareto_pairs_figure(data, front, knee), "objective pairs with the Pareto set"))
    if nobj:
        parts.append("<h3>Pareto designs</h3>" if nobj > 1 else "<h3>Best design</h3>")
        parts.append(_pareto_table(data, front, knee))
        parts.extend(f"<p class=warn>{_e(n)}</p>" for n in significance_notes(data, front))

    parts.append(kinematics_panel.panel_html(data, front))     # hardpoint studies only (else empty)

    # ---- extra sections (e.g. the Pareto designs' kinematics)
    for sec in data.sections:
        parts.append(f"<h2 id={_e(sec.get('anchor', 'section'))}>{_e(sec.get('title', ''))}</h2>{sec.get('html', '')}")

    # ---- parallel coordinates
    parts.append("<h2 id=parallel>Parallel coordinates</h2>")
    if comp and len(data.variables) + nobj >= 2:
        parts.append(_img(parallel_figure(data, front), "parallel coordinates of variables and objectives"))
    else:
        parts.append(_no_figure_note("No complete trials (or fewer than two axes): nothing to plot."))

    # ---- importances
    if any(data.importances.values()):
        parts.append("<h2 id=importance>Parameter importances</h2>")
        parts.append(_img(importance_figure(data), "parameter importance per objective"))

    # ---- constraints
    if data.constraints:
        parts.append("<h2 id=constraints>Constraint boundaries</h2>")
        for con in data.constraints:
            q = np.array([quantity(t, con) for t in comp], dtype=float)
            n = int(np.isfinite(q).sum())
            if n == 0:
                parts.append(_no_figure_note(f"{con['name']}: no complete trial has a value."))
                continue
            nviol = sum(margin(t, con) < 0 for t in comp)
            unit = f" {con.get('unit')}" if con.get("unit") not in (None, "", "-") else ""
            parts.append(f"<h3>{_e(con['name'])}</h3><p>{_e(con.get('doc', ''))} Requirement "
                         f"{_e(requirement(con))}{_e(unit)}; violated by {nviol} of {n} complete trials.</p>")
            fin = q[np.isfinite(q)]
            if fin.size and float(fin.max()) == float(fin.min()):
                parts.append(_no_figure_note(f"Every complete trial has {con['name']} = {_fmt(float(fin[0]), '.4g')}"
                                             f"{unit}: no boundary to draw."))
                continue
            parts.append(_img(constraint_figure(data, con, front), f"constraint {con['name']}"))

    # ---- time histories and their spectra
    if data.histories:
        parts.append("<h2 id=histories>Time histories</h2>")
        labels = ([BASELINE_LABEL] if BASELINE_LABEL in data.histories else []) + \
            [lab for lab in data.histories if lab != BASELINE_LABEL]
        keys: list[str] = []
        for lab in labels:
            for k in data.histories[lab]:
                if k not in keys:
                    keys.append(k)
        for key in keys:
            chans = [c for c in data.history_channels
                     if any(key in data.histories[lab] and c in data.histories[lab][key] for lab in labels)]
            missing = [c for c in data.history_channels if c not in chans]
            parts.append(f"<h3>{_e(key)}</h3>")
            if chans:
                parts.append(_img(history_figure(data, key, labels, chans),
                                  f"{key}: time histories of the chosen designs, the baseline (black) on top"))
            else:
                parts.append(_no_figure_note("None of the requested channels was recorded."))
            if missing:
                parts.append(_no_figure_note("Not recorded: " + ", ".join(missing)))
        parts.append("<h2 id=spectra>Spectra and transmissibility</h2>")
        drawn = 0
        for key in keys:
            fig = spectrum_figure(data, key, labels)
            if fig is not None:
                parts.append(f"<h3>{_e(key)}</h3>" + _img(fig, f"{key}: PSDs and transmissibility relative to the "
                                                                "baseline"))
                drawn += 1
        if not drawn:
            parts.append(_no_figure_note(f"No record long enough (at least {MIN_SPECTRUM_SAMPLES} samples) with "
                                         f"{', '.join(SPECTRUM_CHANNELS)}: no spectra."))

    # ---- seat
    if data.seat_values:
        parts.append("<h2 id=seat>ISO 2631 seat values against the baseline</h2>" + _seat_section(data))

    parts.append("<h2 id=trials>All trials</h2>" + _trials_table(data))
    if data.notes:
        parts.append("<h2 id=notes>Notes</h2><ul>" + "".join(f"<li>{_e(n)}</li>" for n in data.notes) + "</ul>")
    parts.append(_definitions(data))
    parts.append(f"<script>{SCRIPT}{SCALE_SCRIPT}</script></body></html>")
    return "\n".join(p for p in parts if p)


# ------------------------------------------------------------------------------------ CSV

def _csv_value(v) -> str:
    if v is None:
        return ""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (float, np.floating)):
        return repr(float(v))
    if isinstance(v, (int, np.integer)):
        return str(int(v))
    return str(v)


def trials_table(data: ReportData, rows: list[TrialRow] | None = None) -> tuple[list[str], list[list]]:
    """``(header, rows)`` of the trials (``rows``, default every trial by number) as ``trials.csv``
    and :func:`trials_frame` give them: number, state, each variable ``name [unit]``, each
    objective ``name [unit]``, each constraint's quantity ``name [unit]`` and its margin
    ``name margin to >= bound [unit]``, feasible (complete trials only), failure, duration [s].
    Values as stored (no display units); missing ones None."""
    cnames = _constraint_names(data)
    header = (["number", "state"] + [_Var(v).label for v in data.variables]
              + [_label_with_unit(o) for o in data.objectives])
    for c in data.constraints:
        header += [_label_with_unit(c), _unit_header(f"{c['name']} margin to {requirement(c, 'g')}", c.get("unit"))]
    header += ["feasible", "failure", "duration [s]"]
    out = []
    for t in (sorted(data.trials, key=lambda t: t.number) if rows is None else rows):
        feas = None if t.state != "COMPLETE" else is_feasible(t, cnames)
        line = [t.number, t.state] + [t.params.get(v["name"]) for v in data.variables]
        line += [t.values.get(o["name"]) for o in data.objectives]
        for c in data.constraints:
            has = c["name"] in t.constraints or c["name"] in (t.quantities or {})
            line += [quantity(t, c) if has else None, margin(t, c) if has else None]
        line += [feas, t.failure or "", t.duration_s]
        out.append(line)
    return header, out


def trials_csv(data: ReportData) -> str:
    """``trials.csv``: :func:`trials_table` as CSV, headers ``name [unit]``; missing values empty,
    NaN as ``nan``."""
    header, rows = trials_table(data)
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(header)
    for line in rows:
        w.writerow([_csv_value(v) for v in line])
    return buf.getvalue()


def trials_frame(data: ReportData, rows: list[TrialRow] | None = None):
    """:func:`trials_table` as a :class:`pandas.DataFrame` indexed by the trial number (the columns
    of ``trials.csv``; missing numbers NaN); ``df.attrs["units"]``: column -> unit."""
    import pandas as pd
    header, lines = trials_table(data, rows)
    df = pd.DataFrame(lines, columns=header)
    for col in header[2:]:
        if col in ("feasible", "failure"):
            continue
        values = df[col].tolist()
        if all(v is None or (isinstance(v, (int, float, np.floating)) and not isinstance(v, bool)) for v in values):
            df[col] = pd.to_numeric(df[col], errors="coerce").astype(float)
    df = df.set_index("number")
    df.attrs["units"] = {h: h[h.rindex(" [") + 2:-1] for h in header if h.endswith("]") and " [" in h}
    return df


def write_report(data: ReportData, out_dir, display_units: Mapping[str, str] | None = None) -> Path:
    """Write ``report.html`` (in ``display_units``, :data:`DISPLAY_UNITS` when None) and
    ``trials.csv`` (the stored units) into ``out_dir`` (created) as one group (both are complete
    on disk before either replaces an older one); the html path."""
    out = Path(out_dir)
    page = render_html(data, display_units)
    atomic_write_group(out, {"trials.csv": trials_csv(data).encode("utf-8"), "report.html": page.encode("utf-8")})
    return out / "report.html"
