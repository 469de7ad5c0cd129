"""Bad vehicle files -- each kind of input that would reach Python or numpy unchecked, or give a
NaN result -- raise a typed OffhighwayError naming the file, the dotted field and the value, in
one line."""

from __future__ import annotations

import dataclasses
import math
import os
from pathlib import Path

import pytest

import offhighway as oh
from offhighway.errors import (
    FileFormatError,
    GeometryError,
    InputError,
    InvalidValueError,
    MissingFieldError,
    NoEquilibriumError,
    OffhighwayError,
    UnitError,
    UnknownFieldError,
)
from offhighway.units import parse_unit
from offhighway.vehicle import vehicle_from_dict
from offhighway.vehicle.schema import MAX_TABLE_POINTS, SCHEMA, Field

from .helpers import DATA, DEFAULT_FILE, default_dict
from ..helpers.scratch import write_input

TIRES = DATA / "tires"
FRONT_TIR = TIRES / "front_540_65R28.tir"
#: the default tractor with its tyre paths absolute, so that it loads from any folder
BASE_TEXT = DEFAULT_FILE.read_text().replace('"tires/', f'"{TIRES.as_posix()}/')


def write(tmp_path: Path, text: str | bytes, name: str = "tractor.toml") -> Path:
    return write_input(tmp_path, text, name)


def replaced(old: str, new: str, text: str = BASE_TEXT) -> str:
    assert old in text, old
    return text.replace(old, new, 1)


def load_error(path, exc_type=InputError):
    """Load ``path``: it must raise ``exc_type``, with a one-line message naming the file."""
    with pytest.raises(exc_type) as info:
        oh.load_vehicle(path)
    msg = str(info.value)
    assert str(path) in msg, msg
    assert "\n" not in msg and len(msg) < 600, msg
    return info.value


def dict_error(data, exc_type=InputError, field=None):
    with pytest.raises(exc_type) as info:
        vehicle_from_dict(data, source="my_tractor.toml", base_dir=DATA)
    err = info.value
    msg = str(err)
    assert "my_tractor.toml" in msg and "\n" not in msg and len(msg) < 600, msg
    if field is not None:
        assert err.field == field, msg
    return err


def test_the_bundled_vehicles_load_and_stand():
    for name in ("default", "hydro", "mcpherson"):
        eq = oh.equilibrium(oh.load_vehicle(name))
        assert all(math.isfinite(v) and v > 0 for v in eq.refined.values())


# ---------------------------------------------------------------- the file itself


def test_a_file_not_in_utf8_names_its_line(tmp_path):
    p = write(tmp_path, replaced('description = "', 'description = "\u00e9').encode("latin-1"))
    err = load_error(p, FileFormatError)
    assert err.field.startswith("line ") and "UTF-8" in err.reason


def test_a_utf16_file_is_refused_and_a_utf8_bom_is_read(tmp_path):
    load_error(write(tmp_path, BASE_TEXT.encode("utf-16")), FileFormatError)
    veh = oh.load_vehicle(write(tmp_path, b"\xef\xbb\xbf" + BASE_TEXT.encode("utf-8"), "bom.toml"))
    assert veh.m_sp == 4490.0


def test_an_integer_of_400_digits(tmp_path):
    err = load_error(write(tmp_path, replaced("m_sp = 4490.0", "m_sp = " + "9" * 400)), InvalidValueError)
    assert err.field == "masses.m_sp" and "digits" in str(err)


def test_an_integer_beyond_pythons_digit_limit(tmp_path):
    """5000 digits: more than int() converts from text (4300), the TOML reader fails."""
    err = load_error(write(tmp_path, replaced("m_sp = 4490.0", "m_sp = " + "9" * 5000)), FileFormatError)
    assert err.field == "TOML syntax"


def test_an_array_nested_5000_deep(tmp_path):
    deep = "[" * 5000 + "]" * 5000
    load_error(write(tmp_path, replaced('name = "', f'x = {deep}\nname = "')), FileFormatError)


def test_an_array_nested_deep_but_readable_is_a_short_error(tmp_path):
    deep = "[" * 200 + "1.0" + "]" * 200
    err = load_error(write(tmp_path, replaced("m_sp = 4490.0", f"m_sp = {deep}")), InvalidValueError)
    assert err.field == "masses.m_sp"


@pytest.mark.parametrize("unit", ["1 km^200", "1 mm^9*mm^9*mm^9*mm^9*mm^9*mm^9/mm^9/mm^9"])
def test_a_unit_that_overflows(tmp_path, unit):
    err = load_error(write(tmp_path, replaced("w = 2.70 ", f'w = "{unit}" ')), UnitError)
    assert err.field == "geometry.w"


def test_a_value_or_unit_that_is_too_long(tmp_path):
    err = load_error(write(tmp_path, replaced("w = 2.70 ", 'w = "1 ' + "m*" * 60 + 'm" ')), InvalidValueError)
    assert err.field == "geometry.w"
    err = load_error(write(tmp_path, replaced('length = "m"', 'length = "' + "m*" * 60 + 'm/m^60"')), UnitError)
    assert err.field == "units.length" and "100 characters" in err.reason


def test_parse_unit_keeps_the_factor_a_finite_nonzero_float():
    with pytest.raises(ValueError):
        parse_unit("km^200")
    with pytest.raises(ValueError):  # underflows to 0 before the last term brings it back
        parse_unit("mm^9*mm^9*mm^9*mm^9*mm^9*mm^9*mm^9*mm^9*mm^9*mm^9*mm^9*mm^9/mm^9/mm^9/mm^9/mm^9/mm^9")
    with pytest.raises(ValueError):
        parse_unit("MPa^9*MPa^9*MPa^9*MPa^9*MPa^9*MPa^9*MPa^9")
    assert parse_unit("N*s/m").factor == 1.0


def test_a_base_unit_with_a_huge_power(tmp_path):
    err = load_error(write(tmp_path, replaced('length = "m"', 'length = "km^999"')), UnitError)
    assert err.field == "units.length"


def test_a_base_unit_whose_factor_would_overflow_a_keys_unit():
    """1 unit = 1e159 m: the inertias' kg*m^2 would be 1e318, beyond the float range."""
    d = default_dict()
    d["units"] = {"length": "km^9*km^9*km^9/mm^9/mm^9/mm^8"}
    dict_error(d, UnitError, "units.length")


def test_a_file_in_mm_read_as_metres_is_out_of_range():
    d = default_dict()
    d["units"] = {"length": "km"}
    err = dict_error(d, InvalidValueError)
    assert "in SI" in err.reason


def test_empty_file_directory_missing_file_and_fifo(tmp_path):
    err = load_error(write(tmp_path, ""), MissingFieldError)
    assert err.field == "masses.m_sp"
    err = load_error(tmp_path, FileFormatError)
    assert "directory" in err.reason
    load_error(tmp_path / "nope.toml", FileFormatError)
    fifo = tmp_path / "pipe.toml"
    os.mkfifo(fifo)
    err = load_error(fifo, FileFormatError)  # reading it would block for ever
    assert "regular" in err.reason


def test_a_file_larger_than_the_maximum(tmp_path):
    p = write(tmp_path, BASE_TEXT + "#" * (2 * 1024 * 1024))
    err = load_error(p, FileFormatError)
    assert "too large" in err.reason and str(1024**2) in err.reason


# ---------------------------------------------------------------- the tyre files


def test_a_tyre_file_name_of_300_characters(tmp_path):
    p = write(tmp_path, replaced(FRONT_TIR.as_posix(), "a" * 300 + ".tir"))
    err = load_error(p, InvalidValueError)
    assert err.field == "tires.front" and "too long" in err.reason


@pytest.mark.parametrize("what", ["directory", "toml", "binary", "empty", "nul"])
def test_a_tyre_file_that_is_not_one_names_the_vehicle_field(tmp_path, what):
    target = {
        "directory": lambda: tmp_path,
        "toml": lambda: DEFAULT_FILE,
        "binary": lambda: write(tmp_path, bytes(range(256)) * 8, "bin.tir"),
        "empty": lambda: write(tmp_path, "", "empty.tir"),
        "nul": lambda: "x\\u0000.tir",
    }[what]()
    p = write(tmp_path, replaced(FRONT_TIR.as_posix(), Path(target).as_posix() if what != "nul" else target))
    err = load_error(p)
    assert err.field == "tires.front"
    if what in ("toml", "binary", "empty"):
        # "<vehicle>: tires.front = '<tyre>': <tyre>: <the tyre reader's error>"
        assert str(err).startswith(f"{p}: tires.front = '{target}': {target}"), str(err)


def test_a_tyre_parameter_outside_its_range_names_the_vehicle_field_and_the_line(tmp_path):
    tir = tmp_path / "soft.tir"
    text = FRONT_TIR.read_text()
    lines = [ln for ln in text.splitlines() if ln.strip().upper().startswith("VERTICAL_STIFFNESS")]
    assert lines
    tir.write_text(text.replace(lines[0], "VERTICAL_STIFFNESS = 1e-300"))
    err = load_error(write(tmp_path, replaced(FRONT_TIR.as_posix(), tir.as_posix())), InvalidValueError)
    assert err.field == "tires.front" and "VERTICAL_STIFFNESS" in str(err) and "line " in str(err)


# ---------------------------------------------------------------- values


def test_a_wheelbase_of_1e308(tmp_path):
    err = load_error(write(tmp_path, replaced("w = 2.70 ", "w = 1e308 ")), InvalidValueError)
    assert err.field == "geometry.w" and "range" in err.reason


@pytest.mark.parametrize("key", ["m_sp", "m_axle", "m_wheel_f", "m_steer_cyl"])
def test_a_mass_of_1e308(key):
    d = default_dict()
    d["masses"][key] = 1e308
    dict_error(d, InvalidValueError, f"masses.{key}")


def test_a_mass_of_1e308_in_a_vehicle_built_in_code_is_a_typed_equilibrium_error():
    veh = oh.load_vehicle()
    bad = dataclasses.replace(veh, masses={**veh.masses, "m_sp": 1e308, "m_axle": 1e308})
    with pytest.raises(InvalidValueError) as info:
        oh.equilibrium(bad)
    assert info.value.field.startswith("masses")


def test_a_vehicle_that_tips_or_crushes_its_tyres_has_no_equilibrium(tmp_path):
    d = default_dict()
    d["masses"]["m_axle"] = 20000.0  # a heavy axle housing far behind the rear axle
    d["geometry"]["x_axle_cog"] = -20.0
    d["inertias"]["I_axle"] = [2000.0, 2000.0, 2000.0]
    with pytest.raises(NoEquilibriumError, match="tips"):
        oh.equilibrium(vehicle_from_dict(d, source="tips.toml", base_dir=DATA))
    tir = tmp_path / "soft.tir"
    text = FRONT_TIR.read_text()
    line = [ln for ln in text.splitlines() if ln.strip().upper().startswith("VERTICAL_STIFFNESS")][0]
    tir.write_text(text.replace(line, "VERTICAL_STIFFNESS = 2000.0"))
    d = default_dict()
    d["tires"]["front"] = tir.as_posix()
    with pytest.raises(NoEquilibriumError, match="tires.front"):
        oh.equilibrium(vehicle_from_dict(d, source="soft.toml", base_dir=DATA))


@pytest.mark.parametrize(
    "toml_value, exc",
    [
        ("true", InvalidValueError),
        ("false", InvalidValueError),  # a bool is an int in Python
        ("1979-05-27", InvalidValueError),
        ("1979-05-27T07:32:00Z", InvalidValueError),
        ("07:32:00", InvalidValueError),
        ("{ value = 4490.0 }", InvalidValueError),
        ("[4490.0]", InvalidValueError),
        ('"heavy"', InvalidValueError),
        ("nan", InvalidValueError),
        ("inf", InvalidValueError),
        ("-inf", InvalidValueError),
        ("0.0", InvalidValueError),
        ("-4490.0", InvalidValueError),
        ('"4490 parsec"', UnitError),
        ('"4490 m"', UnitError),
        ('"' + "9" * 200 + ' kg"', InvalidValueError),
    ],
)
def test_a_mass_that_is_not_a_mass(tmp_path, toml_value, exc):
    err = load_error(write(tmp_path, replaced("m_sp = 4490.0", f"m_sp = {toml_value}")), exc)
    assert err.field == "masses.m_sp"


def test_a_table_or_bool_where_a_hardpoint_or_tensor_is_expected():
    d = default_dict()
    d["front_suspension"]["hardpoints"]["K"] = [True, 0.77, 0.89]
    dict_error(d, InvalidValueError, "front_suspension.hardpoints.K[0]")
    d = default_dict()
    d["front_suspension"]["hardpoints"] = [1.0, 2.0]
    dict_error(d, InvalidValueError, "front_suspension.hardpoints")
    d = default_dict()
    d["inertias"]["I_sp"] = {"xx": 2100.0}
    dict_error(d, InvalidValueError, "inertias.I_sp")


def test_a_hardpoint_far_away():
    d = default_dict()
    d["front_suspension"]["hardpoints"]["K"] = [-0.02, 0.77, 1e300]
    dict_error(d, GeometryError, "front_suspension.hardpoints.K")


def test_hardpoints_that_cannot_assemble():
    """The lower ball joint D on the lower wishbone's hinge axis E1-E2: the arm cannot swing."""
    d = default_dict()
    hp = d["front_suspension"]["hardpoints"]
    hp["D"] = [0.0, 0.30, 0.365]
    err = dict_error(d, GeometryError, "front_suspension.hardpoints")
    assert "cannot assemble" in err.reason


@pytest.mark.parametrize(
    "body, tensor",
    [
        ("I_wishbone_up", [420000.0, 420000.0, 800000.0]),  # kg*mm^2 written as kg*m^2: 120 m radius of gyration
        ("I_axle", [1e-9, 1e-9, 1e-9]),  # a 380 kg housing as small as a grain of sand
    ],
)
def test_an_inertia_that_does_not_fit_its_mass(body, tensor):
    d = default_dict()
    d["inertias"][body] = tensor
    err = dict_error(d, InvalidValueError, f"inertias.{body}")
    assert "gyration" in err.reason


def test_a_damper_table_of_a_million_points_is_refused_quickly_and_shortly():
    d = default_dict()
    n = 1_000_000
    d["front_suspension"]["damper"] = {
        "type": "table",
        "velocity": [float(i) for i in range(n)],
        "force": [float(i) for i in range(n)],
    }
    err = dict_error(d, InvalidValueError, "front_suspension.damper.velocity")
    assert str(MAX_TABLE_POINTS) in err.reason


@pytest.mark.parametrize("n, exc", [(MAX_TABLE_POINTS + 1, InvalidValueError), (1_000_000, FileFormatError)])
def test_a_damper_table_too_long_in_a_file(tmp_path, n, exc):
    """Past the maximum a table is refused; a million points make the file too large to be read."""
    values = ",".join(["1"] * n)
    text = replaced(
        'type = "linear"\ncoefficient = 7100.0', f'type = "table"\nvelocity = [{values}]\nforce = [{values}]'
    )
    err = load_error(write(tmp_path, text), exc)
    assert err.field == ("front_suspension.damper.velocity" if exc is InvalidValueError else "file")


def test_an_unknown_key_that_is_long_or_holds_a_newline_stays_one_line(tmp_path):
    p = write(tmp_path, replaced("m_sp = 4490.0", 'm_sp = 4490.0\n"a\\nb" = 1.0\n'))
    err = load_error(p, UnknownFieldError)
    assert err.field == 'masses."a\\nb"'
    d = default_dict()
    d["masses"]["k" * 100_000] = 1.0
    dict_error(d, UnknownFieldError)


def test_a_huge_integer_in_the_strut():
    d = dict(oh.load_vehicle("hydro").raw)
    d["front_suspension"] = {
        **d["front_suspension"],
        "strut": {**d["front_suspension"]["strut"], "piston_diameter": 10**400},
    }
    dict_error(d, InvalidValueError, "front_suspension.strut.piston_diameter")


def test_every_number_of_the_schema_has_a_physical_range():
    def walk(table, prefix=""):
        for key, spec in table.items():
            if isinstance(spec, dict):
                yield from walk(spec, f"{prefix}{key}.")
            elif isinstance(spec, Field) and spec.kind in ("number", "vector3", "array", "tensor3"):
                yield f"{prefix}{key}", spec

    for name, spec in walk(SCHEMA):
        assert spec.low is not None and spec.high is not None and spec.low <= spec.high, name
        if spec.check == "positive":
            assert spec.low > 0, name
        if spec.default not in (None,) and isinstance(spec.default, float):
            assert spec.low <= spec.default <= spec.high, name


def test_any_error_is_an_offhighway_error_and_a_value_error():
    """Callers catch OffhighwayError (and, for input errors, ValueError)."""
    d = default_dict()
    d["geometry"]["w"] = 1e308
    err = dict_error(d)
    assert isinstance(err, OffhighwayError) and isinstance(err, ValueError)
