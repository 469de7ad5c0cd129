"""Study files: a valid one reads as written; each kind of bad input is a typed error naming
the field (before any run)."""

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import offhighway as oh
from offhighway.errors import InputError, InvalidValueError, MissingFieldError, UnknownFieldError
from offhighway.study.checks import check_spec
from offhighway.study.evaluate import StudyContext
from offhighway.study.spec import load_spec, spec_from_dict

from .conftest import small_study_text


def test_reads_the_small_study(small_study):
    spec = load_spec(small_study())
    assert [v.name for v in spec.variables] == ["front_suspension.damper.coefficient", "front_suspension.spring.rate"]
    assert spec.variables[0].log and spec.variables[0].low == 3000.0
    assert [lc.name for lc in spec.load_cases] == ["as built", "rear implement"]
    assert spec.load_cases[1].masses[0].mass == 600.0
    assert spec.objectives[1].aggregate == "weighted"
    assert spec.constraints[0].lower == 0.3
    # one run per (load case, scenario), each with every metric needed there
    runs = spec.runs()
    assert set(runs) == {("as built", "rough"), ("rear implement", "rough")}
    assert {m.name for m in runs[("as built", "rough")]} == {
        "seat.a_w_z",
        "tyre_load.dlc_front",
        "tyre_load.min_ratio_front",
    }


def _bad(tmp_path, old, new):
    text = small_study_text()
    assert old in text
    path = tmp_path / "bad.toml"
    path.write_text(text.replace(old, new, 1))
    return path


@pytest.mark.parametrize(
    "old, new, error, field",
    [
        ("low = 3000.0", "low = 20000.0", InvalidValueError, "variables[0].high"),  # bounds reversed
        ("log = true", "log = 1", InvalidValueError, "variables[0].log"),
        ("low = 100000.0", "lo = 100000.0", UnknownFieldError, "variables[1].lo"),
        ('metric = "seat.a_w_z"', 'metric = "seat.a_w_q"', InvalidValueError, "objectives[0].metric"),
        ('aggregate = "weighted"', 'aggregate = "median"', InvalidValueError, "objectives[1].aggregate"),
        ("lower = 0.3", "", MissingFieldError, "constraints[0].upper"),
        ('sampler = "nsga2"', 'sampler = "cmaes"', InvalidValueError, "study.sampler"),
        ("mass = 600.0", "mass = -600.0", InvalidValueError, "load_cases[1].masses[0].mass"),
        (
            "position = [-3.6, 0.0, 0.9]",
            "position = [-3.6, 0.4, 0.9]",
            InvalidValueError,
            "load_cases[1].masses[0].position",
        ),
        ('aggregate = "max"', 'aggregate = "max"\nscenarios = ["moose"]', InvalidValueError, "objectives[0].scenarios"),
    ],
)
def test_bad_study_file_is_a_typed_error_naming_the_field(tmp_path, old, new, error, field):
    with pytest.raises(error) as exc:
        load_spec(_bad(tmp_path, old, new))
    assert exc.value.field == field
    assert "bad.toml" in exc.value.source


def test_unknown_vehicle_path_is_caught_before_any_run(tmp_path):
    spec = load_spec(_bad(tmp_path, 'path = "front_suspension.spring.rate"', 'path = "front_suspension.spring.rat"'))
    with pytest.raises(InvalidValueError) as exc:
        check_spec(spec, StudyContext(spec))
    assert "front_suspension.spring.rat" in str(exc.value)


@pytest.mark.parametrize(
    "old, new, field",
    [
        ("low = 100000.0", "low = -100000.0", "variables[1].low"),  # a bound the vehicle rejects
        ('metric = "seat.a_w_z"', 'metric = "strut.peak_pressure"', "objectives[0].metric"),  # no strut here
        ('maneuver = "iso5008-rough"', 'maneuver = "iso5008-bumpy"', "scenarios[0]"),
    ],
)
def test_bad_input_against_the_vehicle_is_caught_before_any_run(tmp_path, old, new, field):
    spec = load_spec(_bad(tmp_path, old, new))
    with pytest.raises(InputError) as exc:
        check_spec(spec, StudyContext(spec))
    assert exc.value.field == field


def test_not_toml(tmp_path):
    path = tmp_path / "broken.toml"
    path.write_text("[study\nname = 1\n")
    with pytest.raises(InputError) as exc:
        oh.study.load(path)
    assert "broken.toml" in exc.value.source


_VALUES = st.one_of(
    st.none(),
    st.booleans(),
    st.integers(-(10**9), 10**9),
    st.floats(allow_nan=True),
    st.text(max_size=12),
    st.lists(st.floats(-10, 10), max_size=4),
)


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(data=st.data())
def test_any_value_in_any_field_reads_or_is_a_typed_error(data):
    """Replace one field of a valid study file (any table, any key, or a new key) by an arbitrary
    value: the reader accepts it or raises an InputError naming the file -- never another error."""
    import copy
    import tomllib

    raw = tomllib.loads(small_study_text())
    tables = [("study", raw["study"])] + [
        (k, t) for k in ("variables", "load_cases", "scenarios", "objectives", "constraints") for t in raw[k]
    ]
    _name, table = data.draw(st.sampled_from(tables))
    key = data.draw(st.sampled_from(sorted(table) + ["unexpected"]))
    raw = copy.deepcopy(raw)
    target = raw["study"] if _name == "study" else next(t for t in raw[_name] if t == table)
    value = data.draw(_VALUES)
    if value is None:
        target.pop(key, None)
    else:
        target[key] = value
    try:
        spec_from_dict(raw, source="fuzz.toml")
    except InputError as exc:
        assert exc.source == "fuzz.toml"
