"""Roads made of longitudinal profiles, and the one-sided bump.

:class:`TrackRoad` is the common form of a "2D" road: a left and a right height
profile along x, sampled on one grid, with the left track at ``y = +track/2``
and the right track at ``y = -track/2`` (ISO 8855: y left).  Between the two
tracks the height is interpolated linearly in y; outside them it holds the
track's value (a profile measured under a wheel says nothing about the verge).
ISO 8608 random roads, ISO 5008 tracks and Adams RDF ``poly_line`` roads are
TrackRoads.

:class:`BumpRoad` is a flat road with one obstacle on the left or right wheel
track: half-sine, trapezoid or rectangular cleat.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..errors import InvalidValueError
from .base import MAX_ABS_M, Road


class TrackRoad(Road):
    """Two longitudinal profiles z_left(x), z_right(x) [m] on a common x grid [m].

    Parameters
    ----------
    x: strictly increasing stations [m].
    z_left, z_right: heights [m] of the left (y = +track/2) and right (y = -track/2) track.
    track: lateral distance between the two profiles [m]; ``0`` makes the road step at y = 0.
    extension: outside ``x`` in [x[0], x[-1]]: ``"error"`` (default), ``"hold"`` or ``"flat"``.
        Laterally the road is unbounded (each track's value holds beyond it).
    """

    name = "tracks"

    def __init__(
        self,
        x: ArrayLike,
        z_left: ArrayLike,
        z_right: ArrayLike | None = None,
        track: float = 1.0,
        mu: float = 1.0,
        extension: str = "error",
        name: str | None = None,
        metadata: dict[str, Any] | None = None,
    ) -> None:
        x = np.asarray(x, dtype=float)
        zl = np.asarray(z_left, dtype=float)
        zr = zl if z_right is None else np.asarray(z_right, dtype=float)
        src = name or self.name
        if name:
            self.name = name
        if x.ndim != 1 or x.size < 2 or zl.shape != x.shape or zr.shape != x.shape:
            raise InvalidValueError(
                src, "x/z_left/z_right", (x.shape, zl.shape, zr.shape), "need 1-D arrays of one length >= 2"
            )
        # |values| <= MAX_ABS_M keeps every interpolation below finite (no inf - inf)
        for nm, a in (("x", x), ("z_left", zl), ("z_right", zr)):
            bad = ~(np.abs(a) <= MAX_ABS_M)  # also true for NaN
            if np.any(bad):
                i = int(np.flatnonzero(bad)[0])
                raise InvalidValueError(
                    src, f"{nm}[{i}]", float(a[i]), f"must be finite with |value| <= {MAX_ABS_M:g} m"
                )
        step_ok = np.diff(x) > 0
        if not np.all(step_ok):
            i = int(np.flatnonzero(~step_ok)[0])
            raise InvalidValueError(
                src, f"x[{i + 1}]", float(x[i + 1]), f"stations must increase strictly (previous {x[i]})"
            )
        try:
            track = float(track)
        except (TypeError, ValueError):
            raise InvalidValueError(src, "track", track, "must be a distance >= 0 m") from None
        if not (0 <= track <= MAX_ABS_M):
            raise InvalidValueError(src, "track", track, f"must be a finite distance from 0 to {MAX_ABS_M:g} m")
        super().__init__(extent=(x[0], x[-1], -math.inf, math.inf), mu=mu, extension=extension)
        self.x, self.z_left, self.z_right, self.track = x, zl, zr, float(track)
        self._metadata = dict(metadata or {})

    def flat_level(self) -> float:
        # the boundary in y is at infinity: use the mean of the four track ends
        return float(np.mean([self.z_left[0], self.z_left[-1], self.z_right[0], self.z_right[-1]]))

    def profile(self, side: str, x: ArrayLike) -> NDArray[np.float64]:
        """Height [m] of the ``"left"`` or ``"right"`` track at stations ``x`` (extension applied)."""
        y = {"left": 0.5 * self.track + 1.0, "right": -0.5 * self.track - 1.0}[side]
        return self.height(x, y)

    def _height(self, x: NDArray[np.float64], y: NDArray[np.float64]) -> NDArray[np.float64]:
        zl = np.interp(x, self.x, self.z_left)
        zr = np.interp(x, self.x, self.z_right)
        w: NDArray[np.float64]
        if self.track > 0:
            w = np.clip((y + 0.5 * self.track) / self.track, 0.0, 1.0)
        else:
            w = np.where(y > 0, 1.0, np.where(y < 0, 0.0, 0.5))
        z: NDArray[np.float64] = zr + (zl - zr) * w
        return z

    def statistics(self) -> dict[str, Any]:
        """RMS, min, max, peak-to-peak [m] of each track after removing its mean; length [m]."""
        out: dict[str, Any] = {"length": float(self.x[-1] - self.x[0]), "dx": float(np.median(np.diff(self.x)))}
        for side, z in (("left", self.z_left), ("right", self.z_right)):
            zc = z - z.mean()
            out[side] = {
                "mean": float(z.mean()),
                "rms": float(np.sqrt(np.mean(zc**2))),
                "min": float(z.min()),
                "max": float(z.max()),
                "peak_to_peak": float(np.ptp(z)),
            }
        if self.x.size > 8:
            c = (
                np.corrcoef(self.z_left, self.z_right)[0, 1]
                if np.std(self.z_left) > 0 and np.std(self.z_right) > 0
                else 1.0
            )
            out["left_right_correlation"] = float(c)
        return out


#: obstacle shapes of :func:`bump`
BUMP_SHAPES = ("half-sine", "trapezoid", "cleat")


class BumpRoad(Road):
    """A flat road (z = 0) with one obstacle on one wheel track.

    The obstacle starts at ``x0`` [m] and is ``length`` [m] long in x; it is
    ``width`` [m] wide in y, centred on ``y = +track/2`` (``side="left"``) or
    ``y = -track/2`` (``side="right"``).  Profile along x:

    * ``"half-sine"``: ``z = height * sin(pi * (x - x0) / length)``;
    * ``"trapezoid"``: linear ramps of ``ramp`` [m] up and down, a plateau between;
    * ``"cleat"``: a rectangular block (vertical faces) of the given height.

    Its lateral edges are vertical.  ``height`` < 0 makes a pothole/ditch.
    Unbounded extent.
    """

    name = "bump"

    def __init__(
        self,
        side: str = "left",
        shape: str = "half-sine",
        height: float = 0.05,
        length: float = 0.5,
        width: float = 0.5,
        x0: float = 5.0,
        track: float = 1.9,
        ramp: float | None = None,
        mu: float = 1.0,
    ) -> None:
        src = "bump()"
        if side not in ("left", "right"):
            raise InvalidValueError(src, "side", side, "must be 'left' or 'right'")
        if shape not in BUMP_SHAPES:
            raise InvalidValueError(src, "shape", shape, f"must be one of {', '.join(BUMP_SHAPES)}")
        for nm, v in (("length", length), ("width", width), ("track", track)):
            if not (0 < v <= MAX_ABS_M):
                raise InvalidValueError(src, nm, v, f"must be a finite distance > 0 m, at most {MAX_ABS_M:g} m")
        for nm, v in (("height", height), ("x0", x0)):
            if not abs(v) <= MAX_ABS_M:
                raise InvalidValueError(src, nm, v, f"must be finite, |{nm}| <= {MAX_ABS_M:g} m")
        if ramp is None:
            ramp = 0.25 * length
        if shape == "trapezoid" and not (0 < ramp <= 0.5 * length):
            raise InvalidValueError(src, "ramp", ramp, f"must be in (0, length/2 = {0.5 * length}] m")
        super().__init__(mu=mu)
        self.side, self.shape, self.h, self.length, self.width = side, shape, float(height), float(length), float(width)
        self.x0, self.track, self.ramp = float(x0), float(track), float(ramp)
        self.y_center = (0.5 if side == "left" else -0.5) * self.track
        self.name = f"bump-{shape}-{side}"
        self._metadata = {
            "side": side,
            "shape": shape,
            "height": self.h,
            "length": self.length,
            "width": self.width,
            "x0": self.x0,
            "y_center": self.y_center,
        }

    def longitudinal(self, x: ArrayLike) -> NDArray[np.float64]:
        """Obstacle profile [m] along x on its track centre line."""
        s = np.asarray(x, dtype=float) - self.x0
        L = self.length
        inside = (s >= 0) & (s <= L)
        if self.shape == "half-sine":
            z = np.sin(np.pi * np.clip(s, 0, L) / L)
        elif self.shape == "trapezoid":
            r = self.ramp
            z = np.clip(np.minimum(s, L - s) / r, 0.0, 1.0)
        else:
            z = np.ones_like(s)
        return np.where(inside, self.h * z, 0.0)

    def _height(self, x: NDArray[np.float64], y: NDArray[np.float64]) -> NDArray[np.float64]:
        on_track = np.abs(y - self.y_center) <= 0.5 * self.width
        return np.where(on_track, self.longitudinal(x), 0.0)


def bump(
    side: str = "left",
    shape: str = "half-sine",
    height: float = 0.05,
    length: float = 0.5,
    width: float = 0.5,
    x0: float = 5.0,
    track: float | None = None,
    vehicle: Any = None,
    ramp: float | None = None,
    mu: float = 1.0,
) -> BumpRoad:
    """A one-sided obstacle (see :class:`BumpRoad`); ``track`` [m] defaults to the
    vehicle's front track (or 1.9 m without a vehicle).  Heights/lengths in m."""
    if track is None:
        track = float(vehicle.geometry["track_f"]) if vehicle is not None else 1.9
    return BumpRoad(
        side=side, shape=shape, height=height, length=length, width=width, x0=x0, track=track, ramp=ramp, mu=mu
    )
