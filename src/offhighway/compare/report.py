"""The comparison report: one self-contained HTML page (figures embedded as PNG, no external
resource; the page's building blocks are :mod:`offhighway.htmlpage`'s, as in the validation report).

Sections: the vehicles (label, name, source, added masses); the runs (a row per vehicle x
maneuver x model: status, simulated, CPU and wall time); per maneuver the KPI table (a row per
KPI, a column per vehicle and model; values in display units: pressure in bar, lengths in mm,
angles in deg; beside each value of a later vehicle its change against the first vehicle in the
same model), the KPIs relative to the first vehicle as bars, and the time histories of every run
overlaid (colour: vehicle; solid: RT, dashed: MB, drawn first and wider so that RT on top leaves it
visible; a long oscillating history as its envelope: :func:`offhighway.htmlpage.overlay`); the failed
runs; the KPI definitions.  Files keep SI (angles in deg).
"""

from __future__ import annotations

import math

import numpy as np

from ..htmlpage import CSS, DISPLAY, SCRIPT, display_unit, esc, figure, fmt, img, overlay, png_data_uri

COLORS = ("#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf")
#: the tick and axis-label sizes [pt]: at the figures' 90 dpi >= 10 px
TICK_PT, LABEL_PT = 9, 10
DPI = 90


def display(kpi) -> tuple[str, float]:
    """(display unit, factor) of a KPI (its own unit when :data:`~offhighway.htmlpage.DISPLAY` has none)."""
    return DISPLAY.get(kpi.unit, (kpi.unit, 1.0))


def _runs_of(comp, maneuver):
    return [r for r in comp.runs if r.maneuver == maneuver]


def _vehicle_colors(comp) -> dict:
    return {label: COLORS[i % len(COLORS)] for i, (label, _) in enumerate(comp.vehicles)}


def default_channels(comp, maneuver) -> list[str]:
    """The maneuver's own channels (:attr:`Maneuver.channels`), and the front-left strut pressure
    where a run has it."""
    man = comp.maneuvers.get(maneuver)
    chans = list(getattr(man, "channels", ()) or ("chassis.roll", "seat.az", "tire_fl.fz"))
    runs = [r for r in _runs_of(comp, maneuver) if r.result is not None]
    if any("strut_fl.pressure" in r.result for r in runs) and "strut_fl.pressure" not in chans:
        chans.append("strut_fl.pressure")
    return [c for c in chans if any(c in r.result for r in runs)]


def overlay_figure(comp, maneuver: str, channels=None):
    """Every run of ``maneuver``, ``channels`` overlaid, a panel per channel (matplotlib Figure)."""
    runs = [r for r in _runs_of(comp, maneuver) if r.result is not None]
    chans = list(channels) if channels is not None else default_channels(comp, maneuver)
    ncol = 3
    nrow = max(1, math.ceil(len(chans) / ncol))
    fig = figure(15, 2.6 * nrow + 0.8)
    colors = _vehicle_colors(comp)
    for k, name in enumerate(chans):
        ax = fig.add_subplot(nrow, ncol, k + 1)
        unit, curves = "", []
        for r in runs:
            if name not in r.result:
                continue
            unit, scale = display_unit(name, r.result.units.get(name, ""))
            curves.append(
                (
                    r.result.t,
                    np.asarray(r.result[name]) * scale,
                    r.model,
                    colors.get(r.vehicle, "k"),
                    f"{r.vehicle} {r.model.upper()}",
                )
            )
        overlay(ax, curves)
        ax.set_title(name, fontsize=LABEL_PT)
        ax.set_ylabel(unit, fontsize=LABEL_PT)
        ax.tick_params(labelsize=TICK_PT)
        ax.grid(True, lw=0.3)
        if k >= len(chans) - ncol:
            ax.set_xlabel("t [s]", fontsize=LABEL_PT)
    handles, labels = fig.axes[0].get_legend_handles_labels() if fig.axes else ([], [])
    top = 1.0 - 0.8 / fig.get_figheight()
    fig.suptitle(f"{maneuver}: every run (colour: vehicle; solid RT, dashed MB)", fontsize=11, y=0.995)
    if handles:
        fig.legend(
            handles,
            labels,
            loc="upper center",
            ncol=min(len(labels), 6),
            fontsize=LABEL_PT,
            bbox_to_anchor=(0.5, 1.0 - 0.3 / fig.get_figheight()),
            frameon=False,
        )
    fig.tight_layout(rect=(0, 0, 1, top))
    return fig


def _changes(comp, maneuver):
    """{(vehicle, model): {kpi: percent change against the first vehicle in that model}}."""
    runs = _runs_of(comp, maneuver)
    first = comp.vehicles[0][0]
    base = {r.model: r for r in runs if r.vehicle == first and r.ok}
    out = {}
    for r in runs:
        b = base.get(r.model)
        if r.vehicle == first or b is None or not r.ok:
            continue
        d = {}
        for k in comp.kpis[maneuver]:
            v, v0 = r.kpis.get(k.name), b.kpis.get(k.name)
            if v is not None and v0 is not None and v0 != 0:
                d[k.name] = 100.0 * (v - v0) / abs(v0)
        out[(r.vehicle, r.model)] = d
    return out


def kpi_figure(comp, maneuver: str):
    """The maneuver's KPIs of each later vehicle against the first vehicle's in the same model [%]
    (a bar per vehicle and model; none where either value is n/a or the first one is 0)."""
    ks = comp.kpis[maneuver]
    fig = figure(11, 0.36 * len(ks) + 1.6)
    ax = fig.add_subplot(1, 1, 1)
    changes = _changes(comp, maneuver)
    colors = _vehicle_colors(comp)
    y = np.arange(len(ks))
    series = list(changes.items())
    h = 0.8 / max(1, len(series))
    for j, ((veh, model), d) in enumerate(series):
        vals = np.array([d.get(k.name, np.nan) for k in ks])
        ax.barh(
            y - 0.4 + h * (j + 0.5),
            vals,
            height=h,
            color=colors.get(veh, "k"),
            alpha=1.0 if model == "rt" else 0.55,
            hatch=None if model == "rt" else "//",
            label=f"{veh} {model.upper()}",
        )
    ax.axvline(0.0, color="k", lw=0.8)
    ax.set_yticks(y)
    ax.set_yticklabels([k.name for k in ks], fontsize=TICK_PT)
    ax.invert_yaxis()
    ax.tick_params(labelsize=TICK_PT)
    ax.set_xlabel(f"change against {comp.vehicles[0][0]} (same model) [%]", fontsize=LABEL_PT)
    ax.grid(True, axis="x", lw=0.3)
    if series:
        ax.legend(fontsize=TICK_PT, loc="best")
    ax.set_title(f"{maneuver}: KPIs against the first vehicle", fontsize=LABEL_PT + 1)
    fig.tight_layout()
    return fig


def _kpi_table(comp, maneuver) -> str:
    """A row per KPI, a column per run of ``maneuver`` (vehicle and model)."""
    ks = comp.kpis[maneuver]
    changes = _changes(comp, maneuver)
    runs = _runs_of(comp, maneuver)
    head = "".join(f"<th data-run='{esc(r.label)}'>{esc(r.vehicle)}<br>{esc(r.model.upper())}</th>" for r in runs)
    rows = [
        f"<table class=kpis data-maneuver='{esc(maneuver)}'><tr><th class=l>KPI</th><th class=l>unit</th>{head}</tr>"
    ]
    for k in ks:
        unit, scale = display(k)
        cells = []
        for r in runs:
            v = r.kpis.get(k.name) if r.ok else None
            if not r.ok:
                cells.append("<td class=fail>failed</td>")
            elif v is None:
                cells.append(f"<td class=note title='{esc(r.na.get(k.name, ''))}'>n/a</td>")
            else:
                ch = changes.get((r.vehicle, r.model), {}).get(k.name)
                extra = "" if ch is None else f" <span class=note>({ch:+.1f} %)</span>"
                cells.append(f"<td>{fmt(v * scale, '.4g')}{extra}</td>")
        rows.append(
            f"<tr><td class=l title='{esc(k.doc)}'>{esc(k.name)}</td><td class=l>{esc(unit)}</td>"
            + "".join(cells)
            + "</tr>"
        )
    rows.append("</table>")
    return "\n".join(rows)


def _runs_table(comp) -> str:
    """A row per run: vehicle, maneuver, model, status, simulated and CPU time."""
    rows = [
        "<table class=runs><tr><th class=l>vehicle</th><th class=l>maneuver</th><th class=l>model</th>"
        "<th class=l>status</th><th>simulated [s]</th><th>CPU [s]</th><th>wall [s]</th></tr>"
    ]
    for r in comp.runs:
        sim = None if r.result is None or not len(r.result.t) else float(r.result.t[-1] - r.result.t[0])
        status = "<span class=pass>ok</span>" if r.ok else f"<span class=fail>failed</span>: {esc(r.error)}"
        rows.append(
            f"<tr class='{'' if r.ok else 'fail'}' data-run='{esc(r.label)}'><td class=l>{esc(r.vehicle)}</td>"
            f"<td class=l>{esc(r.maneuver)}</td><td class=l>{esc(r.model)}</td><td class=l>{status}</td>"
            f"<td>{fmt(sim, '.2f')}</td><td>{fmt(r.cpu_s, '.3g')}</td><td>{fmt(r.wall_s, '.3g')}</td></tr>"
        )
    rows.append("</table>")
    return "\n".join(rows)


def _vehicle_table(comp) -> str:
    from ..vehicle.provenance import vehicle_provenance

    rows = [
        "<table><tr><th class=l>label</th><th class=l>name</th><th class=l>source</th>"
        "<th class=l>added masses</th><th class=l>data sha256</th></tr>"
    ]
    for label, veh in comp.vehicles:
        p = vehicle_provenance(veh)
        masses = ", ".join(f"{m.name} ({m.mass:g} kg)" for m in getattr(veh, "added_masses", ()) or ()) or "none"
        rows.append(
            f"<tr><td class=l>{esc(label)}</td><td class=l>{esc(p['name'])}</td>"
            f"<td class=l><code>{esc(p['source'])}</code></td><td class=l>{esc(masses)}</td>"
            f"<td class=l><code>{esc(p['data_sha256'][:16])}...</code></td></tr>"
        )
    rows.append("</table>")
    return "\n".join(rows)


def _definitions(comp) -> str:
    from .kpis import RIDE_MANEUVERS, RIDE_RUN_IN_S

    seen, items = set(), []
    for ks in comp.kpis.values():
        for k in ks:
            if k.name not in seen:
                seen.add(k.name)
                items.append(
                    f"<li><b>{esc(k.name)}</b> [{esc(k.unit)}; shown in {esc(display(k)[0])}]: {esc(k.doc)}</li>"
                )
    return (
        "<ul>" + "".join(items) + "</ul><p class=note>KPIs come from the study metric library "
        "(offhighway.study.metrics). Window: on the ride tracks ("
        + esc(", ".join(RIDE_MANEUVERS))
        + f") the samples before min({RIDE_RUN_IN_S:g} s, duration / 4) are ignored (the bundled study's "
        "run-in); elsewhere the whole run, which starts in static equilibrium. n/a: the run lacks a channel "
        "the KPI needs (hover for why). Changes in brackets: against the first vehicle in the same model.</p>"
    )


def render_html(comp) -> str:
    """The report of the :class:`~offhighway.compare.Comparison` ``comp``."""
    n_v, n_m, n_mod = len(comp.vehicles), len(comp.kpis), len(comp.models)
    failed = comp.failed
    title = f"offhighway compare: {n_v} vehicle{'s' if n_v > 1 else ''} x {n_m} maneuver{'s' if n_m > 1 else ''}"
    verdict = (
        "<span class='verdict pass'>every run completed</span>"
        if not failed
        else f"<span class='verdict fail'>{len(failed)} of {len(comp.runs)} runs failed (exit status 3)</span>"
    )
    parts = [
        f"<!DOCTYPE html><html lang=en><head><meta charset='utf-8'><title>{esc(title)}</title>"
        f"<style>{CSS}</style></head><body>",
        f"<h1>{esc(title)} x {n_mod} model{'s' if n_mod > 1 else ''}</h1>",
        f"<p>{len(comp.runs)} runs: models {esc(', '.join(m.upper() for m in comp.models))} "
        "(RT the real-time model, MB the multibody reference).</p>",
        f"<p>{verdict}</p>",
        "<nav>"
        + "".join(f"<a href='#m-{i}'>{esc(lab)}</a>" for i, lab in enumerate(comp.kpis))
        + "<a href='#defs'>definitions</a></nav>",
        "<h2 id=vehicles>Vehicles</h2>",
        _vehicle_table(comp),
        "<h2 id=runs>Runs</h2>",
        _runs_table(comp),
    ]
    for i, (label, _ks) in enumerate(comp.kpis.items()):
        man = comp.maneuvers.get(label)
        parts.append(f"<h2 id='m-{i}'>{esc(label)}</h2>")
        if man is not None:
            parts.append(f"<p>{esc(man.description)}; {man.duration:.2f} s.</p>")
            for note in getattr(man, "notes", ()):
                parts.append(f"<p class=note>Note: {esc(note)}</p>")
        parts.append(_kpi_table(comp, label))
        ok = [r for r in _runs_of(comp, label) if r.result is not None]
        if n_v > 1 and ok:
            parts.append(
                img(
                    png_data_uri(kpi_figure(comp, label), dpi=DPI),
                    f"{label}: KPIs against {comp.vehicles[0][0]}, same model",
                )
            )
        if ok:
            parts.append(
                img(png_data_uri(overlay_figure(comp, label), dpi=DPI), f"{label}: time histories of every run")
            )
    if failed:
        parts.append("<h2 id=failed>Failed runs</h2>")
        for r in failed:
            parts.append(f"<div class=err><b>{esc(r.label)}</b>: {esc(r.error)}</div>")
    parts.append("<h2 id=defs>Definitions</h2>" + _definitions(comp))
    parts.append(f"<script>{SCRIPT}</script></body></html>")
    return "\n".join(p for p in parts if p)


def n_images(comp) -> int:
    """How many figures :func:`render_html` embeds (the browser test counts them)."""
    n = 0
    for label in comp.kpis:
        if any(r.result is not None for r in _runs_of(comp, label)):
            n += 1 + (len(comp.vehicles) > 1)
    return n
