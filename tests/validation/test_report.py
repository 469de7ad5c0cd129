"""The HTML report: one self-contained file with embedded images, rendered by headless Chromium."""
from __future__ import annotations

import base64
import io
import re

import numpy as np
import pytest

from ..helpers.browser import NO_CHROMIUM, check_renders, chromium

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
    for text in ("CPU time", "speedup", "K&amp;C", "Stability of the real-time model", "Frequency responses",
                 "ISO 2631-1 at the seat point", "NRMSE", "susp_fl.travel", "tire_rr.fz"):
        assert text in html
    # every failing channel has a row marked FAIL
    for m in fast_validation.summary["maneuvers"].values():
        for ch in m["failed_channels"]:
            assert re.search(rf"<tr class='fail'><td class=l>{re.escape(ch)}</td>", html)


@pytest.mark.skipif(chromium() is None, reason=NO_CHROMIUM)
def test_renders_in_headless_chromium(fast_validation, tmp_path):
    check_renders(fast_validation.report_path, tmp_path, EXPECTED_IMAGES, min_non_white=0.05)
