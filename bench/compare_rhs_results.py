"""The real-time model's results of this checkout against another one's: worst difference per channel.

Runs, in one subprocess per source tree, every time-history standard maneuver (its first
``--seconds``) with every method ((RK3, RK4) at 10 ms, Heun at 5 ms, (Euler, semi-implicit, RK4) at
1 ms) on the three bundled vehicles, and compares every output channel: the difference relative to
the channel's range in the other tree's run (``max |new - old| / ptp(old)``).  A channel whose
range is below ``--floor`` (default 1e-6) of its scale -- its largest magnitude over every run of
the comparison -- carries no signal, only rounding noise (the rear tyres' Fy and Mz on a straight
bump, ~1e-12 N; every acceleration of the static load step, ~1e-14 m/s^2): it is compared against
its scale instead (``max |new - old| / scale``) and reported on its own line.  Prints the worst case per method and overall; exits 1 when the
overall worst exceeds ``--tol`` (default 1e-9).  What it is for: a change to the right-hand side
that should leave the results unchanged (a cheaper form of the same arithmetic).

Usage: ``python bench/compare_rhs_results.py OLD_CHECKOUT [--seconds 2] [--tol 1e-9] [--floor 1e-6]
[--old-cache FILE.npz] [--new-cache FILE.npz] [--compare-only]`` where ``OLD_CHECKOUT`` is a work tree of the commit to compare against
(``git worktree add /tmp/base REF``); ``--old-cache`` keeps the other tree's results in FILE and
reuses them when it exists (the other tree does not change between comparisons); ``--new-cache``
writes this tree's (run afresh unless ``--compare-only``, which compares the two cache files).
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parents[1]
VEHICLES = ("default_tractor", "hydro_tractor", "mcpherson_tractor")
METHODS = (("rk3", 1e-2), ("rk4", 1e-2), ("heun", 5e-3), ("euler", 1e-3), ("semi-implicit", 1e-3), ("rk4", 1e-3))

RUN = r"""
import sys, numpy as np
from importlib import resources
import offhighway as oh
from offhighway.maneuvers.standard import time_history_names
from offhighway.realtime import prepare, simulate_rt
seconds, dest = float(sys.argv[1]), sys.argv[2]
vehicles, methods = sys.argv[3].split(","), [(m.split("@")[0], float(m.split("@")[1])) for m in sys.argv[4].split(",")]
arrays = {}
for vname in vehicles:
    veh = oh.load_vehicle(resources.files("offhighway") / "data" / f"{vname}.toml")
    for man_name in time_history_names():
        man = oh.maneuvers.standard(man_name, veh)
        setup = prepare(veh, man)
        for method, step in methods:
            res = simulate_rt(veh, man, method=method, step=step, duration=min(seconds, man.duration), setup=setup,
                              output_period=1e-2)
            for ch in res.names():
                arrays[f"{vname}|{man_name}|{method}@{step:g}|{ch}"] = np.asarray(res[ch], dtype=float)
np.savez(dest, **arrays)
"""


def run_tree(src: Path, dest: Path, seconds: float) -> dict:
    env = dict(os.environ, PYTHONPATH=str(src))
    methods = ",".join(f"{m}@{s:g}" for m, s in METHODS)
    res = subprocess.run(
        [sys.executable, "-c", RUN, str(seconds), str(dest), ",".join(VEHICLES), methods],
        capture_output=True,
        text=True,
        env=env,
        cwd=src.parent,
        timeout=3600,
    )
    if res.returncode != 0:
        raise SystemExit(f"run failed for {src}:\n{res.stderr[-3000:]}")
    with np.load(dest) as z:
        return {k: z[k] for k in z.files}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("old", type=Path, nargs="?", help="work tree of the commit to compare against")
    ap.add_argument("--seconds", type=float, default=2.0, help="simulated seconds per maneuver")
    ap.add_argument("--tol", type=float, default=1e-9, help="largest difference allowed, relative to the range")
    ap.add_argument(
        "--floor",
        type=float,
        default=1e-6,
        help="smallest range a channel is compared against, relative to its largest magnitude",
    )
    ap.add_argument("--old-cache", type=Path, help="the other tree's results: reused if present, else written")
    ap.add_argument("--new-cache", type=Path, help="this tree's results are written there")
    ap.add_argument("--compare-only", action="store_true", help="compare the two cache files, run nothing")
    args = ap.parse_args(argv)
    if args.old is None:  # `make bench` runs every script without arguments
        print("compare_rhs_results: no other checkout given (python bench/compare_rhs_results.py OLD); skipped")
        return 0
    if args.compare_only:
        if args.old_cache is None or args.new_cache is None:
            raise SystemExit("--compare-only needs --old-cache and --new-cache")
        with np.load(args.old_cache) as z:
            old = {k: z[k] for k in z.files}
        with np.load(args.new_cache) as z:
            new = {k: z[k] for k in z.files}
        return report(old, new, args.floor, args.tol)
    with tempfile.TemporaryDirectory() as tmp:
        if args.old_cache is not None and args.old_cache.exists():
            with np.load(args.old_cache) as z:
                old = {k: z[k] for k in z.files}
        else:
            dest = args.old_cache if args.old_cache is not None else Path(tmp) / "old.npz"
            old = run_tree(args.old.resolve() / "src", dest, args.seconds)
        new = run_tree(
            HERE / "src", args.new_cache if args.new_cache is not None else Path(tmp) / "new.npz", args.seconds
        )
    return report(old, new, args.floor, args.tol)


def report(old: dict, new: dict, floor_rel: float, tol: float) -> int:
    """Print the worst differences of ``new`` against ``old``; 0 if within ``tol``, else 1."""
    if set(old) != set(new):
        print(f"different runs or channels: {sorted(set(old) ^ set(new))[:10]}")
        return 1
    scale: dict[str, float] = {}  # channel name -> its largest magnitude over every run
    for key, a in old.items():
        ch = key.split("|")[3]
        finite = a[np.isfinite(a)]
        if finite.size:
            scale[ch] = max(scale.get(ch, 0.0), float(np.max(np.abs(finite))))
    worst: dict[str, tuple[float, str]] = {}
    noise = (0.0, "")  # the worst difference of a channel under the floor, of its scale
    noise_keys = set()
    for key, a in old.items():
        b = new[key]
        if a.shape != b.shape:
            print(f"{key}: shapes {a.shape} and {b.shape}")
            return 1
        finite = np.isfinite(a) & np.isfinite(b)
        if not np.array_equal(np.isfinite(a), np.isfinite(b)):
            err = np.inf
        elif not finite.any():
            err = 0.0
        else:
            rng = float(np.ptp(a[finite]))
            diff = float(np.max(np.abs(b[finite] - a[finite])))
            sc = scale.get(key.split("|")[3], 0.0)
            if rng < floor_rel * sc or rng == 0.0:  # noise: against the channel's scale
                noise_keys.add(key)
                err = diff / sc if diff > 0.0 else 0.0
                if err > noise[0]:
                    noise = (err, key)
                continue
            err = diff / rng
        method = key.split("|")[2]
        if err > worst.get(method, (-1.0, ""))[0]:
            worst[method] = (err, key)
    for method, (err, key) in worst.items():
        print(f"  {method:18s} worst {err:.3e} of the range ({key})")
    n_signal = sum(1 for k in old if k not in noise_keys)
    print(
        f"  channels with a range under {floor_rel:g} of their scale ({len(old) - n_signal}): worst difference "
        f"{noise[0]:.3e} of the scale ({noise[1] or '-'})"
    )
    err, key = max(worst.values()) if worst else (0.0, "-")
    print(f"worst relative difference over {n_signal} channel runs with a signal: {err:.3e} of the range ({key})")
    return 0 if max(err, noise[0]) <= tol else 1


if __name__ == "__main__":
    sys.exit(main())
