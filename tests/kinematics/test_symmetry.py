"""Left and right with mirrored hardpoints: right(travel, rack) = mirror of left(travel, -rack)."""

from __future__ import annotations

import numpy as np

from offhighway.kinematics import kc_tables

from .conftest import make_vehicle

SAME = ("toe", "camber", "caster", "wc_dx", "damper_length", "damper_rate", "kpi", "scrub_radius", "trail")


def test_mirrored_sides(tractor_kc):
    kc = tractor_kc
    np.testing.assert_allclose(kc.rack, -kc.rack[::-1], atol=1e-15)  # symmetric rack grid
    for q in SAME:
        np.testing.assert_allclose(kc.get("right", q), kc.get("left", q)[:, ::-1], atol=1e-10, err_msg=q)
    for q in ("wc_dy", "steer"):
        np.testing.assert_allclose(kc.get("right", q), -kc.get("left", q)[:, ::-1], atol=1e-10, err_msg=q)
    np.testing.assert_allclose(kc.curve("anti_dive_right"), kc.curve("anti_dive_left"), atol=1e-10)
    np.testing.assert_allclose(kc.curve("steer_right"), -kc.curve("steer_left")[::-1], atol=1e-10)


def test_explicit_right_hardpoints_equal_the_mirror(tractor):
    hp = {k: [float(x) for x in v] for k, v in tractor.hardpoints.items()}
    right = {k: [v[0], -v[1], v[2]] for k, v in hp.items()}
    veh = make_vehicle(hp, hardpoints_right=right)
    grid = dict(travel=(-0.05, 0.05, 5), rack=(-0.1, 0.1, 5))
    a, b = kc_tables(tractor, **grid), kc_tables(veh, **grid)
    for q in a.quantities:
        np.testing.assert_allclose(b.get("right", q), a.get("right", q), atol=1e-13, err_msg=q)
