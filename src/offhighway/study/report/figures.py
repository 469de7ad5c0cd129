"""The study report's figures, each a PNG data URI that knows its smallest fonts: the Pareto
front (objective pairs, or one objective against the trial number), parallel coordinates,
parameter importances, the constraint boundaries, the time histories of the chosen designs with
the baseline on top, their spectra and transmissibility."""

from __future__ import annotations

import math

import numpy as np

from ...htmlpage import FS_SMALL, FS_TICK, FS_TITLE, MAX_FIGURE_WIDTH
from ...htmlpage import figure as _figure
from ...htmlpage import fmt as _fmt
from ...htmlpage import plain_axes as _plain
from ...htmlpage import png_data_uri
from ...htmlpage import thin as _thin
from ..rows import (
    BASELINE_LABEL,
    ReportData,
    TrialRow,
    complete_trials,
    constraint_names_of,
    directions_of,
    label_with_unit,
    as_float,
    objective_matrix,
    objective_names_of,
    bounds,
    is_feasible,
    margin,
    quantity,
    requirement,
)
from .display import BASE_STYLE, GREY, MAX_LABELLED, PARETO_COLOR, SPECTRUM_CHANNELS, _Var


def _pair_axes(fig, npairs: int, ncol: int):
    nrow = max(1, math.ceil(npairs / ncol))
    return [fig.add_subplot(nrow, ncol, k + 1) for k in range(npairs)]


def pareto_pairs_figure(data: ReportData, front: list[TrialRow], knee: TrialRow | None) -> str:
    """A scatter for every objective pair: complete trials grey (infeasible as crosses), the Pareto set
    red and connected in the order of the x objective, the baseline as a star, the knee labelled."""
    objs = data.objectives
    names = objective_names_of(data)
    cons = constraint_names_of(data)
    pairs = [(i, j) for i in range(len(objs)) for j in range(i + 1, len(objs))]
    ncol = min(3, len(pairs))
    nrow = max(1, math.ceil(len(pairs) / ncol))
    fig = _figure(8.0, 5.6) if len(pairs) == 1 else _figure(4.6 * ncol + 0.6, 4.0 * nrow)
    axes = _pair_axes(fig, len(pairs), ncol)
    comp = complete_trials(data)
    feas = np.array([is_feasible(t, cons) for t in comp], dtype=bool)
    V = objective_matrix(comp, names)
    F = objective_matrix(front, names)
    pnum = {t.number for t in front}
    for ax, (i, j) in zip(axes, pairs):
        if feas.any():
            ax.scatter(V[feas, i], V[feas, j], s=14, color=GREY, alpha=0.7, label="feasible trials", zorder=2)
        if (~feas).any():
            ax.scatter(
                V[~feas, i],
                V[~feas, j],
                s=18,
                marker="x",
                color="#e39a3a",
                alpha=0.9,
                lw=1.0,
                label="infeasible trials",
                zorder=2,
            )
        if len(front):
            order = np.argsort(F[:, i], kind="stable")
            ax.plot(F[order, i], F[order, j], "-", color=PARETO_COLOR, lw=1.0, alpha=0.8, zorder=3)
            ax.scatter(
                F[:, i],
                F[:, j],
                s=34,
                color=PARETO_COLOR,
                edgecolors="k",
                linewidths=0.5,
                label=f"Pareto set ({len(front)})",
                zorder=4,
            )
            if len(front) <= MAX_LABELLED:
                for t, x, y in zip(front, F[:, i], F[:, j]):
                    if knee is not None and t.number == knee.number:
                        continue
                    ax.annotate(
                        str(t.number),
                        (x, y),
                        xytext=(3, 3),
                        textcoords="offset points",
                        fontsize=FS_SMALL,
                        color="#7a1010",
                    )
        if knee is not None and knee.number in pnum:
            kx, ky = as_float(knee.values.get(names[i])), as_float(knee.values.get(names[j]))
            ax.scatter(
                [kx],
                [ky],
                s=120,
                facecolors="none",
                edgecolors="#1f77b4",
                linewidths=2.0,
                zorder=5,
                label=f"knee (trial {knee.number})",
            )
            ax.annotate(
                f"knee: trial {knee.number}",
                (kx, ky),
                xytext=(8, -14),
                textcoords="offset points",
                fontsize=FS_TICK,
                color="#1f77b4",
                fontweight="bold",
                arrowprops=dict(arrowstyle="-", color="#1f77b4", lw=0.8),
            )
        if data.baseline is not None:
            bx, by = as_float(data.baseline.values.get(names[i])), as_float(data.baseline.values.get(names[j]))
            if math.isfinite(bx) and math.isfinite(by):
                ax.scatter([bx], [by], label="baseline", **BASE_STYLE)
        ax.set_xlabel(f"{label_with_unit(objs[i])} ({directions_of(data)[i]})", fontsize=FS_TICK)
        ax.set_ylabel(f"{label_with_unit(objs[j])} ({directions_of(data)[j]})", fontsize=FS_TICK)
        _plain(ax)
    if axes:
        axes[0].legend(fontsize=FS_SMALL, loc="best")
    fig.suptitle(
        "Objective pairs: the Pareto set (red, joined in x order) among the complete trials", fontsize=FS_TITLE
    )
    fig.tight_layout(rect=(0, 0, 1, 0.95))
    return png_data_uri(fig)


def single_objective_figure(data: ReportData, front: list[TrialRow]) -> str:
    """The one objective against the trial number, with the best-so-far line over feasible trials."""
    obj = data.objectives[0]
    name = obj["name"]
    sign = -1.0 if directions_of(data)[0].startswith("max") else 1.0
    cons = constraint_names_of(data)
    comp = sorted(complete_trials(data), key=lambda t: t.number)
    num = np.array([t.number for t in comp], dtype=float)
    val = np.array([as_float(t.values.get(name)) for t in comp], dtype=float)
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
        ax.scatter([t.number], [as_float(t.values.get(name))], s=60, color=PARETO_COLOR, edgecolors="k", zorder=4)
        ax.annotate(
            f"best: trial {t.number}",
            (t.number, as_float(t.values.get(name))),
            xytext=(6, 6),
            textcoords="offset points",
            fontsize=FS_TICK,
            color="#7a1010",
        )
    if data.baseline is not None and math.isfinite(as_float(data.baseline.values.get(name))):
        ax.axhline(as_float(data.baseline.values.get(name)), color="#1f1f1f", ls="--", lw=1.0, label="baseline")
    ax.set_xlabel("trial number", fontsize=FS_TICK)
    ax.set_ylabel(f"{label_with_unit(obj)} ({directions_of(data)[0]})", fontsize=FS_TICK)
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
    names = objective_names_of(data)
    comp = complete_trials(data)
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
        c = np.array([as_float(r.values.get(o["name"])) for r in rows], dtype=float)
        fin = c[np.isfinite(c)]
        lo, hi = (float(fin.min()), float(fin.max())) if fin.size else (0.0, 1.0)
        cols.append(c)
        labels.append(label_with_unit(o))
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
    norm = colors.Normalize(
        vmin=float(fin.min()) if fin.size else 0.0,
        vmax=float(fin.max()) if fin.size and fin.max() > fin.min() else (float(fin.min()) + 1.0 if fin.size else 1.0),
    )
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
                ax.text(
                    x[k] + 0.06,
                    i / n if len(var.choices) > 1 else 0.5,
                    str(ch),
                    fontsize=FS_SMALL,
                    va="center",
                    bbox=box,
                    zorder=7,
                )
        else:
            fmt = (lambda v: _fmt(10**v, ".3g")) if var is not None and var.log else (lambda v: _fmt(v, ".3g"))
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
        cb.set_label(label_with_unit(data.objectives[0]), fontsize=FS_TICK)
        cb.ax.tick_params(labelsize=FS_TICK)
    ax.set_title(
        "Parallel coordinates: every complete trial coloured by the first objective, Pareto designs bold",
        fontsize=FS_TITLE,
    )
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
        pairs = sorted(
            ((str(v), as_float(w)) for v, w in imp.items()), key=lambda p: -(p[1] if math.isfinite(p[1]) else -1)
        )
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
            if name in score and math.isfinite(as_float(w)):
                score[name] += as_float(w)
    ranked = sorted(vars_, key=lambda v: -score[v.name])  # stable: declaration order breaks ties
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
    cons = constraint_names_of(data)
    comp = [t for t in complete_trials(data) if math.isfinite(quantity(t, con))]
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
    qlab = label_with_unit(con)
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
                        norm = colors.TwoSlopeNorm(
                            vcenter=b, vmin=min(b - eps, float(qf.min())), vmax=max(b + eps, float(qf.max()))
                        )
                        cmap = "RdYlGn" if lo is not None else "RdYlGn_r"  # red where it is violated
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
                except Exception:  # degenerate triangulation: the points alone show the region
                    drawn = False
            ax.scatter(
                xv[own], yv[own], s=16, color="#2ca02c", edgecolors="k", linewidths=0.3, label=f"{req} met", zorder=4
            )
            ax.scatter(xv[~own], yv[~own], s=22, marker="x", color="#d62728", lw=1.1, label=f"{req} violated", zorder=4)
            if isp.any():
                ax.scatter(
                    xv[isp],
                    yv[isp],
                    s=70,
                    facecolors="none",
                    edgecolors="#1f1f1f",
                    linewidths=1.2,
                    label="Pareto set",
                    zorder=5,
                )
            if data.baseline is not None:
                bx = top[0].coord(data.baseline.params.get(top[0].name))
                by = top[1].coord(data.baseline.params.get(top[1].name))
                if math.isfinite(bx) and math.isfinite(by):
                    ax.scatter([bx], [by], label="baseline", **BASE_STYLE)
            ax.set_xlabel(top[0].axis_label, fontsize=FS_TICK)
            ax.set_ylabel(top[1].axis_label, fontsize=FS_TICK)
            top[0].style_axis(ax, "x")
            top[1].style_axis(ax, "y")
            ax.set_title(f"over {top[0].name}, {top[1].name}" + ("; bound black" if drawn else ""), fontsize=FS_TITLE)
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
        ov = np.array([as_float(t.values.get(o["name"])) for t in comp], dtype=float)
        _bound_lines(ax, con, q)
        ax.scatter(ov[ok], q[ok], s=14, color=GREY, label="feasible trials", zorder=2)
        ax.scatter(ov[~ok], q[~ok], s=18, marker="x", color="#e39a3a", label="infeasible trials", zorder=2)
        if isp.any():
            ax.scatter(
                ov[isp], q[isp], s=34, color=PARETO_COLOR, edgecolors="k", linewidths=0.5, label="Pareto set", zorder=4
            )
        if data.baseline is not None:
            bx, by = as_float(data.baseline.values.get(o["name"])), quantity(data.baseline, con)
            if math.isfinite(bx) and math.isfinite(by):
                ax.scatter([bx], [by], label="baseline", **BASE_STYLE)
        ax.set_xlabel(label_with_unit(o), fontsize=FS_TICK)
        ax.set_ylabel(qlab, fontsize=FS_TICK)
        ax.set_title(f"against {o['name']}", fontsize=FS_TITLE)
        _plain(ax)
        if o is objs[0]:
            ax.legend(fontsize=FS_SMALL, loc="best")
    fig.suptitle(
        f"Constraint {name}: {req}{' ' + con['unit'] if con.get('unit') not in (None, '', '-') else ''} "
        "(black line; the violating side shaded red)",
        fontsize=FS_TITLE + 1,
    )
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
