"""A vehicle's variants and saved files as data: dotted-key changes and added masses, and a
vehicle's file text.

:func:`derived_data` is what :meth:`Vehicle.with_changes <offhighway.vehicle.model.Vehicle.with_changes>`
and :meth:`Vehicle.with_masses <offhighway.vehicle.model.Vehicle.with_masses>` validate: the vehicle's
file data (:attr:`Vehicle.raw`, its ``[units]`` included) with the changes replaced
(:func:`offhighway.vehicle.changes.with_changes`, the same checks and messages as a batch run's or
a study's variants) and the masses appended to its ``[[added_masses]]``.  :func:`file_text` is the
text :meth:`Vehicle.save <offhighway.vehicle.model.Vehicle.save>` writes (to :func:`save_target`),
a vehicle file that loads to the same vehicle.  This module only reads a vehicle (the class is a
type here), so the vehicle's module builds on it.
"""

from __future__ import annotations

import copy
from collections.abc import Mapping
from importlib import resources
from pathlib import Path
from typing import TYPE_CHECKING, Any, Iterable

import numpy as np

from ..errors import InvalidValueError
from .changes import with_changes

if TYPE_CHECKING:  # pragma: no cover
    from .model import Vehicle

#: appended to a derived vehicle's source (once)
VARIANT_TAG = " (variant)"


def _plain(value: Any) -> Any:
    """``value`` with NumPy arrays and scalars, tuples and paths as the plain lists, numbers and
    strings a TOML writer takes."""
    if isinstance(value, Mapping):
        return {str(k): _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    if isinstance(value, np.ndarray):
        return _plain(value.tolist())
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, Path):
        return str(value)
    return value


def _mass_entry(mass: Any) -> dict[str, Any]:
    """One ``[[added_masses]]`` table from a mapping (copied as given: the loader checks it) or an
    object with ``mass``, ``position`` and optionally ``name`` and ``inertia``."""
    if isinstance(mass, Mapping):
        plain: dict[str, Any] = _plain(mass)
        return plain
    if hasattr(mass, "mass") and hasattr(mass, "position"):
        entry = {"mass": mass.mass, "position": mass.position}
        for key in ("name", "inertia"):
            if getattr(mass, key, None) is not None:
                entry[key] = getattr(mass, key)
        plain_entry: dict[str, Any] = _plain(entry)
        return plain_entry
    raise InvalidValueError(
        "<masses>",
        "added_masses",
        mass,
        "expected a table {name, mass, position, inertia} or an object with mass and position",
    )


#: the SI unit of each number of an ``[[added_masses]]`` entry
_ENTRY_SI_UNITS = {"mass": "kg", "position": "m", "inertia": "kg*m^2"}


def _file_units_are_si(units: Any) -> bool:
    """Whether a file's ``[units]`` leaves mass and length in kg and m (the entry's plain numbers
    then read as SI)."""
    from ..units import parse_unit

    if not isinstance(units, Mapping):
        return True
    for quantity in ("mass", "length"):
        expr = units.get(quantity)
        if expr is None:
            continue
        try:
            if parse_unit(str(expr)).factor != 1.0:
                return False
        except (KeyError, ValueError):
            return True  # the loader reports the bad [units] itself
    return True


def _with_si_units(entry: dict[str, Any]) -> dict[str, Any]:
    """``entry`` with its plain numbers written with their SI units (``800 -> "800 kg"``): a file
    whose ``[units]`` are not kg and m reads them as SI all the same."""

    def tag(v: Any, unit: str) -> Any:
        if isinstance(v, (int, float)) and not isinstance(v, bool):
            return f"{float(v)!r} {unit}"
        return v

    out = dict(entry)
    for key, unit in _ENTRY_SI_UNITS.items():
        if key in out:
            value = out[key]
            out[key] = [tag(v, unit) for v in value] if isinstance(value, list) else tag(value, unit)
    return out


def derived_data(
    vehicle: Vehicle, changes: Mapping[str, Any] | None = None, masses: Iterable[Any] | None = None
) -> tuple[dict[str, Any], str, Path]:
    """A new vehicle's file data, its source and the folder its relative paths resolve against:
    ``vehicle``'s file data with the dotted keys of ``changes`` replaced (values as the file gives
    them: plain numbers in its ``[units]``), then ``masses`` appended to its ``[[added_masses]]``
    (plain numbers SI: kg, m, kg m^2, whatever the file's ``[units]``; strings with a unit as given).
    :meth:`Vehicle.with_changes <offhighway.vehicle.model.Vehicle.with_changes>` validates it.

    A Magic Formula coefficient ``tire.front.NAME`` goes into the file's ``[tire.front]`` table
    (:mod:`offhighway.vehicle.changes`), so the new vehicle's tyre has it and a saved file keeps it."""
    changes = dict(changes or {})
    source = vehicle.source if vehicle.source.endswith(VARIANT_TAG) else vehicle.source + VARIANT_TAG
    data = with_changes(vehicle.raw, _plain(changes), source=source)
    if masses is not None:
        if isinstance(masses, (Mapping, str, bytes)) or not isinstance(masses, Iterable):
            raise InvalidValueError(source, "added_masses", masses, "expected a list of masses")
        present = data.get("added_masses")
        present = list(present) if isinstance(present, list) else ([] if present is None else [present])
        new = [_mass_entry(m) for m in masses]
        if not _file_units_are_si(data.get("units")):  # the API's numbers are SI whatever the file's units
            new = [_with_si_units(e) for e in new]
        data["added_masses"] = present + new
    base_dir = vehicle.base_dir if vehicle.base_dir is not None else Path(vehicle.source).parent
    return data, source, base_dir


def derive(vehicle: Vehicle, changes: Mapping[str, Any] | None = None, masses: Iterable[Any] | None = None) -> Vehicle:
    """A new validated vehicle from :func:`derived_data`: :meth:`Vehicle.with_changes
    <offhighway.vehicle.model.Vehicle.with_changes>` (its path by function)."""
    return vehicle.with_changes(changes or {}, masses)


def bundled_data_dir() -> Path:
    """The folder of the bundled vehicle and tyre files (offhighway's own: never written)."""
    return Path(str(resources.files("offhighway") / "data")).resolve()


def _path_for(path: Path, folder: Path | None) -> str:
    """``path`` as a file at ``folder`` names it: relative when it lies in that folder or below
    (the two move together), else (or with no folder) absolute."""
    path = Path(path).resolve()
    if folder is None:
        return str(path)
    try:
        return path.relative_to(folder).as_posix()
    except ValueError:
        return str(path)


def file_data(vehicle: Vehicle, folder: str | Path | None = None) -> dict[str, Any]:
    """``vehicle``'s file data (plain TOML values) with the tyre files' and the strut's files'
    (a surrogate's weights) paths relative to ``folder`` when they lie in it or below, else absolute
    (``folder`` None: always absolute, for data written anywhere)."""
    folder = None if folder is None else Path(folder).resolve()
    data: dict[str, Any] = _plain(copy.deepcopy(dict(vehicle.raw)))
    tires = data.setdefault("tires", {})
    for axle, tire_path in vehicle.tire_files.items():
        tires[axle] = _path_for(tire_path, folder)
    strut = vehicle.front_suspension.strut
    for key, strut_path in (strut.files() if strut is not None else {}).items():  # e.g. a surrogate's weights
        data["front_suspension"]["strut"][key] = _path_for(Path(strut_path), folder)
    return data


def file_text(vehicle: Vehicle, path: str | Path) -> str:
    """The text of ``vehicle`` as a vehicle file at ``path``: a comment line naming its origin,
    then its file data (TOML, :func:`file_data` with paths relative to ``path``'s folder)."""
    import tomli_w

    data = file_data(vehicle, Path(path).resolve().parent)
    origin = " ".join(f"offhighway vehicle file derived from {vehicle.source} ({vehicle.name})".split())
    return f"# {origin}\n" + tomli_w.dumps(data)


def save_target(path: str | Path) -> Path:
    """The resolved file a vehicle is saved to at ``path``; an
    :class:`~offhighway.errors.InvalidValueError` for an empty name, a path inside the bundled data
    folder (:func:`bundled_data_dir`: those files are offhighway's own) or an existing folder."""
    path = Path(path)
    if not str(path).strip():
        raise InvalidValueError("<save>", "path", str(path), "expected a file name")
    target = path.resolve()
    data_dir = bundled_data_dir()
    if target == data_dir or data_dir in target.parents:
        raise InvalidValueError(
            "<save>",
            "path",
            str(path),
            f"inside offhighway's bundled data folder {data_dir}: its files are the package's "
            "own, save the vehicle elsewhere",
        )
    if target.is_dir():
        raise InvalidValueError("<save>", "path", str(path), "is an existing folder; give a file name")
    return target


def save_vehicle(vehicle: Vehicle, path: str | Path) -> Path:
    """Write ``vehicle`` as the vehicle file ``path``: :meth:`Vehicle.save
    <offhighway.vehicle.model.Vehicle.save>` (its path by function)."""
    return vehicle.save(path)
