"""The study driver's view of its storage: Optuna's cached RDB storage that also keeps, in memory,
the trials this driver has in flight.

Optuna's ``_CachedStorage`` keeps the finished trials and re-reads every unfinished one from the
database on each read of the study's trials, which every ``ask`` makes at least twice (the queue
of waiting trials, then the sampler).  A driver with ``2 x workers`` batches in flight holds tens
of running trials, so that re-read grew with the workers and dominated the driver's CPU.  The
trials a driver asked are written by that driver alone while they run (another driver only fails
them when their heartbeat is stale), so this storage keeps its own copy of them, updated by its own
writes, and re-reads only the unfinished trials it does not hold.

Every write still goes to the database first, in the same call, so what is stored (and a resume
after a SIGKILL) is what Optuna's own storage stores.  A trial leaves the driver's hands when it
is finished, or when a write finds it finished by another driver; from then on it is read from the
database again.  What a sampler may see late is only another driver's failing of a trial this
driver still holds as running.
"""

from __future__ import annotations

import copy
import json
from typing import Any

from optuna.exceptions import UpdateFinishedTrialError
from optuna.storages import RDBStorage, _CachedStorage
from optuna.trial import FrozenTrial, TrialState


def fits_this_optuna() -> bool:
    """Whether the installed Optuna has the private parts this storage builds on (its cache's
    fields, its database models and session helper).  Where it does not, the driver uses Optuna's
    own storage: the same trials, only the driver's CPU per trial higher."""
    try:
        from optuna.storages._cached_storage import _StudyInfo
        from optuna.storages._rdb import models
        from optuna.storages._rdb.storage import _create_scoped_session  # noqa: F401
    except ImportError:
        return False
    from sqlalchemy import orm

    orm.configure_mappers()  # the trial's relationships are back-references of others
    info = _StudyInfo()
    return (
        all(hasattr(info, a) for a in ("trials", "unfinished_trial_ids", "last_finished_trial_id"))
        and all(hasattr(_CachedStorage, a) for a in ("_add_trials_to_cache", "_read_trials_from_remote_storage"))
        and hasattr(RDBStorage, "_build_frozen_trial_from_trial_model")
        and all(
            hasattr(models.TrialModel, a)
            for a in (
                "trial_id",
                "study_id",
                "params",
                "values",
                "user_attributes",
                "system_attributes",
                "intermediate_values",
            )
        )
    )


class DriverStorage(_CachedStorage):
    """:class:`optuna.storages.RDBStorage` behind Optuna's cache, the driver's running trials held
    in memory (see the module's text).  ``held()`` counts them."""

    def __init__(self, backend: RDBStorage) -> None:
        super().__init__(backend)
        #: trial id -> the driver's copy of a trial it created or popped and has not finished
        self._held: dict[int, FrozenTrial] = {}

    # -- the trials this driver holds ---------------------------------------------------------

    def held(self) -> int:
        return len(self._held)

    def has_cache_fields(self) -> bool:
        """Whether Optuna's cache set the fields this storage reads (see :func:`fits_this_optuna`)."""
        return all(hasattr(self, a) for a in ("_studies", "_trial_id_to_study_id_and_number", "_lock", "_backend"))

    def _hold(self, study_id: int, trial: FrozenTrial) -> None:
        with self._lock:
            self._add_trials_to_cache(study_id, [trial])
            self._held[trial._trial_id] = trial

    def _release(self, trial_id: int) -> None:
        """Read ``trial_id`` from the database again from now on."""
        with self._lock:
            if self._held.pop(trial_id, None) is not None:
                study_id, _number = self._trial_id_to_study_id_and_number[trial_id]
                self._studies[study_id].unfinished_trial_ids.add(trial_id)

    def _written(self, trial_id: int, write, update) -> None:
        """``write()`` to the database, then ``update(copy)`` on the held copy (if held); a trial
        another driver finished meanwhile is released and the write's error raised."""
        try:
            write()
        except UpdateFinishedTrialError:
            self._release(trial_id)
            raise
        with self._lock:
            held = self._held.get(trial_id)
            if held is not None:
                update(held)

    # -- Optuna's storage interface -------------------------------------------------------------

    def create_new_trial(self, study_id: int, template_trial: FrozenTrial | None = None) -> int:
        trial_id = super().create_new_trial(study_id, template_trial)
        if template_trial is None:  # an ask's new trial: RUNNING, this driver's
            with self._lock:
                _sid, number = self._trial_id_to_study_id_and_number[trial_id]
                self._held[trial_id] = self._studies[study_id].trials[number]
        return trial_id

    def set_trial_state_values(self, trial_id: int, state: TrialState, values=None) -> bool:
        try:
            changed = self._backend.set_trial_state_values(trial_id, state=state, values=values)
        except UpdateFinishedTrialError:
            self._release(trial_id)
            raise
        if state == TrialState.RUNNING:
            if changed:  # a waiting trial popped by this driver's ask
                trial = self._backend.get_trial(trial_id)
                study_id, _number = self._trial_id_to_study_id_and_number[trial_id]
                self._hold(study_id, trial)
        else:
            self._release(trial_id)
        return changed

    def set_trial_param(self, trial_id: int, param_name: str, param_value_internal: float, distribution) -> None:
        def update(t: FrozenTrial) -> None:
            t.params[param_name] = distribution.to_external_repr(param_value_internal)
            t.distributions[param_name] = distribution

        self._written(
            trial_id,
            lambda: super(DriverStorage, self).set_trial_param(
                trial_id, param_name, param_value_internal, distribution
            ),
            update,
        )

    def set_trial_user_attr(self, trial_id: int, key: str, value: Any) -> None:
        self._written(
            trial_id,
            lambda: self._backend.set_trial_user_attr(trial_id, key=key, value=value),
            lambda t: t.user_attrs.__setitem__(key, json.loads(json.dumps(value))),
        )

    def set_trial_system_attr(self, trial_id: int, key: str, value: Any) -> None:
        self._written(
            trial_id,
            lambda: self._backend.set_trial_system_attr(trial_id, key=key, value=value),
            lambda t: t.system_attrs.__setitem__(key, json.loads(json.dumps(value))),
        )

    def set_trial_intermediate_value(self, trial_id: int, step: int, intermediate_value: float) -> None:
        self._written(
            trial_id,
            lambda: self._backend.set_trial_intermediate_value(trial_id, step, intermediate_value),
            lambda t: t.intermediate_values.__setitem__(step, float(intermediate_value)),
        )

    def record_heartbeats(self, trial_ids: list[int]) -> None:
        """A heartbeat for each of ``trial_ids`` in one transaction (Optuna's ``record_heartbeat``
        is a transaction per trial): the rows that exist updated in one statement, the missing
        ones added by Optuna's own call."""
        import sqlalchemy as sa
        from optuna.storages._rdb import models
        from optuna.storages._rdb.storage import _create_scoped_session

        if not trial_ids:
            return
        H = models.TrialHeartbeatModel
        with _create_scoped_session(self._backend.scoped_session, True) as session:
            have = {i for (i,) in session.query(H.trial_id).filter(H.trial_id.in_(sorted(trial_ids)))}
            if have:
                now = session.execute(sa.func.now()).scalar_one()
                session.execute(sa.update(H).where(H.trial_id.in_(sorted(have))).values(heartbeat=now))
        for trial_id in trial_ids:
            if trial_id not in have:
                self._backend.record_heartbeat(trial_id)

    def get_trial(self, trial_id: int) -> FrozenTrial:
        with self._lock:
            held = self._held.get(trial_id)
            if held is not None:
                return copy.deepcopy(held)  # a Trial changes its own copy as it suggests
        return super().get_trial(trial_id)

    def _read_trials_from_remote_storage(self, study_id: int) -> None:
        """Optuna's read of the new and the unfinished trials, less the trials this driver holds."""
        if not self._held:
            super()._read_trials_from_remote_storage(study_id)
            return
        with self._lock:
            if study_id not in self._studies:
                from optuna.storages._cached_storage import _StudyInfo

                self._studies[study_id] = _StudyInfo()
            study = self._studies[study_id]
            held = set(self._held)
            trials = _read_trials(
                self._backend, study_id, study.unfinished_trial_ids - held, study.last_finished_trial_id, held
            )
            if not trials:
                return
            self._add_trials_to_cache(study_id, trials)
            for trial in trials:
                if not trial.state.is_finished():
                    study.unfinished_trial_ids.add(trial._trial_id)
                    continue
                study.last_finished_trial_id = max(study.last_finished_trial_id, trial._trial_id)
                study.unfinished_trial_ids.discard(trial._trial_id)


def _read_trials(
    backend: RDBStorage, study_id: int, included: set[int], greater_than: int, excluded: set[int]
) -> list[FrozenTrial]:
    """The trials of ``study_id`` whose id is in ``included`` (those up to ``greater_than``) or
    above ``greater_than`` and not in ``excluded``: Optuna's query of ``RDBStorage._get_trials``
    with the exclusion added."""
    import sqlalchemy as sa
    from sqlalchemy import orm
    from optuna.storages._rdb import models
    from optuna.storages._rdb.storage import _create_scoped_session

    T = models.TrialModel
    included = {i for i in included if i <= greater_than}
    newer = T.trial_id > greater_than
    if excluded:
        newer = sa.and_(newer, T.trial_id.notin_(sorted(excluded)))
    where = sa.or_(T.trial_id.in_(sorted(included)), newer) if included else newer
    with _create_scoped_session(backend.scoped_session) as session:
        # the ids first (one small query; mostly none: nothing changed but this driver's own
        # trials), then the trials with their attributes only when there are any
        ids = [i for (i,) in session.query(T.trial_id).filter(T.study_id == study_id, where)]
        if not ids:
            return []
        query = (
            session.query(T)
            .options(
                orm.selectinload(T.params),
                orm.selectinload(T.values),
                orm.selectinload(T.user_attributes),
                orm.selectinload(T.system_attributes),
                orm.selectinload(T.intermediate_values),
            )
            .filter(T.trial_id.in_(ids))
            .order_by(T.trial_id)
        )
        return [backend._build_frozen_trial_from_trial_model(t) for t in query.all()]
