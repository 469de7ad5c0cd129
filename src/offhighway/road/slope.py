"""A constant grade and cross slope laid under any road, and the tilt table's plane.

:class:`SlopedRoad` adds an inclined plane to a base road::

    z(x, y) = base.height(x, y) + x tan(grade) + y tan(cross)

in the inertial frame (ISO 8855: x forward, y left, z up; metres).  A positive ``grade``
rises towards +x (uphill for a vehicle driving along +x); a positive ``cross`` rises
towards +y, i.e. the vehicle's left side is up when it drives along +x.  The plane passes
through the origin, so the base road keeps its own height there.

**Ramp-in** (``ramp_length`` > 0): the slope builds up along x from level ground.  The
slope angles grow with the blend ``w(x)``, 0 before ``ramp_start`` and 1 from
``ramp_start + ramp_length`` on, the quintic ``w = 10 t^3 - 15 t^4 + 6 t^5`` of
``t = (x - ramp_start) / ramp_length`` (value, slope and curvature continuous: C2)::

    dz/dy = w(x) tan(cross),   dz/dx = w(x) tan(grade) + y w'(x) tan(cross)
    z(x, y) = base.height(x, y) + W(x) tan(grade) + y w(x) tan(cross),   W(x) = integral of w up to x

So the road is the base road before the ramp (a vehicle starts on it level), the cross slope
twists in about the line y = 0 (which stays level) and beyond the ramp it is the plane of the
un-ramped road moved by ``ramp_start + ramp_length / 2`` along x (with no grade: the very same
plane).  Over the ramp the two tracks of a vehicle at y = +-b rise and fall by
``+-b tan(cross)`` -- the twist a banking transition of a road gives.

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
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..checks import finite_number
from ..errors import InvalidValueError
from .base import MAX_ABS_M, FlatRoad, Road, check_finite_point

#: largest |grade|, |cross slope| or tilt angle [deg] accepted (open bound)
MAX_SLOPE_DEG = 60.0


def check_slope_deg(source: str, field: str, value: object) -> float:
    """``value`` [deg] as a float with |value| < :data:`MAX_SLOPE_DEG`, else
    :class:`~offhighway.errors.InvalidValueError` naming ``source`` and ``field``."""
    return finite_number(source, field, value, -MAX_SLOPE_DEG, MAX_SLOPE_DEG, unit="deg", low_open=True, high_open=True)


class SlopedRoad(Road):
    """``base`` with the plane ``x tan(grade) + y tan(cross)`` added (see the module doc).

    Parameters
    ----------
    base: any :class:`~offhighway.road.base.Road`.
    grade: slope angle along x [rad], positive rising towards +x.
    cross: slope angle along y [rad], positive rising towards +y (the vehicle's left).
    name: the road's name (default ``"<base name>+slope"``).
    metadata: extra descriptive facts merged into :attr:`metadata`.
    ramp_start, ramp_length: the slope ramps in along x from ``ramp_start`` [m] over
        ``ramp_length`` [m] > 0 (see the module doc); ``ramp_length`` None (default): no ramp,
        the plane everywhere.  Each |value| <= :data:`~offhighway.road.base.MAX_ABS_M`.
    """

    def __init__(
        self,
        base: Road,
        grade: float = 0.0,
        cross: float = 0.0,
        name: str | None = None,
        metadata: dict[str, Any] | None = None,
        ramp_start: float = 0.0,
        ramp_length: float | None = None,
    ) -> None:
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
        #: dz/dx and dz/dy of the plane [m/m] (beyond the ramp, if any)
        self.slope_x, self.slope_y = math.tan(self.grade), math.tan(self.cross)
        #: start [m] and length [m] of the ramp-in along x (length None: no ramp)
        self.ramp_start = finite_number(src, "ramp_start", ramp_start, -MAX_ABS_M, MAX_ABS_M, unit="m")
        self.ramp_length = (
            None
            if ramp_length is None
            else finite_number(src, "ramp_length", ramp_length, 0.0, MAX_ABS_M, unit="m", low_open=True)
        )
        meta: dict[str, Any] = {
            "base": base.describe(),
            "grade_deg": math.degrees(self.grade),
            "cross_deg": math.degrees(self.cross),
            "slope_x": self.slope_x,
            "slope_y": self.slope_y,
        }
        if self.ramp_length is not None:
            meta.update(ramp_start=self.ramp_start, ramp_length=self.ramp_length)
        meta.update(metadata or {})
        self._metadata = meta

    def blend(self, x: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
        """``(w, dw/dx [1/m], W [m])`` of the ramp at stations ``x`` [m] (module doc); without a
        ramp ``(1, 0, x)``."""
        x = np.asarray(x, dtype=float)
        if self.ramp_length is None:
            return np.ones_like(x), np.zeros_like(x), x
        L = self.ramp_length
        t = np.clip((x - self.ramp_start) / L, 0.0, 1.0)
        w = t**3 * (10.0 + t * (-15.0 + 6.0 * t))
        dw = 30.0 * t**2 * (1.0 - t) ** 2 / L
        # the integral of w: L (2.5 t^4 - 3 t^5 + t^6) on the ramp, then x - ramp_start - L / 2
        big_w = np.where(x > self.ramp_start + L, x - self.ramp_start - 0.5 * L, L * t**4 * (2.5 + t * (-3.0 + t)))
        return w, dw, big_w

    def _plane(self, x: NDArray[np.float64], y: NDArray[np.float64]) -> NDArray[np.float64]:
        if self.ramp_length is None:
            return x * self.slope_x + y * self.slope_y
        w, _dw, big_w = self.blend(x)
        return big_w * self.slope_x + y * w * self.slope_y

    def _plane_gradient(
        self, x: NDArray[np.float64], y: NDArray[np.float64]
    ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """``(dz/dx, dz/dy)`` of the plane (with its ramp) at (x, y)."""
        if self.ramp_length is None:
            return np.full(np.shape(x), self.slope_x), np.full(np.shape(x), self.slope_y)
        w, dw, _ = self.blend(x)
        return w * self.slope_x + y * dw * self.slope_y, w * self.slope_y

    def height(self, x: ArrayLike, y: ArrayLike) -> NDArray[np.float64]:
        """Road height z [m] at (x, y) [m]: the base road's plus the plane's."""
        x, y = np.broadcast_arrays(np.asarray(x, dtype=float), np.asarray(y, dtype=float))
        check_finite_point(self.name, x, y)
        with np.errstate(over="ignore", invalid="ignore"):  # an overflow is reported below
            z = self.base.height(x, y) + self._plane(x, y)
        if not np.all(np.isfinite(z)):
            # finite query points so far out that the plane's height overflows
            i = int(np.flatnonzero(~np.isfinite(z).ravel())[0])
            raise InvalidValueError(
                self.name,
                "point (x, y)",
                (float(x.ravel()[i]), float(y.ravel()[i])),
                "the sloped road's height overflows there; query points must be within +-1e300 m",
            )
        return z

    def _height(self, x: NDArray[np.float64], y: NDArray[np.float64]) -> NDArray[np.float64]:
        return self.base._height(x, y) + self._plane(x, y)

    def flat_level(self) -> float:
        """The base road's level outside its extent (the ``"flat"`` policy holds the base
        level; the plane is added on top of it)."""
        return self.base.flat_level()

    def normal(self, x: ArrayLike, y: ArrayLike, h: float = 1e-3) -> NDArray[np.float64]:
        """Unit surface normal (nx, ny, nz), nz > 0: the base road's gradient (from its own
        :meth:`normal`) plus the plane's, ``n = (-dz/dx, -dz/dy, 1) / norm``."""
        x, y = np.broadcast_arrays(np.asarray(x, dtype=float), np.asarray(y, dtype=float))
        check_finite_point(self.name, x, y)
        nb = np.asarray(self.base.normal(x, y, h), dtype=float)
        px, py = self._plane_gradient(x, y)
        gx = -nb[..., 0] / nb[..., 2] + px
        gy = -nb[..., 1] / nb[..., 2] + py
        n = np.stack([-gx, -gy, np.ones_like(gx)], axis=-1)
        unit: NDArray[np.float64] = n / np.linalg.norm(n, axis=-1, keepdims=True)
        return unit

    def friction(self, x: ArrayLike, y: ArrayLike) -> NDArray[np.float64]:
        """The base road's friction scaling [-] at (x, y)."""
        return self.base.friction(x, y)

    def statistics(self) -> dict[str, Any]:
        """The base road's statistics (``{}`` when it has none); the slopes are in :attr:`metadata`."""
        return dict(self.base.statistics()) if hasattr(self.base, "statistics") else {}


def sloped(
    road: Road,
    grade_deg: float = 0.0,
    cross_deg: float = 0.0,
    ramp_start: float = 0.0,
    ramp_length: float | None = None,
) -> SlopedRoad:
    """``road`` with a constant grade and cross slope under it (:class:`SlopedRoad`).

    ``grade_deg`` [deg]: positive rises towards +x; ``cross_deg`` [deg]: positive rises towards
    +y (the left of a vehicle driving along +x).  Each within +-:data:`MAX_SLOPE_DEG` (open).
    A 10 % grade is ``grade_deg = math.degrees(math.atan(0.10))`` = 5.71 deg.  ``ramp_length``
    [m] > 0: the slope ramps in from level along x from ``ramp_start`` [m] (module doc)."""
    src = "sloped()"
    g = check_slope_deg(src, "grade_deg", grade_deg)
    c = check_slope_deg(src, "cross_deg", cross_deg)
    return SlopedRoad(road, math.radians(g), math.radians(c), ramp_start=ramp_start, ramp_length=ramp_length)


def plane(
    grade_deg: float = 0.0,
    cross_deg: float = 0.0,
    mu: float = 1.0,
    ramp_start: float = 0.0,
    ramp_length: float | None = None,
) -> SlopedRoad:
    """The unbounded plane ``z = x tan(grade) + y tan(cross)`` (angles in deg, signs as
    :func:`sloped`), friction scaling ``mu``; with ``ramp_length`` [m] > 0 level before
    ``ramp_start`` [m] and ramping in over ``ramp_length`` (module doc)."""
    src = "plane()"
    g = check_slope_deg(src, "grade_deg", grade_deg)
    c = check_slope_deg(src, "cross_deg", cross_deg)
    return SlopedRoad(
        FlatRoad(mu=mu), math.radians(g), math.radians(c), name="plane", ramp_start=ramp_start, ramp_length=ramp_length
    )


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
    return SlopedRoad(
        FlatRoad(mu=mu),
        math.atan(sx),
        math.atan(sy),
        name="tilt-plane",
        metadata={"beta_deg": float(beta_deg), "heading_deg": float(heading_deg)},
    )


def _smootherstep(t: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """The quintic blend ``10 t^3 - 15 t^4 + 6 t^5`` of ``t`` clipped to [0, 1] and its derivative in t."""
    t = np.clip(t, 0.0, 1.0)
    return t**3 * (10.0 + t * (-15.0 + 6.0 * t)), 30.0 * t**2 * (1.0 - t) ** 2


class HillRoad(Road):
    """A conical hill whose contour line of ``radius`` is driven round: level ground at the start.

    About the centre ``(xc, yc)`` [m], at distance ``r`` and polar angle ``theta`` (counter-clockwise
    from +x)::

        z(x, y) = w(u) tan(slope) (radius - r),     u = radius ((theta - start_angle) mod 2 pi)

    so the circle ``r = radius`` is the contour line z = 0, and a positive ``slope`` [rad] rises
    towards the centre: a vehicle driving round the contour counter-clockwise (a left-hand turn)
    has the centre of its turn uphill, and sees the cross slope ``slope`` (rising to its left) all
    the way round -- the steady version of a turn on a side slope.  ``u`` [m] is the arc length
    along the contour counter-clockwise from the start point (polar angle ``start_angle``); the
    blend ``w`` (the quintic of :class:`SlopedRoad`'s ramp, C2) is 0 (level ground) from
    ``level_behind`` [m] behind the start point to ``ramp_start`` [m] ahead of it, rises to 1 over
    ``ramp_length`` [m], and falls back to 0 over ``ramp_length`` before the level part behind
    the start.  Along the contour line itself the road stays at z = 0; the slope twists in about
    it as on :class:`SlopedRoad`'s ramp.

    The apex ``r = 0`` is the one point where the height is not continuous (the blend depends on
    the angle there); it is ``radius`` away from the driven contour.  Unbounded extent, friction
    scaling ``mu``.
    """

    name = "hill"

    def __init__(
        self,
        centre: tuple[float, float] | list[float] = (0.0, 0.0),
        radius: float = 20.0,
        slope: float = 0.2,
        start_angle: float = -math.pi / 2,
        ramp_start: float = 5.0,
        ramp_length: float = 15.0,
        level_behind: float = 10.0,
        mu: float = 1.0,
    ) -> None:
        src = "hill road"
        limit = math.radians(MAX_SLOPE_DEG)
        self.xc = finite_number(src, "centre[0]", centre[0], -MAX_ABS_M, MAX_ABS_M, unit="m")
        self.yc = finite_number(src, "centre[1]", centre[1], -MAX_ABS_M, MAX_ABS_M, unit="m")
        self.radius = finite_number(src, "radius", radius, 0.0, MAX_ABS_M, unit="m", low_open=True)
        self.slope = finite_number(src, "slope", slope, -limit, limit, unit="rad", low_open=True, high_open=True)
        self.start_angle = finite_number(src, "start_angle", start_angle, -10.0, 10.0, unit="rad")
        self.ramp_start = finite_number(src, "ramp_start", ramp_start, 0.0, MAX_ABS_M, unit="m")
        self.ramp_length = finite_number(src, "ramp_length", ramp_length, 0.0, MAX_ABS_M, unit="m", low_open=True)
        self.level_behind = finite_number(src, "level_behind", level_behind, 0.0, MAX_ABS_M, unit="m")
        lap = 2 * math.pi * self.radius
        need = self.ramp_start + 2 * self.ramp_length + self.level_behind
        if not need < lap:
            raise InvalidValueError(
                src,
                "ramp_start + 2 ramp_length + level_behind",
                need,
                f"must be shorter than the contour's length 2 pi radius = {lap:.4g} m",
            )
        super().__init__(mu=mu)
        #: dz/dr [m/m] on the full slope (negative for a hill rising towards its centre)
        self.tan_slope = math.tan(self.slope)
        self._metadata = {
            "centre": [self.xc, self.yc],
            "radius": self.radius,
            "slope_deg": math.degrees(self.slope),
            "start_angle_deg": math.degrees(self.start_angle),
            "ramp_start": self.ramp_start,
            "ramp_length": self.ramp_length,
            "level_behind": self.level_behind,
            "full_slope_arc": [self.ramp_start + self.ramp_length, lap - self.level_behind - self.ramp_length],
        }

    def contour_arc(self, x: ArrayLike, y: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Arc length ``u`` [m] along the contour (counter-clockwise from the start point, in
        [0, 2 pi radius)) of the polar angle of (x, y), and the distance ``r`` [m] from the centre."""
        dx, dy = np.asarray(x, dtype=float) - self.xc, np.asarray(y, dtype=float) - self.yc
        theta = np.mod(np.arctan2(dy, dx) - self.start_angle, 2 * math.pi)
        return self.radius * theta, np.hypot(dx, dy)

    def blend(self, u: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """``(w, dw/du [1/m])`` at contour arc lengths ``u`` [m] (class doc)."""
        u = np.asarray(u, dtype=float)
        L, lap = self.ramp_length, 2 * math.pi * self.radius
        up, dup = _smootherstep((u - self.ramp_start) / L)
        down, ddown = _smootherstep((u - (lap - self.level_behind - L)) / L)
        return up - down, (dup - ddown) / L

    def _height(self, x: NDArray[np.float64], y: NDArray[np.float64]) -> NDArray[np.float64]:
        u, r = self.contour_arc(x, y)
        w, _ = self.blend(u)
        return w * self.tan_slope * (self.radius - r)

    def normal(self, x: ArrayLike, y: ArrayLike, h: float = 1e-3) -> NDArray[np.float64]:
        """Unit normal (nx, ny, nz), nz > 0, from the analytic gradient (vertical at the apex)."""
        x, y = np.broadcast_arrays(np.asarray(x, dtype=float), np.asarray(y, dtype=float))
        check_finite_point(self.name, x, y)
        u, r = self.contour_arc(x, y)
        w, dw = self.blend(u)
        rs = np.maximum(r, 1e-12)
        ex, ey = (x - self.xc) / rs, (y - self.yc) / rs  # radial unit vector
        dz_dr = -w * self.tan_slope
        dz_dt = self.tan_slope * (self.radius - r) * dw * self.radius / rs  # (1/r) dz/dtheta
        gx = np.where(r > 1e-12, dz_dr * ex - dz_dt * ey, 0.0)
        gy = np.where(r > 1e-12, dz_dr * ey + dz_dt * ex, 0.0)
        n = np.stack([-gx, -gy, np.ones_like(gx)], axis=-1)
        unit: NDArray[np.float64] = n / np.linalg.norm(n, axis=-1, keepdims=True)
        return unit


def hill(
    radius: float = 20.0,
    slope_deg: float = 12.0,
    centre: tuple[float, float] | None = None,
    ramp_start: float = 5.0,
    ramp_length: float = 15.0,
    level_behind: float = 10.0,
    mu: float = 1.0,
) -> HillRoad:
    """The conical hill of :class:`HillRoad` (``slope_deg`` [deg], positive rising towards the
    centre) whose contour of ``radius`` [m] passes through the origin heading +x when driven
    counter-clockwise: ``centre`` defaults to ``(0, radius)``, the start point is the origin."""
    s = check_slope_deg("hill()", "slope_deg", slope_deg)
    c = (0.0, float(radius)) if centre is None else centre
    return HillRoad(c, radius, math.radians(s), -math.pi / 2, ramp_start, ramp_length, level_behind, mu)
