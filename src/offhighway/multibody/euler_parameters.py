"""Euler parameters (unit quaternions, ``e0`` scalar) of Exudyn's rigid-body nodes: the rotation
matrix (body to inertial) and the matrix ``G`` of ``omega_global = 2 G(e) e_t``, written once.

Compiled scalar forms read a node's parameters from a coordinate vector ``q`` at an offset and
normalise them (Newton's iterates drift off the unit sphere between steps); the vectorised NumPy
forms take an ``(N, 4)`` array of already normalised parameters (the recorded history).
"""

from __future__ import annotations

import math

import numpy as np

from .._numba import njit


@njit(cache=True)
def rotation_entries(q, i):
    """Row-major entries (9-tuple) of the rotation matrix of the Euler parameters ``q[i:i+4]``,
    normalised first."""
    e0, e1, e2, e3 = q[i], q[i + 1], q[i + 2], q[i + 3]
    n = math.sqrt(e0 * e0 + e1 * e1 + e2 * e2 + e3 * e3)
    e0 /= n
    e1 /= n
    e2 /= n
    e3 /= n
    return (
        e0 * e0 + e1 * e1 - e2 * e2 - e3 * e3,
        2 * (e1 * e2 - e0 * e3),
        2 * (e1 * e3 + e0 * e2),
        2 * (e1 * e2 + e0 * e3),
        e0 * e0 - e1 * e1 + e2 * e2 - e3 * e3,
        2 * (e2 * e3 - e0 * e1),
        2 * (e1 * e3 - e0 * e2),
        2 * (e2 * e3 + e0 * e1),
        e0 * e0 - e1 * e1 - e2 * e2 + e3 * e3,
    )


@njit(cache=True)
def rotation_matrix(q, i):
    """:func:`rotation_entries` as a 3 x 3 array."""
    r = rotation_entries(q, i)
    R = np.empty((3, 3))
    for a in range(3):
        for b in range(3):
            R[a, b] = r[3 * a + b]
    return R


@njit(cache=True)
def g_matrix(q, i):
    """``G`` (3 x 4) of the Euler parameters ``q[i:i+4]`` (not normalised): ``omega = 2 G e_t``."""
    e0, e1, e2, e3 = q[i], q[i + 1], q[i + 2], q[i + 3]
    G = np.empty((3, 4))
    G[0, 0], G[0, 1], G[0, 2], G[0, 3] = -e1, e0, -e3, e2
    G[1, 0], G[1, 1], G[1, 2], G[1, 3] = -e2, e3, e0, -e1
    G[2, 0], G[2, 1], G[2, 2], G[2, 3] = -e3, -e2, e1, e0
    return G


@njit(cache=True)
def angular_velocity(q, qt, i):
    """Global angular velocity [rad/s] ``2 G(e) e_t`` of the Euler parameters at ``q[i:i+4]`` with
    rates ``qt[i:i+4]`` (3-tuple)."""
    e0, e1, e2, e3 = q[i], q[i + 1], q[i + 2], q[i + 3]
    d0, d1, d2, d3 = qt[i], qt[i + 1], qt[i + 2], qt[i + 3]
    return (
        2 * (-e1 * d0 + e0 * d1 - e3 * d2 + e2 * d3),
        2 * (-e2 * d0 + e3 * d1 + e0 * d2 - e1 * d3),
        2 * (-e3 * d0 - e2 * d1 + e1 * d2 + e0 * d3),
    )


def rotation_matrices(e: np.ndarray) -> np.ndarray:
    """Rotation matrices (N, 3, 3) of normalised Euler parameters ``e`` (N, 4)."""
    e0, e1, e2, e3 = e[:, 0], e[:, 1], e[:, 2], e[:, 3]
    R = np.empty((e.shape[0], 3, 3))
    R[:, 0, 0] = e0 * e0 + e1 * e1 - e2 * e2 - e3 * e3
    R[:, 0, 1] = 2 * (e1 * e2 - e0 * e3)
    R[:, 0, 2] = 2 * (e1 * e3 + e0 * e2)
    R[:, 1, 0] = 2 * (e1 * e2 + e0 * e3)
    R[:, 1, 1] = e0 * e0 - e1 * e1 + e2 * e2 - e3 * e3
    R[:, 1, 2] = 2 * (e2 * e3 - e0 * e1)
    R[:, 2, 0] = 2 * (e1 * e3 - e0 * e2)
    R[:, 2, 1] = 2 * (e2 * e3 + e0 * e1)
    R[:, 2, 2] = e0 * e0 - e1 * e1 - e2 * e2 + e3 * e3
    return R


def g_matrices(e: np.ndarray) -> np.ndarray:
    """``G`` (N, 3, 4) of Euler parameters ``e`` (N, 4), ``omega = 2 G e_t``."""
    e0, e1, e2, e3 = e[:, 0], e[:, 1], e[:, 2], e[:, 3]
    return np.stack(
        [np.stack([-e1, e0, -e3, e2], -1), np.stack([-e2, e3, e0, -e1], -1), np.stack([-e3, -e2, e1, e0], -1)], 1
    )
