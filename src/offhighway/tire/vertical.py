"""Vertical tyre model: load-deflection, bottoming, damping, loaded and effective rolling radius.

Deflection ``rho`` [m] is ``R0 - loaded radius`` (positive in compression);
the vertical force Fz [N] is positive pushing the wheel up.  A tyre with
``rho <= 0`` has lifted off: Fz = 0 (and no force at all).  The damping force
never pulls the wheel down (Fz is clipped at 0).
"""

from __future__ import annotations

import copy
import math
from typing import Any, cast

import numpy as np

from ..errors import FileFormatError, InvalidValueError, MissingFieldError
from ._types import FloatArray
from .tir import TABLE_UNITS, TirFile


def _table(tir: TirFile, section: str, r0: float | None = None) -> tuple[FloatArray, FloatArray] | None:
    """(pen [m], fz [N]) arrays of a two-column table, columns by header name when given; None
    when the file has no such section.

    A section that is there must hold a usable curve: two columns ``{pen fz}``, at least two
    rows, deflections from 0 to ``r0`` [m] strictly increasing, loads >= 0 not decreasing,
    every slope finite -- else :class:`~offhighway.errors.FileFormatError` (the shape) or
    :class:`~offhighway.errors.InvalidValueError` (a value), naming the file and the line.
    """
    tab = tir.tables.get(section)
    if tab is None:
        if section in tir.sections:
            raise FileFormatError(
                tir.path,
                f"[{section}]",
                None,
                "the section has no table rows: give at least two rows 'pen fz' "
                "(deflection, vertical force) or remove the section",
            )
        return None
    where = f"line {tab.line}: [{section}]"
    if not tab.rows:
        raise FileFormatError(
            tir.path, where, tab.columns, "table header without rows: give at least two rows 'pen fz'"
        )
    cols = tab.columns or ["pen", "fz"]
    if len(cols) != 2 or set(cols) != {"pen", "fz"} or len(tab.rows[0]) != 2:
        raise FileFormatError(
            tir.path, where, tab.columns or tab.rows[0], "expected two columns {pen fz} (deflection, vertical force)"
        )
    if len(tab.rows) < 2:
        raise FileFormatError(
            tir.path, where, tab.rows, "a curve needs at least two rows 'pen fz' (deflection, vertical force)"
        )
    units = TABLE_UNITS[section]
    rows = cast("list[list[float]]", tir.table_si(section, [units[c] for c in cols]))  # the table is there (tab)
    arr = np.array([r[:2] for r in rows], dtype=np.float64)
    pen, fz = (arr[:, 0], arr[:, 1]) if cols[0] == "pen" else (arr[:, 1], arr[:, 0])
    lines = tab.row_lines if len(tab.row_lines) == len(rows) else [tab.line] * len(rows)

    def bad(i: int, cls: type[FileFormatError] | type[InvalidValueError], reason: str) -> Exception:
        return cls(tir.path, f"line {lines[i]}: [{section}]", tab.rows[i], reason)

    for i in range(len(pen)):
        if not (math.isfinite(pen[i]) and math.isfinite(fz[i])):
            raise bad(i, InvalidValueError, "values must be finite")
        if pen[i] < 0 or (r0 is not None and pen[i] > r0):
            raise bad(
                i,
                InvalidValueError,
                f"deflection {pen[i]:g} m outside 0 .. UNLOADED_RADIUS {r0 if r0 is not None else math.inf:g} m",
            )
        if fz[i] < 0:
            raise bad(i, InvalidValueError, f"vertical force {fz[i]:g} N must be >= 0")
        if i and not pen[i] > pen[i - 1]:
            raise bad(i, FileFormatError, "deflections must increase strictly from row to row")
        if i and fz[i] < fz[i - 1]:
            raise bad(i, FileFormatError, "the load must not decrease with deflection")
    with np.errstate(all="ignore"):
        slopes = np.diff(fz) / np.diff(pen)
    if not np.all(np.isfinite(slopes)):
        i = int(np.flatnonzero(~np.isfinite(slopes))[0]) + 1
        raise bad(i, InvalidValueError, "the slope to this row overflows (rows too close for their load step)")
    return pen, fz


def _interp_extrap(x: Any, xp: FloatArray, fp: FloatArray) -> FloatArray:
    """Piecewise linear through (xp, fp), continued with the last segment's slope above
    ``xp[-1]`` and held at ``fp[0]`` below ``xp[0]``."""
    x = np.asarray(x, dtype=float)
    y: FloatArray = np.interp(x, xp, fp)
    if len(xp) >= 2:
        slope = (fp[-1] - fp[-2]) / (xp[-1] - xp[-2])
        y = np.where(x > xp[-1], fp[-1] + slope * (x - xp[-1]), y)
    return y


class VerticalModel:
    """Fz(rho, rho_dot) from a .tir file.

    * ``[DEFLECTION_LOAD_CURVE]`` {pen fz} when present (linear interpolation,
      continued with the last slope), else ``VERTICAL_STIFFNESS * rho``;
    * plus ``[BOTTOMING_CURVE]`` {pen fz} (force added once the deflection
      exceeds its first non-zero point), or ``BOTTOM_STIFF * (rho - rho_b)``
      with ``rho_b = R0 - RIM_RADIUS - BOTTOM_OFFST`` when those are given;
    * plus ``VERTICAL_DAMPING * rho_dot``; clipped at 0; zero when ``rho <= 0``.
    """

    #: factor on the elastic load-deflection part (stiffness or [DEFLECTION_LOAD_CURVE]); bottoming
    #: and damping are not scaled.  MF 6.x: ``1 + PFZ1 dpi`` at the inflation pressure (:meth:`scaled`)
    spring_scale: float = 1.0

    def __init__(self, tir: TirFile, r0: float, fnomin: float):
        self.path = tir.path
        self.r0 = r0
        self.fnomin = fnomin
        self.curve = _table(tir, "DEFLECTION_LOAD_CURVE", r0)
        self.bottoming = _table(tir, "BOTTOMING_CURVE", r0)
        cz = tir.get_si("VERTICAL_STIFFNESS")
        if cz is None and self.curve is None:
            raise MissingFieldError(
                tir.path,
                "[VERTICAL] VERTICAL_STIFFNESS",
                None,
                "required unless a [DEFLECTION_LOAD_CURVE] table is given",
            )
        if cz is not None and not (math.isfinite(cz) and cz > 0):
            raise InvalidValueError(
                tir.path, f"line {tir.line_of('VERTICAL_STIFFNESS')}: VERTICAL_STIFFNESS", cz, "must be > 0 N/m"
            )
        self.damping = float(tir.get_si("VERTICAL_DAMPING", 0.0))
        if self.damping < 0:
            raise InvalidValueError(
                tir.path,
                f"line {tir.line_of('VERTICAL_DAMPING')}: VERTICAL_DAMPING",
                self.damping,
                "must be >= 0 N s/m",
            )
        self.bottom_stiff = tir.get_si("BOTTOM_STIFF")
        off = tir.get_si("BOTTOM_OFFST", 0.0)
        rim = tir.get_si("RIM_RADIUS")
        self.bottom_start = (r0 - rim - off) if (self.bottom_stiff is not None and rim is not None) else None
        #: stiffness used for the effective rolling radius (MF 5.2 uses VERTICAL_STIFFNESS);
        #: with a curve only, the secant stiffness at FNOMIN
        self.stiffness = float(cz) if cz is not None else fnomin / float(self._invert_spring(fnomin))

    def scaled(self, factor: float) -> "VerticalModel":
        """A copy whose elastic load-deflection part (and :attr:`stiffness`) is ``factor`` [-] times
        this one's (MF 6.x pressure dependence ``1 + PFZ1 dpi``); bottoming and damping unchanged."""
        if not (math.isfinite(factor) and factor > 0.0):
            raise InvalidValueError(
                self.path,
                "PFZ1 (pressure effect on vertical stiffness)",
                factor,
                "the vertical stiffness factor 1 + PFZ1 dpi must be > 0 at this pressure",
            )
        v = copy.copy(self)
        v.spring_scale = self.spring_scale * factor
        v.stiffness = self.stiffness * factor
        return v

    # ------------------------------------------------------------------ forces
    def spring_force(self, rho: Any) -> FloatArray:
        """Elastic vertical force [N] at deflection ``rho`` [m] (no damping, no clipping of rho)."""
        rho = np.asarray(rho, dtype=float)
        if self.curve is not None:
            f = _interp_extrap(np.maximum(rho, 0.0), *self.curve) * self.spring_scale
        else:
            f = self.stiffness * np.maximum(rho, 0.0)
        if self.bottoming is not None:
            f = f + _interp_extrap(np.maximum(rho, 0.0), *self.bottoming)
        elif self.bottom_start is not None:
            f = f + self.bottom_stiff * np.maximum(rho - self.bottom_start, 0.0)
        return np.where(rho > 0, f, 0.0)

    def force(self, rho: Any, rho_dot: Any = 0.0) -> FloatArray:
        """Fz [N] >= 0 at deflection ``rho`` [m] and deflection rate ``rho_dot`` [m/s]
        (positive when compressing); zero on lift-off (``rho <= 0``)."""
        rho = np.asarray(rho, dtype=float)
        f = self.spring_force(rho) + self.damping * np.asarray(rho_dot, dtype=float)
        return np.where(rho > 0, np.maximum(f, 0.0), 0.0)

    def _invert_spring(self, fz: float) -> float:
        """Static deflection [m] at load ``fz`` [N] (scalar), by bisection on the monotone spring."""
        if fz <= 0:
            return 0.0
        if self.curve is None and self.bottoming is None and self.bottom_start is None:
            return fz / self.stiffness
        lo, hi = 0.0, 0.01
        while float(self.spring_force(hi)) < fz:
            hi *= 2.0
            if hi > 100.0:
                raise InvalidValueError(self.path, "load", fz, "beyond the tyre's load-deflection data")
        for _ in range(200):
            mid = 0.5 * (lo + hi)
            if float(self.spring_force(mid)) < fz:
                lo = mid
            else:
                hi = mid
            if hi - lo < 1e-13:
                break
        return 0.5 * (lo + hi)

    def static_deflection(self, fz: Any) -> FloatArray | float:
        """Deflection [m] at which the spring carries ``fz`` [N] (vectorised)."""
        fz = np.asarray(fz, dtype=float)
        out = np.vectorize(self._invert_spring, otypes=[float])(fz)
        return out if out.ndim else float(out)
