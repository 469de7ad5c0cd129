"""The real-time model's solver: compiled == uncompiled, batch == single, paced == offline,
divergence raised, and the default method/step against a 0.1 ms RK4 run."""

import json
import os
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

import offhighway as oh
from offhighway.errors import InvalidValueError
from offhighway.realtime import (
    DEFAULT_METHOD,
    DEFAULT_STEP,
    StepDivergedError,
    prepare,
    run_paced,
    simulate_batch,
    simulate_rt,
)

ROOT = Path(__file__).resolve().parents[2]

SCRIPT = """
import json, sys, numpy as np
import offhighway as oh, offhighway.realtime
veh = oh.load_vehicle()
man = oh.maneuvers.standard("bump", veh, x_bump=1.0)
r = oh.realtime.simulate_rt(veh, man, method="rk4", step=2e-3, duration=0.4)
json.dump({c: r[c].tolist() for c in ("chassis.z", "chassis.pitch", "tire_fl.fz", "tire_fl.fx", "susp_fl.travel",
                                       "wheel_fl.omega")}, sys.stdout)
"""


def test_compiled_and_uncompiled_loops_agree(tractor):
    """NUMBA_DISABLE_JIT=1 runs the same plain-Python source; results agree to rounding (the
    compiled kernels contract a*b+c into fused multiply-adds)."""
    runs = {}
    for flag in ("0", "1"):
        env = dict(os.environ, NUMBA_DISABLE_JIT=flag, PYTHONPATH=str(ROOT / "src"))
        out = subprocess.run(
            [sys.executable, "-c", SCRIPT], capture_output=True, text=True, env=env, timeout=600, cwd=ROOT
        )
        assert out.returncode == 0, out.stderr[-2000:]
        runs[flag] = json.loads(out.stdout)
    for name, a in runs["0"].items():
        a, b = np.array(a), np.array(runs["1"][name])
        scale = max(np.max(np.abs(b)), 1e-12)
        assert np.max(np.abs(a - b)) <= 1e-9 * scale, name


def test_batch_variants_are_bit_equal_to_single_runs(tractor):
    man = oh.maneuvers.standard("bump", tractor, x_bump=1.0)
    variants = [{}, {"front_suspension.spring.rate": 2.0e5, "masses.m_sp": 4700.0}, {"tire.front.LMUY": 0.7}]
    batch = simulate_batch(tractor, man, variants, duration=1.0)
    for changes, res in zip(variants, batch):
        single = simulate_rt(tractor.with_changes(changes), man, duration=1.0)
        for name in single.names():
            assert np.array_equal(single[name], res[name]), (changes, name)
    # the variants differ where they should
    assert not np.array_equal(batch[0]["susp_fl.travel"], batch[1]["susp_fl.travel"])
    with pytest.raises(InvalidValueError, match="masses.m_spp"):
        simulate_batch(tractor, man, [{"masses.m_spp": 1.0}], duration=0.1)


def test_the_default_spins_a_short_cycle_and_sleeps_a_long_one():
    from offhighway.realtime.pacing import SPIN_PERIOD_S, SPIN_S, spin_window

    assert spin_window(1e-3, None) == 1e-3 and spin_window(SPIN_PERIOD_S, None) == SPIN_PERIOD_S
    assert spin_window(1e-2, None) == SPIN_S and spin_window(1e-3, False) == SPIN_S
    assert spin_window(1e-2, True) == 1e-2


@pytest.mark.parametrize("spin", [False, True])
def test_paced_run_equals_offline_run(tractor, spin):
    """Sleeping or spinning through the waits, the paced run steps exactly as the offline run."""
    man = oh.maneuvers.standard("bump", tractor, x_bump=1.0)
    setup = prepare(tractor, man)
    res, stats = run_paced(tractor, man, duration=0.2, speedup=4.0, setup=setup, spin=spin)
    off = simulate_rt(tractor, man, duration=0.2, setup=setup)
    n = res.t.size
    for name in ("chassis.z", "tire_fl.fz", "susp_fl.travel"):
        assert np.array_equal(res[name], off[name][:n])
    assert stats.steps == n and stats.compute_max >= stats.compute_mean > 0
    # paced: the run took at least its simulated time over the speed-up
    assert stats.wall_total >= n * stats.step / 4.0


def test_paced_run_counts_overruns(tractor):
    """Steps whose callback outlasts the step period (0.01 s / speedup 4 = 2.5 ms) are overruns:
    a 6 ms sleep on steps 3, 7 and 11 forces at least those three; with the sleep on every step,
    every step overruns.  (Other steps may overrun on a busy machine, so the first count is a lower bound.)"""
    man = oh.maneuvers.standard("bump", tractor, x_bump=1.0)
    setup = prepare(tractor, man)
    slow = {3, 7, 11}
    k = iter(range(10**6))

    def some_slow(t, row):
        if next(k) in slow:
            time.sleep(6e-3)

    _, stats = run_paced(tractor, man, duration=0.2, speedup=4.0, setup=setup, on_step=some_slow)
    assert len(slow) <= stats.overruns <= stats.steps
    assert stats.compute_max >= 6e-3
    _, stats = run_paced(tractor, man, duration=0.1, speedup=4.0, setup=setup, on_step=lambda t, row: time.sleep(6e-3))
    assert stats.overruns == stats.steps


def test_divergence_is_raised_with_time_step_and_state(tractor):
    man = oh.maneuvers.standard("bump", tractor)
    # RK3 at 60 ms: the tyres' spin/slip mode (at the static load, not a wheel unloading on the
    # bump: the stepper holds those relaxation rates within the step, see realtime/integrators.py)
    with pytest.raises(StepDivergedError) as info:
        simulate_rt(tractor, man, method="rk3", step=6e-2)
    err = info.value
    assert err.step == 6e-2 and 0 < err.time < man.duration
    assert "tyre longitudinal relaxation" in err.state  # the spin/slip mode (docs/stability.md)
    assert "diverged" in str(err) and "step 0.06" in str(err) and err.state in str(err)


@pytest.mark.slow
@pytest.mark.parametrize(
    "name, duration", [("bump", 6.0), ("iso5008-smooth", 8.0), ("iso5008-rough", 8.0), ("moose", 6.0)]
)
def test_default_method_within_half_percent_of_fine_rk4(tractor, name, duration):
    from offhighway.channels import VALIDATION_CHANNELS

    man = oh.maneuvers.standard(name, tractor)
    setup = prepare(tractor, man)
    dflt = simulate_rt(tractor, man, method=DEFAULT_METHOD, step=DEFAULT_STEP, duration=duration, setup=setup)
    # the reference sampled at the default run's output times: the comparison sees the integration
    # error, not the linear interpolation between a coarser run's samples
    fine = simulate_rt(
        tractor,
        man,
        method="rk4",
        step=1e-4,
        duration=duration,
        setup=setup,
        output_period=float(dflt.t[1] - dflt.t[0]),
    )
    assert np.allclose(fine.t, dflt.t)
    for ch in VALIDATION_CHANNELS:
        ref = fine[ch]
        if np.ptp(ref) < 1e-9:
            continue
        err = 100 * np.sqrt(np.mean((dflt[ch] - ref) ** 2)) / np.ptp(ref)
        assert err < 0.5, (name, ch, err)


def test_observed_order_of_the_fixed_step_methods(tractor):
    """Halving the step divides the error by 2^p: Heun p = 2, RK3 (Kutta) p = 3 -- the methods'
    theoretical orders, measured on the tractor's free response after the start (0.6 s of the bump
    maneuver, before the bump) against RK4 at 1/16 of the finest step.  The steps divide the 10 ms
    driver period, so the driver's held torques switch on step boundaries and keep the order."""
    man = oh.maneuvers.standard("bump", tractor)
    setup = prepare(tractor, man)
    T = 0.6

    def final(method, h):
        r = simulate_rt(tractor, man, method=method, step=h, duration=T, setup=setup, output_period=0.1)
        assert abs(r.t[-1] - T) < 1e-9
        return r.states[-1], r.states

    xr, states = final("rk4", 1.25e-3 / 16)
    # relative to each state's range; a state the straight run does not excite (roll, roll rate,
    # lateral: ranges of 1e-14, rounding) is scaled by the floor, else its rounding noise divided
    # by its own range would set the error
    scale = np.maximum(np.ptp(states, axis=0), 1e-6)
    errs = {}
    for method in ("heun", "rk3"):
        errs[method] = [np.max(np.abs(final(method, h)[0] - xr) / scale) for h in (5e-3, 2.5e-3, 1.25e-3)]
    for method, p in (("heun", 2), ("rk3", 3)):
        e = errs[method]
        orders = [np.log2(e[i] / e[i + 1]) for i in range(2)]
        assert all(abs(o - p) < 0.2 for o in orders), (method, orders)
    assert np.max(np.abs(final("rk4", 5e-3)[0] - xr) / scale) < 0.1 * errs["rk3"][0]
