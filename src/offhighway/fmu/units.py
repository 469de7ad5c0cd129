"""The FMU's units as FMI declares them: one ``Unit`` per SI unit string of the variables, with its
exponents of the SI base units, and the display units a tool offers for it.

The variables' units are the SI strings the channels and parameters carry (``"N*m"``,
``"m/s^2"``, ``"kg/m^3"``, ``"-"`` ...: products and quotients of symbols with integer powers).
FMI names a unit and gives its ``BaseUnit`` exponents of kg, m, s, A, K, mol, cd and rad (factor
1, offset 0: every unit here is SI); a dimensionless value has the unit ``"1"``.  A
``DisplayUnit`` converts as ``display = factor * value + offset`` (FMI 2.0 and 3.0 alike).
"""

from __future__ import annotations

import math
import re
import xml.etree.ElementTree as ET

from ..errors import InvalidValueError

#: FMI's base units, in the order of the ``BaseUnit`` attributes
BASE = ("kg", "m", "s", "A", "K", "mol", "cd", "rad")
#: the symbols the FMU's unit strings are made of: exponents of :data:`BASE`
_SYMBOLS: dict[str, dict[str, int]] = {
    "kg": {"kg": 1},
    "m": {"m": 1},
    "s": {"s": 1},
    "K": {"K": 1},
    "rad": {"rad": 1},
    "N": {"kg": 1, "m": 1, "s": -2},
    "Pa": {"kg": 1, "m": -1, "s": -2},
    "W": {"kg": 1, "m": 2, "s": -3},
    "J": {"kg": 1, "m": 2, "s": -2},
    "Hz": {"s": -1},
    "1": {},
}
#: the name of a dimensionless unit
DIMENSIONLESS = "1"
#: display units offered per unit: (name, factor, offset)
DISPLAY: dict[str, tuple[tuple[str, float, float], ...]] = {
    "rad": (("deg", 180.0 / math.pi, 0.0),),
    "rad/s": (("deg/s", 180.0 / math.pi, 0.0),),
    "m/s": (("km/h", 3.6, 0.0),),
    "Pa": (("bar", 1e-5, 0.0), ("kPa", 1e-3, 0.0)),
    "K": (("degC", 1.0, -273.15),),
}
_TOKEN = re.compile(r"([A-Za-z]+|1)(?:\^(-?\d+))?$")


def fmi_unit(unit: str | None) -> str:
    """The FMI unit name of an SI unit string: itself, ``"1"`` for a dimensionless one (``"-"``,
    ``""``, ``"1"``)."""
    u = (unit or "").strip()
    return DIMENSIONLESS if u in ("", "-", "1") else u


def exponents(unit: str) -> dict[str, int]:
    """The base-unit exponents of ``unit`` (an FMI unit name, :func:`fmi_unit`), zeros left out;
    a symbol outside :data:`_SYMBOLS` is an :class:`~offhighway.errors.InvalidValueError`."""
    if unit == DIMENSIONLESS:
        return {}
    out: dict[str, int] = {}
    num, *den = unit.split("/")
    if len(den) > 1:
        raise InvalidValueError("<FMU unit>", "unit", unit, "at most one '/' (a*b/c*d)")
    for sign, part in ((1, num), (-1, den[0] if den else "")):
        for factor in filter(None, part.split("*")):
            m = _TOKEN.fullmatch(factor.strip())
            if m is None or m.group(1) not in _SYMBOLS:
                raise InvalidValueError(
                    "<FMU unit>", "unit", unit, f"products and quotients of {', '.join(_SYMBOLS)} with integer powers"
                )
            power = sign * int(m.group(2) or 1)
            for base, e in _SYMBOLS[m.group(1)].items():
                out[base] = out.get(base, 0) + power * e
    return {b: out[b] for b in BASE if out.get(b)}


def display_unit(unit: str) -> str | None:
    """The display unit a variable of ``unit`` shows by default (the first of :data:`DISPLAY`), or
    None."""
    shown = DISPLAY.get(unit)
    return shown[0][0] if shown else None


def unit_definitions(units) -> ET.Element:
    """The ``UnitDefinitions`` element of the FMI unit names ``units`` (each once, sorted); the
    same element in FMI 2.0 and 3.0."""
    root = ET.Element("UnitDefinitions")
    for name in sorted(set(units)):
        node = ET.SubElement(root, "Unit", {"name": name})
        ET.SubElement(node, "BaseUnit", {b: str(e) for b, e in exponents(name).items()})
        for shown, factor, offset in DISPLAY.get(name, ()):
            ET.SubElement(
                node, "DisplayUnit", {"name": shown, "factor": repr(float(factor)), "offset": repr(float(offset))}
            )
    return root
