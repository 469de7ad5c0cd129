"""The default tractor: loop closure, smooth and monotonic tables, design values by hand."""

from __future__ import annotations

import math

import numpy as np
import pytest

from offhighway.kinematics import HardpointSolver, quantities, solve, template_for

from .conftest import line_intersection_2d


def test_closure_residuals(tractor, tractor_kc):
    assert tractor_kc.meta["max_closure"] < 1e-11
    t, r = np.meshgrid(tractor_kc.travel, tractor_kc.rack, indexing="ij")
    for side in ("left", "right"):
        tpl = template_for(tractor, side)
        sol = solve(tpl, t.ravel(), r.ravel())
        assert np.max(sol.closure) < 1e-11
        # the travel is the wheel centre's z displacement, exactly
        R, xD = tpl.upright(sol.q)
        np.testing.assert_allclose(
            tpl.point(R, xD, "A")[:, 2] - tractor.hardpoints_side(side)["A"][2], t.ravel(), atol=1e-12
        )


def test_design_values_by_hand(tractor, tractor_kc):
    hp = tractor.hardpoints
    K, D, A, B, R1, R2 = (np.asarray(hp[k]) for k in ("K", "D", "A", "B", "R1", "R2"))
    i0, j0 = 20, 10
    kc = tractor_kc
    assert kc.travel[i0] == pytest.approx(0.0) and kc.rack[j0] == pytest.approx(0.0)
    assert kc.get("left", "damper_length")[i0, j0] == pytest.approx(np.linalg.norm(R2 - R1), abs=1e-12)
    k = K - D
    assert kc.get("left", "caster")[i0, j0] == pytest.approx(math.atan2(-k[0], k[2]), abs=1e-12)
    assert kc.get("left", "kpi")[i0, j0] == pytest.approx(math.atan2(-k[1], k[2]), abs=1e-12)
    g = D + (B[2] - D[2]) / k[2] * k  # steering axis meets the ground
    assert kc.get("left", "scrub_radius")[i0, j0] == pytest.approx(A[1] - g[1], abs=1e-12)
    assert kc.get("left", "trail")[i0, j0] == pytest.approx(g[0] - A[0], abs=1e-12)
    for q in ("toe", "camber", "wc_dx", "wc_dy"):  # W at the height of A, in the y-z plane
        assert kc.get("left", q)[i0, j0] == pytest.approx(0.0, abs=1e-12)


def test_monotonic_where_physics_says(tractor_kc):
    kc = tractor_kc
    j0 = 10
    for side in ("left", "right"):
        length = kc.get(side, "damper_length")
        assert np.all(np.diff(length, axis=0) < 0), "the damper shortens in bump at every rack"
        assert np.all(kc.get(side, "damper_rate") < 0)
        steer = kc.get(side, "steer")
        assert np.all(np.diff(steer, axis=1) < 0), "the road-wheel angle is monotonic in rack"
        camber = kc.get(side, "camber")[:, j0]
        bump = kc.travel >= 0
        assert np.all(np.diff(camber[bump]) < 0), "front-view IC inboard: camber decreases in bump"
        assert np.all(np.diff(camber, 2) < 0), "short upper arm: the camber curve is concave"
        caster = kc.get(side, "caster")[:, j0]
        assert np.all(np.diff(caster) > 0) or np.all(np.diff(caster) < 0)


def test_sensible_tractor_kinematics(tractor_kc):
    """An independent tractor axle: small camber and toe change over +-50 mm, motion ratio ~0.9
    (the strut on the spindle, the study's template)."""
    kc = tractor_kc
    j0 = 10
    deg = 180 / math.pi
    for side in ("left", "right"):
        assert np.ptp(kc.get(side, "camber")[:, j0]) * deg < 1.0
        assert np.ptp(kc.get(side, "toe")[:, j0]) * deg < 0.1
        mr = -kc.get(side, "damper_rate")[:, j0]
        assert np.all((mr > 0.85) & (mr < 0.95))
        assert np.max(np.abs(kc.get(side, "wc_dx")[:, j0])) < 0.01
        assert np.max(np.abs(kc.get(side, "wc_dy")[:, j0])) < 0.01


def test_tables_resolve_the_kinematics(tractor, tractor_kc):
    """Smoothness (no jump, no branch change between nodes): at cell centres the bicubic lookup
    agrees with a direct solve to 0.02 deg and 30 um (the largest errors are in the edge
    cells of the rack, where the derivative tables are one-sided)."""
    kc = tractor_kc
    tm = 0.5 * (kc.travel[:-1] + kc.travel[1:])[::4]
    rm = 0.5 * (kc.rack[:-1] + kc.rack[1:])[::3]
    T, R = np.meshgrid(tm, rm, indexing="ij")
    for side in ("left", "right"):
        direct = quantities(tractor, side, HardpointSolver().poses(tractor, side, T.ravel(), R.ravel()))
        for q, tol in (
            ("toe", 3.5e-4),
            ("camber", 3.5e-4),
            ("caster", 3.5e-4),
            ("wc_dx", 3e-5),
            ("wc_dy", 3e-5),
            ("damper_length", 1e-5),
            ("damper_rate", 1e-3),
        ):
            v = kc.evaluate(side, q, T, R)[0].ravel()
            assert np.max(np.abs(v - direct[q])) < tol, (side, q)


def test_damper_rate_is_the_travel_derivative(tractor_kc):
    kc = tractor_kc
    length, rate = kc.get("left", "damper_length"), kc.get("left", "damper_rate")
    fd = np.gradient(length, kc.travel, axis=0, edge_order=2)
    np.testing.assert_allclose(rate[1:-1], fd[1:-1], atol=1e-5)


def test_anti_dive_by_hand(tractor, tractor_kc):
    """Side view: lines through K and D parallel to the arm axes meet at the side-view instant centre."""
    hp = {k: np.asarray(v) for k, v in tractor.hardpoints.items()}
    up, low = hp["C1"] - hp["C2"], hp["E1"] - hp["E2"]
    ic = line_intersection_2d(hp["K"][[0, 2]], up[[0, 2]], hp["D"][[0, 2]], low[[0, 2]])
    tan_hand = ic[1] / (hp["B"][0] - ic[0])  # from the contact point up to the IC
    i0 = 20
    tan_kc = math.tan(tractor_kc.curve("anti_dive_angle_left")[i0])
    assert tan_kc == pytest.approx(tan_hand, rel=0.05)
    g = tractor.geometry
    assert tractor_kc.curve("anti_dive_left")[i0] == pytest.approx(
        tan_kc * g["w"] / g["h_cog"] * tractor.drive.brake_front_share, rel=1e-12
    )


def test_roll_centre_by_hand(tractor, tractor_kc):
    """Front view: the arm lines (ball joint to the pivot axis at the joint's x) meet at the
    instant centre; the line from the contact point through it crosses the centre line at the
    roll centre."""
    hp = {k: np.asarray(v) for k, v in tractor.hardpoints.items()}

    def axis_at_x(p1, p2, x):
        return p2 + (x - p2[0]) / (p1[0] - p2[0]) * (p1 - p2)

    cu = axis_at_x(hp["C1"], hp["C2"], hp["K"][0])
    cl = axis_at_x(hp["E1"], hp["E2"], hp["D"][0])
    ic = line_intersection_2d(hp["K"][1:], hp["K"][1:] - cu[1:], hp["D"][1:], hp["D"][1:] - cl[1:])
    b = hp["B"][1:]
    rc = b[1] + (0.0 - b[0]) * (ic[1] - b[1]) / (ic[0] - b[0])
    i0 = 20
    assert tractor_kc.curve("roll_centre_height")[i0] == pytest.approx(rc, abs=0.005)
    np.testing.assert_allclose(tractor_kc.curve("roll_centre_y"), 0.0, atol=1e-6)
    assert np.all(np.diff(tractor_kc.curve("roll_centre_height")) < 0)


def test_ackermann(tractor_kc):
    """The inner wheel steers more than the outer one (some Ackermann), less than full Ackermann."""
    kc = tractor_kc
    dl, dr = kc.curve("steer_left"), kc.curve("steer_right")
    left_turn = kc.rack < -0.01
    assert np.all(dl[left_turn] > dr[left_turn]) and np.all(dr[left_turn] > 0)
    pct = kc.curve("ackermann_percent")
    ok = np.isfinite(pct)
    assert np.all((pct[ok] > 0) & (pct[ok] < 100))
    assert np.isnan(pct[kc.rack == 0.0]).all()
