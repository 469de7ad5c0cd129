"""ISO 8608 random road profiles (classes A-H), seeded, with left/right coherence.

ISO 8608 displacement PSD (one-sided, spatial frequency n in cycles/m)::

    Gd(n) = Gd(n0) * (n / n0) ** (-w),      n0 = 0.1 cycles/m,  w = 2

The class of a road is set by Gd(n0); class k (A = 0 ... H = 7) has the
geometric mean ``16e-6 * 4**k`` m^3 and the limits half and twice that
(A: < 32e-6, B: 32-128e-6, ... H: > 131072e-6 m^3).

Generation (frequency domain): the spectrum is sampled on the FFT grid of the
profile (``dn = 1/L``) between ``n_min`` and ``n_max``; each line gets the
amplitude ``sqrt(2 Gd(n) dn)`` and a random phase (``numpy.random.default_rng(seed)``),
so the expected PSD is exactly Gd(n) in the band and zero outside it.

Left/right tracks: a second, independent profile z2 with the same PSD is mixed
line by line, ``Z_r = gamma(n) Z_l + sqrt(1 - gamma(n)^2) Z_2``, which keeps the
PSD of each track and gives them the (real) coherence ``gamma(n)^2``.  The
default coherence is the exponential model ``gamma(n) = exp(-kappa * n * B)``
with the track ``B`` [m] and ``kappa = 2*pi`` (fully coherent at long
wavelengths, uncorrelated for wavelengths shorter than about the track width,
the behaviour of measured roads and of the isotropic-surface model); pass
``coherence=`` a callable ``gamma(n)`` (or a number) to use another model.
"""

from __future__ import annotations

import math
from typing import Any, Callable

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..checks import finite_number
from ..errors import InvalidValueError
from .tracks import TrackRoad

N0 = 0.1  #: reference spatial frequency [cycles/m]
WAVINESS = 2.0  #: ISO 8608 exponent w

#: class letter -> geometric mean Gd(n0) [m^3]
CLASS_GD = {c: 16e-6 * 4**k for k, c in enumerate("ABCDEFGH")}

#: most stations of one generated profile (``length / dx`` plus the lead-in): 5 million, 250 km at
#: the default 5 cm.  Each track is then 40 MB and the FFTs need a few times that; beyond it a
#: typo in ``length`` or ``dx`` would ask for gigabytes.
MAX_PROFILE_POINTS = 5_000_000
#: largest seed :func:`iso8608` accepts (seeds are integers 0 ... 2**63 - 1)
MAX_SEED = 2**63 - 1


def class_limits(road_class: str) -> tuple[float, float, float]:
    """(lower, mean, upper) Gd(n0) [m^3] of an ISO 8608 class (A lower = 0, H upper = inf)."""
    c = check_class(road_class, "iso8608()")
    g = CLASS_GD[c]
    lo = 0.0 if c == "A" else g / 2
    hi = math.inf if c == "H" else 2 * g
    return lo, g, hi


def psd(n: ArrayLike, gd_n0: float, w: float = WAVINESS) -> NDArray[np.float64]:
    """Gd(n) [m^3] of the ISO 8608 straight-line model at spatial frequency n [cycles/m]."""
    return gd_n0 * (np.asarray(n, dtype=np.float64) / N0) ** (-w)


def classify(gd_n0: float) -> str:
    """ISO 8608 class letter of a fitted Gd(n0) [m^3]."""
    for c in "ABCDEFG":
        if gd_n0 < 2 * CLASS_GD[c]:
            return c
    return "H"


def check_class(road_class: object, src: str) -> str:
    """The ISO 8608 class letter ``road_class`` (A-H, any case) upper-cased, else
    :class:`InvalidValueError` naming ``src``."""
    c = str(road_class).strip().upper()
    if c not in CLASS_GD:
        raise InvalidValueError(src, "road_class", road_class, "must be one of A, B, C, D, E, F, G, H")
    return c


def random_profile(
    length: float,
    dx: float,
    gd_n0: float,
    seed: int | None = None,
    n_min: float = 0.01,
    n_max: float | None = None,
    w: float = WAVINESS,
    rng: np.random.Generator | None = None,
) -> tuple[NDArray[np.floating[Any]], NDArray[np.float64]]:
    """One random profile (x [m], z [m]) with PSD ``gd_n0 (n/n0)^-w`` on [n_min, n_max]."""
    rng = np.random.default_rng(seed) if rng is None else rng
    N = int(round(length / dx))
    x = np.arange(N + 1) * dx
    spec, _n = _spectrum(N, dx, gd_n0, n_min, n_max, w, rng)
    z = np.fft.irfft(spec, n=N) * N
    return x, np.append(z, z[0])


def _spectrum(
    N: int, dx: float, gd_n0: float, n_min: float, n_max: float | None, w: float, rng: np.random.Generator
) -> tuple[NDArray[np.complex128], NDArray[np.floating[Any]]]:
    n = np.fft.rfftfreq(N, dx)
    dn = 1.0 / (N * dx)
    nyq = 0.5 / dx
    n_hi = nyq if n_max is None else min(n_max, nyq)
    band = (n >= n_min) & (n <= n_hi) & (n > 0)
    amp = np.zeros_like(n)
    amp[band] = np.sqrt(2.0 * gd_n0 * (n[band] / N0) ** (-w) * dn)
    if N % 2 == 0:
        amp[-1] = 0.0  # keep the Nyquist line out (its phase cannot be random)
    phase = rng.uniform(0.0, 2.0 * np.pi, n.size)
    # a cosine of amplitude a is the complex line a/2 at +n and -n
    return 0.5 * amp * np.exp(1j * phase), n


def iso8608(
    road_class: str = "C",
    length: float = 200.0,
    dx: float = 0.05,
    seed: int | None = 0,
    track: float | None = None,
    vehicle: Any = None,
    coherence: float | Callable[[NDArray[np.floating[Any]]], ArrayLike] | None = None,
    n_min: float = 0.01,
    n_max: float | None = 10.0,
    gd_n0: float | None = None,
    lead_in: float = 0.0,
    extension: str = "error",
    mu: float = 1.0,
) -> TrackRoad:
    """An ISO 8608 random road of ``road_class`` (A-H) as a :class:`TrackRoad`.

    Parameters
    ----------
    road_class: ISO 8608 class; the profile uses the class's geometric-mean Gd(n0)
        unless ``gd_n0`` [m^3] is given.
    length, dx: profile length and sampling step [m]; stations 0 ... length; length/dx >= 16 and
        (length + lead_in)/dx <= :data:`MAX_PROFILE_POINTS`.
    seed: seed of ``numpy.random.default_rng`` (None or an integer 0 ... :data:`MAX_SEED`): the
        same seed gives the same road.
    track: distance between the left and right profiles [m]; default the vehicle's
        front track, else 1.9 m.
    coherence: ``None`` (exponential model, see module doc), a number gamma in [0, 1]
        for all n, or a callable gamma(n).
    n_min, n_max: band of spatial frequencies [cycles/m] that carry roughness
        (ISO 8608 note: off-road from 0.05, on-road from 0.01; tyre enveloping ~10).
    lead_in: a level run-up [m] before the rough part, blended in over 2 m (0: none).
    """
    src = "iso8608()"
    c = check_class(road_class, src)
    g = CLASS_GD[c] if gd_n0 is None else _real(src, "gd_n0", gd_n0, 0.0, math.inf, "m^3")
    length = _real(src, "length", length, 0.0, math.inf, "m", low_open=True)
    dx = _real(src, "dx", dx, 0.0, math.inf, "m", low_open=True)
    lead_in = _real(src, "lead_in", lead_in, 0.0, math.inf, "m")
    n_min = _real(src, "n_min", n_min, 0.0, math.inf, "cycles/m", low_open=True)
    if n_max is not None:
        n_max = _real(src, "n_max", n_max, n_min, math.inf, "cycles/m", low_open=True)
    if not length / dx >= 16:
        raise InvalidValueError(src, "length/dx", (length, dx), "need length/dx >= 16")
    points = (length + lead_in) / dx
    if not points <= MAX_PROFILE_POINTS:
        raise InvalidValueError(
            src,
            "(length + lead_in)/dx",
            points,
            f"at most {MAX_PROFILE_POINTS:,} stations per profile (MAX_PROFILE_POINTS); "
            f"use a larger dx or a shorter road",
        )
    if track is None:
        track = float(vehicle.geometry["track_f"]) if vehicle is not None else 1.9
    track = _real(src, "track", track, 0.0, math.inf, "m")
    if seed is not None and not (
        isinstance(seed, (int, np.integer)) and not isinstance(seed, bool) and 0 <= seed <= MAX_SEED
    ):
        raise InvalidValueError(src, "seed", seed, f"must be None or an integer from 0 to {MAX_SEED}")
    N = int(round(length / dx))
    rng = np.random.default_rng(seed)
    spec_l, n = _spectrum(N, dx, g, n_min, n_max, WAVINESS, rng)
    spec_2, _ = _spectrum(N, dx, g, n_min, n_max, WAVINESS, rng)
    if coherence is None:
        gamma = np.exp(-2.0 * np.pi * n * track)
        coh_name = f"exp(-2 pi n B), B = {track} m"
    elif callable(coherence):
        gamma = np.clip(np.asarray(coherence(n), dtype=float) * np.ones_like(n), 0.0, 1.0)
        coh_name = getattr(coherence, "__name__", "callable")
    else:
        gv = float(coherence)
        if not 0 <= gv <= 1:
            raise InvalidValueError(src, "coherence", coherence, "a constant gamma must be in [0, 1]")
        gamma = np.full_like(n, gv)
        coh_name = f"constant {gv}"
    spec_r = gamma * spec_l + np.sqrt(1.0 - gamma**2) * spec_2
    zl = np.fft.irfft(spec_l, n=N) * N
    zr = np.fft.irfft(spec_r, n=N) * N
    x = np.arange(N + 1) * dx
    zl, zr = np.append(zl, zl[0]), np.append(zr, zr[0])
    if lead_in > 0:
        ramp = np.clip(x / 2.0, 0.0, 1.0)
        zl, zr = zl * ramp, zr * ramp
        x = np.concatenate([np.arange(-int(round(lead_in / dx)), 0) * dx, x])
        pad = np.zeros(x.size - zl.size)
        zl, zr = np.concatenate([pad, zl]), np.concatenate([pad, zr])
    meta = {
        "standard": "ISO 8608",
        "class": c,
        "Gd_n0": g,
        "n0": N0,
        "w": WAVINESS,
        "seed": seed,
        "n_band": [n_min, n_max],
        "coherence": coh_name,
        "track": track,
    }
    return TrackRoad(x, zl, zr, track=track, mu=mu, extension=extension, name=f"iso8608-{c}-seed{seed}", metadata=meta)


def _real(src: str, field: str, value: object, low: float, high: float, unit: str, low_open: bool = False) -> float:
    """``value`` as a finite float in [low, high] (``(low, high]`` with ``low_open``), else
    :class:`InvalidValueError` (:func:`offhighway.checks.finite_number`)."""
    return finite_number(src, field, value, low, high, unit=unit, low_open=low_open)


def estimate_psd(
    z: ArrayLike, dx: float, nperseg: int | None = None
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Welch estimate (n [cycles/m], Gd [m^3]) of a profile sampled every ``dx`` m."""
    from scipy.signal import welch

    za = np.asarray(z, dtype=float)
    if nperseg is None:
        nperseg = min(za.size, 2 ** int(np.log2(max(za.size // 8, 16))))
    freq, density = welch(za - za.mean(), fs=1.0 / dx, nperseg=nperseg, detrend="linear")
    return freq, density


def fit_gd_n0(n: ArrayLike, gd: ArrayLike, band: tuple[float, float] = (0.05, 2.0), w: float = WAVINESS) -> float:
    """Least-squares (in log) Gd(n0) [m^3] of a PSD with a fixed waviness w over ``band``."""
    na = np.asarray(n, float)
    ga = np.asarray(gd, float)
    sel = (na >= band[0]) & (na <= band[1]) & (ga > 0)
    return float(np.exp(np.mean(np.log(ga[sel] * (na[sel] / N0) ** w))))
