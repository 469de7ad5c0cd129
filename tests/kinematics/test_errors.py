"""Configurations that cannot assemble raise KinematicsError naming the side, travel and rack."""

from __future__ import annotations

import math

import pytest

from offhighway.errors import GeometryError, InputError, OffhighwayError
from offhighway.kinematics import KinematicsError, kc_tables, solve, template_for

from .conftest import L_ARM, PARALLEL, make_vehicle


def test_unreachable_travel(parallel_vehicle):
    """The arms are 0.4 m long: a travel of 0.45 m cannot be reached."""
    with pytest.raises(KinematicsError) as info:
        kc_tables(parallel_vehicle, travel=(-0.05, 0.45, 11), rack=(-0.01, 0.01, 3))
    e = info.value
    assert isinstance(e, GeometryError) and isinstance(e, InputError) and isinstance(e, OffhighwayError)
    assert e.travel > L_ARM and e.travel == pytest.approx(0.45)
    assert "travel = +0.4500 m" in str(e) and "rack =" in str(e)
    assert e.side == "left" and e.field == "front_suspension.hardpoints"


def test_locked_tie_rod(parallel_vehicle):
    """Steering arm 0.2 m, tie rod 0.4 m, N at (-0.2, 0.46 + r): the two are stretched in line
    (dead centre) when |P - N| = 0.6 with P the kingpin, i.e. at r = 0.4 - sqrt(0.32) = -0.166 m."""
    r_lock = 0.4 - math.sqrt(0.32)
    kc_tables(parallel_vehicle, travel=(-0.01, 0.01, 3), rack=(r_lock + 0.002, 0.0, 5))  # just short of it: fine
    with pytest.raises(KinematicsError) as info:
        kc_tables(parallel_vehicle, travel=(-0.01, 0.01, 3), rack=(-0.2, 0.0, 5))
    e = info.value
    assert e.rack == pytest.approx(-0.2)
    assert "rack = -0.2000 m" in str(e)
    assert "travel = " in str(e)


def test_right_side_error_names_its_field(parallel_vehicle):
    with pytest.raises(KinematicsError) as info:
        solve(template_for(parallel_vehicle, "right"), [0.5], [0.0], field="front_suspension.hardpoints_right")
    assert info.value.side == "right" and info.value.field.endswith("hardpoints_right")


def test_short_tie_rod_cannot_follow_bump():
    """A tie rod much shorter than the arms, mounted high: it reaches dead centre within the travel."""
    hp = dict(PARALLEL)
    hp["N"] = [-0.2, 0.76, 0.65]  # tie rod 0.1 m long, arms 0.4 m
    veh = make_vehicle(hp)
    with pytest.raises(KinematicsError) as info:
        kc_tables(veh, travel=(-0.15, 0.15, 7), rack=(-0.01, 0.01, 3))
    assert abs(info.value.travel) >= 0.1 - 1e-12


def test_bad_grids_are_input_errors(tractor):
    with pytest.raises(InputError, match="travel"):
        kc_tables(tractor, travel=(0.05, -0.05, 11))
    with pytest.raises(InputError, match="regular"):
        kc_tables(tractor, rack=[-0.1, 0.0, 0.05, 0.1])
    with pytest.raises(InputError):
        kc_tables(tractor, travel=(-0.05, 0.05, 1))
