"""The OpenCRG text formats (``LRFI``/``LDFI``) parsed: the ``$ROAD_CRG`` header, the
``$ROAD_CRG_MODS`` and ``$ROAD_CRG_OPTS`` blocks and the data block into a dict (:func:`read_crg`),
every number checked with the file, line and field named.  The conventions and checks are those of
:mod:`offhighway.road.crg`, which builds the road from this dict."""

from __future__ import annotations

import math
import re
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..errors import FileFormatError, InvalidValueError, MissingFieldError
from .base import MAX_ABS_M, is_number as _isnum, read_road_text

#: smallest u or v increment [m]: OpenCRG's minimum CHECK_INC (1 mm), less a relative 1e-6
#: (its CHECK_EPS) for values written with few digits
MIN_INCREMENT = 1e-3
_MIN_INC = MIN_INCREMENT * (1 - 1e-6)
#: tolerance [m] of REFERENCE_LINE_END_U against start + (n - 1) * increment (OpenCRG CHECK_TOL)
_END_TOL = 1e-4
#: the reference line may turn by less than this between two segments [rad] (179 deg)
_MAX_TURN = math.radians(179.0)

_WIDTH = {"LRFI": 10, "LDFI": 20}
_HEAD_KEYS = {
    "reference_line_start_u": "ubeg",
    "reference_line_end_u": "uend",
    "reference_line_increment": "uinc",
    "long_section_v_right": "vmin",
    "long_section_v_left": "vmax",
    "long_section_v_increment": "vinc",
    "reference_line_start_b": "bbeg",
    "reference_line_end_b": "bend",
    "reference_line_start_s": "sbeg",
    "reference_line_end_s": "send",
    "reference_line_start_x": "xbeg",
    "reference_line_start_y": "ybeg",
    "reference_line_start_z": "zbeg",
    "reference_line_start_phi": "pbeg",
    "reference_line_end_x": "xend",
    "reference_line_end_y": "yend",
    "reference_line_end_z": "zend",
    "reference_line_end_phi": "pend",
    "reference_line_offset_x": "xoff",
    "reference_line_offset_y": "yoff",
    "reference_line_offset_z": "zoff",
    "reference_line_offset_phi": "poff",
}
_MOD_KEYS = {
    "scale_z_grid": "szgd",
    "scale_slope": "sslp",
    "scale_banking": "sbkg",
    "scale_length": "slth",
    "scale_width": "swth",
    "scale_curvature": "scrv",
    "grid_nan_mode": "gnan",
    "grid_nan_offset": "gnao",
    "refline_rotcenter_x": "rlrx",
    "refline_rotcenter_y": "rlry",
    "refline_offset_phi": "rlop",
    "refline_offset_x": "rlox",
    "refline_offset_y": "rloy",
    "refline_offset_z": "rloz",
    "refpoint_u": "rptu",
    "refpoint_u_fraction": "rpfu",
    "refpoint_u_offset": "rpou",
    "refpoint_v": "rptv",
    "refpoint_v_fraction": "rpfv",
    "refpoint_v_offset": "rpov",
    "refpoint_x": "rptx",
    "refpoint_y": "rpty",
    "refpoint_z": "rptz",
    "refpoint_phi": "rptp",
}
_OPT_KEYS = {"border_mode_u": "bdmu", "border_mode_v": "bdmv", "border_offset_u": "bdou", "border_offset_v": "bdov"}
#: short name -> the file's keyword, for error messages
_KEYWORD = {short: key.upper() for table in (_HEAD_KEYS, _MOD_KEYS, _OPT_KEYS) for key, short in table.items()}


def _parse_kv(
    p: Path, blockname: str, lines: list[tuple[int, str]], table: dict[str, str], where: dict[str, int]
) -> dict[str, float]:
    """``{short: value}`` of a ``KEY = value`` block; ``where[short]`` gets the value's line."""
    out: dict[str, float] = {}
    for ln, s in lines:
        s = re.sub(r"!.*", "", s).strip()
        if not s or s.startswith("*"):
            continue
        if "=" not in s:
            raise FileFormatError(p, f"line {ln}: ${blockname}", s, "expected KEY = value")
        k, v = s.split("=", 1)
        key = k.strip().lower()
        if key not in table:
            continue  # OpenCRG ignores unknown keywords
        try:
            value = float(v.strip())
        except ValueError:
            raise FileFormatError(p, f"line {ln}: {k.strip()}", v.strip(), "not a number") from None
        if not abs(value) <= MAX_ABS_M:
            raise InvalidValueError(
                p, f"line {ln}: {k.strip()}", v.strip(), f"must be a finite number with |value| <= {MAX_ABS_M:g}"
            )
        out[table[key]] = value
        where[table[key]] = ln
    return out


def _field(data: dict[str, Any], key: str) -> str:
    """``"line N: KEYWORD"`` of a header/mods/opts value (``"KEYWORD"`` when it has no line)."""
    ln = data.get("lines", {}).get(key)
    return f"line {ln}: {_KEYWORD[key]}" if ln else _KEYWORD[key]


def read_crg(path: str | Path) -> dict[str, Any]:
    """Parse an OpenCRG text file into a dict (head, mods, opts, z grid with NaNs, channels).

    Raises :class:`~offhighway.errors.FileFormatError`, ``InvalidValueError`` or
    ``MissingFieldError`` naming the file path as given, the line and the value."""
    p, text = read_road_text(path, "CRG file", "latin-1")
    lines = text.splitlines()
    blocks: dict[str, list[tuple[int, str]]] = {}
    cur: str | None = None
    data_start: int | None = None
    for i, line in enumerate(lines, 1):
        s = line.rstrip()
        if s.startswith("$$$$"):
            data_start = i
            break
        if s.startswith("$"):
            name = s[1:].split("!")[0].strip().upper()
            cur = name if name else None
            if cur:
                blocks.setdefault(cur, [])
            continue
        if cur is not None:
            blocks[cur].append((i, s))
    if "KD_DEFINITION" not in blocks:
        raise FileFormatError(p, "$KD_Definition", None, "missing channel definition block (not an OpenCRG file?)")
    if data_start is None:
        raise FileFormatError(p, "$$$$", None, "missing end-of-header marker before the data")
    fmt: str | None = None
    chans: list[tuple[int, str, str, str, list[str]]] = []  # (line, kind, name, unit, extra)
    for ln, s in blocks["KD_DEFINITION"]:
        s = s.strip()
        if not s or s.startswith("*") or s.startswith("!"):
            continue
        if s.startswith("#:"):
            fmt = s[2:].strip().upper()
            continue
        m = re.match(r"([DU])\s*:\s*(.*)$", s)
        if not m:
            raise FileFormatError(
                p, f"line {ln}: $KD_Definition", s, "expected '#:FORMAT', 'D:name,unit' or 'U:name,unit,...'"
            )
        parts = [t.strip() for t in m.group(2).split(",")]
        chans.append((ln, m.group(1), parts[0].lower(), parts[1] if len(parts) > 1 else "", parts[2:]))
    if fmt not in _WIDTH:
        raise FileFormatError(
            p, "$KD_Definition #:", fmt, "only the text formats LRFI and LDFI are read (binary KRBI/KDBI are not)"
        )
    width = _WIDTH[fmt]
    dchans = [c for c in chans if c[1] == "D"]
    nd = len(dchans)
    if nd == 0:
        raise FileFormatError(p, "$KD_Definition", None, "no data channels ('D:long section 1,m', ...)")
    rows: list[list[float]] = []
    row_lines: list[int] = []
    for ln in range(data_start + 1, len(lines) + 1):
        s = lines[ln - 1].rstrip("\r\n")
        if not s.strip():
            continue
        toks = s.split()
        if len(toks) != nd or any(_glued(t) for t in toks):
            # fixed-width fields (values may touch: ' 0.0000000-0.0111111')
            toks = [s[k : k + width].strip() for k in range(0, len(s), width)]
            toks = [t for t in toks if t != ""]
        if len(toks) != nd:
            raise FileFormatError(p, f"line {ln}", s.strip(), f"expected {nd} values of {width} characters ({fmt})")
        row: list[float] = []
        for t, ch in zip(toks, dchans):
            if t.lower() == "*missing*":
                row.append(np.nan)
                continue
            try:
                value = float(t)
            except ValueError:
                raise FileFormatError(p, f"line {ln}", t, "not a number or '*missing*'") from None
            if not abs(value) <= MAX_ABS_M:
                raise InvalidValueError(
                    p,
                    f"line {ln}: {ch[2]}",
                    t,
                    f"must be a finite number with |value| <= {MAX_ABS_M:g} (write '*missing*' for an undefined cell)",
                )
            row.append(value)
        rows.append(row)
        row_lines.append(ln)
    if len(rows) < 2:
        raise FileFormatError(p, "data", len(rows), "at least 2 cross sections are required")
    kd = np.array(rows)
    where: dict[str, int] = {}
    head = _parse_kv(p, "ROAD_CRG", blocks.get("ROAD_CRG", []), _HEAD_KEYS, where)
    mods = (
        _parse_kv(p, "ROAD_CRG_MODS", blocks["ROAD_CRG_MODS"], _MOD_KEYS, where) if "ROAD_CRG_MODS" in blocks else None
    )
    opts = _parse_kv(p, "ROAD_CRG_OPTS", blocks.get("ROAD_CRG_OPTS", []), _OPT_KEYS, where)
    for key in ("ROAD_CRG_FILE",):
        if key in blocks:
            raise FileFormatError(p, f"${key}", None, "CRG file references are not supported; load the referenced file")
    info: dict[str, Any] = {"lines": where}
    nu = kd.shape[0]
    # virtual u channel
    ubeg = head.get("ubeg", 0.0)
    ubeg_given = "ubeg" in head
    uinc = head.get("uinc")
    uinc_field = _field(info, "uinc")
    for ln, kind, name, unit, extra in chans:
        if kind == "U" and name == "reference line u":
            vals = [float(e) for e in extra if _isnum(e)]
            if not all(abs(e) <= MAX_ABS_M for e in vals):
                raise InvalidValueError(
                    p,
                    f"line {ln}: U:{name}",
                    ",".join(extra),
                    f"begin and increment must be finite, |value| <= {MAX_ABS_M:g} m",
                )
            if len(vals) >= 1:
                ubeg, ubeg_given = vals[0], True
            if len(vals) >= 2:
                uinc, uinc_field = vals[1], f"line {ln}: U:{name} increment"
    if "uend" in head and not ubeg_given:
        raise MissingFieldError(
            p,
            "$ROAD_CRG REFERENCE_LINE_START_U",
            None,
            f"{_field(info, 'uend')} is given, so the start must be too (OpenCRG)",
        )
    if uinc is None:
        # OpenCRG: the increment follows from the start and end u; without either 1 cm
        uinc = (head["uend"] - ubeg) / (nu - 1) if "uend" in head else 0.01
        uinc_field = (
            f"{_field(info, 'uend')} (increment (END_U - START_U) / {nu - 1})"
            if "uend" in head
            else "REFERENCE_LINE_INCREMENT (default 0.01)"
        )
    if not uinc >= _MIN_INC:
        raise InvalidValueError(
            p, uinc_field, uinc, f"the u increment must be at least {MIN_INCREMENT:g} m (OpenCRG minimum increment)"
        )
    if "uend" in head and abs(ubeg + (nu - 1) * uinc - head["uend"]) > _END_TOL + 1e-12 * abs(head["uend"]):
        raise InvalidValueError(
            p,
            _field(info, "uend"),
            head["uend"],
            f"inconsistent with start {ubeg:g} m + ({nu} - 1) cross sections x increment "
            f"{uinc:g} m = {ubeg + (nu - 1) * uinc:g} m",
        )
    # dependent channels
    ip: int | None = None
    is_: int | None = None
    ib: int | None = None
    lsec: list[tuple[str, float, int, int]] = []
    for j, (ln, kind, name, unit, extra) in enumerate(dchans):
        if name == "reference line phi":
            if unit != "rad":
                raise FileFormatError(p, f"line {ln}: {name}", unit, "unit must be 'rad'")
            ip = j
        elif name == "reference line slope":
            is_ = j
        elif name == "reference line banking":
            ib = j
        elif name.startswith("long section"):
            if unit != "m":
                raise FileFormatError(p, f"line {ln}: {name}", unit, "unit must be 'm'")
            rest = name[len("long section") :].strip()
            m = re.match(r"at\s+v\s*=\s*(.*)$", rest)
            try:
                pos = float(m.group(1) if m else rest)
            except ValueError:
                raise FileFormatError(p, f"line {ln}", name, "long section needs a number or 'at v = V'") from None
            if not abs(pos) <= MAX_ABS_M:
                raise InvalidValueError(
                    p, f"line {ln}", name, f"long section number / position must be finite, |value| <= {MAX_ABS_M:g}"
                )
            lsec.append(("pos" if m else "num", pos, j, ln))
    if len(lsec) < 2:
        raise FileFormatError(p, "$KD_Definition", len(lsec), "at least 2 long sections are required")
    kinds = {k for k, *_ in lsec}
    if len(kinds) > 1:
        raise FileFormatError(p, "$KD_Definition", "long section", "mixes numbered and positioned long sections")
    lsec.sort(key=lambda t: t[1])
    nv = len(lsec)
    if "num" in kinds:
        nums = [t[1] for t in lsec]
        if any(abs(a - b) > 1e-3 for a, b in zip(nums, range(1, nv + 1))):
            raise FileFormatError(p, "$KD_Definition", nums, "numbered long sections must be 1 ... n")
        v = _v_positions(p, head, info, nv)
    else:
        v = np.array([t[1] for t in lsec])
        gaps = np.diff(v)
        if np.any(gaps < _MIN_INC):
            k = int(np.flatnonzero(gaps < _MIN_INC)[0])
            raise InvalidValueError(
                p,
                f"line {lsec[k + 1][3]}: long section at v",
                float(v[k + 1]),
                f"positioned long sections must be at least {MIN_INCREMENT:g} m apart "
                f"(previous at v = {v[k]:g} m, line {lsec[k][3]})",
            )
    z = kd[:, [t[2] for t in lsec]]
    u = ubeg + np.arange(nu) * uinc
    # the reference-line channels must be defined where they are used (phi and slope between
    # nodes: their first value is not used)
    for col, first, label in (
        (ip, 1, "reference line phi"),
        (is_, 1, "reference line slope"),
        (ib, 0, "reference line banking"),
    ):
        if col is not None and np.any(np.isnan(kd[first:, col])):
            i = first + int(np.flatnonzero(np.isnan(kd[first:, col]))[0])
            raise FileFormatError(
                p, f"line {row_lines[i]}: {label}", "*missing*", "only long sections may have missing cells"
            )
    phi = kd[1:, ip] if ip is not None else None
    slope = kd[1:, is_] if is_ is not None else None
    bank = kd[:, ib] if ib is not None else None
    ct = "\n".join(s for _, s in blocks.get("CT", []))
    return {
        "path": p,
        "source": str(path),
        "format": fmt,
        "head": head,
        "mods": mods,
        "opts": opts,
        "u": u,
        "v": v,
        "z": z,
        "phi": phi,
        "slope": slope,
        "bank": bank,
        "comment": ct,
        "lines": where,
        "row_lines": row_lines,
    }


def _v_positions(p: Path, head: dict[str, float], info: dict[str, Any], nv: int) -> NDArray[np.floating[Any]]:
    """v [m] of ``nv`` numbered long sections from LONG_SECTION_V_RIGHT / LEFT / INCREMENT."""
    if "vmax" in head and "vmin" not in head:
        raise MissingFieldError(
            p,
            "$ROAD_CRG LONG_SECTION_V_RIGHT",
            None,
            f"{_field(info, 'vmax')} is given, so the right edge must be too (OpenCRG)",
        )
    if "vmin" in head and "vmax" in head and not head["vmax"] > head["vmin"]:
        raise InvalidValueError(
            p, _field(info, "vmax"), head["vmax"], f"must be above LONG_SECTION_V_RIGHT = {head['vmin']:g} m"
        )
    if "vinc" in head:
        vinc, field = head["vinc"], _field(info, "vinc")
    elif "vmax" in head:
        vinc, field = (
            (head["vmax"] - head["vmin"]) / (nv - 1),
            f"{_field(info, 'vmax')} (increment (V_LEFT - V_RIGHT) / {nv - 1})",
        )
    else:
        vinc, field = 0.01, "LONG_SECTION_V_INCREMENT (default 0.01)"
    if not vinc >= _MIN_INC:
        raise InvalidValueError(
            p, field, vinc, f"the v increment must be at least {MIN_INCREMENT:g} m (OpenCRG minimum increment)"
        )
    vmin = head.get("vmin", -vinc * (nv - 1) / 2)
    if (
        "vmax" in head
        and "vinc" in head
        and abs(vmin + (nv - 1) * vinc - head["vmax"]) > _END_TOL + 1e-12 * abs(head["vmax"])
    ):
        raise InvalidValueError(
            p,
            _field(info, "vmax"),
            head["vmax"],
            f"inconsistent with V_RIGHT {vmin:g} m + ({nv} - 1) long sections x increment "
            f"{vinc:g} m = {vmin + (nv - 1) * vinc:g} m",
        )
    return vmin + np.arange(nv) * vinc


def _glued(tok: str) -> bool:
    return bool(re.search(r"\d-\d|\d\*|\*\S+\*\S", tok))
