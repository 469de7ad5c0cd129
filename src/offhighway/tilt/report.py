"""The tilt-table report: one self-contained HTML page (figures embedded as PNG data URIs) and the
summary as JSON, written together and atomically.

Contents: the stability angles per heading (each model's first lift-off and overturning angle,
the rigid calculation, RT minus MB), the angles over the heading, the wheel loads over the tilt at
each heading, and what separates the models from the rigid calculation
(``docs/stability-angle.md``).
"""

from __future__ import annotations

import json

from ..fileio import atomic_write_group
from ..htmlpage import CSS, SCRIPT, esc, figure, fmt, png_data_uri

WHEELS = ("fl", "fr", "rl", "rr")
STYLE = {"rt": dict(color="#d62728", lw=1.2, label="RT"), "mb": dict(color="#1f1f1f", lw=1.8, label="MB")}
WHEEL_COLORS = {"fl": "#1f77b4", "fr": "#ff7f0e", "rl": "#2ca02c", "rr": "#9467bd"}


def _deg(v) -> str:
    """An angle [deg] with two decimals; "n/a" for None or a non-finite value."""
    return fmt(v, ".2f")


def angles_figure(result) -> str:
    """Overturning (solid) and first lift-off (dashed) angle over the heading, each model, and the rigid angle."""
    fig = figure(7.5, 3.6)
    ax = fig.add_subplot(111)
    heads = list(result.table.headings)
    ax.plot(heads, [r.angle_deg for r in result.rigid], "s:", color="#7f7f7f", label="rigid (ISO 16231-2 style)")
    for m, sweeps in result.sweeps.items():
        st = STYLE.get(m, {})
        ax.plot(
            heads,
            [s.beta_tip for s in sweeps],
            "o-",
            color=st.get("color"),
            lw=st.get("lw", 1),
            label=f"{st.get('label', m)} overturning",
        )
        ax.plot(
            heads,
            [s.beta_lift if s.beta_lift is not None else float("nan") for s in sweeps],
            "^--",
            color=st.get("color"),
            lw=0.8,
            label=f"{st.get('label', m)} first wheel lift",
        )
    ax.set_xlabel(
        "heading on the platform [deg] (0 left side up, 90 nose up, 180 right side up, 270 nose down)", fontsize=8
    )
    ax.set_ylabel("tilt [deg]")
    ax.set_xticks(heads)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, loc="best")
    fig.tight_layout()
    return png_data_uri(fig, dpi=90)


def loads_figure(result, i: int) -> str:
    """The four wheel loads over the tilt at heading ``i``: RT lines, MB markers."""
    fig = figure(4.2, 3.0)
    ax = fig.add_subplot(111)
    for m, sweeps in result.sweeps.items():
        s = sweeps[i]
        for w in WHEELS:
            kw = dict(color=WHEEL_COLORS[w])
            if m == "rt":
                ax.plot(s.beta, [f / 1e3 for f in s.fz[w]], "-", lw=1.2, label=f"{w} RT", **kw)
            else:
                ax.plot(s.beta, [f / 1e3 for f in s.fz[w]], "o", ms=3, mfc="none", label=f"{w} {m.upper()}", **kw)
        if s.beta_tip is not None:
            ax.axvline(s.beta_tip, color=STYLE.get(m, {}).get("color", "k"), lw=0.8, ls=":")
    ax.axvline(result.rigid[i].angle_deg, color="#7f7f7f", lw=0.8, ls="--")
    ax.set_title(f"heading {result.table.headings[i]:g} deg", fontsize=9)
    ax.set_xlabel("tilt [deg]", fontsize=8)
    ax.set_ylabel("wheel load [kN]", fontsize=8)
    ax.tick_params(labelsize=8)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=6, ncol=2, loc="best")
    fig.tight_layout()
    return png_data_uri(fig, dpi=90)


def _table(result) -> str:
    models = list(result.sweeps)
    head = "<tr><th>heading [deg]</th><th>rigid [deg]</th><th>rigid tipping line</th>"
    for m in models:
        M = m.upper()
        head += f"<th>{M} first lift [deg]</th><th>{M} wheel</th><th>{M} overturning [deg]</th><th>{M} limit</th>"
    if "rt" in models and "mb" in models:
        head += "<th>RT &minus; MB [deg]</th>"
    rows = []
    for i, h in enumerate(result.table.headings):
        r = result.rigid[i]
        cells = f"<td>{h:g}</td><td>{r.angle_deg:.2f}</td><td>{esc(r.edge_name)}</td>"
        for m in models:
            s = result.sweeps[m][i]
            cells += (
                f"<td>{_deg(s.beta_lift)}</td><td>{esc(s.lift_wheel or '-')}</td><td>{_deg(s.beta_tip)}</td>"
                f'<td title="{esc(s.message)}">{esc(s.limit)}</td>'
            )
        if "rt" in models and "mb" in models:
            cells += f"<td>{result.sweeps['rt'][i].beta_tip - result.sweeps['mb'][i].beta_tip:+.2f}</td>"
        rows.append(f"<tr>{cells}</tr>")
    return f"<table>{head}{''.join(rows)}</table>"


def render_html(result) -> str:
    """The report page of a :class:`~offhighway.tilt.TiltTableResult`."""
    models = list(result.sweeps)
    summary = "".join(
        f"<li><b>{m.upper()}</b>: static stability angle {result.stability_angle(m):.2f} deg "
        f"(first wheel lift {result.first_lift_angle(m):.2f} deg), CPU {result.cpu_s.get(m, float('nan')):.1f} s</li>"
        for m in models
    )
    summary += f"<li><b>rigid calculation</b>: {result.rigid_angle():.2f} deg</li>"
    figs = "".join(
        f'<figure><img src="{loads_figure(result, i)}" alt="wheel loads at heading {h:g} deg">'
        f"<figcaption>wheel loads over the tilt, heading {h:g} deg</figcaption></figure>"
        for i, h in enumerate(result.table.headings)
    )
    t = result.table
    return f"""<!doctype html>
<html lang="en"><head><meta charset="utf-8"><title>tilt table: {esc(result.vehicle)}</title>
<style>{CSS} .grid{{display:flex;flex-wrap:wrap;gap:.5em}} .grid figure{{margin:0}}</style></head>
<body>
<h1>Tilt table: {esc(result.vehicle)}</h1>
<p>{esc(t.description)}. Platform grip {t.mu:g} (a stop bar holds the downhill wheels), wheels held with
{_holding(t)}. Headings: 0 deg left side up, 90 deg nose up,
180 deg right side up, 270 deg nose down.</p>
<ul>{summary}</ul>
<h2>Angles per heading</h2>
{_table(result)}
<figure><img src="{angles_figure(result)}" alt="stability angles over the heading">
<figcaption>overturning (solid) and first wheel lift (dashed) over the heading; grey: the rigid calculation</figcaption></figure>
<h2>Wheel loads over the tilt</h2>
<div class="grid">{figs}</div>
<h2>Why the models stand less steep than the rigid calculation</h2>
<p>The rigid calculation keeps the vehicle's CoG where it stands on level ground. On the model the body
rolls downhill on the front suspension and on the deflecting downhill tyres as the platform tilts, which walks
the CoG towards the tipping line; the unsuspended rear axle's uphill wheel lifts first and the tractor stands on
three wheels until the uphill front wheel unloads too. Stiffening the front spring and the tyres twenty-fold brings
the model's overturning angle to within half a degree of the rigid one. The lateral shift of the tyres' contact
patch under side force (the Magic Formula's QSX3) is zero in the bundled tyre files: it is not in these numbers.
See docs/stability-angle.md.</p>
<script>{SCRIPT}</script>
</body></html>"""


def _holding(table) -> str:
    return "chocked wheels" if table.brake_torque is None else f"a brake torque of {table.brake_torque:.0f} N m"


def write_report(result, folder) -> list:
    """``report.html`` and ``summary.json`` of ``result`` in ``folder``, written together atomically."""
    doc = result.to_dict()
    return atomic_write_group(
        folder,
        {
            "report.html": render_html(result).encode("utf-8"),
            "summary.json": (json.dumps(doc, indent=2, allow_nan=False) + "\n").encode(),
        },
    )
