"""The study report: one self-contained HTML page (figures embedded as base64 PNG) and ``trials.csv``.

Sections: summary (trials by state, feasible count, Pareto set size, failure reasons); the design
space (variables, objectives, constraints); the Pareto front (a scatter per objective pair, or the
objective against the trial number with the best-so-far line for a single objective) and the table
of the Pareto designs with the baseline first; parallel coordinates of variables and objectives;
parameter importances; the constraint boundaries; time histories of the best designs over the
baseline's; the ISO 2631 seat values against the baseline; every trial (folded); notes; definitions.

No external resource is referenced; a small inline script marks
``<body data-images-total=N data-images-decoded=M>`` once the page has loaded (the browser test
reads it), as in :mod:`offhighway.validation.report`.

The data comes in as :class:`ReportData` (filled by the study runner); :func:`render_html` makes the
page, :func:`write_report` writes ``report.html`` and ``trials.csv`` atomically.
"""
from __future__ import annotations

import csv
import io
import math
from collections import Counter
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from ..fileio import atomic_write_group
from ..validation.report import CSS as _BASE_CSS
from ..validation.report import SCRIPT, _e, _figure, _fmt, _img, _thin, png_data_uri
from . import kinematics_panel
from .pareto import knee_point, pareto_mask

if TYPE_CHECKING:  # pragma: no cover
    from ..result import Result

__all__ = ["TrialRow", "ReportData", "render_html", "write_report", "trials_csv", "is_feasible",
           "pareto_trials", "knee_trial", "BASELINE_LABEL", "STATES"]

#: the label of the base vehicle in :attr:`ReportData.histories` and :attr:`ReportData.seat_values`
BASELINE_LABEL = "baseline"
#: trial states in the order the summary lists them (others follow alphabetically)
STATES = ("COMPLETE", "PRUNED", "FAIL", "RUNNING", "WAITING")

GREY = "#9a9a9a"
PARETO_COLOR = "#d62728"
BASE_STYLE = dict(marker="*", s=220, color="#1f1f1f", edgecolors="white", linewidths=0.8, zorder=6)
MAX_LABELLED = 20            # Pareto designs labelled with their number in the front plots
MAX_FAILED_LISTED = 20       # trial numbers listed per failure reason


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


@dataclass
class ReportData:
    title: str
    study_name: str
    storage: str                    # URL shown in the report (password already masked)
    variables: list[dict]           # {"name", "low", "high", "log", "choices"} (choices None unless categorical)
    objectives: list[dict]          # {"name", "direction", "unit", "doc"}
    constraints: list[dict]         # {"name", "unit", "doc", "bound", "sense"}  (sense "<=" or ">=")
    trials: list[TrialRow]
    baseline: TrialRow | None       # the base vehicle's design evaluated the same way (number = -1)
    importances: dict[str, dict[str, float]]   # objective -> {variable: importance}, may be empty
    histories: dict[str, dict[str, Result]]    # label ("baseline", "trial 12") -> {"loadcase/scenario": Result}
    history_channels: list[str]     # channels to overlay, e.g. ["seat.az", "tire_fl.fz", "chassis.roll"]
    seat_values: dict[str, dict[str, dict]]    # label -> {"loadcase/scenario": comfort.evaluate(...) dict}
    notes: list[str]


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
    def axis_label(self) -> str:
        return f"{self.name} (log)" if self.log else self.name

    def bounds(self) -> tuple[float, float]:
        """Coordinate range of the design space (NaN where not declared)."""
        if self.choices is not None:
            return 0.0, float(max(len(self.choices) - 1, 0))
        if self.log:
            return math.log10(self.low), math.log10(self.high)
        return self.low, self.high

    def style_axis(self, ax, which: str = "x") -> None:
        if self.choices is not None:
            ticks = list(range(len(self.choices)))
            labels = [str(c) for c in self.choices]
            if which == "x":
                ax.set_xticks(ticks)
                ax.set_xticklabels(labels, fontsize=7)
            else:
                ax.set_yticks(ticks)
                ax.set_yticklabels(labels, fontsize=7)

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
    ax.tick_params(labelsize=7)
    ax.grid(True, lw=0.3)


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
                    ax.annotate(str(t.number), (x, y), xytext=(3, 3), textcoords="offset points", fontsize=6,
                                color="#7a1010")
        if knee is not None and knee.number in pnum:
            kx, ky = _num(knee.values.get(names[i])), _num(knee.values.get(names[j]))
            ax.scatter([kx], [ky], s=120, facecolors="none", edgecolors="#1f77b4", linewidths=2.0, zorder=5,
                       label=f"knee (trial {knee.number})")
            ax.annotate(f"knee: trial {knee.number}", (kx, ky), xytext=(8, -14), textcoords="offset points",
                        fontsize=8, color="#1f77b4", fontweight="bold",
                        arrowprops=dict(arrowstyle="-", color="#1f77b4", lw=0.8))
        if data.baseline is not None:
            bx, by = _num(data.baseline.values.get(names[i])), _num(data.baseline.values.get(names[j]))
            if math.isfinite(bx) and math.isfinite(by):
                ax.scatter([bx], [by], label="baseline", **BASE_STYLE)
        ax.set_xlabel(f"{_label_with_unit(objs[i])} ({_directions(data)[i]})", fontsize=8)
        ax.set_ylabel(f"{_label_with_unit(objs[j])} ({_directions(data)[j]})", fontsize=8)
        _plain(ax)
    if axes:
        axes[0].legend(fontsize=7, loc="best")
    fig.suptitle("Objective pairs: the Pareto set (red, joined in x order) among the complete trials",
                 fontsize=10)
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
                    textcoords="offset points", fontsize=8, color="#7a1010")
    if data.baseline is not None and math.isfinite(_num(data.baseline.values.get(name))):
        ax.axhline(_num(data.baseline.values.get(name)), color="#1f1f1f", ls="--", lw=1.0, label="baseline")
    ax.set_xlabel("trial number", fontsize=8)
    ax.set_ylabel(f"{_label_with_unit(obj)} ({_directions(data)[0]})", fontsize=8)
    _plain(ax)
    ax.legend(fontsize=7, loc="best")
    ax.set_title(f"{name} over the trials", fontsize=10)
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
    fig = _figure(max(8.0, 1.25 * m + 2.5), 5.2)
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
        ax.legend(fontsize=7, loc="upper right")
    box = dict(boxstyle="round,pad=0.15", fc="white", ec="none", alpha=0.8)
    for k, (lo, hi, var) in enumerate(ranges):
        ax.axvline(x[k], color="#555", lw=0.8, zorder=1)
        if var is not None and var.choices is not None:
            n = max(len(var.choices) - 1, 1)
            for i, ch in enumerate(var.choices):
                ax.text(x[k] + 0.06, i / n if len(var.choices) > 1 else 0.5, str(ch), fontsize=7, va="center",
                        bbox=box, zorder=7)
        else:
            fmt = (lambda v: _fmt(10 ** v, ".3g")) if var is not None and var.log else (lambda v: _fmt(v, ".3g"))
            ax.text(x[k], -0.04, fmt(lo), fontsize=7, ha="center", va="top", bbox=box, zorder=7)
            ax.text(x[k], 1.04, fmt(hi), fontsize=7, ha="center", va="bottom", bbox=box, zorder=7)
    ax.set_xticks(x)
    ax.set_xticklabels(labels, fontsize=7, rotation=20, ha="right")
    finite_n = N[np.isfinite(N)]
    ymin = min(-0.12, float(finite_n.min()) - 0.05) if finite_n.size else -0.12
    ymax = max(1.12, float(finite_n.max()) + 0.05) if finite_n.size else 1.12
    ax.set_xlim(-0.3, max(m - 1, 0) + 0.5)
    ax.set_ylim(ymin, ymax)
    ax.set_yticks([0, 0.5, 1])
    ax.set_ylabel("normalised", fontsize=8)
    ax.tick_params(labelsize=7)
    if names:
        sm = cm.ScalarMappable(norm=norm, cmap=cmap)
        sm.set_array([])
        cb = fig.colorbar(sm, ax=ax, fraction=0.03, pad=0.02)
        cb.set_label(_label_with_unit(data.objectives[0]), fontsize=8)
        cb.ax.tick_params(labelsize=7)
    ax.set_title("Parallel coordinates: every complete trial coloured by the first objective, "
                 "Pareto designs bold", fontsize=10)
    fig.tight_layout()
    return png_data_uri(fig)


def importance_figure(data: ReportData) -> str:
    items = [(o, imp) for o, imp in data.importances.items() if imp]
    ncol = min(3, len(items))
    nrow = math.ceil(len(items) / ncol)
    nvar = max(len(imp) for _, imp in items)
    fig = _figure(4.6 * ncol + 0.8, (0.32 * nvar + 1.3) * nrow)
    for k, (o, imp) in enumerate(items):
        ax = fig.add_subplot(nrow, ncol, k + 1)
        pairs = sorted(((str(v), _num(w)) for v, w in imp.items()), key=lambda p: -(p[1] if math.isfinite(p[1]) else -1))
        y = np.arange(len(pairs))
        ax.barh(y, [0.0 if not math.isfinite(w) else w for _, w in pairs], color="#1f77b4")
        ax.set_yticks(y)
        ax.set_yticklabels([v for v, _ in pairs], fontsize=7)
        ax.invert_yaxis()
        ax.set_title(f"importance for {o}", fontsize=9)
        ax.tick_params(labelsize=7)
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


def constraint_figure(data: ReportData, con: dict, front: list[TrialRow]) -> str:
    """Left: the constraint value over the two most important variables (filled contours of g, the
    boundary g = 0 in black, feasible / infeasible points); right: g against every objective."""
    from matplotlib import colors
    name = con["name"]
    cons = _constraint_names(data)
    comp = [t for t in _complete(data) if math.isfinite(_num(t.constraints.get(name)))]
    g = np.array([_num(t.constraints.get(name)) for t in comp], dtype=float)
    ok = np.array([is_feasible(t, cons) for t in comp], dtype=bool)
    own = g <= 0
    top = _top_variables(data, 2)
    objs = data.objectives
    npanel = (1 if top else 0) + len(objs)
    ncol = min(npanel, 4)
    nrow = max(1, math.ceil(npanel / ncol))
    fig = _figure(4.4 * ncol + 0.6, 3.9 * nrow)
    k = 1
    glab = _label_with_unit(con)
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
                    gf = g[fin]
                    span = max(float(np.max(np.abs(gf))), 1e-300)
                    cs = ax.tricontourf(tri, gf, levels=14, cmap="RdYlGn_r",
                                        norm=colors.TwoSlopeNorm(vcenter=0.0, vmin=min(-span * 1e-6, gf.min()),
                                                                 vmax=max(span * 1e-6, gf.max())),
                                        alpha=0.45, zorder=1)
                    cb = fig.colorbar(cs, ax=ax, fraction=0.046, pad=0.03)
                    cb.set_label(glab, fontsize=7)
                    cb.ax.tick_params(labelsize=6)
                    if gf.min() < 0 < gf.max():
                        ax.tricontour(tri, gf, levels=[0.0], colors="k", linewidths=1.6, zorder=3)
                    drawn = True
                except Exception:          # degenerate triangulation: the points alone show the region
                    drawn = False
            ax.scatter(xv[own], yv[own], s=16, color="#2ca02c", edgecolors="k", linewidths=0.3,
                       label=f"{name} satisfied", zorder=4)
            ax.scatter(xv[~own], yv[~own], s=22, marker="x", color="#d62728", lw=1.1,
                       label=f"{name} violated", zorder=4)
            if isp.any():
                ax.scatter(xv[isp], yv[isp], s=70, facecolors="none", edgecolors="#1f1f1f", linewidths=1.2,
                           label="Pareto set", zorder=5)
            if data.baseline is not None:
                bx = top[0].coord(data.baseline.params.get(top[0].name))
                by = top[1].coord(data.baseline.params.get(top[1].name))
                if math.isfinite(bx) and math.isfinite(by):
                    ax.scatter([bx], [by], label="baseline", **BASE_STYLE)
            ax.set_xlabel(top[0].axis_label, fontsize=8)
            ax.set_ylabel(top[1].axis_label, fontsize=8)
            top[0].style_axis(ax, "x")
            top[1].style_axis(ax, "y")
            ax.set_title(f"{name} over {top[0].name}, {top[1].name}" + ("; g = 0 black" if drawn else ""),
                         fontsize=9)
        else:
            xv = top[0].coords(comp)
            ax.scatter(xv[own], g[own], s=16, color="#2ca02c", label=f"{name} satisfied", zorder=3)
            ax.scatter(xv[~own], g[~own], s=22, marker="x", color="#d62728", label=f"{name} violated", zorder=3)
            ax.axhline(0.0, color="k", lw=1.2)
            ax.axhspan(min(0.0, float(g.min()) if g.size else 0.0) - 1e-12, 0.0, color="#2ca02c", alpha=0.08)
            ax.set_xlabel(top[0].axis_label, fontsize=8)
            ax.set_ylabel(glab, fontsize=8)
            top[0].style_axis(ax, "x")
            ax.set_title(f"{name} over {top[0].name}", fontsize=9)
        _plain(ax)
        ax.legend(fontsize=6, loc="best")
    for o in objs:
        ax = fig.add_subplot(nrow, ncol, k)
        k += 1
        ov = np.array([_num(t.values.get(o["name"])) for t in comp], dtype=float)
        ax.axhspan(min(0.0, float(g.min()) if g.size else 0.0) * 1.05 - 1e-12, 0.0, color="#2ca02c", alpha=0.08,
                   zorder=0)
        ax.axhline(0.0, color="k", lw=1.0, zorder=1)
        ax.scatter(ov[ok], g[ok], s=14, color=GREY, label="feasible trials", zorder=2)
        ax.scatter(ov[~ok], g[~ok], s=18, marker="x", color="#e39a3a", label="infeasible trials", zorder=2)
        if isp.any():
            ax.scatter(ov[isp], g[isp], s=34, color=PARETO_COLOR, edgecolors="k", linewidths=0.5,
                       label="Pareto set", zorder=4)
        if data.baseline is not None:
            bx, by = _num(data.baseline.values.get(o["name"])), _num(data.baseline.constraints.get(name))
            if math.isfinite(bx) and math.isfinite(by):
                ax.scatter([bx], [by], label="baseline", **BASE_STYLE)
        ax.set_xlabel(_label_with_unit(o), fontsize=8)
        ax.set_ylabel(glab, fontsize=8)
        ax.set_title(f"{name} against {o['name']} (feasible below 0)", fontsize=9)
        _plain(ax)
        if o is objs[0]:
            ax.legend(fontsize=6, loc="best")
    fig.suptitle(f"Constraint {name}", fontsize=11)
    fig.tight_layout(rect=(0, 0, 1, 0.94))
    return png_data_uri(fig)


def history_figure(data: ReportData, key: str, labels: list[str], channels: list[str]) -> str:
    """Each channel of ``key``: every label's time history, the baseline thick black underneath."""
    ncol = min(3, len(channels))
    nrow = max(1, math.ceil(len(channels) / ncol))
    fig = _figure(14 if ncol == 3 else 5 * ncol + 1, 2.5 * nrow + 0.6)
    palette = ["#d62728", "#1f77b4", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b", "#e377c2", "#17becf"]
    others = [lab for lab in labels if lab != BASELINE_LABEL]
    for k, ch in enumerate(channels):
        ax = fig.add_subplot(nrow, ncol, k + 1)
        unit = ""
        order = ([BASELINE_LABEL] if BASELINE_LABEL in labels else []) + others
        for lab in order:
            res = data.histories.get(lab, {}).get(key)
            if res is None or ch not in res:
                continue
            unit = res.units.get(ch, unit)
            y = np.asarray(res[ch], dtype=float)
            t, y = _thin(np.asarray(res.t, dtype=float), np.where(np.isfinite(y), y, np.nan))
            if lab == BASELINE_LABEL:
                ax.plot(t, y, color="#1f1f1f", lw=1.7, label=lab, zorder=2)
            else:
                ax.plot(t, y, color=palette[others.index(lab) % len(palette)], lw=1.0, label=lab, zorder=3)
        ax.set_title(ch, fontsize=9)
        ax.set_ylabel(unit, fontsize=8)
        _plain(ax)
        if k == 0:
            ax.legend(fontsize=7, loc="best")
        if k >= len(channels) - ncol:
            ax.set_xlabel("t [s]", fontsize=8)
    fig.suptitle(f"{key}: the best designs over the baseline (black)", fontsize=11)
    fig.tight_layout(rect=(0, 0, 1, 0.95))
    return png_data_uri(fig)


# ------------------------------------------------------------------------------------ HTML pieces

CSS = _BASE_CSS + """
tr.base td{background:#eef3fb;font-weight:600} tr.knee td{background:#fff6d6}
tr.infeasible td{color:#8a5a00} details{margin:.6em 0} summary{cursor:pointer;font-weight:600}
.better{color:#17731b} .worse{color:#b00000}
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


def _setup_section(data: ReportData) -> str:
    rows = ["<h3>Design variables</h3><table><tr><th class=l>variable</th><th>low</th><th>high</th><th>scale</th>"
            "<th class=l>choices</th><th>baseline</th></tr>"]
    for v in data.variables:
        var = _Var(v)
        base = "" if data.baseline is None else var.fmt(data.baseline.params.get(var.name))
        if var.choices is not None:
            rows.append(f"<tr><td class=l>{_e(var.name)}</td><td></td><td></td><td>categorical</td>"
                        f"<td class=l>{_e(', '.join(str(c) for c in var.choices))}</td><td>{_e(base)}</td></tr>")
        else:
            rows.append(f"<tr><td class=l>{_e(var.name)}</td><td>{_fmt(var.low, '.4g')}</td>"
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
            req = f"{c.get('sense', '<=')} {_fmt(_num(c.get('bound')), '.4g', str(c.get('bound', '')))}"
            rows.append(f"<tr><td class=l>{_e(c['name'])}</td><td class=l>{_e(req)}</td>"
                        f"<td class=l>{_e(c.get('unit', ''))}</td><td class=l>{_e(c.get('doc', ''))}</td></tr>")
        rows.append("</table>")
    else:
        rows.append("<p class=note>The study has no constraints: every complete trial is feasible.</p>")
    return "\n".join(rows)


def _pct(a: float, b: float) -> float:
    return 100.0 * (a - b) / abs(b) if math.isfinite(a) and math.isfinite(b) and b != 0 else math.nan


def _pareto_table(data: ReportData, front, knee) -> str:
    vspec = {v["name"]: _Var(v) for v in data.variables}
    vnames = [v["name"] for v in data.variables]
    onames = _objective_names(data)
    cnames = _constraint_names(data)
    head = ("<table id=pareto-table><tr><th class=l>design</th>"
            + "".join(f"<th>{_e(n)}</th>" for n in vnames)
            + "".join(f"<th>{_e(_label_with_unit(o))}</th>" for o in data.objectives)
            + "".join(f"<th>{_e(_label_with_unit(c))}</th>" for c in data.constraints)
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
        cells += [f"<td>{_fmt(_num(t.constraints.get(n)), '.4g')}</td>" for n in cnames]
        cells.append(f"<td class=l>{'yes' if is_feasible(t, cnames) else 'no'}</td>")
        return f"<tr class='{cls}'>" + "".join(cells) + "</tr>"

    if base is not None:
        rows.append(row(base, "baseline" + ("" if base.state == "COMPLETE" else f" ({_e(base.state)})"), "base"))
    for t in front:
        is_knee = knee is not None and t.number == knee.number
        rows.append(row(t, f"trial {t.number}" + (" (knee)" if is_knee and len(onames) > 1 else
                                                  " (best)" if is_knee else ""), "knee" if is_knee else ""))
    rows.append("</table>")
    if base is not None and base.state != "COMPLETE":
        rows.append(f"<p class=fail>The baseline evaluation did not complete: {_e(base.failure or base.state)}</p>")
    note = ("<p class=note>Sorted by the first objective; percentages are the change against the baseline "
            "(green: better, red: worse).</p>" if base is not None else
            "<p class=note>Sorted by the first objective. No baseline evaluation was given.</p>")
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
    rows = ["<details><summary>every trial (" + str(len(data.trials)) + ")</summary><table><tr><th>#</th>"
            "<th class=l>state</th>" + "".join(f"<th>{_e(n)}</th>" for n in vnames)
            + "".join(f"<th>{_e(n)}</th>" for n in onames) + "".join(f"<th>{_e(n)}</th>" for n in cnames)
            + "<th class=l>feasible</th><th>duration [s]</th><th class=l>failure</th></tr>"]
    for t in sorted(data.trials, key=lambda t: t.number):
        feas = "" if t.state != "COMPLETE" else ("yes" if is_feasible(t, cnames) else "no")
        cls = "fail" if t.state == "FAIL" else ("infeasible" if feas == "no" else "")
        rows.append(f"<tr class='{cls}'><td>{t.number}</td><td class=l>{_e(t.state)}</td>"
                    + "".join(f"<td>{_e(_fmt_param(vspec, n, t.params.get(n)))}</td>" for n in vnames)
                    + "".join(f"<td>{_fmt(_num(t.values.get(n)), '.4g', '')}</td>" for n in onames)
                    + "".join(f"<td>{_fmt(_num(t.constraints.get(n)), '.4g', '')}</td>" for n in cnames)
                    + f"<td class=l>{feas}</td><td>{_fmt(_num(t.duration_s), '.3g', '')}</td>"
                    f"<td class=l>{_e(t.failure)}</td></tr>")
    rows.append("</table></details>")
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
        "<li><b>Feasible</b>: every constraint value g &le; 0 (each constraint is expressed so that g &le; 0 "
        "meets its requirement; see the constraint table). A complete trial with a missing or non-finite "
        "constraint value is infeasible.</li>"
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
        "<li><b>trials.csv</b>: one row per trial (the baseline is not a trial), headers <code>name [unit]</code>; "
        "the feasible column is filled for complete trials only.</li></ul>")


# ------------------------------------------------------------------------------------ page

def render_html(data: ReportData) -> str:
    """The whole page as a string.  Figures are drawn with matplotlib's mathtext off: every
    label is the user's text as written (a ``$`` in a name is a dollar sign, not TeX)."""
    import matplotlib
    with matplotlib.rc_context({"text.parse_math": False}):
        return _render_html(data)


def _render_html(data: ReportData) -> str:
    front = pareto_trials(data)
    knee = knee_trial(data, front)
    comp = _complete(data)
    nobj = len(data.objectives)
    nav = [("summary", "summary"), ("setup", "design space"), ("front", "Pareto front"),
           ("parallel", "parallel coordinates")]
    if any(data.importances.values()):
        nav.append(("importance", "importances"))
    if data.constraints:
        nav.append(("constraints", "constraints"))
    if data.histories:
        nav.append(("histories", "time histories"))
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
    parts.append(kinematics_panel.panel_html(data, front))     # hardpoint studies only (else empty)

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
            n = sum(math.isfinite(_num(t.constraints.get(con["name"]))) for t in comp)
            if n == 0:
                parts.append(_no_figure_note(f"{con['name']}: no complete trial has a value."))
                continue
            nviol = sum(_num(t.constraints.get(con["name"])) > 0 for t in comp)
            parts.append(f"<h3>{_e(con['name'])}</h3><p>{_e(con.get('doc', ''))} Requirement "
                         f"{_e(con.get('sense', '<='))} {_e(_fmt(_num(con.get('bound')), '.4g', str(con.get('bound', ''))))}"
                         f"{' ' + _e(con.get('unit')) if con.get('unit') else ''}; violated by {nviol} of {n} "
                         "complete trials.</p>")
            parts.append(_img(constraint_figure(data, con, front), f"constraint {con['name']}"))

    # ---- time histories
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
                parts.append(_img(history_figure(data, key, labels, chans), f"{key}: time histories"))
            else:
                parts.append(_no_figure_note("None of the requested channels was recorded."))
            if missing:
                parts.append(_no_figure_note("Not recorded: " + ", ".join(missing)))

    # ---- seat
    if data.seat_values:
        parts.append("<h2 id=seat>ISO 2631 seat values against the baseline</h2>" + _seat_section(data))

    parts.append("<h2 id=trials>All trials</h2>" + _trials_table(data))
    if data.notes:
        parts.append("<h2 id=notes>Notes</h2><ul>" + "".join(f"<li>{_e(n)}</li>" for n in data.notes) + "</ul>")
    parts.append(_definitions(data))
    parts.append(f"<script>{SCRIPT}</script></body></html>")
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


def trials_csv(data: ReportData) -> str:
    """``trials.csv``: one row per trial, headers ``name [unit]``; missing values empty, NaN as ``nan``."""
    vnames = [v["name"] for v in data.variables]
    onames = _objective_names(data)
    cnames = _constraint_names(data)
    header = (["number", "state"] + vnames + [_label_with_unit(o) for o in data.objectives]
              + [_label_with_unit(c) for c in data.constraints] + ["feasible", "failure", "duration [s]"])
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(header)
    for t in sorted(data.trials, key=lambda t: t.number):
        feas = "" if t.state != "COMPLETE" else _csv_value(is_feasible(t, cnames))
        w.writerow([t.number, t.state] + [_csv_value(t.params.get(n)) for n in vnames]
                   + [_csv_value(t.values.get(n)) for n in onames]
                   + [_csv_value(t.constraints.get(n)) for n in cnames]
                   + [feas, t.failure or "", _csv_value(t.duration_s)])
    return buf.getvalue()


def write_report(data: ReportData, out_dir) -> Path:
    """Write ``report.html`` and ``trials.csv`` into ``out_dir`` (created) as one group (both are
    complete on disk before either replaces an older one); the html path."""
    out = Path(out_dir)
    page = render_html(data)
    atomic_write_group(out, {"trials.csv": trials_csv(data).encode("utf-8"), "report.html": page.encode("utf-8")})
    return out / "report.html"
