"""A road sampled on a regular grid, for the compiled real-time loop.

Any :class:`~offhighway.road.base.Road` is sampled once over the corridor the
maneuver drives through; the compiled kernel
:func:`grid_height_normal_s` interpolates by bicubic convolution (Catmull-Rom: through the samples, exact on
quadratic roads, continuous gradient -> continuous normal).  The grid spacing
bounds the representation error (third order in the spacing for smooth roads);
sharp edges (a rectangular cleat) become S-shaped ramps about one cell long,
with a small overshoot (up to ~7 % of the step height) next to the edge.  Points outside the
grid raise in the caller (the kernel reports them with a flag).

What a tyre sees (:func:`contact_layers`): one layer of heights per axle -- the sampled road
itself for a point-contact tyre, or, for a tyre whose contact model is ``"enveloping"``, the
tandem-cam effective road (:func:`offhighway.tire.contact.enveloped_profile`) computed once
along the grid's x axis with the contact length at the axle's static load.  Both vehicle
models read the same layers through the same kernel.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .._numba import njit
from ..caches import BoundedCache
from ..errors import InvalidValueError
from ..tire.contact import contact_half_length, enveloped_profile


@dataclass(frozen=True)
class RoadGrid:
    """Heights ``z[i, j]`` at ``x0 + i dx``, ``y0 + j dy`` [m]; constant friction scaling ``mu``."""

    x0: float
    dx: float
    y0: float
    dy: float
    z: NDArray[np.float64]
    mu: float
    name: str

    @property
    def header(self) -> NDArray[np.float64]:
        """(x0, dx, nx, y0, dy, ny, mu) as float64 -- the kernel's view of the grid."""
        nx, ny = self.z.shape
        return np.array([self.x0, self.dx, nx, self.y0, self.dy, ny, self.mu])


#: most nodes of one sampled road grid: 50 million, 400 MB of float64 heights (each contact
#: layer of an enveloping tyre is as large again).  The standard maneuvers need at most 4 million
#: (bump / ISO 5008 smooth: 248 m x 8 m at 10 mm x 50 mm); a 3 km random road at that spacing still
#: fits.  Beyond it a corridor or a spacing given by mistake would take gigabytes.
MAX_GRID_CELLS = 50_000_000


def sample_road(
    road: Any,
    x_min: float,
    x_max: float,
    y_min: float,
    y_max: float,
    dx: float = 0.01,
    dy: float = 0.05,
    max_cells: int = MAX_GRID_CELLS,
) -> RoadGrid:
    """Sample ``road.height`` on a regular grid covering [x_min, x_max] x [y_min, y_max] (inclusive).

    Bounds and spacings in m.  Raises :class:`~offhighway.errors.InvalidValueError` for a
    non-finite or empty box, non-positive spacings, or a grid of more than ``max_cells`` nodes
    (default :data:`MAX_GRID_CELLS`), naming the size asked for."""
    box = (x_min, x_max, y_min, y_max, dx, dy)
    try:
        vals = [float(v) for v in box]
    except (TypeError, ValueError):
        raise InvalidValueError("<road grid>", "extent", box, "bounds and spacings must be numbers [m]") from None
    if not all(math.isfinite(v) for v in vals):
        raise InvalidValueError("<road grid>", "extent", box, "bounds and spacings must be finite [m]")
    x_min, x_max, y_min, y_max, dx, dy = vals
    if not (x_max > x_min and y_max > y_min and dx > 0 and dy > 0):
        raise InvalidValueError("<road grid>", "extent", box, "need x_max > x_min, y_max > y_min and positive spacings")
    # node counts in floating point first: a span of 1e308 m overflows to inf here, not in int()
    fx, fy = _nodes(x_max - x_min, dx), _nodes(y_max - y_min, dy)
    if not fx * fy <= max_cells:
        raise InvalidValueError(
            "<road grid>",
            "size (nx, ny)",
            (fx, fy),
            f"{fx * fy:.4g} nodes ({8 * fx * fy / 2**30:.3g} GiB of heights) exceed the "
            f"{max_cells:,} of MAX_GRID_CELLS; use a coarser spacing or a smaller area "
            f"(box x [{x_min:g}, {x_max:g}], y [{y_min:g}, {y_max:g}] m, dx {dx:g}, dy {dy:g} m)",
        )
    nx, ny = int(fx), int(fy)
    xs = x_min + dx * np.arange(nx)
    ys = y_min + dy * np.arange(ny)
    X, Y = np.meshgrid(xs, ys, indexing="ij")
    z = np.ascontiguousarray(road.height(X, Y), dtype=float)
    if not np.all(np.isfinite(z)):
        raise InvalidValueError(
            getattr(road, "name", "road"),
            "height",
            "non-finite",
            "the road returned NaN/inf heights inside the driven corridor",
        )
    mu = float(np.mean(road.friction(xs[:1], ys[:1]))) if hasattr(road, "friction") else 1.0
    return RoadGrid(float(x_min), float(dx), float(y_min), float(dy), z, mu, getattr(road, "name", "road"))


def _nodes(span: float, step: float) -> float:
    """Nodes (as a float, inf when the span overflows) covering ``span`` with whole ``step`` cells."""
    cells = span / step
    return float(math.ceil(cells)) + 1.0 if math.isfinite(cells) else math.inf


@njit(cache=True)
def _catmull_rom(t: float) -> tuple[float, float, float, float, float, float, float, float]:
    """Catmull-Rom (cubic convolution, a = -0.5) weights of the 4 nodes -1, 0, 1, 2 at ``t`` in [0, 1],
    and their derivatives."""
    t2 = t * t
    t3 = t2 * t
    w0 = -0.5 * t3 + t2 - 0.5 * t
    w1 = 1.5 * t3 - 2.5 * t2 + 1.0
    w2 = -1.5 * t3 + 2.0 * t2 + 0.5 * t
    w3 = 0.5 * t3 - 0.5 * t2
    d0 = -1.5 * t2 + 2.0 * t - 0.5
    d1 = 4.5 * t2 - 5.0 * t
    d2 = -4.5 * t2 + 4.0 * t + 0.5
    d3 = 1.5 * t2 - t
    return w0, w1, w2, w3, d0, d1, d2, d3


@njit(cache=True)
def grid_height_normal_s(
    rhead: NDArray[np.float64], rz: NDArray[np.float64], x: float, y: float
) -> tuple[float, float, float, float, bool]:
    """Height [m], unit normal (nx, ny, nz) and an in-grid flag at (x, y) on a road grid.

    Bicubic convolution (Catmull-Rom) through the grid heights: it interpolates the samples,
    reproduces linear and quadratic roads exactly, and has a continuous gradient -- so the
    road normal and the tyre deflection rate do not jump at cell edges (a bilinear surface's
    do, which a fixed-step integrator sees as a forcing at the cell-crossing frequency).
    Nodes beyond the grid edge are clamped to it.  ``rhead``: :attr:`RoadGrid.header`; ``rz``:
    the heights ``(nx, ny)``, C order (:func:`grid_height_normal_at` on its flat storage)."""
    return grid_height_normal_at(rhead, 0, rz.ravel(), 0, rz.shape[1], 1, x, y)


@njit(cache=True, inline="always")
def level_grid_at(hd: NDArray[np.float64], o_head: int, x: float, y: float) -> tuple[float, float, float, float, bool]:
    """:func:`grid_height_normal_at` of a grid whose heights are all zero (a level road), without
    reading them: ``(0, -0, -0, 1, ok)``, the very values -- signed zeros included -- that the
    interpolation gives there, and its in-grid flag from the header at ``hd[o_head:]``."""
    u = (x - hd[o_head]) / hd[o_head + 1]
    v = (y - hd[o_head + 3]) / hd[o_head + 4]
    ok = (u >= 0.0) and (v >= 0.0) and (u <= int(hd[o_head + 2]) - 1) and (v <= int(hd[o_head + 5]) - 1)
    return 0.0, -0.0, -0.0, 1.0, ok


@njit(cache=True)
def all_zero(a: NDArray[np.float64], start: int, n: int) -> bool:
    """Whether ``a[start:start + n]`` is all zeros (either sign): stops at the first that is not."""
    for k in range(start, start + n):
        if a[k] != 0.0:
            return False
    return True


@njit(cache=True, inline="always")
def grid_height_normal_at(
    hd: NDArray[np.float64],
    o_head: int,
    z: NDArray[np.float64],
    o_z: int,
    step_x: int,
    step_y: int,
    x: float,
    y: float,
) -> tuple[float, float, float, float, bool]:
    """:func:`grid_height_normal_s` on flat storage, the form the real-time model's right-hand side
    inlines (no array views): the header's 7 values at ``hd[o_head:]``, the height of node
    ``(i, j)`` at ``z[o_z + i step_x + j step_y]`` -- ``(ny, 1)`` for C order, ``(1, nx)`` for the
    x-fastest layers of
    :func:`~offhighway.wheel.tire_on_road.contact_road_block`.  Returns ``(h, nx, ny, nz, ok)``."""
    x0, dx, nx, y0, dy, ny = (
        hd[o_head],
        hd[o_head + 1],
        int(hd[o_head + 2]),
        hd[o_head + 3],
        hd[o_head + 4],
        int(hd[o_head + 5]),
    )
    u = (x - x0) / dx
    v = (y - y0) / dy
    ok = (u >= 0.0) and (v >= 0.0) and (u <= nx - 1) and (v <= ny - 1)
    i = int(math.floor(u))
    j = int(math.floor(v))
    i = 0 if i < 0 else (nx - 2 if i > nx - 2 else i)
    j = 0 if j < 0 else (ny - 2 if j > ny - 2 else j)
    fu = u - i
    fv = v - j
    a0, a1, a2, a3, da0, da1, da2, da3 = _catmull_rom(fu)
    b0, b1, b2, b3, db0, db1, db2, db3 = _catmull_rom(fv)
    wa_, dwa_ = (a0, a1, a2, a3), (da0, da1, da2, da3)
    wb_, dwb_ = (b0, b1, b2, b3), (db0, db1, db2, db3)
    h = 0.0
    gx = 0.0
    gy = 0.0
    for di in range(4):
        ii = i - 1 + di
        ii = 0 if ii < 0 else (nx - 1 if ii > nx - 1 else ii)
        wa, dwa = wa_[di], dwa_[di]
        row = o_z + ii * step_x
        r0 = 0.0
        r1 = 0.0
        for dj in range(4):
            jj = j - 1 + dj
            jj = 0 if jj < 0 else (ny - 1 if jj > ny - 1 else jj)
            wb, dwb = wb_[dj], dwb_[dj]
            zz = z[row + jj * step_y]
            r0 += wb * zz
            r1 += dwb * zz
        h += wa * r0
        gx += dwa * r0
        gy += wa * r1
    gx /= dx
    gy /= dy
    nn = math.sqrt(gx * gx + gy * gy + 1.0)
    return h, -gx / nn, -gy / nn, 1.0 / nn, ok


def contact_layers(
    grid: RoadGrid, front_tire: Any, rear_tire: Any, fz_front: float, fz_rear: float, keep: bool = True
) -> NDArray[np.float64]:
    """The road heights [m] the front (layer 0) and rear (layer 1) tyres see on ``grid``: shape
    ``(2, nx, ny)``.

    A tyre with ``contact_model == "point"`` sees ``grid.z``.  An ``"enveloping"`` tyre sees its
    tandem-cam effective road (the ``.tir`` file's ``ELLIPS_*`` cams, the tandem base from the
    contact half length at its static load ``fz_front``/``fz_rear`` [N], MF-Swift ``Q_A1``/``Q_A2``
    or the chord of the unloaded circle), taken along the grid's x axis -- the driving direction
    of the maneuvers with obstacles (bump, ISO 5008 tracks); a grid coarser than the cams (the
    flat road's) is returned unchanged.  The road normal of the kernel is the gradient of this
    surface, not the cams' own slope (a simplification of MF-Swift's effective slope).
    """
    layers = np.empty((2,) + grid.z.shape)
    for k, (tire, fz) in enumerate(((front_tire, fz_front), (rear_tire, fz_rear))):
        spec = layer_spec(tire, fz)
        layers[k] = grid.z if spec[0] == "point" else _enveloped_layer(grid, *spec[1:], keep=keep)
    return layers


def layer_spec(tire: Any, fz: float) -> tuple[Any, ...]:
    """Everything but the grid that the contact layer of ``tire`` at static load ``fz`` [N] is
    computed from: ``("point",)``, or ``("enveloping", r0, a, shift, length, height, order)`` (unloaded
    radius [m], contact half length at ``fz`` [m], the ``.tir`` file's ``ELLIPS_*`` cams)."""
    if getattr(tire, "contact_model", "point") != "enveloping":
        return ("point",)
    c = tire.params
    r0 = float(tire.unloaded_radius)
    a = contact_half_length(float(tire.static_deflection(max(float(fz), 0.0))), r0, c.get("Q_A1"), c.get("Q_A2"))
    return ("enveloping", r0, a, c["ELLIPS_SHIFT"], c["ELLIPS_LENGTH"], c["ELLIPS_HEIGHT"], c["ELLIPS_ORDER"])


#: recent effective-road layers, keyed by the grid's identity and the cams (the parameter variants
#: of a batch share their grid and usually their tandem base, rounded to whole samples); one
#: layer of the ISO 5008 rough corridor is 23 MB
_LAYERS = BoundedCache(8, "enveloped layers")
#: this module's preparation caches by the name :mod:`offhighway.realtime.prep_cache` reports them under
CACHES = {"enveloped_layers": _LAYERS}


def _enveloped_layer(
    grid: RoadGrid, r0: float, a: float, shift: float, length: float, height: float, order: float, *, keep: bool = True
) -> NDArray[np.float64]:
    """The enveloped layer, kept for the grid (``keep=False``: a one-off grid, neither looked up nor
    kept, so that it pushes no maneuver's layer out)."""
    key = (float(r0), int(round(shift * a / grid.dx)), float(shift), float(length), float(height), float(order))
    hit: NDArray[np.float64] | None = _LAYERS.get(key, grid) if keep else None
    if hit is not None:
        return hit
    layer: NDArray[np.float64] = enveloped_profile(
        grid.z, grid.dx, r0, a, shift=shift, length=length, height=height, order=order
    )
    layer.setflags(write=False)
    kept: NDArray[np.float64] = _LAYERS.put(key, layer, grid) if keep else layer
    return kept
