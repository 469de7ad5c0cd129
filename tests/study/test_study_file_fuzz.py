"""Property-based: random mutations of the shipped example study file
(``examples/front_axle_comfort.toml``) -- edits of its text, and edits of its parsed tables (keys
dropped, values replaced by arbitrary TOML values, entries duplicated or emptied) -- read as a
valid study (whose summary and fingerprint then work) or raise a typed InputError naming the
file, never another exception."""

import copy
import tomllib
from pathlib import Path

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from offhighway.errors import InputError
from offhighway.study.spec import StudySpec, load_spec, spec_from_dict, spec_summary

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "front_axle_comfort.toml"
TEXT = EXAMPLE.read_text(encoding="utf-8")
RAW = tomllib.loads(TEXT)
LISTS = ("variables", "load_cases", "scenarios", "objectives", "constraints")

#: arbitrary TOML-representable values, nested a little
SCALARS = st.one_of(
    st.booleans(), st.integers(-(10**20), 10**20), st.floats(allow_nan=True, allow_infinity=True), st.text(max_size=10)
)
VALUES = st.recursive(
    SCALARS,
    lambda inner: st.one_of(st.lists(inner, max_size=3), st.dictionaries(st.text(max_size=6), inner, max_size=3)),
    max_leaves=6,
)
#: characters a text edit inserts: TOML's syntax, digits, letters, a non-ASCII one
ALPHABET = st.sampled_from(list("[]{}=\",.#\n -+_e0123456789.aznx\t'") + ["ä", "\u2028"])


def _check(spec):
    assert isinstance(spec, StudySpec)
    spec_summary(spec)
    spec.fingerprint()


def test_the_example_reads():
    _check(load_spec(EXAMPLE))


@settings(max_examples=50, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(
    edits=st.lists(
        st.tuples(st.integers(0, len(TEXT)), st.integers(0, 40), st.text(ALPHABET, max_size=8)), min_size=1, max_size=3
    )
)
def test_text_edits_of_the_example_read_or_are_a_typed_error(tmp_path, edits):
    """Each edit replaces ``length`` characters at ``position`` with a few of TOML's own."""
    text = TEXT
    for pos, length, insert in edits:
        pos = min(pos, len(text))
        text = text[:pos] + insert + text[pos + length :]
    path = tmp_path / "mutated.toml"
    path.write_text(text, encoding="utf-8")
    try:
        spec = load_spec(path)
    except InputError as exc:
        assert str(path.name) in str(exc)
    else:
        _check(spec)


def _tables(raw):
    """(label, table) of every table of the study file, nested load-case masses included."""
    out = [("study", raw["study"])]
    for key in LISTS:
        for t in raw.get(key, []):
            out.append((key, t))
            masses = t.get("masses", []) if isinstance(t, dict) else []
            for m in masses if isinstance(masses, list) else []:  # an earlier edit may have made it a scalar
                out.append(("masses", m))
    return out


@st.composite
def table_edits(draw):
    raw = copy.deepcopy(RAW)
    for _ in range(draw(st.integers(1, 3))):
        op = draw(st.sampled_from(["set", "drop", "duplicate", "empty", "add"]))
        if op in ("duplicate", "empty"):
            key = draw(st.sampled_from(LISTS))
            if op == "duplicate" and raw.get(key):
                raw[key].append(copy.deepcopy(draw(st.sampled_from(raw[key]))))
            else:
                raw[key] = []
            continue
        tables = [t for _label, t in _tables(raw) if isinstance(t, dict)]
        if not tables:
            continue
        table = draw(st.sampled_from(tables))
        if op == "drop" and table:
            table.pop(draw(st.sampled_from(sorted(table))))
        elif op == "set" and table:
            table[draw(st.sampled_from(sorted(table)))] = draw(VALUES)
        else:
            table[draw(st.text(min_size=1, max_size=8))] = draw(VALUES)
    return raw


@settings(max_examples=60, deadline=None)
@given(raw=table_edits())
def test_table_edits_of_the_example_read_or_are_a_typed_error(raw):
    try:
        spec = spec_from_dict(raw, source="fuzz-study.toml")
    except InputError as exc:
        assert exc.source == "fuzz-study.toml"
    else:
        _check(spec)
