"""Property-based: whatever a [front_suspension.strut] table holds, the reader returns a valid
strut or raises a typed input error (a bad value, a unit that does not fit) naming a strut field --
never another exception; the
input schedule likewise for any step and duration."""

import copy

import pytest
from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st

import offhighway as oh
from offhighway.errors import InputError, InvalidValueError
from offhighway.maneuvers.schedule import input_schedule
from offhighway.suspension.hydropneumatic import PARAMETER_DOCS, strut_from_dict

HYDRO = oh.load_vehicle("hydro")
BASE = copy.deepcopy(dict(HYDRO.raw["front_suspension"]["strut"]))
KEYS = sorted(PARAMETER_DOCS) + ["type", "not_a_parameter"]
VALUES = st.one_of(
    st.none(),
    st.booleans(),
    st.integers(-10, 10),
    st.text(max_size=5),
    st.floats(allow_nan=True, allow_infinity=True),
    st.lists(st.floats(), max_size=3),
    st.dictionaries(st.sampled_from(["bump_area", "rebound_area", "x"]), st.floats(), max_size=3),
)


@settings(max_examples=400, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.dictionaries(st.sampled_from(KEYS), VALUES, max_size=4))
def test_any_strut_table_gives_a_strut_or_a_typed_error(changes):
    table = {**copy.deepcopy(BASE), **changes}
    try:
        strut_from_dict(table, 16000.0, source="fuzz.toml")
    except InputError as exc:  # InvalidValueError, UnitError ...
        assert "front_suspension.strut" in str(exc) and "\n" not in str(exc)


@settings(max_examples=200, deadline=None)
@given(step=VALUES, duration=VALUES)
@example(step=1e-300, duration=None)  # astronomically many steps
@example(step=1e-3, duration=1e300)
@example(step=5.0, duration=1e-6)  # shorter than one step
def test_any_step_and_duration_give_a_schedule_or_a_typed_error(step, duration):
    man = oh.maneuvers.standard("bump", HYDRO)
    try:
        s = input_schedule(man, step, duration=duration)
    except InvalidValueError as exc:
        assert "step" in str(exc) or "duration" in str(exc)
    else:
        assert s.n_steps >= 0 and s.step > 0


def test_the_base_table_is_valid():
    assert strut_from_dict(copy.deepcopy(BASE), 16000.0).static_force == pytest.approx(16000.0)
