"""The road corridor a maneuver drives through, sampled once for both vehicle models.

Both models evaluate the tyres on the very same sampled road
(:class:`~offhighway.road.grid.RoadGrid`, bicubic height and normal):
:func:`corridor` is the area the maneuver can reach, :func:`road_grid` samples the
maneuver's road over it (the maneuver's ``road_spacing`` when it gives one, else 1 m cells on a
flat road and 10 mm x 50 mm on any other).

Sampling is done once per maneuver: :func:`road_grid` keeps the grids of recent maneuvers
(maneuver objects and their roads are treated as immutable once built) and hands the same
:class:`~offhighway.road.grid.RoadGrid` object back for the same maneuver, road and box, so what is
derived from the grid (the tyres' contact layers, the packed road of the real-time model) is
reused too.  A maneuver built anew (``oh.simulate(veh, "iso5008-rough")`` builds one per call)
whose sampled heights equal a kept grid's, bit for bit, gets that grid as well.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from ..road.base import is_level_plane
from ..caches import BoundedCache
from ..road.grid import RoadGrid, sample_road

if TYPE_CHECKING:
    from ..vehicle.model import Vehicle
    from .standard import Maneuver

#: recent sampled grids by (maneuver, road) identity and (box, dx, dy); one ISO 5008 rough corridor
#: is 23 MB
_GRIDS = BoundedCache(4, "road grids")
#: this module's preparation caches by the name :mod:`offhighway.realtime.prep_cache` reports them under
CACHES = {"road_grids": _GRIDS}


def corridor(vehicle: Vehicle, maneuver: Maneuver) -> tuple[float, float, float, float]:
    """(x_min, x_max, y_min, y_max) [m] of road the maneuver can reach (road frame)."""
    g = vehicle.geometry
    x0, y0, yaw0 = maneuver.start
    half = max(g["track_f"], g["track_r"]) / 2 + 1.0
    unbounded = is_level_plane(maneuver.road)
    if maneuver.path is not None and not unbounded:
        xs, ys = maneuver.path.x, maneuver.path.y
        return (
            min(xs.min(), x0) - g["w"] - 5.0,
            max(xs.max(), x0) + 30.0,
            min(ys.min(), y0) - half - 2.0,
            max(ys.max(), y0) + half + 2.0,
        )
    ts = np.linspace(0.0, maneuver.duration, 201)
    sp = np.array([maneuver.speed(t) if callable(maneuver.speed) else maneuver.speed for t in ts])
    reach = max(float(sp.max()), maneuver.initial_speed) * maneuver.duration * 1.3 + 10.0
    if maneuver.path is not None:
        # a flat road: 1 m cells cost little, so the grid covers wherever the vehicle can reach -- a
        # tractor that spins out of a lane change goes on where the road goes on
        reach = max(reach, float(np.max(np.hypot(maneuver.path.x - x0, maneuver.path.y - y0))) * 1.3 + 10.0)
    if maneuver.steering is not None or maneuver.path is not None:  # it may turn anywhere within reach
        return (x0 - reach - half, x0 + reach + half, y0 - reach - half, y0 + reach + half)
    c, s = math.cos(yaw0), math.sin(yaw0)
    pts = np.array([[x0 - (g["w"] + 5.0) * c, y0 - (g["w"] + 5.0) * s], [x0 + reach * c, y0 + reach * s]])
    return (pts[:, 0].min() - half, pts[:, 0].max() + half, pts[:, 1].min() - half - 2.0, pts[:, 1].max() + half + 2.0)


def road_grid(
    vehicle: Vehicle, maneuver: Maneuver, dx: float | None = None, dy: float | None = None, clip_to_extent: bool = False
) -> RoadGrid:
    """The maneuver's road sampled over :func:`corridor` (see the module docstring).

    ``clip_to_extent``: intersect the corridor with the ``extent`` of a road whose extension
    policy is ``"error"`` (a road that ends inside the corridor is then sampled where it exists, and a wheel driving off it is
    reported by the model as leaving the road grid, with the time and the wheel)."""
    road = maneuver.road
    flat = is_level_plane(road)
    spacing = getattr(maneuver, "road_spacing", None)
    if spacing is not None:
        dx = spacing[0] if dx is None else dx
        dy = spacing[1] if dy is None else dy
    if dx is None:
        dx = 1.0 if flat else 0.01
    if dy is None:
        dy = 1.0 if flat else 0.05
    box = list(corridor(vehicle, maneuver))
    if clip_to_extent and hasattr(road, "extent") and getattr(road, "extension", "error") == "error":
        e = road.extent
        box = [max(box[0], e[0]), min(box[1], e[1]), max(box[2], e[2]), min(box[3], e[3])]
        # keep every grid node inside the extent (sample_road covers the box with whole cells)
        box[1] = box[0] + dx * (math.floor((box[1] - box[0]) / dx - 1e-6) - 0.5)
        box[3] = box[2] + dy * (math.floor((box[3] - box[2]) / dy - 1e-6) - 0.5)
    key = (tuple(float(b) for b in box), float(dx), float(dy))
    grid: RoadGrid | None = _GRIDS.get(key, maneuver, road)
    if grid is None:
        grid = _same_as_kept(sample_road(road, box[0], box[1], box[2], box[3], dx=dx, dy=dy))
        _GRIDS.put(key, grid, maneuver, road)
    return grid


def _same_as_kept(grid: RoadGrid) -> RoadGrid:
    """A kept grid equal to ``grid`` bit for bit (origin, spacing, friction, name and every height),
    else ``grid``: a maneuver built anew on the same road then shares what was derived from it."""
    grids: list[RoadGrid] = _GRIDS.values()
    for kept in grids:
        if (
            kept is grid
            or kept.z.shape != grid.z.shape
            or (kept.x0, kept.dx, kept.y0, kept.dy, kept.mu, kept.name)
            != (grid.x0, grid.dx, grid.y0, grid.dy, grid.mu, grid.name)
        ):
            continue
        if np.array_equal(kept.z.view(np.int64), grid.z.view(np.int64)):  # bitwise (-0.0 != 0.0)
            return kept
    return grid
