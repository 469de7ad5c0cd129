"""Shared paths and tiny roads for the tyre tests."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from offhighway.road.base import Road

ROOT = Path(__file__).resolve().parents[2]
REFERENCE = ROOT / ".." / "shared" / "reference"
TIRES = ROOT / "src" / "offhighway" / "data" / "tires"
FRONT = TIRES / "front_540_65R28.tir"
REAR = TIRES / "rear_650_65R38.tir"


def ref_tir(name: str) -> Path:
    """Path of a third-party reference .tir file (skip the test when the folder is absent)."""
    p = REFERENCE / "tir" / name
    if not p.is_file():
        pytest.skip(f"third-party reference file not found: {p.resolve()}")
    return p


MAN = "MAN_5t_pacejka.tir"
FEDA = "335_65R22_5_G275MSA_60psi.tir"

#: shift / asymmetry coefficients zeroed for the symmetry and weighting identities
SHIFTS = [
    "PHX1",
    "PHX2",
    "PVX1",
    "PVX2",
    "PEX4",
    "PHY1",
    "PHY2",
    "PHY3",
    "PVY1",
    "PVY2",
    "PVY3",
    "PVY4",
    "PEY3",
    "PEY4",
    "RHX1",
    "RHY1",
    "RHY2",
    "RBY3",
    "RVY1",
    "RVY2",
    "RVY3",
    "RVY4",
    "RVY5",
    "RVY6",
    "QHZ1",
    "QHZ2",
    "QHZ3",
    "QHZ4",
    "QDZ6",
    "QDZ7",
    "QDZ8",
    "QDZ9",
    "QEZ4",
    "QEZ5",
    "SSZ1",
    "SSZ2",
    "SSZ3",
    "SSZ4",
    "QSX1",
    "QSX2",
    "QSX3",
]


def zero_shifts(tire):
    """``tire`` with the shift and asymmetry coefficients zeroed and the validity-range limiting
    off: the identities are those of the raw equations, at any load and slip."""
    for n in SHIFTS:
        tire.params[n] = 0.0
    tire.limit_inputs = False
    return tire


class StepRoad(Road):
    """z = 0 for x < x0, z = H for x >= x0."""

    name = "step"

    def __init__(self, H=0.05, x0=0.0):
        super().__init__()
        self.H, self.x0 = H, x0

    def _height(self, x, y):
        return np.where(x >= self.x0, self.H, 0.0)


class CleatRoad(Road):
    """A rectangular cleat of height H on x in [x0, x0 + L]."""

    name = "cleat"

    def __init__(self, H=0.02, L=0.02, x0=0.0):
        super().__init__()
        self.H, self.L, self.x0 = H, L, x0

    def _height(self, x, y):
        return np.where((x >= self.x0) & (x <= self.x0 + self.L), self.H, 0.0)


class PlaneRoad(Road):
    """z = z0 + sx x + sy y."""

    name = "plane"

    def __init__(self, z0=0.0, sx=0.0, sy=0.0, mu=1.0):
        super().__init__(mu=mu)
        self.z0, self.sx, self.sy = z0, sx, sy

    def _height(self, x, y):
        return self.z0 + self.sx * x + self.sy * y
