"""Reader for TNO/Adams tyre property files (``.tir``).

The format is a sequence of ``[SECTION]`` headers followed by ``NAME = value``
lines or by tables (``{col1 col2}`` header line, optional, then rows of
numbers).  ``!`` starts a comment line, ``$`` starts a comment anywhere on a
line; strings are quoted with single (or double) quotes.  Section and parameter
names are case-insensitive and stored upper-case.

:func:`read_tir` returns a :class:`TirFile` with the raw values as written and
the ``[UNITS]`` section parsed; :meth:`TirFile.get_si` converts a parameter to
SI using :data:`PARAMETER_UNITS`, the dimension table of the parameters that
carry units (everything else in a Magic Formula file is dimensionless).

Robustness: every bad input ends in an :class:`~offhighway.errors.OffhighwayError` naming the
file, the line and the value -- a path that is not a readable regular file, a file over
:data:`MAX_FILE_BYTES`, binary data (a NUL byte, UTF-16), a value that is not a number or a
string, a number that overflows a double (``1e400``) or does so after the ``[UNITS]``
conversion, a table row that is not numeric or has the wrong number of columns, a parameter
given twice in a section with different values.  Text is read as UTF-8 (a byte-order mark is
skipped); a file that is not valid UTF-8 is read as latin-1: Windows tools write comments
such as ``°`` or ``µ`` that way, names and numbers are ASCII in either encoding, and every
byte maps to one character, so the line numbers stay right.
"""

from __future__ import annotations

import math
import os
import re
import warnings
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ..errors import FileFormatError, InvalidValueError, MissingFieldError, UnitError
from ..fileio import read_input_bytes

#: largest ``.tir`` file read [bytes] (a property file is some tens of kB; even long measured
#: tables stay far below); a bigger one is rejected before it is read
MAX_FILE_BYTES = 16 * 1024 * 1024
#: longest value text quoted in an error message [characters]
_QUOTE_MAX = 80

#: file unit names -> factor to SI, per [UNITS] key
UNIT_NAMES: dict[str, dict[str, float]] = {
    "LENGTH": {
        "meter": 1.0,
        "m": 1.0,
        "millimeter": 1e-3,
        "mm": 1e-3,
        "centimeter": 1e-2,
        "cm": 1e-2,
        "kilometer": 1e3,
        "km": 1e3,
        "inch": 0.0254,
        "in": 0.0254,
        "foot": 0.3048,
        "ft": 0.3048,
        "mile": 1609.344,
    },
    "FORCE": {
        "newton": 1.0,
        "n": 1.0,
        "kilonewton": 1e3,
        "kn": 1e3,
        "pound_force": 4.4482216152605,
        "lbf": 4.4482216152605,
        "kilogram_force": 9.80665,
        "kgf": 9.80665,
        "dyne": 1e-5,
        "ounce_force": 0.27801385095378,
    },
    "ANGLE": {
        "radians": 1.0,
        "radian": 1.0,
        "rad": 1.0,
        "degrees": math.pi / 180,
        "degree": math.pi / 180,
        "deg": math.pi / 180,
    },
    "MASS": {
        "kg": 1.0,
        "kilogram": 1.0,
        "gram": 1e-3,
        "g": 1e-3,
        "pound_mass": 0.45359237,
        "lbm": 0.45359237,
        "slug": 14.593902937,
        "tonne": 1e3,
        "ton": 1e3,
    },
    "TIME": {
        "second": 1.0,
        "s": 1.0,
        "sec": 1.0,
        "millisecond": 1e-3,
        "ms": 1e-3,
        "minute": 60.0,
        "min": 60.0,
        "hour": 3600.0,
        "h": 3600.0,
    },
    # MF 6.x inflation pressure; a file without it states pressures in FORCE/LENGTH^2 (pascal in SI)
    "PRESSURE": {
        "pascal": 1.0,
        "pa": 1.0,
        "kilopascal": 1e3,
        "kpa": 1e3,
        "megapascal": 1e6,
        "mpa": 1e6,
        "bar": 1e5,
        "psi": 6894.757293168,
        "n/m2": 1.0,
        "n/m^2": 1.0,
    },
}
#: [UNITS] keys with no default of 1 when absent: derived from the others (PRESSURE: FORCE/LENGTH^2)
_DERIVED_UNITS = {"PRESSURE": {"FORCE": 1, "LENGTH": -2}}

#: dimension of parameters that are not dimensionless, as exponents of the
#: [UNITS] base quantities (LENGTH, FORCE, ANGLE, MASS, TIME).
PARAMETER_UNITS: dict[str, dict[str, int]] = {
    # [MODEL]
    "LONGVL": {"LENGTH": 1, "TIME": -1},
    "VXLOW": {"LENGTH": 1, "TIME": -1},
    # [DIMENSION]
    "UNLOADED_RADIUS": {"LENGTH": 1},
    "WIDTH": {"LENGTH": 1},
    "RIM_RADIUS": {"LENGTH": 1},
    "RIM_WIDTH": {"LENGTH": 1},
    # [VERTICAL]
    "VERTICAL_STIFFNESS": {"FORCE": 1, "LENGTH": -1},
    "VERTICAL_DAMPING": {"FORCE": 1, "TIME": 1, "LENGTH": -1},
    "FNOMIN": {"FORCE": 1},
    "BOTTOM_OFFST": {"LENGTH": 1},
    "BOTTOM_STIFF": {"FORCE": 1, "LENGTH": -1},
    "Q_RE0": {},
    "Q_V1": {},
    "Q_V2": {},
    # ranges
    "FZMIN": {"FORCE": 1},
    "FZMAX": {"FORCE": 1},
    "ALPMIN": {"ANGLE": 1},
    "ALPMAX": {"ANGLE": 1},
    "CAMMIN": {"ANGLE": 1},
    "CAMMAX": {"ANGLE": 1},
    # [INERTIA] / belt
    "MASS": {"MASS": 1},
    "MBELT": {"MASS": 1},
    "IXX": {"MASS": 1, "LENGTH": 2},
    "IYY": {"MASS": 1, "LENGTH": 2},
    # MF-Swift style contact (lengths); ELLIPS_* and Q_A* are relative to R0 (dimensionless)
    "ELLIPS_MAX_STEP": {"LENGTH": 1},
    # MF 6.x [OPERATING_CONDITIONS], [INFLATION_PRESSURE_RANGE], [STRUCTURAL]
    "INFLPRES": {"PRESSURE": 1},
    "NOMPRES": {"PRESSURE": 1},
    "PRESMIN": {"PRESSURE": 1},
    "PRESMAX": {"PRESSURE": 1},
    "LONGITUDINAL_STIFFNESS": {"FORCE": 1, "LENGTH": -1},
    "LATERAL_STIFFNESS": {"FORCE": 1, "LENGTH": -1},
}

#: column dimensions of the known tables
TABLE_UNITS: dict[str, dict[str, dict[str, int]]] = {
    "DEFLECTION_LOAD_CURVE": {"pen": {"LENGTH": 1}, "fz": {"FORCE": 1}},
    "BOTTOMING_CURVE": {"pen": {"LENGTH": 1}, "fz": {"FORCE": 1}},
}


@dataclass
class TirTable:
    """A numeric table of a section, e.g. ``[DEFLECTION_LOAD_CURVE]`` ``{pen fz}``.

    ``columns`` are the header names (lower-case) when the file gives a header
    line, else ``None``; ``rows`` is a list of rows of floats as written (not
    converted to SI; :meth:`TirFile.table_si` converts known tables).
    """

    section: str
    columns: list[str] | None
    rows: list[list[float]]
    line: int
    #: file line of each row (for error messages)
    row_lines: list[int] = field(default_factory=list)


@dataclass
class TirFile:
    """A parsed ``.tir`` file: ``sections[NAME][PARAM] -> value`` (raw, as written)."""

    path: str
    sections: dict[str, dict[str, Any]] = field(default_factory=dict)
    tables: dict[str, TirTable] = field(default_factory=dict)
    lines: dict[tuple[str, str], int] = field(default_factory=dict)
    units: dict[str, float] = field(default_factory=dict)

    # ------------------------------------------------------------------ access
    def find(self, name: str) -> tuple[str, Any] | None:
        """(section, raw value) of parameter ``name`` in whichever section holds it; ``[UNITS]``
        is not searched (its ``MASS = 'kg'`` is a unit, not the ``[INERTIA]`` mass: units are
        in :attr:`units` and ``sections["UNITS"]``)."""
        key = name.upper()
        for sec, params in self.sections.items():
            if sec != "UNITS" and key in params:
                return sec, params[key]
        return None

    def where(self, name: str) -> str:
        """``"line N: NAME"`` of parameter ``name`` for messages (``"NAME"`` when not in the file)."""
        key = name.upper()
        hit = self.find(key)
        line = None if hit is None else self.lines.get((hit[0], key))
        return f"line {line}: {key}" if line else key

    def has(self, name: str) -> bool:
        return self.find(name) is not None

    def get(self, name: str, default: Any = None) -> Any:
        """Raw value of ``name`` (as written in the file's units), or ``default``."""
        hit = self.find(name)
        return default if hit is None else hit[1]

    def unit_factor(self, name: str) -> float:
        """Factor converting parameter ``name`` from file units to SI."""
        dims = PARAMETER_UNITS.get(name.upper(), {})
        f = 1.0
        for base, power in dims.items():
            f *= self.units.get(base, 1.0) ** power
        return f

    def get_si(self, name: str, default: Any = None, *, required: bool = False) -> Any:
        """Value of ``name`` converted to SI (numbers only); ``default`` is already SI.  A string
        raises :class:`~offhighway.errors.FileFormatError`, a value that is not finite (or
        overflows in the ``[UNITS]`` conversion) :class:`~offhighway.errors.InvalidValueError`."""
        hit = self.find(name)
        if hit is None:
            if required:
                raise MissingFieldError(
                    self.path, name.upper(), None, "required parameter missing from the tyre property file"
                )
            return default
        sec, value = hit
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise FileFormatError(self.path, self.where(name), value, "expected a number")
        if not math.isfinite(value):
            raise InvalidValueError(self.path, self.where(name), value, "must be a finite number")
        factor = self.unit_factor(name)
        si = float(value) * factor
        if not math.isfinite(si):
            raise InvalidValueError(
                self.path,
                self.where(name),
                value,
                f"overflows to {si} after the [UNITS] conversion to SI (factor {factor:g})",
            )
        return si

    def line_of(self, name: str) -> int | None:
        hit = self.find(name)
        if hit is None:
            return None
        return self.lines.get((hit[0], name.upper()))

    def table_si(self, section: str, column_dims: list[dict[str, int]]) -> list[list[float]] | None:
        """Rows of table ``section`` with column ``i`` converted by ``column_dims[i]``."""
        tab = self.tables.get(section.upper())
        if tab is None:
            return None
        factors = []
        for dims in column_dims:
            f = 1.0
            for base, power in dims.items():
                f *= self.units.get(base, 1.0) ** power
            factors.append(f)
        out = []
        for r_i, row in enumerate(tab.rows):
            line = tab.row_lines[r_i] if r_i < len(tab.row_lines) else None
            where = f"line {line}: [{tab.section}]" if line else f"[{tab.section}] row {r_i + 1}"
            if len(row) < len(factors):
                raise FileFormatError(self.path, where, row, f"expected {len(factors)} columns")
            si = [v * f for v, f in zip(row, factors)] + row[len(factors) :]
            if not all(math.isfinite(v) for v in si):
                raise InvalidValueError(
                    self.path, where, row, "not finite after the [UNITS] conversion to SI (a value overflows)"
                )
            out.append(si)
        return out


#: a number; written so that a failed match backtracks in linear time (a long digit run followed
#: by garbage must not take quadratic time)
_NUMBER = re.compile(r"^[+-]?(?:\d+(?:\.\d*)?|\.\d+)(?:[eEdD][+-]?\d+)?$", re.ASCII)
_ASSIGN = re.compile(r"^([A-Za-z_][A-Za-z0-9_]*)\s*=\s*(.*)$")
_SECTION = re.compile(r"^\[\s*([A-Za-z0-9_]+)\s*\]\s*$")
#: an unquoted word value (some writers omit the quotes: ``TYRESIDE = LEFT``)
_WORD = re.compile(r"^[A-Za-z_][A-Za-z0-9_.\-]*$", re.ASCII)
_LINE_BREAK = re.compile(r"\r\n|\r|\n")


def _quote(text: str) -> str:
    """``text`` shortened for an error message (a garbage line can be megabytes long)."""
    return text if len(text) <= _QUOTE_MAX else text[:_QUOTE_MAX] + "..."


def _strip_comment(line: str) -> str:
    """Remove a ``$`` comment that is not inside quotes."""
    out = []
    quote = None
    for ch in line:
        if quote:
            out.append(ch)
            if ch == quote:
                quote = None
        elif ch in "'\"":
            quote = ch
            out.append(ch)
        elif ch == "$":
            break
        else:
            out.append(ch)
    return "".join(out).strip()


def _number(text: str, path: str, where: str) -> float | None:
    """``text`` as a finite float when it is a Fortran/C style number (``1.5``, ``2e5``,
    ``3.1D-2``), None when it is no number; a number that overflows a double raises."""
    if not _NUMBER.match(text):
        return None
    v = float(text.replace("d", "e").replace("D", "e"))
    if not math.isfinite(v):
        raise InvalidValueError(
            path, where, _quote(text), "number too large for a double (it would be inf); every value must be finite"
        )
    return v


def _parse_value(text: str, path: str, lineno: int, name: str) -> Any:
    t = text.strip()
    where = f"line {lineno}: {name}"
    if not t:
        raise FileFormatError(path, where, text, "missing value after '='")
    if t[0] in "'\"":
        if len(t) < 2 or t[-1] != t[0]:
            raise FileFormatError(path, where, _quote(text), "unterminated quoted string")
        return t[1:-1]
    v = _number(t, path, where)
    if v is not None:
        return v
    if _WORD.match(t):
        return t
    raise FileFormatError(path, where, _quote(text), "expected a number or a quoted string")


def _read_bytes(p: str) -> bytes:
    """The bytes of the tyre property file ``p``: a readable regular file of at most
    :data:`MAX_FILE_BYTES` (:func:`offhighway.fileio.read_input_bytes`)."""
    return read_input_bytes(p, "tyre property file", MAX_FILE_BYTES)


def _decode(p: str, data: bytes) -> str:
    """Text of the file's bytes: UTF-8 (a BOM skipped), else latin-1; binary data raises."""
    if data[:2] in (b"\xff\xfe", b"\xfe\xff"):
        raise FileFormatError(
            p, "line 1", "UTF-16 byte-order mark", "UTF-16 text is not read: save the file as ASCII or UTF-8"
        )
    nul = data.find(b"\x00")
    if nul >= 0:
        line = data.count(b"\n", 0, nul) + 1
        raise FileFormatError(p, f"line {line}", "NUL byte", "binary data: not a text tyre property file")
    try:
        return data.decode("utf-8-sig")
    except UnicodeDecodeError:
        return data.decode("latin-1")


def read_tir(path: str | os.PathLike[str]) -> TirFile:
    """Parse a ``.tir`` file.

    Raises :class:`~offhighway.errors.FileFormatError` naming the file and the
    line for a path that cannot be read (missing, a directory, too large, binary),
    a value that is neither a number nor a quoted string, an assignment outside a
    section, a table row that is not numeric, a parameter given twice with different
    values; :class:`~offhighway.errors.InvalidValueError` for a number that overflows a
    double; and :class:`~offhighway.errors.UnitError` for a unit in ``[UNITS]`` that
    is not known.  Unknown (vendor) sections are kept as they are.
    """
    p = os.fsdecode(os.fspath(path)) if isinstance(path, (os.PathLike, bytes)) else str(path)
    return _parse(p, _decode(p, _read_bytes(p)))


def _parse(p: str, text: str) -> TirFile:
    tir = TirFile(path=p)
    section: str | None = None
    for lineno, raw in enumerate(_LINE_BREAK.split(text), start=1):
        stripped = raw.strip()
        if not stripped or stripped.startswith("!"):
            continue
        line = _strip_comment(stripped)
        if not line:
            continue
        m = _SECTION.match(line)
        if m:
            section = m.group(1).upper()
            tir.sections.setdefault(section, {})
            continue
        if section is None:
            raise FileFormatError(p, f"line {lineno}", _quote(line), "content before the first [SECTION] header")
        m = _ASSIGN.match(line)
        if m:
            name = m.group(1).upper()
            value = _parse_value(m.group(2), p, lineno, name)
            params = tir.sections[section]
            if name in params:
                if params[name] != value:
                    first = tir.lines[(section, name)]
                    raise FileFormatError(
                        p,
                        f"line {lineno}: {name}",
                        value,
                        f"given twice in [{section}] with different values (line {first}: {params[name]!r})",
                    )
                continue  # the same value again: harmless, keep the first line
            params[name] = value
            tir.lines[(section, name)] = lineno
            continue
        if line.startswith("{"):
            if not line.endswith("}"):
                raise FileFormatError(p, f"line {lineno}", _quote(line), "table header must be '{col1 col2 ...}'")
            cols = line[1:-1].split()
            if not cols:
                raise FileFormatError(p, f"line {lineno}", line, "table header names no column")
            tab = tir.tables.get(section)
            if tab is not None and tab.rows:
                raise FileFormatError(p, f"line {lineno}", _quote(line), f"second table header in [{section}]")
            tir.tables[section] = TirTable(section, [c.lower() for c in cols], [], lineno)
            continue
        # a table row
        row = []
        for f in line.split():
            v = _number(f, p, f"line {lineno}")
            if v is None:
                raise FileFormatError(
                    p, f"line {lineno}", _quote(line), f"in [{section}]: expected 'NAME = value' or a row of numbers"
                )
            row.append(v)
        tab = tir.tables.setdefault(section, TirTable(section, None, [], lineno))
        if tab.columns is not None and len(row) != len(tab.columns):
            raise FileFormatError(
                p,
                f"line {lineno}",
                _quote(line),
                f"table row has {len(row)} columns, the header {{{' '.join(tab.columns)}}} names {len(tab.columns)}",
            )
        if tab.rows and len(row) != len(tab.rows[0]):
            raise FileFormatError(
                p,
                f"line {lineno}",
                _quote(line),
                f"table row has {len(row)} columns, earlier rows have {len(tab.rows[0])}",
            )
        tab.rows.append(row)
        tab.row_lines.append(lineno)
    _read_units(tir)
    return tir


_READ_CACHE: dict[tuple[str, bytes], TirFile] = {}
_READ_KEPT = 16


def read_tir_cached(path: str | os.PathLike[str]) -> TirFile:
    """:func:`read_tir`, kept per file path and content (a digest of its bytes: an edited file is
    read again); the same object is returned for the same content, treat it as read-only."""
    import hashlib

    try:
        p = str(Path(path).resolve())
    except (OSError, ValueError, RuntimeError):
        return read_tir(path)  # let the reader name the unreadable path
    data = _read_bytes(p)
    key = (p, hashlib.blake2b(data, digest_size=20).digest())
    hit = _READ_CACHE.pop(key, None)
    if hit is None:
        hit = _parse(p, _decode(p, data))
    _READ_CACHE[key] = hit  # most recently used last
    while len(_READ_CACHE) > _READ_KEPT:
        _READ_CACHE.pop(next(iter(_READ_CACHE)))
    return hit


def _read_units(tir: TirFile) -> None:
    units = tir.sections.get("UNITS", {})
    for base, table in UNIT_NAMES.items():
        value = units.get(base)
        if value is None:
            tir.units[base] = 1.0
            if base in _DERIVED_UNITS:
                for other, power in _DERIVED_UNITS[base].items():
                    tir.units[base] *= tir.units.get(other, 1.0) ** power
            continue
        key = str(value).strip().lower()
        if key not in table:
            line = tir.lines.get(("UNITS", base), "?")
            raise UnitError(
                tir.path, f"line {line}: [UNITS] {base}", value, f"unknown unit; known: {', '.join(sorted(table))}"
            )
        tir.units[base] = table[key]


#: PROPERTY_FILE_FORMAT values evaluated by the Magic Formula 5.2 model (upper-case, '-'/' ' -> '_')
MF52_FORMATS = ("PAC2002", "MF_52", "MF_5.2", "MF52", "MF_05", "MF_5", "MF_50", "MF_5.0", "MF_TYRE_5.2", "MF_TYRE_5")
#: PROPERTY_FILE_FORMAT values of MF 6.1 and 6.2 files -> the version they name
MF6_FORMATS: dict[str, int] = {
    "MF_61": 61,
    "MF_6.1": 61,
    "MF61": 61,
    "MF_TYRE_6.1": 61,
    "MF_62": 62,
    "MF_6.2": 62,
    "MF62": 62,
    "MF_TYRE_6.2": 62,
}
#: PROPERTY_FILE_FORMAT values that name no version (MF-Tyre and ADAMS user-subroutine files): FITTYP decides
GENERIC_FORMATS = ("MF_TYRE", "MFTYRE", "USER", "MF_SWIFT", "MF_SWIFT_6")
#: FITTYP values of MF-Tyre 5.x fits (5: MF-Tyre 5.0, 6: MF-Tyre 5.1/5.2 = PAC2002, 51/52: 5.1/5.2 spelt out)
MF52_FITTYPS = (5, 6, 51, 52)
#: FITTYP values of MF 6.x fits
MF6_FITTYPS = (61, 62)
#: every FITTYP this model evaluates
FITTYPS = MF52_FITTYPS + MF6_FITTYPS
#: names whose presence makes a file an MF 6.x one (an MF 5.2 file giving them is refused)
_MF6_MARKERS = ("PPX1", "PPY1", "PPZ1", "PPX3", "PPY3")


def _field(tir: TirFile, name: str) -> str:
    line = tir.line_of(name)
    return f"line {line}: {name}" if line else name


def check_mf_format(tir: TirFile) -> tuple[str, int]:
    """Check that ``tir`` is a Magic Formula file this model evaluates: ``(label, version)``, the
    version 52 (MF 5.x / PAC2002), 61 or 62 (MF 6.1, 6.2).

    ``PROPERTY_FILE_FORMAT`` (absent: PAC2002) is one of :data:`MF52_FORMATS`, of
    :data:`MF6_FORMATS` or a generic MF-Tyre label (:data:`GENERIC_FORMATS`, ``'USER'``: then
    ``FITTYP`` must say the version); ``FITTYP``, when given, is an integer of :data:`FITTYPS` and
    decides the version where the format names none; where both name one they must agree.  An
    MF 5.x file giving inflation-pressure coefficients (PPX1, PPY1, ...) is refused (set FITTYP 61
    or 62).  Every refusal is a :class:`~offhighway.errors.FileFormatError` naming the file, the
    line, the field and the value.
    """
    fmt_raw = tir.get("PROPERTY_FILE_FORMAT", "PAC2002")
    fmt = str(fmt_raw).strip().upper().replace("-", "_").replace(" ", "_")
    where = _field(tir, "PROPERTY_FILE_FORMAT")
    if not tir.has("PROPERTY_FILE_FORMAT"):
        fmt_version: int | None = None if tir.has("FITTYP") else 52  # FITTYP decides, else PAC2002
    elif fmt in MF52_FORMATS:
        fmt_version = 52
    elif fmt in MF6_FORMATS:
        fmt_version = MF6_FORMATS[fmt]
    elif fmt in GENERIC_FORMATS:
        fmt_version = None
    else:
        known = ", ".join(MF52_FORMATS + tuple(MF6_FORMATS) + GENERIC_FORMATS)
        raise FileFormatError(
            tir.path,
            where,
            fmt_raw,
            f"unsupported tyre model; this reader evaluates Magic Formula 5.x (PAC2002) and 6.1/6.2 ({known})",
        )
    fittyp = tir.get("FITTYP")
    fit_version: int | None = None
    if fittyp is not None:
        fwhere = _field(tir, "FITTYP")
        if not isinstance(fittyp, float) or not math.isfinite(fittyp) or fittyp != int(fittyp):
            raise FileFormatError(tir.path, fwhere, fittyp, "FITTYP must be an integer")
        ft = int(fittyp)
        if ft not in FITTYPS:
            raise FileFormatError(
                tir.path,
                fwhere,
                fittyp,
                f"unknown FITTYP {ft}: MF 5.x / PAC2002 fits have FITTYP {MF52_FITTYPS}, "
                f"MF 6.1 and 6.2 fits {MF6_FITTYPS}",
            )
        fit_version = 52 if ft in MF52_FITTYPS else ft
    if fmt_version is not None and fit_version is not None and fmt_version != fit_version:
        raise FileFormatError(
            tir.path,
            _field(tir, "FITTYP"),
            fittyp,
            f"FITTYP says MF {fit_version / 10:.1f} but PROPERTY_FILE_FORMAT {fmt_raw!r} "
            f"({where}) says MF {fmt_version / 10:.1f}",
        )
    if fit_version is not None:
        version = fit_version
    elif fmt_version is not None:
        version = fmt_version
    else:
        raise FileFormatError(
            tir.path,
            where,
            fmt_raw,
            "this PROPERTY_FILE_FORMAT names no Magic Formula version: give FITTYP "
            f"(MF 5.x: {MF52_FITTYPS}, MF 6.1/6.2: {MF6_FITTYPS})",
        )
    if version == 52:
        for name in _MF6_MARKERS:
            if tir.has(name):
                raise FileFormatError(
                    tir.path,
                    _field(tir, name),
                    tir.get(name),
                    "inflation-pressure coefficients belong to Magic Formula 6.x: this file is "
                    "MF 5.x (PAC2002); set FITTYP = 61 or 62 if it is an MF 6.x fit",
                )
        label = "PAC2002" if fmt == "PAC2002" else fmt
    else:
        label = fmt if fmt in MF6_FORMATS else f"MF_{version}"
    return label, int(version)


def _format_label(tir: TirFile) -> str:
    """The format label of :func:`check_mf_format`: the value of the deprecated name
    ``check_mf52_format`` (MF 5.x and 6.1/6.2 files alike)."""
    return check_mf_format(tir)[0]


def __getattr__(name: str) -> object:
    """The deprecated ``check_mf52_format`` (:func:`check_mf_format` ``(tir)[0]``), with a
    :class:`DeprecationWarning` at each use."""
    if name == "check_mf52_format":
        warnings.warn(
            "offhighway.tire.tir.check_mf52_format is deprecated: use check_mf_format(tir)[0]",
            DeprecationWarning,
            stacklevel=2,
        )
        return _format_label
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
