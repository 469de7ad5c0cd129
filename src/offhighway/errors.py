"""Typed exceptions raised at the package's boundaries.

Every error that a user can cause (a file, a CLI argument, a geometry, a step
size) is an :class:`OffhighwayError`.  Input errors carry the *source* (a file
path or ``"<argument>"``), the *field* (a dotted key, a line number) and the
offending *value*, and their message says what would be valid.
"""

from __future__ import annotations

from typing import Any


class OffhighwayError(Exception):
    """Base class of every error this package raises on purpose."""


class InputError(OffhighwayError, ValueError):
    """Bad user input: names the source, the field and the value.

    Parameters
    ----------
    source: file path (or ``"<memory>"``/``"<argument>"``) the input came from.
    field: dotted field name, e.g. ``"masses.m_sp"`` or ``"line 42: FNOMIN"``.
    value: the offending value as read (``None`` when missing).
    reason: what is wrong and what would be valid.
    """

    def __init__(self, source: Any, field: str, value: Any, reason: str):
        self.source = str(source)
        self.field = field
        self.value = value
        self.reason = reason
        super().__init__(f"{self.source}: {field} = {value!r}: {reason}")


class UnknownFieldError(InputError):
    """A key the schema does not know (usually a typo)."""


class MissingFieldError(InputError):
    """A required key is absent."""


class UnitError(InputError):
    """A unit that is unknown or cannot be converted to the field's dimension."""


class InvalidValueError(InputError):
    """A value outside its valid range (negative mass, NaN, fraction > 1, ...)."""


class GeometryError(InputError):
    """Hardpoints that are NaN, coincident or cannot assemble."""


class FileFormatError(InputError):
    """A file whose syntax cannot be read (bad number, broken table, ...)."""


class SimulationError(OffhighwayError, RuntimeError):
    """A run that cannot go on (divergence, a body off the road, a Newton failure)."""


class OffRoadError(SimulationError):
    """A wheel left the sampled road (the vehicle ran off the course the maneuver's road covers)."""


class KinematicRangeError(SimulationError):
    """A wheel's travel left the range of the K&C tables the real-time model reads."""


class NoEquilibriumError(SimulationError):
    """The vehicle has no static equilibrium within its suspension travel (it rests on a stop)."""


class TippingError(NoEquilibriumError):
    """No static equilibrium on a slope: a wheel unloads (the vehicle tips over its downhill wheels)."""


class SlidingError(NoEquilibriumError):
    """No static equilibrium on a slope: the tyres' friction (or the brakes) cannot hold the
    downhill weight component (the vehicle slides)."""
