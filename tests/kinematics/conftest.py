"""Fixtures for the kinematics tests: vehicles built from the default tractor with other hardpoints."""

from __future__ import annotations

import copy

import numpy as np
import pytest

import offhighway as oh
from offhighway.kinematics import kc_tables
from offhighway.vehicle import vehicle_from_dict
from offhighway.vehicle.loader import default_vehicle_path

#: parallel, equal-length, horizontal arms (L = 0.4 m), vertical kingpin D-K at x = 0, y = 0.86,
#: tie rod parallel to the arms and of the same length: a parallelogram linkage
L_ARM = 0.4
PARALLEL = {
    "A": [0.0, 0.96, 0.65],
    "B": [0.0, 0.96, 0.0],
    "W": [0.0, 0.80, 0.65],
    "C1": [0.2, 0.46, 0.90],
    "C2": [-0.2, 0.46, 0.90],
    "K": [0.0, 0.86, 0.90],
    "E1": [0.2, 0.46, 0.40],
    "E2": [-0.2, 0.46, 0.40],
    "D": [0.0, 0.86, 0.40],
    "M": [-0.2, 0.86, 0.65],
    "N": [-0.2, 0.46, 0.65],
    "R1": [0.0, 0.66, 0.40],
    "R2": [0.0, 0.56, 1.00],
}

#: a McPherson variant of the tractor: same wheel, lower arm and tie rod, strut R1 -> R2
MCPHERSON_STRUT = {"R1": [0.0, 0.70, 0.85], "R2": [-0.03, 0.62, 1.35]}


def make_vehicle(hardpoints: dict, susp_type: str = "double_wishbone", hardpoints_right: dict | None = None, **front):
    raw = copy.deepcopy(oh.load_vehicle().raw)
    fs = raw["front_suspension"]
    fs["type"] = susp_type
    fs["hardpoints"] = copy.deepcopy(hardpoints)
    if hardpoints_right is not None:
        fs["hardpoints_right"] = copy.deepcopy(hardpoints_right)
    fs.update(front)
    return vehicle_from_dict(raw, source="<test>", base_dir=default_vehicle_path().parent)


def mcpherson_hardpoints() -> dict:
    hp = {
        k: [float(x) for x in v]
        for k, v in oh.load_vehicle().hardpoints.items()
        if k in ("A", "B", "W", "D", "E1", "E2", "M", "N")
    }
    hp.update(copy.deepcopy(MCPHERSON_STRUT))
    return hp


@pytest.fixture(scope="session")
def tractor():
    return oh.load_vehicle()


@pytest.fixture(scope="session")
def tractor_kc(tractor):
    return kc_tables(tractor, travel=(-0.05, 0.05, 41), rack=(-0.12, 0.12, 21))


@pytest.fixture(scope="session")
def parallel_vehicle():
    return make_vehicle(PARALLEL, damper_mount="lower_wishbone")  # R1 on the lower arm


@pytest.fixture(scope="session")
def mcpherson_vehicle():
    return make_vehicle(mcpherson_hardpoints(), "mcpherson")


def line_intersection_2d(p1, d1, p2, d2):
    """Intersection of the 2-D lines p1 + a d1 and p2 + b d2."""
    A = np.array([[d1[0], -d2[0]], [d1[1], -d2[1]]])
    a, _ = np.linalg.solve(A, np.asarray(p2, float) - np.asarray(p1, float))
    return np.asarray(p1, float) + a * np.asarray(d1, float)
