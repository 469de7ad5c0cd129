"""The rigid static stability angle: hand values on a rectangle, an independent construction
(rotate the rigid body, project along gravity, bisect on the tilt), the default tractor."""

import math

import numpy as np
import pytest

import offhighway as oh
from offhighway.errors import InvalidValueError, NoEquilibriumError
from offhighway.vehicle import rigid_stability_angle, rigid_stability_angles
from offhighway.vehicle.stability_angle import support_from, tipping


def _box(track_f, track_r, w, cog):
    contacts = {
        "fl": (0.0, track_f / 2, 0.0),
        "fr": (0.0, -track_f / 2, 0.0),
        "rl": (-w, track_r / 2, 0.0),
        "rr": (-w, -track_r / 2, 0.0),
    }
    return support_from(contacts, cog)


def test_rectangle_by_hand():
    # track 2 m, wheelbase 3 m, CoG 1 m behind the front axle, 0.2 m left of centre, 1.25 m high
    sup = _box(2.0, 2.0, 3.0, (-1.0, 0.2, 1.25))
    h = 1.25
    cases = {
        0.0: ((1.0 + 0.2) / h, ("rr", "fr")),  # left up: tips over the right side, 1.2 m away
        180.0: ((1.0 - 0.2) / h, ("fl", "rl")),  # right up: the left side, 0.8 m away
        90.0: (2.0 / h, ("rl", "rr")),  # nose up: the rear axle, 2 m behind the CoG
        270.0: (1.0 / h, ("fr", "fl")),
    }  # nose down: the front axle, 1 m ahead
    for psi, (tan_b, edge) in cases.items():
        r = tipping(sup, psi)
        assert r.tan_beta == pytest.approx(tan_b, rel=1e-12) and r.edge == edge
        assert r.angle_deg == pytest.approx(math.degrees(math.atan(tan_b)), rel=1e-12)
        assert r.cog_height == pytest.approx(h)
    # at 45 deg the downhill ray (-0.707, -0.707) from (-1, 0.2) meets y = -1 after 1.2 sqrt 2 =
    # 1.697 m, x = -2.2 > -3: still the right side
    r = tipping(sup, 45.0)
    assert r.edge == ("rr", "fr") and r.distance == pytest.approx(1.2 * math.sqrt(2), rel=1e-12)
    # the corner: from (-1, 0.2) the ray at atan2(2, 1.2) from -y reaches the rear-right wheel
    psi_corner = math.degrees(math.atan2(2.0, 1.2))
    r = tipping(sup, psi_corner)
    assert r.corner == "rr" and r.distance == pytest.approx(math.hypot(2.0, 1.2), rel=1e-9)


def _tips_independently(contacts, cog, beta, psi):
    """Whether the rigid body tilted by ``beta`` at heading ``psi`` has its CoG's vertical
    projection outside its support: rotate every point about the platform's tilt axis (the
    horizontal line perpendicular to u = (sin psi, cos psi)), project along -z, and test the
    point in the quadrilateral by the signs of cross products."""
    u = np.array([math.sin(psi), math.cos(psi), 0.0])
    axis = np.cross(u, [0.0, 0.0, 1.0])  # rotating by +beta about it lifts +u
    axis /= np.linalg.norm(axis)
    K = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    R = np.eye(3) + math.sin(beta) * K + (1 - math.cos(beta)) * K @ K
    pts = [R @ np.asarray(contacts[k]) for k in ("fl", "rl", "rr", "fr")]
    g = R @ np.asarray(cog)
    assert (R @ u)[2] > 0  # uphill really went up
    for a, b in zip(pts, pts[1:] + pts[:1]):
        if (b[0] - a[0]) * (g[1] - a[1]) - (b[1] - a[1]) * (g[0] - a[0]) < 0:
            return True
    return False


@pytest.mark.parametrize("psi", [0.0, 20.0, 45.0, 77.0, 90.0, 133.0, 180.0, 222.0, 270.0, 300.0, 359.0])
def test_trapezoid_against_rotation_and_bisection(psi):
    contacts = {"fl": (0.0, 0.96, 0.0), "fr": (0.0, -0.96, 0.0), "rl": (-2.7, 0.80, 0.0), "rr": (-2.7, -0.80, 0.0)}
    cog = (-1.7, 0.05, 1.1)
    r = tipping(support_from(contacts, cog), psi)
    lo, hi = 0.0, math.radians(89.0)
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        lo, hi = (lo, mid) if _tips_independently(contacts, cog, mid, math.radians(psi)) else (mid, hi)
    assert r.angle == pytest.approx(0.5 * (lo + hi), abs=1e-9)


def _default_hand_calc():
    """The default tractor's lateral and longitudinal angles from its file's numbers."""
    veh = oh.load_vehicle()
    _m, b = veh.masses, veh.bodies
    # the whole vehicle's CoG: the sprung body, axle housing, steering rod once; wheels, hubs and
    # links twice (left and right, y mirrored: the sum's y is then that of the single bodies)
    once = ("sprung", "axle", "steer_cyl")
    twice = ("wheel_f", "wheel_r", "strut_f", "strut_r", "wishbone_up", "wishbone_low", "steer_link")
    mass = sum(b[k].mass for k in once) + 2 * sum(b[k].mass for k in twice)
    assert mass == pytest.approx(veh.total_mass)
    xg = (sum(b[k].mass * b[k].cog[0] for k in once) + 2 * sum(b[k].mass * b[k].cog[0] for k in twice)) / mass
    zg = (sum(b[k].mass * b[k].cog[2] for k in once) + 2 * sum(b[k].mass * b[k].cog[2] for k in twice)) / mass
    eq = oh.equilibrium(veh)
    # contact heights: wheel centre minus loaded radius (about 0.6 mm and 0.3 mm above z = 0)
    z_f = veh.hardpoints["A"][2] - eq.refined["R_w_load_f"]
    z_r = veh.rear_wheel_center_z - eq.refined["R_w_load_r"]
    w, tf, tr = veh.geometry["w"], veh.geometry["track_f"], veh.geometry["track_r"]
    a = -xg  # CoG behind the front axle
    h = zg - (z_f + (z_r - z_f) * a / w)  # above the ground line under it (pitch 1e-4 rad ignored)
    half = tf / 2 + (tr / 2 - tf / 2) * a / w  # the side line's half width at the CoG
    return {
        "lateral": math.degrees(math.atan(half / h)),  # heading 0 and 180 (y_G = 0)
        "nose_up": math.degrees(math.atan((w - a) / h)),  # 90: the rear axle
        "nose_down": math.degrees(math.atan(a / h)),
        "a": a,
        "h": h,
    }


def test_default_tractor_against_a_hand_calc():
    veh = oh.load_vehicle()
    hand = _default_hand_calc()
    res = {r.heading_deg: r for r in rigid_stability_angles(veh, [0, 45, 90, 135, 180, 270])}
    assert res[0.0].angle_deg == pytest.approx(hand["lateral"], abs=0.02) and res[0.0].edge_name == "right side"
    assert res[180.0].angle_deg == pytest.approx(hand["lateral"], abs=0.02) and res[180.0].edge_name == "left side"
    assert res[90.0].angle_deg == pytest.approx(hand["nose_up"], abs=0.02) and res[90.0].edge_name == "rear axle"
    assert res[270.0].angle_deg == pytest.approx(hand["nose_down"], abs=0.02) and res[270.0].edge_name == "front axle"
    assert res[0.0].cog_height == pytest.approx(hand["h"], abs=1e-3)
    # the CoG used is the equilibrium's whole-vehicle CoG
    np.testing.assert_allclose(res[0.0].cog, oh.equilibrium(veh).total_cog)
    # a symmetric vehicle: 45 and 135 mirror each other, and diagonal headings beat the lateral one
    assert res[45.0].angle_deg == pytest.approx(res[135.0].angle_deg, abs=1e-9)
    assert res[45.0].angle_deg > res[0.0].angle_deg
    one = rigid_stability_angle(veh, 0.0)
    assert one.angle_deg == res[0.0].angle_deg
    d = one.to_dict()
    assert d["edge"] == ["rr", "fr"] and d["angle_deg"] == pytest.approx(math.degrees(d["angle_rad"]), rel=1e-12)
    assert d["tan_beta"] == pytest.approx(d["distance_m"] / d["cog_height_m"], rel=1e-12)  # tan(beta) = s / h


@pytest.mark.parametrize("heading", [math.nan, math.inf, -1.0, 360.0, 400.0, "north", True, None])
def test_bad_heading_is_typed(heading):
    with pytest.raises(InvalidValueError) as ei:
        rigid_stability_angle(oh.load_vehicle(), heading)
    assert ei.value.field == "heading_deg" and "\n" not in str(ei.value)


@pytest.mark.parametrize(
    "cog,contacts,match",
    [
        ((-3.5, 0.0, 1.0), None, "outside the rear axle"),
        ((-1.0, 1.2, 1.0), None, "outside the left side"),
        ((-1.0, 0.0, -0.1), None, "above the ground plane"),
        ((-1.0, 0.0, 1.0), {"fl": (0, 1, 0), "fr": (0, -1, 0), "rl": (-3, 1, 0), "rr": (-0.5, 0, 0)}, "convex"),
        ((-1.0, 0.0, 1.0), {"fl": (0, 0, 0), "fr": (0, 0, 0), "rl": (-3, 0, 0), "rr": (-3, 0, 0)}, "span a plane"),
    ],
)
def test_cannot_stand_is_typed(cog, contacts, match):
    contacts = contacts or {"fl": (0, 1, 0), "fr": (0, -1, 0), "rl": (-3, 1, 0), "rr": (-3, -1, 0)}
    with pytest.raises(NoEquilibriumError, match=match) as ei:
        support_from(contacts, cog, source="test.toml")
    assert "test.toml" in str(ei.value) and "\n" not in str(ei.value)
