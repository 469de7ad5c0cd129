"""The driver's parking brake and the braked comfort bench (both models share the driver)."""

from __future__ import annotations

import numpy as np
import pytest

import offhighway as oh
from offhighway.maneuvers import Driver, driver_step, standard
from offhighway.maneuvers.driver import P_PARK, P_PARKTQ, S_INT


def _driver(**kw):
    return Driver(
        mass=6900.0,
        wheel_radius=0.88,
        max_drive_torque=45e3,
        max_brake_torque=60e3,
        engine_power=116e3,
        wheelbase=2.7,
        stroke=0.1,
        speed=0.0,
        steering=lambda t: 0.0,
        **kw,
    )


def test_parking_brake_holds_with_full_torque_and_no_drive():
    d = _driver(parking_brake=True)
    assert d.p[P_PARK] == 1.0 and d.p[P_PARKTQ] == 60e3  # default: the full brake torque
    for k, v in enumerate((0.0, 0.004, -0.003, 0.02)):
        rack, drive, brake = d.command(0.01 * k, (0.0, 0.0, 0.0, v))
        assert (drive, brake) == (0.0, 60e3)
    assert d.state[S_INT] == 0.0  # integrator held while parked
    # the old law (no parking brake): only the speed controller, a few N m against a creep
    free = _driver()
    torques = [free.command(0.01 * k, (0.0, 0.0, 0.0, 0.004))[1:] for k in range(5)]
    assert all(b < 1e3 and dr < 1e3 for dr, b in torques) and free.p[P_PARK] == 0.0


def test_parking_brake_releases_when_moving_or_asked_to_drive():
    d = _driver(parking_brake=True, parking_brake_torque=20e3)
    assert d.command(0.0, (0, 0, 0, 0.0))[1:] == (0.0, 20e3)
    # rolling faster than the stand speed: the speed controller brakes (not the parking brake)
    _, drive, brake = d.command(0.01, (0, 0, 0, 2.0))
    assert drive == 0.0 and 0.0 < brake < 60e3 and brake != 20e3
    # a target speed > 0 releases it: the controller drives
    p, st = d.p.copy(), np.zeros_like(d.state)
    z = np.zeros(2)
    _, drive, brake = driver_step(p, st, 0.0, 0.0, 0.0, 0.0, 0.0, 3.0, z, z, z, 0.0)
    for t in (0.5, 1.0):
        _, drive, brake = driver_step(p, st, t, 0.0, 0.0, 0.0, 0.0, 3.0, z, z, z, 0.0)
    assert drive > 0.0 and brake == 0.0
    with pytest.raises(oh.errors.InvalidValueError):
        _driver(parking_brake=True, parking_brake_torque=70e3)


def test_comfort_bench_is_braked_by_default_and_free_on_request():
    veh = oh.load_vehicle()
    man = standard("comfort-bench", veh)
    assert man.driver_options["parking_brake"] is True
    tq = man.driver_options["parking_brake_torque"]
    assert 5e3 < tq <= veh.drive.max_brake_torque
    assert "parking brake" in man.description and any("parking brake on" in n for n in man.notes)
    drv = Driver.for_vehicle(veh, man)
    assert drv.p[P_PARK] == 1.0 and drv.p[P_PARKTQ] == tq
    free = standard("comfort-bench", veh, parking_brake=False)
    assert free.driver_options["parking_brake"] is False
    assert Driver.for_vehicle(veh, free).p[P_PARK] == 0.0
    full = standard("comfort-bench", veh, parking_brake_torque=veh.drive.max_brake_torque)
    assert full.driver_options["parking_brake_torque"] == veh.drive.max_brake_torque


def test_rt_bench_holds_on_the_parking_brake():
    """RT model, default step, 10 s bench: the brake is applied all along, no drive, no chatter
    (the held wheels barely turn), and the tractor creeps far less than without the brake."""
    veh = oh.load_vehicle()
    held = oh.simulate(veh, standard("comfort-bench", veh, duration=10.0), model="rt")
    free = oh.simulate(veh, standard("comfort-bench", veh, duration=10.0, parking_brake=False), model="rt")
    tq = standard("comfort-bench", veh).driver_options["parking_brake_torque"]
    assert np.all(held["driver.brake_torque"] == tq) and np.all(held["driver.drive_torque"] == 0.0)
    assert free["driver.brake_torque"].max() < 1e3  # the old free-rolling bench
    for res in (held, free):
        assert np.all(np.isfinite(res["chassis.az"]))
    assert np.abs(held["wheel_fl.omega"]).max() < 0.15 and np.abs(held["wheel_rl.omega"]).max() < 0.15
    creep_held = abs(held["chassis.x"][-1] - held["chassis.x"][0])
    creep_free = abs(free["chassis.x"][-1] - free["chassis.x"][0])
    assert creep_held < 0.3 * creep_free and creep_held < 0.005  # 3.3 mm vs 17.2 mm


def test_mb_bench_holds_on_the_parking_brake():
    """Multibody model, 3 s bench (the same driver): brake applied throughout, the wheels held."""
    pytest.importorskip("exudyn")
    from offhighway.multibody import simulate_mb

    veh = oh.load_vehicle()
    man = standard("comfort-bench", veh, duration=3.0)
    res = simulate_mb(veh, man)
    tq = man.driver_options["parking_brake_torque"]
    assert np.all(res["driver.brake_torque"] == tq) and np.all(res["driver.drive_torque"] == 0.0)
    assert np.all(np.isfinite(res["chassis.az"]))
    assert np.abs(res["wheel_fl.omega"]).max() < 0.15 and np.abs(res["wheel_rl.omega"]).max() < 0.15
    assert abs(res["chassis.x"][-1] - res["chassis.x"][0]) < 0.005
