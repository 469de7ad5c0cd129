"""Post (shaker) excitation for the comfort bench.

A vehicle on a four-post rig does not roll: the posts under the chosen wheels
move vertically with a displacement z_post(t).  Models add ``displacement(t)``
[m] of a wheel to the road height under that wheel (the road is flat).

:class:`SweptSinePosts`: a logarithmic (exponential) sine sweep from ``f_start``
to ``f_end`` [Hz] over ``duration`` [s], constant displacement ``amplitude`` [m]
(optionally a constant *velocity* or *acceleration* amplitude), with a cosine
fade-in/out of ``fade`` [s].  Instantaneous frequency
``f(t) = f_start * (f_end/f_start) ** (t/duration)``.
"""

from __future__ import annotations

import math
from typing import Any, Sequence

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..errors import InvalidValueError

WHEELS = ("fl", "fr", "rl", "rr")


class SweptSinePosts:
    """Vertical post motion z(t) [m] under the wheels in ``wheels`` (others stay at 0)."""

    def __init__(
        self,
        amplitude: float = 0.01,
        f_start: float = 0.5,
        f_end: float = 15.0,
        duration: float = 60.0,
        wheels: Sequence[str] = ("fl", "fr"),
        phase_lr: float = 0.0,
        fade: float = 1.0,
        constant: str = "displacement",
    ) -> None:
        src = "comfort-bench posts"
        if not (amplitude > 0 and math.isfinite(amplitude)):
            raise InvalidValueError(src, "amplitude", amplitude, "must be > 0 (m, m/s or m/s^2 per 'constant')")
        if not (0 < f_start < f_end):
            raise InvalidValueError(src, "band", (f_start, f_end), "need 0 < f_start < f_end [Hz]")
        if not duration > 0:
            raise InvalidValueError(src, "duration", duration, "must be > 0 s")
        bad = [w for w in wheels if w not in WHEELS]
        if bad:
            raise InvalidValueError(src, "wheels", bad, f"wheels are {WHEELS}")
        if constant not in ("displacement", "velocity", "acceleration"):
            raise InvalidValueError(src, "constant", constant, "displacement, velocity or acceleration")
        self.amplitude, self.f_start, self.f_end, self.duration = amplitude, f_start, f_end, duration
        self.wheels, self.phase_lr, self.fade, self.constant = tuple(wheels), phase_lr, fade, constant
        self._k = math.log(f_end / f_start) / duration

    def frequency(self, t: ArrayLike) -> NDArray[np.float64]:
        """Instantaneous excitation frequency [Hz] at t [s]."""
        tc = np.clip(np.asarray(t, dtype=np.float64), 0.0, self.duration)
        return self.f_start * np.exp(self._k * tc)

    def _phase(self, t: ArrayLike) -> NDArray[np.float64]:
        tc = np.clip(np.asarray(t, dtype=np.float64), 0.0, self.duration)
        return 2 * np.pi * self.f_start * (np.exp(self._k * tc) - 1.0) / self._k

    def _envelope(self, t: ArrayLike) -> NDArray[np.float64]:
        t = np.asarray(t, dtype=np.float64)
        e = np.ones_like(t)
        if self.fade > 0:
            e = np.where(t < self.fade, 0.5 - 0.5 * np.cos(np.pi * np.clip(t, 0, None) / self.fade), e)
            te = self.duration - t
            e = np.where(te < self.fade, 0.5 - 0.5 * np.cos(np.pi * np.clip(te, 0, None) / self.fade), e)
        amp: float | NDArray[np.float64] = self.amplitude
        if self.constant != "displacement":
            w = 2 * np.pi * self.frequency(t)
            amp = amp / (w if self.constant == "velocity" else w * w)
        return np.where((t >= 0) & (t <= self.duration), e * amp, 0.0)

    def displacement(self, t: ArrayLike, wheel: str) -> NDArray[np.float64]:
        """Post displacement [m] (z up) under ``wheel`` ("fl", "fr", "rl", "rr") at t [s]."""
        if wheel not in self.wheels:
            return np.zeros_like(np.asarray(t, dtype=np.float64))
        ph = self._phase(t) + (self.phase_lr if wheel[1] == "r" else 0.0)
        return self._envelope(t) * np.sin(ph)

    def describe(self) -> dict[str, Any]:
        return {
            "type": "swept-sine posts",
            "amplitude": self.amplitude,
            "constant": self.constant,
            "band": [self.f_start, self.f_end],
            "duration": self.duration,
            "wheels": list(self.wheels),
            "phase_lr": self.phase_lr,
            "fade": self.fade,
        }
