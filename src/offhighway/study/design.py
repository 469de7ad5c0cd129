"""A design: the study's variables set to values, turned into vehicle changes.

A variable's value replaces the vehicle-file key its path names (a vector component replaces
that component of the base vector), a Magic Formula coefficient ``tire.front.NAME`` included: the
keys, their checks and their messages are :mod:`offhighway.vehicle.changes`'s.  The design's
vehicle is :meth:`Vehicle.with_changes <offhighway.vehicle.model.Vehicle.with_changes>` of them,
built and validated exactly as a vehicle file is.
"""

from __future__ import annotations

from typing import Any, Mapping

from ..errors import InvalidValueError
from ..vehicle.changes import current_value


def _value(vehicle, key: str, source: str, name: str):
    """``key``'s value on ``vehicle``; an unknown key an error naming the variable."""
    try:
        return current_value(vehicle, key, source)
    except InvalidValueError as exc:
        raise InvalidValueError(source, f"variables.{name}", key, exc.reason) from None


def base_value(vehicle, variable, source: str = "<study>"):
    """The variable's value on the base vehicle (the baseline design): the file's, or a tyre
    coefficient's from the vehicle's tyre; None for an optional key the file leaves out."""
    value = _value(vehicle, variable.key, source, variable.name)
    if variable.component is not None:
        if not isinstance(value, list) or len(value) != 3:
            raise InvalidValueError(
                source, f"variables.{variable.name}", variable.path, f"{variable.key} is not a 3-vector"
            )
        return float(value[variable.component])
    return value


def design_changes(vehicle, variables, params: Mapping[str, Any], source: str = "<study>") -> dict:
    """Vehicle changes (dotted keys, as :meth:`Vehicle.with_changes
    <offhighway.vehicle.model.Vehicle.with_changes>` takes them) for the design ``params``
    (variable name -> value)."""
    changes: dict[str, Any] = {}
    for var in variables:
        if var.name not in params:
            continue
        value = params[var.name]
        if var.component is not None:
            vec = changes.get(var.key)
            if vec is None:
                base = _value(vehicle, var.key, source, var.name)
                if not isinstance(base, list) or len(base) != 3:
                    raise InvalidValueError(source, f"variables.{var.name}", var.path, f"{var.key} is not a 3-vector")
                vec = [float(v) for v in base]
            vec[var.component] = float(value)
            changes[var.key] = vec
        else:
            _value(vehicle, var.key, source, var.name)
            changes[var.key] = value
    return changes


def design_file_data(vehicle, changes: Mapping[str, Any]) -> dict:
    """The vehicle file data of the design: the base vehicle with ``changes``
    (:meth:`Vehicle.with_changes <offhighway.vehicle.model.Vehicle.with_changes>`, Magic Formula
    coefficients in its ``[tire.<axle>]`` tables), tyre paths absolute (it may be written
    anywhere)."""
    from ..vehicle.variants import file_data

    return file_data(vehicle.with_changes(changes))
