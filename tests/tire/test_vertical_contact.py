"""Vertical model, rolling radii and the two road contact models (on tiny test roads)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from offhighway.road.base import FlatRoad
from offhighway.tire import Tire, load_tire

from .helpers import FEDA, FRONT, REAR, CleatRoad, PlaneRoad, StepRoad, ref_tir


def test_linear_static_deflection_and_loaded_radius():
    t = Tire.from_tir(FRONT)
    assert t.static_deflection(13500.0) == pytest.approx(13500.0 / 380000.0, rel=1e-12)
    assert float(t.loaded_radius(13500.0)) == pytest.approx(0.685 - 13500.0 / 380000.0, rel=1e-12)
    assert float(t.vertical_force(0.02)) == pytest.approx(380000 * 0.02)
    assert float(t.vertical_force(0.02, 0.1)) == pytest.approx(380000 * 0.02 + 2500 * 0.1)
    # lift-off: no force; the damper never pulls the wheel down
    assert float(t.vertical_force(-0.01, -1.0)) == 0.0
    assert float(t.vertical_force(0.001, -10.0)) == 0.0


def test_load_curve_and_bottoming_curve():
    t = Tire.from_tir(ref_tir(FEDA))
    assert t.static_deflection(21124.160) == pytest.approx(0.040, abs=1e-9)  # a table point
    mid = 0.5 * (21124.160 + 24269.190)  # linear between rows
    assert t.static_deflection(mid) == pytest.approx(0.0425, abs=1e-9)
    assert float(t.vertical_force(0.0325)) == pytest.approx(0.5 * (15013.540 + 18030.227))
    # beyond the table: last slope, plus the bottoming curve once past 0.10546 m
    slope = (54758.000 - 52776.807) / 0.005
    bott = 563080.0 / (0.30546 - 0.10546)
    rho = 0.2
    assert float(t.vertical_force(rho)) == pytest.approx(54758.0 + slope * (rho - 0.1) + bott * (rho - 0.10546))
    assert t.vertical_stiffness == pytest.approx(5.6519e5)  # VERTICAL_STIFFNESS still given


def test_effective_rolling_radius_limits():
    for path in (FRONT, REAR):
        t = Tire.from_tir(path)
        c = t.params
        R0, B, D, F = c["UNLOADED_RADIUS"], c["BREFF"], c["DREFF"], c["FREFF"]
        rho0 = c["FNOMIN"] / t.tir.get("VERTICAL_STIFFNESS")
        assert float(t.effective_rolling_radius(deflection=0.0)) == pytest.approx(R0)
        h = 1e-8
        slope0 = (float(t.effective_rolling_radius(deflection=h)) - R0) / h
        assert slope0 == pytest.approx(-(B * D + F), rel=1e-5)
        big = 50 * rho0
        slope_inf = (
            float(t.effective_rolling_radius(deflection=big + 1e-4)) - float(t.effective_rolling_radius(deflection=big))
        ) / 1e-4
        assert slope_inf == pytest.approx(-F, abs=2 * D / (B * 50**2))  # D B/(1+B^2 rd^2) -> D/(B rd^2)
        re_nom = float(t.effective_rolling_radius(fz=c["FNOMIN"]))
        assert re_nom == pytest.approx(R0 - rho0 * (D * math.atan(B) + F), rel=1e-12)
        assert float(t.loaded_radius(c["FNOMIN"])) < re_nom < R0


def test_point_contact_flat_and_inclined():
    t = Tire.from_tir(FRONT, contact="point")
    R0 = t.unloaded_radius
    c = t.contact(FlatRoad(0.1), [2.0, 1.0, 0.1 + R0 - 0.03], [0.0, 1.0, 0.0])
    assert c.in_contact and c.deflection == pytest.approx(0.03) and c.camber == pytest.approx(0.0)
    np.testing.assert_allclose(c.point, [2.0, 1.0, 0.1], atol=1e-12)
    np.testing.assert_allclose(c.x_dir, [1, 0, 0], atol=1e-12)
    # tilted wheel: camber = asin(spin_axis . n)
    g = 0.05
    c = t.contact(FlatRoad(), [0, 0, 0.6], [0.0, math.cos(g), math.sin(g)])
    assert c.camber == pytest.approx(g)
    assert c.loaded_radius == pytest.approx(0.6 / math.cos(g))
    # inclined plane z = s x: distance along the plane normal
    s = 0.1
    road = PlaneRoad(sx=s)
    xc, zc = 1.0, 0.75
    c = t.contact(road, [xc, 0.0, zc], [0.0, 1.0, 0.0])
    np.testing.assert_allclose(c.normal, np.array([-s, 0, 1]) / math.hypot(1, s), atol=1e-9)
    assert c.loaded_radius == pytest.approx((zc - s * xc) / math.hypot(1, s), rel=1e-9)
    # lifted off
    c = t.contact(FlatRoad(), [0, 0, R0 + 0.01], [0, 1, 0])
    assert not c.in_contact and float(t.vertical_force(c.deflection)) == 0.0


def test_enveloping_equals_point_on_flat_and_follows_slopes():
    t = Tire.from_tir(REAR, contact="enveloping")
    assert t.contact_model == "enveloping"
    center = [0.3, 0.2, 0.925 - 0.04]
    a, b = t.contact(FlatRoad(), center, [0, 1, 0], model="point"), t.contact(FlatRoad(), center, [0, 1, 0])
    assert b.model == "enveloping" and b.deflection == pytest.approx(a.deflection, abs=1e-12)
    s = 0.05
    c = t.contact(PlaneRoad(sx=s), center, [0, 1, 0])
    assert c.slope == pytest.approx(s, rel=1e-6)  # both cams shift by the same amount
    assert abs(c.road_height - s * center[0]) < 2e-3


def _sweep(tire, road, xs, zc, model):
    return np.array(
        [tire.contact(road, [x, 0.0, zc], [0, 1, 0], model=model, deflection_hint=0.04).road_height for x in xs]
    )


def test_step_point_jumps_enveloping_ramps():
    t = Tire.from_tir(FRONT)
    H = 0.05
    road = StepRoad(H)
    xs = np.arange(-0.8, 0.8, 0.002)
    zc = t.unloaded_radius - 0.03
    wp = _sweep(t, road, xs, zc, "point")
    we = _sweep(t, road, xs, zc, "enveloping")
    assert np.max(np.diff(wp)) == pytest.approx(H)  # a jump of the full step
    assert np.max(np.diff(we)) < 0.1 * H  # smooth ramp
    assert np.all(np.diff(we) >= -1e-12)  # monotone
    assert we[0] == pytest.approx(0.0, abs=1e-12) and we[-1] == pytest.approx(H, abs=1e-12)
    # centre over the edge: front cam on the upper level, rear cam resting on the edge (hand geometry)
    R0, rho = t.unloaded_radius, 0.04
    d = 0.8 * math.sqrt(2 * R0 * rho - rho**2)  # half the tandem base, ELLIPS_SHIFT * a
    ae, be, ce = R0, R0, 1.8
    zr = max(0.0, H - be * (1 - (1 - (d / ae) ** ce) ** (1 / ce)))
    w0 = t.contact(road, [0.0, 0.0, zc], [0, 1, 0], model="enveloping", deflection_hint=rho).road_height
    assert w0 == pytest.approx(0.5 * (H + zr), abs=2e-4)
    rising = xs[(we > 0.02 * H) & (we < 0.98 * H)]
    assert rising.max() - rising.min() > 0.1  # spread over a good part of the contact


def test_cleat_is_swallowed_by_enveloping_contact():
    t = Tire.from_tir(FRONT)
    H, L = 0.02, 0.02
    road = CleatRoad(H, L)
    xs = np.arange(-0.8, 0.8, 0.002)
    zc = t.unloaded_radius - 0.03
    wp = _sweep(t, road, xs, zc, "point")
    we = _sweep(t, road, xs, zc, "enveloping")
    assert wp.max() == pytest.approx(H)
    assert we.max() < 0.75 * H  # lower than the cleat
    wide = xs[we > 0.01 * H]
    assert wide.max() - wide.min() > 5 * L  # and longer
    assert abs(np.trapezoid(wp, xs) - H * L) < 0.2 * H * L


def test_contact_model_switch_per_tyre():
    shared = load_tire(FRONT)
    assert load_tire(str(FRONT)) is shared  # cached by path
    assert shared.contact_model == "enveloping"  # the bundled file's CONTACT_MODEL
    pt = shared.with_contact("point")
    assert pt.contact_model == "point" and shared.contact_model == "enveloping"
    with pytest.raises(ValueError):
        shared.with_contact("magic")


def test_vehicle_tire_uses_load_tire():
    from offhighway.vehicle.loader import load_vehicle

    veh = load_vehicle()
    front, rear = veh.tire("front"), veh.tire("rear")
    assert front.fnomin == 13500 and rear.fnomin == 20500
    assert front is veh.tire("front")
