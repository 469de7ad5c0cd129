"""Vehicle-file data with changes applied: dotted keys replaced in a copy of the data.

A change names a key the file already has (``front_suspension.spring.rate``), or an optional key
of the vehicle schema the file leaves out (``tires.front_pressure``), so a typo is an error, not a
silently added key.  ``tire.front.NAME`` / ``tire.rear.NAME`` keys are Magic Formula
coefficients of a packed model, not vehicle-file keys: they are left out here (see
:func:`offhighway.realtime.batch.apply_tire_changes`).
"""
from __future__ import annotations

import copy
import difflib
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


def _schema_node(parts):
    """The schema's table at the dotted path ``parts`` (None where the schema has none)."""
    from .schema import SCHEMA
    node = SCHEMA
    for part in parts:
        node = node.get(part) if isinstance(node, dict) else None
    return node if isinstance(node, dict) else None


def _nearest(parts, present) -> str:
    """``"; did you mean 'a.b.c'?"`` for the key nearest to the last of ``parts`` among the keys
    ``present`` in the data's table there and the schema's keys at that place; '' if none is near."""
    candidates = set(present) | set(_schema_node(parts[:-1]) or ())
    close = difflib.get_close_matches(parts[-1], sorted(candidates), n=1)
    return f"; did you mean {'.'.join([*parts[:-1], close[0]])!r}?" if close else ""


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
        for i, part in enumerate(parts[:-1]):
            if not isinstance(node.get(part), dict):
                hint = _nearest(parts[:i + 1], [k for k, v in node.items() if isinstance(v, dict)])
                raise InvalidValueError(source, key, value, f"no table {part!r} in the vehicle file{hint}")
            node = node[part]
        if parts[-1] not in node and not _optional_schema_key(parts):
            raise InvalidValueError(source, key, value, "not a key of the vehicle file (give it in the file to vary "
                                    f"it){_nearest(parts, node)}")
        node[parts[-1]] = value
    return out
