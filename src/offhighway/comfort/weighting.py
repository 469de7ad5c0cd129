"""ISO 2631-1:1997 frequency weightings as analog filters, and their digital form.

Each weighting is the product of (ISO 2631-1 Annex A; parameters as tabulated
in ISO 8041, see docs)::

    band limit high-pass  Hh(s) = s^2 / (s^2 + w1 s / Q1 + w1^2)
    band limit low-pass   Hl(s) = w2^2 / (s^2 + w2 s / Q2 + w2^2)
    a-v transition        Ht(s) = (1 + s / w3) / (1 + s / (Q4 w4) + s^2 / w4^2)
    upward step           Hs(s) = (1 + s / (Q5 w5) + s^2 / w5^2) / (1 + s / (Q6 w6) + s^2 / w6^2) * (w5 / w6)^2
                                = (s^2 + s w5 / Q5 + w5^2) / (s^2 + s w6 / Q6 + w6^2)
                          (gain (w5/w6)^2 at low, 1 at high frequency)
    W(s) = K Hh Hl Ht Hs,  wi = 2 pi fi,  Q1 = Q2 = 1/sqrt(2)

``f = inf`` removes a factor's term.  Input acceleration in m/s^2 (rad/s^2 for
We), output weighted acceleration in the same unit.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike

from .._typing import FloatArray
from ..errors import InvalidValueError

INF = math.inf
SQ2 = 1 / math.sqrt(2)

#: name -> (f1, f2, f3, f4, Q4, f5, Q5, f6, Q6, K); Hz; ISO 2631-1 Table A.2 / ISO 8041 Table
PARAMETERS: dict[str, tuple[float, float, float, float, float, float, float, float, float, float]] = {
    "Wk": (0.4, 100.0, 12.5, 12.5, 0.63, 2.37, 0.91, 3.35, 0.91, 1.0),
    "Wd": (0.4, 100.0, 2.0, 2.0, 0.63, INF, 1.0, INF, 1.0, 1.0),
    "Wc": (0.4, 100.0, 8.0, 8.0, 0.63, INF, 1.0, INF, 1.0, 1.0),
    "We": (0.4, 100.0, 1.0, 1.0, 0.63, INF, 1.0, INF, 1.0, 1.0),
    "Wf": (0.08, 0.63, INF, 0.25, 0.86, 0.0625, 0.80, 0.10, 0.80, 1.0),
    "Wj": (0.4, 100.0, INF, INF, 1.0, 3.75, 0.91, 5.32, 0.91, 1.0),
}
#: what each weighting is for (ISO 2631-1 Table 1/2)
USE = {
    "Wk": "z-axis seat, health/comfort/perception",
    "Wd": "x/y-axis seat, health/comfort/perception",
    "Wc": "seat-back x-axis",
    "We": "rotational (roll, pitch, yaw), comfort",
    "Wf": "motion sickness (z)",
    "Wj": "recumbent head x-axis",
}


def _check(name: object) -> str:
    key = str(name).strip()
    for k in PARAMETERS:
        if k.lower() == key.lower():
            return k
    raise InvalidValueError("<argument>", "weighting", name, f"known weightings: {', '.join(PARAMETERS)}")


def analog(name: str) -> tuple[FloatArray, FloatArray]:
    """(numerator, denominator) polynomial coefficients in s of W(s), highest power first."""
    f1, f2, f3, f4, q4, f5, q5, f6, q6, K = PARAMETERS[_check(name)]
    w1, w2 = 2 * math.pi * f1, 2 * math.pi * f2
    num = np.array([K])
    den = np.array([1.0])
    # high-pass
    num = np.polymul(num, [1.0, 0.0, 0.0])
    den = np.polymul(den, [1.0, w1 / SQ2, w1 * w1])
    # low-pass
    num = np.polymul(num, [w2 * w2])
    den = np.polymul(den, [1.0, w2 / SQ2, w2 * w2])
    # a-v transition
    if math.isfinite(f4):
        w4 = 2 * math.pi * f4
        n3 = [1.0 / (2 * math.pi * f3), 1.0] if math.isfinite(f3) else [1.0]
        num = np.polymul(num, n3)
        den = np.polymul(den, [1.0 / (w4 * w4), 1.0 / (q4 * w4), 1.0])
    # upward step: gain (f5/f6)^2 at low frequency, 1 at high frequency
    if math.isfinite(f5):
        w5, w6 = 2 * math.pi * f5, 2 * math.pi * f6
        num = np.polymul(num, np.array([1.0, w5 / q5, w5 * w5]))
        den = np.polymul(den, [1.0, w6 / q6, w6 * w6])
    return num, den


def frequency_weighting(name: str, f: ArrayLike) -> FloatArray:
    """|W(f)| [-] of ISO 2631-1 weighting ``name`` (Wk, Wd, Wc, We, Wf, Wj) at f [Hz]."""
    num, den = analog(name)
    s = 2j * np.pi * np.asarray(f, dtype=float)
    return np.abs(np.polyval(num, s) / np.polyval(den, s))


def _sections(name: str) -> list[tuple[list[float], list[float], float]]:
    """The weighting split into second-order analog sections (num, den, prewarp frequency [Hz])."""
    f1, f2, f3, f4, q4, f5, q5, f6, q6, K = PARAMETERS[_check(name)]
    w1, w2 = 2 * math.pi * f1, 2 * math.pi * f2
    secs = [([K, 0.0, 0.0], [1.0, w1 / SQ2, w1 * w1], f1), ([w2 * w2], [1.0, w2 / SQ2, w2 * w2], f2)]
    if math.isfinite(f4):
        w4 = 2 * math.pi * f4
        n3 = [1.0 / (2 * math.pi * f3), 1.0] if math.isfinite(f3) else [1.0]
        secs.append((n3, [1.0 / (w4 * w4), 1.0 / (q4 * w4), 1.0], f4))
    if math.isfinite(f5):
        w5, w6 = 2 * math.pi * f5, 2 * math.pi * f6
        secs.append((list(np.array([1.0, w5 / q5, w5 * w5])), [1.0, w6 / q6, w6 * w6], math.sqrt(f5 * f6)))
    return secs


def digital_sos(name: str, fs: float) -> np.ndarray:
    """Second-order sections of the digital weighting at sample rate ``fs`` [Hz].

    Each analog section is mapped by the bilinear transform prewarped at its own
    corner frequency (so each corner lands where the standard puts it); the
    low-pass band limit at f2 is kept only when f2 < 0.45 fs (above, it does not
    matter inside the signal's band).
    """
    if not (fs > 0 and math.isfinite(fs)):
        raise InvalidValueError("<argument>", "fs", fs, "sample rate must be > 0 Hz")
    sos = []
    for num, den, fp in _sections(name):
        if fp >= 0.45 * fs:
            continue
        # prewarped bilinear: s -> (wp / tan(wp / (2 fs))) (z - 1)/(z + 1)
        wp = 2 * math.pi * fp
        k = wp / math.tan(wp / (2 * fs))
        bz, az = _bilinear(np.atleast_1d(num), np.atleast_1d(den), k)
        sos.append(np.concatenate([bz, az]) / az[0])
    return np.array(sos)


def _bilinear(num: FloatArray, den: FloatArray, k: float) -> tuple[FloatArray, FloatArray]:
    """Bilinear map of a (<= 2nd order) analog section with s = k (1 - z^-1)/(1 + z^-1)."""
    n = max(len(num), len(den)) - 1
    n = 2 if n < 2 else n
    num = np.concatenate([np.zeros(n + 1 - len(num)), num])
    den = np.concatenate([np.zeros(n + 1 - len(den)), den])
    bz = np.zeros(n + 1)
    az = np.zeros(n + 1)
    # sum c_i s^(n-i) -> c_i k^(n-i) (1 - z^-1)^(n-i) (1 + z^-1)^i
    for i in range(n + 1):
        p = np.array([1.0])
        for _ in range(n - i):
            p = np.polymul(p, [1.0, -1.0])
        for _ in range(i):
            p = np.polymul(p, [1.0, 1.0])
        bz += num[i] * k ** (n - i) * p
        az += den[i] * k ** (n - i) * p
    return bz, az


def weight(signal_: ArrayLike, fs: float, name: str, method: str = "iir") -> FloatArray:
    """The frequency-weighted time history of ``signal_`` sampled at ``fs`` [Hz].

    ``method="iir"``: the prewarped bilinear filter (causal, as an instrument);
    ``method="fft"``: multiply the spectrum by the exact analog W(f) (zero phase
    magnitude-exact, non-causal; right for RMS of stored records).
    """
    x = np.asarray(signal_, dtype=float)
    if x.ndim != 1 or x.size < 2:
        raise InvalidValueError("<argument>", "signal", x.shape, "need a 1-D signal of >= 2 samples")
    if not np.all(np.isfinite(x)):
        raise InvalidValueError("<argument>", "signal", "non-finite", "signal contains NaN or inf")
    if method == "fft":
        X = np.fft.rfft(x)
        f = np.fft.rfftfreq(x.size, 1.0 / fs)
        num, den = analog(name)
        H = np.polyval(num, 2j * np.pi * f) / np.polyval(den, 2j * np.pi * f)
        return np.fft.irfft(X * H, n=x.size)
    if method != "iir":
        raise InvalidValueError("<argument>", "method", method, "'iir' or 'fft'")
    from scipy import signal  # here, not at import: SciPy's signal package takes ~1 s to load

    weighted: FloatArray = signal.sosfilt(digital_sos(name, fs), x)
    return weighted
