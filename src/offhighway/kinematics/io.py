"""K&C table files: ``.npz`` (binary, the exchange format) and ``.csv`` (long-format text).

Both are self-describing and written atomically (:mod:`offhighway.fileio`).  The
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
from pathlib import Path

import numpy as np

from ..errors import FileFormatError
from ..fileio import atomic_write_bytes, atomic_write_text
from .bench import CURVES, QUANTITIES, KCTables

FORMAT = "offhighway-kc"
VERSION = 1
CSV_MAGIC = "# offhighway-kc-csv 1"


def _json_safe(obj):
    if isinstance(obj, dict):
        return {k: _json_safe(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_json_safe(v) for v in obj]
    if isinstance(obj, float) and not np.isfinite(obj):
        return None
    if isinstance(obj, np.generic):
        return _json_safe(obj.item())
    return obj


def _header(kc: KCTables) -> dict:
    return {
        "format": FORMAT, "version": VERSION, "sides": list(kc.tables),
        "quantities": {q: QUANTITIES.get(q, ("", ""))[0] for q in kc.quantities},
        "curves": {c: [CURVES[c][0], CURVES[c][1]] for c in kc.curves},
        "axes": {"travel": "m, wheel-centre z displacement from design, bump +",
                 "rack": "m, tie-rod inner point N along steering.axis from design"},
        "meta": _json_safe(kc.meta),
    }


def write_kc(kc: KCTables, path) -> Path:
    """Write ``kc`` to ``path``: ``.csv`` gives the text format, anything else the ``.npz``."""
    path = Path(path)
    if path.suffix.lower() == ".csv":
        return atomic_write_text(path, _csv_text(kc))
    arrays = {"header": np.frombuffer(json.dumps(_header(kc)).encode("utf-8"), dtype=np.uint8),
              "travel": kc.travel, "rack": kc.rack}
    for side, tabs in kc.tables.items():
        for q, a in tabs.items():
            arrays[f"table/{side}/{q}"] = np.asarray(a, dtype=float)
    for c, a in kc.curves.items():
        arrays[f"curve/{c}"] = np.asarray(a, dtype=float)
    buf = io.BytesIO()
    np.savez(buf, **arrays)
    return atomic_write_bytes(path, buf.getvalue())


def read_kc(path) -> KCTables:
    """Read a table file written by :func:`write_kc` (``.npz`` or ``.csv``)."""
    path = Path(path)
    if not path.is_file():
        raise FileFormatError(path, "file", str(path), "no such K&C table file")
    if path.suffix.lower() == ".csv":
        return _read_csv(path)
    try:
        with np.load(path, allow_pickle=False) as z:
            data = {k: z[k] for k in z.files}
    except Exception as exc:  # noqa: BLE001 - any unreadable archive
        raise FileFormatError(path, "npz", None, f"not a readable .npz archive ({exc})") from None
    if "header" not in data:
        raise FileFormatError(path, "header", None, f"missing: not an {FORMAT} file")
    try:
        head = json.loads(bytes(data["header"].astype(np.uint8)).decode("utf-8"))
    except (ValueError, UnicodeDecodeError) as exc:
        raise FileFormatError(path, "header", None, f"not valid JSON ({exc})") from None
    if head.get("format") != FORMAT:
        raise FileFormatError(path, "header.format", head.get("format"), f"expected {FORMAT!r}")
    if head.get("version") != VERSION:
        raise FileFormatError(path, "header.version", head.get("version"), f"this reader knows version {VERSION}")
    for key in ("travel", "rack"):
        if key not in data:
            raise FileFormatError(path, key, None, "missing grid axis")
    travel, rack = data["travel"].astype(float), data["rack"].astype(float)
    shape = (travel.size, rack.size)
    tables: dict[str, dict[str, np.ndarray]] = {}
    for side in head["sides"]:
        tables[side] = {}
        for q in head["quantities"]:
            key = f"table/{side}/{q}"
            if key not in data:
                raise FileFormatError(path, key, None, "table listed in the header is missing")
            a = data[key].astype(float)
            if a.shape != shape:
                raise FileFormatError(path, key, list(a.shape), f"expected shape {list(shape)} (travel x rack)")
            tables[side][q] = a
    curves = {}
    for c, (_axis, _unit) in head.get("curves", {}).items():
        key = f"curve/{c}"
        if key not in data:
            raise FileFormatError(path, key, None, "curve listed in the header is missing")
        curves[c] = data[key].astype(float)
    _check_grid(path, travel, rack)
    return KCTables(travel, rack, tables, curves, head.get("meta", {}))


def _check_grid(path, travel, rack):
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


def _read_csv(path: Path) -> KCTables:
    text = path.read_text(encoding="utf-8").splitlines()
    if not text or text[0].strip() != CSV_MAGIC:
        raise FileFormatError(path, "line 1", text[0] if text else None, f"expected {CSV_MAGIC!r}")
    meta, curves, k = {}, {}, 1
    while k < len(text) and text[k].startswith("#"):
        line = text[k]
        if line.startswith("# meta: "):
            meta = json.loads(line[len("# meta: "):])
        elif line.startswith("# curve "):
            head, _, vals = line[len("# curve "):].partition(": ")
            curves[head.split()[0]] = np.array([float(v) for v in vals.split(",")])
        k += 1
    if k >= len(text):
        raise FileFormatError(path, "header row", None, "missing the column header row")
    cols = text[k].split(",")
    if cols[:3] != ["side", "travel [m]", "rack [m]"]:
        raise FileFormatError(path, f"line {k + 1}", text[k], "expected 'side,travel [m],rack [m],...'")
    qs = [c.split(" [")[0] for c in cols[3:]]
    rows: dict[str, list[list[float]]] = {}
    for n, line in enumerate(text[k + 1:], start=k + 2):
        if not line.strip():
            continue
        parts = line.split(",")
        if len(parts) != len(cols):
            raise FileFormatError(path, f"line {n}", line, f"expected {len(cols)} comma-separated fields")
        try:
            rows.setdefault(parts[0], []).append([float(v) for v in parts[1:]])
        except ValueError:
            raise FileFormatError(path, f"line {n}", line, "fields after the side must be numbers") from None
    tables = {}
    travel = rack = None
    for side, vals in rows.items():
        a = np.array(vals)
        t_u, r_u = np.unique(a[:, 0]), np.unique(a[:, 1])
        if t_u.size * r_u.size != a.shape[0]:
            raise FileFormatError(path, f"side {side}", a.shape[0], "rows do not form a full travel x rack grid")
        travel, rack = t_u, r_u
        order = np.lexsort((a[:, 1], a[:, 0]))
        a = a[order]
        tables[side] = {q: a[:, 2 + i].reshape(t_u.size, r_u.size) for i, q in enumerate(qs)}
    if travel is None:
        raise FileFormatError(path, "rows", 0, "no table rows")
    _check_grid(path, travel, rack)
    return KCTables(travel, rack, tables, curves, meta)
