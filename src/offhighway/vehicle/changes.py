"""Vehicle-file data with changes applied: dotted keys replaced in a copy of the data.

A change names a key the file already has (``front_suspension.spring.rate``), or an optional key
of the vehicle schema the file leaves out (``tires.front_pressure``), so a typo is an error, not a
silently added key.  ``tire.front.NAME`` / ``tire.rear.NAME`` keys are Magic Formula
coefficients of a packed model, not vehicle-file keys: they are left out here (see
:func:`offhighway.realtime.batch.apply_tire_changes`).
"""
from __future__ import annotations

import copy
from typing import Any, Mapping

from ..errors import InvalidValueError


def is_tyre_change(key: str) -> bool:
    """Whether ``key`` names a Magic Formula coefficient rather than a vehicle-file key."""
    return key.startswith("tire.")


def _optional_schema_key(parts) -> bool:
    """Whether the dotted key ``parts`` is a field of the vehicle schema with a default (one a
    file may leave out)."""
    from .schema import REQUIRED, SCHEMA, Field
    node = SCHEMA
    for part in parts:
        if not isinstance(node, dict) or part not in node:
            return False
        node = node[part]
    return isinstance(node, Field) and node.default is not REQUIRED


def with_changes(data: Mapping[str, Any], changes: Mapping[str, Any], source: str = "<variant>") -> dict:
    """A deep copy of the vehicle-file ``data`` with each dotted key of ``changes`` replaced.

    Raises :class:`~offhighway.errors.InvalidValueError` naming the key for a table or a key the
    data does not have."""
    out = copy.deepcopy(dict(data))
    for key, value in changes.items():
        if is_tyre_change(key):
            continue
        parts = key.split(".")
        node = out
        for part in parts[:-1]:
            if not isinstance(node.get(part), dict):
                raise InvalidValueError(source, key, value, f"no table {part!r} in the vehicle file")
            node = node[part]
        if parts[-1] not in node and not _optional_schema_key(parts):
            raise InvalidValueError(source, key, value, "not a key of the vehicle file (give it in the file to vary it)")
        node[parts[-1]] = value
    return out
