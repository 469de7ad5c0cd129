"""The real-time model's right-hand side and step, measured in one run: us per step, per RHS, RTF.

Prints, for this checkout (one core, numba compile and model preparation excluded):

* us per step of the default method and step (RK3, 10 ms) on ``moose`` and ``iso5008-rough``,
  stepping with nothing recorded (:meth:`~offhighway.realtime.RealtimeRun.step_n`), best of
  ``--repeat``; the integration RTF of a whole recorded run (``meta["rtf"]``, as
  ``bench/bench_realtime.py``);
* us per right-hand side: one compiled loop of :func:`~offhighway.realtime.model.evaluate_into` at a
  fixed state of the moose run (3 s in, the tyres sliding), with and without the outputs;
* us per step of ``semi-implicit`` and ``euler`` at 1 ms (one evaluation each);
* the default method's worst NRMSE over the validation channels against RK4 at 0.1 ms (first
  ``--accuracy-seconds`` of bump and moose): the accuracy the speed is bought at;
* a machine-speed index before and after (ns per step of a fixed atan + sqrt loop), so that a slow
  phase of a shared machine can be told from a slow model.

Before/after comparisons across commits: run this script once per checkout in alternation
(``PYTHONPATH=OTHER/src python bench/bench_rhs.py``), several times, at a similar machine index;
``bench/bench_versions.py OTHER`` alternates whole-run RTFs automatically.

Usage: ``python bench/bench_rhs.py [--repeat 7] [--accuracy-seconds 6]`` (``--accuracy-seconds 0``
skips the RK4 reference runs, the slow part).
"""

from __future__ import annotations

import argparse
import math
import time

import numpy as np

import offhighway as oh
from offhighway.realtime import DEFAULT_METHOD, DEFAULT_STEP, RealtimeRun, prepare, simulate_rt
from offhighway.realtime.model import N_WS, evaluate_into
from offhighway.realtime.outputs import N_OUT

try:
    import numba

    _jit = numba.njit(cache=False)  # not cached: numba's cache would keep a stale inlined callee
except ImportError:  # pragma: no cover

    def _jit(f):
        return f


@_jit
def _reference_loop(n):
    s = 0.0
    y = 0.1
    for _ in range(n):
        y = y * 1.0000001 + 1e-9
        s += math.atan(y) + 0.5 * math.sqrt(y)
    return s


@_jit
def _rhs_loop(n, t, x, p, out, want_out, aux, dxdt, ws):
    s = 0
    for _ in range(n):
        s += evaluate_into(t, x, p, out, want_out, aux, dxdt, ws)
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


def us_per_step(run: RealtimeRun, repeat: int) -> float:
    """Best us per step of the whole run stepped with nothing recorded."""
    n = run.n_steps
    run.warm_up(("step_n",))
    best = math.inf
    for _ in range(repeat):
        run.reset()
        c0 = time.process_time()
        run.step_n(n)
        best = min(best, time.process_time() - c0)
    run.reset()
    return best / n * 1e6


def us_per_rhs(run: RealtimeRun, t_state: float, want_out: bool, repeat: int, n=200_000) -> float:
    """Best us per evaluation at the run's state ``t_state`` seconds in."""
    run.reset()
    run.step_n(int(round(t_state / run.step_size)))
    x = run.get_state()
    p = run.p.copy()
    out, aux, dxdt, ws = np.zeros(N_OUT), np.zeros(8), np.zeros(x.size), np.zeros(N_WS)
    _rhs_loop(10, run.t, x, p, out, want_out, aux, dxdt, ws)
    best = math.inf
    for _ in range(repeat):
        c0 = time.process_time()
        _rhs_loop(n, run.t, x, p, out, want_out, aux, dxdt, ws)
        best = min(best, time.process_time() - c0)
    run.reset()
    return best / n * 1e6


def worst_nrmse(veh, name: str, seconds: float) -> tuple[float, str]:
    """Worst NRMSE [%] over the validation channels of the default method against RK4 at 0.1 ms."""
    from offhighway.channels import VALIDATION_CHANNELS

    man = oh.maneuvers.standard(name, veh)
    setup = prepare(veh, man)
    dflt = simulate_rt(veh, man, duration=seconds, setup=setup)
    fine = simulate_rt(
        veh, man, method="rk4", step=1e-4, duration=seconds, setup=setup, output_period=float(dflt.t[1] - dflt.t[0])
    )
    worst, where = 0.0, ""
    for ch in VALIDATION_CHANNELS:
        ref = fine[ch]
        if np.ptp(ref) < 1e-9:
            continue
        err = 100 * np.sqrt(np.mean((dflt[ch] - ref) ** 2)) / np.ptp(ref)
        if err > worst:
            worst, where = err, ch
    return worst, where


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=7, help="repeats per figure (the best is printed)")
    ap.add_argument(
        "--accuracy-seconds",
        type=float,
        default=6.0,
        help="simulated seconds of the RK4-at-0.1-ms accuracy check (0: skip)",
    )
    args = ap.parse_args()
    veh = oh.load_vehicle()
    print(
        f"offhighway {oh.__version__} right-hand-side benchmark (default: {DEFAULT_METHOD} at "
        f"{DEFAULT_STEP * 1e3:g} ms)"
    )
    print(f"  machine-speed index before: {machine_index():.2f} ns per reference step")
    for name in ("moose", "iso5008-rough"):
        man = oh.maneuvers.standard(name, veh)
        setup = prepare(veh, man)
        run = RealtimeRun(veh, man, setup=setup)
        us = us_per_step(run, args.repeat)
        rtf = max(simulate_rt(veh, man, setup=setup).meta["rtf"] for _ in range(args.repeat))
        line = (
            f"  {name:14s} {DEFAULT_METHOD} {DEFAULT_STEP * 1e3:g} ms: {us:6.2f} us/step "
            f"({DEFAULT_STEP / (us * 1e-6):6.0f} steps-RTF, nothing recorded), RTF {rtf:6.0f} recorded"
        )
        if name == "moose":
            r0 = us_per_rhs(run, 3.0, False, args.repeat)
            r1 = us_per_rhs(run, 3.0, True, args.repeat)
            line += f"\n  {'':14s} one RHS at t = 3 s: {r0:5.2f} us, {r1:5.2f} us with the outputs"
            for method in ("semi-implicit", "euler"):
                r = RealtimeRun(veh, man, setup=setup, method=method, step=1e-3, duration=2.0)
                line += f"\n  {'':14s} {method:13s} 1 ms: {us_per_step(r, args.repeat):5.2f} us/step"
        print(line, flush=True)
    if args.accuracy_seconds > 0:
        for name in ("bump", "moose"):
            err, ch = worst_nrmse(veh, name, args.accuracy_seconds)
            print(
                f"  {name:14s} worst NRMSE against RK4 0.1 ms, first {args.accuracy_seconds:g} s: {err:.3f} % ({ch})",
                flush=True,
            )
    print(f"  machine-speed index after: {machine_index():.2f} ns per reference step")


if __name__ == "__main__":
    main()
