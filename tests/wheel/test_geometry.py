"""Wheel-on-road geometry against hand-worked cases."""

import math

import numpy as np
import pytest

from offhighway.wheel import geometry as wc

UP = np.array([0.0, 0.0, 1.0])


def rot_x(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])


def test_upright_wheel_on_flat_road():
    x, y, z, g = wc.w_axis_frame(np.array([0.0, 1.0, 0.0]), UP)
    assert np.allclose(x, [1, 0, 0]) and np.allclose(y, [0, 1, 0]) and np.allclose(z, UP) and g == 0
    rho, down, cp = wc.radial_contact(
        np.array([2.0, 1.0, 0.65]), np.array([0.0, 1.0, 0.0]), np.array([0.0, 0.0, 0.0]), UP
    )
    assert rho == pytest.approx(0.65) and np.allclose(down, [0, 0, -1]) and np.allclose(cp, [2, 1, 0])


def test_inclined_wheel():
    """Top leaning right by 5 deg: gamma = +5 deg and the contact lies at R cos(gamma) below... by geometry."""
    gam = math.radians(5.0)
    axis = rot_x(gam) @ np.array([0.0, 1.0, 0.0])  # spin axis tilts up on the left
    x, y, z, g = wc.w_axis_frame(axis, UP)
    assert g == pytest.approx(gam)
    rho, down, cp = wc.radial_contact(np.array([0.0, 0.0, 0.6]), axis, np.zeros(3), UP)
    # the disc's lowest point lies along the wheel plane: height 0.6 = rho cos(gamma)
    assert rho == pytest.approx(0.6 / math.cos(gam))
    assert cp[2] == pytest.approx(0.0, abs=1e-12) and cp[1] == pytest.approx(0.6 * math.tan(gam))


def test_sloped_road_plane_and_steered_wheel():
    yaw = math.radians(10.0)
    axis = np.array([-math.sin(yaw), math.cos(yaw), 0.0])
    x, y, z, g = wc.w_axis_frame(axis, UP)
    assert np.allclose(x, [math.cos(yaw), math.sin(yaw), 0]) and g == pytest.approx(0.0)
    # velocity straight ahead along global x: slip angle = -yaw (wheel points left of travel)
    k, a, vcx, vcy = wc.slips(np.array([10.0, 0.0, 0.0]), 10.0 * math.cos(yaw) / 0.5, x, y, 0.5, 1.0)
    assert a == pytest.approx(-yaw) and k == pytest.approx(0.0, abs=1e-12)
    # a plane rising 10 % in x under a wheel at height 1: distance along the wheel plane
    n = np.array([-0.1, 0.0, 1.0]) / math.sqrt(1.01)
    rho, down, cp = wc.radial_contact(np.array([0.0, 0.0, 1.0]), np.array([0.0, 1.0, 0.0]), np.zeros(3), n)
    assert rho == pytest.approx(1.0 / math.sqrt(1.01))  # perpendicular distance to the plane
    assert np.dot(cp, n) == pytest.approx(0.0, abs=1e-12)


def test_slip_definitions_and_low_speed():
    x, y = np.array([1.0, 0, 0]), np.array([0.0, 1, 0])
    k, a, *_ = wc.slips(np.array([10.0, 0, 0]), 11.0 / 0.5, x, y, 0.5, 1.0)
    assert k == pytest.approx(0.1)  # driving: omega R = 11 m/s over 10 m/s
    k, a, *_ = wc.slips(np.array([0.0, 0.2, 0]), 0.0, x, y, 0.5, 1.0)
    assert np.isfinite(k) and a == pytest.approx(math.atan(0.2 / 1.0))


def test_wrench_moment_about_centre():
    x, y, z = np.eye(3)
    f, m = wc.wrench_on_center(
        100.0, 50.0, 1000.0, 0.0, 0.0, 10.0, x, y, z, np.array([0.0, 0.0, 0.0]), np.array([0.0, 0.0, 0.5])
    )
    assert np.allclose(f, [100, 50, 1000])
    # r = (0,0,-0.5): r x f = (0.5*50, -0.5*100, 0) ... = (-(-0.5)*50, (-0.5)*100, 0)
    assert np.allclose(m, [25.0, -50.0, 10.0])
