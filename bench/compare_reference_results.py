"""The multibody model's and the vehicle preparation's results of this checkout against another
one's, bit for bit: the counterpart of ``compare_rhs_results.py`` for what is not the real-time model.

Runs, in one subprocess per source tree (each with numba's on-disk cache of that tree):

* the K&C tables (every side, quantity and curve) and the static equilibrium of the three bundled
  vehicles and of a derived variant (the hydro tractor with another precharge and 800 kg of front
  weights: ``Vehicle.with_changes(..., masses=...)``);
* the multibody model (Exudyn) on every time-history standard maneuver, its first ``--seconds``,
  on the three bundled vehicles: every output channel.

Prints how many arrays were compared and lists those that differ with their largest difference;
exits 1 when any differs by more than ``--tol`` (default 0: bit for bit).  What it is for: a change
that should leave the results unchanged (a move, a split, annotations).  Pair like with like:
delete ``src/offhighway/**/__pycache__`` in both trees first, or in neither.

Usage: ``python bench/compare_reference_results.py OLD_CHECKOUT [--seconds 0.6] [--tol 0]
[--old-cache FILE.npz]`` where ``OLD_CHECKOUT`` is a work tree of the commit to compare against
(``git worktree add /tmp/base REF``); ``--old-cache`` keeps the other tree's results in FILE and
reuses them when it exists.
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
VEHICLES = ("default", "hydro", "mcpherson")

RUN = r"""
import sys, warnings
import numpy as np
import offhighway as oh
from offhighway.maneuvers.standard import time_history_names
warnings.simplefilter("ignore")
seconds, dest, names = float(sys.argv[1]), sys.argv[2], sys.argv[3].split(",")
arrays = {}
vehicles = {n: oh.load_vehicle(n) for n in names}
vehicles["derived"] = oh.load_vehicle("hydro").with_changes(
    {"front_suspension.strut.precharge_pressure": 3.0e6},
    masses=[{"name": "front weights", "mass": 800.0, "position": [0.9, 0.0, 0.75]}])
for vname, veh in vehicles.items():
    kc = oh.kinematics.kc_tables(veh)
    for side, tab in kc.tables.items():
        for q, a in tab.items():
            arrays[f"kc|{vname}|{side}|{q}"] = np.asarray(a, dtype=float)
    for q, a in kc.curves.items():
        arrays[f"kc|{vname}|curve|{q}"] = np.asarray(a, dtype=float)
    for k, v in vars(oh.equilibrium(veh)).items():
        try:
            arrays[f"eq|{vname}|{k}"] = np.asarray(v, dtype=float)
        except (TypeError, ValueError):
            pass                                  # a non-numeric field (names, notes)
for vname in names:
    veh = vehicles[vname]
    for man_name in time_history_names():
        res = oh.simulate(veh, oh.maneuvers.standard(man_name, veh, duration=seconds), model="mb")
        for ch in res.names():
            arrays[f"mb|{vname}|{man_name}|{ch}"] = np.asarray(res[ch], dtype=float)
        print(vname, man_name, flush=True)
np.savez(dest, **arrays)
"""


def run_tree(src: Path, dest: Path, seconds: float) -> dict:
    env = dict(os.environ, PYTHONPATH=str(src))
    res = subprocess.run(
        [sys.executable, "-c", RUN, str(seconds), str(dest), ",".join(VEHICLES)],
        capture_output=True,
        text=True,
        env=env,
        cwd=src.parent,
        timeout=7200,
    )
    if res.returncode != 0:
        raise SystemExit(f"run failed for {src}:\n{res.stderr[-3000:]}")
    with np.load(dest) as z:
        return {k: z[k] for k in z.files}


def report(old: dict, new: dict, tol: float) -> int:
    """Print the arrays of ``new`` that differ from ``old`` by more than ``tol``; 0 if none, else 1."""
    if set(old) != set(new):
        print(f"different arrays: {sorted(set(old) ^ set(new))[:10]}")
        return 1
    bad = []
    for key in sorted(old):
        a, b = old[key], new[key]
        if a.shape != b.shape:
            bad.append((key, f"shapes {a.shape} and {b.shape}"))
        elif not np.array_equal(np.isnan(a), np.isnan(b)):
            bad.append((key, "NaN in different places"))
        else:
            ok = ~np.isnan(a)
            diff = float(np.max(np.abs(a[ok] - b[ok]))) if ok.any() else 0.0
            if diff > tol:
                bad.append((key, f"{diff:.3e}"))
    groups = {g: sum(1 for k in old if k.startswith(g + "|")) for g in ("kc", "eq", "mb")}
    print(
        f"compared {len(old)} arrays (K&C {groups['kc']}, equilibrium {groups['eq']}, multibody {groups['mb']}): "
        f"{len(bad)} differ by more than {tol:g}"
    )
    for key, what in bad[:40]:
        print(f"  {key}: {what}")
    return 1 if bad else 0


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("old", type=Path, nargs="?", help="work tree of the commit to compare against")
    ap.add_argument("--seconds", type=float, default=0.6, help="simulated seconds per multibody run")
    ap.add_argument("--tol", type=float, default=0.0, help="largest absolute difference allowed")
    ap.add_argument("--old-cache", type=Path, help="the other tree's results: reused if present, else written")
    args = ap.parse_args(argv)
    if args.old is None:  # `make bench` runs every script without arguments
        print(
            "compare_reference_results: no other checkout given "
            "(python bench/compare_reference_results.py OLD); skipped"
        )
        return 0
    with tempfile.TemporaryDirectory() as tmp:
        if args.old_cache is not None and args.old_cache.exists():
            with np.load(args.old_cache) as z:
                old = {k: z[k] for k in z.files}
        else:
            dest = args.old_cache if args.old_cache is not None else Path(tmp) / "old.npz"
            old = run_tree(args.old.resolve() / "src", dest, args.seconds)
        new = run_tree(HERE / "src", Path(tmp) / "new.npz", args.seconds)
    return report(old, new, args.tol)


if __name__ == "__main__":
    sys.exit(main())
