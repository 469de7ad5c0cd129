"""The geometry of an OpenCRG road: the reference line's (u, v) <-> (x, y) map with node normals
interpolated along each segment, its re-positioning, and the height on the grid (bilinear) plus the
reference line's z and banking.  :class:`CrgReferenceLine` is the part of
:class:`~offhighway.road.crg.CrgRoad` that holds it (the module doc of :mod:`offhighway.road.crg`
has the conventions)."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray


class CrgReferenceLine:
    """The (u, v) geometry of a :class:`~offhighway.road.crg.CrgRoad`: it reads the road's
    reference line (``rx``, ``ry``, ``rz``, ``phi``, ``bank`` at the nodes ``u``), the long
    sections' ``v`` and the filled grid ``_zf`` (with ``_undefined``, the cells GRID_NAN_MODE 0
    keeps undefined), all set by the road's constructor."""

    #: the reference line's nodes u [m] (uniform, step ``uinc`` [m]) and the long sections' v [m]
    u: NDArray[np.float64]
    uinc: float
    v: NDArray[np.float64]
    #: the reference line at the nodes: x, y, z [m], heading phi [rad] (per segment), banking [m/m]
    rx: NDArray[np.float64]
    ry: NDArray[np.float64]
    rz: NDArray[np.float64]
    phi: NDArray[np.float64]
    bank: NDArray[np.float64]
    #: the filled elevation grid [m] (nu, nv) and the cells GRID_NAN_MODE 0 keeps undefined (None: none)
    _zf: NDArray[np.float64]
    _undefined: NDArray[np.bool_] | None
    #: the node normals' x and y (scaled so that the offset along them is v), and a k-d tree of the nodes
    nx: NDArray[np.float64]
    ny: NDArray[np.float64]
    _tree: Any

    # -- geometry ----------------------------------------------------------
    def _build_normals(self) -> None:
        t = np.stack([np.cos(self.phi), np.sin(self.phi)], axis=1)
        nodes_t = np.vstack([t[:1], t[:-1] + t[1:], t[-1:]])
        nodes_t /= np.linalg.norm(nodes_t, axis=1, keepdims=True)
        # left normal of the node tangent, scaled so that the offset along it is v
        n = np.stack([-nodes_t[:, 1], nodes_t[:, 0]], axis=1)
        # scale by 1/cos(half bend) so a point at distance v from each segment sits on the bisector
        seg_t = np.vstack([t[:1], t, t[-1:]])
        cosh = np.einsum("ij,ij->i", nodes_t, seg_t[1:])
        self.nx, self.ny = n[:, 0] / cosh, n[:, 1] / cosh
        from scipy.spatial import cKDTree

        self._tree = cKDTree(np.stack([self.rx, self.ry], axis=1))

    def _transform(self, rot: float, cx: float, cy: float, tx: float, ty: float, dz: float) -> None:
        """Rotate the refline by ``rot`` about (cx, cy), then move (cx, cy) to (tx, ty); z += dz."""
        c, s = math.cos(rot), math.sin(rot)
        dx, dy = self.rx - cx, self.ry - cy
        self.rx, self.ry = tx + c * dx - s * dy, ty + s * dx + c * dy
        self.phi = self.phi + rot
        self.rz = self.rz + dz
        self._build_normals()

    def _node(self, u: NDArray[np.float64]) -> tuple[NDArray[np.int_], NDArray[np.float64]]:
        """Segment index i (0 ... nu - 2) and the position s in node units of u [m] clipped to the grid."""
        s = np.clip((u - self.u[0]) / self.uinc, 0.0, self.u.size - 1)
        # clip the index, not s - 1e-12: at 16384 nodes and more nu - 1 - 1e-12 rounds to nu - 1
        return np.minimum(np.floor(s).astype(int), self.u.size - 2), s

    def uv_to_xy(self, u: ArrayLike, v: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Inertial (x, y) [m] of curved coordinates (u, v) [m]."""
        ua = np.asarray(u, dtype=np.float64)
        va = np.asarray(v, dtype=np.float64)
        i, s = self._node(ua)
        f = s - i
        # beyond the ends: extend along the end segments
        ext = (ua - self.u[0]) / self.uinc - s
        f = f + ext
        rx = self.rx[i] + f * (self.rx[i + 1] - self.rx[i])
        ry = self.ry[i] + f * (self.ry[i + 1] - self.ry[i])
        nx = self.nx[i] + np.clip(f, 0, 1) * (self.nx[i + 1] - self.nx[i])
        ny = self.ny[i] + np.clip(f, 0, 1) * (self.ny[i + 1] - self.ny[i])
        return rx + va * nx, ry + va * ny

    def xy_to_uv(self, x: ArrayLike, y: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Curved coordinates (u, v) [m] of inertial points (x, y) [m] (may lie outside the grid)."""
        xa = np.asarray(x, dtype=np.float64)
        ya = np.asarray(y, dtype=np.float64)
        shape = np.broadcast(xa, ya).shape
        px, py = np.broadcast_to(xa, shape).ravel(), np.broadcast_to(ya, shape).ravel()
        nseg = self.u.size - 1
        _, k = self._tree.query(np.stack([px, py], axis=1))
        k = np.minimum(k, self.u.size - 1)
        best_u = np.full(px.size, np.nan)
        best_v = np.full(px.size, np.nan)
        best_d = np.full(px.size, np.inf)
        for off in (-1, 0):
            i = np.clip(k + off, 0, nseg - 1)
            t, vv, ok = self._solve_segment(i, px, py)
            # distance beyond the segment's [0, 1] range decides between candidates
            excess = np.where(t < 0, -t, np.where(t > 1, t - 1, 0.0))
            first, last = i == 0, i == nseg - 1
            excess = np.where((t < 0) & first, 0.0, excess)
            excess = np.where((t > 1) & last, 0.0, excess)
            better = ok & (excess < best_d)
            best_d = np.where(better, excess, best_d)
            best_u = np.where(better, self.u[i] + t * self.uinc, best_u)
            best_v = np.where(better, vv, best_v)
        lost = ~(np.isfinite(best_u) & np.isfinite(best_v))
        if np.any(lost):
            # no segment solution (a degenerate quadratic, or a point so far away that the
            # equation overflows): the nearest node and the offset along its normal
            kk = k[lost]
            n2 = self.nx[kk] ** 2 + self.ny[kk] ** 2
            with np.errstate(over="ignore", invalid="ignore"):
                vv = ((px[lost] - self.rx[kk]) * self.nx[kk] + (py[lost] - self.ry[kk]) * self.ny[kk]) / n2
            best_u[lost] = self.u[kk]
            best_v[lost] = np.where(np.isfinite(vv), vv, np.inf)
        return best_u.reshape(shape), best_v.reshape(shape)

    def _solve_segment(
        self, i: NDArray[np.int_], px: NDArray[np.float64], py: NDArray[np.float64]
    ) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.bool_]]:
        # P = R(t) + v N(t); R, N linear in t on segment i  ->  cross(P - R(t), N(t)) = 0, quadratic in t
        ax, ay = self.rx[i], self.ry[i]
        bx, by = self.rx[i + 1] - ax, self.ry[i + 1] - ay
        n0x, n0y = self.nx[i], self.ny[i]
        dnx, dny = self.nx[i + 1] - n0x, self.ny[i + 1] - n0y
        qx, qy = px - ax, py - ay
        # cross(q - t b, n0 + t dn) = cross(q, n0) + t (cross(q, dn) - cross(b, n0)) - t^2 cross(b, dn)
        c0 = qx * n0y - qy * n0x
        c1 = (qx * dny - qy * dnx) - (bx * n0y - by * n0x)
        c2 = -(bx * dny - by * dnx)
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            lin = np.abs(c2) < 1e-12 * (np.abs(c1) + 1e-300)
            t_lin = -c0 / c1
            disc = c1 * c1 - 4 * c2 * c0
            sq = np.sqrt(np.maximum(disc, 0.0))
            t1 = (-c1 + sq) / (2 * c2)
            t2 = (-c1 - sq) / (2 * c2)
            pick = np.where(np.abs(t1 - 0.5) < np.abs(t2 - 0.5), t1, t2)
            t = np.where(lin, t_lin, pick)
            ok = np.isfinite(t)
            t = np.where(ok, t, 0.0)
            nx, ny = n0x + np.clip(t, 0, 1) * dnx, n0y + np.clip(t, 0, 1) * dny
            rx, ry = ax + t * bx, ay + t * by
            n2 = nx * nx + ny * ny
            vv = ((px - rx) * nx + (py - ry) * ny) / n2
        return t, vv, ok & np.isfinite(vv)

    def _phi_at(self, u: NDArray[np.float64]) -> NDArray[np.float64]:
        i, _ = self._node(u)
        return self.phi[i]

    def _eval_uv(
        self, u: NDArray[np.float64], v: NDArray[np.float64]
    ) -> tuple[NDArray[np.float64], NDArray[np.bool_] | None]:
        """Heights [m] at (u, v) inside the grid from the filled grid, and a mask of the points
        whose interpolation uses a cell that GRID_NAN_MODE 0 keeps undefined (None: none)."""
        zr = np.interp(u, self.u, self.rz)
        b = np.interp(u, self.u, self.bank)
        zg, undefined = _bilinear(self.u, self.v, self._zf, u, v, self._undefined)
        return zr + b * v + zg, undefined

    def _z_uv(self, u: NDArray[np.float64], v: NDArray[np.float64]) -> NDArray[np.float64]:
        return self._eval_uv(u, v)[0]


def _bilinear(
    ug: NDArray[np.float64],
    vg: NDArray[np.float64],
    zg: NDArray[np.float64],
    u: NDArray[np.float64],
    v: NDArray[np.float64],
    undefined: NDArray[np.bool_] | None = None,
) -> tuple[NDArray[np.float64], NDArray[np.bool_] | None]:
    """Bilinear interpolation of ``zg`` on the grid (ug uniform, vg increasing) at (u, v) in it,
    and (with ``undefined``, a mask of zg's nodes) whether a node of nonzero weight is undefined."""
    su = np.clip((u - ug[0]) / (ug[1] - ug[0]), 0, ug.size - 1)
    i = np.minimum(np.floor(su).astype(int), ug.size - 2)
    fu = su - i
    j = np.clip(np.searchsorted(vg, v, side="right") - 1, 0, vg.size - 2)
    fv = np.clip((v - vg[j]) / (vg[j + 1] - vg[j]), 0.0, 1.0)
    w00, w01, w10, w11 = (1 - fu) * (1 - fv), (1 - fu) * fv, fu * (1 - fv), fu * fv
    z = w00 * zg[i, j] + w01 * zg[i, j + 1] + w10 * zg[i + 1, j] + w11 * zg[i + 1, j + 1]
    if undefined is None:
        return z, None
    bad = (
        ((w00 > 0) & undefined[i, j])
        | ((w01 > 0) & undefined[i, j + 1])
        | ((w10 > 0) & undefined[i + 1, j])
        | ((w11 > 0) & undefined[i + 1, j + 1])
    )
    return z, bad
