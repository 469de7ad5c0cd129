"""ASAM OpenCRG road surfaces, text (``LRFI``/``LDFI``) formats.

Why our own reader: ``pycrg`` 2.2.0 (PyPI, unofficial bindings of the OpenCRG
C API) installs as a binary wheel and evaluates files, but for files that give
only ``LONG_SECTION_V_INCREMENT`` it places the long sections at v = 0 ... (n-1)
inc, while the OpenCRG reference reader (MATLAB ``crg_read``) centres them on
the reference line, v = -(n-1)/2 inc ... +(n-1)/2 inc; it cannot be called from
numba kernels and adds a compiled dependency.  See
docs/roads-maneuvers-comfort.md.  This reader follows the MATLAB reference
implementation's conventions:

* ``$ROAD_CRG``: REFERENCE_LINE_START_U / END_U / INCREMENT, LONG_SECTION_V_RIGHT /
  LEFT / INCREMENT, REFERENCE_LINE_START_X/Y/Z/PHI, START/END_S (slope), START/END_B
  (banking), OFFSET_X/Y/Z/PHI (kept as metadata);
* ``$KD_Definition``: ``#:LRFI`` (10-character real fields) or ``#:LDFI``
  (20-character), channels ``D:reference line phi,rad`` (heading between nodes;
  its first value is ignored), ``D:reference line slope,m/m`` (likewise),
  ``D:reference line banking,m/m`` (at nodes), ``D:long section N,m`` (numbered,
  equally spaced from v right to v left) or ``D:long section at v = V,m``, and the
  virtual channel ``U:reference line u,m,BEGIN,INCREMENT``; ``*missing*`` cells;
* ``$ROAD_CRG_MODS``: SCALE_Z_GRID, SCALE_SLOPE, SCALE_BANKING, SCALE_LENGTH,
  SCALE_WIDTH, GRID_NAN_MODE and GRID_NAN_OFFSET, REFLINE_OFFSET_X/Y/Z/PHI,
  REFPOINT_U / U_FRACTION / U_OFFSET / V / V_FRACTION / V_OFFSET / X / Y / Z / PHI.
  Without a ``$ROAD_CRG_MODS`` block the OpenCRG defaults apply: NaN -> last value,
  and the refpoint (u begin, v = 0) is moved to x = y = z = 0 with heading 0;
* ``$ROAD_CRG_OPTS``: BORDER_MODE_U/V read (integers 0 ... 4); used when ``extension="file"``
  (1 -> ``"flat"`` at 0 m, 2 -> ``"hold"``, 0 -> ``"error"``, 3/4 -> ``"hold"``).

``*missing*`` cells (NaN) may only lie at the two edges of a cross section (OpenCRG).
GRID_NAN_MODE says what they become (OpenCRG meaning, ``crg_mods`` / C API
``crgLoaderHandleNaNs``): 1 -> GRID_NAN_OFFSET (0 by default), 2 (default) -> the last
valid value of the cross section + GRID_NAN_OFFSET, 0 -> they stay undefined: they are
not part of the road.  A height queried where the bilinear interpolation would use an
undefined cell is then handled like a point off the grid, by the ``extension`` policy:
``"error"`` raises :class:`~offhighway.road.base.RoadExtentError`, ``"hold"`` continues the
last valid value of the cross section, ``"flat"`` gives the flat level.  No query ever
returns NaN.

Checks (every error names the file path as given, the line, the field and the value):
each number finite and within +-:data:`~offhighway.road.base.MAX_ABS_M`;
REFERENCE_LINE_INCREMENT and LONG_SECTION_V_INCREMENT (and the spacing of positioned
long sections, after SCALE_LENGTH / SCALE_WIDTH) at least :data:`MIN_INCREMENT` = 1 mm,
the OpenCRG minimum (``CHECK_INC``); REFERENCE_LINE_END_U consistent with the start,
the increment and the number of cross sections (within 0.1 mm, OpenCRG's ``CHECK_TOL``);
LONG_SECTION_V_LEFT only with LONG_SECTION_V_RIGHT and above it; GRID_NAN_MODE 0, 1 or 2;
BORDER_MODE_U/V 0 ... 4; SCALE_LENGTH/WIDTH > 0; the heading may not turn by 179 deg or
more between two segments of the reference line.

Geometry: the reference line is the polygon through the nodes (u_i = ubeg +
i*uinc); heading p_i on segment i; node normals are the bisectors of the
adjacent segments, interpolated linearly along each segment, so the (u, v)
<-> (x, y) map is continuous on both sides of a curved line.  Height =
z_ref(u) + banking(u) * v + grid(u, v) (bilinear in the grid).
Binary CRG formats (KRBI, KDBI) are not read.

The parsing is :mod:`.crg_parse` (:func:`read_crg`), the reference line's geometry
:mod:`.crg_geometry`; this module applies the MODS and the NaN handling and is the road.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..errors import FileFormatError, InvalidValueError
from .base import Road, RoadExtentError, check_finite_point
from .crg_geometry import CrgReferenceLine
from .crg_parse import _MAX_TURN, _MIN_INC, MIN_INCREMENT, _field, read_crg


class CrgRoad(CrgReferenceLine, Road):
    """An OpenCRG surface; ``height(x, y)`` in the inertial frame [m] (see module doc).

    The defined area is u in [u_begin, u_end], v in [v_right, v_left] (curved
    coordinates) less the cells that GRID_NAN_MODE 0 leaves undefined; :attr:`extent` is
    its x-y bounding box.  Outside, the ``extension`` policy applies in (u, v).
    """

    name = "crg"

    def __init__(self, data: dict[str, Any], extension: str = "error", mu: float = 1.0) -> None:
        self.data = data
        p = data.get("source", data["path"])
        self.name = Path(data["path"]).stem
        mods = data["mods"]
        opts = data["opts"]
        for key in ("bdmu", "bdmv"):
            if key in opts and opts[key] not in (0, 1, 2, 3, 4):
                raise InvalidValueError(p, _field(data, key), opts[key], "border mode must be 0, 1, 2, 3 or 4")
        if extension == "file":
            bdm = int(opts.get("bdmu", 2))
            extension = {0: "error", 1: "flat", 2: "hold"}.get(bdm, "hold")
            self._flat_zero = bdm == 1
        else:
            self._flat_zero = False
        super().__init__(mu=mu, extension=extension)
        head = dict(data["head"])
        z = np.array(data["z"], dtype=float)
        u = np.array(data["u"], dtype=float)
        v = np.array(data["v"], dtype=float)
        phi = None if data["phi"] is None else np.array(data["phi"], dtype=float)
        slope = None if data["slope"] is None else np.array(data["slope"], dtype=float)
        bank = None if data["bank"] is None else np.array(data["bank"], dtype=float)
        row_lines = data.get("row_lines") or list(range(1, z.shape[0] + 1))
        default_mods = mods is None
        if default_mods:
            mods = {"gnan": 2.0, "rptp": 0.0}
        m = dict(mods)
        # -- scaling mods
        z *= m.get("szgd", 1.0)
        sslp, sbkg = m.get("sslp", 1.0), m.get("sbkg", 1.0)
        slth, swth = m.get("slth", 1.0), m.get("swth", 1.0)
        for key, val in (("slth", slth), ("swth", swth)):
            if val <= 0:
                raise InvalidValueError(p, _field(data, key), val, "scale must be > 0")
        u = u[0] + (u - u[0]) * slth
        v = v * swth
        for axis, arr, key in (("u", u, "slth"), ("v", v, "swth")):
            if np.any(np.diff(arr) < _MIN_INC):
                raise InvalidValueError(
                    p,
                    _field(data, key),
                    m.get(key, 1.0),
                    f"the scaled {axis} increment {float(np.min(np.diff(arr))):.3g} m is below "
                    f"the OpenCRG minimum {MIN_INCREMENT:g} m",
                )
        if "scrv" in m and phi is not None:
            d = np.diff(np.unwrap(phi)) * m["scrv"]
            phi = np.concatenate([[phi[0]], phi[0] + np.cumsum(d)])
        # -- NaN handling (OpenCRG GRID_NAN_MODE, see the module doc)
        gnan = m.get("gnan", 2.0)
        if gnan not in (0, 1, 2):
            raise InvalidValueError(
                p,
                _field(data, "gnan"),
                gnan,
                "must be 0 (keep undefined), 1 (set to GRID_NAN_OFFSET) or 2 (last valid value of the cross section)",
            )
        gnan = int(gnan)
        gnao = m.get("gnao", 0.0)
        if gnan == 0 and "gnao" in m:
            raise InvalidValueError(
                p,
                _field(data, "gnao"),
                gnao,
                "GRID_NAN_MODE = 0 keeps the cells undefined: an offset has nothing to "
                "apply to (OpenCRG rejects the pair); remove it or use mode 1 or 2",
            )
        self.missing = np.isnan(z)
        filled = z.copy()  # keep-last values: used by "hold" where mode 0 keeps NaN
        for i in range(z.shape[0]):
            row = z[i]
            ok = np.flatnonzero(~np.isnan(row))
            where = f"line {row_lines[i]}: cross section {i + 1}"
            if ok.size == 0:
                raise FileFormatError(p, where, "all *missing*", "a cross section needs at least one value")
            r, l = ok[0], ok[-1]
            if ok.size != l - r + 1:
                raise FileFormatError(
                    p, where, "*missing* inside", "missing cells are allowed only at the edges of a cross section"
                )
            filled[i, :r] = row[r]
            filled[i, l + 1 :] = row[l]
            if gnan == 2:
                row[:r] = row[r] + gnao
                row[l + 1 :] = row[l] + gnao
            elif gnan == 1:
                row[:r] = gnao
                row[l + 1 :] = gnao
        if gnan != 0:
            filled = z
        self.u, self.v, self.z = u, v, z
        self._zf = filled
        self._undefined = self.missing if gnan == 0 and self.missing.any() else None
        nu = u.size
        uinc = (u[-1] - u[0]) / (nu - 1)
        self.uinc = uinc
        # -- reference line
        pbeg = head.get("pbeg", 0.0)
        if phi is None:
            phi = np.full(nu - 1, pbeg)
        turn = np.abs(np.angle(np.exp(1j * np.diff(phi))))
        if np.any(turn >= _MAX_TURN):
            i = int(np.flatnonzero(turn >= _MAX_TURN)[0])
            raise InvalidValueError(
                p,
                f"line {row_lines[i + 2]}: reference line phi",
                float(phi[i + 1]),
                f"the heading turns by {math.degrees(turn[i]):.1f} deg from the previous "
                f"segment (at most 179 deg): the reference line folds back on itself",
            )
        xbeg, ybeg = head.get("xbeg", 0.0), head.get("ybeg", 0.0)
        rx = np.concatenate([[xbeg], xbeg + np.cumsum(uinc * np.cos(phi))])
        ry = np.concatenate([[ybeg], ybeg + np.cumsum(uinc * np.sin(phi))])
        sbeg = head.get("sbeg", 0.0) * sslp
        if slope is None:
            slope = np.full(nu - 1, sbeg)
        else:
            slope = slope * sslp
        rz = head.get("zbeg", 0.0) + np.concatenate([[0.0], np.cumsum(uinc * slope)])
        if bank is None:
            bb, be = head.get("bbeg", 0.0), head.get("bend", head.get("bbeg", 0.0))
            bank = np.linspace(bb, be, nu)
        bank = bank * sbkg
        self.rx, self.ry, self.rz, self.phi, self.bank = rx, ry, rz, phi, bank
        self._build_normals()
        # -- re-positioning
        byref = any(k in m for k in ("rptu", "rpfu", "rptv", "rpfv", "rptx", "rpty", "rptz", "rptp", "rpou", "rpov"))
        byoff = any(k in m for k in ("rlop", "rlox", "rloy", "rloz"))
        if byref:
            if "rpfu" in m:
                ru = u[0] + m["rpfu"] * (u[-1] - u[0])
            else:
                ru = m.get("rptu", u[0])
            ru += m.get("rpou", 0.0)
            if "rpfv" in m:
                rv = v[0] + m["rpfv"] * (v[-1] - v[0])
            else:
                rv = m.get("rptv", 0.0)
            rv += m.get("rpov", 0.0)
            px, py = self.uv_to_xy(ru, rv)
            # the filled grid: a refpoint on a cell that mode 0 keeps undefined still has a height
            pz = float(self._z_uv(np.array([ru]), np.array([rv]))[0])
            pphi = float(self._phi_at(np.array([ru]))[0])
            self._transform(
                m.get("rptp", 0.0) - pphi,
                float(px),
                float(py),
                m.get("rptx", 0.0),
                m.get("rpty", 0.0),
                m.get("rptz", 0.0) - pz,
            )
        elif byoff:
            rot = m.get("rlop", 0.0)
            cx, cy = m.get("rlrx", self.rx[0]), m.get("rlry", self.ry[0])
            self._transform(rot, cx, cy, cx + m.get("rlox", 0.0), cy + m.get("rloy", 0.0), m.get("rloz", 0.0))
        corners_u = np.concatenate([u, u[::-1]])
        corners_v = np.concatenate([np.full(nu, v[0]), np.full(nu, v[-1])])
        cx, cy = self.uv_to_xy(corners_u, corners_v)
        self.extent = (float(cx.min()), float(cx.max()), float(cy.min()), float(cy.max()))
        # values of the file within MAX_ABS_M cannot overflow here; this guards combinations
        # (a huge scale times a huge offset ...) and keeps NaN out of every query
        for label, arr in (
            ("reference line x", self.rx),
            ("reference line y", self.ry),
            ("reference line z", self.rz),
            ("banking", self.bank),
            ("u", u),
            ("v", v),
            ("grid z", self._zf),
            ("extent", np.array(self.extent)),
            ("reference line normals", np.concatenate([self.nx, self.ny])),
        ):
            if not np.all(np.isfinite(arr)):
                raise InvalidValueError(
                    p,
                    label,
                    "non-finite",
                    "overflows after applying the file's scaling and re-positioning modifiers; check their magnitudes",
                )
        self._metadata = {
            "source": str(p),
            "format": f"OpenCRG {data['format']}",
            "u_range": [float(u[0]), float(u[-1])],
            "v_range": [float(v[0]), float(v[-1])],
            "nu": int(nu),
            "nv": int(v.size),
            "missing_cells": int(self.missing.sum()),
            "grid_nan_mode": gnan,
            "default_mods": default_mods,
            "undefined_cells": 0 if self._undefined is None else int(self._undefined.sum()),
            "curved": bool(np.ptp(np.unwrap(phi)) > 1e-12),
        }

    # -- protocol ----------------------------------------------------------
    def _outside_uv(self, u: NDArray[np.float64], v: NDArray[np.float64]) -> NDArray[np.bool_]:
        eps = 1e-9
        inside: NDArray[np.bool_] = (
            (u >= self.u[0] - eps) & (u <= self.u[-1] + eps) & (v >= self.v[0] - eps) & (v <= self.v[-1] + eps)
        )
        return ~inside

    def height(self, x: ArrayLike, y: ArrayLike) -> NDArray[np.float64]:
        """Road height z [m] at inertial (x, y) [m]; never NaN (see the class and module doc)."""
        x, y = np.broadcast_arrays(np.asarray(x, dtype=float), np.asarray(y, dtype=float))
        check_finite_point(self.name, x, y)
        u, v = self.xy_to_uv(x, y)
        out = self._outside_uv(u, v)
        if np.any(out):
            if self.extension == "error":
                i = int(np.flatnonzero(out.ravel())[0])
                raise RoadExtentError(
                    self.name,
                    "point (x, y)",
                    (float(x.ravel()[i]), float(y.ravel()[i])),
                    f"outside the CRG grid: (u, v) = ({float(u.ravel()[i]):.4g}, {float(v.ravel()[i]):.4g}) m, "
                    f"grid u in [{self.u[0]}, {self.u[-1]}], v in [{self.v[0]}, {self.v[-1]}] m "
                    f"(x-y bounding box {self.extent}); pass extension='hold' or 'flat'",
                )
            u = np.clip(u, self.u[0], self.u[-1])
            v = np.clip(v, self.v[0], self.v[-1])
        z, undefined = self._eval_uv(u, v)
        off = out if undefined is None else (out | undefined)
        if undefined is not None and np.any(undefined & ~out) and self.extension == "error":
            i = int(np.flatnonzero((undefined & ~out).ravel())[0])
            raise RoadExtentError(
                self.name,
                "point (x, y)",
                (float(x.ravel()[i]), float(y.ravel()[i])),
                f"on an undefined part of the CRG grid at (u, v) = ({float(u.ravel()[i]):.4g}, "
                f"{float(v.ravel()[i]):.4g}) m: *missing* cells that GRID_NAN_MODE = 0 keeps undefined; "
                f"pass extension='hold' (last valid value) or 'flat', or use GRID_NAN_MODE 1 or 2",
            )
        if self.extension == "flat" and np.any(off):
            z = np.where(off, 0.0 if self._flat_zero else self.flat_level(), z)
        return z

    def _outside(self, x: NDArray[np.float64], y: NDArray[np.float64]) -> NDArray[np.bool_]:
        u, v = self.xy_to_uv(x, y)
        return self._outside_uv(u, v)

    def _apply_extent(
        self, x: NDArray[np.float64], y: NDArray[np.float64]
    ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        self.height(x, y)  # raises for points off the grid under the "error" policy
        return x, y

    def _height(self, x: NDArray[np.float64], y: NDArray[np.float64]) -> NDArray[np.float64]:
        u, v = self.xy_to_uv(x, y)
        return self._z_uv(np.clip(u, self.u[0], self.u[-1]), np.clip(v, self.v[0], self.v[-1]))

    def flat_level(self) -> float:
        edge = np.concatenate([self.z[0], self.z[-1], self.z[:, 0], self.z[:, -1]])
        if np.all(np.isnan(edge)):
            edge = np.concatenate([self._zf[0], self._zf[-1], self._zf[:, 0], self._zf[:, -1]])
        return float(np.nanmean(edge) + np.mean(self.rz))

    def grid_points(self) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
        """(x, y, z) [m] of every grid node (after NaN handling and mods; z is NaN at the
        nodes GRID_NAN_MODE 0 keeps undefined)."""
        U, V = np.meshgrid(self.u, self.v, indexing="ij")
        X, Y = self.uv_to_xy(U, V)
        Z = self._z_uv(U, V)
        if self._undefined is not None:
            Z = np.where(self._undefined, np.nan, Z)
        return X, Y, Z

    def statistics(self) -> dict[str, float]:
        """Min, max, mean, RMS about the mean [m] of the elevation grid: its defined cells (the
        undefined ones of GRID_NAN_MODE 0 left out, their count is ``metadata["undefined_cells"]``),
        the reference line's z not included."""
        z = self.z[~np.isnan(self.z)]
        return {
            "z_min": float(z.min()),
            "z_max": float(z.max()),
            "z_mean": float(z.mean()),
            "z_rms": float(np.sqrt(np.mean((z - z.mean()) ** 2))),
        }


def load_crg(path: str | Path, extension: str = "error", mu: float = 1.0) -> CrgRoad:
    """Read an OpenCRG text file (see module doc) into a :class:`CrgRoad`.

    ``extension``: ``"error"`` (default), ``"hold"``, ``"flat"`` or ``"file"`` (the
    file's BORDER_MODE_U option).  Errors name the file path as given, the line and the value.
    """
    return CrgRoad(read_crg(path), extension=extension, mu=mu)
