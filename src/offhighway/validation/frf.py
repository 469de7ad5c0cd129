"""Frequency responses of the comfort bench: post displacement -> vertical acceleration.

H1 estimator ``H(f) = S_uy(f) / S_uu(f)`` (cross spectral density of input and output over the
input's auto spectral density, Welch averaging, Hann window, 50 % overlap) with the ordinary
coherence ``|S_uy|^2 / (S_uu S_yy)``.  Input: ``maneuver.posts.displacement(t, "fl")`` [m];
outputs ``chassis.az`` and ``seat.az`` [m/s^2]: |H| in (m/s^2)/m.
"""

from __future__ import annotations

import numpy as np
from scipy import signal

from ..errors import InvalidValueError
from .compare import resample


def h1(u, y, fs: float, nperseg: int | None = None):
    """(f [Hz], H1 complex, coherence) of output ``y`` over input ``u`` sampled at ``fs``."""
    u, y = np.asarray(u, dtype=float), np.asarray(y, dtype=float)
    if u.shape != y.shape or u.size < 16:
        raise InvalidValueError("<argument>", "signals", (u.shape, y.shape), "need two equal-length signals")
    if nperseg is None:
        # ~0.1 Hz resolution, at least 8 averages
        nperseg = int(min(max(256, fs * 10), u.size // 4))
    nperseg = int(max(16, min(nperseg, u.size)))
    f, suu = signal.welch(u, fs=fs, nperseg=nperseg)
    _, syy = signal.welch(y, fs=fs, nperseg=nperseg)
    _, suy = signal.csd(u, y, fs=fs, nperseg=nperseg)
    with np.errstate(divide="ignore", invalid="ignore"):
        H = suy / suu
        coh = np.abs(suy) ** 2 / (suu * syy)
    return f, H, coh


def bench_responses(t, result, maneuver, outputs=("chassis.az", "seat.az"), band=None):
    """{output: {"f", "H", "coherence"}} of one result of the comfort bench within ``band`` (default
    the sweep's band).  The input is the front-left post's displacement."""
    posts = maneuver.posts
    if posts is None:
        raise InvalidValueError(f"maneuver {maneuver.name!r}", "posts", None, "not a post-rig maneuver")
    t = np.asarray(t, dtype=float)
    fs = 1.0 / float(np.median(np.diff(t)))
    wheel = posts.wheels[0]
    u = np.asarray(posts.displacement(t, wheel), dtype=float) * np.ones_like(t)
    lo, hi = band if band is not None else (posts.f_start, posts.f_end)
    out = {}
    for name in outputs:
        if name not in result:
            continue
        y = resample(result.t, result[name], t)
        f, H, coh = h1(u, y, fs)
        sel = (f >= lo) & (f <= hi)
        out[name] = {"f": f[sel], "H": H[sel], "coherence": coh[sel]}
    return out


def frf_summary(rt: dict, mb: dict) -> dict:
    """Per output: resonance peaks (frequency, |H|) of both models and the band-averaged
    difference of |H| in dB (coherence >= 0.9 only)."""
    out = {}
    for name in rt:
        if name not in mb:
            continue
        a, b = rt[name], mb[name]
        ma, mb_ = np.abs(a["H"]), np.abs(b["H"])
        ok = (a["coherence"] >= 0.9) & (b["coherence"] >= 0.9) & (ma > 0) & (mb_ > 0)
        d = {
            "rt_peak_hz": float(a["f"][np.argmax(ma)]) if ma.size else None,
            "mb_peak_hz": float(b["f"][np.argmax(mb_)]) if mb_.size else None,
            "rt_peak_gain": float(ma.max()) if ma.size else None,
            "mb_peak_gain": float(mb_.max()) if mb_.size else None,
            "unit": "(m/s^2)/m",
        }
        if ok.any():
            db = 20 * np.log10(ma[ok] / mb_[ok])
            d["mean_abs_diff_db"] = float(np.mean(np.abs(db)))
            d["max_abs_diff_db"] = float(np.max(np.abs(db)))
        else:
            d["mean_abs_diff_db"] = d["max_abs_diff_db"] = None
        out[name] = d
    return out
