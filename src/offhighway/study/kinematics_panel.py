"""The kinematics of a hardpoint study's designs: what each design's linkage does, beside its
objectives, against the baseline.

In a study that moves the linkage (:func:`offhighway.study.evaluate.moves_linkage`) every
design's K&C tables are solved anyway (the runs read them); :func:`kinematics_metrics` turns
their summary into a few numbers that the worker stores with the design's metrics under
``kinematics/<name>`` (design position, zero rack, the first load case's CoG for anti-dive):

* motion ratio [-]: strut travel per wheel travel (``-damper_rate``);
* roll-centre height [m] above the ground, pure bounce;
* camber gain [deg/m] and bump steer (toe change) [deg/m]: the slopes of a straight-line fit over
  the tables' travel, left wheel (toe-in +, camber top outward +);
* anti-dive [-]: the fraction of the braking pitch moment the front linkage takes.

:func:`panel_html` renders them for the report: a table of the baseline and each Pareto design
(value and change from the baseline) and a figure with one panel per quantity.  A study that
does not move the linkage has none of these metrics and gets no panel.
"""

from __future__ import annotations

import math

from ..htmlpage import FS_SMALL, FS_TICK, FS_TITLE, figure, img, plain_axes, png_data_uri
from ..htmlpage import esc as _e

#: metric-name prefix of the stored kinematics numbers
PREFIX = "kinematics/"
#: stored name -> (label, unit shown, factor from the stored SI value, key in the K&C summary)
QUANTITIES: dict[str, tuple[str, str, float, tuple[str, ...]]] = {
    "motion_ratio": ("motion ratio", "-", 1.0, ("design", "motion_ratio")),
    "roll_centre_height": ("roll-centre height", "mm", 1000.0, ("design", "roll_centre_height_m")),
    "camber_gain": ("camber gain", "deg/m", 1.0, ("camber_gain_deg_per_m",)),
    "bump_steer": ("bump steer", "deg/m", 1.0, ("bump_steer_deg_per_m",)),
    "anti_dive": ("anti-dive", "%", 100.0, ("design", "anti_dive")),
}


def kinematics_metrics(kc) -> dict[str, float]:
    """The design's kinematics numbers from its K&C tables' summary, ``{"kinematics/<name>": value}``
    (SI: motion ratio and anti-dive as fractions, the roll-centre height in m, gains in deg/m)."""
    summary = kc.summary()
    out = {}
    for name, (_label, _unit, _factor, path) in QUANTITIES.items():
        v = summary
        for key in path:
            v = v[key]
        out[PREFIX + name] = float(v)
    return out


def _value(row, name: str) -> float:
    v = (row.metrics or {}).get(PREFIX + name) if row is not None else None
    try:
        v = float(v)
    except (TypeError, ValueError):
        return math.nan
    return v if math.isfinite(v) else math.nan


def has_kinematics(data) -> bool:
    """Whether the study's baseline carries the kinematics numbers (a study that moves the linkage)."""
    return data.baseline is not None and all(math.isfinite(_value(data.baseline, n)) for n in QUANTITIES)


def panel_figure(data, front) -> str:
    """One panel per quantity: each Pareto design's value (dots, numbered) against the baseline's
    (the black line); a PNG data URI."""
    fig = figure(3.0 * len(QUANTITIES), 3.0)
    axes = fig.subplots(1, len(QUANTITIES))
    for ax, (name, (label, unit, factor, _path)) in zip(axes, QUANTITIES.items()):
        base = _value(data.baseline, name) * factor
        vals = [_value(r, name) * factor for r in front]
        ys = list(range(1, len(front) + 1))
        ax.axvline(base, color="#1f1f1f", lw=1.5, label="baseline")
        ax.scatter(vals, ys, s=22, color="#d62728", zorder=3, label="Pareto designs")
        for v, y, r in zip(vals, ys, front):
            if math.isfinite(v):
                ax.annotate(str(r.number), (v, y), textcoords="offset points", xytext=(4, 2), fontsize=FS_SMALL)
        ax.set_yticks([])
        ax.set_ylim(0, len(front) + 1)
        ax.set_title(f"{label} [{unit}]", fontsize=FS_TITLE)
        plain_axes(ax)
        ax.tick_params(labelsize=FS_TICK)
    axes[0].legend(fontsize=FS_SMALL, loc="lower left")
    fig.tight_layout()
    return png_data_uri(fig)


def panel_html(data, front) -> str:
    """The report's section (an HTML fragment, empty when the study does not move the linkage): the
    baseline's and each Pareto design's kinematics, the change from the baseline, and the figure."""
    if not has_kinematics(data):
        return ""
    head = "".join(f"<th>{_e(label)} [{_e(unit)}]</th>" for label, unit, _f, _p in QUANTITIES.values())
    rows = []
    for label, row in [("baseline", data.baseline)] + [(f"trial {r.number}", r) for r in front]:
        cells = []
        for name, (_label, _unit, factor, _path) in QUANTITIES.items():
            v = _value(row, name) * factor
            b = _value(data.baseline, name) * factor
            text = f"{v:.4g}" if math.isfinite(v) else "n/a"
            if row is not data.baseline and math.isfinite(v) and math.isfinite(b):
                text += f" <small>({v - b:+.3g})</small>"
            cells.append(f"<td>{text}</td>")
        rows.append(f"<tr><td>{_e(label)}</td>{''.join(cells)}</tr>")
    parts = [
        "<h2 id=kinematics>Kinematics of the Pareto designs</h2>",
        "<p>Each design's front linkage at the design position and zero rack (camber gain and bump "
        "steer: straight-line slopes over the K&amp;C tables' travel, left wheel; anti-dive for the first "
        "load case's CoG), the change from the baseline in brackets.</p>",
        f"<table class=kinematics><tr><th>design</th>{head}</tr>{''.join(rows)}</table>",
    ]
    if front:
        parts.append(img(panel_figure(data, front), "kinematics of the Pareto designs against the baseline"))
    return "\n".join(parts)
