"""Changes to a vehicle by dotted keys: their syntax, their checks and their messages, in one place.

A change names a key of the vehicle file (``front_suspension.spring.rate``): one the file already
has, or an optional key of the vehicle schema the file leaves out (``tires.front_pressure``), so a
typo is an error (with the nearest key), not a silently added key.

``tire.front.NAME`` / ``tire.rear.NAME`` name a Magic Formula coefficient (a scaling factor such as
``LMUY`` or any coefficient such as ``PDY1``; :data:`~offhighway.tire.coefficients.COEFFICIENTS`)
of that axle's tyres.  They are vehicle-file keys too: the optional tables ``[tire.front]`` and
``[tire.rear]`` of a vehicle file hold coefficients that replace the tyre file's (SI values, as
the tyre's ``params`` hold them), applied when the vehicle reads its tyre
(:meth:`Vehicle.tire <offhighway.vehicle.model.Vehicle.tire>`), so both models, the static
equilibrium and a saved file see the same tyre.

This is the one module that knows the ``tire.`` keys: a study's variables, a batch run's variants
and an FMU's parameters all reach the vehicle through :func:`with_changes` (by
:meth:`Vehicle.with_changes <offhighway.vehicle.model.Vehicle.with_changes>`).
"""

from __future__ import annotations

import copy
import difflib
import math
import numbers
from typing import Any, Mapping

from ..errors import InvalidValueError

#: the first part of a Magic Formula coefficient's key (and the vehicle file's table of them)
TIRE_TABLE = "tire"
#: the axles a coefficient key may name
TIRE_AXLES = ("front", "rear")
_TIRE_KEY_FORM = "expected tire.front.NAME or tire.rear.NAME with a Magic Formula coefficient NAME"


def _coefficient_names() -> tuple[str, ...]:
    from ..tire.coefficients import COEFFICIENTS

    return tuple(c[1] for c in COEFFICIENTS)


def is_tire_coefficient(key: str) -> bool:
    """Whether the dotted ``key`` names a Magic Formula coefficient (``tire.<axle>.<NAME>``)
    rather than a key of the vehicle file's other tables."""
    return isinstance(key, str) and key.startswith("tire.")


def tire_key(key: str, value: Any = None, source: str = "<variant>") -> tuple[str, str]:
    """``(axle, NAME)`` of the coefficient key ``key`` (``tire.front.LMUY``); an
    :class:`~offhighway.errors.InvalidValueError` for any other form or name (with the nearest
    coefficient name)."""
    parts = key.split(".")
    if len(parts) != 3 or parts[0] != TIRE_TABLE:
        raise InvalidValueError(source, key, value, _TIRE_KEY_FORM)
    axle, name = parts[1], parts[2]
    if axle not in TIRE_AXLES:
        raise InvalidValueError(source, key, value, f"{_TIRE_KEY_FORM}: no axle {axle!r}")
    names = _coefficient_names()
    if name not in names:
        close = difflib.get_close_matches(name, names, n=1)
        hint = f"; did you mean 'tire.{axle}.{close[0]}'?" if close else ""
        raise InvalidValueError(source, key, value, f"{name!r} is not a Magic Formula coefficient{hint}")
    return axle, name


def _coefficient_value(key: str, value: Any, source: str) -> float:
    """``value`` of the coefficient ``key`` as a finite float (a bool or a string is no number)."""
    if isinstance(value, bool) or not isinstance(value, numbers.Real) or not math.isfinite(float(value)):
        raise InvalidValueError(source, key, value, "a Magic Formula coefficient is a finite number (SI)")
    return float(value)


def tire_coefficients(table: Any, source: str = "<vehicle>") -> dict[str, dict[str, float]]:
    """The vehicle file's ``[tire]`` table read: ``{"front": {NAME: value}, "rear": {...}}`` (SI
    floats; axles without changes left out).  None or absent: no changes."""
    if table is None:
        return {}
    if not isinstance(table, dict):
        raise InvalidValueError(
            source, TIRE_TABLE, table, "expected tables [tire.front] / [tire.rear] of Magic Formula coefficients"
        )
    out: dict[str, dict[str, float]] = {}
    for axle, coefficients in table.items():
        if axle not in TIRE_AXLES:
            raise InvalidValueError(source, f"{TIRE_TABLE}.{axle}", coefficients, f"{_TIRE_KEY_FORM}: no axle {axle!r}")
        if not isinstance(coefficients, dict):
            raise InvalidValueError(
                source,
                f"{TIRE_TABLE}.{axle}",
                coefficients,
                "expected a table of Magic Formula coefficients (NAME = value)",
            )
        for name, value in coefficients.items():
            key = f"{TIRE_TABLE}.{axle}.{name}"
            tire_key(key, value, source)
            out.setdefault(axle, {})[name] = _coefficient_value(key, value, source)
    return out


def _optional_schema_key(parts: list[str]) -> bool:
    """Whether the dotted key ``parts`` is a field of the vehicle schema with a default (one a
    file may leave out)."""
    from .schema import REQUIRED, SCHEMA, Field

    node: Any = SCHEMA
    for part in parts:
        if not isinstance(node, dict) or part not in node:
            return False
        node = node[part]
    return isinstance(node, Field) and node.default is not REQUIRED


def _schema_node(parts: list[str]) -> dict[str, Any] | None:
    """The schema's table at the dotted path ``parts`` (None where the schema has none)."""
    from .schema import SCHEMA

    node: Any = SCHEMA
    for part in parts:
        node = node.get(part) if isinstance(node, dict) else None
    return node if isinstance(node, dict) else None


def _nearest(parts: list[str], present: Any) -> str:
    """``"; did you mean 'a.b.c'?"`` for the key nearest to the last of ``parts`` among the keys
    ``present`` in the data's table there and the schema's keys at that place; '' if none is near."""
    candidates = set(present) | set(_schema_node(parts[:-1]) or ())
    close = difflib.get_close_matches(parts[-1], sorted(candidates), n=1)
    return f"; did you mean {'.'.join([*parts[:-1], close[0]])!r}?" if close else ""


def check_key(data: Mapping[str, Any], key: Any, value: Any = None, source: str = "<variant>") -> None:
    """Raise :class:`~offhighway.errors.InvalidValueError` unless ``key`` is a dotted key a change
    of the vehicle-file ``data`` may name (see the module docstring)."""
    if not isinstance(key, str) or not key:
        raise InvalidValueError(
            source, str(key), value, "expected a dotted vehicle-file key such as 'front_suspension.spring.rate'"
        )
    if is_tire_coefficient(key):
        tire_key(key, value, source)
        return
    parts = key.split(".")
    node = data
    for i, part in enumerate(parts[:-1]):
        if not isinstance(node.get(part), dict):
            hint = _nearest(parts[: i + 1], [k for k, v in node.items() if isinstance(v, dict)])
            raise InvalidValueError(source, key, value, f"no table {part!r} in the vehicle file{hint}")
        node = node[part]
    if parts[-1] not in node and not _optional_schema_key(parts):
        raise InvalidValueError(
            source, key, value, f"not a key of the vehicle file (give it in the file to vary it){_nearest(parts, node)}"
        )


def with_changes(data: Mapping[str, Any], changes: Mapping[str, Any], source: str = "<variant>") -> dict[str, Any]:
    """A deep copy of the vehicle-file ``data`` with each dotted key of ``changes`` replaced (a
    ``tire.<axle>.<NAME>`` key into the file's ``[tire.<axle>]`` table).

    Raises :class:`~offhighway.errors.InvalidValueError` naming the key for a table, a key the
    data does not have or a coefficient that is none (:func:`check_key`)."""
    out = copy.deepcopy(dict(data))
    for key, value in changes.items():
        check_key(out, key, value, source)
        if is_tire_coefficient(key):
            axle, name = tire_key(key, value, source)
            table = out.setdefault(TIRE_TABLE, {})
            if not isinstance(table, dict) or not isinstance(table.setdefault(axle, {}), dict):
                raise InvalidValueError(source, key, value, f"the file's [{TIRE_TABLE}] is not a table of axles")
            table[axle][name] = _coefficient_value(key, value, source)
            continue
        parts = key.split(".")
        node = out
        for part in parts[:-1]:
            node = node[part]
        node[parts[-1]] = value
    return out


def current_value(vehicle: Any, key: str, source: str = "<variant>") -> Any:
    """The value ``key`` has on ``vehicle``: the file's value as it gives it (a vector as a list),
    or for a Magic Formula coefficient the tyre's (SI).  An
    :class:`~offhighway.errors.InvalidValueError` for a key a change could not name."""
    check_key(vehicle.raw, key, None, source)
    if is_tire_coefficient(key):
        axle, name = tire_key(key, None, source)
        return float(vehicle.tire(axle).params[name])
    node: Any = vehicle.raw
    for part in key.split("."):
        if not isinstance(node, dict) or part not in node:
            return None  # an optional key the file leaves out
        node = node[part]
    return node
