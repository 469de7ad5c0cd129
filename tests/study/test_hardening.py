"""A study's bad input and broken surroundings end in one typed line, never a hang or a leak:

* a storage password never reaches a message, the summary, the report, ``best.toml`` or the
  study's stored data (:func:`~offhighway.study.engine.mask_url` on every libpq form);
* a PostgreSQL server that accepts and never answers, a scheduler without workers: refused
  after a bound wait;
* a FIFO or a device as the base vehicle: the study's fingerprint does not block on it;
* out-of-range numbers (seed, trials, start-up trials, variable bounds), names with control
  characters, a read-only SQLite storage: one line naming the field and the value;
* a ``$`` in a name is drawn as a dollar sign; ``best.toml`` is checked before it replaces one.
"""

from __future__ import annotations

import os
import socket
import threading

import pytest

import offhighway as oh
from offhighway.cli import main
from offhighway.errors import InvalidValueError
from offhighway.study import engine
from offhighway.study.engine import mask_url, open_study, stored_raw
from offhighway.study.spec import MAX_SEED, MAX_TRIALS, load_spec, spec_from_dict

from .conftest import small_study_text

SECRET = "S3cr3t-pw"


def _one_line(exc, *words):
    text = str(exc)
    assert "\n" not in text, text
    for w in words:
        assert w in text, (w, text)


# ---------------------------------------------------------------------------- masking


@pytest.mark.parametrize(
    "url",
    [
        f"postgresql://user:{SECRET}@db.example:5432/optuna",
        f"postgresql://:{SECRET}@db.example/optuna",  # empty user
        f"postgresql://user@db.example/optuna?password={SECRET}&sslmode=require",
        f"postgresql://user@db.example/optuna?sslmode=require&PASSWORD={SECRET}",
        f"postgresql://user@db.example/optuna?pass%77ord={SECRET}",  # key percent-encoded
        f"postgresql://user@db.example/optuna?sslpassword={SECRET}",
        f"postgresql://user:{SECRET}@@db.example/optuna",
        f"postgresql://user:a/b?{SECRET}@db.example/optuna",  # '/', '?' in the password
        f"postgresql+psycopg://user:{SECRET[:4]}%40{SECRET[4:]}@h1:5432,h2:5433/optuna",
        f"postgresql:///optuna?dsn=host%3Ddb%20password%3D{SECRET}",  # a conninfo inside
        f"host=db.example port=5432 password={SECRET} dbname=optuna",
        f"host=db.example password = '{SECRET} with spaces' dbname=optuna",
        f"could not connect to postgresql://user:{SECRET}@db.example/optuna: timeout",
    ],
)
def test_mask_url_hides_the_password_of_every_libpq_form(url):
    masked = mask_url(url)
    assert SECRET not in masked and SECRET[:4] not in masked, masked
    assert "***" in masked
    assert "db.example" in masked or "h1:5432" in masked or "dbname=optuna" in masked or "optuna" in masked


def test_mask_url_keeps_what_has_no_secret():
    for url in (
        "sqlite:////tmp/a b/study.db",
        "postgresql://user@db.example/optuna?sslmode=require",
        "host=db.example dbname=optuna",
    ):
        assert mask_url(url) == url
    assert mask_url("postgresql://u:pw@h/db") == "postgresql://u:***@h/db"
    assert mask_url("postgresql://:pw@h/db?password=x&a=1") == "postgresql://:***@h/db?password=***&a=1"


@pytest.mark.parametrize(
    "url",
    [
        f"postgresql+psycopg://user:{SECRET}@127.0.0.1:{{port}}/optuna",
        f"postgresql+psycopg://user@127.0.0.1:{{port}}/optuna?password={SECRET}",
    ],
)
def test_an_unreachable_server_is_one_line_without_the_password(url):
    pytest.importorskip("psycopg")
    with socket.socket() as s:  # a port nobody listens on
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    with pytest.raises(InvalidValueError) as err:
        engine.make_storage(url.format(port=port))
    _one_line(err.value, "storage", "cannot open the storage")
    assert SECRET not in str(err.value)


def test_the_stored_study_data_does_not_carry_the_storage_url(tmp_path):
    db = tmp_path / "s.db"
    text = small_study_text(name="stored").replace("seed = 7", f'seed = 7\nstorage = "sqlite:///{db}"')
    path = tmp_path / "stored.toml"
    path.write_text(text)
    spec = load_spec(path)
    assert spec.storage == f"sqlite:///{db}" and "storage" in spec.raw["study"]
    study = open_study(spec)
    stored = study.user_attrs["spec"]
    assert "storage" not in stored["raw"]["study"]
    assert stored["raw"] == stored_raw(spec.raw)
    # the definition read back from the storage is the same study
    again = engine.spec_from_storage(f"sqlite:///{db}", "stored")
    assert again.fingerprint() == spec.fingerprint() and again.storage is None


# ---------------------------------------------------------------------------- hangs


def test_a_server_that_never_answers_is_refused_after_the_connect_timeout(monkeypatch):
    """A listener that accepts the connection and never speaks: libpq's connect_timeout ends
    the wait (without it the driver waits for ever)."""
    pytest.importorskip("psycopg")
    server = socket.socket()
    server.bind(("127.0.0.1", 0))
    server.listen(4)
    held = []
    stop = threading.Event()

    def accept():
        server.settimeout(0.2)
        while not stop.is_set():
            try:
                held.append(server.accept()[0])
            except OSError:
                pass

    th = threading.Thread(target=accept, daemon=True)
    th.start()
    monkeypatch.setattr(engine, "CONNECT_TIMEOUT_S", 2)
    box = {}

    def connect():
        try:
            engine.make_storage(f"postgresql+psycopg://u:{SECRET}@127.0.0.1:{server.getsockname()[1]}/db")
        except BaseException as exc:  # noqa: BLE001
            box["error"] = exc

    try:
        worker = threading.Thread(target=connect, daemon=True)
        worker.start()
        worker.join(120)  # a hang guard, not a timing check
        assert not worker.is_alive(), "the driver waits for the server for ever"
    finally:
        stop.set()
        th.join(5)
        for c in held:
            c.close()
        server.close()
    assert held, "the client never connected"
    assert isinstance(box.get("error"), InvalidValueError), box
    _one_line(box["error"], "cannot open the storage")
    assert SECRET not in str(box["error"])


def test_a_scheduler_without_workers_is_refused_after_the_wait(monkeypatch):
    from distributed import LocalCluster

    monkeypatch.setattr(engine, "WORKER_WAIT_S", 1.0)
    with LocalCluster(n_workers=0, processes=False, dashboard_address=None) as cluster:
        with pytest.raises(InvalidValueError) as err:
            engine._Dask(None, cluster.scheduler_address)
    _one_line(err.value, "scheduler", cluster.scheduler_address, "no worker joined")


def test_a_fifo_or_a_device_as_the_vehicle_does_not_block_the_fingerprint(tmp_path):
    fifo = tmp_path / "veh.toml"
    os.mkfifo(fifo)
    for vehicle in (str(fifo), "/dev/zero"):
        spec = spec_from_dict(_raw(vehicle=vehicle), source=str(tmp_path / "s.toml"))
        box = {}
        th = threading.Thread(target=lambda: box.setdefault("fp", spec.fingerprint()), daemon=True)  # noqa: B023
        th.start()
        th.join(60)  # a hang guard
        assert not th.is_alive(), f"the fingerprint blocks on {vehicle}"
        assert len(box["fp"]) == 16
    with pytest.raises(oh.errors.FileFormatError) as err:
        oh.load_vehicle(fifo)
    _one_line(err.value, "not a regular file")


def test_a_fifo_tyre_file_does_not_block_the_fingerprint(tmp_path):
    from offhighway.study.spec import _vehicle_digests
    from offhighway.vehicle.loader import default_vehicle_path

    text = default_vehicle_path().read_text()
    import tomllib

    tires = tomllib.loads(text)["tires"]
    fifo = tmp_path / "front.tir"
    os.mkfifo(fifo)
    text = text.replace(f'"{tires["front"]}"', f'"{fifo}"', 1)
    veh = tmp_path / "veh.toml"
    veh.write_text(text)
    digests = _vehicle_digests(str(veh))
    assert digests[1] == "unreadable" and digests[0] != "unreadable"


# ---------------------------------------------------------------------------- numbers


def _raw(**study):
    import tomllib

    raw = tomllib.loads(small_study_text())
    raw["study"].update(study)
    return raw


@pytest.mark.parametrize(
    "key, value",
    [
        ("seed", 2**32),
        ("seed", 2**32 - 1),
        ("seed", 2**64),
        ("seed", -1),
        ("trials", 2**62),
        ("trials", MAX_TRIALS + 1),
        ("startup_trials", 10**7),
        ("startup_trials", 2**62),
        ("population", 2**62),
        ("batch", 2**62),
    ],
)
def test_study_integers_out_of_range_are_refused(key, value):
    with pytest.raises(InvalidValueError) as err:
        spec_from_dict(_raw(**{key: value}), source="s.toml")
    _one_line(err.value, "s.toml", f"study.{key}", str(value), "must be an integer in")


@pytest.mark.parametrize("sampler", ["nsga2", "tpe", "gp", "doe", "random"])
def test_the_largest_seed_draws_with_every_sampler_also_on_resume(sampler):
    """seed = MAX_SEED, and on a resume the seed plus the trials stored: every sampler draws."""
    import optuna

    if sampler == "gp":
        pytest.importorskip("torch")
    spec = spec_from_dict(_raw(seed=MAX_SEED, sampler=sampler, startup_trials=2), source="s.toml")
    with engine.quiet_optuna():
        for offset in (0, 1, 2**40):
            study = optuna.create_study(directions=spec.directions(), sampler=engine.make_sampler(spec, offset))
            for _ in range(2):
                trial = study.ask()
                params = engine.suggest(trial, spec)
                study.tell(trial, [1.0, 2.0])
            assert all(v.low <= params[v.name] <= v.high for v in spec.variables)
    assert len(engine.startup_designs(spec)) == 2


def test_run_study_refuses_too_many_trials():
    spec = spec_from_dict(_raw(), source="s.toml")
    for trials in (0, MAX_TRIALS + 1, 10**7):
        with pytest.raises(InvalidValueError) as err:
            engine.run_study(spec, trials=trials, check=False)
        _one_line(err.value, "trials", str(trials))


def test_cli_refuses_an_out_of_range_study_file_with_exit_2(tmp_path, capsys):
    p = tmp_path / "s.toml"
    p.write_text(small_study_text().replace("seed = 7", f"seed = {2**32}"))
    rc = main(["study", "run", str(p), "--workers", "0", "--no-progress"])
    err = capsys.readouterr().err
    assert rc == 2 and len(err.strip().splitlines()) == 1 and "study.seed" in err, err


@pytest.mark.parametrize("low, high", [(-1e308, 1e308), (0.0, 1e300), (-1e13, 0.0)])
def test_variable_bounds_of_insane_magnitude_are_refused(low, high):
    raw = _raw()
    raw["variables"] = [{"path": "tire.front.LKY", "low": low, "high": high}]
    with pytest.raises(InvalidValueError) as err:
        spec_from_dict(raw, source="s.toml")
    _one_line(err.value, "variables[0].", "must be within")


@pytest.mark.parametrize(
    "where", ["study", "variables", "load_cases", "scenarios", "objectives", "constraints", "masses"]
)
@pytest.mark.parametrize("bad", ["a\nb", "a\rb", "x\x00", "tab\there", "line\u2028sep"])
def test_names_with_control_characters_are_refused(where, bad):
    raw = _raw()
    if where == "study":
        raw["study"]["name"] = bad
    elif where == "masses":
        raw["load_cases"][1]["masses"][0]["name"] = bad
    else:
        raw[where][0]["name"] = bad
    with pytest.raises(InvalidValueError) as err:
        spec_from_dict(raw, source="s.toml")
    _one_line(err.value, "s.toml", ".name", "control characters")


def test_a_read_only_sqlite_storage_is_one_typed_line(tmp_path):
    spec = spec_from_dict(_raw(name="ro"), source=str(tmp_path / "ro.toml"))
    db = tmp_path / "ro.db"
    open_study(spec, f"sqlite:///{db}").set_user_attr("x", 1)  # a study there, then read-only
    url = f"sqlite:///file:{db}?mode=ro&uri=true"
    other = spec_from_dict(_raw(name="other"), source=str(tmp_path / "other.toml"))
    with pytest.raises(InvalidValueError) as err:
        open_study(other, url)
    _one_line(err.value, "storage", "readonly")
    # reading a stored study from it still works
    assert engine.spec_from_storage(url, "ro").name == "ro"


# ---------------------------------------------------------------------------- report and best.toml


@pytest.mark.parametrize("name", ["cost $\\frac$", "a $^$ b", "$x", "100 $ and 5 $"])
def test_a_dollar_in_a_name_is_text_not_mathtext(name):
    import matplotlib
    from .test_report import _data, OBJECTIVES

    objectives = [dict(OBJECTIVES[0], name=name), OBJECTIVES[1]]
    data = _data(
        objectives=objectives,
        trials=[
            type(t)(
                t.number,
                t.state,
                t.params,
                {name if k == OBJECTIVES[0]["name"] else k: v for k, v in t.values.items()},
                t.constraints,
                t.metrics,
                t.failure,
                t.duration_s,
            )
            for t in _data().trials
        ],
    )
    from offhighway.study.report import render_html

    html = render_html(data)
    assert html.count("<img") >= 3
    assert matplotlib.rcParams["text.parse_math"] is True  # the user's setting given back


def _fake_choice(monkeypatch, params, raw_changes=None):
    """write_best without a study: the chosen row and the design's data stubbed."""
    from offhighway.study import outputs
    from offhighway.study.report import TrialRow

    row = TrialRow(3, "COMPLETE", params, {"comfort\nmass = 1": 0.5}, {}, {})
    base = oh.load_vehicle()

    class Ctx:
        pass

    ctx = Ctx()
    ctx.base = base
    monkeypatch.setattr(outputs, "choose", lambda spec, storage=None, trial=None: row)
    monkeypatch.setattr(outputs, "context", lambda spec: ctx)
    monkeypatch.setattr(outputs, "design_changes", lambda *a, **k: raw_changes or {})
    return outputs


def test_best_toml_comments_cannot_inject_keys(tmp_path, monkeypatch):
    import tomllib

    outputs = _fake_choice(monkeypatch, {"front\n[injected]\nkey": 1.0})
    spec = spec_from_dict(_raw(), source=str(tmp_path / "s.toml"))
    path = outputs.write_best(spec, tmp_path / "best.toml", storage=f"postgresql://u:{SECRET}@h/db?password={SECRET}")
    text = path.read_text()
    assert SECRET not in text
    data = tomllib.loads(text)
    assert "injected" not in data and "mass" not in data
    assert data == tomllib.loads(__import__("tomli_w").dumps(outputs.design_file_data(oh.load_vehicle(), {})))
    assert all(line.startswith("#") for line in text.split("\n\n", 1)[0].splitlines())


def test_a_best_toml_that_would_not_load_leaves_the_old_file(tmp_path, monkeypatch):
    outputs = _fake_choice(monkeypatch, {"x": 1.0}, raw_changes={"masses.m_sp": -5.0})
    spec = spec_from_dict(_raw(), source=str(tmp_path / "s.toml"))
    old = tmp_path / "best.toml"
    old.write_text("# a good design\n")
    with pytest.raises(InvalidValueError):
        outputs.write_best(spec, old)
    assert old.read_text() == "# a good design\n"
    assert [p.name for p in tmp_path.iterdir()] == ["best.toml"]
