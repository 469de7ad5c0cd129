"""The driver's storage work, with the model stubbed (workers=0, no simulation): what it stores is
what Optuna's own storage stores, its writes per trial do not grow with the constraints (all of
them are one write), a trial another driver finished is released, and constraints stored one
attribute each (studies stored before) still read by name."""

from __future__ import annotations

import pytest

from offhighway.study import driver_storage, engine
from offhighway.study.evaluate import COMPLETES, Outcome
from offhighway.study.spec import spec_from_dict

METRICS = ["tyre_load.min_ratio_front", "tyre_load.min_ratio_rear", "seat.a_w_z", "tyre_load.dlc_front"]


def _raw(name: str, sampler: str, constraints: int, trials: int) -> dict:
    return {
        "study": {
            "name": name,
            "vehicle": "default",
            "sampler": sampler,
            "population": 4,
            "trials": trials,
            "startup_trials": 2,
            "seed": 3,
        },
        "variables": [
            {"path": "front_suspension.damper.coefficient", "low": 3000.0, "high": 14000.0},
            {"path": "front_suspension.spring.rate", "low": 1.0e5, "high": 1.6e5},
        ],
        "scenarios": [{"name": "bump", "maneuver": "bump"}],
        "objectives": [{"metric": "seat.a_w_z"}, {"metric": "tyre_load.dlc_front"}],
        "constraints": [
            {"name": f"c{i}", "metric": METRICS[i % len(METRICS)], "upper": 1.0 + i} for i in range(constraints)
        ],
    }


def _stub(spec):
    """Scores a design from its values alone: two objectives, constraint ``ci`` = x - i (some met,
    some not), every design completes."""
    names = [c.name for c in spec.constraints]

    def evaluate(_raw, _source, designs):
        out = []
        for d in designs:
            x = sum(float(v) for v in d.values()) * 1e-5 if d else 0.5
            out.append(
                Outcome(
                    ok=True,
                    values=[x, 1.0 / (1.0 + x)],
                    runs=1,
                    constraints={**{n: x - i for i, n in enumerate(names)}, COMPLETES: 0.0},
                )
            )
        return out

    return evaluate


def _run(tmp_path, monkeypatch, name, sampler="random", constraints=1, trials=6, plain=False):
    spec = spec_from_dict(_raw(name, sampler, constraints, trials), source=str(tmp_path / f"{name}.toml"))
    monkeypatch.setattr(engine, "evaluate_designs", _stub(spec))
    if plain:  # Optuna's own storage, as the driver falls back to on an Optuna it does not fit
        monkeypatch.setattr(driver_storage, "fits_this_optuna", lambda: False)
    url = f"sqlite:///{tmp_path / (name + '.db')}"
    summary = engine.run_study(spec, storage=url, workers=0, progress=False, check=False)
    assert summary["finished"] == trials
    return spec, url


def test_the_installed_optuna_fits_the_driver_storage(tmp_path):
    """The comparison below runs the held path for real: the installed Optuna has what the driver's
    storage builds on (on one that does not, the driver uses Optuna's own storage)."""
    assert driver_storage.fits_this_optuna()
    backend = engine.make_storage(f"sqlite:///{tmp_path / 'fits.db'}")
    assert driver_storage.DriverStorage(backend).has_cache_fields()


def _stored(spec, url):
    study = engine.open_study(spec, url, create=False)
    return [
        (t.number, t.state.name, t.params, t.values, engine.trial_constraints(t))
        for t in study.get_trials(deepcopy=False)
    ]


@pytest.mark.parametrize("sampler", ["random", "nsga2"])
def test_the_driver_storage_stores_what_optunas_storage_stores(tmp_path, monkeypatch, sampler):
    """Deterministic samplers, one driver: the same trials (designs, values, constraints by name)
    through the driver's storage as through Optuna's."""
    spec, url = _run(tmp_path, monkeypatch, "held", sampler, constraints=3, trials=10)
    with monkeypatch.context() as m:
        spec_p, url_p = _run(tmp_path, m, "plain", sampler, constraints=3, trials=10, plain=True)
    held, plain = _stored(spec, url), _stored(spec_p, url_p)
    assert held == plain
    names = {"c0", "c1", "c2", COMPLETES}
    for _n, state, params, values, cons in held:
        assert state == "COMPLETE" and set(cons) == names
        x = sum(params.values()) * 1e-5  # the stub's own scoring, by name
        assert values[0] == pytest.approx(x) and cons["c2"] == pytest.approx(x - 2)


def _writes_per_trial(tmp_path, monkeypatch, constraints: int) -> float:
    """Statements that write (INSERT, UPDATE, DELETE) per trial: the difference between a run to
    8 trials and its resumption to 16, so the study's creation and the baseline drop out."""
    import sqlalchemy as sa

    counts = {"n": 0}
    real = engine.make_storage

    def counting(url):
        storage = real(url)

        def count(_conn, _cursor, statement, *_a):
            if statement.lstrip().split(None, 1)[0].upper() in ("INSERT", "UPDATE", "DELETE"):
                counts["n"] += 1

        sa.event.listen(storage.engine, "before_cursor_execute", count)
        return storage

    monkeypatch.setattr(engine, "make_storage", counting)
    name = f"w{constraints}"
    spec = spec_from_dict(_raw(name, "random", constraints, 8), source=str(tmp_path / f"{name}.toml"))
    monkeypatch.setattr(engine, "evaluate_designs", _stub(spec))
    url = f"sqlite:///{tmp_path / (name + '.db')}"
    engine.run_study(spec, storage=url, workers=0, progress=False, check=False)
    before = counts["n"]
    engine.run_study(spec, storage=url, trials=16, workers=0, progress=False, check=False)
    return (counts["n"] - before) / 8


def test_writes_per_trial_do_not_grow_with_the_constraints(tmp_path, monkeypatch):
    one = _writes_per_trial(tmp_path, monkeypatch, 1)
    eight = _writes_per_trial(tmp_path, monkeypatch, 8)
    assert eight == one  # one write holds every constraint (per-constraint writes: +7 here)
    # by hand, per trial: the trial's row, its number and its state (3), the heartbeat, the
    # driver's mark and the outcome (3), the two parameters, the constraints, the two objective
    # values: 11 (a round of heartbeats for the trials in flight may add one)
    assert one <= 12


def test_a_trial_finished_by_another_driver_is_released(tmp_path, monkeypatch):
    """Another driver fails this driver's running trial (its heartbeat stale): this driver's tell
    says so (False), and its next read sees the trial as the storage holds it."""
    import optuna
    from optuna.trial import TrialState

    spec = spec_from_dict(_raw("rel", "random", 1, 4), source=str(tmp_path / "rel.toml"))
    url = f"sqlite:///{tmp_path / 'rel.db'}"
    with engine.quiet_optuna():
        study = engine.open_study(spec, url, driver=True)
        trial = study.ask()
        engine.suggest(trial, spec)
        assert study._storage.held() == 1
        other = optuna.load_study(study_name=spec.name, storage=engine.make_storage(url))
        other._storage.set_trial_state_values(trial._trial_id, state=TrialState.FAIL)
        outcome = Outcome(ok=True, values=[1.0, 0.5], constraints={"c0": -1.0, COMPLETES: 0.0})
        assert engine.tell(study, trial, outcome) is False
        assert study._storage.held() == 0
        [t] = study.get_trials(deepcopy=False)
        assert t.state == TrialState.FAIL


def test_constraints_stored_one_attribute_each_read_by_name():
    """A study stored before: each constraint its own ``constraints:<name>`` attribute, no names in
    the outcome."""
    import optuna
    from optuna.trial import TrialState

    old = optuna.trial.create_trial(
        state=TrialState.COMPLETE,
        values=[1.0],
        system_attrs={"constraints:wheel lift": -0.2, f"constraints:{COMPLETES}": 0.0},
        user_attrs={"outcome": {"metrics": {}}},
    )
    assert engine.trial_constraints(old) == {"wheel lift": -0.2, COMPLETES: 0.0}
    new = optuna.trial.create_trial(
        state=TrialState.COMPLETE,
        values=[1.0],
        system_attrs={"constraints": [-0.2, 0.0]},
        user_attrs={"outcome": {"constraint_names": ["wheel lift", COMPLETES]}},
    )
    assert engine.trial_constraints(new) == {"wheel lift": -0.2, COMPLETES: 0.0}


def test_heartbeats_of_the_trials_in_flight_in_one_transaction(tmp_path):
    """``record_heartbeats`` renews the heartbeat rows that exist and adds the missing ones: what a
    heartbeat per trial does (the stale-trial check reads them)."""
    import time

    from optuna.storages._rdb import models

    spec = spec_from_dict(_raw("beat", "random", 1, 4), source=str(tmp_path / "beat.toml"))
    url = f"sqlite:///{tmp_path / 'beat.db'}"
    with engine.quiet_optuna():
        study = engine.open_study(spec, url, driver=True)
        storage = study._storage
        a, b = study.ask(), study.ask()
        storage.record_heartbeat(a._trial_id)

        def beats():
            with storage._backend.engine.connect() as conn:
                H = models.TrialHeartbeatModel.__table__
                return dict(conn.execute(H.select().with_only_columns(H.c.trial_id, H.c.heartbeat)).all())

        first = beats()
        assert set(first) == {a._trial_id}
        time.sleep(1.1)  # SQLite's CURRENT_TIMESTAMP counts whole seconds
        storage.record_heartbeats([a._trial_id, b._trial_id])
        second = beats()
        assert set(second) == {a._trial_id, b._trial_id}
        assert second[a._trial_id] > first[a._trial_id]
