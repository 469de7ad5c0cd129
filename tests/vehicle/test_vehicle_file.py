"""Vehicle-file loading: units, defaults, and every kind of bad input gives a typed, named error."""

from __future__ import annotations

import math

import numpy as np
import pytest

import offhighway as oh
from offhighway.errors import (
    FileFormatError,
    GeometryError,
    InputError,
    InvalidValueError,
    MissingFieldError,
    UnitError,
    UnknownFieldError,
)
from offhighway.vehicle import vehicle_from_dict

from .helpers import DATA, DEFAULT_FILE, default_dict


def load(d, source="test.toml"):
    return vehicle_from_dict(d, source=source, base_dir=DATA)


def test_default_loads_with_documented_shape():
    veh = oh.load_vehicle()
    assert set(veh.hardpoints) == {"A", "B", "C1", "C2", "D", "E1", "E2", "K", "M", "N", "R1", "R2", "W"}
    assert veh.hardpoints["K"].shape == (3,)
    # the right side mirrors the left (y -> -y)
    for name, p in veh.hardpoints.items():
        assert np.allclose(veh.hardpoints_side("right")[name], p * [1, -1, 1])
    assert veh.m_sp == 4490.0 and veh.w == 2.70 and veh.perc_sprung == 0.65
    assert veh.front_suspension.spring.design_length == pytest.approx(
        np.linalg.norm(veh.hardpoints["R2"] - veh.hardpoints["R1"])
    )
    assert veh.tire_files["front"].name == "front_540_65R28.tir"
    # wheel travel about +-50 mm, wheelbase about 2.7 m
    assert veh.front_suspension.travel_min == -0.05 and veh.front_suspension.travel_max == 0.05


def test_perc_sprung_defaults_to_half():
    d = default_dict()
    del d["masses"]["perc_sprung"]
    assert load(d).perc_sprung == 0.5


def test_units_section_converts_to_si(tmp_path):
    """The same vehicle written in mm / t / kN gives identical SI values."""
    d = default_dict()
    mm = 1000.0
    d["units"] = {"length": "mm", "mass": "t", "force": "kN", "time": "s", "angle": "rad", "power": "kW"}
    for k in d["masses"]:
        if k != "perc_sprung":
            d["masses"][k] /= 1000.0
    for k, v in d["geometry"].items():
        if k != "g":
            d["geometry"][k] = [c * mm for c in v] if isinstance(v, list) else v * mm
    d["geometry"]["g"] *= mm  # mm/s^2
    for k, v in d["inertias"].items():  # t*mm^2 = 1e-3 kg * 1e-6 m^2 -> value * 1e9 / 1e3... in t*mm^2
        d["inertias"][k] = (np.asarray(v) * 1e-3 * 1e6).tolist()
    fs = d["front_suspension"]
    fs["travel_min"] *= mm
    fs["travel_max"] *= mm
    fs["hardpoints"] = {k: [c * mm for c in v] for k, v in fs["hardpoints"].items()}
    fs["spring"]["rate"] /= 1e3 * mm  # kN/mm
    fs["spring"]["force_at_design"] /= 1e3
    fs["damper"]["coefficient"] /= 1e3 * mm
    d["steering"]["stroke"] *= mm
    d["drive"]["engine_power"] /= 1e3
    d["drive"]["max_wheel_torque"] /= 1e3 / mm  # kN*mm
    d["drive"]["max_brake_torque"] /= 1e3 / mm
    d["rear_axle"]["wheel_center_z"] *= mm
    a, b = oh.load_vehicle(), load(d)
    for k in a.masses:
        assert b.masses[k] == pytest.approx(a.masses[k], rel=1e-12)
    for k in a.geometry:
        assert np.allclose(b.geometry[k], a.geometry[k], rtol=1e-12)
    for k in a.hardpoints:
        assert np.allclose(b.hardpoints[k], a.hardpoints[k], rtol=1e-12)
    assert np.allclose(b.bodies["sprung"].inertia, a.bodies["sprung"].inertia, rtol=1e-12)
    assert b.front_suspension.spring.rate == pytest.approx(a.front_suspension.spring.rate)
    assert b.front_suspension.damper.coefficient == pytest.approx(a.front_suspension.damper.coefficient)
    assert b.drive.max_wheel_torque == pytest.approx(a.drive.max_wheel_torque)


def test_value_with_its_own_unit():
    d = default_dict()
    d["geometry"]["w"] = "2700 mm"
    d["front_suspension"]["spring"]["rate"] = "250 N/mm"
    d["masses"]["m_sp"] = "4.49 t"
    v = load(d)
    assert v.w == pytest.approx(2.7) and v.m_sp == pytest.approx(4490.0)
    assert v.front_suspension.spring.rate == pytest.approx(250000.0)


def expect(exc_type, d, field, value_repr=None):
    with pytest.raises(exc_type) as info:
        load(d, source="my_tractor.toml")
    err = info.value
    assert isinstance(err, InputError)
    msg = str(err)
    assert "my_tractor.toml" in msg and field in msg, msg
    assert err.field == field
    if value_repr is not None:
        assert value_repr in msg, msg
    return err


def test_unknown_key_is_a_typo_with_suggestion():
    d = default_dict()
    d["masses"]["m_wheel_ff"] = 10.0
    err = expect(UnknownFieldError, d, "masses.m_wheel_ff", "10.0")
    assert "m_wheel_f" in err.reason


def test_unknown_section():
    d = default_dict()
    d["suspension"] = {"x": 1}
    expect(UnknownFieldError, d, "suspension")


def test_missing_field():
    d = default_dict()
    del d["geometry"]["w_f"]
    expect(MissingFieldError, d, "geometry.w_f")


def test_missing_hardpoint():
    d = default_dict()
    del d["front_suspension"]["hardpoints"]["K"]
    expect(MissingFieldError, d, "front_suspension.hardpoints.K")


@pytest.mark.parametrize("unit, field", [("furlong", "units.length"), ("kg", "units.length"), ("N/deg", "units.force")])
def test_unit_that_cannot_be_converted(unit, field):
    d = default_dict()
    d["units"] = {field.split(".")[1]: unit}
    expect(UnitError, d, field, unit)


def test_value_unit_of_wrong_dimension():
    d = default_dict()
    d["geometry"]["w"] = "2.7 kg"
    err = expect(UnitError, d, "geometry.w", "2.7 kg")
    assert "m" in err.reason


@pytest.mark.parametrize("key, value", [("m_sp", 0.0), ("m_sp", -4490.0), ("m_wheel_f", -1.0), ("m_axle", math.nan)])
def test_zero_negative_or_nan_mass(key, value):
    d = default_dict()
    d["masses"][key] = value
    expect(InvalidValueError, d, f"masses.{key}")


@pytest.mark.parametrize(
    "tensor, why",
    [
        ([10.0, -1.0, 10.0], "positive definite"),
        ([0.0, 0.0, 0.0], "positive definite"),
        ([1.0, 1.0, 5.0], "triangle"),
        ([[10.0, 1.0, 0.0], [0.0, 10.0, 0.0], [0.0, 0.0, 10.0]], "symmetric"),
    ],
)
def test_bad_inertia(tensor, why):
    d = default_dict()
    d["inertias"]["I_wheel_f"] = tensor
    err = expect(InvalidValueError, d, "inertias.I_wheel_f")
    assert why in err.reason


@pytest.mark.parametrize("value", [-0.1, 1.5])
def test_perc_sprung_outside_unit_interval(value):
    d = default_dict()
    d["masses"]["perc_sprung"] = value
    expect(InvalidValueError, d, "masses.perc_sprung", repr(value))


def test_nan_hardpoint():
    d = default_dict()
    d["front_suspension"]["hardpoints"]["D"] = [0.01, math.nan, 0.39]
    expect(GeometryError, d, "front_suspension.hardpoints.D", "nan")


def test_coincident_hardpoints():
    d = default_dict()
    d["front_suspension"]["hardpoints"]["C2"] = list(d["front_suspension"]["hardpoints"]["C1"])
    err = expect(GeometryError, d, "front_suspension.hardpoints.C2")
    assert "C1" in err.reason


def test_hardpoint_on_wrong_side():
    d = default_dict()
    d["front_suspension"]["hardpoints"]["A"][1] = -0.96
    expect(GeometryError, d, "front_suspension.hardpoints.A")


def test_track_disagreeing_with_hardpoints():
    d = default_dict()
    d["geometry"]["track_f"] = 2.0
    expect(GeometryError, d, "geometry.track_f", "2.0")


def test_cog_behind_rear_axle():
    d = default_dict()
    d["geometry"]["w_f"] = 3.0
    expect(InvalidValueError, d, "geometry.w_f")


def test_bad_choice_and_missing_tyre_file():
    d = default_dict()
    d["drive"]["layout"] = "6wd"
    expect(InvalidValueError, d, "drive.layout", "6wd")
    d = default_dict()
    d["tires"]["front"] = "tires/nope.tir"
    expect(InvalidValueError, d, "tires.front", "nope.tir")


def test_spring_and_damper_tables():
    d = default_dict()
    d["front_suspension"]["spring"] = {
        "type": "table",
        "length": [0.5, 0.6, 0.7, 0.8],
        "force": [60000.0, 35000.0, 10000.0, 0.0],
    }
    d["front_suspension"]["damper"] = {"type": "table", "velocity": [-1.0, 0.0, 1.0], "force": [-8000.0, 0.0, 15000.0]}
    v = load(d)
    sp = v.front_suspension.spring
    assert sp.force(0.65) == pytest.approx(22500.0)
    assert sp.stiffness(0.65) == pytest.approx(250000.0)
    assert v.front_suspension.damper.force(0.5) == pytest.approx(7500.0)
    # a spring that gets stiffer in extension, or a damper that feeds energy in, is rejected
    d["front_suspension"]["spring"]["force"] = [0.0, 10000.0, 35000.0, 60000.0]
    expect(InvalidValueError, d, "front_suspension.spring.force")
    d = default_dict()
    d["front_suspension"]["damper"] = {"type": "table", "velocity": [-1.0, 0.0, 1.0], "force": [8000.0, 0.0, 15000.0]}
    expect(InvalidValueError, d, "front_suspension.damper.force")


def test_linear_spring_needs_its_rate():
    d = default_dict()
    del d["front_suspension"]["spring"]["rate"]
    expect(MissingFieldError, d, "front_suspension.spring.rate")


def test_toml_syntax_error_names_the_file(tmp_path):
    p = tmp_path / "broken.toml"
    p.write_text("[masses]\nm_sp = = 3\n")
    with pytest.raises(FileFormatError) as info:
        oh.load_vehicle(p)
    assert "broken.toml" in str(info.value)


def test_missing_file():
    with pytest.raises(FileFormatError) as info:
        oh.load_vehicle("/nonexistent/tractor.toml")
    assert "/nonexistent/tractor.toml" in str(info.value)


def test_file_errors_name_the_file(tmp_path):
    text = DEFAULT_FILE.read_text().replace("m_sp = 4490.0", "m_sp = -4490.0")
    text = text.replace('"tires/', f'"{(DATA / "tires").as_posix()}/')
    p = tmp_path / "neg.toml"
    p.write_text(text)
    with pytest.raises(InvalidValueError) as info:
        oh.load_vehicle(p)
    assert str(p) in str(info.value) and "masses.m_sp" in str(info.value) and "-4490.0" in str(info.value)
