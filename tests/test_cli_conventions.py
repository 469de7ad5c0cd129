"""The command line's conventions (docs/cli.md, "Conventions"), checked over every verb.

Each verb's ``--help`` and a ``--dry-run`` run; the quick verbs run for real with ``--json OUT``
in a scratch folder, where every file that appears must have been announced by ``wrote PATH`` on
standard error, the JSON's numbers must carry their units in their keys and nothing may warn.
The defaults are compared with the library's constants, not with literals.
"""

from __future__ import annotations

import argparse
import ast
import functools
import json
import re
import warnings
from pathlib import Path

import pytest

from offhighway.cli import VERB_MODULES, build_parser, main

ROOT = Path(__file__).resolve().parents[1]
CLI = ROOT / "src" / "offhighway" / "cli"
TIR = ROOT / "src" / "offhighway" / "data" / "tires" / "front_540_65R28.tir"
STUDY = ROOT / "examples" / "front_axle_comfort.toml"


def _verbs(parser, prefix=()):
    """(command path, its parser) of every runnable verb, e.g. (("tire", "curves"), parser)."""
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            for name, sub in action.choices.items():
                nested = list(_verbs(sub, prefix + (name,)))
                yield from nested or [(prefix + (name,), sub)]


VERBS = dict(_verbs(build_parser()))

#: the smallest valid command line of each verb ({tmp}: a scratch folder); --dry-run is added
MINIMAL = {
    ("vehicle", "show"): [],
    ("vehicle", "schema"): [],
    ("vehicle", "derive"): ["hydro", "--out", "{tmp}/v.toml"],
    ("tire", "show"): [str(TIR)],
    ("tire", "curves"): [str(TIR), "--out", "{tmp}/c.png"],
    ("road", "show"): ["flat"],
    ("maneuver", "list"): [],
    ("maneuver", "show"): ["bump"],
    ("kc",): ["--out", "{tmp}/kc"],
    ("simulate",): ["--maneuver", "bump", "--out", "{tmp}/r.csv"],
    ("strut", "show"): ["--vehicle", "hydro"],
    ("strut", "test"): ["--vehicle", "hydro", "--stroke-amplitude", "0.02", "--frequencies", "1"],
    ("surrogate", "data"): ["--vehicle", "hydro", "--out", "{tmp}/d.npz"],
    ("surrogate", "train"): ["{tmp}/d.npz", "--out", "{tmp}/w.npz"],
    ("surrogate", "check"): ["--vehicle", "hydro"],
    ("stability",): ["--maneuver", "bump"],
    ("stability-angle",): [],
    ("validate",): ["--out", "{tmp}/val"],
    ("study", "run"): [str(STUDY)],
    ("study", "report"): [str(STUDY), "--out", "{tmp}/st"],
    ("study", "best"): [str(STUDY), "--out", "{tmp}/best.toml"],
    ("fmu", "export"): ["--out", "{tmp}/t.fmu"],
    ("compare",): ["--vehicle", "hydro", "--maneuver", "bump", "--out", "{tmp}/cmp"],
}
#: verbs that print no results, only a reference text or a figure (no --json)
NO_JSON = {("vehicle", "schema"), ("tire", "curves")}

#: unit suffixes of JSON keys (SI, and deg where a number is an angle in degrees)
UNIT_SUFFIX = re.compile(
    r"_(kg|m|mm|m2|m3|s|ms|n|n_m|pa|hz|k|deg|deg_s|rad|rad_s|m_s|m_s2|m_per_s1_75|kg_m2|"
    r"pct|per_m|per_s|n_per_m|n_s_per_m|j|w|bar|l|kmh)$"
)
#: keys of numbers without a unit: counts, ratios, identifiers (docs/cli.md)
UNITLESS = re.compile(
    r"(^|_)(samples|channels|rows|segments|points|layers|seed|trial|trials|inputs|parameters|"
    r"outputs|ratio|ratio_range|share|factor|normalised|count|counts|index|version|number|"
    r"mu|zeta|solves|runs|finished|failed|recovered|hits|misses|speedup|margin|"
    r"correlation|exit_status|group|scale|sign)$|"
    r"^(n|n_[a-z_]+|value|held_out_rows|samples_outside|worst_excursion|tan_beta|dlnh_dlnp|"
    r"(rtf|real_time_factor)(_[a-z]+)?)$"
)
#: tables keyed by names whose numbers are counts or ratios (``"outside_per_input": {"rate": 0}``)
COUNT_TABLES = frozenset({"counts", "outside_per_input", "channel_correlation"})
#: tables keyed by units, each number in its key's unit (``"noise_floors": {"N": 50.0}``)
UNIT_KEYED_TABLES = frozenset({"noise_floors"})
#: keys whose number is in the unit its document names (``"unit": "N"`` beside them): a value in a
#: channel's own unit (a validated channel's errors, offset and level; a metric's value), the
#: surrogate check's worst input's value and envelope in that input's unit
IN_DOCUMENT_UNIT = frozenset(
    {"value", "max_abs_err", "offset", "level", "ref_range", "floor", "rt", "mb", "measured", "noise_std", "envelope"}
)


@functools.lru_cache(maxsize=1)
def _dimensionless_metrics() -> frozenset:
    """The study metric library's dimensionless metrics: a KPI table's key is the metric's name
    and its unit's suffix (``roll.peak_deg``), the name alone for these (``ltr.peak``)."""
    from offhighway.study.metrics import METRICS

    return frozenset(n for n, (unit, _doc) in METRICS.items() if unit in ("-", "", "1"))


#: sub-documents that keep a file format's or a publication's names, their units beside them
#: (docs/cli.md): verb -> top-level keys
EXEMPT = {
    ("tire", "show"): {"coefficients", "dimension", "vertical", "ranges", "model", "mf_version", "use_mode"},
    ("vehicle", "show"): {"inputs", "equilibrium", "lumping", "sprung", "unsprung_front"},
    ("road", "show"): {"metadata", "statistics", "mu"},
    ("maneuver", "show"): {
        "road",
        "path",
        "lanes",
        "start",
        "speed_kmh",
        "options",
        "steering",
        "posts",
        "load",
        "speed_profile",
        "road_spacing",
    },
}


def _argv(verb, tmp):
    return list(verb) + [a.replace("{tmp}", str(tmp)) for a in MINIMAL[verb]]


def test_every_verb_has_a_minimal_line():
    assert set(VERBS) == set(MINIMAL), "a verb without a line in MINIMAL (or one gone)"


def test_verb_modules_are_the_cli_package():
    on_disk = {f"offhighway.cli.{p.stem}" for p in CLI.glob("*.py")} - {
        "offhighway.cli.__init__",
        "offhighway.cli.args",
        "offhighway.cli.output",
    }
    assert set(VERB_MODULES) == on_disk


@pytest.mark.parametrize("verb", sorted(VERBS), ids=" ".join)
def test_help_and_dry_run(verb, tmp_path, capsys):
    assert main(list(verb) + ["--help"]) == 0
    text = capsys.readouterr().out
    for stale in ("MF 5.2 only", "FMI 2.0 only", "Magic Formula 5.2 (", "FMI 2.0 co-simulation FMU", "default hydro"):
        assert stale not in text, f"{' '.join(verb)} --help says {stale!r}"
    if "eqs 3.1" in text:  # the equations are the reference study's, named so
        assert "reference study's eqs 3.1" in " ".join(text.split())
    assert main(_argv(verb, tmp_path) + ["--dry-run"]) == 0, capsys.readouterr().err
    assert list(tmp_path.iterdir()) == [], "a dry run wrote something"


def _option(parser, flag):
    return next((a for a in parser._actions if flag in a.option_strings), None)


@pytest.mark.parametrize("verb", sorted(VERBS), ids=" ".join)
def test_defaults_are_the_librarys(verb):
    from offhighway.cli.args import DEFAULT_VEHICLE
    from offhighway.realtime.integrators import DEFAULT_METHOD
    from offhighway.simulate import DEFAULT_MODEL
    from offhighway.vehicle import load_vehicle

    p = VERBS[verb]
    veh = _option(p, "--vehicle")
    if veh is not None:
        assert veh.default == DEFAULT_VEHICLE
        assert load_vehicle(veh.default).source == load_vehicle("default").source
    model = _option(p, "--model")
    if model is not None and verb != ("validate",):  # validate: --model only with --reference
        assert model.default == DEFAULT_MODEL
    method = _option(p, "--method") or _option(p, "--rt-method")
    if method is not None:
        assert method.default in (None, DEFAULT_METHOD)
        assert f"default {DEFAULT_METHOD}" in method.help
    js = _option(p, "--json")
    if verb in NO_JSON:
        assert js is None
    else:
        assert js is not None and js.nargs == "?" and js.const == "-", f"{' '.join(verb)}: --json [OUT]"


def test_help_lists_come_from_the_librarys_tables(capsys):
    from offhighway.cli.maneuver import options_markdown
    from offhighway.maneuvers.standard import time_history_names
    from offhighway.study.metrics import METRICS

    main(["simulate", "--help"])
    text = "".join(capsys.readouterr().out.split())  # argparse wraps lines at hyphens
    for name in list(METRICS) + time_history_names():
        assert name.replace(" ", "") in text, name
    assert options_markdown() in (ROOT / "docs" / "cli.md").read_text(encoding="utf-8")


def _is_number(v) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def _numeric(v) -> bool:
    """A number, or a (nested) list of numbers (``[re, im]``, a range, a point)."""
    if isinstance(v, list):
        return bool(v) and all(_numeric(x) for x in v)
    return _is_number(v)


def _is_unit(key: str) -> bool:
    from offhighway.units import parse_unit

    try:
        return key in ("-", "K") or parse_unit(key) is not None  # K: temperatures, outside the unit table
    except (KeyError, ValueError):
        return False


def test_display_units_come_from_the_reports_table(capsys):
    from offhighway.cli.study import QUANTITY_NAMES, display_units_markdown
    from offhighway.study.report import DISPLAY_UNITS

    assert set(DISPLAY_UNITS) <= set(QUANTITY_NAMES), "a display unit without a quantity name"
    assert display_units_markdown() in (ROOT / "docs" / "cli.md").read_text(encoding="utf-8")
    main(["study", "report", "--help"])
    text = "".join(capsys.readouterr().out.split())  # argparse wraps lines at hyphens
    for stored, shown in DISPLAY_UNITS.items():
        assert f"{QUANTITY_NAMES[stored]}{stored}->{shown}" in text


def test_display_units_spec():
    """``--display-units`` as docs/cli.md defines it: si is nothing converted, an item replaces the
    default's entry of its dimension, a quantity by name or by any of its units."""
    from offhighway.cli.study import display_units
    from offhighway.study.report import DISPLAY_UNITS

    assert display_units("si") == {}
    assert display_units("default") == DISPLAY_UNITS
    assert display_units("si,pressure=MPa,angle=deg") == {"Pa": "MPa", "rad": "deg"}
    got = display_units("kPa=MPa")
    assert got["kPa"] == "MPa" and "Pa" not in got and got["m"] == DISPLAY_UNITS["m"]


def test_display_units_reach_the_reports_call(tmp_path, monkeypatch, capsys):
    """``study report --display-units`` is ``Study.report(out, display_units=...)``; without it, the
    report's default (None)."""
    from offhighway.study import Study

    calls = []
    monkeypatch.setattr(
        Study, "report", lambda self, out, display_units=None: calls.append(display_units) or Path(out) / "report.html"
    )
    monkeypatch.chdir(tmp_path)
    for extra in (["--display-units", "si,pressure=kPa"], []):
        assert main(["study", "report", str(STUDY), "--out", str(tmp_path / "st"), *extra]) == 0
    assert calls == [{"Pa": "kPa"}, None]


@pytest.mark.parametrize("spec", ["pressure=mm", "pressure", "speed=km/h", "length=furlongs", "si,,"])
def test_a_bad_display_units_spec_is_refused_while_parsing(spec, tmp_path, capsys):
    rc = main(["study", "report", str(STUDY), "--display-units", spec, "--out", str(tmp_path / "st"), "--dry-run"])
    err = capsys.readouterr().err.strip().splitlines()
    assert rc == 2 and len(err) == 1 and "--display-units" in err[0], err
    assert list(tmp_path.iterdir()) == []


def _unitless_numbers(doc, path="", inherited=False):
    """Keys of numbers (or lists of numbers) whose key carries no unit, recursively into every
    sub-document.  A number is fine when its key ends in a unit (:data:`UNIT_SUFFIX`), names a
    count or ratio (:data:`UNITLESS`), is in the unit its document names (:data:`IN_DOCUMENT_UNIT`
    beside a ``unit``), or sits in a table keyed by names under a key that carries the unit
    (``"cpu_s": {"rt": 0.4}``, ``"fz_n": {"fl": [...]}``) or a count's (``"counts": {"fl": 3}``)."""
    if isinstance(doc, dict):
        in_unit = isinstance(doc.get("unit"), str)
        out = []
        for k, v in doc.items():
            suffixed = inherited or bool(UNIT_SUFFIX.search(k)) or k in COUNT_TABLES
            if isinstance(v, dict) and k in UNIT_KEYED_TABLES:
                out += [f"{path}.{k}.{u}" for u in v if not _is_unit(u)]
            elif _numeric(v):
                if not (
                    suffixed
                    or UNITLESS.search(k)
                    or k in _dimensionless_metrics()
                    or (in_unit and k in IN_DOCUMENT_UNIT)
                ):
                    out.append(f"{path}.{k}")
            else:
                out += _unitless_numbers(v, f"{path}.{k}", inherited=suffixed and isinstance(v, dict))
        return out
    if isinstance(doc, list):
        return [x for item in doc for x in _unitless_numbers(item, path + "[]", inherited)]
    return []


def test_the_unit_check_can_fail():
    assert _unitless_numbers({"mass": 1.0, "a": {"roll": [1.0]}}) == [".mass", ".a.roll"]
    assert _unitless_numbers({"mass_kg": 1.0, "samples": 3, "m": {"value": 1.0, "unit": "rad"}}) == []
    # a table under a unit-suffixed key inherits its unit; one under a bare key does not
    assert _unitless_numbers({"cpu_s": {"rt": 0.4, "mb": [1.0, 2.0]}, "cpu": {"rt": 0.4}}) == [".cpu.rt"]
    # a document's unit covers only the keys that are in it, not a time beside it
    assert _unitless_numbers({"unit": "N", "max_abs_err": 3.0, "t_max_err": 1.0}) == [".t_max_err"]
    assert _unitless_numbers({"rows": [{"eigenvalue": [[-1.0, 2.0]]}], "counts": {"a": 1}}) == [".rows[].eigenvalue"]
    # a count's name does not make a table under it unitless
    assert _unitless_numbers({"channels": {"x": {"unit": "m", "t_max_err": 1.0}}}) == [".channels.x.t_max_err"]
    assert _unitless_numbers({"ltr.peak": 0.2, "roll.peak": 0.1, "roll.peak_deg": 5.0}) == [".roll.peak"]
    assert _unitless_numbers({"noise_floors": {"N*m": 5.0, "-": 1e-3, "left": 50.0}}) == [".noise_floors.left"]
    # `value` alone is as before; the value of something (`worst_value`) names no unit: flagged
    assert _unitless_numbers({"worst_value": 0.3, "worst_envelope": [0.0, 0.1], "value": 2}) == [
        ".worst_value",
        ".worst_envelope",
    ]
    assert _unitless_numbers({"worst": {"value": 0.3, "envelope": [0.0, 0.1], "unit": "m/s"}}) == []


#: verbs quick enough to run for real (seconds), with their extra arguments
RUN = {
    ("vehicle", "show"): ["--vehicle", "hydro"],
    ("vehicle", "derive"): ["--add-mass", "w,100,0.5,0,0.8"],
    ("tire", "show"): [],
    ("tire", "curves"): ["--loads", "1", "--cambers", "0"],
    ("road", "show"): [],
    ("maneuver", "list"): [],
    ("maneuver", "show"): [],
    ("strut", "show"): [],
    ("strut", "test"): ["--plot", "{tmp}/loops.png"],
    ("simulate",): ["--duration", "1", "--metrics", "roll.peak,seat.a_w_z"],
    ("stability-angle",): ["--headings", "0", "--out", "{tmp}/tilt"],
    ("fmu", "export"): ["--native", "no"],
    ("compare",): [],
}
MEASURED = ROOT / "src" / "offhighway" / "data" / "measurements" / "synthetic_bump"
#: verbs that take half a minute or more, run for real in the slow suite: (verb, extra arguments)
SLOW_RUN = [
    (("kc",), ["--travel=-0.05:0.05:5", "--rack=-0.1:0.1:3"]),
    (("stability",), ["--linearizations", "1", "--no-sensitivities", "--plot", "{tmp}/h.png"]),
    (("validate",), ["--maneuver", "bump", "--quick"]),
    (("validate",), ["--maneuver", "bump", "--reference", f"{MEASURED}.mf4", "--channel-map", f"{MEASURED}.map.toml"]),
]
#: verbs that need another verb's output first: run in order in one folder (the slow suite)
SEQUENCES = {
    "study": [("study", "run"), ("study", "report"), ("study", "best")],
    "surrogate": [("surrogate", "data"), ("surrogate", "train"), ("surrogate", "check")],
}
SEQUENCE_ARGS = {
    ("study", "run"): ["--trials", "2", "--workers", "0", "--no-progress"],
    ("study", "report"): ["--display-units", "pressure=MPa"],
    ("study", "best"): [],
    ("surrogate", "data"): ["--quick"],
    ("surrogate", "train"): ["--epochs", "2", "--max-rows", "2000", "--curve", "{tmp}/curve.png"],
    ("surrogate", "check"): ["--weights", "{tmp}/w.npz", "--maneuvers", "bump", "--plot", "{tmp}/loops.png"],
}
#: files a verb keeps that are not its outputs: the study's storage (named in the summary's ``storage``)
NOT_OUTPUTS = re.compile(r"\.db(-shm|-wal|-journal)?$")


def test_every_verb_with_json_is_run():
    ran = set(RUN) | {v for v, _ in SLOW_RUN} | {v for seq in SEQUENCES.values() for v in seq}
    assert ran | NO_JSON == set(VERBS), "a verb whose --json no test runs (or one gone)"
    assert set(SEQUENCE_ARGS) == {v for seq in SEQUENCES.values() for v in seq}


def _files(folder) -> dict:
    return {str(p): p.stat().st_mtime_ns for p in Path(folder).rglob("*") if p.is_file()}


def _run_checked(verb, extra, tmp_path, capsys):
    """Run ``verb`` with its minimal line, ``extra`` and ``--json OUT`` in ``tmp_path``: every
    file it writes is announced, nothing warns, the JSON's numbers carry their units."""
    before = _files(tmp_path)
    out = tmp_path / f"{'_'.join(verb)}.json"
    argv = _argv(verb, tmp_path) + [a.replace("{tmp}", str(tmp_path)) for a in extra]
    if verb not in NO_JSON:
        argv += ["--json", str(out)]
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # a warning reaching the console fails the verb
        assert main(argv) == 0, capsys.readouterr().err
    err = capsys.readouterr().err
    written = {p for p, t in _files(tmp_path).items() if before.get(p) != t and not NOT_OUTPUTS.search(p)}
    announced = set(re.findall(r"^wrote (.+)$", err, re.M))
    assert written and written == announced, f"written {sorted(written)}, announced {sorted(announced)}"
    assert "Warning" not in err
    if verb in NO_JSON:
        return None
    doc = json.loads(out.read_text())
    checked = {k: v for k, v in doc.items() if k not in EXEMPT.get(verb, set())} if isinstance(doc, dict) else doc
    assert _unitless_numbers(checked) == [], f"{' '.join(verb)}: numbers without a unit in their key"
    return doc


@pytest.mark.parametrize("verb", sorted(RUN), ids=" ".join)
def test_a_run_announces_every_file_and_keys_carry_units(verb, tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    _run_checked(verb, RUN[verb], tmp_path, capsys)


@pytest.mark.slow
@pytest.mark.parametrize(
    ("verb", "extra"), SLOW_RUN, ids=[" ".join(v) + (" --reference" if "--reference" in e else "") for v, e in SLOW_RUN]
)
def test_a_long_run_announces_every_file_and_keys_carry_units(verb, extra, tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    _run_checked(verb, extra, tmp_path, capsys)


@pytest.mark.slow
@pytest.mark.parametrize("group", sorted(SEQUENCES))
def test_a_sequence_announces_every_file_and_keys_carry_units(group, tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)  # the study's default storage: the working directory
    docs = {verb: _run_checked(verb, SEQUENCE_ARGS[verb], tmp_path, capsys) for verb in SEQUENCES[group]}
    if group == "study":  # --display-units reached the page: pressures in MPa
        html = Path(docs[("study", "report")]["report"]).read_text(encoding="utf-8")
        assert "[MPa]" in html and "[bar]" not in html


def test_surrogate_check_outside_the_envelope_names_the_worst_inputs_unit(tmp_path, capsys, monkeypatch):
    """Weights whose envelope admits strut rates of +-10 mm/s only: the bump leaves it on both
    sides, and the check's JSON gives the worst input's value and envelope beside that input's
    unit (the rate's, m/s); the excursion in envelope widths follows from them by hand."""
    from offhighway.cli.surrogate import default_weights
    from offhighway.suspension.surrogate_weights import load_weights

    monkeypatch.chdir(tmp_path)
    w = load_weights(default_weights())
    k = w.inputs.index("rate")
    w.envelope_min[k], w.envelope_max[k] = -0.01, 0.01
    w.save(tmp_path / "narrow.npz")
    doc = _run_checked(
        ("surrogate", "check"), ["--weights", str(tmp_path / "narrow.npz"), "--maneuvers", "bump"], tmp_path, capsys
    )
    rng = doc["maneuvers"]["bump"]["surrogate_range"]
    assert set(rng) == {"fl", "fr"}
    for side in rng.values():
        worst = side["worst"]
        assert worst["input"] == "rate" and worst["unit"] == "m/s" and worst["envelope"] == [-0.01, 0.01]
        assert abs(worst["value"]) > 0.01 and side["samples_outside"] == side["outside_per_input"]["rate"] > 0
        assert side["worst_excursion"] == pytest.approx((abs(worst["value"]) - 0.01) / 0.02, rel=1e-12)


def test_simulate_set_and_metrics(tmp_path, capsys):
    """--set reaches the maneuver (a faster bump arrives sooner: the run's speed channel says so)
    and the KPIs print with their units."""
    from offhighway.result import Result

    out = tmp_path / "r.csv"
    assert (
        main(
            [
                "simulate",
                "--maneuver",
                "bump",
                "--set",
                "speed=5",
                "--duration",
                "0.5",
                "--out",
                str(out),
                "--metrics",
                "channel:chassis.vx:mean,roll.peak",
                "--json",
            ]
        )
        == 0
    )
    doc = json.loads(capsys.readouterr().out)
    assert doc["options"] == {"speed": 5}
    kpi = {m["name"]: m for m in doc["metrics"]}
    assert kpi["channel:chassis.vx:mean"]["value"] == pytest.approx(5.0, abs=0.1)  # default 2.78 m/s
    assert kpi["roll.peak"]["unit"] == "rad"
    res = Result.read(out)
    assert float(res["chassis.vx"].mean()) == pytest.approx(kpi["channel:chassis.vx:mean"]["value"], rel=1e-6)


def test_simulate_refuses_a_bad_option_with_the_valid_ones(tmp_path, capsys):
    from offhighway.maneuvers.standard import options

    assert main(["simulate", "--maneuver", "bump", "--set", "sped=5", "--out", str(tmp_path / "r.csv")]) == 2
    err = capsys.readouterr().err
    assert "'sped'" in err and all(k in err for k in options("bump")) and len(err.strip().splitlines()) == 1
    assert main(["simulate", "--maneuver", "bump", "--metrics", "roll.peek", "--out", str(tmp_path / "r.csv")]) == 2
    assert "did you mean 'roll.peak'" in capsys.readouterr().err
    assert list(tmp_path.iterdir()) == []


def test_a_model_failing_at_run_time_exits_3(tmp_path, capsys):
    """A run beyond the model's stable step leaves the K&C tables' range: exit 3, one line (2 is bad input)."""
    rc = main(["simulate", "--maneuver", "bump", "--method", "rk4", "--step", "0.1", "--out", str(tmp_path / "r.csv")])
    err = capsys.readouterr().err.strip().splitlines()
    assert rc == 3 and err[-1].startswith("offhighway: error:"), err
    assert not (tmp_path / "r.csv").exists()


def test_strut_without_a_strut_says_so_in_one_line(capsys):
    assert main(["strut", "show"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "no hydro-pneumatic front strut" in err[0] and "--vehicle hydro" in err[0]


def test_the_default_study_storage_is_the_working_directory(tmp_path, monkeypatch):
    from offhighway.cli.study import _study

    monkeypatch.chdir(tmp_path)
    st = _study(argparse.Namespace(file=STUDY, storage=None, study=None))
    assert st.storage == f"sqlite:///{tmp_path.resolve() / (st.spec.name + '.db')}"
    assert list(tmp_path.iterdir()) == []  # named, not yet made


def test_sobol_start_up_designs_of_any_size_do_not_warn():
    from dataclasses import replace

    from offhighway.study.engine import startup_designs
    from offhighway.study.spec import load_spec

    spec = replace(load_spec(STUDY), startup="sobol", startup_trials=5)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert len(startup_designs(spec)) == 5


#: calls that write a file; a verb function making one says so with wrote / announce_files / emit_json
_WRITERS = {
    "atomic_write_bytes",
    "atomic_write_json",
    "atomic_write_text",
    "write",
    "save",
    "write_report",
    "export",
    "write_kc",
    "plot_all",
    "save_dataset",
    "report",
    "best",
}
_ANNOUNCERS = {"wrote", "announce_files"}


def test_every_writing_function_announces_its_files():
    """Mechanical, over the source of every verb module: a function that writes also says ``wrote``."""
    missing = []
    for path in sorted(CLI.glob("*.py")):
        if path.name in ("output.py", "args.py"):
            continue
        for fn in ast.walk(ast.parse(path.read_text())):
            if not isinstance(fn, ast.FunctionDef) or not fn.name.startswith("_"):
                continue
            called = {
                c.func.attr if isinstance(c.func, ast.Attribute) else getattr(c.func, "id", None)
                for c in ast.walk(fn)
                if isinstance(c, ast.Call) and ast.unparse(c.func) not in ("sys.stdout.write", "sys.stderr.write")
            }
            if called & _WRITERS and not called & _ANNOUNCERS:
                missing.append(f"{path.name}:{fn.name}")
    assert not missing, f"functions that write without 'wrote PATH': {missing}"
