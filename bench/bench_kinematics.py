"""Virtual K&C bench speed: a 41 x 21 (travel x rack) grid for both sides (target < 0.05 s).

Prints the wall and CPU time of ``kc_tables`` (both sides' tables plus the 1-D bounce/roll/steer
sweeps) with the compiled, warm-started solver and with the reference batch solver, measured
alternately in one run (best and worst of ``--repeat``), of the loop solve alone, and of one O(1)
table lookup in the compiled kernels.
A second solver (e.g. the multibody model, once it registers in
``offhighway.kinematics.SOLVERS``) is timed and compared on the same grid with
``--solver NAME``.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

import offhighway as oh
from offhighway.kinematics import SOLVERS, compare, interp, kc_tables, solve, template_for
from offhighway.kinematics.bench import HardpointSolver

TARGET_S = 0.05


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--solver", default=None, help=f"also run and compare this solver ({sorted(SOLVERS)})")
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()
    veh = oh.load_vehicle()
    grid = dict(travel=(-0.05, 0.05, 41), rack=(-0.12, 0.12, 21))
    times, cpu, ref_times, ref_cpu = [], [], [], []
    kc = kc_tables(veh, **grid)  # compile (or load the cache)
    for _ in range(args.repeat):
        for solver, wall, proc in (
            (HardpointSolver(), times, cpu),
            (HardpointSolver(compiled=False), ref_times, ref_cpu),
        ):
            t0, c0 = time.perf_counter(), time.process_time()
            kc_tables(veh, solver=solver, **grid)
            wall.append(time.perf_counter() - t0)
            proc.append(time.process_time() - c0)
    t, r = np.meshgrid(kc.travel, kc.rack, indexing="ij")
    ts = []
    for side in ("left", "right"):
        t0 = time.perf_counter()
        solve(template_for(veh, side), t.ravel(), r.ravel())
        ts.append(time.perf_counter() - t0)
    f, ft, fr, ftr = kc.flat("left", "toe")
    g = kc.grid
    interp.bicubic(f, ft, fr, ftr, *g, 0.01, 0.02)  # compile (or load the cache)
    interp.bilinear(f, *g, 0.01, 0.02)
    n = 200_000
    tt = np.random.default_rng(0).uniform(-0.05, 0.05, n)
    rr = np.random.default_rng(1).uniform(-0.12, 0.12, n)
    interp.bicubic_many(f, ft, fr, ftr, *g, tt[:10], rr[:10])
    t0 = time.perf_counter()
    interp.bicubic_many(f, ft, fr, ftr, *g, tt, rr)
    t_cub = (time.perf_counter() - t0) / n
    interp.bilinear_many(f, *g, tt[:10], rr[:10])
    t0 = time.perf_counter()
    interp.bilinear_many(f, *g, tt, rr)
    t_lin = (time.perf_counter() - t0) / n
    best = min(times)
    print(
        f"kc_tables 41 x 21, both sides (+ 1-D sweeps), compiled: {best:.3f} s wall (best of {args.repeat}, "
        f"worst {max(times):.3f}), CPU {min(cpu):.3f}-{max(cpu):.3f} s; target < {TARGET_S:.2f} s: "
        f"{'OK' if best < TARGET_S else 'SLOW'}"
    )
    print(
        f"  reference batch solver: {min(ref_times):.3f} s wall (worst {max(ref_times):.3f}), CPU "
        f"{min(ref_cpu):.3f}-{max(ref_cpu):.3f} s; compiled faster by {min(ref_cpu) / max(cpu):.1f}-"
        f"{max(ref_cpu) / min(cpu):.1f}x (CPU)"
    )
    print(
        f"  reference loop solve only: left {ts[0]:.3f} s, right {ts[1]:.3f} s; max closure {kc.meta['max_closure']:.1e} m"
    )
    print(f"  table lookup (compiled): bicubic {t_cub * 1e9:.0f} ns, bilinear {t_lin * 1e9:.0f} ns per call")
    if args.solver:
        t0 = time.perf_counter()
        other = kc_tables(veh, solver=args.solver, **grid)
        print(f"solver {args.solver!r}: {time.perf_counter() - t0:.3f} s")
        for side, d in compare(kc, other).items():
            print(f"  {side}: " + ", ".join(f"{q} {v:.2e}" for q, v in d.items()))
    return 0 if best < TARGET_S else 1


if __name__ == "__main__":
    raise SystemExit(main())
