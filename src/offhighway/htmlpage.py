"""The building blocks of offhighway's self-contained HTML reports (validation, tilt table, study,
compare): the page's style sheet and load script, matplotlib figures embedded as base64 PNG data
URIs that know their smallest fonts, the escaping and number formatting of table cells, the
engineering display units of a channel, and the figure parts every report draws the same way:
legible axes (:func:`plain_axes`), one channel of a reference and a candidate run overlaid with the
reference visible under the candidate, a long oscillating history as its envelope
(:func:`overlay`), the error trace beneath (:func:`error_trace`), and the strut rig's
force-displacement and force-velocity loops (:func:`loops_figure`).

A page built from these references no external resource (no scripts, fonts or style sheets from
the network).  :data:`SCRIPT` marks ``<body data-images-total=N data-images-decoded=M>`` once the
page has loaded, and each image with ``data-shown-scale`` (its width on the page over the PNG's),
which the browser tests read (``tests/browser.py``).
"""

from __future__ import annotations

import base64
import html
import io
import math
from typing import TYPE_CHECKING, Any, Protocol, Sequence

import numpy as np
from numpy.typing import ArrayLike

from ._typing import FloatArray, IntArray

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

#: largest number of points a time history is drawn with (:func:`thin`)
MAX_POINTS = 3000
#: font sizes [pt] of the figures, drawn at :data:`DPI`: tick labels and axis labels, the
#: smallest text (legends, annotations), titles; 9 pt at 80 dpi is 10 px
FS_TICK, FS_SMALL, FS_TITLE = 10, 9, 11
#: resolution of the embedded figures [dots per inch]; at most :data:`MAX_FIGURE_WIDTH` inches wide
#: (1200 px: no wider than the page, so the browser does not shrink the text)
DPI, MAX_FIGURE_WIDTH = 80, 15.0
#: a unit -> (display unit, factor from the unit): pressures in bar, lengths in mm, angles in deg
DISPLAY = {"Pa": ("bar", 1e-5), "m": ("mm", 1e3), "rad": ("deg", 180.0 / math.pi), "rad/s": ("deg/s", 180.0 / math.pi)}
#: channels whose metres stay metres (positions on the ground, not travels)
POSITIONS = ("chassis.x", "chassis.y", "chassis.z")
#: how a model's curve is drawn: the reference (``"mb"``, a measurement) wide, dashed and behind,
#: the candidate (``"rt"``) thin and solid on top, so that the reference shows where both agree
MODEL_STYLE: dict[str, dict[str, Any]] = {
    "rt": dict(ls="-", lw=1.1, zorder=3),
    "mb": dict(ls="--", lw=2.0, zorder=2, alpha=0.8),
}
#: a history that crosses its mean more often than this is drawn as its envelope (:func:`overlay`):
#: 60 cycles in a panel ~330 px wide are ~5 px a cycle, a solid band as a line
MAX_CROSSINGS = 120
#: most windows of an envelope (:func:`envelope`)
ENVELOPE_WINDOWS = 200

CSS = """
body{font-family:system-ui,-apple-system,'Segoe UI',Helvetica,Arial,sans-serif;margin:1.5em auto;max-width:1250px;
color:#222;background:#fff;line-height:1.4;padding:0 1em}
h1{font-size:1.6em;margin-bottom:.2em} h2{border-bottom:2px solid #ddd;padding-bottom:.2em;margin-top:1.6em}
h3{margin-top:1.2em}
table{border-collapse:collapse;margin:.6em 0;font-size:.88em} th,td{border:1px solid #ccc;padding:3px 7px;text-align:right}
th{background:#f3f3f3} td.l,th.l{text-align:left}
tr.fail td{background:#fde8e8} .pass{color:#17731b;font-weight:600} .fail{color:#b00000;font-weight:600}
.verdict{font-size:1.25em;padding:.5em .8em;border-radius:4px;display:inline-block}
.verdict.pass{background:#e3f5e4} .verdict.fail{background:#fde8e8}
.note{color:#555;font-size:.9em} .err{background:#fff4e5;border-left:4px solid #f0a030;padding:.4em .8em;white-space:pre-wrap;
font-family:monospace;font-size:.85em}
figure{margin:.8em 0} figure img{max-width:100%;height:auto;border:1px solid #eee} figcaption{font-size:.85em;color:#555}
nav a{margin-right:1em}
"""

SCRIPT = """
window.addEventListener('load', function () {
  var imgs = document.images, ok = 0;
  for (var i = 0; i < imgs.length; i++) {
    if (imgs[i].complete && imgs[i].naturalWidth > 0) {
      ok++;
      imgs[i].setAttribute('data-shown-scale', (imgs[i].getBoundingClientRect().width / imgs[i].naturalWidth).toFixed(4));
    }
  }
  document.body.setAttribute('data-images-total', String(imgs.length));
  document.body.setAttribute('data-images-decoded', String(ok));
});
"""


def figure(w: float, h: float) -> Figure:
    """A matplotlib figure of ``w`` x ``h`` inches on the Agg canvas (no display, no pyplot state)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(w, h))
    FigureCanvasAgg(fig)
    return fig


class Png(str):
    """A figure as a PNG data URI, with the smallest tick-label and text sizes drawn in it [px of
    the PNG] and the labels of its drawn axes (:func:`png_data_uri`)."""

    tick_px: float = math.nan
    text_px: float = math.nan
    axes: tuple[str, ...] = ()


def png_data_uri(fig: Figure, dpi: int = DPI) -> Png:
    """``fig`` as a ``data:image/png;base64,...`` URI that knows its smallest fonts (visible,
    non-empty tick labels of every axis, colour bars included; every visible text), in pixels of
    the PNG, and the labels (``Axes.set_label``) of its axes that hold a drawn curve or band.  A
    figure wider than :data:`MAX_FIGURE_WIDTH` is scaled down to it first (wider than the page,
    the browser would shrink its text)."""
    from matplotlib.text import Text

    w = fig.get_figwidth()
    if w > MAX_FIGURE_WIDTH:
        fig.set_size_inches(MAX_FIGURE_WIDTH, fig.get_figheight() * MAX_FIGURE_WIDTH / w)
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=dpi)
    out = Png("data:image/png;base64," + base64.b64encode(buf.getvalue()).decode("ascii"))
    # a text's size in points (a float; matplotlib's annotation also allows the names it resolves)
    ticks = [
        float(lab.get_fontsize())
        for ax in fig.axes
        for axis in (ax.xaxis, ax.yaxis)
        for lab in axis.get_ticklabels(which="both")
        if lab.get_visible() and lab.get_text().strip()
    ]
    texts = [float(t.get_fontsize()) for t in fig.findobj(Text) if t.get_visible() and t.get_text().strip()]
    out.tick_px = min(ticks) * dpi / 72.0 if ticks else math.nan
    out.text_px = min(texts) * dpi / 72.0 if texts else math.nan
    # an artist's label is the str set_label made of it; a line's x data is its 1-D array (both typed
    # more loosely by matplotlib)
    out.axes = tuple(
        str(ax.get_label())
        for ax in fig.axes
        if ax.get_label()
        and (
            any(len(ln.get_xdata()) for ln in ax.lines)  # type: ignore[arg-type]
            or ax.collections
        )
    )
    return out


def img(uri: str, alt: str) -> str:
    """A ``<figure>`` with the image ``uri`` and ``alt`` as its text alternative and caption; a
    :class:`Png` also writes ``data-min-tick-px`` and ``data-min-text-px`` (its smallest fonts) and
    ``data-axes`` (its drawn axes' labels, space-separated)."""
    attrs = ""
    for key, name in (("tick_px", "data-min-tick-px"), ("text_px", "data-min-text-px")):
        v = getattr(uri, key, math.nan)
        if math.isfinite(v):
            attrs += f' {name}="{v:.2f}"'
    axes = getattr(uri, "axes", ())
    if axes:
        attrs += f' data-axes="{html.escape(" ".join(axes))}"'
    return (
        f'<figure><img src="{uri}" alt="{html.escape(alt)}"{attrs}><figcaption>{html.escape(alt)}</figcaption></figure>'
    )


def thin(t: FloatArray, *ys: FloatArray) -> tuple[FloatArray, ...]:
    """``t`` and the arrays ``ys`` taken every k-th sample, k the smallest that leaves at most
    :data:`MAX_POINTS` points."""
    step = max(1, int(math.ceil(len(t) / MAX_POINTS)))
    return (t[::step],) + tuple(y[::step] for y in ys)


def fmt(v: object, spec: str = ".3g", none: str = "n/a") -> str:
    """``v`` formatted by ``spec``; ``none`` for None or a non-finite float."""
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return none
    return format(v, spec)


def esc(s: object) -> str:
    """``str(s)`` escaped for HTML text and attribute values."""
    return html.escape(str(s))


def display_unit(name: str, unit: str) -> tuple[str, float]:
    """``(display unit, factor)`` of the channel ``name`` in ``unit`` (:data:`DISPLAY`): a value
    times ``factor`` is in the display unit; positions (:data:`POSITIONS`, ``wheel_*``) stay in m."""
    if unit == "m" and (name in POSITIONS or name.startswith("wheel_")):
        return unit, 1.0
    return DISPLAY.get(unit, (unit, 1.0))


def log_label(v: float, _pos: object = None) -> str:
    """A log axis' tick label without mathtext: ``0.3``, ``10``, ``1e-06``."""
    return f"{v:g}" if 1e-3 <= abs(v) < 1e4 else f"{v:.0e}"


def plain_axes(ax: Axes) -> None:
    """Tick labels at :data:`FS_TICK`, at most 6 ticks per linear axis (10 pt labels of numbers
    with many digits would run into each other), plain log labels, a light grid."""
    from matplotlib.ticker import AutoLocator, FuncFormatter, LogLocator, MaxNLocator, NullFormatter

    ax.tick_params(labelsize=FS_TICK)
    for axis in (ax.xaxis, ax.yaxis):
        if isinstance(axis.get_major_locator(), AutoLocator):  # not log, not fixed (categories)
            axis.set_major_locator(MaxNLocator(nbins=5, steps=[1, 2, 2.5, 5, 10]))
        elif isinstance(axis.get_major_locator(), LogLocator):  # plain text: mathtext is off
            axis.set_major_formatter(FuncFormatter(log_label))
            axis.set_minor_formatter(NullFormatter())
    ax.grid(True, lw=0.3)


def is_dense(y: ArrayLike) -> bool:
    """Whether the history ``y`` crosses its mean more than :data:`MAX_CROSSINGS` times: drawn as
    a line it would fill its panel (a chirp of the comfort bench)."""
    y = np.asarray(y, dtype=float)
    y = y[np.isfinite(y)]
    if y.size < 2 * MAX_CROSSINGS:
        return False
    s = np.signbit(y - np.mean(y))
    return int(np.count_nonzero(s[1:] != s[:-1])) > MAX_CROSSINGS


def envelope_edges(y: ArrayLike, windows: int = ENVELOPE_WINDOWS) -> IntArray:
    """Sample indices that cut ``y`` into windows for :func:`envelope`: each window holds at least
    ``len(y) / windows`` samples and, where ``y`` oscillates, whole cycles (it ends at a crossing of
    the mean after at least two), so that the envelope follows the peaks, not the wave; where it
    does not oscillate a window ends after 10 x the shortest (a drift keeps its shape)."""
    y = np.asarray(y, dtype=float)
    n = len(y)
    shortest = max(1, n // max(1, windows))
    finite = np.isfinite(y)
    mean = float(np.mean(y[finite])) if finite.any() else 0.0
    s = np.signbit(np.where(finite, y, mean) - mean)
    crossings = np.flatnonzero(s[1:] != s[:-1]) + 1
    edges, since = [0], 0
    for c in crossings:
        while c - edges[-1] > 10 * shortest:  # a long stretch without a whole cycle
            edges.append(edges[-1] + 10 * shortest)
            since = 0
        since += 1
        if since >= 2 and c - edges[-1] >= shortest:
            edges.append(int(c))
            since = 0
    while n - edges[-1] > 10 * shortest:
        edges.append(edges[-1] + 10 * shortest)
    if n - edges[-1] < shortest and len(edges) > 1:
        edges[-1] = n
    else:
        edges.append(n)
    return np.asarray(edges, dtype=int)


def envelope(t: ArrayLike, y: ArrayLike, windows: int = ENVELOPE_WINDOWS) -> tuple[FloatArray, FloatArray, FloatArray]:
    """``(t_mid, low, high)``: the running minimum and maximum of ``y`` over the windows of
    :func:`envelope_edges` (at the window's middle time); NaN samples ignored."""
    t = np.asarray(t, dtype=float)
    y = np.asarray(y, dtype=float)
    edges = envelope_edges(y, windows)
    mid, lo, hi = [], [], []
    for a, b in zip(edges[:-1], edges[1:]):
        seg = y[a:b]
        seg = seg[np.isfinite(seg)]
        if b > a and seg.size:
            mid.append(0.5 * (t[a] + t[b - 1]))
            lo.append(seg.min())
            hi.append(seg.max())
    return np.array(mid), np.array(lo), np.array(hi)


def overlay(
    ax: Axes, curves: Sequence[tuple[ArrayLike, ArrayLike, str, str, str | None]], dense: bool | None = None
) -> bool:
    """Draw ``curves`` -- ``(t, y, model, color, label)``, ``model`` a key of :data:`MODEL_STYLE` --
    on ``ax``, the reference's (``"mb"``) first so that the candidate's lie on top.  A dense history
    (``dense``; None: :func:`is_dense` of the first curve) is drawn as its envelope: the
    reference's a band, the candidate's its two bounds.  Returns whether it drew envelopes."""
    if dense is None:
        dense = bool(curves) and is_dense(curves[0][1])
    for t, y, model, color, label in sorted(curves, key=lambda c: c[2] != "mb"):
        style = MODEL_STYLE.get(model, {})
        t, y = np.asarray(t, dtype=float), np.asarray(y, dtype=float)
        if not dense:
            tt, yy = thin(t, y)
            ax.plot(tt, yy, color=color, label=label, **style)
            continue
        tm, lo, hi = envelope(t, y)
        if model == "mb":
            ax.fill_between(tm, lo, hi, color=color, alpha=0.3, lw=0, zorder=style.get("zorder", 2), label=label)
        else:
            kw = {k: v for k, v in style.items() if k != "ls"}
            ax.plot(tm, hi, color=color, label=label, **kw)
            ax.plot(tm, lo, color=color, **kw)
    return dense


def error_trace(ax: Axes, t: ArrayLike, e: ArrayLike, unit: str, label: str, dense: bool = False) -> None:
    """The error ``e`` (candidate - reference, in ``unit``) against ``t`` on ``ax`` about a zero
    line; ``dense``: as its envelope (:func:`envelope`), a band."""
    t = np.asarray(t, dtype=float)
    e = np.asarray(e, dtype=float)
    if dense:
        tm, lo, hi = envelope(t, e)
        ax.fill_between(tm, lo, hi, color="#555555", alpha=0.6, lw=0)
    else:
        tt, ee = thin(t, e)
        ax.plot(tt, ee, color="#555555", lw=0.9)
    ax.axhline(0.0, color="k", lw=0.6)
    ax.set_ylabel(f"{label} [{unit}]" if unit else label, fontsize=FS_SMALL)
    plain_axes(ax)


class SineLoop(Protocol):
    """One loop of the strut rig's sine test as :func:`loops_figure` reads it
    (:func:`~offhighway.suspension.strut_rig.sine_test` returns them): the frequency [Hz], the
    compression [m] and its rate [m/s] (bump +), the force [N] (push-apart +) over one cycle."""

    @property
    def frequency(self) -> float: ...
    @property
    def loop_x(self) -> FloatArray: ...
    @property
    def loop_v(self) -> FloatArray: ...
    @property
    def loop_force(self) -> FloatArray: ...


def loops_figure(series: Sequence[tuple[str, Sequence[SineLoop], str]], title: str) -> Figure:
    """The strut rig's sine-test loops, force against displacement (left) and against rate (right):
    ``series`` a list of ``(label, results, line style)``, ``results`` a
    :func:`~offhighway.suspension.strut_rig.sine_test` list (one loop per frequency, the same
    colour per frequency across the series).  Compression [mm] and its rate [m/s] bump positive,
    force [kN] push-apart positive; each loop is drawn closed (its first point repeated)."""
    fig = figure(11, 4.4)
    ax1, ax2 = fig.add_subplot(1, 2, 1), fig.add_subplot(1, 2, 2)
    for label, results, ls in series:
        for k, r in enumerate(results):
            x, v, f = (np.append(a, a[0]) for a in (r.loop_x, r.loop_v, r.loop_force))
            name = f"{r.frequency:g} Hz" + (f" {label}" if label else "")
            ax1.plot(x * 1e3, f / 1e3, ls, color=f"C{k}", label=name)
            ax2.plot(v, f / 1e3, ls, color=f"C{k}")
    ax1.set_xlabel("compression [mm] (bump +)", fontsize=FS_TICK)
    ax2.set_xlabel("compression rate [m/s]", fontsize=FS_TICK)
    for ax in (ax1, ax2):
        ax.set_ylabel("strut force [kN] (push-apart +)", fontsize=FS_TICK)
        plain_axes(ax)
    ax1.set_title("force - displacement", fontsize=FS_TITLE)
    ax2.set_title("force - velocity", fontsize=FS_TITLE)
    ax1.legend(fontsize=FS_SMALL)
    fig.suptitle(title, fontsize=FS_TITLE)
    fig.tight_layout()
    return fig


def loops_png(series: Sequence[tuple[str, Sequence[SineLoop], str]], title: str) -> bytes:
    """:func:`loops_figure` as PNG bytes (110 dpi)."""
    buf = io.BytesIO()
    loops_figure(series, title).savefig(buf, format="png", dpi=110)
    return buf.getvalue()
