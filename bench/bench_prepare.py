"""Cost of repeated real-time runs, preparation included: whole-call wall time and real-time factor.

A design study calls the real-time model thousands of times; what it pays per call is the whole
call (preparing the run, then integrating), not the integration alone.  Prints, in one run, with
the default method and step:

* for ``moose`` and ``iso5008-rough``: the wall time of ``oh.simulate(veh, name)`` on its first
  call (every preparation cache emptied and a fresh vehicle object: the K&C tables, the road grid
  and the tyres' contact layers are derived in the call), its second call and the median of the
  next ones; the same with one maneuver object built once and passed on every call; for each the
  integration's share (``meta["wall_s"]``, the compiled loop) and the whole-call real-time factor
  = simulated time / whole-call wall time;
* for a loop of ``--variants`` spring/damper variants of the vehicle
  (:func:`offhighway.realtime.batch.vary_vehicle`, spring rate and damper coefficient from -20 to
  +20 %), each run through ``RealtimeRun(variant, maneuver).run()`` on a maneuver object built
  once: per variant the wall time (making the variant, preparing, integrating) and the whole-call
  real-time factor (median, min, max over the variants).

Usage: ``python bench/bench_prepare.py [--variants 20] [--calls 5]``.  The numba compile (or cache
load) happens in a warm-up before the figures.  As for ``bench/bench_realtime.py``, the project's
virtual machines change speed from one minute to the next: the machine-speed index (ns per step of
a fixed compiled loop) is printed before and after.  The script also runs on code without the
preparation caches (it then cannot empty them, and makes a fresh vehicle object instead) to
measure a before/after pair on the same machine.
"""

from __future__ import annotations

import argparse
import statistics
import time

import offhighway as oh
from bench_realtime import machine_index  # the machine-speed index both benches print
from offhighway.realtime import DEFAULT_METHOD, DEFAULT_STEP, simulate_rt
from offhighway.realtime.batch import vary_vehicle
from offhighway.realtime.run import RealtimeRun

try:
    from offhighway.realtime.prep_cache import cache_info, clear_caches
except ImportError:  # code without the preparation caches (a "before" figure)
    cache_info = clear_caches = None


def cold_vehicle():
    """A fresh vehicle object with every preparation cache emptied (where the code has them)."""
    if clear_caches is not None:
        clear_caches()
    return oh.load_vehicle()


def timed_call(vehicle, maneuver) -> dict:
    """One ``oh.simulate`` call: whole-call wall [s], integration wall [s], simulated time [s]."""
    t0 = time.perf_counter()
    res = oh.simulate(vehicle, maneuver)
    wall = time.perf_counter() - t0
    return {"wall": wall, "integration": res.meta["wall_s"], "sim": res.meta["sim_time_s"]}


def line(label: str, c: dict) -> str:
    """A printed figure: wall [ms], integration [ms] and its share, whole-call RTF."""
    return (
        f"    {label:<22s} wall {c['wall'] * 1e3:8.1f} ms   integration {c['integration'] * 1e3:6.1f} ms "
        f"({100 * c['integration'] / c['wall']:5.1f} %)   whole-call RTF {c['sim'] / c['wall']:7.0f}"
    )


def median_call(calls: list[dict]) -> dict:
    """The call of median whole-call wall time."""
    return sorted(calls, key=lambda c: c["wall"])[len(calls) // 2]


def simulate_figures(name: str, n_calls: int) -> None:
    """First, second and later calls of ``oh.simulate`` by name, then with one maneuver object."""
    veh = cold_vehicle()
    calls = [timed_call(veh, name) for _ in range(2 + n_calls)]
    print(
        f"  {name}: oh.simulate(veh, {name!r}) (maneuver rebuilt by name on every call), "
        f"simulated {calls[0]['sim']:.2f} s"
    )
    print(line("first call (cold)", calls[0]))
    print(line("second call", calls[1]))
    print(line(f"median of next {n_calls}", median_call(calls[2:])))
    veh = cold_vehicle()
    man = oh.maneuvers.standard(name, veh)
    calls = [timed_call(veh, man) for _ in range(2 + n_calls)]
    print(f"  {name}: oh.simulate(veh, man) with one maneuver object")
    print(line("first call (cold)", calls[0]))
    print(line("second call", calls[1]))
    print(line(f"median of next {n_calls}", median_call(calls[2:])))


def variant_changes(vehicle, i: int, n: int) -> dict:
    """The ``i``-th of ``n`` spring/damper variants of ``vehicle``: rate -20 .. +20 %, damping
    +20 .. -20 % of its own."""
    fs = vehicle.raw["front_suspension"]
    u = i / max(n - 1, 1)
    return {
        "front_suspension.spring.rate": fs["spring"]["rate"] * (0.8 + 0.4 * u),
        "front_suspension.damper.coefficient": fs["damper"]["coefficient"] * (1.2 - 0.4 * u),
    }


def variant_figures(name: str, n_variants: int) -> None:
    """Per-variant wall time and whole-call RTF of ``RealtimeRun(variant, man).run()``."""
    base = oh.load_vehicle()
    man = oh.maneuvers.standard(name, base)
    RealtimeRun(base, man).run()  # the base vehicle has been run before the study
    rows = []
    for i in range(n_variants):
        t0 = time.perf_counter()
        veh = vary_vehicle(base, variant_changes(base, i, n_variants))
        t1 = time.perf_counter()
        run = RealtimeRun(veh, man)
        t2 = time.perf_counter()
        res = run.run()
        t3 = time.perf_counter()
        rows.append(
            {
                "wall": t3 - t0,
                "vary": t1 - t0,
                "prepare": t2 - t1,
                "run": t3 - t2,
                "integration": res.meta["wall_s"],
                "sim": res.meta["sim_time_s"],
            }
        )
    walls = [r["wall"] for r in rows]
    med = median_call(rows)
    rtfs = sorted(r["sim"] / r["wall"] for r in rows)
    print(f"  {name}: {n_variants} spring/damper variants, vary_vehicle + RealtimeRun(...) + run() each")
    print(
        f"    per variant wall      median {statistics.median(walls) * 1e3:7.1f} ms   "
        f"min {min(walls) * 1e3:7.1f}   max {max(walls) * 1e3:7.1f} ms"
    )
    print(
        f"    median variant split  vary_vehicle {med['vary'] * 1e3:5.1f} ms   RealtimeRun() {med['prepare'] * 1e3:6.1f} ms"
        f"   run() {med['run'] * 1e3:6.1f} ms (integration {med['integration'] * 1e3:5.1f} ms)"
    )
    print(
        f"    whole-call RTF        median {statistics.median(rtfs):7.0f}   min {rtfs[0]:7.0f}   "
        f"max {rtfs[-1]:7.0f}   (simulated {med['sim']:.2f} s each)"
    )


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--variants", type=int, default=20, help="spring/damper variants per maneuver")
    ap.add_argument("--calls", type=int, default=5, help="calls after the second one (their median is printed)")
    args = ap.parse_args()
    print(
        f"offhighway {oh.__version__} preparation benchmark ({oh.__file__}); default {DEFAULT_METHOD} at "
        f"{DEFAULT_STEP * 1e3:g} ms; preparation caches: {'yes' if clear_caches else 'no'}"
    )
    t0 = time.perf_counter()
    warm_veh = oh.load_vehicle()
    simulate_rt(warm_veh, oh.maneuvers.standard("bump", warm_veh), duration=0.05)
    print(f"  warm-up (numba compile or cache load): {time.perf_counter() - t0:.1f} s")
    print(f"  machine-speed index before: {machine_index():.2f} ns per reference step")
    for name in ("moose", "iso5008-rough"):
        simulate_figures(name, args.calls)
    for name in ("moose", "iso5008-rough"):
        variant_figures(name, args.variants)
    print(f"  machine-speed index after:  {machine_index():.2f} ns per reference step")
    if cache_info is not None:
        print(
            "  caches: "
            + ", ".join(
                f"{k} {v['size']}"
                + (f" ({v['hits']} hits / {v['misses']} misses)" if "hits" in v else f" ({v['reused']} reused)")
                for k, v in cache_info().items()
            )
        )


if __name__ == "__main__":
    main()
