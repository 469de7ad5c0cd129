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
"""
from __future__ import annotations

import codecs
import difflib
import hashlib
import json
import math
import numbers
import os
import re
import reprlib
import stat
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import (FileFormatError, GeometryError, InputError, InvalidValueError, MissingFieldError,
                      OffhighwayError, UnitError, UnknownFieldError)
from ..fileio import parse_toml, read_input_bytes
from ..units import ANGLE, DIMENSIONLESS, FORCE, LENGTH, MASS, POWER, TIME, Dim, dim_name, parse_unit
from .model import Body, Damper, Drive, FrontSuspension, Spring, Steering, Vehicle
from ..suspension import template_class
from .masses import AddedMass, combined_body
from .schema import (ADDED_MASS_FIELDS, BODY_MASS_NAMES, GYRATION_RADIUS, MAX_ADDED_MASSES, MAX_COORDINATE,
                     MAX_FILE_BYTES, MAX_TABLE_POINTS, REQUIRED, SCHEMA, SUSPENSION_HARDPOINTS, TIRE_PARAMETER_RANGES, Field, range_text, si_unit)

#: base quantities a file's [units] section may set, with their dimension and SI unit
BASE_QUANTITIES: dict[str, tuple[Dim, str]] = {
    "length": (LENGTH, "m"), "mass": (MASS, "kg"), "time": (TIME, "s"),
    "angle": (ANGLE, "rad"), "force": (FORCE, "N"), "power": (POWER, "W"),
}

#: the SI factor of a base unit a [units] section may choose: 1e-9 .. 1e9 (mm, t, kW, h are 1e-3 .. 3600)
BASE_FACTOR_RANGE = (1e-9, 1e9)

#: two hardpoints closer than this are "coincident" [m]
COINCIDENT_TOL = 1e-3

_VALUE_WITH_UNIT = re.compile(r"^\s*([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)\s*(.*?)\s*$")
#: longest string read as a number with its unit, e.g. ``"2700 mm"`` [characters]
MAX_VALUE_CHARS = 100
#: a TOML key shown in a message is cut to this many characters
_MAX_KEY_CHARS = 60

#: abbreviates long or deep values for one-line messages (reprlib stops at maxlevel: no recursion limit)
_REPR = reprlib.Repr()
_REPR.maxlevel, _REPR.maxlist, _REPR.maxtuple, _REPR.maxdict = 3, 6, 6, 4
_REPR.maxstring, _REPR.maxother, _REPR.maxlong = 60, 60, 40


class _Shown(str):
    """A value too long for a one-line message, as its abbreviated ``repr`` (shown unquoted)."""

    def __repr__(self) -> str:
        return str(self)


def _brief(value: Any) -> Any:
    """``value`` itself when it is short to show, else a :class:`_Shown` abbreviation of it."""
    if isinstance(value, str):
        return value if len(value) <= 120 else _Shown(f"{value[:60]!r}... ({len(value)} characters)")
    if isinstance(value, int) and not isinstance(value, bool):
        bits = value.bit_length()
        return value if bits <= 128 else _Shown(f"<an integer of about {int(bits * 0.30103) + 1} digits>")
    if isinstance(value, (list, tuple, dict)):
        text = _REPR.repr(value)
        return value if "..." not in text else _Shown(f"{text} ({len(value)} items)")
    return value


def _cut(text: str, most: int = 400) -> str:
    """``text`` on one line of at most ``most`` characters (a tyre reader's message quotes the line)."""
    text = " ".join(text.splitlines())
    return text if len(text) <= most else text[:most] + "..."


def _why(exc: BaseException) -> str:
    """The OS's reason for an I/O error, e.g. ``'File name too long'``."""
    return getattr(exc, "strerror", None) or str(exc)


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
    except FileFormatError:     # nested too deeply (a vehicle file needs 3 levels)
        raise
    except ValueError as exc:   # TOMLDecodeError, or an integer beyond Python's digit limit
        raise FileFormatError(p, "TOML syntax", None, _cut(str(exc))) from None
    return vehicle_from_dict(data, source=str(p), base_dir=p.parent)


def _read_text(p: Path) -> str:
    """The text of the vehicle file ``p``: a regular file of at most ``MAX_FILE_BYTES``, UTF-8
    (a UTF-8 byte-order mark is dropped); anything else is a :class:`FileFormatError`."""
    raw = read_input_bytes(p, "vehicle file", MAX_FILE_BYTES)
    if raw.startswith((codecs.BOM_UTF16_LE, codecs.BOM_UTF16_BE)):
        raise FileFormatError(p, "encoding", "UTF-16", "a vehicle file is UTF-8 text: save it as UTF-8")
    if raw.startswith(codecs.BOM_UTF8):
        raw = raw[len(codecs.BOM_UTF8):]
    try:
        return raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = raw.count(b"\n", 0, exc.start) + 1
        raise FileFormatError(p, f"line {line}", raw[exc.start:exc.start + 4],
                              f"not UTF-8 text (byte {exc.start}): a vehicle file is UTF-8, save it as UTF-8") from None


class _Reader:
    """Walks the TOML tree against the schema, converting units and checking values."""

    def __init__(self, source: str, base_dir: Path, units: dict[str, Any]):
        self.source = source
        self.base_dir = base_dir
        self.symbols: dict[str, tuple[float, Dim]] = {}
        self._units: dict[str, tuple[float, Dim]] = {}     # parsed field units (the symbols are fixed)
        for q, (dim, si) in BASE_QUANTITIES.items():
            self.symbols[q] = (1.0, dim)
        unknown = set(units) - set(BASE_QUANTITIES)
        if unknown:
            key = sorted(unknown)[0]
            raise UnknownFieldError(source, f"units.{key}", units[key], _suggest(key, BASE_QUANTITIES))
        for q, expr in units.items():
            dim, si = BASE_QUANTITIES[q]
            if not isinstance(expr, str):
                raise UnitError(source, f"units.{q}", expr, "expected a unit name such as 'mm' or 'kg'")
            u = self._parse(expr, f"units.{q}", expr)
            if u.dim != dim:
                raise UnitError(source, f"units.{q}", _brief(expr),
                                f"not a unit of {q}: it has dimension {dim_name(u.dim)}, {q} needs {si}")
            # keeps every key's unit, a power <= 3 of these, a finite non-zero factor
            if not BASE_FACTOR_RANGE[0] <= u.factor <= BASE_FACTOR_RANGE[1]:
                raise UnitError(source, f"units.{q}", _brief(expr),
                                f"1 {expr} = {u.factor:g} {si}: a unit of {q} is between "
                                f"{BASE_FACTOR_RANGE[0]:g} and {BASE_FACTOR_RANGE[1]:g} {si}")
            self.symbols[q] = (u.factor, dim)

    def _parse(self, expr: str, dotted: str, value: Any):
        try:
            return parse_unit(expr)
        except KeyError as exc:
            raise UnitError(self.source, dotted, _brief(value), f"unknown unit symbol {_brief(exc.args[0])!r}") from None
        except ValueError as exc:
            raise UnitError(self.source, dotted, _brief(value), str(exc)) from None

    def _field_unit(self, spec: Field):
        if not spec.unit:
            return 1.0, DIMENSIONLESS
        hit = self._units.get(spec.unit)
        if hit is None:
            try:
                u = parse_unit(spec.unit, self.symbols)
            except ValueError as exc:              # cannot happen with base factors in BASE_FACTOR_RANGE
                raise UnitError(self.source, "units", None, f"the unit of {spec.unit!r}: {exc}") from None
            hit = self._units[spec.unit] = (u.factor, u.dim)
        return hit

    def scalar(self, dotted: str, raw: Any, spec: Field) -> float:
        """The number ``raw`` (a TOML number, or a string with its unit) in SI, checked."""
        factor, dim = self._field_unit(spec)
        if isinstance(raw, (bool, np.bool_)):   # TOML true is a Python bool, i.e. an int
            raise InvalidValueError(self.source, dotted, raw, "expected a number, not true/false")
        if isinstance(raw, numbers.Real):
            try:
                value = float(raw) * factor
            except OverflowError:               # an integer beyond the float range
                raise InvalidValueError(self.source, dotted, _brief(raw),
                                        f"too large a number to read{_range_hint(spec, ': the physical range is ')}") from None
        elif isinstance(raw, str):
            if len(raw) > MAX_VALUE_CHARS:
                raise InvalidValueError(self.source, dotted, _brief(raw),
                                        f"expected a number with an optional unit, at most {MAX_VALUE_CHARS} "
                                        "characters: '2.7 m'")
            m = _VALUE_WITH_UNIT.match(raw)
            if not m:
                raise InvalidValueError(self.source, dotted, raw, "expected a number, optionally with a unit: '2.7 m'")
            number, unit = float(m.group(1)), m.group(2)
            if not unit:
                value = number * factor
            else:
                u = self._parse(unit, dotted, raw)
                if u.dim != dim:
                    raise UnitError(self.source, dotted, raw,
                                    f"unit {unit!r} has dimension {dim_name(u.dim)}; "
                                    f"this field needs {dim_name(dim)}")
                value = number * u.factor
        else:
            raise InvalidValueError(self.source, dotted, _brief(raw), "expected a number")
        self._check_scalar(dotted, raw, value, spec)
        return value

    def _check_scalar(self, dotted: str, raw: Any, value: float, spec: Field) -> None:
        """``spec.check`` and the physical range ``spec.low`` .. ``spec.high`` of ``value`` (SI)."""
        check = spec.check
        if check is None and spec.low is None and spec.high is None:
            return
        if not math.isfinite(value):
            raise InvalidValueError(self.source, dotted, _brief(raw),
                                    f"must be a finite number (not NaN or inf){_range_hint(spec)}")
        if check == "positive" and not value > 0:
            raise InvalidValueError(self.source, dotted, raw, f"must be > 0{_range_hint(spec)}")
        if check == "nonnegative" and not value >= 0:
            raise InvalidValueError(self.source, dotted, raw, f"must be >= 0{_range_hint(spec)}")
        if check == "fraction" and not 0.0 <= value <= 1.0:
            raise InvalidValueError(self.source, dotted, raw, "must be within [0, 1]")
        if (spec.low is not None and value < spec.low) or (spec.high is not None and value > spec.high):
            si = "" if isinstance(raw, (int, float)) and float(raw) == value else f" ({value:g} {si_unit(spec.unit)} in SI)"
            raise InvalidValueError(self.source, dotted, _brief(raw),
                                    f"outside the physical range {range_text(spec)}{si}")

    def array(self, dotted: str, raw: Any, spec: Field, length: int | None = None) -> np.ndarray:
        """A list of numbers (``length`` of them if given, at most ``MAX_TABLE_POINTS``) in SI;
        each element is checked against ``spec``'s range."""
        if not isinstance(raw, list):
            raise InvalidValueError(self.source, dotted, _brief(raw), "expected a list of numbers")
        if length is not None and len(raw) != length:
            raise InvalidValueError(self.source, dotted, _brief(raw), f"expected {length} numbers, got {len(raw)}")
        if len(raw) > MAX_TABLE_POINTS:
            raise InvalidValueError(self.source, dotted, _brief(raw),
                                    f"{len(raw)} values: a table has at most {MAX_TABLE_POINTS} points")
        elem = Field("number", spec.unit, check=None if spec.check is None else "finite", low=spec.low, high=spec.high)
        out = np.array([self.scalar(f"{dotted}[{i}]", v, elem) for i, v in enumerate(raw)], dtype=float)
        if spec.check == "increasing":
            if out.size < 2 or np.any(np.diff(out) <= 0):
                raise InvalidValueError(self.source, dotted, _brief(raw), "must have >= 2 strictly increasing values")
        return out

    def tensor(self, dotted: str, raw: Any, spec: Field) -> np.ndarray:
        if isinstance(raw, list) and len(raw) == 3 and all(not isinstance(r, list) for r in raw):
            diag = self.array(dotted, raw, spec, 3)
            t = np.diag(diag)
        elif isinstance(raw, list) and len(raw) == 3 and all(isinstance(r, list) for r in raw):
            t = np.vstack([self.array(f"{dotted}[{i}]", r, spec, 3) for i, r in enumerate(raw)])
        else:
            raise InvalidValueError(self.source, dotted, _brief(raw),
                                    "expected [Ixx, Iyy, Izz] or a 3x3 list of rows [[Ixx,Ixy,Ixz],...]")
        if spec.check == "inertia":
            _check_inertia(self.source, dotted, raw, t)
        return t

    def value(self, dotted: str, raw: Any, spec: Field) -> Any:
        if spec.kind == "number":
            return self.scalar(dotted, raw, spec)
        if spec.kind == "vector3":
            return self.array(dotted, raw, spec, 3)
        if spec.kind == "array":
            return self.array(dotted, raw, spec)
        if spec.kind == "tensor3":
            return self.tensor(dotted, raw, spec)
        if spec.kind in ("string", "path"):
            if not isinstance(raw, str):
                raise InvalidValueError(self.source, dotted, _brief(raw), "expected a string")
            if spec.choices and raw not in spec.choices:
                raise InvalidValueError(self.source, dotted, _brief(raw), f"must be one of {list(spec.choices)}")
            if spec.kind == "path":
                return self.path(dotted, raw)
            return raw
        raise AssertionError(spec.kind)  # schema bug

    def path(self, dotted: str, raw: str) -> Path:
        """The file ``raw`` names (relative to the vehicle file), resolved: it must be a regular
        file of at most ``MAX_FILE_BYTES``; a name the OS refuses (too long, NUL) is an error."""
        if not raw.strip():
            raise InvalidValueError(self.source, dotted, raw, "expected a file name")
        if "\0" in raw:
            raise InvalidValueError(self.source, dotted, _brief(raw), "a file name cannot hold a NUL character")
        p = Path(raw)
        p = p if p.is_absolute() else (self.base_dir / p)
        try:
            st = p.stat()
        except (FileNotFoundError, NotADirectoryError):
            raise InvalidValueError(self.source, dotted, _brief(raw), f"file not found: {_brief(str(p))}") from None
        except (OSError, ValueError) as exc:      # e.g. 'File name too long'
            raise InvalidValueError(self.source, dotted, _brief(raw), f"cannot open the file ({_why(exc)})") from None
        if stat.S_ISDIR(st.st_mode):
            raise InvalidValueError(self.source, dotted, _brief(raw), f"is a directory, not a file: {_brief(str(p))}")
        if not stat.S_ISREG(st.st_mode):
            raise InvalidValueError(self.source, dotted, _brief(raw), f"not a regular file: {_brief(str(p))}")
        if st.st_size > MAX_FILE_BYTES:
            raise InvalidValueError(self.source, dotted, _brief(raw),
                                    f"{st.st_size} bytes: larger than {MAX_FILE_BYTES // 1024 ** 2} MiB")
        try:
            return p.resolve()
        except (OSError, RuntimeError):           # RuntimeError: a symlink loop (Python < 3.13)
            return p.absolute()

    def table(self, dotted: str, raw: Any, schema: dict[str, Any]) -> dict[str, Any]:
        """Read a TOML table against ``schema``; unknown keys are errors, missing ones default."""
        if not isinstance(raw, dict):
            raise InvalidValueError(self.source, dotted, _brief(raw), "expected a table [section]")
        for key in raw:
            if key not in schema:
                raise UnknownFieldError(self.source, _join(dotted, key), _brief(raw[key]), _suggest(key, schema))
        out: dict[str, Any] = {}
        for key, spec in schema.items():
            sub = _join(dotted, key)
            if isinstance(spec, dict):
                out[key] = self.table(sub, raw.get(key, {}), spec)
            elif isinstance(spec, str):  # hardpoint tables, handled by the caller
                out[key] = raw.get(key)
            elif key in raw:
                out[key] = self.value(sub, raw[key], spec)
            elif spec.default is REQUIRED:
                raise MissingFieldError(self.source, sub, None, f"required ({spec.doc})")
            else:
                d = spec.default
                out[key] = np.array(d, dtype=float) if isinstance(d, tuple) else d
        return out


_BARE_KEY = re.compile(r"^[A-Za-z0-9_-]+$")


def _join(dotted: str, key: str) -> str:
    """``dotted.key``; a key that is not a bare TOML key is quoted (and cut) as TOML writes it,
    so that the field stays one short line."""
    if not _BARE_KEY.match(key) or len(key) > _MAX_KEY_CHARS:
        shown = key if len(key) <= _MAX_KEY_CHARS else key[:_MAX_KEY_CHARS] + "..."
        # printable characters as they are (a key may be 'Länge'), the rest escaped as in TOML
        key = '"' + "".join(c if c.isprintable() and c not in '"\\' else json.dumps(c)[1:-1]
                            for c in shown) + '"'
    return f"{dotted}.{key}" if dotted else key


def _range_hint(spec: Field, lead: str = " within ") -> str:
    """``' within 100 .. 1e+05 kg'`` for a field with a physical range, else ``''``."""
    return "" if spec.low is None and spec.high is None else f"{lead}{range_text(spec)}"


def _suggest(key: str, schema) -> str:
    if len(key) > 2 * _MAX_KEY_CHARS:   # difflib is quadratic in the key's length
        return f"unknown key. Valid keys here: {', '.join(schema)}"
    close = difflib.get_close_matches(key, list(schema), n=1)
    hint = f"; did you mean {close[0]!r}?" if close else ""
    return f"unknown key{hint} Valid keys here: {', '.join(schema)}"


def _check_inertia(source: str, dotted: str, raw: Any, t: np.ndarray) -> None:
    if not np.allclose(t, t.T, rtol=1e-9, atol=1e-9):
        raise InvalidValueError(source, dotted, raw, "inertia tensor must be symmetric")
    eig = np.linalg.eigvalsh(t)
    if np.any(eig <= 0):
        raise InvalidValueError(source, dotted, raw,
                                f"inertia tensor must be positive definite (principal moments {eig.round(6).tolist()})")
    a, b, c = eig
    if a + b < c * (1 - 1e-9):
        raise InvalidValueError(source, dotted, raw,
                                f"principal moments {eig.round(6).tolist()} violate the triangle inequality "
                                "I1 + I2 >= I3 (no real body has them)")


def _read_hardpoints(rd: _Reader, dotted: str, raw: Any, susp_type: str) -> dict[str, np.ndarray]:
    """One side's hardpoints [m]: finite, within +-``MAX_COORDINATE`` of the origin, none coincident."""
    names = SUSPENSION_HARDPOINTS[susp_type]
    if raw is None:
        raise MissingFieldError(rd.source, dotted, raw, f"a table of hardpoints {list(names)} is required")
    if not isinstance(raw, dict):
        raise InvalidValueError(rd.source, dotted, _brief(raw), f"expected a table of hardpoints {list(names)}")
    for key in raw:
        if key not in names:
            raise UnknownFieldError(rd.source, _join(dotted, key), _brief(raw[key]),
                                    f"not a {susp_type} hardpoint{_suggest(key, names)[11:]}")
    pts: dict[str, np.ndarray] = {}
    spec = Field("vector3", "length", check=None)
    for name, meaning in names.items():
        if name not in raw:
            raise MissingFieldError(rd.source, f"{dotted}.{name}", None, f"required hardpoint ({meaning})")
        v = rd.array(f"{dotted}.{name}", raw[name], spec, 3)
        if not np.all(np.isfinite(v)):
            raise GeometryError(rd.source, f"{dotted}.{name}", raw[name], "hardpoint coordinates must be finite")
        if np.any(np.abs(v) > MAX_COORDINATE):
            raise GeometryError(rd.source, f"{dotted}.{name}", raw[name],
                                f"outside the physical range: each coordinate within +-{MAX_COORDINATE:g} m "
                                f"of the chassis origin ({v.tolist()} m in SI)")
        pts[name] = v
    keys = list(pts)
    for i, a in enumerate(keys):
        for b in keys[i + 1:]:
            d = float(np.linalg.norm(pts[a] - pts[b]))
            if d < COINCIDENT_TOL:
                raise GeometryError(rd.source, f"{dotted}.{b}", raw[b],
                                    f"coincides with hardpoint {a} ({d * 1e3:.3f} mm apart; "
                                    f"hardpoints must be >= {COINCIDENT_TOL * 1e3:g} mm apart)")
    return pts


def _check_hardpoints(rd: _Reader, dotted: str, hp: dict[str, np.ndarray], side: str, stype: str) -> None:
    """The suspension type's geometry rules (its template's :meth:`check`); the first violation
    raises, naming the hardpoint."""
    for name, value, what in template_class(stype, rd.source).check(hp, side):
        raise GeometryError(rd.source, f"{dotted}.{name}", value, what)


def _check_assembles(rd: _Reader, dotted: str, hp: dict[str, np.ndarray], side: str, stype: str,
                     axis: np.ndarray, mount: str) -> None:
    """The linkage must assemble and move at its design position: a loop Jacobian that is singular
    there (an arm's ball joint on its hinge axis, a tie rod in line with the steering arm) is a
    :class:`~offhighway.kinematics.KinematicsError` (a :class:`GeometryError`) naming ``dotted``."""
    key = (stype, side, mount, np.asarray(axis, dtype=float).tobytes(),
           tuple((name, np.asarray(hp[name], dtype=float).tobytes()) for name in sorted(hp)))
    if key in _ASSEMBLES_CHECKED:
        return
    from ..suspension.loop_solver import solve
    tpl = template_class(stype, rd.source)(hp, axis, side, mount)
    solve(tpl, [0.0], [0.0], source=rd.source, field=dotted)
    if len(_ASSEMBLES_CHECKED) >= _ASSEMBLES_CHECKED_KEPT:
        _ASSEMBLES_CHECKED.clear()
    _ASSEMBLES_CHECKED.add(key)


#: linkages that passed :func:`_check_assembles` (the check costs ~30 ms a side, more than the rest of
#: the load): variants of a vehicle that keep its hardpoints are not solved again
_ASSEMBLES_CHECKED: set[tuple] = set()
_ASSEMBLES_CHECKED_KEPT = 64


def _check_gyration(source: str, data: dict, v: dict[str, Any]) -> None:
    """Each body's principal moments [kg m^2] against its mass [kg]: the radius of gyration
    ``sqrt(I/m)`` of each must lie within ``GYRATION_RADIUS`` (a tensor that does not fit its
    mass is a unit or a typing slip: 2100 kg*m^2 written for a 30 kg wishbone)."""
    lo, hi = GYRATION_RADIUS
    for _body, mname in BODY_MASS_NAMES.items():
        iname = f"I_{mname[2:]}"
        mass = v["masses"][mname]
        eig = np.linalg.eigvalsh(v["inertias"][iname])
        k = np.sqrt(np.maximum(eig, 0.0) / mass)
        if np.any(k < lo) or np.any(k > hi):
            raise InvalidValueError(source, f"inertias.{iname}", _brief(data["inertias"][iname]),
                                    f"principal moments {[float(f'{e:.4g}') for e in eig]} kg*m^2 of a "
                                    f"{mass:g} kg body (masses.{mname}) give radii of gyration "
                                    f"{[float(f'{x:.3g}') for x in k]} m; a real body's lie within {lo:g} .. {hi:g} m")


def _mirror(hp: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    return {k: v * np.array([1.0, -1.0, 1.0]) for k, v in hp.items()}


def vehicle_from_dict(data: dict[str, Any], source: str = "<memory>", base_dir: Path | str = ".") -> Vehicle:
    """Validate a vehicle given as a nested dict (as parsed from TOML).

    Raises a subclass of :class:`~offhighway.errors.InputError` naming ``source``, the dotted
    field and the value (abbreviated when too long for one line)."""
    try:
        return _vehicle_from_dict(data, source, base_dir)
    except InputError as exc:
        shown = _brief(exc.value)
        if shown is exc.value:
            raise
        try:
            short = type(exc)(exc.source, exc.field, shown, exc.reason)
        except TypeError:                         # a subclass with its own signature: keep it
            raise exc from None
        raise short from exc


def _vehicle_from_dict(data: dict[str, Any], source: str, base_dir: Path | str) -> Vehicle:
    if not isinstance(data, dict):
        raise InvalidValueError(source, "", data, "a vehicle file is a TOML document of tables")
    file_data = dict(data)              # what the vehicle keeps as its file data: [units] included
    data = dict(data)
    units = data.pop("units", {})
    if not isinstance(units, dict):
        raise InvalidValueError(source, "units", units, "expected a table [units]")
    rd = _Reader(source, Path(base_dir), units)
    v = rd.table("", data, SCHEMA)
    m, g = v["masses"], v["geometry"]
    fs = v["front_suspension"]
    _check_gyration(source, data, v)

    if g["seat_point"] is None:          # on the chassis: from the bare sprung body, not the loaded one
        g["seat_point"] = np.array([-g["w"] + 0.65, 0.0, g["h_cog"] + 0.9])
    if not g["w_f"] < g["w"]:
        raise InvalidValueError(source, "geometry.w_f", data["geometry"]["w_f"],
                                f"the sprung-mass CoG must lie between the axles: 0 < w_f < w = {g['w']}")
    bare_sprung = Body("sprung", m["m_sp"], v["inertias"]["I_sp"], np.array([-g["w_f"], 0.0, g["h_cog"]]))
    added = _added_masses(rd, v["added_masses"])
    from .changes import tire_coefficients
    coefficients = tire_coefficients(v["tire"], source)
    if added:
        _combine_added_masses(rd, data["added_masses"], added, bare_sprung, v)
    if not fs["travel_min"] < 0.0 < fs["travel_max"]:
        raise InvalidValueError(source, "front_suspension.travel_min",
                                data["front_suspension"].get("travel_min"),
                                "need travel_min < 0 < travel_max (rebound negative, bump positive)")

    stype = fs["type"]
    version = v["meta"]["schema_version"]
    if version not in (1, 2):
        raise InvalidValueError(source, "meta.schema_version", data.get("meta", {}).get("schema_version"),
                                "this offhighway reads vehicle files of schema version 1 or 2")
    mount = fs["damper_mount"]
    if stype == "double_wishbone" and mount is None:
        mount = "lower_wishbone" if version == 1 else "spindle"
    elif mount is None:
        mount = "spindle"
    elif stype != "double_wishbone" and mount != "spindle":
        raise InvalidValueError(source, "front_suspension.damper_mount", mount,
                                f"a {stype} strut's lower point R1 is on the upright: 'spindle' (or leave it out)")
    hp = _read_hardpoints(rd, "front_suspension.hardpoints", fs["hardpoints"], stype)
    if fs["hardpoints_right"] is None:
        hp_r = _mirror(hp)
    else:
        hp_r = _read_hardpoints(rd, "front_suspension.hardpoints_right", fs["hardpoints_right"], stype)
    _check_hardpoints(rd, "front_suspension.hardpoints", hp, "left", stype)
    _check_hardpoints(rd, "front_suspension.hardpoints_right", hp_r, "right", stype)
    track_hp = float(hp["A"][1] - hp_r["A"][1])
    if abs(track_hp - g["track_f"]) > 1e-3:
        raise GeometryError(source, "geometry.track_f", data["geometry"]["track_f"],
                            f"disagrees with the hardpoints: A(left).y - A(right).y = {track_hp:.4f} m")

    design_length = float(np.linalg.norm(hp["R2"] - hp["R1"]))
    spring = _spring(rd, fs["spring"], design_length, data)
    damper = _damper(rd, fs["damper"], data)
    # the strut's design state at the stand-in spring's force; the vehicle's own static load is
    # checked once the vehicle is built (check_strut_load)
    strut = _strut(rd, fs["strut"], float(spring.force(design_length)))
    from ..suspension.end_stops import end_stops_from
    stops = end_stops_from(fs["end_stops"], fs["travel_min"], fs["travel_max"], source)

    st = v["steering"]
    axis = np.asarray(st["axis"], dtype=float)
    n = float(np.linalg.norm(axis))
    if not n > 1e-9 or not np.all(np.isfinite(axis)):
        raise InvalidValueError(source, "steering.axis", axis.tolist(), "must be a non-zero direction")
    _check_assembles(rd, "front_suspension.hardpoints", hp, "left", stype, axis / n, mount)
    _check_assembles(rd, "front_suspension.hardpoints_right", hp_r, "right", stype, axis / n, mount)

    bodies = _bodies(v, hp, g, data)
    veh = Vehicle(
        name=v["meta"]["name"], description=v["meta"]["description"], source=source,
        masses=dict(m), geometry=dict(g), bodies=bodies,
        front_suspension=FrontSuspension(stype, hp, hp_r, fs["travel_min"], fs["travel_max"], spring, damper,
                                         strut, stops, mount),
        steering=Steering(st["stroke"], axis / n),
        drive=Drive(**v["drive"]),
        tire_files={axle: v["tires"][axle] for axle in ("front", "rear")},
        rear_wheel_center_z=v["rear_axle"]["wheel_center_z"],
        raw=file_data,
        tire_pressures={axle: v["tires"][f"{axle}_pressure"] for axle in ("front", "rear")},
        added_masses=added, bare_sprung=bare_sprung, base_dir=Path(base_dir),
        tire_coefficients=coefficients,
    )
    _check_tires(veh)
    if strut is not None:
        from .strut_load import check_strut_load
        check_strut_load(veh)
    return veh


def _added_masses(rd: _Reader, raw: Any) -> tuple[AddedMass, ...]:
    """The file's ``[[added_masses]]`` (None or absent: none), each entry read against
    :data:`~offhighway.vehicle.schema.ADDED_MASS_FIELDS` (units as any key's), on the centre plane
    (y = 0), with principal moments that a real body can have, under unique names."""
    if raw is None:
        return ()
    if not isinstance(raw, list) or not all(isinstance(e, dict) for e in raw):
        raise InvalidValueError(rd.source, "added_masses", _brief(raw),
                                "expected an array of tables [[added_masses]] (name, mass, position, inertia)")
    if len(raw) > MAX_ADDED_MASSES:
        raise InvalidValueError(rd.source, "added_masses", _brief(raw),
                                f"{len(raw)} entries: at most {MAX_ADDED_MASSES}")
    out, names = [], {}
    for i, entry in enumerate(raw):
        dotted = f"added_masses[{i}]"
        e = rd.table(dotted, entry, ADDED_MASS_FIELDS)
        name = f"mass {i + 1}" if e["name"] is None else e["name"].strip()
        if not name:
            raise InvalidValueError(rd.source, f"{dotted}.name", entry.get("name"), "expected a non-empty name")
        if name in names:
            raise InvalidValueError(rd.source, f"{dotted}.name", name,
                                    f"names must be unique (added_masses[{names[name]}] has it)")
        names[name] = i
        pos = e["position"]
        if pos[1] != 0.0:
            raise InvalidValueError(rd.source, f"{dotted}.position", _brief(entry["position"]),
                                    "y must be 0: both models and the static equilibrium take the sprung CoG on "
                                    "the centre plane, so a mass off it cannot be placed")
        moments = np.sort(np.asarray(e["inertia"], dtype=float))
        if moments[0] + moments[1] < moments[2] * (1 - 1e-9):
            raise InvalidValueError(rd.source, f"{dotted}.inertia", _brief(entry.get("inertia")),
                                    "principal moments violate the triangle inequality I1 + I2 >= I3 "
                                    "(no real body has them)")
        out.append(AddedMass(name, float(e["mass"]), tuple(float(x) for x in pos),
                             tuple(float(x) for x in e["inertia"])))
    return tuple(out)


def _combine_added_masses(rd: _Reader, raw: Any, added: tuple[AddedMass, ...], bare: Body, v: dict) -> None:
    """Put the combined sprung body (:func:`~offhighway.vehicle.masses.combined_body`) into the read
    values ``v`` (``masses.m_sp``, ``geometry.w_f``, ``geometry.h_cog``, ``inertias.I_sp``): what
    every model and the equilibrium read.  Its CoG must lie between the axles and above ground."""
    m, c, inertia = combined_body(bare.mass, bare.cog, bare.inertia, added)
    g = v["geometry"]
    w_f, h_cog = float(-c[0]), float(c[2])
    if not 0.0 < w_f < g["w"]:
        raise InvalidValueError(rd.source, "added_masses", _brief(raw),
                                f"the loaded sprung CoG lies {w_f:.4g} m behind the front axle: it must lie "
                                f"between the axles (0 < w_f < w = {g['w']:g} m)")
    h_lo = SCHEMA["geometry"]["h_cog"].low
    if not h_cog >= h_lo:
        raise InvalidValueError(rd.source, "added_masses", _brief(raw),
                                f"the loaded sprung CoG is {h_cog:.4g} m above the ground: at least {h_lo:g} m")
    v["masses"]["m_sp"], g["w_f"], g["h_cog"] = float(m), w_f, h_cog
    v["inertias"]["I_sp"] = inertia


def _strut(rd: _Reader, raw: Any, static_force: float):
    """The ``[front_suspension.strut]`` table (None if absent), its design state at the force the
    stand-in spring carries at the design length [N] (values in SI or strings with units)."""
    if raw is None:
        return None
    dotted = "front_suspension.strut"
    if not isinstance(raw, dict):
        raise InvalidValueError(rd.source, dotted, raw, "expected a table [front_suspension.strut]")
    from ..suspension.strut_types import strut_from_table     # the law by its type (a registry)
    return strut_from_table(raw, static_force, rd.base_dir, source=rd.source, prefix=dotted, check_load=False)


def _spring(rd: _Reader, s: dict[str, Any], design_length: float, data: dict) -> Spring:
    src = rd.source
    if s["type"] == "linear":
        for key in ("rate", "force_at_design"):
            if s[key] is None:
                raise MissingFieldError(src, f"front_suspension.spring.{key}", None,
                                        "required for a linear spring (type = 'linear')")
        return Spring("linear", design_length, rate=s["rate"], force_at_design=s["force_at_design"])
    for key in ("length", "force"):
        if s[key] is None:
            raise MissingFieldError(src, f"front_suspension.spring.{key}", None,
                                    "required for a table spring (type = 'table')")
    if len(s["length"]) != len(s["force"]):
        raise InvalidValueError(src, "front_suspension.spring.force", data["front_suspension"]["spring"]["force"],
                                f"needs as many values as spring.length ({len(s['length'])})")
    if np.any(np.diff(s["force"]) >= 0):
        raise InvalidValueError(src, "front_suspension.spring.force", data["front_suspension"]["spring"]["force"],
                                "compression force must decrease strictly as the spring lengthens")
    return Spring("table", design_length, table_length=s["length"], table_force=s["force"])


def _damper(rd: _Reader, d: dict[str, Any], data: dict) -> Damper:
    src = rd.source
    if d["type"] == "linear":
        if d["coefficient"] is None:
            raise MissingFieldError(src, "front_suspension.damper.coefficient", None,
                                    "required for a linear damper (type = 'linear')")
        return Damper("linear", coefficient=d["coefficient"])
    for key in ("velocity", "force"):
        if d[key] is None:
            raise MissingFieldError(src, f"front_suspension.damper.{key}", None,
                                    "required for a table damper (type = 'table')")
    vel, force = d["velocity"], d["force"]
    if len(vel) != len(force):
        raise InvalidValueError(src, "front_suspension.damper.force", data["front_suspension"]["damper"]["force"],
                                f"needs as many values as damper.velocity ({len(vel)})")
    if np.any(vel * force < 0):
        raise InvalidValueError(src, "front_suspension.damper.force", data["front_suspension"]["damper"]["force"],
                                "a damper dissipates: force must have the sign of velocity (rebound +)")
    return Damper("table", table_velocity=vel, table_force=force)


def _bodies(v: dict[str, Any], hp: dict[str, np.ndarray], g: dict[str, float], data: dict) -> dict[str, Body]:
    """Bodies of the left side (and the centre ones) with their CoGs in the chassis frame."""
    cogs = v["cogs"]
    hp_cog = template_class(v["front_suspension"]["type"]).body_cogs(hp)   # CoGs set by the linkage
    default_cog = {
        "sprung": np.array([-g["w_f"], 0.0, g["h_cog"]]),
        "axle": np.array([g["x_axle_cog"], 0.0, g["z_axle_cog"]]),
        "wheel_f": hp_cog["wheel_f"],
        "wheel_r": np.array([-g["w"], g["track_r"] / 2, v["rear_axle"]["wheel_center_z"]]),
        "strut_f": hp_cog["strut_f"],
        "strut_r": np.array([-g["w"], g["track_r"] / 2, v["rear_axle"]["wheel_center_z"]]),
        "wishbone_up": hp_cog["wishbone_up"],
        "wishbone_low": hp_cog["wishbone_low"],
        "steer_link": hp_cog["steer_link"],
        "steer_cyl": np.array([hp["N"][0], 0.0, hp["N"][2]]),
    }
    out = {}
    for body, mname in BODY_MASS_NAMES.items():
        cog = cogs.get(body) if body in cogs else None
        out[body] = Body(body, v["masses"][mname], v["inertias"][f"I_{mname[2:]}"],
                         np.asarray(default_cog[body] if cog is None else cog, dtype=float))
    return out


#: tyre files that passed :func:`_check_tires`, by (absolute path, BLAKE2 digest of the bytes): a
#: vehicle variant re-validated from the same files does not parse them again
_TIRES_CHECKED: set[tuple[str, bytes]] = set()
_TIRES_CHECKED_KEPT = 64


def _tire_file_stamp(path) -> tuple[str, bytes] | None:
    """(absolute path, digest of its content) of a tyre file, None if it cannot be read (the
    parser then reports why)."""
    try:
        with open(path, "rb") as fh:
            digest = hashlib.blake2b(fh.read(), digest_size=20).digest()
    except (OSError, TypeError, ValueError):
        return None
    return (os.path.abspath(os.fspath(path)), digest)


def _check_tires(veh: Vehicle) -> None:
    """Each tyre file must be a tyre property file whose parameters of
    :data:`~offhighway.vehicle.schema.TIRE_PARAMETER_RANGES` lie in their ranges.  Its errors
    name the vehicle file and field as well as the tyre file:
    ``vehicle.toml: tires.front = 'x.tir': x.tir: line 3: ...``."""
    raw_tires = veh.raw.get("tires", {}) if isinstance(veh.raw, dict) else {}
    for axle, path in veh.tire_files.items():
        stamp = _tire_file_stamp(path)
        if stamp is not None and stamp in _TIRES_CHECKED:
            continue
        field, raw = f"tires.{axle}", _brief(raw_tires.get(axle, str(path)))
        try:
            _check_tire_file(path)
        except InputError as exc:
            try:
                err = type(exc)(veh.source, field, raw, _cut(str(exc)))
            except TypeError:
                err = FileFormatError(veh.source, field, raw, _cut(str(exc)))
            raise err from exc
        except OffhighwayError as exc:
            raise FileFormatError(veh.source, field, raw, _cut(str(exc))) from exc
        except OSError as exc:                    # the file went away or became unreadable since the check
            raise FileFormatError(veh.source, field, raw, f"cannot read tyre property file ({_why(exc)})") from None
        if stamp is not None:
            if len(_TIRES_CHECKED) >= _TIRES_CHECKED_KEPT:
                _TIRES_CHECKED.clear()
            _TIRES_CHECKED.add(stamp)
    from ..tire import load_tire
    for axle in veh.tire_coefficients:            # the changed tyre must be a valid one (its error names the key)
        veh.tire(axle)
    for axle, pressure in veh.tire_pressures.items():
        if pressure is None:
            continue
        field = f"tires.{axle}_pressure"
        if load_tire(veh.tire_files[axle]).mf_version == 52:
            raise InvalidValueError(veh.source, field, pressure,
                                    f"needs an MF 6.x tyre file (FITTYP 61/62); tires.{axle} is MF 5.2, "
                                    "whose equations have no inflation pressure")
        try:
            veh.tire(axle)
        except InputError as exc:
            raise InvalidValueError(veh.source, field, pressure, _cut(str(exc))) from exc


def _check_tire_file(path) -> None:
    """Read the tyre property file ``path``; its parameters the models need at once must lie in
    their physical ranges (errors name the tyre file and its line)."""
    from ..tire.tir import read_tir
    tir = read_tir(path)
    for name, (lo, hi, unit) in TIRE_PARAMETER_RANGES.items():
        val = tir.get_si(name, required=True)
        if not (math.isfinite(val) and lo <= val <= hi):
            raise InvalidValueError(path, f"line {tir.line_of(name)}: {name}", val,
                                    f"must lie within {lo:g} .. {hi:g} {unit} (SI)")
