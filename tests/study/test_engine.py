"""A small study end to end: SQLite storage, a Dask LocalCluster of two workers; the stored
trials, their Pareto set, a stored objective reproduced by a direct simulation of that design;
the best design written as a vehicle file; a design that cannot run recorded as failed."""

import numpy as np
import pytest

import offhighway as oh
from offhighway.comfort.metrics import evaluate as seat_eval
from offhighway.maneuvers import standard
from offhighway.study.pareto import pareto_mask


@pytest.fixture(scope="module")
def finished(tmp_path_factory):
    from .conftest import small_study_text

    d = tmp_path_factory.mktemp("study")
    path = d / "small.toml"
    path.write_text(small_study_text(trials=8, startup=4, batch=2))
    st = oh.study.load(path, f"sqlite:///{d / 'small.db'}")
    summary = st.run(workers=2, progress=False)
    return st, summary


def test_trials_stored_and_counted(finished):
    st, summary = finished
    rows = st.trials()
    assert summary["total_finished"] == 8 and len(rows) == 8
    assert {r.state for r in rows} <= {"COMPLETE", "FAIL"}
    complete = [r for r in rows if r.state == "COMPLETE"]
    assert len(complete) >= 6
    for r in complete:
        assert set(r.values) == {"comfort", "front tyre load"}
        assert set(r.constraints) == {"wheel lift", "runs to the end"}
        assert r.constraints["runs to the end"] == 0.0  # no design of this study overturns
        assert {"as built/rough/seat.a_w_z", "rear implement/rough/seat.a_w_z"} <= set(r.metrics)
    # the four start-up designs are the enqueued space-filling ones
    startup = st.optuna_study().trials[:4]
    assert all(t.user_attrs.get("startup") == "sobol" for t in startup)


def test_pareto_set_is_non_dominated(finished):
    st, _ = finished
    front = st.pareto()
    feasible = [r for r in st.trials() if r.state == "COMPLETE" and all(v <= 0 for v in r.constraints.values())]
    vals = np.array([[r.values["comfort"], r.values["front tyre load"]] for r in feasible])
    for r in front:
        p = np.array([r.values["comfort"], r.values["front tyre load"]])
        dominated = np.all(vals <= p, axis=1) & np.any(vals < p, axis=1)
        assert not dominated.any()
    assert sum(pareto_mask(vals, ["minimize", "minimize"])) == len(front)


def test_stored_objective_reproduced_by_a_direct_simulation(finished):
    st, _ = finished
    r = st.pareto()[0]
    base = oh.load_vehicle()
    lc = st.spec.load_cases[1]  # the rear implement
    design = base.with_changes(
        {
            "front_suspension.damper.coefficient": r.params["front_suspension.damper.coefficient"],
            "front_suspension.spring.rate": r.params["front_suspension.spring.rate"],
        }
    )
    veh = design.with_masses(lc.masses)
    man = standard("iso5008-rough", base.with_masses(lc.masses), duration=3.0)
    res = oh.simulate(veh, man)
    fs = 1.0 / (res.t[1] - res.t[0])
    a_wz = seat_eval(res["seat.ax"], res["seat.ay"], res["seat.az"], fs)["z"]["rms"]
    assert r.metrics["rear implement/rough/seat.a_w_z"] == pytest.approx(a_wz, rel=1e-9)
    both = [r.metrics[f"{lc}/rough/seat.a_w_z"] for lc in ("as built", "rear implement")]
    assert r.values["comfort"] == pytest.approx(max(both), rel=1e-12)


def test_best_design_written_as_a_vehicle_file(finished, tmp_path):
    st, _ = finished
    path = st.best(tmp_path / "best.toml")
    veh = oh.load_vehicle(path)
    r = st.pareto()[0]
    assert veh.raw["front_suspension"]["damper"]["coefficient"] == pytest.approx(
        r.params["front_suspension.damper.coefficient"]
    )
    assert "trial" in path.read_text().splitlines()[0]


def test_resume_with_more_trials_and_failed_designs_recorded(finished, tmp_path):
    """A design whose spring cannot hold the load fails with the reason; the study goes on."""
    from .conftest import small_study_text

    text = small_study_text(name="soft", trials=4, startup=4, batch=4).replace("low = 100000.0", "low = 20000.0")
    path = tmp_path / "soft.toml"
    path.write_text(text)
    st = oh.study.load(path, f"sqlite:///{tmp_path / 'soft.db'}")
    st.run(workers=0, progress=False)
    rows = st.trials()
    assert len(rows) == 4
    failed = [r for r in rows if r.state == "FAIL"]
    assert failed and all("NoEquilibriumError" in r.failure or "stop" in r.failure for r in failed)
    st.run(trials=6, workers=0, progress=False)
    assert len(st.trials()) == 6


def test_report_of_the_stored_study(finished, tmp_path):
    import csv

    st, _ = finished
    html_path = st.report(tmp_path / "report")
    html = html_path.read_text()
    for r in st.pareto():
        assert f">{r.number}" in html
    assert "baseline" in html and "ISO 2631" in html
    with open(tmp_path / "report" / "trials.csv", newline="") as fh:
        rows = [row for row in csv.reader(fh) if row and not row[0].startswith("#")]
    assert len(rows) == 1 + 8  # header + one row per trial
    header = rows[0]
    assert header[0] == "number" and any(h.startswith("comfort") for h in header)


def test_study_reopened_from_its_storage_alone(finished):
    st, _ = finished
    again = oh.study.from_storage(st.storage)
    assert again.spec.fingerprint() == st.spec.fingerprint()
    assert [r.number for r in again.trials()] == [r.number for r in st.trials()]


def test_a_design_drawn_again_is_not_run_again(tmp_path):
    """A categorical-only design space of four designs and eight trials: every design is run once,
    the trials that draw it again carry its outcome (and say whose)."""
    from .conftest import small_study_text

    text = small_study_text(name="few", sampler="random", trials=8, startup=0, batch=2)
    text = text.replace("low = 3000.0\nhigh = 14000.0\nlog = true", "choices = [4000.0, 9000.0]")
    text = text.replace("low = 100000.0\nhigh = 160000.0", "choices = [110000.0, 150000.0]")
    path = tmp_path / "few.toml"
    path.write_text(text)
    st = oh.study.load(path, f"sqlite:///{tmp_path / 'few.db'}")
    summary = st.run(workers=0, progress=False)
    trials = st.optuna_study().trials
    repeats = [t for t in trials if "same_design_as" in t.user_attrs]
    assert summary["finished"] == 8 and repeats
    assert summary["runs"] == 2 * (8 - len(repeats))  # two load cases per design run
    by_number = {t.number: t for t in trials}
    for t in repeats:
        first = by_number[t.user_attrs["same_design_as"]]
        assert t.params == first.params and t.values == first.values and "same_design_as" not in first.user_attrs


def test_runs_on_a_scheduler_given_by_its_address(tmp_path):
    """The path for a real cluster: a separately started Dask scheduler with its own worker,
    reached by address only."""
    from distributed import LocalCluster
    from .conftest import small_study_text

    path = tmp_path / "remote.toml"
    path.write_text(small_study_text(name="remote", sampler="random", trials=3, startup=0, batch=1))
    with LocalCluster(n_workers=1, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        summary = oh.study.load(path, f"sqlite:///{tmp_path / 'remote.db'}").run(
            scheduler=cluster.scheduler_address, progress=False
        )
        assert summary["total_finished"] == 3 and summary["runs"] == 6
        # the designs were evaluated on that cluster's worker: it holds the study's context
        from distributed import Client

        with Client(cluster.scheduler_address) as client:
            held = client.run(_study_contexts)
        assert [any(str(path.resolve()) in k for k in keys) for keys in held.values()] == [True]


def _study_contexts():
    from offhighway.study import evaluate

    return list(evaluate._CONTEXTS)
