"""The HTML report: one self-contained file with embedded images, rendered by headless Chromium."""

from __future__ import annotations

import base64
import io
import math
import re
import subprocess
import types

import numpy as np
import pytest

from ..helpers.browser import CHROMIUM_FLAGS, NO_CHROMIUM, check_renders, chromium

#: images the fast run must embed: per maneuver an error bar chart and the overlays, plus the
#: frequency responses on the comfort bench, plus one K&C figure
EXPECTED_IMAGES = 2 + 2 + 3 + 1


def _html(val):
    return val.report_path.read_text(encoding="utf-8")


def test_single_self_contained_file(fast_validation):
    html = _html(fast_validation)
    assert html.startswith("<!DOCTYPE html>") and html.rstrip().endswith("</html>")
    assert not re.search(r"(src|href)\s*=\s*['\"]?(https?:|//|file:)", html, re.I)
    assert "<link" not in html and not re.search(r"<script[^>]+src", html, re.I)
    assert "@import" not in html and "url(" not in html
    srcs = re.findall(r"<img[^>]*\ssrc=\"([^\"]+)\"", html)
    assert len(srcs) == EXPECTED_IMAGES
    import matplotlib.image as mpimg

    for s in srcs:
        assert s.startswith("data:image/png;base64,")
        raw = base64.b64decode(s.split(",", 1)[1], validate=True)
        assert raw[:8] == b"\x89PNG\r\n\x1a\n"
        img = mpimg.imread(io.BytesIO(raw), format="png")
        assert img.shape[0] > 100 and img.shape[1] > 100 and float(np.std(img)) > 0.01


def test_report_content(fast_validation):
    html = _html(fast_validation)
    for name in ("bump", "iso5008-smooth", "comfort-bench"):
        assert f"id='m-{name}'" in html
    for text in (
        "CPU time",
        "speedup",
        "K&amp;C",
        "Stability of the real-time model",
        "Frequency responses",
        "ISO 2631-1 at the seat point",
        "NRMSE",
        "susp_fl.travel",
        "tire_rr.fz",
    ):
        assert text in html
    # every failing channel has a row marked FAIL
    for m in fast_validation.summary["maneuvers"].values():
        for ch in m["failed_channels"]:
            assert re.search(rf"<tr class='fail[^']*'[^>]*><td class=l>{re.escape(ch)}</td>", html)


@pytest.mark.skipif(chromium() is None, reason=NO_CHROMIUM)
def test_renders_in_headless_chromium(fast_validation, tmp_path):
    check_renders(fast_validation.report_path, tmp_path, EXPECTED_IMAGES, min_non_white=0.05)


#: the largest percentage a table cell of a report may show: an error of 10 x the reference's range
#: is a broken run, anything beyond is a division by a range near zero
SANE_PCT = 1000.0


def _channels(val, excited: bool):
    """(maneuver, channel, its summary dict) of every compared time history, excited or not by the
    validation's own classification."""
    return [
        (name, ch, d)
        for name, m in val.summary["maneuvers"].items()
        for ch, d in m["channels"].items()
        if d.get("kind") == "time-history" and (d["excitation"] == "dynamic") == excited
    ]


def _section(html: str, maneuver: str) -> str:
    """The page's section of ``maneuver`` (as written, or as the browser's DOM quotes it)."""
    start = re.search(rf"<h2 id=['\"]m-{re.escape(maneuver)}['\"]>", html).start()
    end = html.find("<h2 ", start + 5)
    return html[start:end]


def test_table_shows_no_percentage_of_a_channel_the_maneuver_does_not_excite(fast_validation):
    html = _html(fast_validation)
    unexcited = _channels(fast_validation, excited=False)
    assert unexcited, "the fast run has no unexcited channel: the check below would test nothing"
    cells = re.findall(r"<td class='?pct[^>]*>([^<]*)</td>", html)
    assert cells
    for text in cells:
        m = re.search(r"[-+]?\d[\d.]*(?:e[-+]?\d+)?", text)
        if m:
            assert abs(float(m.group(0))) <= SANE_PCT, text
    for maneuver, ch, d in unexcited:
        row = re.search(
            rf"<tr class='[^']*' data-excitation='{d['excitation']}'><td class=l>{re.escape(ch)}</td>"
            r"<td class='?pct[^>]*>([^<]*)</td>",
            _section(html, maneuver),
        )
        assert row, (maneuver, ch)
        assert row.group(1) == "not excited" or row.group(1).startswith("offset "), row.group(1)


def test_table_values_are_in_the_display_unit(fast_validation):
    """An angle's max |error| is the summary's (rad) in deg, a travel's (m) in mm."""
    html = _section(_html(fast_validation), "bump")
    chans = fast_validation.summary["maneuvers"]["bump"]["channels"]
    for ch, unit, f in (("chassis.roll", "deg", 180.0 / math.pi), ("susp_fl.travel", "mm", 1e3)):
        cells = re.search(
            rf"<td class=l>{re.escape(ch)}</td>(?:<td[^>]*>[^<]*</td>){{2}}<td>([^<]*)</td>"
            r"<td>[^<]*</td><td class=l>([^<]*)</td>",
            html,
        )
        assert cells, ch
        assert cells.group(2) == unit
        assert float(cells.group(1)) == pytest.approx(chans[ch]["max_abs_err"] * f, rel=1e-3)


def _fake_maneuver(t, channels):
    from offhighway.validation.compare import channel_metrics

    return types.SimpleNamespace(
        name="synthetic",
        t=t,
        aligned={n: (rt, mb) for n, (rt, mb, _u) in channels.items()},
        metrics=[channel_metrics(t, rt, mb, n, u) for n, (rt, mb, u) in channels.items()],
    )


def test_long_chirp_is_an_envelope_and_an_unexcited_channel_has_no_panel():
    """A 60 s chirp at 200 Hz (0.5 to 20 Hz, 610 cycles) is drawn as its envelope with the error
    beneath; a yaw of nano-radians (below the 1 mrad floor) gets no panel."""
    from offhighway.htmlpage import envelope, is_dense
    from offhighway.validation.report import overlay_figure

    t = np.arange(0.0, 60.0, 0.005)
    phase = 2 * np.pi * (0.5 * t + 0.5 * (19.5 / 60.0) * t**2)
    mb = 0.01 * np.sin(phase)
    rt = 0.011 * np.sin(phase + 0.05)
    slow = 0.01 * np.sin(2 * np.pi * 0.5 * t)
    assert is_dense(mb) and not is_dense(slow)
    # a sine of amplitude A: every window spanning a whole period reaches +-A (to the sampling's
    # cos(pi f dt) at 20 Hz, 200 Hz: 0.951)
    tm, lo, hi = envelope(t, mb)
    full = tm > 9.0  # a 0.3 s window holds a whole period above 3.3 Hz, reached at 8.7 s
    assert np.all(hi <= 0.01 + 1e-12) and np.all(lo >= -0.01 - 1e-12)
    assert np.all(hi[full] > 0.0095) and np.all(lo[full] < -0.0095)
    assert tm[0] >= t[0] and tm[-1] <= t[-1] and np.all(np.diff(tm) > 0)
    mv = _fake_maneuver(
        t, {"susp_fl.travel": (rt, mb, "m"), "chassis.yaw": (1e-9 * np.sin(t), 2e-9 * np.sin(t), "rad")}
    )
    assert [m.excitation for m in mv.metrics] == ["dynamic", "noise"]
    uri = overlay_figure(mv)
    assert uri.axes == ("overlay:susp_fl.travel", "error:susp_fl.travel")
    assert uri.tick_px >= 10.0
    only_noise = _fake_maneuver(t, {"chassis.yaw": (1e-9 * np.sin(t), 2e-9 * np.sin(t), "rad")})
    assert overlay_figure(only_noise) is None


@pytest.mark.skipif(chromium() is None, reason=NO_CHROMIUM)
def test_chromium_shows_an_error_trace_per_excited_channel_and_no_panel_for_the_others(fast_validation, tmp_path):
    """In the page as headless Chromium lays it out 1400 px wide: every time-history figure has an
    overlay and an error trace per excited channel and none for an unexcited one, which has its
    one-line row instead; every figure's tick labels are >= 10 px as shown."""
    flags = CHROMIUM_FLAGS + [f"--user-data-dir={tmp_path / 'profile'}", "--window-size=1400,2000"]
    r = subprocess.run(
        [
            chromium(),
            *flags,
            "--virtual-time-budget=10000",
            "--dump-dom",
            fast_validation.report_path.resolve().as_uri(),
        ],
        capture_output=True,
        text=True,
        timeout=180,
    )
    assert r.returncode == 0, r.stderr[-2000:]
    dom = r.stdout
    for maneuver in fast_validation.summary["maneuvers"]:
        sec = _section(dom, maneuver)
        tag = re.search(r"<img [^>]*alt=\"[^\"]*every excited channel[^\"]*\"[^>]*>", sec)
        assert tag, maneuver
        axes = set(re.search(r'data-axes="([^"]*)"', tag.group(0)).group(1).split())
        for m, ch, _d in _channels(fast_validation, excited=True):
            if m == maneuver:
                assert {f"overlay:{ch}", f"error:{ch}"} <= axes, (maneuver, ch)
        for m, ch, _d in _channels(fast_validation, excited=False):
            if m == maneuver:
                assert f"overlay:{ch}" not in axes and f"error:{ch}" not in axes, (maneuver, ch)
                assert re.search(rf"<tr class=\"unexcited[^\"]*\" data-channel=\"{re.escape(ch)}\">", sec), ch
    imgs = re.findall(r"<img [^>]*>", dom)
    assert len(imgs) == EXPECTED_IMAGES
    for tag in imgs:
        scale = float(re.search(r'data-shown-scale="([\d.]+)"', tag).group(1))
        tick = float(re.search(r'data-min-tick-px="([\d.]+)"', tag).group(1))
        assert tick * scale >= 10.0, (tick, scale, tag[-200:])
