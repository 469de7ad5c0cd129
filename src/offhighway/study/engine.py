"""The study engine: Optuna (ask-and-tell, RDB storage) drives, Dask distributed evaluates.

* **Storage**: an SQLite file by default (``sqlite:///<name>.db`` in the working directory,
  :meth:`~offhighway.study.spec.StudySpec.default_storage`), any SQLAlchemy URL
  (``postgresql://user:pw@host/db``) for many drivers on many hosts.  The driver reads and writes
  it through :class:`~offhighway.study.driver_storage.DriverStorage`, which holds the trials it
  has in flight in memory; a trial's constraints are one write.  The study
  file's data is stored with the study, so ``report`` and ``best`` need only the storage.
* **Samplers**: ``nsga2``, ``tpe`` (multivariate), ``gp``, ``random``, and ``doe`` (scrambled
  Sobol points for every trial); ``startup_trials`` space-filling designs (Sobol or Latin
  hypercube, enqueued once per study) before any sampler.  Constraints go to the samplers as
  Optuna's ``constraints`` list of the trial (feasible when <= 0; one write per trial), their
  names in the trial's ``outcome`` (:func:`trial_constraints` reads both forms).
* **Workers**: a Dask ``LocalCluster`` (processes, one thread each) by default or any scheduler
  address; each task scores a batch of designs (:func:`~offhighway.study.evaluate.evaluate_designs`)
  so scheduling costs little; every worker loads the compiled model before the first task.
  ``workers=0`` evaluates in the driver process (no Dask; for debugging).
* **Robustness**: a design whose run fails is told FAIL with the reason; the driver records a
  heartbeat for the trials it has in flight, so a killed driver's trials become stale and are
  retried (at once when the dead driver ran on this host, else after the grace period), by
  whichever driver starts next; ``trials`` is the number of finished trials the study should
  reach, so the same command resumes a study.
"""

from __future__ import annotations

import contextlib
import math
import os
import socket
import time
import warnings
from dataclasses import asdict, replace
from typing import Any, Sequence

import numpy as np

from ..errors import InvalidValueError, OffhighwayError, SimulationError
from .evaluate import Outcome, evaluate_designs
from .spec import StudySpec

#: seconds between a driver's heartbeats for its trials in flight, and the age after which
#: another driver treats them as stale
HEARTBEAT_S = 10
GRACE_S = 60
#: age after which a running trial that no driver has marked (killed between Optuna's ask and
#: the driver's mark, two writes apart) is stale
ORPHAN_GRACE_S = 20
MAX_RETRY = 3
_HOST = socket.gethostname()


@contextlib.contextmanager
def quiet_optuna():
    """Optuna's notices about the features this engine uses on purpose (the heartbeat outside
    ``Study.optimize``, experimental flags) silenced; its logging at WARNING."""
    import optuna

    optuna.logging.set_verbosity(optuna.logging.WARNING)
    with warnings.catch_warnings():
        warnings.filterwarnings("ignore", category=optuna.exceptions.ExperimentalWarning)
        warnings.filterwarnings("ignore", message="Heartbeat of storage is supposed to be used")
        yield


class StudyMismatchError(InvalidValueError):
    """The stored study was created from a different study definition."""


def make_storage(url: str):
    """An Optuna RDB storage with heartbeats and the retry of stale trials."""
    from optuna.storages import RDBStorage

    kwargs = {}
    if url.startswith("sqlite"):
        kwargs["engine_kwargs"] = {"connect_args": {"timeout": 60}}
    else:
        kwargs["engine_kwargs"] = {"pool_pre_ping": True}
        if url.startswith("postgresql") and "connect_timeout=" not in url:  # libpq's bound on connecting
            kwargs["engine_kwargs"]["connect_args"] = {"connect_timeout": CONNECT_TIMEOUT_S}
    try:
        with quiet_optuna():
            storage = RDBStorage(
                url,
                heartbeat_interval=HEARTBEAT_S,
                grace_period=GRACE_S,
                heartbeat_stale_trial_callback=retry_interrupted,
                **kwargs,
            )
        if url.startswith("sqlite"):
            _write_ahead_log(storage.engine)
    except Exception as exc:  # SQLAlchemy's errors: a wrong URL, a server not reachable
        raise InvalidValueError(
            "<argument>", "storage", mask_url(url), f"cannot open the storage: {one_line(exc)}"
        ) from None
    return storage


def retry_interrupted(study, trial) -> None:
    """Enqueue an interrupted trial's design again (at most :data:`MAX_RETRY` times): its
    parameters and the retry history only, none of the dead driver's marks."""
    import optuna
    from optuna.trial import TrialState

    history = list(trial.system_attrs.get("retry_history", [])) + [trial.number]
    if len(history) > MAX_RETRY:
        return
    user = {k: v for k, v in trial.user_attrs.items() if k == "startup"}
    user["retry_of"] = trial.number
    study.add_trial(
        optuna.create_trial(
            state=TrialState.WAITING,
            params=trial.params,
            distributions=trial.distributions,
            user_attrs=user,
            system_attrs={"failed_trial": trial.number, "retry_history": history},
        )
    )


def _write_ahead_log(engine) -> None:
    """SQLite in write-ahead-log mode with ``synchronous = NORMAL``: a commit no longer waits for
    the disk (a driver writes a dozen per trial).  The database stays consistent when a process is
    killed; a power cut may lose the last commits, never corrupt the file."""
    import sqlalchemy as sa

    def pragmas(dbapi_connection, _record):
        cur = dbapi_connection.cursor()
        cur.execute("PRAGMA journal_mode=WAL")
        cur.execute("PRAGMA synchronous=NORMAL")
        cur.close()

    sa.event.listen(engine, "connect", pragmas)
    engine.dispose()  # connections opened before the listener reopen with it


#: libpq keys (and query parameters) whose value is a secret
_SECRET_KEYS = ("password", "sslpassword")
#: a URL in free text: a scheme, ``://``, then everything up to white space or a quote
_URL_IN_TEXT = r"[A-Za-z][A-Za-z0-9+.\-]*://\S*"
#: a ``key = value`` conninfo pair whose key names a secret: a single-quoted value (backslash
#: escapes) or a bare one up to white space
_CONNINFO_SECRET = r"(?i)\b((?:ssl)?password)(\s*=\s*)('(?:[^'\\]|\\.)*'?|[^\s'&]*)"


def _mask_one_url(url: str) -> str:
    """A single URL with the password of its userinfo and its secret query parameters masked.

    The userinfo is what precedes the last ``@`` before the query: SQLAlchemy reads a password
    up to the first ``@`` after the user, libpq up to the first ``@`` or ``/``, so a password
    holding ``/``, ``?`` or an unencoded ``@`` is masked whole by either reading (over-masking
    a database name with an ``@`` is harmless).  Query keys are compared percent-decoded
    (libpq decodes them), and a query value that is itself a conninfo string is masked inside."""
    import re
    from urllib.parse import unquote_plus

    scheme, sep, rest = url.partition("://")
    if not sep:
        return url
    first_at = rest.find("@")
    if first_at >= 0:
        q = rest.find("?", first_at)
        last_at = (rest[:q] if q >= 0 else rest).rfind("@")
        userinfo, rest = rest[:last_at], rest[last_at:]
        if ":" in userinfo:
            userinfo = userinfo[: userinfo.index(":")] + ":***"
        rest = userinfo + rest
    head, qmark, query = rest.partition("?")
    if qmark:
        params = []
        for part in query.split("&"):
            key, eq, value = part.partition("=")
            name = unquote_plus(key).strip().lower()
            if eq and any(k in name for k in _SECRET_KEYS):
                value = "***"
            elif eq and re.search(_CONNINFO_SECRET, unquote_plus(value)):
                value = "***"
            params.append(key + eq + value)
        rest = head + "?" + "&".join(params)
    return scheme + "://" + rest


def mask_url(text: str) -> str:
    """``text`` (a storage URL, or a message that names one) with every password masked as
    ``***``: in a URL's userinfo with or without a user (``postgresql://u:PW@h``,
    ``postgresql://:PW@h``), in its query string (``?password=PW``, ``?sslpassword=PW``, keys
    percent-encoded or not), and in libpq ``key=value`` conninfo text (``host=h password=PW``,
    ``password='P W'``).  What a storage URL is printed or stored as, everywhere."""
    import re

    text = str(text)
    if re.match(_URL_IN_TEXT, text) and "\n" not in text:  # a URL alone: the whole of it
        text = _mask_one_url(text)
    else:
        text = re.sub(_URL_IN_TEXT, lambda m: _mask_one_url(m.group(0)), text)
    return re.sub(_CONNINFO_SECRET, lambda m: m.group(1) + m.group(2) + "***", text)


def one_line(exc: BaseException, limit: int = 240) -> str:
    """An exception's message as one line (its first line: SQLAlchemy adds the statement and a
    link on lines of their own), secrets masked, cut to ``limit`` characters; a wrapped
    exception (``raise ... from``) speaks for itself when its wrapper's text says less."""
    cause = exc.__cause__ or exc.__context__
    text = str(getattr(exc, "orig", None) or exc).strip()
    if cause is not None and type(exc).__name__ == "StorageInternalError":
        text = str(getattr(cause, "orig", None) or cause).strip() or text
    first = next((line.strip() for line in text.splitlines() if line.strip()), type(exc).__name__)
    first = mask_url(first)
    return first if len(first) <= limit else first[: limit - 3] + "..."


#: SQLAlchemy's connect_args that bound the time to connect [s] (a server that accepts and
#: never answers would hold the driver for ever)
CONNECT_TIMEOUT_S = 30


def _storage_failures() -> tuple:
    """The exception types a storage raises when it cannot be read or written."""
    import optuna
    import sqlalchemy.exc

    return (sqlalchemy.exc.SQLAlchemyError, optuna.exceptions.StorageInternalError)


@contextlib.contextmanager
def storage_errors(url: str, what: str = "use"):
    """A storage's failures (SQLAlchemy's, Optuna's: a read-only SQLite file, a server gone)
    as one-line :class:`~offhighway.errors.InvalidValueError` naming the masked URL."""
    failures = _storage_failures()
    try:
        yield
    except failures as exc:
        raise InvalidValueError(
            "<argument>", "storage", mask_url(url), f"cannot {what} the storage: {one_line(exc)}"
        ) from None


def stored_raw(raw: dict) -> dict:
    """The study file's data as the study stores it: without ``study.storage`` (a storage URL
    may carry a password; the storage is where it lives, so it need not name itself)."""
    out = dict(raw)
    if isinstance(out.get("study"), dict):
        out["study"] = {k: v for k, v in out["study"].items() if k != "storage"}
    return out


#: the samplers' seeds are taken modulo this (NumPy's legacy seeding takes [0, 2^32 - 1]): a
#: resumed study's seed (the file's plus the trials stored) stays a valid seed
SEED_MODULUS = 2**32


def make_sampler(spec: StudySpec, offset: int = 0):
    """The study's sampler; ``offset`` (trials already stored) shifts the seed so a resumed
    study does not draw the designs it drew before (the QMC sampler instead continues its
    sequence from the trials stored)."""
    import optuna

    seed = (spec.seed + offset) % SEED_MODULUS
    if spec.sampler == "nsga2":
        return optuna.samplers.NSGAIISampler(population_size=spec.population, seed=seed)
    if spec.sampler == "tpe":
        return optuna.samplers.TPESampler(seed=seed, multivariate=True)
    if spec.sampler == "gp":
        return optuna.samplers.GPSampler(seed=seed)
    if spec.sampler == "doe":
        # seeded apart from the start-up design, which draws its own Sobol points with spec.seed
        return optuna.samplers.QMCSampler(
            qmc_type="sobol", scramble=True, seed=(spec.seed + 1) % SEED_MODULUS, warn_asynchronous_seeding=False
        )
    return optuna.samplers.RandomSampler(seed=seed)


def suggest(trial, spec: StudySpec) -> dict:
    """The trial's design: one value per variable."""
    params = {}
    for var in spec.variables:
        if var.choices is not None:
            params[var.name] = trial.suggest_categorical(var.name, list(var.choices))
        else:
            params[var.name] = trial.suggest_float(var.name, var.low, var.high, log=var.log)
    return params


def startup_designs(spec: StudySpec) -> list[dict]:
    """``spec.startup_trials`` space-filling designs (scrambled Sobol or Latin hypercube, seeded)."""
    from scipy.stats import qmc

    n, d = spec.startup_trials, len(spec.variables)
    if n == 0:
        return []
    if spec.startup == "lhs":
        u = qmc.LatinHypercube(d=d, seed=spec.seed).random(n)
    else:
        with warnings.catch_warnings():
            # any number of start-up designs: scipy's "n should be a power of 2" is about the
            # balance of a whole Sobol' sequence, which a start-up design does not need
            warnings.filterwarnings("ignore", message=r".*balance properties of Sobol", category=UserWarning)
            u = qmc.Sobol(d=d, scramble=True, seed=spec.seed).random(n)
    designs = []
    for row in u:
        design = {}
        for ui, var in zip(row, spec.variables):
            if var.choices is not None:
                design[var.name] = var.choices[min(int(ui * len(var.choices)), len(var.choices) - 1)]
            elif var.log:
                design[var.name] = float(math.exp(math.log(var.low) + ui * (math.log(var.high) - math.log(var.low))))
            else:
                design[var.name] = float(var.low + ui * (var.high - var.low))
        designs.append(design)
    return designs


def open_study(spec: StudySpec, storage_url: str | None = None, create: bool = True, *, driver: bool = False):
    """The Optuna study of ``spec`` in its storage (created with the spec stored in it, or
    checked against the stored one).  ``driver``: through the driver's storage, which holds the
    trials it has in flight in memory (:mod:`.driver_storage`; for :func:`run_study`), where the
    installed Optuna has the parts it builds on (else Optuna's own)."""
    url = storage_url or spec.default_storage()
    storage = make_storage(url)
    if driver:
        from .driver_storage import DriverStorage, fits_this_optuna

        if fits_this_optuna():
            held = DriverStorage(storage)
            storage = held if held.has_cache_fields() else storage
    with storage_errors(url):
        return _open_study(spec, storage, url, create)


def _open_study(spec: StudySpec, storage, url: str, create: bool):
    import optuna

    try:
        study = optuna.load_study(study_name=spec.name, storage=storage)
    except KeyError:
        if not create:
            raise InvalidValueError("<argument>", "study", spec.name, f"no such study in {mask_url(url)}") from None
        study = optuna.create_study(
            study_name=spec.name, storage=storage, directions=spec.directions(), load_if_exists=True
        )
    if create and "fingerprint" not in study.user_attrs:
        # the first driver stores the definition (two drivers creating at once both write it, then
        # both compare what the storage holds)
        study.set_user_attr("spec", {"raw": stored_raw(spec.raw), "source": spec.source})
        study.set_user_attr("fingerprint", spec.fingerprint())
    stored = optuna.load_study(study_name=spec.name, storage=storage).user_attrs.get("fingerprint")
    if stored is not None and stored != spec.fingerprint():
        raise StudyMismatchError(
            spec.source,
            "study",
            spec.name,
            f"the storage {mask_url(url)} holds a study of this name defined differently "
            "(variables, load cases, scenarios or criteria changed): give it another name",
        )
    return study


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def recover_stale(study) -> int:
    """Fail and re-enqueue the trials whose driver is gone: on this host, a dead process; on
    any host, a heartbeat older than the grace period.  Returns how many were recovered."""
    from optuna.storages import fail_stale_trials
    from optuna.trial import TrialState

    storage = study._storage
    n = 0
    import datetime
    from optuna.exceptions import UpdateFinishedTrialError

    now = datetime.datetime.now()
    for t in study.get_trials(deepcopy=False, states=(TrialState.RUNNING,)):
        drv = t.user_attrs.get("driver")
        if drv is None:  # killed between ask and the driver's mark
            dead = t.datetime_start is not None and (now - t.datetime_start).total_seconds() > ORPHAN_GRACE_S
            why = "its driver stopped before marking it"
        else:
            dead = drv.get("host") == _HOST and drv.get("pid") != os.getpid() and not _alive(int(drv.get("pid", 0)))
            why = "its driver process ended"
        if not dead:
            continue
        try:
            storage.set_trial_user_attr(t._trial_id, "interrupted", why)
            if storage.set_trial_state_values(t._trial_id, state=TrialState.FAIL):
                storage.get_heartbeat_stale_trial_callback()(study, storage.get_trial(t._trial_id))
                n += 1
        except UpdateFinishedTrialError:  # another driver got there first
            pass
    before = len(study.get_trials(deepcopy=False, states=(TrialState.FAIL,)))
    with quiet_optuna():
        fail_stale_trials(study)
    return n + len(study.get_trials(deepcopy=False, states=(TrialState.FAIL,))) - before


def _count(study, state) -> int:
    """Trials in ``state``, counted by the database (a study may hold many thousands)."""
    try:
        import sqlalchemy as sa
        from optuna.storages._rdb import models

        storage = getattr(study._storage, "_backend", study._storage)  # behind Optuna's cache
        with storage.engine.connect() as conn:
            q = sa.select(sa.func.count(models.TrialModel.trial_id)).where(
                models.TrialModel.study_id == study._study_id, models.TrialModel.state == state
            )
            return int(conn.execute(q).scalar_one())
    except (ImportError, AttributeError):  # another storage: count by loading
        return len(study.get_trials(deepcopy=False, states=(state,)))


def finished_count(study) -> int:
    """Trials that count towards the target: complete, or failed for a reason of their own
    (not interrupted and retried)."""
    from optuna.trial import TrialState

    failed = study.get_trials(deepcopy=False, states=(TrialState.FAIL,))
    return _count(study, TrialState.COMPLETE) + sum(
        1 for t in failed if "failure" in t.user_attrs and "interrupted" not in t.user_attrs
    )


class _Local:
    """Evaluate in the driver process (``workers=0``)."""

    class _Done:
        def __init__(self, fn, args):
            try:
                self._value, self._exc = fn(*args), None
            except Exception as exc:  # surfaced like a worker's exception
                self._value, self._exc = None, exc

        def result(self):
            if self._exc is not None:
                raise self._exc
            return self._value

    n_workers = 1

    def submit(self, fn, *args):
        return self._Done(fn, args)

    def submit_each(self, fn, *args):
        return [self._Done(fn, args)]

    def wait(self, futures, timeout):
        return set(futures)

    def close(self):
        pass


#: Dask settings of the driver's own LocalCluster, where its defaults cost the model CPU:
#:
#: * housekeeping: the workers' statistical profiler samples every 10 ms, every event loop checks
#:   its own health every 20 ms and samples the system every 0.5 s, each nanny checks its
#:   worker's memory every 0.1 s: about 9 % of a core with nothing to do on two workers.  Tasks
#:   here run for seconds, so slower housekeeping loses nothing;
#: * a worker's environment: Dask sets ``MALLOC_TRIM_THRESHOLD_=65536``, so the C library hands
#:   freed memory back to the system at once and faults it in again on the next run's arrays (about
#:   5 % more CPU per maneuver run here).  :func:`local_cluster_config` leaves it out of Dask's
#:   ``pre-spawn-environ``; the rest of it (the numeric libraries' thread limits) stays.  A nanny
#:   writes its ``pre-spawn-environ`` into its parent's ``os.environ`` and leaves it there, so
#:   the variable is also held out of the environment while the study's cluster starts
#:   (:func:`_without_environ`): one default LocalCluster earlier in the process would otherwise
#:   hand it on to every later one's workers.
LOCAL_CLUSTER_CONFIG: dict[str, Any] = {
    "distributed.worker.profile.enabled": False,
    "distributed.admin.tick.interval": "500ms",
    "distributed.admin.system-monitor.interval": "5s",
    "distributed.worker.memory.monitor-interval": "1s",
}
#: what :func:`local_cluster_config` takes out of the workers' environment
UNSET_IN_WORKERS = ("MALLOC_TRIM_THRESHOLD_",)


@contextlib.contextmanager
def _without_environ(keys: Sequence[str]):
    """``os.environ`` without ``keys`` inside the block, as it was after it."""
    saved = {k: os.environ.pop(k) for k in keys if k in os.environ}
    try:
        yield
    finally:
        os.environ.update(saved)


def local_cluster_config() -> dict[str, Any]:
    """:data:`LOCAL_CLUSTER_CONFIG` with Dask's configured worker environment less
    :data:`UNSET_IN_WORKERS` (a user's own entries in it kept)."""
    import dask

    env = dict(dask.config.get("distributed.nanny.pre-spawn-environ", default={}) or {})
    for key in UNSET_IN_WORKERS:
        env.pop(key, None)
    return {**LOCAL_CLUSTER_CONFIG, "distributed.nanny.pre-spawn-environ": env}


#: how long a driver waits for the first worker of a scheduler it is given [s]
WORKER_WAIT_S = 120.0


class _Dask:
    """A Dask distributed client: a LocalCluster of ``workers`` processes, or ``scheduler``."""

    def __init__(self, workers: int | None, scheduler: str | None):
        from distributed import Client, LocalCluster

        self.cluster = None
        self.cluster = self.client = None
        if scheduler:
            try:
                self.client = Client(scheduler, timeout=30)
            except (OSError, ValueError, TypeError) as exc:
                raise InvalidValueError(
                    "<argument>", "scheduler", scheduler, f"cannot connect: {one_line(exc)}"
                ) from None
            try:
                self.client.wait_for_workers(1, timeout=WORKER_WAIT_S)
            except (TimeoutError, OSError) as exc:
                self.close()
                raise InvalidValueError(
                    "<argument>",
                    "scheduler",
                    scheduler,
                    f"no worker joined the scheduler within {WORKER_WAIT_S:g} s "
                    f"({type(exc).__name__}): start dask workers on it "
                    "(dask worker ADDRESS) or run with --workers",
                ) from None
        else:
            import dask

            n = workers or os.cpu_count() or 1
            with dask.config.set(local_cluster_config()), _without_environ(UNSET_IN_WORKERS):
                self.cluster = LocalCluster(
                    n_workers=n, threads_per_worker=1, processes=True, dashboard_address=None, silence_logs=50
                )
            try:
                self.client = Client(self.cluster)
            except Exception:
                self.cluster.close()
                raise
        from .evaluate import warm_up

        try:
            self.client.run(warm_up)
        except Exception:
            self.close()  # no cluster left behind when a worker cannot load the model
            raise
        self.n_workers = max(1, len(self.client.scheduler_info().get("workers", {})))

    def submit(self, fn, *args):
        return self.client.submit(fn, *args, pure=False)

    def submit_each(self, fn, *args):
        """``fn(*args)`` once on each worker the scheduler has now (on any, where it has none)."""
        addresses = sorted(self.client.scheduler_info().get("workers", {}))
        if not addresses:
            return [self.submit(fn, *args)]
        return [self.client.submit(fn, *args, pure=False, workers=[a], allow_other_workers=True) for a in addresses]

    def wait(self, futures, timeout):
        from distributed import wait

        try:
            done, _ = wait(list(futures), timeout=timeout, return_when="FIRST_COMPLETED")
        except TimeoutError:
            return set()
        return set(done)

    def close(self):
        try:
            if self.client is not None:
                self.client.close()
        finally:
            if self.cluster is not None:
                self.cluster.close()


def tell(study, trial, outcome: Outcome) -> bool:
    """Store one design's outcome: COMPLETE with its values and constraints, or FAIL with its
    reason; False when the trial was already finished (by another driver's recovery)."""
    from optuna.exceptions import UpdateFinishedTrialError
    from optuna.trial import TrialState

    try:
        record = {
            "metrics": outcome.metrics,
            "cpu_s": outcome.cpu_s,
            "runs": outcome.runs,
            "limits": list(outcome.limits),
        }
        if outcome.ok:
            record[CONSTRAINT_NAMES] = list(outcome.constraints)
        trial.set_user_attr("outcome", record)
        if outcome.ok:
            # every constraint in one write, in Optuna's list form (what its samplers read), the
            # names in the outcome: one write per trial, not a read and a write per constraint
            values = [float(v) for v in outcome.constraints.values()]
            if any(math.isnan(v) for v in values):  # as Optuna's set_constraint refuses it
                raise ValueError(f"trial {trial.number}: a constraint is NaN: {outcome.constraints}")
            study._storage.set_trial_system_attr(trial._trial_id, CONSTRAINTS_KEY, values)
            study.tell(trial, outcome.values, skip_if_finished=True)
        else:
            trial.set_user_attr("failure", outcome.reason or "failed")
            study.tell(trial, state=TrialState.FAIL, skip_if_finished=True)
    except UpdateFinishedTrialError:
        return False  # another driver took it for stale and retried it: its retry counts
    return True


#: Optuna's system attribute holding a trial's constraint values as a list (feasible when all
#: <= 0); the outcome's :data:`CONSTRAINT_NAMES` names them in the same order
CONSTRAINTS_KEY = "constraints"
CONSTRAINT_NAMES = "constraint_names"


def trial_constraints(t) -> dict[str, float]:
    """A stored trial's constraints, name -> value (feasible when <= 0): the list written in one
    write with its names in the outcome, or (studies stored before) one attribute per constraint."""
    names = t.user_attrs.get("outcome", {}).get(CONSTRAINT_NAMES)
    values = t.system_attrs.get(CONSTRAINTS_KEY)
    if isinstance(names, list) and isinstance(values, list) and len(names) == len(values):
        return {str(n): float(v) for n, v in zip(names, values)}
    return dict(t.constraints)


def evaluate_baseline(study, spec: StudySpec, executor) -> dict:
    """The base vehicle's design scored like a trial (stored with the study, once).

    It runs on every worker at once, also when it is stored already: a worker's first design
    builds what the study's designs share in that process (the K&C tables of the base geometry,
    the roads and their contact layers, the compiled model's first call), seconds that would
    otherwise fall on its first batch, one worker after the other."""
    futures = executor.submit_each(evaluate_designs, spec.raw, spec.source, [{}])
    for fut in futures:  # every one: the loop starts with every worker ready
        executor.wait([fut], None)
    if "baseline" not in study.user_attrs:
        try:
            [out] = futures[0].result()
        except Exception as exc:
            raise SimulationError(
                f"study {spec.name!r}: the baseline could not be evaluated on the workers: {type(exc).__name__}: {exc}"
            ) from None
        if not out.ok:  # the base vehicle itself cannot run the scenarios: every trial would fail alike
            raise SimulationError(
                f"study {spec.name!r}: the base vehicle fails its own scenarios, so would every design: {out.reason}"
            )
        study.set_user_attr("baseline", asdict(out))
    return study.user_attrs["baseline"]


def _batch_size(spec: StudySpec, remaining: int, n_workers: int) -> int:
    if spec.batch:
        return spec.batch
    return max(1, min(8, math.ceil(remaining / (2 * n_workers))))


#: most local worker processes (the CLI's bound)
MAX_WORKERS = 1024


def run_study(
    spec: StudySpec,
    *,
    storage: str | None = None,
    trials: int | None = None,
    workers: int | None = None,
    scheduler: str | None = None,
    progress: bool = True,
    check: bool = True,
) -> dict:
    """Run (or resume) the study until ``trials`` (default the study file's) trials are
    finished.  Returns a summary: trials finished (by this call), failed, recovered, runs, the
    workers' CPU time, the wall time of the call and of its trial loop (``loop_s``: from the
    first ask to the last tell, the cluster's start and the baseline excluded), the driver's
    CPU time in it (``driver_cpu_s``) and the workers' preparation caches' lookups over the
    trials evaluated (``caches``: cache -> ``{"hits", "misses"}``)."""
    from .checks import check_spec
    from .evaluate import context
    from .spec import MAX_TRIALS

    if trials is not None and (
        isinstance(trials, bool) or not isinstance(trials, int) or not 1 <= trials <= MAX_TRIALS
    ):
        raise InvalidValueError("<argument>", "trials", trials, f"must be an integer in 1 .. {MAX_TRIALS}")
    if workers is not None and (
        isinstance(workers, bool) or not isinstance(workers, int) or not 0 <= workers <= MAX_WORKERS
    ):
        raise InvalidValueError("<argument>", "workers", workers, f"must be an integer in 0 .. {MAX_WORKERS}")
    target = trials or spec.trials
    if check:
        check_spec(spec, context(spec))
    url = storage or spec.default_storage()
    with quiet_optuna(), storage_errors(url):
        study = open_study(spec, storage, driver=True)
        recovered = recover_stale(study)
        study.sampler = make_sampler(spec, offset=len(study.get_trials(deepcopy=False)))
        if spec.startup_trials and "startup_enqueued" not in study.user_attrs:
            for design in startup_designs(spec):
                study.enqueue_trial(design, user_attrs={"startup": spec.startup}, skip_if_exists=True)
            study.set_user_attr("startup_enqueued", spec.startup_trials)
        return _drive(spec, study, target, recovered, storage, workers, scheduler, progress)


class _Progress:
    """What the driver knows of the study: the finished and running counts of every driver
    (counted by the storage) and the feasible complete trials' objective values (read once,
    then added as told)."""

    def __init__(self, study, spec: StudySpec):
        from optuna.trial import TrialState

        self.study, self.spec = study, spec
        self.feasible: list[tuple[int, list[float]]] = []
        #: outcome of every design evaluated, by its parameters (a sampler may draw one again)
        self.known: dict[tuple, tuple[int, Outcome]] = {}
        for t in study.get_trials(deepcopy=False, states=(TrialState.COMPLETE,)):
            constraints = trial_constraints(t)
            if all(v <= 0 for v in constraints.values()):
                self.feasible.append((t.number, list(t.values)))
            rec = t.user_attrs.get("outcome", {})
            self.known[design_key(t.params)] = (
                t.number,
                Outcome(ok=True, metrics=rec.get("metrics", {}), values=list(t.values), constraints=constraints),
            )
        self.sync()
        self.done_at_start = self.done

    def sync(self) -> None:
        """Re-read the finished and running counts (every driver's) from the storage."""
        from optuna.trial import TrialState

        self.done = finished_count(self.study)
        self.running = _count(self.study, TrialState.RUNNING)

    def add(self, number: int, params: dict, outcome: Outcome) -> None:
        if outcome.ok and all(v <= 0 for v in outcome.constraints.values()):
            self.feasible.append((number, list(outcome.values)))
        if outcome.ok:
            self.known.setdefault(design_key(params), (number, outcome))

    def best(self) -> str:
        """The best-so-far text of the progress bar."""
        spec = self.spec
        if not self.feasible:
            return "no feasible design yet"
        if len(spec.objectives) == 1:
            sign = 1 if spec.objectives[0].direction == "minimize" else -1
            number, values = min(self.feasible, key=lambda nv: sign * nv[1][0])
            return f"best {spec.objectives[0].name} = {values[0]:.4g} (trial {number})"
        from .pareto import pareto_mask

        mask = pareto_mask(np.array([v for _n, v in self.feasible]), spec.directions())
        return f"{int(mask.sum())} Pareto designs of {len(self.feasible)} feasible"


def _beat(storage, in_flight) -> None:
    """A heartbeat for every trial in flight (in one transaction where the storage can)."""
    ids = [trial._trial_id for batch in in_flight.values() for trial, _p in batch]
    many = getattr(storage, "record_heartbeats", None)
    if many is not None:
        many(ids)
        return
    for trial_id in ids:
        storage.record_heartbeat(trial_id)


def design_key(params: dict) -> tuple:
    """A design's identity: its parameters, sorted by name."""
    return tuple(sorted(params.items()))


def _record(study, state, summary, trial, params, outcome: Outcome) -> None:
    """Tell one outcome and count it."""
    if not tell(study, trial, outcome):
        return
    state.add(trial.number, params, outcome)
    summary["finished"] += 1
    summary["failed"] += 0 if outcome.ok else 1
    summary["runs"] += outcome.runs
    summary["cpu_s"] += outcome.cpu_s
    for name, (hits, misses) in outcome.caches.items():
        c = summary["caches"].setdefault(name, {"hits": 0, "misses": 0})
        c["hits"] += hits
        c["misses"] += misses


def _drive(spec, study, target, recovered, storage, workers, scheduler, progress) -> dict:
    """The ask / evaluate / tell loop of :func:`run_study`."""
    executor = _Local() if workers == 0 and not scheduler else _Dask(workers, scheduler)
    storage_obj = study._storage
    t_wall = time.perf_counter()
    summary = {"finished": 0, "failed": 0, "recovered": recovered, "runs": 0, "cpu_s": 0.0, "caches": {}}
    bar = t_loop = c_loop = None
    try:
        evaluate_baseline(study, spec, executor)
        state = _Progress(study, spec)
        if progress:
            from tqdm.auto import tqdm

            bar = tqdm(
                total=target,
                initial=min(state.done, target),
                desc=f"study {spec.name}",
                unit="trial",
                dynamic_ncols=True,
            )
        in_flight: dict[Any, list] = {}
        last_beat = t_loop = time.monotonic()
        c_loop = time.process_time()
        while True:
            state.sync()
            remaining = target - state.done - state.running
            while remaining > 0 and len(in_flight) < 2 * executor.n_workers:
                k = min(remaining, _batch_size(spec, remaining, executor.n_workers))
                batch = []
                for _ in range(k):
                    trial = study.ask()
                    storage_obj.record_heartbeat(trial._trial_id)
                    trial.set_user_attr("driver", {"host": _HOST, "pid": os.getpid()})
                    params = suggest(trial, spec)
                    seen = state.known.get(design_key(params))
                    if seen is not None:  # drawn before: its outcome, not a second run
                        trial.set_user_attr("same_design_as", seen[0])
                        _record(study, state, summary, trial, params, replace(seen[1], cpu_s=0.0, runs=0, caches={}))
                        continue
                    batch.append((trial, params))
                remaining -= k
                if batch:
                    fut = executor.submit(evaluate_designs, spec.raw, spec.source, [p for _t, p in batch])
                    in_flight[fut] = batch
                if time.monotonic() - last_beat > HEARTBEAT_S / 2:  # asking may take long (GP, TPE)
                    _beat(storage_obj, in_flight)
                    last_beat = time.monotonic()
            if not in_flight:
                if state.done >= target:
                    break
                # the rest is running elsewhere: wait for it, or for it to become stale and be retried
                time.sleep(HEARTBEAT_S / 5)
                summary["recovered"] += recover_stale(study)
                continue
            finished = executor.wait(list(in_flight), timeout=HEARTBEAT_S / 2)
            if time.monotonic() - last_beat > HEARTBEAT_S / 2:
                _beat(storage_obj, in_flight)
                last_beat = time.monotonic()
            for fut in finished:
                batch = in_flight.pop(fut)
                try:
                    outcomes = fut.result()
                except Exception as exc:  # a worker lost or an unexpected error: the trials fail, the study goes on
                    outcomes = [Outcome(ok=False, reason=f"worker error: {type(exc).__name__}: {exc}")] * len(batch)
                for (trial, params), outcome in zip(batch, outcomes):
                    _record(study, state, summary, trial, params, outcome)
            if bar is not None:
                bar.n = min(max(state.done, state.done_at_start + summary["finished"]), target)
                bar.set_postfix_str(state.best(), refresh=False)
                bar.refresh()
    finally:
        if bar is not None:
            bar.close()
        executor.close()
    summary["wall_s"] = time.perf_counter() - t_wall
    summary["loop_s"] = time.monotonic() - t_loop if t_loop is not None else float("nan")
    summary["driver_cpu_s"] = time.process_time() - c_loop if t_loop is not None else float("nan")
    summary["total_finished"] = finished_count(study)
    summary["storage"] = mask_url(storage or spec.default_storage())
    return summary


def spec_from_storage(storage_url: str, study_name: str | None = None) -> StudySpec:
    """The study definition stored with a study (for ``report``/``best`` without the file)."""
    storage = make_storage(storage_url)
    with storage_errors(storage_url, "read"):
        return _spec_from_storage(storage, study_name)


def _spec_from_storage(storage, study_name: str | None) -> StudySpec:
    import optuna
    from .spec import spec_from_dict

    names = [s.study_name for s in optuna.get_all_study_summaries(storage, include_best_trial=False)]
    if study_name is None:
        if len(names) != 1:
            raise InvalidValueError(
                "<argument>", "study", None, f"the storage holds {len(names)} studies ({', '.join(names)}); name one"
            )
        study_name = names[0]
    if study_name not in names:
        raise InvalidValueError("<argument>", "study", study_name, f"not in the storage; it holds {', '.join(names)}")
    study = optuna.load_study(study_name=study_name, storage=storage)
    stored = study.user_attrs.get("spec")
    if not stored:
        raise InvalidValueError("<argument>", "study", study_name, "was not created by offhighway (no stored spec)")
    return spec_from_dict(stored["raw"], source=stored["source"])


def trial_rows(study, spec: StudySpec) -> list:
    """Every trial as a :class:`~offhighway.study.rows.TrialRow`."""
    from optuna.trial import TrialState
    from .rows import TrialRow

    rows = []
    names = [o.name for o in spec.objectives]
    for t in study.get_trials(deepcopy=False):
        if t.state == TrialState.WAITING:
            continue
        failure = t.user_attrs.get("failure", "")
        if t.state == TrialState.FAIL and not failure:
            failure = f"interrupted ({t.user_attrs.get('interrupted', 'heartbeat stale')}); retried"
        dur = (
            (t.datetime_complete - t.datetime_start).total_seconds()
            if t.datetime_complete and t.datetime_start
            else float("nan")
        )
        rows.append(
            TrialRow(
                number=t.number,
                state=t.state.name,
                params=dict(t.params),
                values=dict(zip(names, t.values)) if t.values else {},
                constraints=trial_constraints(t),
                metrics=dict(t.user_attrs.get("outcome", {}).get("metrics", {})),
                failure=failure,
                duration_s=dur,
            )
        )
    return rows


def baseline_row(study, spec: StudySpec, base_vehicle):
    """The stored baseline as a TrialRow (number -1), its params the base vehicle's values."""
    from .design import base_value
    from .rows import TrialRow

    b = study.user_attrs.get("baseline")
    if not b:
        return None
    params = {}
    for v in spec.variables:
        bv = base_value(base_vehicle, v, source=spec.source)
        if bv is not None:
            params[v.name] = bv
    return TrialRow(
        number=-1,
        state="COMPLETE" if b["ok"] else "FAIL",
        params=params,
        values=dict(zip([o.name for o in spec.objectives], b["values"])),
        constraints=b["constraints"],
        metrics=b["metrics"],
        failure=b["reason"],
    )


def feasible_pareto(rows: Sequence, spec: StudySpec) -> list:
    """The feasible complete trials on the Pareto front (rows; a design drawn more than once by
    its first trial), the knee point first."""
    from .pareto import knee_point, pareto_mask
    from .rows import distinct_designs

    names = [o.name for o in spec.objectives]
    ok = distinct_designs([r for r in rows if r.state == "COMPLETE" and all(v <= 0 for v in r.constraints.values())])
    if not ok:
        return []
    vals = np.array([[r.values[n] for n in names] for r in ok])
    mask = pareto_mask(vals, spec.directions())
    # the report's order (first objective, then number), so that both name the same knee on a tie
    front = sorted((r for r, m in zip(ok, mask) if m), key=lambda r: (r.values[names[0]], r.number))
    knee = knee_point(np.array([[r.values[n] for n in names] for r in front]), spec.directions())
    return [front[knee]] + [r for i, r in enumerate(front) if i != knee]


__all__ = [
    "run_study",
    "open_study",
    "make_storage",
    "mask_url",
    "one_line",
    "storage_errors",
    "stored_raw",
    "trial_rows",
    "baseline_row",
    "feasible_pareto",
    "spec_from_storage",
    "StudyMismatchError",
    "OffhighwayError",
]
