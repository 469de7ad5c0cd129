"""The hydro-pneumatic strut's table of the vehicle file (``[front_suspension.strut]``, ``type =
"hydropneumatic"``) read into a :class:`~.hydro_strut.HydroStrut`: numbers or strings with a unit,
each parameter checked against its physical range; the law registers itself under its type here
(:mod:`.strut_types`)."""

from __future__ import annotations

from dataclasses import fields
from typing import Any

from ..errors import GeometryError, InvalidValueError, UnitError
from ..units import parse_unit, quantity_si, split_quantity
from .hydro_strut import HydroStrut, OrificeBlock
from .hydro_tables import PARAMETER_DOCS


def _as_float(value: Any, source: str, dotted: str) -> float:
    """``float(value)``; an integer beyond the float range (a 400-digit TOML integer) is a typed error."""
    try:
        return float(value)
    except OverflowError:
        raise InvalidValueError(
            source,
            dotted,
            f"<an integer of about {int(value.bit_length() * 0.30103) + 1} digits>",
            "too large a number (SI)",
        ) from None


#: the SI unit of each orifice-block parameter
ORIFICE_UNITS = {
    "bump_area": "m^2",
    "rebound_area": "m^2",
    "bump_valve_area": "m^2",
    "rebound_valve_area": "m^2",
    "bump_cracking_pressure": "Pa",
    "rebound_cracking_pressure": "Pa",
}


def _value(value: object, si_unit: str, source: str, dotted: str) -> float:
    """A strut-table value in SI: a number (SI) or a string with its unit (``"30 bar"``,
    ``"1.4 l"``, ``"45 mm^2"``; a temperature in ``K``).  A unit of another dimension than the
    field's SI unit, an unknown one or text that is not a number is a typed one-line error."""
    if isinstance(value, bool) or not isinstance(value, (int, float, str)):
        raise InvalidValueError(source, dotted, value, f"a number (SI: {si_unit}) or a string with a unit")
    if not isinstance(value, str):
        return _as_float(value, source, dotted)
    shown = value if len(value) <= 60 else value[:57] + "..."
    try:
        number, unit = split_quantity(value)
    except ValueError:
        raise InvalidValueError(
            source, dotted, shown, f"expected a number, optionally with a unit: '1.5 {si_unit}'"
        ) from None
    if si_unit == "K":  # the unit parser has no temperature dimension: kelvin only
        if unit not in ("", "K"):
            raise UnitError(source, dotted, shown, "a temperature: a number in K, e.g. '293.15 K'")
        return number
    try:
        return quantity_si(value, parse_unit(si_unit).dim, si_unit)
    except ValueError as exc:
        raise UnitError(source, dotted, shown, str(exc)) from None


def strut_from_dict(
    data: dict[str, Any],
    static_force: float,
    source: str = "<strut>",
    prefix: str = "front_suspension.strut",
    check_load: bool = True,
) -> HydroStrut:
    """A :class:`HydroStrut` from a vehicle file's ``[front_suspension.strut]`` table
    (``piston_orifice`` and ``annulus_orifice`` sub-tables) with its design state at
    ``static_force`` [N].  Each value is a number in SI or a string with its unit (``"30 bar"``,
    ``"1.4 l"``, ``"45 mm^2"``, ``"0.9 l/min"``).  ``check_load=False`` leaves out the check that
    the strut holds ``static_force`` (:meth:`HydroStrut.check_load`): the vehicle loader checks
    the vehicle's own static strut load instead."""
    known = {f.name for f in fields(HydroStrut)} - {"source", "field_prefix", "static_force", "check_design_load"}
    kw: dict[str, Any] = {}
    for key, value in data.items():
        if key == "type":
            continue
        if key not in known:
            raise InvalidValueError(source, f"{prefix}.{key}", value, f"not a strut parameter; known: {sorted(known)}")
        if key in ("piston_orifice", "annulus_orifice"):
            if not isinstance(value, dict):
                raise InvalidValueError(source, f"{prefix}.{key}", value, "expected a table of orifice parameters")
            okeys = {f.name for f in fields(OrificeBlock)}
            for k in value:
                if k not in okeys:
                    raise InvalidValueError(
                        source, f"{prefix}.{key}.{k}", value[k], f"not an orifice parameter; known: {sorted(okeys)}"
                    )
            missing = [k for k in ("bump_area", "rebound_area") if k not in value]
            if missing:
                raise InvalidValueError(source, f"{prefix}.{key}.{missing[0]}", None, "required (m^2)")
            value = OrificeBlock(
                **{k: _value(v, ORIFICE_UNITS[k], source, f"{prefix}.{key}.{k}") for k, v in value.items()}
            )
        elif key in ("double_acting", "levelling"):
            if not isinstance(value, bool):
                raise InvalidValueError(source, f"{prefix}.{key}", value, "true or false")
        else:
            value = _value(value, PARAMETER_DOCS[key][0], source, f"{prefix}.{key}")
        kw[key] = value
    for req in (
        "piston_diameter",
        "double_acting",
        "precharge_pressure",
        "precharge_temperature",
        "accumulator_volume",
        "piston_orifice",
    ):
        if req not in kw:
            raise InvalidValueError(source, f"{prefix}.{req}", None, "required for a hydro-pneumatic strut")
    kw.setdefault("rod_diameter", 0.0)
    if static_force <= 0:
        raise GeometryError(source, prefix, static_force, "the strut must carry a compressive static load")
    return HydroStrut(
        static_force=float(static_force), source=source, field_prefix=prefix, check_design_load=check_load, **kw
    )


def _from_table(
    data: dict[str, Any], static_force: float, base_dir: object, source: str, prefix: str, check_load: bool = True
) -> HydroStrut:
    return strut_from_dict(data, static_force, source=source, prefix=prefix, check_load=check_load)


from .strut_types import register as _register  # noqa: E402  (the registry sits beside this module)

#: the vehicle file's ``type`` of this strut law
STRUT_TYPE = "hydropneumatic"

_register(
    STRUT_TYPE,
    _from_table,
    "the physics strut: gas springs, orifices, levelling, seal friction, end stops (this module)",
)
