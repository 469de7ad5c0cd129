"""A design: the study's variables set to values, turned into vehicle-file changes.

A variable's value replaces the vehicle-file key its path names (a vector component replaces
that component of the base vector); ``tire.front.NAME`` / ``tire.rear.NAME`` set a Magic
Formula coefficient of the packed tyre (see :mod:`offhighway.realtime.batch`).  The design's
vehicle is built and validated exactly as a vehicle file is.
"""
from __future__ import annotations

from pathlib import Path
from typing import Any, Mapping

from ..errors import InvalidValueError
from ..vehicle.changes import is_tyre_change, with_changes


def _lookup(raw: dict, key: str, source: str, name: str):
    node: Any = raw
    for part in key.split("."):
        if not isinstance(node, dict) or part not in node:
            raise InvalidValueError(source, f"variables.{name}", key,
                                    f"not a key of the base vehicle file (no {part!r}); give it in the file to vary it")
        node = node[part]
    return node


def base_value(vehicle, variable, source: str = "<study>"):
    """The variable's value on the base vehicle (the baseline design), or None for a tyre
    coefficient the file does not state."""
    if is_tyre_change(variable.path):
        return None
    value = _lookup(vehicle.raw, variable.key, source, variable.name)
    if variable.component is not None:
        if not isinstance(value, list) or len(value) != 3:
            raise InvalidValueError(source, f"variables.{variable.name}", variable.path,
                                    f"{variable.key} is not a 3-vector")
        return float(value[variable.component])
    return value


def design_changes(vehicle, variables, params: Mapping[str, Any], source: str = "<study>") -> dict:
    """Vehicle-file changes (dotted keys, as :func:`~offhighway.realtime.batch.vary_vehicle`
    takes them) for the design ``params`` (variable name -> value)."""
    changes: dict[str, Any] = {}
    for var in variables:
        if var.name not in params:
            continue
        value = params[var.name]
        if is_tyre_change(var.path):
            changes[var.path] = value
            continue
        if var.component is not None:
            vec = changes.get(var.key)
            if vec is None:
                vec = [float(v) for v in _lookup(vehicle.raw, var.key, source, var.name)]
            vec[var.component] = float(value)
            changes[var.key] = vec
        else:
            _lookup(vehicle.raw, var.key, source, var.name)
            changes[var.key] = value
    return changes


def design_file_data(vehicle, changes: Mapping[str, Any]) -> dict:
    """The base vehicle file's data with ``changes`` applied, tyre paths made absolute (the file
    may be written anywhere); tyre-coefficient changes cannot be written into a vehicle file
    and raise."""
    tyre = [k for k in changes if is_tyre_change(k)]
    if tyre:
        raise InvalidValueError("<design>", tyre[0], changes[tyre[0]],
                                "a Magic Formula coefficient change cannot be written into a vehicle file; "
                                "write a .tir file with it and point [tires] at it")
    data = with_changes(vehicle.raw, changes, source="<design>")
    base_dir = Path(vehicle.source).parent
    for axle in ("front", "rear"):                  # the tyre files (not the table's pressures)
        path = data.get("tires", {}).get(axle)
        if isinstance(path, str) and not Path(path).is_absolute():
            data["tires"][axle] = str((base_dir / path).resolve())
    return data
