"""The tractor at its limits: speed of the lift-off maneuvers and of the tilt table, both models.

    python bench/bench_limits.py [--repeat 5] [--no-mb]

* the lift-off moose (ISO 3888-2 at 9.5 m/s, the hydro tractor with 800 kg of front weights: the
  inner rear wheel airborne ~0.24 s) and the 150 mm bump under the left wheels at 4 m/s (default
  tractor): the real-time model's real-time factor at its default step (RK3, 10 ms; simulated
  time / CPU time of the stepping, the best of ``--repeat`` runs), the multibody model's, and their
  ratio -- the RT-vs-MB speedup measured in this run;
* the RT step's cost with and without a wheel in the air: the same moose at 8.5 m/s (no lift);
* the tilt table at heading 0 (left side up, 0.02 deg): CPU per heading and per static solve of
  each model, and their ratio.

Run it on a quiet machine: the ratios are of one run, the absolute figures move with the load.
"""

from __future__ import annotations

import argparse
import time

import offhighway as oh
from offhighway.maneuvers.tilt_table import TiltTable
from offhighway.study.spec import LoadCase, PointMass
from offhighway.tilt import tilt_table


def ballasted_hydro():
    hyd = oh.load_vehicle("hydro")
    weights = LoadCase(
        name="front ballast",
        masses=(PointMass(name="front weights", mass=800.0, position=(0.9, 0.0, 0.75), inertia=(150.0, 40.0, 150.0)),),
    )
    return hyd.with_masses(weights.masses)


def rt_rtf(veh, man, repeat: int) -> tuple[float, float]:
    """(best real-time factor, its CPU seconds) of the RT model's stepping over ``repeat`` runs."""
    oh.simulate(veh, man, model="rt")  # compile / load the kernels, prepare once
    best = None
    for _ in range(repeat):
        res = oh.simulate(veh, man, model="rt")
        if best is None or res.meta["rtf"] > best.meta["rtf"]:
            best = res
    return best.meta["rtf"], best.meta["cpu_s"]


def mb_rtf(veh, man) -> float:
    res = oh.simulate(veh, man, model="mb")
    return res.meta["rtf"]


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--no-mb", action="store_true", help="skip the multibody model")
    args = ap.parse_args(argv)
    hyd = ballasted_hydro()
    veh = oh.load_vehicle()
    cases = [
        ("moose 9.5 m/s, ballasted hydro (rear wheel lifts)", hyd, oh.maneuvers.standard("moose", hyd, speed=9.5)),
        ("moose 8.5 m/s, ballasted hydro (no lift)", hyd, oh.maneuvers.standard("moose", hyd, speed=8.5)),
        (
            "bump 150 mm under the left wheels, 4 m/s (both lift)",
            veh,
            oh.maneuvers.standard("bump", veh, height=0.15, length=0.3, speed=4.0),
        ),
    ]
    print(f"{'maneuver':56s} {'RT RTF':>8s} {'RT us/step':>10s} {'MB RTF':>8s} {'RT/MB':>7s}")
    for name, v, man in cases:
        rtf, cpu = rt_rtf(v, man, args.repeat)
        n_steps = man.duration / 0.01
        line = f"{name:56s} {rtf:8.0f} {cpu / n_steps * 1e6:10.2f}"
        if not args.no_mb and "no lift" not in name:
            m = mb_rtf(v, man)
            line += f" {m:8.2f} {rtf / m:7.0f}"
        print(line, flush=True)
    table = TiltTable(headings=(0.0,))
    models = ("rt",) if args.no_mb else ("rt", "mb")
    tilt_table(veh, TiltTable(headings=(0.0,), step=10.0, resolution=1.0))  # warm the static solve
    t0 = time.perf_counter()
    res = tilt_table(veh, table, models=models)
    wall = time.perf_counter() - t0
    print(f"tilt table, heading 0 (0.02 deg), default tractor: wall {wall:.1f} s")
    for m in models:
        s = res.sweeps[m][0]
        print(
            f"  {m}: overturning {s.beta_tip:.2f} deg, first lift {s.beta_lift:.2f} deg, "
            f"{s.solves} static solves, CPU {res.cpu_s[m]:.2f} s ({res.cpu_s[m] / s.solves * 1e3:.1f} ms per solve)"
        )
    if "mb" in models:
        r, m = res.cpu_s["rt"] / res.sweeps["rt"][0].solves, res.cpu_s["mb"] / res.sweeps["mb"][0].solves
        print(f"  MB / RT CPU per static solve: {m / r:.0f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
