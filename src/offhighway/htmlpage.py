"""The building blocks of offhighway's self-contained HTML reports (validation, tilt table, study,
compare): the page's style sheet and load script, matplotlib figures embedded as base64 PNG data
URIs, and the escaping and number formatting of table cells.

A page built from these references no external resource (no scripts, fonts or style sheets from
the network).  :data:`SCRIPT` marks ``<body data-images-total=N data-images-decoded=M>`` once the
page has loaded, which the browser tests read (``tests/browser.py``).
"""
from __future__ import annotations

import base64
import html
import io
import math

#: largest number of points a time history is drawn with (:func:`thin`)
MAX_POINTS = 3000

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
  for (var i = 0; i < imgs.length; i++) { if (imgs[i].complete && imgs[i].naturalWidth > 0) ok++; }
  document.body.setAttribute('data-images-total', String(imgs.length));
  document.body.setAttribute('data-images-decoded', String(ok));
});
"""


def figure(w: float, h: float):
    """A matplotlib figure of ``w`` x ``h`` inches on the Agg canvas (no display, no pyplot state)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    fig = Figure(figsize=(w, h))
    FigureCanvasAgg(fig)
    return fig


def png_data_uri(fig, dpi: int = 80) -> str:
    """``fig`` as a ``data:image/png;base64,...`` URI."""
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=dpi)
    return "data:image/png;base64," + base64.b64encode(buf.getvalue()).decode("ascii")


def img(uri: str, alt: str) -> str:
    """A ``<figure>`` with the image ``uri`` and ``alt`` as its text alternative and caption."""
    return f'<figure><img src="{uri}" alt="{html.escape(alt)}"><figcaption>{html.escape(alt)}</figcaption></figure>'


def thin(t, *ys):
    """``t`` and the arrays ``ys`` taken every k-th sample, k the smallest that leaves at most
    :data:`MAX_POINTS` points."""
    step = max(1, int(math.ceil(len(t) / MAX_POINTS)))
    return (t[::step],) + tuple(y[::step] for y in ys)


def fmt(v, spec=".3g", none="n/a"):
    """``v`` formatted by ``spec``; ``none`` for None or a non-finite float."""
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return none
    return format(v, spec)


def esc(s) -> str:
    """``str(s)`` escaped for HTML text and attribute values."""
    return html.escape(str(s))
