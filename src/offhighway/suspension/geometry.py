"""Vectorised rigid-body helpers (numpy, batched over the leading axis)."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray


def unit(v: ArrayLike) -> NDArray[np.float64]:
    """``v / |v|`` along the last axis."""
    va = np.asarray(v, dtype=float)
    u: NDArray[np.float64] = va / np.linalg.norm(va, axis=-1, keepdims=True)
    return u


def rodrigues(w: ArrayLike) -> NDArray[np.float64]:
    """Rotation matrices ``exp([w]x)`` for rotation vectors ``w`` of shape (N, 3) -> (N, 3, 3).

    ``R = (1 - b th^2) I + a [w]x + b w w^T`` with ``a = sin(th)/th``, ``b = (1 - cos th)/th^2``
    (both evaluated stably near ``th = 0``).
    """
    w = np.asarray(w, dtype=float)
    th = np.sqrt(np.einsum("...i,...i->...", w, w))
    a = np.sinc(th / np.pi)
    b = 0.5 * np.sinc(th / (2 * np.pi)) ** 2
    R = b[..., None, None] * (w[..., :, None] * w[..., None, :])
    d = 1.0 - b * th * th
    aw = a[..., None] * w
    R[..., 0, 0] += d
    R[..., 1, 1] += d
    R[..., 2, 2] += d
    R[..., 0, 1] -= aw[..., 2]
    R[..., 1, 0] += aw[..., 2]
    R[..., 0, 2] += aw[..., 1]
    R[..., 2, 0] -= aw[..., 1]
    R[..., 1, 2] -= aw[..., 0]
    R[..., 2, 1] += aw[..., 0]
    rot: NDArray[np.float64] = R
    return rot


def rotate_about_axis(
    p0: ArrayLike, base: NDArray[np.float64], axis: NDArray[np.float64], angle: ArrayLike
) -> NDArray[np.float64]:
    """Rotate the fixed point ``p0`` (3,) about the line ``base + s*axis`` (unit axis) by ``angle`` (N,) -> (N, 3)."""
    angle = np.asarray(angle, dtype=float)
    r = np.asarray(p0, dtype=float) - base
    along = np.dot(axis, r) * axis
    perp = r - along
    c, s = np.cos(angle)[:, None], np.sin(angle)[:, None]
    p: NDArray[np.float64] = base + along + c * perp + s * np.cross(axis, r)
    return p


def transform(
    R: NDArray[np.float64], origin: NDArray[np.float64], p0: ArrayLike, ref0: NDArray[np.float64]
) -> NDArray[np.float64]:
    """World position of the body point whose design position is ``p0``: ``origin + R (p0 - ref0)``."""
    p: NDArray[np.float64] = origin + R @ (np.asarray(p0, dtype=float) - ref0)
    return p
