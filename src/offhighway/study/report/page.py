"""The study report's page: its sections as HTML and the whole page (:func:`render_html`)."""

from __future__ import annotations

import math
from collections import Counter
from typing import Mapping

import numpy as np

from ...htmlpage import CSS as _BASE_CSS
from ...htmlpage import FS_SMALL, FS_TICK, FS_TITLE
from ...htmlpage import SCRIPT
from ...htmlpage import esc as _e
from ...htmlpage import fmt as _fmt
from ...htmlpage import img as _img
from .. import kinematics_panel
from ..rows import (
    BASELINE_LABEL,
    ReportData,
    STATES,
    TrialRow,
    complete_trials,
    constraint_names_of,
    directions_of,
    label_with_unit,
    as_float,
    objective_names_of,
    is_feasible,
    knee_trial,
    margin,
    pareto_trials,
    quantity,
    requirement,
)
from .display import MAX_FAILED_LISTED, SPECTRUM_CHANNELS, _Var, _fmt_param, _no_figure_note, displayed
from .figures import (
    MIN_SPECTRUM_SAMPLES,
    constraint_figure,
    history_figure,
    importance_figure,
    parallel_figure,
    pareto_pairs_figure,
    single_objective_figure,
    spectrum_figure,
)


CSS = (
    _BASE_CSS
    + """
tr.base td{background:#eef3fb;font-weight:600} tr.knee td{background:#fff6d6}
tr.infeasible td{color:#8a5a00} details{margin:.6em 0} summary{cursor:pointer;font-weight:600}
.better{color:#17731b} .worse{color:#b00000}
.warn{background:#fff4e5;border-left:4px solid #f0a030;padding:.3em .7em}
th small{font-weight:normal;color:#555} div.wide{overflow-x:auto;max-width:100%}
"""
)


def _summary_section(data: ReportData, front, knee) -> str:
    counts = Counter(t.state for t in data.trials)
    states = [s for s in STATES if s in counts] + sorted(s for s in counts if s not in STATES)
    cons = constraint_names_of(data)
    comp = complete_trials(data)
    nfeas = sum(is_feasible(t, cons) for t in comp)
    rows = [
        "<table><tr><th class=l>trials</th><th>count</th></tr>",
        f"<tr><td class=l>all</td><td>{len(data.trials)}</td></tr>",
    ]
    for s in states:
        rows.append(f"<tr><td class=l>{_e(s)}</td><td>{counts[s]}</td></tr>")
    rows.append(f"<tr><td class=l>complete and feasible</td><td>{nfeas}</td></tr>")
    rows.append(f"<tr><td class=l>Pareto set</td><td>{len(front)}</td></tr></table>")
    out = ["".join(rows)]
    if not comp:
        out.append(
            "<p><b>No trial has completed yet</b>: there is no front, no Pareto set and no objective plot to show.</p>"
        )
    elif not front:
        out.append(
            "<p><b>No complete trial is feasible</b> (with finite objective values): the Pareto set is empty.</p>"
        )
    if knee is not None:
        kind = "knee point" if len(data.objectives) > 1 else "best design"
        out.append(
            f"<p>The {kind} is <b>trial {knee.number}</b>: "
            + ", ".join(
                f"{_e(o['name'])} = {_fmt(as_float(knee.values.get(o['name'])), '.4g')}"
                f"{' ' + _e(o.get('unit')) if o.get('unit') not in (None, '', '-') else ''}"
                for o in data.objectives
            )
            + ".</p>"
        )
    out.extend(f"<p class=warn>{_e(n)}</p>" for n in significance_notes(data, front))
    durs = np.array([as_float(t.duration_s) for t in comp], dtype=float)
    durs = durs[np.isfinite(durs)]
    if durs.size:
        out.append(
            f"<p class=note>Duration of the complete trials: median {np.median(durs):.3g} s, "
            f"max {durs.max():.3g} s, total {durs.sum():.4g} s.</p>"
        )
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
            rows.append(
                f"<tr class=fail><td class=l>{_e(reason)}</td><td>{len(nums)}</td><td class=l>{_e(listed)}</td></tr>"
            )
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
        v = np.array([as_float(t.values.get(name)) for t in front], dtype=float)
        v = v[np.isfinite(v)]
        if v.size == 0:
            continue
        b = as_float(base.values.get(name)) if base is not None else math.nan
        ref = abs(b) if math.isfinite(b) and b != 0 else float(np.mean(np.abs(v)))
        if not ref > 0:
            continue
        unit = f" {o['unit']}" if o.get("unit") not in (None, "", "-") else ""
        if v.size >= 2:
            rel = float(v.max() - v.min()) / ref
            if rel < data.significance:
                notes.append(
                    f"The Pareto front moves {name} by {100 * rel:.2g} % ({_fmt(float(v.min()), '.4g')} to "
                    f"{_fmt(float(v.max()), '.4g')}{unit}"
                    + (f" against the baseline's {_fmt(b, '.4g')}" if math.isfinite(b) else "")
                    + "): within the noise of the design, not an optimum."
                )
        elif math.isfinite(b):
            rel = abs(float(v[0]) - b) / ref
            if rel < data.significance:
                notes.append(
                    f"The best design changes {name} by {100 * rel:.2g} % against the baseline "
                    f"({_fmt(float(v[0]), '.4g')} against {_fmt(b, '.4g')}{unit}): within the noise of "
                    "the design, not an optimum."
                )
    return notes


def _setup_section(data: ReportData) -> str:
    rows = [
        "<h3>Design variables</h3><table id=variables-table><tr><th class=l>variable</th><th class=l>unit</th>"
        "<th>low</th><th>high</th><th>scale</th><th class=l>choices</th><th>baseline</th></tr>"
    ]
    for v in data.variables:
        var = _Var(v)
        base = "" if data.baseline is None else var.fmt(data.baseline.params.get(var.name))
        if var.choices is not None:
            rows.append(
                f"<tr><td class=l>{_e(var.name)}</td><td class=l></td><td></td><td></td><td>categorical</td>"
                f"<td class=l>{_e(', '.join(str(c) for c in var.choices))}</td><td>{_e(base)}</td></tr>"
            )
        else:
            rows.append(
                f"<tr><td class=l>{_e(var.name)}</td><td class=l>{_e(var.unit)}</td><td>{_fmt(var.low, '.4g')}</td>"
                f"<td>{_fmt(var.high, '.4g')}</td><td>{'log' if var.log else 'linear'}</td><td></td>"
                f"<td>{_e(base)}</td></tr>"
            )
    rows.append("</table>")
    rows.append(
        "<h3>Objectives</h3><table><tr><th class=l>objective</th><th class=l>direction</th>"
        "<th class=l>unit</th><th class=l>definition</th></tr>"
    )
    for o, d in zip(data.objectives, directions_of(data)):
        rows.append(
            f"<tr><td class=l>{_e(o['name'])}</td><td class=l>{_e(d)}</td><td class=l>{_e(o.get('unit', ''))}"
            f"</td><td class=l>{_e(o.get('doc', ''))}</td></tr>"
        )
    rows.append("</table>")
    if data.constraints:
        rows.append(
            "<h3>Constraints</h3><table><tr><th class=l>constraint</th><th class=l>requirement</th>"
            "<th class=l>unit</th><th class=l>definition</th></tr>"
        )
        for c in data.constraints:
            req = requirement(c)
            rows.append(
                f"<tr><td class=l>{_e(c['name'])}</td><td class=l>{_e(req)}</td>"
                f"<td class=l>{_e(c.get('unit', ''))}</td><td class=l>{_e(c.get('doc', ''))}</td></tr>"
            )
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
        out += (
            f"<th class=quantity data-unit='{_e(c.get('unit') or '')}'>{_e(label_with_unit(c))}"
            f"<br><small>{_e(requirement(c))}</small></th>"
            f"<th class=margin>margin{_e(' [' + c['unit'] + ']' if c.get('unit') else '')}</th>"
        )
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
    onames = objective_names_of(data)
    cnames = constraint_names_of(data)
    head = (
        "<div class=wide><table id=pareto-table><tr><th class=l>design</th>"
        + "".join(f"<th>{_e(vspec[n].label)}</th>" for n in vnames)
        + "".join(f"<th>{_e(label_with_unit(o))}</th>" for o in data.objectives)
        + _constraint_heads(data)
        + "<th class=l>feasible</th></tr>"
    )
    rows = [head]
    base = data.baseline

    def row(t: TrialRow, label: str, cls: str) -> str:
        cells = [f"<td class=l>{label}</td>"]
        cells += [f"<td>{_e(_fmt_param(vspec, n, t.params.get(n)))}</td>" for n in vnames]
        for n, d in zip(onames, directions_of(data)):
            v = as_float(t.values.get(n))
            txt = _fmt(v, ".4g")
            if base is not None and t is not base:
                p = _pct(v, as_float(base.values.get(n)))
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
        rows.append(
            row(
                t,
                f"trial {t.number}" + (" (knee)" if is_knee and len(onames) > 1 else " (best)" if is_knee else ""),
                "knee" if is_knee else "",
            )
        )
    rows.append("</table></div>")
    if base is not None and base.state != "COMPLETE":
        rows.append(f"<p class=fail>The baseline evaluation did not complete: {_e(base.failure or base.state)}</p>")
    cons = (
        " Each constraint shows the value of its quantity (its requirement under the name) and the margin "
        "to the requirement (positive: met)."
        if data.constraints
        else ""
    )
    note = (
        "<p class=note>Sorted by the first objective; percentages are the change against the baseline "
        f"(green: better, red: worse).{cons}</p>"
        if base is not None
        else f"<p class=note>Sorted by the first objective. No baseline evaluation was given.{cons}</p>"
    )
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
    quantities = (
        ("a_w x (Wd) [m/s^2]", ("x", "rms")),
        ("a_w y (Wd) [m/s^2]", ("y", "rms")),
        ("a_w z (Wk) [m/s^2]", ("z", "rms")),
        ("a_v [m/s^2]", ("a_v",)),
        ("VDV total [m/s^1.75]", ("vdv_total",)),
    )

    def get(d, path):
        for p in path:
            if not isinstance(d, dict) or p not in d:
                return math.nan
            d = d[p]
        return as_float(d)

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
    onames = objective_names_of(data)
    cnames = constraint_names_of(data)
    rows = [
        "<details><summary>every trial ("
        + str(len(data.trials))
        + ")</summary><div class=wide><table id=trials-table><tr><th>#</th>"
        "<th class=l>state</th>"
        + "".join(f"<th>{_e(vspec[n].label)}</th>" for n in vnames)
        + "".join(f"<th>{_e(label_with_unit(o))}</th>" for o in data.objectives)
        + _constraint_heads(data)
        + "<th class=l>feasible</th><th>duration [s]</th><th class=l>failure</th></tr>"
    ]
    for t in sorted(data.trials, key=lambda t: t.number):
        feas = "" if t.state != "COMPLETE" else ("yes" if is_feasible(t, cnames) else "no")
        cls = "fail" if t.state == "FAIL" else ("infeasible" if feas == "no" else "")
        rows.append(
            f"<tr class='{cls}'><td>{t.number}</td><td class=l>{_e(t.state)}</td>"
            + "".join(f"<td>{_e(_fmt_param(vspec, n, t.params.get(n)))}</td>" for n in vnames)
            + "".join(f"<td>{_fmt(as_float(t.values.get(n)), '.4g', '')}</td>" for n in onames)
            + _constraint_cells(data, t, "")
            + f"<td class=l>{feas}</td><td>{_fmt(as_float(t.duration_s), '.3g', '')}</td>"
            f"<td class=l>{_e(t.failure)}</td></tr>"
        )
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
        "the feasible column is filled for complete trials only.</li></ul>"
    )


# ------------------------------------------------------------------------------------ page


def render_html(data: ReportData, display_units: Mapping[str, str] | None = None) -> str:
    """The whole page as a string, in ``display_units`` (unit -> shown unit by dimension,
    :data:`DISPLAY_UNITS` when None, ``{}``: as stored).  Figures are drawn with matplotlib's
    mathtext off: every label is the user's text as written (a ``$`` in a name is a dollar sign,
    not TeX)."""
    import matplotlib

    shown = displayed(data, display_units)
    with matplotlib.rc_context(
        {
            "text.parse_math": False,
            "font.size": FS_TICK,
            "xtick.labelsize": FS_TICK,
            "ytick.labelsize": FS_TICK,
            "legend.fontsize": FS_SMALL,
            "axes.titlesize": FS_TITLE,
            "axes.labelsize": FS_TICK,
        }
    ):
        return _render_html(shown)


def _render_html(data: ReportData) -> str:
    front = pareto_trials(data)
    knee = knee_trial(data, front)
    comp = complete_trials(data)
    nobj = len(data.objectives)
    nav = [
        ("summary", "summary"),
        ("setup", "design space"),
        ("front", "Pareto front"),
        ("parallel", "parallel coordinates"),
    ]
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
    parts = [
        f"<!DOCTYPE html><html lang=en><head><meta charset='utf-8'><title>{_e(title)}</title>"
        f"<style>{CSS}</style></head><body>",
        f"<h1>{_e(title)}</h1>",
        f"<p>Study <b>{_e(data.study_name)}</b>, storage <code>{_e(data.storage)}</code>; "
        f"{len(data.variables)} design variable(s), {nobj} objective(s), {len(data.constraints)} "
        f"constraint(s).</p>",
        "<nav>" + "".join(f"<a href='#{a}'>{_e(b)}</a>" for a, b in nav) + "</nav>",
        "<h2 id=summary>Summary</h2>",
        _summary_section(data, front, knee),
        "<h2 id=setup>Design space</h2>",
        _setup_section(data),
    ]

    # ---- Pareto front
    parts.append("<h2 id=front>Pareto front</h2>" if nobj > 1 else "<h2 id=front>Objective history</h2>")
    if nobj == 0:
        parts.append(_no_figure_note("The study declares no objective."))
    elif not comp:
        parts.append(_no_figure_note("No complete trials: nothing to plot."))
    elif nobj == 1:
        parts.append(
            _img(
                single_objective_figure(data, front),
                f"{data.objectives[0]['name']} against the trial number with the best-so-far line",
            )
        )
    else:
        parts.append(_img(pareto_pairs_figure(data, front, knee), "objective pairs with the Pareto set"))
    if nobj:
        parts.append("<h3>Pareto designs</h3>" if nobj > 1 else "<h3>Best design</h3>")
        parts.append(_pareto_table(data, front, knee))
        parts.extend(f"<p class=warn>{_e(n)}</p>" for n in significance_notes(data, front))

    parts.append(kinematics_panel.panel_html(data, front))  # hardpoint studies only (else empty)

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
            parts.append(
                f"<h3>{_e(con['name'])}</h3><p>{_e(con.get('doc', ''))} Requirement "
                f"{_e(requirement(con))}{_e(unit)}; violated by {nviol} of {n} complete trials.</p>"
            )
            fin = q[np.isfinite(q)]
            if fin.size and float(fin.max()) == float(fin.min()):
                parts.append(
                    _no_figure_note(
                        f"Every complete trial has {con['name']} = {_fmt(float(fin[0]), '.4g')}"
                        f"{unit}: no boundary to draw."
                    )
                )
                continue
            parts.append(_img(constraint_figure(data, con, front), f"constraint {con['name']}"))

    # ---- time histories and their spectra
    if data.histories:
        parts.append("<h2 id=histories>Time histories</h2>")
        labels = ([BASELINE_LABEL] if BASELINE_LABEL in data.histories else []) + [
            lab for lab in data.histories if lab != BASELINE_LABEL
        ]
        keys: list[str] = []
        for lab in labels:
            for k in data.histories[lab]:
                if k not in keys:
                    keys.append(k)
        for key in keys:
            chans = [
                c
                for c in data.history_channels
                if any(key in data.histories[lab] and c in data.histories[lab][key] for lab in labels)
            ]
            missing = [c for c in data.history_channels if c not in chans]
            parts.append(f"<h3>{_e(key)}</h3>")
            if chans:
                parts.append(
                    _img(
                        history_figure(data, key, labels, chans),
                        f"{key}: time histories of the chosen designs, the baseline (black) on top",
                    )
                )
            else:
                parts.append(_no_figure_note("None of the requested channels was recorded."))
            if missing:
                parts.append(_no_figure_note("Not recorded: " + ", ".join(missing)))
        parts.append("<h2 id=spectra>Spectra and transmissibility</h2>")
        drawn = 0
        for key in keys:
            fig = spectrum_figure(data, key, labels)
            if fig is not None:
                parts.append(
                    f"<h3>{_e(key)}</h3>" + _img(fig, f"{key}: PSDs and transmissibility relative to the baseline")
                )
                drawn += 1
        if not drawn:
            parts.append(
                _no_figure_note(
                    f"No record long enough (at least {MIN_SPECTRUM_SAMPLES} samples) with "
                    f"{', '.join(SPECTRUM_CHANNELS)}: no spectra."
                )
            )

    # ---- seat
    if data.seat_values:
        parts.append("<h2 id=seat>ISO 2631 seat values against the baseline</h2>" + _seat_section(data))

    parts.append("<h2 id=trials>All trials</h2>" + _trials_table(data))
    if data.notes:
        parts.append("<h2 id=notes>Notes</h2><ul>" + "".join(f"<li>{_e(n)}</li>" for n in data.notes) + "</ul>")
    parts.append(_definitions(data))
    parts.append(f"<script>{SCRIPT}</script></body></html>")
    return "\n".join(p for p in parts if p)
