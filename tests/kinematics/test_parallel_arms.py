"""A hand-checkable geometry: parallel, equal-length arms (a parallelogram linkage).

The upright translates without rotating along a circle of radius L: at travel t the arms
are at theta = asin(t/L), camber and toe do not change and the wheel centre moves
inward by L (1 - cos theta).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.optimize import brentq

from offhighway.kinematics import kc_tables

from .conftest import L_ARM, PARALLEL


def test_parallelogram_by_hand(parallel_vehicle):
    kc = kc_tables(parallel_vehicle, travel=(-0.12, 0.12, 25), rack=(-0.04, 0.04, 5))
    j0 = 2  # rack = 0
    assert kc.rack[j0] == 0.0
    t = kc.travel
    theta = np.arcsin(t / L_ARM)
    for side in ("left", "right"):
        out = 1.0 if side == "left" else -1.0
        np.testing.assert_allclose(kc.get(side, "camber")[:, j0], 0.0, atol=1e-11)
        np.testing.assert_allclose(kc.get(side, "toe")[:, j0], 0.0, atol=1e-11)
        np.testing.assert_allclose(kc.get(side, "caster")[:, j0], 0.0, atol=1e-11)
        np.testing.assert_allclose(kc.get(side, "kpi")[:, j0], 0.0, atol=1e-11)
        np.testing.assert_allclose(kc.get(side, "wc_dx")[:, j0], 0.0, atol=1e-11)
        np.testing.assert_allclose(kc.get(side, "wc_dy")[:, j0], -out * L_ARM * (1 - np.cos(theta)), atol=1e-11)
        # a vertical kingpin and a horizontal spin axis: steering never cambers the wheel
        np.testing.assert_allclose(kc.get(side, "camber"), 0.0, atol=1e-11)


def test_damper_by_hand(parallel_vehicle):
    """R1 lies on the lower arm 0.2 m from its axis (y = 0.46, z = 0.40)."""
    kc = kc_tables(parallel_vehicle, travel=(-0.1, 0.1, 21), rack=(-0.02, 0.02, 3))
    t = kc.travel
    th = np.arcsin(t / L_ARM)
    r2 = np.array(PARALLEL["R2"])
    y1, z1 = 0.46 + 0.2 * np.cos(th), 0.40 + 0.2 * np.sin(th)
    length = np.hypot(r2[1] - y1, r2[2] - z1)
    # dL/dt = dL/dtheta / (dt/dtheta), dt/dtheta = L cos(theta)
    dy, dz = -0.2 * np.sin(th), 0.2 * np.cos(th)
    dL_dth = -((r2[1] - y1) * dy + (r2[2] - z1) * dz) / length
    rate = dL_dth / (L_ARM * np.cos(th))
    np.testing.assert_allclose(kc.get("left", "damper_length")[:, 1], length, atol=1e-12)
    np.testing.assert_allclose(kc.get("left", "damper_rate")[:, 1], rate, atol=1e-8)


def test_steer_by_hand(parallel_vehicle):
    """At travel 0 the wheel turns about the vertical kingpin (x = 0, y = 0.86); the steering arm
    (0.2 m, pointing rearward) and the tie rod (0.4 m) close on the moved rack point N."""
    kc = kc_tables(parallel_vehicle, travel=(-0.02, 0.02, 3), rack=(-0.1, 0.1, 11))

    def closing(delta, r):  # |M(delta) - N(r)|^2 - 0.4^2, M = P + Rz(delta) (-0.2, 0)
        mx, my = -0.2 * math.cos(delta), 0.86 - 0.2 * math.sin(delta)
        return (mx + 0.2) ** 2 + (my - (0.46 + r)) ** 2 - 0.16

    delta = np.array([brentq(closing, -1.0, 1.0, args=(r,)) if r != 0 else 0.0 for r in kc.rack])
    np.testing.assert_allclose(kc.get("left", "steer")[1], delta, atol=1e-10)
    np.testing.assert_allclose(kc.get("left", "toe")[1], -delta, atol=1e-10)
    # a positive rack moves both N to the left: the rear-mounted arms turn both wheels right
    assert np.all(np.diff(kc.get("left", "steer")[1]) < 0)
    assert np.all(np.diff(kc.get("right", "steer")[1]) < 0)


def test_inertial_unsprung_mass_by_hand(parallel_vehicle):
    """The parallelogram at design: the upright and the wheel translate with the travel (their
    full mass), each arm turns at 1/L about its pivot axis (x): m rho^2 / L^2 + I_xx / L^2, the tie
    rod's midpoint moves at half the travel rate (its rotation is neglected)."""
    from offhighway.kinematics.inertia import inertial_unsprung_mass

    b = parallel_vehicle.bodies
    res = inertial_unsprung_mass(parallel_vehicle, "left")
    assert res["path"] == pytest.approx(1.0, abs=1e-9)  # e = (0, 0, 1): vertical travel
    for name, pivot in (("wishbone_low", PARALLEL["E1"]), ("wishbone_up", PARALLEL["C1"])):
        rho2 = (b[name].cog[1] - pivot[1]) ** 2 + (b[name].cog[2] - pivot[2]) ** 2
        hand = (b[name].mass * rho2 + b[name].inertia[0, 0]) / L_ARM**2
        assert res["bodies"][name] == pytest.approx(hand, rel=1e-6)
    assert res["bodies"]["strut_f"] == pytest.approx(b["strut_f"].mass, rel=1e-6)
    assert res["bodies"]["wheel_f"] == pytest.approx(b["wheel_f"].mass, rel=1e-6)
    assert res["bodies"]["steer_link"] == pytest.approx(0.25 * b["steer_link"].mass, rel=1e-6)
    assert inertial_unsprung_mass(parallel_vehicle, "right")["mass"] == pytest.approx(res["mass"], rel=1e-9)


def test_inertial_coupling_by_hand(parallel_vehicle):
    """The linkage's momentum per unit travel rate: an arm turning at 1/L about its pivot axis (x)
    moves its CoG up at (y_cog - y_pivot) / L -- m r, not the m r^2 of its travel inertia -- the
    upright and the wheel at the full rate, the tie rod's midpoint at half; the angular momentum
    about the wheel centre A adds each arm's own I w."""
    from offhighway.kinematics.inertia import inertial_unsprung_mass

    b = parallel_vehicle.bodies
    res = inertial_unsprung_mass(parallel_vehicle, "left")
    A = np.array(PARALLEL["A"])
    e = np.array([0.0, 0.0, 1.0])
    moment = np.zeros(3)
    for name, pivot in (("wishbone_low", PARALLEL["E1"]), ("wishbone_up", PARALLEL["C1"])):
        w = np.array([1.0 / L_ARM, 0.0, 0.0])
        cog = np.asarray(b[name].cog, dtype=float)
        v = np.cross(w, cog - np.asarray(pivot))
        assert res["coupling_bodies"][name] == pytest.approx(b[name].mass * (cog[1] - pivot[1]) / L_ARM, rel=1e-6)
        assert res["coupling_bodies"][name] > res["bodies"][name]  # r < 1: m r > m r^2
        moment += b[name].mass * np.cross(cog - A, v) + np.asarray(b[name].inertia, dtype=float) @ w
    for name, rate in (("strut_f", 1.0), ("wheel_f", 1.0), ("steer_link", 0.5)):
        assert res["coupling_bodies"][name] == pytest.approx(rate * b[name].mass, rel=1e-6)
        moment += b[name].mass * np.cross(np.asarray(b[name].cog, dtype=float) - A, rate * e)
    assert res["coupling"] == pytest.approx(sum(res["coupling_bodies"].values()), rel=1e-12)
    np.testing.assert_allclose(res["moment"], moment, rtol=1e-6, atol=1e-6)
    right = inertial_unsprung_mass(parallel_vehicle, "right")
    assert right["coupling"] == pytest.approx(res["coupling"], rel=1e-9)
    np.testing.assert_allclose(right["moment"], moment * [-1.0, 1.0, -1.0], rtol=1e-6, atol=1e-6)
