"""ISO 2631-1 evaluation values of (weighted) acceleration time histories.

All inputs are sampled at ``fs`` [Hz]; accelerations in m/s^2.
* weighted r.m.s. a_w = sqrt(mean(a_w(t)^2))                         (ISO 2631-1 eq. 1)
* running r.m.s. a_w(t0) = sqrt(1/tau int_{t0-tau}^{t0} a_w^2 dt), tau = 1 s (eq. 2, linear)
* MTVV = max over t0 of the running r.m.s.                            (eq. 3)
* VDV = (int a_w^4 dt)^(1/4)  [m/s^1.75]                              (eq. 4)
* crest factor = max |a_w| / a_w(rms)
* axis combination a_v = sqrt((kx a_wx)^2 + (ky a_wy)^2 + (kz a_wz)^2) (eq. 10); seated
  comfort/health: kx = ky = 1.4, kz = 1 (health) -- comfort on the seat surface uses
  kx = ky = kz = 1 (ISO 2631-1 8.2.3); pass ``k=`` to choose.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from .._typing import FloatArray
from ..errors import InvalidValueError
from .weighting import weight

SEATED_HEALTH_K: tuple[float, float, float] = (1.4, 1.4, 1.0)


def _sig(a: ArrayLike, fs: float) -> FloatArray:
    a = np.asarray(a, dtype=float)
    if a.ndim != 1 or a.size < 2:
        raise InvalidValueError("<argument>", "signal", a.shape, "need a 1-D signal of >= 2 samples")
    if not (fs > 0):
        raise InvalidValueError("<argument>", "fs", fs, "sample rate must be > 0 Hz")
    return a


def rms(a: ArrayLike) -> float:
    a = np.asarray(a, dtype=float)
    return float(np.sqrt(np.mean(a * a)))


def weighted_rms(signal: ArrayLike, fs: float, name: str, method: str = "iir") -> float:
    """Frequency-weighted r.m.s. a_w [m/s^2] of ``signal`` [m/s^2] with weighting ``name``."""
    return rms(weight(_sig(signal, fs), fs, name, method=method))


def running_rms(aw: ArrayLike, fs: float, tau: float = 1.0) -> FloatArray:
    """Running r.m.s. [m/s^2] (linear integration over the last ``tau`` s) of a weighted signal."""
    aw = _sig(aw, fs)
    n = max(int(round(tau * fs)), 1)
    c = np.concatenate([[0.0], np.cumsum(aw * aw)])
    idx = np.arange(1, aw.size + 1)
    lo = np.maximum(idx - n, 0)
    r: FloatArray = np.sqrt((c[idx] - c[lo]) / n)
    return r


def mtvv(aw: ArrayLike, fs: float, tau: float = 1.0) -> float:
    """Maximum transient vibration value [m/s^2] (max running r.m.s., full windows only)."""
    r = running_rms(aw, fs, tau)
    n = max(int(round(tau * fs)), 1)
    return float(r[n - 1 :].max() if r.size >= n else r.max())


def vdv(aw: ArrayLike, fs: float) -> float:
    """Fourth-power vibration dose value [m/s^1.75] of a weighted signal."""
    aw = _sig(aw, fs)
    return float((np.sum(aw**4) / fs) ** 0.25)


def crest_factor(aw: ArrayLike) -> float:
    """Peak |a_w| over a_w r.m.s. [-]."""
    aw = np.asarray(aw, dtype=float)
    r = rms(aw)
    return float(np.max(np.abs(aw)) / r) if r > 0 else float("nan")


def combine_axes(ax: float, ay: float, az: float, k: tuple[float, float, float] = SEATED_HEALTH_K) -> float:
    """Vibration total value a_v = sqrt(sum (k_i a_wi)^2) of per-axis weighted values."""
    kx, ky, kz = k
    return float(np.sqrt((kx * ax) ** 2 + (ky * ay) ** 2 + (kz * az) ** 2))


def evaluate(
    ax: ArrayLike,
    ay: ArrayLike,
    az: ArrayLike,
    fs: float,
    k: tuple[float, float, float] = SEATED_HEALTH_K,
    method: str = "iir",
) -> dict[str, Any]:
    """Seat evaluation: Wd on x/y, Wk on z; per axis a_w, MTVV, VDV, crest factor, and a_v, VDV total."""
    out: dict[str, Any] = {}
    for axis, sig, w in (("x", ax, "Wd"), ("y", ay, "Wd"), ("z", az, "Wk")):
        a = weight(_sig(sig, fs), fs, w, method=method)
        out[axis] = {
            "weighting": w,
            "rms": rms(a),
            "mtvv": mtvv(a, fs),
            "vdv": vdv(a, fs),
            "crest_factor": crest_factor(a),
        }
    out["a_v"] = combine_axes(out["x"]["rms"], out["y"]["rms"], out["z"]["rms"], k)
    out["vdv_total"] = float(sum((ki * out[a]["vdv"]) ** 4 for ki, a in zip(k, "xyz")) ** 0.25)
    out["k"] = list(k)
    return out
