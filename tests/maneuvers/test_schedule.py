"""The input schedule both models follow: the rack's first-order hold, the post sampling, the
driver's sample instants, and typed errors for bad steps and durations."""

import numpy as np
import pytest

import offhighway as oh
from offhighway.errors import InvalidValueError
from offhighway.maneuvers.schedule import input_schedule, post_histories, posts_into, rack_hold


def test_rack_first_order_hold():
    # from 1 mm to 5 mm over a 10 ms period starting at t0 = 0.2 s
    assert rack_hold(0.2, 0.2, 1e-3, 5e-3, 0.01) == pytest.approx((1e-3, 0.4))
    assert rack_hold(0.2025, 0.2, 1e-3, 5e-3, 0.01) == pytest.approx((2e-3, 0.4))
    assert rack_hold(0.21, 0.2, 1e-3, 5e-3, 0.01) == pytest.approx((5e-3, 0.4))  # the period's end
    assert rack_hold(0.3, 0.2, 1e-3, 5e-3, 0.01) == pytest.approx((5e-3, 0.0))  # held after it
    assert rack_hold(0.1, 0.2, 1e-3, 5e-3, 0.01)[0] == pytest.approx(1e-3)  # before the sample


def test_posts_linear_between_samples_and_held_after():
    # four post lifts [m] and the chassis load [N]
    posts = np.array([[0.0, 0.0, 0.0, 0.0, 0.0], [0.01, -0.01, 0.0, 0.002, -600.0]])
    out = np.zeros(9)
    posts_into(2.5e-4, posts, 5e-4, out, 0, 4, 8)
    assert out[:4] == pytest.approx([0.005, -0.005, 0.0, 0.001])
    assert out[4:8] == pytest.approx([20.0, -20.0, 0.0, 4.0])  # m/s
    assert out[8] == pytest.approx(-300.0)
    posts_into(1.0, posts, 5e-4, out, 0, 4, 8)
    assert out[:4] == pytest.approx(posts[1, :4]) and not out[4:8].any() and out[8] == -600.0


def test_the_load_step_is_sampled_with_the_posts():
    veh = oh.load_vehicle()
    man = oh.maneuvers.standard("load-step", veh)
    s = input_schedule(man, 1e-2)
    t = np.arange(s.posts.shape[0]) * s.posts_dt
    w = man.load.mass * veh.geometry["g"]
    assert s.posts.shape[1] == 5 and not s.posts[:, :4].any()
    # off before t_on, the full weight (down) between the ramps, off again after t_off + ramp
    assert np.all(s.posts[t < man.load.t_on, 4] == 0.0)
    on = (t > man.load.t_on + man.load.ramp) & (t < man.load.t_off)
    assert np.allclose(s.posts[on, 4], -w)
    assert np.all(s.posts[t > man.load.t_off + man.load.ramp, 4] == 0.0)


def test_schedule_of_the_comfort_bench_and_errors():
    veh = oh.load_vehicle()
    man = oh.maneuvers.standard("comfort-bench", veh)
    s = input_schedule(man, 4e-3, duration=1.0)
    assert s.ctrl_every == 2 and s.ctrl_period == pytest.approx(8e-3)  # nearest multiple of 4 ms to 10 ms
    assert s.n_steps == 250 and s.out_every == 1 and s.posts_dt == pytest.approx(5e-4)
    t = np.arange(s.posts.shape[0]) * s.posts_dt
    z, v = post_histories(man.posts, t)
    assert np.allclose(s.posts[:, :4], z) and not s.posts[:, 4].any()
    # the rate is the displacement's derivative (central differences of the sampled lift agree)
    assert np.allclose(np.gradient(z[:, 0], t)[5:-5], v[5:-5, 0], atol=2e-3 * np.max(np.abs(v[:, 0])))
    for bad in (0.0, -1e-3, float("nan"), "10 ms", True):
        with pytest.raises(InvalidValueError, match="step"):
            input_schedule(man, bad)
    with pytest.raises(InvalidValueError, match="duration"):
        input_schedule(man, 1e-2, duration="long")
    with pytest.raises(InvalidValueError, match="method"):
        oh.realtime.RealtimeRun(veh, man, method="rk45")
