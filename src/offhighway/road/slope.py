"""A constant grade and cross slope laid under any road, and the tilt table's plane.

:class:`SlopedRoad` adds an inclined plane to a base road::

    z(x, y) = base.height(x, y) + x tan(grade) + y tan(cross)

in the inertial frame (ISO 8855: x forward, y left, z up; metres).  A positive ``grade``
rises towards +x (uphill for a vehicle driving along +x); a positive ``cross`` rises
towards +y, i.e. the vehicle's left side is up when it drives along +x.  The plane passes
through the origin, so the base road keeps its own height there.

The plane continues everywhere; the base road's extent and extension policy apply to the
base only (a base that is held or continued flat beyond its extent still lies on the
plane).  Its friction is the base road's.

Angles: :class:`SlopedRoad` takes radians (SI, as everything inside the package); the
convenience functions :func:`sloped`, :func:`plane` and :func:`tilt_plane` take degrees and
say so in their argument names.  Each angle is bounded by :data:`MAX_SLOPE_DEG` (an open
bound): beyond 60 degrees no wheeled vehicle stands and a typo such as ``grade=100``
(percent meant) is refused instead of building a 80 degree wall.

The tilt table (:func:`tilt_plane`) uses one heading convention, shared with
:mod:`offhighway.vehicle.stability_angle`: the vehicle stands at the origin heading along +x;
the heading ``psi`` is the angle of the vehicle's x axis from the platform's tilt axis, and
the platform is the plane ``z = tan(beta) (x sin(psi) + y cos(psi))``.  So ``psi = 0``: left
side up (the right side downhill); 90 deg: nose up; 180 deg: right side up; 270 deg: nose
down.  Its grade and cross slope are ``atan(tan(beta) sin(psi))`` and
``atan(tan(beta) cos(psi))``.
"""
from __future__ import annotations

import math

import numpy as np

from ..checks import finite_number
from ..errors import InvalidValueError
from .base import FlatRoad, Road, check_finite_point

#: largest |grade|, |cross slope| or tilt angle [deg] accepted (open bound)
MAX_SLOPE_DEG = 60.0


def check_slope_deg(source, field: str, value) -> float:
    """``value`` [deg] as a float with |value| < :data:`MAX_SLOPE_DEG`, else
    :class:`~offhighway.errors.InvalidValueError` naming ``source`` and ``field``."""
    return finite_number(source, field, value, -MAX_SLOPE_DEG, MAX_SLOPE_DEG, unit="deg",
                         low_open=True, high_open=True)


class SlopedRoad(Road):
    """``base`` with the plane ``x tan(grade) + y tan(cross)`` added (see the module doc).

    Parameters
    ----------
    base: any :class:`~offhighway.road.base.Road`.
    grade: slope angle along x [rad], positive rising towards +x.
    cross: slope angle along y [rad], positive rising towards +y (the vehicle's left).
    name: the road's name (default ``"<base name>+slope"``).
    metadata: extra descriptive facts merged into :attr:`metadata`.
    """

    def __init__(self, base: Road, grade: float = 0.0, cross: float = 0.0, name: str | None = None,
                 metadata: dict | None = None):
        src = name or "sloped road"
        if not isinstance(base, Road):
            raise InvalidValueError(src, "base", type(base).__name__, "must be a Road (offhighway.road)")
        limit = math.radians(MAX_SLOPE_DEG)
        for nm, v in (("grade", grade), ("cross", cross)):
            finite_number(src, nm, v, -limit, limit, unit="rad", low_open=True, high_open=True)
        self.name = name or f"{base.name}+slope"
        super().__init__(extent=base.extent, mu=base.mu, extension=base.extension)
        self.base = base
        self.grade, self.cross = float(grade), float(cross)
        #: dz/dx and dz/dy of the plane [m/m]
        self.slope_x, self.slope_y = math.tan(self.grade), math.tan(self.cross)
        meta = {"base": base.describe(), "grade_deg": math.degrees(self.grade),
                "cross_deg": math.degrees(self.cross), "slope_x": self.slope_x, "slope_y": self.slope_y}
        meta.update(metadata or {})
        self._metadata = meta

    def _plane(self, x, y):
        return x * self.slope_x + y * self.slope_y

    def height(self, x, y):
        """Road height z [m] at (x, y) [m]: the base road's plus the plane's."""
        x, y = np.broadcast_arrays(np.asarray(x, dtype=float), np.asarray(y, dtype=float))
        check_finite_point(self.name, x, y)
        with np.errstate(over="ignore", invalid="ignore"):     # an overflow is reported below
            z = self.base.height(x, y) + self._plane(x, y)
        if not np.all(np.isfinite(z)):
            # finite query points so far out that the plane's height overflows
            i = int(np.flatnonzero(~np.isfinite(z).ravel())[0])
            raise InvalidValueError(self.name, "point (x, y)", (float(x.ravel()[i]), float(y.ravel()[i])),
                                    "the sloped road's height overflows there; query points must be "
                                    "within +-1e300 m")
        return z

    def _height(self, x, y):
        return self.base._height(x, y) + self._plane(x, y)

    def flat_level(self) -> float:
        """The base road's level outside its extent (the ``"flat"`` policy holds the base
        level; the plane is added on top of it)."""
        return self.base.flat_level()

    def normal(self, x, y, h: float = 1e-3):
        """Unit surface normal (nx, ny, nz), nz > 0: the base road's gradient (from its own
        :meth:`normal`) plus the plane's, ``n = (-dz/dx, -dz/dy, 1) / norm``."""
        x, y = np.broadcast_arrays(np.asarray(x, dtype=float), np.asarray(y, dtype=float))
        check_finite_point(self.name, x, y)
        nb = np.asarray(self.base.normal(x, y, h), dtype=float)
        gx = -nb[..., 0] / nb[..., 2] + self.slope_x
        gy = -nb[..., 1] / nb[..., 2] + self.slope_y
        n = np.stack([-gx, -gy, np.ones_like(gx)], axis=-1)
        return n / np.linalg.norm(n, axis=-1, keepdims=True)

    def friction(self, x, y):
        """The base road's friction scaling [-] at (x, y)."""
        return self.base.friction(x, y)

    def statistics(self) -> dict:
        """The base road's statistics (``{}`` when it has none); the slopes are in :attr:`metadata`."""
        return dict(self.base.statistics()) if hasattr(self.base, "statistics") else {}


def sloped(road: Road, grade_deg: float = 0.0, cross_deg: float = 0.0) -> SlopedRoad:
    """``road`` with a constant grade and cross slope under it (:class:`SlopedRoad`).

    ``grade_deg`` [deg]: positive rises towards +x; ``cross_deg`` [deg]: positive rises towards
    +y (the left of a vehicle driving along +x).  Each within +-:data:`MAX_SLOPE_DEG` (open).
    A 10 % grade is ``grade_deg = math.degrees(math.atan(0.10))`` = 5.71 deg."""
    src = "sloped()"
    g = check_slope_deg(src, "grade_deg", grade_deg)
    c = check_slope_deg(src, "cross_deg", cross_deg)
    return SlopedRoad(road, math.radians(g), math.radians(c))


def plane(grade_deg: float = 0.0, cross_deg: float = 0.0, mu: float = 1.0) -> SlopedRoad:
    """The unbounded plane ``z = x tan(grade) + y tan(cross)`` (angles in deg, signs as
    :func:`sloped`), friction scaling ``mu``."""
    src = "plane()"
    g = check_slope_deg(src, "grade_deg", grade_deg)
    c = check_slope_deg(src, "cross_deg", cross_deg)
    return SlopedRoad(FlatRoad(mu=mu), math.radians(g), math.radians(c), name="plane")


def tilt_slopes(beta_deg: float, heading_deg: float) -> tuple[float, float]:
    """``(dz/dx, dz/dy)`` [m/m] of the tilt table's plane at tilt ``beta_deg`` and vehicle
    heading ``heading_deg`` (convention: the module doc): ``tan(beta) (sin(psi), cos(psi))``.
    ``beta_deg`` in [0, :data:`MAX_SLOPE_DEG`), ``heading_deg`` in [0, 360)."""
    src = "tilt_plane()"
    beta = finite_number(src, "beta_deg", beta_deg, 0.0, MAX_SLOPE_DEG, unit="deg", high_open=True)
    psi = finite_number(src, "heading_deg", heading_deg, 0.0, 360.0, unit="deg", high_open=True)
    t = math.tan(math.radians(beta))
    p = math.radians(psi)
    return t * math.sin(p), t * math.cos(p)


def tilt_plane(beta_deg: float, heading_deg: float, mu: float = 1.0) -> SlopedRoad:
    """The tilt table's platform ``z = tan(beta) (x sin(psi) + y cos(psi))`` for a vehicle at the
    origin heading along +x (``psi`` = ``heading_deg``: 0 left side up, 90 nose up, 180 right side
    up, 270 nose down; ``beta`` = ``beta_deg`` >= 0 the platform's tilt), friction scaling ``mu``.
    Its metadata names ``beta_deg`` and ``heading_deg``."""
    sx, sy = tilt_slopes(beta_deg, heading_deg)
    return SlopedRoad(FlatRoad(mu=mu), math.atan(sx), math.atan(sy), name="tilt-plane",
                      metadata={"beta_deg": float(beta_deg), "heading_deg": float(heading_deg)})
