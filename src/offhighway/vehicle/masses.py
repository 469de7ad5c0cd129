"""Masses added to the sprung body (ballast, an implement, fuel, an operator) and the combined body.

A vehicle file describes the bare sprung body by its mass ``masses.m_sp``, its CoG
``(-geometry.w_f, 0, geometry.h_cog)`` (chassis frame, on the centre plane) and its inertia
``inertias.I_sp`` about that CoG; its ``[[added_masses]]`` (and a study's load cases) add rigid
masses ``m_i`` at positions ``p_i`` with own inertias ``J_i`` (principal, chassis axes).  The
combined body is

    m'   = m_sp + sum m_i
    c'   = (m_sp c_sp + sum m_i p_i) / m'
    I'   = I_sp + m_sp S(c_sp - c') + sum (J_i + m_i S(p_i - c')),   S(d) = |d|^2 E - d d^T

(the parallel-axis theorem about the new CoG; ``S(d)`` is the inertia tensor of a unit point mass
at offset ``d``, so its off-diagonal entries are ``-dx dy`` etc.).  This module is the one
implementation: the vehicle loader applies it to the file's ``[[added_masses]]`` and the study's
load cases (put on the vehicle as added masses, :mod:`offhighway.study.evaluate`) to theirs.

Every added mass lies on the centre plane (y = 0): both models and the static equilibrium take
the sprung CoG at y = 0, so a mass off the centre plane would be silently misplaced.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Iterable, cast

import numpy as np
from numpy.typing import ArrayLike


@dataclass(frozen=True)
class AddedMass:
    """A rigid mass fixed to the sprung body: ``mass`` [kg] with its CoG at ``position`` [m,
    chassis frame, y = 0] and principal moments ``inertia`` [Ixx, Iyy, Izz] about that CoG in
    chassis axes [kg m^2] (zeros: a point mass)."""

    name: str
    mass: float
    position: tuple[float, float, float]
    inertia: tuple[float, float, float] = (0.0, 0.0, 0.0)

    def to_dict(self) -> dict[str, Any]:
        """The entry as a vehicle file's ``[[added_masses]]`` table holds it (SI numbers)."""
        return {
            "name": self.name,
            "mass": float(self.mass),
            "position": [float(v) for v in self.position],
            "inertia": [float(v) for v in self.inertia],
        }


def point_mass_tensor(d: ArrayLike) -> np.ndarray:
    """The inertia tensor [m^2 per kg] of a unit point mass at offset ``d`` [m] from the
    reference point: ``|d|^2 E - d d^T``."""
    v = np.asarray(d, dtype=float)
    tensor: np.ndarray = float(v @ v) * np.eye(3) - np.outer(v, v)
    return tensor


def inertia_matrix(value: ArrayLike) -> np.ndarray:
    """A 3x3 inertia tensor from ``[Ixx, Iyy, Izz]`` (principal, chassis axes) or 3x3 rows."""
    a = np.asarray(value, dtype=float)
    return np.diag(a) if a.shape == (3,) else a.reshape(3, 3)


def combined_body(
    mass: float, cog: ArrayLike, inertia: ArrayLike, added: Iterable[Any]
) -> tuple[float, np.ndarray, np.ndarray]:
    """(mass [kg], CoG [m], inertia tensor about that CoG [kg m^2]) of a body of ``mass`` at
    ``cog`` with ``inertia`` (about its CoG, 3x3 or principal) and the ``added`` masses (objects
    with ``mass``, ``position``, ``inertia`` = principal moments about their own CoG) fixed to it.
    With nothing added, the body itself (its inertia as a 3x3 tensor)."""
    parts = [(float(mass), np.asarray(cog, dtype=float), inertia_matrix(inertia))]
    parts += [(float(pm.mass), np.asarray(pm.position, dtype=float), inertia_matrix(pm.inertia)) for pm in added]
    if len(parts) == 1:
        return parts[0]
    m: float = sum(p[0] for p in parts)
    c = cast(np.ndarray, sum(p[0] * p[1] for p in parts) / m)
    inertia_c = cast(np.ndarray, sum(p[2] + p[0] * point_mass_tensor(p[1] - c) for p in parts))
    return m, c, inertia_c
