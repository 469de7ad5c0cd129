"""The vehicle file's schema reader: a TOML tree walked against :data:`~offhighway.vehicle.schema.SCHEMA`
(:class:`_Reader`: units by the file's ``[units]`` or a value's own, every value checked against its
range), the file's text read bounded, and the one-line messages (a value too long to show whole is
abbreviated).  Inside, everything is SI.  The public entry points are in
:mod:`offhighway.vehicle.loader`."""

from __future__ import annotations

import codecs
import difflib
import json
import math
import numbers
import re
import reprlib
import stat
from pathlib import Path
from typing import Any, Iterable

import numpy as np

from ..errors import FileFormatError, InvalidValueError, MissingFieldError, UnitError, UnknownFieldError
from ..fileio import read_input_bytes
from ..units import ANGLE, DIMENSIONLESS, Dim, FORCE, LENGTH, MASS, POWER, TIME, Unit, dim_name, parse_unit
from .schema import Field, MAX_FILE_BYTES, MAX_TABLE_POINTS, REQUIRED, range_text, si_unit


#: base quantities a file's [units] section may set, with their dimension and SI unit
BASE_QUANTITIES: dict[str, tuple[Dim, str]] = {
    "length": (LENGTH, "m"),
    "mass": (MASS, "kg"),
    "time": (TIME, "s"),
    "angle": (ANGLE, "rad"),
    "force": (FORCE, "N"),
    "power": (POWER, "W"),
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


def _read_text(p: Path) -> str:
    """The text of the vehicle file ``p``: a regular file of at most ``MAX_FILE_BYTES``, UTF-8
    (a UTF-8 byte-order mark is dropped); anything else is a :class:`FileFormatError`."""
    raw = read_input_bytes(p, "vehicle file", MAX_FILE_BYTES)
    if raw.startswith((codecs.BOM_UTF16_LE, codecs.BOM_UTF16_BE)):
        raise FileFormatError(p, "encoding", "UTF-16", "a vehicle file is UTF-8 text: save it as UTF-8")
    if raw.startswith(codecs.BOM_UTF8):
        raw = raw[len(codecs.BOM_UTF8) :]
    try:
        return raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = raw.count(b"\n", 0, exc.start) + 1
        raise FileFormatError(
            p,
            f"line {line}",
            raw[exc.start : exc.start + 4],
            f"not UTF-8 text (byte {exc.start}): a vehicle file is UTF-8, save it as UTF-8",
        ) from None


class _Reader:
    """Walks the TOML tree against the schema, converting units and checking values."""

    def __init__(self, source: str, base_dir: Path, units: dict[str, Any]):
        self.source = source
        self.base_dir = base_dir
        self.symbols: dict[str, tuple[float, Dim]] = {}
        self._units: dict[str, tuple[float, Dim]] = {}  # parsed field units (the symbols are fixed)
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
                raise UnitError(
                    source,
                    f"units.{q}",
                    _brief(expr),
                    f"not a unit of {q}: it has dimension {dim_name(u.dim)}, {q} needs {si}",
                )
            # keeps every key's unit, a power <= 3 of these, a finite non-zero factor
            if not BASE_FACTOR_RANGE[0] <= u.factor <= BASE_FACTOR_RANGE[1]:
                raise UnitError(
                    source,
                    f"units.{q}",
                    _brief(expr),
                    f"1 {expr} = {u.factor:g} {si}: a unit of {q} is between "
                    f"{BASE_FACTOR_RANGE[0]:g} and {BASE_FACTOR_RANGE[1]:g} {si}",
                )
            self.symbols[q] = (u.factor, dim)

    def _parse(self, expr: str, dotted: str, value: Any) -> Unit:
        try:
            return parse_unit(expr)
        except KeyError as exc:
            raise UnitError(
                self.source, dotted, _brief(value), f"unknown unit symbol {_brief(exc.args[0])!r}"
            ) from None
        except ValueError as exc:
            raise UnitError(self.source, dotted, _brief(value), str(exc)) from None

    def _field_unit(self, spec: Field) -> tuple[float, Dim]:
        if not spec.unit:
            return 1.0, DIMENSIONLESS
        hit = self._units.get(spec.unit)
        if hit is None:
            try:
                u = parse_unit(spec.unit, self.symbols)
            except ValueError as exc:  # cannot happen with base factors in BASE_FACTOR_RANGE
                raise UnitError(self.source, "units", None, f"the unit of {spec.unit!r}: {exc}") from None
            hit = self._units[spec.unit] = (u.factor, u.dim)
        return hit

    def scalar(self, dotted: str, raw: Any, spec: Field) -> float:
        """The number ``raw`` (a TOML number, or a string with its unit) in SI, checked."""
        factor, dim = self._field_unit(spec)
        if isinstance(raw, (bool, np.bool_)):  # TOML true is a Python bool, i.e. an int
            raise InvalidValueError(self.source, dotted, raw, "expected a number, not true/false")
        if isinstance(raw, numbers.Real):
            try:
                value = float(raw) * factor
            except OverflowError:  # an integer beyond the float range
                raise InvalidValueError(
                    self.source,
                    dotted,
                    _brief(raw),
                    f"too large a number to read{_range_hint(spec, ': the physical range is ')}",
                ) from None
        elif isinstance(raw, str):
            if len(raw) > MAX_VALUE_CHARS:
                raise InvalidValueError(
                    self.source,
                    dotted,
                    _brief(raw),
                    f"expected a number with an optional unit, at most {MAX_VALUE_CHARS} characters: '2.7 m'",
                )
            m = _VALUE_WITH_UNIT.match(raw)
            if not m:
                raise InvalidValueError(self.source, dotted, raw, "expected a number, optionally with a unit: '2.7 m'")
            number, unit = float(m.group(1)), m.group(2)
            if not unit:
                value = number * factor
            else:
                u = self._parse(unit, dotted, raw)
                if u.dim != dim:
                    raise UnitError(
                        self.source,
                        dotted,
                        raw,
                        f"unit {unit!r} has dimension {dim_name(u.dim)}; this field needs {dim_name(dim)}",
                    )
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
            raise InvalidValueError(
                self.source, dotted, _brief(raw), f"must be a finite number (not NaN or inf){_range_hint(spec)}"
            )
        if check == "positive" and not value > 0:
            raise InvalidValueError(self.source, dotted, raw, f"must be > 0{_range_hint(spec)}")
        if check == "nonnegative" and not value >= 0:
            raise InvalidValueError(self.source, dotted, raw, f"must be >= 0{_range_hint(spec)}")
        if check == "fraction" and not 0.0 <= value <= 1.0:
            raise InvalidValueError(self.source, dotted, raw, "must be within [0, 1]")
        if (spec.low is not None and value < spec.low) or (spec.high is not None and value > spec.high):
            si = (
                ""
                if isinstance(raw, (int, float)) and float(raw) == value
                else f" ({value:g} {si_unit(spec.unit)} in SI)"
            )
            raise InvalidValueError(
                self.source, dotted, _brief(raw), f"outside the physical range {range_text(spec)}{si}"
            )

    def array(self, dotted: str, raw: Any, spec: Field, length: int | None = None) -> np.ndarray:
        """A list of numbers (``length`` of them if given, at most ``MAX_TABLE_POINTS``) in SI;
        each element is checked against ``spec``'s range."""
        if not isinstance(raw, list):
            raise InvalidValueError(self.source, dotted, _brief(raw), "expected a list of numbers")
        if length is not None and len(raw) != length:
            raise InvalidValueError(self.source, dotted, _brief(raw), f"expected {length} numbers, got {len(raw)}")
        if len(raw) > MAX_TABLE_POINTS:
            raise InvalidValueError(
                self.source, dotted, _brief(raw), f"{len(raw)} values: a table has at most {MAX_TABLE_POINTS} points"
            )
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
            raise InvalidValueError(
                self.source, dotted, _brief(raw), "expected [Ixx, Iyy, Izz] or a 3x3 list of rows [[Ixx,Ixy,Ixz],...]"
            )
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
        except (OSError, ValueError) as exc:  # e.g. 'File name too long'
            raise InvalidValueError(self.source, dotted, _brief(raw), f"cannot open the file ({_why(exc)})") from None
        if stat.S_ISDIR(st.st_mode):
            raise InvalidValueError(self.source, dotted, _brief(raw), f"is a directory, not a file: {_brief(str(p))}")
        if not stat.S_ISREG(st.st_mode):
            raise InvalidValueError(self.source, dotted, _brief(raw), f"not a regular file: {_brief(str(p))}")
        if st.st_size > MAX_FILE_BYTES:
            raise InvalidValueError(
                self.source, dotted, _brief(raw), f"{st.st_size} bytes: larger than {MAX_FILE_BYTES // 1024**2} MiB"
            )
        try:
            return p.resolve()
        except (OSError, RuntimeError):  # RuntimeError: a symlink loop (Python < 3.13)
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
        key = '"' + "".join(c if c.isprintable() and c not in '"\\' else json.dumps(c)[1:-1] for c in shown) + '"'
    return f"{dotted}.{key}" if dotted else key


def _range_hint(spec: Field, lead: str = " within ") -> str:
    """``' within 100 .. 1e+05 kg'`` for a field with a physical range, else ``''``."""
    return "" if spec.low is None and spec.high is None else f"{lead}{range_text(spec)}"


def _suggest(key: str, schema: Iterable[str]) -> str:
    if len(key) > 2 * _MAX_KEY_CHARS:  # difflib is quadratic in the key's length
        return f"unknown key. Valid keys here: {', '.join(schema)}"
    close = difflib.get_close_matches(key, list(schema), n=1)
    hint = f"; did you mean {close[0]!r}?" if close else ""
    return f"unknown key{hint} Valid keys here: {', '.join(schema)}"


def _check_inertia(source: str, dotted: str, raw: Any, t: np.ndarray) -> None:
    if not np.allclose(t, t.T, rtol=1e-9, atol=1e-9):
        raise InvalidValueError(source, dotted, raw, "inertia tensor must be symmetric")
    eig = np.linalg.eigvalsh(t)
    if np.any(eig <= 0):
        raise InvalidValueError(
            source, dotted, raw, f"inertia tensor must be positive definite (principal moments {eig.round(6).tolist()})"
        )
    a, b, c = eig
    if a + b < c * (1 - 1e-9):
        raise InvalidValueError(
            source,
            dotted,
            raw,
            f"principal moments {eig.round(6).tolist()} violate the triangle inequality "
            "I1 + I2 >= I3 (no real body has them)",
        )
