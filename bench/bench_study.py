"""Design-study throughput on this machine, measured in one run.

Prints:

* the whole-call real-time factor of ``oh.simulate`` (simulated time / wall time of the whole
  call, the preparation included) on the moose and the ISO 5008 rough track, second call, by
  the maneuver's name (its road sampled again) and with the same maneuver object (a study's way);
* the batch runner's parallel loop on one and two threads;
* a fixed-geometry study (the hydro tractor's strut precharge and orifices, three load cases,
  the full ISO 5008 rough track: three maneuver runs per trial) with one and with two local
  Dask workers: maneuver runs per hour, and the batch efficiency (two workers' throughput over
  one worker's);
* a geometry-changing study (the strut's lower mount R1.z varied: new K&C tables per design):
  maneuver runs per hour with two workers.

Runs per hour are counted over the study's trial loop (the cluster's start and the baseline
excluded) and over the whole call.  Usage: ``python bench/bench_study.py [--trials N]``.
"""

from __future__ import annotations

import argparse
import tempfile
import time
import warnings
from pathlib import Path

STUDY = """
[study]
name = "{name}"
vehicle = "hydro"
sampler = "random"
trials = {trials}
seed = 5
batch = {batch}

{variables}

[[load_cases]]
name = "unballasted"

[[load_cases]]
name = "front ballast"
[[load_cases.masses]]
mass = 800.0
position = [0.9, 0.0, 0.75]

[[load_cases]]
name = "rear implement"
[[load_cases.masses]]
mass = 1200.0
position = [-3.9, 0.0, 0.9]

[[scenarios]]
name = "rough"
maneuver = "iso5008-rough"

[[objectives]]
metric = "seat.a_v"
t_start = 2.0

[[objectives]]
metric = "tyre_load.dlc_front"
t_start = 2.0
"""

FIXED = """
[[variables]]
path = "front_suspension.strut.precharge_pressure"
low = 1.2e6
high = 2.8e6

[[variables]]
path = "front_suspension.strut.piston_orifice.bump_area"
low = 2.0e-5
high = 9.0e-5
log = true
"""

GEOMETRY = (
    FIXED
    + """
[[variables]]
path = "front_suspension.hardpoints.R1.z"
low = 0.43
high = 0.47
"""
)


def whole_call_rtf() -> dict:
    """name -> (RTF of a second call by name, RTF of a second call with the same maneuver object,
    RTF of the integration alone)."""
    import offhighway as oh
    from offhighway.maneuvers import standard

    veh = oh.load_vehicle()
    out = {}
    for name in ("moose", "iso5008-rough"):
        man = standard(name, veh)
        oh.simulate(veh, name)
        oh.simulate(veh, man)
        t0 = time.perf_counter()
        res = oh.simulate(veh, name)
        by_name = time.perf_counter() - t0
        t0 = time.perf_counter()
        res = oh.simulate(veh, man)
        same = time.perf_counter() - t0
        sim = float(res.t[-1])
        out[name] = (sim / by_name, sim / same, sim / res.meta["cpu_s"])
    return out


def batch_runner_scaling() -> tuple[float, float]:
    """Simulated seconds per wall second of :func:`simulate_batch`'s parallel loop (16 damper
    variants, ISO 5008 rough) on one and on two numba threads, the best of three calls each."""
    import numba
    import offhighway as oh
    from offhighway.maneuvers import standard
    from offhighway.realtime.batch import simulate_batch

    veh = oh.load_vehicle()
    man = standard("iso5008-rough", veh)
    variants = [{"front_suspension.damper.coefficient": 4000.0 + 500.0 * i} for i in range(16)]
    simulate_batch(veh, man, variants[:2])
    rates = []
    for threads in (1, 2):
        numba.set_num_threads(threads)
        best = 0.0
        for _ in range(3):  # the loop takes well under a second: the best of three
            res = simulate_batch(veh, man, variants)
            best = max(best, sum(float(r.t[-1]) for r in res) / res[0].meta["wall_s"])
        rates.append(best)
    numba.set_num_threads(numba.config.NUMBA_NUM_THREADS)
    return rates[0], rates[1]


def run_study(folder: Path, name: str, variables: str, trials: int, workers: int, batch: int) -> dict:
    import offhighway as oh

    path = folder / f"{name}.toml"
    path.write_text(STUDY.format(name=name, trials=trials, batch=batch, variables=variables))
    t0 = time.perf_counter()
    summary = oh.study.load(path, f"sqlite:///{folder / (name + '.db')}").run(workers=workers, progress=False)
    summary["call_s"] = time.perf_counter() - t0
    return summary


def per_hour(summary: dict, key: str) -> float:
    return summary["runs"] / summary[key] * 3600.0


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--trials", type=int, default=120, help="trials of the fixed-geometry study (3 runs each)")
    args = ap.parse_args()
    warnings.simplefilter("ignore")
    rtf = whole_call_rtf()
    print("oh.simulate, second call (default method rk3, 10 ms), real-time factors:")
    print(f"  {'maneuver':14s} {'whole call, by name':>20s} {'same maneuver object':>21s} {'integration':>12s}")
    for name, (by_name, same, integ) in rtf.items():
        print(f"  {name:14s} {by_name:20.0f} {same:21.0f} {integ:12.0f}")
    one_t, two_t = batch_runner_scaling()
    print(
        f"batch runner (16 variants, ISO 5008 rough): {one_t:.0f} simulated s per s on 1 thread, "
        f"{two_t:.0f} on 2 ({two_t / one_t:.2f}x)"
    )
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        one = run_study(folder, "fixed-1", FIXED, args.trials // 2, workers=1, batch=8)
        two = run_study(folder, "fixed-2", FIXED, args.trials, workers=2, batch=8)
        geo = run_study(folder, "geometry-2", GEOMETRY, max(8, args.trials // 6), workers=2, batch=2)
    print("\nstudies (hydro tractor, 3 load cases x full ISO 5008 rough = 3 maneuver runs per trial):")
    print(f"  {'study':34s} {'trials':>6s} {'runs':>5s} {'loop s':>7s} {'runs/h (loop)':>14s} {'runs/h (call)':>14s}")
    for label, s in (
        ("fixed geometry, 1 worker", one),
        ("fixed geometry, 2 workers", two),
        ("hardpoint R1.z varied, 2 workers", geo),
    ):
        print(
            f"  {label:34s} {s['finished']:6d} {s['runs']:5d} {s['loop_s']:7.1f} {per_hour(s, 'loop_s'):14.0f} "
            f"{per_hour(s, 'call_s'):14.0f}"
        )
    eff = per_hour(two, "loop_s") / per_hour(one, "loop_s")
    print(f"\nbatch efficiency (2 workers over 1 worker, trial loop): {eff:.2f}x")
    print(
        f"fixed-geometry study throughput, 2 workers: {per_hour(two, 'loop_s'):.0f} maneuver runs per hour (goal 60000)"
    )
    cpu_per_run = two["cpu_s"] / max(two["runs"], 1)
    print(
        f"worker CPU per maneuver run: {cpu_per_run * 1e3:.1f} ms (the run simulates 37.9 s); "
        f"driver CPU per trial (Optuna ask/tell, the scheduler): {two['driver_cpu_s'] / two['finished'] * 1e3:.0f} ms, "
        f"{two['driver_cpu_s'] / two['loop_s'] * 100:.0f} % of one core"
    )


if __name__ == "__main__":
    main()
