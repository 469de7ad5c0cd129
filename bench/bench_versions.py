"""Real-time factor of this checkout against another one, measured in the same run.

Each round runs the same measurement (RTF of the default method and step on ``moose`` and
``iso5008-rough``, best of 3 runs each; RK4 at 1 ms on ``moose``) in a fresh subprocess for each
source tree, alternating A B A B so that a slow phase of the machine hits both alike.  Prints each
round and the median ratio new / old per case (1.00 = no change; above 1 = faster).

Usage: ``python bench/bench_versions.py OLD_CHECKOUT [--rounds 3]`` where ``OLD_CHECKOUT`` is a
work tree of another commit (e.g. ``git worktree add /tmp/old <commit>``).  Both trees compile
their own numba caches on the first round; the figures of a round exclude the compile.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parents[1]

MEASURE = r"""
import json, sys
import offhighway as oh
from offhighway.realtime import simulate_rt, prepare
veh = oh.load_vehicle()
out = {}
for name, method, step in (("moose", "rk3", 1e-2), ("iso5008-rough", "rk3", 1e-2), ("moose", "rk4", 1e-3)):
    man = oh.maneuvers.standard(name, veh)
    setup = prepare(veh, man)
    best = min(simulate_rt(veh, man, method=method, step=step, setup=setup).meta["cpu_s"] for _ in range(3))
    out[f"{name} {method} {step * 1e3:g} ms"] = man.duration / best
json.dump(out, sys.stdout)
"""


def measure(src: Path) -> dict:
    env = dict(os.environ, PYTHONPATH=str(src))
    res = subprocess.run(
        [sys.executable, "-c", MEASURE], capture_output=True, text=True, env=env, cwd=src.parent, timeout=1200
    )
    if res.returncode != 0:
        raise SystemExit(f"measurement failed for {src}:\n{res.stderr[-3000:]}")
    return json.loads(res.stdout.strip().splitlines()[-1])


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("old", type=Path, nargs="?", help="work tree of the commit to compare against")
    ap.add_argument("--rounds", type=int, default=3)
    args = ap.parse_args(argv)
    if args.old is None:  # `make bench` runs every script without arguments
        print("bench_versions: no other checkout given (python bench/bench_versions.py OLD_CHECKOUT); skipped")
        return 0
    trees = {"new": HERE / "src", "old": args.old.resolve() / "src"}
    for t in trees.values():
        if not (t / "offhighway").is_dir():
            raise SystemExit(f"no offhighway package under {t}")
    for t in trees.values():  # compile both caches outside the measured rounds
        measure(t)
    rows = {"new": [], "old": []}
    for r in range(args.rounds):
        for tag in ("old", "new"):
            rows[tag].append(measure(trees[tag]))
        print(
            f"round {r + 1}: "
            + "; ".join(f"{k}: old {rows['old'][-1][k]:.0f}x new {rows['new'][-1][k]:.0f}x" for k in rows["new"][-1])
        )
    print("\nreal-time factor (simulated s per CPU s), median over rounds, and the ratio new / old:")
    for k in rows["new"][0]:
        o = statistics.median(x[k] for x in rows["old"])
        n = statistics.median(x[k] for x in rows["new"])
        print(f"  {k:28s} old {o:7.0f}x  new {n:7.0f}x  ratio {n / o:.3f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
