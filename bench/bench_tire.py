"""Benchmark: combined-slip single-tyre Magic Formula 5.2 evaluations per second, one core.

Runs the compiled kernel :func:`offhighway.tire.kernel.mf_eval` inside a
compiled loop (as the real-time model's right-hand side calls it), over varied
inputs from the bundled rear tyre, and prints evaluations per second and the
ratio to the 2 million/s target.  Also prints the numpy path's rate and the
4-tyre kernel's rate for reference.

    python bench/bench_tire.py [--n N] [--repeat R]
"""

from __future__ import annotations

import argparse
import os
import time
from pathlib import Path

os.environ.setdefault("NUMBA_NUM_THREADS", "1")

import numpy as np  # noqa: E402
from numba import njit  # noqa: E402

from offhighway.tire import Tire, mf_eval, mf_eval4, pack_params  # noqa: E402

TARGET = 2.0e6
ROOT = Path(__file__).resolve().parents[1]


@njit(cache=False)
def _loop(p, fz, kappa, alpha, gamma, vx, n_rep):
    acc = 0.0
    n = fz.shape[0]
    for _ in range(n_rep):
        for i in range(n):
            fx, fy, mx, my, mz = mf_eval(p, fz[i], kappa[i], alpha[i], gamma[i], vx[i], 1.0, 1)
            acc += fx + fy + mx + my + mz
    return acc


@njit(cache=False)
def _loop4(P, fz, kappa, alpha, gamma, vx, n_rep, out):
    acc = 0.0
    mu = np.ones(4)
    n = fz.shape[0] // 4
    for _ in range(n_rep):
        for i in range(n):
            j = 4 * i
            mf_eval4(P, fz[j : j + 4], kappa[j : j + 4], alpha[j : j + 4], gamma[j : j + 4], vx[j : j + 4], mu, 1, out)
            acc += out[0, 0] + out[3, 4]
    return acc


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=100_000, help="distinct input points")
    ap.add_argument("--repeat", type=int, default=20, help="passes over the inputs")
    args = ap.parse_args(argv)
    tire = Tire.from_tir(ROOT / "src" / "offhighway" / "data" / "tires" / "rear_650_65R38.tir")
    p = pack_params(tire, "left")
    rng = np.random.default_rng(1)
    n = args.n - args.n % 4
    fz = rng.uniform(0.3, 1.8, n) * tire.fnomin
    kappa = rng.uniform(-0.4, 0.4, n)
    alpha = rng.uniform(-0.3, 0.3, n)
    gamma = rng.uniform(-0.05, 0.05, n)
    vx = rng.uniform(0.5, 12.0, n)
    _loop(p, fz[:8], kappa[:8], alpha[:8], gamma[:8], vx[:8], 1)  # compile
    best = np.inf
    for _ in range(3):
        t0 = time.perf_counter()
        _loop(p, fz, kappa, alpha, gamma, vx, args.repeat)
        best = min(best, time.perf_counter() - t0)
    rate = n * args.repeat / best

    P = np.stack([pack_params(tire, s) for s in ("left", "right", "left", "right")])
    out = np.zeros((4, 5))
    _loop4(P, fz[:8], kappa[:8], alpha[:8], gamma[:8], vx[:8], 1, out)
    t0 = time.perf_counter()
    _loop4(P, fz, kappa, alpha, gamma, vx, args.repeat, out)
    rate4 = n * args.repeat / (time.perf_counter() - t0)

    t0 = time.perf_counter()
    tire.steady_state(fz, kappa, alpha, gamma, vx=vx, mode="combined")
    rate_np = n / (time.perf_counter() - t0)

    print(
        f"kernel (combined slip, single tyre, 1 core): {rate / 1e6:.2f} M evaluations/s "
        f"({rate / TARGET:.2f} x the 2 M/s target)"
    )
    print(f"4-tyre kernel: {rate4 / 1e6:.2f} M tyre evaluations/s")
    print(f"numpy path (vectorised, n={n}): {rate_np / 1e6:.2f} M evaluations/s")
    return 0 if rate >= TARGET else 1


if __name__ == "__main__":
    raise SystemExit(main())
