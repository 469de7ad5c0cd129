"""McPherson strut through the same interface: it solves, and its camber gain matches the
front-view instant centre worked out by hand."""

from __future__ import annotations

import math

import numpy as np
import pytest

from offhighway.errors import GeometryError, UnknownFieldError
from offhighway.kinematics import kc_tables, solve, template_for

from .conftest import line_intersection_2d, make_vehicle, mcpherson_hardpoints


@pytest.fixture(scope="module")
def mc_kc(mcpherson_vehicle):
    return kc_tables(mcpherson_vehicle, travel=(-0.05, 0.05, 21), rack=(-0.12, 0.12, 11))


def test_solves_and_closes(mcpherson_vehicle, mc_kc):
    assert mcpherson_vehicle.front_suspension.type == "mcpherson"
    assert mc_kc.meta["max_closure"] < 1e-11
    assert set(mc_kc.quantities) >= {"toe", "camber", "caster", "wc_dx", "wc_dy", "damper_length", "damper_rate"}
    hp = {k: np.asarray(v) for k, v in mcpherson_vehicle.hardpoints.items()}
    i0, j0 = 10, 5
    assert mc_kc.get("left", "damper_length")[i0, j0] == pytest.approx(np.linalg.norm(hp["R2"] - hp["R1"]), abs=1e-12)
    k = hp["R2"] - hp["D"]  # steering axis: lower ball joint to top mount
    assert mc_kc.get("left", "kpi")[i0, j0] == pytest.approx(math.atan2(-k[1], k[2]), abs=1e-12)
    assert mc_kc.get("left", "caster")[i0, j0] == pytest.approx(math.atan2(-k[0], k[2]), abs=1e-12)
    # the strut shortens in bump, by about the travel (the strut is nearly vertical, on the upright)
    rate = mc_kc.get("left", "damper_rate")
    assert np.all(rate < -0.85) and np.all(rate > -1.1)


def test_camber_gain_from_the_instant_centre(mcpherson_vehicle, mc_kc):
    """Front view: the IC is where the lower-arm line meets the line through the top mount
    normal to the strut; the upright turns about it, so d camber / d travel = -1 / (y_A - y_IC)."""
    hp = {k: np.asarray(v) for k, v in mcpherson_vehicle.hardpoints.items()}
    E = hp["E2"] + (hp["D"][0] - hp["E2"][0]) / (hp["E1"][0] - hp["E2"][0]) * (hp["E1"] - hp["E2"])
    strut = (hp["R2"] - hp["R1"])[1:]
    ic = line_intersection_2d(hp["D"][1:], (hp["D"] - E)[1:], hp["R2"][1:], np.array([strut[1], -strut[0]]))
    gain_hand = -1.0 / (hp["A"][1] - ic[0])
    camber = mc_kc.get("left", "camber")[:, 5]
    gain = np.gradient(camber, mc_kc.travel)[10]
    assert gain == pytest.approx(gain_hand, rel=0.1)
    assert gain < 0  # negative camber in bump
    assert abs(np.ptp(camber)) * 180 / math.pi < 1.5


def test_swap_suspension_type_and_compare(tractor, mcpherson_vehicle):
    grid = dict(travel=(-0.05, 0.05, 5), rack=(-0.1, 0.1, 3))
    dw, mc = kc_tables(tractor, **grid), kc_tables(mcpherson_vehicle, **grid)
    assert dw.meta["suspension_type"] == "double_wishbone" and mc.meta["suspension_type"] == "mcpherson"
    assert dw.get("left", "camber").shape == mc.get("left", "camber").shape


def test_loader_checks_mcpherson_hardpoints():
    hp = mcpherson_hardpoints()
    hp["R2"] = [0.0, 0.62, 0.80]  # top mount below the strut lower point
    with pytest.raises(GeometryError, match="R2"):
        make_vehicle(hp, "mcpherson")
    hp = mcpherson_hardpoints()
    hp["K"] = [0.0, 0.77, 0.89]  # not a McPherson hardpoint
    with pytest.raises(UnknownFieldError, match="K"):
        make_vehicle(hp, "mcpherson")


def test_mcpherson_solver_directly(mcpherson_vehicle):
    tpl = template_for(mcpherson_vehicle, "right")
    sol = solve(tpl, [0.03, -0.04], [0.05, -0.08])
    assert np.max(sol.closure) < 1e-11
