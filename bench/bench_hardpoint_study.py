"""A hardpoint study's throughput against a fixed-geometry (strut) study's, same trials, same
machine, one run; and the K&C tables' time with the compiled and the reference solver.

Both studies are bench_study.py's: the hydro tractor, three load cases, the full ISO 5008 rough
track (three maneuver runs per trial), a random sampler, the same seed and trials.  The strut study
varies the precharge and the bump orifice; the hardpoint study varies the strut's lower mount
R1.z and the lower wishbone's front pivot E1.z within +-0.02 m of the design (``delta``), so each
design solves its K&C tables (once: its load cases share them).  The two run alternately,
``--repeat`` times each; the table shows each run and the ratio's spread.

Usage: ``python bench/bench_hardpoint_study.py [--trials 16] [--workers 1] [--repeat 2]``
"""

from __future__ import annotations

import argparse
import sys
import tempfile
import time
import warnings
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from bench_study import FIXED, per_hour, run_study  # noqa: E402

HARDPOINTS = """
[[variables]]
path = "front_suspension.hardpoints.R1.z"
delta = 0.02

[[variables]]
path = "front_suspension.hardpoints.E1.z"
delta = 0.02
"""


def kc_times(repeat: int) -> tuple[list[float], list[float]]:
    """CPU seconds of a 41 x 21 two-sided kc_tables, compiled and reference, alternately."""
    import offhighway as oh
    from offhighway.kinematics import kc_tables
    from offhighway.kinematics.bench import HardpointSolver

    veh = oh.load_vehicle("hydro")
    grid = dict(travel=(-0.05, 0.05, 41), rack=(-0.12, 0.12, 21))
    kc_tables(veh, **grid)
    fast, ref = [], []
    for _ in range(repeat):
        for solver, out in ((HardpointSolver(), fast), (HardpointSolver(compiled=False), ref)):
            c0 = time.process_time()
            kc_tables(veh, solver=solver, **grid)
            out.append(time.process_time() - c0)
    return fast, ref


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--trials", type=int, default=16)
    ap.add_argument("--workers", type=int, default=1)
    ap.add_argument("--repeat", type=int, default=2)
    args = ap.parse_args()
    warnings.simplefilter("ignore")
    fast, ref = kc_times(5)
    print(
        f"kc_tables 41 x 21 both sides, CPU: compiled {min(fast):.3f}-{max(fast):.3f} s, reference "
        f"{min(ref):.3f}-{max(ref):.3f} s ({min(ref) / max(fast):.1f}-{max(ref) / min(fast):.1f}x)"
    )
    rows, ratios = [], []
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        for i in range(args.repeat):
            strut = run_study(folder, f"strut-{i}", FIXED, args.trials, workers=args.workers, batch=2)
            hard = run_study(folder, f"hardpoints-{i}", HARDPOINTS, args.trials, workers=args.workers, batch=2)
            rows += [(f"strut (precharge, orifice) #{i + 1}", strut), (f"hardpoints (R1.z, E1.z) #{i + 1}", hard)]
            ratios.append(per_hour(hard, "loop_s") / per_hour(strut, "loop_s"))
    print(f"\nstudies, {args.workers} worker(s), {args.trials} trials x 3 runs (hydro, 3 load cases, ISO 5008 rough):")
    print(
        f"  {'study':34s} {'trials':>6s} {'runs':>5s} {'loop s':>7s} {'runs/h (loop)':>14s} {'CPU/run ms':>10s} "
        f"{'K&C misses':>10s}"
    )
    for label, s in rows:
        kc = s.get("caches", {}).get("kc_tables", {})
        print(
            f"  {label:34s} {s['finished']:6d} {s['runs']:5d} {s['loop_s']:7.1f} {per_hour(s, 'loop_s'):14.0f} "
            f"{s['cpu_s'] / max(s['runs'], 1) * 1e3:10.1f} {kc.get('misses', 0):10d}"
        )
    print(f"\nhardpoint study / strut study runs per hour: {min(ratios):.2f}-{max(ratios):.2f} (goal >= 0.8)")


if __name__ == "__main__":
    main()
