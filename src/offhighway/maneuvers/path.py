"""Reference paths and the ISO 3888 lane geometries.

A :class:`Path` is a polyline of (x, y) points [m] in the inertial frame with
arc length ``s``; the driver follows it.  Lane-change paths are built from the
lane centre lines joined by cosine (half-period) transitions, which are C1 and
stay inside each lane section.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, cast

import numpy as np
from numpy.typing import ArrayLike

from .._typing import FloatArray
from ..errors import InvalidValueError


class Path:
    """A polyline path; ``x``, ``y`` [m] sampled densely, ``s`` [m] arc length from the first point."""

    def __init__(self, x: ArrayLike, y: ArrayLike, name: str = "path"):
        x = np.asarray(x, dtype=float)
        y = np.asarray(y, dtype=float)
        if x.ndim != 1 or x.shape != y.shape or x.size < 2:
            raise InvalidValueError(name, "x/y", (x.shape, y.shape), "need two 1-D arrays of one length >= 2")
        self.x, self.y, self.name = x, y, name
        self.s = np.concatenate([[0.0], np.cumsum(np.hypot(np.diff(x), np.diff(y)))])
        self.heading = np.unwrap(np.arctan2(np.gradient(y), np.gradient(x)))

    def lateral(self, x: float | FloatArray) -> FloatArray:
        """y [m] of a path that is a function of x (lane changes), interpolated."""
        y: FloatArray = np.interp(x, self.x, self.y)
        return y

    def point_at(self, s: ArrayLike) -> tuple[FloatArray, FloatArray]:
        """(x, y) [m] at arc length s [m] (clamped to the path; straight extension beyond)."""
        s = np.asarray(s, dtype=float)
        x = np.interp(s, self.s, self.x)
        y = np.interp(s, self.s, self.y)
        over = s - self.s[-1]
        under = s - self.s[0]
        h1, h0 = self.heading[-1], self.heading[0]
        x = np.where(over > 0, self.x[-1] + over * np.cos(h1), np.where(under < 0, self.x[0] + under * np.cos(h0), x))
        y = np.where(over > 0, self.y[-1] + over * np.sin(h1), np.where(under < 0, self.y[0] + under * np.sin(h0), y))
        return x, y

    def to_dict(self) -> dict[str, Any]:
        return {"name": self.name, "length": float(self.s[-1]), "x": self.x.tolist(), "y": self.y.tolist()}


def straight(length: float = 200.0, x0: float = -20.0, y: float = 0.0) -> Path:
    """A straight path along +x from ``x0`` [m], ``length`` [m] long, at lateral position ``y`` [m]."""
    return Path(np.array([x0, x0 + length]), np.array([y, y]), name="straight")


@dataclass(frozen=True)
class Lane:
    """One section of a lane-change track: from ``x_start`` to ``x_end`` [m]; ``width`` [m]
    (None: free section, no cones); ``center`` [m] lateral centre (None for free sections)."""

    name: str
    x_start: float
    x_end: float
    width: float | None
    center: float | None


def iso3888_2_lanes(vehicle_width: float, x0: float = 0.0) -> list[Lane]:
    """ISO 3888-2 (obstacle avoidance, "moose") lanes for a vehicle of width ``w`` [m].

    Sections 12 / 13.5 / 11 / 12.5 / 12 m (61 m in all); lane widths
    1.1 w + 0.25 (entry), w + 1 (side lane), 3 m (exit).  The side lane's right
    boundary is 1 m left of the entry lane's left boundary; the exit lane's right
    boundary is in line with the entry lane's right boundary.  Entry lane centred on y = 0.
    """
    w = float(vehicle_width)
    if not w > 0:
        raise InvalidValueError("iso3888_2_lanes()", "vehicle_width", w, "must be > 0 m")
    b1, b3, b5 = 1.1 * w + 0.25, w + 1.0, 3.0
    c1 = 0.0
    c3 = b1 / 2 + 1.0 + b3 / 2
    c5 = -b1 / 2 + b5 / 2
    L = [12.0, 13.5, 11.0, 12.5, 12.0]
    xs = x0 + np.concatenate([[0.0], np.cumsum(L)])
    return [
        Lane("entry", xs[0], xs[1], b1, c1),
        Lane("offset 1", xs[1], xs[2], None, None),
        Lane("side lane", xs[2], xs[3], b3, c3),
        Lane("offset 2", xs[3], xs[4], None, None),
        Lane("exit", xs[4], xs[5], b5, c5),
    ]


def iso3888_1_lanes(vehicle_width: float, x0: float = 0.0) -> list[Lane]:
    """ISO 3888-1 (double lane change) lanes for a vehicle of width ``w`` [m].

    Sections 15 / 30 / 25 / 25 / 15 / 15 m; widths 1.1 w + 0.25 (entry),
    1.2 w + 0.25 (side lane), 1.3 w + 0.25 (exit); lateral offset 3.5 m between
    the right boundaries of the entry and side lanes (our reading of the
    standard's figure; check against your copy).
    """
    w = float(vehicle_width)
    if not w > 0:
        raise InvalidValueError("iso3888_1_lanes()", "vehicle_width", w, "must be > 0 m")
    b1, b3, b5 = 1.1 * w + 0.25, 1.2 * w + 0.25, 1.3 * w + 0.25
    c1 = 0.0
    c3 = -b1 / 2 + 3.5 + b3 / 2
    c5 = -b1 / 2 + b5 / 2
    L = [15.0, 30.0, 25.0, 25.0, 15.0, 15.0]
    xs = x0 + np.concatenate([[0.0], np.cumsum(L)])
    return [
        Lane("entry", xs[0], xs[1], b1, c1),
        Lane("transition 1", xs[1], xs[2], None, None),
        Lane("side lane", xs[2], xs[3], b3, c3),
        Lane("transition 2", xs[3], xs[4], None, None),
        Lane("exit", xs[4], xs[5], b5, c5),
        Lane("exit 2", xs[5], xs[6], b5, c5),
    ]


def lane_change_path(
    lanes: list[Lane], run_in: float = 30.0, run_out: float = 30.0, dx: float = 0.1, name: str = "lane change"
) -> Path:
    """The centre-line path through ``lanes``: straight along each lane's centre,
    cosine transitions across the free sections; ``run_in``/``run_out`` [m] straight before/after."""
    coned = [ln for ln in lanes if ln.width is not None]
    # a coned section has its centre (a free one has neither width nor centre)
    center = [cast(float, ln.center) for ln in coned]
    x = np.arange(lanes[0].x_start - run_in, lanes[-1].x_end + run_out + dx / 2, dx)
    y = np.full_like(x, center[0])
    for i, (a, b) in enumerate(zip(coned[:-1], coned[1:])):
        xa, xb = a.x_end, b.x_start
        ca, cb = center[i], center[i + 1]
        if xb <= xa:  # adjacent coned sections of one lane (same centre)
            y = np.where(x >= xb, cb, y)
            continue
        f = np.clip((x - xa) / (xb - xa), 0.0, 1.0)
        blend = ca + (cb - ca) * (0.5 - 0.5 * np.cos(np.pi * f))
        y = np.where(x >= xa, blend, y)
    return Path(x, y, name=name)


def circle_path(
    radius: float,
    laps: float = 3.0,
    lead_in: float = 40.0,
    x0: float = 0.0,
    y0: float = 0.0,
    ds: float = 0.1,
    run_out: float = 30.0,
    name: str = "circle",
) -> Path:
    """A straight lead-in along +x then a counter-clockwise (left-turning) circle, then straight on.

    The lead-in runs along y = ``y0`` from ``x0`` [m] for ``lead_in`` [m] to the entry point
    ``(x0 + lead_in, y0)``, where the path meets the circle of ``radius`` [m] about the centre
    ``(x0 + lead_in, y0 + radius)`` tangentially (heading +x: the entry point is the circle's
    lowest point in y); ``laps`` [-] > 0 turns of the circle follow, then a straight ``run_out``
    [m] along the exit tangent.  Points every ``ds`` [m] (at most; the arc is split evenly).
    """
    src = "circle_path()"
    for nm, v, low in (("radius", radius, 0.0), ("laps", laps, 0.0), ("ds", ds, 0.0)):
        if not (math.isfinite(float(v)) and float(v) > low):
            raise InvalidValueError(src, nm, v, "must be a finite number > 0")
    for nm, v in (("lead_in", lead_in), ("run_out", run_out)):
        if not (math.isfinite(float(v)) and float(v) >= 0):
            raise InvalidValueError(src, nm, v, "must be a finite distance >= 0 m")
    R = float(radius)
    xe, ye = float(x0) + float(lead_in), float(y0)
    n_lead = max(2, int(math.ceil(lead_in / ds)) + 1) if lead_in > 0 else 1  # no repeated point
    xl = np.linspace(float(x0), xe, n_lead)
    n_arc = max(8, int(math.ceil(2 * math.pi * R * laps / ds)))
    phi = np.linspace(0.0, 2 * math.pi * laps, n_arc + 1)[1:]  # angle turned from the entry point
    xa, ya = xe + R * np.sin(phi), ye + R * (1.0 - np.cos(phi))
    parts_x, parts_y = [xl, xa], [np.full(n_lead, ye), ya]
    if run_out > 0:
        n_out = max(2, int(math.ceil(run_out / ds)) + 1)
        u = np.linspace(0.0, float(run_out), n_out)[1:]
        h = phi[-1]
        parts_x.append(xa[-1] + u * math.cos(h))
        parts_y.append(ya[-1] + u * math.sin(h))
    return Path(np.concatenate(parts_x), np.concatenate(parts_y), name=name)
