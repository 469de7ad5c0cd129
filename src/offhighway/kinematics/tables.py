"""The K&C tables (:class:`KCTables`: the bench's grid tables and curves, their names and units)
and their files: ``.npz`` (binary, the exchange format) and ``.csv`` (long-format text).

The bench (:mod:`.bench`) fills the tables; the definitions of the quantities are in its
docstring.  Both files are self-describing and written atomically (:mod:`offhighway.fileio`).  The
format is documented in ``docs/kinematics.md``:

``.npz`` (``numpy.savez``, no pickles)
    ``header``  uint8 bytes of a UTF-8 JSON object: ``format = "offhighway-kc"``,
    ``version``, ``sides``, ``quantities`` {name: unit}, ``curves`` {name: [axis, unit]},
    ``meta`` (vehicle, source, suspension type, solver, summary);
    ``travel`` (m,), ``rack`` (n,) [m]; ``table/<side>/<quantity>`` (m, n) float64, SI;
    ``curve/<name>`` (m,) or (n,).

``.csv``
    ``# offhighway-kc-csv 1`` then ``# meta: <JSON>`` and one
    ``# curve <name> [<unit>] vs <axis>: v0,v1,...`` line per curve; then a header row
    ``side,travel [m],rack [m],<quantity> [<unit>],...`` and one row per side and grid
    point, travel-major (rack fastest).  Values in SI with 17 significant digits.
"""

from __future__ import annotations

import io
import json
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal

import numpy as np
from numpy.typing import ArrayLike

from ..errors import FileFormatError, InputError
from ..fileio import atomic_write_bytes, atomic_write_text, parse_json

SIDES = ("left", "right")

#: the 7 tables per side the real-time model uses: name -> (unit, meaning)
TABLE_QUANTITIES: dict[str, tuple[str, str]] = {
    "toe": ("rad", "toe angle, toe-in +"),
    "camber": ("rad", "camber angle, top outward +"),
    "caster": ("rad", "caster angle of the steering axis, top rearward +"),
    "wc_dx": ("m", "wheel-centre x displacement from design (chassis x)"),
    "wc_dy": ("m", "wheel-centre y displacement from design (chassis y)"),
    "damper_length": ("m", "damper length |R2 - R1|"),
    "damper_rate": ("m/m", "d damper_length / d travel (motion ratio = -damper_rate)"),
}
#: further grid quantities of the bench
EXTRA_QUANTITIES: dict[str, tuple[str, str]] = {
    "steer": ("rad", "road-wheel steer angle (yaw of the wheel heading, left +)"),
    "kpi": ("rad", "kingpin (steering-axis) inclination, top inboard +"),
    "scrub_radius": ("m", "scrub radius, steering-axis ground point inboard of the contact point +"),
    "trail": ("m", "mechanical trail, steering-axis ground point ahead of the contact point +"),
}
QUANTITIES = {**TABLE_QUANTITIES, **EXTRA_QUANTITIES}

#: 1-D curves: name -> (axis, unit, meaning); axis "travel" (pure bounce/roll at rack 0)
#: or "rack" (pure steer at travel 0), on the table's travel or rack grid
CURVES: dict[str, tuple[str, str, str]] = {
    "roll_centre_height": ("travel", "m", "kinematic roll-centre height above the ground, pure bounce"),
    "roll_centre_y": ("travel", "m", "roll-centre lateral position (chassis y), pure bounce"),
    "roll_centre_height_roll": (
        "travel",
        "m",
        "roll-centre height above the mean contact height, pure roll (left travel = +travel, right = -travel)",
    ),
    "roll_centre_y_roll": ("travel", "m", "roll-centre lateral position, pure roll"),
    "anti_dive_angle_left": (
        "travel",
        "rad",
        "side-view angle of the contact point's path normal (tan = dx/dz of the upright at the contact point), left",
    ),
    "anti_dive_angle_right": ("travel", "rad", "the same, right"),
    "anti_dive_left": ("travel", "1", "anti-dive fraction: tan(angle) * w / h_cog * brake_front_share, left"),
    "anti_dive_right": ("travel", "1", "the same, right"),
    "steer_left": ("rack", "rad", "left road-wheel steer angle, travel 0"),
    "steer_right": ("rack", "rad", "right road-wheel steer angle, travel 0"),
    "ackermann_error": (
        "rack",
        "rad",
        "outer-wheel steer angle minus its Ackermann value for the "
        "inner wheel's angle (+ = towards parallel steer); NaN near straight ahead",
    ),
    "ackermann_percent": ("rack", "%", "(inner - outer) / (inner - ideal outer) x 100"),
}


@dataclass
class KCTables:
    """Kinematic tables over ``travel`` (m points) x ``rack`` (n points), per side.

    ``get(side, quantity)`` gives the (m, n) array, SI.  ``curve(name)`` gives a 1-D
    curve of :data:`CURVES` over the travel or rack grid.  ``evaluate`` and the kernels
    of :mod:`.interp` interpolate in O(1).
    """

    travel: np.ndarray
    rack: np.ndarray
    tables: dict[str, dict[str, np.ndarray]]
    curves: dict[str, np.ndarray] = field(default_factory=dict)
    meta: dict[str, Any] = field(default_factory=dict)

    def get(self, side: str, quantity: str) -> np.ndarray:
        if side not in self.tables:
            raise KeyError(f"side must be one of {list(self.tables)}, not {side!r}")
        try:
            return self.tables[side][quantity]
        except KeyError:
            raise KeyError(f"unknown quantity {quantity!r}; valid: {list(self.tables[side])}") from None

    def curve(self, name: str) -> np.ndarray:
        try:
            return self.curves[name]
        except KeyError:
            raise KeyError(f"unknown curve {name!r}; valid: {list(self.curves)}") from None

    def curve_axis(self, name: str) -> np.ndarray:
        return self.travel if CURVES[name][0] == "travel" else self.rack

    @property
    def quantities(self) -> list[str]:
        return list(next(iter(self.tables.values())))

    @property
    def grid(self) -> tuple[int, int, float, float, float, float]:
        """``(n_travel, n_rack, travel0, dtravel, rack0, drack)`` for the kernels."""
        t, r = self.travel, self.rack
        return (t.size, r.size, float(t[0]), float(t[1] - t[0]), float(r[0]), float(r[1] - r[0]))

    def flat(self, side: str, quantity: str) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """``(f, df/dtravel, df/drack, d2f/dtravel drack)`` as flat C-order arrays for
        :func:`.interp.bicubic` (the derivatives are second-order finite differences)."""
        key = (side, quantity)
        cache: dict[tuple[str, str], tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]] = self.__dict__.setdefault(
            "_flat", {}
        )
        if key not in cache:
            f = np.ascontiguousarray(self.get(side, quantity), dtype=float)
            et: Literal[1, 2] = 2 if f.shape[0] > 2 else 1
            er: Literal[1, 2] = 2 if f.shape[1] > 2 else 1
            ft = np.gradient(f, self.travel, axis=0, edge_order=et)
            fr = np.gradient(f, self.rack, axis=1, edge_order=er)
            ftr = np.gradient(ft, self.rack, axis=1, edge_order=er)
            cache[key] = (
                np.ascontiguousarray(f).ravel(),
                np.ascontiguousarray(ft).ravel(),
                np.ascontiguousarray(fr).ravel(),
                np.ascontiguousarray(ftr).ravel(),
            )
        return cache[key]

    def evaluate(
        self, side: str, quantity: str, travel: ArrayLike, rack: ArrayLike, method: str = "bicubic"
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Interpolated value, d/dtravel and d/drack at ``travel``, ``rack`` (arrays broadcast)."""
        from . import interp

        t, r = np.broadcast_arrays(np.asarray(travel, float), np.asarray(rack, float))
        nt, nr, t0, dt, r0, dr = self.grid
        f, ft, fr, ftr = self.flat(side, quantity)
        if method == "bicubic":
            v, vt, vr = interp.bicubic_many(f, ft, fr, ftr, nt, nr, t0, dt, r0, dr, t.ravel(), r.ravel())
        elif method == "bilinear":
            v, vt, vr = interp.bilinear_many(f, nt, nr, t0, dt, r0, dr, t.ravel(), r.ravel())
        else:
            raise ValueError(f"method must be 'bicubic' or 'bilinear', not {method!r}")
        return v.reshape(t.shape), vt.reshape(t.shape), vr.reshape(t.shape)

    def write(self, path: str | os.PathLike[str]) -> Path:
        """Write to ``path`` (``.npz``, or ``.csv`` for the long-format text export), atomically."""
        return write_kc(self, path)

    @classmethod
    def read(cls, path: str | os.PathLike[str]) -> KCTables:
        return read_kc(path)

    def summary(self) -> dict[str, Any]:
        """Design values and gains (numbers for ``--json`` and reports)."""
        summary: dict[str, Any] = self.meta.get("summary", {})
        return summary

    @property
    def geometry_tables(self) -> "KCTables":
        """The tables object this one shares its grid tables with (itself unless made by
        :meth:`with_anti_dive`): what depends on the linkage alone is kept by it."""
        geometry: KCTables = self.__dict__.get("_geometry", self)
        return geometry

    def with_anti_dive(self, h_cog: float, wheelbase: float, brake_front_share: float) -> "KCTables":
        """These tables with the anti-dive curves for another CoG height [m], wheelbase [m] or front
        brake share [-] (a load case moves the CoG; the loop is not solved again): the grid tables,
        the other curves and their derivative cache are shared, the anti-dive fractions are the
        side-view angles' tangent x wheelbase / CoG height x brake share, as :func:`kc_tables`
        computes them.  Itself when they are already for these values."""
        basis = [float(h_cog), float(wheelbase), float(brake_front_share)]
        if self.meta.get("anti_dive_basis") == basis:
            return self
        if not all(f"anti_dive_angle_{side}" in self.curves for side in SIDES):
            raise KeyError("these tables have no anti-dive angle curves (both sides' tables are needed)")
        curves = dict(self.curves)
        for side in SIDES:
            curves[f"anti_dive_{side}"] = _anti_dive(curves[f"anti_dive_angle_{side}"], *basis)
        meta = dict(self.meta)
        meta["anti_dive_basis"] = basis
        if "summary" in meta:
            summary = dict(meta["summary"])
            design = dict(summary["design"])
            i0 = int(np.argmin(np.abs(self.travel)))
            design["anti_dive"] = float(curves["anti_dive_left"][i0])
            summary["design"] = design
            meta["summary"] = summary
        out = KCTables(self.travel, self.rack, self.tables, curves, meta)
        out.__dict__["_flat"] = self.__dict__.setdefault("_flat", {})
        out.__dict__["_geometry"] = self.geometry_tables
        return out


def _anti_dive(angle: ArrayLike, h_cog: float, wheelbase: float, brake_front_share: float) -> Any:
    """Anti-dive fraction [-] from the side-view angle of the contact point's path [rad]."""
    return np.tan(angle) * wheelbase / h_cog * brake_front_share


FORMAT = "offhighway-kc"
VERSION = 1
CSV_MAGIC = "# offhighway-kc-csv 1"


def _json_safe(obj: Any) -> Any:
    if isinstance(obj, dict):
        return {k: _json_safe(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_json_safe(v) for v in obj]
    if isinstance(obj, float) and not np.isfinite(obj):
        return None
    if isinstance(obj, np.generic):
        return _json_safe(obj.item())
    return obj


def _header(kc: KCTables) -> dict[str, Any]:
    return {
        "format": FORMAT,
        "version": VERSION,
        "sides": list(kc.tables),
        "quantities": {q: QUANTITIES.get(q, ("", ""))[0] for q in kc.quantities},
        "curves": {c: [CURVES[c][0], CURVES[c][1]] for c in kc.curves},
        "axes": {
            "travel": "m, wheel-centre z displacement from design, bump +",
            "rack": "m, tie-rod inner point N along steering.axis from design",
        },
        "meta": _json_safe(kc.meta),
    }


def write_kc(kc: KCTables, path: str | os.PathLike[str]) -> Path:
    """Write ``kc`` to ``path``: ``.csv`` gives the text format, anything else the ``.npz``."""
    path = Path(path)
    if path.suffix.lower() == ".csv":
        return atomic_write_text(path, _csv_text(kc))
    arrays = {
        "header": np.frombuffer(json.dumps(_header(kc)).encode("utf-8"), dtype=np.uint8),
        "travel": kc.travel,
        "rack": kc.rack,
    }
    for side, tabs in kc.tables.items():
        for q, a in tabs.items():
            arrays[f"table/{side}/{q}"] = np.asarray(a, dtype=float)
    for c, a in kc.curves.items():
        arrays[f"curve/{c}"] = np.asarray(a, dtype=float)
    buf = io.BytesIO()
    # numpy's stub checks the keyword arrays against savez's allow_pickle flag
    np.savez(buf, **arrays)  # type: ignore[arg-type]
    return atomic_write_bytes(path, buf.getvalue())


#: largest K&C table file read [bytes] (the whole file is held in memory)
MAX_FILE_BYTES = 256 * 1024**2
#: largest array a table file may declare [bytes]: a 1000 x 2000 float64 grid
MAX_ARRAY_BYTES = 16 * 1024**2
#: most arrays in a table file: the axes and header, every side's tables, the curves
MAX_MEMBERS = 256


def read_kc(path: str | os.PathLike[str]) -> KCTables:
    """Read a table file written by :func:`write_kc` (``.npz`` or ``.csv``).

    The file is read bounded (:func:`offhighway.fileio.read_input_bytes`: a regular file only,
    at most :data:`MAX_FILE_BYTES`), an ``.npz`` without ``numpy.load``
    (:func:`offhighway.fileio.read_npz`: each array's declared dtype and size checked before its
    data is decompressed, never unpickled).  A file that is missing, not a regular file, too
    large or malformed is a one-line :class:`~offhighway.errors.FileFormatError` (or
    :class:`~offhighway.errors.InvalidValueError`) naming the file, the field and the value."""
    from ..fileio import npz_json_header, read_input_bytes, read_npz

    path = Path(path)
    raw = read_input_bytes(path, "K&C table file", MAX_FILE_BYTES)
    if path.suffix.lower() == ".csv":
        try:
            text = raw.decode("utf-8")
        except UnicodeDecodeError as exc:
            raise FileFormatError(path, "file", f"byte {exc.start}", "not UTF-8 text: not a K&C table CSV") from None
        return _read_csv(path, text)
    data = read_npz(
        raw,
        path,
        "K&C table file (.npz)",
        max_array_bytes=MAX_ARRAY_BYTES,
        max_total_bytes=MAX_FILE_BYTES,
        max_members=MAX_MEMBERS,
        kinds="biuf",
    )
    if "header" not in data:
        raise FileFormatError(path, "header", None, f"missing: not an {FORMAT} file")
    head = npz_json_header(bytes(data["header"].astype(np.uint8)), path, file_format=FORMAT, version=VERSION)
    sides, quantities, curve_names = head.get("sides"), head.get("quantities"), head.get("curves", {})
    if not (isinstance(sides, list) and sides and all(isinstance(x, str) for x in sides)):
        raise FileFormatError(path, "header.sides", sides, "expected a non-empty list of side names")
    if not (isinstance(quantities, dict) and quantities):
        raise FileFormatError(path, "header.quantities", quantities, "expected an object {quantity: unit}")
    if not isinstance(curve_names, dict):
        raise FileFormatError(path, "header.curves", curve_names, "expected an object {curve: [axis, unit]}")
    for key in ("travel", "rack"):
        if key not in data:
            raise FileFormatError(path, key, None, "missing grid axis")
        if data[key].ndim != 1:
            raise FileFormatError(path, key, list(data[key].shape), "a grid axis is one-dimensional")
    travel, rack = data["travel"].astype(float), data["rack"].astype(float)
    shape = (travel.size, rack.size)
    tables: dict[str, dict[str, np.ndarray]] = {}
    for side in sides:
        tables[side] = {}
        for q in quantities:
            key = f"table/{side}/{q}"
            if key not in data:
                raise FileFormatError(path, key, None, "table listed in the header is missing")
            a = data[key].astype(float)
            if a.shape != shape:
                raise FileFormatError(path, key, list(a.shape), f"expected shape {list(shape)} (travel x rack)")
            tables[side][q] = a
    curves = {}
    for c in curve_names:
        key = f"curve/{c}"
        if key not in data:
            raise FileFormatError(path, key, None, "curve listed in the header is missing")
        curves[c] = data[key].astype(float)
    _check_grid(path, travel, rack)
    return KCTables(travel, rack, tables, curves, head.get("meta", {}))


def _first_line(exc: Exception) -> str:
    text = str(exc).strip()
    return text.splitlines()[0][:160] if text else type(exc).__name__


def _check_grid(path: Path, travel: np.ndarray, rack: np.ndarray) -> None:
    for name, g in (("travel", travel), ("rack", rack)):
        d = np.diff(g)
        if g.size < 2 or np.any(d <= 0) or np.max(np.abs(d - d.mean())) > 1e-9 * max(1.0, np.abs(g).max()):
            raise FileFormatError(path, name, g.tolist()[:5], "the grid must be regular and increasing, >= 2 points")


def _fmt(x: float) -> str:
    return repr(float(x)) if np.isfinite(x) else "nan"


def _csv_text(kc: KCTables) -> str:
    qs = kc.quantities
    lines = [CSV_MAGIC, "# meta: " + json.dumps(_json_safe(kc.meta))]
    for c, a in kc.curves.items():
        axis, unit, _ = CURVES[c]
        lines.append(f"# curve {c} [{unit}] vs {axis}: " + ",".join(_fmt(v) for v in a))
    lines.append(",".join(["side", "travel [m]", "rack [m]"] + [f"{q} [{QUANTITIES.get(q, ('', ''))[0]}]" for q in qs]))
    for side, tabs in kc.tables.items():
        for i, t in enumerate(kc.travel):
            for j, r in enumerate(kc.rack):
                lines.append(",".join([side, _fmt(t), _fmt(r)] + [_fmt(tabs[q][i, j]) for q in qs]))
    return "\n".join(lines) + "\n"


def _read_csv(path: Path, body: str) -> KCTables:
    text = body.splitlines()
    if not text or text[0].strip() != CSV_MAGIC:
        raise FileFormatError(path, "line 1", text[0] if text else None, f"expected {CSV_MAGIC!r}")
    meta, curves, k = {}, {}, 1
    while k < len(text) and text[k].startswith("#"):
        line = text[k]
        try:
            if line.startswith("# meta: "):
                meta = parse_json(line[len("# meta: ") :], path, f"line {k + 1}")
            elif line.startswith("# curve "):
                head, _, vals = line[len("# curve ") :].partition(": ")
                curves[head.split()[0]] = np.array([float(v) for v in vals.split(",")])
        except InputError:
            raise
        except (ValueError, IndexError) as exc:
            raise FileFormatError(
                path, f"line {k + 1}", line[:80], f"not a meta or curve line ({_first_line(exc)})"
            ) from None
        k += 1
    if k >= len(text):
        raise FileFormatError(path, "header row", None, "missing the column header row")
    cols = text[k].split(",")
    if cols[:3] != ["side", "travel [m]", "rack [m]"]:
        raise FileFormatError(path, f"line {k + 1}", text[k], "expected 'side,travel [m],rack [m],...'")
    qs = [c.split(" [")[0] for c in cols[3:]]
    rows: dict[str, list[list[float]]] = {}
    for n, line in enumerate(text[k + 1 :], start=k + 2):
        if not line.strip():
            continue
        parts = line.split(",")
        if len(parts) != len(cols):
            raise FileFormatError(path, f"line {n}", line, f"expected {len(cols)} comma-separated fields")
        try:
            rows.setdefault(parts[0], []).append([float(v) for v in parts[1:]])
        except ValueError:
            raise FileFormatError(path, f"line {n}", line, "fields after the side must be numbers") from None
    tables: dict[str, dict[str, np.ndarray]] = {}
    travel: np.ndarray | None = None
    rack: np.ndarray | None = None
    for side, side_rows in rows.items():
        a = np.array(side_rows)
        t_u, r_u = np.unique(a[:, 0]), np.unique(a[:, 1])
        if t_u.size * r_u.size != a.shape[0]:
            raise FileFormatError(path, f"side {side}", a.shape[0], "rows do not form a full travel x rack grid")
        travel, rack = t_u, r_u
        order = np.lexsort((a[:, 1], a[:, 0]))
        a = a[order]
        tables[side] = {q: a[:, 2 + i].reshape(t_u.size, r_u.size) for i, q in enumerate(qs)}
    if travel is None or rack is None:  # both are set by any row
        raise FileFormatError(path, "rows", 0, "no table rows")
    _check_grid(path, travel, rack)
    return KCTables(travel, rack, tables, curves, meta)
