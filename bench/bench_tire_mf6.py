"""Benchmark: compiled-kernel evaluations per second, Magic Formula 6.1 against 5.2, one run.

Both tyres are the tractor's rear tyre: the bundled MF 5.2 file and its MF 6.1 rewrite
(``tests/data/tir/mf61_rear_650_65R38.tir``, every 6.x term non-zero).  The kernel
:func:`offhighway.tire.kernel.mf_eval` runs inside a compiled loop (as the real-time model's
right-hand side calls it) over the same varied inputs (loads 0.3-1.8 FNOMIN, slips, slip angles,
cambers of both signs, so MF 6.x's second lateral-force evaluation at zero camber is needed), pure
and combined slip; the script prints the rates and the ratio MF 6.1 / MF 5.2.  Timings are the best
of three passes; nothing is asserted.

    python bench/bench_tire_mf6.py [--n N] [--repeat R]
"""

from __future__ import annotations

import argparse
import os
import time
from pathlib import Path

os.environ.setdefault("NUMBA_NUM_THREADS", "1")

import numpy as np  # noqa: E402
from numba import njit  # noqa: E402

from offhighway.tire import Tire, mf_eval, pack_params  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
MF52 = ROOT / "src" / "offhighway" / "data" / "tires" / "rear_650_65R38.tir"
MF61 = ROOT / "tests" / "data" / "tir" / "mf61_rear_650_65R38.tir"


@njit(cache=False)
def _loop(p, fz, kappa, alpha, gamma, vx, combined, n_rep):
    acc = 0.0
    for _ in range(n_rep):
        for i in range(fz.shape[0]):
            fx, fy, mx, my, mz = mf_eval(p, fz[i], kappa[i], alpha[i], gamma[i], vx[i], 1.0, combined)
            acc += fx + fy + mx + my + mz
    return acc


def _rate(p, inputs, combined, repeat):
    """Best-of-three evaluations per second of pack ``p`` over ``inputs``."""
    n = inputs[0].shape[0]
    _loop(p, *(x[:8] for x in inputs), combined, 1)  # compile
    best = np.inf
    for _ in range(3):
        t0 = time.perf_counter()
        _loop(p, *inputs, combined, repeat)
        best = min(best, time.perf_counter() - t0)
    return n * repeat / best


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=100_000, help="distinct input points")
    ap.add_argument("--repeat", type=int, default=20, help="passes over the inputs")
    args = ap.parse_args(argv)
    t52, t61 = Tire.from_tir(MF52), Tire.from_tir(MF61)
    rng = np.random.default_rng(1)
    n = args.n
    inputs = (
        rng.uniform(0.3, 1.8, n) * t52.fnomin,
        rng.uniform(-0.4, 0.4, n),
        rng.uniform(-0.3, 0.3, n),
        rng.uniform(-0.05, 0.05, n),
        rng.uniform(0.5, 12.0, n),
    )
    for combined, label in ((1, "combined slip"), (0, "pure slip")):
        r52 = _rate(pack_params(t52, "left"), inputs, combined, args.repeat)
        r61 = _rate(pack_params(t61, "left"), inputs, combined, args.repeat)
        print(
            f"{label:>13}: MF 5.2 {r52 / 1e6:6.2f} M/s   MF 6.1 {r61 / 1e6:6.2f} M/s   ratio 6.1/5.2 = {r61 / r52:.2f}"
        )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
