"""The engine with several Dask worker processes and the model stubbed to a fixed sleep: every
trial is told once, the batches are spread over the workers (mechanics only; the throughput per
worker count is bench/bench_study_scaling.py's)."""

from __future__ import annotations

import os
import sys
import time

import cloudpickle
import pytest

from offhighway.study import Study, engine, evaluate
from offhighway.study.evaluate import COMPLETES, Outcome
from offhighway.study.spec import spec_from_dict

RAW = {
    "study": {"name": "sim", "vehicle": "default", "sampler": "random", "trials": 24, "batch": 2},
    "variables": [{"path": "front_suspension.damper.coefficient", "low": 3000.0, "high": 14000.0}],
    "scenarios": [{"name": "bump", "maneuver": "bump"}],
    "objectives": [{"metric": "seat.a_w_z"}],
}


def _stub(spec_raw, source, designs):
    """Each design sleeps 50 ms and scores its damper coefficient; the worker's pid as a metric."""
    out = []
    for d in designs:
        time.sleep(0.05)
        x = float(d.get("front_suspension.damper.coefficient", 0.0))
        out.append(
            Outcome(ok=True, values=[x], constraints={COMPLETES: 0.0}, runs=1, metrics={"pid": float(os.getpid())})
        )
    return out


def _no_warm_up():
    return 0.0


@pytest.mark.slow
def test_four_workers_share_the_trials(tmp_path, monkeypatch):
    cloudpickle.register_pickle_by_value(sys.modules[__name__])
    monkeypatch.setattr(engine, "evaluate_designs", _stub)
    monkeypatch.setattr(evaluate, "warm_up", _no_warm_up)
    spec = spec_from_dict(RAW, source=str(tmp_path / "sim.toml"))
    st = Study(spec, f"sqlite:///{tmp_path / 'sim.db'}")
    summary = st.run(workers=4, progress=False)
    assert summary["finished"] == 24 and summary["failed"] == 0 and summary["runs"] == 24
    rows = [r for r in st.trials() if r.state == "COMPLETE"]
    assert len(rows) == 24
    for r in rows:  # each trial scored with its own design
        assert r.values["seat.a_w_z"] == pytest.approx(r.params["front_suspension.damper.coefficient"])
    pids = {r.metrics["pid"] for r in rows}
    assert len(pids) >= 2 and os.getpid() not in pids


def _logging_stub(log_path: str):
    """``_stub`` that also appends ``pid kind trim threads`` to ``log_path`` per call: ``kind``
    ``baseline`` for the base design's call (``[{}]``), else ``batch``; the worker's
    ``MALLOC_TRIM_THRESHOLD_`` and ``OMP_NUM_THREADS`` (``-`` where unset)."""

    def evaluate(spec_raw, source, designs):
        kind = "baseline" if list(designs) == [{}] else "batch"
        env = [os.environ.get(k, "-") for k in ("MALLOC_TRIM_THRESHOLD_", "OMP_NUM_THREADS")]
        with open(log_path, "a") as f:
            f.write(f"{os.getpid()} {kind} {' '.join(env)}\n")
        return _stub(spec_raw, source, designs)

    return evaluate


@pytest.mark.slow
def test_every_worker_builds_the_baseline_before_its_first_batch(tmp_path, monkeypatch):
    # a worker's first design fills the caches the study's designs share: done on every worker at
    # once, before the trial loop, it does not fall on one worker's first batch after another's
    cloudpickle.register_pickle_by_value(sys.modules[__name__])
    # what a default LocalCluster's nanny leaves in its parent's environment
    monkeypatch.setenv("MALLOC_TRIM_THRESHOLD_", "65536")
    log = tmp_path / "calls.log"
    monkeypatch.setattr(engine, "evaluate_designs", _logging_stub(str(log)))
    monkeypatch.setattr(evaluate, "warm_up", _no_warm_up)
    spec = spec_from_dict({**RAW, "study": {**RAW["study"], "trials": 8}}, source=str(tmp_path / "sim.toml"))
    st = Study(spec, f"sqlite:///{tmp_path / 'sim.db'}")
    st.run(workers=2, progress=False)
    calls = [line.split() for line in log.read_text().splitlines()]
    pids = {c[0] for c in calls}
    assert len(pids) == 2
    for pid in pids:
        kinds = [c[1] for c in calls if c[0] == pid]
        assert kinds[0] == "baseline" and kinds.count("baseline") == 1, kinds
    # the workers' environment: the numeric libraries on one thread, the C library's own trimming
    assert {(c[2], c[3]) for c in calls} == {("-", "1")}
    assert os.environ["MALLOC_TRIM_THRESHOLD_"] == "65536"  # the driver's own left as it was
    # a second run of the same study (its baseline stored) primes its new workers all the same
    log.write_text("")
    st.run(workers=2, trials=12, progress=False)
    calls = [line.split() for line in log.read_text().splitlines()]
    assert sorted(c[1] for c in calls[:2]) == ["baseline", "baseline"]
    assert len({c[0] for c in calls}) == 2


def test_the_local_cluster_keeps_a_users_worker_environment_but_the_trimming():
    import dask

    with dask.config.set({"distributed.nanny.pre-spawn-environ": {"MALLOC_TRIM_THRESHOLD_": 65536, "MY_VAR": "x"}}):
        cfg = engine.local_cluster_config()
    assert cfg["distributed.nanny.pre-spawn-environ"] == {"MY_VAR": "x"}
    assert cfg["distributed.admin.tick.interval"] == engine.LOCAL_CLUSTER_CONFIG["distributed.admin.tick.interval"]
