"""Value checks every reader shares: a number that must be finite and within bounds.

Each reader names its own source (a file path, ``"<argument>"``) and field; the rule and the
wording of what would be valid live here once.
"""

from __future__ import annotations

import math
from typing import Any

from .errors import InvalidValueError


def describe_bounds(
    low: float | None = None, high: float | None = None, unit: str = "", low_open: bool = False, high_open: bool = False
) -> str:
    """``"must be a finite number >= 0 and <= 5 m"`` -- what :func:`finite_number` accepts."""
    u = f" {unit}" if unit else ""
    parts = []
    if low is not None and not math.isinf(low):
        parts.append(f"{'>' if low_open else '>='} {low:g}{u}")
    if high is not None and not math.isinf(high):
        parts.append(f"{'<' if high_open else '<='} {high:g}{u}")
    return "must be a finite number" + (" " + " and ".join(parts) if parts else (f" [{unit}]" if unit else ""))


def finite_number(
    source: Any,
    field: str,
    value: Any,
    low: float | None = None,
    high: float | None = None,
    *,
    unit: str = "",
    low_open: bool = False,
    high_open: bool = False,
) -> float:
    """``value`` as a float that is finite and within ``[low, high]`` (``low_open`` /
    ``high_open`` exclude a bound; None: no bound), else :class:`InvalidValueError` naming
    ``source``, ``field`` and the value.  Booleans are not numbers here."""
    reason = describe_bounds(low, high, unit, low_open, high_open)
    if isinstance(value, bool):
        raise InvalidValueError(source, field, value, reason)
    try:
        v = float(value)
    except (TypeError, ValueError, OverflowError):
        raise InvalidValueError(source, field, value, reason) from None
    if (
        not math.isfinite(v)
        or (low is not None and (v < low or (low_open and v == low)))
        or (high is not None and (v > high or (high_open and v == high)))
    ):
        raise InvalidValueError(source, field, value, reason)
    return v
