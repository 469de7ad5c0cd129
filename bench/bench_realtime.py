"""Real-time model speed, measured in one run: real-time factors, batch throughput, RT-vs-MB speedup.

Real-time factor (RTF) = simulated seconds per CPU second of the integration loop (one core, the
numba compile and the model preparation excluded and reported separately).  Prints:

* RTF of ``moose`` and ``iso5008-rough`` with the default method and step, and with RK4 at 1 ms;
* batch throughput: variant-seconds simulated per CPU-second (numba-parallel over the cores);
* the speedup of the RT model over the multibody model on the same maneuver (``--mb-seconds`` of
  simulated time on the MB model, 0 to skip).

Usage: ``python bench/bench_realtime.py [--mb-seconds 2] [--variants 8]``.  Run on a quiet machine:
other processes on the two cores change the figures.  The virtual machines this was measured on
change speed by up to 1.5x from one minute to the next, so the script also prints a machine-speed
index before and after the figures -- the time of one step of a fixed compiled scalar loop
(an atan and a square root) -- to tell a slow phase of the machine from a slow model.
"""

from __future__ import annotations

import argparse
import os
import time

import math

import numpy as np

import offhighway as oh
from offhighway._numba import njit
from offhighway.realtime import DEFAULT_METHOD, DEFAULT_STEP, prepare, simulate_batch, simulate_rt


@njit(cache=True)
def _reference_loop(n):
    s = 0.0
    y = 0.1
    for _ in range(n):
        y = y * 1.0000001 + 1e-9
        s += math.atan(y) + 0.5 * math.sqrt(y)
    return s


def machine_index(n=2_000_000, repeat=5) -> float:
    """ns per step of :func:`_reference_loop` (best of ``repeat``): lower is a faster machine."""
    _reference_loop(10)
    best = math.inf
    for _ in range(repeat):
        t0 = time.perf_counter()
        _reference_loop(n)
        best = min(best, time.perf_counter() - t0)
    return best / n * 1e9


def rtf(vehicle, man, setup, method, step, repeat=3):
    best = None
    for _ in range(repeat):
        r = simulate_rt(vehicle, man, method=method, step=step, setup=setup)
        best = r if best is None or r.meta["cpu_s"] < best.meta["cpu_s"] else best
    return best.meta["sim_time_s"] / best.meta["cpu_s"], best


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--mb-seconds", type=float, default=2.0, help="simulated seconds of the MB comparison run")
    ap.add_argument("--variants", type=int, default=8, help="batch size")
    args = ap.parse_args()
    veh = oh.load_vehicle()
    print(
        f"offhighway {oh.__version__} real-time model benchmark  (default: {DEFAULT_METHOD} at "
        f"{DEFAULT_STEP * 1e3:g} ms; cores: {os.cpu_count()})"
    )
    t0 = time.perf_counter()
    warm = oh.maneuvers.standard("moose", veh)
    simulate_rt(veh, warm, duration=0.1)
    simulate_rt(veh, warm, method="rk4", step=1e-3, duration=0.1)
    print(f"  first call (numba compile or cache load): {time.perf_counter() - t0:.1f} s")
    print(f"  machine-speed index before: {machine_index():.2f} ns per reference step")
    figures = {}
    for name in ("moose", "iso5008-rough"):
        man = oh.maneuvers.standard(name, veh)
        t0 = time.perf_counter()
        setup = prepare(veh, man)
        prep = time.perf_counter() - t0
        f_def, res = rtf(veh, man, setup, DEFAULT_METHOD, DEFAULT_STEP)
        f_rk4, _ = rtf(veh, man, setup, "rk4", 1e-3)
        figures[name] = (f_def, res)
        us_step = res.meta["cpu_s"] / (res.meta["sim_time_s"] / DEFAULT_STEP) * 1e6
        print(
            f"  {name:14s} {res.meta['sim_time_s']:5.1f} s simulated: RTF {f_def:7.0f} ({DEFAULT_METHOD} "
            f"{DEFAULT_STEP * 1e3:g} ms, {us_step:.1f} us/step)   RTF {f_rk4:6.0f} (rk4 1 ms)   "
            f"prepare {prep:.2f} s"
        )
    # batch throughput
    man = oh.maneuvers.standard("iso5008-rough", veh)
    rates = np.linspace(1.8e5, 3.2e5, args.variants)
    variants = [{"front_suspension.spring.rate": float(k)} for k in rates]
    simulate_batch(veh, man, variants[:2], duration=0.1)  # compile the parallel loop
    c0 = time.process_time()
    res = simulate_batch(veh, man, variants)
    cpu = time.process_time() - c0
    loop_cpu = res[0].meta["cpu_s"]
    sim = res[0].meta["sim_time_s"] * len(variants)
    print(
        f"  batch of {len(variants)} spring-rate variants on iso5008-rough: {sim / loop_cpu:7.0f} variant-s per "
        f"CPU-s in the parallel loop ({sim / res[0].meta['wall_s']:.0f} per wall-s; "
        f"{sim / cpu:.0f} per CPU-s including the per-variant preparation)"
    )
    # speedup over the multibody model
    if args.mb_seconds > 0:
        man = oh.maneuvers.standard("moose", veh)
        try:
            mb = oh.simulate(veh, man, model="mb", duration=args.mb_seconds)
            rt = simulate_rt(veh, man, duration=args.mb_seconds)
            f_mb = mb.meta["sim_time_s"] / mb.meta["cpu_s"]
            f_rt = rt.meta["sim_time_s"] / rt.meta["cpu_s"]
            print(
                f"  moose, first {args.mb_seconds:g} s: MB RTF {f_mb:.2f}, RT RTF {f_rt:.0f}: "
                f"RT is {f_rt / f_mb:,.0f} x faster than MB"
            )
        except Exception as exc:  # the MB model is the reference; report, don't hide
            print(f"  MB comparison failed: {type(exc).__name__}: {exc}")
    print(f"  machine-speed index after: {machine_index():.2f} ns per reference step")


if __name__ == "__main__":
    main()
