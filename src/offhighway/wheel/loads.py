"""Wheel-load indicators both vehicle models report: a tyre off the ground, an axle's load transfer.

* ``tire_XX.airborne`` [-]: 1 while the tyre carries no vertical load (``Fz <= 0``: the tyre
  transmits nothing, :func:`offhighway.wheel.tire_on_road.tire_on_grid`), else 0.  Its time
  integral is the time the wheel is off the road.
* ``axle_X.ltr`` [-]: the load transfer ratio of one axle, ``(Fz_left - Fz_right) / (Fz_left +
  Fz_right)`` with the tyres' vertical forces: 0 with equal loads, +1 when the right wheel has
  lifted (all the axle's load on the left wheel), -1 when the left one has.  A left turn (ISO 8855
  y to the left) loads the right, outer, wheels: the LTR goes negative.  An axle with no load at
  all (both wheels off the road) reads 0.

The real-time model evaluates these in its compiled output row, the multibody model from its
logged tyre forces: the same functions.  :func:`peak_lateral_force` is the grip both models'
static solves measure a tyre's horizontal force against, to tell sliding from tipping.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .._numba import njit

#: a wheel carrying less than this share of the mean wheel load counts as lifted in a static state
#: (both models' static solves and the tilt table: a static solve resolves zero load only so far)
LIFT_FRACTION = 0.005


@njit(cache=True)
def airborne(fz: float) -> float:
    """1.0 when the vertical tyre force ``fz`` [N] is zero or less (no contact), else 0.0."""
    return 1.0 if fz <= 0.0 else 0.0


@njit(cache=True)
def load_transfer_ratio(fz_left: float, fz_right: float) -> float:
    """``(Fz_left - Fz_right) / (Fz_left + Fz_right)`` [-] of one axle's vertical tyre forces [N],
    each taken as at least 0; 0 when the axle carries nothing."""
    left = fz_left if fz_left > 0.0 else 0.0
    right = fz_right if fz_right > 0.0 else 0.0
    total = left + right
    if total <= 0.0:
        return 0.0
    return (left - right) / total


#: slip angles [rad] over which :func:`peak_lateral_force` looks for the peak
PEAK_SLIP_ANGLES = np.linspace(0.0, 0.6, 61)


def peak_lateral_force(tire: Any, fz: float) -> float:
    """The largest |Fy| [N] of ``tire`` at load ``fz`` [N] over slip angles 0 ... 0.6 rad (pure
    lateral slip, no camber, road friction 1): its grip at that load."""
    a = PEAK_SLIP_ANGLES
    f = tire.steady_state(np.full_like(a, fz), np.zeros_like(a), a, np.zeros_like(a), vx=1.0, mode="combined")
    return float(np.max(np.abs(f[1])))
