"""How the study engine scales with workers when the model costs a fixed time per run.

The model's evaluation is stubbed: each design sleeps ``--run-ms`` x runs per design and returns
fixed objective values, so what is measured is the engine alone -- the driver's Optuna ask and
tell on the storage, the Dask scheduler, the transfers -- with 1, 2, 4 and 8 local Dask worker
processes (no CPU used by the "model": the workers may outnumber the cores).  Throughput
(trials per second over the trial loop) should grow in proportion to the workers until the
driver or its storage saturates; the table shows where.  SQLite always; PostgreSQL when
``--postgres URL`` is given (``.ci/postgres.sh`` starts a server in CI), else skipped.

Usage: ``python bench/bench_study_scaling.py [--run-ms 200] [--runs 6] [--trials-per-worker 12]``
"""
from __future__ import annotations

import argparse
import tempfile
import time
import warnings
from pathlib import Path


STUDY = """
[study]
name = "{name}"
vehicle = "default"
sampler = "random"
trials = {trials}
seed = 1
batch = {batch}

[[variables]]
path = "front_suspension.damper.coefficient"
low = 3000.0
high = 14000.0

[[variables]]
path = "front_suspension.spring.rate"
low = 100000.0
high = 160000.0

[[scenarios]]
name = "bump"
maneuver = "bump"

[[objectives]]
metric = "seat.a_w_z"

[[objectives]]
metric = "tyre_load.dlc_front"
"""


def stub_evaluate(run_s: float, runs: int):
    """An evaluate_designs stand-in: ``run_s`` x ``runs`` seconds of sleep per design."""
    def evaluate(spec_raw, source, designs):
        import os
        from offhighway.study.evaluate import COMPLETES, Outcome
        out = []
        for d in designs:
            time.sleep(run_s * runs)
            x = sum(float(v) for v in d.values()) if d else 0.0
            out.append(Outcome(ok=True, values=[x, -x], constraints={COMPLETES: 0.0}, runs=runs,
                               metrics={"worker_pid": float(os.getpid())}))
        return out
    return evaluate


def _no_warm_up() -> float:
    return 0.0


def run(folder: Path, storage: str, workers: int, trials: int, run_s: float, runs: int, batch: int) -> dict:
    import offhighway as oh
    from offhighway.study import engine, evaluate
    name = f"sim-{workers}-{int(time.time() * 1e3) % 10 ** 8}"
    path = folder / f"{name}.toml"
    path.write_text(STUDY.format(name=name, trials=trials, batch=batch))
    real_eval, real_warm = engine.evaluate_designs, evaluate.warm_up
    engine.evaluate_designs, evaluate.warm_up = stub_evaluate(run_s, runs), _no_warm_up
    try:
        summary = oh.study.load(path, storage).run(workers=workers, progress=False)
    finally:
        engine.evaluate_designs, evaluate.warm_up = real_eval, real_warm
    summary["trials_per_s"] = summary["finished"] / summary["loop_s"]
    summary["ideal_per_s"] = workers / (run_s * runs) if run_s > 0 else float("inf")
    return summary


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--run-ms", type=float, default=200.0, help="stubbed model time per maneuver run [ms]")
    ap.add_argument("--runs", type=int, default=6, help="maneuver runs per design (the example study: 6)")
    ap.add_argument("--trials-per-worker", type=int, default=12)
    ap.add_argument("--workers", default="1,2,4,8")
    ap.add_argument("--batch", type=int, default=0, help="designs per task (0: the engine's automatic choice)")
    ap.add_argument("--postgres", default=None, metavar="URL", help="also a PostgreSQL storage (skipped if absent)")
    args = ap.parse_args()
    warnings.simplefilter("ignore")
    counts = [int(w) for w in args.workers.split(",")]
    run_s = args.run_ms / 1e3
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        storages = [("sqlite", f"sqlite:///{folder / 'sim.db'}")]
        if args.postgres:
            storages.append(("postgresql", args.postgres))
        else:
            print("PostgreSQL: no server given (--postgres URL): skipped")
        for label, url in storages:
            print(f"\n{label}: model stubbed at {args.run_ms:g} ms x {args.runs} runs per design "
                  f"({1 / (run_s * args.runs):.2f} designs/s per worker)")
            print(f"  {'workers':>7s} {'trials':>6s} {'loop s':>7s} {'trials/s':>9s} {'ideal':>7s} {'efficiency':>10s} "
                  f"{'driver CPU/trial':>16s}")
            for w in counts:
                s = run(folder, url, w, args.trials_per_worker * w, run_s, args.runs, args.batch)
                print(f"  {w:7d} {s['finished']:6d} {s['loop_s']:7.2f} {s['trials_per_s']:9.2f} {s['ideal_per_s']:7.2f} "
                      f"{s['trials_per_s'] / s['ideal_per_s']:10.2f} {s['driver_cpu_s'] / s['finished'] * 1e3:13.1f} ms")


if __name__ == "__main__":
    main()
