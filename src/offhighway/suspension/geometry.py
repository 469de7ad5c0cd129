"""Vectorised rigid-body helpers (numpy, batched over the leading axis)."""
from __future__ import annotations

import numpy as np


def unit(v: np.ndarray) -> np.ndarray:
    """``v / |v|`` along the last axis."""
    v = np.asarray(v, dtype=float)
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def rodrigues(w: np.ndarray) -> np.ndarray:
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
    return R


def rotate_about_axis(p0: np.ndarray, base: np.ndarray, axis: np.ndarray, angle: np.ndarray) -> np.ndarray:
    """Rotate the fixed point ``p0`` (3,) about the line ``base + s*axis`` (unit axis) by ``angle`` (N,) -> (N, 3)."""
    angle = np.asarray(angle, dtype=float)
    r = np.asarray(p0, dtype=float) - base
    along = np.dot(axis, r) * axis
    perp = r - along
    c, s = np.cos(angle)[:, None], np.sin(angle)[:, None]
    return base + along + c * perp + s * np.cross(axis, r)


def transform(R: np.ndarray, origin: np.ndarray, p0: np.ndarray, ref0: np.ndarray) -> np.ndarray:
    """World position of the body point whose design position is ``p0``: ``origin + R (p0 - ref0)``."""
    return origin + R @ (np.asarray(p0, dtype=float) - ref0)
