"""Kill a study's driver at an arbitrary moment (SIGKILL, mid-trial) and resume it with the same
command: no finished trial lost or repeated, the interrupted ones retried; and two drivers
sharing one study in a real PostgreSQL server cooperate."""

import os
import signal
import subprocess
import sys
from pathlib import Path
import time

import pytest

from offhighway.study.engine import finished_count, make_storage


def _command(path, *extra):
    """The driver's command line; the storage beside the study file (the CLI's default is the
    working directory) unless ``extra`` names one."""
    storage = [] if "--storage" in extra else ["--storage", f"sqlite:///{Path(path).with_suffix('.db')}"]
    return [
        sys.executable,
        "-m",
        "offhighway",
        "study",
        "run",
        str(path),
        "--workers",
        "0",
        "--no-progress",
        *storage,
        *extra,
    ]


def _study(url, name):
    import optuna

    return optuna.load_study(study_name=name, storage=make_storage(url))


def _snapshot(url, name):
    from optuna.trial import TrialState

    st = _study(url, name)
    return {
        t.number: (t.state, tuple(t.values) if t.values else None, dict(t.params))
        for t in st.get_trials()
        if t.state != TrialState.WAITING
    }


def _wait_for_complete(url, name, n, proc, timeout=240):
    from optuna.trial import TrialState

    t0 = time.time()
    while time.time() - t0 < timeout:
        if proc.poll() is not None:
            raise AssertionError(f"the driver ended early: {proc.stderr.read()[-2000:]}")
        try:
            st = _study(url, name)
            if len(st.get_trials(deepcopy=False, states=(TrialState.COMPLETE,))) >= n:
                return
        except Exception:  # the study is not created yet
            pass
        time.sleep(0.2)
    raise AssertionError("no progress")


def test_kill_and_resume(small_study):
    from optuna.trial import TrialState

    # the random sampler: a design repeated would be the resume's fault (NSGA-II's crossover may
    # legitimately redraw a parent)
    path = small_study(name="killed", sampler="random", trials=24, startup=4, batch=1)
    url = f"sqlite:///{path.with_suffix('.db')}"
    proc = subprocess.Popen(_command(path), stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    _wait_for_complete(url, "killed", 3, proc)
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait()
    before = _snapshot(url, "killed")
    running = [n for n, (s, _v, _p) in before.items() if s == TrialState.RUNNING]
    done_before = {n: v for n, v in before.items() if v[0] == TrialState.COMPLETE}
    assert len(done_before) >= 3

    r = subprocess.run(_command(path), capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr[-3000:]
    after = _snapshot(url, "killed")
    study = _study(url, "killed")
    assert finished_count(study) == 24
    for n, v in done_before.items():  # nothing finished is lost or changed
        assert after[n] == v
    assert not [n for n, (s, _v, _p) in after.items() if s == TrialState.RUNNING]
    trials = {t.number: t for t in study.get_trials()}
    for n in running:  # the interrupted ones failed, each retried once
        assert trials[n].state == TrialState.FAIL and "interrupted" in trials[n].user_attrs
        retries = [t for t in trials.values() if t.system_attrs.get("failed_trial") == n]
        assert len(retries) == 1
        # the retry keeps what of the design was drawn (all of it, or the first variables when the
        # kill came between two of the draw's writes) and draws the rest
        assert trials[n].params.items() <= retries[0].params.items()
        assert retries[0].state in (TrialState.COMPLETE, TrialState.FAIL)
    complete = [tuple(sorted(t.params.items())) for t in trials.values() if t.state == TrialState.COMPLETE]
    assert len(complete) == len(set(complete))  # no design evaluated twice


def _postgres_url():
    url = os.environ.get("OFFHIGHWAY_TEST_POSTGRES_URL")
    if url:
        return url
    if os.environ.get("OFFHIGHWAY_REQUIRE_POSTGRES"):
        pytest.fail("OFFHIGHWAY_REQUIRE_POSTGRES is set but no OFFHIGHWAY_TEST_POSTGRES_URL: .ci/postgres.sh failed")
    pytest.skip('no PostgreSQL server (run: eval "$(.ci/postgres.sh)")')


def test_two_drivers_share_one_postgresql_study(small_study):
    import optuna
    from optuna.trial import TrialState

    url = _postgres_url()
    name = f"shared-{os.getpid()}-{int(time.time())}"
    path = small_study(name=name, trials=12, startup=0, batch=1)
    storage = make_storage(url)
    procs = [
        subprocess.Popen(_command(path, "--storage", url), stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        for _ in range(2)
    ]
    outs = [p.communicate(timeout=600) for p in procs]
    for p, (_o, err) in zip(procs, outs):
        assert p.returncode == 0, err[-3000:]
    study = optuna.load_study(study_name=name, storage=storage)
    trials = study.get_trials()
    assert not [t for t in trials if t.state == TrialState.RUNNING]
    n = finished_count(study)
    assert 12 <= n <= 14  # each driver may overshoot by its one batch in flight
    drivers = {t.user_attrs["driver"]["pid"] for t in trials if "driver" in t.user_attrs}
    assert len(drivers) == 2  # both drivers evaluated trials
    assert len({t.number for t in trials}) == len(trials)
    optuna.delete_study(study_name=name, storage=storage)
