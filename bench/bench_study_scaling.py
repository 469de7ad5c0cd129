"""How the study engine scales with workers, on the example study's definition, in one run.

Prints, with the machine's load (``uptime``) before and after:

1. **The driver's CPU per trial** (``time.process_time`` over the trial loop: robust to the load
   of the machine) with the model stubbed, for the driver as it is and with its storage work done
   the way it was before (``legacy``: Optuna's own cached storage, which re-reads every running
   trial on every read of the study, and one read and one write per constraint in ``tell``), for
   the driver evaluating itself (``workers=0``) and with 2 and 8 stubbed Dask workers (more
   trials in flight: the legacy re-read grows with them).
2. **Trials per second with 1, 2, 4 and 8 local Dask workers**, the model stubbed to a sleep of
   ``--run-ms`` x ``--runs`` per design (no CPU used by the "model": the workers may outnumber the
   cores), so what is measured is the engine alone -- the driver's Optuna ask and tell on the
   storage, the Dask scheduler, the transfers.  Throughput should grow in proportion to the
   workers until the driver or its storage saturates; the efficiency column shows where.  SQLite
   always; PostgreSQL when ``--postgres URL`` is given or ``OFFHIGHWAY_TEST_POSTGRES_URL`` is set
   (``.ci/postgres.sh`` starts a server), else skipped with a line saying so.
3. **The real example study** (``examples/front_axle_comfort.toml``: NSGA-II, three load cases x
   three scenarios, four constraints) with one and with two local workers, ``--real-rounds`` rounds
   in alternating order: maneuver runs per second of the trial loop, the workers' CPU per run (it
   rises when other processes share the cores) and the 2-worker / 1-worker ratio by round and its
   median (the goal: >= 1.7 on 2 cores).  Then, for scale, what the two cores give to a compiled
   loop with no study machinery at all: the batch runner on two numba threads over one.

Usage: ``python bench/bench_study_scaling.py [--run-ms 50] [--runs 9] [--trials-per-worker 12]
[--real-trials 24] [--real-rounds 4] [--skip-real] [--real-legacy] [--postgres URL]``
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time
import warnings
from dataclasses import replace
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "bench"))
from bench_study import batch_runner_scaling  # noqa: E402

EXAMPLE = ROOT / "examples" / "front_axle_comfort.toml"


def stub_evaluate(run_s: float, runs: int, constraint_names: list[str]):
    """An evaluate_designs stand-in: ``run_s`` x ``runs`` seconds of sleep per design, every
    constraint of the study met, the example's two objectives from the design's values."""

    def evaluate(spec_raw, source, designs):
        from offhighway.study.evaluate import COMPLETES, Outcome

        out = []
        for d in designs:
            if run_s > 0:
                time.sleep(run_s * runs)
            x = sum(float(v) for v in d.values()) if d else 0.0
            out.append(
                Outcome(
                    ok=True,
                    values=[x, -x],
                    runs=runs,
                    constraints={**{n: -1.0 for n in constraint_names}, COMPLETES: 0.0},
                    metrics={f"case {i % 3}/scenario {i // 3}/metric": float(i) for i in range(27)},
                )
            )
        return out

    return evaluate


def legacy_tell(study, trial, outcome) -> bool:
    """``tell`` as the driver wrote it before: one read and one write per constraint."""
    from optuna.exceptions import UpdateFinishedTrialError
    from optuna.trial import TrialState

    try:
        trial.set_user_attr(
            "outcome",
            {"metrics": outcome.metrics, "cpu_s": outcome.cpu_s, "runs": outcome.runs, "limits": list(outcome.limits)},
        )
        if outcome.ok:
            for name, value in outcome.constraints.items():
                trial.set_constraint(name, value)
            study.tell(trial, outcome.values, skip_if_finished=True)
        else:
            trial.set_user_attr("failure", outcome.reason or "failed")
            study.tell(trial, state=TrialState.FAIL, skip_if_finished=True)
    except UpdateFinishedTrialError:
        return False
    return True


def _no_warm_up() -> float:
    return 0.0


def example_spec(name: str, trials: int, folder: Path):
    from offhighway.study.spec import load_spec

    spec = load_spec(EXAMPLE)
    return replace(spec, name=name, trials=trials, source=str(folder / f"{name}.toml"))


def stubbed_run(
    folder: Path, storage: str, workers: int, trials: int, run_s: float, runs: int, legacy: bool = False
) -> dict:
    """The example study's definition with the model stubbed; ``legacy``: the driver's storage
    work as before (see the module's text)."""
    from offhighway.study import driver_storage, engine, evaluate

    name = f"sim-{workers}-{'legacy' if legacy else 'lean'}-{time.time_ns() % 10**10}"
    spec = example_spec(name, trials, folder)
    saved = engine.evaluate_designs, evaluate.warm_up, engine.tell, driver_storage.fits_this_optuna
    engine.evaluate_designs = stub_evaluate(run_s, runs, [c.name for c in spec.constraints])
    evaluate.warm_up = _no_warm_up
    if legacy:
        engine.tell = legacy_tell
        driver_storage.fits_this_optuna = lambda: False  # Optuna's own cached storage instead
    try:
        summary = engine.run_study(spec, storage=storage, workers=workers, progress=False, check=False)
    finally:
        engine.evaluate_designs, evaluate.warm_up, engine.tell, driver_storage.fits_this_optuna = saved
    summary["trials_per_s"] = summary["finished"] / summary["loop_s"]
    summary["cpu_ms"] = summary["driver_cpu_s"] / summary["finished"] * 1e3
    return summary


def real_run(folder: Path, workers: int, trials: int, legacy: bool = False) -> dict:
    """The real example study; ``legacy``: the driver's storage work as before."""
    from offhighway.study import driver_storage, engine

    spec = example_spec(f"real-{workers}-{time.time_ns() % 10**10}", trials, folder)
    saved = engine.tell, driver_storage.fits_this_optuna
    if legacy:
        engine.tell = legacy_tell
        driver_storage.fits_this_optuna = lambda: False
    try:
        return engine.run_study(spec, storage=f"sqlite:///{folder / 'real.db'}", workers=workers, progress=False)
    finally:
        engine.tell, driver_storage.fits_this_optuna = saved


def uptime() -> str:
    try:
        return subprocess.run(["uptime"], capture_output=True, text=True, timeout=5).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        return "load " + " ".join(f"{x:.2f}" for x in os.getloadavg())


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--run-ms", type=float, default=50.0, help="stubbed model time per maneuver run [ms]")
    ap.add_argument("--runs", type=int, default=9, help="maneuver runs per design (the example study: 9)")
    ap.add_argument("--trials-per-worker", type=int, default=16)
    ap.add_argument("--workers", default="1,2,4,8")
    ap.add_argument("--cpu-trials", type=int, default=48, help="trials of each driver-CPU measurement")
    ap.add_argument(
        "--real-trials",
        type=int,
        default=24,
        help="trials of the real example study, 1 worker (2 workers run twice as many)",
    )
    ap.add_argument(
        "--real-rounds",
        type=int,
        default=4,
        help="rounds of the real example study, each a 1-worker and a 2-worker study, in alternating order",
    )
    ap.add_argument("--skip-real", action="store_true", help="leave out the real example study")
    ap.add_argument(
        "--real-legacy",
        action="store_true",
        help="also the real example study with the driver's storage work as before (1 and 2 workers)",
    )
    ap.add_argument(
        "--postgres",
        default=os.environ.get("OFFHIGHWAY_TEST_POSTGRES_URL"),
        metavar="URL",
        help="also a PostgreSQL storage (default $OFFHIGHWAY_TEST_POSTGRES_URL; skipped if absent)",
    )
    args = ap.parse_args()
    warnings.simplefilter("ignore")
    counts = [int(w) for w in args.workers.split(",")]
    run_s = args.run_ms / 1e3
    print(f"machine: {os.cpu_count()} cores; {uptime()}")
    print(f"python {sys.version.split()[0]}; example study {EXAMPLE.name}")
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        sqlite = f"sqlite:///{folder / 'sim.db'}"

        print(
            f"\n1. driver CPU per trial, model stubbed ({args.cpu_trials} trials of the example's definition, SQLite):"
        )
        print(f"  {'evaluation':24s} {'legacy ms':>10s} {'now ms':>8s} {'ratio':>6s}")
        for label, w, sleep in (
            ("in the driver (0)", 0, 0.0),
            ("2 Dask workers", 2, run_s),
            ("8 Dask workers", 8, run_s),
        ):
            old = stubbed_run(folder, sqlite, w, args.cpu_trials, sleep, args.runs, legacy=True)
            new = stubbed_run(folder, sqlite, w, args.cpu_trials, sleep, args.runs)
            print(f"  {label:24s} {old['cpu_ms']:10.1f} {new['cpu_ms']:8.1f} {old['cpu_ms'] / new['cpu_ms']:6.2f}")

        storages = [("sqlite", sqlite)]
        if args.postgres:
            storages.append(("postgresql", args.postgres))
        else:
            print("\nPostgreSQL: no server given (--postgres URL or OFFHIGHWAY_TEST_POSTGRES_URL): skipped")
        for label, url in storages:
            print(
                f"\n2. {label}: model stubbed at {args.run_ms:g} ms x {args.runs} runs per design "
                f"({1 / (run_s * args.runs):.2f} designs/s per worker)"
            )
            print(
                f"  {'workers':>7s} {'trials':>6s} {'loop s':>7s} {'trials/s':>9s} {'ideal':>7s} {'efficiency':>10s} "
                f"{'driver CPU/trial':>16s}"
            )
            for w in counts:
                s = stubbed_run(folder, url, w, args.trials_per_worker * w, run_s, args.runs)
                ideal = w / (run_s * args.runs)
                print(
                    f"  {w:7d} {s['finished']:6d} {s['loop_s']:7.2f} {s['trials_per_s']:9.2f} {ideal:7.2f} "
                    f"{s['trials_per_s'] / ideal:10.2f} {s['cpu_ms']:13.1f} ms"
                )

        if not args.skip_real:
            print(
                f"\n3. the real example study ({EXAMPLE.name}), trial loop; {args.real_rounds} rounds in alternating order "
                "(the load of the machine drifts):"
            )
            print(
                f"  {'workers':>7s} {'trials':>6s} {'runs':>5s} {'loop s':>7s} {'runs/s':>7s} {'worker CPU/run':>14s} "
                f"{'driver CPU/trial':>16s}"
            )
            rates: dict[int, list[float]] = {1: [], 2: []}
            orders = [(1, 2) if r % 2 == 0 else (2, 1) for r in range(args.real_rounds)]
            for order in orders:
                for w in order:
                    s = real_run(folder, w, w * args.real_trials)
                    rates[w].append(s["runs"] / s["loop_s"])
                    print(
                        f"  {w:7d} {s['finished']:6d} {s['runs']:5d} {s['loop_s']:7.1f} {rates[w][-1]:7.2f} "
                        f"{s['cpu_s'] / max(s['runs'], 1) * 1e3:11.1f} ms {s['driver_cpu_s'] / s['finished'] * 1e3:13.1f} ms"
                    )
            ratios = [two / one for one, two in zip(rates[1], rates[2])]
            print(
                f"  2 workers / 1 worker: {', '.join(f'{r:.2f}x' for r in ratios)} by round, median "
                f"{statistics.median(ratios):.2f}x, {sum(rates[2]) / sum(rates[1]):.2f}x overall (goal >= 1.7)"
            )
            one_t, two_t = batch_runner_scaling()
            print(
                f"  what the cores give, in the same run: the batch runner's compiled loop (no study, no "
                f"Dask) on 2 threads is {two_t / one_t:.2f}x 1 thread"
            )
            if args.real_legacy:
                old = {w: real_run(folder, w, w * args.real_trials, legacy=True) for w in (1, 2)}
                r = {w: s["runs"] / s["loop_s"] for w, s in old.items()}
                print(
                    f"  legacy driver: 1 worker {r[1]:.2f} runs/s, 2 workers {r[2]:.2f} runs/s: {r[2] / r[1]:.2f}x "
                    f"(driver CPU/trial {old[2]['driver_cpu_s'] / old[2]['finished'] * 1e3:.0f} ms with 2)"
                )
    print(f"\nmachine after: {uptime()}")


if __name__ == "__main__":
    main()
