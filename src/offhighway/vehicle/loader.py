"""Load and validate a vehicle file (TOML) into a :class:`~offhighway.vehicle.model.Vehicle`.

Every error names the file, the dotted field and the value (see
:mod:`offhighway.errors`), in one line: a value too long to show whole is abbreviated.
Units: the optional ``[units]`` section sets the unit of each base quantity for the whole
file; a single value may carry its own unit as a string (``w = "2700 mm"``).  Inside,
everything is SI.

Whatever the file holds -- bytes that are not UTF-8, a 400-digit integer, arrays nested
thousands deep, a unit such as ``"km^200"``, a tyre path that is a directory or too long a
name, a number outside its physical range (:mod:`offhighway.vehicle.schema`) -- the reader
raises an :class:`~offhighway.errors.OffhighwayError`, never another exception.

The reader lives in sibling modules, named here (the public path): the schema reader
(:mod:`.file_reader`), the checks beyond single values (:mod:`.file_checks`) and the assembly
(:mod:`.assembly`), and the vehicle built from them (:func:`~offhighway.vehicle.model.vehicle_from_dict`).
"""

from __future__ import annotations

from importlib import resources
from pathlib import Path

from ..errors import FileFormatError
from ..fileio import parse_toml

# the reader's constants keep their loader path; fmu.parameters converts a key's units with _Reader
from .file_reader import (
    BASE_FACTOR_RANGE,  # noqa: F401
    BASE_QUANTITIES,  # noqa: F401
    COINCIDENT_TOL,  # noqa: F401
    MAX_VALUE_CHARS,  # noqa: F401
    _Reader,  # noqa: F401
    _cut,
    _read_text,
)
from .model import Vehicle, vehicle_from_dict


def default_vehicle_path() -> Path:
    """Path of the bundled default tractor file."""
    return bundled_vehicle_path("default")


#: the bundled vehicle files by name (``load_vehicle("hydro")``)
BUNDLED = {"default": "default_tractor.toml", "hydro": "hydro_tractor.toml", "mcpherson": "mcpherson_tractor.toml"}


def bundled_vehicle_path(name: str) -> Path:
    """Path of the bundled vehicle ``name`` (one of :data:`BUNDLED`)."""
    return Path(str(resources.files("offhighway") / "data" / BUNDLED[name]))


#: deepest TOML nesting read from a vehicle file: above the shared bound, so that an array nested
#: deep but parseable gets the schema's error naming its key (a vehicle file needs 3 levels)
MAX_TOML_NESTING = 256


def load_vehicle(path: str | Path | None = None) -> Vehicle:
    """Read and validate a vehicle file; ``None`` loads the bundled default tractor, a name of
    :data:`BUNDLED` (``"hydro"``: the tractor with its hydro-pneumatic front struts,
    ``"mcpherson"``) a bundled one.

    Raises a subclass of :class:`~offhighway.errors.InputError` naming the file,
    the field and the value for anything invalid.
    """
    if path is None:
        p = default_vehicle_path()
    elif isinstance(path, str) and path in BUNDLED and not Path(path).exists():
        p = bundled_vehicle_path(path)
    else:
        p = Path(path)
    text = _read_text(p)
    try:
        data = parse_toml(text, p, "TOML syntax", max_depth=MAX_TOML_NESTING)
    except FileFormatError:  # nested too deeply (a vehicle file needs 3 levels)
        raise
    except ValueError as exc:  # TOMLDecodeError, or an integer beyond Python's digit limit
        raise FileFormatError(p, "TOML syntax", None, _cut(str(exc))) from None
    return vehicle_from_dict(data, source=str(p), base_dir=p.parent)
