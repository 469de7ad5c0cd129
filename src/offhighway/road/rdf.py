"""Adams/MSC road data files (``.rdf``), METHOD '2D', ROAD_TYPE 'poly_line'.

File layout honoured::

    [UNITS]        LENGTH = 'meter' | 'mm' | 'millimeter' | 'cm' | 'inch' | 'foot' ...
                   ANGLE  = 'degree(s)' | 'radian(s)'
    [MODEL]        METHOD = '2D'   ROAD_TYPE = 'poly_line'
    [PARAMETERS]   MU (friction scaling), OFFSET (vertical offset, LENGTH units),
                   ROTATION_ANGLE_XY_PLANE (the road's x axis in the inertial XY
                   plane, ANGLE units, positive counter-clockwise about z)
    (XZ_DATA)      rows  X  Z_LEFT  Z_RIGHT  (LENGTH units; one Z column = both tracks)

Comments start with ``!`` or ``$`` (``$`` also starts inline comments).  The road
becomes a :class:`~offhighway.road.tracks.TrackRoad`: the left profile applies
at ``y_road = +track/2``, the right one at ``-track/2`` (linear in between),
height = profile + OFFSET.  Its x extent is the first to the last X.

Checks (each error names the file path as given, the line, the field and the value):
every number finite, X and heights (after OFFSET and the LENGTH unit) within
+-:data:`~offhighway.road.base.MAX_ABS_M`, X strictly increasing, MU finite and >= 0,
ROTATION_ANGLE_XY_PLANE finite.
"""

from __future__ import annotations

import math
import re
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..errors import FileFormatError, InvalidValueError, UnitError
from ..units import ANGLE, LENGTH, Dim, parse_unit
from .base import MAX_ABS_M, RoadExtentError, check_finite_point, read_road_text
from .base import is_number as _isnum
from .tracks import TrackRoad

_ALIASES = {
    "meters": "m",
    "metre": "m",
    "metres": "m",
    "millimeters": "mm",
    "millimetre": "mm",
    "millimetres": "mm",
    "centimeters": "cm",
    "inches": "in",
    "feet": "ft",
    "deg": "deg",
    "degree": "deg",
    "degrees": "deg",
    "rad": "rad",
    "radian": "rad",
    "radians": "rad",
}


def _strip_comment(line: str) -> str:
    s = line.strip()
    if s.startswith("!") or s.startswith("$"):
        return ""
    for mark in ("$", "!"):
        k = s.find(mark)
        if k >= 0:
            s = s[:k]
    return s.strip()


def _unit_factor(path: Path, field: str, text: str, dim: Dim) -> float:
    key = _ALIASES.get(text.strip().lower(), text.strip())
    try:
        u = parse_unit(key)
    except (KeyError, ValueError, ArithmeticError):  # ArithmeticError: a power like mm^-400
        raise UnitError(path, field, text, "unknown unit; use e.g. 'meter', 'mm', 'degree', 'radian'") from None
    if u.dim != dim:
        raise UnitError(path, field, text, "wrong dimension for this field")
    if not (math.isfinite(u.factor) and u.factor > 0):
        raise UnitError(path, field, text, "unit factor is not a finite positive number")
    return u.factor


def read_rdf(path: str | Path) -> tuple[Path, dict[str, dict[str, tuple[int, str]]], dict[str, list[tuple[int, str]]]]:
    """Parse an RDF file into ``(path, sections, blocks)``: ``sections[NAME][KEY] = (line, value text)``
    of the ``[NAME]`` sections, ``blocks[NAME]`` the ``(line, row text)`` of the ``(NAME)`` data blocks
    (as written, units not applied)."""
    p, text = read_road_text(path, "road file", "utf-8")
    lines = text.splitlines()
    sections: dict[str, dict[str, tuple[int, str]]] = {}
    blocks: dict[str, list[tuple[int, str]]] = {}
    current: str | None = None
    block: str | None = None
    for lineno, raw in enumerate(lines, 1):
        s = _strip_comment(raw)
        if not s:
            continue
        m = re.fullmatch(r"\[\s*([A-Za-z_0-9]+)\s*\]", s)
        if m:
            current, block = m.group(1).upper(), None
            sections.setdefault(current, {})
            continue
        m = re.fullmatch(r"\(\s*([A-Za-z_0-9]+)\s*\)", s)
        if m:
            block = m.group(1).upper()
            blocks.setdefault(block, [])
            continue
        m = re.match(r"\{.*\}$", s)
        if m:  # column header of a block
            continue
        if block is not None and "=" not in s:
            blocks[block].append((lineno, s))
            continue
        if "=" in s and current is not None:
            key, val = s.split("=", 1)
            sections[current][key.strip().upper()] = (lineno, val.strip().strip("'\"").strip())
            block = None
            continue
        raise FileFormatError(p, f"line {lineno}", raw.strip(), "not a section, a KEY = value pair or a data row")
    return p, sections, blocks


def load_rdf(path: str | Path, track: float = 1.0, extension: str = "error", name: str | None = None) -> TrackRoad:
    """Read an Adams 2D ``poly_line`` road file into a :class:`TrackRoad` (SI, see module doc).

    ``track`` [m]: lateral spacing assigned to the file's left/right columns.
    Raises :class:`~offhighway.errors.FileFormatError` / ``UnitError`` /
    ``InvalidValueError`` naming the file path, the line and the value.
    """
    p, sections, blocks = read_rdf(path)
    units = sections.get("UNITS", {})
    lf = (
        _unit_factor(p, f"line {units['LENGTH'][0]}: [UNITS] LENGTH", units["LENGTH"][1], LENGTH)
        if "LENGTH" in units
        else 1.0
    )
    af = (
        _unit_factor(p, f"line {units['ANGLE'][0]}: [UNITS] ANGLE", units["ANGLE"][1], ANGLE)
        if "ANGLE" in units
        else 1.0
    )
    model = sections.get("MODEL", {})
    method = model.get("METHOD", (0, "2D"))
    if method[1].upper() != "2D":
        raise FileFormatError(p, f"line {method[0]}: [MODEL] METHOD", method[1], "only METHOD = '2D' is supported")
    rtype = model.get("ROAD_TYPE", (0, "poly_line"))
    if rtype[1].lower() != "poly_line":
        raise FileFormatError(
            p,
            f"line {rtype[0]}: [MODEL] ROAD_TYPE",
            rtype[1],
            "only ROAD_TYPE = 'poly_line' is supported (use load_crg for 'crg')",
        )
    params = sections.get("PARAMETERS", {})

    def num(key: str, default: float) -> tuple[float, int | None]:
        if key not in params:
            return default, None
        ln, v = params[key]
        try:
            value = float(v)
        except ValueError:
            raise FileFormatError(p, f"line {ln}: [PARAMETERS] {key}", v, "not a number") from None
        if not math.isfinite(value):
            raise InvalidValueError(p, f"line {ln}: [PARAMETERS] {key}", v, "must be a finite number")
        return value, ln

    mu, ln = num("MU", 1.0)
    if mu < 0:
        raise InvalidValueError(
            p,
            f"line {ln}: [PARAMETERS] MU",
            params["MU"][1],
            "friction scaling must be >= 0 (1 = the tyre's own friction)",
        )
    offset, ln = num("OFFSET", 0.0)
    offset *= lf
    if not abs(offset) <= MAX_ABS_M:
        raise InvalidValueError(
            p, f"line {ln}: [PARAMETERS] OFFSET", params["OFFSET"][1], f"|OFFSET| must be at most {MAX_ABS_M:g} m"
        )
    rot, _ = num("ROTATION_ANGLE_XY_PLANE", 0.0)
    rot = math.remainder(rot * af, 2 * math.pi)  # the same direction, in [-pi, pi]
    if "XZ_DATA" not in blocks or not blocks["XZ_DATA"]:
        raise FileFormatError(p, "(XZ_DATA)", None, "missing or empty data block (rows: X Z_LEFT [Z_RIGHT])")
    rows: list[list[float]] = []
    ncol: int | None = None
    names = ("X", "Z_LEFT", "Z_RIGHT")
    for ln, s in blocks["XZ_DATA"]:
        toks = s.replace(",", " ").split()
        try:
            vals = [float(t) for t in toks]
        except ValueError:
            bad = next(t for t in toks if not _isnum(t))
            raise FileFormatError(p, f"line {ln}: (XZ_DATA)", bad, "not a number") from None
        if len(vals) not in (2, 3) or (ncol is not None and len(vals) != ncol):
            raise FileFormatError(
                p, f"line {ln}: (XZ_DATA)", s, f"expected {ncol or '2 or 3'} columns: X Z_LEFT [Z_RIGHT]"
            )
        ncol = len(vals)
        for k, (t, v) in enumerate(zip(toks, vals)):
            si = v * lf + (offset if k else 0.0)  # Python floats: overflow gives inf, no exception
            if not abs(si) <= MAX_ABS_M:
                raise InvalidValueError(
                    p,
                    f"line {ln}: (XZ_DATA) {names[k]}",
                    t,
                    f"must be a finite number with |value| <= {MAX_ABS_M:g} m (after the LENGTH unit and OFFSET)",
                )
        rows.append(vals)
    if len(rows) < 2:
        raise FileFormatError(
            p, f"line {blocks['XZ_DATA'][0][0]}: (XZ_DATA)", len(rows), "need at least 2 rows X Z_LEFT [Z_RIGHT]"
        )
    data = np.array(rows) * lf
    x = data[:, 0]
    ok = np.diff(x) > 0
    if not np.all(ok):
        i = int(np.flatnonzero(~ok)[0])
        ln = blocks["XZ_DATA"][i + 1][0]
        raise FileFormatError(
            p, f"line {ln}: (XZ_DATA) X", rows[i + 1][0], f"X must increase strictly (previous {rows[i][0]})"
        )
    zl = data[:, 1] + offset
    zr = (data[:, 2] if ncol == 3 else data[:, 1]) + offset
    road = RdfRoad(
        x,
        zl,
        zr,
        track=track,
        mu=mu,
        extension=extension,
        name=name or p.stem,
        rotation=rot,
        metadata={
            "source": str(path),
            "format": "Adams RDF 2D poly_line",
            "offset": offset,
            "rotation_angle_xy": rot,
            "mu": mu,
        },
    )
    return road


class RdfRoad(TrackRoad):
    """A :class:`TrackRoad` whose x axis is rotated by ``rotation`` [rad] in the inertial XY plane."""

    def __init__(self, *args: Any, rotation: float = 0.0, **kw: Any) -> None:
        super().__init__(*args, **kw)
        self.rotation = float(rotation)
        if self.rotation != 0.0:
            self.extent = (-math.inf, math.inf, -math.inf, math.inf)  # checked in road axes

    def _to_road(
        self, x: NDArray[np.float64], y: NDArray[np.float64]
    ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        if self.rotation == 0.0:
            return x, y
        c, s = math.cos(self.rotation), math.sin(self.rotation)
        return c * x + s * y, -s * x + c * y

    def height(self, x: ArrayLike, y: ArrayLike) -> NDArray[np.float64]:
        x, y = np.broadcast_arrays(np.asarray(x, dtype=float), np.asarray(y, dtype=float))
        if self.rotation == 0.0:
            return super().height(x, y)
        check_finite_point(self.name, x, y)
        xr, yr = self._to_road(x, y)
        x0, x1 = self.x[0], self.x[-1]
        out = (xr < x0) | (xr > x1)
        if np.any(out):
            if self.extension == "error":
                i = int(np.flatnonzero(out.ravel())[0])
                raise RoadExtentError(
                    self.name,
                    "point (x, y)",
                    (float(x.ravel()[i]), float(y.ravel()[i])),
                    f"outside the road's extent x_road in [{x0}, {x1}] m "
                    f"(road axis rotated {math.degrees(self.rotation)} deg)",
                )
            if self.extension == "flat":
                z = np.full(x.shape, self.flat_level())
                z[~out] = self._height(xr[~out], yr[~out])
                return z
            xr = np.clip(xr, x0, x1)
        return self._height(xr, yr)
