"""The real-time run's host-input mode: the same compiled step driven by a host's inputs."""

from __future__ import annotations

import numpy as np
import pytest

import offhighway as oh
from offhighway.errors import InvalidValueError
from offhighway.realtime import RealtimeRun, prepare


@pytest.fixture(scope="module")
def bump(tractor):
    man = oh.maneuvers.standard("bump", tractor, x_bump=1.0, duration=1.0)
    return man, prepare(tractor, man)


@pytest.fixture(scope="module")
def moose(tractor):
    man = oh.maneuvers.standard("moose", tractor, duration=7.5)  # the lane change starts at 6 s
    return man, prepare(tractor, man)


def test_host_run_fed_the_drivers_commands_is_bit_equal(tractor, moose):
    """At each driver sample (every ``ctrl_every`` steps) the host gives the driver's own commands,
    held over the driver period, and nothing between: on a steering maneuver (the rack moving by
    a first-order hold from sample to sample) every output row and the final state equal the
    driven run's, bit for bit through the stepping path, and to rounding through the lean path
    (one compiled call per driver period, its own compiled copy of the right-hand side)."""
    man, setup = moose
    driven = RealtimeRun(tractor, man, setup=setup, output_period=man.duration)
    host = RealtimeRun(tractor, man, setup=setup, inputs="host")
    every, period = driven.schedule.ctrl_every, driven.schedule.ctrl_period
    rows_d, rows_h, racks = [], [], []
    for k in range(driven.n_steps):
        rows_d.append(driven.step())
        if k % every == 0:
            cmd = driven.driver_inputs()
            racks.append(cmd[0])
            host.set_host_inputs(*cmd, hold=period)
        rows_h.append(host.step())
    assert np.ptp(racks) > 0.01  # the rack does move: the holds are exercised
    assert np.array_equal(np.array(rows_d), np.array(rows_h))
    assert np.array_equal(driven.x, host.x)
    # the lean path: one compiled call per driver period (the inputs, ``every`` steps, the outputs)
    lean = RealtimeRun(tractor, man, setup=setup, inputs="host")
    again = RealtimeRun(tractor, man, setup=setup, output_period=man.duration)
    n = driven.n_steps - driven.n_steps % every
    for k in range(0, n, every):
        again.step()
        u = lean.host_vector(*again.driver_inputs(), hold=period)
        again.step_n(every - 1)
        lean.host_step(u, every)
        # one compiled call per period is its own copy of the right-hand side: equal to rounding
        np.testing.assert_allclose(lean.x, again.x, rtol=1e-9, atol=1e-12, err_msg=str(k))
    np.testing.assert_allclose(lean.x, again.x, rtol=1e-9, atol=1e-12)


def test_host_road_heights_lift_the_wheels(tractor, bump):
    """A road height under the front-left wheel (the posts' mechanism) loads its tyre and lifts it,
    reached by the first-order hold over ``hold``; zeros leave the run as on the bare road."""
    man, setup = bump
    flat, raised = (RealtimeRun(tractor, man, setup=setup, inputs="host") for _ in range(2))
    for run, road in ((flat, None), (raised, [0.02, 0.0, 0.0, 0.0])):
        run.set_host_inputs(0.0, 0.0, 0.0, road if road is None else [0.0] * 4)
        run.step_n(1)
        run.set_host_inputs(0.0, 0.0, 0.0, road, hold=0.1)
        run.step_n(20)
    a, b = flat.outputs(), raised.outputs()
    from offhighway.realtime.outputs import COLUMN

    assert b[COLUMN["wheel_fl.center.z"]] > a[COLUMN["wheel_fl.center.z"]] + 0.01
    assert b[COLUMN["tire_fl.fz"]] > a[COLUMN["tire_fl.fz"]]


@pytest.mark.parametrize(
    "kw, field",
    [
        ({"rack": 0.5}, "rack"),
        ({"rack": float("nan")}, "rack"),
        ({"brake": -1.0}, "brake"),
        ({"drive": float("inf")}, "drive"),
        ({"road": [0.0, 2.0, 0.0, 0.0]}, "road.fr"),
        ({"road": [0.0]}, "road"),
        ({"hold": 1e-6}, "hold"),
        ({"drive": "x"}, "drive"),
    ],
)
def test_bad_host_inputs_are_typed_errors(tractor, bump, kw, field):
    man, setup = bump
    run = RealtimeRun(tractor, man, setup=setup, inputs="host")
    with pytest.raises(InvalidValueError) as info:
        run.set_host_inputs(**kw)
    assert info.value.field == field


def test_host_inputs_need_the_host_mode(tractor, bump):
    man, setup = bump
    with pytest.raises(InvalidValueError, match="inputs"):
        RealtimeRun(tractor, man, setup=setup).set_host_inputs(0.0)
    with pytest.raises(InvalidValueError, match="inputs"):
        RealtimeRun(tractor, man, setup=setup, inputs="hosted")


def test_steering_gain_and_stroke(tractor, bump):
    man, setup = bump
    run = RealtimeRun(tractor, man, setup=setup, inputs="host")
    from offhighway.maneuvers.setup import rack_per_rad

    assert run.rack_per_rad == pytest.approx(rack_per_rad(tractor, setup.kc))
    assert run.rack_stroke == tractor.steering.stroke
