"""A self-contained HTML report opened in Debian's headless Chromium: its load script ran, every
embedded image decoded, and a screenshot is a page of text and figures, not a blank one."""

from __future__ import annotations

import re
import shutil
import subprocess

import numpy as np

CHROMIUM_FLAGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
]
#: the skip reason where the browser is absent
NO_CHROMIUM = "Debian's chromium is not installed (apt-get install -y chromium); the headless render check needs it"


def chromium() -> str | None:
    """Path of the Chromium executable, or None."""
    for name in ("chromium", "chromium-browser"):
        path = shutil.which(name)
        if path:
            return path
    return None


def check_renders(path, tmp_path, n_images: int, min_non_white: float) -> None:
    """Assert that the page at ``path`` renders: ``data-images-total`` and ``-decoded`` on its body
    both equal ``n_images`` (and so many ``<img>`` in the DOM), and a 1280x2000 screenshot has at
    least ``min_non_white`` of its pixels not white and a grey-level spread above 0.05."""
    exe = chromium()
    url = path.resolve().as_uri()
    flags = CHROMIUM_FLAGS + [f"--user-data-dir={tmp_path / 'profile'}"]
    dom = subprocess.run(
        [exe, *flags, "--virtual-time-budget=10000", "--dump-dom", url], capture_output=True, text=True, timeout=120
    )
    assert dom.returncode == 0, dom.stderr[-2000:]
    body = re.search(r"<body[^>]*>", dom.stdout)
    assert body, dom.stdout[:500]
    total = re.search(r'data-images-total="(\d+)"', body.group(0))
    decoded = re.search(r'data-images-decoded="(\d+)"', body.group(0))
    assert total and decoded, f"the page's load script did not run: {body.group(0)}"
    assert int(total.group(1)) == n_images and int(decoded.group(1)) == n_images
    assert len(re.findall(r"<img\b", dom.stdout)) == n_images

    shot = tmp_path / "shot.png"
    r = subprocess.run(
        [exe, *flags, "--window-size=1280,2000", f"--screenshot={shot}", url],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert r.returncode == 0 and shot.is_file(), r.stderr[-2000:]
    import matplotlib.image as mpimg

    img = mpimg.imread(str(shot))[..., :3]
    assert img.shape[0] >= 1000 and img.shape[1] >= 1000
    non_white = np.mean(np.any(img < 0.9, axis=-1))
    assert non_white > min_non_white  # text, tables and figures, not a blank page
    assert float(np.std(img)) > 0.05
