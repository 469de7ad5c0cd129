"""External loads on the chassis while a maneuver runs: a ballast or an implement set on the
tractor and taken off again, as the levelling of a hydro-pneumatic suspension must answer.

:class:`LoadStep` is the weight of a mass [kg] applied at a point of the chassis (chassis frame,
design position [m]) as a vertical force (inertial z, down), ramped on smoothly over ``ramp``
seconds from ``t_on`` and off again from ``t_off``.  Only the weight is applied: the mass's
inertia is not added to the chassis (standing, the levelling's response is set by the static
load; the added inertia would lower the body's frequency by about 5 % for a 600 kg front weight).
Both models apply the force to their chassis at the same material point.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from .._typing import FloatArray
from ..errors import InvalidValueError


@dataclass(frozen=True)
class LoadStep:
    """The weight of ``mass`` [kg] at ``point`` (chassis frame [m]) from ``t_on`` to ``t_off`` [s],
    each change a smooth (C1) ramp over ``ramp`` [s]; ``g`` [m/s^2]."""

    mass: float
    point: tuple[float, float, float]
    t_on: float
    t_off: float
    ramp: float = 1.0
    g: float = 9.81

    def __post_init__(self) -> None:
        for name in ("mass", "t_on", "t_off", "ramp", "g"):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v) or v < 0:
                raise InvalidValueError("load step", name, v, "must be a finite number >= 0 (SI)")
        if len(self.point) != 3 or not all(math.isfinite(float(c)) for c in self.point):
            raise InvalidValueError("load step", "point", self.point, "three finite coordinates [m]")
        if self.t_off < self.t_on + self.ramp:
            raise InvalidValueError(
                "load step", "t_off", self.t_off, f"must be at least t_on + ramp = {self.t_on + self.ramp} s"
            )

    def fraction(self, t: ArrayLike) -> FloatArray:
        """How much of the weight acts at ``t`` [s] (0..1)."""
        t = np.asarray(t, dtype=float)

        def smooth(u: FloatArray) -> FloatArray:
            u = np.clip(u, 0.0, 1.0)
            s: FloatArray = u * u * (3.0 - 2.0 * u)
            return s

        if self.ramp > 0:
            on = smooth((t - self.t_on) / self.ramp) - smooth((t - self.t_off) / self.ramp)
        else:
            on = ((t >= self.t_on) & (t < self.t_off)).astype(float)
        return on

    def force(self, t: ArrayLike) -> float | FloatArray:
        """Vertical force [N] at ``t`` [s], inertial z, up + (a weight: negative)."""
        f = -self.mass * self.g * self.fraction(t)
        return float(f) if np.ndim(f) == 0 else f

    def describe(self) -> dict[str, Any]:
        return {
            "mass_kg": self.mass,
            "point_m": [float(c) for c in self.point],
            "t_on_s": self.t_on,
            "t_off_s": self.t_off,
            "ramp_s": self.ramp,
        }
