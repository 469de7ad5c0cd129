"""The strut surrogate against the physics strut, measured in one run.

Prints, for the bundled hydro tractor's front strut:

* the cost of one ``strut_eval`` call [ns] of the physics strut and of the surrogate (a compiled
  loop of calls over recorded inputs, best of 5; the loop's own cost measured and taken off),
  and their ratio, and of one forward pass of the network alone (``mlp_forward``; a surrogate
  ``strut_eval`` makes two);
* the real-time model's real-time factor on each maneuver of ``--maneuvers`` (default bump,
  iso5008-rough, load-step; the result's ``meta["rtf"]``, integration only, best of 3) with
  the physics strut and with the surrogate, and their ratio.

Usage: ``python bench/bench_strut_surrogate.py [--weights W] [--maneuvers a,b]``.  Wall-clock
figures: run on a quiet machine (other processes on the cores change them).
"""

from __future__ import annotations

import argparse
import time

import numpy as np

import offhighway as oh
from offhighway._numba import njit
from offhighway.suspension.hydropneumatic import N_OUT, N_STATES, strut_eval
from offhighway.suspension.surrogate_kernel import mlp_forward
from offhighway.surrogate.checks import with_surrogate
from offhighway.cli.surrogate import default_weights


@njit(cache=True)
def _calls(sp, U, reps, evaluate):
    """``reps`` passes over the input rows ``U``; ``evaluate`` False: the loop alone."""
    ds = np.zeros(N_STATES)
    out = np.zeros(N_OUT)
    st = np.zeros(N_STATES)
    acc = 0.0
    for _ in range(reps):
        for r in range(U.shape[0]):
            st[0], st[1], st[2] = U[r, 2], U[r, 3], U[r, 4]
            if evaluate:
                acc += strut_eval(sp, U[r, 0], U[r, 1], st, U[r, 5], ds, out)
            else:
                acc += U[r, 0] + st[0]
    return acc


@njit(cache=True)
def _passes(blk, U, reps, evaluate):
    """``reps`` forward passes of the network ``blk`` over the input rows ``U``; ``evaluate``
    False: the loop alone."""
    y = np.zeros(8)
    acc = 0.0
    for _ in range(reps):
        for r in range(U.shape[0]):
            if evaluate:
                mlp_forward(blk, U[r], y)
                acc += y[0]
            else:
                acc += U[r, 0]
    return acc


def ns_per_call(sp, U, reps: int = 20, loop=_calls) -> float:
    loop(sp, U, 1, True)
    loop(sp, U, 1, False)
    best, base = np.inf, np.inf
    for _ in range(5):
        t = time.perf_counter()
        loop(sp, U, reps, True)
        best = min(best, time.perf_counter() - t)
        t = time.perf_counter()
        loop(sp, U, reps, False)
        base = min(base, time.perf_counter() - t)
    return (best - base) / (reps * U.shape[0]) * 1e9


def rtf(veh, name: str) -> float:
    return max(oh.simulate(veh, name, model="rt").meta["rtf"] for _ in range(3))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--weights", default=str(default_weights()))
    ap.add_argument("--maneuvers", default="bump,iso5008-rough,load-step")
    args = ap.parse_args()
    veh = oh.load_vehicle("hydro")
    sur = with_surrogate(veh, args.weights)
    from offhighway.surrogate.data import rig_segments, drive

    # the inputs of one rig segment: a 15 mm sweep at 0.8 x the design load (rates to 0.25 m/s)
    name, x, v, q, st0 = next(
        s
        for s in rig_segments(veh.front_suspension.strut, seed=0, scale=0.2)
        if s[0].startswith("rig:sweep 15 mm, 0.25 m/s, load 0.8")
    )
    U, _Y = drive(veh.front_suspension.strut, x, v, q, st0)
    U = np.ascontiguousarray(U)
    phys_ns = ns_per_call(veh.front_suspension.strut.packed(), U)
    sur_ns = ns_per_call(sur.front_suspension.strut.packed(), U)
    w = sur.front_suspension.strut.surrogate
    pass_ns = ns_per_call(w.packed_block(), U, loop=_passes)
    print(f"strut_eval over {U.shape[0]} recorded rig inputs ({name}):")
    print(f"  physics   {phys_ns:8.1f} ns per call")
    print(f"  surrogate {sur_ns:8.1f} ns per call (state-mlp {w.layers}, two forward passes)")
    print(f"  ratio surrogate / physics {sur_ns / phys_ns:.2f}")
    print(f"  one forward pass of the network {pass_ns:8.1f} ns")
    print("real-time model, real-time factor (integration only, best of 3):")
    for m in args.maneuvers.split(","):
        a, b = rtf(veh, m), rtf(sur, m)
        print(f"  {m:16s} physics {a:8.0f}   surrogate {b:8.0f}   ratio {b / a:.2f}")


if __name__ == "__main__":
    main()
