"""What the hydro-pneumatic strut costs, measured in one run: real-time factors of both models on
the bundled tractor with the strut (``hydro``) against the same tractor on its linear spring and
damper (``linear``: the same file without ``[front_suspension.strut]``), and the default step's error against a fine RK4 run with the strut.

Prints, per maneuver: the RT model's real-time factor (best of 3, default method and step) for
both tractors and their ratio; the MB model's real-time factor on a 5 s bump for both; the largest
NRMSE of the default step against RK4 at 1 ms over the strut and ride channels.

Usage: ``python bench/bench_strut.py [--no-mb]``.
"""

from __future__ import annotations

import argparse

import numpy as np

import offhighway as oh
from offhighway.maneuvers.standard import standard
from offhighway.realtime.run import RealtimeRun
from offhighway.validation.compare import nrmse_pct
from offhighway.validation.strut import linear_stand_in

CHANNELS = (
    "susp_fl.travel",
    "tire_fl.fz",
    "chassis.az",
    "seat.az",
    "strut_fl.force",
    "strut_fl.pressure",
    "strut_fl.gas_temperature",
)


def rt_rtf(vehicle, name, repeats=3):
    run = RealtimeRun(vehicle, standard(name, vehicle))
    run.warm_up()
    return max(RealtimeRun(vehicle, run.maneuver, setup=run.setup).run().meta["rtf"] for _ in range(repeats))


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--no-mb", action="store_true", help="skip the multibody model")
    args = ap.parse_args(argv)
    hydro = oh.load_vehicle("hydro")
    linear = linear_stand_in(hydro)
    print("real-time model, default method and step (best of 3):")
    print(f"  {'maneuver':<16} {'RTF hydro':>10} {'RTF linear':>11} {'hydro/linear':>13}")
    for name in ("moose", "iso5008-rough", "bump"):
        a, b = rt_rtf(hydro, name), rt_rtf(linear, name)
        print(f"  {name:<16} {a:>10.0f} {b:>11.0f} {a / b:>13.2f}")
    print(
        "default step (rk3, 10 ms) against RK4 at 1 ms, with the strut: largest NRMSE [%] over " + ", ".join(CHANNELS)
    )
    for name in ("moose", "iso5008-rough", "bump"):
        man = standard(name, hydro)
        run = RealtimeRun(hydro, man)
        coarse = run.run()
        fine = RealtimeRun(hydro, man, method="rk4", step=1e-3, output_period=1e-2, setup=run.setup).run()
        worst = max((nrmse_pct(np.interp(fine.t, coarse.t, coarse[c]), fine[c]), c) for c in CHANNELS)
        print(f"  {name:<16} {worst[0]:.3f} % ({worst[1]})")
    if not args.no_mb:
        from offhighway.multibody.simulate import simulate_mb

        print("multibody model, 5 s bump (generalized-alpha, 2 ms):")
        rtf = {}
        for key, veh in (("hydro", hydro), ("linear", linear)):
            rtf[key] = simulate_mb(veh, standard("bump", veh, duration=5.0))
            print(f"  {key:<8} RTF {rtf[key].meta['rtf']:.2f}")
        print(f"  hydro/linear {rtf['hydro'].meta['rtf'] / rtf['linear'].meta['rtf']:.2f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
