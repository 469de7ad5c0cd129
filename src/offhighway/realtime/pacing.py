"""Real-time mode: the fixed-step loop paced to the wall clock, for model-in-the-loop use.

Each step runs the same compiled :func:`~offhighway.realtime.stepper.advance` as an offline run
(so the results are bit-equal to :func:`~offhighway.realtime.simulate_rt`), then waits until the
step's deadline ``t_start + (k + 1) h / speedup``.  An optional ``on_step(t, outputs_row)``
callback sees each output sample (e.g. to exchange signals with hardware or another process).
Reported: per-step compute time (mean, p99, worst) and the overruns -- steps whose compute
finished after their deadline.
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np

from ..errors import InvalidValueError
from ..maneuvers.setup import make_driver
from .model import N_OUT
from .simulate import (DEFAULT_METHOD, DEFAULT_STEP, StepDivergedError, _set_speed, prepare, result_from,
                       run_inputs, static_state)
from .stepper import METHODS, STATUS_DIVERGED, STATUS_OK, advance, new_work


@dataclass
class PacingStats:
    """Timing of a paced run [s]."""

    steps: int
    step: float
    compute_mean: float
    compute_p99: float
    compute_max: float
    overruns: int
    wall_total: float

    def to_dict(self) -> dict:
        return dict(self.__dict__)


def run_paced(vehicle, maneuver, *, method: str = DEFAULT_METHOD, step: float = DEFAULT_STEP,
              duration: float | None = None, speedup: float = 1.0, on_step=None, setup=None):
    """Run ``maneuver`` paced to the wall clock (``speedup`` > 1 runs faster than real time).

    Returns ``(Result, PacingStats)``; outputs every step."""
    inp = run_inputs(maneuver, step, method, duration, step)
    if not (speedup > 0 and math.isfinite(speedup)):
        raise InvalidValueError("<argument>", "speedup", speedup, "must be > 0")
    setup = prepare(vehicle, maneuver) if setup is None else setup
    p = setup.p.copy()
    n_steps, ctrl_every = inp.n_steps, inp.ctrl_every
    v_target, rack_open, posts = inp.v_target, inp.rack_open, inp.posts
    driver = make_driver(vehicle, maneuver, kc=setup.kc)
    driver.reset()
    x = static_state(setup, *maneuver.start)
    _set_speed(x, setup, maneuver.initial_speed)
    mid = METHODS[method][0]
    row = np.zeros(N_OUT)
    aux = np.zeros(8)
    outs = np.zeros((n_steps, N_OUT))
    compute = np.zeros(n_steps)
    kb, ws = new_work()
    xn = np.empty_like(x)
    # compile (and warm) outside the paced loop
    advance(0, x.copy(), xn, p.copy(), step, mid, ctrl_every, True, row, aux, driver.p, driver.state.copy(),
            driver._px, driver._py, driver._ps, v_target, rack_open, posts, inp.posts_dt, kb, ws)
    overruns = 0
    t_start = time.perf_counter()
    for k in range(n_steps):
        c0 = time.perf_counter()
        st = advance(k, x, xn, p, step, mid, ctrl_every, True, row, aux, driver.p, driver.state, driver._px,
                     driver._py, driver._ps, v_target, rack_open, posts, inp.posts_dt, kb, ws)
        outs[k] = row
        if on_step is not None:
            on_step(k * step, row)
        c1 = time.perf_counter()
        compute[k] = c1 - c0
        if st == STATUS_DIVERGED:
            raise StepDivergedError(k * step, step, method, xn)
        if st != STATUS_OK:
            raise InvalidValueError(maneuver.name, "road", k * step, "a wheel left the road grid")
        x, xn = xn, x
        deadline = t_start + (k + 1) * step / speedup
        now = time.perf_counter()
        if now > deadline:
            overruns += 1
        else:
            while True:               # sleep most of the wait, spin the last ~0.2 ms
                left = deadline - time.perf_counter()
                if left <= 0:
                    break
                if left > 3e-4:
                    time.sleep(left - 2e-4)
    wall = time.perf_counter() - t_start
    times = np.arange(n_steps) * step
    stats = PacingStats(n_steps, step, float(compute.mean()), float(np.percentile(compute, 99)),
                        float(compute.max()), overruns, wall)
    res = result_from(outs, times, inp, {"model": "rt", "maneuver": maneuver.name, "method": method, "step": step,
                                         "paced": True, "speedup": speedup, "pacing": stats.to_dict()})
    return res, stats
