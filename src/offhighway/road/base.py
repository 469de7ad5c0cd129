"""The road protocol shared by every model.

A road gives, at ground-plane points (x, y) of the inertial frame (ISO 8855: x
forward, y left, z up; metres):

* ``height(x, y)`` -> z [m], numpy-broadcast over x and y;
* ``normal(x, y)`` -> unit surface normal, shape ``broadcast(x, y).shape + (3,)``;
* ``friction(x, y)`` -> road friction scaling (1.0 = the tyre file's own mu);
* ``extent`` -> ``(x_min, x_max, y_min, y_max)`` [m] of the defined area.

Query points must be finite: a NaN or infinite x or y raises
:class:`~offhighway.errors.InvalidValueError` naming the point (a road never returns a
NaN height).  Querying outside ``extent`` raises :class:`RoadExtentError`
naming the point and the extent, unless the road's ``extension`` policy says
otherwise:

* ``"error"`` (default): raise :class:`RoadExtentError`;
* ``"hold"``: the point is clamped onto the extent, i.e. the edge value continues;
* ``"flat"``: outside the extent the road is a horizontal plane at the *mean
  height of the extent's boundary* (sampled at 201 points per finite edge, see
  :meth:`Road.flat_level`); the normal there is vertical.  Use it for roads
  that are driven onto from / off to level ground.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..checks import finite_number
from ..errors import InputError, InvalidValueError
from ..fileio import read_input_bytes

#: largest |coordinate|, |height| or |increment| [m] (and |slope| [m/m]) a road file or a road
#: constructor may give: 1e9 m, a million kilometres.  No road is that large, and with every
#: value below it no sum or product the readers form can overflow to inf or NaN.
MAX_ABS_M = 1e9


def is_number(token: str) -> bool:
    """Whether a text token of a road file reads as a float."""
    try:
        float(token)
        return True
    except ValueError:
        return False


#: largest road file read [bytes] (a 1 km x 10 m OpenCRG grid at 1 cm is about 100 MB of text)
MAX_ROAD_FILE_BYTES = 512 * 1024**2


def read_road_text(path: str | Path, what: str, encoding: str) -> tuple[Path, str]:
    """``(Path, text)`` of a road file, or :class:`FileFormatError` naming the path as given
    when it cannot be read (missing, a folder, not a regular file, larger than
    :data:`MAX_ROAD_FILE_BYTES`, a name too long, a NUL in the name, ...:
    :func:`offhighway.fileio.read_input_bytes`).

    ``encoding`` ``"latin-1"`` decodes any bytes; otherwise undecodable bytes become U+FFFD
    (the parsers then report them as bad values with their line)."""
    raw = read_input_bytes(path, what, MAX_ROAD_FILE_BYTES)
    return Path(path), raw.decode(encoding, errors="replace")


def check_finite_point(name: str, x: NDArray[Any], y: NDArray[Any]) -> None:
    """Raise :class:`InvalidValueError` for the first query point with a NaN/inf coordinate."""
    bad = ~(np.isfinite(x) & np.isfinite(y))
    if np.any(bad):
        i = int(np.flatnonzero(bad.ravel())[0])
        raise InvalidValueError(
            name,
            "point (x, y)",
            (float(x.ravel()[i]), float(y.ravel()[i])),
            "road query points must be finite numbers [m]",
        )


def check_mu(src: str, mu: float) -> float:
    """The friction scaling ``mu`` as a float, or :class:`InvalidValueError` unless finite and >= 0."""
    return finite_number(src, "mu", mu, 0.0)


class RoadExtentError(InputError):
    """A point queried outside a road's defined area."""


class Road:
    """Base class: subclasses implement :meth:`_height` (and may override :meth:`normal`)."""

    name = "road"
    #: ``"error"`` | ``"hold"`` | ``"flat"`` -- what happens outside :attr:`extent`
    extension = "error"

    def __init__(
        self,
        extent: tuple[float, ...] | list[float] = (-math.inf, math.inf, -math.inf, math.inf),
        mu: float = 1.0,
        extension: str = "error",
    ) -> None:
        self.extent: tuple[float, ...] = tuple(float(v) for v in extent)
        self.mu = check_mu(self.name, mu)
        if extension not in ("error", "hold", "flat"):
            raise InvalidValueError(self.name, "extension", extension, "must be 'error', 'hold' or 'flat'")
        self.extension = extension

    # -- protocol -----------------------------------------------------------
    def height(self, x: ArrayLike, y: ArrayLike) -> NDArray[np.float64]:
        """Road height z [m] at (x, y) [m] (inertial frame, z up)."""
        xa, ya = np.broadcast_arrays(np.asarray(x, dtype=float), np.asarray(y, dtype=float))
        check_finite_point(self.name, xa, ya)
        if self.extension == "flat":
            outside = self._outside(xa, ya)
            if np.any(outside):
                z = np.full(xa.shape, self.flat_level())
                inside = ~outside
                if np.any(inside):
                    z[inside] = self._height(xa[inside], ya[inside])
                return z
            return self._height(xa, ya)
        xa, ya = self._apply_extent(xa, ya)
        return self._height(xa, ya)

    def flat_level(self) -> float:
        """Height [m] used outside the extent by the ``"flat"`` policy: the mean of
        :meth:`_height` along the finite edges of :attr:`extent` (0 if none is finite)."""
        cached: float | None = getattr(self, "_flat_level_cache", None)
        if cached is not None:
            return cached
        x0, x1, y0, y1 = self.extent
        samples: list[NDArray[np.float64]] = []

        def span(a: float, b: float, fallback: float) -> NDArray[np.float64]:
            if math.isfinite(a) and math.isfinite(b):
                return np.linspace(a, b, 201)
            return np.array([fallback])

        ys = span(y0, y1, 0.0)
        xs = span(x0, x1, 0.0)
        for xe in (x0, x1):
            if math.isfinite(xe):
                samples.append(self._height(np.full(ys.shape, xe), ys))
        for ye in (y0, y1):
            if math.isfinite(ye):
                samples.append(self._height(xs, np.full(xs.shape, ye)))
        level = float(np.nanmean(np.concatenate(samples))) if samples else 0.0
        self._flat_level_cache = level
        return level

    def _outside(self, x: NDArray[np.float64], y: NDArray[np.float64]) -> NDArray[np.bool_]:
        x0, x1, y0, y1 = self.extent
        return (x < x0) | (x > x1) | (y < y0) | (y > y1)

    def normal(self, x: ArrayLike, y: ArrayLike, h: float = 1e-3) -> NDArray[np.float64]:
        """Unit surface normal (nx, ny, nz), nz > 0, at (x, y) from central differences of
        :meth:`height` (step ``h`` m); shape ``broadcast(x, y).shape + (3,)``."""
        xa, ya = np.broadcast_arrays(np.asarray(x, dtype=float), np.asarray(y, dtype=float))
        if self.extension == "error":
            self._apply_extent(xa, ya)  # raise for the query point itself, not for x +- h
            x0, x1, y0, y1 = self.extent
            # one-sided differences at the very edge
            xp, xm = np.minimum(xa + h, x1), np.maximum(xa - h, x0)
            yp, ym = np.minimum(ya + h, y1), np.maximum(ya - h, y0)
            dx = np.where(xp - xm > 0, xp - xm, 1.0)
            dy = np.where(yp - ym > 0, yp - ym, 1.0)
            dzdx = (self.height(xp, ya) - self.height(xm, ya)) / dx
            dzdy = (self.height(xa, yp) - self.height(xa, ym)) / dy
            n = np.stack([-dzdx, -dzdy, np.ones_like(dzdx)], axis=-1)
            edge: NDArray[np.float64] = n / np.linalg.norm(n, axis=-1, keepdims=True)
            return edge
        dzdx = (self.height(xa + h, ya) - self.height(xa - h, ya)) / (2 * h)
        dzdy = (self.height(xa, ya + h) - self.height(xa, ya - h)) / (2 * h)
        n = np.stack([-dzdx, -dzdy, np.ones_like(dzdx)], axis=-1)
        unit: NDArray[np.float64] = n / np.linalg.norm(n, axis=-1, keepdims=True)
        return unit

    def friction(self, x: ArrayLike, y: ArrayLike) -> NDArray[np.float64]:
        """Road friction scaling [-] at (x, y) (multiplies the tyre's LMUX/LMUY)."""
        xa, _ = np.broadcast_arrays(np.asarray(x, dtype=float), np.asarray(y, dtype=float))
        return np.full(xa.shape, self.mu)

    @property
    def metadata(self) -> dict[str, Any]:
        """Descriptive facts about the road (name, source, synthetic flag, statistics ...)."""
        meta: dict[str, Any] | None = getattr(self, "_metadata", None)
        if meta is None:
            meta = {}
            self._metadata = meta
        meta.setdefault("name", self.name)
        return meta

    def describe(self) -> dict[str, Any]:
        """A JSON-ready summary: name, type, extent, extension policy, friction, metadata."""

        def num(v: float) -> float | str | None:
            return v if math.isfinite(v) else (None if math.isnan(v) else ("inf" if v > 0 else "-inf"))

        return {
            "name": self.name,
            "type": type(self).__name__,
            "extent": [num(v) for v in self.extent],
            "extension": self.extension,
            "mu": self.mu,
            "metadata": dict(self.metadata),
        }

    # -- helpers ------------------------------------------------------------
    def _height(
        self, x: NDArray[np.float64], y: NDArray[np.float64]
    ) -> NDArray[np.float64]:  # pragma: no cover - abstract
        raise NotImplementedError

    def _apply_extent(
        self, x: NDArray[np.float64], y: NDArray[np.float64]
    ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        x0, x1, y0, y1 = self.extent
        outside = (x < x0) | (x > x1) | (y < y0) | (y > y1)
        if not np.any(outside):
            return x, y
        if self.extension == "error":
            idx = np.flatnonzero(outside.ravel())[0]
            px, py = float(x.ravel()[idx]), float(y.ravel()[idx])
            raise RoadExtentError(
                self.name,
                "point (x, y)",
                (px, py),
                f"outside the road's extent x in [{x0}, {x1}], y in [{y0}, {y1}] m "
                f"(extension policy 'error'; pass extension='hold' or 'flat' to continue it)",
            )
        return np.clip(x, x0, x1), np.clip(y, y0, y1)


class FlatRoad(Road):
    """A horizontal plane at height ``z0`` [m], unbounded."""

    name = "flat"

    def __init__(self, z0: float = 0.0, mu: float = 1.0) -> None:
        super().__init__(mu=mu)
        if not (math.isfinite(z0) and abs(z0) <= MAX_ABS_M):
            raise InvalidValueError(self.name, "z0", z0, f"height must be finite, |z0| <= {MAX_ABS_M:g} m")
        self.z0 = float(z0)

    def _height(self, x: NDArray[np.float64], y: NDArray[np.float64]) -> NDArray[np.float64]:
        return np.full(np.shape(x), self.z0)

    def normal(self, x: ArrayLike, y: ArrayLike, h: float = 1e-3) -> NDArray[np.float64]:
        shape = np.broadcast(np.asarray(x), np.asarray(y)).shape
        n = np.zeros(shape + (3,))
        n[..., 2] = 1.0
        return n


def is_level_plane(road: object) -> bool:
    """Whether ``road`` is the level plane :class:`FlatRoad` (by type or by the name ``"flat"``): it
    exists everywhere and any grid cell samples it exactly, so the road grids sample it on 1 m
    cells and over wherever a vehicle may go."""
    return getattr(road, "name", "") == "flat" or type(road).__name__ == "FlatRoad"
