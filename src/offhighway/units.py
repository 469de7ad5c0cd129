"""Unit expressions and their conversion to SI.

A unit expression is a product/quotient of known symbols with optional integer
powers, e.g. ``"N/mm"``, ``"kg*m^2"``, ``"N*s/m"``, ``"deg"``, ``"km/h"``, ``"bar"``, ``"l/min"``
(``l``/``L`` the litre, ``ml``/``mL`` the millilitre, ``cm^3`` the cubic centimetre).  An expression
has at most :data:`MAX_UNIT_CHARS` characters and each power is at most :data:`MAX_POWER` in
magnitude (no physical unit needs more; the limits keep the factor a finite, non-zero float).
:func:`parse_unit` returns the factor that converts a value in that unit to SI
and the unit's dimension as exponents of (mass, length, time, angle).  Angles
are kept as a dimension of their own so that a stiffness given in ``N/deg`` is
not silently accepted where ``N/m`` is meant.
"""

from __future__ import annotations

import math
import re
from typing import NamedTuple

# dimension vector: (mass, length, time, angle)
Dim = tuple[int, int, int, int]

DIMENSIONLESS: Dim = (0, 0, 0, 0)
MASS: Dim = (1, 0, 0, 0)
LENGTH: Dim = (0, 1, 0, 0)
TIME: Dim = (0, 0, 1, 0)
ANGLE: Dim = (0, 0, 0, 1)
FORCE: Dim = (1, 1, -2, 0)
STIFFNESS: Dim = (1, 0, -2, 0)  # N/m
DAMPING: Dim = (1, 0, -1, 0)  # N*s/m
INERTIA: Dim = (1, 2, 0, 0)  # kg*m^2
VELOCITY: Dim = (0, 1, -1, 0)
POWER: Dim = (1, 2, -3, 0)
TORQUE: Dim = (1, 2, -2, 0)
ACCELERATION: Dim = (0, 1, -2, 0)
PRESSURE: Dim = (1, -1, -2, 0)  # Pa = N/m^2
AREA: Dim = (0, 2, 0, 0)  # m^2
VOLUME: Dim = (0, 3, 0, 0)  # m^3
FLOW: Dim = (0, 3, -1, 0)  # m^3/s

_SYMBOLS: dict[str, tuple[float, Dim]] = {
    # mass
    "kg": (1.0, MASS),
    "g": (1e-3, MASS),
    "t": (1e3, MASS),
    "tonne": (1e3, MASS),
    "lb": (0.45359237, MASS),
    "lbm": (0.45359237, MASS),
    # length
    "m": (1.0, LENGTH),
    "mm": (1e-3, LENGTH),
    "cm": (1e-2, LENGTH),
    "km": (1e3, LENGTH),
    "in": (0.0254, LENGTH),
    "inch": (0.0254, LENGTH),
    "ft": (0.3048, LENGTH),
    "meter": (1.0, LENGTH),
    "millimeter": (1e-3, LENGTH),
    "centimeter": (1e-2, LENGTH),
    "kilometer": (1e3, LENGTH),
    "foot": (0.3048, LENGTH),
    # time
    "s": (1.0, TIME),
    "ms": (1e-3, TIME),
    "min": (60.0, TIME),
    "h": (3600.0, TIME),
    "second": (1.0, TIME),
    "millisecond": (1e-3, TIME),
    "minute": (60.0, TIME),
    "hour": (3600.0, TIME),
    # angle
    "rad": (1.0, ANGLE),
    "radian": (1.0, ANGLE),
    "radians": (1.0, ANGLE),
    "deg": (0.017453292519943295, ANGLE),
    "degree": (0.017453292519943295, ANGLE),
    "degrees": (0.017453292519943295, ANGLE),
    # derived
    "N": (1.0, FORCE),
    "kN": (1e3, FORCE),
    "newton": (1.0, FORCE),
    "kilonewton": (1e3, FORCE),
    "lbf": (4.4482216152605, FORCE),
    "pound_force": (4.4482216152605, FORCE),
    "kgf": (9.80665, FORCE),
    "kilogram_force": (9.80665, FORCE),
    "W": (1.0, POWER),
    "kW": (1e3, POWER),
    "hp": (745.69987158227, POWER),
    "Pa": (1.0, PRESSURE),
    "kPa": (1e3, PRESSURE),
    "MPa": (1e6, PRESSURE),
    "bar": (1e5, PRESSURE),
    "mbar": (1e2, PRESSURE),
    "psi": (6894.757293168, PRESSURE),
    # volume (a cubic centimetre is "cm^3")
    "l": (1e-3, VOLUME),
    "L": (1e-3, VOLUME),
    "litre": (1e-3, VOLUME),
    "liter": (1e-3, VOLUME),
    "ml": (1e-6, VOLUME),
    "mL": (1e-6, VOLUME),
    "millilitre": (1e-6, VOLUME),
    "milliliter": (1e-6, VOLUME),
    "Hz": (1.0, (0, 0, -1, 0)),
    "1": (1.0, DIMENSIONLESS),
    "-": (1.0, DIMENSIONLESS),
}

_TOKEN = re.compile(r"\s*([A-Za-z_]+|1|-)\s*(?:\^\s*(-?\d+))?\s*")

#: longest unit expression read [characters]
MAX_UNIT_CHARS = 100
#: largest power of one symbol, e.g. ``m^9`` (physical units need 4 at most)
MAX_POWER = 9


class Unit(NamedTuple):
    """A parsed unit: ``value_SI = value * factor``; ``dim`` = (M, L, T, angle) exponents."""

    factor: float
    dim: Dim


def parse_unit(expr: str, symbols: dict[str, tuple[float, Dim]] | None = None) -> Unit:
    """Parse a unit expression such as ``"N*s/m"`` or ``"kg m^2"``.

    ``symbols`` replaces the built-in symbol table (used to evaluate schema
    expressions such as ``"force/length"`` in a file's chosen units).

    Raises ``KeyError`` with the unknown symbol, or ``ValueError`` for bad syntax, an
    expression longer than :data:`MAX_UNIT_CHARS`, a power beyond :data:`MAX_POWER` or a
    factor that is not a finite, non-zero float; callers wrap these into
    :class:`offhighway.errors.UnitError` with their context.
    """
    text = expr.strip()
    if not text:
        raise ValueError("empty unit")
    if len(text) > MAX_UNIT_CHARS:
        raise ValueError(f"unit expression longer than {MAX_UNIT_CHARS} characters")
    factor = 1.0
    dim = [0, 0, 0, 0]
    sign = 1
    # split on '*', '/', and whitespace, tracking whether we are after a '/'
    parts = re.split(r"(\*|/|\s+)", text)
    for part in parts:
        if part is None or part.strip() == "":
            continue
        if part == "*":
            continue
        if part == "/":
            sign = -1
            continue
        m = _TOKEN.fullmatch(part)
        if not m:
            raise ValueError(f"cannot read unit term {part!r}")
        sym, power = m.group(1), int(m.group(2) or 1)
        if abs(power) > MAX_POWER:
            raise ValueError(f"power {power} of {sym!r} is beyond +-{MAX_POWER}")
        table = _SYMBOLS if symbols is None else symbols
        if sym not in table:
            raise KeyError(sym)
        f, d = table[sym]
        p = sign * power
        try:
            factor *= f**p
        except (OverflowError, ZeroDivisionError):
            factor = math.inf
        # an overflow (inf) or an underflow (0) would turn every value into inf or 0
        if not (math.isfinite(factor) and factor != 0.0):
            raise ValueError(f"the unit's conversion factor to SI is out of the float range at {part.strip()!r}")
        for i in range(4):
            dim[i] += d[i] * p
    return Unit(factor, tuple(dim))  # type: ignore[arg-type]


#: a number with an optional unit after it, e.g. ``"30 bar"``, ``"1.4 l"``, ``"4.5e-5 m^2"``
_QUANTITY = re.compile(r"^\s*([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)\s*(.*?)\s*$")


def split_quantity(text: str) -> tuple[float, str]:
    """``(number, unit)`` of ``text``, a number with an optional unit after it (``"30 bar"`` ->
    ``(30.0, "bar")``, ``"0.5"`` -> ``(0.5, "")``).  ``ValueError`` if it is not one."""
    if len(text) > MAX_UNIT_CHARS + 30:
        raise ValueError(f"expected a number with an optional unit, at most {MAX_UNIT_CHARS + 30} characters")
    m = _QUANTITY.match(text)
    if not m:
        raise ValueError("expected a number with an optional unit, e.g. '30 bar'")
    return float(m.group(1)), m.group(2)


def quantity_si(text: str, dim: Dim, si_name: str | None = None) -> float:
    """The value of ``text`` (a number with an optional unit after it: ``"30 bar"``, ``"1.4 l"``,
    ``"45 mm^2"``; :func:`split_quantity`) in SI, for a field of dimension ``dim`` (named
    ``si_name`` in messages, e.g. ``"Pa"``; default :func:`dim_name`); a bare number is taken as SI.

    Raises ``ValueError`` with a one-line reason for text that is not a number with a unit, an
    unknown unit symbol, or a unit of another dimension than ``dim``; callers wrap it into
    :class:`offhighway.errors.UnitError` naming their field and the value."""
    number, unit = split_quantity(text)
    if not unit:
        return number
    try:
        u = parse_unit(unit)
    except KeyError as exc:
        raise ValueError(f"unknown unit symbol {exc.args[0]!r}") from None
    if u.dim != dim:
        raise ValueError(f"unit {unit!r} has dimension {dim_name(u.dim)}; this field needs {si_name or dim_name(dim)}")
    value = number * u.factor
    if not math.isfinite(value):
        raise ValueError("the value in SI is beyond the float range")
    return value


def dim_name(dim: Dim) -> str:
    """Human-readable SI form of a dimension vector, e.g. ``'kg*m^2'``."""
    names = ("kg", "m", "s", "rad")
    num = [f"{n}^{p}" if p != 1 else n for n, p in zip(names, dim) if p > 0]
    den = [f"{n}^{-p}" if p != -1 else n for n, p in zip(names, dim) if p < 0]
    s = "*".join(num) or "1"
    if den:
        s += "/" + "/".join(den)
    return s
