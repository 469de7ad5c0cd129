"""Real-time mode: the fixed-step loop paced to the wall clock, for model-in-the-loop use.

Each step is :func:`~offhighway.realtime.stepper.step_into` -- the same compiled step, guards
included, as an offline run (so the results are bit-equal to
:func:`~offhighway.realtime.simulate_rt`), its outputs written straight into their row -- then a
wait until the step's deadline ``t_start + (k + 1) h / speedup`` (a sleep on the monotonic clock,
then a spin over the last :data:`SPIN_S` -- or a spin through the whole wait with ``spin=True``,
the default for a wall-clock period of :data:`SPIN_PERIOD_S` or less --, during which the compiled loop evaluates the model once into scratch buffers,
:data:`WARM_S` before the deadline, to have it in the caches).  Without a callback the whole
loop -- steps, clock reads, waits -- is one compiled call (Linux: the C library's
``clock_gettime`` and ``clock_nanosleep``), so no Python runs between the steps; with an ``on_step(t, outputs_row)``
callback, which sees each output sample (e.g. to exchange signals with hardware or another
process), the loop runs in Python around one compiled call per step.  Reported: per-step compute
time (from the end of the previous wait to the end of the step and its callback: mean, p99,
worst) and the overruns -- steps whose compute finished after their deadline.
"""

from __future__ import annotations

import ctypes
import math
import time
from dataclasses import dataclass

import numpy as np

from .._numba import njit
from ..errors import InvalidValueError
from ..vehicle.provenance import run_provenance
from .run import DEFAULT_METHOD, DEFAULT_STEP, RealtimeRun, result_from
from .model import N_WS, evaluate_into
from .outputs import N_OUT
from .stepper import A_H, A_P, A_X, STATUS_OK, step_into

#: the last part of each wait is spun on the clock, not slept (a sleeping thread wakes ~50 us late)
SPIN_S = 2e-4
#: ``spin=None`` spins through the whole wait when the period is at most this [s]: a cycle of a
#: millisecond or two (a hardware-in-the-loop rate) is too short to sleep through -- the machine
#: coming back from the sleep costs the next step tens of microseconds
SPIN_PERIOD_S = 2e-3
#: this long before a deadline the compiled loop evaluates the model once into scratch buffers
#: (changing nothing): the step then starts with the model's code and data in the caches, which
#: the wait has let go cold (a wait of 10 ms otherwise costs the next step tens of us)
WARM_S = 1e-4
#: CLOCK_MONOTONIC (Linux; the clock of time.perf_counter) and clock_nanosleep's TIMER_ABSTIME
_CLOCK_MONOTONIC, _TIMER_ABSTIME = 1, 1


def _c_clock():
    """The C library's ``clock_gettime`` and ``clock_nanosleep`` as ctypes functions (Linux), or
    ``(None, None)`` where there are none (the paced loop then runs in Python)."""
    import sys

    if not sys.platform.startswith("linux"):
        return None, None
    try:
        libc = ctypes.CDLL(None)
        gettime, nanosleep = libc.clock_gettime, libc.clock_nanosleep
    except (OSError, AttributeError):
        return None, None
    gettime.argtypes, gettime.restype = (ctypes.c_int, ctypes.c_void_p), ctypes.c_int
    nanosleep.argtypes = (ctypes.c_int, ctypes.c_int, ctypes.c_void_p, ctypes.c_void_p)
    nanosleep.restype = ctypes.c_int
    return gettime, nanosleep


_GETTIME, _NANOSLEEP = _c_clock()


def _compiled_clock():
    """The C functions as the compiled loop calls them: numba external functions, named by symbol
    and resolved when the compiled code is linked into each process (a ctypes function would bake
    this process's address into the code, which numba cannot cache); the ctypes functions where
    the loop runs uncompiled (no numba, ``NUMBA_DISABLE_JIT=1``)."""
    from .._numba import HAVE_NUMBA

    if _GETTIME is None or not HAVE_NUMBA:
        return _GETTIME, _NANOSLEEP
    import numba

    if numba.config.DISABLE_JIT:
        return _GETTIME, _NANOSLEEP
    t = numba.types
    return (
        t.ExternalFunction("clock_gettime", t.intc(t.intc, t.voidptr)),
        t.ExternalFunction("clock_nanosleep", t.intc(t.intc, t.intc, t.voidptr, t.voidptr)),
    )


_C_GETTIME, _C_NANOSLEEP = _compiled_clock()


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


if _GETTIME is not None:

    @njit(cache=True)
    def _clock(ts):
        """CLOCK_MONOTONIC [s] (``ts``: two int64 of scratch)."""
        _C_GETTIME(_CLOCK_MONOTONIC, ts.ctypes)
        return ts[0] + ts[1] * 1e-9

    @njit(cache=True)
    def _sleep_until(ts, t):
        """Sleep until CLOCK_MONOTONIC reads ``t`` [s]."""
        sec = int(t)
        ts[0] = sec
        ts[1] = int((t - sec) * 1e9)
        _C_NANOSLEEP(_CLOCK_MONOTONIC, _TIMER_ABSTIME, ts.ctypes, 0)

    @njit(cache=True)
    def _paced_loop(n_steps, period, spin_s, a, outs, compute, ts, scratch):
        """The paced loop compiled whole (no Python per step) over the run's arrays ``a`` (its
        :class:`~.stepper.RunArrays` as a plain tuple): step ``k`` (:func:`.stepper.step_into`,
        its outputs into ``outs[k]``), its compute time into ``compute[k]`` (from the end of the
        previous wait), then a wait until ``t_start + (k + 1) period`` (slept but for its last
        ``spin_s`` [s], which are spun).  Returns ``(steps taken,
        status, overruns, wall time [s])``."""
        x = a[A_X]
        p = a[A_P]
        h = a[A_H]
        t_start = _clock(ts)
        c0 = t_start
        overruns = 0
        for k in range(n_steps):
            st = step_into(k, a, outs, k)
            now = _clock(ts)
            compute[k] = now - c0
            if st != STATUS_OK:
                return k, st, overruns, now - t_start
            deadline = t_start + (k + 1) * period
            if now > deadline:
                overruns += 1
                c0 = now
                continue
            if deadline - now > spin_s + 1e-4:
                _sleep_until(ts, deadline - spin_s)
                now = _clock(ts)
            warm = False
            while now < deadline:
                if not warm and deadline - now < WARM_S:
                    evaluate_into(
                        (k + 1) * h, x, p, scratch[0], True, scratch[1, :8], scratch[2, : x.shape[0]], scratch[3, :N_WS]
                    )
                    warm = True
                now = _clock(ts)
            c0 = now
        return n_steps, STATUS_OK, overruns, _clock(ts) - t_start
else:  # pragma: no cover -- no C clock: the Python loop only
    _paced_loop = None


def run_paced(
    vehicle,
    maneuver,
    *,
    method: str = DEFAULT_METHOD,
    step: float = DEFAULT_STEP,
    duration: float | None = None,
    speedup: float = 1.0,
    on_step=None,
    setup=None,
    spin: bool | None = None,
):
    """Run ``maneuver`` paced to the wall clock (``speedup`` > 1 runs faster than real time).

    ``spin``: True: spin on the clock through every whole wait instead of sleeping it (one core
    kept busy, as a hardware-in-the-loop cycle does: the step then starts with the model in the
    caches); False: sleep the wait but for its last :data:`SPIN_S`; None (default): spin when the
    wall-clock period ``step / speedup`` is at most :data:`SPIN_PERIOD_S`, else sleep
    (:func:`spin_window`).
    Returns ``(Result, PacingStats)``; outputs every step.  The run stops with the offline run's
    errors (divergence, oscillation, a wheel off the road grid) at the step that trips them."""
    if not (speedup > 0 and math.isfinite(speedup)):
        raise InvalidValueError("<argument>", "speedup", speedup, "must be > 0")
    if spin is not None and not isinstance(spin, (bool, np.bool_)):
        raise InvalidValueError("<argument>", "spin", spin, "True, False or None")
    run = RealtimeRun(vehicle, maneuver, method=method, step=step, duration=duration, output_period=step, setup=setup)
    run.warm_up(("step_into",) if on_step is not None or _paced_loop is None else ())
    n_steps, h = run.n_steps, run.step_size
    outs = np.zeros((n_steps, len(run.outputs())))
    compute = np.zeros(n_steps)
    period = h / speedup
    spin_s = spin_window(period, spin)
    if on_step is None and _paced_loop is not None:
        overruns, wall = _compiled(run, outs, compute, period, spin_s)
    else:
        overruns, wall = _python_loop(run, outs, compute, period, on_step, spin_s)
    times = np.arange(n_steps) * h
    stats = PacingStats(
        n_steps, h, float(compute.mean()), float(np.percentile(compute, 99)), float(compute.max()), overruns, wall
    )
    res = result_from(
        outs,
        times,
        run.schedule,
        {
            "model": "rt",
            "maneuver": maneuver.name,
            "method": method,
            "step": h,
            "paced": True,
            "speedup": speedup,
            "pacing": stats.to_dict(),
            **run_provenance(run.vehicle, maneuver),
        },
        p=run.p,
    )
    return res, stats


def spin_window(period: float, spin: bool | None) -> float:
    """The part [s] of each wait of ``period`` [s] that is spun, not slept (see :func:`run_paced`)."""
    if spin is None:
        spin = period <= SPIN_PERIOD_S
    return period if spin else SPIN_S


def _compiled(run, outs, compute, period, spin_s):
    """The whole paced run in the compiled loop; returns ``(overruns, wall time [s])``."""
    args = (tuple(run.arrays), outs, compute, np.zeros(2, dtype=np.int64), np.zeros((4, max(N_OUT, N_WS))))
    _paced_loop(0, period, spin_s, *args)  # compile (or load) the loop outside the timed run
    k, status, overruns, wall = _paced_loop(len(outs), period, spin_s, *args)
    run.k = k + (status != STATUS_OK)
    if status != STATUS_OK:
        run.fail(status, k)
    return overruns, wall


def _python_loop(run, outs, compute, period, on_step, spin_s):
    """The paced run stepped from Python (an ``on_step`` callback, or no C clock); returns
    ``(overruns, wall time [s])``.  Per step: one compiled call (outputs written straight into
    their row), the callback, two clock reads and the wait."""
    h = run.step_size
    step, clock, sleep = run.step_into, time.perf_counter, time.sleep
    overruns = 0
    t_start = clock()
    c0 = t_start
    for k in range(len(outs)):
        step(outs, k)
        if on_step is not None:
            on_step(k * h, outs[k])
        now = clock()
        compute[k] = now - c0
        deadline = t_start + (k + 1) * period
        if now > deadline:
            overruns += 1
            c0 = now
            continue
        left = deadline - now
        while left > 0.0:  # sleep most of the wait, spin the last spin_s
            if left > spin_s + 1e-4:
                sleep(left - spin_s)
            now = clock()
            left = deadline - now
        c0 = now
    return overruns, clock() - t_start
