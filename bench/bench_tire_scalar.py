"""Benchmark: one-point ``Tire.steady_state`` calls, the compiled scalar path against numpy.

Times, in one run on the bundled rear tyre (combined slip, varied points), the microseconds per
call of

* the scalar path: every argument a Python float (through the compiled kernel, with the packed
  parameters kept on the tyre);
* the vector path for one point: the same point as one-element arrays (numpy; what a scalar
  call cost before the scalar path existed);
* the vector path per point of a large call (``--n`` points in one numpy call);

and prints the ratio of the one-point vector call to the scalar call (the target is a scalar
call of at most 10 us).

    python bench/bench_tire_scalar.py [--calls N] [--n N]
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np

from offhighway.tire import Tire

ROOT = Path(__file__).resolve().parents[1]
TARGET_US = 10.0


def _per_call_us(fn, points, repeat=3) -> float:
    """Best of ``repeat`` passes over ``points`` of the mean time per call [us]."""
    best = np.inf
    for _ in range(repeat):
        t0 = time.perf_counter()
        for pt in points:
            fn(*pt)
        best = min(best, (time.perf_counter() - t0) / len(points))
    return best * 1e6


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--calls", type=int, default=20_000, help="one-point calls per pass")
    ap.add_argument("--n", type=int, default=100_000, help="points of the large vector call")
    args = ap.parse_args(argv)
    tire = Tire.from_tir(ROOT / "src" / "offhighway" / "data" / "tires" / "rear_650_65R38.tir")
    rng = np.random.default_rng(1)
    m = args.calls
    fz = rng.uniform(0.3, 1.8, m) * tire.fnomin
    kappa = rng.uniform(-0.4, 0.4, m)
    alpha = rng.uniform(-0.3, 0.3, m)
    gamma = rng.uniform(-0.05, 0.05, m)
    vx = rng.uniform(0.5, 12.0, m)
    scalar_pts = [tuple(float(v) for v in row) for row in zip(fz, kappa, alpha, gamma, vx)]
    vector_pts = [tuple(np.array([v]) for v in row) for row in scalar_pts[: max(m // 10, 100)]]

    def call(f, k, a, g, v):
        return tire.steady_state(f, k, a, g, vx=v, mode="combined", side="right")

    call(*scalar_pts[0])  # compile (or load from numba's cache), fill the cache
    call(*vector_pts[0])
    t_scalar = _per_call_us(call, scalar_pts)
    t_vector1 = _per_call_us(call, vector_pts)
    n = args.n
    big = (
        rng.uniform(0.3, 1.8, n) * tire.fnomin,
        rng.uniform(-0.4, 0.4, n),
        rng.uniform(-0.3, 0.3, n),
        rng.uniform(-0.05, 0.05, n),
        rng.uniform(0.5, 12.0, n),
    )
    t_vector_n = _per_call_us(call, [big]) / n

    print(f"scalar path (compiled kernel):        {t_scalar:8.2f} us per call (target <= {TARGET_US:g} us)")
    print(f"vector path, one point (numpy):       {t_vector1:8.2f} us per call")
    print(f"vector path, {n} points in one call: {t_vector_n * 1e3:8.2f} ns per point")
    print(f"one-point speed-up, vector / scalar:  {t_vector1 / t_scalar:8.1f} x")
    return 0 if t_scalar <= TARGET_US else 1


if __name__ == "__main__":
    raise SystemExit(main())
