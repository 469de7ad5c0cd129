"""The front suspension's bump and rebound stops: one force element, in wheel travel, for both
models.

The stops act on the wheel-centre travel ``s`` [m] (chassis z, bump +, from the design position)
between the wheel carrier and the chassis: beyond the bump stop at ``s_b = travel_max +
bump_clearance`` (below the rebound stop at ``s_r = travel_min - rebound_clearance``) an elastic
buffer of ``stiffness`` [N/m] pushes back, with a damping ``damping`` [N s/m] that fades in over
the first ``damping_ramp`` [m] of penetration (no force jump at contact) and never pulls:

    bump:    F = -max(0, k d + c ds/dt min(1, d / d_r)),    d = s - s_b > 0
    rebound: F = +max(0, k d - c ds/dt min(1, d / d_r)),    d = s_r - s > 0

``F`` [N] is the force on the wheel along +s (bump +), its reaction on the chassis.  The
real-time model adds it to the travel equation's generalized force; the multibody model applies
it along a line through the wheel centre parallel to the chassis z axis.  A linear buffer of the
default 1 MN/m puts the unsprung mass's stop mode at about 8 Hz, which the 10 ms real-time step
resolves.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .._numba import NO_REFCOUNT, njit
from ..errors import InvalidValueError, NoEquilibriumError

#: the vehicle file's [front_suspension.end_stops] keys: (unit, meaning, default)
PARAMETER_DOCS = {
    "bump_clearance": ("m", "wheel travel beyond travel_max at which the bump stop starts to act", 0.0),
    "rebound_clearance": ("m", "wheel travel beyond travel_min (downwards) at which the rebound stop acts", 0.0),
    "stiffness": ("N/m", "stop stiffness at the wheel centre, in wheel travel", 1.0e6),
    "damping": ("N*s/m", "stop damping at the wheel centre, in wheel travel (only while in contact)", 5.0e3),
    "damping_ramp": ("m", "penetration over which the stop's damping fades in", 0.005),
}

#: packed slots
I_S_BUMP, I_S_REB, I_K, I_C, I_RAMP = range(5)
N_PARAMS = 5


@dataclass(frozen=True)
class EndStops:
    """Bump and rebound stops (SI): ``bump_travel`` > 0 and ``rebound_travel`` < 0 where they
    engage [m of wheel travel], ``stiffness`` [N/m], ``damping`` [N s/m], ``damping_ramp`` [m]."""

    bump_travel: float
    rebound_travel: float
    stiffness: float = 1.0e6
    damping: float = 5.0e3
    damping_ramp: float = 0.005
    source: str = "<end stops>"

    def __post_init__(self) -> None:
        for name in ("bump_travel", "rebound_travel", "stiffness", "damping", "damping_ramp"):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
                raise InvalidValueError(self.source, f"front_suspension.end_stops.{name}", v, "a finite number (SI)")
        if not self.rebound_travel < 0.0 < self.bump_travel:
            raise InvalidValueError(
                self.source,
                "front_suspension.end_stops",
                (self.rebound_travel, self.bump_travel),
                "the stops must lie below (rebound) and above (bump) the design position",
            )
        if not (self.stiffness > 0 and self.damping >= 0 and self.damping_ramp > 0):
            raise InvalidValueError(
                self.source,
                "front_suspension.end_stops.stiffness",
                (self.stiffness, self.damping, self.damping_ramp),
                "stiffness > 0, damping >= 0, damping_ramp > 0",
            )

    def packed(self) -> NDArray[np.float64]:
        return np.array([self.bump_travel, self.rebound_travel, self.stiffness, self.damping, self.damping_ramp])

    def force(self, s: float, sdot: float = 0.0) -> float:
        """:func:`end_stop_force` for scalars (N on the wheel along +s)."""
        return float(end_stop_force(self.packed(), float(s), float(sdot)))

    def check_at_rest(self, model: str, tag: str, s: float, tire_load: float) -> None:
        """A wheel ``tag`` at rest at travel ``s`` [m] beyond a stop means the vehicle has no
        equilibrium within its travel: :class:`~offhighway.errors.NoEquilibriumError` naming the
        travel, the stop and the load it carries (``model`` names who found it)."""
        if self.rebound_travel <= s <= self.bump_travel:
            return
        which, at = ("bump", self.bump_travel) if s > self.bump_travel else ("rebound", self.rebound_travel)
        raise NoEquilibriumError(
            f"{model}: no static equilibrium within the front travel: at rest the {tag} wheel would sit at "
            f"{s:+.4f} m, beyond its {which} stop at {at:+.3f} m, the stop carrying {abs(self.force(s)):.0f} N "
            f"of the corner's {tire_load:.0f} N tyre load; the spring (or strut) cannot hold the vehicle's "
            "static load within its travel (check the spring rate, its preload force_at_design and the masses)"
        )


@njit(cache=True)
def end_stop_force(sp: NDArray[np.float64], s: float, sdot: float) -> float:
    """Force [N] of the stops on the wheel along its travel (bump +) at travel ``s`` [m] and rate
    ``sdot`` [m/s] (see the module docstring)."""
    return end_stop_force_at(sp, 0, s, sdot)


@njit(cache=True, **NO_REFCOUNT)
def end_stop_force_at(a: NDArray[np.float64], o: int, s: float, sdot: float) -> float:
    """:func:`end_stop_force` with the stops' packed values at ``a[o:o + 5]``, read in place (no
    array view, so no reference counting in a compiled caller: the real-time model's form)."""
    d = s - a[o + I_S_BUMP]
    if d > 0.0:
        f = a[o + I_K] * d + a[o + I_C] * sdot * min(1.0, d / a[o + I_RAMP])
        return -f if f > 0.0 else 0.0
    d = a[o + I_S_REB] - s
    if d > 0.0:
        f = a[o + I_K] * d - a[o + I_C] * sdot * min(1.0, d / a[o + I_RAMP])
        return f if f > 0.0 else 0.0
    return 0.0


def end_stops_from(raw: dict[str, Any], travel_min: float, travel_max: float, source: str = "<end stops>") -> EndStops:
    """The stops of a vehicle file's ``[front_suspension.end_stops]`` values (already read by
    the schema, defaults filled) at the travel limits."""
    return EndStops(
        float(travel_max) + float(raw["bump_clearance"]),
        float(travel_min) - float(raw["rebound_clearance"]),
        float(raw["stiffness"]),
        float(raw["damping"]),
        float(raw["damping_ramp"]),
        source,
    )
