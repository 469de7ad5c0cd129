"""The road each axle's tyres see: the tandem-cam effective road on a grid (enveloping tyres)
against its hand geometry and against the tyre package's own per-point enveloping contact."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import offhighway as oh
from offhighway.road.grid import RoadGrid, contact_layers, sample_road
from offhighway.wheel.tire_on_road import vehicle_contact_layers
from offhighway.road import bump
from offhighway.road.base import Road
from offhighway.tire import load_tire
from offhighway.tire.contact import contact_half_length, enveloped_profile

FRONT = Path(__file__).resolve().parents[2] / "src" / "offhighway" / "data" / "tires" / "front_540_65R28.tir"


class StepRoad(Road):
    """z = 0 for x < 0, z = H for x >= 0."""

    name = "step"

    def __init__(self, H):
        super().__init__()
        self.H = H

    def _height(self, x, y):
        return np.where(x >= 0.0, self.H, 0.0)


R0, A = 0.685, 0.2  # cam size and contact half length of the hand checks [m]
DX = 0.01


def _cam_on_step(y, x_step, H, ae, be, ce):
    """Height of one cam centred at ``y`` resting on a step of height H at ``x_step`` (hand geometry:
    the cam's lower boundary touches the step's upper corner, or the cam sits on either level)."""
    if y >= x_step:
        return H
    u = (x_step - y) / ae
    if u >= 1.0:
        return 0.0
    return max(0.0, H - be * (1.0 - (1.0 - u**ce) ** (1.0 / ce)))


def test_flat_and_inclined_profiles_keep_their_slope():
    xs = np.arange(0.0, 6.0, DX)
    flat = np.zeros((xs.size, 3))
    assert np.array_equal(enveloped_profile(flat, DX, R0, A), flat)
    s = 0.04
    ramp = (s * xs)[:, None] * np.ones(3)
    env = enveloped_profile(ramp, DX, R0, A)
    inner = slice(int(1.5 / DX), int(4.5 / DX))  # away from the held ends
    lift = env[inner] - ramp[inner]
    assert np.ptp(lift) < 1e-12  # a constant lift: the slope is kept
    assert 0.0 <= lift[0, 0] < 2e-3  # of second order in the slope


def test_step_is_the_mean_of_two_cams_by_hand():
    H, x_step = 0.05, 3.0
    xs = np.arange(0.0, 6.0, DX)
    z = np.where(xs >= x_step - 1e-9, H, 0.0)[:, None]
    env = enveloped_profile(z, DX, R0, A)[:, 0]
    d = round(0.8 * A / DX) * DX  # half the tandem base, on the samples
    hand = np.array(
        [0.5 * (_cam_on_step(x + d, x_step, H, R0, R0, 1.8) + _cam_on_step(x - d, x_step, H, R0, R0, 1.8)) for x in xs]
    )
    assert np.max(np.abs(env - hand)) < 1e-12
    assert np.all(np.diff(env) >= 0.0) and env[0] == 0.0 and env[-1] == H
    rising = xs[(env > 0.02 * H) & (env < 0.98 * H)]
    assert rising.max() - rising.min() > 2 * d  # a ramp at least the tandem base long


def test_grid_layer_equals_the_tyre_packages_enveloping_contact_on_a_bump():
    tire = load_tire(FRONT)
    assert tire.contact_model == "enveloping"
    road = bump(side="left", shape="half-sine", height=0.08, length=0.5, width=0.6, x0=2.0, track=2.0)
    grid = sample_road(road, 0.0, 5.0, -0.5, 1.5, dx=0.005, dy=0.05)
    fz = 13_500.0
    rho = float(tire.static_deflection(fz))
    layers = contact_layers(grid, tire, tire.with_contact("point"), fz, fz)
    assert np.array_equal(layers[1], grid.z)  # the point-contact axle sees the road
    j = int(round((1.0 - grid.y0) / grid.dy))  # the left wheel's track, y = 1 m
    for x in (1.6, 1.8, 2.0, 2.1, 2.25, 2.5, 2.7, 2.9):
        i = int(round((x - grid.x0) / grid.dx))
        c = tire.contact(road, [x, 1.0, R0], [0.0, 1.0, 0.0], deflection_hint=rho)
        assert layers[0][i, j] == pytest.approx(c.road_height, abs=1.5e-3), x
    assert layers[0][:, j].max() < 0.08  # lower than the bump: the tyre bridges it
    wide = np.flatnonzero(layers[0][:, j] > 1e-4)
    assert (wide[-1] - wide[0]) * grid.dx > 1.5 * 0.5  # and longer


def test_vehicle_layers_use_the_static_loads_and_leave_a_flat_grid_alone():
    veh = oh.load_vehicle()
    flat = RoadGrid(-10.0, 1.0, -5.0, 1.0, np.zeros((40, 11)), 1.0, "flat")
    assert np.array_equal(vehicle_contact_layers(veh, flat), np.zeros((2, 40, 11)))
    step = sample_road(StepRoad(0.05), -3.0, 3.0, -1.0, 1.0, dx=DX, dy=0.5)
    layers = vehicle_contact_layers(veh, step)
    eq = oh.equilibrium(veh).refined
    for k, (axle, key) in enumerate((("front", "Fz_tire_f"), ("rear", "Fz_tire_r_refined"))):
        t = veh.tire(axle)
        a = contact_half_length(float(t.static_deflection(eq[key])), t.unloaded_radius)
        want = enveloped_profile(step.z, DX, t.unloaded_radius, a)
        assert np.array_equal(layers[k], want)
    assert not np.array_equal(layers[0], layers[1])  # different tyres, different roads


def test_bad_cam_inputs_raise_a_typed_error():
    from offhighway.errors import InvalidValueError

    with pytest.raises(InvalidValueError, match="dx"):
        enveloped_profile(np.zeros((5, 2)), -0.01, R0, A)
    with pytest.raises(InvalidValueError, match="half_length"):
        enveloped_profile(np.zeros((5, 2)), DX, R0, float("nan"))
